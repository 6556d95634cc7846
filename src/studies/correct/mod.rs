//! From a test to the material's dynamic fracture energy: `G_Idc = η_test · G_I0`, where a
//! test's `G_I0 = W/A` is the platens' work over the crack area it left and η_test = D/W the
//! simulated crack energy over the simulated platens' work (physics.md §8; the README says why
//! this and not the window ratio): interpolated linearly in v/c_R on the curve of the test's
//! thickness ratio and platen motion, at its crack area, from the finest resolution simulated,
//! with the uncertainty its inputs give (first-order propagation, independent inputs) and the
//! difference to the next finest resolution as one more standard uncertainty.
//!
//! Tests file (CSV with a header; empty cells allowed): `name`, `thickness_ratio` [-], the
//! speed as `speed_m_s` [m/s] or `speed_over_c_R` [-] with `speed_sd` in the same unit,
//! either `G_I0_J_m2` with `G_I0_sd_J_m2` [J/m²] or `force_displacement` (a CSV file,
//! relative to the tests file, of displacement [m] and force [N] columns) from which
//! `G_I0 = ∫F dδ / crack_area_m2`; `crack_area_m2` and `crack_area_sd_m2` [m²] (optional with
//! `G_I0_J_m2`: the crack area the test left, which picks η_test's point on the simulated
//! extent; without it, the full extent the simulations ran to); `platen_speed_m_s` [m/s]
//! (optional: above [`QUASI_STATIC_PLATENS`] it picks the curve whose platens kept moving
//! at about that speed through the crack; without it, or below, the static curve);
//! `peak_force_N` [N] (optional: the test's peak force). The simulated loading is the one
//! whose platens' work at the crack's start is nearest to the test's W = G_I0 · A (A the crack
//! area, or else the curve's full extent); where a curve does not know its work, the one whose
//! force at the crack's start is nearest to `peak_force_N`, or else the largest.

mod curves;
#[cfg(test)]
mod tests;

pub use curves::{CurvePoint, Curves, QUASI_STATIC_PLATENS, TestLoad, curves_for, interpolate, read_curves};
use curves::{mean_c_r, no_duplicate_columns, window_ratio_at};

use crate::dem::CrackSpeed;
use crate::error::{Error, Result};
use std::collections::HashMap;
use std::path::Path;

/// What [`correct`] multiplies G_I0 by, said with every answer.
pub const DEFINITION_APPLIED: &str = "G_Idc = eta_test x G_I0, eta_test = D/W (the simulated crack energy over the simulated platens' work, at the test's crack area or else the full extent), from the finest resolution of the test's shell and platen motion; its difference to the next finest is counted as one more standard uncertainty (eta_test_band_1). window_ratio_1 and G_Idc_window_J_m2 are the crack-tip ratio G_ID/G_I0 over the window and what it would give: not a test's definition, shown for comparison";

/// A simulated loading this far from the test's peak force is said in the notes, relative [-].
const LOADING_NOTE: f64 = 0.1;

/// One corrected test.
#[derive(Clone, Debug, PartialEq)]
pub struct Corrected {
    /// test name
    pub name: String,
    /// thickness ratio [-]
    pub thickness_ratio: f64,
    /// the test's platen speed [m/s] (None: not given)
    pub platen_speed: Option<f64>,
    /// v/c_R and its standard uncertainty [-]
    pub speed_over_c_r: (f64, f64),
    /// the crack area that picked η_test's point [m²] (None: the full extent)
    pub crack_area: Option<f64>,
    /// G_I0 and its uncertainty [J/m²]
    pub g_i0: (f64, f64),
    /// η_test and its uncertainty from the speed's and the area's [-]
    pub eta_test: (f64, f64),
    /// |η_test(finest) − η_test(next finest)| [-] (None: one resolution only)
    pub band: Option<f64>,
    /// G_Idc and its uncertainty, the band included [J/m²]
    pub g_idc: (f64, f64),
    /// the series of the finest resolution, and of the next finest
    pub curves: (String, Option<String>),
    /// the platens' force at the crack's start in those curves [N]
    pub curve_force: Option<f64>,
    /// the test's work G_I0 · A and the curves' platens' work at the crack's start [J]: the
    /// loading (None where not known)
    pub work: (Option<f64>, Option<f64>),
    /// the window ratio at the test's speed on the finest curve, and G_I0 times it [-], [J/m²]
    pub window: (f64, f64),
    /// what the answer lacks, said on stderr and in the `notes` column
    pub notes: Vec<String>,
    /// why the test could not be answered (then every number is NaN)
    pub refused: Option<String>,
}

