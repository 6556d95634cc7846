//! A beam lattice oscillating, built and stepped with the core library only (no window, no
//! scene file): the shortest tour of the API.
//!
//! Run with `cargo run --release --no-default-features --example oscillating_lattice`.

use glam::DVec3;
use shellcrack::dem::{BeamMaterial, BeamSet, ElementSet, Motion, World};
use shellcrack::geometry::{LatticeKind, neighbour_pairs, regular_lattice};
use shellcrack::math::sphere_volume;

fn main() {
    // 10 × 3 × 3 touching spheres of 1 mm on a simple cubic lattice.
    let a = regular_lattice(
        LatticeKind::SimpleCubic,
        DVec3::ZERO,
        DVec3::new(10e-3, 3e-3, 3e-3),
        1e-3,
    );
    // Density 2150 kg/m³ spread over the domain volume (physics.md §2).
    let scale = a.domain_volume / a.radii.iter().map(|r| sphere_volume(*r)).sum::<f64>();
    let mut elements = ElementSet::from_spheres(&a.centres, &a.radii, 2150.0 * scale);
    // Beams between touching neighbours: E_μ = 4.5 GPa, ν_μ = 0.3, r_μ = 0.6.
    let material = BeamMaterial {
        young: 4.5e9,
        poisson: 0.3,
        radius_ratio: 0.6,
    };
    let pairs = neighbour_pairs(&a.centres, &a.radii, 0.05).expect("no coincident elements");
    let beams = BeamSet::from_pairs(&elements, &pairs, &material);
    // Clamp the x = 0 face, and give the free end an upward kick.
    for k in 0..elements.len() {
        let x = elements.position[k].x;
        if x < 1e-3 {
            elements.motion[k] = Motion::Fixed;
        } else if x > 9e-3 {
            elements.velocity[k] = DVec3::new(0.0, 0.0, 0.05);
        }
    }
    let mut world = World::new(elements, beams, 0.3);
    println!(
        "{} elements, {} beams, dt = {:.3e} s (critical {:.3e} s)",
        world.elements.len(),
        world.beams.len(),
        world.params.dt,
        world.params.dt_critical
    );
    let tip = world.elements.len() - 1;
    let e0 = world.energies().balance();
    println!(
        "{:>10} {:>14} {:>14} {:>14} {:>12}",
        "t [s]", "tip z [m]", "kinetic [J]", "strain [J]", "balance err"
    );
    for _ in 0..10 {
        world.run(2000);
        let e = world.energies();
        println!(
            "{:>10.3e} {:>14.6e} {:>14.6e} {:>14.6e} {:>12.2e}",
            world.time,
            world.elements.displacement(tip).z,
            e.kinetic(),
            e.strain(),
            (e.balance() - e0) / e0
        );
    }
}
