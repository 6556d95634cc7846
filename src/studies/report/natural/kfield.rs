//! `report natural`, where the crack starts on the K-field plate: K_I raised quasi-statically
//! on a notched plate with a rupture law (`studies::natural::kfield`) against the toughness
//! √(E′ G_c) the law is given, for two fracture energies, two strengths and two resolutions
//! (`natural_kfield.csv`, `natural_kfield.png`, a section of `natural.md`).

use crate::error::{Error, Result};
use crate::fracture::GrowthLoading;
use crate::scene::{build_scene, parse_scene};
use crate::studies::natural::kfield::{
    Initiation, InitiationSettings, expected_toughness, kfield_initiation, release_share,
};
use crate::studies::report::plot::{Frame, Series, Style, TAB10, plot_png};
use std::path::Path;
use std::time::Instant;

/// The quick version's plate: 20 × 20 × 1 mm, 2 through, a 10 mm notch.
pub const QUICK_PLATE: &str = r#"(version: 1,
    name: "kfield_rupture_quick",
    material: Calibrated(young: 4.5e9, poisson: 0.25, density: 2150.0),
    geometry: Packing(domain: Plate(size: (20e-3, 20e-3), thickness: 1e-3), element: ThroughThickness(2.0), seed: 1, lattice: Delaunay(gap: 0.2)),
    groups: [(region: All, motion: Planar(Z)), (region: Not(Box(min: (1e-3, 1e-3, -1.0), max: (19e-3, 19e-3, 1.0))), motion: Fixed)],
    crack: Some((path: Plane(start: (0.0, 10e-3, 0.0), normal: (0.0, 1.0, 0.0), direction: (1.0, 0.0, 0.0)),
                 speed: Fraction(0.3), initial_length: 10e-3, release_length: Some(0.0), rayleigh: ThreeD)),
    rupture: Some((strength: 100e6, fracture_energy: 32.0)),
    stages: [KField(k: 1.0)])"#;

/// One case of the K-field initiation check.
#[derive(Clone, Debug, PartialEq)]
pub struct KFieldCase {
    /// elements through the thickness [-]
    pub through: f64,
    /// elements of the plate [-]
    pub elements: usize,
    /// the law's fracture energy [J/m²]
    pub fracture_energy: f64,
    /// the law's (beam) strength [Pa]
    pub strength: f64,
    /// √(E′ G_c), plane strain [Pa·√m]
    pub k_expected: f64,
    /// the lattice's static energy release rate at a K over the continuum's K²/E′ [-]
    /// (`studies::natural::kfield::release_share`): where it is not 1 the lattice is stiffer
    /// or softer than the field assumes, and its crack, if it dissipates G_c, starts at
    /// K_Ic / √share
    pub release_share: f64,
    /// the ramp and where the crack started
    pub initiation: Initiation,
    /// wall time [s]
    pub wall_time_s: f64,
}

impl KFieldCase {
    /// The K at which the crack started [Pa·√m] (NaN: not by the ramp's end).
    pub fn k_init(&self) -> f64 {
        self.initiation.k_init.unwrap_or(f64::NAN)
    }

    /// The lattice's energy release rate where the crack started, over G_c [-]:
    /// `share · (K_init/K_Ic)²` (NaN: it did not start).
    pub fn g_init_over_g_c(&self) -> f64 {
        self.g_over_g_c(self.k_init())
    }

    /// The lattice's energy release rate at `k` [Pa·√m] over G_c [-]: `share · (k/K_Ic)²`.
    fn g_over_g_c(&self, k: f64) -> f64 {
        self.release_share * (k / self.k_expected).powi(2)
    }

    /// The same at the last K the plate held [-] (NaN: none): the crack started between the
    /// two.
    pub fn g_held_over_g_c(&self) -> f64 {
        let held = self.initiation.steps.iter().rev().find(|s| s.settled);
        held.map_or(f64::NAN, |s| self.g_over_g_c(s.k))
    }

    /// The beams broken through by the end of the ramp, joined to the notch or not [-]: many
    /// with no K_init is a plate that broke away from its notch.
    pub fn broken(&self) -> usize {
        self.initiation.steps.last().map_or(0, |s| s.broken)
    }

    /// The first K at which a beam broke through [Pa·√m] (NaN: none did).
    pub fn k_first_break(&self) -> f64 {
        self.initiation
            .steps
            .iter()
            .find(|s| s.broken > 0)
            .map_or(f64::NAN, |s| s.k)
    }
}

/// The full report's plate: `scenes/plate_kfield_rupture.ron` (40 × 40 × 1 mm, a 20 mm notch).
pub const PLATE: &str = include_str!("../../../../scenes/plate_kfield_rupture.ron");

