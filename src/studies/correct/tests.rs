//! Hand-checked cases of `correct`: reading curves, choosing and interpolating them, the
//! uncertainties and the band, and the refusals.

use super::*;

fn point(series: &str, elements: usize, platens: f64, s: f64, eta: f64, window: f64) -> CurvePoint {
    CurvePoint {
        series: series.into(),
        elements,
        thickness_ratio: 0.08,
        platen_speed: platens,
        start_force: Some(800.0),
        start_work: None,
        speed_over_c_r: s,
        c_r: 800.0,
        eta_test: eta,
        // η_test grows linearly with the area to its full-extent value at 1e-4 m².
        extent: vec![[0.0, 0.0], [1e-4, eta]],
        window_ratio: window,
    }
}

/// A test of G_I0 1 kJ/m² that peaked at `force` [N], its crack area not given.
fn by_force(force: Option<f64>) -> TestLoad {
    TestLoad {
        g_i0: Some(1000.0),
        area: None,
        peak_force: force,
    }
}

/// The finest curve (η 0.9, 0.7, 0.4 at 0.1, 0.3, 0.5), a coarser one 0.1 below, and a
/// moving-platen curve at 1.5 m/s.
fn curves() -> Vec<CurvePoint> {
    let mut c = Vec::new();
    for (s, e) in [(0.1, 0.9), (0.3, 0.7), (0.5, 0.4)] {
        c.push(point("fine", 900, 0.0, s, e, e + 0.1));
        c.push(point("coarse", 100, 0.0, s, e - 0.1, e));
        c.push(point("moving", 900, 1.5, s, 0.5 * e, e));
    }
    c
}

