//! `shellcrack calibrate`: the beam parameters of a scene's packing recipe, by virtual
//! tension tests (cached), and the wave speeds they give.

use super::failure::{Failure, bad, unwritable, warn};
use indicatif::ProgressBar;
use shellcrack::material::calibration::{Calibrated, Recipe, Table, cache_dir};
use shellcrack::material::wall::{cached_wall_row, calibrate_wall};
use shellcrack::scene::load_scene;
use std::io::IsTerminal;
use std::path::PathBuf;

pub fn calibrate(scene: PathBuf, set: Vec<String>, out: Option<PathBuf>) -> Result<(), Failure> {
    use shellcrack::material::calibration::{Specimen, cached_table, invert};
    use shellcrack::scene::build::specimen_of;
    use shellcrack::scene::schema::Material;
    let loaded = load_scene(&scene, &set)?;
    warn(&loaded);
    let s = &loaded.scene;
    let (young, poisson, density, beam_poisson) = match &s.material {
        Material::Calibrated {
            young,
            poisson,
            density,
            beam_poisson,
            ..
        } => (*young, *poisson, *density, *beam_poisson),
        Material::Beam { poisson, density, .. } => (4.5e9, 0.35, *density, *poisson),
    };
    let Some(recipe) = shellcrack::scene::build::packing_recipe(s, beam_poisson) else {
        return bad(format!(
            "{}: geometry: calibration needs a Packing geometry (it calibrates a packing recipe)",
            scene.display()
        ));
    };
    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(0)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let specimen = specimen_of(s);
    let (table, cached) = cached_table(&recipe, &|done, all| {
        bar.set_length(all as u64);
        bar.set_position(done as u64);
    })
    .map_err(|e| Failure::Other(format!("calibration cache {}: {e}", cache_dir().display())))?;
    bar.finish_and_clear();
    println!(
        "recipe {} ({}; {} seeds per row, cubes of {} mean diameters)",
        recipe.key(),
        if cached {
            "from the cache"
        } else {
            "computed now, cached"
        },
        table.seeds,
        table.cells
    );
    println!("{:>8} {:>12} {:>10} {:>8} {:>8}", "r_mu", "E/E_mu", "sd", "nu", "sd");
    for r in &table.rows {
        println!(
            "{:>8.3} {:>12.4e} {:>10.2e} {:>8.4} {:>8.4}",
            r.radius_ratio, r.young_ratio, r.young_ratio_sd, r.poisson, r.poisson_sd
        );
    }
    let bulk = invert(&table, young, poisson);
    let w = shellcrack::material::wave_speeds(bulk.young, bulk.poisson, density);
    if !bulk.poisson_reached {
        println!(
            "target nu = {poisson} is out of reach of this lattice: using the nearest reachable nu = {:.4} (r_mu = {:.3})",
            bulk.poisson, bulk.radius_ratio
        );
    }
    println!(
        "for E = {:.4e} Pa, nu = {:.4}: E_mu = {:.4e} Pa, r_mu = {:.4}",
        bulk.young, bulk.poisson, bulk.beam_young, bulk.radius_ratio
    );
    let wall_row = match specimen {
        Specimen::Wall { through } => Some(wall(&recipe, through, &bulk, &bar)?),
        Specimen::Bulk => None,
    };
    println!(
        "wave speeds [m/s]: c_d = {:.1} (plane stress {:.1}), c_s = {:.1}, c_R = {:.1} (plane stress {:.1}), bar {:.1}",
        w.c_d, w.c_d_plane_stress, w.c_s, w.c_r, w.c_r_plane_stress, w.c_bar
    );
    if let Some(dir) = out {
        let json = match &wall_row {
            None => serde_json::json!({ "table": table, "calibrated": bulk, "wave_speeds": w }),
            Some((row, c)) => serde_json::json!({
                "table": table,
                "bulk": bulk,
                "wall": row,
                "calibrated": c,
                "wave_speeds": w
            }),
        };
        std::fs::create_dir_all(&dir)
            .and_then(|_| {
                std::fs::write(
                    dir.join("calibration.json"),
                    serde_json::to_string_pretty(&json).expect("serialises"),
                )
            })
            .map_err(unwritable(&dir))?;
    }
    Ok(())
}

/// The wall calibration of `recipe` for walls `through` elements thick at the bulk's r_μ,
/// printed; returns its plates' table and the calibrated beams.
fn wall(recipe: &Recipe, through: f64, bulk: &Calibrated, bar: &ProgressBar) -> Result<(Table, Calibrated), Failure> {
    let (row, cached) = cached_wall_row(recipe, through, bulk.radius_ratio, &|done, all| {
        bar.set_length(all as u64);
        bar.set_position(done as u64);
    })
    .map_err(|e| Failure::Other(format!("calibration cache {}: {e}", cache_dir().display())))?;
    bar.finish_and_clear();
    let r = &row.rows[0];
    let c = calibrate_wall(bulk, &row);
    println!(
        "wall calibration ({}; {} plates {through} elements thick and {} mean diameters wide, at the bulk's r_mu):",
        if cached {
            "from the cache"
        } else {
            "computed now, cached"
        },
        row.seeds,
        row.cells
    );
    println!(
        "  the wall's E/E_mu = {:.4e} +- {:.1e} ({:.3} of the bulk's), nu = {:.4} +- {:.4}, bending stiffness {:.4} +- {:.4} of a continuum's E h^3/12",
        r.young_ratio,
        r.young_ratio_sd,
        bulk.beam_young * r.young_ratio / bulk.young,
        r.poisson,
        r.poisson_sd,
        r.bending_ratio.unwrap_or(f64::NAN),
        r.bending_ratio_sd.unwrap_or(f64::NAN)
    );
    println!(
        "  for the wall's E = {:.4e} Pa: E_mu = {:.4e} Pa, r_mu = {:.4}",
        c.young, c.beam_young, c.radius_ratio
    );
    Ok((row, c))
}
