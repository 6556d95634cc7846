//! The simulated curves `correct` reads: η_test (and the window ratio) against v/c_R per
//! series, from a `report fracture` folder or a sweep folder, and the choice and interpolation
//! of the curves that fit a test (its shell, platen motion, loading, speed and crack area).

use crate::error::{Error, Result};
use std::path::Path;

/// A test whose platens move slower than this [m/s] is quasi-static: it takes the curve whose
/// platens were held during the crack (the static tests ran at 8.3e-5 m/s, the dynamic ones
/// at 1.3–1.5 m/s).
pub const QUASI_STATIC_PLATENS: f64 = 0.01;

/// How far a moving-platen curve's platen speed may lie from the test's, relative [-].
const PLATEN_SPEED_MATCH: f64 = 0.25;

/// Series whose works, or forces, at the crack's start lie this close are one loading,
/// relative [-].
const LOADING_MATCH: f64 = 0.05;

/// One point of a simulated curve: one crack speed of one series.
#[derive(Clone, Debug, PartialEq)]
pub struct CurvePoint {
    /// the series (report) or case folder (sweep) it comes from
    pub series: String,
    /// elements of its lattice: its resolution
    pub elements: usize,
    /// thickness ratio Rt = e/r_m of the simulated sphere [-]
    pub thickness_ratio: f64,
    /// the platens' speed during the crack [m/s] (0: held, a static test)
    pub platen_speed: f64,
    /// the platens' mean force when the crack started [N] (None where not known)
    pub start_force: Option<f64>,
    /// the platens' work up to the crack's start, W_0 [J]: the loading, in the measure of a
    /// test's G_I0 = W/A (None where not known)
    pub start_work: Option<f64>,
    /// v/c_R [-]
    pub speed_over_c_r: f64,
    /// c_R of the run [m/s]
    pub c_r: f64,
    /// η_test = D/W at the full extent of the run [-]
    pub eta_test: f64,
    /// η_test over the crack area: `[A [m²], D/W [-]]`, by area (empty where not known)
    pub extent: Vec<[f64; 2]>,
    /// the window ratio G_ID/G_I0 [-] (NaN where the run has none)
    pub window_ratio: f64,
}

/// Reads the curves of a `report fracture` folder (its `fracture_sphere.csv`, with the
/// extents from the `curves_<series>.csv` beside it where they are; series without face
/// contact left out) or of a sweep folder (every `case-*/summary.json` of a completed crack
/// run with a thickness ratio). Refuses curves without η_test.
pub fn read_curves(dir: &Path) -> Result<Vec<CurvePoint>> {
    let report = dir.join("fracture_sphere.csv");
    if report.is_file() {
        return read_report_curves(&report);
    }
    let mut out = Vec::new();
    let mut without_eta = 0;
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
        let (Some(rt), Some(s), Some(cr)) = (
            f["thickness_ratio"].as_f64(),
            f["speed_over_c_R"].as_f64(),
            f["c_R"].as_f64(),
        ) else {
            continue;
        };
        if v["status"] != "completed" {
            continue;
        }
        let Some(eta) = f["eta_test"].as_f64().filter(|x| x.is_finite()) else {
            without_eta += 1;
            continue;
        };
        // A sweep's cases at one resolution are one series.
        let elements = v["elements"].as_u64().unwrap_or(0) as usize;
        let extent = f["eta_test_curve"]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|p| Some([p[0].as_f64()?, p[1].as_f64()?]))
                    .filter(|p| p[0].is_finite() && p[1].is_finite())
                    .collect()
            })
            .unwrap_or_default();
        out.push(CurvePoint {
            series: format!("{}, {elements} elements", dir.display()),
            elements,
            thickness_ratio: rt,
            platen_speed: f["platen_speed_m_s"].as_f64().unwrap_or(0.0),
            start_force: f["crack_start_force_N"].as_f64(),
            start_work: f["work_at_crack_start"].as_f64(),
            speed_over_c_r: s,
            c_r: cr,
            eta_test: eta,
            extent: sorted_extent(extent),
            window_ratio: f["ratio"].as_f64().unwrap_or(f64::NAN),
        });
    }
    if out.is_empty() {
        return Err(Error::Input(if without_eta > 0 {
            format!(
                "{}: {without_eta} completed crack run(s), none with eta_test (D/W, the ratio `correct` applies): they were written before it was computed; run the sweep again",
                dir.display()
            )
        } else {
            format!(
                "{}: no completed crack runs with a thickness ratio (case-*/summary.json from `shellcrack sweep` on a sphere crack scene)",
                dir.display()
            )
        }));
    }
    Ok(out)
}

