//! The step's parameters, in one struct with `Default` (as rapier's `IntegrationParameters`):
//! the time step and the stability bound it is a fraction of, the damping of the dynamic
//! stages, and how static solves are made.

use serde::{Deserialize, Serialize};

/// The default time-step safety factor: `dt = 0.3 Δt_c` (the scenes' default too).
pub const DEFAULT_SAFETY: f64 = 0.3;

/// The default relative regularisation of the direct solver's factorised matrix (see
/// `statics::direct`; [`StaticSettings::regularisation`]). Well above f32's rounding (6e-8),
/// so that a direction nothing resists gives a clean pivot.
pub const REGULARISATION: f64 = 1e-6;

/// The most force evaluations one static equilibrium of a loading programme may take.
pub const MAX_STATIC_EVALUATIONS: usize = 1_000_000;

/// How a world steps and solves.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepParams {
    /// time step h [s]
    pub dt: f64,
    /// critical time step estimate Δt_c [s] (`timestep::critical_dt`, shortened by platen
    /// contacts)
    pub dt_critical: f64,
    /// time-step safety factor, `dt = safety · Δt_c` [-]
    pub safety: f64,
    /// global viscous damping, if any (the loading programme sets it per stage)
    pub damping: Option<ViscousDamping>,
    /// how static solves are made
    pub statics: StaticSettings,
}

impl Default for StepParams {
    fn default() -> Self {
        Self {
            dt: f64::INFINITY,
            dt_critical: f64::INFINITY,
            safety: DEFAULT_SAFETY,
            damping: None,
            statics: StaticSettings::default(),
        }
    }
}

impl StepParams {
    /// The parameters of a world whose stability bound is `dt_critical` [s], stepped at
    /// `safety` of it.
    pub fn at(dt_critical: f64, safety: f64) -> Self {
        Self {
            dt: safety * dt_critical,
            dt_critical,
            safety,
            ..Self::default()
        }
    }

    /// Sets a new stability bound [s], and the time step `safety` of it.
    pub fn set_critical(&mut self, dt_critical: f64) {
        self.dt_critical = dt_critical;
        self.dt = self.safety * dt_critical;
    }
}

/// Global viscous damping, applied as an exact decay `v ← v e^{−α h/2}` in each half kick;
/// the kinetic energy it removes is recorded.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ViscousDamping {
    /// decay rate α [1/s]
    pub rate: f64,
}

/// How each Newton step of a static solve is solved.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum StaticSolver {
    /// assembled tangent, sparse Cholesky (see `statics`)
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
    /// diagonal)` on every free dof (see `statics::direct`). The equilibrium does not depend
    /// on it (the iteration stops on the true residual); `tests/statics.rs` measures G_I0 at
    /// 1e-6 and 1e-4.
    pub regularisation: f64,
}

impl Default for StaticSettings {
    fn default() -> Self {
        Self {
            solver: StaticSolver::Direct,
            regularisation: REGULARISATION,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_is_the_safety_share_of_the_bound() {
        let mut p = StepParams::at(2e-7, 0.25);
        assert_eq!((p.dt, p.dt_critical, p.safety), (0.25 * 2e-7, 2e-7, 0.25));
        p.set_critical(1e-7);
        assert_eq!(p.dt, 0.25 * 1e-7);
        let d = StepParams::default();
        assert!(d.dt.is_infinite() && d.damping.is_none() && d.statics.solver == StaticSolver::Direct);
    }
}
