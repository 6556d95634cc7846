//! Contract (issue 4): `shellcrack report elastic --quick --out DIR` runs the elastic
//! validations (clamped circular plate at 1, 2 and 3 elements through, by the static solver
//! and by damped relaxation at two time-step safety factors, and at 2 through with the wall
//! calibration; a pulse in a bar at two safety factors; the Rt = 0.08 sphere between rigid
//! caps, bulk and wall calibrations; the graded bar) and writes `elastic.md` (a table per case),
//! `elastic.csv` (one row per run) and `elastic.png` (error against wall time).
//!
//! What the numbers must show:
//! - with the bulk calibration, the clamped plate's error against Kirchhoff (+ Mindlin
//!   shear) shrinks as the thickness resolution grows, and is under 10 % at 3 elements
//!   through; at 2 through it is about −27 % (a plate two elements thick is 0.72 as stiff in
//!   its plane as the bulk lattice), checked against a band that catches a regression either
//!   way;
//! - with the wall calibration (issue 30: the beams set by a plate as thick as the wall) the
//!   clamped plate at 2 through is within 10 %, and the 2-through sphere is nearer Reissner
//!   than with the bulk calibration;
//! - the static solver and damped relaxation agree, and relaxation does not depend on the
//!   time-step safety factor;
//! - the bar's front speed matches `√(E_bar/ρ)` with the bar's own static modulus within 2 %
//!   at both safety factors (the dynamics is right; the gap to the bulk `√(E/ρ)` is the
//!   softness of a thin lattice, reported alongside).

use std::collections::HashMap;
use std::process::Command;

/// One CSV row by column name.
fn rows(csv: &str) -> Vec<HashMap<String, String>> {
    let mut lines = csv.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| head.iter().cloned().zip(l.split(',').map(String::from)).collect())
        .collect()
}

fn num(r: &HashMap<String, String>, k: &str) -> f64 {
    r[k].parse().unwrap_or_else(|_| panic!("{k} = {:?}", r[k]))
}

