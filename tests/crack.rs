//! Contract (issue 5): the imposed crack releases its path beams as the front passes, the
//! energy it removes is the crack energy D, and the ledger `T + U + D + D_damping − W_ext`
//! balances through the release, a change of speed, an abrupt release and a crack at 0.95 c_R,
//! on a plate and on a hollow sphere. G_ID/G_I0 falls below 1 for a running crack.

use shellcrack::runner::{HeadlessOptions, run_headless};
use shellcrack::scene::{build_scene, parse_scene};
use std::path::Path;

/// A small stretched plate (15 × 20 mm, 1 mm thick, 2 elements through) with an edge crack.
fn plate(extra: &[&str]) -> shellcrack::scene::Built {
    let text = r#"(version: 1,
        material: Beam(young: 18.8e9, poisson: 0.3, radius_ratio: 0.6, density: 2150.0),
        geometry: Packing(domain: Plate(size: (15e-3, 20e-3), thickness: 1e-3), element: ThroughThickness(2.0), seed: 3),
        groups: [(region: Slab(axis: Y, min: -1.0, max: 0.5e-3), motion: Fixed), (region: Slab(axis: Y, min: 19.5e-3, max: 1.0), motion: Fixed)],
        crack: Some((path: Plane(start: (0.0, 10e-3, 0.0), normal: (0.0, 1.0, 0.0), direction: (1.0, 0.0, 0.0)),
                     speed: Fraction(0.3), initial_length: 4e-3, static_increments: 2)),
        stages: [Stretch(axis: Y, strain: 1e-3), Equilibrium(), Crack(Duration(10e-6))],
        record: (every: 10))"#;
    let overrides: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
    build_scene(&parse_scene(text, Path::new("plate.ron"), &overrides).unwrap()).unwrap()
}

fn fracture(o: &shellcrack::runner::RunOutcome) -> &shellcrack::fracture::Fracture {
    o.fracture.as_ref().expect("a crack scene has a fracture result")
}

#[test]
fn plate_crack_balances_energy_and_releases_less_than_static() {
    let o = run_headless(plate(&[]), &HeadlessOptions::default());
    let s = &o.summary;
    assert_eq!(s.status, "completed", "{:?}", s.message);
    let f = fracture(&o);
    eprintln!(
        "plate crack at 0.3 c_R: balance error {:.2e}, D = {:.3e} J, G_ID = {:.2} J/m², G_I0 = {:.2} J/m², ratio {:.3}",
        s.energy_balance_error, s.energies.crack, f.g_id, f.g_i0, f.ratio
    );
    // Measured 1.7e-5 at safety 0.3 (second order in dt).
    assert!(
        s.energy_balance_error < 1e-4,
        "balance error {}",
        s.energy_balance_error
    );
    assert!(s.energies.crack > 0.0);
    // The front ran v·t: 0.3 c_R for 10 µs.
    let c_r = f.c_r.unwrap();
    assert!(
        (f.lengths[1] - (4e-3 + 0.3 * c_r * s.simulated_time_s)).abs() < 1e-9,
        "{:?}",
        f.lengths
    );
    // A running crack gets less energy than a quasi-static one (g(0.3) ≈ 0.7).
    assert!(f.g_i0 > 0.0 && f.ratio > 0.4 && f.ratio < 0.95, "ratio {}", f.ratio);
    // A crack opened by tension releases stretched beams.
    assert!(f.compressive_share < 0.1, "{}", f.compressive_share);
    // The reference beside it: Freund's exact g at the lattice's ν, as a plane-stress sheet.
    let nu = s.material.as_ref().unwrap()["poisson"].as_f64().unwrap();
    let g = shellcrack::fracture::reference::freund_g(0.3, nu / (1.0 + nu));
    assert!(
        (f.reference_freund_g.unwrap() - g).abs() < 1e-12 && (g - 0.699).abs() < 0.005,
        "g = {:?}, expected {g} (ν = {nu})",
        f.reference_freund_g
    );
}

