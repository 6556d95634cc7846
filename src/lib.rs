//! shellcrack: Discrete Element simulation of the dynamic fracture of thin hollow spheres.
//!
//! Elements (rigid spheres) are linked by cohesive Euler–Bernoulli beams; the solver core
//! ([`dem`]) knows nothing about bevy or files. Scenes ([`scene`]) describe a run in RON;
//! [`app`] runs the solver inside a bevy ECS app, headless or (feature `gui`) with a window.

pub mod app;
pub mod bench;
pub mod bench_static;
pub mod correct;
pub mod dem;
pub mod error;
pub mod fracture;
pub mod geometry;
pub mod material;
pub mod memory;
pub mod output;
pub mod report;
pub mod scene;
pub mod sweep;

pub use error::Error;