/// Points sorted by area, non-finite ones left out.
fn sorted_extent(mut e: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    e.retain(|p| p[0].is_finite() && p[1].is_finite());
    e.sort_by(|a, b| a[0].total_cmp(&b[0]));
    e
}

/// A CSV table's header and rows of cells (trimmed), for the report's files.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn read(path: &Path) -> Result<Table> {
        let text = crate::input::read_text(path).map_err(Error::read(path))?;
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .unwrap_or_default()
            .split(',')
            .map(|h| h.trim().to_string())
            .collect();
        no_duplicate_columns(path, &header)?;
        let rows = lines
            .filter(|l| !l.trim().is_empty())
            .map(|l| l.split(',').map(|c| c.trim().to_string()).collect())
            .collect();
        Ok(Table { header, rows })
    }

    fn column(&self, path: &Path, name: &str, why: &str) -> Result<usize> {
        self.header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| Error::Input(format!("{}: no column {name}{why}", path.display())))
    }

    /// The number in row `n` (0-based) column `k`; None for an empty or missing cell.
    fn num(&self, path: &Path, n: usize, k: usize) -> Result<Option<f64>> {
        match self.rows[n].get(k).map(String::as_str) {
            None | Some("") => Ok(None),
            Some(c) => c
                .parse()
                .map(Some)
                .map_err(|_| Error::Input(format!("{}:{}: not a number: {c}", path.display(), n + 2))),
        }
    }
}

/// What to say where a curves file lacks η_test.
const NO_ETA: &str = " (eta_test = D/W, the ratio `correct` applies): the curves come from an older `report fracture`; run the sphere series again (`shellcrack report fracture --only sphere_rt080_2_through --out DIR`, or `--only sphere` for all)";

/// The rows of a `report fracture` sphere CSV with a thickness ratio and η_test.
fn read_report_curves(path: &Path) -> Result<Vec<CurvePoint>> {
    let t = Table::read(path)?;
    let (rt, s, cr, eta) = (
        t.column(path, "thickness_ratio_1", "")?,
        t.column(path, "speed_over_c_R_1", "")?,
        t.column(path, "c_R_m_s", "")?,
        t.column(path, "eta_test_1", NO_ETA)?,
    );
    let optional = |name: &str| t.header.iter().position(|h| h == name);
    let (series, elements, platens, force, work, ratio) = (
        optional("series"),
        optional("elements"),
        optional("platen_speed_m_s"),
        optional("crack_start_force_N"),
        optional("crack_start_work_J"),
        optional("ratio_1"),
    );
    let mut out: Vec<CurvePoint> = Vec::new();
    for n in 0..t.rows.len() {
        let name = series.and_then(|k| t.rows[n].get(k)).cloned().unwrap_or_default();
        if name.ends_with("_without_contact") {
            continue;
        }
        let opt = |k: Option<usize>| -> Result<Option<f64>> { k.map_or(Ok(None), |k| t.num(path, n, k)) };
        if let (Some(rt), Some(s), Some(cr), Some(eta)) = (
            t.num(path, n, rt)?,
            t.num(path, n, s)?,
            t.num(path, n, cr)?,
            t.num(path, n, eta)?,
        ) && eta.is_finite()
        {
            out.push(CurvePoint {
                series: name,
                elements: opt(elements)?.unwrap_or(0.0) as usize,
                thickness_ratio: rt,
                platen_speed: opt(platens)?.unwrap_or(0.0),
                start_force: opt(force)?,
                start_work: opt(work)?,
                speed_over_c_r: s,
                c_r: cr,
                eta_test: eta,
                extent: Vec::new(),
                window_ratio: opt(ratio)?.unwrap_or(f64::NAN),
            });
        }
    }
    if out.is_empty() {
        return Err(Error::Input(format!(
            "{}: no rows with a thickness ratio and eta_test_1{NO_ETA}",
            path.display()
        )));
    }
    // Each series' extents, where the report left its curves beside the table.
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut names: Vec<String> = out.iter().map(|p| p.series.clone()).collect();
    names.dedup();
    for name in names.iter().filter(|n| !n.is_empty()) {
        let file = dir.join(format!("curves_{name}.csv"));
        if !file.is_file() {
            continue;
        }
        let c = Table::read(&file)?;
        let (s, a, eta) = (
            c.column(&file, "speed_over_c_R_1", "")?,
            c.column(&file, "A_m2", "")?,
            c.column(&file, "eta_test_1", NO_ETA)?,
        );
        for n in 0..c.rows.len() {
            let (Some(s), Some(a), Some(eta)) = (c.num(&file, n, s)?, c.num(&file, n, a)?, c.num(&file, n, eta)?)
            else {
                continue;
            };
            if let Some(p) = out
                .iter_mut()
                .find(|p| &p.series == name && (p.speed_over_c_r - s).abs() <= 1e-9)
            {
                p.extent.push([a, eta]);
            }
        }
    }
    for p in &mut out {
        p.extent = sorted_extent(std::mem::take(&mut p.extent));
    }
    Ok(out)
}

