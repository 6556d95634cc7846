//! Static equilibrium by Newton steps with a preconditioned conjugate-gradient inner solve.
//!
//! The stiffness is never assembled: `K p` is the directional derivative of the force field,
//! `K p ≈ −(F(x + h p) − F(x)) / h`, one force evaluation per CG iteration (beams with their
//! release factors, platen contacts, everything the dynamic step sees). The preconditioner is
//! block-Jacobi: per element, the 3×3 translational and rotational diagonal blocks of the beam
//! frame stiffnesses (`k_a d dᵀ + 12EI/L³ (I − d dᵀ)` and `GJ/L d dᵀ + 4EI/L (I − d dᵀ)`) and
//! the platen springs. Each Newton step corrects with the true nonlinear residual, so the
//! finite-difference error only slows convergence, it does not bias the result.
//!
//! Degrees of freedom: translation and rotation of free elements, all but the prescribed axis
//! of sliding ones; held and driven elements stay where they are.
//!
//! With the environment variable `SHELLCRACK_DEBUG_STATIC` set, every solve prints its start,
//! each Newton step's residual and, where free modes are left out, the net force and moment
//! that leaves unbalanced, to stderr.

use super::elements::Motion;
use super::integrator::rotate;
use super::world::World;
use glam::{DMat3, DVec3};

/// How a static solve ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticSolve {
    /// force evaluations used (CG iterations and Newton residuals)
    pub evaluations: usize,
    /// Newton steps taken
    pub newton_steps: usize,
    /// final ‖unbalanced load‖ / ‖beam forces‖ [-]
    pub residual: f64,
    /// residual below the tolerance
    pub converged: bool,
    /// energy released by the solve (kinetic + strain + contact, before − after) [J]
    pub released: f64,
}

/// One generalised vector: a translation and a rotation per element.
type Dofs = Vec<[DVec3; 2]>;

fn dot(a: &Dofs, b: &Dofs) -> f64 {
    a.iter().zip(b).map(|(x, y)| x[0].dot(y[0]) + x[1].dot(y[1])).sum()
}

/// Removes from `v` its components along the orthonormal `modes`.
fn project(v: &mut Dofs, modes: &[Dofs]) {
    for m in modes {
        let c = dot(v, m);
        for (a, b) in v.iter_mut().zip(m) {
            a[0] -= c * b[0];
            a[1] -= c * b[1];
        }
    }
}

impl World {
    /// Free-dof masks of each element: (translation, rotation), 1 for free, 0 for held.
    fn dof_masks(&self) -> Vec<[DVec3; 2]> {
        self.elements
            .motion
            .iter()
            .map(|m| match *m {
                Motion::Free => [DVec3::ONE, DVec3::ONE],
                Motion::Slide { axis, .. } => {
                    let mut t = DVec3::ONE;
                    t[axis as usize] = 0.0;
                    [t, DVec3::ONE]
                }
                Motion::Fixed | Motion::Prescribed(_) => [DVec3::ZERO, DVec3::ZERO],
            })
            .collect()
    }

    /// The rigid-body motions nothing (or almost nothing) resists, orthonormal: none when any
    /// element is held; otherwise the translations along the platens, the rotation about
    /// their common normal and the rotations about axes along them (all six for a free body).
    /// A sphere between frictionless platens may slide, spin and roll; a static solve must
    /// not chase those motions. Leaving out the rolling rotations amounts to a constraint
    /// moment against rolling, as friction at the platens would give (on the squeezed
    /// Rt = 0.08 sphere 6.4e-3 N·m against a platen force of 28 N; `SHELLCRACK_DEBUG_STATIC`
    /// prints it).
    fn free_rigid_modes(&self, mask: &Dofs) -> Vec<Dofs> {
        if mask.iter().any(|m| m[0] != DVec3::ONE || m[1] != DVec3::ONE) || mask.is_empty() {
            return Vec::new();
        }
        let e = &self.elements;
        let centre = e.position.iter().fold(DVec3::ZERO, |a, x| a + *x) / e.len() as f64;
        let normals: Vec<DVec3> = self.platens.iter().map(|p| p.normal).collect();
        let mut modes: Vec<Dofs> = Vec::new();
        for axis in [DVec3::X, DVec3::Y, DVec3::Z] {
            if normals.iter().all(|n| n.dot(axis).abs() < 1e-9) {
                modes.push(vec![[axis, DVec3::ZERO]; e.len()]);
            }
            // A spin about the platens' normal; or a rotation about an axis along them, which
            // between frictionless platens is nearly a free mode too: the body rolls, its
            // flattened contacts travel round it, and only the lattice's randomness resists.
            let spin = normals.iter().all(|n| n.cross(axis).length() < 1e-9);
            let roll = !normals.is_empty() && normals.iter().all(|n| n.dot(axis).abs() < 1e-9);
            if spin || roll {
                modes.push(e.position.iter().map(|x| [axis.cross(*x - centre), axis]).collect());
            }
        }
        // Gram–Schmidt.
        let mut out: Vec<Dofs> = Vec::new();
        for mut m in modes {
            project(&mut m, &out);
            let norm = dot(&m, &m).sqrt();
            if norm > 0.0 {
                m.iter_mut().for_each(|v| {
                    v[0] /= norm;
                    v[1] /= norm;
                });
                out.push(m);
            }
        }
        out
    }

