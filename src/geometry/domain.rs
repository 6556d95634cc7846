//! Domains that packings fill: box (also the rectangular plate and the square bar),
//! cylinder (round bar), disc (circular plate) and hollow sphere. Each knows its volume,
//! bounding box, the depth of a point below its surface, and how to push a point back in.

use glam::DVec3;

/// A region of space, in metres.
#[derive(Clone, Debug, PartialEq)]
pub enum Domain {
    /// axis-aligned box `[lo, hi]` [m]
    Box {
        /// lower corner [m]
        lo: DVec3,
        /// upper corner [m]
        hi: DVec3,
    },
    /// circular cylinder of axis z through the origin, `0 ≤ z ≤ length` [m]
    Cylinder {
        /// radius [m]
        radius: f64,
        /// length along z [m]
        length: f64,
    },
    /// shell between two concentric spheres centred at the origin [m]
    HollowSphere {
        /// inner radius [m]
        inner: f64,
        /// outer radius [m]
        outer: f64,
    },
}

impl Domain {
    /// Volume [m³].
    pub fn volume(&self) -> f64 {
        let pi = std::f64::consts::PI;
        match self {
            Domain::Box { lo, hi } => (*hi - *lo).element_product(),
            Domain::Cylinder { radius, length } => pi * radius * radius * length,
            Domain::HollowSphere { inner, outer } => 4.0 / 3.0 * pi * (outer.powi(3) - inner.powi(3)),
        }
    }

    /// Bounding box (lower, upper) [m].
    pub fn bounds(&self) -> (DVec3, DVec3) {
        match self {
            Domain::Box { lo, hi } => (*lo, *hi),
            Domain::Cylinder { radius, length } => {
                (DVec3::new(-radius, -radius, 0.0), DVec3::new(*radius, *radius, *length))
            }
            Domain::HollowSphere { outer, .. } => (DVec3::splat(-outer), DVec3::splat(*outer)),
        }
    }

    /// Thickness of a shell or plate-like domain [m]: the shell wall, or the smallest box or
    /// cylinder dimension.
    pub fn thickness(&self) -> f64 {
        match self {
            Domain::Box { lo, hi } => (*hi - *lo).min_element(),
            Domain::Cylinder { radius, length } => (2.0 * radius).min(*length),
            Domain::HollowSphere { inner, outer } => outer - inner,
        }
    }

    /// Distance from `x` to the boundary, positive inside [m].
    pub fn depth(&self, x: DVec3) -> f64 {
        match self {
            Domain::Box { lo, hi } => (x - *lo).min(*hi - x).min_element(),
            Domain::Cylinder { radius, length } => (radius - x.truncate().length()).min(x.z).min(length - x.z),
            Domain::HollowSphere { inner, outer } => {
                let r = x.length();
                (outer - r).min(r - inner)
            }
        }
    }

    /// The nearest point to `x` whose depth is at least `margin` [m] (margin below half the
    /// thickness).
    pub fn push_inside(&self, x: DVec3, margin: f64) -> DVec3 {
        match self {
            Domain::Box { lo, hi } => x.clamp(*lo + margin, *hi - margin),
            Domain::Cylinder { radius, length } => {
                let r = x.truncate().length();
                let rmax = radius - margin;
                let xy = if r > rmax {
                    x.truncate() * (rmax / r)
                } else {
                    x.truncate()
                };
                xy.extend(x.z.clamp(margin, length - margin))
            }
            Domain::HollowSphere { inner, outer } => {
                let r = x.length();
                let target = r.clamp(inner + margin, outer - margin);
                if r > 0.0 {
                    x * (target / r)
                } else {
                    DVec3::new(target, 0.0, 0.0)
                }
            }
        }
    }

    /// Whether the mirror's plane is a plane of symmetry of the domain (to 1e-9 of its size):
    /// through a hollow sphere's centre; across a box's axis at its middle; across a
    /// cylinder's axis at mid-length, or containing the axis.
    pub fn symmetric_about(&self, m: &super::Mirror) -> bool {
        let (lo, hi) = self.bounds();
        let tol = 1e-9 * (hi - lo).max_element();
        let n = m.normal;
        let axis_aligned = |k: usize| (n[k].abs() - 1.0).abs() <= 1e-12;
        let mid = 0.5 * (lo + hi);
        match self {
            Domain::HollowSphere { .. } => m.side(DVec3::ZERO).abs() <= tol,
            Domain::Box { .. } => (0..3).any(|k| axis_aligned(k) && (m.point[k] - mid[k]).abs() <= tol),
            Domain::Cylinder { length, .. } => {
                let across = axis_aligned(2) && (m.point.z - 0.5 * length).abs() <= tol;
                let along = n.z.abs() <= 1e-12 && m.side(DVec3::ZERO).abs() <= tol;
                across || along
            }
        }
    }

