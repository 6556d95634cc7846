//! The wall calibration's tests (physics.md §6): a square plate as many elements thick as a
//! scene's wall, stretched in its plane and bent, so that a thin wall's beams are set by the
//! wall's own membrane and bending stiffness rather than by the bulk lattice's.
//!
//! The plate: `cells` mean diameters square, `through` elements thick (thickness h =
//! through × 2R̄), packed with the scene's recipe, its faces and lateral edges free, grips one
//! mean radius deep at x = 0 and x = L holding only x (sliding grips).
//!
//! - **Tension**: every element stretched by ε = 1e-4 along x, the grips held; E = σ_xx/ε_xx
//!   with σ_xx the far grip's reaction over L h, and ν = −ε_yy/ε_xx, each strain the mean
//!   one between two strips of elements a mean diameter wide at a quarter and three quarters
//!   of the width (`secant_strain`: a weak section of a thin random lattice weighs as much as
//!   it does in the wall, not more).
//! - **Bending**: the grips turned by ∓θ about y (u_x = ±θ (z − h/2) at x = 0 and L), the rest
//!   free; the moment M = Σ R_x (z − h/2) of the far grip's reactions, the curvature κ the
//!   change of the sections' rotation ∂u_x/∂z (a least-squares slope in each strip) between
//!   the same two strips. A plate with free edges under a pure moment bends anticlastically and carries
//!   M = (E h³/12) κ L whatever its ν (linear Kirchhoff theory: M_y = 0); the test reports the
//!   bending ratio M / (κ L E h³/12) with the same plate's E.
//!
//! A lattice a few elements thick is softer in its plane than the bulk (its surface elements
//! have fewer neighbours: 0.72 of the bulk E at 2 through on the crack scenes' recipe), while
//! it bends nearly as a continuum of its own in-plane E (a bending ratio of 1.05–1.08 at 2
//! through, hardly changing with r_μ). The wall calibration therefore matches the plate's
//! in-plane E and ν, as the bulk calibration does the cube's, and reports the bending ratio
//! as the check that the wall then also bends right.

use super::calibration::{
    Calibrated, Recipe, SAMPLE_RADIUS, Specimen, Table, Tension, WALL_CELLS, WALL_SEEDS, cache_dir, pull, read_cache,
    sample_world, slope, tabulate_with, write_cache,
};
use crate::dem::{Motion, StaticSettings, StaticSolve, World};
use crate::geometry::largest_piece;
use glam::DVec3;

/// One wall test (tension and bending) of a square plate `cells` mean diameters wide and
/// `through` elements thick, packed with `recipe` (seed `seed`) at radius ratio `r_mu`.
pub fn wall_test(recipe: &Recipe, r_mu: f64, through: f64, cells: f64, seed: u64) -> Tension {
    let r = SAMPLE_RADIUS;
    let (side, thickness) = (cells * 2.0 * r, through * 2.0 * r);
    let (centres, radii, pairs) = recipe.sample(DVec3::new(side, side, thickness), seed);
    // A plate two elements thick can hold a few elements joined to each other but not to the
    // rest: such a piece has no equilibrium of its own, so the tests keep the body only.
    let (centres, radii, pairs) = largest_piece(&centres, &radii, &pairs);
    let mat = recipe.test_beams(r_mu);
    let plate = Plate {
        side,
        thickness,
        grip: r,
    };
    let world = sample_world(&centres, &radii, &pairs, &mat, StaticSettings::default());
    let mut t = wall_tension_on(world.clone(), &plate, mat.young);
    let (d, _) = wall_bending_on(world, &plate);
    let young = t.young_ratio * mat.young;
    t.bending_ratio = Some(d / (young * thickness.powi(3) / 12.0));
    t
}

