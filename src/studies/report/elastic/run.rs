//! `report elastic` as a whole: the plan of cases at their resolutions, and what the report
//! folder gets (`elastic.md`, `elastic.csv`, `elastic.png`).

use super::cases::{
    CaseResult, Method, SPHERE_SCENE, bar_case, plate_case, sphere_case, sphere_of, sphere_platens_case,
};
use super::graded::graded_bar_case;
use super::references::Support;
use super::references::{shell_dimensions, shell_shear_ratio};
use crate::error::{Error, Result};
use crate::scene::parse_scene;
use crate::scene::schema::CalibrationSpecimen;
use crate::studies::report::plot::{Frame, Series, Style, TAB10, plot_png};
use std::path::Path;
use std::time::Instant;

/// One planned run of the report.
#[derive(Clone, Copy, Debug)]
enum Plan {
    Plate(Support, f64, CalibrationSpecimen, Method),
    Bar(f64, f64),
    Sphere(f64, CalibrationSpecimen, Method),
    SpherePlatens(f64, CalibrationSpecimen, Method),
    GradedBar(f64),
}

impl Plan {
    fn run(self) -> Result<Vec<CaseResult>> {
        match self {
            Plan::Plate(s, n, c, m) => plate_case(s, n, c, m, 1).map(|r| vec![r]),
            Plan::Bar(n, safety) => bar_case(n, safety, 1).map(|r| vec![r]),
            Plan::Sphere(n, c, m) => sphere_case(n, c, m, 1).map(|r| vec![r]),
            Plan::SpherePlatens(n, c, m) => sphere_platens_case(n, c, m, 1).map(|r| vec![r]),
            Plan::GradedBar(safety) => graded_bar_case(safety, 1),
        }
    }

    fn label(self) -> String {
        let m = |m: Method| match m {
            Method::Static => "static".to_string(),
            Method::Relax(s) => format!("relax, safety {s}"),
        };
        let c = |c: CalibrationSpecimen| match c {
            CalibrationSpecimen::Bulk => "bulk calibration",
            CalibrationSpecimen::Wall => "wall calibration",
        };
        match self {
            Plan::Plate(s, n, ca, me) => format!("plate {s:?}, {n} through, {}, {}", c(ca), m(me)),
            Plan::Bar(n, s) => format!("bar, {n} across, safety {s}"),
            Plan::Sphere(n, ca, me) => format!("sphere Rt 0.08, {n} through, {}, {}", c(ca), m(me)),
            Plan::SpherePlatens(n, ca, me) => {
                format!("sphere Rt 0.08 between platens, {n} through, {}, {}", c(ca), m(me))
            }
            Plan::GradedBar(s) => format!("graded bar, 4 and 8 across, safety {s}"),
        }
    }
}

/// The runs of the report: the quick one (under 3 minutes here) or the full one.
fn plans(quick: bool) -> Vec<Plan> {
    use CalibrationSpecimen::{Bulk, Wall};
    use Method::{Relax, Static};
    use Support::{Clamped, SimplySupported};
    let mut p = Vec::new();
    let through: &[f64] = if quick { &[1.0, 2.0, 3.0] } else { &[1.0, 2.0, 3.0, 4.0] };
    for &n in through {
        p.push(Plan::Plate(Clamped, n, Bulk, Static));
    }
    // The wall calibration from 2 through (a plate one element thick has no wall to
    // calibrate); 4 through is left to `examples/elastic_case` (its 8 calibration plates take
    // minutes).
    for &n in if quick { &[2.0][..] } else { &[2.0, 3.0][..] } {
        p.push(Plan::Plate(Clamped, n, Wall, Static));
    }
    for &n in if quick { &[1.0][..] } else { &[1.0, 2.0][..] } {
        for s in [0.3, 0.9] {
            p.push(Plan::Plate(Clamped, n, Bulk, Relax(s)));
        }
    }
    if !quick {
        for n in [1.0, 2.0, 3.0] {
            p.push(Plan::Plate(SimplySupported, n, Bulk, Static));
        }
        p.push(Plan::Plate(SimplySupported, 2.0, Wall, Static));
    }
    for &n in if quick {
        &[3.0, 4.0][..]
    } else {
        &[2.0, 3.0, 4.0, 6.0, 8.0][..]
    } {
        for s in [0.3, 0.9] {
            p.push(Plan::Bar(n, s));
        }
    }
    p.push(Plan::GradedBar(0.3));
    for &n in if quick { &[2.0][..] } else { &[1.0, 2.0, 3.0, 4.0][..] } {
        p.push(Plan::Sphere(n, Bulk, Static));
    }
    for &n in if quick { &[2.0][..] } else { &[2.0, 3.0][..] } {
        p.push(Plan::Sphere(n, Wall, Static));
    }
    // Between platens by relaxation: with one or two elements in contact the static solver
    // stalls (at 6.5e-5 on the 1-through shell).
    if !quick {
        for n in [1.0, 2.0] {
            for s in [0.3, 0.9] {
                p.push(Plan::SpherePlatens(n, Bulk, Relax(s)));
            }
        }
        p.push(Plan::SpherePlatens(2.0, Wall, Relax(0.9)));
    }
    p
}

