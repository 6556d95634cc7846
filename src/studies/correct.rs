//! From a test to the material's dynamic fracture energy: `G_Idc = G_I0 × G_ID/G_I0(v)`, the
//! ratio interpolated (linearly in v/c_R) on the simulated curve of the test's thickness ratio,
//! with the uncertainty its inputs give (first-order propagation, independent inputs).
//!
//! Tests file (CSV with a header; empty cells allowed): `name`, `thickness_ratio` [-], the
//! speed as `speed_m_s` [m/s] or `speed_over_c_R` [-] with `speed_sd` in the same unit, and
//! either `G_I0_J_m2` with `G_I0_sd_J_m2` [J/m²], or `force_displacement` (a CSV file,
//! relative to the tests file, of displacement [m] and force [N] columns) with
//! `crack_area_m2` and `crack_area_sd_m2` [m²], from which `G_I0 = ∫F dδ / area`.

use crate::dem::CrackSpeed;
use crate::error::{Error, Result};
use std::collections::HashMap;
use std::path::Path;

/// What [`correct`] multiplies G_I0 by, said with every answer: not yet the ratio a test's
/// G_I0 needs.
pub const DEFINITION_APPLIED: &str = "the ratio applied is G_ID/G_I0 over the window (the curves' ratio_1), the crack-tip ratio against the quasi-static release; a test's G_I0 = W/A needs eta_test = D/W (the crack energy over the platens' work, summary.json's eta_test), which these curves do not carry yet, so these G_Idc are not the tests' (issue 28)";

/// One point of a simulated ratio curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    /// thickness ratio Rt = e/r_m of the simulated sphere [-]
    pub thickness_ratio: f64,
    /// v/c_R [-]
    pub speed_over_c_r: f64,
    /// c_R of the run [m/s]
    pub c_r: f64,
    /// G_ID/G_I0 [-]
    pub ratio: f64,
}

/// Reads the curves of a `report fracture` folder (its `fracture_sphere.csv`: per thickness
/// ratio the series with the most elements, series without face contact left out) or of a sweep
/// folder (every `case-*/summary.json` whose fracture has a finite ratio and a thickness
/// ratio).
pub fn read_curves(dir: &Path) -> Result<Vec<CurvePoint>> {
    let report = dir.join("fracture_sphere.csv");
    if report.is_file() {
        return read_report_curves(&report);
    }
    let mut out = Vec::new();
    let entries = std::fs::read_dir(dir).map_err(Error::read(dir))?;
    for e in entries.flatten() {
        let p = e.path().join("summary.json");
        if !p.exists() {
            continue;
        }
        let text = crate::input::read_text(&p).map_err(Error::read(&p))?;
        let v: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| Error::Input(format!("{}: {e}", p.display())))?;
        let f = &v["fracture"];
        let (Some(rt), Some(s), Some(cr), Some(r)) = (
            f["thickness_ratio"].as_f64(),
            f["speed_over_c_R"].as_f64(),
            f["c_R"].as_f64(),
            f["ratio"].as_f64(),
        ) else {
            continue;
        };
        if r.is_finite() && v["status"] == "completed" {
            out.push(CurvePoint {
                thickness_ratio: rt,
                speed_over_c_r: s,
                c_r: cr,
                ratio: r,
            });
        }
    }
    if out.is_empty() {
        return Err(Error::Input(format!(
            "{}: no completed crack runs with a ratio and a thickness ratio (case-*/summary.json from `shellcrack sweep` on a sphere crack scene)",
            dir.display()
        )));
    }
    Ok(out)
}

