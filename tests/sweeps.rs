//! Contract: sweeps. A finished case is known by the hash of its resolved scene, kept with its
//! results: a sweep whose values changed runs the changed cases again and keeps the others,
//! and `--combine` never lists an old result under new values. `--slurm` writes every path and
//! argument shell-quoted, so that a folder named with spaces, quotes or `$(…)` is a folder and
//! nothing else.

mod common;

use common::{bin, read, scene, summary, text, tmp};
use std::path::Path;

/// A sweep of pulled_bar over run lengths `steps`, written to `file`.
fn sweep_file(file: &Path, steps: &[u32]) {
    let values: Vec<String> = steps.iter().map(|s| format!("\"Steps({s})\"")).collect();
    std::fs::write(
        file,
        format!(
            r#"(scene: "{}", parameters: [("run", [{}])])"#,
            scene("pulled_bar.ron").display(),
            values.join(", ")
        ),
    )
    .unwrap();
}

fn sweep(file: &Path, out: &Path, args: &[&str]) -> std::process::Output {
    bin()
        .arg("sweep")
        .arg(file)
        .arg("--out")
        .arg(out)
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn a_changed_value_reruns_its_case_and_an_old_result_is_never_listed_under_it() {
    let dir = tmp("sweeps", "changed");
    std::fs::create_dir_all(&dir).unwrap();
    let (file, out) = (dir.join("sweep.ron"), dir.join("out"));
    sweep_file(&file, &[20, 30]);
    let o = sweep(&file, &out, &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(summary(&out.join("case-001"))["steps"], 30);
    // The second value changed: combined before it runs, case-001 has no result.
    sweep_file(&file, &[20, 40]);
    let o = sweep(&file, &out, &["--combine"]);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(text(&o).contains("case-001 (not run)"), "{}", text(&o));
    let table = read(&out, "sweep.csv");
    let row = table.lines().find(|l| l.starts_with("case-001")).unwrap();
    assert!(row.contains("Steps(40)") && row.contains(",not run,"), "{table}");
    // Run again: the changed case alone.
    let o = sweep(&file, &out, &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("1 cases run, 1 already done"), "{}", text(&o));
    assert_eq!(summary(&out.join("case-001"))["steps"], 40);
    assert_eq!(summary(&out.join("case-000"))["steps"], 20);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_slurm_script_quotes_every_path() {
    let dir = tmp("sweeps", "slurm");
    let hostile = dir.join("a b's \"c\" $(touch PWNED) `touch PWNED2`");
    std::fs::create_dir_all(&hostile).unwrap();
    let file = hostile.join("sweep.ron");
    sweep_file(&file, &[20, 30]);
    let out = hostile.join("out $(touch PWNED3)");
    let o = sweep(&file, &out, &["--slurm"]);
    assert!(o.status.success(), "{}", text(&o));
    // The task script run as Slurm would run task 1 of the array.
    let run = std::process::Command::new("bash")
        .arg(out.join("sweep.slurm"))
        .current_dir(&dir)
        .env("SLURM_ARRAY_TASK_ID", "1")
        .env("SLURM_ARRAY_JOB_ID", "7")
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", text(&run));
    assert_eq!(summary(&out.join("case-001"))["steps"], 30);
    assert!(
        out.join("slurm-7_1.out").is_file(),
        "the task's output beside its cases"
    );
    for f in ["PWNED", "PWNED2", "PWNED3"] {
        assert!(
            !dir.join(f).exists() && !hostile.join(f).exists(),
            "{f}: a path was run as a command"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
