//! The imposed crack (physics.md §7): the path beams that cross a surface, their front
//! coordinates, the crack fronts running at a set speed, and the gradual release law
//! `λ = (1 − ξ)^p` over a release length Δ around each beam's crossing.
//!
//! The release removes energy `dD = −Σ U_b dλ_b`; `World` applies it between the drift and
//! the force computation of each step (see `World::advance_crack`), so that the ledger
//! `T + U + D + D_damping − W_ext` stays balanced whatever the speed does.

use super::beams::BeamSet;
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

/// The release factor of a beam whose crossing is at front coordinate `s` [m] when the front
/// is at `a` [m]: `ξ = clamp((a − s + Δ/2)/Δ, 0, 1)`, `λ = (1 − ξ)^p`; with `Δ = 0` the beam is
/// released abruptly as the front passes it (`λ = 1` for `a < s`, 0 otherwise).
pub fn release_factor(s: f64, a: f64, delta: f64, p: f64) -> f64 {
    if delta <= 0.0 {
        return if a < s { 1.0 } else { 0.0 };
    }
    let xi = ((a - s + 0.5 * delta) / delta).clamp(0.0, 1.0);
    (1.0 - xi).powf(p)
}

/// A crack in a lattice: its path beams and fronts.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Crack {
    /// the path surface
    pub path: CrackPath,
    /// one or two fronts
    pub fronts: Fronts,
    /// path beams (indices into the beam set), by increasing front coordinate
    pub beams: Vec<u32>,
    /// front coordinate of each path beam: distance from the start along the path [m]
    /// (unsigned with two fronts)
    pub coordinate: Vec<f64>,
    /// initial crack length a_0 per front [m]
    pub initial_length: f64,
    /// current crack length a per front [m]
    pub length: f64,
    /// front speed [m/s]
    pub speed: f64,
    /// release length Δ [m] (0: abrupt)
    pub release_length: f64,
    /// release exponent p [-]
    pub exponent: f64,
    /// wall thickness e: crack area `A = e · fronts · (a − a_0)` [m]
    pub thickness: f64,
    /// whether released path beams keep a frictionless contact between their elements while
    /// they are pressed together (`dem::face_contact`); applied to the beams by `World::set_crack`
    pub face_contact: bool,
    /// whether the fronts move (false before the crack stage starts)
    pub running: bool,
    /// per step while running: (time [s], crack length a [m], crack energy D [J])
    pub history: Vec<(f64, f64, f64)>,
}

impl Crack {
    /// Finds the path beams of `beams` (positions `x` [m]) that cross the path surface ahead
    /// of the start (any side with two fronts).
    pub fn new(
        path: CrackPath,
        fronts: Fronts,
        beams: &BeamSet,
        x: &[DVec3],
        release_length: f64,
        exponent: f64,
        thickness: f64,
    ) -> Self {
        let mut found: Vec<(f64, u32)> = Vec::new();
        for b in 0..beams.len() {
            let (xi, xj) = (x[beams.i[b] as usize], x[beams.j[b] as usize]);
            let Some(c) = path.crossing(xi, xj) else { continue };
            let s = path.coordinate(c);
            match fronts {
                Fronts::One if s >= 0.0 => found.push((s, b as u32)),
                Fronts::One => {}
                Fronts::Both => found.push((s.abs(), b as u32)),
            }
        }
        found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        Self {
            path,
            fronts,
            beams: found.iter().map(|f| f.1).collect(),
            coordinate: found.iter().map(|f| f.0).collect(),
            initial_length: 0.0,
            length: 0.0,
            speed: 0.0,
            release_length,
            exponent,
            thickness,
            face_contact: false,
            running: false,
            history: Vec::new(),
        }
    }

    /// Number of fronts.
    pub fn front_count(&self) -> f64 {
        match self.fronts {
            Fronts::One => 1.0,
            Fronts::Both => 2.0,
        }
    }

    /// Largest front coordinate of the path [m]: beyond it there is nothing left to release.
    pub fn path_length(&self) -> f64 {
        self.coordinate.last().copied().unwrap_or(0.0) + 0.5 * self.release_length
    }

    /// Crack area grown since a_0, `e · fronts · (a − a_0)`, the length capped at the path's end [m²].
    pub fn area(&self, length: f64) -> f64 {
        let end = self.path_length().max(self.initial_length);
        self.thickness * self.front_count() * (length.min(end) - self.initial_length)
    }

    /// The recent energy release rate `ΔD/ΔA` over the last fifth of the crack's history
    /// [J/m²], the live G_ID a viewer shows while the crack runs (None: fewer than 11 steps of
    /// history, or no area grown over them).
    pub fn recent_release_rate(&self) -> Option<f64> {
        let h = &self.history;
        if h.len() <= 10 {
            return None;
        }
        let (p, q) = (h[h.len() - 1 - h.len() / 5], h[h.len() - 1]);
        let da = self.area(q.1) - self.area(p.1);
        (da > 0.0).then(|| (q.2 - p.2) / da)
    }

    /// Path beams fully released (factor 0) in `beams`.
    pub fn released(&self, beams: &BeamSet) -> usize {
        self.beams.iter().filter(|&&b| beams.factor[b as usize] == 0.0).count()
    }

