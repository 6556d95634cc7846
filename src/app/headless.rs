//! The headless ECS app: `SimPlugin` and a [`Simulation`] without window or renderer, each
//! `update()` running `FixedUpdate` once — the visualiser's stepping, for the app's own tests;
//! and the viewer's command layer on top of it ([`headless_viewer`]), to test each command
//! and lesson step without a renderer. Batch runs do not go through it
//! ([`crate::runner::batch`]).

use super::command::{CameraState, CommandPlugin};
use super::lesson::LessonState;
use super::scene::{ViewerScene, new_simulation};
use super::sim::{SimPlugin, Simulation};
use crate::scene::Built;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;

/// A bevy app with `SimPlugin` and no window: each `update()` runs `FixedUpdate` once.
pub fn headless_app(sim: Simulation) -> App {
    let mut app = App::new();
    app.add_plugins(bevy::time::TimePlugin)
        .insert_resource(TimeUpdateStrategy::FixedTimesteps(1))
        .add_plugins(SimPlugin)
        .insert_resource(sim);
    app
}

/// The viewer without its renderer: `SimPlugin`, the commands and their resources, on the
/// scene `built` (the crack held for the user), with `lesson` open if given. Send
/// [`crate::app::ViewerCommand`]s with `app.world_mut().write_message(..)`. With a lesson it
/// starts paused, as the viewer does, with the first step's actions sent.
pub fn headless_viewer(built: Built, lesson: Option<LessonState>) -> App {
    let sim = new_simulation(&built, true, None);
    let camera = CameraState::of(&sim.world);
    let mut app = headless_app(sim);
    app.add_plugins(CommandPlugin)
        .insert_resource(camera)
        .insert_resource(ViewerScene::new(built, "test".into(), Vec::new(), true, None));
    if let Some(l) = lesson {
        l.open(&mut app);
    }
    app
}
