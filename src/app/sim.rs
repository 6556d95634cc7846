//! `SimPlugin` and the `Simulation` resource: a [`Runner`] inside the ECS, stepped by a
//! `FixedUpdate` system under playback control (pause, single step, steps per tick). The
//! physical time step is the world's; playback only says how many steps run per fixed tick.
//! The scene's loading programme (`dem::Program`) decides the stages.

use crate::dem::{Program, World};
use crate::runner::Runner;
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
    /// pause once the crack has run to this length per front [m], or once the crack stage has
    /// ended short of it (a lesson's step)
    pub pause_at_length: Option<f64>,
}

impl Default for Playback {
    fn default() -> Self {
        Self {
            paused: false,
            steps_per_tick: 10,
            pending_steps: 0,
            pause_at_length: None,
        }
    }
}

/// The simulation as a bevy resource: the runner and the playback controls. It reads as its
/// runner (`sim.world`, `sim.rows`, `sim.advance(n)`).
#[derive(Resource, Clone, Debug)]
pub struct Simulation {
    /// the world, its programme and its rows
    pub runner: Runner,
    /// playback controls
    pub playback: Playback,
}

impl Simulation {
    /// Wraps a world and its programme (None: an open-ended free run); records the initial
    /// energies.
    pub fn new(world: World, record_every: u64, program: Option<Program>) -> Self {
        Self {
            runner: Runner::new(world, record_every, program),
            playback: Playback::default(),
        }
    }
}

impl std::ops::Deref for Simulation {
    type Target = Runner;
    fn deref(&self) -> &Runner {
        &self.runner
    }
}

impl std::ops::DerefMut for Simulation {
    fn deref_mut(&mut self) -> &mut Runner {
        &mut self.runner
    }
}

/// The systems of a frame, in order: input (keys, mouse: `PreUpdate`), the DEM steps of the
/// tick (`FixedUpdate`), the sync of what is drawn to the world's state (`Update`).
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SimSystems {
    /// keys and mouse (the viewer's)
    Input,
    /// the DEM steps playback asks for
    Step,
    /// the drawn elements and beams brought up to the world (the viewer's)
    Sync,
}

/// Adds the fixed-timestep DEM system. Insert a [`Simulation`] resource to give it a world.
pub struct SimPlugin;

impl Plugin for SimPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(FixedUpdate, step_simulation.in_set(SimSystems::Step));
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
    // Pause where a lesson asked: at that crack length, or where the crack stage ends if the
    // front stops short of it.
    let crack_done = sim.program.crack_stage_done();
    if let (Some(at), Some(c)) = (sim.playback.pause_at_length, &sim.world.crack)
        && (c.length >= at || crack_done)
    {
        sim.playback.paused = true;
        sim.playback.pause_at_length = None;
    }
}
