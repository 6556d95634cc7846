//! Contract (issue 5): `shellcrack report fracture --quick --out DIR` runs the plate crack
//! validation at two speeds (v/c_R = 0.4 and 0.5, a 15 × 20 mm plate) and writes a Markdown
//! table, the numbers as CSV and a PNG plot; at those two speeds the DEM ratio G_ID/G_I0 lies
//! within 0.05 of Freund's 1 − v/c_R (measured: −0.043 and −0.023).

use std::process::Command;

#[test]
fn quick_fracture_report_writes_its_outputs_within_the_bound() {
    let out = std::env::temp_dir().join(format!("shellcrack-report-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_shellcrack")).args(["report", "fracture", "--quick", "--out"]).arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(out.join("fracture.md")).unwrap();
    assert!(md.contains("| v/c_R | G_ID/G_I0 | 1 − v/c_R |") && md.contains("fracture_plate.png"), "{md}");
    let csv = std::fs::read_to_string(out.join("fracture_plate.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv.lines().skip(1).map(|l| l.split(',').map(|c| c.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 2, "{csv}");
    for r in &rows {
        let (v, ratio, reference) = (r[0], r[1], r[2]);
        assert!((reference - (1.0 - v)).abs() < 1e-12);
        assert!((ratio - reference).abs() < 0.05, "v/c_R = {v}: ratio {ratio} vs {reference}");
    }
    // Falls with speed.
    assert!(rows[1][1] < rows[0][1]);
    let png = image::open(out.join("fracture_plate.png")).unwrap().to_rgb8();
    assert_eq!(png.dimensions(), (1000, 700));
    // Not blank: the axes, the reference line and the markers are drawn.
    let dark = png.pixels().filter(|p| p.0.iter().all(|&c| c < 120)).count();
    assert!(dark > 2000, "plot looks empty: {dark} dark pixels");
}
