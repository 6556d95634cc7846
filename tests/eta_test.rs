//! Contract (issue 28): the test-consistent ratio η_test = D/W, the crack energy over the
//! external work done on the body, by hand: a chain of N equal beams between fixed ends,
//! stretched (the work W is the chain's strain energy, N beams' worth), one beam cut
//! abruptly: the cut releases that beam's energy alone into the crack, D = W/N, so
//! η_test = 1/N however the rest of the chain then rings. The curve η_test(A) rises to it.

use shellcrack::runner::{HeadlessOptions, run_headless};
use shellcrack::scene::{build_scene, parse_scene};
use std::path::Path;

/// A chain of `elements` touching spheres of 1 mm along x, the first and last fixed,
/// stretched by 1e-3 and cut abruptly between the middle two by a front at 10 m/s.
fn chain(elements: usize) -> shellcrack::runner::RunOutcome {
    let cut = (elements / 2) as f64 * 1e-3;
    let text = format!(
        r#"(version: 1, name: "chain",
        material: Beam(young: 1e9, poisson: 0.3, radius_ratio: 0.6, density: 2000.0),
        geometry: Lattice(kind: SimpleCubic, size: ({len:e}, 1e-3, 1e-3), spacing: 1e-3),
        groups: [(region: Slab(axis: X, min: -1.0, max: 1e-3), motion: Fixed),
                 (region: Slab(axis: X, min: {last:e}, max: 1.0), motion: Fixed)],
        crack: Some((path: Plane(start: ({cut:e}, -1e-3, 0.0), normal: (1.0, 0.0, 0.0), direction: (0.0, 1.0, 0.0)),
                     speed: MetresPerSecond(10.0), release_length: Some(0.0), thickness: Some(1e-3),
                     static_increments: 0)),
        stages: [Stretch(axis: X, strain: 1e-3), Crack(Steps(400))],
        record: (every: 10))"#,
        len = elements as f64 * 1e-3,
        last = (elements - 1) as f64 * 1e-3,
    );
    let built = build_scene(&parse_scene(&text, Path::new("chain.ron"), &[]).unwrap()).unwrap();
    assert_eq!(built.world.beams.len(), elements - 1, "a chain");
    run_headless(built, &HeadlessOptions::default())
}

#[test]
fn a_chain_cut_once_gives_one_over_its_beams() {
    for elements in [8, 13] {
        let o = chain(elements);
        assert_eq!(o.summary.status, "completed", "{:?}", o.summary.message);
        let f = o.fracture.as_ref().expect("a crack scene");
        let beams = (elements - 1) as f64;
        assert_eq!(f.path_beams, 1);
        // W: the stretch's work, the chain's strain energy, N × ½ k (ε L0)².
        let k = o.sim.world.beams.stiffness[0].k_axial;
        let w = beams * 0.5 * k * (1e-3 * 1e-3f64).powi(2);
        assert!(
            (f.work_at_crack_start - w).abs() < 1e-9 * w,
            "W {} against {w}",
            f.work_at_crack_start
        );
        let expected = 1.0 / beams;
        assert!(
            (f.eta_test - expected).abs() < 1e-9,
            "{elements} elements: η_test {} against 1/{beams}",
            f.eta_test
        );
        // The curve over the area, sampled at the growth's lengths from the crack's history:
        // 0 before the cut, never above 1/N, rising; its last length is the cut's crossing,
        // where the abrupt release jumps within one step, so it holds a part of 1/N.
        let curve = &f.eta_test_curve;
        assert_eq!(curve[0], [0.0, 0.0]);
        assert!(
            curve.windows(2).all(|p| p[1][0] > p[0][0] && p[1][1] >= p[0][1]),
            "{curve:?}"
        );
        assert!(curve.iter().all(|p| p[1] <= expected * (1.0 + 1e-9)), "{curve:?}");
        assert!(curve.last().unwrap()[1] > 0.0, "{curve:?}");
        // Loaded statically and held during the crack, W is the energy stored at the crack's
        // start (Clapeyron): η_test is D/U_0 here.
        assert!(
            (f.eta_test - f.d_over_u0).abs() < 1e-12,
            "{} against D/U_0 {}",
            f.eta_test,
            f.d_over_u0
        );
    }
}

#[test]
fn eta_test_needs_work_done() {
    assert!(shellcrack::fracture::eta_test(1.0, 0.0).is_nan());
    assert_eq!(shellcrack::fracture::eta_test(1.0, 4.0), 0.25);
}
