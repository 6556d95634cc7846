//! The direct solver's part of a Newton step on the assembled tangent: the symbolic analysis
//! shared across solves, the factorisation reused while it still contracts the residual fast
//! and made anew when it does not (pinning the free rigid modes so that the factorised matrix
//! is definite), and GMRES preconditioned by it.

use super::direct::{FactorError, Numeric, Symbolic};
use super::krylov;
use super::problem::{Dofs, from_dof_vector, to_dof_vector};
use super::tangent::{FreeMask, Pattern, Tangent};
use crate::dem::world::World;
use std::sync::Arc;

/// A factorisation's multiply-adds run about this many times faster than those of the
/// triangular solves of a GMRES iteration (dense kernels against memory-bound sweeps;
/// measured on the crack spheres, 2-core machine). A factorisation of an earlier
/// configuration may take as many inner iterations as a new factorisation costs.
const FACTOR_SPEED_OVER_SOLVE: f64 = 40.0;

/// GMRES restart length and iteration limit of the inner solve.
const GMRES_RESTART: usize = 40;
const GMRES_MAX_ITERATIONS: usize = 200;

/// The direct solver's state during one solve.
pub(super) struct DirectState {
    symbolic: Arc<Symbolic>,
    numeric: Option<Arc<Numeric>>,
    /// refactorise before the next step (none yet, a slow contraction, a failed step)
    pub(super) stale: bool,
    /// the factorisation is of the current configuration
    pub(super) fresh: bool,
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
    /// The tangent stiffness of the world now on the pattern `p`.
    fn tangent(&self, p: &Pattern) -> Tangent {
        Tangent::assemble(&self.elements, &self.beams, &self.platens, self.time, p)
    }

    /// The direct solver's symbolic analysis for the free components `free`: the shared one
    /// when it fits, otherwise a new one (then shared by this world and its later copies).
    pub(super) fn direct_state(&mut self, free: Vec<FreeMask>, rigid: &[Dofs]) -> Result<DirectState, FactorError> {
        let fits = |s: &Symbolic| s.pattern.free == free && s.pattern.beam_block.len() == self.beams.len();
        let symbolic = match &self.factors.symbolic {
            Some(s) if fits(s) => s.clone(),
            _ => {
                let pattern = Pattern::new(&self.beams, free);
                let t = self.tangent(&pattern);
                let s = Arc::new(Symbolic::new(pattern, &t)?);
                self.factors.symbolic = Some(s.clone());
                s
            }
        };
        let numeric = self
            .factors
            .numeric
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
    pub(super) fn direct_direction(
        &mut self,
        st: &mut DirectState,
        r: &Dofs,
        goal: f64,
        mu: f64,
        factorisations: &mut usize,
    ) -> Result<Dofs, FactorError> {
        let debug = tracing::enabled!(tracing::Level::DEBUG);
        let clock = std::time::Instant::now();
        let t = self.tangent(&st.symbolic.pattern);
        if st.stale
            || st
                .numeric
                .as_ref()
                .is_none_or(|n| n.shift < self.params.statics.regularisation + mu)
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
            self.params.statics.regularisation + mu,
            pins,
            &st.modes,
        )?);
        *factorisations += 1;
        self.factors.numeric = Some(n.clone());
        st.numeric = Some(n);
        st.stale = false;
        st.fresh = true;
        Ok(())
    }
}
