//! Contract (issues 5 and 13): `shellcrack report fracture --quick --out DIR` measures the
//! lattice's wave speeds (2 through, held to its plane) and runs the K-field plate of
//! `scenes/plate_kfield.ron` at 2 elements through and two speeds (v/c_R = 0.3 and 0.6; one
//! pre-load and one quasi-static growth shared by both), and writes a Markdown table, the
//! numbers as CSV and a PNG plot; and c_R along the cut wall of the Rt = 0.08 sphere. At 2 through the ratio lies below Freund's exact g(v) (a
//! lattice deficit that falls with the resolution: `report fracture` without `--quick`), by
//! less than 0.2 (measured −0.07 and −0.15); it falls with the speed. The measured wave speeds
//! lie between 0.6 and 1.05 of the calibrated ones (measured 0.75–0.91). `--resume` takes a
//! finished series back from its `series/<key>.json`, and gives the same table.

use std::process::Command;

#[test]
fn quick_fracture_report_writes_its_outputs_within_the_bound() {
    let out = std::env::temp_dir().join(format!("shellcrack-report-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_shellcrack"))
        .args(["report", "fracture", "--quick", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(out.join("fracture.md")).unwrap();
    assert!(
        md.contains("| v/c_R | G_ID/G_I0 | reference | difference |")
            && md.contains("fracture_plate.png")
            && md.contains("wave speeds"),
        "{md}"
    );
    let csv = std::fs::read_to_string(out.join("fracture_plate.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
    };
    let rows: Vec<Vec<String>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 2, "{csv}");
    let num = |r: &Vec<String>, name: &str| -> f64 { r[col(name)].parse().unwrap() };
    for r in &rows {
        assert_eq!(r[col("series")], "kfield_2_through");
        assert_eq!(r[col("thickness_ratio_1")], "", "a plate has no thickness ratio");
        let (v, ratio, g) = (num(r, "speed_over_c_R_1"), num(r, "ratio_1"), num(r, "reference_1"));
        assert!(
            (g - shellcrack::fracture::reference::freund_g(v, 0.25)).abs() < 1e-3,
            "the reference is g(v) in plane strain: {g}"
        );
        assert!(
            ratio < g && ratio > g - 0.2,
            "v/c_R = {v}: ratio {ratio} against g = {g}"
        );
        assert!((num(r, "difference_1") - (ratio - g)).abs() < 1e-5);
    }
    assert!(
        num(&rows[1], "ratio_1") < num(&rows[0], "ratio_1"),
        "falls with the speed"
    );
    // Each speed's curve over the crack length, from a_0 to the end of its run.
    let curves = std::fs::read_to_string(out.join("curves_kfield_2_through.csv")).unwrap();
    assert!(curves.starts_with("speed_over_c_R_1,a_m,t_s,D_J,"), "{curves}");
    for v in ["0.3", "0.6"] {
        let n = curves.lines().filter(|l| l.split(',').next() == Some(v)).count();
        assert!(n >= 3, "{n} rows at v/c_R = {v}:\n{curves}");
    }
    // The wave speeds: P, S and Rayleigh of the 2-through plate held to its plane, and
    // Rayleigh along the cut wall of the Rt = 0.08 sphere.
    let waves = std::fs::read_to_string(out.join("waves.csv")).unwrap();
    let wheader: Vec<&str> = waves.lines().next().unwrap().split(',').collect();
    let wcol = |name: &str| wheader.iter().position(|h| *h == name).unwrap();
    let wrows: Vec<Vec<&str>> = waves.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(wrows.len(), 4, "{waves}");
    let bodies: Vec<&str> = wrows.iter().map(|w| w[wcol("body")]).collect();
    assert_eq!(bodies, ["plate", "plate", "plate", "shell_rt080"], "{waves}");
    for w in &wrows {
        let rel: f64 = w[wcol("speed_over_calibrated_1")].parse().unwrap();
        assert!((0.6..1.05).contains(&rel), "{w:?}");
    }
    let png = image::open(out.join("fracture_plate.png")).unwrap().to_rgb8();
    assert_eq!(png.dimensions(), (1000, 700));
    // Not blank: the axes, the reference lines and the markers are drawn.
    let dark = png.pixels().filter(|p| p.0.iter().all(|&c| c < 120)).count();
    assert!(dark > 2000, "plot looks empty: {dark} dark pixels");
    // --resume takes the finished series from series/<key>.json and writes the same table;
    // --only waves skips the series.
    let o = Command::new(env!("CARGO_BIN_EXE_shellcrack"))
        .args([
            "report",
            "fracture",
            "--quick",
            "--resume",
            "--only",
            "kfield_2_through",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("series 1/1: K-field, 2 through: taken from") && !err.contains("waves:"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(out.join("fracture_plate.csv")).unwrap(), csv);
}

/// A speed series (one pre-load, the crack stage from it at each speed, one quasi-static
/// growth shared by all speeds) gives each speed the ratio of a plain run of the whole scene
/// at that speed with its own growth.
#[test]
fn speed_series_matches_separate_runs() {
    use shellcrack::runner::{HeadlessOptions, run_headless};
    use shellcrack::scene::{build_scene, parse_scene};
    use shellcrack::studies::report::fracture::{CrackRun, Reference, SeriesPlan, speed_series};
    use std::path::Path;
    let scene = include_str!("../scenes/plate_crack.ron");
    let small: Vec<String> = [
        "geometry.domain=Plate(size: (10e-3, 12e-3), thickness: 1e-3)",
        "groups.2.region=Slab(axis: Y, min: 11.5e-3, max: 1.0)",
        "crack.path=Plane(start: (0.0, 6e-3, 0.0), normal: (0.0, 1.0, 0.0), direction: (1.0, 0.0, 0.0))",
        "crack.initial_length=3e-3",
        "stages.2=Crack(Duration(6e-6))",
        "crack.static_increments=3",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let plan = SeriesPlan {
        key: "t".into(),
        label: "test".into(),
        scene,
        file: "plate_crack.ron",
        overrides: small.clone(),
        speeds: vec![0.3, 0.6],
        run: CrackRun::AsScene,
        reference: Reference::None,
    };
    let series = speed_series(&plan, None, &|_| {}).unwrap();
    assert_eq!(series.points.len(), 2);
    for p in &series.points {
        let mut o = small.clone();
        o.push(format!("crack.speed=Fraction({})", p.speed_over_c_r));
        let run = run_headless(
            build_scene(&parse_scene(scene, Path::new("plate_crack.ron"), &o).unwrap()).unwrap(),
            &HeadlessOptions::default(),
        );
        let f = run.fracture.unwrap();
        eprintln!(
            "v/c_R = {}: series {:.5} (G_ID {:.4}, G_I0 {:.4}), separate {:.5} (G_ID {:.4}, G_I0 {:.4})",
            p.speed_over_c_r, p.ratio, p.g_id, p.g_i0, f.ratio, f.g_id, f.g_i0
        );
        assert_eq!(p.window, f.window);
        // The same dynamics from the same pre-load: G_ID to rounding.
        assert!(
            (p.g_id - f.g_id).abs() <= 1e-9 * f.g_id.abs(),
            "G_ID {} vs {}",
            p.g_id,
            f.g_id
        );
        // The same equilibria at the window's ends, reached from other crack lengths.
        assert!(
            (p.g_i0 - f.g_i0).abs() <= 1e-3 * f.g_i0.abs(),
            "G_I0 {} vs {}",
            p.g_i0,
            f.g_i0
        );
    }
    assert!(series.points[1].ratio < series.points[0].ratio);
}

/// The rows of a report CSV file without its wall-time columns.
fn rows_without_wall_times(path: &std::path::Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect::<Vec<_>>());
    let header = lines.next().unwrap();
    lines
        .map(|row| {
            row.into_iter()
                .zip(&header)
                .filter(|(_, h)| !h.ends_with("wall_time_s"))
                .map(|(c, _)| c)
                .collect()
        })
        .collect()
}

#[test]
fn a_series_cut_off_goes_on_where_it_stopped_to_the_same_rows() {
    let root = std::env::temp_dir().join(format!("shellcrack-report-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let report = |out: &std::path::Path, resume: bool| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_shellcrack"));
        c.args(["report", "fracture", "--quick", "--only", "kfield_2_through", "--out"])
            .arg(out);
        if resume {
            c.arg("--resume");
        }
        c
    };
    let whole = root.join("whole");
    let o = report(&whole, false).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        !whole.join("series/kfield_2_through").exists(),
        "the kept states go with the series saved"
    );
    // Cut off by a signal once its first speed has ended: a state at the crack's start and that
    // speed's end are kept, and the run stops with exit code 130.
    let cut = root.join("cut");
    let child = report(&cut, false)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let first = cut.join("series/kfield_2_through/v0.3/done.bin");
    let t = std::time::Instant::now();
    while !first.exists() && t.elapsed().as_secs() < 300 {
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let _ = Command::new("kill").args(["-INT", &child.id().to_string()]).status();
    let o = child.wait_with_output().unwrap();
    let said = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{said}");
    assert!(said.contains("--resume"), "{said}");
    assert!(cut.join("series/kfield_2_through/preload/done.bin").exists());
    assert!(
        !cut.join("fracture_plate.csv").exists() || rows_without_wall_times(&cut.join("fracture_plate.csv")).is_empty()
    );
    // Resumed, it takes up what it kept and ends with the rows of the run never stopped.
    let o = report(&cut, true).output().unwrap();
    let said = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{said}");
    assert!(
        said.contains("state at the crack's start taken from the run cut off"),
        "{said}"
    );
    assert!(said.contains("v/c_R = 0.3: taken from the run cut off"), "{said}");
    assert_eq!(
        rows_without_wall_times(&cut.join("fracture_plate.csv")),
        rows_without_wall_times(&whole.join("fracture_plate.csv"))
    );
    std::fs::remove_dir_all(&root).unwrap();
}
