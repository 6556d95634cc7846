//! Batch runs (`run`, `sweep`, `report`, `bench --static`): a [`Runner`] stepped in chunks
//! to the scene's end with its recorders — the VTK series, the streamed energies, the
//! checkpoints and the progress bar — then the fracture analysis and the summary. No bevy.

use super::checkpoint::SavedState;
use super::{Recorder, Runner, VtkRecorder, When};
use crate::dem::Status;
use crate::fracture::{Fracture, analyse, write_fracture};
use crate::output::{Summary, write_energies, write_platens, write_summary};
use crate::scene::Built;
use crate::scene::schema::CheckpointEvery;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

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

/// Set by [`interrupt`]: runs stop at the end of their current chunk.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Asks every batch run of this process to stop at the end of its current chunk (a signal
/// handler calls it); returns whether it had been asked already.
pub fn interrupt() -> bool {
    INTERRUPTED.swap(true, Ordering::SeqCst)
}

/// Whether [`interrupt`] was called.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// What a headless run produced.
#[derive(Debug)]
pub struct RunOutcome {
    /// the final state
    pub sim: Runner,
    /// the summary written to summary.json
    pub summary: Summary,
    /// the fracture analysis of a crack scene
    pub fracture: Option<Fracture>,
    /// the VTK series' first write error
    pub vtk_error: Option<String>,
}

impl RunOutcome {
    /// Writes `energies.csv` and `summary.json` into `dir`.
    pub fn write(&self, dir: &Path) -> std::io::Result<()> {
        if let Some(e) = &self.vtk_error {
            return Err(std::io::Error::other(format!("VTK series: {e}")));
        }
        write_energies(&dir.join("energies.csv"), &self.sim.rows)?;
        if !self.sim.world.platens.is_empty() {
            write_platens(&dir.join("platens.csv"), &self.sim.rows)?;
        }
        if let Some(f) = &self.fracture {
            write_fracture(&dir.join("fracture.csv"), f)?;
        }
        write_summary(&dir.join("summary.json"), &self.summary)
    }
}

/// Runs a built scene to its end.
pub fn run_headless(built: Built, opts: &HeadlessOptions) -> RunOutcome {
    run_headless_from(built, None, opts)
}

