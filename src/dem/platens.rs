//! Rigid platens: planes that move at a prescribed velocity and push elements with a linear,
//! frictionless penalty spring on the overlap (physics.md §5).

use glam::DVec3;

/// A rigid plane. Elements sit on the side its normal points to.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Platen {
    /// a point of the plane at t = 0 [m]
    pub origin: DVec3,
    /// unit normal, pointing towards the specimen
    pub normal: DVec3,
    /// velocity [m/s]
    pub velocity: DVec3,
    /// penalty stiffness [N/m]
    pub stiffness: f64,
    /// the point its advance is measured from (where it started) [m]
    pub start: DVec3,
}

impl Platen {
    /// The plane's point at time `t` [s].
    pub fn point(&self, t: f64) -> DVec3 {
        self.origin + self.velocity * t
    }

    /// Its displacement along the normal from `start`, towards the specimen positive [m]: it
    /// stays when the platen stops.
    pub fn advance(&self, t: f64) -> f64 {
        (self.point(t) - self.start).dot(self.normal)
    }
}

/// Overlap of a sphere (centre `x`, radius `r` [m]) with the plane through `point` of normal
/// `normal` [m], zero without contact.
#[inline]
pub fn overlap(x: DVec3, r: f64, point: DVec3, normal: DVec3) -> f64 {
    (r - (x - point).dot(normal)).max(0.0)
}

/// Force of the platen on the sphere [N] and the contact energy ½kδ² [J].
#[inline]
pub fn contact(x: DVec3, r: f64, point: DVec3, p: &Platen) -> (DVec3, f64) {
    let d = overlap(x, r, point, p.normal);
    (p.stiffness * d * p.normal, 0.5 * p.stiffness * d * d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contact_by_hand() {
        let mut p = Platen {
            origin: DVec3::ZERO,
            normal: DVec3::Z,
            velocity: DVec3::new(0.0, 0.0, 2.0),
            stiffness: 100.0,
            start: DVec3::ZERO,
        };
        // A sphere of radius 1 at z = 0.9 overlaps by 0.1: force 10 N up, energy 0.5 J.
        let (f, u) = contact(DVec3::new(3.0, 4.0, 0.9), 1.0, p.point(0.0), &p);
        assert!((f - DVec3::new(0.0, 0.0, 10.0)).length() < 1e-12);
        assert!((u - 0.5).abs() < 1e-12);
        // No contact above.
        assert_eq!(contact(DVec3::new(0.0, 0.0, 1.5), 1.0, p.point(0.0), &p).0, DVec3::ZERO);
        assert_eq!(p.point(0.5), DVec3::new(0.0, 0.0, 1.0));
        assert_eq!(p.advance(0.5), 1.0);
        // Stopped there (as a squeeze ends), it has still advanced by 1.
        p.origin = p.point(0.5);
        p.velocity = DVec3::ZERO;
        assert_eq!(p.advance(0.7), 1.0);
    }
}
