//! What a batch run keeps as it goes, one file per recorder: the progress bar
//! ([`progress`]), the VTK series ([`vtk`]), the streamed CSV files ([`stream`]) and the
//! checkpoints ([`checkpoint`]). [`Recorders::of`] is the one place that builds the list from
//! the scene's `record` section and the run's options.

pub mod checkpoint;
pub mod progress;
pub mod stream;
pub mod vtk;

use crate::error::Error;
use crate::output::vtk::VtkFormat;
use crate::runner::options::HeadlessOptions;
use crate::runner::run::{Recorder, Runner};
use crate::scene::schema::CheckpointEvery;
use checkpoint::Checkpointer;
use progress::ProgressRecorder;
use stream::StreamRecorder;
use vtk::VtkRecorder;

/// The recorders of one batch run.
pub struct Recorders {
    /// the progress bar (hidden when not asked for)
    pub progress: ProgressRecorder,
    /// the VTK series, when the scene asks for one and the run has a folder for it
    pub vtk: Option<VtkRecorder>,
    /// `energies.csv` and `platens.csv` as the rows come
    pub stream: Option<StreamRecorder>,
    /// the checkpoints
    pub checkpoints: Option<Checkpointer>,
}

impl Recorders {
    /// The recorders of a run of `total` steps of the runner `sim` (resumed from a checkpoint
    /// when `resumed`): a VTK frame every `vtk.0` steps in the format `vtk.1`, and checkpoints `checkpoint_every`
    /// so often (the scene's `record` section), where `opts` gives them folders. A new VTK
    /// series writes its first frame now; a resumed one reads back the frames it has.
    pub fn of(
        sim: &Runner,
        total: u64,
        vtk: Option<(u64, VtkFormat)>,
        checkpoint_every: CheckpointEvery,
        opts: &HeadlessOptions,
        resumed: bool,
    ) -> Self {
        let step = sim.world.step;
        let vtk = match (vtk, &opts.vtk_dir) {
            (Some((every, format)), Some(dir)) if resumed => {
                Some(VtkRecorder::resume(dir.clone(), every, format, step))
            }
            (Some((every, format)), Some(dir)) => {
                let mut v = VtkRecorder::new(dir.clone(), every, format, step);
                v.frame(&sim.world);
                Some(v)
            }
            _ => None,
        };
        let stream = opts
            .stream_dir
            .as_ref()
            .map(|dir| StreamRecorder::create(dir, sim.world.platens.len()));
        let checkpoints = opts
            .checkpoint
            .as_ref()
            .map(|c| Checkpointer::new(c.clone(), checkpoint_every, step));
        Self {
            progress: ProgressRecorder::new(opts.progress, total),
            vtk,
            stream,
            checkpoints,
        }
    }

    /// Whether one of them could not write (the run stops there).
    pub fn failed(&self) -> bool {
        self.vtk.as_ref().is_some_and(|v| v.error.is_some())
            || self.stream.as_ref().is_some_and(|s| s.error.is_some())
            || self.checkpoints.as_ref().is_some_and(|c| c.error.is_some())
    }

    /// The first write error of any of them: the checkpoint's, the CSV files', the VTK
    /// series'.
    pub fn take_failure(&mut self) -> Option<Error> {
        let c = self.checkpoints.as_mut().and_then(|c| c.error.take());
        let s = self.stream.as_mut().and_then(|s| s.error.take());
        let v = self.vtk.as_mut().and_then(|v| v.error.take());
        c.or(s).or(v)
    }

    /// All of them, for [`Runner::advance_recording`].
    pub fn list(&mut self) -> Vec<&mut dyn Recorder> {
        let mut out: Vec<&mut dyn Recorder> = vec![&mut self.progress];
        if let Some(v) = self.vtk.as_mut() {
            out.push(v);
        }
        if let Some(s) = self.stream.as_mut() {
            out.push(s);
        }
        if let Some(c) = self.checkpoints.as_mut() {
            out.push(c);
        }
        out
    }
}