/// The rows of a `report fracture` sphere CSV with a thickness ratio and a finite ratio.
fn read_report_curves(path: &Path) -> Result<Vec<CurvePoint>> {
    let text = crate::input::read_text(path).map_err(Error::read(path))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    no_duplicate_columns(path, &header)?;
    let column = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| Error::Input(format!("{}: no column {name}", path.display())))
    };
    let (rt, s, cr, r) = (
        column("thickness_ratio_1")?,
        column("speed_over_c_R_1")?,
        column("c_R_m_s")?,
        column("ratio_1")?,
    );
    // Per row: its series and element count, where the file names them.
    let (series, elements) = (column("series").ok(), column("elements").ok());
    let mut rows: Vec<(String, f64, CurvePoint)> = Vec::new();
    for (n, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        let num = |k: usize| -> Result<Option<f64>> {
            match cells.get(k).map(|c| c.trim()) {
                None | Some("") => Ok(None),
                Some(c) => c
                    .parse()
                    .map(Some)
                    .map_err(|_| Error::Input(format!("{}:{}: not a number: {c}", path.display(), n + 2))),
            }
        };
        let name = series.and_then(|k| cells.get(k)).map_or("", |c| c.trim()).to_string();
        let size = match elements {
            Some(k) => num(k)?.unwrap_or(0.0),
            None => 0.0,
        };
        if let (Some(rt), Some(s), Some(cr), Some(r)) = (num(rt)?, num(s)?, num(cr)?, num(r)?)
            && r.is_finite()
            && !name.ends_with("_without_contact")
        {
            let point = CurvePoint {
                thickness_ratio: rt,
                speed_over_c_r: s,
                c_r: cr,
                ratio: r,
            };
            rows.push((name, size, point));
        }
    }
    // A report holds each sphere at several resolutions: per thickness ratio, the series with
    // the most elements (the finest) is the curve.
    let finest = |p: &CurvePoint| {
        rows.iter()
            .filter(|q| (q.2.thickness_ratio - p.thickness_ratio).abs() <= 5e-3 * p.thickness_ratio)
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|q| q.0.clone())
    };
    let out: Vec<CurvePoint> = rows
        .iter()
        .filter(|(name, _, p)| finest(p).as_ref() == Some(name))
        .map(|r| r.2)
        .collect();
    if out.is_empty() {
        return Err(Error::Input(format!(
            "{}: no rows with a thickness ratio and a ratio",
            path.display()
        )));
    }
    Ok(out)
}

/// The points of the curve of thickness ratio `rt` (within 0.5 %), by speed; an error names
/// the simulated thickness ratios when there is no such curve (two speeds or more).
pub fn curve_of(curves: &[CurvePoint], rt: f64) -> Result<Vec<CurvePoint>> {
    let mut pts: Vec<CurvePoint> = curves
        .iter()
        .filter(|p| (p.thickness_ratio - rt).abs() <= 5e-3 * rt)
        .copied()
        .collect();
    if pts.len() < 2 {
        let mut v: Vec<f64> = curves.iter().map(|p| p.thickness_ratio).collect();
        v.sort_by(f64::total_cmp);
        v.dedup_by(|a, b| (*a - *b).abs() <= 5e-3 * *b);
        let known: Vec<String> = v.iter().map(|x| format!("{x:.4}")).collect();
        return Err(Error::Input(format!(
            "no simulated curve (two speeds or more) for thickness ratio {rt}; the curves have {}",
            known.join(", ")
        )));
    }
    pts.sort_by(|a, b| a.speed_over_c_r.total_cmp(&b.speed_over_c_r));
    Ok(pts)
}

/// The mean c_R [m/s] of the curve of thickness ratio `rt`.
pub fn curve_c_r(curves: &[CurvePoint], rt: f64) -> Result<f64> {
    let pts = curve_of(curves, rt)?;
    Ok(pts.iter().map(|p| p.c_r).sum::<f64>() / pts.len() as f64)
}

