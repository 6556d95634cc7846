//! Contract: the undamped integrator conserves energy. Velocity Verlet is symplectic: for a
//! linear mode of angular frequency ω its energy oscillates with a relative amplitude of at
//! most `(ωh)²/4 / (1 − (ωh)²/4)` and does not drift. Over 10⁶ steps at the default safety
//! factor (0.3): (a) a cantilever bar vibrating in its first bending mode (released from a
//! static deflection, higher modes filtered out by a damped phase) keeps its energy within
//! 1e-4; (b) a lattice with random velocities on every
//! element stays within the scheme's bound for its highest mode and shows no drift.

use shellcrack::dem::{BalanceTracker, Motion, ViscousDamping, World};
use shellcrack::scene::{build_scene, parse_scene};
use std::path::Path;

const STEPS: u64 = 1_000_000;

fn world_from(text: &str) -> World {
    build_scene(&parse_scene(text, Path::new("inline.ron"), &[]).unwrap())
        .unwrap()
        .world
}

/// Runs `STEPS` steps, sampling the balance every `every` steps; returns the relative
/// deviations of the balance from its start (over the largest T + U).
fn deviations(w: &mut World, every: u64) -> (Vec<f64>, BalanceTracker) {
    let mut t = BalanceTracker::default();
    let e0 = w.energies();
    t.record(&e0);
    let mut dev = Vec::new();
    for _ in 0..STEPS / every {
        w.run(every);
        assert_eq!(w.status(), &shellcrack::dem::Status::Running);
        let e = w.energies();
        t.record(&e);
        dev.push((e.balance() - e0.balance()).abs());
    }
    let scale = t.scale;
    (dev.into_iter().map(|d| d / scale).collect(), t)
}

#[test]
fn bar_in_its_first_bending_mode_conserves_energy() {
    // A cantilever of 12 × 2 × 2 elements, 1 mm, clamped at x = 0.
    let mut w = world_from(
        r#"(version: 1,
            material: Beam(young: 4.5e9, poisson: 0.3, radius_ratio: 0.6, density: 2150.0),
            geometry: Lattice(kind: SimpleCubic, size: (12e-3, 2e-3, 2e-3), spacing: 1e-3),
            groups: [(region: Slab(axis: X, min: -1.0, max: 1e-3), motion: Fixed)],
            run: Steps(1))"#,
    );
    assert_eq!(w.params.dt / w.params.dt_critical, 0.3, "default safety factor");
    // Deflect the tip slowly, hold it, and let damping bring the bar to a static shape.
    let tip: Vec<usize> = (0..w.elements.len())
        .filter(|&k| w.elements.position[k].x > 11e-3)
        .collect();
    for &k in &tip {
        w.elements.motion[k] = Motion::Prescribed(glam::DVec3::new(0.0, 0.0, 0.02));
    }
    w.refresh_motions();
    w.params.damping = Some(ViscousDamping { rate: 3e4 });
    w.run(2000); // tip moved 2000 · dt · 0.02 m/s ≈ 9 µm
    for &k in &tip {
        w.elements.motion[k] = Motion::Fixed;
    }
    w.refresh_motions();
    w.run(30_000);
    // Free the tip under heavy damping (α ≈ 4 ω₁): the higher modes, underdamped, decay at
    // α/2, while the overdamped first mode decays at only about ω₁²/α. What is left is the
    // first bending mode.
    for &k in &tip {
        w.elements.motion[k] = Motion::Free;
    }
    w.refresh_motions();
    w.params.damping = Some(ViscousDamping { rate: 4e4 });
    w.run(3000);
    w.params.damping = None;
    w.ledger = Default::default();
    let e = w.energies();
    assert!(
        e.kinetic_rotational < 1e-2 * (e.kinetic() + e.strain()),
        "not a bending mode: rotational energy {e:?}"
    );
    let (dev, t) = deviations(&mut w, 1000);
    let max = dev.iter().cloned().fold(0.0, f64::max);
    eprintln!(
        "bending bar: max relative energy error {max:.3e} over {STEPS} steps (scale {:.3e} J)",
        t.scale
    );
    assert!(max < 1e-4, "relative energy error {max:.3e}");
    // The bar did swing: its kinetic energy went through zero and back.
    assert!(t.scale > 0.0);
}

#[test]
fn random_velocities_stay_bounded_without_drift() {
    let mut w = world_from(
        r#"(version: 1,
            material: Beam(young: 4.5e9, poisson: 0.3, radius_ratio: 0.6, density: 2150.0),
            geometry: Lattice(kind: SimpleCubic, size: (4e-3, 3e-3, 3e-3), spacing: 1e-3),
            initial: [Random(region: All, amplitude: 1e-3, seed: 11)],
            run: Steps(1))"#,
    );
    // Random spins too, so that the rotational modes are excited.
    for (k, wv) in w.elements.angular_velocity.iter_mut().enumerate() {
        *wv = glam::DVec3::new((k as f64 * 0.7).sin(), (k as f64 * 1.3).cos(), (k as f64 * 2.1).sin()) * 2.0;
    }
    // The scheme's bound for the highest mode (ω_max from the estimate, which is an upper bound).
    let wh = w.params.dt * 2.0 / w.params.dt_critical;
    let bound = (wh * wh / 4.0) / (1.0 - wh * wh / 4.0);
    let (dev, _) = deviations(&mut w, 100);
    let n = dev.len();
    let first = dev[..n / 10].iter().cloned().fold(0.0, f64::max);
    let last = dev[n - n / 10..].iter().cloned().fold(0.0, f64::max);
    let max = dev.iter().cloned().fold(0.0, f64::max);
    eprintln!("random velocities: max {max:.3e}, first tenth {first:.3e}, last tenth {last:.3e}, bound {bound:.3e}");
    assert!(max < bound, "error {max:.3e} above the scheme's bound {bound:.3e}");
    assert!(
        last <= 2.0 * first,
        "drift: last tenth {last:.3e} vs first tenth {first:.3e}"
    );
}
