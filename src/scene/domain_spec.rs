//! The packed domains of the scene schema: the domain a packing fills, a shell's wall, the
//! element size, the mirror plane of a mirrored packing and the band of a graded one
//! (re-exported by `schema`). SI units.

use crate::geometry::{Domain, shell_thickness};
use serde::{Deserialize, Serialize};

/// A mirror plane of a packing: `mirror: Some((normal: (1.0, 0.0, 0.0)))`, through the origin
/// unless `point` says; the packed side is the one the normal points to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MirrorSpec {
    /// plane normal (any length but zero)
    pub normal: [f64; 3],
    /// a point of the plane [m]
    #[serde(default)]
    pub point: [f64; 3],
}

impl MirrorSpec {
    /// The plane, its normal made unit (validated non-zero).
    pub fn mirror(&self) -> crate::geometry::Mirror {
        crate::geometry::Mirror {
            point: glam::DVec3::from_array(self.point),
            normal: glam::DVec3::from_array(self.normal).normalize(),
        }
    }
}

/// Element size of a packing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ElementSize {
    /// mean radius R̄ [m]
    MeanRadius(f64),
    /// elements through the thickness (shells, plates; the smallest dimension otherwise):
    /// R̄ = thickness / (2 n) [-]
    ThroughThickness(f64),
}

impl ElementSize {
    /// The mean radius in a domain whose thinnest dimension is `thickness` [m].
    pub fn mean_radius(&self, thickness: f64) -> f64 {
        match self {
            ElementSize::MeanRadius(r) => *r,
            ElementSize::ThroughThickness(n) => thickness / (2.0 * n),
        }
    }
}

/// A graded packing's fine part (`geometry::grading`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum GradingSpec {
    /// finer elements within `half_width` of a plane: `grading: Some(Band(normal: (1.0, 0.0,
    /// 0.0), half_width: 3e-3, transition: 1e-3, element: ThroughThickness(4.0)))`
    Band {
        /// the plane's normal (any length but zero)
        normal: [f64; 3],
        /// a point of the plane [m]
        #[serde(default)]
        point: [f64; 3],
        /// the fine size holds within this distance of the plane [m]
        half_width: f64,
        /// over this distance beyond it the size goes linearly to the coarse one [m]
        #[serde(default)]
        transition: f64,
        /// the band's element size
        element: ElementSize,
    },
}

impl GradingSpec {
    /// The band in a domain whose thinnest dimension is `thickness` [m] (normal validated
    /// non-zero).
    pub fn band(&self, thickness: f64) -> crate::geometry::Band {
        let GradingSpec::Band {
            normal,
            point,
            half_width,
            transition,
            element,
        } = self;
        crate::geometry::Band {
            point: glam::DVec3::from_array(*point),
            normal: glam::DVec3::from_array(*normal).normalize(),
            half_width: *half_width,
            transition: *transition,
            radius: element.mean_radius(thickness),
        }
    }
}

/// A domain to fill with a random packing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum DomainSpec {
    /// box `[origin, origin + size]` [m]
    Box {
        /// edge lengths [m]
        size: [f64; 3],
        /// lower corner [m]
        #[serde(default)]
        origin: [f64; 3],
    },
    /// round bar: cylinder of axis z, `0 ≤ z ≤ length` [m]
    Cylinder {
        /// radius [m]
        radius: f64,
        /// length [m]
        length: f64,
    },
    /// circular plate of axis z, `0 ≤ z ≤ thickness`, centred on the z axis [m]
    Disc {
        /// radius [m]
        radius: f64,
        /// thickness [m]
        thickness: f64,
    },
    /// rectangular plate `[0, size.0] × [0, size.1] × [0, thickness]` [m]
    Plate {
        /// in-plane edge lengths [m]
        size: [f64; 2],
        /// thickness [m]
        thickness: f64,
    },
    /// hollow sphere centred at the origin
    HollowSphere {
        /// outer radius r_ext [m]
        outer_radius: f64,
        /// the shell wall
        shell: Shell,
    },
}

impl DomainSpec {
    /// The domain this spec describes [m].
    pub fn domain(&self) -> Domain {
        let v3 = glam::DVec3::from_array;
        match self {
            DomainSpec::Box { size, origin } => Domain::Box {
                lo: v3(*origin),
                hi: v3(*origin) + v3(*size),
            },
            DomainSpec::Cylinder { radius, length } => Domain::Cylinder {
                radius: *radius,
                length: *length,
            },
            DomainSpec::Disc { radius, thickness } => Domain::Cylinder {
                radius: *radius,
                length: *thickness,
            },
            DomainSpec::Plate { size, thickness } => Domain::Box {
                lo: glam::DVec3::ZERO,
                hi: glam::DVec3::new(size[0], size[1], *thickness),
            },
            DomainSpec::HollowSphere { outer_radius, shell } => {
                let e = match shell {
                    Shell::Thickness(e) => *e,
                    Shell::Ratio(rt) => shell_thickness(*outer_radius, *rt),
                };
                Domain::HollowSphere {
                    inner: outer_radius - e,
                    outer: *outer_radius,
                }
            }
        }
    }
}

/// A shell wall given by its thickness or by its thickness ratio.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Shell {
    /// wall thickness e [m]
    Thickness(f64),
    /// thickness ratio Rt = e / r_m [-], r_m = (r_in + r_ext)/2
    Ratio(f64),
}
