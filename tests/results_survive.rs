//! Contract: results survive every fault, and none is silently wrong. A checkpoint carries a
//! CRC-32 over its bytes and one with any byte changed is refused (exit 2, "damaged"), never
//! resumed; `--resume` refuses a folder whose `scene.ron` is not the checkpoint's scene and
//! names the field; a full disk stops the run with an I/O error (exit 1) that says so, leaves
//! no `*.tmp` and the previous checkpoint as it was, and `summary.json` says why; SIGINT and
//! SIGTERM during the quasi-static growth stop it at the next increment, a second signal
//! sooner, and both leave `summary.json` (interrupted) and a checkpoint that `--resume` runs to
//! the same results; SIGKILL at any moment leaves a folder that `--resume` continues from its
//! last whole checkpoint to the bits of a run never stopped; and one run writes a folder at a
//! time (a second, with `--force` or not, is refused with exit 1 and the first one's pid).

mod common;

use common::{bin, read, scene, signal, spawn, summary, text, tmp, wait_for};
use shellcrack::runner::recorders::checkpoint::{self, CHECKPOINT_FILE};
use std::path::Path;
use std::process::Output;

/// A small crack run (the strip plate, a short crack, 16 increments of the growth).
const PLATE: [&str; 4] = [
    "--set",
    "crack.static_increments=16",
    "--set",
    "stages.2=Crack(Duration(8e-6))",
];

/// `run` of `scene_file` into `out` with `args`.
fn run(scene_file: &str, out: &Path, args: &[&str]) -> Output {
    bin()
        .args(["run", "--quiet"])
        .arg(scene(scene_file))
        .arg("--out")
        .arg(out)
        .args(args)
        .output()
        .unwrap()
}

fn resume(dir: &Path) -> Output {
    bin().args(["run", "--quiet", "--resume"]).arg(dir).output().unwrap()
}

/// A folder left by a run of random_box (20 000 steps, a few seconds, checkpoints every 500)
/// stopped by SIGINT, with its checkpoint.
fn interrupted_box(name: &str) -> std::path::PathBuf {
    let dir = tmp("survive", name);
    let mut child = spawn(
        bin()
            .args(["run", "--quiet"])
            .arg(scene("random_box.ron"))
            .arg("--out")
            .arg(&dir)
            .args(["--set", "run=Steps(20000)", "--set", "record.every=50"])
            .args(["--set", "record.checkpoint=Steps(500)"]),
    );
    wait_for(|| read(&dir, "energies.csv").lines().count() > 4, 60, "rows streamed");
    signal(&child, "INT");
    assert_eq!(child.wait().unwrap().code(), Some(130));
    assert!(dir.join(CHECKPOINT_FILE).is_file());
    dir
}

