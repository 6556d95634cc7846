//! Helpers the contracts share: the binary, the shipped scenes, fresh folders, what a
//! process printed, signals sent to a running one, and small scenes built in several.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The `shellcrack` binary of this build.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_shellcrack"))
}

/// A shipped scene file.
pub fn scene(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name)
}

/// A fresh folder path (removed if it is there) for the test `name` of the contract `group`.
pub fn tmp(group: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("shellcrack-{group}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// stdout and stderr of a finished process.
pub fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// `cmd` started with its output captured.
pub fn spawn(cmd: &mut Command) -> Child {
    cmd.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap()
}

/// Waits until `ready()` holds (checked every 10 ms), at most `secs` seconds.
pub fn wait_for(ready: impl Fn() -> bool, secs: u64, what: &str) {
    let start = Instant::now();
    while !ready() {
        assert!(start.elapsed().as_secs() < secs, "waited {secs} s for {what}");
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Sends `signal` (`INT`, `TERM`, `KILL`) to the process `child`.
pub fn signal(child: &Child, signal: &str) {
    let ok = Command::new("kill")
        .args([format!("-{signal}"), child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill -{signal} failed");
}

/// The file `dir/name` as text ("" when it is not there).
pub fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_default()
}

/// `dir/summary.json`.
pub fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&read(dir, "summary.json")).unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
}

/// The 5 mm sphere with the Rt = 0.08 recipe at 1.5 elements through (about 7 000), built
/// with `stages` (no run length).
pub fn small_sphere(stages: &str) -> shellcrack::scene::Built {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/sphere_squeeze.ron");
    let set: Vec<String> = [
        "geometry.domain.outer_radius=5e-3",
        "geometry.element=ThroughThickness(1.5)",
        "platens.0.point=(0.0, 0.0, 5e-3)",
        "platens.1.point=(0.0, 0.0, -5e-3)",
        "platens.0.velocity=(0.0, 0.0, 0.0)",
        "platens.1.velocity=(0.0, 0.0, 0.0)",
        "run=None",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([format!("stages={stages}")])
    .collect();
    shellcrack::scene::build_scene(&shellcrack::scene::load_scene(&scene, &set).unwrap()).unwrap()
}

/// A small stretched plate (15 × 20 mm, 1 mm, 2 through) with an edge crack of 4 mm, in
/// fixed grips and held to its plane.
pub const CRACKED_PLATE: &str = r#"(version: 1,
    material: Beam(young: 18.8e9, poisson: 0.3, radius_ratio: 0.6, density: 2150.0),
    geometry: Packing(domain: Plate(size: (15e-3, 20e-3), thickness: 1e-3), element: ThroughThickness(2.0), seed: 3),
    groups: [(region: All, motion: Planar(Z)),
             (region: Slab(axis: Y, min: -1.0, max: 0.5e-3), motion: Fixed), (region: Slab(axis: Y, min: 19.5e-3, max: 1.0), motion: Fixed)],
    crack: Some((path: Plane(start: (0.0, 10e-3, 0.0), normal: (0.0, 1.0, 0.0), direction: (1.0, 0.0, 0.0)),
                 speed: Fraction(0.3), initial_length: 4e-3, static_increments: 1, static_tolerance: 1e-9)),
    stages: [Stretch(axis: Y, strain: 1e-3), Equilibrium(tolerance: 1e-9), Crack(Steps(1))],
    record: (every: 10))"#;
