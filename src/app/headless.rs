//! Headless runs: the same ECS app and `SimPlugin` as the visualiser, without window or
//! renderer, driven by `app.update()` until the scene's step count is reached.

use super::checkpoint::SavedState;
use super::sim::{SimPlugin, Simulation};
use crate::dem::Status;
use crate::fracture::{Fracture, analyse, write_fracture};
use crate::output::{Summary, write_energies, write_platens, write_summary};
use crate::scene::Built;
use crate::scene::schema::CheckpointEvery;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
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
    /// the scene file as given (for the header)
    pub scene_file: String,
    /// the resolved scene, RON (for the header)
    pub scene: String,
}

/// Set by [`interrupt`]: runs stop at the end of their current tick.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Asks every headless run of this process to stop at the end of its current tick (a
/// signal handler calls it); returns whether it had been asked already.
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
    /// the final simulation state
    pub sim: Simulation,
    /// the summary written to summary.json
    pub summary: Summary,
    /// the fracture analysis of a crack scene
    pub fracture: Option<Fracture>,
}

impl RunOutcome {
    /// Writes `energies.csv` and `summary.json` into `dir`.
    pub fn write(&self, dir: &Path) -> std::io::Result<()> {
        if let Some(e) = self.sim.vtk.as_ref().and_then(|v| v.error.clone()) {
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

/// A bevy app with `SimPlugin` and no window: each `update()` runs `FixedUpdate` once.
pub fn headless_app(sim: Simulation) -> App {
    let mut app = App::new();
    app.add_plugins(bevy::time::TimePlugin)
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(1))
        .add_plugins(SimPlugin)
        .insert_resource(sim);
    app
}

/// Runs a built scene to its end in the headless app.
pub fn run_headless(built: Built, opts: &HeadlessOptions) -> RunOutcome {
    run_headless_from(built, None, opts)
}

/// Runs a built scene to its end in the headless app, from the state of a checkpoint of
/// the same scene when `resume` has one (see [`super::checkpoint`]).
pub fn run_headless_from(built: Built, resume: Option<SavedState>, opts: &HeadlessOptions) -> RunOutcome {
    let beams = built.world.beams.len().max(1) as u64;
    let total = built.steps;
    let mut sim = Simulation::new(built.world, built.record_every, Some(built.program));
    if let (Some(every), Some(dir)) = (built.vtk_every, &opts.vtk_dir) {
        let mut v = super::sim::VtkRecorder::new(dir.clone(), every);
        if resume.is_none() {
            v.frame(&sim.world);
        }
        sim.vtk = Some(v);
    }
    if let Some(state) = resume {
        sim.restore(state);
    }
    // About 2 million beam-steps per tick keeps the progress bar lively at little overhead.
    let per_tick = (2_000_000 / beams).clamp(1, 100_000);
    sim.playback.steps_per_tick = per_tick;
    let mut checkpoints = Checkpoints::new(built.checkpoint, sim.world.step);
    let mut app = headless_app(sim);
    let bar = if opts.progress {
        indicatif::ProgressBar::new(total)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} steps ({per_sec}, eta {eta})",
        )
        .expect("valid template"),
    );
    let mut stream = None;
    let mut stream_error = None;
    if let Some(dir) = &opts.stream_dir {
        let platens = app.world().resource::<Simulation>().world.platens.len();
        match crate::output::RowStream::create(dir, platens) {
            Ok(s) => stream = Some(s),
            Err(e) => stream_error = Some(e.to_string()),
        }
    }
    let mut interrupted = false;
    let mut checkpoint_error = None;
    let mut checkpoint_step = None;
    loop {
        // A tick ends where a checkpoint or the stop is due, so that both fall on their step.
        {
            let mut sim = app.world_mut().resource_mut::<Simulation>();
            let step = sim.world.step;
            let next = checkpoints.next_step().into_iter().chain(opts.stop_at_step).min();
            sim.playback.steps_per_tick = next.map_or(per_tick, |n| per_tick.min(n.saturating_sub(step).max(1)));
        }
        app.update();
        let sim = app.world().resource::<Simulation>();
        bar.set_position(sim.world.step);
        if let Some(s) = &mut stream
            && let Err(e) = s.append(&sim.rows)
        {
            stream_error = Some(e.to_string());
            stream = None;
        }
        if sim.finished() {
            break;
        }
        let stop = INTERRUPTED.load(Ordering::SeqCst) || opts.stop_at_step.is_some_and(|s| sim.world.step >= s);
        if let Some(c) = &opts.checkpoint
            && sim.program.at_step_boundary()
            && (stop || checkpoints.due(sim.world.step))
        {
            match super::checkpoint::write(&c.dir, &c.scene_file, &c.scene, sim) {
                Ok(()) => checkpoint_step = Some(sim.world.step),
                Err(e) => checkpoint_error = Some(e.to_string()),
            }
            checkpoints.written(sim.world.step);
        }
        if stop {
            interrupted = true;
            break;
        }
    }
    bar.finish_and_clear();
    let sim = app
        .world_mut()
        .remove_resource::<Simulation>()
        .expect("simulation resource");
    let mut summary = summarise(&built.name, &sim);
    if interrupted {
        summary.status = "interrupted".into();
        let resume = match (&opts.checkpoint, checkpoint_step) {
            (Some(c), Some(s)) if s == sim.world.step => {
                format!("; `shellcrack run --resume {}` continues from it", c.dir.display())
            }
            (Some(c), Some(s)) => format!(
                "; `shellcrack run --resume {}` continues from step {s}, its last checkpoint",
                c.dir.display()
            ),
            _ => String::new(),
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
    if let Some(e) = checkpoint_error {
        summary.warnings.push(format!("a checkpoint could not be written: {e}"));
    }
    if let Some(e) = stream_error {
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
        (Some(f), Some(start)) if sim.world.status() == &Status::Running && !interrupted => {
            let settings = f.analysis_settings(if opts.skip_quasi_static { 0 } else { f.static_increments });
            let bar = if opts.progress {
                indicatif::ProgressBar::new(0)
            } else {
                indicatif::ProgressBar::hidden()
            };
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{spinner} [{elapsed_precise}] G_I0: quasi-static growth {pos}/{len} equilibria",
                )
                .expect("valid template"),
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
    RunOutcome { sim, summary, fracture }
}

/// When checkpoints are due: every so many steps or minutes after the last one.
struct Checkpoints {
    every: CheckpointEvery,
    last_step: u64,
    last_time: std::time::Instant,
}

impl Checkpoints {
    fn new(every: CheckpointEvery, step: u64) -> Self {
        Self {
            every,
            last_step: step,
            last_time: std::time::Instant::now(),
        }
    }

    /// The step at which the next one is due, when that is counted in steps.
    fn next_step(&self) -> Option<u64> {
        match self.every {
            CheckpointEvery::Steps(n) => Some(self.last_step + n),
            _ => None,
        }
    }

    fn due(&self, step: u64) -> bool {
        match self.every {
            CheckpointEvery::Steps(n) => step >= self.last_step + n,
            CheckpointEvery::Minutes(m) => self.last_time.elapsed().as_secs_f64() >= 60.0 * m,
            CheckpointEvery::Never => false,
        }
    }

    fn written(&mut self, step: u64) {
        self.last_step = step;
        self.last_time = std::time::Instant::now();
    }
}

/// The summary of a simulation's state.
pub fn summarise(name: &str, sim: &Simulation) -> Summary {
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
        dt: w.dt,
        dt_critical: w.dt_critical,
        safety: w.dt / w.dt_critical,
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
