//! The elements and beams of a scene: the geometry source (a regular lattice, an element
//! file, a packing with its beam rule), masses scaled to the material density, the initial
//! velocity fields and the groups' motions; and what `shellcrack build` reports of it.

use super::material::{MaterialReport, beam_material, wall_grading};
use crate::dem::{BeamSet, ElementSet, Motion};
use crate::geometry::{
    Arrangement, BeamRule, Domain, PackingParams, beam_pairs, largest_piece, neighbour_pairs, pack, regular_lattice,
    symmetric_pairs,
};
use crate::math::sphere_volume;
use crate::scene::parse::{LoadedScene, SceneError};
use crate::scene::schema::{Geometry, GroupMotion, InitialField, LatticeRule, Region, Scene};
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Gap of the neighbour rule for regular lattices (touching spheres) [-].
const LATTICE_GAP: f64 = 0.05;

pub(super) fn v3(a: [f64; 3]) -> DVec3 {
    DVec3::from_array(a)
}

/// True when the point `x` [m] lies in the region.
pub fn region_contains(r: &Region, x: DVec3) -> bool {
    match r {
        Region::All => true,
        Region::Box { min, max } => x.cmpge(v3(*min)).all() && x.cmple(v3(*max)).all(),
        Region::Sphere { center, radius } => (x - v3(*center)).length() <= *radius,
        Region::Slab { axis, min, max } => (*min..=*max).contains(&x[axis.index()]),
        Region::Cylinder { axis, center, radius } => {
            let mut d = x - v3(*center);
            d[axis.index()] = 0.0;
            d.length() <= *radius
        }
        Region::Not(inner) => !region_contains(inner, x),
    }
}

/// Reads an element list: one `x y z radius` line each [m]; blank lines and `#` comments skipped.
pub fn read_element_file(path: &std::path::Path) -> Result<Arrangement, SceneError> {
    let io = |source| SceneError::Io {
        file: path.to_path_buf(),
        source,
    };
    let data = |message: String| SceneError::Data {
        file: path.to_path_buf(),
        line: None,
        message,
    };
    // A device or a pipe (/dev/zero) would be read forever; a file's size bounds its elements.
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(data("not a regular file: an element list is a text file".into()));
    }
    crate::memory::check(&format!("reading its {} bytes", meta.len()), meta.len() as f64)
        .map_err(|e| data(e.to_string()))?;
    let text = crate::input::read_text(path).map_err(io)?;
    let lines = text
        .lines()
        .filter(|l| !l.split('#').next().unwrap_or("").trim().is_empty())
        .count();
    crate::memory::check_elements(lines as f64).map_err(|e| data(format!("its {e}")))?;
    let mut a = Arrangement::default();
    for (n, line) in text.lines().enumerate() {
        let data = line.split('#').next().unwrap_or("").trim();
        if data.is_empty() {
            continue;
        }
        let err = |m: String| SceneError::Data {
            file: path.to_path_buf(),
            line: Some(n + 1),
            message: m,
        };
        let nums: Result<Vec<f64>, _> = data
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|s| !s.is_empty())
            .map(str::parse::<f64>)
            .collect();
        let nums = nums.map_err(|e| err(format!("not a number: {e}")))?;
        if nums.len() != 4 {
            return Err(err(format!(
                "expected 4 numbers (x y z radius, in m), got {}",
                nums.len()
            )));
        }
        if nums.iter().any(|v| !v.is_finite()) {
            return Err(err("values must be finite".into()));
        }
        if nums[3] <= 0.0 {
            return Err(err(format!("radius must be positive, got {}", nums[3])));
        }
        a.centres.push(DVec3::new(nums[0], nums[1], nums[2]));
        a.radii.push(nums[3]);
    }
    if a.centres.is_empty() {
        return Err(SceneError::Data {
            file: path.to_path_buf(),
            line: None,
            message: "no elements".into(),
        });
    }
    Ok(a)
}

/// The geometry of a scene: elements, beam pairs, and how they were made.
#[derive(Clone, Debug)]
pub struct GeometryBuilt {
    /// element centres and radii, and the domain volume
    pub arrangement: Arrangement,
    /// beam pairs `(i, j)`, `i < j`
    pub pairs: Vec<(usize, usize)>,
    /// the packed domain (packings only)
    pub domain: Option<Domain>,
    /// whether masses are scaled to ρ·V_domain
    pub scale_mass: bool,
    /// wall time of the packing [s]
    pub packing_s: f64,
    /// wall time of the beam lattice [s]
    pub lattice_s: f64,
    /// packing iterations
    pub packing_iterations: usize,
    /// largest mutual overlap over the mean radius [-]
    pub max_overlap: f64,
}