impl Corrected {
    /// The row of a test `name` that could not be answered, and why.
    fn refused(name: String, why: Error) -> Corrected {
        let nan = (f64::NAN, f64::NAN);
        Corrected {
            name,
            thickness_ratio: f64::NAN,
            platen_speed: None,
            speed_over_c_r: nan,
            crack_area: None,
            g_i0: nan,
            eta_test: nan,
            band: None,
            g_idc: nan,
            curves: (String::new(), None),
            curve_force: None,
            work: (None, None),
            window: nan,
            notes: Vec::new(),
            refused: Some(why.to_string()),
        }
    }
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
        let row: HashMap<&str, &str> = cols
            .iter()
            .map(String::as_str)
            .zip(record.iter())
            .filter(|(_, v)| !v.is_empty())
            .collect();
        let name = row
            .get("name")
            .map_or_else(|| format!("line {line}"), |s| s.to_string());
        // A test that cannot be answered is a row with the reason, the others still answered.
        out.push(answer(tests, line, &name, &row, curves).unwrap_or_else(|e| Corrected::refused(name, e)));
    }
    Ok(out)
}

/// A test's cells by column (the non-empty ones) on `line` of the tests file `file`, read as
/// numbers with the reasons a cell is refused.
struct Cells<'a> {
    file: &'a Path,
    line: u64,
    row: &'a HashMap<&'a str, &'a str>,
}

impl Cells<'_> {
    /// An input error at this line.
    fn at(&self, m: String) -> Error {
        Error::Input(format!("{}:{}: {m}", self.file.display(), self.line))
    }

    /// The number in column `k` (None where empty); a non-finite one or a decimal comma is
    /// refused.
    fn num(&self, k: &str) -> Result<Option<f64>> {
        self.row
            .get(k)
            .map(|v| match v.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                Ok(_) => Err(self.at(format!("{k}: {v} is not a finite number"))),
                Err(_) if v.replace(',', ".").parse::<f64>().is_ok() => {
                    Err(self.at(format!("{k}: {v} has a decimal comma: write {}", v.replace(',', "."))))
                }
                Err(_) => Err(self.at(format!("{k}: not a number: {v}"))),
            })
            .transpose()
    }

    /// A standard deviation: never negative (0 where empty).
    fn sd(&self, k: &str) -> Result<f64> {
        match self.num(k)? {
            Some(v) if v < 0.0 => Err(self.at(format!("{k} is a standard deviation, so not negative: got {v}"))),
            v => Ok(v.unwrap_or(0.0)),
        }
    }

    /// A positive number, where given.
    fn positive(&self, k: &str) -> Result<Option<f64>> {
        match self.num(k)? {
            Some(v) if v <= 0.0 => Err(self.at(format!("{k} must be positive, got {v}"))),
            v => Ok(v),
        }
    }
}

/// The resolution band at `s` and `area`: |η_test(finest) − η_test(next finest)|, or None
/// with a note saying why it is not included.
fn band_of(found: &Curves, s: f64, area: Option<f64>, eta: f64, notes: &mut Vec<String>) -> Option<f64> {
    let finest = &found.by_resolution[0];
    let next = found.by_resolution.get(1);
    match next.map(|n| interpolate(n, s, area)) {
        Some(Ok((e, _, _))) => Some((eta - e).abs()),
        Some(Err(e)) => {
            notes.push(format!(
                "the next finest curve ({}) cannot give the band here ({e}): the resolution's error is not included",
                next.map_or("", |n| n[0].series.as_str())
            ));
            None
        }
        None => {
            notes.push(format!(
                "one resolution only ({}, {} elements): the resolution's error is not included",
                finest[0].series, finest[0].elements
            ));
            None
        }
    }
}

