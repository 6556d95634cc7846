//! The bevy layer: `SimPlugin` runs the DEM step in `FixedUpdate`, headless or under the
//! visualiser (feature `gui`).

pub mod checkpoint;
pub mod headless;
#[cfg(feature = "gui")]
pub mod render;
pub mod sim;
#[cfg(feature = "gui")]
pub mod view;

pub use headless::{Checkpointing, HeadlessOptions, RunOutcome, run_headless, run_headless_from};
pub use sim::{Playback, SimPlugin, Simulation};
