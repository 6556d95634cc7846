//! `report fracture` as a whole: which series run (`--only`, `--resume`), in what order, and
//! what the report folder gets (`fracture.md`, the CSV files and the plots).

use super::kept::Keep;
use super::plans::{kfield_plans, release_plans, sphere_plans, strip_plans};
use super::plots::{plot, plot_speed_error, plot_sphere_eta, plot_spheres, speed_error};
use super::series::{SeriesPlan, SpeedSeries, load_series, save_series, saved_path, speed_series};
use super::tables::{
    csv_rows, curve_rows, kfield_measured_md, md_table, shell_speed_md, thickness_factor_md, waves_csv, waves_md,
};
use super::waves::{WaveRow, wave_rows};
use crate::error::{Error, Result};
use std::path::Path;
use std::time::Instant;

/// What `report_fracture` measured.
#[derive(Clone, Debug, Default)]
pub struct FractureReport {
    /// the K-field series
    pub kfield: Vec<SpeedSeries>,
    /// the release-law study
    pub release: Vec<SpeedSeries>,
    /// the strip plate series
    pub strip: Vec<SpeedSeries>,
    /// the sphere series
    pub spheres: Vec<SpeedSeries>,
    /// the lattice's wave speeds
    pub waves: Vec<WaveRow>,
}

/// Runs the fracture report and writes `fracture.md`, `fracture_plate.csv/png` (the K-field
/// plate), `fracture_release.png`, `fracture_strip.png`, `fracture_sphere.csv/png`,
/// `fracture_speed_error.png`, `waves.csv` and `curves_<series>.csv` into `dir`, rewritten
/// after each series so that a long report shows what it has. `quick` runs the K-field plate
/// at 2 through and two speeds, and the lattice's wave speeds at 2 through.
pub fn report_fracture(
    dir: &Path,
    quick: bool,
    only: &[String],
    resume: bool,
    progress: &dyn Fn(&str),
) -> Result<FractureReport> {
    check_only(only)?;
    let keys = series_keys();
    let chosen = |key: &str| {
        only.is_empty()
            || only.iter().any(|o| {
                if keys.contains(o) {
                    key == o
                } else {
                    key.contains(o.as_str())
                }
            })
    };
    std::fs::create_dir_all(dir).map_err(Error::write(dir))?;
    let t = Instant::now();
    let mut done = FractureReport::default();
    #[derive(Clone, Copy, PartialEq)]
    enum Part {
        KField,
        Release,
        Strip,
        Sphere,
    }
    // The most telling first (a long report keeps what it finished): the K-field plate, then
    // the wave speeds, the strip plate, the spheres at 2 through, the release study, the
    // spheres at 3 through.
    let (coarse, fine): (Vec<SeriesPlan>, Vec<SeriesPlan>) = sphere_plans(quick)
        .into_iter()
        .partition(|p| p.key.contains("_2_through") && !p.key.ends_with(super::plans::WITHOUT_CONTACT));
    let plans: Vec<(Part, SeriesPlan)> = kfield_plans(quick)
        .into_iter()
        .map(|p| (Part::KField, p))
        .chain(strip_plans(quick).into_iter().map(|p| (Part::Strip, p)))
        .chain(coarse.into_iter().map(|p| (Part::Sphere, p)))
        .chain(release_plans(quick).into_iter().map(|p| (Part::Release, p)))
        .chain(fine.into_iter().map(|p| (Part::Sphere, p)))
        .filter(|(_, p)| chosen(&p.key))
        .collect();
    let all = plans.len();
    let waves = chosen(WAVES);
    for (n, (part, p)) in plans.into_iter().enumerate() {
        if waves && part != Part::KField && done.waves.is_empty() {
            done.waves = wave_rows(quick, progress)?;
            write_report(dir, quick, &done, t.elapsed().as_secs_f64(), true)?;
        }
        let s = match load_series(dir, &p).filter(|_| resume) {
            Some(s) => {
                progress(&format!(
                    "series {}/{all}: {}: taken from {} (run by commit {})",
                    n + 1,
                    p.label,
                    saved_path(dir, &p.key).display(),
                    s.git_commit
                ));
                s
            }
            None => {
                progress(&format!("series {}/{all}: {}", n + 1, p.label));
                let keep = Keep::of(dir, &p.key, resume);
                let s = speed_series(&p, Some(&keep), progress)?;
                save_series(dir, &p, &s)?;
                keep.remove()?;
                s
            }
        };
        match part {
            Part::KField => done.kfield.push(s),
            Part::Release => done.release.push(s),
            Part::Strip => done.strip.push(s),
            Part::Sphere => done.spheres.push(s),
        }
        write_report(dir, quick, &done, t.elapsed().as_secs_f64(), n + 1 < all)?;
    }
    if waves && done.waves.is_empty() {
        done.waves = wave_rows(quick, progress)?;
        write_report(dir, quick, &done, t.elapsed().as_secs_f64(), false)?;
    }
    Ok(done)
}

