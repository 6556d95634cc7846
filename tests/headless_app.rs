//! Contract: `SimPlugin` runs the DEM inside a bevy ECS app without window. Each fixed tick
//! advances `steps_per_tick` steps; pause stops stepping; single steps requested while
//! paused run exactly once; energies are recorded at every `record_every` steps.

use shellcrack::app::Simulation;
use shellcrack::app::headless::headless_app;
use shellcrack::scene::{build_scene, load_scene};
use std::path::Path;

fn sim() -> Simulation {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/bar_bending.ron");
    let built = build_scene(&load_scene(&p, &[]).unwrap()).unwrap();
    Simulation::new(built.world, 10, None)
}

fn steps(app: &bevy::app::App) -> u64 {
    app.world().resource::<Simulation>().world.step
}

#[test]
fn each_update_runs_the_requested_steps() {
    let mut s = sim();
    s.playback.steps_per_tick = 7;
    let mut app = headless_app(s);
    app.update(); // the first update runs no fixed tick
    let first = steps(&app);
    for _ in 0..5 {
        app.update();
    }
    assert_eq!(steps(&app) - first, 35);
}

#[test]
fn pause_and_single_step() {
    let mut s = sim();
    s.playback.steps_per_tick = 5;
    let mut app = headless_app(s);
    app.update();
    app.update();
    let before = steps(&app);
    app.world_mut().resource_mut::<Simulation>().playback.paused = true;
    for _ in 0..3 {
        app.update();
    }
    assert_eq!(steps(&app), before, "paused app stepped");
    app.world_mut().resource_mut::<Simulation>().playback.pending_steps = 1;
    app.update();
    app.update();
    assert_eq!(steps(&app), before + 1, "one single step");
    app.world_mut().resource_mut::<Simulation>().playback.paused = false;
    app.update();
    assert_eq!(steps(&app), before + 6);
}

#[test]
fn energies_are_recorded_on_schedule_and_target_stops_the_run() {
    let mut s = sim();
    s.target_steps = Some(95);
    s.playback.steps_per_tick = 40;
    let mut app = headless_app(s);
    for _ in 0..10 {
        app.update();
    }
    let sim = app.world().resource::<Simulation>();
    assert_eq!(sim.world.step, 95);
    assert!(sim.finished());
    let recorded: Vec<u64> = sim.rows.iter().map(|r| r.step).collect();
    assert_eq!(recorded, vec![0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 95]);
}