/// The ratio and its slope d(ratio)/d(v/c_R) at `s` on the curve of thickness ratio `rt`.
/// Errors for an unknown thickness ratio or a speed outside the simulated range.
pub fn interpolate(curves: &[CurvePoint], rt: f64, s: f64) -> Result<(f64, f64)> {
    let pts = curve_of(curves, rt)?;
    let (lo, hi) = (pts[0].speed_over_c_r, pts[pts.len() - 1].speed_over_c_r);
    if !(lo..=hi).contains(&s) {
        return Err(Error::Input(format!(
            "speed v/c_R = {s:.4} lies outside the simulated range [{lo:.4}, {hi:.4}] for thickness ratio {rt}: refusing to extrapolate"
        )));
    }
    let k = pts.partition_point(|p| p.speed_over_c_r < s).clamp(1, pts.len() - 1);
    let (a, b) = (pts[k - 1], pts[k]);
    let slope = (b.ratio - a.ratio) / (b.speed_over_c_r - a.speed_over_c_r);
    Ok((a.ratio + slope * (s - a.speed_over_c_r), slope))
}

/// `∫F dδ` by the trapezoid rule over a force–displacement file (two numeric columns,
/// displacement [m] then force [N]; a header line and `#` comments are skipped) [J].
pub fn work_from_file(path: &Path) -> Result<f64> {
    let text = crate::input::read_text(path).map_err(Error::read(path))?;
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let data = line.split('#').next().unwrap_or("").trim();
        if data.is_empty() {
            continue;
        }
        let nums: Result<Vec<f64>, _> = data
            .split([',', ' ', '\t', ';'])
            .filter(|s| !s.is_empty())
            .map(str::parse::<f64>)
            .collect();
        match nums {
            Ok(v) if v.len() >= 2 && !(v[0].is_finite() && v[1].is_finite()) => {
                return Err(Error::Input(format!(
                    "{}:{}: {} is not a finite point of displacement [m] and force [N]",
                    path.display(),
                    n + 1,
                    data
                )));
            }
            Ok(v) if v.len() >= 2 => pts.push((v[0], v[1])),
            _ if n == 0 => {} // header
            _ => {
                return Err(Error::Input(format!(
                    "{}:{}: expected displacement [m] and force [N]",
                    path.display(),
                    n + 1
                )));
            }
        }
    }
    if pts.len() < 2 {
        return Err(Error::Input(format!("{}: fewer than two points", path.display())));
    }
    Ok(pts
        .windows(2)
        .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
        .sum())
}

/// Refuses a table whose header names a column twice (which of the two would be read?).
fn no_duplicate_columns<S: AsRef<str>>(path: &Path, header: &[S]) -> Result<()> {
    let names: Vec<&str> = header.iter().map(|h| h.as_ref().trim()).collect();
    for (k, name) in names.iter().enumerate() {
        if !name.is_empty() && names[..k].contains(name) {
            return Err(Error::Input(format!(
                "{}: the column {name} is named twice in the header",
                path.display()
            )));
        }
    }
    Ok(())
}

/// One corrected test.
#[derive(Clone, Debug, PartialEq)]
pub struct Corrected {
    /// test name
    pub name: String,
    /// thickness ratio [-]
    pub thickness_ratio: f64,
    /// v/c_R and its standard uncertainty [-]
    pub speed_over_c_r: (f64, f64),
    /// G_I0 and its uncertainty [J/m²]
    pub g_i0: (f64, f64),
    /// the interpolated ratio and its uncertainty [-]
    pub ratio: (f64, f64),
    /// G_Idc and its uncertainty [J/m²]
    pub g_idc: (f64, f64),
}

