//! Running a scene without bevy: the [`Runner`] that steps a world through its loading
//! programme in chunks and shows the state to its recorders ([`run`]), the recorders
//! themselves, one file each ([`recorders`]), how a batch run is made ([`options`]), and the
//! batch run that `run`, `sweep`, `report` and `bench --static` use ([`batch`]), and a run
//! into an output folder as `run` and the Python module make it ([`folder`]). The ECS app
//! wraps the same runner (`app::Simulation`).

pub mod batch;
pub mod folder;
pub mod options;
pub mod recorders;
pub mod run;

pub use batch::{RunOutcome, chunk_steps, run_headless, run_headless_from, summarise};
pub use folder::RunFolder;
pub use options::{Checkpointing, HeadlessOptions};
pub use recorders::vtk::VtkRecorder;
pub use run::{Recorder, Runner, SavedState, When};