/// A run that failed: what it was and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Failed {
    /// the run
    pub label: String,
    /// why
    pub reason: String,
}

/// Runs the elastic report and writes `elastic.md`, `elastic.csv` and `elastic.png` into
/// `dir`; returns the runs that finished and those that did not.
pub fn report_elastic(dir: &Path, quick: bool, progress: &dyn Fn(&str)) -> Result<(Vec<CaseResult>, Vec<Failed>)> {
    std::fs::create_dir_all(dir).map_err(Error::write(dir))?;
    let t = Instant::now();
    let plan = plans(quick);
    let (mut done, mut failed) = (Vec::new(), Vec::new());
    for (k, p) in plan.iter().enumerate() {
        match p.run() {
            Ok(rows) => {
                let errors: Vec<String> = rows.iter().map(|r| format!("{:+.1} %", 100.0 * r.error)).collect();
                progress(&format!(
                    "[{}/{}] {}: error {} in {:.1} s",
                    k + 1,
                    plan.len(),
                    p.label(),
                    errors.join(", "),
                    rows.last().map_or(0.0, |r| r.wall_time_s)
                ));
                done.extend(rows);
            }
            Err(reason) => {
                progress(&format!("[{}/{}] {}: failed: {reason}", k + 1, plan.len(), p.label()));
                failed.push(Failed {
                    label: p.label(),
                    reason: reason.to_string(),
                });
            }
        }
    }
    let total = t.elapsed().as_secs_f64();
    write_csv(&dir.join("elastic.csv"), &done)?;
    let md = dir.join("elastic.md");
    std::fs::write(&md, markdown(&done, &failed, quick, total)).map_err(Error::write(&md))?;
    plot(&dir.join("elastic.png"), &done)?;
    Ok((done, failed))
}

fn write_csv(path: &Path, rows: &[CaseResult]) -> Result<()> {
    let header = "case,quantity,through_1,calibration,method,safety_1,elements,beams,dt_s,steps,wall_time_s,young_Pa,poisson_1,analytic,dem,error_1,specimen_young_Pa,specimen_error_1";
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.6e}"));
    let lines = rows.iter().map(|r| {
        vec![
            r.case.to_string(),
            r.quantity.to_string(),
            r.through.to_string(),
            r.calibration.to_string(),
            r.method.to_string(),
            opt(r.safety),
            r.elements.to_string(),
            r.beams.to_string(),
            opt(r.dt),
            r.steps.to_string(),
            format!("{:.3}", r.wall_time_s),
            format!("{:.6e}", r.young),
            format!("{:.6}", r.poisson),
            format!("{:.6e}", r.analytic),
            format!("{:.6e}", r.dem),
            format!("{:.6}", r.error),
            opt(r.specimen_young),
            opt(r.specimen_error),
        ]
    });
    let csv = crate::output::csv_text(&header.split(',').collect::<Vec<_>>(), lines);
    std::fs::write(path, csv).map_err(Error::write(path))
}