/// The cases: (the plate's scene text, elements through, G_c [J/m²], σ_t [Pa]).
fn cases(quick: bool) -> Vec<(&'static str, f64, f64, f64)> {
    if quick {
        return vec![(QUICK_PLATE, 2.0, 32.0, 100e6)];
    }
    let mut v = Vec::new();
    for through in [2.0, 3.0] {
        // At 2 through and G_c = 32 J/m², beams of 150 MPa would hold up to 1.12 times their
        // share of G_c at their strength in pure tension (the snap-back border: nearly brittle
        // beams, a trapped crack); at 100 and 50 MPa at most 0.50 and 0.12 (a softening over
        // μ = w/U_t ≥ 2 and 8).
        for (g_c, strength) in [(32.0, 50e6), (32.0, 100e6), (64.0, 50e6), (64.0, 100e6)] {
            v.push((PLATE, through, g_c, strength));
        }
    }
    v
}

/// The ramp of a case: from 0.9 K_Ic up by `ratio` to 3 K_Ic.
fn settings(k_ic: f64, quick: bool) -> InitiationSettings {
    InitiationSettings {
        k_first: 0.9 * k_ic,
        k_ratio: if quick { 1.25 } else { 1.05 },
        k_last: 3.0 * k_ic,
        tolerance: 1e-6,
        settled: 1e-3,
        run_out: if quick { 2e-3 } else { 3e-3 },
        max_rounds: if quick { 100 } else { 300 },
    }
}

/// The scene overrides (`FIELD=VALUE`, as `--set`) that make a plate a case: `through`
/// elements through, the law's `g_c` [J/m²] and `strength` [Pa], then `extra`.
pub fn case_overrides(through: f64, g_c: f64, strength: f64, extra: &[String]) -> Vec<String> {
    let mut v = vec![
        format!("geometry.element=ThroughThickness({through:?})"),
        format!("rupture.fracture_energy={g_c:?}"),
        format!("rupture.strength={strength:?}"),
    ];
    v.extend_from_slice(extra);
    v
}

/// How far the crack grows for [`release_share`] [m]: some thirty path beams at 2 through.
const SHARE_GROWTH: f64 = 4e-3;

/// Runs one case on the plate `text` (`QUICK_PLATE` or `PLATE`), `extra` further scene
/// overrides (`FIELD=VALUE`, as `--set`), `quick` the quick report's ramp.
pub fn run_case(
    text: &str,
    through: f64,
    g_c: f64,
    strength: f64,
    extra: &[String],
    quick: bool,
    progress: &dyn Fn(&str),
) -> Result<KFieldCase> {
    let t = Instant::now();
    let mut overrides = case_overrides(through, g_c, strength, extra);
    overrides.push("stages=[KField(k: 1.0)]".to_string());
    let loaded = parse_scene(text, Path::new("plate_kfield_rupture.ron"), &overrides)?;
    let built = build_scene(&loaded)?;
    let Some(GrowthLoading::FollowTip(field)) = built.fracture.as_ref().map(|f| &f.loading) else {
        return Err(Error::Other("the K-field plate has no K-field".into()));
    };
    let m = &built.calibration.as_ref().expect("a calibrated plate").calibrated;
    let k_ic = expected_toughness(m.young, m.poisson, g_c, true);
    let a0 = built.world.crack.as_ref().map_or(0.0, |c| c.initial_length);
    let e_prime = m.young / (1.0 - m.poisson * m.poisson);
    let at_k_ic = crate::fracture::KFieldLoad { k: k_ic, ..*field };
    let share = release_share(&built.world, &at_k_ic, a0, SHARE_GROWTH, 4, 1e-6, e_prime).map_err(Error::Other)?;
    progress(&format!(
        "{through} through: the lattice releases {share:.3} K²/E′ as its crack grows"
    ));
    let label = format!("{through} through, G_c = {g_c} J/m², σ_t = {:.0} MPa", strength * 1e-6);
    let initiation = kfield_initiation(&built.world, field, a0, &settings(k_ic, quick), &mut |s| {
        progress(&format!(
            "{label}: K = {:.3} K_Ic, {} beams broken, the tip {:.2} mm on, {} rounds{}",
            s.k / k_ic,
            s.broken,
            s.advance * 1e3,
            s.rounds,
            if s.settled { "" } else { ": the crack runs" }
        ))
    })
    .map_err(Error::Other)?;
    Ok(KFieldCase {
        through,
        elements: built.world.elements.len(),
        fracture_energy: g_c,
        strength,
        k_expected: k_ic,
        release_share: share,
        initiation,
        wall_time_s: t.elapsed().as_secs_f64(),
    })
}

/// Runs the cases into `dir` (`quick`: one small plate, a coarse ramp), writing
/// `natural_kfield.csv` and `natural_kfield.png` after each (a report stopped part way keeps
/// what it finished).
pub(super) fn run_cases(dir: &Path, quick: bool, progress: &dyn Fn(&str)) -> Result<Vec<KFieldCase>> {
    let mut done = Vec::new();
    for (text, through, g_c, strength) in cases(quick) {
        done.push(run_case(text, through, g_c, strength, &[], quick, progress)?);
        let csv = dir.join("natural_kfield.csv");
        crate::output::write_atomic(&csv, &kfield_csv(&done)).map_err(Error::write(&csv))?;
        plot_kfield(&dir.join("natural_kfield.png"), &done)?;
    }
    Ok(done)
}