    /// Whether the segment from `a` to `b` stays in the domain (it may not cross the cavity
    /// of a hollow sphere); both ends are assumed inside.
    pub fn segment_inside(&self, a: DVec3, b: DVec3) -> bool {
        match self {
            Domain::HollowSphere { inner, .. } => {
                let d = b - a;
                let t = (-a.dot(d) / d.length_squared()).clamp(0.0, 1.0);
                (a + t * d).length() >= *inner
            }
            // Convex domains contain every segment between two inside points.
            _ => true,
        }
    }
}

/// Shell thickness `e` of a hollow sphere of outer radius `r_ext` and ratio `Rt = e / r_m`,
/// `r_m = r_ext − e/2`: `e = Rt r_ext / (1 + Rt/2)` [m].
pub fn shell_thickness(r_ext: f64, rt: f64) -> f64 {
    rt * r_ext / (1.0 + 0.5 * rt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shell_thickness_by_hand() {
        // Rt = 0.08, r_ext = 14.85 mm: e = 0.08 · 14.85 / 1.04 = 1.1423 mm (physics.md §1);
        // Rt = 0.043: 0.63855 / 1.0215 = 0.62511 mm.
        assert!((shell_thickness(14.85e-3, 0.08) - 1.142_307_7e-3).abs() < 1e-9);
        assert!((shell_thickness(14.85e-3, 0.043) - 0.625_110e-3).abs() < 1e-9);
    }

    #[test]
    fn planes_of_symmetry() {
        use super::super::Mirror;
        let m = |point: DVec3, normal: DVec3| Mirror { point, normal };
        let sphere = Domain::HollowSphere { inner: 1.0, outer: 2.0 };
        assert!(sphere.symmetric_about(&m(DVec3::ZERO, DVec3::new(0.6, 0.8, 0.0))));
        assert!(!sphere.symmetric_about(&m(DVec3::X * 0.1, DVec3::X)));
        let b = Domain::Box {
            lo: DVec3::ZERO,
            hi: DVec3::new(2.0, 4.0, 1.0),
        };
        assert!(b.symmetric_about(&m(DVec3::new(0.0, 2.0, 0.0), -DVec3::Y)));
        assert!(
            !b.symmetric_about(&m(DVec3::new(0.0, 1.0, 0.0), DVec3::Y)),
            "off the middle"
        );
        assert!(
            !b.symmetric_about(&m(DVec3::new(1.0, 2.0, 0.5), DVec3::new(0.6, 0.8, 0.0))),
            "oblique"
        );
        let c = Domain::Cylinder {
            radius: 1.0,
            length: 3.0,
        };
        assert!(c.symmetric_about(&m(DVec3::new(0.0, 0.0, 1.5), DVec3::Z)));
        assert!(c.symmetric_about(&m(DVec3::ZERO, DVec3::new(0.6, 0.8, 0.0))));
        assert!(!c.symmetric_about(&m(DVec3::ZERO, DVec3::Z)));
    }

    #[test]
    fn volumes_and_depths() {
        let s = Domain::HollowSphere { inner: 1.0, outer: 2.0 };
        assert!((s.volume() - 4.0 / 3.0 * std::f64::consts::PI * 7.0).abs() < 1e-12);
        assert_eq!(s.depth(DVec3::new(1.5, 0.0, 0.0)), 0.5);
        assert!(s.depth(DVec3::new(0.5, 0.0, 0.0)) < 0.0);
        assert_eq!(s.push_inside(DVec3::new(0.0, 0.5, 0.0), 0.1), DVec3::new(0.0, 1.1, 0.0));
        assert!(!s.segment_inside(DVec3::new(-1.5, 0.0, 0.0), DVec3::new(1.5, 0.0, 0.0)));
        assert!(s.segment_inside(DVec3::new(1.5, 0.0, 0.0), DVec3::new(1.5, 0.1, 0.0)));
        let c = Domain::Cylinder {
            radius: 1.0,
            length: 3.0,
        };
        assert_eq!(c.depth(DVec3::new(0.0, 0.5, 1.5)), 0.5);
        assert!((c.push_inside(DVec3::new(2.0, 0.0, -1.0), 0.1) - DVec3::new(0.9, 0.0, 0.1)).length() < 1e-15);
        let b = Domain::Box {
            lo: DVec3::ZERO,
            hi: DVec3::new(1.0, 2.0, 0.5),
        };
        assert_eq!(b.thickness(), 0.5);
        assert_eq!(b.volume(), 1.0);
    }
}
