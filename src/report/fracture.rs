//! `report fracture`: the dynamic correction ratio G_ID/G_I0 against the crack speed, as
//! speed series of one scene each. A series runs the stages before the crack once, then the
//! crack stage from that state at every speed, and grows the same crack quasi-statically once
//! for all of them (G_I0 does not depend on the speed).
//!
//! - The K-field plate (`scenes/plate_kfield.ron`), the primary check of the crack method,
//!   against Freund's exact g(v) at 2, 3 and 4 elements through; a study of the release law
//!   (exponent p, release length Δ) and of the frame held at the initial field.
//! - The lattice's own wave speeds (`material::lattice_waves`), against the calibrated ones
//!   the crack-speed unit comes from.
//! - The strip plate (`scenes/plate_crack.ron`) against its continuum answer (physics.md §8),
//!   not against g(v): in fixed grips it tends to the strip's steady state.
//! - The hollow spheres Rt = 0.08 and 0.043 at two resolutions, with three definitions of the
//!   ratio and the share of D from path beams in compression.
//! - Speed against error: the ratio's error against wall time per resolution.

use super::{Frame, Series, Style, plot_png};
use crate::dem::{Action, Program, Status};
use crate::error::{Error, Result};
use crate::fracture::reference::{freund_g, plane_strain_equivalent};
use crate::fracture::{FRACTURE_HEADER, FractureRow, analyse_shared};
use crate::material::lattice_waves::{MeasuredWave, PLATE, ShellCut, WaveKind, measure, measure_shell_edge};
use crate::runner::{HeadlessOptions, run_headless};
use crate::scene::{build_scene, parse_scene};
use plotters::style::RGBColor;
use std::path::Path;
use std::time::Instant;

/// The K-field plate scene (the shipped `scenes/plate_kfield.ron`).
const KFIELD_SCENE: &str = include_str!("../../scenes/plate_kfield.ron");
const KFIELD_FILE: &str = "scenes/plate_kfield.ron";
/// The strip plate crack scene (`scenes/plate_crack.ron`).
const STRIP_SCENE: &str = include_str!("../../scenes/plate_crack.ron");
const STRIP_FILE: &str = "scenes/plate_crack.ron";
/// The hollow sphere crack scenes.
const SPHERE_080: &str = include_str!("../../scenes/sphere_rt080_crack.ron");
const SPHERE_043: &str = include_str!("../../scenes/sphere_rt043_crack.ron");

/// How long the crack stage of each speed runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CrackRun {
    /// the scene's crack-stage step count at every speed (the strip plate: as its continuum
    /// reference was run)
    AsScene,
    /// until each front has grown by this much [m] (the same crack, and window, at every speed)
    Extension(f64),
}

/// What a series' ratios are compared with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reference {
    /// Freund's exact g(v), in the plane state of the scene's crack (`rayleigh`) with the
    /// lattice's calibrated ν
    Freund,
    /// a table of (v/c_R, ratio): the continuum answer of the strip plate (physics.md §8)
    Table(&'static [(f64, f64)]),
    /// none (the spheres: the project's own result)
    None,
}

impl Reference {
    /// The reference ratio at `v` (a fraction of c_R) for a lattice of Poisson ratio `nu` in
    /// plane strain (`plane_strain`) or plane stress.
    fn at(&self, v: f64, nu: f64, plane_strain: bool) -> Option<f64> {
        match self {
            Reference::Freund => Some(freund_g(v, if plane_strain { nu } else { plane_strain_equivalent(nu) })),
            Reference::Table(t) => t.iter().find(|p| (p.0 - v).abs() < 1e-9).map(|p| p.1),
            Reference::None => None,
        }
    }
}

/// One series to run: a scene, its overrides, the speeds and how long each crack runs.
#[derive(Clone, Debug)]
pub struct SeriesPlan<'a> {
    /// short name (the CSV's first column, `curves_<key>.csv`)
    pub key: String,
    /// what it is, for tables and plots
    pub label: String,
    /// the scene's source text
    pub scene: &'a str,
    /// its file name (for messages and relative paths)
    pub file: &'a str,
    /// `--set` overrides
    pub overrides: Vec<String>,
    /// fractions of c_R
    pub speeds: Vec<f64>,
    /// how long each crack stage runs
    pub run: CrackRun,
    /// what the ratios are compared with
    pub reference: Reference,
}

/// One speed of a series.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpeedPoint {
    /// v/c_R [-]
    pub speed_over_c_r: f64,
    /// G_ID/G_I0 over the window [-]
    pub ratio: f64,
    /// the series' reference at this speed [-] (None for the spheres)
    pub reference: Option<f64>,
    /// 1 − v/c_R [-]
    pub one_minus: f64,
    /// ΔD/(−ΔΠ) over the whole crack of the run [-]
    pub ratio_whole_crack: f64,
    /// D/U_0 [-]
    pub d_over_u0: f64,
    /// the share of D from path beams in compression [-]
    pub compressive_share: f64,
    /// the share of D that was those beams' axial energy [-]
    pub axial_compressive_share: f64,
    /// mean G_ID over the window [J/m²]
    pub g_id: f64,
    /// mean G_I0 over the window [J/m²]
    pub g_i0: f64,
    /// the window [a_1, a_2] per front [m]
    pub window: [f64; 2],
    /// steps of the crack stage
    pub crack_steps: u64,
    /// wall time of the crack stage [s]
    pub wall_time_s: f64,
    /// largest relative energy-balance error of the crack stage [-]
    pub energy_balance_error: f64,
}

/// A speed series of one scene.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpeedSeries {
    /// short name, the first column of the CSV files
    pub key: String,
    /// what was run
    pub label: String,
    /// elements
    pub elements: usize,
    /// beams
    pub beams: usize,
    /// release length Δ [m]
    pub release_length: f64,
    /// release exponent p [-]
    pub release_exponent: f64,
    /// the Rayleigh speed the fractions refer to [m/s]
    pub c_r: f64,
    /// the lattice's calibrated Poisson ratio [-]
    pub poisson: f64,
    /// shell thickness ratio e/r_m (spheres) [-]
    pub thickness_ratio: Option<f64>,
    /// the points, in the order of the speeds asked
    pub points: Vec<SpeedPoint>,
    /// wall time of building the scene and the stages before the crack [s]
    pub preload_wall_time_s: f64,
    /// wall time of the one quasi-static growth [s]
    pub static_wall_time_s: f64,
    /// its equilibria
    pub static_equilibria: usize,
    /// the largest residual they ended at [-]
    pub static_max_residual: f64,
    /// the direct solver's factor [bytes] (None for Newton-CG)
    pub factor_bytes: Option<usize>,
    /// the process's peak resident memory when the series ended [bytes]
    pub peak_memory_bytes: Option<u64>,
    /// that peak is the series' own (the peak was reset when it began), not the process's so far
    pub peak_memory_own: bool,
    /// each speed's curve over the crack length (the rows of `fracture.csv`)
    #[serde(skip)]
    pub curves: Vec<Vec<FractureRow>>,
    /// the git commit of the program that ran the series (`SHELLCRACK_GIT_COMMIT`)
    #[serde(default)]
    pub git_commit: String,
}

/// A finished series as `report fracture` keeps it, in `DIR/series/<key>.ron` (RON, which
/// keeps NaN and every digit of an f64), for `--resume`: the plan it ran (as text), the
/// series, and its curves.
#[derive(serde::Serialize, serde::Deserialize)]
struct SavedSeries {
    plan: String,
    series: SpeedSeries,
    curves: Vec<Vec<FractureRow>>,
}

/// What identifies a plan's results: everything it runs (the scene text, overrides, speeds,
/// run length and reference), not the program's version.
fn plan_text(p: &SeriesPlan) -> String {
    format!("{p:?}")
}

/// Where a finished series is kept.
fn saved_path(dir: &Path, key: &str) -> std::path::PathBuf {
    dir.join("series").join(format!("{key}.ron"))
}

