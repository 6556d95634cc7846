//! Contract (issue 12): the assembled tangent stiffness is the derivative of the force field
//! (entry by entry against central differences, release factors, crack-face contacts and
//! platen contacts included); the direct static solver reaches the equilibria of the matrix-free Newton–CG one
//! (a cantilever against 3EIδ/L³, a spring pressed by a platen, a plate under a central load,
//! one growth increment of a cracked plate, the calibration's tension test); its
//! regularisation does not change G_I0; and a body nothing holds is refused with a message.

mod common;

use common::CRACKED_PLATE;
use glam::{DQuat, DVec3};
use shellcrack::dem::statics::tangent::{Pattern, Tangent};
use shellcrack::dem::{BeamMaterial, BeamSet, ElementSet, Motion, Platen, StaticSettings, StaticSolver, World};
use shellcrack::runner::{HeadlessOptions, run_headless};
use shellcrack::scene::{build_scene, parse_scene};
use std::path::Path;

/// The beams of the hand-checked cases (cantilever, spring on a platen).
const BEAMS: BeamMaterial = BeamMaterial {
    young: 1e9,
    poisson: 0.3,
    radius_ratio: 0.5,
};

fn solver(s: StaticSolver) -> StaticSettings {
    StaticSettings {
        solver: s,
        ..Default::default()
    }
}

/// The loads on every element as one vector: (force, torque) per element.
fn loads(w: &mut World) -> Vec<f64> {
    w.compute_forces();
    let e = &w.elements;
    (0..e.len())
        .flat_map(|k| e.force[k].to_array().into_iter().chain(e.torque[k].to_array()))
        .collect()
}

