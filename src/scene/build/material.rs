//! The beam material of a scene: given (`Beam`, its lattice moduli measured by tension tests
//! when a crack needs the wave speeds), or calibrated against the target E and ν (cached per
//! packing recipe).

use crate::dem::BeamMaterial;
use crate::material::calibration::{Calibrated, Recipe, Specimen, cache_dir, cached_table, invert};
use crate::material::wall::{cached_wall_row, calibrate_wall};
use crate::material::{WaveSpeeds, wave_speeds};
use crate::scene::parse::{LoadedScene, SceneError};
use crate::scene::schema::{CalibrationSpecimen, Geometry, LatticeRule, Material, Scene};
use crate::scene::validate::wall_through;

/// The calibrated material of a run: beam parameters, the lattice's E and ν, wave speeds.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MaterialReport {
    /// the inversion result
    #[serde(flatten)]
    pub calibrated: Calibrated,
    /// wave speeds from the lattice's E, ν and ρ [m/s]
    pub wave_speeds: WaveSpeeds,
}

/// The packing recipe a calibration is keyed by, for a scene with a `Packing` geometry.
pub fn packing_recipe(s: &Scene, beam_poisson: f64) -> Option<Recipe> {
    let Geometry::Packing {
        dispersion,
        solid_fraction,
        lattice,
        ..
    } = &s.geometry
    else {
        return None;
    };
    let (delaunay, gap) = match lattice {
        LatticeRule::Delaunay { gap } => (true, *gap),
        LatticeRule::Neighbour { gap } => (false, *gap),
    };
    Some(Recipe {
        dispersion: *dispersion,
        solid_fraction: *solid_fraction,
        delaunay,
        gap,
        beam_poisson,
    })
}

/// The calibration specimen a `Calibrated` material asks for (the bulk for anything else).
pub fn specimen_of(s: &Scene) -> Specimen {
    match (&s.material, wall_through(s)) {
        (
            Material::Calibrated {
                specimen: CalibrationSpecimen::Wall,
                ..
            },
            Some(through),
        ) => Specimen::Wall { through },
        _ => Specimen::Bulk,
    }
}

/// The beam material a scene asks for: given, or calibrated (cached per packing recipe).
pub fn beam_material(loaded: &LoadedScene) -> Result<(BeamMaterial, Option<MaterialReport>), SceneError> {
    let s = &loaded.scene;
    match &s.material {
        Material::Beam {
            young,
            poisson,
            radius_ratio,
            density,
        } => {
            let m = BeamMaterial {
                young: *young,
                poisson: *poisson,
                radius_ratio: *radius_ratio,
            };
            // A crack scene needs the lattice's wave speeds: measure E and ν by tension tests.
            let report = match (s.crack.is_some(), packing_recipe(s, *poisson)) {
                (true, Some(recipe)) => Some(measured_material(&recipe, &m, *density)),
                _ => None,
            };
            Ok((m, report))
        }
        Material::Calibrated {
            young,
            poisson,
            density,
            beam_poisson,
            ..
        } => {
            let recipe = packing_recipe(s, *beam_poisson).expect("validated: Calibrated needs a Packing");
            let io = |source| SceneError::Io {
                file: cache_dir(),
                source,
            };
            let (table, _) = cached_table(&recipe, &|done, all| {
                if done == 1 {
                    tracing::info!(
                        target: "shellcrack::progress",
                        "calibrating the packing recipe {} ({all} tension tests of cubes; cached in {})",
                        recipe.key(),
                        cache_dir().display()
                    );
                }
            })
            .map_err(io)?;
            let bulk = invert(&table, *young, *poisson);
            let c = match specimen_of(s) {
                Specimen::Bulk => bulk.clone(),
                Specimen::Wall { through } => {
                    let (row, _) = cached_wall_row(&recipe, through, bulk.radius_ratio, &|done, all| {
                        if done == 1 {
                            tracing::info!(
                                target: "shellcrack::progress",
                                "calibrating the wall: {all} plates {through} elements thick, in tension and bending (cached in {})",
                                cache_dir().display()
                            );
                        }
                    })
                    .map_err(io)?;
                    calibrate_wall(&bulk, &row)
                }
            };
            // The material's wave speeds: the target E and the bulk's ν (a wall's own ν, at the
            // bulk's r_μ, is reported beside them).
            let wave_speeds = wave_speeds(c.young, bulk.poisson, *density);
            Ok((
                BeamMaterial {
                    young: c.beam_young,
                    poisson: *beam_poisson,
                    radius_ratio: c.radius_ratio,
                },
                Some(MaterialReport {
                    calibrated: c,
                    wave_speeds,
                }),
            ))
        }
    }
}

/// Seeds of the tension tests that measure a `Beam` material's lattice moduli.
const MEASURE_SEEDS: u64 = 2;

/// The lattice's E and ν for beam parameters `m` on `recipe` (tension tests of cubes on two
/// seeds, about a second), and the wave speeds at density `rho` [kg/m³].
pub fn measured_material(recipe: &Recipe, m: &BeamMaterial, rho: f64) -> MaterialReport {
    let tests: Vec<_> = (1..=MEASURE_SEEDS)
        .map(|seed| {
            crate::material::calibration::tension_test(
                recipe,
                m.radius_ratio,
                crate::material::calibration::DEFAULT_CELLS,
                seed,
            )
        })
        .collect();
    let n = tests.len() as f64;
    let young = m.young * tests.iter().map(|t| t.young_ratio).sum::<f64>() / n;
    let poisson = tests.iter().map(|t| t.poisson).sum::<f64>() / n;
    let calibrated = Calibrated {
        beam_young: m.young,
        radius_ratio: m.radius_ratio,
        young,
        poisson,
        poisson_reached: true,
        bending_ratio: None,
    };
    MaterialReport {
        calibrated,
        wave_speeds: wave_speeds(young, poisson, rho),
    }
}
