//! Calibration of the beam micro-parameters (E_μ, r_μ) against target macroscopic E and ν by
//! virtual tension tests (physics.md §6).
//!
//! The test: a cube of side `cells` mean diameters, packed with the scene's recipe (dispersion,
//! solid fraction, lattice rule, seed), is stretched affinely by ε = 1e-4 along z; elements
//! within one mean radius of the z faces become frictionless grips (z held, x, y and rotations
//! free); the rest is brought to static equilibrium (`World::solve_static`, Newton–CG, residual
//! below 1e-9 of the beam forces). E = σ_zz/ε_zz with σ_zz the top grips' reaction over the
//! cross-section and ε_zz, ε_xx, ε_yy least-squares slopes of the displacement of the central
//! elements (beyond 2 mean radii from every face); ν = −(ε_xx + ε_yy)/(2 ε_zz).
//!
//! A wall only a few elements thick is not the bulk lattice: its surface elements have fewer
//! neighbours, and a plate two elements thick is about 0.8 as stiff in its plane as the box
//! says. A wall calibration (`calibrate_wall`, tests in `material::wall`) keeps the bulk's r_μ
//! and scales E_μ so that a plate as many elements thick as the scene's wall has the target
//! in-plane E; it reports the wall's ν and its bending stiffness against a continuum's.
//!
//! The lattice's E is proportional to E_μ and both E/E_μ and ν are independent of the element
//! size, so a recipe is calibrated once per specimen: ν(r_μ) and E/E_μ(r_μ) are tabulated over a range of
//! r_μ (averaged over seeds), r_μ is interpolated for the target ν (or the nearest reachable ν
//! is taken, and said), and E_μ is scaled for the target E.

use crate::dem::{BeamMaterial, BeamSet, ElementSet, Motion, StaticSettings, StaticSolve, World};
use crate::geometry::{BeamRule, Domain, PackingParams, beam_pairs, pack};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// What defines a lattice, apart from its element size and beam stiffness.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Recipe {
    /// radius dispersion [-]
    pub dispersion: f64,
    /// target solid fraction [-]
    pub solid_fraction: f64,
    /// Delaunay (true) or neighbour rule
    pub delaunay: bool,
    /// beam rule gap [-]
    pub gap: f64,
    /// beam Poisson ratio ν_μ [-]
    pub beam_poisson: f64,
}

impl Recipe {
    /// A stable file-name key for the cache.
    pub fn key(&self) -> String {
        format!(
            "d{:.4}-phi{:.4}-{}{:.4}-nu{:.4}",
            self.dispersion,
            self.solid_fraction,
            if self.delaunay { "delaunay" } else { "neighbour" },
            self.gap,
            self.beam_poisson
        )
    }

    /// A sample of the recipe filling the box `[0, size]` [m] at mean radius
    /// [`SAMPLE_RADIUS`], seed `seed`: its centres, radii and beam pairs.
    pub fn sample(&self, size: DVec3, seed: u64) -> (Vec<DVec3>, Vec<f64>, Vec<(usize, usize)>) {
        let domain = Domain::Box {
            lo: DVec3::ZERO,
            hi: size,
        };
        let params = PackingParams {
            dispersion: self.dispersion,
            seed,
            target_fraction: self.solid_fraction,
            ..PackingParams::new(SAMPLE_RADIUS)
        };
        let p = pack(&domain, &params, &|_| {});
        let pairs =
            beam_pairs(&p.centres, &p.radii, self.rule(), Some(&domain)).expect("packings have no coincident centres");
        (p.centres, p.radii, pairs)
    }

    /// The beams of a calibration test at radius ratio `r_mu`: E_μ = 1 GPa (the results are
    /// ratios to it) and the recipe's ν_μ.
    pub fn test_beams(&self, r_mu: f64) -> BeamMaterial {
        BeamMaterial {
            young: 1e9,
            poisson: self.beam_poisson,
            radius_ratio: r_mu,
        }
    }

