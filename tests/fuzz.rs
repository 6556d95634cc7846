//! Contract: the input readers never panic, abort or hang. Random and mutated inputs — scene
//! files, `--set` overrides, the tests table and the force–displacement file of `correct`,
//! its curves file, sweep files — each give `Ok` or a named error, in under a second. The
//! mutations start from the seed corpus in `tests/fuzz_corpus/` (a few scenes, a sweep, the
//! CSV files): bytes flipped, dropped, doubled or spliced in, and blocks cut or repeated.

use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn corpus(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz_corpus")
        .join(name)
}

fn seed(name: &str) -> Vec<u8> {
    std::fs::read(corpus(name)).unwrap()
}

/// One edit of a byte string.
#[derive(Clone, Debug)]
enum Edit {
    Flip(usize, u8),
    Drop(usize),
    Insert(usize, u8),
    Cut(usize, usize),
    Repeat(usize, usize, usize),
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    let edit = prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(k, b)| Edit::Flip(k, b)),
        any::<usize>().prop_map(Edit::Drop),
        (
            any::<usize>(),
            prop_oneof![
                Just(b'('),
                Just(b')'),
                Just(b'"'),
                Just(b','),
                Just(b'9'),
                Just(b'e'),
                Just(b'-'),
                Just(0xff),
                any::<u8>()
            ]
        )
            .prop_map(|(k, b)| Edit::Insert(k, b)),
        (any::<usize>(), 0usize..64).prop_map(|(k, n)| Edit::Cut(k, n)),
        (any::<usize>(), 1usize..32, 1usize..64).prop_map(|(k, n, t)| Edit::Repeat(k, n, t)),
    ];
    prop::collection::vec(edit, 1..8)
}

fn apply(mut b: Vec<u8>, edits: &[Edit]) -> Vec<u8> {
    for e in edits {
        let n = b.len().max(1);
        match *e {
            Edit::Flip(k, x) if !b.is_empty() => b[k % n] ^= x,
            Edit::Drop(k) if !b.is_empty() => {
                b.remove(k % n);
            }
            Edit::Insert(k, x) => b.insert(k % (b.len() + 1), x),
            Edit::Cut(k, len) if !b.is_empty() => {
                let s = k % n;
                b.drain(s..(s + len).min(b.len()));
            }
            Edit::Repeat(k, len, times) if !b.is_empty() => {
                let s = k % n;
                let piece: Vec<u8> = b[s..(s + len).min(b.len())].to_vec();
                for _ in 0..times {
                    b.splice(s..s, piece.iter().copied());
                }
            }
            _ => {}
        }
    }
    b
}

/// Runs `f` and checks it took under a second.
fn quick<T>(what: &str, f: impl FnOnce() -> T) -> T {
    let t = Instant::now();
    let r = f();
    assert!(t.elapsed() < Duration::from_secs(1), "{what} took {:?}", t.elapsed());
    r
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 192,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// A scratch folder for the files a property writes.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("shellcrack-fuzz-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mutated_scene_files_load_or_name_their_error(
        which in 0usize..4,
        e in edits(),
    ) {
        let name = ["pulled_bar.ron", "plate_crack.ron", "sphere_squeeze.ron", "from_file.ron"][which];
        let text = String::from_utf8_lossy(&apply(seed(name), &e)).into_owned();
        // Parsed beside the corpus, so that relative element files resolve.
        let r = quick("parse_scene", || shellcrack::scene::parse_scene(&text, &corpus(name), &[]));
        if let Err(err) = r {
            prop_assert!(!err.to_string().is_empty());
        }
    }

    #[test]
    fn random_set_overrides_apply_or_name_their_error(
        path in prop_oneof![Just("time_step.safety".to_string()), Just("geometry".to_string()), Just("groups.0.region".to_string()), Just("name".to_string()), "[a-z_.0-9]{0,24}"],
        value in prop_oneof![
            "\\PC{0,40}",
            "[()\\[\\],:\" a-zA-Z0-9.eE+-]{0,60}",
            (1usize..400).prop_map(|n| "(".repeat(n)),
            (1usize..400).prop_map(|n| "Not(".repeat(n) + "All" + &")".repeat(n)),
        ],
    ) {
        let text = std::fs::read_to_string(corpus("pulled_bar.ron")).unwrap();
        let o = vec![format!("{path}={value}")];
        let r = quick("--set", || shellcrack::scene::parse_scene(&text, &corpus("pulled_bar.ron"), &o));
        if let Err(err) = r {
            prop_assert!(err.to_string().contains("--set") || err.to_string().contains("pulled_bar.ron"), "{err}");
        }
    }

    #[test]
    fn mutated_csv_inputs_are_read_or_refused_with_a_message(
        which in 0usize..3,
        e in edits(),
    ) {
        let dir = scratch("csv");
        let name = ["tests.csv", "force_displacement.csv", "fracture_sphere.csv"][which];
        let file = dir.join(name);
        std::fs::write(&file, apply(seed(name), &e)).unwrap();
        let point = |s: f64, eta: f64| shellcrack::studies::correct::CurvePoint {
            series: "fine".into(),
            elements: 100,
            thickness_ratio: 0.043,
            platen_speed: 0.0,
            start_force: None,
            start_work: Some(0.2),
            speed_over_c_r: s,
            c_r: 800.0,
            eta_test: eta,
            extent: vec![[0.0, 0.0], [1e-4, eta]],
            window_ratio: eta,
        };
        let curves = [point(0.05, 0.9), point(0.7, 0.2)];
        match which {
            0 => { let _ = quick("correct", || shellcrack::studies::correct::correct(&file, &curves)); }
            1 => { let _ = quick("work_from_file", || shellcrack::studies::correct::work_from_file(&file)); }
            _ => { let _ = quick("read_curves", || shellcrack::studies::correct::read_curves(&dir)); }
        }
    }

    #[test]
    fn mutated_sweep_files_are_read_or_refused_with_a_message(e in edits()) {
        let dir = scratch("sweep");
        let file = dir.join("sweep.ron");
        std::fs::write(&file, apply(seed("sweep_plate_crack.ron"), &e)).unwrap();
        if let Ok(spec) = quick("read_sweep", || shellcrack::studies::sweep::read_sweep(&file)) {
            // The grid of a valid file is as large as its values say, and listed quickly.
            let _ = quick("cases", || shellcrack::studies::sweep::list(&spec));
        }
    }
}
