//! Contract (feature `gui`): the visualiser really renders. Under Xvfb with Mesa's software
//! Vulkan driver (lavapipe), `shellcrack view --screenshot <png> --frames N` renders the
//! built-in scene and writes a 1280×720 screenshot that is not blank, shows several colours of
//! the viridis map, and changes as the simulation runs. Needs `xvfb-run` (installed by
//! `.ci/run`); without it the test is skipped locally and fails under CI.
#![cfg(feature = "gui")]

use std::path::{Path, PathBuf};
use std::process::Command;

fn have_xvfb() -> bool {
    Command::new("sh").args(["-c", "command -v xvfb-run"]).output().is_ok_and(|o| o.status.success())
}

fn shoot(frames: u32, name: &str) -> PathBuf {
    let out = std::env::temp_dir().join(format!("shellcrack-shot-{}-{name}.png", std::process::id()));
    let _ = std::fs::remove_file(&out);
    let o = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x720x24", "env", "WGPU_BACKEND=vulkan", "timeout", "300"])
        .arg(env!("CARGO_BIN_EXE_shellcrack"))
        .args(["view", "--screenshot"])
        .arg(&out)
        .args(["--frames", &frames.to_string()])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(o.status.success(), "viewer failed: {}", String::from_utf8_lossy(&o.stderr));
    assert!(out.exists(), "no screenshot written");
    out
}

fn pixels(p: &Path) -> image::RgbImage {
    image::open(p).unwrap().to_rgb8()
}

/// Pixels within a small distance of viridis at t.
fn near_viridis(img: &image::RgbImage, t: f64) -> usize {
    let c = shellcrack::output::colormap::viridis(t).map(|v| v * 255.0);
    img.pixels().filter(|p| (0..3).map(|k| (p.0[k] as f32 - c[k]).abs()).sum::<f32>() < 60.0).count()
}

#[test]
fn default_scene_renders_and_moves() {
    if !have_xvfb() {
        assert!(std::env::var_os("CI").is_none(), "xvfb-run is missing under CI: .ci/run must install xvfb");
        eprintln!("skipped: xvfb-run not installed");
        return;
    }
    let early = pixels(&shoot(3, "early"));
    let late = pixels(&shoot(30, "late"));
    assert_eq!(early.dimensions(), (1280, 720));
    let distinct: std::collections::HashSet<[u8; 3]> = late.pixels().map(|p| p.0).collect();
    assert!(distinct.len() > 200, "image looks blank: {} distinct colours", distinct.len());
    // The plate is coloured through the map: dark (purple) and bright (green-yellow) ends.
    let low = near_viridis(&late, 0.05);
    let mid = near_viridis(&late, 0.5);
    let high = near_viridis(&late, 0.85);
    assert!(low > 500 && mid > 50 && high > 50, "colour map not visible: low {low}, mid {mid}, high {high}");
    // The impact wave spreads between the two frames.
    let changed = early.pixels().zip(late.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > 5000, "the picture did not change: {changed} pixels");
}
