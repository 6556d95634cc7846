//! Reports: `report fracture` runs the plate validation of physics.md §8 (an edge crack in a
//! stretched plate at several fractions of c_R) and writes a table (Markdown), the raw numbers
//! (CSV) and a plot (PNG) of G_ID/G_I0 against v/c_R with Freund's g(v) ≈ 1 − v/c_R.

use crate::app::{HeadlessOptions, run_headless};
use crate::scene::{build_scene, parse_scene};
pub mod elastic;

use plotters::prelude::*;
use std::path::Path;

/// The plate crack scene the report runs (the shipped `scenes/plate_crack.ron`).
const PLATE_SCENE: &str = include_str!("../scenes/plate_crack.ron");

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// markers only
    Markers,
    /// a line only
    Line,
    /// a line through markers
    LineMarkers,
}

/// One series of a plot.
pub struct Series<'a> {
    /// legend
    pub name: &'a str,
    /// points (x, y)
    pub points: Vec<(f64, f64)>,
    /// how the points are drawn
    pub style: Style,
    /// colour
    pub colour: RGBColor,
}

/// Writes a PNG plot (1000×700) with axes, labels and a legend.
pub fn plot_png(path: &Path, title: &str, x_label: &str, y_label: &str, x: (f64, f64), y: (f64, f64), series: &[Series]) -> Result<(), String> {
    static FONT: std::sync::Once = std::sync::Once::new();
    FONT.call_once(|| {
        let font: &'static [u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
        // Registration fails only for a malformed font, which the build embeds.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, font);
    });
    let root = BitMapBackend::new(path, (1000, 700)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 26))
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(|e| err(&e))?;
    chart.configure_mesh().x_desc(x_label).y_desc(y_label).label_style(("sans-serif", 18)).draw().map_err(|e| err(&e))?;
    for s in series {
        let c = s.colour;
        if s.style != Style::Markers {
            chart.draw_series(LineSeries::new(s.points.iter().copied(), c.stroke_width(3))).map_err(|e| err(&e))?;
        }
        if s.style != Style::Line {
            chart.draw_series(s.points.iter().map(|&p| Circle::new(p, 6, c.filled()))).map_err(|e| err(&e))?;
        }
        // The legend entry: an empty series that carries the label; its sample is a line
        // (transparent for markers only) and a marker (of size 0 for a line only).
        let line = if s.style == Style::Markers { c.mix(0.0) } else { c.mix(1.0) };
        let size = if s.style == Style::Line { 0 } else { 6 };
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(|e| err(&e))?
            .label(s.name)
            .legend(move |(a, b)| EmptyElement::at((a, b)) + PathElement::new(vec![(0, 0), (20, 0)], line.stroke_width(3)) + Circle::new((10, 0), size, c.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 18))
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}

/// One speed of the plate validation.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PlatePoint {
    /// v/c_R [-]
    pub speed_over_c_r: f64,
    /// G_ID/G_I0 over the window [-]
    pub ratio: f64,
    /// 1 − v/c_R [-]
    pub reference: f64,
    /// G_ID, G_I0 [J/m²]
    pub g_id: f64,
    /// [J/m²]
    pub g_i0: f64,
    /// elements, beams
    pub elements: usize,
    /// beams
    pub beams: usize,
    /// wall time of the case: stepping plus the quasi-static growth [s]
    pub wall_time_s: f64,
    /// ledger error [-]
    pub energy_balance_error: f64,
}

