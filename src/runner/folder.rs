//! A run into an output folder, as `shellcrack run` and the Python module make it: the folder
//! held (its lock) and prepared, the resolved scene written beside the results before anything
//! runs, checkpoints into it, the state's VTK series and the energy rows streamed into it, and
//! the results written at the end.

use super::batch::{RunOutcome, run_headless_from};
use super::options::{Checkpointing, HeadlessOptions};
use super::run::SavedState;
use crate::error::Result;
use crate::output::lock::{FolderLock, LockMode, lock_folder};
use crate::output::{Provenance, prepare_output_dir, write_atomic};
use crate::scene::{Built, LoadedScene};
use std::path::{Path, PathBuf};

/// An output folder held by one run, with what its results are of.
#[derive(Debug)]
pub struct RunFolder {
    /// the folder
    pub dir: PathBuf,
    /// where and of what the checkpoints are
    pub checkpointing: Checkpointing,
    /// what made the results (written into `summary.json`)
    pub provenance: Provenance,
    /// the folder's lock, held while this value lives
    _lock: FolderLock,
}

impl RunFolder {
    /// Holds `dir` (a second run on it is refused), prepares it (a non-empty folder is refused
    /// unless `force`, which removes this program's files from it) and writes `scene.ron`,
    /// the scene `loaded` (read from `scene_file`) with its overrides applied.
    pub fn create(dir: &Path, force: bool, scene_file: &Path, loaded: &LoadedScene) -> Result<Self> {
        let lock = lock_folder(dir, LockMode::Exclusive)?;
        prepare_output_dir(dir, force)?;
        let provenance = Provenance::now(scene_file);
        let checkpointing = Checkpointing::of(dir, scene_file, loaded)?;
        let resolved = dir.join("scene.ron");
        write_atomic(&resolved, &(checkpointing.scene.clone() + "\n")).map_err(crate::Error::write(&resolved))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            checkpointing,
            provenance,
            _lock: lock,
        })
    }

    /// A folder already held and prepared (a resumed run's: `lock` on `dir`), with its
    /// checkpoints and provenance as given.
    pub fn held(lock: FolderLock, checkpointing: Checkpointing, provenance: Provenance) -> Self {
        Self {
            dir: lock.dir.clone(),
            checkpointing,
            provenance,
            _lock: lock,
        }
    }

    /// Runs `built` (from `resume` when given) to its end into the folder, and writes its
    /// results there (`energies.csv`, `platens.csv`, `fracture.csv`, `summary.json` with the
    /// provenance, the VTK series and checkpoints as the scene asks). The outcome says how the
    /// run ended (`summary.status`); an output that could not be written is the error.
    pub fn run(&self, built: Built, resume: Option<SavedState>, progress: bool) -> Result<RunOutcome> {
        let mut outcome = run_headless_from(
            built,
            resume,
            &HeadlessOptions {
                progress,
                vtk_dir: Some(self.dir.clone()),
                stream_dir: Some(self.dir.clone()),
                checkpoint: Some(self.checkpointing.clone()),
                ..Default::default()
            },
        );
        outcome.summary.provenance = Some(self.provenance.clone());
        outcome.write(&self.dir)?;
        Ok(outcome)
    }
}
