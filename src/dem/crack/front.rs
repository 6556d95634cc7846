//! The crack's fronts (physics.md §7): the path beams that cross the path surface, ordered by
//! their front coordinate, where the fronts are, how fast they run, and what the crack has
//! grown (its area, its history). The release of the beams the fronts pass, and its booking,
//! is [`super::release`]'s.

use super::law::release_factor;
use super::path::{CrackPath, Fronts};
use crate::dem::beams::BeamSet;
use glam::DVec3;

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

    /// What a snapshot keeps of the crack in `beams`: its length [m] and its path beams'
    /// release factors.
    pub fn saved(&self, beams: &BeamSet) -> (f64, Vec<f64>) {
        (
            self.length,
            self.beams.iter().map(|&b| beams.factor[b as usize]).collect(),
        )
    }

    /// Goes back to a state [`saved`](Self::saved) at `time` [s]: the length, the path
    /// beams' factors in `beams`, the history up to then.
    pub fn restore(&mut self, (length, factors): (f64, Vec<f64>), beams: &mut BeamSet, time: f64) {
        self.length = length;
        for (&b, f) in self.beams.iter().zip(factors) {
            beams.factor[b as usize] = f;
        }
        self.history.retain(|h| h.0 <= time);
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