#[test]
fn a_change_of_speed_keeps_the_ledger_balanced() {
    let b = plate(&["crack.static_increments=0"]);
    let mut sim = shellcrack::runner::Runner::new(b.world, 10, Some(b.program));
    let half = b.steps - 150;
    sim.advance(half);
    let (a1, v1) = {
        let c = sim.world.crack.as_ref().unwrap();
        (c.length, c.speed)
    };
    sim.world.crack.as_mut().unwrap().speed = 2.0 * v1;
    sim.advance(150);
    let c = sim.world.crack.as_ref().unwrap();
    assert!(
        (c.length - (a1 + 2.0 * v1 * 150.0 * sim.world.params.dt)).abs() < 1e-12,
        "the new speed reached the front"
    );
    assert!(
        sim.balance.relative_error() < 1e-4,
        "balance error {}",
        sim.balance.relative_error()
    );
}

#[test]
fn abrupt_release_and_a_crack_at_095_c_r_stay_stable() {
    for extra in [
        ["crack.release_length=0.0", "crack.speed=Fraction(0.3)"],
        ["crack.release_length=0.5e-3", "crack.speed=Fraction(0.95)"],
    ] {
        let mut e: Vec<&str> = extra.to_vec();
        e.push("crack.static_increments=0");
        let o = run_headless(plate(&e), &HeadlessOptions::default());
        let s = &o.summary;
        eprintln!(
            "{extra:?}: balance error {:.2e}, D {:.3e} J",
            s.energy_balance_error, s.energies.crack
        );
        assert_eq!(s.status, "completed", "{:?}", s.message);
        assert!(
            s.energy_balance_error < 1e-3,
            "{extra:?}: balance error {}",
            s.energy_balance_error
        );
        assert!(s.energies.crack > 0.0);
    }
}

/// The Rt = 0.08 sphere one element thick (a hard case), squeezed, equilibrated, cracked
/// both ways from the top pole, with G_I0 from two quasi-static increments. Its static
/// equilibria between frictionless platens converge only because the solver leaves out the
/// sphere's free slide, spin and roll (before, they crept and the test asked for 1e-2).
fn cracked_sphere(face_contact: bool) -> shellcrack::runner::RunOutcome {
    let text = r#"(version: 1,
        material: Beam(young: 18.8e9, poisson: 0.3, radius_ratio: 0.6, density: 2150.0),
        geometry: Packing(domain: HollowSphere(outer_radius: 14.85e-3, shell: Ratio(0.08)), element: ThroughThickness(1.0), seed: 1, lattice: Delaunay(gap: 0.2)),
        platens: [(point: (0.0, 0.0, 14.85e-3), normal: (0.0, 0.0, -1.0), stiffness: 2e6, touch: true),
                  (point: (0.0, 0.0, -14.85e-3), normal: (0.0, 0.0, 1.0), stiffness: 2e6, touch: true)],
        damping: Some(Viscous(rate: 2e4)),
        crack: Some((path: Meridian(axis: (0.0, 0.0, 1.0), normal: (1.0, 0.0, 0.0)), fronts: Both, speed: Fraction(0.3), static_increments: 2)),
        stages: [Squeeze(advance: 0.05e-3, speed: 1.0), Equilibrium(), Crack(Duration(20e-6))],
        record: (every: 20))"#;
    let set = [format!("crack.face_contact={face_contact}")];
    let b = build_scene(&parse_scene(text, Path::new("sphere.ron"), &set).unwrap()).unwrap();
    run_headless(b, &HeadlessOptions::default())
}