#[test]
fn quick_elastic_report_writes_its_outputs_and_converges() {
    let out = std::env::temp_dir().join(format!("shellcrack-elastic-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_shellcrack"))
        .args(["report", "elastic", "--quick", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(!stderr.contains("did not finish"), "{stderr}");

    let md = std::fs::read_to_string(out.join("elastic.md")).unwrap();
    for section in [
        "## plate_clamped",
        "## bar_pulse",
        "## sphere_rt080",
        "| through | calibration | method | safety | elements | beams | dt [s] | steps | wall time [s] | E [Pa] | ν | analytic | DEM | error |",
        "elastic.png",
    ] {
        assert!(md.contains(section), "{section} missing from\n{md}");
    }
    // Every table's header row is followed by its rule.
    let lines: Vec<&str> = md.lines().collect();
    for (k, _) in lines.iter().enumerate().filter(|(_, l)| l.starts_with("| through")) {
        assert!(
            lines.get(k + 1).is_some_and(|n| n.starts_with("|---")),
            "table header without its rule at line {k}:\n{md}"
        );
    }
    let csv = std::fs::read_to_string(out.join("elastic.csv")).unwrap();
    let rows = rows(&csv);
    assert_eq!(rows.len(), 17, "{csv}");
    // The shares of energy back (nothing expected: their error is the share) apart, every row
    // compares a positive DEM value with its positive reference.
    let shares = ["uniform_bar_backscatter", "graded_bar_reflection"];
    for r in rows.iter().filter(|r| !shares.contains(&r["case"].as_str())) {
        let (analytic, dem, error) = (num(r, "analytic"), num(r, "dem"), num(r, "error_1"));
        assert!(analytic > 0.0 && dem > 0.0 && num(r, "wall_time_s") > 0.0, "{r:?}");
        assert!((error - (dem - analytic) / analytic).abs() < 1e-5, "{r:?}");
        // A static run has no time step, a dynamic one has one.
        assert_eq!(r["method"] == "static", r["dt_s"].is_empty(), "{r:?}");
    }
    let find = |case: &str, calibration: &str, method: &str, n: f64| -> f64 {
        let r = rows
            .iter()
            .find(|r| {
                r["case"] == case
                    && r["calibration"] == calibration
                    && r["method"] == method
                    && num(r, "through_1") == n
            })
            .unwrap_or_else(|| panic!("no {case} {calibration} {method} {n} in\n{csv}"));
        num(r, "error_1")
    };
    let plate = |method: &str, n: f64| find("plate_clamped", "bulk", method, n);
    let (e1, e2, e3) = (plate("static", 1.0), plate("static", 2.0), plate("static", 3.0));
    assert!(
        e1.abs() > e2.abs() && e2.abs() > e3.abs(),
        "plate errors {e1} {e2} {e3} do not shrink with resolution"
    );
    assert!(e3.abs() < 0.10, "3 through: {e3}");
    assert!(
        (-0.32..-0.22).contains(&e2),
        "2 through: {e2} left the measured band around −0.27"
    );
    // The wall calibration: the clamped plate within 10 % at 2 through, the sphere nearer.
    let wall = find("plate_clamped", "wall", "static", 2.0);
    assert!(wall.abs() < 0.10, "wall-calibrated plate at 2 through: {wall}");
    let (sphere_bulk, sphere_wall) = (
        find("sphere_rt080", "bulk", "static", 2.0),
        find("sphere_rt080", "wall", "static", 2.0),
    );
    assert!(
        sphere_wall.abs() < sphere_bulk.abs(),
        "sphere at 2 through: wall {sphere_wall}, bulk {sphere_bulk}"
    );
    // Relaxation at both safety factors lands on the static answer.
    let relaxed: Vec<f64> = rows
        .iter()
        .filter(|r| r["case"] == "plate_clamped" && r["method"] == "relax")
        .map(|r| num(r, "dem"))
        .collect();
    let stat = rows
        .iter()
        .find(|r| r["case"] == "plate_clamped" && r["method"] == "static" && num(r, "through_1") == 1.0)
        .map(|r| num(r, "dem"))
        .unwrap();
    assert_eq!(relaxed.len(), 2);
    for d in relaxed {
        assert!((d - stat).abs() < 1e-3 * stat, "relaxed {d} vs static {stat}");
    }
    // The bar: the dynamics against the bar's own modulus, at both safety factors.
    let bars: Vec<_> = rows
        .iter()
        .filter(|r| r["case"] == "bar_pulse" && num(r, "through_1") == 4.0)
        .collect();
    assert_eq!(bars.len(), 2);
    for b in &bars {
        assert!(num(b, "specimen_error_1").abs() < 0.02, "{b:?}");
    }
    assert!(
        (num(bars[0], "dem") - num(bars[1], "dem")).abs() < 5e-3 * num(bars[0], "dem"),
        "front speed depends on the time step: {bars:?}"
    );

    // The graded bar (issue 30, lever 3): the calibration holds across the size change (its
    // static modulus near the series of the uniform bars' own; 10 %: the 5.1 % measured is
    // not yet explained), the pulse runs at each part's own rod speed (the 5 % for
    // wave speeds) and the size change reflects under 2 % of it (the bound).
    let one = |case: &str| -> Vec<&std::collections::HashMap<String, String>> {
        rows.iter().filter(|r| r["case"] == case).collect()
    };
    let modulus = one("graded_bar_modulus");
    assert_eq!(modulus.len(), 1);
    assert!(num(modulus[0], "error_1").abs() < 0.10, "{modulus:?}");
    let speeds = one("graded_bar_speed");
    assert_eq!(speeds.len(), 2, "{speeds:?}");
    for s in &speeds {
        assert!(num(s, "error_1").abs() < 0.05, "{s:?}");
    }
    let (back, reflected) = (one("uniform_bar_backscatter"), one("graded_bar_reflection"));
    assert!((0.0..0.2).contains(&num(back[0], "dem")), "{back:?}");
    assert!((num(back[0], "dem") - num(back[0], "error_1")).abs() < 1e-5, "{back:?}");
    assert!(num(reflected[0], "dem").abs() < 0.02, "{reflected:?}");

    let png = image::open(out.join("elastic.png")).unwrap().to_rgb8();
    assert_eq!(png.dimensions(), (1000, 700));
    let coloured = png
        .pixels()
        .filter(|p| p.0.iter().max().unwrap() - p.0.iter().min().unwrap() > 60)
        .count();
    assert!(coloured > 1000, "plot shows no coloured lines: {coloured} pixels");
}
