//! `ElementSet`: the rigid spherical elements as a struct of arrays (f64).

use crate::math::sphere_volume;
use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

/// Index of an element in its `ElementSet`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ElementId(pub u32);

/// How an element moves.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Motion {
    /// integrated from its forces
    Free,
    /// position and orientation held
    Fixed,
    /// translates at a prescribed velocity [m/s], orientation held
    Prescribed(DVec3),
    /// slides: the velocity component along `axis` (0, 1, 2) is prescribed [m/s], the other
    /// components and the rotation are free (a frictionless grip)
    Slide {
        /// axis index
        axis: u8,
        /// prescribed velocity along it [m/s]
        velocity: f64,
    },
}

/// All elements. Every vector has one entry per element.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct ElementSet {
    /// centre [m]
    pub position: Vec<DVec3>,
    /// centre at creation [m] (displacement output)
    pub reference: Vec<DVec3>,
    /// velocity [m/s]
    pub velocity: Vec<DVec3>,
    /// orientation (unit quaternion, body → world)
    pub orientation: Vec<DQuat>,
    /// angular velocity, world frame [rad/s]
    pub angular_velocity: Vec<DVec3>,
    /// radius [m]
    pub radius: Vec<f64>,
    /// mass [kg]
    pub mass: Vec<f64>,
    /// moment of inertia `2/5 m R²` [kg·m²]
    pub inertia: Vec<f64>,
    /// total force of the current step [N]
    pub force: Vec<DVec3>,
    /// total torque of the current step [N·m]
    pub torque: Vec<DVec3>,
    /// how each element moves
    pub motion: Vec<Motion>,
}

impl ElementSet {
    /// Number of elements.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when there are no elements.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Adds a free element at rest of radius `radius` [m] and mass `mass` [kg].
    pub fn push(&mut self, position: DVec3, radius: f64, mass: f64) -> ElementId {
        let id = ElementId(self.len() as u32);
        self.position.push(position);
        self.reference.push(position);
        self.velocity.push(DVec3::ZERO);
        self.orientation.push(DQuat::IDENTITY);
        self.angular_velocity.push(DVec3::ZERO);
        self.radius.push(radius);
        self.mass.push(mass);
        self.inertia.push(sphere_inertia(mass, radius));
        self.force.push(DVec3::ZERO);
        self.torque.push(DVec3::ZERO);
        self.motion.push(Motion::Free);
        id
    }

    /// Free elements at rest, spheres of centres [m] and radii [m] with mass `density` × volume
    /// (`density` [kg/m³]).
    pub fn from_spheres(centres: &[DVec3], radii: &[f64], density: f64) -> Self {
        let mut e = Self::default();
        for (x, r) in centres.iter().zip(radii) {
            e.push(*x, *r, density * sphere_volume(*r));
        }
        e
    }

    /// Displacement from the reference position [m].
    pub fn displacement(&self, i: usize) -> DVec3 {
        self.position[i] - self.reference[i]
    }
}

/// Moment of inertia of a solid sphere of mass `m` [kg] and radius `r` [m]: `2/5 m r²` [kg·m²].
pub fn sphere_inertia(m: f64, r: f64) -> f64 {
    0.4 * m * r * r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inertia_of_a_sphere() {
        // 2 kg, 0.5 m: 0.4 · 2 · 0.25 = 0.2 kg·m²
        assert!((sphere_inertia(2.0, 0.5) - 0.2).abs() < 1e-15);
    }

    #[test]
    fn spheres_get_density_times_volume() {
        // r = 0.5 m: V = π/6 m³; ρ = 6/π kg/m³ gives 1 kg.
        assert!((sphere_volume(0.5) - std::f64::consts::PI / 6.0).abs() < 1e-15);
        let e = ElementSet::from_spheres(&[DVec3::ZERO, DVec3::X], &[0.5, 0.5], 6.0 / std::f64::consts::PI);
        assert_eq!(e.len(), 2);
        assert!((e.mass[1] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn push_keeps_arrays_aligned() {
        let mut e = ElementSet::default();
        e.push(DVec3::X, 1.0, 1.0);
        let id = e.push(DVec3::Y, 1.0, 2.0);
        assert_eq!(id, ElementId(1));
        assert_eq!(e.len(), 2);
        assert_eq!(e.inertia[1], 0.8);
        assert_eq!(e.displacement(1), DVec3::ZERO);
    }
}
