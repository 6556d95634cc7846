//! The surface an imposed crack runs on (a plane, or the meridian plane of a sphere), how
//! distance along it is measured, and where a beam crosses it.

use glam::DVec3;

/// The surface the crack runs on, and how distance along it is measured.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum CrackPath {
    /// a plane through `start` with unit `normal`; the front coordinate is the distance
    /// `(c − start)·direction` of a beam's crossing point `c` along the unit in-plane `direction` [m]
    Plane {
        /// start point of the crack [m]
        start: DVec3,
        /// plane normal (unit)
        normal: DVec3,
        /// direction of propagation, in the plane (unit)
        direction: DVec3,
    },
    /// the meridian plane of a sphere: through `center`, containing the unit loading `axis`,
    /// with unit `normal` (⊥ axis). The crack starts at the pole `center + r·axis`; the front
    /// coordinate is the arc length `r_m θ` from the pole, θ the polar angle, signed by the side
    /// (`+` towards `axis × normal`) [m]
    Meridian {
        /// sphere centre [m]
        center: DVec3,
        /// loading axis (unit), pointing to the starting pole
        axis: DVec3,
        /// meridian plane normal (unit, ⊥ axis)
        normal: DVec3,
        /// mid-surface radius r_m [m]
        radius: f64,
    },
}

impl CrackPath {
    /// Unit normal of the path surface at the point `x` [m].
    pub fn normal(&self) -> DVec3 {
        match *self {
            CrackPath::Plane { normal, .. } | CrackPath::Meridian { normal, .. } => normal,
        }
    }

    /// A point of the path surface [m].
    fn point(&self) -> DVec3 {
        match *self {
            CrackPath::Plane { start, .. } => start,
            CrackPath::Meridian { center, .. } => center,
        }
    }

    /// Signed distance of `x` from the path surface [m].
    pub fn side(&self, x: DVec3) -> f64 {
        (x - self.point()).dot(self.normal())
    }

    /// Signed front coordinate of a point of the surface [m] (see the variants).
    pub fn coordinate(&self, c: DVec3) -> f64 {
        match *self {
            CrackPath::Plane { start, direction, .. } => (c - start).dot(direction),
            CrackPath::Meridian {
                center,
                axis,
                normal,
                radius,
            } => {
                let d = c - center;
                let along = d.dot(axis);
                let across = d.dot(axis.cross(normal));
                radius * across.atan2(along)
            }
        }
    }

    /// The crossing point of the segment `a`–`b` with the surface, if it crosses [m].
    pub fn crossing(&self, a: DVec3, b: DVec3) -> Option<DVec3> {
        let (sa, sb) = (self.side(a), self.side(b));
        if (sa < 0.0) == (sb < 0.0) {
            return None;
        }
        let t = sa / (sa - sb);
        Some(a + t * (b - a))
    }
}

/// How many fronts run from the start point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Fronts {
    /// one front, towards positive coordinates
    One,
    /// two fronts, both ways
    Both,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meridian_coordinate_is_the_arc_length_from_the_pole() {
        let p = CrackPath::Meridian {
            center: DVec3::ZERO,
            axis: DVec3::Z,
            normal: DVec3::X,
            radius: 2.0,
        };
        // axis × normal = z × x = y: the meridian runs from +z towards +y.
        let quarter = p.coordinate(DVec3::new(0.0, 3.0, 0.0));
        assert!((quarter - std::f64::consts::PI).abs() < 1e-15, "{quarter}");
        let back = p.coordinate(DVec3::new(0.0, -1.0, 1.0));
        assert!((back + 2.0 * std::f64::consts::FRAC_PI_4).abs() < 1e-15);
        assert_eq!(p.side(DVec3::new(0.5, 9.0, 9.0)), 0.5);
    }
}
