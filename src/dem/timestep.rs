//! Critical time step: a per-element Gershgorin bound on the highest angular frequency of the
//! beam lattice (translational and rotational rows), and the exact modes of one beam for checks.
//!
//! For each element the bound sums, over its beams, the absolute row entries of the mass-scaled
//! beam stiffness `M^{-1/2} K M^{-1/2}` written in the beam's local frame: for the translation
//! rows `max(k_a, 12EI/L³)(1/m_i + 1/√(m_i m_j)) + 6EI/L² (1/√(m_i I_i) + 1/√(m_i I_j))`, for
//! the rotation rows `max(GJ/L, 4EI/L)/I_i + max(GJ/L, 2EI/L)/√(I_i I_j) + 6EI/L² (1/√(I_i m_i)
//! + 1/√(I_i m_j))`. For a single beam this is a true upper bound of `ω_max²`; in a lattice the
//! beams' frames differ, so it is an estimate (checked against the exact spectrum in tests).
//! `Δt_c = 2 / ω_max`.

use super::beam_law::BeamStiffness;
use super::beams::BeamSet;
use super::elements::ElementSet;
use crate::math::symmetric_eigen;

/// Highest angular frequency estimate of the lattice [rad/s] (0 when there are no beams).
pub fn omega_max_estimate(elements: &ElementSet, beams: &BeamSet) -> f64 {
    let n = elements.len();
    let mut row_t = vec![0.0f64; n];
    let mut row_r = vec![0.0f64; n];
    for b in 0..beams.len() {
        let (i, j) = (beams.i[b] as usize, beams.j[b] as usize);
        let k = &beams.stiffness[b];
        for (a, o) in [(i, j), (j, i)] {
            let (t, r) = beam_rows(
                k,
                elements.mass[a],
                elements.inertia[a],
                elements.mass[o],
                elements.inertia[o],
            );
            row_t[a] += t;
            row_r[a] += r;
        }
    }
    row_t
        .iter()
        .zip(&row_r)
        .fold(0.0f64, |acc, (t, r)| acc.max(*t).max(*r))
        .sqrt()
}

/// Gershgorin row sums [1/s²] of one beam at an element of mass `m` [kg] and inertia `i` [kg·m²]
/// whose other end has mass `mo` and inertia `io`: (translation rows, rotation rows).
pub fn beam_rows(k: &BeamStiffness, m: f64, i: f64, mo: f64, io: f64) -> (f64, f64) {
    let l = k.l0;
    let ei = k.ei();
    let (k_a, k_s, k_c) = (k.k_axial, 12.0 * ei / (l * l * l), 6.0 * ei / (l * l));
    let (k_r4, k_r2, k_t) = (4.0 * ei / l, 2.0 * ei / l, k.k_torsion);
    let t = k_a.max(k_s) * (1.0 / m + 1.0 / (m * mo).sqrt()) + k_c * (1.0 / (m * i).sqrt() + 1.0 / (m * io).sqrt());
    let r = k_t.max(k_r4) / i + k_t.max(k_r2) / (i * io).sqrt() + k_c * (1.0 / (i * m).sqrt() + 1.0 / (i * mo).sqrt());
    (t, r)
}

/// Critical time step `2 / ω_max` [s]; infinite without beams.
pub fn critical_dt(elements: &ElementSet, beams: &BeamSet) -> f64 {
    let w = omega_max_estimate(elements, beams);
    if w > 0.0 { 2.0 / w } else { f64::INFINITY }
}

/// The classical 12-dof Euler–Bernoulli frame stiffness of a beam along local x, dofs
/// (u, v, w, θx, θy, θz) at end i then end j [N/m, N, N·m].
pub fn frame_stiffness(k: &BeamStiffness) -> [[f64; 12]; 12] {
    let (l, ei) = (k.l0, k.ei());
    let mut m = [[0.0; 12]; 12];
    let mut set = |a: usize, b: usize, v: f64| {
        m[a][b] = v;
        m[b][a] = v;
    };
    let (ka, kt) = (k.k_axial, k.k_torsion);
    let (k1, k2, k3, k4) = (12.0 * ei / l.powi(3), 6.0 * ei / (l * l), 4.0 * ei / l, 2.0 * ei / l);
    for (a, b, v) in [(0, 0, ka), (6, 6, ka), (0, 6, -ka), (3, 3, kt), (9, 9, kt), (3, 9, -kt)] {
        set(a, b, v);
    }
    // Plane x-y: v (1, 7), θz (5, 11). Plane x-z: w (2, 8), θy (4, 10), opposite coupling sign.
    for (tv, rz, sign) in [((1, 7), (5, 11), 1.0), ((2, 8), (4, 10), -1.0)] {
        set(tv.0, tv.0, k1);
        set(tv.1, tv.1, k1);
        set(tv.0, tv.1, -k1);
        set(tv.0, rz.0, sign * k2);
        set(tv.0, rz.1, sign * k2);
        set(tv.1, rz.0, -sign * k2);
        set(tv.1, rz.1, -sign * k2);
        set(rz.0, rz.0, k3);
        set(rz.1, rz.1, k3);
        set(rz.0, rz.1, k4);
    }
    m
}