/// Keeps a finished series for `--resume`.
fn save_series(dir: &Path, p: &SeriesPlan, s: &SpeedSeries) -> Result<()> {
    let path = saved_path(dir, &s.key);
    let saved = SavedSeries {
        plan: plan_text(p),
        series: s.clone(),
        curves: s.curves.clone(),
    };
    let folder = dir.join("series");
    std::fs::create_dir_all(&folder).map_err(Error::write(&folder))?;
    let text = ron::to_string(&saved).map_err(|e| Error::Other(format!("{}: {e}", path.display())))?;
    crate::output::write_atomic(&path, &text).map_err(Error::write(&path))
}

/// The series `p` finished earlier in `dir`, if its plan is the same.
fn load_series(dir: &Path, p: &SeriesPlan) -> Option<SpeedSeries> {
    let text = std::fs::read_to_string(saved_path(dir, &p.key)).ok()?;
    let saved: SavedSeries = ron::from_str(&text).ok()?;
    (saved.plan == plan_text(p)).then_some(SpeedSeries {
        curves: saved.curves,
        ..saved.series
    })
}

impl SpeedSeries {
    /// Wall time of the whole series [s].
    pub fn wall_time_s(&self) -> f64 {
        self.preload_wall_time_s + self.static_wall_time_s + self.points.iter().map(|p| p.wall_time_s).sum::<f64>()
    }

    /// The largest |ratio − reference| over the speeds from `lo` to `hi` (fractions of c_R).
    pub fn largest_error(&self, lo: f64, hi: f64) -> Option<f64> {
        self.points
            .iter()
            .filter(|p| p.speed_over_c_r >= lo - 1e-9 && p.speed_over_c_r <= hi + 1e-9)
            .filter_map(|p| p.reference.map(|r| (p.ratio - r).abs()))
            .reduce(f64::max)
    }
}

/// Runs the plan's scene once up to its crack stage, then its crack stage at each of the
/// plan's speeds, and one quasi-static growth for all; `progress` gets a line per step.
pub fn speed_series(plan: &SeriesPlan, progress: &dyn Fn(&str)) -> Result<SpeedSeries> {
    let SeriesPlan {
        ref key,
        ref label,
        scene,
        file,
        ref overrides,
        ref speeds,
        run,
        reference,
    } = *plan;
    let t0 = Instant::now();
    let peak_memory_own = crate::bench_static::reset_peak_memory();
    let loaded = parse_scene(scene, Path::new(file), overrides)?;
    let plane_strain = matches!(
        loaded.scene.crack.as_ref().map(|c| c.rayleigh),
        Some(crate::scene::schema::RayleighVariant::ThreeD)
    );
    let built = build_scene(&loaded)?;
    let setup = built
        .fracture
        .clone()
        .ok_or_else(|| Error::Run(format!("{file}: not a crack scene")))?;
    let c_r = setup
        .c_r
        .ok_or_else(|| Error::Run(format!("{file}: the crack speed needs the lattice's c_R")))?;
    let poisson = built.calibration.as_ref().map_or(f64::NAN, |m| m.calibrated.poisson);
    let k = built
        .program
        .crack_stage()
        .ok_or_else(|| Error::Run(format!("{file}: no Crack stage")))?;
    let Action::Crack { steps: scene_steps } = built.program.actions[k] else {
        unreachable!("crack_stage finds a Crack")
    };
    let damping = built.program.damping;
    // The stages before the crack, once.
    let mut pre = built.clone();
    pre.program = Program::new(built.program.actions[..k].to_vec(), damping);
    pre.steps = pre.program.total_steps();
    let pre_run = run_headless(
        pre,
        &HeadlessOptions {
            skip_quasi_static: true,
            ..Default::default()
        },
    );
    if pre_run.sim.world.status() != &Status::Running {
        return Err(Error::Run(format!(
            "{label}: the stages before the crack stopped: {:?}",
            pre_run.sim.world.status()
        )));
    }
    for line in &pre_run.sim.program.log {
        progress(&format!("{label}: {line}"));
    }
    let loaded_state = pre_run.sim.world;
    let preload_wall_time_s = t0.elapsed().as_secs_f64();
    let (elements, beams) = (loaded_state.elements.len(), loaded_state.beams.len());
    let mut runs = Vec::new();
    for &v in speeds {
        let t = Instant::now();
        let mut w = loaded_state.clone();
        let speed = v * c_r;
        let crack = w
            .crack
            .as_mut()
            .ok_or_else(|| Error::Other("the world has no crack".into()))?;
        crack.speed = speed;
        let steps = match run {
            CrackRun::AsScene => scene_steps,
            CrackRun::Extension(x) => (x / (speed * w.params.dt)).ceil().max(1.0) as u64,
        };
        let mut b = built.clone();
        b.world = w;
        b.program = Program::new(vec![Action::Crack { steps }], damping);
        b.steps = steps;
        let r = run_headless(
            b,
            &HeadlessOptions {
                skip_quasi_static: true,
                ..Default::default()
            },
        );
        if r.sim.world.status() != &Status::Running {
            return Err(Error::Run(format!(
                "{label}, v/c_R = {v}: the crack stage stopped: {:?}",
                r.sim.world.status()
            )));
        }
        let wall = t.elapsed().as_secs_f64();
        progress(&format!("{label}: v/c_R = {v}: {steps} crack steps in {wall:.1} s"));
        runs.push((v, steps, wall, r));
    }
    let start = runs
        .first()
        .and_then(|r| r.3.sim.program.crack_start.clone())
        .ok_or_else(|| Error::Other("no crack run".into()))?;
    let settings = setup.analysis_settings(setup.static_increments.max(1));
    let ends: Vec<_> = runs.iter().map(|r| (&r.3.sim.world, r.3.sim.rows.as_slice())).collect();
    let (results, statics) = analyse_shared(&start, &ends, &settings, &|done, all| {
        progress(&format!("{label}: G_I0, quasi-static growth {done}/{all}"))
    });
    // What every result shares: the growth's wall time and the crack's release law and
    // thickness ratio.
    let (static_wall_time_s, release_length, release_exponent, thickness_ratio) = results
        .iter()
        .flatten()
        .map(|f| {
            (
                f.static_wall_time_s,
                f.release_length,
                f.release_exponent,
                f.thickness_ratio,
            )
        })
        .next()
        .ok_or_else(|| Error::Run(format!("{label}: no fracture result")))?;
    let mut points = Vec::new();
    let mut curves = Vec::new();
    for ((v, steps, wall, r), f) in runs.iter().zip(results) {
        let f = f.ok_or_else(|| Error::Run(format!("{label}, v/c_R = {v}: no fracture result")))?;
        curves.push(f.rows.clone());
        let reference = reference.at(*v, poisson, plane_strain);
        progress(&format!(
            "{label}: v/c_R = {v}: G_ID/G_I0 = {:.3}{}",
            f.ratio,
            reference.map_or(String::new(), |g| format!(
                " (reference {g:.3}, difference {:+.3})",
                f.ratio - g
            ))
        ));
        points.push(SpeedPoint {
            speed_over_c_r: *v,
            ratio: f.ratio,
            reference,
            one_minus: 1.0 - v,
            ratio_whole_crack: f.ratio_whole_crack,
            d_over_u0: f.d_over_u0,
            compressive_share: f.compressive_share,
            axial_compressive_share: f.axial_compressive_share,
            g_id: f.g_id,
            g_i0: f.g_i0,
            window: f.window,
            crack_steps: *steps,
            wall_time_s: *wall,
            energy_balance_error: r.sim.balance.relative_error(),
        });
    }
    Ok(SpeedSeries {
        key: key.clone(),
        label: label.clone(),
        elements,
        beams,
        release_length,
        release_exponent,
        c_r,
        poisson,
        thickness_ratio,
        points,
        preload_wall_time_s,
        static_wall_time_s,
        static_equilibria: statics.len(),
        static_max_residual: statics.iter().map(|s| s.residual).fold(0.0, f64::max),
        factor_bytes: loaded_state.direct_solver_stats().map(|d| d.factor_bytes),
        peak_memory_bytes: crate::bench_static::peak_memory(),
        peak_memory_own,
        curves,
        git_commit: env!("SHELLCRACK_GIT_COMMIT").into(),
    })
}

