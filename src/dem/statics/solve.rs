//! The Newton iteration of a static solve (see the module header of `statics`): the problem
//! set up, each step's direction by the direct or the matrix-free solver, the step taken by
//! the line search, the Levenberg–Marquardt shift after a failed one, the stagnation stop, and
//! the energy the solve releases booked as damping.

use super::assembly::DirectState;
use super::direct::FactorError;
use super::newton_cg;
use super::problem::{Dofs, Problem, dot, free_bits, project};
use crate::dem::counters::{DirectStats, SolveCounts};
use crate::dem::params::StaticSolver;
use crate::dem::world::World;
use glam::DVec3;

/// How a static solve ended.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticSolve {
    /// the work it took
    pub counts: SolveCounts,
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

/// The inner solve of a Newton step reduces the residual to this fraction of the present one
/// (an inexact Newton method: measured on the crack spheres, 1e-2 takes the fewest force
/// evaluations and triangular solves together; the matrix-free CG keeps its 1e-4).
const INNER_FORCING: f64 = 1e-2;
const CG_FORCING: f64 = 1e-4;

/// A factorisation is used again for the next Newton step only when the step it gave brought
/// the residual below this fraction of what it was [-].
const REUSE_CONTRACTION: f64 = 0.5;

/// The Levenberg–Marquardt shift past which a failing solve gives up [-].
const MAX_SHIFT: f64 = 1e6;

/// The problem of one solve and where its Newton iteration stands.
struct Newton {
    /// what is solved
    p: Problem,
    /// the residual on the free components, rigid modes projected out
    r: Dofs,
    /// its norm [N]
    res: f64,
    /// the residual's scale, ‖beam forces‖ [N]
    scale: f64,
    /// the work so far
    counts: SolveCounts,
    /// Levenberg–Marquardt shift μ: 0 is Newton; raised when a step fails to descend (a
    /// lattice with floppy elements has a nearly singular K), lowered after a success
    mu: f64,
    /// residuals after each Newton step: five steps that together gain less than 1 % mean
    /// stagnation (a non-smooth contact set, a mechanism)
    trail: Vec<f64>,
    /// the direct solver's state (None: the matrix-free solver)
    direct: Option<DirectState>,
}

/// Whether the iteration goes on.
enum Flow {
    Go,
    Stop,
}

impl World {
    /// Brings the free elements to static equilibrium with the supports where they are now:
    /// Newton steps until ‖unbalanced load‖ ≤ `tol` · ‖beam forces‖, at most `max_evaluations`
    /// force evaluations, each step solved as `self.params.statics` says. Velocities of free
    /// elements are set to zero. The elastic energy the solve releases is booked as damping,
    /// so the ledger stays balanced (a static solve is the limit of heavy damping). A body
    /// nothing holds is refused (`refused` says why; nothing changes).
    pub fn solve_static(&mut self, tol: f64, max_evaluations: usize) -> StaticSolve {
        let mask = self.dof_masks();
        if let Some(why) = self.unsupported(&mask) {
            return StaticSolve {
                counts: SolveCounts::default(),
                residual: f64::NAN,
                converged: false,
                released: 0.0,
                refused: Some(why),
            };
        }
        let before = self.elastic_energy() + self.kinetic_total();
        let mut it = self.start_newton(mask, tol);
        // A second request to stop ends the solve at its next Newton step (see `crate::interrupt`).
        while it.res > tol * it.scale
            && it.counts.evaluations < max_evaluations
            && it.scale > 0.0
            && !crate::interrupt::urgent()
        {
            if let Flow::Stop = self.newton_step(&mut it, tol, max_evaluations) {
                break;
            }
        }
        if tracing::enabled!(tracing::Level::DEBUG) && !it.p.rigid.is_empty() {
            self.log_unbalanced(&it);
        }
        let released = before - self.elastic_energy() - self.kinetic_total();
        self.ledger.book_damping(released);
        let residual = if it.scale > 0.0 { it.res / it.scale } else { 0.0 };
        StaticSolve {
            counts: it.counts,
            residual,
            converged: residual <= tol,
            released,
            refused: None,
        }
    }

    /// The problem of a solve from the free components `mask`: inert elements held, the free
    /// rigid modes, the velocities of the free components zeroed, the first residual, and the
    /// direct solver's state when it is to be used.
    fn start_newton(&mut self, mut mask: Dofs, tol: f64) -> Newton {
        let inert = self.inert();
        let rigid = self.free_rigid_modes(&mask, &inert);
        for (m, &i) in mask.iter_mut().zip(&inert) {
            if i {
                *m = [DVec3::ZERO; 2];
            }
        }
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
        let mut r = self.masked_loads(&mask);
        project(&mut r, &rigid);
        let scale = self.force_scale();
        let res = dot(&r, &r).sqrt();
        if tracing::enabled!(tracing::Level::DEBUG) {
            tracing::debug!(
                "static: start at step {} crack {:?}: residual {res:.3e} of {scale:.3e}, U {:.4e}, {:?}",
                self.step,
                self.crack.as_ref().map(|c| c.length),
                self.elastic_energy(),
                self.params.statics.solver
            );
        }
        let mut direct = None;
        if self.params.statics.solver == StaticSolver::Direct && res > tol * scale {
            match self.direct_state(free_bits(&mask), &rigid) {
                Ok(s) => direct = Some(s),
                Err(e) => fallback_warning(&e.to_string()),
            }
        }
        Newton {
            p: Problem {
                mask,
                rigid,
                length_scale,
            },
            r,
            res,
            scale,
            counts: SolveCounts {
                evaluations: 1,
                ..SolveCounts::default()
            },
            mu: 0.0,
            trail: vec![res],
            direct,
        }
    }

