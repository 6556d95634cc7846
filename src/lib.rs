//! shellcrack: Discrete Element simulation of the dynamic fracture of thin hollow spheres.
//!
//! Elements (rigid spheres) are linked by cohesive Euler–Bernoulli beams; the solver core
//! ([`dem`]) knows nothing about bevy or files. Scenes ([`scene`]) describe a run in RON;
//! [`runner`] steps a scene's world through its programme with recorders (batch runs, no
//! bevy); [`app`] runs the same runner inside a bevy ECS app (feature `app`), with a window (feature
//! `gui`). Without `app` no bevy is built: the Python module (`python/`) links that core.

#[cfg(feature = "app")]
pub mod app;
pub mod dem;
pub mod error;
pub mod fracture;
pub mod geometry;
pub mod input;
pub mod interrupt;
pub mod material;
pub mod math;
pub mod memory;
pub mod output;
pub mod runner;
pub mod scene;
pub mod studies;

pub use error::Error;
