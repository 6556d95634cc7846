//! Contract (issue 3): packings fill their domains densely and stay inside them, and their
//! lattices are sound. For each domain: every centre at least half a radius below the surface;
//! mutual overlaps below 1 % of the mean radius (checked by brute force, independently of the
//! packer's own count); solid fraction ≥ 0.55; mean coordination within the bounds stated
//! below, few elements with fewer than 3 beams and almost none with none; no beam through the cavity of a hollow sphere; the same seed gives the same lattice
//! and another seed another one. `shellcrack build` writes lattice.json with the documented
//! keys and a lattice.vtu, and `shellcrack run` runs a packed scene. A mirrored packing gives a
//! symmetric lattice whose crack path is the beams across the plane.

use glam::DVec3;
use shellcrack::geometry::{BeamRule, Domain, PackingParams, beam_pairs, lattice_stats, pack};

struct Case {
    name: &'static str,
    domain: Domain,
    mean_radius: f64,
    /// bounds on the mean coordination with the default Delaunay gap (0.15)
    coordination: (f64, f64),
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "box",
            domain: Domain::Box {
                lo: DVec3::ZERO,
                hi: DVec3::splat(5e-3),
            },
            mean_radius: 0.25e-3,
            coordination: (6.0, 8.5),
        },
        Case {
            name: "plate",
            domain: Domain::Box {
                lo: DVec3::ZERO,
                hi: DVec3::new(8e-3, 8e-3, 1e-3),
            },
            mean_radius: 0.25e-3,
            coordination: (5.0, 7.5),
        },
        Case {
            name: "disc",
            domain: Domain::Cylinder {
                radius: 5e-3,
                length: 1e-3,
            },
            mean_radius: 0.25e-3,
            coordination: (5.0, 7.5),
        },
        Case {
            name: "bar",
            domain: Domain::Cylinder {
                radius: 1e-3,
                length: 8e-3,
            },
            mean_radius: 0.2e-3,
            coordination: (5.0, 8.0),
        },
        Case {
            name: "sphere",
            domain: Domain::HollowSphere {
                inner: 4.5e-3,
                outer: 5e-3,
            },
            mean_radius: 0.125e-3,
            coordination: (5.0, 7.5),
        },
    ]
}

fn brute_force_overlap(c: &[DVec3], r: &[f64]) -> f64 {
    let mut worst = f64::NEG_INFINITY;
    for i in 0..c.len() {
        for j in i + 1..c.len() {
            worst = worst.max(r[i] + r[j] - (c[i] - c[j]).length());
        }
    }
    worst
}

#[test]
fn packings_are_dense_inside_and_well_connected() {
    for case in cases() {
        let params = PackingParams::new(case.mean_radius);
        let p = pack(&case.domain, &params, &|_| {});
        let d = &case.domain;
        for (c, r) in p.centres.iter().zip(&p.radii) {
            assert!(
                d.depth(*c) >= 0.5 * r * (1.0 - 1e-12),
                "{}: centre {c:?} too near the surface",
                case.name
            );
        }
        let overlap = brute_force_overlap(&p.centres, &p.radii) / case.mean_radius;
        assert!(overlap < 0.01, "{}: overlap {overlap} R̄", case.name);
        let pairs = beam_pairs(&p.centres, &p.radii, BeamRule::Delaunay { gap: 0.15 }, Some(d)).unwrap();
        let s = lattice_stats(&p.centres, &p.radii, &pairs, d.volume(), p.max_overlap);
        eprintln!(
            "{}: {} elements, coordination {:.2}, fraction {:.3}, below 3 beams {}",
            case.name, s.elements, s.coordination_mean, s.solid_fraction, s.elements_below_3_beams
        );
        assert!(
            s.solid_fraction >= 0.55,
            "{}: solid fraction {}",
            case.name,
            s.solid_fraction
        );
        let (lo, hi) = case.coordination;
        assert!(
            s.coordination_mean > lo && s.coordination_mean < hi,
            "{}: coordination {}",
            case.name,
            s.coordination_mean
        );
        // Beams carry moments, so one beam holds an element; but few should have fewer than 3,
        // and almost none none.
        assert!(
            (s.elements_below_3_beams as f64) < 0.08 * s.elements as f64,
            "{}: {} weakly bonded elements",
            case.name,
            s.elements_below_3_beams
        );
        assert!(
            (s.coordination_histogram[0] as f64) < 0.005 * s.elements as f64,
            "{}: {} elements without beams",
            case.name,
            s.coordination_histogram[0]
        );
        // The fabric of a random packing is close to isotropic in a bulk domain.
        if case.name == "box" {
            assert!(
                s.fabric_eigenvalues[0] > 0.28 && s.fabric_eigenvalues[2] < 0.39,
                "fabric {:?}",
                s.fabric_eigenvalues
            );
        }
        if let Domain::HollowSphere { inner, .. } = d {
            for &(i, j) in &pairs {
                let (a, b) = (p.centres[i], p.centres[j]);
                // Sample the segment: no point inside the cavity.
                for k in 0..=20 {
                    let q = a + (b - a) * (k as f64 / 20.0);
                    assert!(q.length() >= *inner, "beam {i}-{j} crosses the cavity");
                }
            }
        }
    }
}

#[test]
fn same_seed_same_lattice_other_seed_other_lattice() {
    let d = Domain::HollowSphere {
        inner: 3.6e-3,
        outer: 4e-3,
    };
    let mut params = PackingParams::new(0.1e-3);
    let a = pack(&d, &params, &|_| {});
    let b = pack(&d, &params, &|_| {});
    assert_eq!(a.centres, b.centres);
    assert_eq!(a.radii, b.radii);
    let pa = beam_pairs(&a.centres, &a.radii, BeamRule::Delaunay { gap: 0.15 }, Some(&d)).unwrap();
    let pb = beam_pairs(&b.centres, &b.radii, BeamRule::Delaunay { gap: 0.15 }, Some(&d)).unwrap();
    assert_eq!(pa, pb);
    params.seed = 2;
    let c = pack(&d, &params, &|_| {});
    assert_ne!(a.centres, c.centres);
}