/// `natural_kfield.csv`: one row per case.
fn kfield_csv(cases: &[KFieldCase]) -> String {
    let header = [
        "elements",
        "through_1",
        "G_c_J_m2",
        "strength_Pa",
        "K_init_Pa_sqrt_m",
        "K_expected_Pa_sqrt_m",
        "K_init_over_expected_1",
        "K_first_break_Pa_sqrt_m",
        "release_share_1",
        "G_held_over_G_c_1",
        "G_init_over_G_c_1",
        "beams_broken_1",
        "wall_time_s",
    ];
    let rows = cases.iter().map(|c| {
        vec![
            c.elements.to_string(),
            format!("{}", c.through),
            format!("{}", c.fracture_energy),
            format!("{:e}", c.strength),
            format!("{:.6e}", c.k_init()),
            format!("{:.6e}", c.k_expected),
            format!("{:.4}", c.k_init() / c.k_expected),
            format!("{:.6e}", c.k_first_break()),
            format!("{:.4}", c.release_share),
            format!("{:.4}", c.g_held_over_g_c()),
            format!("{:.4}", c.g_init_over_g_c()),
            c.broken().to_string(),
            format!("{:.1}", c.wall_time_s),
        ]
    });
    crate::output::csv_text(&header, rows)
}

/// The tip's advance against K/K_Ic, one line per case.
fn plot_kfield(path: &Path, cases: &[KFieldCase]) -> Result<()> {
    let colours = TAB10;
    let names: Vec<String> = cases
        .iter()
        .map(|c| {
            format!(
                "{} through, G_c {} J/m², σ_t {:.0} MPa",
                c.through,
                c.fracture_energy,
                c.strength * 1e-6
            )
        })
        .collect();
    let series: Vec<Series> = cases
        .iter()
        .zip(&names)
        .enumerate()
        .map(|(n, (c, name))| Series {
            name,
            points: c
                .initiation
                .steps
                .iter()
                .map(|s| (s.k / c.k_expected, s.advance * 1e3))
                .collect(),
            style: Style::LineMarkers,
            colour: colours[n % colours.len()],
        })
        .collect();
    let top = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold(1.0, f64::max);
    plot_png(
        path,
        &Frame {
            title: "K-field plate with a rupture law: the tip's advance as K rises",
            x_label: "K_I / √(E′ G_c)",
            y_label: "tip advance from the notch [mm]",
            x: (0.8, 3.1),
            y: (0.0, 1.1 * top),
            legend_upper_right: true,
        },
        &series,
    )
}

/// The section of `natural.md`.
pub(super) fn section(cases: &[KFieldCase]) -> String {
    let mut s = "## Where the crack starts: the K-field plate\n\n\
         A notched K-field plate (plane strain) with a rupture law, K_I raised quasi-statically: \
         at each K the body is solved statically, the damage its stresses call for taken, and \
         solved again until no factor drops by more than 1e-3; the frame follows the tip. The \
         crack starts at the first K at which the damage does not settle or the tip runs out (the \
         tip: the farthest break, along the notch, of those joined to it by breaks within three \
         element diameters of each other, wherever the crack kinks). \
         Against K_Ic = √(E′ G_c), E′ = E/(1 − ν²) with the lattice's E and ν; σ_t is the \
         beams' strength (see the strength section for what it means for the body). The share \
         is the lattice's own energy release rate at a K over the continuum's K²/E′ (its crack \
         grown 4 mm quasi-statically, no law acting): a lattice stiffer than the field assumes \
         releases more, and G/G_c = share · (K/K_Ic)² is the start in the lattice's own terms, \
         between the last K held and K_init. Broken: the beams broken through by the end, joined \
         to the notch or not (many with no K_init: the plate broke away from its notch).\n\n\
         | through | elements | G_c [J/m²] | σ_t [MPa] | K_Ic [Pa·√m] | first break / K_Ic | K_init / K_Ic | share | G/G_c held → at K_init | broken | wall [s] |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n"
        .to_string();
    for c in cases {
        s += &format!(
            "| {} | {} | {} | {:.0} | {:.4e} | {:.3} | {:.3} | {:.3} | {:.2} → {:.2} | {} | {:.0} |\n",
            c.through,
            c.elements,
            c.fracture_energy,
            c.strength * 1e-6,
            c.k_expected,
            c.k_first_break() / c.k_expected,
            c.k_init() / c.k_expected,
            c.release_share,
            c.g_held_over_g_c(),
            c.g_init_over_g_c(),
            c.broken(),
            c.wall_time_s
        );
    }
    s += "\n![the tip's advance against K](natural_kfield.png)\n";
    s
}