/// Runs a built scene to its end, from the state of a checkpoint of the same scene when
/// `resume` has one (see [`super::checkpoint`]).
pub fn run_headless_from(built: Built, resume: Option<SavedState>, opts: &HeadlessOptions) -> RunOutcome {
    let beams = built.world.beams.len().max(1) as u64;
    let total = built.steps;
    let mut sim = Runner::new(built.world, built.record_every, Some(built.program));
    let resumed = resume.is_some();
    if let Some(state) = resume {
        sim.restore(state);
    }
    // The recorders.
    let mut vtk = match (built.vtk_every, &opts.vtk_dir) {
        (Some(every), Some(dir)) if resumed => Some(VtkRecorder::resume(dir.clone(), every, sim.world.step)),
        (Some(every), Some(dir)) => {
            let mut v = VtkRecorder::new(dir.clone(), every, sim.world.step);
            v.frame(&sim.world);
            Some(v)
        }
        _ => None,
    };
    let mut stream = opts
        .stream_dir
        .as_ref()
        .map(|dir| StreamRecorder::create(dir, sim.world.platens.len()));
    let mut checkpoints = opts
        .checkpoint
        .as_ref()
        .map(|c| Checkpointer::new(c.clone(), built.checkpoint, sim.world.step));
    let mut progress = ProgressRecorder::new(opts.progress, total);
    // About 2 million beam-steps per chunk keeps the progress bar lively at little overhead.
    let per_chunk = (2_000_000 / beams).clamp(1, 100_000);
    let mut stopped = false;
    loop {
        let mut recorders: Vec<&mut dyn Recorder> = vec![&mut progress];
        if let Some(v) = vtk.as_mut() {
            recorders.push(v);
        }
        if let Some(s) = stream.as_mut() {
            recorders.push(s);
        }
        if let Some(c) = checkpoints.as_mut() {
            recorders.push(c);
        }
        // A chunk ends where the stop is due, so that it falls on its step.
        let step = sim.world.step;
        let chunk = opts
            .stop_at_step
            .map_or(per_chunk, |s| per_chunk.min(s.saturating_sub(step).max(1)));
        sim.advance_recording(chunk, &mut recorders);
        for r in recorders.iter_mut() {
            r.see(&sim, When::Chunk);
        }
        if sim.finished() {
            break;
        }
        if interrupted() || opts.stop_at_step.is_some_and(|s| sim.world.step >= s) {
            for r in recorders.iter_mut() {
                r.see(&sim, When::Stop);
            }
            stopped = true;
            break;
        }
    }
    progress.finish();
    let mut summary = summarise(&built.name, &sim);
    if stopped {
        summary.status = "interrupted".into();
        let resume = match checkpoints
            .as_ref()
            .and_then(|c| Some((c.target.dir.display(), c.written?)))
        {
            Some((dir, s)) if s == sim.world.step => format!("; `shellcrack run --resume {dir}` continues from it"),
            Some((dir, s)) => format!("; `shellcrack run --resume {dir}` continues from step {s}, its last checkpoint"),
            None => String::new(),
        };
        summary.message = Some(format!(
            "interrupted at step {} (t = {:.4e} s) of {total}; the results are those up to it{resume}",
            sim.world.step, sim.world.time
        ));
    } else if let Some(c) = &opts.checkpoint {
        // A run that ended (completed, or blown up: it would blow up again) needs none.
        let _ = std::fs::remove_file(c.dir.join(super::checkpoint::CHECKPOINT_FILE));
    }
    summary.warnings = built.warnings.clone();
    if let Some(e) = checkpoints.and_then(|c| c.error) {
        summary.warnings.push(format!("a checkpoint could not be written: {e}"));
    }
    if let Some(e) = stream.and_then(|s| s.error) {
        summary.warnings.push(format!(
            "energies.csv could not be written as the run went ({e}); it is written at the end"
        ));
    }
    summary
        .warnings
        .extend(summary.stages.iter().filter(|l| l.contains("NOT converged")).map(|l| {
            format!("a static solve did not reach its tolerance, so what follows starts from no equilibrium: {l}")
        }));
    summary.material = built
        .calibration
        .as_ref()
        .map(|c| serde_json::to_value(c).expect("serialises"));
    let fracture = match (&built.fracture, &sim.program.crack_start) {
        (Some(f), Some(start)) if sim.world.status() == &Status::Running && !stopped => {
            let settings = f.analysis_settings(if opts.skip_quasi_static { 0 } else { f.static_increments });
            let bar = progress_bar(
                opts.progress,
                0,
                "{spinner} [{elapsed_precise}] G_I0: quasi-static growth {pos}/{len} equilibria",
            );
            let r = analyse(start, &sim.world, &sim.rows, &settings, &|done, all| {
                bar.set_length(all as u64);
                bar.set_position(done as u64);
            });
            bar.finish_and_clear();
            r
        }
        _ => None,
    };
    summary.fracture = fracture.as_ref().map(|f| serde_json::to_value(f).expect("serialises"));
    RunOutcome {
        sim,
        summary,
        fracture,
        vtk_error: vtk.and_then(|v| v.error),
    }
}

/// Writes `energies.csv` (and `platens.csv`) row by row as they are recorded.
struct StreamRecorder {
    stream: Option<crate::output::RowStream>,
    error: Option<String>,
}

impl StreamRecorder {
    fn create(dir: &Path, platens: usize) -> Self {
        match crate::output::RowStream::create(dir, platens) {
            Ok(s) => Self {
                stream: Some(s),
                error: None,
            },
            Err(e) => Self {
                stream: None,
                error: Some(e.to_string()),
            },
        }
    }
}

impl Recorder for StreamRecorder {
    fn see(&mut self, r: &Runner, when: When) {
        if when == When::Step {
            return;
        }
        if let Some(s) = &mut self.stream
            && let Err(e) = s.append(&r.rows)
        {
            self.error = Some(e.to_string());
            self.stream = None;
        }
    }
}

