//! Beam rules (Delaunay edges between near neighbours, or plain neighbour distance) and the
//! statistics reported for every built lattice.

use super::delaunay::delaunay;
use super::domain::Domain;
use super::neighbours::{NeighbourError, neighbour_pairs};
use glam::DVec3;
use serde::Serialize;

/// Which pairs of elements get a beam.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BeamRule {
    /// edges of the Delaunay tetrahedralisation of the centres with `|x_i − x_j| ≤ (R_i + R_j)(1 + gap)`
    Delaunay {
        /// gap [-]
        gap: f64,
    },
    /// every pair with `|x_i − x_j| ≤ (R_i + R_j)(1 + gap)`
    Neighbour {
        /// gap [-]
        gap: f64,
    },
}

/// Beam pairs by `rule`, without pairs whose segment leaves `domain` (the cavity of a sphere).
pub fn beam_pairs(
    centres: &[DVec3],
    radii: &[f64],
    rule: BeamRule,
    domain: Option<&Domain>,
) -> Result<Vec<(usize, usize)>, NeighbourError> {
    let pairs = match rule {
        BeamRule::Neighbour { gap } => neighbour_pairs(centres, radii, gap)?,
        BeamRule::Delaunay { gap } => {
            // The neighbour search also catches coincident centres, which Delaunay cannot use.
            neighbour_pairs(centres, radii, 0.0)?;
            delaunay(centres)
                .edges()
                .into_iter()
                .filter(|&(i, j)| (centres[i] - centres[j]).length() <= (radii[i] + radii[j]) * (1.0 + gap))
                .collect()
        }
    };
    Ok(match domain {
        Some(d) => pairs
            .into_iter()
            .filter(|&(i, j)| d.segment_inside(centres[i], centres[j]))
            .collect(),
        None => pairs,
    })
}

/// The largest set of elements that the beams `pairs` join, renumbered: its centres, radii
/// and pairs.
pub fn largest_piece(
    centres: &[DVec3],
    radii: &[f64],
    pairs: &[(usize, usize)],
) -> (Vec<DVec3>, Vec<f64>, Vec<(usize, usize)>) {
    let n = centres.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut k: usize) -> usize {
        while parent[k] != k {
            parent[k] = parent[parent[k]];
            k = parent[k];
        }
        k
    }
    for &(i, j) in pairs {
        let (a, b) = (root(&mut parent, i), root(&mut parent, j));
        if a != b {
            parent[a.max(b)] = a.min(b);
        }
    }
    let roots: Vec<usize> = (0..n).map(|k| root(&mut parent, k)).collect();
    let mut size = vec![0usize; n];
    roots.iter().for_each(|&r| size[r] += 1);
    let Some(big) = (0..n).max_by_key(|&r| (size[r], std::cmp::Reverse(r))) else {
        return (Vec::new(), Vec::new(), Vec::new());
    };
    let mut index = vec![usize::MAX; n];
    let mut kept = 0;
    for k in 0..n {
        if roots[k] == big {
            index[k] = kept;
            kept += 1;
        }
    }
    let keep = |k: usize| roots[k] == big;
    (
        (0..n).filter(|&k| keep(k)).map(|k| centres[k]).collect(),
        (0..n).filter(|&k| keep(k)).map(|k| radii[k]).collect(),
        pairs
            .iter()
            .filter(|&&(i, _)| keep(i))
            .map(|&(i, j)| (index[i], index[j]))
            .collect(),
    )
}

/// Statistics of a lattice.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct LatticeStats {
    /// element count
    pub elements: usize,
    /// beam count
    pub beams: usize,
    /// mean number of beams per element [-]
    pub coordination_mean: f64,
    /// elements with 0, 1, 2, … beams (index = coordination)
    pub coordination_histogram: Vec<usize>,
    /// elements with fewer than 3 beams
    pub elements_below_3_beams: usize,
    /// Σ V_sphere / V_domain [-]
    pub solid_fraction: f64,
    /// mean element radius [m]
    pub mean_radius: f64,
    /// eigenvalues of the fabric tensor `Σ n⊗n / N_beams`, ascending (1/3 each when isotropic)
    pub fabric_eigenvalues: [f64; 3],
    /// largest mutual overlap over the mean radius [-]
    pub max_overlap_over_mean_radius: f64,
}

/// Computes the statistics; `volume` is the domain volume [m³].
pub fn lattice_stats(
    centres: &[DVec3],
    radii: &[f64],
    pairs: &[(usize, usize)],
    volume: f64,
    max_overlap: f64,
) -> LatticeStats {
    let n = centres.len();
    let mut count = vec![0usize; n];
    let mut fabric = [0.0f64; 9];
    for &(i, j) in pairs {
        count[i] += 1;
        count[j] += 1;
        let d = (centres[j] - centres[i]).normalize();
        for r in 0..3 {
            for c in 0..3 {
                fabric[r * 3 + c] += d[r] * d[c];
            }
        }
    }
    let nb = pairs.len().max(1) as f64;
    for f in &mut fabric {
        *f /= nb;
    }
    let (mut eig, _) = crate::math::symmetric_eigen(&mut fabric, 3);
    eig.sort_by(f64::total_cmp);
    let maxc = count.iter().cloned().max().unwrap_or(0);
    let mut hist = vec![0usize; maxc + 1];
    for &c in &count {
        hist[c] += 1;
    }
    let vs: f64 = radii.iter().map(|r| crate::math::sphere_volume(*r)).sum();
    LatticeStats {
        elements: n,
        beams: pairs.len(),
        coordination_mean: if n > 0 {
            2.0 * pairs.len() as f64 / n as f64
        } else {
            0.0
        },
        coordination_histogram: hist,
        elements_below_3_beams: count.iter().filter(|&&c| c < 3).count(),
        solid_fraction: vs / volume,
        mean_radius: radii.iter().sum::<f64>() / n.max(1) as f64,
        fabric_eigenvalues: [eig[0], eig[1], eig[2]],
        max_overlap_over_mean_radius: max_overlap,
    }
}