/// Builds the elements and beam pairs of a scene; `progress` gets the packing's progress (0–1).
pub fn build_geometry(loaded: &LoadedScene, progress: &dyn Fn(f64)) -> Result<GeometryBuilt, SceneError> {
    let s: &Scene = &loaded.scene;
    let data_err = |m: String| SceneError::Data {
        file: loaded.file.clone(),
        line: None,
        message: format!("geometry: {m}"),
    };
    let plain = |arr: Arrangement, gap: f64, scale_mass: bool| -> Result<GeometryBuilt, SceneError> {
        let t = std::time::Instant::now();
        let pairs = neighbour_pairs(&arr.centres, &arr.radii, gap).map_err(|e| data_err(e.to_string()))?;
        Ok(GeometryBuilt {
            arrangement: arr,
            pairs,
            domain: None,
            scale_mass,
            packing_s: 0.0,
            lattice_s: t.elapsed().as_secs_f64(),
            packing_iterations: 0,
            max_overlap: 0.0,
        })
    };
    match &s.geometry {
        Geometry::Lattice {
            kind,
            size,
            spacing,
            origin,
        } => plain(
            regular_lattice(*kind, v3(*origin), v3(*size), *spacing),
            LATTICE_GAP,
            true,
        ),
        Geometry::ElementFile {
            path,
            volume,
            neighbour_gap,
        } => {
            let mut arr = read_element_file(&loaded.resolve(path))?;
            arr.domain_volume = volume.unwrap_or(0.0);
            plain(arr, *neighbour_gap, volume.is_some())
        }
        Geometry::Packing {
            domain,
            element,
            dispersion,
            seed,
            solid_fraction,
            lattice,
            mirror,
            grading,
        } => {
            let domain = domain.domain();
            let params = PackingParams {
                dispersion: *dispersion,
                seed: *seed,
                target_fraction: *solid_fraction,
                mirror: mirror.as_ref().map(|m| m.mirror()),
                band: grading.as_ref().map(|g| g.band(domain.thickness())),
                ..PackingParams::new(element.mean_radius(domain.thickness()))
            };
            let t = std::time::Instant::now();
            let p = pack(&domain, &params, progress);
            let packing_s = t.elapsed().as_secs_f64();
            let t = std::time::Instant::now();
            let rule = match lattice {
                LatticeRule::Delaunay { gap } => BeamRule::Delaunay { gap: *gap },
                LatticeRule::Neighbour { gap } => BeamRule::Neighbour { gap: *gap },
            };
            let pairs = beam_pairs(&p.centres, &p.radii, rule, Some(&domain)).map_err(|e| data_err(e.to_string()))?;
            let (centres, radii, pairs) = if mirror.is_some() {
                // The beams made symmetric, and the pieces no beam joins to the body left out:
                // the plane is a wall to the packing, and in the corner it makes with a shell's
                // surface an element and its image may be joined only to each other.
                largest_piece(&p.centres, &p.radii, &symmetric_pairs(&pairs, &p.image))
            } else {
                (p.centres, p.radii, pairs)
            };
            let lattice_s = t.elapsed().as_secs_f64();
            let arrangement = Arrangement {
                centres,
                radii,
                domain_volume: domain.volume(),
            };
            Ok(GeometryBuilt {
                arrangement,
                pairs,
                domain: Some(domain),
                scale_mass: true,
                packing_s,
                lattice_s,
                packing_iterations: p.iterations,
                max_overlap: p.max_overlap,
            })
        }
    }
}

/// The elements and beams of a scene, ready for a world: masses, initial velocities and
/// motions set.
#[derive(Clone, Debug)]
pub struct Lattice {
    /// the elements
    pub elements: ElementSet,
    /// the beams
    pub beams: BeamSet,
    /// the calibrated or measured material, when the scene has one
    pub calibration: Option<MaterialReport>,
    /// the mean element radius [m]
    pub mean_radius: f64,
    /// the packed domain (packings only)
    pub domain: Option<Domain>,
    /// the body's volume: the domain's, a lattice's cells', a file's given one (0: not known) [m³]
    pub volume: f64,
    /// the packing's warning, if it stopped above its overlap tolerance
    pub warning: Option<String>,
}

