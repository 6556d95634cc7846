//! The step a static solve takes along a Newton direction: at most a fifth of a mean radius
//! (0.1 rad) anywhere, halved while it makes the residual worse (four tries); the state is
//! put back where no try descends.

use super::problem::{Dofs, Problem, dot, project};
use crate::dem::integrator::rotate;
use crate::dem::world::World;

/// How many times the step is halved at most.
const TRIES: usize = 4;

impl World {
    /// Takes the step along `d` of problem `p` from a state of residual norm `res` [N] (see
    /// the module header), counting the force evaluations in `evaluations`. Returns the new
    /// residual and its norm, or None when no try descended (the world is then back where it
    /// was).
    pub(super) fn line_search(
        &mut self,
        d: &Dofs,
        p: &Problem,
        res: f64,
        evaluations: &mut usize,
    ) -> Option<(Dofs, f64)> {
        let du = d.iter().map(|v| v[0].length()).fold(0.0, f64::max);
        let dr = d.iter().map(|v| v[1].length()).fold(0.0, f64::max);
        let mut step = (0.2 * p.length_scale / du.max(1e-300))
            .min(0.1 / dr.max(1e-300))
            .min(1.0);
        if tracing::enabled!(tracing::Level::DEBUG) {
            let ku = (0..d.len())
                .max_by(|&a, &b| d[a][0].length().total_cmp(&d[b][0].length()))
                .unwrap_or(0);
            tracing::debug!(
                "static: direction: largest translation {du:.3e} m (element {ku} at {:?}), rotation {dr:.3e} rad; step {step:.3e}",
                self.elements.position[ku]
            );
        }
        let saved_x = self.elements.position.clone();
        let saved_q = self.elements.orientation.clone();
        for _ in 0..TRIES {
            for (k, v) in d.iter().enumerate() {
                self.elements.position[k] = saved_x[k] + step * v[0];
                self.elements.orientation[k] = rotate(saved_q[k], v[1], step);
            }
            self.compute_forces();
            *evaluations += 1;
            let mut trial = self.masked_loads(&p.mask);
            project(&mut trial, &p.rigid);
            let new_res = dot(&trial, &trial).sqrt();
            if new_res < res {
                return Some((trial, new_res));
            }
            step *= 0.5;
        }
        self.elements.position = saved_x;
        self.elements.orientation = saved_q;
        self.compute_forces();
        None
    }
}
