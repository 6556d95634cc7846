//! Contract: `SimPlugin` runs the DEM inside a bevy ECS app without window. Each fixed tick
//! advances `steps_per_tick` steps; pause stops stepping; single steps requested while
//! paused run exactly once; energies are recorded at every `record_every` steps. A crack
//! stage waits for its start when asked to (the visualiser's button), a change of the crack
//! speed in the resource reaches the solver, and the simulation resets to the crack start.
#![cfg(feature = "app")]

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

/// A tiny stretched plate with an edge crack (the visualiser's crack controls drive this).
fn crack_sim() -> Simulation {
    let text = r#"(version: 1,
        material: Beam(young: 18.8e9, poisson: 0.3, radius_ratio: 0.6, density: 2150.0),
        geometry: Packing(domain: Plate(size: (6e-3, 6e-3), thickness: 1e-3), element: ThroughThickness(1.0), seed: 1),
        groups: [(region: Slab(axis: Y, min: -1.0, max: 0.5e-3), motion: Fixed), (region: Slab(axis: Y, min: 5.5e-3, max: 1.0), motion: Fixed)],
        crack: (path: Plane(start: (0.0, 3e-3, 0.0), normal: (0.0, 1.0, 0.0), direction: (1.0, 0.0, 0.0)), speed: MetresPerSecond(100.0), initial_length: 1e-3, static_increments: 0),
        stages: [Stretch(axis: Y, strain: 1e-3), Equilibrium(), Crack(Steps(1000))])"#;
    let built = build_scene(&shellcrack::scene::parse_scene(text, Path::new("plate.ron"), &[]).unwrap()).unwrap();
    let mut s = Simulation::new(built.world, 10, Some(built.program));
    s.open_ended = true;
    s.program.hold_before_crack = true;
    s.playback.steps_per_tick = 5;
    s
}

#[test]
fn the_crack_waits_for_its_start_and_speed_changes_reach_the_solver() {
    let mut app = headless_app(crack_sim());
    for _ in 0..4 {
        app.update();
    }
    // Held at the crack stage: no steps, the front where it was.
    assert_eq!(steps(&app), 0);
    assert!(app.world().resource::<Simulation>().program.holding());
    app.world_mut().resource_mut::<Simulation>().program.hold_before_crack = false;
    for _ in 0..3 {
        app.update();
    }
    let (a1, step1) = {
        let s = app.world().resource::<Simulation>();
        (s.world.crack.as_ref().unwrap().length, s.world.step)
    };
    assert!(step1 > 0, "the crack stage runs once released");
    // The visualiser's slider writes the speed into the resource; the next ticks use it.
    app.world_mut()
        .resource_mut::<Simulation>()
        .world
        .crack
        .as_mut()
        .unwrap()
        .speed = 300.0;
    for _ in 0..3 {
        app.update();
    }
    let s = app.world().resource::<Simulation>();
    let c = s.world.crack.as_ref().unwrap();
    let expected = a1 + 300.0 * (s.world.step - step1) as f64 * s.world.params.dt;
    assert!((c.length - expected).abs() < 1e-12, "front {} vs {expected}", c.length);
    // Reset to the crack start: the state then, held again.
    let mut s = app.world_mut().resource_mut::<Simulation>();
    assert!(s.reset_to_crack());
    assert!(s.program.holding() && s.world.step == 0);
    assert!((s.world.crack.as_ref().unwrap().length - 1e-3).abs() < 1e-15);
}
