//! Neighbour search on a uniform cell grid: all pairs whose centre distance is at most
//! `(R_i + R_j)(1 + gap)`, in a deterministic order, with coincident centres reported.

use glam::DVec3;
use std::collections::HashMap;

/// Input that cannot make a lattice.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NeighbourError {
    /// two centres closer than 1e-9 of their radii
    #[error("elements {0} and {1} coincide (centres {2:.3e} m apart): remove the duplicate")]
    Coincident(usize, usize, f64),
    /// more pairs touch than the memory holds beams for (counted until then, and the total
    /// that rate gives)
    #[error(
        "the radii make far more pairs touch than a lattice has ({found} beams among the first {of} elements, about {estimate:.2e} in all): {limit}"
    )]
    TooMany {
        /// beams found when the search stopped
        found: usize,
        /// elements searched by then
        of: usize,
        /// the total the count so far points to
        estimate: f64,
        /// the memory limit they would pass
        limit: String,
    },
}

/// Pairs `(i, j)`, `i < j`, sorted, with `|x_i − x_j| ≤ (R_i + R_j)(1 + gap)`.
pub fn neighbour_pairs(centres: &[DVec3], radii: &[f64], gap: f64) -> Result<Vec<(usize, usize)>, NeighbourError> {
    if centres.is_empty() {
        return Ok(Vec::new());
    }
    let rmax = radii.iter().cloned().fold(0.0f64, f64::max);
    let cell = (2.0 * rmax * (1.0 + gap)).max(f64::MIN_POSITIVE);
    let key = |x: DVec3| -> [i64; 3] {
        [
            (x.x / cell).floor() as i64,
            (x.y / cell).floor() as i64,
            (x.z / cell).floor() as i64,
        ]
    };
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    for (k, x) in centres.iter().enumerate() {
        grid.entry(key(*x)).or_default().push(k);
    }
    // The beams the memory can hold: the search stops past them, before it allocates more.
    let most = crate::memory::limit().map_or(usize::MAX, |(l, _)| (l / crate::memory::BYTES_PER_BEAM) as usize);
    let n = centres.len() as f64;
    let mut pairs = Vec::new();
    for (i, xi) in centres.iter().enumerate() {
        if pairs.len() > most {
            // Pairs (i', j > i') over i' < i: i n − i²/2 of n²/2 if every pair touched.
            let searched = (i as f64 * n - 0.5 * (i * i) as f64).max(1.0);
            let estimate = pairs.len() as f64 * 0.5 * n * n / searched;
            let limit = crate::memory::check(
                &format!("about {estimate:.2e} beams"),
                estimate * crate::memory::BYTES_PER_BEAM,
            )
            .map_or_else(|e| e.to_string(), |()| "more than the memory holds".into());
            return Err(NeighbourError::TooMany {
                found: pairs.len(),
                of: i,
                estimate,
                limit,
            });
        }
        let c = key(*xi);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let Some(list) = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) else {
                        continue;
                    };
                    for &j in list {
                        if j <= i {
                            continue;
                        }
                        let d = (centres[j] - *xi).length();
                        let reach = radii[i] + radii[j];
                        if d < 1e-9 * reach {
                            return Err(NeighbourError::Coincident(i, j, d));
                        }
                        if d <= reach * (1.0 + gap) {
                            pairs.push((i, j));
                        }
                    }
                }
            }
        }
    }
    pairs.sort_unstable();
    Ok(pairs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::lattice::{LatticeKind, jittered_cubic, regular_lattice};

    fn brute(centres: &[DVec3], radii: &[f64], gap: f64) -> Vec<(usize, usize)> {
        let mut v = Vec::new();
        for i in 0..centres.len() {
            for j in i + 1..centres.len() {
                if (centres[j] - centres[i]).length() <= (radii[i] + radii[j]) * (1.0 + gap) {
                    v.push((i, j));
                }
            }
        }
        v
    }

    #[test]
    fn matches_brute_force() {
        let a = jittered_cubic(300, 1e-3, 0.2, 0.2, 3);
        assert_eq!(
            neighbour_pairs(&a.centres, &a.radii, 0.1).unwrap(),
            brute(&a.centres, &a.radii, 0.1)
        );
    }

    #[test]
    fn simple_cubic_has_six_neighbours_inside() {
        let a = regular_lattice(LatticeKind::SimpleCubic, DVec3::ZERO, DVec3::splat(5e-3), 1e-3);
        let pairs = neighbour_pairs(&a.centres, &a.radii, 0.05).unwrap();
        // 3 · n²(n − 1) bonds for n = 5
        assert_eq!(pairs.len(), 3 * 25 * 4);
    }

    #[test]
    fn coincident_centres_are_an_error() {
        let c = [DVec3::ZERO, DVec3::X, DVec3::ZERO];
        let err = neighbour_pairs(&c, &[0.5; 3], 0.05).unwrap_err();
        assert_eq!(err, NeighbourError::Coincident(0, 2, 0.0));
    }
}
