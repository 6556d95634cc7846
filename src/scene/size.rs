//! A scene's size before it is built: the element count its geometry asks for, refused when
//! it would not fit in memory (`crate::memory`), and a packing element that fits its domain.

use super::schema::{Geometry, Scene};
use crate::geometry::PackingParams;
use crate::geometry::packing::expected_count;

/// Elements the scene's geometry will make (exact for a lattice, expected for a packing);
/// None for an element file (its size is checked as it is read).
pub fn estimated_elements(s: &Scene) -> Option<f64> {
    match &s.geometry {
        Geometry::Lattice {
            kind, size, spacing, ..
        } => {
            // `lattice::cell_counts` in f64: a tiny spacing must give a large number, not an
            // overflow.
            let per_axis = |k: usize| (size[k] / spacing).round().max(1.0);
            let cells = per_axis(0) * per_axis(1) * per_axis(2);
            Some(kind.sites_per_cell() as f64 * cells)
        }
        Geometry::Packing {
            domain,
            element,
            dispersion,
            solid_fraction,
            grading,
            ..
        } => {
            let d = domain.domain();
            let params = PackingParams {
                dispersion: *dispersion,
                target_fraction: *solid_fraction,
                band: grading.as_ref().map(|g| g.band(d.thickness())),
                ..PackingParams::new(element.mean_radius(d.thickness()))
            };
            Some(expected_count(&d, &params).max(1.0))
        }
        Geometry::ElementFile { .. } => None,
    }
}

/// Refuses a packing element larger than half its domain's thinnest dimension (no centre can
/// be placed half a radius inside it: the packing would never finish) and a scene whose
/// elements would not fit in memory, as (field, message).
pub(crate) fn check_size(s: &Scene) -> Result<(), (String, String)> {
    if let Geometry::Packing { domain, element, .. } = &s.geometry {
        let t = domain.domain().thickness();
        let r = element.mean_radius(t);
        if r > 0.5 * t {
            return Err((
                "geometry.element".into(),
                format!(
                    "a mean radius of {r} m is more than half the domain's thinnest dimension ({t} m): no element fits in it; use a radius of at most {} m or ThroughThickness(n ≥ 1)",
                    0.5 * t
                ),
            ));
        }
    }
    if let Some(n) = estimated_elements(s) {
        crate::memory::check_elements(n).map_err(|e| ("geometry".to_string(), format!("the scene would make {e}")))?;
        if n > u32::MAX as f64 {
            return Err((
                "geometry".into(),
                format!(
                    "the scene would make about {n:.3e} elements; at most {} can be numbered",
                    u32::MAX
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::parse_scene;
    use std::path::Path;

    fn scene(geometry: &str) -> Scene {
        let text = format!(
            "(version: 1, material: Beam(young: 1e9, poisson: 0.3, radius_ratio: 0.5, density: 1000.0), geometry: {geometry}, run: Steps(1))"
        );
        parse_scene(&text, Path::new("t.ron"), &[]).unwrap().scene
    }

    #[test]
    fn element_counts_by_hand() {
        // fcc, 8 × 8 × 6 mm box, 1 mm cells: 4 · 8 · 8 · 6 = 1 536 sites, as the builder makes.
        let s = scene("Lattice(kind: Fcc, size: (8e-3, 8e-3, 6e-3), spacing: 1e-3)");
        assert_eq!(estimated_elements(&s), Some(1536.0));
        let built = crate::geometry::regular_lattice(
            crate::geometry::LatticeKind::Fcc,
            glam::DVec3::ZERO,
            glam::DVec3::new(8e-3, 8e-3, 6e-3),
            1e-3,
        );
        assert_eq!(built.centres.len(), 1536);
        // A 10 mm cube at 0.6 solid fraction, R̄ = 0.5 mm, no dispersion: 0.6e-6 / (4/3 π 1.25e-10).
        let s =
            scene("Packing(domain: Box(size: (10e-3, 10e-3, 10e-3)), element: MeanRadius(0.5e-3), dispersion: 0.0)");
        let expected = 0.6e-6 / (4.0 / 3.0 * std::f64::consts::PI * 0.125e-9);
        assert!((estimated_elements(&s).unwrap() - expected).abs() < 1e-9 * expected);
    }
}
