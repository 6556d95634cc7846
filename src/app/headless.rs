//! The headless ECS app: `SimPlugin` and a [`Simulation`] without window or renderer, each
//! `update()` running `FixedUpdate` once — the visualiser's stepping, for the app's own tests.
//! Batch runs do not go through it ([`crate::runner::batch`]).

use super::sim::{SimPlugin, Simulation};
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