/// Refuses an `--only` text that is no series key and in none.
pub fn check_only(only: &[String]) -> Result<()> {
    let keys = series_keys();
    match only.iter().find(|o| !keys.iter().any(|k| k.contains(o.as_str()))) {
        Some(o) => Err(Error::Input(format!(
            "--only {o}: no series key contains it (the keys: `report fracture --only list`)"
        ))),
        None => Ok(()),
    }
}

/// What `--only` calls the wave speeds.
const WAVES: &str = "waves";

/// The plan of the series `key` (one of [`series_keys`] but `waves`), of the quick report
/// when `quick` (whose plans have the same keys, fewer of them).
pub fn series_plan(key: &str, quick: bool) -> Result<SeriesPlan<'static>> {
    kfield_plans(quick)
        .into_iter()
        .chain(strip_plans(quick))
        .chain(sphere_plans(quick))
        .chain(release_plans(quick))
        .find(|p| p.key == key)
        .ok_or_else(|| {
            Error::Input(format!(
                "{key}: no series of the {}report has this key (the keys: `report fracture --only list`)",
                if quick { "quick " } else { "" }
            ))
        })
}

/// Every series key of the full report, and `waves`.
pub fn series_keys() -> Vec<String> {
    kfield_plans(false)
        .into_iter()
        .chain(strip_plans(false))
        .chain(sphere_plans(false))
        .chain(release_plans(false))
        .map(|p| p.key)
        .chain([WAVES.to_string()])
        .collect()
}