/// What each case compares against, for the Markdown.
fn reference_of(case: &str) -> &'static str {
    match case {
        "plate_clamped" => {
            "Circular plate, a = 10 mm, h = 0.5 mm (h/a = 0.05), clamped (held annulus outside r = a), central load over radius h/2 (rigid punch of 1 µm). Reference: Kirchhoff `16πD/a²` with Mindlin's shear deflection `P (1/2 + ln(a/c)) / (2π κ G h)` added (κ = 5/6, c = h/2)."
        }
        "plate_simply_supported" => {
            "The same plate, its outer ring of elements held in z only. Reference: Kirchhoff `16πD/a² (1+ν)/(3+ν)` plus the same shear deflection. The ring, one element wide but several deep, also resists some rotation: a support between simple and clamped."
        }
        "bar_pulse" => {
            "Bar 40 × 2 × 2 mm, one end set moving at 0.01 m/s; front speed between stations at L/4 and L/2 (half-step crossing of the mean axial velocity). Reference: `√(E/ρ)`."
        }
        "graded_bar_modulus" => {
            "Bar 160 × 8 × 8 mm (`scenes/validation/bar_graded.ron`), 4 elements across below x = 78 mm, 8 beyond 80 mm, linear between: a static tension (strain 1e-4, sliding grips one coarse radius deep). Reference: the uniform bars of each size (the same scene without its band, and at the band's size) in series, `1/E = f/E_coarse + (1 − f)/E_fine` with their own static moduli (f: the coarse share of the length, to mid-transition). The calibration holds across the size change when the two agree."
        }
        "graded_bar_speed" => {
            "The graded bar, a right-running Gaussian pulse (σ = 6 mm, from x = 40 mm; u = A g, v = −c₀ A g′ with c₀ the coarse bar's rod speed), timed by the centroid of the mean v_x² at two stations in each part (through = the part's elements across). Reference: `√(E/ρ)` with the own static modulus of the uniform bar of that size."
        }
        "uniform_bar_backscatter" => {
            "The uniform coarse bar (the graded scene without its band), the same pulse: the kinetic and strain energy below 2σ short of where the size change would be, once a reflection from it would be back at x₀, over the pulse's energy (the lattice's own scattering and the pulse's start; nothing is expected). The error column is that share."
        }
        "graded_bar_reflection" => {
            "The graded bar, the same pulse and measure: the energy back in the coarse part minus the uniform bar's (above), over the pulse's energy: the share reflected by the size change (issue 30's bound: under 2 %). The error column is that share."
        }
        "sphere_rt080_platens" => {
            "The same sphere between two rigid frictionless platens (penalty contact, k = 1e8 N/m), each placed touching it and moved 0.5 µm towards the centre; the platen force over the 1 µm approach. Same reference (Reissner); this one includes the local indentation under the contacts."
        }
        "sphere_rt080" => {
            "Hollow sphere Rt = 0.08 (r_ext = 14.85 mm), poles pushed together 1 µm by rigid caps of radius e/2 (elements held along the axis). Reference: Reissner's point-load stiffness per pole `4 E e² / (r_m √(3(1−ν²)))`, two poles in series."
        }
        _ => "",
    }
}