    /// The beam rule of the recipe.
    pub fn rule(&self) -> BeamRule {
        if self.delaunay {
            BeamRule::Delaunay { gap: self.gap }
        } else {
            BeamRule::Neighbour { gap: self.gap }
        }
    }
}

/// The specimen a scene's `Calibrated` material asks for (the scene's word for [`Specimen`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum CalibrationSpecimen {
    /// cubes of the bulk lattice
    #[default]
    Bulk,
    /// also plates as many elements thick as the scene's wall (a Plate, Disc or HollowSphere
    /// domain): E_μ set for the wall's E
    Wall,
}

/// What the tension tests of a calibration stretch.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum Specimen {
    /// a cube: the bulk lattice, for bodies many elements thick
    #[default]
    Bulk,
    /// a square plate `through` elements thick (its thickness over a mean diameter),
    /// stretched in its plane and bent (`material::wall`): a wall that thin
    Wall {
        /// elements through the thickness [-]
        through: f64,
    },
}

impl Specimen {
    /// A stable file-name key for the cache (empty for the bulk).
    pub fn key(&self) -> String {
        match self {
            Specimen::Bulk => String::new(),
            Specimen::Wall { through } => format!("-wall{through:.3}"),
        }
    }
}

/// The result of one tension test.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tension {
    /// macroscopic Young's modulus over E_μ [-]
    pub young_ratio: f64,
    /// macroscopic Poisson ratio [-]
    pub poisson: f64,
    /// force evaluations of the static solve
    pub steps: u64,
    /// final residual [-]
    pub residual: f64,
    /// elements in the sample
    pub elements: usize,
    /// wall only: the plate's bending stiffness over E h³/12, E from its tension test [-]
    pub bending_ratio: Option<f64>,
}

/// Least-squares slope of `u` against `x`.
pub fn slope(x: &[f64], u: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, mu) = (x.iter().sum::<f64>() / n, u.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let sxu: f64 = x.iter().zip(u).map(|(a, b)| (a - mx) * (b - mu)).sum();
    sxu / sxx
}

/// One virtual tension test of a packed cube `cells` mean diameters wide, radius ratio `r_mu`.
pub fn tension_test(recipe: &Recipe, r_mu: f64, cells: f64, seed: u64) -> Tension {
    tension_test_with(recipe, r_mu, cells, seed, StaticSettings::default())
}

/// [`tension_test`] with the static solver set by `statics`.
pub fn tension_test_with(recipe: &Recipe, r_mu: f64, cells: f64, seed: u64, statics: StaticSettings) -> Tension {
    let side = cells * 2.0 * SAMPLE_RADIUS;
    let (centres, radii, pairs) = recipe.sample(DVec3::splat(side), seed);
    let mat = recipe.test_beams(r_mu);
    tension_on(&centres, &radii, &pairs, &mat, side, SAMPLE_RADIUS, statics)
}

/// The mean radius of the calibration samples [m]: any size, the results are size-independent.
pub const SAMPLE_RADIUS: f64 = 1e-3;

/// The tension test on given elements filling the cube `[0, side]³`, with grips one mean
/// radius `r` [m] deep, solved as `statics` says. Returns E over the beams' E_μ, and ν.
pub fn tension_on(
    centres: &[DVec3],
    radii: &[f64],
    pairs: &[(usize, usize)],
    mat: &BeamMaterial,
    side: f64,
    r: f64,
    statics: StaticSettings,
) -> Tension {
    let mut w = sample_world(centres, radii, pairs, mat, statics);
    let (solve, top) = pull(&mut w, 2, side, r, 1e-4);
    let e = &w.elements;
    let sigma = top / (side * side);
    let domain = Domain::Box {
        lo: DVec3::ZERO,
        hi: DVec3::splat(side),
    };
    let central: Vec<usize> = (0..e.len())
        .filter(|&k| domain.depth(e.reference[k]) > 2.0 * r)
        .collect();
    let axis_slope = |a: usize| {
        let x: Vec<f64> = central.iter().map(|&k| e.reference[k][a]).collect();
        let u: Vec<f64> = central.iter().map(|&k| e.position[k][a] - e.reference[k][a]).collect();
        slope(&x, &u)
    };
    let (exx, eyy, ezz) = (axis_slope(0), axis_slope(1), axis_slope(2));
    Tension {
        young_ratio: sigma / ezz / mat.young,
        poisson: -(exx + eyy) / (2.0 * ezz),
        steps: solve.counts.evaluations as u64,
        residual: solve.residual,
        elements: e.len(),
        bending_ratio: None,
    }
}

