//! Static equilibrium by Newton steps on the lattice's true residual (everything the dynamic
//! step sees: beams with their release factors, platen contacts), with a choice of linear
//! solve for each step:
//!
//! - `Direct` (the default): the assembled tangent stiffness (`tangent`), its symmetric part
//!   factorised by a sparse Cholesky (`direct`). The factorisation is reused while it still
//!   contracts the residual fast (across Newton steps and across the solves of one world, as
//!   the increments of a quasi-static growth), and made anew when it does not.
//! - `NewtonCg`: the matrix-free conjugate gradients with a block-Jacobi preconditioner
//!   (`newton_cg`), kept to measure the direct solver against.
//!
//! Both share the residual measure (‖unbalanced load‖ over ‖beam forces‖), the step limit and
//! backtracking, the Levenberg–Marquardt shift after a failed step and the stagnation stop, so
//! that they reach the same equilibrium.
//!
//! Degrees of freedom: translation and rotation of free elements, all but the prescribed axis
//! of sliding ones; held and driven elements stay where they are. The rigid motions nothing
//! resists between frictionless platens (slides, the spin and the rolls, see
//! `free_rigid_modes`) are projected out. A body nothing holds (no held element, no platen
//! contact), or a piece of one, is refused with a message: its equilibrium is not defined.
//!
//! At the `debug` log level (`RUST_LOG=shellcrack::dem::statics=debug`) every solve logs its
//! start, each Newton step's residual and, where free modes are left out, the net force and
//! moment that leaves unbalanced.

pub mod direct;
pub mod krylov;
mod newton_cg;
pub mod tangent;

use super::elements::Motion;
use super::integrator::rotate;
use super::world::World;
use direct::{FactorError, Numeric, Symbolic};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use tangent::{FreeMask, Pattern, Tangent};

/// How each Newton step of a static solve is solved.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum StaticSolver {
    /// assembled tangent, sparse Cholesky (see the module header)
    #[default]
    Direct,
    /// matrix-free conjugate gradients, block-Jacobi preconditioner
    NewtonCg,
}

/// How static solves are made.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StaticSettings {
    /// how each Newton step is solved
    pub solver: StaticSolver,
    /// relative regularisation of the direct solver's factorised matrix: `ε · (mean
    /// diagonal)` on every free dof (see `direct`). The equilibrium does not depend on it (the
    /// iteration stops on the true residual); `tests/statics.rs` measures G_I0 at 1e-6 and
    /// 1e-4.
    pub regularisation: f64,
}

impl Default for StaticSettings {
    fn default() -> Self {
        Self {
            solver: StaticSolver::Direct,
            regularisation: direct::REGULARISATION,
        }
    }
}

/// The size of the direct solver's factorisation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DirectStats {
    /// free degrees of freedom
    pub dofs: usize,
    /// entries of the factor L
    pub factor_entries: usize,
    /// bytes of its values
    pub factor_bytes: usize,
    /// multiply-adds of one numeric factorisation
    pub factor_flops: f64,
    /// wall time of the ordering and symbolic analysis [s]
    pub analysis_s: f64,
}

/// How a static solve ended.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticSolve {
    /// force evaluations used (Newton residuals and line-search trials; CG iterations)
    pub evaluations: usize,
    /// Newton steps taken
    pub newton_steps: usize,
    /// numeric factorisations of the tangent (direct solver)
    pub factorisations: usize,
    /// final ‖unbalanced load‖ / ‖beam forces‖ [-]
    pub residual: f64,
    /// residual below the tolerance
    pub converged: bool,
    /// energy released by the solve (kinetic + strain + contact, before − after) [J]
    pub released: f64,
    /// why the solve was not attempted (the state is unchanged), if it was not
    pub refused: Option<String>,
}

/// A static solve that could not use the direct solver (out of memory, say) says so and
/// falls back on the matrix-free one.
const DIRECT_FALLBACK_NOTE: &str = "direct solver unavailable, used Newton-CG";