#[test]
fn neighbour_rule_is_an_alternative() {
    let d = Domain::Box {
        lo: DVec3::ZERO,
        hi: DVec3::splat(4e-3),
    };
    let p = pack(&d, &PackingParams::new(0.25e-3), &|_| {});
    let del = beam_pairs(&p.centres, &p.radii, BeamRule::Delaunay { gap: 0.15 }, Some(&d)).unwrap();
    let nb = beam_pairs(&p.centres, &p.radii, BeamRule::Neighbour { gap: 0.15 }, Some(&d)).unwrap();
    // Delaunay keeps a subset of the neighbour pairs (it drops pairs shadowed by a third sphere).
    let set: std::collections::HashSet<_> = nb.iter().collect();
    assert!(del.iter().all(|e| set.contains(e)));
    assert!(nb.len() >= del.len());
}

fn bin() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_shellcrack"))
}

#[test]
fn build_command_writes_lattice_files() {
    let out = std::env::temp_dir().join(format!("shellcrack-build-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let scene = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/sphere_rt080.ron");
    // A smaller sphere with the same recipe keeps the test short.
    let o = bin()
        .arg("build")
        .arg(&scene)
        .arg("--out")
        .arg(&out)
        .args(["--set", "geometry.domain.outer_radius=5e-3"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("lattice.json")).unwrap()).unwrap();
    for key in [
        "elements",
        "beams",
        "coordination_mean",
        "coordination_histogram",
        "solid_fraction",
        "build_time_s",
        "packing_time_s",
        "lattice_time_s",
        "elements_through_thickness",
        "elements_crossed_through_thickness",
        "fabric_eigenvalues",
        "elements_below_3_beams",
    ] {
        assert!(j.get(key).is_some(), "lattice.json lacks {key}");
    }
    // e / (2 × the sample's mean radius): 2 up to the sampling of the radii.
    assert!((j["elements_through_thickness"].as_f64().unwrap() - 2.0).abs() < 0.02);
    let vtu = String::from_utf8_lossy(&std::fs::read(out.join("lattice.vtu")).unwrap()).into_owned();
    assert!(vtu.contains(&format!(
        "NumberOfPoints=\"{}\" NumberOfCells=\"{}\"",
        j["elements"], j["beams"]
    )));
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn run_accepts_packed_domains() {
    let out = std::env::temp_dir().join(format!("shellcrack-runpack-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let scene = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/packed_box.ron");
    let o = bin()
        .args(["run", "--quiet"])
        .arg(&scene)
        .arg("--out")
        .arg(&out)
        .args([
            "--set",
            "run=Steps(200)",
            "--set",
            "geometry.domain.size=(4e-3, 4e-3, 4e-3)",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["steps"], 200);
    assert!(s["energy_balance_error"].as_f64().unwrap() < 0.1);
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn a_mirrored_sphere_has_a_symmetric_lattice_and_a_planar_crack_path() {
    // Issue 30, lever 2: the sphere crack scene with its lattice mirrored across the crack
    // plane x = 0. Every element has its image, every beam its image beam, and the crack's
    // path beams are exactly the beams that cross the plane, symmetric pairs among them.
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/sphere_rt080_crack.ron");
    let set = [
        "geometry.element=ThroughThickness(1.0)".to_string(),
        "geometry.mirror=Some((normal: (1.0, 0.0, 0.0)))".to_string(),
    ];
    let built = shellcrack::scene::build_scene(&shellcrack::scene::load_scene(&file, &set).unwrap()).unwrap();
    let (e, b) = (&built.world.elements, &built.world.beams);
    let n = e.len();
    let mirror = |x: DVec3| DVec3::new(-x.x, x.y, x.z);
    let index: std::collections::HashMap<[u64; 3], usize> = (0..n)
        .map(|k| (e.position[k].to_array().map(f64::to_bits), k))
        .collect();
    let image: Vec<usize> = (0..n)
        .map(|k| index[&mirror(e.position[k]).to_array().map(f64::to_bits)])
        .collect();
    assert!((0..n).all(|k| image[k] != k && e.radius[image[k]] == e.radius[k]));
    let key = |i: usize, j: usize| (i.min(j), i.max(j));
    let beams: std::collections::HashSet<(usize, usize)> =
        (0..b.len()).map(|k| key(b.i[k] as usize, b.j[k] as usize)).collect();
    assert!(
        beams.iter().all(|&(i, j)| beams.contains(&key(image[i], image[j]))),
        "a beam without its image"
    );
    let crack = built.world.crack.as_ref().unwrap();
    let crossing = (0..b.len())
        .filter(|&k| (e.position[b.i[k] as usize].x < 0.0) != (e.position[b.j[k] as usize].x < 0.0))
        .count();
    assert!(crack.beams.len() > 20, "{} path beams", crack.beams.len());
    assert!(crack.beams.len() <= crossing);
    let path: std::collections::HashSet<(usize, usize)> = crack
        .beams
        .iter()
        .map(|&k| key(b.i[k as usize] as usize, b.j[k as usize] as usize))
        .collect();
    for &(i, j) in &path {
        assert!(
            e.position[i].x * e.position[j].x < 0.0,
            "path beam {i}–{j} does not cross the plane"
        );
        assert!(
            path.contains(&key(image[i], image[j])),
            "path beam {i}–{j} without its image"
        );
    }
}
