//! Stiffness of a circular plate (radius 10 mm, thickness 0.5 mm, h/a = 0.05) under a central
//! load, against Kirchhoff: K = 16πD/a² clamped, × (1+ν)/(3+ν) simply supported, with E and ν
//! of the lattice from two tension tests on the same recipe. The central elements (within h/2
//! of the axis) are pushed down by 1 µm and held (z only); the plate starts from the
//! Kirchhoff shape and relaxes under damping; the stiffness is their reaction over 1 µm.
//! A first version of issue 4's validation 1 (no report yet).
//!
//! `cargo run --release --no-default-features --example plate_stiffness -- CLAMPED N`
//! with CLAMPED 1 (clamped rim) or 0 (simply supported: rim held in z only) and N elements
//! through the thickness.
use shellcrack::dem::Motion;
use shellcrack::material::calibration::{Recipe, tension_test};
use shellcrack::scene::{build_scene, parse_scene};
fn main() {
    let args: Vec<f64> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let (clamped, n_through) = (args.first().is_none_or(|&c| c > 0.5), args.get(1).copied().unwrap_or(2.0));
    let (a, h) = (10e-3, 0.5e-3);
    let text = format!(r#"(version: 1,
        material: Beam(young: 4.5e9, poisson: 0.3, radius_ratio: 0.6, density: 2150.0),
        geometry: Packing(domain: Disc(radius: {a}, thickness: {h}), element: ThroughThickness({n_through}), seed: 1),
        run: Steps(1))"#);
    let t0 = std::time::Instant::now();
    let mut w = build_scene(&parse_scene(&text, std::path::Path::new("x"), &[]).unwrap()).unwrap().world;
    let rbar = h / (2.0 * n_through);
    let w0 = 1e-6;
    let e = &mut w.elements;
    let shape = |r: f64| { let p = (r / a).max(1e-9); if clamped { 1.0 - p * p + 2.0 * p * p * p.ln() } else { 1.0 - p * p } };
    let mut centre = Vec::new();
    for k in 0..e.len() {
        let x = e.reference[k];
        let r = x.truncate().length();
        if r > a - rbar {
            e.motion[k] = if clamped { Motion::Fixed } else { Motion::Slide { axis: 2, velocity: 0.0 } };
            continue;
        }
        e.position[k].z += w0 * shape(r);
        if r < 0.5 * h { e.motion[k] = Motion::Slide { axis: 2, velocity: 0.0 }; centre.push(k); }
    }
    w.refresh_motions();
    w.compute_forces();
    // ω₁ of the plate: 10.2/a² √(D/ρh); critical damping ~ 2ω₁.
    let recipe = Recipe { dispersion: 0.2, solid_fraction: 0.6, delaunay: true, gap: 0.15, beam_poisson: 0.3 };
    let tests: Vec<_> = (1..=2).map(|s| tension_test(&recipe, 0.6, 8.0, s)).collect();
    let em = 4.5e9 * tests.iter().map(|t| t.young_ratio).sum::<f64>() / 2.0;
    let nu = tests.iter().map(|t| t.poisson).sum::<f64>() / 2.0;
    let d = em * h.powi(3) / (12.0 * (1.0 - nu * nu));
    let omega1 = 10.2 / (a * a) * (d / (2150.0 * h)).sqrt();
    let rel = w.relax(2.0 * omega1, 1e-3, 400_000);
    let p: f64 = centre.iter().map(|&k| -w.elements.force[k].z).sum();
    let k_dem = p / w0;
    let k_th = 16.0 * std::f64::consts::PI * d / (a * a) * if clamped { 1.0 } else { (1.0 + nu) / (3.0 + nu) };
    println!("clamped {clamped} n {n_through}: {} elements, relax {rel:?}, E {em:.3e} nu {nu:.3}, k_dem {k_dem:.4e} k_kirchhoff {k_th:.4e} error {:.1} % ({:.1} s)", w.elements.len(), 100.0 * (k_dem - k_th) / k_th, t0.elapsed().as_secs_f64());
}