    /// The release factor of path beam `n` (position in `beams`) at crack length `a` [m].
    pub fn factor(&self, n: usize, a: f64) -> f64 {
        release_factor(self.coordinate[n], a, self.release_length, self.exponent)
    }

    /// The path beams whose factor may differ between crack lengths `a0 ≤ a1` [m]: a range of
    /// positions in `beams`.
    pub fn affected(&self, a0: f64, a1: f64) -> std::ops::Range<usize> {
        let lo = a0 - 0.5 * self.release_length;
        let hi = a1 + 0.5 * self.release_length;
        let start = self.coordinate.partition_point(|&s| s < lo);
        let end = self.coordinate.partition_point(|&s| s <= hi);
        start..end.max(start)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::{BeamMaterial, ElementSet};

    #[test]
    fn release_law_by_hand() {
        // Δ = 2, s = 5: release from a = 4 to a = 6; half way at a = 5.
        assert_eq!(release_factor(5.0, 3.9, 2.0, 1.0), 1.0);
        assert_eq!(release_factor(5.0, 5.0, 2.0, 1.0), 0.5);
        assert!((release_factor(5.0, 5.5, 2.0, 1.0) - 0.25).abs() < 1e-15);
        assert!((release_factor(5.0, 5.5, 2.0, 0.5) - 0.5).abs() < 1e-15);
        assert_eq!(release_factor(5.0, 6.1, 2.0, 1.0), 0.0);
        // Abrupt.
        assert_eq!(release_factor(5.0, 4.999, 0.0, 1.0), 1.0);
        assert_eq!(release_factor(5.0, 5.0, 0.0, 1.0), 0.0);
    }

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

    #[test]
    fn path_beams_are_those_crossing_ahead_of_the_start() {
        // A row of elements along x at y = ±0.5, joined across y = 0 and along the rows.
        let mut e = ElementSet::default();
        for k in 0..5 {
            e.push(DVec3::new(k as f64, -0.5, 0.0), 0.5, 1.0);
            e.push(DVec3::new(k as f64, 0.5, 0.0), 0.5, 1.0);
        }
        let m = BeamMaterial {
            young: 1.0,
            poisson: 0.3,
            radius_ratio: 0.5,
        };
        let mut pairs = vec![];
        for k in 0..5 {
            pairs.push((2 * k, 2 * k + 1));
            if k < 4 {
                pairs.push((2 * k, 2 * k + 2));
            }
        }
        let b = BeamSet::from_pairs(&e, &pairs, &m);
        let path = CrackPath::Plane {
            start: DVec3::new(1.5, 0.0, 0.0),
            normal: DVec3::Y,
            direction: DVec3::X,
        };
        let c = Crack::new(path, Fronts::One, &b, &e.position, 1.0, 1.0, 0.1);
        assert_eq!(c.coordinate, vec![0.5, 1.5, 2.5]);
        assert_eq!(c.beams.len(), 3);
        let both = Crack::new(path, Fronts::Both, &b, &e.position, 1.0, 1.0, 0.1);
        assert_eq!(both.coordinate, vec![0.5, 0.5, 1.5, 1.5, 2.5]);
        // Front at 1.0 with Δ = 1: beams with 0.5 ≤ s ≤ 1.5 may change moving to 1.2.
        assert_eq!(both.affected(1.0, 1.2), 0..4);
        assert!((both.area(1.2) - 0.1 * 2.0 * 1.2).abs() < 1e-15);
        // The area stops growing past the end of the path (2.5 + Δ/2).
        assert!((c.area(10.0) - 0.1 * 3.0).abs() < 1e-15);
    }

    #[test]
    fn recent_release_rate_is_the_energy_over_the_area_of_the_last_fifth() {
        let mut e = ElementSet::default();
        e.push(DVec3::new(0.0, -0.5, 0.0), 0.5, 1.0);
        e.push(DVec3::new(0.0, 0.5, 0.0), 0.5, 1.0);
        let m = BeamMaterial {
            young: 1.0,
            poisson: 0.3,
            radius_ratio: 0.5,
        };
        let b = BeamSet::from_pairs(&e, &[(0, 1)], &m);
        let path = CrackPath::Plane {
            start: DVec3::new(-1.0, 0.0, 0.0),
            normal: DVec3::Y,
            direction: DVec3::X,
        };
        // One front, e = 0.1, a_0 = 0; path end 1 + 0.5 = 1.5 beyond the length reached.
        let mut c = Crack::new(path, Fronts::One, &b, &e.position, 1.0, 1.0, 0.1);
        assert_eq!(c.recent_release_rate(), None);
        // 20 steps: a = 0.05 k, D = 3 a² (so G = dD/dA = 6a / 0.1 = 60 a).
        for k in 0..20 {
            let a = 0.05 * k as f64;
            c.history.push((k as f64, a, 3.0 * a * a));
        }
        // The last fifth: from entry 15 (a = 0.75) to 19 (a = 0.95): ΔD = 3 (0.95² − 0.75²) =
        // 1.02, ΔA = 0.1 × 0.2 = 0.02, G = 51 J/m².
        let g = c.recent_release_rate().unwrap();
        assert!((g - 51.0).abs() < 1e-9, "{g}");
    }
}