/// Builds the elements and beams of a scene (`progress` gets the packing's progress, 0–1):
/// masses scaled to ρ·V_domain where the geometry has a domain, the beam material, the
/// initial velocity fields and the groups' motions.
pub fn build_lattice(loaded: &LoadedScene, progress: &dyn Fn(f64)) -> Result<Lattice, SceneError> {
    let s: &Scene = &loaded.scene;
    let g = build_geometry(loaded, progress)?;
    let warning = packing_warning(&g);
    let density_volume = g.scale_mass.then_some(g.arrangement.domain_volume);
    let (arr, pairs) = (&g.arrangement, &g.pairs);
    let mean_radius = arr.radii.iter().sum::<f64>() / arr.radii.len().max(1) as f64;
    let solid: f64 = arr.radii.iter().map(|r| sphere_volume(*r)).sum();
    let scale = density_volume.map_or(1.0, |v| v / solid);
    let mut elements = ElementSet::from_spheres(&arr.centres, &arr.radii, s.material.density() * scale);
    let (mat, calibration) = beam_material(loaded)?;
    let mut beams = BeamSet::from_pairs(&elements, pairs, &mat);
    if let Some(g) = wall_grading(loaded, &mat)? {
        for b in 0..beams.len() {
            let mid = 0.5 * (elements.position[beams.i[b] as usize] + elements.position[beams.j[b] as usize]);
            beams.stiffness[b] = beams.stiffness[b].stiffened(g.scale(mid));
        }
    }
    apply_initial(&s.initial, &mut elements);
    for g in &s.groups {
        let motion = match g.motion {
            GroupMotion::Fixed => Motion::Fixed,
            GroupMotion::Velocity(v) => Motion::Prescribed(v3(v)),
            GroupMotion::Planar(axis) => Motion::Slide {
                axis: axis.index() as u8,
                velocity: 0.0,
            },
        };
        for k in 0..elements.len() {
            if region_contains(&g.region, elements.position[k]) {
                elements.motion[k] = motion;
            }
        }
    }
    Ok(Lattice {
        elements,
        beams,
        calibration,
        mean_radius,
        volume: g.arrangement.domain_volume,
        domain: g.domain,
        warning,
    })
}

/// Adds the initial velocity fields to the elements.
pub fn apply_initial(fields: &[InitialField], e: &mut ElementSet) {
    for f in fields {
        match f {
            InitialField::Uniform { region, velocity } => {
                for k in 0..e.len() {
                    if region_contains(region, e.position[k]) {
                        e.velocity[k] += v3(*velocity);
                    }
                }
            }
            InitialField::Random {
                region,
                amplitude,
                seed,
            } => {
                let mut rng = ChaCha8Rng::seed_from_u64(*seed);
                for k in 0..e.len() {
                    let v = DVec3::new(
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                    );
                    if region_contains(region, e.position[k]) {
                        e.velocity[k] += *amplitude * v;
                    }
                }
            }
            InitialField::Sine {
                region,
                direction,
                amplitude,
                axis,
                wavelength,
                phase,
            } => {
                let d = v3(*direction).normalize();
                for k in 0..e.len() {
                    let x = e.position[k];
                    if region_contains(region, x) {
                        let arg = 2.0 * std::f64::consts::PI * x[axis.index()] / wavelength + phase;
                        e.velocity[k] += *amplitude * arg.sin() * d;
                    }
                }
            }
            InitialField::Spin { region, center, omega } => {
                let w = v3(*omega);
                for k in 0..e.len() {
                    let x = e.position[k];
                    if region_contains(region, x) {
                        e.velocity[k] += w.cross(x - v3(*center));
                        e.angular_velocity[k] += w;
                    }
                }
            }
        }
    }
}

/// What `shellcrack build` reports: the geometry, its statistics as JSON, and a summary line.
#[derive(Clone, Debug)]
pub struct LatticeReport {
    /// the built geometry
    pub geometry: GeometryBuilt,
    /// the lattice.json content
    pub json: serde_json::Value,
    /// a human summary
    pub text: String,
}