/// Exact highest angular frequency of one free beam between two elements [rad/s], and its
/// mode shape as generalised displacements (u_i, θ_i, u_j, θ_j in the beam's local frame).
pub fn single_beam_top_mode(k: &BeamStiffness, m: [f64; 2], inertia: [f64; 2]) -> (f64, [f64; 12]) {
    let kmat = frame_stiffness(k);
    let mass = |d: usize| {
        let end = d / 6;
        if d % 6 < 3 { m[end] } else { inertia[end] }
    };
    let mut a = vec![0.0; 144];
    for r in 0..12 {
        for c in 0..12 {
            a[r * 12 + c] = kmat[r][c] / (mass(r) * mass(c)).sqrt();
        }
    }
    let (vals, vecs) = symmetric_eigen(&mut a, 12);
    let top = (0..12).max_by(|&x, &y| vals[x].total_cmp(&vals[y])).unwrap();
    let mut shape = [0.0; 12];
    for (r, s) in shape.iter_mut().enumerate() {
        *s = vecs[r * 12 + top] / mass(r).sqrt();
    }
    (vals[top].max(0.0).sqrt(), shape)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axial_mode_of_a_stiff_thin_beam() {
        // Thin beam (r_b ≪ R): the axial mode governs, ω² = k_a (1/m_i + 1/m_j).
        let k = BeamStiffness::circular(1e9, 0.3, 1e-5, 1e-3);
        let (w, _) = single_beam_top_mode(&k, [1e-3, 2e-3], [1e-10, 2e-10]);
        let expect = (k.k_axial * (1.0 / 1e-3 + 1.0 / 2e-3)).sqrt();
        assert!((w - expect).abs() < 1e-9 * expect, "{w} vs {expect}");
    }

    #[test]
    fn rotational_bending_mode_by_hand() {
        // Equal spheres R, L = 2R: the symmetric rotation mode has ω² = 8.4 EI / (L I)
        // (hand calculation: θ_i = θ_j with the translation that keeps it mass-orthogonal to
        // the rigid rotation), above the axial mode when r_b/R is large.
        let r = 0.5e-3;
        let (m, l) = (1e-3, 2.0 * r);
        let i = 0.4 * m * r * r;
        let k = BeamStiffness::circular(1e9, 0.3, 0.9 * r, l);
        let (w, _) = single_beam_top_mode(&k, [m, m], [i, i]);
        let torsion = 2.0 * k.k_torsion / i;
        let bend = 8.4 * k.ei() / (l * i);
        let expect = bend.max(torsion).sqrt();
        assert!((w - expect).abs() < 1e-9 * expect, "{w} vs {expect}");
    }

    #[test]
    fn estimate_bounds_the_exact_single_beam_frequency() {
        for ratio in [0.1, 0.3, 0.5, 0.7, 0.9, 1.0] {
            let r = 0.5e-3;
            let m = 2150.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
            let mut e = ElementSet::default();
            e.push(glam::DVec3::ZERO, r, m);
            e.push(glam::DVec3::new(1.9 * r, 0.0, 0.0), r, m);
            let mut b = BeamSet::default();
            let mat = super::super::beams::BeamMaterial {
                young: 4.5e9,
                poisson: 0.3,
                radius_ratio: ratio,
            };
            b.connect(&e, 0, 1, &mat);
            let (exact, _) = single_beam_top_mode(&b.stiffness[0], [m, m], [e.inertia[0], e.inertia[1]]);
            let est = omega_max_estimate(&e, &b);
            assert!(
                est >= exact * (1.0 - 1e-12),
                "r_μ {ratio}: estimate {est} below exact {exact}"
            );
            assert!(est < 1.6 * exact, "r_μ {ratio}: estimate {est} too loose vs {exact}");
        }
    }
}