/// The wall's response at radius ratio `r_mu`: a one-row table of `seeds` wall tests of
/// plates `through` elements thick and `cells` mean diameters wide; `progress` gets (tests
/// done, tests in all).
pub fn wall_row(
    recipe: &Recipe,
    through: f64,
    r_mu: f64,
    cells: f64,
    seeds: u64,
    progress: &dyn Fn(usize, usize),
) -> Table {
    tabulate_with(
        recipe,
        Specimen::Wall { through },
        &[r_mu],
        cells,
        seeds,
        &|rm, s| wall_test(recipe, rm, through, cells, s),
        progress,
    )
}

/// The wall's response at radius ratio `r_mu`: a one-row table of `WALL_SEEDS` plates
/// `through` elements thick and `WALL_CELLS` mean diameters wide, from the cache or
/// measured (and cached). Returns the table and whether it came from the cache.
pub fn cached_wall_row(
    recipe: &Recipe,
    through: f64,
    r_mu: f64,
    progress: &dyn Fn(usize, usize),
) -> std::io::Result<(Table, bool)> {
    let specimen = Specimen::Wall { through };
    let file = cache_dir().join(format!(
        "{}{}-r{r_mu:.4}-c{WALL_CELLS}-s{WALL_SEEDS}.json",
        recipe.key(),
        specimen.key()
    ));
    if let Some(t) = read_cache(&file, recipe, specimen)
        && t.rows.len() == 1
        && (t.rows[0].radius_ratio - r_mu).abs() < 1e-4
        && t.rows[0].bending_ratio.is_some()
    {
        return Ok((t, true));
    }
    let t = wall_row(recipe, through, r_mu, WALL_CELLS, WALL_SEEDS, progress);
    write_cache(&file, &t)?;
    Ok((t, false))
}

/// The wall calibration from the bulk one: the bulk's r_μ (its ν target met on cubes), and
/// E_μ scaled so that the wall, measured at that r_μ (`wall`, a one-row table), has the
/// target E. The wall's ν and bending ratio are what its plates gave.
pub fn calibrate_wall(bulk: &Calibrated, wall: &Table) -> Calibrated {
    let row = &wall.rows[0];
    Calibrated {
        beam_young: bulk.young / row.young_ratio,
        radius_ratio: row.radius_ratio,
        young: bulk.young,
        poisson: row.poisson,
        poisson_reached: bulk.poisson_reached,
        bending_ratio: row.bending_ratio,
    }
}

/// The plate of a wall test [m]: `[0, side]² × [0, thickness]`, grips `grip` deep at x = 0 and
/// x = side.
#[derive(Clone, Copy, Debug)]
pub struct Plate {
    /// width along x and y [m]
    pub side: f64,
    /// thickness along z [m]
    pub thickness: f64,
    /// grip depth [m]
    pub grip: f64,
}

impl Plate {
    /// The two strips across which a strain is taken along `axis` (0: x, 1: y): elements
    /// within a mean diameter (two grip depths) of a quarter and of three quarters of the
    /// width, and, along the other in-plane axis, in the middle half (for strips across x)
    /// or more than 3 mean diameters from the free edges (for strips across y).
    fn strips(&self, axis: usize, x: DVec3) -> Option<usize> {
        let (along, across) = if axis == 0 { (x.x, x.y) } else { (x.y, x.x) };
        let inside = if axis == 0 {
            (6.0 * self.grip..=self.side - 6.0 * self.grip).contains(&across)
        } else {
            (0.25 * self.side..=0.75 * self.side).contains(&across)
        };
        let near = |c: f64| (along - c * self.side).abs() <= 2.0 * self.grip;
        match (inside, near(0.25), near(0.75)) {
            (true, true, _) => Some(0),
            (true, _, true) => Some(1),
            _ => None,
        }
    }

    /// The elements of each of the two strips across `axis`.
    fn strip_members(&self, w: &World, axis: usize) -> [Vec<usize>; 2] {
        let mut s = [Vec::new(), Vec::new()];
        for k in 0..w.elements.len() {
            if let Some(i) = self.strips(axis, w.elements.reference[k]) {
                s[i].push(k);
            }
        }
        s
    }
}

