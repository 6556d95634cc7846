//! Scene → `World`: elements from the geometry source, beams by the neighbour rule, masses
//! scaled to the material density, groups and initial velocities.

use super::load::{LoadedScene, SceneError};
use super::schema::{Geometry, GroupMotion, InitialField, Region, RunLength, Scene};
use crate::dem::{BeamMaterial, BeamSet, ElementSet, Motion, ViscousDamping, World};
use crate::geometry::{Arrangement, neighbour_pairs, regular_lattice};
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Gap of the neighbour rule for regular lattices (touching spheres) [-].
const LATTICE_GAP: f64 = 0.05;

/// A scene made ready to run.
#[derive(Clone, Debug)]
pub struct Built {
    /// the simulated system
    pub world: World,
    /// steps the scene asks for
    pub steps: u64,
    /// record energies every this many steps
    pub record_every: u64,
    /// scene name
    pub name: String,
}

fn v3(a: [f64; 3]) -> DVec3 {
    DVec3::from_array(a)
}

/// True when the point `x` [m] lies in the region.
pub fn region_contains(r: &Region, x: DVec3) -> bool {
    match r {
        Region::All => true,
        Region::Box { min, max } => x.cmpge(v3(*min)).all() && x.cmple(v3(*max)).all(),
        Region::Sphere { center, radius } => (x - v3(*center)).length() <= *radius,
        Region::Slab { axis, min, max } => (*min..=*max).contains(&x[axis.index()]),
    }
}

/// Reads an element list: one `x y z radius` line each [m]; blank lines and `#` comments skipped.
pub fn read_element_file(path: &std::path::Path) -> Result<Arrangement, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io { file: path.to_path_buf(), source })?;
    let mut a = Arrangement::default();
    for (n, line) in text.lines().enumerate() {
        let data = line.split('#').next().unwrap_or("").trim();
        if data.is_empty() {
            continue;
        }
        let err = |m: String| SceneError::Data { file: path.to_path_buf(), line: Some(n + 1), message: m };
        let nums: Result<Vec<f64>, _> = data.split(|c: char| c.is_whitespace() || c == ',').filter(|s| !s.is_empty()).map(str::parse::<f64>).collect();
        let nums = nums.map_err(|e| err(format!("not a number: {e}")))?;
        if nums.len() != 4 {
            return Err(err(format!("expected 4 numbers (x y z radius, in m), got {}", nums.len())));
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
        return Err(SceneError::Data { file: path.to_path_buf(), line: None, message: "no elements".into() });
    }
    Ok(a)
}

/// Builds the world a scene describes.
pub fn build_scene(loaded: &LoadedScene) -> Result<Built, SceneError> {
    let s: &Scene = &loaded.scene;
    let (arr, gap, density_volume) = match &s.geometry {
        Geometry::Lattice { kind, size, spacing, origin } => {
            let a = regular_lattice(*kind, v3(*origin), v3(*size), *spacing);
            let vol = a.domain_volume;
            (a, LATTICE_GAP, Some(vol))
        }
        Geometry::ElementFile { path, volume, neighbour_gap } => {
            let file = loaded.resolve(path);
            (read_element_file(&file)?, *neighbour_gap, *volume)
        }
    };
    let pairs = neighbour_pairs(&arr.centres, &arr.radii, gap).map_err(|e| SceneError::Data {
        file: loaded.file.clone(),
        line: None,
        message: format!("geometry: {e}"),
    })?;
    let sphere_volume: f64 = arr.radii.iter().map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3)).sum();
    let scale = density_volume.map_or(1.0, |v| v / sphere_volume);
    let rho = s.material.density * scale;
    let mut elements = ElementSet::default();
    for (x, r) in arr.centres.iter().zip(&arr.radii) {
        elements.push(*x, *r, rho * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3));
    }
    let mat = BeamMaterial { young: s.material.young, poisson: s.material.poisson, radius_ratio: s.material.radius_ratio };
    let mut beams = BeamSet::default();
    for (i, j) in pairs {
        beams.connect(&elements, i, j, &mat);
    }
    apply_initial(&s.initial, &mut elements);
    for g in &s.groups {
        let motion = match g.motion {
            GroupMotion::Fixed => Motion::Fixed,
            GroupMotion::Velocity(v) => Motion::Prescribed(v3(v)),
        };
        for k in 0..elements.len() {
            if region_contains(&g.region, elements.position[k]) {
                elements.motion[k] = motion;
            }
        }
    }
    let mut world = World::new(elements, beams, s.time_step.safety);
    world.damping = s.damping.as_ref().map(|d| match d {
        super::schema::Damping::Viscous { rate } => ViscousDamping { rate: *rate },
    });
    let steps = match s.run {
        RunLength::Steps(n) => n,
        RunLength::Duration(t) => {
            if world.dt.is_finite() { (t / world.dt).ceil() as u64 } else { 1 }
        }
    };
    if !world.dt.is_finite() {
        return Err(SceneError::Invalid {
            file: loaded.file.clone(),
            line: None,
            field: "geometry".into(),
            message: "the lattice has no beams, so there is no time scale: bring elements closer or raise neighbour_gap".into(),
        });
    }
    Ok(Built { world, steps, record_every: s.record.every, name: s.name.clone() })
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
            InitialField::Random { region, amplitude, seed } => {
                let mut rng = ChaCha8Rng::seed_from_u64(*seed);
                for k in 0..e.len() {
                    let v = DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                    if region_contains(region, e.position[k]) {
                        e.velocity[k] += *amplitude * v;
                    }
                }
            }
            InitialField::Sine { region, direction, amplitude, axis, wavelength, phase } => {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regions_by_hand() {
        let b = Region::Box { min: [0.0; 3], max: [1.0; 3] };
        assert!(region_contains(&b, DVec3::splat(0.5)) && !region_contains(&b, DVec3::new(1.5, 0.5, 0.5)));
        let s = Region::Sphere { center: [0.0; 3], radius: 1.0 };
        assert!(region_contains(&s, DVec3::new(0.0, 0.99, 0.0)) && !region_contains(&s, DVec3::splat(0.7)));
        let slab = Region::Slab { axis: super::super::schema::Axis::Z, min: -0.1, max: 0.1 };
        assert!(region_contains(&slab, DVec3::new(9.0, 9.0, 0.05)) && !region_contains(&slab, DVec3::Z));
    }

    #[test]
    fn spin_field_is_a_rigid_rotation() {
        let mut e = ElementSet::default();
        e.push(DVec3::new(1.0, 0.0, 0.0), 0.1, 1.0);
        apply_initial(&[InitialField::Spin { region: Region::All, center: [0.0; 3], omega: [0.0, 0.0, 2.0] }], &mut e);
        assert_eq!(e.velocity[0], DVec3::new(0.0, 2.0, 0.0));
        assert_eq!(e.angular_velocity[0], DVec3::new(0.0, 0.0, 2.0));
    }
}
