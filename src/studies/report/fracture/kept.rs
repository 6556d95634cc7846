//! What a series keeps as it goes, so that a report cut off (a signal, a kill, a crash)
//! resumes where it stopped (`report fracture --resume`): in `DIR/series/<key>/`, the stages
//! before the crack as they run (`preload/checkpoint.bin`: between two steps of a static
//! squeeze too, which may take minutes each) and the state at the crack's start once they
//! have (`preload/done.bin`), each speed's crack run as it runs (its runner's checkpoints,
//! `v<speed>/checkpoint.bin`, every few minutes and when stopped) and once it has ended
//! (`v<speed>/done.bin`), and the quasi-static growth after each equilibrium
//! (`growth/checkpoint.bin`), all in the checkpoints' checksummed format. A
//! state is taken up only by the plan that made it: the scene, its overrides and, for a
//! speed, how long its crack runs and the speed itself, so that a changed speed list keeps
//! the speeds it still has. The folder goes once the series is saved whole.

use crate::error::{Error, Result};
use crate::fracture::GrowthState;
use crate::runner::recorders::checkpoint::{self, CHECKPOINT_FILE};
use crate::runner::{Checkpointing, Runner, SavedState};
use std::path::{Path, PathBuf};

/// A crack run's state once it ended, beside its checkpoint.
const DONE_FILE: &str = "done.bin";

/// How often a kept crack run writes its checkpoint [minutes].
pub(super) const CHECKPOINT_MINUTES: f64 = 5.0;

/// The folder a series keeps its states in, and whether states found there are taken up.
#[derive(Clone, Debug)]
pub struct Keep {
    /// `DIR/series/<key>`
    pub dir: PathBuf,
    /// take up what an earlier, cut-off run of the same plan kept (`--resume`); otherwise it
    /// is overwritten
    pub resume: bool,
}

impl Keep {
    /// The folder of the series `key` in the report folder `dir`.
    pub fn of(dir: &Path, key: &str, resume: bool) -> Self {
        Self {
            dir: dir.join("series").join(key),
            resume,
        }
    }

    /// The folder of the state at the crack's start.
    fn preload_dir(&self) -> PathBuf {
        self.dir.join("preload")
    }

    /// The folder of the crack run at `v`/c_R.
    pub(super) fn speed_dir(&self, v: f64) -> PathBuf {
        self.dir.join(format!("v{v}"))
    }

    /// The stages before the crack as a run of the plan `id` kept them: done (`Done`, the
    /// state at the crack's start) or as far as they got (`Running`).
    pub(super) fn preload(&self, id: &Identity) -> Option<Kept> {
        self.kept_in(&self.preload_dir(), id)
    }

    /// Keeps the state at the crack's start.
    pub(super) fn keep_preload(&self, id: &Identity, sim: &Runner) -> Result<()> {
        self.keep_done_in(&self.preload_dir(), id, sim)
    }

    /// Where the stages before the crack (of the plan `id`) write their checkpoints.
    pub(super) fn preload_checkpointing(&self, id: &Identity) -> Result<Checkpointing> {
        Self::checkpointing_in(&self.preload_dir(), id)
    }

    /// Where the crack run at `v` (of the plan `id`) writes its checkpoints.
    pub(super) fn checkpointing(&self, v: f64, id: &Identity) -> Result<Checkpointing> {
        Self::checkpointing_in(&self.speed_dir(v), id)
    }

    fn checkpointing_in(dir: &Path, id: &Identity) -> Result<Checkpointing> {
        std::fs::create_dir_all(dir).map_err(Error::write(dir))?;
        Ok(Checkpointing {
            dir: dir.to_path_buf(),
            scene_file: id.file.clone(),
            scene: id.text.clone(),
        })
    }

    /// The crack run at `v` of the plan `id` as it ended (`Done`), or as far as it got
    /// (`Running`).
    pub(super) fn speed(&self, v: f64, id: &Identity) -> Option<Kept> {
        self.kept_in(&self.speed_dir(v), id)
    }

    /// Keeps the crack run at `v` of the plan `id` once it ended.
    pub(super) fn keep_done(&self, v: f64, id: &Identity, sim: &Runner) -> Result<()> {
        self.keep_done_in(&self.speed_dir(v), id, sim)
    }

    /// Where the quasi-static growth keeps its last equilibrium.
    fn growth_path(&self) -> PathBuf {
        self.dir.join("growth").join(CHECKPOINT_FILE)
    }

    /// The quasi-static growth of the plan `id` as far as a run cut off got.
    pub(super) fn growth(&self, id: &Identity) -> Option<GrowthState> {
        self.take(&self.growth_path(), &id.text)
    }

    /// Keeps the quasi-static growth of the plan `id` as far as it got (after each equilibrium:
    /// one takes up to a minute and a half at 2 through).
    pub(super) fn keep_growth(&self, id: &Identity, state: &GrowthState) -> Result<()> {
        let path = self.growth_path();
        let dir = path.parent().expect("in a folder");
        std::fs::create_dir_all(dir).map_err(Error::write(dir))?;
        let header = checkpoint::Header::of_this_build(&id.file, &id.text, state.points.len() as u64, state.world.time);
        checkpoint::write_state(&path, &header, state)
    }

    /// What `dir` keeps of a run of the plan `id`: its end, else its last checkpoint.
    fn kept_in(&self, dir: &Path, id: &Identity) -> Option<Kept> {
        if let Some(s) = self.take(&dir.join(DONE_FILE), &id.text) {
            return Some(Kept::Done(s));
        }
        self.take(&dir.join(CHECKPOINT_FILE), &id.text).map(Kept::Running)
    }

    /// Keeps in `dir` the end of a run of the plan `id` (written as a checkpoint, then renamed,
    /// so that a run cut off while writing leaves the last checkpoint whole).
    fn keep_done_in(&self, dir: &Path, id: &Identity, sim: &Runner) -> Result<()> {
        std::fs::create_dir_all(dir).map_err(Error::write(dir))?;
        checkpoint::write(dir, &id.file, &id.text, sim)?;
        let (from, to) = (dir.join(CHECKPOINT_FILE), dir.join(DONE_FILE));
        std::fs::rename(&from, &to).map_err(Error::write(&to))
    }

    /// Removes the folder (the series is saved whole).
    pub(super) fn remove(&self) -> Result<()> {
        match std::fs::remove_dir_all(&self.dir) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Error::write(&self.dir)(e)),
            _ => Ok(()),
        }
    }

    /// The state in `path` when resuming and its header names `identity`; a damaged file or
    /// another plan's is not taken up (it is run again and overwritten).
    fn take<T: serde::de::DeserializeOwned>(&self, path: &Path, identity: &str) -> Option<T> {
        if !self.resume || !path.is_file() {
            return None;
        }
        match checkpoint::read_state::<T>(path) {
            Ok((h, s)) if h.scene == identity => Some(s),
            Ok(_) => None,
            Err(e) => {
                tracing::warn!("{e}: run again");
                None
            }
        }
    }
}

/// A crack run kept.
pub(super) enum Kept {
    /// it ended in this state
    Done(SavedState),
    /// it got this far (its last checkpoint)
    Running(SavedState),
}

/// What a kept state is of: the scene file (for the header) and the text of everything the
/// state depends on (the series says what: `series::preload_identity`, `speed_identity`).
pub(super) struct Identity {
    /// the scene file, as the plan names it
    pub file: String,
    /// what the state depends on, written out
    pub text: String,
}