/// Corrects every test of `tests` (the tests CSV file) with `curves`.
pub fn correct(tests: &Path, curves: &[CurvePoint]) -> Result<Vec<Corrected>> {
    let text = crate::input::read_text(tests).map_err(Error::read(tests))?;
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let cols: Vec<String> = reader
        .headers()
        .map_err(|e| csv_error(tests, &e))?
        .iter()
        .map(String::from)
        .collect();
    if cols.iter().all(|c| c.is_empty()) {
        return Err(Error::Input(format!("{}: empty", tests.display())));
    }
    no_duplicate_columns(tests, &cols)?;
    if cols.len() == 1 && cols[0].contains(';') {
        return Err(Error::Input(format!(
            "{}: the cells are separated by ';', as a spreadsheet with decimal commas writes them: save it with ',' between cells and '.' in numbers",
            tests.display()
        )));
    }
    let mut out = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| csv_error(tests, &e))?;
        let line = record.position().map_or(0, |p| p.line());
        let at = |m: String| Error::Input(format!("{}:{line}: {m}", tests.display()));
        let within = |e: Error| e.context(format!("{}:{line}", tests.display()));
        let row: HashMap<&str, &str> = cols
            .iter()
            .map(String::as_str)
            .zip(record.iter())
            .filter(|(_, v)| !v.is_empty())
            .collect();
        let num = |k: &str| -> Result<Option<f64>> {
            row.get(k)
                .map(|v| match v.parse::<f64>() {
                    Ok(x) if x.is_finite() => Ok(x),
                    Ok(_) => Err(at(format!("{k}: {v} is not a finite number"))),
                    Err(_) if v.replace(',', ".").parse::<f64>().is_ok() => Err(at(format!(
                        "{k}: {v} has a decimal comma: write {}",
                        v.replace(',', ".")
                    ))),
                    Err(_) => Err(at(format!("{k}: not a number: {v}"))),
                })
                .transpose()
        };
        // Uncertainties are standard deviations: never negative.
        let sd = |k: &str| -> Result<f64> {
            match num(k)? {
                Some(v) if v < 0.0 => Err(at(format!("{k} is a standard deviation, so not negative: got {v}"))),
                v => Ok(v.unwrap_or(0.0)),
            }
        };
        let name = row
            .get("name")
            .map_or_else(|| format!("line {line}"), |s| s.to_string());
        let rt = num("thickness_ratio")?.ok_or_else(|| at("thickness_ratio is missing".into()))?;
        let speed_sd = sd("speed_sd")?;
        // The speed as v/c_R; a speed in m/s needs the curve's c_R.
        let (s, s_sd) = match (num("speed_over_c_R")?, num("speed_m_s")?) {
            (Some(s), None) => (s, speed_sd),
            (None, Some(v)) => {
                let c_r = curve_c_r(curves, rt).map_err(within)?;
                (CrackSpeed::fraction_of(v, c_r), CrackSpeed::fraction_of(speed_sd, c_r))
            }
            _ => {
                return Err(at(
                    "give the speed as exactly one of speed_m_s and speed_over_c_R".into()
                ));
            }
        };
        let (ratio, slope) = interpolate(curves, rt, s).map_err(within)?;
        let g_i0 = match (num("G_I0_J_m2")?, row.get("force_displacement")) {
            (Some(g), None) if g <= 0.0 => return Err(at(format!("G_I0_J_m2 must be positive, got {g}"))),
            (Some(g), None) => (g, sd("G_I0_sd_J_m2")?),
            (None, Some(file)) => {
                let work = work_from_file(&tests.parent().unwrap_or(Path::new(".")).join(file)).map_err(within)?;
                let area = num("crack_area_m2")?
                    .ok_or_else(|| at("crack_area_m2 is needed with force_displacement".into()))?;
                if area <= 0.0 {
                    return Err(at(format!("crack_area_m2 must be positive, got {area}")));
                }
                let g = work / area;
                if g <= 0.0 {
                    return Err(at(format!("∫F dδ over the crack area must be positive, got {g} J/m²")));
                }
                (g, g * sd("crack_area_sd_m2")? / area)
            }
            _ => {
                return Err(at(
                    "give exactly one of G_I0_J_m2 and force_displacement (with crack_area_m2)".into(),
                ));
            }
        };
        let ratio_sd = (slope * s_sd).abs();
        let g = g_i0.0 * ratio;
        let g_sd = g.abs() * ((g_i0.1 / g_i0.0).powi(2) + (ratio_sd / ratio).powi(2)).sqrt();
        out.push(Corrected {
            name,
            thickness_ratio: rt,
            speed_over_c_r: (s, s_sd),
            g_i0,
            ratio: (ratio, ratio_sd),
            g_idc: (g, g_sd),
        });
    }
    Ok(out)
}

