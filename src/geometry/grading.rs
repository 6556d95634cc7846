//! Graded packings (issue 30, lever 3): a band of finer elements about a plane, coarser
//! elsewhere. The mean radius is a size field R̄(x) of the distance d from the plane: the fine
//! radius for |d| ≤ w (the band's half width), the coarse one for |d| ≥ w + t, and linear over
//! the transition t between them. A packing on the field places its centres with a density
//! ∝ 1/V̄(R̄(x)) (a dense packing's number of spheres per volume at one solid fraction) and draws
//! each radius about the field's value where it lands.

use glam::DVec3;

/// A band of fine elements about a plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    /// a point of the band's mid-plane [m]
    pub point: DVec3,
    /// unit normal of the mid-plane
    pub normal: DVec3,
    /// half width w: the fine radius holds for |d| ≤ w [m]
    pub half_width: f64,
    /// transition t: the radius goes linearly from fine to coarse over w ≤ |d| ≤ w + t [m]
    pub transition: f64,
    /// the band's mean radius R̄_f [m]
    pub radius: f64,
}

impl Band {
    /// Distance of `x` from the mid-plane [m].
    pub fn distance(&self, x: DVec3) -> f64 {
        (x - self.point).dot(self.normal).abs()
    }

    /// The size field at `x`, where the coarse mean radius is `coarse` [m].
    pub fn mean_radius(&self, x: DVec3, coarse: f64) -> f64 {
        ramp(self.distance(x), self.half_width, self.transition, self.radius, coarse)
    }
}

/// The radius at distance `d` [m]: `fine` for `d ≤ w`, `coarse` for `d ≥ w + t`, linear between
/// (a step at `w` when `t = 0`) [m].
pub fn ramp(d: f64, w: f64, t: f64, fine: f64, coarse: f64) -> f64 {
    if d <= w {
        fine
    } else if d >= w + t {
        coarse
    } else {
        fine + (coarse - fine) * (d - w) / t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ramp_by_hand() {
        assert_eq!(ramp(0.5, 1.0, 2.0, 1.0, 3.0), 1.0);
        assert_eq!(ramp(1.0, 1.0, 2.0, 1.0, 3.0), 1.0);
        assert_eq!(ramp(2.0, 1.0, 2.0, 1.0, 3.0), 2.0);
        assert_eq!(ramp(3.0, 1.0, 2.0, 1.0, 3.0), 3.0);
        assert_eq!(ramp(9.0, 1.0, 2.0, 1.0, 3.0), 3.0);
        // No transition: a step.
        assert_eq!(ramp(1.0 + 1e-12, 1.0, 0.0, 1.0, 3.0), 3.0);
    }

    #[test]
    fn the_band_is_symmetric_about_its_plane() {
        let b = Band {
            point: DVec3::new(1.0, 0.0, 0.0),
            normal: DVec3::X,
            half_width: 0.5,
            transition: 1.0,
            radius: 0.1,
        };
        assert_eq!(b.mean_radius(DVec3::new(1.2, 5.0, -3.0), 0.3), 0.1);
        assert!((b.mean_radius(DVec3::new(2.0, 0.0, 0.0), 0.3) - 0.2).abs() < 1e-15);
        assert!((b.mean_radius(DVec3::new(0.0, 0.0, 0.0), 0.3) - 0.2).abs() < 1e-15);
        assert_eq!(b.mean_radius(DVec3::new(3.0, 0.0, 0.0), 0.3), 0.3);
    }
}
