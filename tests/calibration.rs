//! Contract (issue 4, calibration): the inversion of a calibration table gives beam parameters
//! whose lattice, tested again on a sample of a seed the table never saw, has the target E and
//! ν within the table's own scatter across seeds (three standard deviations; the scatter is
//! printed).

use shellcrack::material::calibration::{Recipe, invert, tabulate, tension_test};

#[test]
fn calibrated_parameters_reproduce_the_targets_on_a_new_sample() {
    let recipe = Recipe {
        dispersion: 0.2,
        solid_fraction: 0.6,
        delaunay: true,
        gap: 0.15,
        beam_poisson: 0.3,
    };
    let cells = 7.0;
    let table = tabulate(&recipe, &[0.4, 0.7], cells, 4, &|_, _| {});
    for r in &table.rows {
        eprintln!(
            "r_μ {:.2}: E/E_μ {:.4e} ± {:.1e}, ν {:.4} ± {:.4} (4 seeds)",
            r.radius_ratio, r.young_ratio, r.young_ratio_sd, r.poisson, r.poisson_sd
        );
    }
    // A target in the middle of the table's range.
    let target_nu = 0.5 * (table.rows[0].poisson + table.rows[1].poisson);
    let c = invert(&table, 4.5e9, target_nu);
    assert!(c.poisson_reached);
    // A fifth seed, at the interpolated r_μ: E = E_μ × (E/E_μ)(r_μ).
    let t = tension_test(&recipe, c.radius_ratio, cells, 5);
    let e = c.beam_young * t.young_ratio;
    let sd_e = table
        .rows
        .iter()
        .map(|r| r.young_ratio_sd / r.young_ratio)
        .fold(0.0, f64::max)
        * 4.5e9;
    let sd_nu = table.rows.iter().map(|r| r.poisson_sd).fold(0.0, f64::max);
    eprintln!(
        "new sample: E = {e:.4e} Pa (target 4.5e9 ± {sd_e:.1e}), ν = {:.4} (target {target_nu:.4} ± {sd_nu:.4})",
        t.poisson
    );
    assert!((e - 4.5e9).abs() < 3.0 * sd_e, "E {e}");
    assert!((t.poisson - target_nu).abs() < 3.0 * sd_nu, "ν {}", t.poisson);
}

/// Contract (issue 30, wall calibration): beams whose E_μ is scaled by plates two elements
/// thick (at the bulk's r_μ) give a plate of a seed those plates never saw the target
/// in-plane E within three of their standard deviations across seeds (a plate 60 diameters
/// wide varies by about ±9 %), where the bulk's E_μ gives two thirds of it; and the plate bends
/// as a continuum of its own E to within 10 % (its bending stiffness over E h³/12).
#[test]
fn a_wall_calibration_gives_a_new_plate_the_target_modulus() {
    use shellcrack::material::calibration::Calibrated;
    use shellcrack::material::wall::{calibrate_wall, wall_row, wall_test};
    let recipe = Recipe {
        dispersion: 0.2,
        solid_fraction: 0.6,
        delaunay: true,
        gap: 0.2,
        beam_poisson: 0.3,
    };
    let (cells, through, r_mu) = (60.0, 2.0, 0.4);
    // The bulk calibration of this recipe gives E_μ = 46.7 GPa at r_μ = 0.398 (README).
    let bulk = Calibrated {
        beam_young: 4.67e10,
        radius_ratio: r_mu,
        young: 4.5e9,
        poisson: 0.25,
        poisson_reached: true,
        bending_ratio: None,
    };
    let row = wall_row(&recipe, through, r_mu, cells, 6, &|_, _| {});
    let r = &row.rows[0];
    eprintln!(
        "wall at r_μ {r_mu}: E/E_μ {:.4e} ± {:.1e}, ν {:.4} ± {:.4}, bending {:.4} ± {:.4} (6 plates)",
        r.young_ratio,
        r.young_ratio_sd,
        r.poisson,
        r.poisson_sd,
        r.bending_ratio.unwrap(),
        r.bending_ratio_sd.unwrap()
    );
    let c = calibrate_wall(&bulk, &row);
    let t = wall_test(&recipe, c.radius_ratio, through, cells, 7);
    let (e, e_bulk) = (c.beam_young * t.young_ratio, bulk.beam_young * t.young_ratio);
    let sd_e = r.young_ratio_sd / r.young_ratio * 4.5e9;
    let bending = t.bending_ratio.unwrap();
    eprintln!(
        "new plate: E = {e:.4e} Pa (target 4.5e9 ± {sd_e:.1e}; {e_bulk:.4e} with the bulk's E_μ), ν = {:.4}, bending {bending:.4}",
        t.poisson
    );
    assert!((e - 4.5e9).abs() < 3.0 * sd_e, "E {e}");
    assert!(
        (e_bulk - 4.5e9).abs() > 3.0 * sd_e,
        "the bulk's beams already fit the wall: {e_bulk}"
    );
    assert!((bending - 1.0).abs() < 0.10, "bending ratio {bending}");
}