/// A CSV reading error of `path`, with its line and what it means here.
fn csv_error(path: &Path, e: &csv::Error) -> Error {
    let line = e.position().map_or(String::new(), |p| format!(":{}", p.line()));
    Error::Input(match e.kind() {
        csv::ErrorKind::UnequalLengths { expected_len, len, .. } => format!(
            "{}{line}: {len} cells where the header has {expected_len}{}",
            path.display(),
            if len > expected_len {
                " (decimal commas? write 0.043, not 0,043)"
            } else {
                ""
            }
        ),
        _ => format!("{}{line}: {e}", path.display()),
    })
}

/// Header of the corrected table; units after the last underscore.
pub const CORRECTED_HEADER: &str = "name,thickness_ratio_1,speed_over_c_R_1,speed_over_c_R_sd_1,G_I0_J_m2,G_I0_sd_J_m2,ratio_1,ratio_sd_1,G_Idc_J_m2,G_Idc_sd_J_m2";

/// The corrected table as CSV text.
pub fn to_csv(rows: &[Corrected]) -> String {
    let header: Vec<&str> = CORRECTED_HEADER.split(',').collect();
    crate::output::csv_text(
        &header,
        rows.iter().map(|r| {
            vec![
                r.name.clone(),
                r.thickness_ratio.to_string(),
                format!("{:.6}", r.speed_over_c_r.0),
                format!("{:.6}", r.speed_over_c_r.1),
                format!("{:.6e}", r.g_i0.0),
                format!("{:.6e}", r.g_i0.1),
                format!("{:.6}", r.ratio.0),
                format!("{:.6}", r.ratio.1),
                format!("{:.6e}", r.g_idc.0),
                format!("{:.6e}", r.g_idc.1),
            ]
        }),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_curves_of_a_fracture_report() {
        let dir = std::env::temp_dir().join(format!("shellcrack-correct-report-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // Rt = 0.08 at two resolutions (the finer is the curve) and without face contact
        // (left out).
        let csv = "series,elements,beams,release_length_m,c_R_m_s,thickness_ratio_1,speed_over_c_R_1,ratio_1\n\
                   sphere_rt080_2_through,1,1,1e-3,810.0,0.080000,0.1,0.4\n\
                   sphere_rt080_3_through,5,1,1e-3,800.0,0.080000,0.1,0.5\n\
                   sphere_rt080_3_through,5,1,1e-3,800.0,0.080000,0.3,NaN\n\
                   sphere_rt080_9_through_without_contact,9,1,1e-3,800.0,0.080000,0.1,0.2\n\
                   sphere_rt043_2_through,1,1,1e-3,790.0,0.043000,0.2,0.3\n";
        std::fs::write(dir.join("fracture_sphere.csv"), csv).unwrap();
        let c = read_curves(&dir).unwrap();
        assert_eq!(
            c,
            vec![
                CurvePoint {
                    thickness_ratio: 0.08,
                    speed_over_c_r: 0.1,
                    c_r: 800.0,
                    ratio: 0.5
                },
                CurvePoint {
                    thickness_ratio: 0.043,
                    speed_over_c_r: 0.2,
                    c_r: 790.0,
                    ratio: 0.3
                }
            ]
        );
        std::fs::write(dir.join("fracture_sphere.csv"), "series,speed_over_c_R_1\n").unwrap();
        assert!(
            read_curves(&dir)
                .unwrap_err()
                .to_string()
                .contains("no column thickness_ratio_1")
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    fn curve() -> Vec<CurvePoint> {
        [(0.1, 0.9), (0.3, 0.7), (0.5, 0.4)]
            .iter()
            .map(|&(s, r)| CurvePoint {
                thickness_ratio: 0.08,
                speed_over_c_r: s,
                c_r: 800.0,
                ratio: r,
            })
            .collect()
    }

    #[test]
    fn interpolation_by_hand_and_refusals() {
        let (r, slope) = interpolate(&curve(), 0.08, 0.4).unwrap();
        assert!((r - 0.55).abs() < 1e-12 && (slope + 1.5).abs() < 1e-12);
        assert_eq!(curve_c_r(&curve(), 0.08).unwrap(), 800.0);
        assert!(
            interpolate(&curve(), 0.08, 0.6)
                .unwrap_err()
                .to_string()
                .contains("outside the simulated range")
        );
        assert!(
            interpolate(&curve(), 0.043, 0.3)
                .unwrap_err()
                .to_string()
                .contains("no simulated curve")
        );
    }

    #[test]
    fn correction_with_uncertainties_by_hand() {
        let dir = std::env::temp_dir().join(format!("shellcrack-correct-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // F = 1000 δ up to 1 mm: ∫F dδ = 0.5 mJ; area 1e-5 m² → G_I0 = 50 J/m².
        std::fs::write(
            dir.join("fd.csv"),
            "displacement_m,force_N\n0,0\n0.0005,0.5\n0.001,1.0\n",
        )
        .unwrap();
        std::fs::write(
            dir.join("tests.csv"),
            "name,thickness_ratio,speed_m_s,speed_over_c_R,speed_sd,G_I0_J_m2,G_I0_sd_J_m2,force_displacement,crack_area_m2,crack_area_sd_m2\n\
             a,0.08,320,,16,100,5,,,\n\
             b,0.08,,0.2,,,,fd.csv,1e-5,1e-6\n",
        )
        .unwrap();
        let rows = correct(&dir.join("tests.csv"), &curve()).unwrap();
        // a: v/c_R = 0.4 ± 0.02, ratio 0.55 ± 0.03; G = 55 ± 55·√(0.05² + (0.03/0.55)²).
        let a = &rows[0];
        assert!((a.speed_over_c_r.0 - 0.4).abs() < 1e-12 && (a.ratio.1 - 0.03).abs() < 1e-12);
        assert!((a.g_idc.0 - 55.0).abs() < 1e-9);
        assert!((a.g_idc.1 - 55.0 * (0.0025f64 + (0.03f64 / 0.55).powi(2)).sqrt()).abs() < 1e-9);
        // b: G_I0 = 50 ± 5, ratio at 0.2 = 0.8 → 40 ± 4.
        let b = &rows[1];
        assert!((b.g_i0.0 - 50.0).abs() < 1e-9 && (b.g_idc.0 - 40.0).abs() < 1e-9 && (b.g_idc.1 - 4.0).abs() < 1e-9);
        std::fs::write(
            dir.join("bad.csv"),
            "name,thickness_ratio,speed_over_c_R,G_I0_J_m2\nc,0.08,0.9,10\n",
        )
        .unwrap();
        assert!(
            correct(&dir.join("bad.csv"), &curve())
                .unwrap_err()
                .to_string()
                .contains("bad.csv:2: speed v/c_R = 0.9000 lies outside")
        );
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn spreadsheet_csv_is_read_and_careless_csv_refused_with_the_reason() {
        let dir = std::env::temp_dir().join(format!("shellcrack-correct-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let run = |name: &str, text: &str| {
            let p = dir.join(name);
            std::fs::write(&p, text).unwrap();
            correct(&p, &curve())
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
        let err = |name: &str, text: &str| run(name, text).unwrap_err().to_string();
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
        std::fs::remove_dir_all(dir).unwrap();
    }
}