fn markdown(rows: &[CaseResult], failed: &[Failed], quick: bool, total: f64) -> String {
    let mut md = format!(
        "# Elastic validation report{}\n\nEach case measures the lattice's E and ν by tension tests on its packing recipe (the scenes in `scenes/validation/`, on the crack scenes' recipe: `Calibrated(young: 4.5e9, poisson: 0.25)`, dispersion 0.2, solid fraction 0.6, Delaunay gap 0.2, the beams from its calibration) and compares the DEM value with the analytic one at that E and ν (physics.md §8). Calibration `bulk`: the beams from tension tests on cubes, E and ν measured again on two cubes of the run's beams; `wall`: E_μ scaled so that plates as many elements thick as the wall (8 of them, at the bulk's r_μ) have the target E, compared at that E and the plates' ν. `static`: the static solver, assembled tangent and sparse Cholesky (steps = force evaluations, no time step); `relax`: damped explicit dynamics until the largest free force is 1e-4 of the largest reaction (between platens, of the force Reissner expects); `explicit`: the undamped time integration. Wall time includes building the lattice and the tension tests. Total {total:.0} s on this machine.\n",
        if quick { " (quick mode)" } else { "" }
    );
    let mut cases: Vec<&str> = rows.iter().map(|r| r.case.as_str()).collect();
    cases.dedup();
    for case in cases {
        let first = rows.iter().find(|r| r.case == case).expect("listed");
        let own = rows.iter().any(|r| r.case == case && r.specimen_young.is_some());
        let extra = if own {
            " E of this bar [Pa] | error against √(E_bar/ρ) |"
        } else {
            ""
        };
        let extra_rule = if own { "---|---|" } else { "" };
        md += &format!(
            "\n## {case}\n\n{}\n\nCompared: {}, at the E and ν of the specimen the run is calibrated against (bulk: a cube; wall: a plate as many elements thick as the wall, pulled in its plane), measured by tension tests of the run's beams.\n\n",
            reference_of(case),
            first.quantity
        );
        if case == "sphere_rt080" {
            // The embedded scene parses: every case above was built from it.
            let sphere = parse_scene(SPHERE_SCENE.1, Path::new(SPHERE_SCENE.0), &[])
                .map_err(Error::from)
                .and_then(|l| sphere_of(&l.scene))
                .expect("the embedded sphere scene");
            let (r_m, e) = shell_dimensions(sphere.0, sphere.1);
            md += &format!(
                "Reissner's thin-shell theory leaves out transverse shear; estimated as for the plate over the shell's bending length, it would add {:.0} % to the compliance at this E and ν (the reference stiffness would be {:.0} % lower).\n\n",
                100.0 * shell_shear_ratio(first.young, first.poisson, e, r_m, 0.5 * e),
                100.0 * (1.0 - 1.0 / (1.0 + shell_shear_ratio(first.young, first.poisson, e, r_m, 0.5 * e)))
            );
        }
        md += &format!(
            "| through | calibration | method | safety | elements | beams | dt [s] | steps | wall time [s] | E [Pa] | ν | analytic | DEM | error |{extra}\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|{extra_rule}\n"
        );
        for r in rows.iter().filter(|r| r.case == case) {
            let more = match (own, r.specimen_young, r.specimen_error) {
                (true, Some(e), Some(x)) => format!(" {e:.4e} | {:+.1} % |", 100.0 * x),
                (true, ..) => " – | – |".into(),
                _ => String::new(),
            };
            md += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} | {:.1} | {:.4e} | {:.4} | {:.4e} | {:.4e} | {:+.1} % |{more}\n",
                r.through,
                r.calibration,
                r.method,
                r.safety.map_or("–".into(), |s| s.to_string()),
                r.elements,
                r.beams,
                r.dt.map_or("–".into(), |d| format!("{d:.3e}")),
                r.steps,
                r.wall_time_s,
                r.young,
                r.poisson,
                r.analytic,
                r.dem,
                100.0 * r.error
            );
        }
    }
    if !failed.is_empty() {
        md += "\n## Runs that did not finish\n\n";
        for f in failed {
            md += &format!("- {}: {}\n", f.label, f.reason);
        }
    }
    md += "\n![|error| against wall time](elastic.png)\n";
    md
}

/// |error| against wall time, log–log, one line per case and method (points by resolution).
fn plot(path: &Path, rows: &[CaseResult]) -> Result<()> {
    let colours = TAB10;
    let key = |r: &CaseResult| {
        format!(
            "{} ({}, {}{})",
            r.case,
            r.calibration,
            r.method,
            r.safety.map_or(String::new(), |s| format!(" {s}"))
        )
    };
    let mut keys: Vec<String> = Vec::new();
    for r in rows {
        let k = key(r);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    let names: Vec<String> = keys.clone();
    let series: Vec<Series> = names
        .iter()
        .enumerate()
        .map(|(i, k)| Series {
            name: k,
            points: rows
                .iter()
                .filter(|r| &key(r) == k)
                .map(|r| (r.wall_time_s.max(1e-3).log10(), r.error.abs().max(1e-4).log10()))
                .collect(),
            style: Style::LineMarkers,
            colour: colours[i % colours.len()],
        })
        .collect();
    let (tmin, tmax) = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    let (tmin, tmax) = if tmin.is_finite() {
        (tmin.floor(), tmax.ceil().max(tmin.floor() + 1.0))
    } else {
        (-1.0, 3.0)
    };
    let emin = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold(0.0f64, f64::min);
    // Room below the lowest point for the legend (lower left).
    let ymin = (emin - 1.2).floor().max(-6.0);
    let frame = Frame {
        title: "Elastic validations: error against wall time",
        x_label: "log10 wall time [s]",
        y_label: "log10 |relative error|",
        x: (tmin, tmax),
        y: (ymin, 0.0),
        legend_upper_right: false,
    };
    plot_png(path, &frame, &series)
}
