//! The beam material of a scene: given (`Beam`, its lattice moduli measured by tension tests
//! when a crack needs the wave speeds), or calibrated against the target E and ν (cached per
//! packing recipe).

use crate::dem::BeamMaterial;
use crate::material::calibration::{Calibrated, Recipe, Specimen, Table, cache_dir, cached_table, invert};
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
                    calibrate_wall(&bulk, &wall_row(&recipe, through, bulk.radius_ratio, "the wall")?)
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

/// The beams of a wall-calibrated graded packing (issue 30, levers 1 and 3 together): each
/// part of the wall has its own wall calibration, the coarse elements' that of a wall `coarse`
/// elements thick, the band's that of one `fine` thick, and a beam gets the E_μ of the
/// elements through the wall where it lies (the size field at its midpoint), linear in that
/// count between the two.
#[derive(Clone, Debug, PartialEq)]
pub struct WallGrading {
    /// the band
    pub band: crate::geometry::Band,
    /// the coarse elements' mean radius [m]
    pub coarse_radius: f64,
    /// the wall's thickness [m]
    pub thickness: f64,
    /// elements through the wall outside the band and in it [-]
    pub through: (f64, f64),
    /// the band's E_μ over the coarse wall's [-]
    pub ratio: f64,
}

impl WallGrading {
    /// The factor on the coarse wall's E_μ for a beam whose midpoint is `x` [m].
    pub fn scale(&self, x: glam::DVec3) -> f64 {
        let n = self.thickness / (2.0 * self.band.mean_radius(x, self.coarse_radius));
        let t = ((n - self.through.0) / (self.through.1 - self.through.0)).clamp(0.0, 1.0);
        1.0 + t * (self.ratio - 1.0)
    }
}

/// The wall grading of a scene whose `Calibrated(…, specimen: Wall)` material is on a graded
/// packing (None for any other scene), given the coarse wall's beams `coarse` (its
/// calibration): the band's wall calibration at the same r_μ, from the cache or made.
pub fn wall_grading(loaded: &LoadedScene, coarse: &BeamMaterial) -> Result<Option<WallGrading>, SceneError> {
    let s = &loaded.scene;
    let (
        Specimen::Wall { through },
        Material::Calibrated {
            young, beam_poisson, ..
        },
        Geometry::Packing {
            domain,
            element,
            grading: Some(g),
            ..
        },
    ) = (specimen_of(s), &s.material, &s.geometry)
    else {
        return Ok(None);
    };
    let thickness = domain.domain().thickness();
    let band = g.band(thickness);
    let fine = thickness / (2.0 * band.radius);
    let recipe = packing_recipe(s, *beam_poisson).expect("validated: Calibrated needs a Packing");
    // As `calibrate_wall`: the band's E_μ gives its wall the target E.
    let band_row = wall_row(&recipe, fine, coarse.radius_ratio, "the band's wall")?;
    Ok(Some(WallGrading {
        band,
        coarse_radius: element.mean_radius(thickness),
        thickness,
        through: (through, fine),
        ratio: young / band_row.rows[0].young_ratio / coarse.young,
    }))
}

/// The wall table of `what` (for the progress line), a wall `through` elements thick on
/// `recipe` at radius ratio `r_mu`: from the cache or made.
fn wall_row(recipe: &Recipe, through: f64, r_mu: f64, what: &str) -> Result<Table, SceneError> {
    let (row, _) = cached_wall_row(recipe, through, r_mu, &|done, all| {
        if done == 1 {
            tracing::info!(
                target: "shellcrack::progress",
                "calibrating {what}: {all} plates {through} elements thick, in tension and bending (cached in {})",
                cache_dir().display()
            );
        }
    })
    .map_err(|source| SceneError::Io {
        file: cache_dir(),
        source,
    })?;
    Ok(row)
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

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn a_graded_walls_beams_by_hand() {
        // A wall 2 m thick: 2 through outside (R̄ 0.5 m), 4 in the band (0.25 m), the band's
        // E_μ 0.7 of the coarse wall's; linear in the count through between them.
        let g = WallGrading {
            band: crate::geometry::Band {
                point: DVec3::ZERO,
                normal: DVec3::X,
                half_width: 1.0,
                transition: 1.0,
                radius: 0.25,
            },
            coarse_radius: 0.5,
            thickness: 2.0,
            through: (2.0, 4.0),
            ratio: 0.7,
        };
        assert_eq!(g.scale(DVec3::new(0.5, 3.0, 0.0)), 0.7);
        // At 1.5 m: R̄ = 0.375 m, 8/3 through, a third of the way from 2 to 4.
        assert!((g.scale(DVec3::new(-1.5, 0.0, 0.0)) - 0.9).abs() < 1e-12);
        assert_eq!(g.scale(DVec3::new(2.5, 0.0, 0.0)), 1.0);
    }
}