/// The mean strain along `axis` between two strips of elements: the difference of their mean
/// displacements over that of their mean positions [-]. Unlike a least-squares slope through
/// the elements between them, it weighs every section between the strips alike, as a wall in
/// series does (a weak section of a thin random lattice would dominate a fit centred on it).
pub fn secant_strain(w: &World, strips: &[Vec<usize>; 2], axis: usize) -> f64 {
    let e = &w.elements;
    let mean = |s: &[usize], f: &dyn Fn(usize) -> f64| s.iter().map(|&k| f(k)).sum::<f64>() / s.len() as f64;
    let u = |k: usize| e.position[k][axis] - e.reference[k][axis];
    let x = |k: usize| e.reference[k][axis];
    (mean(&strips[1], &u) - mean(&strips[0], &u)) / (mean(&strips[1], &x) - mean(&strips[0], &x))
}

/// The in-plane tension of `plate` (module docs); E is returned over `beam_young` [Pa].
pub fn wall_tension_on(mut w: World, plate: &Plate, beam_young: f64) -> Tension {
    let (side, r) = (plate.side, plate.grip);
    let (solve, far) = pull(&mut w, 0, side, r, 1e-4);
    let exx = secant_strain(&w, &plate.strip_members(&w, 0), 0);
    let eyy = secant_strain(&w, &plate.strip_members(&w, 1), 1);
    let e = &w.elements;
    Tension {
        young_ratio: far / (side * plate.thickness) / exx / beam_young,
        poisson: -eyy / exx,
        steps: solve.counts.evaluations as u64,
        residual: solve.residual,
        elements: e.len(),
        bending_ratio: None,
    }
}