    /// The unbalanced loads on the free dofs (forces must be current).
    fn masked_loads(&self, mask: &Dofs) -> Dofs {
        let e = &self.elements;
        mask.iter().enumerate().map(|(k, m)| [e.force[k] * m[0], e.torque[k] * m[1]]).collect()
    }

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
                if super::platens::overlap(e.position[n], e.radius[n], pt, p.normal) > 0.0 {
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
                    if det.abs() > 1e-12 * scale.powi(3) && bl[r] != DMat3::ZERO { dm * a.inverse() * dm } else { DMat3::ZERO }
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
        moved.iter().zip(base).map(|(m, b)| [(b[0] - m[0]) / h, (b[1] - m[1]) / h]).collect()
    }

    /// Root-sum-square of the beam forces [N]: the scale of the residual.
    fn force_scale(&self) -> f64 {
        let s: f64 = (0..self.beams.len()).map(|k| self.beam_load(k).force_i.length_squared()).sum();
        let p: f64 = self.platen_force.iter().map(|f| f.length_squared()).sum();
        (s + p).sqrt()
    }

    /// Brings the free elements to static equilibrium with the supports where they are now:
    /// Newton steps until ‖unbalanced load‖ ≤ `tol` · ‖beam forces‖, at most `max_evaluations`
    /// force evaluations. Velocities of free elements are set to zero. The elastic energy the
    /// solve releases is booked as damping, so the ledger stays balanced (a static solve is the
    /// limit of heavy damping).
    pub fn solve_static(&mut self, tol: f64, max_evaluations: usize) -> StaticSolve {
        let mask = self.dof_masks();
        let before = self.elastic_energy() + self.kinetic_total();
        for (k, m) in mask.iter().enumerate() {
            self.elements.velocity[k] *= DVec3::ONE - m[0];
            self.elements.angular_velocity[k] *= DVec3::ONE - m[1];
        }
        let n = self.elements.len();
        let length_scale = if n > 0 { self.elements.radius.iter().sum::<f64>() / n as f64 } else { 1.0 };
        self.compute_forces();
        let mut evaluations = 1;
        let mut newton_steps = 0;
        let rigid = self.free_rigid_modes(&mask);
        let mut r = self.masked_loads(&mask);
        project(&mut r, &rigid);
        let mut scale = self.force_scale();
        let mut res = dot(&r, &r).sqrt();
        if std::env::var_os("SHELLCRACK_DEBUG_STATIC").is_some() {
            eprintln!("static: start at step {} crack {:?}: residual {res:.3e} of {scale:.3e}, U {:.4e}", self.step, self.crack.as_ref().map(|c| c.length), self.elastic_energy());
        }
        // Levenberg–Marquardt shift μ: 0 is Newton; raised when a step fails to descend (a
        // lattice with floppy elements has a nearly singular K), lowered after a success.
        let mut mu = 0.0f64;
        // Residuals after each Newton step: five steps that together gain less than 1 % mean
        // stagnation (a non-smooth contact set, a mechanism): stop there.
        let mut trail: Vec<f64> = vec![res];
        while res > tol * scale && evaluations < max_evaluations && scale > 0.0 {
            let blocks = self.stiffness_blocks(&mask);
            let shifted: Vec<[DMat3; 2]> = blocks.iter().map(|b| [b[0] * (1.0 + mu), b[1] * (1.0 + mu)]).collect();
            let pre = Self::block_inverse(&shifted, &mask);
            let precondition = |r: &Dofs| -> Dofs {
                let mut z: Dofs = r.iter().zip(&pre).map(|(v, m)| [m[0] * v[0], m[1] * v[1]]).collect();
                project(&mut z, &rigid);
                z
            };
            // PCG on (K + μB) d = r, to a tenth of a thousandth of the present residual.
            let goal = (1e-4 * res).max(0.3 * tol * scale);
            let base = r.clone();
            let mut d: Dofs = vec![[DVec3::ZERO; 2]; n];
            let mut z = precondition(&r);
            let mut p = z.clone();
            let mut rz = dot(&r, &z);
            let mut ri = r.clone();
            while evaluations < max_evaluations {
                let mut q = self.stiffness_times(&p, &base, &mask, length_scale);
                if mu > 0.0 {
                    for (k, qk) in q.iter_mut().enumerate() {
                        qk[0] += blocks[k][0] * p[k][0] * mu;
                        qk[1] += blocks[k][1] * p[k][1] * mu;
                    }
                }
                project(&mut q, &rigid);
                evaluations += 1;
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
                if dot(&ri, &ri).sqrt() <= goal {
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
            // A step at most a fifth of a radius (0.1 rad) anywhere; halved while it makes the
            // residual worse.
            let du = d.iter().map(|v| v[0].length()).fold(0.0, f64::max);
            let dr = d.iter().map(|v| v[1].length()).fold(0.0, f64::max);
            let mut step = (0.2 * length_scale / du.max(1e-300)).min(0.1 / dr.max(1e-300)).min(1.0);
            let saved_x = self.elements.position.clone();
            let saved_q = self.elements.orientation.clone();
            let mut new_res = f64::INFINITY;
            for _ in 0..4 {
                for (k, v) in d.iter().enumerate() {
                    self.elements.position[k] = saved_x[k] + step * v[0];
                    self.elements.orientation[k] = rotate(saved_q[k], v[1], step);
                }
                self.compute_forces();
                evaluations += 1;
                let mut trial = self.masked_loads(&mask);
                project(&mut trial, &rigid);
                new_res = dot(&trial, &trial).sqrt();
                if new_res < res {
                    r = trial;
                    break;
                }
                step *= 0.5;
            }
            newton_steps += 1;
            if new_res >= res || new_res.is_nan() {
                self.elements.position = saved_x;
                self.elements.orientation = saved_q;
                self.compute_forces();
                if mu >= 1e6 {
                    break;
                }
                mu = (10.0 * mu).max(1e-2);
                continue;
            }
            mu = if mu > 1e-3 { 0.1 * mu } else { 0.0 };
            scale = self.force_scale();
            if std::env::var_os("SHELLCRACK_DEBUG_STATIC").is_some() {
                eprintln!("static: Newton step {newton_steps} (mu {mu:.0e}): residual {:.3e} -> {:.3e} of {scale:.3e}, {evaluations} evaluations", res, new_res);
            }
            res = new_res;
            trail.push(res);
            if trail.len() > 5 && res > 0.99 * trail[trail.len() - 6] {
                break;
            }
        }
        if std::env::var_os("SHELLCRACK_DEBUG_STATIC").is_some() && !rigid.is_empty() {
            // What leaving the free modes out holds: the net unbalanced force and moment.
            let e = &self.elements;
            let c = e.position.iter().fold(DVec3::ZERO, |a, x| a + *x) / n as f64;
            let f: DVec3 = e.force.iter().sum();
            let m: DVec3 = (0..n).map(|k| (e.position[k] - c).cross(e.force[k]) + e.torque[k]).sum();
            eprintln!("static: net unbalanced force ({:.2e}, {:.2e}, {:.2e}) N and moment ({:.2e}, {:.2e}, {:.2e}) N·m held by leaving out {} free modes; residual {res:.3e} of {scale:.3e}", f.x, f.y, f.z, m.x, m.y, m.z, rigid.len());
        }
        let released = before - self.elastic_energy() - self.kinetic_total();
        self.flows.damping += released;
        let residual = if scale > 0.0 { res / scale } else { 0.0 };
        StaticSolve { evaluations, newton_steps, residual, converged: residual <= tol, released }
    }

    fn kinetic_total(&self) -> f64 {
        let (t, r) = self.kinetic_energy();
        t + r
    }

    /// Strain plus contact energy [J].
    pub fn elastic_energy(&self) -> f64 {
        self.strain_energy().total() + self.contact_energy()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::{BeamMaterial, BeamSet, ElementSet};

    /// A cantilever of 11 elements along x, clamped at x = 0.
    fn cantilever() -> World {
        let mut e = ElementSet::default();
        for k in 0..11 {
            e.push(DVec3::new(k as f64 * 1e-3, 0.0, 0.0), 0.5e-3, 1e-6);
        }
        e.motion[0] = Motion::Fixed;
        let pairs: Vec<(usize, usize)> = (0..10).map(|k| (k, k + 1)).collect();
        let b = BeamSet::from_pairs(&e, &pairs, &BeamMaterial { young: 1e9, poisson: 0.3, radius_ratio: 0.5 });
        World::new(e, b, 0.3)
    }

    #[test]
    fn cantilever_tip_deflection_matches_beam_theory() {
        // Tip element pulled down by a held tip displacement: clamp the tip at δ and compare the
        // clamping force with 3EI δ / L³ (no rotation constraint at the tip: a free rotation).
        let mut w = cantilever();
        let delta = 1e-5;
        w.elements.position[10].z -= delta;
        w.elements.motion[10] = Motion::Slide { axis: 2, velocity: 0.0 };
        w.refresh_motions();
        let s = w.solve_static(1e-9, 2000);
        assert!(s.converged, "{s:?}");
        let k = &w.beams.stiffness[0];
        let l = 10e-3;
        let expected = 3.0 * k.ei() * delta / (l * l * l);
        let got = w.elements.force[10].z;
        assert!((got - expected).abs() < 1e-4 * expected, "reaction {got} vs 3EIδ/L³ = {expected}");
        // Tip slope of a tip-loaded cantilever: θ = PL²/(2EI) = 3δ/(2L).
        let slope = (w.elements.orientation[10] * DVec3::X).z;
        assert!((slope + 1.5 * delta / l).abs() < 1e-3 * 1.5 * delta / l, "slope {slope}");
        // The solve released energy, booked as damping.
        assert!(s.released > 0.0 && (w.flows.damping - s.released).abs() < 1e-30);
    }

    #[test]
    fn free_modes_between_platens_are_slide_spin_and_roll() {
        // Four elements of a tetrahedron, beams on all six edges.
        let mut e = ElementSet::default();
        for x in [DVec3::ZERO, DVec3::new(1e-3, 0.0, 0.0), DVec3::new(0.0, 1e-3, 0.0), DVec3::new(0.0, 0.0, 1e-3)] {
            e.push(x, 0.4e-3, 1e-6);
        }
        let pairs = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];
        let b = BeamSet::from_pairs(&e, &pairs, &BeamMaterial { young: 1e9, poisson: 0.3, radius_ratio: 0.5 });
        let mut w = World::new(e, b, 0.3);
        let modes = |w: &World| w.free_rigid_modes(&w.dof_masks());
        // A free body: three translations and three rotations.
        assert_eq!(modes(&w).len(), 6);
        // Between two platens along z: no translation along z, the rest stays (the spin about
        // z, and the rolls about x and y that frictionless platens hardly resist).
        let platen = |z: f64, n: DVec3| crate::dem::Platen { origin: DVec3::new(0.0, 0.0, z), normal: n, velocity: DVec3::ZERO, stiffness: 1e5, start: DVec3::new(0.0, 0.0, z) };
        w.set_platens(vec![platen(-0.4e-3, DVec3::Z), platen(1.4e-3, DVec3::NEG_Z)]);
        let m = modes(&w);
        assert_eq!(m.len(), 5);
        for (a, x) in m.iter().enumerate() {
            // Orthonormal, and none moves anything along z as a translation of the whole.
            for (b, y) in m.iter().enumerate() {
                let d = dot(x, y);
                assert!((d - if a == b { 1.0 } else { 0.0 }).abs() < 1e-12, "modes {a}, {b}: {d}");
            }
            let net_z: f64 = x.iter().map(|v| v[0].z).sum();
            assert!(net_z.abs() < 1e-9, "mode {a} translates along z: {net_z}");
        }
        // A held element: nothing is free.
        w.elements.motion[0] = Motion::Fixed;
        w.refresh_motions();
        assert!(modes(&w).is_empty());
    }

    #[test]
    fn spring_against_a_platen_by_hand() {
        // Element 1 on an axial beam above the fixed element 0, pressed down by a platen that
        // overlaps it by o: equilibrium k_a u = k_p (o − u), u = k_p o / (k_a + k_p).
        let mut e = ElementSet::default();
        e.push(DVec3::ZERO, 0.5e-3, 1e-6);
        e.push(DVec3::new(0.0, 0.0, 1e-3), 0.5e-3, 1e-6);
        e.motion[0] = Motion::Fixed;
        let b = BeamSet::from_pairs(&e, &[(0, 1)], &BeamMaterial { young: 1e9, poisson: 0.3, radius_ratio: 0.5 });
        let mut w = World::new(e, b, 0.3);
        let (o, kp) = (1e-7, 2e5);
        w.set_platens(vec![crate::dem::Platen { origin: DVec3::new(0.0, 0.0, 1.5e-3 - o), normal: DVec3::NEG_Z, velocity: DVec3::ZERO, stiffness: kp, start: DVec3::new(0.0, 0.0, 1.5e-3 - o) }]);
        let s = w.solve_static(1e-10, 200);
        assert!(s.converged, "{s:?}");
        let ka = w.beams.stiffness[0].k_axial;
        let u = 1e-3 - w.elements.position[1].z;
        let expected = kp * o / (ka + kp);
        assert!((u - expected).abs() < 1e-6 * expected, "u = {u}, expected {expected}");
    }
}
