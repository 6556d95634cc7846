//! Contract (feature `gui`): the visualiser really renders. Under Xvfb with Mesa's software
//! Vulkan driver (lavapipe), `shellcrack view --screenshot <png> --frames N` renders the
//! built-in scene (a hollow sphere that is squeezed, then cracked) and writes a 1280×720
//! screenshot that is not blank, shows several colours of the viridis map, and changes once the
//! crack has opened; `--clip x:0.5` cuts away a large part of the sphere (the shader's
//! clipping plane); `--colour axial` draws through the diverging cool–warm map; each shipped
//! lesson renders its first step and shows its caption; `--movie` writes a PNG frame sequence
//! (and an MP4 when ffmpeg is on the PATH). Needs `xvfb-run` (installed by `.ci/run`, with
//! ffmpeg); without it the tests are skipped locally and fail under CI.
#![cfg(feature = "gui")]

use std::path::{Path, PathBuf};
use std::process::Command;

fn have_xvfb() -> bool {
    Command::new("sh")
        .args(["-c", "command -v xvfb-run"])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// What the drawing-feature tests add to the built-in scene: 1.5 elements through its wall
/// (7 306 elements against 17 317), since the map or the movie does not depend on the
/// resolution and the software renderer's frames are slow.
const LIGHTER: [&str; 2] = ["--set", "geometry.element=ThroughThickness(1.5)"];

/// Renders `frames` frames at `steps` DEM steps per fixed tick (a slow software frame may run
/// up to three ticks); returns the PNG and the viewer's output.
fn shoot(frames: u32, steps: u32, name: &str) -> (PathBuf, String) {
    shoot_with(frames, steps, name, &[])
}

/// As `shoot`, with more viewer options.
fn shoot_with(frames: u32, steps: u32, name: &str, extra: &[&str]) -> (PathBuf, String) {
    let out = std::env::temp_dir().join(format!("shellcrack-shot-{}-{name}.png", std::process::id()));
    let _ = std::fs::remove_file(&out);
    let o = Command::new("xvfb-run")
        .args([
            "-a",
            "-s",
            "-screen 0 1280x720x24",
            "env",
            "WGPU_BACKEND=vulkan",
            "timeout",
            "300",
        ])
        .arg(env!("CARGO_BIN_EXE_shellcrack"))
        .args(["view", "--screenshot"])
        .arg(&out)
        .args(["--frames", &frames.to_string(), "--steps-per-frame", &steps.to_string()])
        .args(extra)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "viewer failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(out.exists(), "no screenshot written");
    (out, String::from_utf8_lossy(&o.stdout).into_owned())
}

/// Path beams released, from the viewer's closing line `crack: …, N of M path beams released`.
fn released(stdout: &str) -> usize {
    let line = stdout
        .lines()
        .find(|l| l.starts_with("crack:"))
        .unwrap_or_else(|| panic!("no crack line in {stdout}"));
    line.split(", ")
        .last()
        .and_then(|t| t.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("cannot read {line}"))
}

fn pixels(p: &Path) -> image::RgbImage {
    image::open(p).unwrap().to_rgb8()
}

/// Pixels of the specimen's part of the window within a small distance of viridis at t.
fn near_viridis(img: &image::RgbImage, t: f64) -> usize {
    near(img, shellcrack::output::colormap::viridis(t))
}

/// Whether a pixel lies between the two panels and above the lesson's caption, where the
/// specimen is drawn (the panels have a colour bar and plot lines of their own).
fn in_specimen(x: u32, y: u32) -> bool {
    x > 420 && x < 930 && y < 570
}

/// Pixels of the specimen's part of the window within a small distance of the sRGB colour `c`.
fn near(img: &image::RgbImage, c: [f32; 3]) -> usize {
    let c = c.map(|v| v * 255.0);
    img.enumerate_pixels()
        .filter(|(x, y, p)| in_specimen(*x, *y) && (0..3).map(|k| (p.0[k] as f32 - c[k]).abs()).sum::<f32>() < 60.0)
        .count()
}

/// False (and the test skipped) without xvfb-run, which CI must have.
fn can_render() -> bool {
    if !have_xvfb() {
        assert!(
            std::env::var_os("CI").is_none(),
            "xvfb-run is missing under CI: .ci/run must install xvfb"
        );
        eprintln!("skipped: xvfb-run not installed");
        return false;
    }
    true
}

/// Pixels of the specimen's part of the window near the cool–warm map at t.
fn near_cool_warm(img: &image::RgbImage, t: f64) -> usize {
    near(img, shellcrack::output::colormap::cool_warm(t))
}

#[test]
fn default_scene_renders_and_moves() {
    if !can_render() {
        return;
    }
    // 20 frames of one DEM step per tick: the static squeeze (its five equilibria in the first
    // ticks) and some tens of crack steps (the ticks a slow frame catches up on), the crack
    // barely started. 30 frames of 100 steps: the crack has run for about 100 µs.
    let (early_png, early_out) = shoot(20, 1, "early");
    let (late_png, late_out) = shoot(30, 100, "late");
    assert!(released(&early_out) <= 5, "{early_out}");
    assert!(released(&late_out) > 50, "the crack did not open: {late_out}");
    let (early, late) = (pixels(&early_png), pixels(&late_png));
    assert_eq!(early.dimensions(), (1280, 720));
    for (name, img) in [("early", &early), ("late", &late)] {
        let distinct: std::collections::HashSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
        assert!(
            distinct.len() > 200,
            "{name} image looks blank: {} distinct colours",
            distinct.len()
        );
    }
    // The sphere is coloured through the map: blue, teal and green-yellow.
    let low = near_viridis(&late, 0.3);
    let mid = near_viridis(&late, 0.5);
    let high = near_viridis(&late, 0.85);
    assert!(
        low > 500 && mid > 50 && high > 50,
        "colour map not visible: low {low}, mid {mid}, high {high}"
    );
    // The crack opening changes the picture.
    let changed = early.pixels().zip(late.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > 5000, "the picture did not change: {changed} pixels");
    // The viewer reports its whole frame's main-thread time.
    assert!(
        late_out.contains("whole frame on the main thread outside the DEM step (wall clock):"),
        "{late_out}"
    );

    // A clipping plane across x at half the box removes a large part of the sphere, and what
    // is left is still drawn through the colour map.
    let (clipped_png, _) = shoot_with(20, 1, "clipped", &["--clip", "x:0.5"]);
    let clipped = pixels(&clipped_png);
    let (full, cut) = (specimen_pixels(&early), specimen_pixels(&clipped));
    assert!(
        full > 20_000 && (cut as f64) < 0.8 * full as f64 && (cut as f64) > 0.2 * full as f64,
        "clip: {cut} of {full} specimen pixels left"
    );
}

/// Pixels of the specimen's part of the window that differ from the background.
fn specimen_pixels(img: &image::RgbImage) -> usize {
    let bg = img.get_pixel(img.width() / 2, 2).0;
    img.enumerate_pixels()
        .filter(|(x, y, p)| {
            in_specimen(*x, *y) && (0..3).map(|k| (p.0[k] as i32 - bg[k] as i32).abs()).sum::<i32>() > 30
        })
        .count()
}

#[test]
fn signed_stress_takes_the_diverging_map() {
    if !can_render() {
        return;
    }
    // The crack has opened (as in `late` above); tension and compression in blue and red
    // about a grey zero, no viridis.
    let (png, _) = shoot_with(30, 100, "axial", &[&["--colour", "axial"][..], &LIGHTER].concat());
    let img = pixels(&png);
    let (blue, grey, red) = (
        near_cool_warm(&img, 0.15) + near_cool_warm(&img, 0.3),
        near_cool_warm(&img, 0.5),
        near_cool_warm(&img, 0.7) + near_cool_warm(&img, 0.85),
    );
    assert!(
        grey > 2000 && blue + red > 500,
        "cool–warm not visible: blue {blue}, grey {grey}, red {red}"
    );
    assert!(
        near_viridis(&img, 0.85) < 200,
        "viridis' yellow-green on a signed quantity"
    );
}

#[test]
fn each_lesson_renders_its_first_step_with_its_caption() {
    if !can_render() {
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for file in shellcrack::app::lesson::lesson_files(&root.join("scenes/lessons")) {
        let (lesson, _) = shellcrack::app::lesson::read_lesson(&file).unwrap();
        let name = file.file_stem().unwrap().to_string_lossy().into_owned();
        // Paused frames are cheap; the pipelines compile before the first one.
        let (png, out) = shoot_with(30, 1, &name, &["--lesson", file.to_str().unwrap()]);
        let said = format!(
            "lesson \"{}\", step 1 of {}: {}",
            lesson.title,
            lesson.steps.len(),
            lesson.steps[0].caption
        );
        assert!(out.contains(&said), "{name}: the caption was not shown: {out}");
        let img = pixels(&png);
        assert!(specimen_pixels(&img) > 20_000, "{name}: no specimen drawn");
        // The caption window at the bottom centre: egui's window fill, not the background.
        let bg = img.get_pixel(img.width() / 2, 2).0;
        let window = (420..860)
            .flat_map(|x| (640..700).map(move |y| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y).0 != bg)
            .count();
        assert!(window > 10_000, "{name}: no caption window ({window} pixels)");
        // The first step holds the scene: nothing has run yet (an imposed crack's scene, or
        // one that breaks by itself).
        assert!(
            out.contains("crack: step 0,") || out.contains("rupture: step 0,"),
            "{name}: {out}"
        );
    }
}

#[test]
fn a_movie_is_a_frame_sequence_and_an_mp4_with_ffmpeg() {
    if !can_render() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("shellcrack-movie-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (_, out) = shoot_with(
        24,
        20,
        "movie",
        &[
            &["--movie", dir.to_str().unwrap(), "--movie-every", "100"][..],
            &LIGHTER,
        ]
        .concat(),
    );
    let frames: Vec<PathBuf> = (1..=3).map(|k| dir.join(format!("frame_{k:05}.png"))).collect();
    for f in &frames {
        assert!(f.is_file(), "no {}: {out}", f.display());
    }
    // Every frame shows the specimen (the pipelines compile before the first frame), and
    // it moves between them.
    for f in &frames {
        assert!(
            specimen_pixels(&pixels(f)) > 20_000,
            "{}: no specimen drawn",
            f.display()
        );
    }
    let (a, b) = (pixels(&frames[0]), pixels(&frames[2]));
    assert!(
        a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count() > 1000,
        "frames alike"
    );
    let have_ffmpeg = Command::new("sh")
        .args(["-c", "command -v ffmpeg"])
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        have_ffmpeg || std::env::var_os("CI").is_none(),
        "ffmpeg is missing under CI: .ci/run must install it"
    );
    let mp4 = dir.join("movie.mp4");
    if have_ffmpeg {
        assert!(mp4.metadata().is_ok_and(|m| m.len() > 1000), "no MP4: {out}");
    } else {
        assert!(out.contains("no ffmpeg on the PATH"), "{out}");
    }
    let _ = std::fs::remove_dir_all(dir);
}