/// The pure bending of `plate` (module docs): returns its bending stiffness M / (κ L) [N·m]
/// and the solve.
pub fn wall_bending_on(mut w: World, plate: &Plate) -> (f64, StaticSolve) {
    let (side, h, grip) = (plate.side, plate.thickness, plate.grip);
    let zc = 0.5 * h;
    // End rotation for a largest strain of about 1e-4: κ h/2 with κ = 2θ/L.
    let theta = 1e-4 * side / h;
    let e = &mut w.elements;
    for k in 0..e.len() {
        let x = e.reference[k];
        e.velocity[k] = DVec3::ZERO;
        let end = if x.x <= grip {
            Some(-1.0)
        } else if x.x >= side - grip {
            Some(1.0)
        } else {
            None
        };
        e.motion[k] = match end {
            Some(s) => {
                e.position[k].x = x.x + s * theta * (x.z - zc);
                Motion::Slide { axis: 0, velocity: 0.0 }
            }
            None => Motion::Free,
        };
    }
    w.refresh_motions();
    let solve = w.solve_static(1e-9, 100_000);
    let e = &w.elements;
    let moment: f64 = (0..e.len())
        .filter(|&k| e.reference[k].x >= side - grip)
        .map(|k| -e.force[k].x * (e.reference[k].z - zc))
        .sum();
    // The section's rotation ∂u_x/∂z in each strip, and its change between them.
    let strips = plate.strip_members(&w, 0);
    let turn = |s: &[usize]| {
        let z: Vec<f64> = s.iter().map(|&k| e.reference[k].z).collect();
        let u: Vec<f64> = s.iter().map(|&k| e.position[k].x - e.reference[k].x).collect();
        let x = s.iter().map(|&k| e.reference[k].x).sum::<f64>() / s.len() as f64;
        (x, slope(&z, &u))
    };
    let ((x0, t0), (x1, t1)) = (turn(&strips[0]), turn(&strips[1]));
    let kappa = (t1 - t0) / (x1 - x0);
    ((moment / (kappa * side)).abs(), solve)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::BeamMaterial;

    /// A simple cubic lattice of touching spheres of radius R, beams along the axes only:
    /// 8 × 8 cells in the plane, `layers` through the thickness.
    fn cubic_plate(layers: usize) -> (World, Plate, BeamMaterial) {
        let r = 1e-3;
        let a = crate::geometry::regular_lattice(
            crate::geometry::LatticeKind::SimpleCubic,
            DVec3::splat(0.5 * r),
            DVec3::new(16.0 * r, 16.0 * r, 2.0 * layers as f64 * r),
            2.0 * r,
        );
        assert_eq!(a.centres.len(), 8 * 8 * layers);
        let pairs = crate::geometry::neighbour_pairs(&a.centres, &a.radii, 0.05).unwrap();
        let mat = BeamMaterial {
            young: 1e9,
            poisson: 0.3,
            radius_ratio: 0.5,
        };
        let plate = Plate {
            side: 16.0 * r,
            thickness: 2.0 * layers as f64 * r,
            grip: r,
        };
        let w = sample_world(&a.centres, &a.radii, &pairs, &mat, StaticSettings::default());
        (w, plate, mat)
    }

    #[test]
    fn the_wall_calibration_scales_the_beams_for_the_wall() {
        use crate::material::calibration::TableRow;
        // Bulk: E_μ = 45 GPa at r_μ = 0.4 for E = 4.5 GPa (E/E_μ = 0.1). The wall at r_μ = 0.4
        // has E/E_μ = 0.0625: E_μ = 4.5e9 / 0.0625 = 72 GPa, same r_μ, the wall's ν and bending.
        let bulk = Calibrated {
            beam_young: 4.5e10,
            radius_ratio: 0.4,
            young: 4.5e9,
            poisson: 0.25,
            poisson_reached: true,
            bending_ratio: None,
        };
        let wall = Table {
            recipe: Recipe {
                dispersion: 0.2,
                solid_fraction: 0.6,
                delaunay: true,
                gap: 0.2,
                beam_poisson: 0.3,
            },
            specimen: Specimen::Wall { through: 2.0 },
            cells: 60.0,
            seeds: 8,
            rows: vec![TableRow {
                radius_ratio: 0.4,
                young_ratio: 0.0625,
                young_ratio_sd: 0.005,
                poisson: 0.23,
                poisson_sd: 0.03,
                bending_ratio: Some(1.07),
                bending_ratio_sd: Some(0.02),
            }],
        };
        let c = calibrate_wall(&bulk, &wall);
        assert!((c.beam_young - 7.2e10).abs() < 1.0, "{}", c.beam_young);
        assert_eq!((c.radius_ratio, c.young, c.poisson), (0.4, 4.5e9, 0.23));
        assert_eq!(c.bending_ratio, Some(1.07));
        assert!(c.poisson_reached);
    }

    #[test]
    fn simple_cubic_wall_by_hand() {
        // Pulled in its plane, the axial beams along x alone carry the load: E = E_μ π r_b² /
        // (2R)² over the cross-section 16R × 4R, and ν = 0 in the plane.
        let (w, plate, mat) = cubic_plate(2);
        let t = wall_tension_on(w, &plate, mat.young);
        crate::material::calibration::assert_simple_cubic_moduli(&t);
    }

    #[test]
    fn simple_cubic_wall_bends_as_its_layers_and_beams_say() {
        // Two layers at z = ±R about the mid-plane, 8 rows of x beams each (axial stiffness
        // k = E_μ A / 2R). Curvature κ strains them by ±κR: each carries E_μ A κ R at lever R,
        // 16 across the width 16R, so the layers give D = E_μ A R per unit width. Each beam's
        // own bending (the elements turn with the slope: E_μ I κ per beam) adds E_μ I / R.
        // The beams through the thickness are not sheared in pure bending. A = π r_b²,
        // I = π r_b⁴/4, r_b = R/2.
        let (w, plate, mat) = cubic_plate(2);
        let (d, solve) = wall_bending_on(w, &plate);
        assert!(solve.residual < 1e-6, "residual {}", solve.residual);
        let r = 1e-3;
        let rb = 0.5 * r;
        let (area, inertia) = (std::f64::consts::PI * rb * rb, std::f64::consts::PI * rb.powi(4) / 4.0);
        let expect = mat.young * area * r + mat.young * inertia / r;
        assert!((d - expect).abs() < 2e-2 * expect, "D {d} vs {expect}");
    }
}