/// Writes the checkpoint every so many steps or minutes after the last one, and when the run
/// is stopped; only between two steps of a dynamic stage (see `Program::at_step_boundary`).
struct Checkpointer {
    target: Checkpointing,
    every: CheckpointEvery,
    last_step: u64,
    last_time: std::time::Instant,
    /// the step of the last checkpoint written
    written: Option<u64>,
    error: Option<String>,
}

impl Checkpointer {
    fn new(target: Checkpointing, every: CheckpointEvery, step: u64) -> Self {
        Self {
            target,
            every,
            last_step: step,
            last_time: std::time::Instant::now(),
            written: None,
            error: None,
        }
    }

    fn due(&self, step: u64) -> bool {
        match self.every {
            CheckpointEvery::Steps(n) => step >= self.last_step + n,
            CheckpointEvery::Minutes(m) => self.last_time.elapsed().as_secs_f64() >= 60.0 * m,
            CheckpointEvery::Never => false,
        }
    }
}

impl Recorder for Checkpointer {
    fn next_step(&self) -> Option<u64> {
        match self.every {
            CheckpointEvery::Steps(n) => Some(self.last_step + n),
            _ => None,
        }
    }

    fn see(&mut self, r: &Runner, when: When) {
        let step = r.world.step;
        if !(r.program.at_step_boundary() && (when == When::Stop || self.due(step))) || self.written == Some(step) {
            return;
        }
        let c = &self.target;
        match super::checkpoint::write(&c.dir, &c.scene_file, &c.scene, r) {
            Ok(()) => self.written = Some(step),
            Err(e) => self.error = Some(e.to_string()),
        }
        self.last_step = step;
        self.last_time = std::time::Instant::now();
    }
}

/// A progress bar of `len` with `template`, drawn only when `shown`.
fn progress_bar(shown: bool, len: u64, template: &str) -> indicatif::ProgressBar {
    let bar = if shown {
        indicatif::ProgressBar::new(len)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(indicatif::ProgressStyle::with_template(template).expect("valid template"));
    bar
}

/// The progress bar on the terminal (hidden when not asked for).
struct ProgressRecorder {
    bar: indicatif::ProgressBar,
}

impl ProgressRecorder {
    fn new(shown: bool, total: u64) -> Self {
        Self {
            bar: progress_bar(
                shown,
                total,
                "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} steps ({per_sec}, eta {eta})",
            ),
        }
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Recorder for ProgressRecorder {
    fn see(&mut self, r: &Runner, when: When) {
        if when == When::Chunk {
            self.bar.set_position(r.world.step);
        }
    }
}

/// The summary of a simulation's state.
pub fn summarise(name: &str, sim: &Runner) -> Summary {
    let w = &sim.world;
    let (status, message) = match w.status() {
        Status::Running => ("completed".to_string(), None),
        Status::BlownUp(b) => ("blown_up".to_string(), Some(b.to_string())),
        Status::Failed(why) => ("failed".to_string(), Some(why.clone())),
    };
    let wall = sim.step_wall_s;
    let energies = sim.rows.last().map(|r| r.energies).unwrap_or_else(|| w.energies());
    Summary {
        scene: name.to_string(),
        elements: w.elements.len(),
        beams: w.beams.len(),
        dt: w.params.dt,
        dt_critical: w.params.dt_critical,
        safety: w.params.dt / w.params.dt_critical,
        steps: w.step,
        simulated_time_s: w.time,
        wall_time_s: wall,
        steps_per_s: if wall > 0.0 { w.step as f64 / wall } else { 0.0 },
        beam_steps_per_s: if wall > 0.0 {
            (w.step * w.beams.len() as u64) as f64 / wall
        } else {
            0.0
        },
        threads: rayon::current_num_threads(),
        energies,
        energy_balance_error: sim.balance.relative_error(),
        status,
        message,
        warnings: Vec::new(),
        material: None,
        stages: sim.program.log.clone(),
        fracture: None,
        provenance: None,
    }
}