/// A world of the given elements and beams for a static test, at any density (the static
/// result does not depend on the masses).
pub fn sample_world(
    centres: &[DVec3],
    radii: &[f64],
    pairs: &[(usize, usize)],
    mat: &BeamMaterial,
    statics: StaticSettings,
) -> World {
    let elements = ElementSet::from_spheres(centres, radii, 1000.0);
    let beams = BeamSet::from_pairs(&elements, pairs, mat);
    let mut w = World::new(elements, beams, 0.3);
    w.params.statics = statics;
    w
}

/// A static tension along `axis` (0, 1, 2) of the lattice in `w`, whose elements span
/// `[0, length]` [m] along it: every element stretched by `strain` from 0, those within `grip`
/// [m] of either end held along the axis (sliding grips), the rest free and at rest. Returns
/// the solve and the far grip's reaction [N].
pub fn pull(w: &mut World, axis: usize, length: f64, grip: f64, strain: f64) -> (StaticSolve, f64) {
    let e = &mut w.elements;
    for k in 0..e.len() {
        let x = e.reference[k][axis];
        e.position[k][axis] = x * (1.0 + strain);
        e.velocity[k] = DVec3::ZERO;
        e.motion[k] = if x <= grip || x >= length - grip {
            Motion::Slide {
                axis: axis as u8,
                velocity: 0.0,
            }
        } else {
            Motion::Free
        };
    }
    w.refresh_motions();
    let solve = w.solve_static(1e-9, 100_000);
    let e = &w.elements;
    let far: f64 = (0..e.len())
        .filter(|&k| e.reference[k][axis] >= length - grip)
        .map(|k| -e.force[k][axis])
        .sum();
    (solve, far)
}

/// One row of a calibration table: the seed-averaged response at one r_μ.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TableRow {
    /// radius ratio [-]
    pub radius_ratio: f64,
    /// mean E/E_μ over seeds [-]
    pub young_ratio: f64,
    /// sample standard deviation of E/E_μ over seeds [-]
    pub young_ratio_sd: f64,
    /// mean ν over seeds [-]
    pub poisson: f64,
    /// sample standard deviation of ν over seeds [-]
    pub poisson_sd: f64,
    /// wall only: mean bending stiffness over E h³/12 (E the same plate's) over seeds [-]
    #[serde(default)]
    pub bending_ratio: Option<f64>,
    /// wall only: its sample standard deviation over seeds [-]
    #[serde(default)]
    pub bending_ratio_sd: Option<f64>,
}

/// A calibration table for one recipe.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Table {
    /// the recipe
    pub recipe: Recipe,
    /// what the tension tests stretched
    #[serde(default)]
    pub specimen: Specimen,
    /// sample size (the cube's side, the plate's width) in mean diameters
    pub cells: f64,
    /// seeds per radius ratio
    pub seeds: u64,
    /// rows by increasing r_μ
    pub rows: Vec<TableRow>,
}

/// Tabulates the bulk lattice's response over `ratios`, averaging `seeds` cubes `cells` mean
/// diameters wide each; `progress` gets (tests done, tests in all).
pub fn tabulate(recipe: &Recipe, ratios: &[f64], cells: f64, seeds: u64, progress: &dyn Fn(usize, usize)) -> Table {
    tabulate_with(
        recipe,
        Specimen::Bulk,
        ratios,
        cells,
        seeds,
        &|rm, s| tension_test(recipe, rm, cells, s),
        progress,
    )
}