/// Says once per process why the direct solver is not used (every later solve would say it
/// again).
fn fallback_warning(why: &str) {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| tracing::warn!("{DIRECT_FALLBACK_NOTE}: {why} (said once)"));
}

/// A factorisation's multiply-adds run about this many times faster than those of the
/// triangular solves of a GMRES iteration (dense kernels against memory-bound sweeps;
/// measured on the crack spheres, 2-core machine). A factorisation of an earlier
/// configuration may take as many inner iterations as a new factorisation costs.
const FACTOR_SPEED_OVER_SOLVE: f64 = 40.0;

/// The inner solve of a Newton step reduces the residual to this fraction of the present one
/// (an inexact Newton method: measured on the crack spheres, 1e-2 takes the fewest force
/// evaluations and triangular solves together; the matrix-free CG keeps its 1e-4).
const INNER_FORCING: f64 = 1e-2;
const CG_FORCING: f64 = 1e-4;

/// GMRES restart length and iteration limit of the inner solve.
const GMRES_RESTART: usize = 40;
const GMRES_MAX_ITERATIONS: usize = 200;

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

/// The free components of each element as the bit masks of a [`Pattern`].
fn free_bits(mask: &Dofs) -> Vec<FreeMask> {
    mask.iter()
        .map(|m| (0..6).filter(|&c| m[c / 3][c % 3] != 0.0).fold(0, |a, c| a | (1 << c)))
        .collect()
}

/// `v` on the dofs of `p`.
fn to_dof_vector(p: &Pattern, v: &Dofs) -> Vec<f64> {
    let mut out = Vec::with_capacity(p.dofs);
    for (a, x) in v.iter().enumerate() {
        out.extend(p.components(a).map(|c| x[c / 3][c % 3]));
    }
    out
}

/// The dof vector `x` of `p` as per-element translations and rotations (0 on held ones).
fn from_dof_vector(p: &Pattern, x: &[f64]) -> Dofs {
    (0..p.free.len())
        .map(|a| {
            let mut v = [DVec3::ZERO; 2];
            for (rank, c) in p.components(a).enumerate() {
                v[c / 3][c % 3] = x[p.first[a] as usize + rank];
            }
            v
        })
        .collect()
}

/// The direct solver's state during one solve.
struct DirectState {
    symbolic: Arc<Symbolic>,
    numeric: Option<Arc<Numeric>>,
    /// refactorise before the next step (none yet, a slow contraction, a failed step)
    stale: bool,
    /// the factorisation is of the current configuration
    fresh: bool,
    /// dofs held by a spring in the factorised matrix (not in the residual): one per free
    /// rigid mode, so that the matrix is definite however little resists those modes (chosen
    /// at the first factorisation)
    pins: Option<Vec<usize>>,
    /// the free rigid modes on the dofs (orthonormal), projected out of the inner solve
    modes: Vec<Vec<f64>>,
}

/// GMRES on `K d = b` (projected off the free rigid modes) preconditioned by the state's
/// factorisation, to `goal`, at most `budget` iterations.
fn inner_solve(st: &DirectState, t: &Tangent, b: &[f64], goal: f64, budget: usize) -> (Vec<f64>, krylov::Gmres) {
    let p = &st.symbolic.pattern;
    let numeric = st.numeric.as_ref().expect("factorised before solving");
    let project = |v: &mut [f64]| {
        for m in &st.modes {
            let c: f64 = v.iter().zip(m).map(|(a, b)| a * b).sum();
            v.iter_mut().zip(m).for_each(|(a, b)| *a -= c * b);
        }
    };
    let operator = |v: &[f64]| {
        let mut y = t.apply(p, v);
        project(&mut y);
        y
    };
    let precondition = |v: &[f64]| {
        let mut w = numeric.precondition(v);
        project(&mut w);
        w
    };
    krylov::gmres(operator, precondition, b, goal, GMRES_RESTART, budget)
}