/// The crack extension every K-field run grows by [m]: 2Δ for the start, then the 2 mm window.
const KFIELD_EXTENSION: f64 = 3.5e-3;

/// Overrides that make the K-field plate `w` × `w` [m] with its 1 mm frame and the tip at its
/// centre, and the window from 1.5 to 3.5 mm ahead of it.
fn kfield_size(w: f64) -> Vec<String> {
    let h = 0.5 * w;
    vec![
        format!("geometry.domain=Plate(size: ({w}, {w}), thickness: 1e-3)"),
        format!(
            "groups.1.region=Not(Box(min: (1e-3, 1e-3, -1.0), max: ({}, {}, 1.0)))",
            w - 1e-3,
            w - 1e-3
        ),
        format!("crack.path=Plane(start: (0.0, {h}, 0.0), normal: (0.0, 1.0, 0.0), direction: (1.0, 0.0, 0.0))"),
        format!("crack.initial_length={h}"),
        format!("crack.window=Some(({}, {}))", h + 1.5e-3, h + 3.5e-3),
    ]
}

/// A K-field series: `through` elements through the thickness, `extra` overrides.
fn kfield(key: String, label: String, through: u32, speeds: Vec<f64>, extra: Vec<String>) -> SeriesPlan<'static> {
    let mut overrides = vec![format!("geometry.element=ThroughThickness({through}.0)")];
    overrides.extend(extra);
    SeriesPlan {
        key,
        label,
        scene: KFIELD_SCENE,
        file: KFIELD_FILE,
        overrides,
        speeds,
        run: CrackRun::Extension(KFIELD_EXTENSION),
        reference: Reference::Freund,
    }
}

/// The K-field series: 0.2–0.8 c_R on the scene's 40 mm plate, and 0.1 c_R on a 76 mm one
/// (its reflection returns at 3.7 mm of crack growth; on 40 mm at 1.9 mm), at 2, 3 and 4
/// through. Quick: 2 through at 0.3 and 0.6 c_R.
fn kfield_plans(quick: bool) -> Vec<SeriesPlan<'static>> {
    if quick {
        return vec![kfield(
            "kfield_2_through".into(),
            "K-field, 2 through".into(),
            2,
            vec![0.3, 0.6],
            vec!["crack.static_increments=4".into()],
        )];
    }
    let mut plans = Vec::new();
    for n in [2, 3, 4] {
        plans.push(kfield(
            format!("kfield_{n}_through"),
            format!("K-field, {n} through"),
            n,
            vec![0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8],
            Vec::new(),
        ));
        plans.push(kfield(
            format!("kfield_{n}_through_slow"),
            format!("K-field, {n} through, 76 mm plate"),
            n,
            vec![0.1],
            kfield_size(76e-3),
        ));
    }
    plans
}

/// The release-law study on the K-field plate at 2 and 3 through: p = 1 and 3 besides the
/// scenes' 2 (Δ = 0.75 mm), Δ = 1.5 diameters (0.5 mm at 3 through) with p = 2, and the frame
/// held at the initial field during the growth; and that held frame on a 60 and an 80 mm
/// plate at 2 through.
fn release_plans(quick: bool) -> Vec<SeriesPlan<'static>> {
    if quick {
        return Vec::new();
    }
    let speeds = vec![0.2, 0.3, 0.5, 0.7];
    let mut plans = Vec::new();
    for n in [2, 3] {
        for p in [1, 3] {
            plans.push(kfield(
                format!("kfield_{n}_through_p{p}"),
                format!("K-field, {n} through, p = {p}"),
                n,
                speeds.clone(),
                vec![format!("crack.exponent={p}.0")],
            ));
        }
        plans.push(kfield(
            format!("kfield_{n}_through_held_frame"),
            format!("K-field, {n} through, frame held at the initial field"),
            n,
            speeds.clone(),
            vec!["stages.0=KField(k: 3e5, follow_tip: false)".into()],
        ));
    }
    plans.push(kfield(
        "kfield_3_through_delta_1.5d".into(),
        "K-field, 3 through, Δ = 1.5 diameters (0.5 mm)".into(),
        3,
        speeds.clone(),
        vec!["crack.release_length=0.5e-3".into()],
    ));
    for w in [60, 80] {
        let mut extra = kfield_size(w as f64 * 1e-3);
        extra.push("stages.0=KField(k: 3e5, follow_tip: false)".into());
        plans.push(kfield(
            format!("kfield_2_through_held_frame_{w}mm"),
            format!("K-field, 2 through, frame held, {w} mm plate"),
            2,
            speeds.clone(),
            extra,
        ));
    }
    plans
}

/// The strip plate's continuum ratio (physics.md §8: plane-stress finite elements, E = 4.5 GPa,
/// ν = 0.25, c_R = 834 m/s, this project's release law, D, G_I0 and window), by release.
const STRIP_P1_D050: [(f64, f64); 7] = [
    (0.1, 0.948),
    (0.2, 0.891),
    (0.3, 0.835),
    (0.4, 0.776),
    (0.5, 0.709),
    (0.6, 0.624),
    (0.8, 0.373),
];
const STRIP_P1_D075: [(f64, f64); 7] = [
    (0.1, 0.953),
    (0.2, 0.913),
    (0.3, 0.855),
    (0.4, 0.794),
    (0.5, 0.727),
    (0.6, 0.644),
    (0.8, 0.399),
];
const STRIP_P1_D100: [(f64, f64); 7] = [
    (0.1, 0.955),
    (0.2, 0.927),
    (0.3, 0.871),
    (0.4, 0.809),
    (0.5, 0.741),
    (0.6, 0.658),
    (0.8, 0.416),
];
const STRIP_P2_D075: [(f64, f64); 7] = [
    (0.1, 0.963),
    (0.2, 0.924),
    (0.3, 0.864),
    (0.4, 0.805),
    (0.5, 0.740),
    (0.6, 0.662),
    (0.8, 0.438),
];

/// The strip plate at 2 and 3 through against its continuum table: p = 2 at Δ = 0.75 mm (the
/// scene's), and p = 1 at Δ = 0.5, 0.75 and 1 mm at 2 through.
fn strip_plans(quick: bool) -> Vec<SeriesPlan<'static>> {
    if quick {
        return Vec::new();
    }
    let speeds = vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8];
    let strip = |key: &str, label: &str, extra: &[&str], table: &'static [(f64, f64)]| SeriesPlan {
        key: key.into(),
        label: label.into(),
        scene: STRIP_SCENE,
        file: STRIP_FILE,
        overrides: extra.iter().map(|s| s.to_string()).collect(),
        speeds: speeds.clone(),
        run: CrackRun::AsScene,
        reference: Reference::Table(table),
    };
    vec![
        strip(
            "strip_2_through",
            "strip, 2 through, p = 2, Δ = 0.75 mm",
            &[],
            &STRIP_P2_D075,
        ),
        strip(
            "strip_3_through",
            "strip, 3 through, p = 2, Δ = 0.75 mm",
            &["geometry.element=ThroughThickness(3.0)"],
            &STRIP_P2_D075,
        ),
        strip(
            "strip_2_through_p1_0.5mm",
            "strip, 2 through, p = 1, Δ = 0.5 mm",
            &["crack.exponent=1.0", "crack.release_length=0.5e-3"],
            &STRIP_P1_D050,
        ),
        strip(
            "strip_2_through_p1_0.75mm",
            "strip, 2 through, p = 1, Δ = 0.75 mm",
            &["crack.exponent=1.0"],
            &STRIP_P1_D075,
        ),
        strip(
            "strip_2_through_p1_1mm",
            "strip, 2 through, p = 1, Δ = 1 mm",
            &["crack.exponent=1.0", "crack.release_length=1e-3"],
            &STRIP_P1_D100,
        ),
    ]
}

