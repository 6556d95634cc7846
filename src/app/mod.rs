//! The bevy layer: `SimPlugin` runs a [`crate::runner::Runner`] in `FixedUpdate`, under the
//! visualiser (feature `gui`) or in the headless app of the app's own tests.

pub mod headless;
#[cfg(feature = "gui")]
pub mod render;
pub mod sim;
#[cfg(feature = "gui")]
pub mod view;

pub use headless::headless_app;
pub use sim::{Playback, SimPlugin, SimSystems, Simulation};
