//! The bevy layer: `SimPlugin` runs a [`crate::runner::Runner`] in `FixedUpdate`; the scene
//! shown, the viewer's command message and the one system that applies it, its options and
//! lessons (plain data and systems, testable headless); the visualiser itself (feature
//! `gui`); and the headless app of the app's own tests.

pub mod command;
pub mod headless;
pub mod lesson;
pub mod message;
pub mod options;
#[cfg(feature = "gui")]
pub mod render;
pub mod scene;
pub mod sim;
#[cfg(feature = "gui")]
pub mod view;

pub use command::{CameraState, CommandPlugin};
pub use headless::{headless_app, headless_viewer};
pub use message::{CameraPreset, ViewerCommand};
pub use options::{ColourBy, ViewOptions};
pub use scene::ViewerScene;
pub use sim::{Playback, SimPlugin, SimSystems, Simulation};