/// The fronts of a sphere run grow by this much each: 40 % of the way from the top pole to
/// the bottom one on the mean radius of the thicker shell (r_m = 14.26 mm).
const SPHERE_EXTENSION: f64 = 0.4 * std::f64::consts::PI * 14.26e-3;

/// The suffix of the sphere series whose released faces pass through each other.
const WITHOUT_CONTACT: &str = "_without_contact";

/// The sphere series: Rt = 0.08 at 2, 3 and 4 through, Rt = 0.043 at 2 and 3 through, with
/// the face contact; both at 2 through without it.
fn sphere_plans(quick: bool) -> Vec<SeriesPlan<'static>> {
    if quick {
        return Vec::new();
    }
    let speeds = vec![0.1, 0.2, 0.3, 0.5, 0.7];
    let sphere = |key: &str, label: &str, scene: &'static str, file: &'static str, through: u32| SeriesPlan {
        key: key.into(),
        label: label.into(),
        scene,
        file,
        overrides: vec![format!("geometry.element=ThroughThickness({through}.0)")],
        speeds: speeds.clone(),
        run: CrackRun::Extension(SPHERE_EXTENSION),
        reference: Reference::None,
    };
    let without_contact = |mut p: SeriesPlan<'static>| {
        p.key += WITHOUT_CONTACT;
        p.label += ", without face contact";
        p.overrides.push("crack.face_contact=false".into());
        p
    };
    let rt080 = |through: u32| {
        sphere(
            &format!("sphere_rt080_{through}_through"),
            &format!("sphere Rt = 0.08, {through} through"),
            SPHERE_080,
            "scenes/sphere_rt080_crack.ron",
            through,
        )
    };
    let rt043 = |through: u32| {
        sphere(
            &format!("sphere_rt043_{through}_through"),
            &format!("sphere Rt = 0.043, {through} through"),
            SPHERE_043,
            "scenes/sphere_rt043_crack.ron",
            through,
        )
    };
    // Shortest first after the 2-through pair, which the report runs early.
    vec![
        rt080(2),
        rt043(2),
        without_contact(rt080(2)),
        rt080(3),
        without_contact(rt043(2)),
        rt080(4),
        rt043(3),
    ]
}

/// One measured wave of the lattice, with the calibrated speed it is compared with.
#[derive(Clone, Debug, serde::Serialize)]
pub struct WaveRow {
    /// elements through the thickness
    pub through: u32,
    /// held to its plane (plane strain) or free out of plane (plane stress)
    pub held: bool,
    /// measured along the cut wall of the Rt = 0.08 crack sphere, not in the plate
    pub shell: bool,
    /// the measurement
    pub wave: MeasuredWave,
    /// the calibrated speed of the same wave in the same plane state [m/s]
    pub calibrated: f64,
}

/// The lattice's wave speeds: the K-field plate's recipe held to its plane at 2, 3 and 4
/// through and free out of plane at 2 through, and c_R along the cut wall of the Rt = 0.08
/// crack sphere at 2 through, pulses of width Δ = 0.75 mm and 4Δ (quick: 2 through held and
/// the shell, width Δ).
pub fn wave_rows(quick: bool, progress: &dyn Fn(&str)) -> Result<Vec<WaveRow>> {
    let cases: Vec<(u32, bool)> = if quick {
        vec![(2, true)]
    } else {
        vec![(2, true), (3, true), (4, true), (2, false)]
    };
    let widths: &[f64] = if quick { &[0.75e-3] } else { &[0.75e-3, 3e-3] };
    let mut rows = Vec::new();
    for (through, held) in cases {
        let set = vec![
            format!("geometry.element=ThroughThickness({through}.0)"),
            format!(
                "geometry.domain=Plate(size: ({}, {}), thickness: 1e-3)",
                PLATE[0], PLATE[1]
            ),
            if held {
                "groups=[(region: All, motion: Planar(Z))]".into()
            } else {
                "groups=[]".into()
            },
            "crack=None".into(),
            "stages=[Run(Steps(1))]".into(),
        ];
        let built = build_scene(&parse_scene(KFIELD_SCENE, Path::new(KFIELD_FILE), &set)?)?;
        let ws = built
            .calibration
            .as_ref()
            .ok_or_else(|| Error::Other("the K-field scene has no packing recipe to calibrate".into()))?
            .wave_speeds;
        for kind in [WaveKind::Dilatational, WaveKind::Shear, WaveKind::Rayleigh] {
            let calibrated = match (kind, held) {
                (WaveKind::Dilatational, true) => ws.c_d,
                (WaveKind::Dilatational, false) => ws.c_d_plane_stress,
                (WaveKind::Shear, _) => ws.c_s,
                (WaveKind::Rayleigh, true) => ws.c_r,
                (WaveKind::Rayleigh, false) => ws.c_r_plane_stress,
            };
            for &width in widths {
                let t = Instant::now();
                let wave = measure(built.world.clone(), kind, width, calibrated);
                progress(&format!(
                    "waves: {through} through, {}, {kind:?}, width {:.2} mm: {:.0} m/s ({:.3} of the calibrated {calibrated:.0}), {:.1} s",
                    if held { "held to its plane" } else { "free" },
                    width * 1e3,
                    wave.speed,
                    wave.speed / calibrated,
                    t.elapsed().as_secs_f64()
                ));
                rows.push(WaveRow {
                    through,
                    held,
                    shell: false,
                    wave,
                    calibrated,
                });
            }
        }
    }
    rows.extend(shell_wave_rows(widths, progress)?);
    Ok(rows)
}

/// c_R along the wall of the Rt = 0.08 crack sphere at 2 through: the shell cut in two along
/// its crack's meridian plane, a pulse at the equator on the cut (`measure_shell_edge`).
fn shell_wave_rows(widths: &[f64], progress: &dyn Fn(&str)) -> Result<Vec<WaveRow>> {
    let set: Vec<String> = vec![
        "platens=[]".into(),
        // Never run: the built world is only the lattice, cut along the crack's plane below
        // (a crack needs a stage that loads before it, here one that loads nothing).
        "stages=[Stretch(axis: Z, strain: 0.0), Crack(Steps(1))]".into(),
        "crack.initial_length=0.0".into(),
    ];
    let file = "scenes/sphere_rt080_crack.ron";
    let built = build_scene(&parse_scene(SPHERE_080, Path::new(file), &set)?)?;
    let calibrated = built
        .calibration
        .as_ref()
        .ok_or_else(|| Error::Other("the sphere scene has no packing recipe to calibrate".into()))?
        .wave_speeds
        .c_r_plane_stress;
    let mut world = built.world;
    let crack = world
        .crack
        .as_ref()
        .ok_or_else(|| Error::Other("the sphere scene has no crack".into()))?;
    let all = crack.path_length() + crack.release_length;
    let crate::dem::CrackPath::Meridian {
        center,
        axis,
        normal,
        radius,
    } = crack.path
    else {
        return Err(Error::Other("the sphere's crack does not run along a meridian".into()));
    };
    world.set_crack_length(all);
    // The equator point on the cut, 90° from the pole the crack starts at; stations towards it.
    let cut = ShellCut {
        centre: center,
        normal,
        source: normal.cross(axis).normalize(),
        towards: axis,
        radius,
    };
    let mut rows = Vec::new();
    for &width in widths {
        let t = Instant::now();
        let wave = measure_shell_edge(world.clone(), &cut, width, calibrated);
        progress(&format!(
            "waves: Rt = 0.08 shell wall, 2 through, Rayleigh along the cut, width {:.2} mm: {:.0} m/s ({:.3} of the calibrated {calibrated:.0}), {:.1} s",
            width * 1e3,
            wave.speed,
            wave.speed / calibrated,
            t.elapsed().as_secs_f64()
        ));
        rows.push(WaveRow {
            through: 2,
            held: false,
            shell: true,
            wave,
            calibrated,
        });
    }
    Ok(rows)
}

