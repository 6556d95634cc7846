//! Dense random packings of spheres filling a domain.
//!
//! Method: random insertion followed by growth and relaxation. The number of spheres is set
//! from the target solid fraction; centres are placed uniformly at random inside the domain
//! with radii drawn uniformly in `R̄(1 ± dispersion)`. The radii are then grown from 80 % to
//! their full size over 100 iterations while, at every iteration, each overlapping pair is pushed apart along its
//! line of centres (a Jacobi step: every sphere moves by half of each of its overlaps, scaled
//! by 0.9) with heavy-ball momentum (0.8 of the previous move), and centres are pushed back
//! to at least `wall_margin · R` below the domain surface. Relaxation goes on at full size
//! until the largest overlap is below the tolerance (1 % of R̄ by default). Why this method: it is simple, parallel and
//! deterministic (the Jacobi step reads only the previous positions), reaches solid fractions
//! of 0.55–0.62 in a few hundred iterations on tens of thousands of spheres, and its walls
//! shape the packing directly (no cutting of a larger packing, which leaves open surfaces).
//! A graded packing (`PackingParams::band`, `geometry::grading`) starts from centres placed
//! with a density ∝ 1/R̄(x)³ and radii drawn about the size field where each lands; the
//! relaxation is the same.

use super::domain::Domain;
use super::grading::Band;
use super::mirror::{Mirror, reflected};
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Momentum of the relaxation moves [-].
const MOMENTUM: f64 = 0.8;

/// How to pack.
#[derive(Clone, Debug, PartialEq)]
pub struct PackingParams {
    /// mean radius R̄ [m]
    pub mean_radius: f64,
    /// radius dispersion: radii uniform in R̄(1 ± d) [-]
    pub dispersion: f64,
    /// random seed
    pub seed: u64,
    /// solid fraction aimed at, Σ V_sphere / V_domain [-]
    pub target_fraction: f64,
    /// centres stay at least this many radii below the surface [-]
    pub wall_margin: f64,
    /// largest overlap accepted, in units of R̄ [-]
    pub tolerance: f64,
    /// iteration limit
    pub max_iterations: usize,
    /// pack one side of this plane and reflect it (the domain must be symmetric about it)
    pub mirror: Option<Mirror>,
    /// a band of finer elements (`mean_radius` is then the coarse one outside it)
    pub band: Option<Band>,
}

impl PackingParams {
    /// Defaults for a mean radius [m]: ±20 % dispersion, φ = 0.60, margin 0.5 R, tolerance 1 %.
    pub fn new(mean_radius: f64) -> Self {
        Self {
            mean_radius,
            dispersion: 0.2,
            seed: 1,
            target_fraction: 0.60,
            wall_margin: 0.5,
            tolerance: 0.01,
            max_iterations: 3000,
            mirror: None,
            band: None,
        }
    }

    /// The mean radius aimed at at `x` [m]: the band's size field, or `mean_radius`.
    pub fn mean_radius_at(&self, x: DVec3) -> f64 {
        self.band
            .map_or(self.mean_radius, |b| b.mean_radius(x, self.mean_radius))
    }

    /// The smallest mean radius of the size field [m]: the overlap tolerance's unit.
    pub fn smallest_radius(&self) -> f64 {
        self.band.map_or(self.mean_radius, |b| b.radius.min(self.mean_radius))
    }
}

/// A packing and how it was reached.
#[derive(Clone, Debug, Default)]
pub struct Packing {
    /// centres [m]
    pub centres: Vec<DVec3>,
    /// radii [m]
    pub radii: Vec<f64>,
    /// iterations used
    pub iterations: usize,
    /// largest remaining overlap over R̄ [-]
    pub max_overlap: f64,
    /// with a mirror: the element that is each element's image (empty without one)
    pub image: Vec<usize>,
}

/// Expected sphere volume for radii uniform in R̄(1 ± d): `4/3 π R̄³ (1 + d²)` [m³].
pub fn mean_sphere_volume(mean_radius: f64, dispersion: f64) -> f64 {
    crate::math::sphere_volume(mean_radius) * (1.0 + dispersion * dispersion)
}

