//! Contract: text and messages. A string given through `--set` or a sweep override — any
//! Unicode — comes back unchanged in `summary.json` and the run's log, as it does from a scene
//! file; and when the second of two overrides of one field is bad, the message names that one.

mod common;

use common::{bin, read, scene, summary, text, tmp};

const NAME: &str = "Rt=0.08 µm Riß ✓ \"quoted\"";

#[test]
fn a_unicode_name_through_set_comes_back_unchanged() {
    let dir = tmp("text", "set");
    let o = bin()
        .args(["run", "--quiet"])
        .arg(scene("pulled_bar.ron"))
        .arg("--out")
        .arg(&dir)
        .args(["--set", "run=Steps(10)"])
        .arg("--set")
        .arg(format!("name=\"{}\"", NAME.replace('"', "\\\"")))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(summary(&dir)["scene"], NAME);
    assert!(read(&dir, "scene.ron").contains("Rt=0.08 µm Riß ✓"));
    assert!(read(&dir, "run.log").contains(NAME), "{}", read(&dir, "run.log"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_unicode_name_through_a_sweep_override_comes_back_unchanged() {
    let dir = tmp("text", "sweep");
    std::fs::create_dir_all(&dir).unwrap();
    let sweep = dir.join("sweep.ron");
    std::fs::write(
        &sweep,
        format!(
            r#"(scene: "{}", fixed: ["run=Steps(10)"], parameters: [("name", ["\"Riß ✓\"", "\"µm\""])])"#,
            scene("pulled_bar.ron").display()
        ),
    )
    .unwrap();
    let o = bin()
        .arg("sweep")
        .arg(&sweep)
        .arg("--out")
        .arg(dir.join("out"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(summary(&dir.join("out/case-000"))["scene"], "Riß ✓");
    assert_eq!(summary(&dir.join("out/case-001"))["scene"], "µm");
    assert!(read(&dir.join("out"), "sweep.csv").contains("\"\"\"Riß ✓\"\"\""));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_second_of_two_overrides_of_a_field_is_the_one_blamed() {
    let o = bin()
        .arg("check")
        .arg(scene("pulled_bar.ron"))
        .args(["--set", "time_step.safety=0.2", "--set", "time_step.safety=1.5"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("--set time_step.safety=1.5: time_step.safety"),
        "{}",
        text(&o)
    );
    let o = bin()
        .arg("check")
        .arg(scene("pulled_bar.ron"))
        .args(["--set", "time_step.safety=0.2", "--set", "time_step.safety=\"fast\""])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("--set time_step.safety=\"fast\": wrong type"),
        "{}",
        text(&o)
    );
}