/// The Rayleigh speed of a medium with the measured c_d and c_s [m/s].
fn rayleigh_from(c_d: f64, c_s: f64) -> f64 {
    c_s * crate::material::rayleigh_ratio(c_s / c_d)
}

/// tab10 colours for the series (the release study has nine).
const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Header of the report's CSV files of series; each column's unit follows its last underscore.
pub const CSV_HEADER: &str = "series,elements,beams,release_length_m,release_exponent_1,c_R_m_s,thickness_ratio_1,speed_over_c_R_1,ratio_1,reference_1,difference_1,one_minus_v_over_c_R_1,ratio_whole_crack_1,D_over_U0_1,compressive_share_1,axial_compressive_share_1,G_ID_J_m2,G_I0_J_m2,window_start_m,window_end_m,crack_steps,crack_wall_time_s,energy_balance_error_1,series_wall_time_s";

fn csv_rows(series: &[SpeedSeries]) -> String {
    let opt = |x: Option<f64>| x.map_or(String::new(), |x| format!("{x:.6}"));
    let rows = series.iter().flat_map(|s| {
        s.points.iter().map(move |p| {
            vec![
                s.key.clone(),
                s.elements.to_string(),
                s.beams.to_string(),
                format!("{:.6e}", s.release_length),
                s.release_exponent.to_string(),
                format!("{:.3}", s.c_r),
                opt(s.thickness_ratio),
                p.speed_over_c_r.to_string(),
                format!("{:.6}", p.ratio),
                opt(p.reference),
                opt(p.reference.map(|r| p.ratio - r)),
                format!("{:.6}", p.one_minus),
                format!("{:.6}", p.ratio_whole_crack),
                format!("{:.6}", p.d_over_u0),
                format!("{:.6}", p.compressive_share),
                format!("{:.6}", p.axial_compressive_share),
                format!("{:.6e}", p.g_id),
                format!("{:.6e}", p.g_i0),
                format!("{:.6e}", p.window[0]),
                format!("{:.6e}", p.window[1]),
                p.crack_steps.to_string(),
                format!("{:.3}", p.wall_time_s),
                format!("{:.3e}", p.energy_balance_error),
                format!("{:.1}", s.wall_time_s()),
            ]
        })
    });
    crate::output::csv_text(&CSV_HEADER.split(',').collect::<Vec<_>>(), rows)
}

/// Header of `waves.csv`.
pub const WAVES_HEADER: &str = "body,through,held_to_plane,wave,pulse_width_m,speed_m_s,calibrated_m_s,speed_over_calibrated_1,arrival_1_s,arrival_2_s,arrival_3_s";

fn waves_csv(rows: &[WaveRow]) -> String {
    let lines = rows.iter().map(|r| {
        let a = &r.wave.arrivals;
        vec![
            if r.shell { "shell_rt080" } else { "plate" }.to_string(),
            r.through.to_string(),
            r.held.to_string(),
            format!("{:?}", r.wave.kind),
            format!("{:.3e}", r.wave.width),
            format!("{:.1}", r.wave.speed),
            format!("{:.1}", r.calibrated),
            format!("{:.4}", r.wave.speed / r.calibrated),
            format!("{:.6e}", a[0]),
            format!("{:.6e}", a[1]),
            format!("{:.6e}", a[2]),
        ]
    });
    crate::output::csv_text(&WAVES_HEADER.split(',').collect::<Vec<_>>(), lines)
}

/// The curves over crack length of every speed of the series: the speed, then the columns of
/// `fracture.csv`.
fn curve_rows(s: &SpeedSeries) -> String {
    let header: Vec<String> = std::iter::once("speed_over_c_R_1".to_string())
        .chain(FRACTURE_HEADER.split(',').map(String::from))
        .collect();
    let rows = s.points.iter().zip(&s.curves).flat_map(|(p, rows)| {
        rows.iter().map(move |r| {
            let mut f = vec![p.speed_over_c_r.to_string()];
            f.extend(r.fields());
            f
        })
    });
    crate::output::csv_text(&header, rows)
}

fn md_table(s: &SpeedSeries) -> String {
    let mut md = format!(
        "### {}\n\n{} elements, {} beams, Δ = {:.2} mm, p = {}, c_R = {:.0} m/s. Wall time {:.0} s: building and the stages before the crack {:.0} s, the one quasi-static growth (G_I0, {} equilibria, largest residual {:.1e}) {:.0} s, the crack runs the rest.{} Run by commit {}.\n\n",
        s.label,
        s.elements,
        s.beams,
        s.release_length * 1e3,
        s.release_exponent,
        s.c_r,
        s.wall_time_s(),
        s.preload_wall_time_s,
        s.static_equilibria,
        s.static_max_residual,
        s.static_wall_time_s,
        match (s.factor_bytes, s.peak_memory_bytes) {
            (Some(f), Some(m)) => format!(
                " The static solver's factor {:.2} GiB; {} {:.2} GiB.",
                f as f64 / 1073741824.0,
                if s.peak_memory_own {
                    "the series' peak memory"
                } else {
                    "the process's peak memory by then"
                },
                m as f64 / 1073741824.0
            ),
            _ => String::new(),
        },
        if s.git_commit.is_empty() {
            "unknown"
        } else {
            &s.git_commit
        }
    );
    let sphere = s.thickness_ratio.is_some();
    if sphere {
        md += "| v/c_R | G_ID/G_I0 (window) | ΔD/(−ΔΠ), whole crack | D/U_0 | D from compressed beams | of it axial | G_ID [J/m²] | G_I0 [J/m²] | window [mm] | crack steps | wall time [s] | ledger error |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    } else {
        md += "| v/c_R | G_ID/G_I0 | reference | difference | 1 − v/c_R | G_ID [J/m²] | G_I0 [J/m²] | window [mm] | crack steps | wall time [s] | ledger error |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    }
    for p in &s.points {
        let middle = if sphere {
            format!(
                "{:.3} | {:.4} | {:.3} | {:.3} |",
                p.ratio_whole_crack, p.d_over_u0, p.compressive_share, p.axial_compressive_share
            )
        } else {
            format!(
                "{} | {} | {:.2} |",
                p.reference.map_or("–".into(), |r| format!("{r:.3}")),
                p.reference.map_or("–".into(), |r| format!("{:+.3}", p.ratio - r)),
                p.one_minus
            )
        };
        md += &format!(
            "| {} | {:.3} | {middle} {:.2} | {:.2} | {:.2}–{:.2} | {} | {:.1} | {:.1e} |\n",
            p.speed_over_c_r,
            p.ratio,
            p.g_id,
            p.g_i0,
            p.window[0] * 1e3,
            p.window[1] * 1e3,
            p.crack_steps,
            p.wall_time_s,
            p.energy_balance_error
        );
    }
    md + "\n"
}

fn waves_md(rows: &[WaveRow]) -> String {
    let mut md = String::from(
        "| through | body | wave | pulse width [mm] | measured [m/s] | calibrated [m/s] | measured / calibrated |\n|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        md += &format!(
            "| {} | {} | {:?} | {:.2} | {:.0} | {:.0} | {:.3} |\n",
            r.through,
            if r.shell {
                "Rt = 0.08 sphere's wall, cut along its crack's meridian"
            } else if r.held {
                "plate held to its plane"
            } else {
                "plate free out of plane"
            },
            r.wave.kind,
            r.wave.width * 1e3,
            r.wave.speed,
            r.calibrated,
            r.wave.speed / r.calibrated
        );
    }
    // The Rayleigh speed a crack face inside the lattice would have: from the measured c_d
    // and c_s (the free edge of a packing is a softer layer than a released crack path).
    md += "\nc_R inferred from the measured c_d and c_s (the Rayleigh equation), per case and pulse width:\n\n| through | plate | pulse width [mm] | c_R from c_d, c_s [m/s] | over the calibrated |\n|---|---|---|---|---|\n";
    for r in rows
        .iter()
        .filter(|r| !r.shell && r.wave.kind == WaveKind::Dilatational)
    {
        let same = |k: WaveKind| {
            rows.iter().find(|q| {
                !q.shell
                    && q.through == r.through
                    && q.held == r.held
                    && q.wave.kind == k
                    && q.wave.width == r.wave.width
            })
        };
        if let (Some(s), Some(rl)) = (same(WaveKind::Shear), same(WaveKind::Rayleigh)) {
            let c = rayleigh_from(r.wave.speed, s.wave.speed);
            md += &format!(
                "| {} | {} | {:.2} | {c:.0} | {:.3} |\n",
                r.through,
                if r.held { "held" } else { "free" },
                r.wave.width * 1e3,
                c / rl.calibrated
            );
        }
    }
    md + "\n"
}