/// The answer for one test: `row` (its non-empty cells by column) on `line` of `tests`.
fn answer(tests: &Path, line: u64, name: &str, row: &HashMap<&str, &str>, curves: &[CurvePoint]) -> Result<Corrected> {
    let c = Cells { file: tests, line, row };
    let at = |m: String| c.at(m);
    let within = |e: Error| e.context(format!("{}:{line}", tests.display()));
    let (num, sd, positive) = (|k: &str| c.num(k), |k: &str| c.sd(k), |k: &str| c.positive(k));
    let rt = num("thickness_ratio")?.ok_or_else(|| at("thickness_ratio is missing".into()))?;
    let platen_speed = match num("platen_speed_m_s")? {
        Some(v) if v < 0.0 => return Err(at(format!("platen_speed_m_s must be ≥ 0, got {v}"))),
        v => v,
    };
    let peak_force = positive("peak_force_N")?;
    let area = positive("crack_area_m2")?;
    let area_sd = sd("crack_area_sd_m2")?;
    // G_I0, and whether it was W/A from this area (then A enters G_I0 too).
    let (g_i0, from_work) = match (num("G_I0_J_m2")?, row.get("force_displacement")) {
        (Some(g), None) if g <= 0.0 => return Err(at(format!("G_I0_J_m2 must be positive, got {g}"))),
        (Some(g), None) => ((g, sd("G_I0_sd_J_m2")?), false),
        (None, Some(file)) => {
            let work = work_from_file(&tests.parent().unwrap_or(Path::new(".")).join(file)).map_err(within)?;
            let area = area.ok_or_else(|| at("crack_area_m2 is needed with force_displacement".into()))?;
            let g = work / area;
            if g <= 0.0 {
                return Err(at(format!("∫F dδ over the crack area must be positive, got {g} J/m²")));
            }
            ((g, g * area_sd / area), true)
        }
        _ => {
            return Err(at(
                "give exactly one of G_I0_J_m2 and force_displacement (with crack_area_m2)".into(),
            ));
        }
    };
    let load = TestLoad {
        g_i0: Some(g_i0.0),
        area,
        peak_force,
    };
    let found = curves_for(curves, rt, platen_speed, &load).map_err(within)?;
    let finest = &found.by_resolution[0];
    let speed_sd = sd("speed_sd")?;
    // The speed as v/c_R; a speed in m/s takes the finest curve's c_R.
    let (s, s_sd) = match (num("speed_over_c_R")?, num("speed_m_s")?) {
        (Some(s), None) => (s, speed_sd),
        (None, Some(v)) => {
            let c_r = mean_c_r(finest);
            (CrackSpeed::fraction_of(v, c_r), CrackSpeed::fraction_of(speed_sd, c_r))
        }
        _ => {
            return Err(at(
                "give the speed as exactly one of speed_m_s and speed_over_c_R".into()
            ));
        }
    };
    let (eta, d_ds, d_da) = interpolate(finest, s, area).map_err(within)?;
    let mut notes = Vec::new();
    let (simulated, simulated_work) = (finest[0].start_force, finest[0].start_work);
    let test_work = load.work(&finest[0]);
    if let (Some(w), Some(c)) = (test_work, simulated_work)
        && (c - w).abs() > LOADING_NOTE * w
    {
        notes.push(format!(
            "the simulated loading's work at the crack's start, {c:.4e} J, is not the test's G_I0 · A = {w:.4e} J: eta_test may depend on it (README)"
        ));
    }
    if let Some(f) = peak_force
        && simulated.is_none_or(|s| (s - f).abs() > LOADING_NOTE * f)
    {
        notes.push(format!(
            "the test peaked at {f} N; the simulated loading{} starts its crack at {}: eta_test may depend on it (README)",
            if simulated_work.is_some() && test_work.is_some() { ", chosen by the work," } else { "" },
            simulated.map_or("an unknown force".into(), |s| format!("{s:.4} N"))
        ));
    }
    let next = found.by_resolution.get(1);
    let band = band_of(&found, s, area, eta, &mut notes);
    // First order, independent inputs: the speed and the area move η_test; the area also
    // moves G_I0 = W/A where G_I0 came from the work; the band is one standard uncertainty.
    let eta_sd = ((d_ds * s_sd).powi(2) + (d_da * area_sd).powi(2)).sqrt();
    let g = g_i0.0 * eta;
    let area_rel = match (area, from_work) {
        (Some(a), true) => (d_da / eta - 1.0 / a) * area_sd,
        _ => d_da / eta * area_sd,
    };
    let g_i0_rel = if from_work { 0.0 } else { g_i0.1 / g_i0.0 };
    let g_sd = g.abs()
        * (g_i0_rel.powi(2) + (d_ds * s_sd / eta).powi(2) + area_rel.powi(2) + (band.unwrap_or(0.0) / eta).powi(2))
            .sqrt();
    let window = window_ratio_at(finest, s);
    if area.is_none() {
        notes.push("no crack_area_m2: eta_test at the full extent the simulations ran to".into());
    }
    if !row.contains_key("speed_sd") {
        notes.push("no speed_sd: the crack speed taken as exact".into());
    }
    Ok(Corrected {
        name: name.to_string(),
        refused: None,
        thickness_ratio: rt,
        platen_speed,
        speed_over_c_r: (s, s_sd),
        crack_area: area,
        g_i0,
        eta_test: (eta, eta_sd),
        band,
        g_idc: (g, g_sd),
        curves: (finest[0].series.clone(), next.map(|n| n[0].series.clone())),
        curve_force: simulated,
        work: (test_work, simulated_work),
        window: (window, window * g_i0.0),
        notes,
    })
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

/// The refusals among `rows`, as one input error naming each (None when every test was
/// answered): what the command line exits with, after printing the answers it has.
pub fn refusals(rows: &[Corrected]) -> Option<Error> {
    let why: Vec<&str> = rows.iter().filter_map(|r| r.refused.as_deref()).collect();
    (!why.is_empty()).then(|| {
        Error::Input(format!(
            "{} of {} tests could not be answered: {}",
            why.len(),
            rows.len(),
            why.join("; ")
        ))
    })
}

/// Header of the corrected table; units after the last underscore.
pub const CORRECTED_HEADER: &str = "name,thickness_ratio_1,platen_speed_m_s,speed_over_c_R_1,speed_over_c_R_sd_1,crack_area_m2,G_I0_J_m2,G_I0_sd_J_m2,eta_test_1,eta_test_sd_1,eta_test_band_1,G_Idc_J_m2,G_Idc_sd_J_m2,curve,band_curve,curve_force_N,test_work_J,curve_work_J,window_ratio_1,G_Idc_window_J_m2,notes,refused";

/// The corrected table as CSV text.
pub fn to_csv(rows: &[Corrected]) -> String {
    let header: Vec<&str> = CORRECTED_HEADER.split(',').collect();
    let opt = |x: Option<f64>, f: fn(f64) -> String| x.map_or(String::new(), f);
    crate::output::csv_text(
        &header,
        rows.iter().map(|r| {
            if let Some(why) = &r.refused {
                let mut cells = vec![String::new(); header.len()];
                cells[0] = r.name.clone();
                cells[header.len() - 1] = why.clone();
                return cells;
            }
            vec![
                r.name.clone(),
                r.thickness_ratio.to_string(),
                opt(r.platen_speed, |v| v.to_string()),
                format!("{:.6}", r.speed_over_c_r.0),
                format!("{:.6}", r.speed_over_c_r.1),
                opt(r.crack_area, |a| format!("{a:.6e}")),
                format!("{:.6e}", r.g_i0.0),
                format!("{:.6e}", r.g_i0.1),
                format!("{:.6}", r.eta_test.0),
                format!("{:.6}", r.eta_test.1),
                opt(r.band, |b| format!("{b:.6}")),
                format!("{:.6e}", r.g_idc.0),
                format!("{:.6e}", r.g_idc.1),
                r.curves.0.clone(),
                r.curves.1.clone().unwrap_or_default(),
                opt(r.curve_force, |f| format!("{f:.4e}")),
                opt(r.work.0, |w| format!("{w:.4e}")),
                opt(r.work.1, |w| format!("{w:.4e}")),
                format!("{:.6}", r.window.0),
                format!("{:.6e}", r.window.1),
                r.notes.join("; "),
                String::new(),
            ]
        }),
    )
}
