//! The bevy layer: `SimPlugin` runs a [`crate::runner::Runner`] in `FixedUpdate`; the viewer's
//! commands, options and lessons (plain data and systems, testable headless); the visualiser
//! itself (feature `gui`); and the headless app of the app's own tests.

pub mod command;
pub mod headless;
pub mod lesson;
pub mod options;
#[cfg(feature = "gui")]
pub mod render;
pub mod sim;
#[cfg(feature = "gui")]
pub mod view;

pub use command::{CameraPreset, CameraState, CommandPlugin, ViewerCommand, ViewerScene};
pub use headless::{headless_app, headless_viewer};
pub use options::{ColourBy, ViewOptions};
pub use sim::{Playback, SimPlugin, SimSystems, Simulation};