/// The ratio against v/c_R of `series`, with Freund's g(v) (ν of the first series, plane
/// strain) and 1 − v/c_R, or each series' reference table; the legend where the curves are
/// not.
fn plot(path: &Path, title: &str, series: &[SpeedSeries], freund: bool, legend_upper_right: bool) -> Result<()> {
    let mut lines = vec![Series {
        name: "1 − v/c_R",
        points: vec![(0.0, 1.0), (1.0, 0.0)],
        style: Style::Line,
        colour: RGBColor(160, 160, 160),
    }];
    if freund && let Some(s) = series.first() {
        lines.push(Series {
            name: "Freund's exact g(v) (plane strain)",
            points: (0..=98)
                .map(|k| 0.01 * k as f64)
                .map(|v| (v, freund_g(v, s.poisson)))
                .collect(),
            style: Style::Line,
            colour: RGBColor(0, 0, 0),
        });
    }
    let table_names: Vec<String> = series.iter().map(|s| format!("{}: continuum", s.label)).collect();
    for ((s, c), tn) in series.iter().zip(COLOURS.iter().cycle()).zip(&table_names) {
        lines.push(Series {
            name: &s.label,
            points: s.points.iter().map(|p| (p.speed_over_c_r, p.ratio)).collect(),
            style: Style::LineMarkers,
            colour: *c,
        });
        if !freund && s.points.iter().any(|p| p.reference.is_some()) {
            lines.push(Series {
                name: tn,
                points: s
                    .points
                    .iter()
                    .filter_map(|p| p.reference.map(|r| (p.speed_over_c_r, r)))
                    .collect(),
                style: Style::Markers,
                colour: *c,
            });
        }
    }
    plot_png(
        path,
        &Frame {
            title,
            x_label: "v / c_R",
            y_label: "G_ID / G_I0",
            x: (0.0, 1.0),
            y: (0.0, 1.1),
            legend_upper_right,
        },
        &lines,
    )
}

/// The spheres' ratio against v/c_R: per thickness ratio, the finest resolution's curve and
/// the band the resolutions span (its edges, lighter), and the series without face contact
/// as markers.
fn plot_spheres(path: &Path, all: &[SpeedSeries]) -> Result<()> {
    let (without, spheres): (Vec<SpeedSeries>, Vec<SpeedSeries>) =
        all.iter().cloned().partition(|s| s.key.ends_with(WITHOUT_CONTACT));
    let mut lines = Vec::new();
    let mut names = Vec::new();
    let groups: Vec<(&str, &str, RGBColor, RGBColor)> = vec![
        ("sphere_rt080_", "Rt = 0.08", COLOURS[0], RGBColor(150, 190, 225)),
        ("sphere_rt043_", "Rt = 0.043", COLOURS[1], RGBColor(250, 195, 140)),
    ];
    for (prefix, name, _, _) in &groups {
        let mine: Vec<&SpeedSeries> = spheres.iter().filter(|s| s.key.starts_with(prefix)).collect();
        if let Some(finest) = mine.iter().max_by_key(|s| s.elements) {
            names.push(format!("{name}: {}", finest.label.split(", ").nth(1).unwrap_or("")));
            names.push(format!("{name}: band of {} resolutions", mine.len()));
        } else {
            names.push(String::new());
            names.push(String::new());
        }
    }
    for (k, (prefix, _, strong, light)) in groups.iter().enumerate() {
        let mine: Vec<&SpeedSeries> = spheres.iter().filter(|s| s.key.starts_with(prefix)).collect();
        let Some(finest) = mine.iter().max_by_key(|s| s.elements) else {
            continue;
        };
        lines.push(Series {
            name: &names[2 * k],
            points: finest.points.iter().map(|p| (p.speed_over_c_r, p.ratio)).collect(),
            style: Style::LineMarkers,
            colour: *strong,
        });
        if mine.len() > 1 {
            let edge = |pick: fn(f64, f64) -> f64| -> Vec<(f64, f64)> {
                finest
                    .points
                    .iter()
                    .map(|p| {
                        let at = mine
                            .iter()
                            .filter_map(|s| s.points.iter().find(|q| q.speed_over_c_r == p.speed_over_c_r))
                            .map(|q| q.ratio);
                        (p.speed_over_c_r, at.fold(p.ratio, pick))
                    })
                    .collect()
            };
            lines.push(Series {
                name: &names[2 * k + 1],
                points: edge(f64::min),
                style: Style::Line,
                colour: *light,
            });
            lines.push(Series {
                name: "",
                points: edge(f64::max),
                style: Style::Line,
                colour: *light,
            });
        }
    }
    for s in &without {
        let colour = if s.key.starts_with("sphere_rt080_") {
            COLOURS[0]
        } else {
            COLOURS[1]
        };
        lines.push(Series {
            name: &s.label,
            points: s.points.iter().map(|p| (p.speed_over_c_r, p.ratio)).collect(),
            style: Style::OpenMarkers,
            colour,
        });
    }
    plot_png(
        path,
        &Frame {
            title: "Hollow spheres: dynamic correction ratio",
            x_label: "v / c_R",
            y_label: "G_ID / G_I0",
            x: (0.0, 1.0),
            y: (0.0, 1.1),
            legend_upper_right: true,
        },
        &lines,
    )
}

/// For each K-field resolution, the ratio against g(v) at the speed in units of the
/// lattice's own c_R (inferred from its measured c_d and c_s, long pulse, held to its plane),
/// beside the difference against g at the calibrated unit.
fn kfield_measured_md(kfield: &[SpeedSeries], waves: &[WaveRow]) -> String {
    let mut md = String::new();
    for s in kfield.iter().filter(|s| !s.key.ends_with("_slow")) {
        let Some(n) = s
            .key
            .trim_start_matches("kfield_")
            .split('_')
            .next()
            .and_then(|x| x.parse::<u32>().ok())
        else {
            continue;
        };
        let long = |k: WaveKind| {
            waves
                .iter()
                .filter(|r| !r.shell && r.through == n && r.held && r.wave.kind == k)
                .max_by(|a, b| a.wave.width.total_cmp(&b.wave.width))
        };
        let (Some(d), Some(sh), Some(r)) = (
            long(WaveKind::Dilatational),
            long(WaveKind::Shear),
            long(WaveKind::Rayleigh),
        ) else {
            continue;
        };
        let c_own = rayleigh_from(d.wave.speed, sh.wave.speed);
        if md.is_empty() {
            md += "The K-field ratios against g at the speed in the lattice's own c_R (from its measured c_d and c_s, pulse 4Δ): v/c_R,own = (v/c_R) · c_R/c_R,own.\n\n| resolution | c_R,own / c_R | v/c_R | v/c_R,own | difference against g(v/c_R) | against g(v/c_R,own) |\n|---|---|---|---|---|---|\n";
        }
        for p in &s.points {
            let own = p.speed_over_c_r * r.calibrated / c_own;
            let g_own = if own < 1.0 { freund_g(own, s.poisson) } else { 0.0 };
            md += &format!(
                "| {} | {:.3} | {} | {:.3} | {} | {:+.3} |\n",
                s.label,
                c_own / r.calibrated,
                p.speed_over_c_r,
                own,
                p.reference.map_or("–".into(), |g| format!("{:+.3}", p.ratio - g)),
                p.ratio - g_own
            );
        }
    }
    if md.is_empty() { md } else { md + "\n" }
}