#[test]
fn a_checkpoint_with_any_byte_changed_is_refused_and_never_resumed() {
    // Every byte of a small checkpoint, flipped in turn, in the library's reader.
    let whole = tmp("survive", "flip-all");
    let built = shellcrack::scene::build_scene(
        &shellcrack::scene::load_scene(&scene("pulled_bar.ron"), &["run=Steps(200)".to_string()]).unwrap(),
    )
    .unwrap();
    std::fs::create_dir_all(&whole).unwrap();
    let options = shellcrack::runner::HeadlessOptions {
        checkpoint: Some(shellcrack::runner::Checkpointing {
            dir: whole.clone(),
            scene_file: "pulled_bar.ron".into(),
            scene: "(version: 1)".into(),
        }),
        stop_at_step: Some(100),
        ..Default::default()
    };
    let _ = shellcrack::runner::run_headless(built, &options);
    let path = whole.join(CHECKPOINT_FILE);
    let bytes = std::fs::read(&path).unwrap();
    assert!(checkpoint::read(&path).is_ok());
    for k in 0..bytes.len() {
        let mut b = bytes.clone();
        b[k] ^= 0x10;
        std::fs::write(&path, &b).unwrap();
        let e = checkpoint::read(&path).expect_err(&format!("byte {k} of {} flipped, and read", bytes.len()));
        assert_eq!(e.kind(), shellcrack::error::Kind::Input);
        let m = e.to_string();
        assert!(
            m.contains("damaged") || m.contains("not a shellcrack checkpoint"),
            "byte {k}: {m}"
        );
    }
    // Through the command line: an f64 of the state flipped, and a block of 0xFF.
    let dir = interrupted_box("flip-cli");
    let bytes = std::fs::read(dir.join(CHECKPOINT_FILE)).unwrap();
    for (at, len, value) in [(bytes.len() / 2, 1, 0x01u8), (bytes.len() / 3, 64, 0xff)] {
        let mut b = bytes.clone();
        b[at..at + len]
            .iter_mut()
            .for_each(|x| *x = if len == 1 { *x ^ value } else { value });
        std::fs::write(dir.join(CHECKPOINT_FILE), &b).unwrap();
        let o = resume(&dir);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(text(&o).contains("damaged"), "{}", text(&o));
        assert_eq!(
            summary(&dir)["status"],
            "interrupted",
            "nothing resumed, nothing written"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&whole);
}

#[test]
fn resume_refuses_a_folder_whose_scene_is_not_the_checkpoints() {
    let dir = interrupted_box("scene-changed");
    let file = dir.join("scene.ron");
    let original = std::fs::read_to_string(&file).unwrap();
    std::fs::write(&file, original.replace("amplitude: 0.01", "amplitude: 0.02")).unwrap();
    let o = resume(&dir);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("`initial[0].Random.amplitude`") && text(&o).contains("0.02 here, 0.01 in the checkpoint"),
        "{}",
        text(&o)
    );
    // Put back, it resumes.
    std::fs::write(&file, original).unwrap();
    let o = resume(&dir);
    assert!(o.status.success(), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_full_disk_stops_the_run_with_an_io_error_and_keeps_the_last_checkpoint() {
    // Writes into /dev/full fail as a full disk does (ENOSPC): the next checkpoint's
    // temporary file is made to point there.
    if !Path::new("/dev/full").exists() {
        return; // not Linux
    }
    let dir = interrupted_box("disk-full");
    let before = std::fs::read(dir.join(CHECKPOINT_FILE)).unwrap();
    let tmp_file = dir.join(format!("{CHECKPOINT_FILE}.tmp"));
    std::os::unix::fs::symlink("/dev/full", &tmp_file).unwrap();
    // The next checkpoint, 500 steps after the resumed one, cannot be written.
    let o = resume(&dir);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(
        text(&o).contains("checkpoint.bin.tmp") && text(&o).contains("the disk is full"),
        "{}",
        text(&o)
    );
    assert!(
        !tmp_file.exists() && std::fs::symlink_metadata(&tmp_file).is_err(),
        "no *.tmp left"
    );
    assert_eq!(
        std::fs::read(dir.join(CHECKPOINT_FILE)).unwrap(),
        before,
        "the last checkpoint as it was"
    );
    let s = summary(&dir);
    assert_eq!(s["status"], "failed");
    assert!(s["message"].as_str().unwrap().contains("the disk is full"), "{s}");
    // A CSV file that cannot be written: the same.
    let csv = tmp("survive", "disk-full-csv");
    std::fs::create_dir_all(&csv).unwrap();
    std::os::unix::fs::symlink("/dev/full", csv.join("energies.csv")).unwrap();
    let o = run("pulled_bar.ron", &csv, &["--force", "--set", "run=Steps(200)"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("energies.csv: the disk is full"), "{}", text(&o));
    assert_eq!(summary(&csv)["status"], "failed");
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&csv);
}

/// A crack run of the strip plate stopped by `signals` (sent 30 ms apart) once its growth has
/// begun; returns its folder and how it ended.
fn stopped_in_the_growth(name: &str, signals: &[&str]) -> (std::path::PathBuf, Output) {
    let dir = tmp("survive", name);
    let mut cmd = bin();
    cmd.args(["run", "--quiet"])
        .arg(scene("plate_crack.ron"))
        .arg("--out")
        .arg(&dir)
        .args(PLATE);
    let child = spawn(&mut cmd);
    // The crack stage's line is logged when it ends: the growth begins.
    wait_for(|| read(&dir, "run.log").contains("crack: "), 120, "the crack stage");
    for s in signals {
        signal(&child, s);
        std::thread::sleep(std::time::Duration::from_millis(30));
    }
    let o = child.wait_with_output().unwrap();
    (dir, o)
}

#[test]
fn a_signal_in_the_growth_stops_it_and_leaves_a_checkpoint_that_runs_it_again() {
    let whole = tmp("survive", "growth-whole");
    let o = run("plate_crack.ron", &whole, &PLATE);
    assert!(o.status.success(), "{}", text(&o));
    for (name, signals) in [
        ("growth-int", vec!["INT"]),
        ("growth-int-twice", vec!["INT", "INT"]),
        ("growth-term", vec!["TERM"]),
    ] {
        let (dir, o) = stopped_in_the_growth(name, &signals);
        assert_eq!(o.status.code(), Some(130), "{name}: {}", text(&o));
        let s = summary(&dir);
        assert_eq!(s["status"], "interrupted", "{name}");
        let m = s["message"].as_str().unwrap();
        assert!(
            m.contains("quasi-static growth") && m.contains("--resume"),
            "{name}: {m}"
        );
        assert!(dir.join(CHECKPOINT_FILE).is_file(), "{name}");
        let o = resume(&dir);
        assert!(o.status.success(), "{name}: {}", text(&o));
        for f in ["energies.csv", "fracture.csv"] {
            assert!(
                read(&dir, f) == read(&whole, f),
                "{name}: {f} differs from the whole run's"
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
    let _ = std::fs::remove_dir_all(&whole);
}

#[test]
fn killed_at_random_moments_a_run_resumes_to_the_bits_of_one_never_stopped() {
    let args = [
        "--set",
        "run=Steps(12000)",
        "--set",
        "record.every=20",
        "--set",
        "record.checkpoint=Steps(150)",
    ];
    let whole = tmp("survive", "kill-whole");
    let t = std::time::Instant::now();
    let o = run("random_box.ron", &whole, &args);
    let wall = t.elapsed().as_secs_f64();
    assert!(o.status.success(), "{}", text(&o));
    // Moments spread over the run's whole life, from a fixed seed (a linear congruential
    // sequence), so that a failure repeats.
    let mut seed = 0x2545_f491_u64;
    for k in 0..5 {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let at = wall * (0.1 + 0.8 * ((seed >> 33) as f64 / (1u64 << 31) as f64));
        let dir = tmp("survive", &format!("kill-{k}"));
        let mut cmd = bin();
        cmd.args(["run", "--quiet"])
            .arg(scene("random_box.ron"))
            .arg("--out")
            .arg(&dir)
            .args(args);
        let mut child = spawn(&mut cmd);
        std::thread::sleep(std::time::Duration::from_secs_f64(at));
        signal(&child, "KILL");
        let _ = child.wait();
        if !dir.join(CHECKPOINT_FILE).exists() {
            // Killed before its first checkpoint, or after its end: nothing to resume, and
            // `--resume` says so.
            let o = resume(&dir);
            let done = summary_status(&dir) == Some("completed".into());
            assert!(
                done || o.status.code() == Some(2),
                "kill {k} at {at:.2} s: {}",
                text(&o)
            );
            continue;
        }
        let o = resume(&dir);
        assert!(o.status.success(), "kill {k} at {at:.2} s: {}", text(&o));
        assert!(
            read(&dir, "energies.csv") == read(&whole, "energies.csv"),
            "kill {k} at {at:.2} s: the resumed energies differ"
        );
        let (a, b) = (summary(&dir), summary(&whole));
        for key in ["steps", "energies", "energy_balance_error", "status"] {
            assert_eq!(a[key], b[key], "kill {k}: {key}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
    let _ = std::fs::remove_dir_all(&whole);
}

/// The status of `dir/summary.json`, if there is one.
fn summary_status(dir: &Path) -> Option<String> {
    let s: serde_json::Value = serde_json::from_str(&read(dir, "summary.json")).ok()?;
    s["status"].as_str().map(String::from)
}

#[test]
fn one_run_writes_a_folder_at_a_time() {
    let dir = tmp("survive", "lock");
    let mut first = spawn(
        bin()
            .args(["run", "--quiet"])
            .arg(scene("random_box.ron"))
            .arg("--out")
            .arg(&dir)
            .args(["--set", "run=Steps(200000)"]),
    );
    wait_for(|| read(&dir, "energies.csv").lines().count() > 1, 60, "the first run");
    for force in [false, true] {
        let mut args = vec!["--set", "run=Steps(10)"];
        if force {
            args.push("--force");
        }
        let o = run("pulled_bar.ron", &dir, &args);
        assert_eq!(o.status.code(), Some(1), "force {force}: {}", text(&o));
        assert!(
            text(&o).contains(&format!("pid {}", first.id())) && text(&o).contains("one run per output folder"),
            "{}",
            text(&o)
        );
    }
    assert!(
        read(&dir, "scene.ron").contains("random_box"),
        "the first run's files are untouched"
    );
    let o = resume(&dir);
    assert_eq!(o.status.code(), Some(1), "a resume too: {}", text(&o));
    signal(&first, "INT");
    assert_eq!(first.wait().unwrap().code(), Some(130));
    // Once it has ended, the folder is free again.
    let o = run("pulled_bar.ron", &dir, &["--force", "--set", "run=Steps(10)"]);
    assert!(o.status.success(), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&dir);
}