/// Tabulates `test` (radius ratio, seed → result) of `specimen` over `ratios`, averaging
/// `seeds` samples `cells` mean diameters wide each; `progress` gets (tests done, tests in all).
pub fn tabulate_with(
    recipe: &Recipe,
    specimen: Specimen,
    ratios: &[f64],
    cells: f64,
    seeds: u64,
    test: &dyn Fn(f64, u64) -> Tension,
    progress: &dyn Fn(usize, usize),
) -> Table {
    let total = ratios.len() * seeds as usize;
    let mut done = 0;
    let rows = ratios
        .iter()
        .map(|&rm| {
            let tests: Vec<Tension> = (1..=seeds)
                .map(|s| {
                    let t = test(rm, s);
                    done += 1;
                    progress(done, total);
                    t
                })
                .collect();
            let (m_e, s_e) = mean_sd(&tests.iter().map(|t| t.young_ratio).collect::<Vec<_>>());
            let (m_n, s_n) = mean_sd(&tests.iter().map(|t| t.poisson).collect::<Vec<_>>());
            let bending: Option<Vec<f64>> = tests.iter().map(|t| t.bending_ratio).collect();
            let bending = bending.map(|b| mean_sd(&b));
            TableRow {
                radius_ratio: rm,
                young_ratio: m_e,
                young_ratio_sd: s_e,
                poisson: m_n,
                poisson_sd: s_n,
                bending_ratio: bending.map(|b| b.0),
                bending_ratio_sd: bending.map(|b| b.1),
            }
        })
        .collect();
    Table {
        recipe: recipe.clone(),
        specimen,
        cells,
        seeds,
        rows,
    }
}

/// Mean and sample standard deviation.
pub fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = if v.len() > 1 {
        v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (m, var.sqrt())
}

/// Beam parameters that give the target E and ν, and what the lattice then has.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Calibrated {
    /// beam Young's modulus E_μ [Pa]
    pub beam_young: f64,
    /// radius ratio r_μ [-]
    pub radius_ratio: f64,
    /// the lattice's E [Pa] (the target, by construction of E_μ)
    pub young: f64,
    /// the lattice's ν at r_μ [-] (the target when reachable)
    pub poisson: f64,
    /// false when the target ν lies outside the tabulated range
    pub poisson_reached: bool,
    /// wall only: the wall's bending stiffness over E h³/12 at r_μ (a continuum's is 1) [-]
    #[serde(default)]
    pub bending_ratio: Option<f64>,
}

/// Inverts a table: r_μ for ν by linear interpolation (ν is monotone in r_μ over the table,
/// or the nearest tabulated value is used), then E_μ = E / (E/E_μ)(r_μ) with E/E_μ
/// interpolated log–log.
pub fn invert(table: &Table, young: f64, poisson: f64) -> Calibrated {
    let rows = &table.rows;
    let mut best: Option<(f64, f64, f64)> = None; // (r_μ, E/E_μ, ν)
    for w in rows.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let (lo, hi) = (a.poisson.min(b.poisson), a.poisson.max(b.poisson));
        if (lo..=hi).contains(&poisson) && hi > lo {
            let t = (poisson - a.poisson) / (b.poisson - a.poisson);
            let rm = a.radius_ratio + t * (b.radius_ratio - a.radius_ratio);
            // E/E_μ grows like a power of r_μ (between r_μ² and r_μ⁴): interpolate it log–log.
            let s = (rm / a.radius_ratio).ln() / (b.radius_ratio / a.radius_ratio).ln();
            let er = (a.young_ratio.ln() + s * (b.young_ratio.ln() - a.young_ratio.ln())).exp();
            best = Some((rm, er, poisson));
            break;
        }
    }
    let reached = best.is_some();
    let (rm, er, nu) = best.unwrap_or_else(|| {
        let r = rows
            .iter()
            .min_by(|a, b| (a.poisson - poisson).abs().total_cmp(&(b.poisson - poisson).abs()))
            .expect("table has rows");
        (r.radius_ratio, r.young_ratio, r.poisson)
    });
    Calibrated {
        beam_young: young / er,
        radius_ratio: rm,
        young,
        poisson: nu,
        poisson_reached: reached,
        bending_ratio: None,
    }
}