/// |error| against wall time per resolution: the K-field plate's largest |ratio − g(v)| over
/// 0.2–0.7 c_R, and each sphere's largest |ratio − ratio at the finest resolution| over its
/// speeds.
/// A case of the speed-against-error study: its name and, per resolution, (series wall time
/// [s], largest error [-], the series' label).
type ErrorCase = (String, Vec<(f64, f64, String)>);

fn speed_error(series: &[SpeedSeries]) -> Vec<ErrorCase> {
    let mut out = Vec::new();
    let kfield: Vec<(f64, f64, String)> = series
        .iter()
        .filter(|s| s.key.starts_with("kfield_") && s.key.ends_with("_through"))
        .filter_map(|s| s.largest_error(0.2, 0.7).map(|e| (s.wall_time_s(), e, s.label.clone())))
        .collect();
    if !kfield.is_empty() {
        out.push(("K-field plate: largest |ratio − g(v)|, 0.2–0.7 c_R".to_string(), kfield));
    }
    for rt in ["rt080", "rt043"] {
        let mine: Vec<&SpeedSeries> = series
            .iter()
            .filter(|s| s.key.starts_with(&format!("sphere_{rt}_")) && !s.key.ends_with(WITHOUT_CONTACT))
            .collect();
        let Some(finest) = mine.iter().max_by_key(|s| s.elements) else {
            continue;
        };
        let rows: Vec<(f64, f64, String)> = mine
            .iter()
            .filter(|s| s.key != finest.key)
            .map(|s| {
                let e = s
                    .points
                    .iter()
                    .zip(&finest.points)
                    .map(|(a, b)| (a.ratio - b.ratio).abs())
                    .fold(0.0, f64::max);
                (s.wall_time_s(), e, s.label.clone())
            })
            .collect();
        if !rows.is_empty() {
            out.push((
                format!(
                    "{}: largest |ratio − {}|",
                    finest.label.split(',').next().unwrap_or(rt),
                    finest.label
                ),
                rows,
            ));
        }
    }
    out
}

fn plot_speed_error(path: &Path, data: &[ErrorCase]) -> Result<()> {
    let lines: Vec<Series> = data
        .iter()
        .zip(COLOURS.iter().cycle())
        .map(|((name, pts), c)| Series {
            name,
            points: pts
                .iter()
                .map(|p| (p.0.max(1.0).log10(), p.1.max(1e-4).log10()))
                .collect(),
            style: Style::LineMarkers,
            colour: *c,
        })
        .collect();
    plot_png(
        path,
        &Frame {
            title: "Speed against error of the ratio, per resolution",
            x_label: "log10 wall time [s]",
            y_label: "log10 |error|",
            x: (0.0, 5.0),
            y: (-3.0, 0.0),
            legend_upper_right: true,
        },
        &lines,
    )
}

/// What `report_fracture` measured.
#[derive(Clone, Debug, Default)]
pub struct FractureReport {
    /// the K-field series
    pub kfield: Vec<SpeedSeries>,
    /// the release-law study
    pub release: Vec<SpeedSeries>,
    /// the strip plate series
    pub strip: Vec<SpeedSeries>,
    /// the sphere series
    pub spheres: Vec<SpeedSeries>,
    /// the lattice's wave speeds
    pub waves: Vec<WaveRow>,
}

/// Runs the fracture report and writes `fracture.md`, `fracture_plate.csv/png` (the K-field
/// plate), `fracture_release.png`, `fracture_strip.png`, `fracture_sphere.csv/png`,
/// `fracture_speed_error.png`, `waves.csv` and `curves_<series>.csv` into `dir`, rewritten
/// after each series so that a long report shows what it has. `quick` runs the K-field plate
/// at 2 through and two speeds, and the lattice's wave speeds at 2 through.
pub fn report_fracture(
    dir: &Path,
    quick: bool,
    only: &[String],
    resume: bool,
    progress: &dyn Fn(&str),
) -> Result<FractureReport> {
    check_only(only)?;
    let keys = series_keys();
    let chosen = |key: &str| {
        only.is_empty()
            || only.iter().any(|o| {
                if keys.contains(o) {
                    key == o
                } else {
                    key.contains(o.as_str())
                }
            })
    };
    std::fs::create_dir_all(dir).map_err(Error::write(dir))?;
    let t = Instant::now();
    let mut done = FractureReport::default();
    #[derive(Clone, Copy, PartialEq)]
    enum Part {
        KField,
        Release,
        Strip,
        Sphere,
    }
    // The most telling first (a long report keeps what it finished): the K-field plate, then
    // the wave speeds, the strip plate, the spheres at 2 through, the release study, the
    // spheres at 3 through.
    let (coarse, fine): (Vec<SeriesPlan>, Vec<SeriesPlan>) = sphere_plans(quick)
        .into_iter()
        .partition(|p| p.key.ends_with("_2_through"));
    let plans: Vec<(Part, SeriesPlan)> = kfield_plans(quick)
        .into_iter()
        .map(|p| (Part::KField, p))
        .chain(strip_plans(quick).into_iter().map(|p| (Part::Strip, p)))
        .chain(coarse.into_iter().map(|p| (Part::Sphere, p)))
        .chain(release_plans(quick).into_iter().map(|p| (Part::Release, p)))
        .chain(fine.into_iter().map(|p| (Part::Sphere, p)))
        .filter(|(_, p)| chosen(&p.key))
        .collect();
    let all = plans.len();
    let waves = chosen(WAVES);
    for (n, (part, p)) in plans.into_iter().enumerate() {
        if waves && part != Part::KField && done.waves.is_empty() {
            done.waves = wave_rows(quick, progress)?;
            write_report(dir, quick, &done, t.elapsed().as_secs_f64(), true)?;
        }
        let s = match load_series(dir, &p).filter(|_| resume) {
            Some(s) => {
                progress(&format!(
                    "series {}/{all}: {}: taken from {} (run by commit {})",
                    n + 1,
                    p.label,
                    saved_path(dir, &p.key).display(),
                    s.git_commit
                ));
                s
            }
            None => {
                progress(&format!("series {}/{all}: {}", n + 1, p.label));
                let s = speed_series(&p, progress)?;
                save_series(dir, &p, &s)?;
                s
            }
        };
        match part {
            Part::KField => done.kfield.push(s),
            Part::Release => done.release.push(s),
            Part::Strip => done.strip.push(s),
            Part::Sphere => done.spheres.push(s),
        }
        write_report(dir, quick, &done, t.elapsed().as_secs_f64(), n + 1 < all)?;
    }
    if waves && done.waves.is_empty() {
        done.waves = wave_rows(quick, progress)?;
        write_report(dir, quick, &done, t.elapsed().as_secs_f64(), false)?;
    }
    Ok(done)
}

/// Refuses an `--only` text that is no series key and in none.
pub fn check_only(only: &[String]) -> Result<()> {
    let keys = series_keys();
    match only.iter().find(|o| !keys.iter().any(|k| k.contains(o.as_str()))) {
        Some(o) => Err(Error::Input(format!(
            "--only {o}: no series key contains it (the keys: `report fracture --only list`)"
        ))),
        None => Ok(()),
    }
}

/// What `--only` calls the wave speeds.
const WAVES: &str = "waves";

/// Every series key of the full report, and `waves`.
pub fn series_keys() -> Vec<String> {
    kfield_plans(false)
        .into_iter()
        .chain(strip_plans(false))
        .chain(sphere_plans(false))
        .chain(release_plans(false))
        .map(|p| p.key)
        .chain([WAVES.to_string()])
        .collect()
}