/// The plate validation: `quick` runs a 15 × 20 mm plate (2 644 elements) for 11 µs at v/c_R
/// = 0.4 and 0.5 with 4 static increments; the full report runs `scenes/plate_crack.ron`
/// (30 × 40 mm, 10 578 elements, 22 µs) at 0.1, 0.2, 0.3, 0.4, 0.5, 0.6 and 0.8.
pub fn plate_validation(quick: bool, progress: &dyn Fn(&str)) -> Result<Vec<PlatePoint>, String> {
    let small = [
        "geometry.domain=Plate(size: (15e-3, 20e-3), thickness: 1e-3)",
        "groups.1.region=Slab(axis: Y, min: 19.5e-3, max: 1.0)",
        "crack.path=Plane(start: (0.0, 10e-3, 0.0), normal: (0.0, 1.0, 0.0), direction: (1.0, 0.0, 0.0))",
        "crack.initial_length=4e-3",
        "stages.2=Crack(Duration(11e-6))",
        "crack.static_increments=4",
    ];
    let speeds: &[f64] = if quick { &[0.4, 0.5] } else { &[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8] };
    let mut out = Vec::new();
    for &v in speeds {
        let mut o: Vec<String> = if quick { small.iter().map(|s| s.to_string()).collect() } else { Vec::new() };
        o.push(format!("crack.speed=Fraction({v})"));
        let t = std::time::Instant::now();
        let loaded = parse_scene(PLATE_SCENE, Path::new("scenes/plate_crack.ron"), &o).map_err(|e| e.to_string())?;
        let built = build_scene(&loaded).map_err(|e| e.to_string())?;
        let run = run_headless(built, &HeadlessOptions::default());
        let f = run.fracture.as_ref().ok_or_else(|| format!("v/c_R = {v}: no fracture result ({:?})", run.summary.message))?;
        let p = PlatePoint {
            speed_over_c_r: v,
            ratio: f.ratio,
            reference: 1.0 - v,
            g_id: f.g_id,
            g_i0: f.g_i0,
            elements: run.summary.elements,
            beams: run.summary.beams,
            wall_time_s: t.elapsed().as_secs_f64(),
            energy_balance_error: run.summary.energy_balance_error,
        };
        progress(&format!("plate v/c_R = {v}: G_ID/G_I0 = {:.3} (1 − v/c_R = {:.2}) in {:.1} s", p.ratio, p.reference, p.wall_time_s));
        out.push(p);
    }
    Ok(out)
}

/// Runs the fracture report and writes `fracture.md`, `fracture_plate.csv` and
/// `fracture_plate.png` into `dir`.
pub fn report_fracture(dir: &Path, quick: bool, progress: &dyn Fn(&str)) -> Result<Vec<PlatePoint>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let t = std::time::Instant::now();
    let pts = plate_validation(quick, progress)?;
    let total = t.elapsed().as_secs_f64();
    let mut csv = String::from("speed_over_c_R_1,ratio_1,one_minus_v_over_c_R_1,difference_1,G_ID_J_m2,G_I0_J_m2,elements,beams,wall_time_s,energy_balance_error_1\n");
    let mut md = format!(
        "# Fracture report{}\n\nPlate validation (physics.md §8): an edge crack in a thin plate (2 elements through its 1 mm thickness) stretched by 1e-3 in fixed grips, run at v/c_R (plane-stress c_R) until before reflected waves return; G_ID/G_I0 over the default window, against Freund's g(v) ≈ 1 − v/c_R. Total {total:.0} s on this machine.\n\n| v/c_R | G_ID/G_I0 | 1 − v/c_R | difference | G_ID [J/m²] | G_I0 [J/m²] | elements | beams | wall time [s] | ledger error |\n|---|---|---|---|---|---|---|---|---|---|\n",
        if quick { " (quick mode: small plate, two speeds)" } else { "" }
    );
    for p in &pts {
        let d = p.ratio - p.reference;
        csv += &format!("{},{:.6},{:.6},{:.6},{:.6e},{:.6e},{},{},{:.3},{:.3e}\n", p.speed_over_c_r, p.ratio, p.reference, d, p.g_id, p.g_i0, p.elements, p.beams, p.wall_time_s, p.energy_balance_error);
        md += &format!(
            "| {} | {:.3} | {:.2} | {:+.3} | {:.2} | {:.2} | {} | {} | {:.1} | {:.1e} |\n",
            p.speed_over_c_r, p.ratio, p.reference, d, p.g_id, p.g_i0, p.elements, p.beams, p.wall_time_s, p.energy_balance_error
        );
    }
    md += "\n![G_ID/G_I0 against v/c_R](fracture_plate.png)\n\nSphere curves (both thickness ratios) are not in this report yet: the quasi-static growth that gives G_I0 converges slowly on a sphere between frictionless platens.\n";
    std::fs::write(dir.join("fracture_plate.csv"), csv).map_err(|e| e.to_string())?;
    std::fs::write(dir.join("fracture.md"), md).map_err(|e| e.to_string())?;
    let series = [
        Series { name: "1 − v/c_R (Freund)", points: vec![(0.0, 1.0), (1.0, 0.0)], style: Style::Line, colour: RGBColor(80, 80, 80) },
        Series { name: "DEM plate", points: pts.iter().map(|p| (p.speed_over_c_r, p.ratio)).collect(), style: Style::Markers, colour: RGBColor(59, 82, 139) },
    ];
    plot_png(&dir.join("fracture_plate.png"), "Edge crack in a plate: dynamic correction ratio", "v / c_R", "G_ID / G_I0", (0.0, 1.0), (0.0, 1.1), &series)?;
    Ok(pts)
}
