//! `Energies`: the state energies and the cumulative energy flows of a run, and the balance.
//!
//! Balance: `T + U + U_contact + D_crack + D_damping − W_ext` is constant for an exact integration; its
//! drift from the start, over the run's largest `T + U`, is the balance error.

use super::beam_law::StrainEnergy;
use serde::Serialize;

/// Cumulative energy flows since the start of the run [J].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct Flows {
    /// work done on the system by prescribed motions (and, later, platens) [J]
    pub external_work: f64,
    /// energy removed by damping [J]
    pub damping: f64,
    /// energy removed by releasing beams (crack energy D) [J]
    pub crack: f64,
    /// of it, removed from beams shorter than their rest length (path beams in compression,
    /// as near a squeezed pole), their whole energy [J]
    pub crack_compressive: f64,
    /// of that, the axial part: the energy of the compressive axial force alone, which a
    /// frictionless contact between the released faces would keep to first order [J]
    pub crack_axial_compressive: f64,
}

/// One snapshot of all energies [J].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct Energies {
    /// translational kinetic energy `Σ ½ m v²` [J]
    pub kinetic_translational: f64,
    /// rotational kinetic energy `Σ ½ I ω²` [J]
    pub kinetic_rotational: f64,
    /// beam strain energy by mode [J]
    pub strain_axial: f64,
    /// [J]
    pub strain_bending: f64,
    /// [J]
    pub strain_torsion: f64,
    /// platen contact (penalty) energy [J]
    pub contact: f64,
    /// cumulative external work [J]
    pub external_work: f64,
    /// cumulative damping dissipation [J]
    pub damping: f64,
    /// cumulative crack (release) energy [J]
    pub crack: f64,
}

impl Energies {
    /// Builds the snapshot from its parts.
    pub fn new(kinetic: (f64, f64), strain: StrainEnergy, flows: Flows) -> Self {
        Self {
            kinetic_translational: kinetic.0,
            kinetic_rotational: kinetic.1,
            strain_axial: strain.axial,
            strain_bending: strain.bending,
            strain_torsion: strain.torsion,
            contact: 0.0,
            external_work: flows.external_work,
            damping: flows.damping,
            crack: flows.crack,
        }
    }

    /// Kinetic energy `T` [J].
    pub fn kinetic(&self) -> f64 {
        self.kinetic_translational + self.kinetic_rotational
    }

    /// Strain energy `U` [J].
    pub fn strain(&self) -> f64 {
        self.strain_axial + self.strain_bending + self.strain_torsion
    }

    /// `T + U + U_contact + D_crack + D_damping − W_ext` [J]: constant for an exact integration.
    pub fn balance(&self) -> f64 {
        self.kinetic() + self.strain() + self.contact + self.crack + self.damping - self.external_work
    }
}

/// Tracks the balance error over a run.
#[derive(Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct BalanceTracker {
    initial: Option<f64>,
    /// largest `T + U` seen [J]
    pub scale: f64,
    /// largest |balance − initial balance| seen [J]
    pub max_drift: f64,
    /// last |balance − initial balance| [J]
    pub last_drift: f64,
}

impl BalanceTracker {
    /// Records one snapshot.
    pub fn record(&mut self, e: &Energies) {
        let b = e.balance();
        let b0 = *self.initial.get_or_insert(b);
        self.scale = self
            .scale
            .max(e.kinetic() + e.strain() + e.contact)
            .max(e.external_work.abs());
        self.last_drift = (b - b0).abs();
        self.max_drift = self.max_drift.max(self.last_drift);
    }

    /// Largest relative balance error so far [-].
    pub fn relative_error(&self) -> f64 {
        if self.scale > 0.0 {
            self.max_drift / self.scale
        } else {
            0.0
        }
    }

    /// Current relative balance error [-].
    pub fn current_relative_error(&self) -> f64 {
        if self.scale > 0.0 {
            self.last_drift / self.scale
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balance_by_hand() {
        let e = Energies::new(
            (1.0, 0.5),
            StrainEnergy {
                axial: 2.0,
                bending: 0.25,
                torsion: 0.25,
            },
            Flows {
                external_work: 3.0,
                damping: 0.5,
                crack: 1.0,
                crack_compressive: 0.2,
                crack_axial_compressive: 0.1,
            },
        );
        // 1.5 + 2.5 + 1 + 0.5 − 3 = 2.5
        assert_eq!(e.balance(), 2.5);
        let mut t = BalanceTracker::default();
        t.record(&e);
        let mut e2 = e;
        e2.kinetic_translational += 0.04;
        t.record(&e2);
        assert!((t.relative_error() - 0.04 / 4.04).abs() < 1e-15);
    }
}