/// The curves of one shell and platen motion, finest resolution first: each a series' points
/// by speed (two speeds or more; a sweep's cases of one resolution are one series).
#[derive(Clone, Debug, PartialEq)]
pub struct Curves {
    /// by resolution, the finest first
    pub by_resolution: Vec<Vec<CurvePoint>>,
}

/// What a test says of its loading: its G_I0 [J/m²] and crack area [m²] (None: the full
/// extent a curve ran to), whose product is its platens' work W, and its peak force [N].
/// `TestLoad::default()` says nothing: the largest loading simulated.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TestLoad {
    /// G_I0 = W/A [J/m²]
    pub g_i0: Option<f64>,
    /// the crack area [m²]
    pub area: Option<f64>,
    /// the peak force [N]
    pub peak_force: Option<f64>,
}

impl TestLoad {
    /// The test's work W = G_I0 · A [J], A its crack area or else the full extent of the
    /// curve point `p` (None where `p` has no extent).
    pub fn work(&self, p: &CurvePoint) -> Option<f64> {
        Some(self.g_i0? * self.area.or_else(|| p.extent.last().map(|e| e[0]))?)
    }
}

/// The curves for a test of thickness ratio `rt` (within 0.5 %) whose platens moved at
/// `platen_speed` [m/s] (None: not given, a static test), loaded as `load` says: of the
/// loadings simulated, the one whose platens' work at the crack's start is nearest (in ratio)
/// to the test's work W = G_I0 · A, since η_test = D/W belongs to the state the test was in by
/// its own measure; where a curve lacks its work or extent, the one whose force at the
/// crack's start is nearest to the test's peak force, or else the largest. An error names
/// what the curves have when none fits.
pub fn curves_for(curves: &[CurvePoint], rt: f64, platen_speed: Option<f64>, load: &TestLoad) -> Result<Curves> {
    let same_shell = |p: &CurvePoint| (p.thickness_ratio - rt).abs() <= 5e-3 * rt;
    let moving = platen_speed.filter(|v| *v > QUASI_STATIC_PLATENS);
    let same_platens = |p: &CurvePoint| match moving {
        None => p.platen_speed <= QUASI_STATIC_PLATENS,
        Some(v) => (p.platen_speed - v).abs() <= PLATEN_SPEED_MATCH * v,
    };
    let fitting: Vec<&CurvePoint> = curves.iter().filter(|p| same_shell(p) && same_platens(p)).collect();
    // How far a point's loading lies from the test's: by the work where every point has it.
    let by_work = fitting.iter().all(|p| p.start_work.is_some() && load.work(p).is_some());
    let distance = |p: &CurvePoint| match (by_work, load.peak_force) {
        (true, _) => (p.start_work.unwrap_or(0.0) / load.work(p).unwrap_or(1.0)).ln().abs(),
        (false, Some(f)) => (p.start_force.unwrap_or(0.0) - f).abs(),
        (false, None) => -p.start_force.unwrap_or(0.0),
    };
    let chosen = fitting
        .iter()
        .min_by(|a, b| distance(a).total_cmp(&distance(b)))
        .map(|p| (p.start_work, p.start_force));
    // One loading at every resolution: squeezed to the same work (the tests' work), or to the
    // same force (the tests' peak force), which a finer, stiffer wall reaches at another work.
    let near = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => (a - b).abs() <= LOADING_MATCH * b.abs(),
        (None, None) => true,
        _ => false,
    };
    let same_loading =
        |p: &CurvePoint| chosen.is_some_and(|(w, f)| (w.is_some() && near(p.start_work, w)) || near(p.start_force, f));
    let mut merged: Vec<Vec<CurvePoint>> = Vec::new();
    for p in fitting.into_iter().filter(|p| same_loading(p)) {
        match merged.iter_mut().find(|g| g[0].series == p.series) {
            Some(g) => g.push(p.clone()),
            None => merged.push(vec![p.clone()]),
        }
    }
    merged.retain(|g| g.len() >= 2);
    for g in &mut merged {
        g.sort_by(|a, b| a.speed_over_c_r.total_cmp(&b.speed_over_c_r));
    }
    merged.sort_by(|a, b| b[0].elements.cmp(&a[0].elements));
    if merged.is_empty() {
        let mut have: Vec<String> = curves
            .iter()
            .map(|p| format!("Rt {:.4} {}", p.thickness_ratio, platens_text(p.platen_speed)))
            .collect();
        have.sort();
        have.dedup();
        return Err(Error::Input(format!(
            "no simulated curve (two speeds or more) for thickness ratio {rt} {}; the curves have {}{}",
            match moving {
                None => "with the platens held during the crack".to_string(),
                Some(v) => format!(
                    "with platens moving at {v} m/s ± {:.0} % during the crack",
                    100.0 * PLATEN_SPEED_MATCH
                ),
            },
            have.join(", "),
            if moving.is_some() {
                " (`report fracture --only dynamic` makes the moving-platen curves)"
            } else {
                ""
            }
        )));
    }
    Ok(Curves { by_resolution: merged })
}

