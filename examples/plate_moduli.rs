//! The in-plane E and ν of the crack plate's own lattice, against the box calibration that
//! gives the crack scenes their c_R: a 15 × 20 mm piece of `scenes/plate_crack.ron`'s plate
//! (1 mm thick, N elements through it) pulled by 1e-4 along x between sliding grips, its
//! elements held to their plane or free; E from the far grip's force and the strain of the
//! central part, ν from the lateral strain there, and the plane-stress Rayleigh speed of both.
//!
//! `cargo run --release --no-default-features --example plate_moduli -- N [free]`
use shellcrack::dem::Motion;
use shellcrack::material::wave_speeds;
use shellcrack::scene::{build_scene, parse_scene};
use std::path::Path;

/// Least-squares slope of u against x.
fn slope(x: &[f64], u: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, mu) = (x.iter().sum::<f64>() / n, u.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let sxu: f64 = x.iter().zip(u).map(|(a, b)| (a - mx) * (b - mu)).sum();
    sxu / sxx
}

fn main() {
    let through: f64 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(2.0);
    let planar = std::env::args().nth(2).as_deref() != Some("free");
    let (lx, ly, h, strain, grip) = (15e-3, 20e-3, 1e-3, 1e-4, 0.6e-3);
    // The crack scene without grips and with its crack closed (it is needed for c_R).
    let overrides = [
        "groups=[]".to_string(),
        // Never run (a crack needs a stage that loads before it, here one that loads nothing).
        "stages=[Stretch(axis: Y, strain: 0.0), Crack(Steps(1))]".into(),
        "crack.initial_length=0.0".into(),
        format!("geometry.domain=Plate(size: ({lx}, {ly}), thickness: {h})"),
        "crack.path=Plane(start: (0.0, 10e-3, 0.0), normal: (0.0, 1.0, 0.0), direction: (1.0, 0.0, 0.0))".into(),
        format!("geometry.element=ThroughThickness({through})"),
    ];
    let built = build_scene(
        &parse_scene(
            include_str!("../scenes/plate_crack.ron"),
            Path::new("plate_crack.ron"),
            &overrides,
        )
        .unwrap(),
    )
    .unwrap();
    let box_material = built.calibration.clone().expect("a crack scene measures its lattice");
    let mut w = built.world;
    w.crack = None;
    w.beams.factor.iter_mut().for_each(|f| *f = 1.0);
    let e = &mut w.elements;
    for k in 0..e.len() {
        let x = e.reference[k].x;
        e.position[k].x = x * (1.0 + strain);
        e.motion[k] = if x <= grip || x >= lx - grip {
            Motion::Slide { axis: 0, velocity: 0.0 }
        } else if planar {
            Motion::Slide { axis: 2, velocity: 0.0 }
        } else {
            Motion::Free
        };
    }
    w.refresh_motions();
    let solve = w.solve_static(1e-9, 200_000);
    let e = &w.elements;
    let far: f64 = (0..e.len())
        .filter(|&k| e.reference[k].x >= lx - grip)
        .map(|k| -e.force[k].x)
        .sum();
    let centre: Vec<usize> = (0..e.len())
        .filter(|&k| (3e-3..lx - 3e-3).contains(&e.reference[k].x) && (3e-3..ly - 3e-3).contains(&e.reference[k].y))
        .collect();
    let fit = |a: usize| {
        slope(
            &centre.iter().map(|&k| e.reference[k][a]).collect::<Vec<_>>(),
            &centre
                .iter()
                .map(|&k| e.position[k][a] - e.reference[k][a])
                .collect::<Vec<_>>(),
        )
    };
    let (exx, eyy) = (fit(0), fit(1));
    let (young, nu) = (far / (ly * h) / exx, -eyy / exx);
    let (ey, nb) = (box_material.calibrated.young, box_material.calibrated.poisson);
    println!(
        "{through} through, {}: static solve residual {:.1e}",
        if planar {
            "held to its plane"
        } else {
            "free out of plane"
        },
        solve.residual
    );
    println!(
        "  E = {young:.4e} Pa ({:.3} of the box's {ey:.4e}), ν = {nu:.3} (box {nb:.3}), central strain {exx:.3e} of {strain:e}",
        young / ey
    );
    println!(
        "  plane-stress c_R: {:.0} m/s from these, {:.0} m/s from the box",
        wave_speeds(young, nu, 2150.0).c_r_plane_stress,
        box_material.wave_speeds.c_r_plane_stress
    );
}