/// Builds a scene's geometry and its statistics (`lattice.json`).
pub fn lattice_report(loaded: &LoadedScene, progress: &dyn Fn(f64)) -> Result<LatticeReport, SceneError> {
    let t = std::time::Instant::now();
    let g = build_geometry(loaded, progress)?;
    let build_time_s = t.elapsed().as_secs_f64();
    let a = &g.arrangement;
    let volume = if a.domain_volume > 0.0 {
        a.domain_volume
    } else {
        f64::NAN
    };
    let stats = crate::geometry::lattice_stats(&a.centres, &a.radii, &g.pairs, volume, g.max_overlap);
    let mut json = serde_json::to_value(&stats).expect("stats serialise");
    let m = json.as_object_mut().expect("object");
    m.insert("build_time_s".into(), build_time_s.into());
    m.insert("packing_time_s".into(), g.packing_s.into());
    m.insert("lattice_time_s".into(), g.lattice_s.into());
    m.insert("packing_iterations".into(), g.packing_iterations.into());
    let mut extra = String::new();
    if let Some(d) = &g.domain {
        let e = d.thickness();
        let nominal = e / (2.0 * stats.mean_radius);
        let crossed = crate::geometry::stats::elements_crossed(d, &a.centres, &a.radii, 200, 7);
        m.insert("thickness_m".into(), e.into());
        m.insert("elements_through_thickness".into(), nominal.into());
        m.insert("elements_crossed_through_thickness".into(), crossed.into());
        extra = format!(", {nominal:.2} elements through the thickness ({crossed:.2} crossed by a line on average)");
    }
    let text = format!(
        "{}: {} elements, {} beams, coordination {:.2} ({} elements below 3 beams), solid fraction {:.3}, max overlap {:.2e} R̄{extra}; built in {:.2} s (packing {:.2} s, lattice {:.2} s)",
        loaded.file.display(),
        stats.elements,
        stats.beams,
        stats.coordination_mean,
        stats.elements_below_3_beams,
        stats.solid_fraction,
        stats.max_overlap_over_mean_radius,
        build_time_s,
        g.packing_s,
        g.lattice_s
    );
    let text = match packing_warning(&g) {
        Some(w) => format!("{text}\nwarning: {w}"),
        None => text,
    };
    Ok(LatticeReport {
        geometry: g,
        json,
        text,
    })
}

/// The warning of a packing that stopped at its iteration bound above its overlap tolerance.
fn packing_warning(g: &GeometryBuilt) -> Option<String> {
    let p = PackingParams::new(1.0);
    (g.domain.is_some() && g.max_overlap > p.tolerance).then(|| {
        format!(
            "the packing stopped at its bound of {} iterations with overlaps up to {:.1} % of the mean radius (it aims at {:.0} %): the lattice is built on it as it is",
            p.max_iterations,
            100.0 * g.max_overlap,
            100.0 * p.tolerance
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regions_by_hand() {
        let b = Region::Box {
            min: [0.0; 3],
            max: [1.0; 3],
        };
        assert!(region_contains(&b, DVec3::splat(0.5)) && !region_contains(&b, DVec3::new(1.5, 0.5, 0.5)));
        let s = Region::Sphere {
            center: [0.0; 3],
            radius: 1.0,
        };
        assert!(region_contains(&s, DVec3::new(0.0, 0.99, 0.0)) && !region_contains(&s, DVec3::splat(0.7)));
        let slab = Region::Slab {
            axis: crate::scene::schema::Axis::Z,
            min: -0.1,
            max: 0.1,
        };
        assert!(region_contains(&slab, DVec3::new(9.0, 9.0, 0.05)) && !region_contains(&slab, DVec3::Z));
    }

    #[test]
    fn spin_field_is_a_rigid_rotation() {
        let mut e = ElementSet::default();
        e.push(DVec3::new(1.0, 0.0, 0.0), 0.1, 1.0);
        apply_initial(
            &[InitialField::Spin {
                region: Region::All,
                center: [0.0; 3],
                omega: [0.0, 0.0, 2.0],
            }],
            &mut e,
        );
        assert_eq!(e.velocity[0], DVec3::new(0.0, 2.0, 0.0));
        assert_eq!(e.angular_velocity[0], DVec3::new(0.0, 0.0, 2.0));
    }
}