/// Radius ratios of a default calibration table.
pub const DEFAULT_RATIOS: [f64; 7] = [0.1, 0.2, 0.3, 0.45, 0.6, 0.8, 1.0];
/// Sample size of a default calibration, in mean diameters.
pub const DEFAULT_CELLS: f64 = 10.0;
/// Plate width of a default wall calibration, in mean diameters.
pub const WALL_CELLS: f64 = 60.0;
/// Plates of a wall calibration: one two elements thick and 60 diameters wide varies by
/// about ±9 % in E and ±0.04 in ν between seeds (weak sections somewhere in it), so many
/// more than the cube's seeds, at one r_μ.
pub const WALL_SEEDS: u64 = 8;
/// Seeds per radius ratio of a default calibration.
pub const DEFAULT_SEEDS: u64 = 3;

/// The calibration cache folder: `$SHELLCRACK_CACHE`, else `$HOME/.cache/shellcrack/calibration`.
pub fn cache_dir() -> std::path::PathBuf {
    if let Some(d) = std::env::var_os("SHELLCRACK_CACHE") {
        return d.into();
    }
    let home = std::env::var_os("HOME")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(std::env::temp_dir);
    home.join(".cache/shellcrack/calibration")
}

/// The default table for `recipe` (the bulk: cubes), from the cache or tabulated (and
/// cached). Returns the table and whether it came from the cache.
pub fn cached_table(recipe: &Recipe, progress: &dyn Fn(usize, usize)) -> std::io::Result<(Table, bool)> {
    let file = cache_dir().join(format!("{}-c{}-s{}.json", recipe.key(), DEFAULT_CELLS, DEFAULT_SEEDS));
    if let Some(t) = read_cache(&file, recipe, Specimen::Bulk) {
        return Ok((t, true));
    }
    let t = tabulate(recipe, &DEFAULT_RATIOS, DEFAULT_CELLS, DEFAULT_SEEDS, progress);
    write_cache(&file, &t)?;
    Ok((t, false))
}

/// A cached table at `file` if it is one of `recipe` on `specimen`.
pub(crate) fn read_cache(file: &std::path::Path, recipe: &Recipe, specimen: Specimen) -> Option<Table> {
    let t: Table = serde_json::from_str(&std::fs::read_to_string(file).ok()?).ok()?;
    (t.recipe == *recipe && t.specimen == specimen).then_some(t)
}

/// Writes `t` to `file`, through a temporary file renamed into place, so that a reader never
/// sees half a table.
pub(crate) fn write_cache(file: &std::path::Path, t: &Table) -> std::io::Result<()> {
    let dir = file.parent().expect("a cache file has a folder");
    std::fs::create_dir_all(dir)?;
    let name = file.file_name().and_then(|n| n.to_str()).unwrap_or("table");
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    std::fs::write(&tmp, serde_json::to_string_pretty(t).expect("table serialises"))?;
    std::fs::rename(&tmp, file)
}

