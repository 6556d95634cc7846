//! Batch runs (`run`, `sweep`, `report`, `bench --static`): a [`Runner`] stepped in chunks
//! to the scene's end with its recorders (`super::recorders`), then the fracture analysis and
//! the summary. No bevy.

use super::options::HeadlessOptions;
use super::recorders::Recorders;
use super::recorders::checkpoint::CHECKPOINT_FILE;
use super::recorders::progress::progress_bar;
use super::run::{Runner, SavedState, When};
use crate::dem::Status;
use crate::fracture::{Fracture, analyse, write_fracture};
use crate::output::{Summary, write_energies, write_platens, write_summary};
use crate::scene::Built;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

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
/// `resume` has one (see `super::recorders::checkpoint`).
pub fn run_headless_from(built: Built, resume: Option<SavedState>, opts: &HeadlessOptions) -> RunOutcome {
    let beams = built.world.beams.len().max(1) as u64;
    let total = built.steps;
    let mut sim = Runner::new(built.world, built.record_every, Some(built.program));
    let resumed = resume.is_some();
    if let Some(state) = resume {
        sim.restore(state);
    }
    let mut recorders = Recorders::of(&sim, total, built.vtk_every, built.checkpoint, opts, resumed);
    let stopped = step_to_end(&mut sim, &mut recorders, beams, opts);
    recorders.progress.finish();
    let mut summary = summarise(&built.name, &sim);
    if stopped {
        summary.status = "interrupted".into();
        summary.message = Some(interrupted_message(&sim, total, &recorders));
    } else if let Some(c) = &opts.checkpoint {
        // A run that ended (completed, or blown up: it would blow up again) needs none.
        let _ = std::fs::remove_file(c.dir.join(CHECKPOINT_FILE));
    }
    summary.warnings = built.warnings.clone();
    summary.warnings.extend(recorder_warnings(&recorders));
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
        vtk_error: recorders.vtk.and_then(|v| v.error),
    }
}

/// Steps `sim` in chunks of about 2 million beam-steps (`beams` of them per step) to its end,
/// showing the state to the recorders; returns whether it was stopped before (interrupted, or
/// at `opts.stop_at_step`).
fn step_to_end(sim: &mut Runner, recorders: &mut Recorders, beams: u64, opts: &HeadlessOptions) -> bool {
    // About 2 million beam-steps per chunk keeps the progress bar lively at little overhead.
    let per_chunk = (2_000_000 / beams).clamp(1, 100_000);
    loop {
        let mut list = recorders.list();
        // A chunk ends where the stop is due, so that it falls on its step.
        let step = sim.world.step;
        let chunk = opts
            .stop_at_step
            .map_or(per_chunk, |s| per_chunk.min(s.saturating_sub(step).max(1)));
        sim.advance_recording(chunk, &mut list);
        for r in list.iter_mut() {
            r.see(sim, When::Chunk);
        }
        if sim.finished() {
            return false;
        }
        if interrupted() || opts.stop_at_step.is_some_and(|s| sim.world.step >= s) {
            for r in list.iter_mut() {
                r.see(sim, When::Stop);
            }
            return true;
        }
    }
}

/// What the summary says of a run stopped at its present step of `total`: where, and how to
/// go on from its last checkpoint.
fn interrupted_message(sim: &Runner, total: u64, recorders: &Recorders) -> String {
    let resume = match recorders
        .checkpoints
        .as_ref()
        .and_then(|c| Some((c.target.dir.display(), c.written?)))
    {
        Some((dir, s)) if s == sim.world.step => format!("; `shellcrack run --resume {dir}` continues from it"),
        Some((dir, s)) => format!("; `shellcrack run --resume {dir}` continues from step {s}, its last checkpoint"),
        None => String::new(),
    };
    format!(
        "interrupted at step {} (t = {:.4e} s) of {total}; the results are those up to it{resume}",
        sim.world.step, sim.world.time
    )
}

/// The recorders' failures to write, as the summary's warnings.
fn recorder_warnings(recorders: &Recorders) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(e) = recorders.checkpoints.as_ref().and_then(|c| c.error.as_ref()) {
        out.push(format!("a checkpoint could not be written: {e}"));
    }
    if let Some(e) = recorders.stream.as_ref().and_then(|s| s.error.as_ref()) {
        out.push(format!(
            "energies.csv could not be written as the run went ({e}); it is written at the end"
        ));
    }
    out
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