#[test]
fn reads_a_reports_curves_with_their_extents_and_refuses_one_without_eta_test() {
    let dir = std::env::temp_dir().join(format!("shellcrack-correct-report-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = "series,elements,platen_speed_m_s,c_R_m_s,thickness_ratio_1,speed_over_c_R_1,ratio_1,eta_test_1\n\
               sphere_rt080_2_through,1,0,810.0,0.080000,0.1,0.4,0.3\n\
               sphere_rt080_2_through,1,0,810.0,0.080000,0.3,NaN,0.2\n\
               sphere_rt080_2_through,1,0,810.0,0.080000,0.5,0.1,\n\
               sphere_rt080_2_through_without_contact,9,0,800.0,0.080000,0.1,0.2,0.1\n\
               sphere_rt043_2_through_dynamic,5,1.53,790.0,0.043000,0.2,0.3,0.05\n";
    std::fs::write(dir.join("fracture_sphere.csv"), csv).unwrap();
    std::fs::write(
        dir.join("curves_sphere_rt080_2_through.csv"),
        "speed_over_c_R_1,a_m,A_m2,eta_test_1\n0.1,0,0,0\n0.1,1e-3,2e-6,0.3\n0.3,0,0,0\n",
    )
    .unwrap();
    let c = read_curves(&dir).unwrap();
    // The row without η_test and the series without face contact are left out.
    assert_eq!(c.len(), 3);
    assert_eq!(
        (
            c[0].series.as_str(),
            c[0].elements,
            c[0].eta_test,
            c[0].window_ratio,
            c[0].c_r
        ),
        ("sphere_rt080_2_through", 1, 0.3, 0.4, 810.0)
    );
    assert_eq!(c[0].extent, vec![[0.0, 0.0], [2e-6, 0.3]]);
    assert!(c[1].window_ratio.is_nan() && c[1].extent == vec![[0.0, 0.0]]);
    assert_eq!((c[2].platen_speed, c[2].thickness_ratio), (1.53, 0.043));
    assert!(c[2].extent.is_empty());
    // An older report, whose table has no eta_test_1: refused, the report to rerun named.
    std::fs::write(
        dir.join("fracture_sphere.csv"),
        "series,c_R_m_s,thickness_ratio_1,speed_over_c_R_1,ratio_1\nsphere_rt080_2_through,800,0.08,0.1,0.5\n",
    )
    .unwrap();
    let e = read_curves(&dir).unwrap_err().to_string();
    assert!(
        e.contains("no column eta_test_1") && e.contains("report fracture --only"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn interpolation_in_speed_and_area_by_hand() {
    let found = curves_for(&curves(), 0.08, None, &by_force(None)).unwrap();
    // Finest first, then the next finest; the moving-platen curve is not a static one.
    let names: Vec<&str> = found.by_resolution.iter().map(|g| g[0].series.as_str()).collect();
    assert_eq!(names, ["fine", "coarse"]);
    let fine = &found.by_resolution[0];
    // At 0.4 c_R, full extent: halfway between 0.7 and 0.4.
    let (e, ds, da) = interpolate(fine, 0.4, None).unwrap();
    assert!((e - 0.55).abs() < 1e-12 && (ds + 1.5).abs() < 1e-12 && da == 0.0);
    // At half the simulated area, half of it; dη/dA = 0.55 / 1e-4.
    let (e, _, da) = interpolate(fine, 0.4, Some(0.5e-4)).unwrap();
    assert!((e - 0.275).abs() < 1e-12 && (da - 0.55e4).abs() < 1e-6);
    let e = interpolate(fine, 0.4, Some(2e-4)).unwrap_err().to_string();
    assert!(e.contains("reached 1.0000e-4 m² at most"), "{e}");
    let e = interpolate(fine, 0.6, None).unwrap_err().to_string();
    assert!(e.contains("outside the simulated range"), "{e}");
    // A moving test takes the moving curve; one far from every curve's speed is refused.
    let m = curves_for(&curves(), 0.08, Some(1.3), &by_force(None)).unwrap();
    assert_eq!(m.by_resolution.len(), 1);
    assert_eq!(m.by_resolution[0][0].series, "moving");
    let e = curves_for(&curves(), 0.08, Some(5.0), &by_force(None))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("platens moving at 5 m/s") && e.contains("--only dynamic"),
        "{e}"
    );
    // A test at 8.3e-5 m/s is quasi-static.
    assert_eq!(
        curves_for(&curves(), 0.08, Some(8.3e-5), &by_force(None)).unwrap(),
        found
    );
    // A loading of its own (a small squeeze, 50 N at the crack's start): the largest is
    // taken unless the test's peak force is nearer to another.
    let mut with_small = curves();
    for (s, e) in [(0.1, 0.95), (0.5, 0.5)] {
        let mut p = point("small", 2000, 0.0, s, e, e);
        p.start_force = Some(50.0);
        with_small.push(p);
    }
    assert_eq!(curves_for(&with_small, 0.08, None, &by_force(None)).unwrap(), found);
    assert_eq!(
        curves_for(&with_small, 0.08, None, &by_force(Some(900.0))).unwrap(),
        found
    );
    let small = curves_for(&with_small, 0.08, None, &by_force(Some(60.0))).unwrap();
    assert_eq!(small.by_resolution.len(), 1);
    assert_eq!(small.by_resolution[0][0].series, "small");
    // Where every curve knows its work at the crack's start, the test's work G_I0 · A picks
    // (A: the full extent, 1e-4 m²): the 800 N curves did 1 J, the small squeeze 1 mJ.
    for p in with_small.iter_mut() {
        p.start_work = Some(if p.series == "small" { 1e-3 } else { 1.0 });
    }
    let at = |g_i0: f64, area: Option<f64>| TestLoad {
        g_i0: Some(g_i0),
        area,
        peak_force: Some(800.0),
    };
    // 4 kJ/m² · 1e-4 m² = 0.4 J: 1 J is 2.5 times it, 1 mJ 400 times less.
    let mut fine_and_coarse = curves_for(&with_small, 0.08, None, &at(4000.0, None)).unwrap();
    for g in fine_and_coarse.by_resolution.iter_mut().flatten() {
        g.start_work = None;
    }
    assert_eq!(fine_and_coarse, found);
    // 20 J/m² · 1e-4 m² = 2 mJ, and 1e4 J/m² over a crack of 2e-7 m² the same: the small
    // squeeze, whatever the peak force says.
    for (g, a) in [(20.0, None), (1e4, Some(2e-7))] {
        let small = curves_for(&with_small, 0.08, None, &at(g, a)).unwrap();
        assert_eq!(small.by_resolution[0][0].series, "small", "{g} {a:?}");
    }
    assert!((at(20.0, None).work(&with_small[0]).unwrap() - 2e-3).abs() < 1e-15);
    // Squeezed to one work at two resolutions, the finer (stiffer) wall at a larger force: one
    // loading, both resolutions (the band); the coarse curve squeezed to 1 J as well.
    let mut to_work = with_small.clone();
    for p in to_work.iter_mut().filter(|p| p.series == "fine") {
        p.start_force = Some(1000.0);
    }
    let both = curves_for(&to_work, 0.08, None, &at(4000.0, None)).unwrap();
    let names: Vec<&str> = both.by_resolution.iter().map(|g| g[0].series.as_str()).collect();
    assert_eq!(names, ["fine", "coarse"]);
    // Without the works, those forces are two loadings.
    for p in to_work.iter_mut() {
        p.start_work = None;
    }
    let one = curves_for(&to_work, 0.08, None, &by_force(Some(1000.0))).unwrap();
    assert_eq!(one.by_resolution.len(), 1);
    let e = curves_for(&curves(), 0.043, None, &by_force(None))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("no simulated curve") && e.contains("Rt 0.0800 (platens held)"),
        "{e}"
    );
}

#[test]
fn correction_with_uncertainties_and_band_by_hand() {
    let dir = std::env::temp_dir().join(format!("shellcrack-correct-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // F = 1000 δ up to 1 mm: ∫F dδ = 0.5 mJ; area 0.5e-4 m² → G_I0 = 10 J/m².
    std::fs::write(
        dir.join("fd.csv"),
        "displacement_m,force_N\n0,0\n0.0005,0.5\n0.001,1.0\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("tests.csv"),
        "name,thickness_ratio,platen_speed_m_s,speed_m_s,speed_over_c_R,speed_sd,G_I0_J_m2,G_I0_sd_J_m2,force_displacement,crack_area_m2,crack_area_sd_m2,peak_force_N\n\
         a,0.08,8.3e-5,320,,16,100,5,,,,820\n\
         b,0.08,,,0.2,,,,fd.csv,0.5e-4,0.1e-4,\n\
         c,0.08,1.5,,0.4,,100,,,,,\n\
         d,0.08,,,0.4,0.02,100,,,,,1000\n",
    )
    .unwrap();
    let rows = correct(&dir.join("tests.csv"), &curves()).unwrap();
    // a: v/c_R = 0.4 ± 0.02: η 0.55 ± 0.03 (slope −1.5), band |0.55 − 0.45| = 0.1;
    // G = 55 ± 55·√(0.05² + (0.03/0.55)² + (0.1/0.55)²). The window ratio 0.65 gave 65.
    let a = &rows[0];
    assert!((a.speed_over_c_r.0 - 0.4).abs() < 1e-12);
    assert!((a.eta_test.0 - 0.55).abs() < 1e-12 && (a.eta_test.1 - 0.03).abs() < 1e-12);
    assert!((a.band.unwrap() - 0.1).abs() < 1e-12);
    assert!((a.g_idc.0 - 55.0).abs() < 1e-9);
    let rel = (0.05f64.powi(2) + (0.03f64 / 0.55).powi(2) + (0.1f64 / 0.55).powi(2)).sqrt();
    assert!((a.g_idc.1 - 55.0 * rel).abs() < 1e-9);
    assert!((a.window.0 - 0.65).abs() < 1e-12 && (a.window.1 - 65.0).abs() < 1e-9);
    assert_eq!(a.curves, ("fine".to_string(), Some("coarse".to_string())));
    assert_eq!(
        a.notes,
        ["no crack_area_m2: eta_test at the full extent the simulations ran to"]
    );
    // b: G_I0 = W/A = 10; η at 0.2 c_R and half the area = 0.4, dη/dA = 0.8e4; G = 4 with
    // the area in both: σ_G/G = |dη/dA/η − 1/A| σ_A = |2e4 − 2e4| σ_A = 0 from the area,
    // and the band |0.4 − 0.35| = 0.05 alone: σ_G = 4 · 0.05/0.4 = 0.5.
    let b = &rows[1];
    assert!((b.g_i0.0 - 10.0).abs() < 1e-9 && (b.eta_test.0 - 0.4).abs() < 1e-12);
    assert!(
        (b.g_idc.0 - 4.0).abs() < 1e-9 && (b.g_idc.1 - 0.5).abs() < 1e-9,
        "{b:?}"
    );
    // c: platens at 1.5 m/s take the moving curve (η 0.275 at 0.4), one resolution only.
    let c = &rows[2];
    assert!((c.eta_test.0 - 0.275).abs() < 1e-12 && c.band.is_none());
    assert!(c.notes[0].contains("one resolution only (moving, 900 elements)"));
    // d: a peak force 25 % above the simulated loading's is said.
    assert_eq!(rows[3].curve_force, Some(800.0));
    assert!(
        rows[3]
            .notes
            .iter()
            .any(|n| n.contains("the test peaked at 1000 N; the simulated loading starts its crack at 800.0000 N")),
        "{:?}",
        rows[3].notes
    );
    assert!(!rows[0].notes.iter().any(|n| n.contains("loading")));
    let csv = to_csv(&rows);
    assert!(csv.starts_with(CORRECTED_HEADER));
    assert!(csv.lines().nth(3).unwrap().contains(",moving,,"), "{csv}");
    // A test it cannot answer is a row with the reason; the others are still answered.
    std::fs::write(
        dir.join("bad.csv"),
        "name,thickness_ratio,speed_over_c_R,G_I0_J_m2\nc,0.08,0.9,10\nok,0.08,0.2,100\n",
    )
    .unwrap();
    let rows = correct(&dir.join("bad.csv"), &curves()).unwrap();
    assert!(
        rows[0]
            .refused
            .as_ref()
            .unwrap()
            .contains("bad.csv:2: speed v/c_R = 0.9000 lies outside")
    );
    assert!(rows[0].g_idc.0.is_nan() && rows[1].refused.is_none() && (rows[1].g_idc.0 - 80.0).abs() < 1e-9);
    let e = refusals(&rows).unwrap().to_string();
    assert!(e.starts_with("1 of 2 tests could not be answered: "), "{e}");
    let csv = to_csv(&rows);
    assert!(csv.lines().nth(1).unwrap().starts_with("c,,,"), "{csv}");
    assert!(
        csv.lines().nth(1).unwrap().contains("lies outside the simulated range"),
        "{csv}"
    );
    assert!(refusals(&rows[1..]).is_none());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn spreadsheet_csv_is_read_and_careless_csv_refused_with_the_reason() {
    let dir = std::env::temp_dir().join(format!("shellcrack-correct-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let run = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        correct(&p, &curves())
    };
    // A byte-order mark, CRLF line ends, a quoted name with a comma, a comment line.
    let rows = run(
        "excel.csv",
        "\u{feff}name,thickness_ratio,speed_over_c_R,G_I0_J_m2\r\n# tests of 12 May\r\n\"sphere 3, batch B\",0.08,0.2,100\r\n",
    )
    .unwrap();
    assert_eq!(rows.len(), 1);
    assert_eq!(rows[0].name, "sphere 3, batch B");
    assert!((rows[0].g_idc.0 - 80.0).abs() < 1e-9);
    // The output quotes it back.
    assert!(
        to_csv(&rows)
            .lines()
            .nth(1)
            .unwrap()
            .starts_with("\"sphere 3, batch B\",0.08,")
    );
    let err = |name: &str, text: &str| match run(name, text) {
        Err(e) => e.to_string(),
        Ok(rows) => refusals(&rows).expect("refused").to_string(),
    };
    let header = "name,thickness_ratio,speed_over_c_R,G_I0_J_m2\n";
    let e = err("commas.csv", &format!("{header}a,0,08,0,2,100\n"));
    assert!(
        e.contains("commas.csv:2: 6 cells where the header has 4 (decimal commas?"),
        "{e}"
    );
    let e = err("quoted_comma.csv", &format!("{header}a,\"0,08\",0.2,100\n"));
    assert!(
        e.contains("thickness_ratio: 0,08 has a decimal comma: write 0.08"),
        "{e}"
    );
    let e = err(
        "semicolons.csv",
        "name;thickness_ratio;speed_over_c_R;G_I0_J_m2\na;0,08;0,2;100\n",
    );
    assert!(e.contains("separated by ';'"), "{e}");
    let e = err("extra.csv", &format!("{header}a,0.08,0.2,100,7\n"));
    assert!(e.contains("5 cells where the header has 4"), "{e}");
    let e = err("negative.csv", &format!("{header}a,0.08,0.2,-100\n"));
    assert!(e.contains("G_I0_J_m2 must be positive, got -100"), "{e}");
    let e = err(
        "negative_sd.csv",
        "name,thickness_ratio,speed_over_c_R,speed_sd,G_I0_J_m2\na,0.08,0.2,-0.01,100\n",
    );
    assert!(e.contains("speed_sd is a standard deviation, so not negative"), "{e}");
    let e = err(
        "negative_area.csv",
        "name,thickness_ratio,speed_over_c_R,G_I0_J_m2,crack_area_m2\na,0.08,0.2,100,0\n",
    );
    assert!(e.contains("crack_area_m2 must be positive, got 0"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
}