/// The moduli of a simple cubic lattice of touching spheres with axial beams of r_μ = 0.5
/// under uniaxial stress, by hand: E = E_μ π r_b² / (2R)² (the axial beams alone carry it)
/// and ν = 0, to the static solve's tolerance.
#[cfg(test)]
pub(crate) fn assert_simple_cubic_moduli(t: &Tension) {
    let expect = std::f64::consts::PI * 0.25 / 4.0;
    assert!(
        (t.young_ratio - expect).abs() < 2e-3 * expect,
        "E/E_μ {} vs {expect}",
        t.young_ratio
    );
    assert!(t.poisson.abs() < 1e-3, "ν {}", t.poisson);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_by_hand() {
        assert!((slope(&[0.0, 1.0, 2.0], &[1.0, 3.0, 5.0]) - 2.0).abs() < 1e-15);
        let (m, s) = mean_sd(&[1.0, 2.0, 3.0]);
        assert!((m - 2.0).abs() < 1e-15 && (s - 1.0).abs() < 1e-15);
    }

    #[test]
    fn simple_cubic_lattice_by_hand() {
        // Touching spheres of radius R on a simple cubic lattice, beams along the axes only:
        // under uniaxial stress the axial beams alone carry it, E = E_μ π r_b² / (2R)², and
        // the lateral ones feel nothing, ν = 0.
        let r = 1e-3;
        // Centres at R, 3R, …, 15R: each fills its 2R cell of the cube [0, 16R].
        let a = crate::geometry::regular_lattice(
            crate::geometry::LatticeKind::SimpleCubic,
            DVec3::splat(0.5 * r),
            DVec3::splat(16.0 * r),
            2.0 * r,
        );
        let pairs = crate::geometry::neighbour_pairs(&a.centres, &a.radii, 0.05).unwrap();
        let mat = BeamMaterial {
            young: 1e9,
            poisson: 0.3,
            radius_ratio: 0.5,
        };
        let t = tension_on(
            &a.centres,
            &a.radii,
            &pairs,
            &mat,
            16.0 * r,
            r,
            StaticSettings::default(),
        );
        assert_simple_cubic_moduli(&t);
    }

    #[test]
    fn lattice_modulus_is_linear_in_the_beam_modulus() {
        let rec = Recipe {
            dispersion: 0.2,
            solid_fraction: 0.6,
            delaunay: true,
            gap: 0.15,
            beam_poisson: 0.3,
        };
        let r = 1e-3;
        let side = 6.0 * 2.0 * r;
        let d = Domain::Box {
            lo: DVec3::ZERO,
            hi: DVec3::splat(side),
        };
        let p = pack(&d, &PackingParams::new(r), &|_| {});
        let pairs = beam_pairs(&p.centres, &p.radii, rec.rule(), Some(&d)).unwrap();
        let t1 = tension_on(
            &p.centres,
            &p.radii,
            &pairs,
            &BeamMaterial {
                young: 1e9,
                poisson: 0.3,
                radius_ratio: 0.6,
            },
            side,
            r,
            StaticSettings::default(),
        );
        let t3 = tension_on(
            &p.centres,
            &p.radii,
            &pairs,
            &BeamMaterial {
                young: 3e9,
                poisson: 0.3,
                radius_ratio: 0.6,
            },
            side,
            r,
            StaticSettings::default(),
        );
        // E/E_μ and ν are the same for both: E is proportional to E_μ (to the relaxation tolerance).
        assert!(
            (t1.young_ratio - t3.young_ratio).abs() < 2e-3 * t1.young_ratio,
            "{} vs {}",
            t1.young_ratio,
            t3.young_ratio
        );
        assert!((t1.poisson - t3.poisson).abs() < 2e-3);
    }

    #[test]
    fn inversion_interpolates_and_reports_unreachable_targets() {
        let row = |r: f64, e: f64, n: f64| TableRow {
            radius_ratio: r,
            young_ratio: e,
            young_ratio_sd: 0.0,
            poisson: n,
            poisson_sd: 0.0,
            bending_ratio: None,
            bending_ratio_sd: None,
        };
        let t = Table {
            recipe: Recipe {
                dispersion: 0.2,
                solid_fraction: 0.6,
                delaunay: true,
                gap: 0.15,
                beam_poisson: 0.3,
            },
            specimen: Specimen::Bulk,
            cells: 8.0,
            seeds: 1,
            rows: vec![row(0.2, 0.1, 0.3), row(0.6, 0.5, 0.2), row(1.0, 0.9, 0.1)],
        };
        let c = invert(&t, 4.5e9, 0.25);
        assert!((c.radius_ratio - 0.4).abs() < 1e-12 && c.poisson_reached);
        // log–log between (0.2, 0.1) and (0.6, 0.5) at 0.4: 0.1 · 5^(ln 2 / ln 3)
        let er = 0.1 * 5f64.powf(2f64.ln() / 3f64.ln());
        assert!((c.beam_young - 4.5e9 / er).abs() < 1e-3 * c.beam_young);
        let c = invert(&t, 4.5e9, 0.45);
        assert!(!c.poisson_reached && c.radius_ratio == 0.2 && c.poisson == 0.3);
    }
}