fn platens_text(v: f64) -> String {
    if v <= QUASI_STATIC_PLATENS {
        "(platens held)".into()
    } else {
        format!("(platens at {v} m/s)")
    }
}

/// η_test of point `p` at crack area `area` [m²] (None: the full extent) and its slope
/// dη/dA [1/m²]; an error where the simulated crack never reached that area or the point has
/// no extent.
fn eta_at(p: &CurvePoint, area: Option<f64>) -> Result<(f64, f64)> {
    let Some(a) = area else {
        return Ok((p.eta_test, 0.0));
    };
    let e = &p.extent;
    let largest = e.last().map_or(0.0, |q| q[0]);
    if e.len() < 2 {
        return Err(Error::Input(format!(
            "{} at v/c_R = {}: no eta_test over the crack area (curves_{}.csv beside the report, or a sweep's summary.json), so a crack area cannot pick its point",
            p.series, p.speed_over_c_r, p.series
        )));
    }
    if a > largest * (1.0 + 1e-9) {
        return Err(Error::Input(format!(
            "crack area {a:.4e} m²: the simulated crack ({} at v/c_R = {}) reached {largest:.4e} m² at most: refusing to extrapolate",
            p.series, p.speed_over_c_r
        )));
    }
    let k = e.partition_point(|q| q[0] < a).clamp(1, e.len() - 1);
    let (lo, hi) = (e[k - 1], e[k]);
    let slope = (hi[1] - lo[1]) / (hi[0] - lo[0]);
    Ok((lo[1] + slope * (a - lo[0]), slope))
}

/// η_test on one resolution's points (by speed) at `s` = v/c_R and `area`: (η, dη/ds,
/// dη/dA). Errors for a speed outside the simulated range.
pub fn interpolate(points: &[CurvePoint], s: f64, area: Option<f64>) -> Result<(f64, f64, f64)> {
    let (lo, hi) = (points[0].speed_over_c_r, points[points.len() - 1].speed_over_c_r);
    if !(lo..=hi).contains(&s) {
        return Err(Error::Input(format!(
            "speed v/c_R = {s:.4} lies outside the simulated range [{lo:.4}, {hi:.4}] of {} for thickness ratio {}: refusing to extrapolate",
            points[0].series, points[0].thickness_ratio
        )));
    }
    let (a, b, t) = bracket(points, s);
    let ((ea, sa), (eb, sb)) = (eta_at(a, area)?, eta_at(b, area)?);
    let slope = (eb - ea) / (b.speed_over_c_r - a.speed_over_c_r);
    Ok((ea + t * (eb - ea), slope, sa + t * (sb - sa)))
}

/// The window ratio at `s` on one resolution's points, linearly (NaN where a bracket has none).
pub(super) fn window_ratio_at(points: &[CurvePoint], s: f64) -> f64 {
    let (a, b, t) = bracket(points, s);
    a.window_ratio + t * (b.window_ratio - a.window_ratio)
}

/// The two points (by speed, two or more) around `s` = v/c_R, the outer two beyond the ends,
/// and where `s` lies between them (0 at the first, 1 at the second).
fn bracket(points: &[CurvePoint], s: f64) -> (&CurvePoint, &CurvePoint, f64) {
    let k = points
        .partition_point(|p| p.speed_over_c_r < s)
        .clamp(1, points.len() - 1);
    let (a, b) = (&points[k - 1], &points[k]);
    (a, b, (s - a.speed_over_c_r) / (b.speed_over_c_r - a.speed_over_c_r))
}

/// The mean c_R [m/s] of one resolution's points.
pub(super) fn mean_c_r(points: &[CurvePoint]) -> f64 {
    points.iter().map(|p| p.c_r).sum::<f64>() / points.len() as f64
}

/// Refuses a table whose header names a column twice (which of the two would be read?).
pub(super) fn no_duplicate_columns<S: AsRef<str>>(path: &Path, header: &[S]) -> Result<()> {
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
