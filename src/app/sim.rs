//! `SimPlugin` and the `Simulation` resource: the DEM world inside the ECS, stepped by a
//! `FixedUpdate` system under playback control (pause, single step, steps per tick), with the
//! energy recorder. The physical time step is the world's; playback only says how many
//! steps run per fixed tick. The scene's loading programme (`dem::Program`) decides the
//! stages.

use crate::dem::{BalanceTracker, Program, Status, World};
use crate::output::EnergyRow;
use bevy::prelude::*;

/// Playback controls, separate from the physical time step.
#[derive(Clone, Debug, PartialEq)]
pub struct Playback {
    /// no steps while paused (except requested single steps)
    pub paused: bool,
    /// DEM steps per fixed tick while running
    pub steps_per_tick: u64,
    /// single steps requested while paused
    pub pending_steps: u64,
}

impl Default for Playback {
    fn default() -> Self {
        Self {
            paused: false,
            steps_per_tick: 10,
            pending_steps: 0,
        }
    }
}

/// Writes the state as a VTK series while the simulation runs.
#[derive(Debug)]
pub struct VtkRecorder {
    /// output folder (gets `states.pvd` and `states/`)
    pub dir: std::path::PathBuf,
    /// a frame every this many steps
    pub every: u64,
    /// frames written: (time [s], file relative to `dir`)
    pub frames: Vec<(f64, String)>,
    /// the first write error, if any
    pub error: Option<String>,
}

impl VtkRecorder {
    /// A recorder writing into `dir` every `every` steps.
    pub fn new(dir: std::path::PathBuf, every: u64) -> Self {
        Self {
            dir,
            every: every.max(1),
            frames: Vec::new(),
            error: None,
        }
    }

    /// Writes the frame of the world's current step (once per step) and the collection.
    pub fn frame(&mut self, w: &World) {
        let name = format!("states/state_{:08}.vtu", w.step);
        if self.error.is_some() || self.frames.last().is_some_and(|f| f.1 == name) {
            return;
        }
        let r = std::fs::create_dir_all(self.dir.join("states"))
            .and_then(|_| crate::output::vtk::write_state_vtu(&self.dir.join(&name), w))
            .and_then(|_| {
                self.frames.push((w.time, name.clone()));
                crate::output::vtk::write_pvd(&self.dir.join("states.pvd"), &self.frames)
            });
        if let Err(e) = r {
            self.error = Some(format!("{}: {e}", self.dir.join(name).display()));
        }
    }
}

/// The simulation state as a bevy resource.
#[derive(Resource, Debug)]
pub struct Simulation {
    /// the DEM world
    pub world: World,
    /// playback controls
    pub playback: Playback,
    /// the loading programme
    pub program: Program,
    /// keep stepping (a free run with the scene's damping) after the programme ends
    pub open_ended: bool,
    /// stop after this many steps (None: the programme decides)
    pub target_steps: Option<u64>,
    /// record energies every this many steps
    pub record_every: u64,
    /// recorded rows
    pub rows: Vec<EnergyRow>,
    /// balance error tracker over the recorded rows
    pub balance: BalanceTracker,
    /// wall time spent in DEM steps [s]
    pub step_wall_s: f64,
    /// the VTK series being written, if any
    pub vtk: Option<VtkRecorder>,
}

impl Simulation {
    /// Wraps a world and its programme (None: an open-ended free run); records the initial
    /// energies.
    pub fn new(world: World, record_every: u64, program: Option<Program>) -> Self {
        let open_ended = program.is_none();
        let mut s = Self {
            program: program.unwrap_or_else(|| Program::new(Vec::new(), world.damping)),
            world,
            open_ended,
            playback: Playback::default(),
            target_steps: None,
            record_every: record_every.max(1),
            rows: Vec::new(),
            balance: BalanceTracker::default(),
            step_wall_s: 0.0,
            vtk: None,
        };
        s.record();
        s
    }

    /// True when the target step count is reached or the run blew up.
    pub fn finished(&self) -> bool {
        self.world.status() != &Status::Running
            || self.target_steps.is_some_and(|t| self.world.step >= t)
            || (self.program.finished() && !self.open_ended)
    }