/// Mean number of elements crossed by `lines` random lines through the thickness: radial
/// rays for a hollow sphere, lines along z (away from the edges) for other domains.
pub fn elements_crossed(domain: &Domain, centres: &[DVec3], radii: &[f64], lines: usize, seed: u64) -> f64 {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (lo, hi) = domain.bounds();
    let mut total = 0usize;
    for _ in 0..lines {
        // A line as a point and a unit direction.
        let (o, dir) = match domain {
            Domain::HollowSphere { .. } => {
                let v = loop {
                    let v = DVec3::new(
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                    );
                    if v.length_squared() > 1e-4 && v.length_squared() <= 1.0 {
                        break v.normalize();
                    }
                };
                (DVec3::ZERO, v)
            }
            _ => {
                // Keep away from the edges by two mean diameters.
                let m = 4.0 * radii.iter().sum::<f64>() / radii.len().max(1) as f64;
                let x = rng.random_range((lo.x + m).min(0.5 * (lo.x + hi.x))..=(hi.x - m).max(0.5 * (lo.x + hi.x)));
                let y = rng.random_range((lo.y + m).min(0.5 * (lo.y + hi.y))..=(hi.y - m).max(0.5 * (lo.y + hi.y)));
                (DVec3::new(x, y, 0.0), DVec3::Z)
            }
        };
        let ray = matches!(domain, Domain::HollowSphere { .. });
        total += centres
            .iter()
            .zip(radii)
            .filter(|(c, r)| {
                let rel = **c - o;
                let along = rel.dot(dir);
                (!ray || along > 0.0) && (rel - along * dir).length() <= **r
            })
            .count();
    }
    total as f64 / lines.max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_largest_piece_is_kept_and_renumbered() {
        // 0–1–2 joined, 3–4 joined, 5 alone: the piece 0, 1, 2 stays.
        let c: Vec<DVec3> = (0..6).map(|k| DVec3::splat(k as f64)).collect();
        let r = vec![1.0; 6];
        let (c2, r2, p2) = largest_piece(&c, &r, &[(3, 4), (1, 2), (0, 1)]);
        assert_eq!(c2, c[..3].to_vec());
        assert_eq!(r2.len(), 3);
        assert_eq!(p2, vec![(1, 2), (0, 1)]);
        // Two pieces of two: the one holding the lower index.
        let (c3, _, p3) = largest_piece(&c[..4], &r[..4], &[(2, 3), (0, 1)]);
        assert_eq!((c3.len(), p3), (2, vec![(0, 1)]));
    }

    #[test]
    fn stats_of_a_simple_cubic_block() {
        let a = crate::geometry::regular_lattice(
            crate::geometry::LatticeKind::SimpleCubic,
            DVec3::ZERO,
            DVec3::splat(3.0),
            1.0,
        );
        let pairs = beam_pairs(&a.centres, &a.radii, BeamRule::Neighbour { gap: 0.05 }, None).unwrap();
        let s = lattice_stats(&a.centres, &a.radii, &pairs, a.domain_volume, 0.0);
        assert_eq!((s.elements, s.beams), (27, 54));
        assert!((s.coordination_mean - 4.0).abs() < 1e-12);
        // corners 3, edges 4, faces 5, centre 6
        assert_eq!(s.coordination_histogram, vec![0, 0, 0, 8, 12, 6, 1]);
        assert_eq!(s.elements_below_3_beams, 0);
        for e in s.fabric_eigenvalues {
            assert!((e - 1.0 / 3.0).abs() < 1e-12);
        }
        assert!((s.solid_fraction - std::f64::consts::PI / 6.0).abs() < 1e-12);
    }

    #[test]
    fn delaunay_rule_keeps_only_near_pairs() {
        let a = crate::geometry::jittered_cubic(500, 1.0, 0.15, 0.1, 5);
        let pairs = beam_pairs(&a.centres, &a.radii, BeamRule::Delaunay { gap: 0.1 }, None).unwrap();
        let all = beam_pairs(&a.centres, &a.radii, BeamRule::Neighbour { gap: 0.1 }, None).unwrap();
        assert!(!pairs.is_empty());
        // Every Delaunay beam passes the distance rule, and is one of the neighbour pairs.
        let set: std::collections::HashSet<_> = all.iter().collect();
        assert!(pairs.iter().all(|p| set.contains(p)));
    }

    #[test]
    fn no_beam_crosses_the_cavity() {
        let d = Domain::HollowSphere { inner: 1.0, outer: 1.2 };
        let c = [
            DVec3::new(1.1, 0.0, 0.0),
            DVec3::new(-1.1, 0.0, 0.0),
            DVec3::new(1.1, 0.1, 0.0),
        ];
        let pairs = beam_pairs(&c, &[1.2, 1.2, 0.06], BeamRule::Neighbour { gap: 0.0 }, Some(&d)).unwrap();
        assert_eq!(pairs, vec![(0, 2)]);
    }
}