/// Writes the report's files for what `r` holds; `partial`: more is still to come.
fn write_report(dir: &Path, quick: bool, r: &FractureReport, total: f64, partial: bool) -> Result<()> {
    let write = |name: &str, text: String| std::fs::write(dir.join(name), text).map_err(Error::write(dir.join(name)));
    let mut md = format!(
        "# Fracture report{}{}\n\nEach series runs its scene once up to the crack stage, then the crack stage from that state at every speed (undamped), and grows the same crack quasi-statically once for all speeds to get G_I0 on the same crack lengths. Total {total:.0} s on this machine.\n\n",
        if quick {
            " (quick mode: the K-field plate at 2 through and two speeds)"
        } else {
            ""
        },
        if partial { " (partial: still running)" } else { "" }
    );
    md += "## The lattice's own wave speeds\n\nPulses in a 60 × 40 mm plate of the K-field plate's recipe (material::lattice_waves): c_d and c_s from an explosion and a twist at its centre (rings at 4, 8, 12 mm), c_R along its free edge (10, 20, 30 mm); and c_R along the wall of the 2-through Rt = 0.08 crack sphere, cut in two along its crack's meridian plane, from a pulse at the equator on the cut (stations 10, 20, 30 mm along it). The crack-speed unit stays the calibrated c_R: it is the material's, the same at every resolution, and the lattice's own speeds tend to it as the resolution grows.\n\n";
    md += &waves_md(&r.waves);
    if !r.waves.is_empty() {
        write("waves.csv", waves_csv(&r.waves))?;
    }
    for s in r.kfield.iter().chain(&r.release).chain(&r.strip).chain(&r.spheres) {
        write(&format!("curves_{}.csv", s.key), curve_rows(s))?;
    }
    if !r.kfield.is_empty() {
        md += "## K-field plate (physics.md §8)\n\nThe tip at the centre of a square plate held to its plane (plane strain); a 1 mm frame held at Williams' field of K_I = 3e5 Pa·√m; the crack runs 3.5 mm at every speed, before the first reflection returns; G_ID/G_I0 over 1.5–3.5 mm ahead of the initial tip, G_I0 from the quasi-static growth with the frame moved to the field of the present tip before each increment. Reference: Freund's exact g(v).\n\n![G_ID/G_I0 against v/c_R, K-field plate](fracture_plate.png)\n\n";
        for s in &r.kfield {
            md += &md_table(s);
        }
        md += &kfield_measured_md(&r.kfield, &r.waves);
        let mut plate_series: Vec<SpeedSeries> = r.kfield.clone();
        plate_series.extend(r.release.iter().cloned());
        plate_series.extend(r.strip.iter().cloned());
        write("fracture_plate.csv", csv_rows(&plate_series))?;
        // One curve per resolution: the 0.1 c_R point of the larger plate joined to its series.
        let joined: Vec<SpeedSeries> = r
            .kfield
            .iter()
            .filter(|s| !s.key.ends_with("_slow"))
            .map(|s| {
                let mut s = s.clone();
                if let Some(slow) = r.kfield.iter().find(|q| q.key == format!("{}_slow", s.key)) {
                    let mut pts = slow.points.clone();
                    pts.extend(s.points);
                    s.points = pts;
                }
                s
            })
            .collect();
        plot(
            &dir.join("fracture_plate.png"),
            "K-field plate: dynamic correction ratio",
            &joined,
            true,
            true,
        )?;
    }
    if !r.release.is_empty() {
        md += "## Release law and G_I0's frame (K-field plate)\n\n![release-law study](fracture_release.png)\n\n";
        for s in &r.release {
            md += &md_table(s);
        }
        plot(
            &dir.join("fracture_release.png"),
            "K-field plate: release law and frame",
            &r.release,
            true,
            true,
        )?;
    }
    if !r.strip.is_empty() {
        md += "## Strip plate (physics.md §8)\n\nAn edge crack in a 30 × 40 mm plate held to its plane, stretched by 1e-3 in fixed grips, run 22 µs at every speed, window a_0 + 2Δ to the end: compared with the continuum ratio of the same set-up (plane-stress finite elements, physics.md), not with g(v).\n\n![strip plate against its continuum answer](fracture_strip.png)\n\n";
        for s in &r.strip {
            md += &md_table(s);
        }
        plot(
            &dir.join("fracture_strip.png"),
            "Strip plate against its continuum ratio",
            &r.strip,
            false,
            true,
        )?;
    }
    if !r.spheres.is_empty() {
        md += "## Hollow spheres\n\nSqueezed quasi-statically between frictionless platens, then cracked along a meridian from the top pole both ways; every speed runs until both fronts reach the bottom pole (the path's end: every path beam released), the whole meridian a test's crack splits. Three definitions of the ratio: over the window (a_0 + 2Δ to the end), ΔD/(−ΔΠ) over the whole crack (both crack-tip physics, against the quasi-static release), and D/U_0 (crack energy over the strain energy at the crack start); and η_test = D/W, the crack energy over the platens' work, the factor a test's G_I0 = W/A needs (G_Idc = η_test · G_I0). The released faces keep a frictionless contact (a released path beam keeps its axial force while its elements are pressed closer than its rest length); the series marked *without face contact* let them pass through each other, as every sphere run did before the contact existed. The series ending in `_800N` are squeezed through static equilibria to the static tests' peak force, 800 N, and those ending in `_testwork` to the static test's own work G_I0 · A (its G_I0 times the simulated crack's area); those ending in `_dynamic` to the dynamic tests' 1 kN, and `_testwork_dynamic` to the dynamic test's own work, their platens moving on at the test's speed while the crack runs (their work then is part of W); the others keep the scenes' small squeeze.\n\n![G_ID/G_I0 against v/c_R, spheres](fracture_sphere.png)\n\n![eta_test = D/W against v/c_R, spheres, by loading](fracture_sphere_eta.png)\n\n";
        md += &shell_speed_md(&r.waves);
        for s in &r.spheres {
            md += &md_table(s);
        }
        md += &thickness_factor_md(&r.spheres);
        write("fracture_sphere.csv", csv_rows(&r.spheres))?;
        plot_spheres(&dir.join("fracture_sphere.png"), &r.spheres)?;
        plot_sphere_eta(&dir.join("fracture_sphere_eta.png"), &r.spheres)?;
    }
    let mut all: Vec<SpeedSeries> = r.kfield.clone();
    all.extend(r.spheres.iter().cloned());
    let se = speed_error(&all);
    if !se.is_empty() {
        md += "## Speed against error\n\n![error against wall time](fracture_speed_error.png)\n\n| case | resolution | series wall time [s] | largest error |\n|---|---|---|---|\n";
        for (name, rows) in &se {
            for (wall, e, label) in rows {
                md += &format!("| {name} | {label} | {wall:.0} | {e:.3} |\n");
            }
        }
        md += "\n";
        plot_speed_error(&dir.join("fracture_speed_error.png"), &se)?;
    }
    write("fracture.md", md)
}
