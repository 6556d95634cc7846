//! Material: wave speeds from elastic constants, and the calibration of beam parameters
//! against target macroscopic E and ν (of the bulk, or of a thin wall).

pub mod calibration;
pub mod lattice_waves;
pub mod wall;
pub mod wave;

pub use wave::{WaveSpeeds, rayleigh_ratio, viktorov_ratio, wave_speeds};
