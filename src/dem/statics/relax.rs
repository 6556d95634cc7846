//! Static equilibrium the slow way, by damped dynamics (physics.md §4: viscous damping with
//! a residual criterion), and the unbalanced-force ratio both it and the reports use as the
//! convergence measure. The loading programme's equilibria use the Newton solver instead.

use crate::dem::elements::Motion;
use crate::dem::params::ViscousDamping;
use crate::dem::world::{Status, World};

/// How a static relaxation ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Relaxation {
    /// steps taken
    pub steps: u64,
    /// largest unbalanced force on a free element over the largest reaction on a held one [-]
    pub residual: f64,
    /// residual below the tolerance
    pub converged: bool,
}

impl World {
    /// The unbalanced-force ratio: the largest |F| on a free element (the free components of
    /// a sliding one) over the largest |F| on a held element [-].
    pub fn residual(&self) -> f64 {
        let e = &self.elements;
        let (mut free, mut held) = (0.0f64, 0.0f64);
        for k in 0..e.len() {
            let f = e.force[k];
            match e.motion[k] {
                Motion::Free => free = free.max(f.length()),
                Motion::Slide { axis, .. } => {
                    let mut g = f;
                    g[axis as usize] = 0.0;
                    free = free.max(g.length());
                    held = held.max(f[axis as usize].abs());
                }
                _ => held = held.max(f.length()),
            }
        }
        if held > 0.0 { free / held } else { free }
    }

    /// Static equilibrium by damped dynamics: runs with viscous damping `rate` [1/s] until the
    /// residual is below `tol`, checking every 50 steps, at most `max_steps` steps. The
    /// damping's dissipation is recorded; the damping setting is restored afterwards.
    pub fn relax(&mut self, rate: f64, tol: f64, max_steps: u64) -> Relaxation {
        let saved = self.params.damping;
        self.params.damping = Some(ViscousDamping { rate });
        let start = self.step;
        let mut residual = self.residual();
        while residual >= tol && self.step - start < max_steps && self.status() == &Status::Running {
            self.run(50);
            residual = self.residual();
        }
        self.params.damping = saved;
        Relaxation {
            steps: self.step - start,
            residual,
            converged: residual < tol,
        }
    }
}
