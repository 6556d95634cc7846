//! The scene the viewer shows: as built, what it is called, the files the panel offers, how
//! to load another, and a fresh simulation of it.

use super::sim::Simulation;
use crate::scene::{Built, build_scene, load_scene, parse_scene};
use bevy::prelude::*;
use std::path::{Path, PathBuf};

/// The built-in scene.
pub const DEFAULT_SCENE: &str = include_str!("../../scenes/crack_demo.ron");

/// The scene being shown and how to rebuild it.
#[derive(Resource)]
pub struct ViewerScene {
    /// the scene as built (its world at the start)
    pub built: Built,
    /// what the panel calls it
    pub label: String,
    /// the scene files the panel offers
    pub available: Vec<PathBuf>,
    /// `--set` overrides given on the command line
    pub overrides: Vec<String>,
    /// the last error loading a scene
    pub error: Option<String>,
    /// hold the crack until the user starts it
    pub hold_crack: bool,
    /// DEM steps per fixed tick chosen on the command line
    pub steps_per_tick: Option<u64>,
    /// increases with each scene loaded, so that the renderer rebuilds what it draws
    pub generation: u64,
    /// energies recorded from this row on (Record on)
    pub recording_from: Option<usize>,
    /// where the last recording or screenshot went, or why it could not be written
    pub last_saved: Option<String>,
    /// the folder that gets `recordings/` and `screenshots/` (the working folder)
    pub save_dir: PathBuf,
}

impl ViewerScene {
    /// The scene `built`, called `label`.
    pub fn new(
        built: Built,
        label: String,
        overrides: Vec<String>,
        hold_crack: bool,
        steps_per_tick: Option<u64>,
    ) -> Self {
        Self {
            built,
            label,
            available: scene_files(Path::new("scenes")),
            overrides,
            error: None,
            hold_crack,
            steps_per_tick,
            generation: 0,
            recording_from: None,
            last_saved: None,
            save_dir: PathBuf::from("."),
        }
    }

    /// A new folder's path for what the viewer saves of this scene:
    /// `<save_dir>/<kind>/<scene>-<seconds since 1970>`.
    pub fn output_dir(&self, kind: &str) -> PathBuf {
        let stamp = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let name = if self.built.name.is_empty() {
            "scene"
        } else {
            &self.built.name
        };
        self.save_dir.join(kind).join(format!("{name}-{stamp}"))
    }

    /// The crack speed unit: c_R when the scene knows it [m/s].
    pub fn c_r(&self) -> Option<f64> {
        self.built.fracture.as_ref().and_then(|f| f.c_r)
    }
}

/// Loads and builds `scene` (None: the built-in one) with `overrides`; returns it and its label.
pub fn load(scene: Option<&Path>, overrides: &[String]) -> crate::error::Result<(Built, String)> {
    let loaded = match scene {
        Some(p) => load_scene(p, overrides)?,
        None => parse_scene(DEFAULT_SCENE, Path::new("built-in:crack_demo.ron"), overrides)?,
    };
    let built = build_scene(&loaded)?;
    let label = scene.map_or_else(|| "built-in: crack_demo".to_string(), |p| p.display().to_string());
    Ok((built, label))
}

/// The `.ron` scene files in `dir`, sorted.
pub fn scene_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == "ron"))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// A fresh simulation of `built`: running, the crack held for the user when `hold_crack`, and
/// about 12 ms of DEM per tick at ~15 million beam-steps/s unless `steps_per_tick` says.
pub fn new_simulation(built: &Built, hold_crack: bool, steps_per_tick: Option<u64>) -> Simulation {
    let mut sim = Simulation::new(built.world.clone(), built.record_every, Some(built.program.clone()));
    sim.open_ended = true;
    sim.program.hold_before_crack = hold_crack;
    sim.playback.steps_per_tick =
        steps_per_tick.unwrap_or((180_000 / built.world.beams.len().max(1) as u64).clamp(1, 1000));
    sim.playback.paused = false;
    sim
}
