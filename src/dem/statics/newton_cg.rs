//! The matrix-free Newton step (`StaticSolver::NewtonCg`, the solver before the assembled
//! tangent; kept to measure the direct solver against): a preconditioned conjugate-gradient
//! solve of `(K + μB) d = r` in which `K p` is the directional derivative of the force field,
//! `K p ≈ −(F(x + h p) − F(x)) / h`, one force evaluation per CG iteration (beams with their
//! release factors, platen contacts, everything the dynamic step sees). The preconditioner is
//! block-Jacobi: per element, the 3×3 translational and rotational diagonal blocks of the beam
//! frame stiffnesses (`k_a d dᵀ + 12EI/L³ (I − d dᵀ)` and `GJ/L d dᵀ + 4EI/L (I − d dᵀ)`) and
//! the platen springs. The finite-difference error only slows convergence: the Newton
//! iteration corrects with the true residual.

use super::problem::{Dofs, dot, project};
use crate::dem::integrator::rotate;
use crate::dem::world::World;
use glam::{DMat3, DVec3};

/// What one CG solve needs besides the residual.
pub(super) struct CgSetup<'a> {
    /// free components (1) of each element
    pub mask: &'a Dofs,
    /// orthonormal free rigid modes, projected out
    pub rigid: &'a [Dofs],
    /// Levenberg–Marquardt shift [-]
    pub mu: f64,
    /// residual norm to reach [N]
    pub goal: f64,
    /// mean element radius: the length that makes rotations comparable to translations [m]
    pub length_scale: f64,
    /// most force evaluations of the whole static solve
    pub max_evaluations: usize,
}

impl World {
    /// Per element, the 3×3 translational and rotational diagonal blocks of the stiffness
    /// (beams and platen springs), restricted to the free dofs of `mask`.
    fn stiffness_blocks(&self, mask: &Dofs) -> Vec<[DMat3; 2]> {
        let (e, b) = (&self.elements, &self.beams);
        let mut blocks = vec![[DMat3::ZERO; 2]; e.len()];
        for k in 0..b.len() {
            let f = b.factor[k];
            if f == 0.0 {
                continue;
            }
            let (i, j) = (b.i[k] as usize, b.j[k] as usize);
            let d = (e.position[j] - e.position[i]).normalize_or_zero();
            let dd = DMat3::from_cols(d * d.x, d * d.y, d * d.z);
            let perp = DMat3::IDENTITY - dd;
            let s = &b.stiffness[k];
            let (l, ei) = (s.l0, s.ei());
            let kt = dd * s.k_axial + perp * (12.0 * ei / (l * l * l));
            let kr = dd * s.k_torsion + perp * (4.0 * ei / l);
            for n in [i, j] {
                blocks[n][0] += kt * f;
                blocks[n][1] += kr * f;
            }
        }
        for p in &self.platens {
            let pt = p.point(self.time);
            let nn = DMat3::from_cols(p.normal * p.normal.x, p.normal * p.normal.y, p.normal * p.normal.z);
            for (n, block) in blocks.iter_mut().enumerate() {
                if crate::dem::platens::overlap(e.position[n], e.radius[n], pt, p.normal) > 0.0 {
                    block[0] += nn * p.stiffness;
                }
            }
        }
        for (bl, m) in blocks.iter_mut().zip(mask) {
            for r in 0..2 {
                let dm = DMat3::from_diagonal(m[r]);
                bl[r] = dm * bl[r] * dm;
            }
        }
        blocks
    }

    /// Block-Jacobi inverse of `blocks` (zero where an element has no stiffness, and on held
    /// components).
    fn block_inverse(blocks: &[[DMat3; 2]], mask: &Dofs) -> Vec<[DMat3; 2]> {
        blocks
            .iter()
            .zip(mask)
            .map(|(bl, m)| {
                [0, 1].map(|r| {
                    // Held components: identity rows and columns, so the inverse leaves them at 0.
                    let dm = DMat3::from_diagonal(m[r]);
                    let a = bl[r] + DMat3::from_diagonal(DVec3::ONE - m[r]);
                    let det = a.determinant();
                    let scale = a.x_axis.x.abs() + a.y_axis.y.abs() + a.z_axis.z.abs();
                    if det.abs() > 1e-12 * scale.powi(3) && bl[r] != DMat3::ZERO {
                        dm * a.inverse() * dm
                    } else {
                        DMat3::ZERO
                    }
                })
            })
            .collect()
    }

