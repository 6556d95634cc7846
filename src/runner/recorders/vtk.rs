//! The VTK series recorder: the state as `states/state_<step>.vtu` every so many steps and
//! at the end of each dynamic stage, collected in `states.pvd`; a resumed run reads its
//! frames back from the collection.

use crate::dem::World;
use crate::output::vtk::VtkFormat;
use crate::runner::run::{Recorder, Runner, When};

/// Writes the state as a VTK series (`states.pvd` and `states/`) every so many steps and at
/// the end of each dynamic stage.
#[derive(Debug)]
pub struct VtkRecorder {
    /// output folder (gets `states.pvd` and `states/`)
    pub dir: std::path::PathBuf,
    /// a frame every this many steps
    pub every: u64,
    /// how the files hold their arrays
    pub format: VtkFormat,
    /// frames written: (time [s], file relative to `dir`)
    pub frames: Vec<(f64, String)>,
    /// the first write error, if any
    pub error: Option<crate::error::Error>,
    /// the step of the next frame
    next: u64,
}

impl VtkRecorder {
    /// A recorder writing into `dir` every `every` steps in `format`, the next frame after
    /// step `step`.
    pub fn new(dir: std::path::PathBuf, every: u64, format: VtkFormat, step: u64) -> Self {
        let every = every.max(1);
        Self {
            dir,
            every,
            format,
            frames: Vec::new(),
            error: None,
            next: (step / every + 1) * every,
        }
    }

    /// The recorder of a run resumed at step `step` in `dir`: the frames it wrote up to that
    /// step, read back from its `states.pvd`, and the next after it.
    pub fn resume(dir: std::path::PathBuf, every: u64, format: VtkFormat, step: u64) -> Self {
        let mut v = Self::new(dir, every, format, step);
        let text = std::fs::read_to_string(v.dir.join("states.pvd")).unwrap_or_default();
        v.frames = text
            .lines()
            .filter_map(pvd_frame)
            .filter(|(_, s, _)| *s <= step)
            .map(|(t, _, f)| (t, f))
            .collect();
        v
    }

    /// Writes the frame of the world's current step (once per step) and the collection.
    pub fn frame(&mut self, w: &World) {
        self.next = (w.step / self.every + 1) * self.every;
        let name = format!("states/state_{:08}.vtu", w.step);
        if self.error.is_some() || self.frames.last().is_some_and(|f| f.1 == name) {
            return;
        }
        let (file, pvd) = (self.dir.join(&name), self.dir.join("states.pvd"));
        let r = std::fs::create_dir_all(self.dir.join("states"))
            .and_then(|_| crate::output::vtk::write_state_vtu(&file, w, self.format))
            .map_err(crate::error::Error::write(&file))
            .and_then(|_| {
                self.frames.push((w.time, name.clone()));
                crate::output::vtk::write_pvd(&pvd, &self.frames).map_err(crate::error::Error::write(&pvd))
            });
        if let Err(e) = r {
            self.error = Some(e);
        }
    }
}

/// A frame of a `states.pvd` line as [`crate::output::vtk::write_pvd`] writes it: (time [s],
/// step, file).
fn pvd_frame(line: &str) -> Option<(f64, u64, String)> {
    let attr = |name: &str| {
        let start = line.find(&format!("{name}=\""))? + name.len() + 2;
        let len = line[start..].find('"')?;
        Some(&line[start..start + len])
    };
    let file = attr("file")?;
    let step = file.strip_prefix("states/state_")?.strip_suffix(".vtu")?.parse().ok()?;
    Some((attr("timestep")?.parse().ok()?, step, file.to_string()))
}

impl Recorder for VtkRecorder {
    fn next_step(&self) -> Option<u64> {
        Some(self.next)
    }
    fn at_stage_ends(&self) -> bool {
        true
    }
    fn see(&mut self, r: &Runner, when: When) {
        if when == When::Step {
            self.frame(&r.world);
        }
    }
}