    /// Takes up the state of a checkpoint (see [`super::checkpoint`]): world, programme,
    /// rows, ledger tracker, wall time and VTK frames.
    pub fn restore(&mut self, s: super::checkpoint::SavedState) {
        self.world = s.world;
        self.program = s.program;
        self.rows = s.rows;
        self.balance = s.balance;
        self.step_wall_s = s.step_wall_s;
        if let (Some(v), Some(frames)) = (self.vtk.as_mut(), s.vtk_frames) {
            v.frames = frames;
        }
    }

    /// Goes back to the start of the crack stage (once it has started): the state then, the
    /// crack held until released again. Returns false when there is no such state.
    pub fn reset_to_crack(&mut self) -> bool {
        let (Some(start), Some(stage)) = (self.program.crack_start.clone(), self.program.crack_stage()) else {
            return false;
        };
        self.world = *start;
        self.program.rewind(stage);
        self.program.hold_before_crack = true;
        let step = self.world.step;
        self.rows.retain(|r| r.step <= step);
        true
    }

    /// Records the current energies.
    pub fn record(&mut self) {
        let energies = self.world.energies();
        self.balance.record(&energies);
        let w = &self.world;
        let platens = w
            .platens
            .iter()
            .zip(&w.platen_force)
            .map(|(p, f)| (p.advance(w.time), f.dot(p.normal)))
            .collect();
        let row = EnergyRow {
            step: w.step,
            time: w.time,
            energies,
            balance_error: self.balance.current_relative_error(),
            platens,
        };
        // One row per state: a stage change at a recorded step updates that row; the steps of
        // a static squeeze, at one step but with the platens elsewhere, get rows of their own.
        match self.rows.last_mut() {
            Some(last)
                if last.step == row.step && last.platens.iter().map(|p| p.0).eq(row.platens.iter().map(|p| p.0)) =>
            {
                *last = row
            }
            _ => self.rows.push(row),
        }
    }

    /// Lets the programme end or start stages (see `Program::prepare`); a row marks any
    /// change. Returns the steps the current dynamic stage still wants.
    fn prepare_stage(&mut self) -> Option<u64> {
        let stage = self.program.current;
        let want = self.program.prepare(&mut self.world);
        if self.program.current != stage {
            self.record();
        }
        want
    }

    /// Runs up to `n` steps, recording at every multiple of `record_every`.
    pub fn advance(&mut self, mut n: u64) {
        if let Some(t) = self.target_steps {
            n = n.min(t.saturating_sub(self.world.step));
        }
        let start = std::time::Instant::now();
        while n > 0 && self.world.status() == &Status::Running {
            let want = match self.prepare_stage() {
                Some(k) => k,
                None if self.program.finished() && self.open_ended => u64::MAX,
                None => break,
            };
            let step = self.world.step;
            let to_boundary = (self.record_every - step % self.record_every)
                .min(self.vtk.as_ref().map_or(u64::MAX, |v| v.every - step % v.every));
            let k = n.min(to_boundary).min(want);
            let before = self.world.step;
            self.world.run(k);
            let done = self.world.step.saturating_sub(before);
            if self.world.status() != &Status::Running {
                break;
            }
            n -= done;
            if self.world.step.is_multiple_of(self.record_every)
                || self.target_steps == Some(self.world.step)
                || k == want
            {
                self.record();
            }
            if let Some(v) = self.vtk.as_mut()
                && (self.world.step.is_multiple_of(v.every) || k == want)
            {
                v.frame(&self.world);
            }
        }
        // Instantaneous stages at the end of the programme.
        if self.world.status() == &Status::Running && !self.program.finished() {
            self.prepare_stage();
        }
        self.step_wall_s += start.elapsed().as_secs_f64();
    }
}

/// Adds the fixed-timestep DEM system. Insert a [`Simulation`] resource to give it a world.
pub struct SimPlugin;

impl Plugin for SimPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(FixedUpdate, step_simulation);
    }
}

/// The `FixedUpdate` system: the steps that playback asks for this tick.
pub fn step_simulation(sim: Option<ResMut<Simulation>>) {
    let Some(mut sim) = sim else { return };
    if sim.finished() {
        return;
    }
    let n = if sim.playback.paused {
        std::mem::take(&mut sim.playback.pending_steps)
    } else {
        sim.playback.steps_per_tick
    };
    if n > 0 {
        sim.advance(n);
    }
}
