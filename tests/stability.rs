//! Contract (physics.md §9): the solver survives the hard cases. A single beam stays bounded
//! at 0.99 × its exact critical step and grows at 1.01 × in its stiffest mode; an element with
//! no beams moves ballistically; NaN and explosions are detected at the step they happen, the
//! run stops with a message naming the step, the element and the quantity, and the last good
//! state is kept; a lattice spun through many turns stays unstrained.

use glam::{DQuat, DVec3};
use shellcrack::dem::timestep::single_beam_top_mode;
use shellcrack::dem::{BeamMaterial, BeamSet, ElementSet, Status, World};

/// Two equal elements along x and one beam of radius ratio `ratio`.
fn one_beam(ratio: f64) -> World {
    let r = 0.5e-3;
    let m = 2150.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    let mut e = ElementSet::default();
    e.push(DVec3::ZERO, r, m);
    e.push(DVec3::new(2.0 * r, 0.0, 0.0), r, m);
    let mut b = BeamSet::default();
    b.connect(
        &e,
        0,
        1,
        &BeamMaterial {
            young: 4.5e9,
            poisson: 0.3,
            radius_ratio: ratio,
        },
    );
    World::new(e, b, 0.5)
}

/// Largest amplitude, in units of the initial one, over `steps` steps at `factor × Δt_c`,
/// starting from the stiffest mode. The amplitude is the mass-weighted norm of the
/// displacements and rotations from rest, `√(Σ m|Δx|² + I|θ|²)`.
fn growth(ratio: f64, factor: f64, steps: u64) -> f64 {
    let mut w = one_beam(ratio);
    let e = &w.elements;
    let (m, inertia) = ([e.mass[0], e.mass[1]], [e.inertia[0], e.inertia[1]]);
    let (omega, shape) = single_beam_top_mode(&w.beams.stiffness[0], m, inertia);
    w.params.dt = factor * 2.0 / omega;
    let amp = 1e-9 / shape.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let v3 = |o: usize| DVec3::new(shape[o], shape[o + 1], shape[o + 2]) * amp;
    let x0 = [w.elements.position[0], w.elements.position[1]];
    // The beam lies along x, so its local frame is the world frame.
    for end in 0..2 {
        w.elements.position[end] += v3(6 * end);
        w.elements.orientation[end] = DQuat::from_scaled_axis(v3(6 * end + 3)) * w.elements.orientation[end];
    }
    w.compute_forces();
    let measure = |w: &World| {
        (0..2)
            .map(|k| {
                let e = &w.elements;
                m[k] * (e.position[k] - x0[k]).length_squared()
                    + inertia[k] * e.orientation[k].to_scaled_axis().length_squared()
            })
            .sum::<f64>()
            .sqrt()
    };
    let start = measure(&w);
    let mut worst: f64 = start;
    for _ in 0..steps {
        if !w.step_once() {
            return f64::INFINITY;
        }
        worst = worst.max(measure(&w));
    }
    worst / start
}

#[test]
fn single_beam_is_stable_just_below_its_critical_step() {
    // r_μ = 0.3: the axial mode is the stiffest; r_μ = 0.9: a rotational bending mode is.
    for ratio in [0.3, 0.9] {
        let g = growth(ratio, 0.99, 20_000);
        // Verlet at ωh = 1.98 keeps the amplitude within 1/√(1 − (ωh/2)²) ≈ 7.1 of the start.
        assert!(g < 10.0, "r_μ {ratio}: amplitude grew {g}× at 0.99 Δt_c");
    }
}

#[test]
fn single_beam_grows_just_above_its_critical_step() {
    for ratio in [0.3, 0.9] {
        let g = growth(ratio, 1.01, 200);
        // Growth factor per step |λ| ≈ 1.33 at ωh = 2.02.
        assert!(g > 1e6, "r_μ {ratio}: amplitude grew only {g}× at 1.01 Δt_c");
    }
}

