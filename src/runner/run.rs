//! `Runner`: a scene's world stepped through its loading programme in chunks, with the
//! energy rows and the [`Recorder`]s it shows the state to (`super::recorders`) — no bevy.
//! `run`, `sweep`, `report` and `bench --static` drive it directly (`super::batch`); the ECS
//! app wraps it (`app::Simulation`: a runner and playback controls).

use crate::dem::{BalanceTracker, Program, Status, World};
use crate::output::EnergyRow;
use serde::{Deserialize, Serialize};

/// When a recorder is shown the state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum When {
    /// at a step it asked for ([`Recorder::next_step`]), or at the end of a dynamic stage
    Step,
    /// at the end of a chunk of steps
    Chunk,
    /// the run is being stopped before its end (interrupted)
    Stop,
}

/// Something that keeps what a run does: shown the state at the steps it asks for, at stage
/// ends when it wants them, and at the end of every chunk.
pub trait Recorder {
    /// The step at which it next wants the state (None: at the ends of chunks only).
    fn next_step(&self) -> Option<u64> {
        None
    }
    /// Whether it also wants the state at the end of each dynamic stage.
    fn at_stage_ends(&self) -> bool {
        false
    }
    /// Sees the state.
    fn see(&mut self, r: &Runner, when: When);
}

/// A scene's world and loading programme, the rows recorded so far and the ledger tracker.
#[derive(Clone, Debug)]
pub struct Runner {
    /// the DEM world
    pub world: World,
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
}

/// The state as written (borrowed from the simulation: nothing is copied).
#[derive(Serialize)]
pub struct StateRef<'a> {
    /// the world
    pub world: &'a World,
    /// the programme
    pub program: &'a Program,
    /// the rows
    pub rows: &'a [EnergyRow],
    /// the balance tracker
    pub balance: &'a BalanceTracker,
    /// wall time in steps so far [s]
    pub step_wall_s: f64,
}

/// The state as read: everything of a [`Runner`] that its continuation depends on.
#[derive(Clone, Debug, Deserialize)]
pub struct SavedState {
    /// the world (elements, beams and their release factors, crack, platens, flows, the last
    /// good state kept for a blow-up)
    pub world: World,
    /// the programme at its stage (with the state at the crack's start)
    pub program: Program,
    /// the rows recorded so far
    pub rows: Vec<EnergyRow>,
    /// the balance tracker over those rows
    pub balance: BalanceTracker,
    /// wall time spent in DEM steps so far [s]
    pub step_wall_s: f64,
}

impl Runner {
    /// Wraps a world and its programme (None: an open-ended free run); records the initial
    /// energies.
    pub fn new(world: World, record_every: u64, program: Option<Program>) -> Self {
        let open_ended = program.is_none();
        let mut s = Self {
            program: program.unwrap_or_else(|| Program::new(Vec::new(), world.params.damping)),
            world,
            open_ended,
            target_steps: None,
            record_every: record_every.max(1),
            rows: Vec::new(),
            balance: BalanceTracker::default(),
            step_wall_s: 0.0,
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

    /// What a checkpoint keeps of the runner, borrowed: world, programme, rows, ledger
    /// tracker and wall time.
    pub fn saved(&self) -> StateRef<'_> {
        StateRef {
            world: &self.world,
            program: &self.program,
            rows: &self.rows,
            balance: &self.balance,
            step_wall_s: self.step_wall_s,
        }
    }

    /// Takes up the state of a checkpoint (see `recorders::checkpoint`): world, programme,
    /// rows, ledger tracker and wall time (the VTK frames are the VTK recorder's).
    pub fn restore(&mut self, s: SavedState) {
        self.world = s.world;
        self.program = s.program;
        self.rows = s.rows;
        self.balance = s.balance;
        self.step_wall_s = s.step_wall_s;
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
        let platens = w.platen_loads();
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
    pub fn advance(&mut self, n: u64) {
        self.advance_recording(n, &mut []);
    }

    /// Runs up to `n` steps, recording at every multiple of `record_every` and showing the
    /// state to each of `recorders` at the steps it asks for and at stage ends.
    pub fn advance_recording(&mut self, mut n: u64, recorders: &mut [&mut dyn Recorder]) {
        if let Some(t) = self.target_steps {
            n = n.min(t.saturating_sub(self.world.step));
        }
        let start = std::time::Instant::now();
        // A request to stop (`crate::interrupt`) ends the loop between two of its pieces: a
        // static squeeze's increments, too, are pieces.
        while n > 0 && self.world.status() == &Status::Running && !crate::interrupt::requested() {
            let want = match self.prepare_stage() {
                Some(k) => k,
                None if self.program.finished() && self.open_ended => u64::MAX,
                None => break,
            };
            let step = self.world.step;
            let to_boundary = recorders
                .iter()
                .filter_map(|r| r.next_step())
                .map(|s| s.saturating_sub(step).max(1))
                .fold(self.record_every - step % self.record_every, u64::min);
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
            let here = self.world.step;
            for r in recorders.iter_mut() {
                if r.next_step().is_some_and(|s| s <= here) || (k == want && r.at_stage_ends()) {
                    r.see(self, When::Step);
                }
            }
        }
        // Instantaneous stages at the end of the programme (not once a stop is asked for: the
        // next step of a static squeeze may take minutes).
        if self.world.status() == &Status::Running && !self.program.finished() && !crate::interrupt::requested() {
            self.prepare_stage();
        }
        self.step_wall_s += start.elapsed().as_secs_f64();
    }
}
