//! Contract: bad input gets a clear error, never a panic. Every scene under `tests/bad_scenes/`
//! starts with a `// expect: <text>` line; loading and building it must fail with an error
//! whose message contains that text (file, line and field where they apply).

use shellcrack::scene::{build_scene, load_scene};
use std::path::Path;

#[test]
fn every_bad_scene_fails_with_its_expected_message() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_scenes");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    files.sort();
    assert!(files.len() >= 15, "corpus too small: {}", files.len());
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let expect = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("// expect: "))
            .unwrap_or_else(|| panic!("{}: no expect line", f.display()));
        let result = load_scene(&f, &[]).and_then(|l| build_scene(&l).map(|_| ()));
        let err = match result {
            Ok(()) => panic!("{} was accepted", f.display()),
            Err(e) => e.to_string(),
        };
        assert!(
            err.contains(expect),
            "{}:\n  expected: {expect}\n  got:      {err}",
            f.display()
        );
    }
}

#[test]
fn every_shipped_scene_is_valid() {
    // The scenes, and the validation scenes of `report elastic`.
    for sub in ["scenes", "scenes/validation"] {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(sub);
        let mut n = 0;
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|e| e == "ron") {
                let loaded = load_scene(&p, &[]).unwrap_or_else(|e| panic!("{e}"));
                build_scene(&loaded).unwrap_or_else(|e| panic!("{e}"));
                n += 1;
            }
        }
        assert!(n >= 3, "{sub}: only {n} scenes");
    }
}

#[test]
fn every_shipped_sweep_names_valid_cases() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/sweeps");
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let spec = shellcrack::studies::sweep::read_sweep(&p).unwrap_or_else(|e| panic!("{e}"));
        let scene = p.parent().unwrap().join(&spec.scene);
        for c in shellcrack::studies::sweep::cases(&spec) {
            load_scene(&scene, &c.overrides).unwrap_or_else(|e| panic!("{}: {}: {e}", p.display(), c.name));
        }
    }
}
