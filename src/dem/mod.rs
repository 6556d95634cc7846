//! The solver core: elements, beams, the beam law, time integration and energies. No bevy, no
//! file I/O.

#[cfg(target_arch = "x86_64")]
mod avx;
pub mod beam_law;
pub mod beams;
pub mod crack;
pub mod elements;
pub mod energy;
pub mod face_contact;
pub mod forces;
pub mod integrator;
pub mod lanes;
mod passes;
pub mod platens;
pub mod program;
pub mod real;
pub mod statics;
pub mod timestep;
pub mod world;

pub use beam_law::{BeamLoad, BeamStiffness, StrainEnergy, axial_stress, beam_load, max_normal_stress};
pub use beams::{BeamId, BeamMaterial, BeamSet};
pub use crack::{Crack, CrackPath, Fronts, release_factor};
pub use elements::{ElementId, ElementSet, Motion};
pub use energy::{BalanceTracker, Energies, Flows};
pub use platens::Platen;
pub use program::{Action, Program};
pub use statics::{StaticSettings, StaticSolve, StaticSolver};
pub use world::{Blowup, Relaxation, StageTimes, Status, ViscousDamping, World};