/// The dofs of `p` (as many as there are `modes`) on which springs of the mean diagonal
/// stiffness (`translation`, `rotation`) stop the orthonormal `modes`: chosen greedily, each
/// the dof whose row of mode amplitudes, weighted by the root of its spring's stiffness, is
/// largest once the rows already chosen are projected out (a pivoted Gram–Schmidt), so that
/// the springs together resist every combination of the modes as stiffly as they can (a
/// translation far from a rolling body's axis, rather than an element's rotation).
fn pin_dofs(p: &Pattern, modes: &[Vec<f64>], translation: f64, rotation: f64) -> Vec<usize> {
    let m = modes.len();
    if m == 0 {
        return Vec::new();
    }
    // Row of each dof: its amplitude in each mode, times √(stiffness of its spring).
    let weight: Vec<f64> = (0..p.dofs)
        .map(|d| if p.is_translation(d) { translation } else { rotation }.sqrt())
        .collect();
    let mut rows: Vec<Vec<f64>> = vec![Vec::with_capacity(m); p.dofs];
    for mode in modes {
        for (d, x) in mode.iter().enumerate() {
            rows[d].push(x * weight[d]);
        }
    }
    let mut chosen: Vec<usize> = Vec::with_capacity(m);
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(m);
    let ip = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    for _ in 0..m {
        let best = (0..p.dofs)
            .filter(|d| !chosen.contains(d))
            .map(|d| {
                let mut v = rows[d].clone();
                for q in &basis {
                    let c = ip(&v, q);
                    v.iter_mut().zip(q).for_each(|(x, y)| *x -= c * y);
                }
                (ip(&v, &v), d, v)
            })
            .max_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
        let Some((norm2, d, v)) = best else { break };
        if norm2 <= 0.0 {
            break;
        }
        chosen.push(d);
        basis.push(v.iter().map(|x| x / norm2.sqrt()).collect());
    }
    chosen
}