#[test]
fn the_tangent_is_the_derivative_of_the_force_field() {
    // A jittered lattice of about 400 elements, deformed by random displacements and
    // rotations, some beams half released, a platen pressing a corner.
    let mut w = shellcrack::studies::bench::throughput::bench_world(400);
    let n = w.elements.len();
    let mut state = 1u64;
    let mut rnd = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    for k in 0..n {
        w.elements.position[k] += 2e-6 * DVec3::new(rnd(), rnd(), rnd());
        w.elements.orientation[k] =
            DQuat::from_scaled_axis(3e-3 * DVec3::new(rnd(), rnd(), rnd())) * w.elements.orientation[k];
    }
    for k in (0..w.beams.len()).step_by(7) {
        w.beams.factor[k] = 0.5;
    }
    // Released path beams that keep a face contact, fully and a quarter released; about half
    // of them pressed together by the jitter.
    let mut pressed = 0;
    for k in (3..w.beams.len()).step_by(5) {
        w.beams.contact[k] = true;
        w.beams.factor[k] = if k % 2 == 0 { 0.0 } else { 0.75 };
        let (i, j) = (w.beams.i[k] as usize, w.beams.j[k] as usize);
        pressed += ((w.elements.position[j] - w.elements.position[i]).length() < w.beams.stiffness[k].l0) as usize;
    }
    assert!(pressed > 20, "{pressed} face contacts pressed");
    let corner = w
        .elements
        .position
        .iter()
        .fold(DVec3::splat(f64::INFINITY), |a, x| a.min(*x));
    w.set_platens(vec![Platen {
        origin: DVec3::new(0.0, 0.0, corner.z + 0.3e-3),
        normal: DVec3::Z,
        velocity: DVec3::ZERO,
        stiffness: 1e6,
        start: DVec3::ZERO,
    }]);
    let p = Pattern::new(&w.beams, vec![0x3f; n]);
    let t = Tangent::assemble(&w.elements, &w.beams, &w.platens, w.time, &p);
    let l = 1e-3; // the lattice spacing: rotations and translations compared in one unit
    let base = w.clone();
    let mut checked = 0;
    for el in (0..n).step_by(23) {
        for c in 0..6 {
            let dof = 6 * el + c;
            let mut e = vec![0.0; p.dofs];
            e[dof] = 1.0;
            let column = t.apply(&p, &e);
            let h = if c < 3 { 1e-9 } else { 1e-9 / l };
            let moved = |sign: f64| {
                let mut m = base.clone();
                if c < 3 {
                    m.elements.position[el][c] += sign * h;
                } else {
                    let mut axis = DVec3::ZERO;
                    axis[c - 3] = sign * h;
                    m.elements.orientation[el] = DQuat::from_scaled_axis(axis) * m.elements.orientation[el];
                }
                loads(&mut m)
            };
            let (plus, minus) = (moved(1.0), moved(-1.0));
            let unit = |row: usize| if row % 6 < 3 { 1.0 } else { 1.0 / l };
            let col_unit = if c < 3 { 1.0 } else { 1.0 / l };
            let scale = column
                .iter()
                .enumerate()
                .map(|(r, x)| (x / unit(r) / col_unit).abs())
                .fold(0.0, f64::max);
            assert!(scale > 0.0, "column {dof} is empty");
            for r in 0..p.dofs {
                let fd = -(plus[r] - minus[r]) / (2.0 * h);
                let err = (column[r] - fd).abs() / unit(r) / col_unit;
                assert!(
                    err < 1e-6 * scale,
                    "K[{r}][{dof}]: assembled {} against {fd} (column scale {scale:.3e})",
                    column[r]
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 90, "{checked} columns");
}

/// A cantilever of 11 elements along x, clamped at x = 0, its tip pushed down by δ and held
/// there (free to turn).
fn cantilever(s: StaticSolver) -> (World, f64) {
    let mut e = ElementSet::default();
    for k in 0..11 {
        e.push(DVec3::new(k as f64 * 1e-3, 0.0, 0.0), 0.5e-3, 1e-6);
    }
    e.motion[0] = Motion::Fixed;
    let pairs: Vec<(usize, usize)> = (0..10).map(|k| (k, k + 1)).collect();
    let b = BeamSet::from_pairs(&e, &pairs, &BEAMS);
    let mut w = World::new(e, b, 0.3);
    w.params.statics = solver(s);
    let delta = 1e-5;
    w.elements.position[10].z -= delta;
    w.elements.motion[10] = Motion::Slide { axis: 2, velocity: 0.0 };
    w.refresh_motions();
    let solve = w.solve_static(1e-9, 5000);
    assert!(solve.converged, "{s:?}: {solve:?}");
    let expected = 3.0 * w.beams.stiffness[0].ei() * delta / 1e-6;
    (w, expected)
}

#[test]
fn both_solvers_give_the_cantilever_of_beam_theory() {
    let (d, expected) = cantilever(StaticSolver::Direct);
    let (m, _) = cantilever(StaticSolver::NewtonCg);
    let (fd, fm) = (d.elements.force[10].z, m.elements.force[10].z);
    assert!(
        (fd - expected).abs() < 1e-4 * expected,
        "direct: {fd} against 3EIδ/L³ = {expected}"
    );
    assert!((fd - fm).abs() < 1e-8 * expected, "direct {fd} against Newton-CG {fm}");
}

#[test]
fn both_solvers_give_the_spring_on_a_platen() {
    // Element 1 on an axial beam above the held element 0, pressed by a platen overlapping it
    // by o: k_a u = k_p (o − u).
    for s in [StaticSolver::Direct, StaticSolver::NewtonCg] {
        let mut e = ElementSet::default();
        e.push(DVec3::ZERO, 0.5e-3, 1e-6);
        e.push(DVec3::new(0.0, 0.0, 1e-3), 0.5e-3, 1e-6);
        e.motion[0] = Motion::Fixed;
        let b = BeamSet::from_pairs(&e, &[(0, 1)], &BEAMS);
        let mut w = World::new(e, b, 0.3);
        w.params.statics = solver(s);
        let (o, kp) = (1e-7, 2e5);
        let origin = DVec3::new(0.0, 0.0, 1.5e-3 - o);
        w.set_platens(vec![Platen {
            origin,
            normal: DVec3::NEG_Z,
            velocity: DVec3::ZERO,
            stiffness: kp,
            start: origin,
        }]);
        let solve = w.solve_static(1e-10, 200);
        assert!(solve.converged, "{s:?}: {solve:?}");
        let ka = w.beams.stiffness[0].k_axial;
        let u = 1e-3 - w.elements.position[1].z;
        assert!((u - kp * o / (ka + kp)).abs() < 1e-6 * u, "{s:?}: u = {u}");
    }
}

/// Builds a scene from its text with overrides.
fn scene(text: &str, set: &[&str]) -> shellcrack::scene::Built {
    let overrides: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    build_scene(&parse_scene(text, Path::new("statics.ron"), &overrides).unwrap()).unwrap()
}

#[test]
fn both_solvers_give_the_same_plate_under_a_central_load() {
    // A square plate 10 × 10 × 1 mm, 2 elements through, clamped outside a 9 mm square; its
    // central elements pushed down by 1 µm and held (a punch). Same reaction and shape.
    let text = r#"(version: 1,
        material: Beam(young: 18.8e9, poisson: 0.3, radius_ratio: 0.6, density: 2150.0),
        geometry: Packing(domain: Plate(size: (10e-3, 10e-3), thickness: 1e-3), element: ThroughThickness(2.0), seed: 2),
        groups: [(region: Not(Box(min: (0.5e-3, 0.5e-3, -1.0), max: (9.5e-3, 9.5e-3, 1.0))), motion: Fixed),
                 (region: Cylinder(axis: Z, center: (5e-3, 5e-3, 0.0), radius: 0.6e-3), motion: Fixed)],
        run: Steps(1))"#;
    let mut results = Vec::new();
    for s in [StaticSolver::Direct, StaticSolver::NewtonCg] {
        let mut w = scene(text, &[]).world;
        w.params.statics = solver(s);
        let punch: Vec<usize> = (0..w.elements.len())
            .filter(|&k| {
                let x = w.elements.position[k];
                (x.x - 5e-3).hypot(x.y - 5e-3) <= 0.6e-3
            })
            .collect();
        assert!(!punch.is_empty());
        for &k in &punch {
            w.elements.position[k].z -= 1e-6;
        }
        let solve = w.solve_static(1e-9, 100_000);
        assert!(solve.converged, "{s:?}: {solve:?}");
        let reaction: f64 = punch.iter().map(|&k| w.elements.force[k].z).sum();
        results.push((reaction, w.elements.position.clone()));
    }
    let (rd, rm) = (results[0].0, results[1].0);
    assert!(
        rd > 0.0 && (rd - rm).abs() < 1e-6 * rd,
        "reaction: direct {rd} N, Newton-CG {rm} N"
    );
    let moved = results[0]
        .1
        .iter()
        .zip(&results[1].1)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f64::max);
    assert!(
        moved < 1e-6 * 1e-6,
        "largest difference in position {moved} m (of a 1 µm punch)"
    );
}

/// G_I0 of the cracked plate's growth from 4 to 5 mm [J/m²], from the state after its
/// stretch and equilibrium.
fn growth_g_i0(statics: StaticSettings) -> f64 {
    let b = scene(CRACKED_PLATE, &["crack.static_increments=0"]);
    let mut pre = b.clone();
    pre.program = shellcrack::dem::Program::new(b.program.actions[..2].to_vec(), None);
    pre.steps = 0;
    let mut start = run_headless(pre, &HeadlessOptions::default()).sim.world;
    start.params.statics = statics;
    start.solve_static(1e-9, 1_000_000);
    let g = shellcrack::fracture::quasi_static_growth(&start, &[4e-3, 5e-3], 1e-9, &Default::default(), &|_, _| {})
        .expect("no stop requested");
    assert!(g.iter().all(|p| p.residual <= 1e-9), "{g:?}");
    -(g[1].potential - g[0].potential) / (g[1].area - g[0].area)
}

#[test]
fn a_growth_increment_gives_the_same_g_i0_with_either_solver_and_any_regularisation() {
    let direct = growth_g_i0(StaticSettings::default());
    let cg = growth_g_i0(solver(StaticSolver::NewtonCg));
    let stiff = growth_g_i0(StaticSettings {
        regularisation: 1e-4,
        ..Default::default()
    });
    eprintln!(
        "G_I0 over 4-5 mm: direct {direct:.9e}, Newton-CG {cg:.9e}, direct with regularisation 1e-4 {stiff:.9e} J/m²"
    );
    assert!(direct > 0.0);
    assert!((direct - cg).abs() < 1e-6 * direct, "direct {direct}, Newton-CG {cg}");
    assert!(
        (direct - stiff).abs() < 1e-6 * direct,
        "regularisation 1e-6: {direct}, 1e-4: {stiff}"
    );
}

#[test]
fn the_tension_test_gives_the_same_moduli_with_either_solver() {
    let recipe = shellcrack::material::calibration::Recipe {
        dispersion: 0.2,
        solid_fraction: 0.6,
        delaunay: true,
        gap: 0.2,
        beam_poisson: 0.3,
    };
    for r_mu in [0.3, 0.6] {
        let t = |s| shellcrack::material::calibration::tension_test_with(&recipe, r_mu, 6.0, 4, solver(s));
        let (d, m) = (t(StaticSolver::Direct), t(StaticSolver::NewtonCg));
        assert!(
            (d.young_ratio - m.young_ratio).abs() < 1e-6 * d.young_ratio
                && (d.poisson - m.poisson).abs() < 1e-6 * d.poisson,
            "r_mu = {r_mu}: direct {d:?}, Newton-CG {m:?}"
        );
    }
}

#[test]
fn a_body_nothing_holds_is_refused() {
    // A free lattice: no held element, no platen.
    let mut w = shellcrack::studies::bench::throughput::bench_world(64);
    w.elements.position[0].x += 1e-6;
    let before = w.elements.position.clone();
    let s = w.solve_static(1e-6, 1000);
    let why = s.refused.expect("refused");
    assert!(why.contains("nothing holds the body"), "{why}");
    assert_eq!(w.elements.position, before, "a refused solve changes nothing");
    // A loose piece beside a held one: the held block's first element fixed, the beams
    // between the halves released.
    let mut w = shellcrack::studies::bench::throughput::bench_world(64);
    let xs: Vec<f64> = w.elements.position.iter().map(|x| x.x).collect();
    let mid =
        0.5 * (xs.iter().cloned().fold(f64::INFINITY, f64::min) + xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max));
    for k in 0..w.beams.len() {
        let (i, j) = (w.beams.i[k] as usize, w.beams.j[k] as usize);
        if (xs[i] < mid) != (xs[j] < mid) {
            w.beams.factor[k] = 0.0;
        }
    }
    let held = (0..xs.len()).find(|&k| xs[k] < mid).unwrap();
    w.elements.motion[held] = Motion::Fixed;
    w.refresh_motions();
    let why = w.solve_static(1e-6, 1000).refused.expect("refused");
    assert!(why.contains("a piece of") && why.contains("elements"), "{why}");
    // In a run, the Equilibrium stage of a scene that holds nothing stops it with the reason.
    let text = r#"(version: 1,
        material: Beam(young: 18.8e9, poisson: 0.3, radius_ratio: 0.6, density: 2150.0),
        geometry: Packing(domain: Box(size: (3e-3, 3e-3, 3e-3)), element: MeanRadius(0.4e-3), seed: 1),
        stages: [Stretch(axis: X, strain: 1e-4), Equilibrium(), Run(Steps(10))])"#;
    let o = run_headless(scene(text, &[]), &HeadlessOptions::default());
    assert_eq!(o.summary.status, "failed");
    assert!(
        o.summary
            .message
            .as_deref()
            .is_some_and(|m| m.contains("nothing holds the body")),
        "{:?}",
        o.summary.message
    );
    assert_eq!(o.summary.steps, 0, "the run stopped at the refused stage");
}