/// A uniform grid of cells of edge `cell` over a box, listing the spheres in each cell.
struct Grid {
    lo: DVec3,
    cell: f64,
    dims: [usize; 3],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Grid {
    fn new(lo: DVec3, hi: DVec3, cell: f64, pts: &[DVec3]) -> Self {
        let dims = [0, 1, 2].map(|k| (((hi[k] - lo[k]) / cell).ceil() as usize).max(1));
        let mut g = Grid {
            lo,
            cell,
            dims,
            start: vec![0; dims[0] * dims[1] * dims[2] + 1],
            items: vec![0; pts.len()],
        };
        let keys: Vec<usize> = pts.iter().map(|p| g.key(*p)).collect();
        for &k in &keys {
            g.start[k + 1] += 1;
        }
        for c in 0..g.start.len() - 1 {
            g.start[c + 1] += g.start[c];
        }
        let mut fill = g.start.clone();
        for (i, &k) in keys.iter().enumerate() {
            g.items[fill[k] as usize] = i as u32;
            fill[k] += 1;
        }
        g
    }

    fn coord(&self, p: DVec3) -> [usize; 3] {
        [0, 1, 2].map(|k| (((p[k] - self.lo[k]) / self.cell).floor().max(0.0) as usize).min(self.dims[k] - 1))
    }

    fn key(&self, p: DVec3) -> usize {
        let c = self.coord(p);
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Calls `f` with every sphere in the 27 cells around `p`.
    fn around(&self, p: DVec3, mut f: impl FnMut(usize)) {
        let c = self.coord(p);
        for z in c[2].saturating_sub(1)..=(c[2] + 1).min(self.dims[2] - 1) {
            for y in c[1].saturating_sub(1)..=(c[1] + 1).min(self.dims[1] - 1) {
                let row = (z * self.dims[1] + y) * self.dims[0];
                let (x0, x1) = (c[0].saturating_sub(1), (c[0] + 1).min(self.dims[0] - 1));
                for k in self.start[row + x0]..self.start[row + x1 + 1] {
                    f(self.items[k as usize] as usize);
                }
            }
        }
    }
}

/// Packs `domain`; `progress` receives the fraction of the work done (0–1).
pub fn pack(domain: &Domain, p: &PackingParams, progress: &dyn Fn(f64)) -> Packing {
    let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
    let (mut x, radii) = if p.band.is_some() {
        graded_start(domain, p, &mut rng)
    } else {
        uniform_start(domain, p, &mut rng)
    };
    let n = x.len();
    // On the mirror's side, at least a radius from it (else the element overlaps its image).
    let off = |x: DVec3, margin: f64| p.mirror.map_or(x, |m| m.keep_off(x, margin));
    let (lo, hi) = domain.bounds();
    let rmax = radii.iter().cloned().fold(0.0, f64::max);
    let tol = p.tolerance * p.smallest_radius();
    let grow_iters = 100usize;
    // Verlet neighbour lists: candidates within 2 R_max + skin, rebuilt once some sphere has
    // moved by half the skin.
    let skin = 0.3 * rmax;
    let mut list = NeighbourList::build(&x, lo - rmax, hi + rmax, 2.0 * rmax + skin);
    let mut moved = vec![0.0f64; n];
    // Heavy-ball momentum: each move adds `MOMENTUM` times the previous one, which cuts the
    // iterations to the 1 % tolerance about fourfold (642 → 174 on the Rt = 0.08 sphere).
    let beta = MOMENTUM;
    let mut inertia = vec![DVec3::ZERO; n];
    let mut it = 0;
    let mut max_overlap = f64::INFINITY;
    while it < p.max_iterations {
        let s = (0.8 + 0.2 * it as f64 / grow_iters as f64).min(1.0);
        if moved.iter().cloned().fold(0.0, f64::max) > 0.5 * skin {
            list = NeighbourList::build(&x, lo - rmax, hi + rmax, 2.0 * rmax + skin);
            moved.iter_mut().for_each(|m| *m = 0.0);
        }
        let (moves, worst): (Vec<DVec3>, Vec<f64>) = (0..n)
            .into_par_iter()
            .with_min_len(1024)
            .map(|i| {
                let (xi, ri) = (x[i], s * radii[i]);
                let mut push = DVec3::ZERO;
                let mut worst = 0.0f64;
                for &j in list.of(i) {
                    let j = j as usize;
                    let d = xi - x[j];
                    let dist = d.length();
                    let overlap = ri + s * radii[j] - dist;
                    if overlap > 0.0 {
                        worst = worst.max(overlap);
                        let dir = if dist > 0.0 {
                            d / dist
                        } else {
                            DVec3::new(if i < j { 1.0 } else { -1.0 }, 0.0, 0.0)
                        };
                        push += 0.45 * overlap * dir;
                    }
                }
                (push, worst)
            })
            .unzip();
        max_overlap = worst.iter().cloned().fold(0.0, f64::max);
        if s >= 1.0 && max_overlap < tol {
            break;
        }
        it += 1;
        x.par_iter_mut()
            .with_min_len(1024)
            .zip(moved.par_iter_mut())
            .zip(inertia.par_iter_mut())
            .zip(&moves)
            .zip(&radii)
            .for_each(|((((xi, mv), vel), m), r)| {
                let new = off(domain.push_inside(*xi + *m + beta * *vel, p.wall_margin * r * s), r * s);
                *vel = new - *xi;
                *mv += vel.length();
                *xi = new;
            });
        if it % 20 == 0 {
            progress((it as f64 / (3 * grow_iters) as f64).min(0.99));
        }
    }
    progress(1.0);
    let (x, radii) = match &p.mirror {
        Some(m) => reflected(&x, &radii, m),
        None => (x, radii),
    };
    // Number the spheres along a Morton curve: neighbours in space become neighbours in
    // memory, which the solver's gathers reward (25 % more beam-steps per second on the Rt = 0.08 sphere).
    let size = (hi - lo).max_element();
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by_key(|&k| super::delaunay::morton(x[k], lo, size));
    let mut image = Vec::new();
    if p.mirror.is_some() {
        // Element k < n has image k + n before the numbering.
        let mut at = vec![0usize; x.len()];
        for (new, &old) in order.iter().enumerate() {
            at[old] = new;
        }
        image = order.iter().map(|&old| at[(old + n) % (2 * n)]).collect();
    }
    Packing {
        centres: order.iter().map(|&k| x[k]).collect(),
        radii: order.iter().map(|&k| radii[k]).collect(),
        iterations: it,
        max_overlap: max_overlap / p.smallest_radius(),
        image,
    }
}

/// True when a sphere at `c` of radius `r` [m] is clear of the mirror's plane (no mirror: always).
fn clear_of_mirror(p: &PackingParams, c: DVec3, r: f64) -> bool {
    p.mirror.is_none_or(|m| m.side(c) >= r)
}

/// A uniformly random point of the box `[lo, hi]` [m].
fn random_point(rng: &mut ChaCha8Rng, lo: DVec3, hi: DVec3) -> DVec3 {
    DVec3::new(
        rng.random_range(lo.x..hi.x),
        rng.random_range(lo.y..hi.y),
        rng.random_range(lo.z..hi.z),
    )
}

/// The starting spheres of a uniform packing: as many as the solid fraction asks for, radii
/// uniform in R̄(1 ± d), centres uniform in the domain at least `wall_margin · r` deep.
fn uniform_start(domain: &Domain, p: &PackingParams, rng: &mut ChaCha8Rng) -> (Vec<DVec3>, Vec<f64>) {
    let n = expected_count(domain, p).round().max(1.0) as usize;
    let radii: Vec<f64> = (0..n)
        .map(|_| p.mean_radius * (1.0 + p.dispersion * rng.random_range(-1.0..1.0)))
        .collect();
    let (lo, hi) = domain.bounds();
    let mut x: Vec<DVec3> = Vec::with_capacity(n);
    while x.len() < n {
        let c = random_point(rng, lo, hi);
        let r = radii[x.len()];
        if domain.depth(c) >= p.wall_margin * r && clear_of_mirror(p, c, r) {
            x.push(c);
        }
    }
    (x, radii)
}

/// Points sampled to integrate the number density of a graded packing.
const DENSITY_SAMPLES: usize = 200_000;

/// True when `x` lies in the part of the domain that is packed (a mirror's side of it).
fn packed(domain: &Domain, p: &PackingParams, x: DVec3) -> bool {
    domain.depth(x) >= 0.0 && p.mirror.is_none_or(|m| m.side(x) >= 0.0)
}

/// The number of spheres a packing makes: `φ ∫ dV / V̄(R̄(x))` over the packed part of the
/// domain (by [`DENSITY_SAMPLES`] points, seeded by the packing's seed, for a graded one).
pub fn expected_count(domain: &Domain, p: &PackingParams) -> f64 {
    let share = if p.mirror.is_some() { 0.5 } else { 1.0 };
    if p.band.is_none() {
        return p.target_fraction * share * domain.volume() / mean_sphere_volume(p.mean_radius, p.dispersion);
    }
    let (lo, hi) = domain.bounds();
    let mut sampler = ChaCha8Rng::seed_from_u64(p.seed ^ 0x9e37_79b9_7f4a_7c15);
    let (mut inside, mut per_volume) = (0usize, 0.0f64);
    for _ in 0..DENSITY_SAMPLES {
        let c = random_point(&mut sampler, lo, hi);
        if packed(domain, p, c) {
            inside += 1;
            per_volume += 1.0 / mean_sphere_volume(p.mean_radius_at(c), p.dispersion);
        }
    }
    p.target_fraction * share * domain.volume() * per_volume / inside.max(1) as f64
}

/// The starting spheres of a graded packing: as many as `φ ∫ dV / V̄(R̄(x))` over the packed
/// part of the domain (by sampling), centres placed with a density ∝ 1/R̄(x)³ (uniform points
/// kept with probability (R̄_min/R̄(x))³), each radius uniform in R̄(x)(1 ± d) where it lands.
fn graded_start(domain: &Domain, p: &PackingParams, rng: &mut ChaCha8Rng) -> (Vec<DVec3>, Vec<f64>) {
    let (lo, hi) = domain.bounds();
    let n = expected_count(domain, p).round().max(1.0) as usize;
    let smallest = p.smallest_radius();
    let (mut x, mut radii) = (Vec::with_capacity(n), Vec::with_capacity(n));
    while x.len() < n {
        let c = random_point(rng, lo, hi);
        let mean = p.mean_radius_at(c);
        let keep = (smallest / mean).powi(3);
        let r = mean * (1.0 + p.dispersion * rng.random_range(-1.0..1.0));
        // Kept where the domain is, then pushed in from its surface and the mirror's plane (as
        // the relaxation does): refused there, coarse elements would lose more of their places
        // to the margins than fine ones, and the coarse part would be packed thinner.
        if rng.random_range(0.0..1.0) < keep && packed(domain, p, c) {
            let c = domain.push_inside(c, p.wall_margin * r);
            x.push(p.mirror.map_or(c, |m| m.keep_off(c, r)));
            radii.push(r);
        }
    }
    (x, radii)
}

/// For each sphere, the others within a cutoff (compressed rows).
struct NeighbourList {
    start: Vec<u32>,
    items: Vec<u32>,
}

impl NeighbourList {
    fn build(x: &[DVec3], lo: DVec3, hi: DVec3, cutoff: f64) -> Self {
        let grid = Grid::new(lo, hi, cutoff, x);
        let rows: Vec<Vec<u32>> = (0..x.len())
            .into_par_iter()
            .with_min_len(1024)
            .map(|i| {
                let mut row = Vec::new();
                grid.around(x[i], |j| {
                    if j != i && (x[i] - x[j]).length_squared() <= cutoff * cutoff {
                        row.push(j as u32);
                    }
                });
                row
            })
            .collect();
        let mut start = Vec::with_capacity(x.len() + 1);
        start.push(0u32);
        let mut items = Vec::with_capacity(rows.iter().map(Vec::len).sum());
        for r in rows {
            items.extend_from_slice(&r);
            start.push(items.len() as u32);
        }
        Self { start, items }
    }

    fn of(&self, i: usize) -> &[u32] {
        &self.items[self.start[i] as usize..self.start[i + 1] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_volume_by_hand() {
        // d = 0: a sphere of radius 1.
        assert!((mean_sphere_volume(1.0, 0.0) - 4.0 / 3.0 * std::f64::consts::PI).abs() < 1e-15);
        // E[(1 + dU)³] = 1 + d² for U uniform in [−1, 1].
        assert!((mean_sphere_volume(1.0, 0.5) - 4.0 / 3.0 * std::f64::consts::PI * 1.25).abs() < 1e-15);
    }

    #[test]
    fn small_box_packing_is_dense_and_inside() {
        let d = Domain::Box {
            lo: DVec3::ZERO,
            hi: DVec3::splat(6e-3),
        };
        let params = PackingParams::new(0.25e-3);
        let p = pack(&d, &params, &|_| {});
        let vol: f64 = p
            .radii
            .iter()
            .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
            .sum();
        let phi = vol / d.volume();
        assert!(phi > 0.55, "solid fraction {phi}");
        assert!(p.max_overlap < 0.01, "overlap {}", p.max_overlap);
        assert!(
            p.centres
                .iter()
                .zip(&p.radii)
                .all(|(c, r)| d.depth(*c) >= 0.5 * r - 1e-15)
        );
        let again = pack(&d, &params, &|_| {});
        assert_eq!(p.centres, again.centres, "same seed, same packing");
    }

    #[test]
    fn a_mirrored_packing_is_symmetric_and_as_dense() {
        let d = Domain::Box {
            lo: DVec3::ZERO,
            hi: DVec3::splat(6e-3),
        };
        let m = Mirror {
            point: DVec3::splat(3e-3),
            normal: DVec3::X,
        };
        let plain = pack(&d, &PackingParams::new(0.25e-3), &|_| {});
        let params = PackingParams {
            mirror: Some(m),
            ..PackingParams::new(0.25e-3)
        };
        let p = pack(&d, &params, &|_| {});
        let n = p.centres.len();
        assert!(
            n.abs_diff(plain.centres.len()) <= 1,
            "{n} against {}",
            plain.centres.len()
        );
        assert!(p.max_overlap < 0.01, "overlap {}", p.max_overlap);
        for k in 0..n {
            let i = p.image[k];
            assert_ne!(i, k);
            assert_eq!(p.image[i], k, "the image's image");
            assert_eq!(p.centres[i], m.reflect(p.centres[k]), "element {k}");
            assert_eq!(p.radii[i], p.radii[k]);
            // Off the plane by at least its radius: it does not overlap its image.
            assert!(m.side(p.centres[k]).abs() >= p.radii[k] * (1.0 - 1e-12), "element {k}");
        }
        let below = (0..n).filter(|&k| m.side(p.centres[k]) < 0.0).count();
        assert_eq!(2 * below, n, "half on each side");
    }

    #[test]
    fn a_graded_packing_follows_its_size_field() {
        let d = Domain::Box {
            lo: DVec3::ZERO,
            hi: DVec3::new(12e-3, 4e-3, 4e-3),
        };
        let band = Band {
            point: DVec3::new(6e-3, 0.0, 0.0),
            normal: DVec3::X,
            half_width: 2e-3,
            transition: 1e-3,
            radius: 0.15e-3,
        };
        let params = PackingParams {
            band: Some(band),
            ..PackingParams::new(0.3e-3)
        };
        let p = pack(&d, &params, &|_| {});
        assert!(p.max_overlap < 0.01, "overlap {}", p.max_overlap);
        // Away from the transition (and half a coarse radius from it, where elements drift),
        // each part has the field's mean radius and the solid fraction of a uniform packing of
        // its size measured on the same part (the box's walls take a larger share of a
        // coarse one).
        let part = |q: &Packing, lo: f64, hi: f64| {
            let k: Vec<usize> = (0..q.centres.len())
                .filter(|&k| (lo..hi).contains(&band.distance(q.centres[k])))
                .collect();
            let mean = k.iter().map(|&k| q.radii[k]).sum::<f64>() / k.len() as f64;
            let solid: f64 = k.iter().map(|&k| crate::math::sphere_volume(q.radii[k])).sum();
            (mean, solid / (2.0 * (hi - lo) * 16e-6))
        };
        let (fine, phi_fine) = part(&p, 0.0, 1.5e-3);
        let (coarse, phi_coarse) = part(&p, 3.5e-3, 6e-3);
        assert!((fine / 0.15e-3 - 1.0).abs() < 0.03, "band's mean radius {fine}");
        assert!((coarse / 0.3e-3 - 1.0).abs() < 0.03, "coarse mean radius {coarse}");
        let (_, phi_fine_uniform) = part(&pack(&d, &PackingParams::new(0.15e-3), &|_| {}), 0.0, 1.5e-3);
        let (_, phi_coarse_uniform) = part(&pack(&d, &PackingParams::new(0.3e-3), &|_| {}), 3.5e-3, 6e-3);
        // Within 0.03: the number of elements is set for the target fraction everywhere, and a
        // uniform packing's middle is denser than its target by what its walls lack (0.611
        // against the band's 0.590–0.592 for seeds 1–3; the coarse parts within 0.003).
        assert!(
            (phi_fine - phi_fine_uniform).abs() < 0.03,
            "band: {phi_fine} against {phi_fine_uniform}"
        );
        assert!(
            (phi_coarse - phi_coarse_uniform).abs() < 0.01,
            "coarse: {phi_coarse} against {phi_coarse_uniform}"
        );
        assert_eq!(pack(&d, &params, &|_| {}).centres, p.centres, "same seed, same packing");
    }
}