impl World {
    /// Free-dof masks of each element: (translation, rotation), 1 for free, 0 for held.
    fn dof_masks(&self) -> Dofs {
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

    /// The rigid-body motions nothing (or almost nothing) resists, orthonormal. A translation,
    /// or a rotation about the centroid of the active elements, is free when it moves no held
    /// component of any element and the platens do not resist it: a translation along all of
    /// them, a spin about their common normal, or a rotation about an axis along them. A bar
    /// between sliding grips may slide sideways and spin about its axis; a sphere between
    /// frictionless platens may slide, spin and roll. The roll is only nearly free (its
    /// flattened contacts travel round it, and only the lattice's randomness resists):
    /// leaving it out amounts to a constraint moment against rolling, as friction at the
    /// platens would give (on the squeezed Rt = 0.08 sphere 6.4e-3 N·m against a platen force
    /// of 28 N; logged at `debug`). The others are exactly free: no load
    /// drives them, and a solver that did not leave them out would let rounding move them.
    /// Inert elements (see [`World::inert`]) take no part in the modes.
    fn free_rigid_modes(&self, mask: &Dofs, inert: &[bool]) -> Vec<Dofs> {
        let active = inert.iter().filter(|&&i| !i).count();
        if active == 0 {
            return Vec::new();
        }
        let e = &self.elements;
        let centre = (0..e.len())
            .filter(|&k| !inert[k])
            .fold(DVec3::ZERO, |a, k| a + e.position[k])
            / active as f64;
        let size = (0..e.len())
            .filter(|&k| !inert[k])
            .map(|k| (e.position[k] - centre).length())
            .fold(0.0, f64::max);
        let normals: Vec<DVec3> = self.platens.iter().map(|p| p.normal).collect();
        // A mode's motion at element k, zero on inert ones.
        let motion = |translation: bool, axis: DVec3, k: usize| -> [DVec3; 2] {
            if inert[k] {
                [DVec3::ZERO; 2]
            } else if translation {
                [axis, DVec3::ZERO]
            } else {
                [axis.cross(e.position[k] - centre), axis]
            }
        };
        // Moves no held component (beyond rounding of the body's size).
        let unheld = |translation: bool, axis: DVec3| {
            (0..e.len()).all(|k| {
                let m = motion(translation, axis, k);
                (0..2).all(|r| (0..3).all(|c| mask[k][r][c] != 0.0 || m[r][c].abs() <= 1e-12 * size.max(1.0)))
            })
        };
        let mut modes: Vec<Dofs> = Vec::new();
        for axis in [DVec3::X, DVec3::Y, DVec3::Z] {
            let along = normals.iter().all(|n| n.dot(axis).abs() < 1e-9);
            if along && unheld(true, axis) {
                modes.push((0..e.len()).map(|k| motion(true, axis, k)).collect());
            }
            let spin = normals.iter().all(|n| n.cross(axis).length() < 1e-9);
            let roll = !normals.is_empty() && along;
            if (spin || roll) && unheld(false, axis) {
                modes.push((0..e.len()).map(|k| motion(false, axis, k)).collect());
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

    /// Why the static problem has no defined solution, if it has none: a body, or a piece of
    /// one (elements joined by beams that are not fully released), that no held component and
    /// no platen contact holds. Lone elements without beams are left where they are.
    fn unsupported(&self, mask: &Dofs) -> Option<String> {
        let e = &self.elements;
        let n = e.len();
        let points: Vec<DVec3> = self.platens.iter().map(|p| p.point(self.time)).collect();
        let anchored = |k: usize| {
            mask[k][0] != DVec3::ONE
                || mask[k][1] != DVec3::ONE
                || self
                    .platens
                    .iter()
                    .zip(&points)
                    .any(|(p, pt)| super::platens::overlap(e.position[k], e.radius[k], *pt, p.normal) > 0.0)
        };
        // Union–find over the beams that still carry load.
        let mut parent: Vec<u32> = (0..n as u32).collect();
        fn root(parent: &mut [u32], mut k: u32) -> u32 {
            while parent[k as usize] != k {
                let up = parent[parent[k as usize] as usize];
                parent[k as usize] = up;
                k = up;
            }
            k
        }
        let b = &self.beams;
        for k in 0..b.len() {
            if b.factor[k] != 0.0 {
                let (ri, rj) = (root(&mut parent, b.i[k]), root(&mut parent, b.j[k]));
                if ri != rj {
                    parent[ri.max(rj) as usize] = ri.min(rj);
                }
            }
        }
        let mut size = vec![0u32; n];
        let mut held = vec![false; n];
        for k in 0..n {
            let r = root(&mut parent, k as u32) as usize;
            size[r] += 1;
            held[r] |= anchored(k);
        }
        let loose: Vec<usize> = (0..n)
            .filter(|&r| parent[r] as usize == r && size[r] > 1 && !held[r])
            .collect();
        let &worst = loose.iter().max_by_key(|&&r| size[r])?;
        let members: Vec<usize> = (0..n)
            .filter(|&k| root(&mut parent, k as u32) as usize == worst)
            .collect();
        let c = members.iter().fold(DVec3::ZERO, |a, &k| a + e.position[k]) / members.len() as f64;
        let what = if members.len() == n {
            "the body".to_string()
        } else {
            format!(
                "a piece of {} elements (of {n}) around ({:.4e}, {:.4e}, {:.4e}) m",
                members.len(),
                c.x,
                c.y,
                c.z
            )
        };
        Some(format!(
            "static equilibrium refused: nothing holds {what} (no held or driven element, no platen contact), so its equilibrium is not defined{}. Hold a group (Fixed, Planar, Velocity) or bring platens into contact first.",
            if loose.len() > 1 {
                format!("; {} such pieces", loose.len())
            } else {
                String::new()
            }
        ))
    }

    /// Elements nothing acts on: no beam that still carries load, no platen contact (a
    /// rattler of the packing, an element whose beams are all released). A static solve
    /// leaves them where they are: they carry no load, and a solver would find them free to
    /// move anywhere.
    fn inert(&self) -> Vec<bool> {
        let (e, b) = (&self.elements, &self.beams);
        let mut inert = vec![true; e.len()];
        for k in 0..b.len() {
            if b.factor[k] != 0.0 {
                inert[b.i[k] as usize] = false;
                inert[b.j[k] as usize] = false;
            }
        }
        for p in &self.platens {
            let pt = p.point(self.time);
            for (k, i) in inert.iter_mut().enumerate() {
                *i &= super::platens::overlap(e.position[k], e.radius[k], pt, p.normal) <= 0.0;
            }
        }
        inert
    }

    /// The unbalanced loads on the free dofs (forces must be current).
    fn masked_loads(&self, mask: &Dofs) -> Dofs {
        let e = &self.elements;
        mask.iter()
            .enumerate()
            .map(|(k, m)| [e.force[k] * m[0], e.torque[k] * m[1]])
            .collect()
    }

    /// Root-sum-square of the beam forces [N]: the scale of the residual.
    fn force_scale(&self) -> f64 {
        let s: f64 = (0..self.beams.len())
            .map(|k| self.beam_load(k).force_i.length_squared())
            .sum();
        let p: f64 = self.platen_force.iter().map(|f| f.length_squared()).sum();
        (s + p).sqrt()
    }

    /// The direct solver's symbolic analysis for the free components `free`: the shared one
    /// when it fits, otherwise a new one (then shared by this world and its later copies).
    fn direct_state(&mut self, free: Vec<FreeMask>, rigid: &[Dofs]) -> Result<DirectState, FactorError> {
        let fits = |s: &Symbolic| s.pattern.free == free && s.pattern.beam_block.len() == self.beams.len();
        let symbolic = match &self.static_symbolic {
            Some(s) if fits(s) => s.clone(),
            _ => {
                let pattern = Pattern::new(self, free);
                let t = Tangent::assemble(self, &pattern);
                let s = Arc::new(Symbolic::new(pattern, &t)?);
                self.static_symbolic = Some(s.clone());
                s
            }
        };
        let numeric = self
            .static_numeric
            .clone()
            .filter(|n| Arc::ptr_eq(&n.symbolic, &symbolic));
        let stale = numeric.is_none();
        let modes = rigid.iter().map(|m| to_dof_vector(&symbolic.pattern, m)).collect();
        Ok(DirectState {
            symbolic,
            numeric,
            stale,
            fresh: false,
            pins: None,
            modes,
        })
    }

    /// The Newton direction for the residual `r` by the direct solver: refactorises first when
    /// the state asks for it (or the shift changed upwards). `Err` when the factorisation
    /// fails (the matrix is not positive definite, or memory ran out).
    fn direct_direction(
        &mut self,
        st: &mut DirectState,
        r: &Dofs,
        goal: f64,
        mu: f64,
        factorisations: &mut usize,
    ) -> Result<Dofs, FactorError> {
        let debug = tracing::enabled!(tracing::Level::DEBUG);
        let clock = std::time::Instant::now();
        let t = Tangent::assemble(self, &st.symbolic.pattern);
        if st.stale
            || st
                .numeric
                .as_ref()
                .is_none_or(|n| n.shift < self.statics.regularisation + mu)
        {
            self.refactorise(st, &t, mu, factorisations)?;
        }
        let b = to_dof_vector(&st.symbolic.pattern, r);
        // A factorisation of an earlier configuration gets as many iterations as a new one
        // costs; then a new one takes over from where it got.
        let sym = &st.symbolic;
        let worth = sym.factor_flops / (2.0 * sym.factor_entries as f64) / FACTOR_SPEED_OVER_SOLVE;
        let budget = if st.fresh {
            GMRES_MAX_ITERATIONS
        } else {
            (worth.round() as usize).clamp(4, GMRES_MAX_ITERATIONS)
        };
        let (mut x, mut g) = inner_solve(st, &t, &b, goal, budget);
        if g.residual > goal && !st.fresh {
            self.refactorise(st, &t, mu, factorisations)?;
            let mut rest = t.apply(&st.symbolic.pattern, &x);
            rest.iter_mut().zip(&b).for_each(|(k, b)| *k = b - *k);
            let (dx, g2) = inner_solve(st, &t, &rest, goal, GMRES_MAX_ITERATIONS);
            x.iter_mut().zip(&dx).for_each(|(x, d)| *x += d);
            g = krylov::Gmres {
                iterations: g.iterations + g2.iterations,
                residual: g2.residual,
            };
        }
        if debug {
            tracing::debug!(
                "static: GMRES {} iterations, residual {:.3e} (goal {goal:.3e}), {:.3} s",
                g.iterations,
                g.residual,
                clock.elapsed().as_secs_f64()
            );
        }
        Ok(from_dof_vector(&st.symbolic.pattern, &x))
    }

    /// A new factorisation of `t` for the direct solver's state.
    fn refactorise(
        &mut self,
        st: &mut DirectState,
        t: &Tangent,
        mu: f64,
        factorisations: &mut usize,
    ) -> Result<(), FactorError> {
        if st.pins.is_none() {
            let (dt, dr) = t.diagonal_scales(&st.symbolic.pattern);
            st.pins = Some(pin_dofs(&st.symbolic.pattern, &st.modes, dt, dr));
        }
        let pins = st.pins.as_deref().unwrap_or_default();
        let n = Arc::new(Numeric::factorise(
            &st.symbolic,
            t,
            self.statics.regularisation + mu,
            pins,
            &st.modes,
        )?);
        *factorisations += 1;
        self.static_numeric = Some(n.clone());
        st.numeric = Some(n);
        st.stale = false;
        st.fresh = true;
        Ok(())
    }

    /// Brings the free elements to static equilibrium with the supports where they are now:
    /// Newton steps until ‖unbalanced load‖ ≤ `tol` · ‖beam forces‖, at most `max_evaluations`
    /// force evaluations, each step solved as `self.statics` says. Velocities of free
    /// elements are set to zero. The elastic energy the solve releases is booked as damping,
    /// so the ledger stays balanced (a static solve is the limit of heavy damping). A body
    /// nothing holds is refused (`refused` says why; nothing changes).
    pub fn solve_static(&mut self, tol: f64, max_evaluations: usize) -> StaticSolve {
        let debug = tracing::enabled!(tracing::Level::DEBUG);
        let mut mask = self.dof_masks();
        if let Some(why) = self.unsupported(&mask) {
            return StaticSolve {
                evaluations: 0,
                newton_steps: 0,
                factorisations: 0,
                residual: f64::NAN,
                converged: false,
                released: 0.0,
                refused: Some(why),
            };
        }
        let inert = self.inert();
        let rigid = self.free_rigid_modes(&mask, &inert);
        for (m, &i) in mask.iter_mut().zip(&inert) {
            if i {
                *m = [DVec3::ZERO; 2];
            }
        }
        let before = self.elastic_energy() + self.kinetic_total();
        for (k, m) in mask.iter().enumerate() {
            self.elements.velocity[k] *= DVec3::ONE - m[0];
            self.elements.angular_velocity[k] *= DVec3::ONE - m[1];
        }
        let n = self.elements.len();
        let length_scale = if n > 0 {
            self.elements.radius.iter().sum::<f64>() / n as f64
        } else {
            1.0
        };
        self.compute_forces();
        let mut evaluations = 1;
        let mut newton_steps = 0;
        let mut factorisations = 0;
        let mut r = self.masked_loads(&mask);
        project(&mut r, &rigid);
        let mut scale = self.force_scale();
        let mut res = dot(&r, &r).sqrt();
        if debug {
            tracing::debug!(
                "static: start at step {} crack {:?}: residual {res:.3e} of {scale:.3e}, U {:.4e}, {:?}",
                self.step,
                self.crack.as_ref().map(|c| c.length),
                self.elastic_energy(),
                self.statics.solver
            );
        }
        let mut direct = None;
        if self.statics.solver == StaticSolver::Direct && res > tol * scale {
            match self.direct_state(free_bits(&mask), &rigid) {
                Ok(s) => direct = Some(s),
                Err(e) => fallback_warning(&e.to_string()),
            }
        }
        // Levenberg–Marquardt shift μ: 0 is Newton; raised when a step fails to descend (a
        // lattice with floppy elements has a nearly singular K), lowered after a success.
        let mut mu = 0.0f64;
        // Residuals after each Newton step: five steps that together gain less than 1 % mean
        // stagnation (a non-smooth contact set, a mechanism): stop there.
        let mut trail: Vec<f64> = vec![res];
        while res > tol * scale && evaluations < max_evaluations && scale > 0.0 {
            let forcing = if direct.is_some() { INNER_FORCING } else { CG_FORCING };
            let goal = (forcing * res).max(0.3 * tol * scale);
            let d = match direct.as_mut() {
                Some(st) => match self.direct_direction(st, &r, goal, mu, &mut factorisations) {
                    Ok(d) => d,
                    Err(FactorError::Memory(e)) => {
                        // The factor does not fit: the matrix-free solver needs no factor.
                        fallback_warning(&e);
                        direct = None;
                        continue;
                    }
                    Err(e) if mu < 1e6 => {
                        if debug {
                            tracing::debug!("static: factorisation failed at mu {mu:.0e}: {e}");
                        }
                        mu = (10.0 * mu).max(1e-2);
                        st.stale = true;
                        continue;
                    }
                    Err(_) => break,
                },
                None => {
                    let setup = newton_cg::CgSetup {
                        mask: &mask,
                        rigid: &rigid,
                        mu,
                        goal,
                        length_scale,
                        max_evaluations,
                    };
                    self.cg_direction(&r, &setup, &mut evaluations)
                }
            };
            // A step at most a fifth of a radius (0.1 rad) anywhere; halved while it makes the
            // residual worse.
            let du = d.iter().map(|v| v[0].length()).fold(0.0, f64::max);
            let dr = d.iter().map(|v| v[1].length()).fold(0.0, f64::max);
            let mut step = (0.2 * length_scale / du.max(1e-300)).min(0.1 / dr.max(1e-300)).min(1.0);
            if debug {
                let ku = (0..n)
                    .max_by(|&a, &b| d[a][0].length().total_cmp(&d[b][0].length()))
                    .unwrap_or(0);
                tracing::debug!(
                    "static: direction: largest translation {du:.3e} m (element {ku} at {:?}), rotation {dr:.3e} rad; step {step:.3e}",
                    self.elements.position[ku]
                );
            }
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
                if let Some(st) = direct.as_mut() {
                    // A factorisation of an earlier state may just be too far off: make a new
                    // one before shifting.
                    st.stale = true;
                    if !st.fresh {
                        continue;
                    }
                }
                if mu >= 1e6 {
                    break;
                }
                mu = (10.0 * mu).max(1e-2);
                continue;
            }
            if let Some(st) = direct.as_mut() {
                st.fresh = false;
            }
            mu = if mu > 1e-3 { 0.1 * mu } else { 0.0 };
            scale = self.force_scale();
            if debug {
                tracing::debug!(
                    "static: Newton step {newton_steps} (mu {mu:.0e}): residual {:.3e} -> {:.3e} of {scale:.3e}, {evaluations} evaluations, {factorisations} factorisations",
                    res,
                    new_res
                );
            }
            res = new_res;
            trail.push(res);
            if trail.len() > 5 && res > 0.99 * trail[trail.len() - 6] {
                break;
            }
        }
        if debug && !rigid.is_empty() {
            // What leaving the free modes out holds: the net unbalanced force and moment.
            let e = &self.elements;
            let c = e.position.iter().fold(DVec3::ZERO, |a, x| a + *x) / n as f64;
            let f: DVec3 = e.force.iter().sum();
            let m: DVec3 = (0..n)
                .map(|k| (e.position[k] - c).cross(e.force[k]) + e.torque[k])
                .sum();
            tracing::debug!(
                "static: net unbalanced force ({:.2e}, {:.2e}, {:.2e}) N and moment ({:.2e}, {:.2e}, {:.2e}) N·m held by leaving out {} free modes; residual {res:.3e} of {scale:.3e}",
                f.x,
                f.y,
                f.z,
                m.x,
                m.y,
                m.z,
                rigid.len()
            );
        }
        let released = before - self.elastic_energy() - self.kinetic_total();
        self.flows.damping += released;
        let residual = if scale > 0.0 { res / scale } else { 0.0 };
        StaticSolve {
            evaluations,
            newton_steps,
            factorisations,
            residual,
            converged: residual <= tol,
            released,
            refused: None,
        }
    }

    /// The direct solver's symbolic analysis, if one was made.
    pub fn direct_solver_stats(&self) -> Option<DirectStats> {
        self.static_symbolic.as_ref().map(|s| DirectStats {
            dofs: s.pattern.dofs,
            factor_entries: s.factor_entries,
            factor_bytes: s.factor_bytes(),
            factor_flops: s.factor_flops,
            analysis_s: s.analysis_s,
        })
    }

    /// Kinetic energy, translational and rotational [J].
    pub fn kinetic_total(&self) -> f64 {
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
        let b = BeamSet::from_pairs(
            &e,
            &pairs,
            &BeamMaterial {
                young: 1e9,
                poisson: 0.3,
                radius_ratio: 0.5,
            },
        );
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
        assert!(
            (got - expected).abs() < 1e-4 * expected,
            "reaction {got} vs 3EIδ/L³ = {expected}"
        );
        // Tip slope of a tip-loaded cantilever: θ = PL²/(2EI) = 3δ/(2L).
        let slope = (w.elements.orientation[10] * DVec3::X).z;
        assert!(
            (slope + 1.5 * delta / l).abs() < 1e-3 * 1.5 * delta / l,
            "slope {slope}"
        );
        // The solve released energy, booked as damping.
        assert!(s.released > 0.0 && (w.flows.damping - s.released).abs() < 1e-30);
    }

    #[test]
    fn free_modes_between_platens_are_slide_spin_and_roll() {
        // Four elements of a tetrahedron, beams on all six edges.
        let mut e = ElementSet::default();
        for x in [
            DVec3::ZERO,
            DVec3::new(1e-3, 0.0, 0.0),
            DVec3::new(0.0, 1e-3, 0.0),
            DVec3::new(0.0, 0.0, 1e-3),
        ] {
            e.push(x, 0.4e-3, 1e-6);
        }
        let pairs = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];
        let b = BeamSet::from_pairs(
            &e,
            &pairs,
            &BeamMaterial {
                young: 1e9,
                poisson: 0.3,
                radius_ratio: 0.5,
            },
        );
        let mut w = World::new(e, b, 0.3);
        let modes = |w: &World| w.free_rigid_modes(&w.dof_masks(), &w.inert());
        // A free body: three translations and three rotations.
        assert_eq!(modes(&w).len(), 6);
        // Between two platens along z: no translation along z, the rest stays (the spin about
        // z, and the rolls about x and y that frictionless platens hardly resist).
        let platen = |z: f64, n: DVec3| crate::dem::Platen {
            origin: DVec3::new(0.0, 0.0, z),
            normal: n,
            velocity: DVec3::ZERO,
            stiffness: 1e5,
            start: DVec3::new(0.0, 0.0, z),
        };
        w.set_platens(vec![platen(-0.4e-3, DVec3::Z), platen(1.4e-3, DVec3::NEG_Z)]);
        let m = modes(&w);
        assert_eq!(m.len(), 5);
        for (a, x) in m.iter().enumerate() {
            // Orthonormal, and none moves anything along z as a translation of the whole.
            for (b, y) in m.iter().enumerate() {
                let d = dot(x, y);
                assert!(
                    (d - if a == b { 1.0 } else { 0.0 }).abs() < 1e-12,
                    "modes {a}, {b}: {d}"
                );
            }
            let net_z: f64 = x.iter().map(|v| v[0].z).sum();
            assert!(net_z.abs() < 1e-9, "mode {a} translates along z: {net_z}");
        }
        // A held element: nothing is free.
        w.elements.motion[0] = Motion::Fixed;
        w.refresh_motions();
        assert!(modes(&w).is_empty());
    }
}