    /// One Newton step: its direction, the line search, and what a failed or a successful
    /// step does to the shift.
    fn newton_step(&mut self, it: &mut Newton, tol: f64, max_evaluations: usize) -> Flow {
        let forcing = if it.direct.is_some() { INNER_FORCING } else { CG_FORCING };
        let goal = (forcing * it.res).max(0.3 * tol * it.scale);
        let d = match self.newton_direction(it, goal, max_evaluations) {
            Ok(d) => d,
            Err(flow) => return flow,
        };
        let trial = self.line_search(&d, &it.p, it.res, &mut it.counts.evaluations);
        it.counts.newton_steps += 1;
        let Some((r, new_res)) = trial else {
            if let Some(st) = it.direct.as_mut() {
                // A factorisation of an earlier state may just be too far off: make a new
                // one before shifting.
                st.stale = true;
                if !st.fresh {
                    return Flow::Go;
                }
            }
            if it.mu >= MAX_SHIFT {
                return Flow::Stop;
            }
            it.mu = (10.0 * it.mu).max(1e-2);
            return Flow::Go;
        };
        it.r = r;
        if let Some(st) = it.direct.as_mut() {
            // A step that gained little went through a tangent that changes fast: its
            // factorisation would only take the next inner solve's budget and then be made
            // anew (measured on the whole-meridian sphere growths).
            st.stale = new_res > REUSE_CONTRACTION * it.res;
            st.fresh = false;
        }
        it.mu = if it.mu > 1e-3 { 0.1 * it.mu } else { 0.0 };
        it.scale = self.force_scale();
        if tracing::enabled!(tracing::Level::DEBUG) {
            tracing::debug!(
                "static: Newton step {} (mu {:.0e}): residual {:.3e} -> {:.3e} of {:.3e}, {} evaluations, {} factorisations",
                it.counts.newton_steps,
                it.mu,
                it.res,
                new_res,
                it.scale,
                it.counts.evaluations,
                it.counts.factorisations
            );
        }
        it.res = new_res;
        it.trail.push(new_res);
        let t = &it.trail;
        if t.len() > 5 && new_res > 0.99 * t[t.len() - 6] {
            return Flow::Stop;
        }
        Flow::Go
    }

    /// The Newton direction for the present residual to `goal`, by the direct solver or the
    /// matrix-free one; `Err` says what the iteration does instead (the direct solver lost
    /// to memory: on with the matrix-free one; a failed factorisation: on with a larger
    /// shift, or stop).
    fn newton_direction(&mut self, it: &mut Newton, goal: f64, max_evaluations: usize) -> Result<Dofs, Flow> {
        let Some(st) = it.direct.as_mut() else {
            let setup = newton_cg::CgSetup {
                mask: &it.p.mask,
                rigid: &it.p.rigid,
                mu: it.mu,
                goal,
                length_scale: it.p.length_scale,
                max_evaluations,
            };
            return Ok(self.cg_direction(&it.r, &setup, &mut it.counts.evaluations));
        };
        match self.direct_direction(st, &it.r, goal, it.mu, &mut it.counts.factorisations) {
            Ok(d) => Ok(d),
            Err(FactorError::Memory(e)) => {
                // The factor does not fit: the matrix-free solver needs no factor.
                fallback_warning(&e);
                it.direct = None;
                Err(Flow::Go)
            }
            Err(e) if it.mu < MAX_SHIFT => {
                if tracing::enabled!(tracing::Level::DEBUG) {
                    tracing::debug!("static: factorisation failed at mu {:.0e}: {e}", it.mu);
                }
                it.mu = (10.0 * it.mu).max(1e-2);
                st.stale = true;
                Err(Flow::Go)
            }
            Err(_) => Err(Flow::Stop),
        }
    }

    /// What leaving the free modes out holds: the net unbalanced force and moment (logged at
    /// `debug`).
    fn log_unbalanced(&self, it: &Newton) {
        let e = &self.elements;
        let n = e.len();
        let c = e.position.iter().fold(DVec3::ZERO, |a, x| a + *x) / n as f64;
        let f: DVec3 = e.force.iter().sum();
        let m: DVec3 = (0..n)
            .map(|k| (e.position[k] - c).cross(e.force[k]) + e.torque[k])
            .sum();
        tracing::debug!(
            "static: net unbalanced force ({:.2e}, {:.2e}, {:.2e}) N and moment ({:.2e}, {:.2e}, {:.2e}) N·m held by leaving out {} free modes; residual {:.3e} of {:.3e}",
            f.x,
            f.y,
            f.z,
            m.x,
            m.y,
            m.z,
            it.p.rigid.len(),
            it.res,
            it.scale
        );
    }

    /// The direct solver's symbolic analysis, if one was made.
    pub fn direct_solver_stats(&self) -> Option<DirectStats> {
        self.factors.symbolic.as_ref().map(|s| DirectStats {
            dofs: s.pattern.dofs,
            factor_entries: s.factor_entries,
            factor_bytes: s.factor_bytes(),
            factor_flops: s.factor_flops,
            analysis_s: s.analysis_s,
        })
    }
}
