//! How a batch run is made: what it records and where, and where its checkpoints go.

use std::path::Path;

/// How to run.
#[derive(Clone, Debug, Default)]
pub struct HeadlessOptions {
    /// draw a progress bar on the terminal
    pub progress: bool,
    /// where to write the VTK series a scene asks for (`record.vtk_every`); none: not written
    pub vtk_dir: Option<std::path::PathBuf>,
    /// leave out the quasi-static growth that gives G_I0 (the fracture result then has G_ID
    /// only), for runs whose G_I0 is computed once for several (`fracture::analyse_shared`)
    pub skip_quasi_static: bool,
    /// write `energies.csv` (and `platens.csv`) here as the rows are recorded
    pub stream_dir: Option<std::path::PathBuf>,
    /// write checkpoints (as the scene's `record.checkpoint` says, and when interrupted)
    pub checkpoint: Option<Checkpointing>,
    /// stop once this step is reached, as if interrupted (a checkpoint is written there)
    pub stop_at_step: Option<u64>,
}

/// Where and of what a run writes its checkpoints.
#[derive(Clone, Debug, Default)]
pub struct Checkpointing {
    /// the output folder (gets `checkpoint.bin`)
    pub dir: std::path::PathBuf,
    /// the scene file, absolute (for the header: relative paths in the scene are relative to
    /// it, wherever a resumed run is started from)
    pub scene_file: String,
    /// the resolved scene, RON (for the header)
    pub scene: String,
}

impl Checkpointing {
    /// Checkpoints into `dir` of the scene `loaded` (overrides applied), read from
    /// `scene_file`.
    pub fn of(dir: &Path, scene_file: &Path, loaded: &crate::scene::LoadedScene) -> crate::error::Result<Self> {
        let scene = ron::ser::to_string_pretty(&loaded.scene, ron::ser::PrettyConfig::default())
            .map_err(|e| crate::Error::Other(format!("cannot write the resolved scene: {e}")))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            scene_file: std::path::absolute(scene_file)
                .unwrap_or_else(|_| scene_file.to_path_buf())
                .display()
                .to_string(),
            scene,
        })
    }
}
