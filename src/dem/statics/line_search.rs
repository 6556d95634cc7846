//! The step a static solve takes along a Newton direction: at most a mean radius (half a
//! radian) anywhere, halved while it makes the residual worse (six tries, down to a
//! thirty-second of it); the state is put back where no try descends.

use super::problem::{Dofs, Problem, dot, project};
use crate::dem::integrator::rotate;
use crate::dem::world::World;

/// The largest translation of a first try, in mean element radii [-], and its largest
/// rotation [rad]. A fifth of a radius and 0.1 rad before: on the whole-meridian sphere
/// growths the elements at the released faces, which move a tenth of a millimetre in an
/// increment, then held every Newton step to a quarter of its length, and each growth
/// equilibrium took twice as many factorisations (measured: `sphere_rt043`, 2 through).
const MAX_TRANSLATION: f64 = 1.0;
const MAX_ROTATION: f64 = 0.5;

/// How many steps are tried, each half the last.
const TRIES: usize = 6;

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
        let mut step = (MAX_TRANSLATION * p.length_scale / du.max(1e-300))
            .min(MAX_ROTATION / dr.max(1e-300))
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