/// The largest compressive strain (L0 − L)/L0 of the fully released path beams [-].
fn deepest_overlap(w: &shellcrack::dem::World) -> f64 {
    let (e, b) = (&w.elements, &w.beams);
    let c = w.crack.as_ref().unwrap();
    c.beams
        .iter()
        .map(|&k| k as usize)
        .filter(|&k| b.factor[k] == 0.0)
        .map(|k| {
            let l = (e.position[b.j[k] as usize] - e.position[b.i[k] as usize]).length();
            (b.stiffness[k].l0 - l) / b.stiffness[k].l0
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn sphere_meridian_crack_from_the_pole_balances_energy_with_and_without_face_contact() {
    let mut results = Vec::new();
    for face_contact in [true, false] {
        let o = cracked_sphere(face_contact);
        let s = &o.summary;
        assert_eq!(s.status, "completed", "{:?}", s.message);
        let f = fracture(&o).clone();
        let overlap = deepest_overlap(&o.sim.world);
        eprintln!(
            "sphere crack, face contact {face_contact}: {} elements, balance error {:.2e}, D = {:.3e} J, G_ID = {:.2} J/m², G_I0 = {:.2} J/m², ratio {:.3}, contact energy {:.3e} J, deepest overlap {overlap:.2e}; shares of D from compressed path beams {:.3}, of it axial {:.3}; stages {:?}",
            s.elements,
            s.energy_balance_error,
            s.energies.crack,
            f.g_id,
            f.g_i0,
            f.ratio,
            f.face_contact_energy,
            f.compressive_share,
            f.axial_compressive_share,
            s.stages
        );
        assert!(
            s.energy_balance_error < 1e-3,
            "balance error {}",
            s.energy_balance_error
        );
        assert_eq!((f.fronts, f.face_contact), (2, face_contact));
        assert!(s.energies.crack > 0.0 && f.g_id > 0.0);
        assert!(
            s.stages.iter().any(|l| l.starts_with("equilibrium: converged")),
            "{:?}",
            s.stages
        );
        assert!(
            f.static_max_residual <= 1e-6,
            "quasi-static growth residual {}",
            f.static_max_residual
        );
        assert!(
            f.g_i0 > 0.0 && f.ratio > 0.0 && f.ratio < 1.0,
            "G_I0 {} ratio {}",
            f.g_i0,
            f.ratio
        );
        assert!(f.compressive_share > 0.0 && f.compressive_share <= 1.0);
        results.push((f, overlap));
    }
    let ((with, overlap_with), (without, overlap_without)) = (&results[0], &results[1]);
    // The squeezed pole releases shortened beams. Without a contact their axial energy is a
    // part of D; with it, it stays stored, in the pressed faces.
    assert!(
        0.0 < without.axial_compressive_share && without.axial_compressive_share < without.compressive_share,
        "{without:?}"
    );
    assert!(
        with.axial_compressive_share.abs() < 1e-12,
        "{}",
        with.axial_compressive_share
    );
    assert!(with.face_contact_energy > 0.0 && without.face_contact_energy == 0.0);
    assert!(
        with.g_id < without.g_id && with.g_i0 < without.g_i0,
        "{with:?} {without:?}"
    );
    // Released faces pressed together go deeper without the contact.
    assert!(overlap_without > overlap_with, "{overlap_without} {overlap_with}");
}

#[test]
fn planar_group_keeps_a_plate_in_its_plane() {
    // A stretched plate held to its plane (Planar(Z)) and pulled apart by its crack: no
    // element leaves its plane, while the crack opens it in y.
    let text = r#"(version: 1,
        material: Beam(young: 18.8e9, poisson: 0.3, radius_ratio: 0.6, density: 2150.0),
        geometry: Packing(domain: Plate(size: (6e-3, 8e-3), thickness: 1e-3), element: ThroughThickness(2.0), seed: 3),
        groups: [(region: All, motion: Planar(Z)),
                 (region: Slab(axis: Y, min: -1.0, max: 0.5e-3), motion: Fixed),
                 (region: Slab(axis: Y, min: 7.5e-3, max: 1.0), motion: Fixed)],
        crack: Some((path: Plane(start: (0.0, 4e-3, 0.0), normal: (0.0, 1.0, 0.0), direction: (1.0, 0.0, 0.0)), speed: Fraction(0.5), initial_length: 1e-3, static_increments: 0)),
        stages: [Stretch(axis: Y, strain: 1e-3), Equilibrium(), Crack(Duration(4e-6))])"#;
    let b = build_scene(&parse_scene(text, Path::new("planar.ron"), &[]).unwrap()).unwrap();
    let z0: Vec<f64> = b.world.elements.position.iter().map(|x| x.z).collect();
    let held = b
        .world
        .elements
        .motion
        .iter()
        .filter(|m| matches!(m, shellcrack::dem::Motion::Slide { axis: 2, .. }))
        .count();
    assert!(
        held > b.world.elements.len() / 2,
        "{held} of {} elements planar",
        b.world.elements.len()
    );
    let o = run_headless(b, &HeadlessOptions::default());
    assert_eq!(o.summary.status, "completed", "{:?}", o.summary.message);
    let w = &o.sim.world;
    let moved = w
        .elements
        .position
        .iter()
        .zip(&z0)
        .map(|(x, z)| (x.z - z).abs())
        .fold(0.0, f64::max);
    assert!(moved == 0.0, "an element left its plane by {moved} m");
    assert!(w.energies().crack > 0.0);
}