/// Writes the report's files for what `r` holds; `partial`: more is still to come.
fn write_report(dir: &Path, quick: bool, r: &FractureReport, total: f64, partial: bool) -> Result<()> {
    let write = |name: &str, text: String| std::fs::write(dir.join(name), text).map_err(Error::write(dir.join(name)));
    let mut md = format!(
        "# Fracture report{}{}\n\nEach series runs its scene once up to the crack stage, then the crack stage from that state at every speed (undamped), and grows the same crack quasi-statically once for all speeds to get G_I0 on the same crack lengths. Total {total:.0} s on this machine.\n\n",
        if quick {
            " (quick mode: the K-field plate at 2 through and two speeds)"
        } else {
            ""
        },
        if partial { " (partial: still running)" } else { "" }
    );
    md += "## The lattice's own wave speeds\n\nPulses in a 60 × 40 mm plate of the K-field plate's recipe (material::lattice_waves): c_d and c_s from an explosion and a twist at its centre (rings at 4, 8, 12 mm), c_R along its free edge (10, 20, 30 mm); and c_R along the wall of the 2-through Rt = 0.08 crack sphere, cut in two along its crack's meridian plane, from a pulse at the equator on the cut (stations 10, 20, 30 mm along it). The crack-speed unit stays the calibrated c_R: it is the material's, the same at every resolution, and the lattice's own speeds tend to it as the resolution grows.\n\n";
    md += &waves_md(&r.waves);
    if !r.waves.is_empty() {
        write("waves.csv", waves_csv(&r.waves))?;
    }
    for s in r.kfield.iter().chain(&r.release).chain(&r.strip).chain(&r.spheres) {
        write(&format!("curves_{}.csv", s.key), curve_rows(s))?;
    }
    if !r.kfield.is_empty() {
        md += "## K-field plate (physics.md §8)\n\nThe tip at the centre of a square plate held to its plane (plane strain); a 1 mm frame held at Williams' field of K_I = 3e5 Pa·√m; the crack runs 3.5 mm at every speed, before the first reflection returns; G_ID/G_I0 over 1.5–3.5 mm ahead of the initial tip, G_I0 from the quasi-static growth with the frame moved to the field of the present tip before each increment. Reference: Freund's exact g(v).\n\n![G_ID/G_I0 against v/c_R, K-field plate](fracture_plate.png)\n\n";
        for s in &r.kfield {
            md += &md_table(s);
        }
        md += &kfield_measured_md(&r.kfield, &r.waves);
        let mut plate_series: Vec<SpeedSeries> = r.kfield.clone();
        plate_series.extend(r.release.iter().cloned());
        plate_series.extend(r.strip.iter().cloned());
        write("fracture_plate.csv", csv_rows(&plate_series))?;
        // One curve per resolution: the 0.1 c_R point of the larger plate joined to its series.
        let joined: Vec<SpeedSeries> = r
            .kfield
            .iter()
            .filter(|s| !s.key.ends_with("_slow"))
            .map(|s| {
                let mut s = s.clone();
                if let Some(slow) = r.kfield.iter().find(|q| q.key == format!("{}_slow", s.key)) {
                    let mut pts = slow.points.clone();
                    pts.extend(s.points);
                    s.points = pts;
                }
                s
            })
            .collect();
        plot(
            &dir.join("fracture_plate.png"),
            "K-field plate: dynamic correction ratio",
            &joined,
            true,
            true,
        )?;
    }
    if !r.release.is_empty() {
        md += "## Release law and G_I0's frame (K-field plate)\n\n![release-law study](fracture_release.png)\n\n";
        for s in &r.release {
            md += &md_table(s);
        }
        plot(
            &dir.join("fracture_release.png"),
            "K-field plate: release law and frame",
            &r.release,
            true,
            true,
        )?;
    }
    if !r.strip.is_empty() {
        md += "## Strip plate (physics.md §8)\n\nAn edge crack in a 30 × 40 mm plate held to its plane, stretched by 1e-3 in fixed grips, run 22 µs at every speed, window a_0 + 2Δ to the end: compared with the continuum ratio of the same set-up (plane-stress finite elements, physics.md), not with g(v).\n\n![strip plate against its continuum answer](fracture_strip.png)\n\n";
        for s in &r.strip {
            md += &md_table(s);
        }
        plot(
            &dir.join("fracture_strip.png"),
            "Strip plate against its continuum ratio",
            &r.strip,
            false,
            true,
        )?;
    }
    if !r.spheres.is_empty() {
        md += "## Hollow spheres\n\nSqueezed quasi-statically between frictionless platens, then cracked along a meridian from the top pole both ways; every speed runs until each front has grown by the same length (40 % of the way to the bottom pole on the thicker shell's mean radius). Three definitions of the ratio: over the window (a_0 + 2Δ to the end), ΔD/(−ΔΠ) over the whole crack (what a test's G_I0 = ∫F dδ over the crack area matches), and D/U_0 (crack energy over the strain energy at the crack start). The released faces keep a frictionless contact (a released path beam keeps its axial force while its elements are pressed closer than its rest length); the series marked *without face contact* let them pass through each other, as every sphere run did before the contact existed.\n\n![G_ID/G_I0 against v/c_R, spheres](fracture_sphere.png)\n\n";
        md += &shell_speed_md(&r.waves);
        for s in &r.spheres {
            md += &md_table(s);
        }
        md += &thickness_factor_md(&r.spheres);
        write("fracture_sphere.csv", csv_rows(&r.spheres))?;
        plot_spheres(&dir.join("fracture_sphere.png"), &r.spheres)?;
    }
    let mut all: Vec<SpeedSeries> = r.kfield.clone();
    all.extend(r.spheres.iter().cloned());
    let se = speed_error(&all);
    if !se.is_empty() {
        md += "## Speed against error\n\n![error against wall time](fracture_speed_error.png)\n\n| case | resolution | series wall time [s] | largest error |\n|---|---|---|---|\n";
        for (name, rows) in &se {
            for (wall, e, label) in rows {
                md += &format!("| {name} | {label} | {wall:.0} | {e:.3} |\n");
            }
        }
        md += "\n";
        plot_speed_error(&dir.join("fracture_speed_error.png"), &se)?;
    }
    write("fracture.md", md)
}

/// The spheres' speeds in the wall's own c_R, measured along the cut wall of the 2-through
/// Rt = 0.08 shell (both pulse widths).
fn shell_speed_md(waves: &[WaveRow]) -> String {
    let own: Vec<&WaveRow> = waves.iter().filter(|r| r.shell).collect();
    if own.is_empty() {
        return String::new();
    }
    let each: Vec<String> = own
        .iter()
        .map(|r| {
            format!(
                "{:.0} m/s with a {:.2} mm pulse ({:.3} of the calibrated {:.0} m/s: v/c_R,own = {:.2} v/c_R)",
                r.wave.speed,
                r.wave.width * 1e3,
                r.wave.speed / r.calibrated,
                r.calibrated,
                r.calibrated / r.wave.speed
            )
        })
        .collect();
    format!(
        "The crack-speed unit is the calibrated plane-stress c_R. Along the cut wall of the 2-through Rt = 0.08 shell, the lattice's own c_R is {} (waves above).\n\n",
        each.join(", and ")
    )
}

/// The thickness factor, Rt = 0.08 over Rt = 0.043, of each ratio definition at each speed
/// and resolution both spheres share.
fn thickness_factor_md(spheres: &[SpeedSeries]) -> String {
    let mut md = String::from(
        "Thickness factor (the Rt = 0.08 ratio over the Rt = 0.043 one):\n\n| resolution | v/c_R | window | whole crack | D/U_0 |\n|---|---|---|---|---|\n",
    );
    let mut any = false;
    for thick in spheres.iter().filter(|s| s.key.starts_with("sphere_rt080_")) {
        let res = thick.key.trim_start_matches("sphere_rt080_");
        let Some(thin) = spheres.iter().find(|s| s.key == format!("sphere_rt043_{res}")) else {
            continue;
        };
        for (a, b) in thick.points.iter().zip(&thin.points) {
            any = true;
            md += &format!(
                "| {res} | {} | {:.2} | {:.2} | {:.2} |\n",
                a.speed_over_c_r,
                a.ratio / b.ratio,
                a.ratio_whole_crack / b.ratio_whole_crack,
                a.d_over_u0 / b.d_over_u0
            );
        }
    }
    if any { md + "\n" } else { String::new() }
}