#[test]
fn element_without_beams_flies_freely() {
    let mut w = one_beam(0.5);
    let id = w.elements.push(DVec3::new(0.0, 5e-3, 0.0), 0.5e-3, 1e-6).0 as usize;
    let mut w = World::new(w.elements.clone(), w.beams.clone(), 0.5);
    let v = DVec3::new(0.1, -0.2, 0.05);
    w.elements.velocity[id] = v;
    w.elements.angular_velocity[id] = DVec3::new(0.0, 0.0, 10.0);
    let x0 = w.elements.position[id];
    w.run(1000);
    assert_eq!(w.status(), &Status::Running);
    let expect = x0 + v * w.time;
    assert!((w.elements.position[id] - expect).length() < 1e-15);
    assert!(w.elements.force[id] == DVec3::ZERO && w.elements.angular_velocity[id].z == 10.0);
}

fn lattice() -> World {
    let text = r#"(version: 1,
        material: Beam(young: 4.5e9, poisson: 0.3, radius_ratio: 0.6, density: 2150.0),
        geometry: Lattice(kind: Fcc, size: (3e-3, 3e-3, 3e-3), spacing: 1e-3),
        initial: [Random(region: All, amplitude: 1e-3, seed: 2)],
        run: Steps(1))"#;
    let loaded = shellcrack::scene::parse_scene(text, std::path::Path::new("t.ron"), &[]).unwrap();
    shellcrack::scene::build_scene(&loaded).unwrap().world
}

#[test]
fn nan_is_detected_and_the_last_good_state_kept() {
    let mut w = lattice();
    w.run(100);
    let good = w.clone();
    // Poison element 17 between steps 100 and 101.
    w.elements.velocity[17].y = f64::NAN;
    w.run(50);
    let Status::BlownUp(b) = w.status().clone() else {
        panic!("NaN not detected")
    };
    // The poisoned velocity has already carried the position along: the most basic bad
    // quantity is named.
    assert_eq!((b.step, b.element, b.quantity), (101, 17, "position"));
    let msg = b.to_string();
    assert!(
        msg.contains("step 101") && msg.contains("element 17") && msg.contains("position") && msg.contains("NaN"),
        "{msg}"
    );
    // The kept state is a good one: the snapshot of step 64, every value finite.
    assert_eq!(w.step, b.restored_step);
    assert_eq!(b.restored_step, 64);
    assert!(
        w.elements
            .position
            .iter()
            .chain(&w.elements.velocity)
            .all(|v| v.is_finite())
    );
    assert!(good.step > w.step);
    // And it refuses to go on.
    assert!(!w.step_once());
}

#[test]
fn explosion_is_detected_within_a_step() {
    let mut w = lattice();
    w.run(10);
    // A velocity that crosses an element radius in one step.
    let r = w.elements.radius[5];
    w.elements.velocity[5] = DVec3::new(3.0 * r / w.params.dt, 0.0, 0.0);
    w.run(10);
    let Status::BlownUp(b) = w.status().clone() else {
        panic!("explosion not detected")
    };
    assert_eq!((b.step, b.element, b.quantity), (11, 5, "velocity"));
    assert!(b.to_string().contains("explosion"), "{b}");
}

#[test]
fn large_rigid_rotation_creates_no_strain() {
    let text = r#"(version: 1,
        material: Beam(young: 4.5e9, poisson: 0.3, radius_ratio: 0.6, density: 2150.0),
        geometry: Lattice(kind: SimpleCubic, size: (3e-3, 3e-3, 3e-3), spacing: 1e-3),
        initial: [Spin(region: All, center: (1.5e-3, 1.5e-3, 1.5e-3), omega: (0.0, 3000.0, 4000.0))],
        run: Steps(1))"#;
    let loaded = shellcrack::scene::parse_scene(text, std::path::Path::new("t.ron"), &[]).unwrap();
    let mut w = shellcrack::scene::build_scene(&loaded).unwrap().world;
    let e0 = w.energies();
    // Five full turns at 5000 rad/s.
    let steps = (5.0 * 2.0 * std::f64::consts::PI / 5000.0 / w.params.dt) as u64;
    w.run(steps);
    let e = w.energies();
    assert_eq!(w.status(), &Status::Running);
    // Only the centrifugal stretch (ρ ω² r² / E ~ 1e-6) strains the lattice.
    assert!(
        e.strain() < 1e-4 * e0.kinetic(),
        "strain {} vs kinetic {}",
        e.strain(),
        e0.kinetic()
    );
    assert!((e.balance() - e0.balance()).abs() < 1e-6 * e0.kinetic());
}