    /// `−(F(x + h p) − F(x))/h` on the free dofs; `base` holds F(x). The state is restored.
    fn stiffness_times(&mut self, p: &Dofs, base: &Dofs, mask: &Dofs, length_scale: f64) -> Dofs {
        let pu = p.iter().map(|v| v[0].abs().max_element()).fold(0.0, f64::max);
        let pr = p.iter().map(|v| v[1].abs().max_element()).fold(0.0, f64::max);
        let big = pu.max(pr * length_scale);
        if big == 0.0 {
            return vec![[DVec3::ZERO; 2]; p.len()];
        }
        let h = 1e-7 * length_scale / big;
        let saved_x = self.elements.position.clone();
        let saved_q = self.elements.orientation.clone();
        for (k, v) in p.iter().enumerate() {
            self.elements.position[k] += h * v[0];
            self.elements.orientation[k] = rotate(self.elements.orientation[k], v[1], h);
        }
        self.compute_forces();
        let moved = self.masked_loads(mask);
        self.elements.position = saved_x;
        self.elements.orientation = saved_q;
        moved
            .iter()
            .zip(base)
            .map(|(m, b)| [(b[0] - m[0]) / h, (b[1] - m[1]) / h])
            .collect()
    }

    /// The Newton direction for the residual `r` by PCG on `(K + μB) d = r`, to `s.goal`;
    /// adds its force evaluations to `evaluations`. The state is left as it was.
    pub(super) fn cg_direction(&mut self, r: &Dofs, s: &CgSetup, evaluations: &mut usize) -> Dofs {
        let n = r.len();
        let blocks = self.stiffness_blocks(s.mask);
        let shifted: Vec<[DMat3; 2]> = blocks
            .iter()
            .map(|b| [b[0] * (1.0 + s.mu), b[1] * (1.0 + s.mu)])
            .collect();
        let pre = Self::block_inverse(&shifted, s.mask);
        let precondition = |r: &Dofs| -> Dofs {
            let mut z: Dofs = r.iter().zip(&pre).map(|(v, m)| [m[0] * v[0], m[1] * v[1]]).collect();
            project(&mut z, s.rigid);
            z
        };
        let base = r.clone();
        let mut d: Dofs = vec![[DVec3::ZERO; 2]; n];
        let mut z = precondition(r);
        let mut p = z.clone();
        let mut rz = dot(r, &z);
        let mut ri = r.clone();
        while *evaluations < s.max_evaluations {
            let mut q = self.stiffness_times(&p, &base, s.mask, s.length_scale);
            if s.mu > 0.0 {
                for (k, qk) in q.iter_mut().enumerate() {
                    qk[0] += blocks[k][0] * p[k][0] * s.mu;
                    qk[1] += blocks[k][1] * p[k][1] * s.mu;
                }
            }
            project(&mut q, s.rigid);
            *evaluations += 1;
            let pq = dot(&p, &q);
            if pq <= 0.0 {
                break;
            }
            let alpha = rz / pq;
            for k in 0..n {
                for c in 0..2 {
                    d[k][c] += alpha * p[k][c];
                    ri[k][c] -= alpha * q[k][c];
                }
            }
            if dot(&ri, &ri).sqrt() <= s.goal {
                break;
            }
            z = precondition(&ri);
            let rz_new = dot(&ri, &z);
            let beta = rz_new / rz;
            rz = rz_new;
            for k in 0..n {
                for c in 0..2 {
                    p[k][c] = z[k][c] + beta * p[k][c];
                }
            }
        }
        d
    }
}
