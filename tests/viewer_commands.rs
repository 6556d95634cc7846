//! Contract: the viewer's commands, headless. Keys, buttons and lesson steps all send a
//! `ViewerCommand`; one system applies it. Each command's effect on the simulation, the view
//! options, the camera and the lesson is checked here without a renderer, on the built-in
//! crack scene (`scenes/crack_demo.ron`: static squeeze, meridian crack), and both
//! shipped lessons read and step through.
#![cfg(feature = "app")]

use bevy::app::App;
use shellcrack::app::command::{RatioRuns, Requests};
use shellcrack::app::lesson::{LessonState, lesson_files, read_lesson};
use shellcrack::app::message::{CameraPreset, ViewerCommand as C};
use shellcrack::app::options::{ColourBy, RangeMode};
use shellcrack::app::scene::{ViewerScene, load};
use shellcrack::app::{CameraState, Simulation, ViewOptions, headless_viewer};
use shellcrack::dem::CrackSpeed;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The commands do not depend on the lattice's resolution: the tests run the built-in scene
/// at 1.5 elements through its wall (7 306 elements against its 17 317) to stay quick.
const LIGHTER: &str = "geometry.element=ThroughThickness(1.5)";

/// The `--set` overrides of a lesson, and [`LIGHTER`].
fn lighter(set: &[String]) -> Vec<String> {
    set.iter().cloned().chain([LIGHTER.to_string()]).collect()
}

fn viewer() -> App {
    viewer_with(&[])
}

/// The viewer on the default scene with `set` and [`LIGHTER`].
fn viewer_with(set: &[String]) -> App {
    let (built, _) = load(Some(&root().join("scenes/crack_demo.ron")), &lighter(set)).unwrap();
    let mut app = headless_viewer(built, None);
    app.update();
    app
}

fn send(app: &mut App, c: C) {
    app.world_mut().write_message(c);
    app.update();
}

fn sim(app: &App) -> &Simulation {
    app.world().resource::<Simulation>()
}

fn opts(app: &App) -> &ViewOptions {
    app.world().resource::<ViewOptions>()
}

/// Runs until the crack waits at its start (the static squeeze done).
fn to_crack_start(app: &mut App) {
    send(app, C::SetStepsPerTick(400));
    for _ in 0..20 {
        if sim(app).program.holding() {
            return;
        }
        app.update();
    }
    panic!("the crack stage never came: {:?}", sim(app).program.stage());
}

#[test]
fn playback_commands() {
    let mut app = viewer();
    assert!(!sim(&app).playback.paused);
    send(&mut app, C::TogglePause);
    assert!(sim(&app).playback.paused);
    send(&mut app, C::Pause);
    assert!(sim(&app).playback.paused, "Pause keeps it paused");
    // The static squeeze runs within the first ticks; the crack waits for its start.
    send(&mut app, C::Run);
    to_crack_start(&mut app);
    assert_eq!(sim(&app).world.step, 0, "no dynamic step in a static squeeze");
    send(&mut app, C::StartCrack);
    send(&mut app, C::Pause);
    let at = sim(&app).world.step;
    app.update();
    assert_eq!(sim(&app).world.step, at, "paused: no steps");
    send(&mut app, C::Step);
    app.update();
    assert_eq!(sim(&app).world.step, at + 1, "one single step");
    send(&mut app, C::Run);
    send(&mut app, C::SetStepsPerTick(37));
    assert_eq!(sim(&app).playback.steps_per_tick, 37);
    let at = sim(&app).world.step;
    app.update();
    assert_eq!(sim(&app).world.step, at + 37);
    send(&mut app, C::Reset);
    assert_eq!(sim(&app).world.step, 0, "back to the start of the scene");
}

#[test]
fn crack_commands() {
    let mut app = viewer();
    to_crack_start(&mut app);
    let c_r = app.world().resource::<ViewerScene>().c_r().unwrap();
    send(&mut app, C::SetCrackSpeed(CrackSpeed::Fraction(0.6)));
    let v = sim(&app).world.crack.as_ref().unwrap().speed;
    assert!((v - 0.6 * c_r).abs() < 1e-9 * c_r, "{v} vs {}", 0.6 * c_r);
    // The one bound, the scene validator's: a front runs at most at c_R.
    send(&mut app, C::SetCrackSpeed(CrackSpeed::Fraction(1.7)));
    let v = sim(&app).world.crack.as_ref().unwrap().speed;
    assert!(
        (v - CrackSpeed::MAX_FRACTION * c_r).abs() < 1e-9 * c_r,
        "capped at c_R: {v}"
    );
    send(&mut app, C::SetCrackSpeed(CrackSpeed::MetresPerSecond(2.0 * c_r)));
    let v = sim(&app).world.crack.as_ref().unwrap().speed;
    assert!((v - c_r).abs() < 1e-9 * c_r, "a speed in m/s too: {v}");
    send(&mut app, C::SetCrackSpeed(CrackSpeed::Fraction(-0.5)));
    assert_eq!(
        sim(&app).world.crack.as_ref().unwrap().speed,
        v,
        "a negative speed is ignored"
    );
    send(&mut app, C::SetCrackSpeed(CrackSpeed::Fraction(0.6)));
    let start = sim(&app).world.step;
    // Pause a quarter of the way along the path.
    send(&mut app, C::PauseAtFront(Some(0.25)));
    let at = sim(&app).playback.pause_at_length.unwrap();
    send(&mut app, C::StartCrack);
    for _ in 0..40 {
        app.update();
        if sim(&app).playback.paused {
            break;
        }
    }
    let s = sim(&app);
    let crack = s.world.crack.as_ref().unwrap();
    assert!(s.playback.paused, "paused at the front");
    assert!(crack.length >= at && crack.length < at + 400.0 * crack.speed * s.world.params.dt);
    assert!(s.world.step > start);
    send(&mut app, C::ResetToCrack);
    let s = sim(&app);
    assert_eq!(s.world.step, start, "back at the crack start");
    assert!(s.program.holding());
    // The run left was analysed on the way back: its point comes in.
    let mut runs = app.world_mut().resource_mut::<RatioRuns>();
    runs.wait();
    assert_eq!(runs.points.len() + runs.too_short, 1);
}

#[test]
fn a_finished_crack_run_adds_its_point_to_the_ratio_plot() {
    // A third of the meridian at 0.6 c_R (30 µs): the point's quasi-static growth is then a
    // third of the whole crack's (which took six minutes of the suite).
    let mut app =
        viewer_with(&["stages=[StaticSqueeze(advance: 0.1e-3, increments: 5), Crack(Duration(30e-6))]".into()]);
    to_crack_start(&mut app);
    send(&mut app, C::SetCrackSpeed(CrackSpeed::Fraction(0.6)));
    send(&mut app, C::StartCrack);
    for _ in 0..60 {
        app.update();
        let s = sim(&app);
        if s.program.crack_stage_done() {
            break;
        }
    }
    app.update();
    let mut runs = app.world_mut().resource_mut::<RatioRuns>();
    runs.wait();
    assert_eq!(runs.points.len(), 1, "one run, one point");
    let (speed, f) = &runs.points[0];
    let CrackSpeed::Fraction(speed) = *speed else {
        panic!("the scene knows c_R: {speed:?}")
    };
    assert!((speed - 0.6).abs() < 1e-12);
    assert!(f.ratio > 0.0 && f.ratio < 1.0, "G_ID/G_I0 = {}", f.ratio);
}

#[test]
fn display_commands() {
    let mut app = viewer();
    send(&mut app, C::ToggleElements);
    assert!(!opts(&app).show_elements);
    send(&mut app, C::ToggleBeams);
    assert!(opts(&app).show_beams);
    send(&mut app, C::ShowBeams(false));
    assert!(!opts(&app).show_beams);
    send(&mut app, C::SetColour(ColourBy::AxialStress));
    assert_eq!(opts(&app).colour_by, ColourBy::AxialStress);
    send(&mut app, C::NextColour);
    assert_eq!(opts(&app).colour_by, ColourBy::Displacement);
    for _ in 0..3 {
        app.update();
    }
    send(&mut app, C::HoldRange);
    let held = opts(&app).range.clone();
    assert_eq!(held.mode, RangeMode::Held);
    let ([lo, hi], from) = held.held.clone().unwrap();
    assert!(lo == 0.0 && hi > 0.0, "{lo} {hi}");
    assert!(from.starts_with("step "), "{from}");
    // Another quantity is held from the state now, not with the old one's range.
    send(&mut app, C::SetColour(ColourBy::Velocity));
    assert_ne!(opts(&app).range.held.as_ref().unwrap().0, [lo, hi]);
    send(&mut app, C::SetRange(0.0, 2.0));
    assert_eq!(opts(&app).range.mode, RangeMode::Typed(0.0, 2.0));
    send(&mut app, C::SetRange(2.0, 1.0));
    assert_eq!(
        opts(&app).range.mode,
        RangeMode::Typed(0.0, 2.0),
        "an empty range is refused"
    );
    send(&mut app, C::FrameRange);
    assert_eq!(opts(&app).range.mode, RangeMode::Frame);
    send(&mut app, C::SetAmplification(250.0));
    assert_eq!(
        (opts(&app).amplification, opts(&app).auto_amplification),
        (250.0, false)
    );
    send(&mut app, C::FocusEnergy(Some("kinetic".into())));
    assert_eq!(opts(&app).energy_focus.as_deref(), Some("kinetic"));
    send(&mut app, C::ToggleHelp);
    assert!(opts(&app).help);
    send(&mut app, C::Screenshot);
    assert!(app.world().resource::<Requests>().screenshot);
    send(&mut app, C::ToggleMovie);
    assert!(app.world().resource::<Requests>().movie);
}

#[test]
fn the_home_camera_looks_across_the_crack_path() {
    let mut app = viewer();
    // The meridian crack of crack_demo: axis z, normal x; the fronts run along y at the
    // equator, and the camera looks from +y, 30° up.
    let c = *app.world().resource::<CameraState>();
    let d = c.direction();
    assert!(d.x.abs() < 1e-6 && d.y > 0.8 && d.z > 0.4, "{d}");
    send(&mut app, C::Camera(CameraPreset::Top));
    assert_eq!(app.world().resource::<CameraState>().pitch, 1.55);
    send(&mut app, C::Camera(CameraPreset::Home));
    assert_eq!(*app.world().resource::<CameraState>(), c);
}

#[test]
fn the_crack_start_sets_the_amplification_and_may_hold_the_range() {
    let mut app = viewer();
    app.world_mut().resource_mut::<ViewOptions>().hold_at_crack_start = true;
    to_crack_start(&mut app);
    assert_eq!(opts(&app).amplification, 100.0, "not before the crack starts");
    send(&mut app, C::StartCrack);
    app.update();
    let o = opts(&app);
    // The largest displacement at the crack start shown as two element diameters.
    let w = sim(&app).program.crack_start.as_deref().unwrap();
    let u = (0..w.elements.len())
        .map(|k| w.elements.displacement(k).length())
        .fold(0.0, f64::max);
    let d = 2.0 * w.elements.radius.iter().sum::<f64>() / w.elements.len() as f64;
    assert!(
        (o.amplification as f64 * u / d - 2.0).abs() < 1e-3,
        "{}",
        o.amplification
    );
    assert_eq!(o.range.mode, RangeMode::Held);
    assert!(o.range.describe().contains("the crack start"), "{}", o.range.describe());
}

#[test]
fn recording_saves_the_energies_since_it_began() {
    let mut app = viewer();
    let dir = std::env::temp_dir().join(format!("shellcrack-viewer-rec-{}", std::process::id()));
    app.world_mut().resource_mut::<ViewerScene>().save_dir = dir.clone();
    send(&mut app, C::ToggleRecord);
    for _ in 0..3 {
        app.update();
    }
    send(&mut app, C::ToggleRecord);
    let saved = app.world().resource::<ViewerScene>().last_saved.clone().unwrap();
    let energies = std::fs::read_to_string(Path::new(&saved).join("energies.csv")).unwrap();
    assert!(energies.lines().count() >= 2, "{energies}");
    assert!(Path::new(&saved).join("summary.json").is_file());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn loading_a_scene_rebuilds_the_view_and_a_bad_one_says_why() {
    let mut app = viewer();
    let n = sim(&app).world.elements.len();
    send(&mut app, C::LoadScene(Some(root().join("scenes/bar_bending.ron"))));
    let scene = app.world().resource::<ViewerScene>();
    assert_eq!(scene.generation, 1, "the renderer is told");
    assert_ne!(sim(&app).world.elements.len(), n);
    send(&mut app, C::LoadScene(Some(root().join("scenes/none.ron"))));
    let scene = app.world().resource::<ViewerScene>();
    assert!(scene.error.as_ref().unwrap().contains("none.ron"), "{:?}", scene.error);
    assert_eq!(scene.generation, 1, "the scene shown stays");
}

#[test]
fn the_shipped_lessons_read_and_step_back_and_forth() {
    let files = lesson_files(&root().join("scenes/lessons"));
    assert!(files.len() >= 2, "{files:?}");
    for f in files {
        let (lesson, scene) = read_lesson(&f).unwrap();
        assert!(scene.is_file());
        assert!(lesson.steps.len() >= 4, "{}", f.display());
    }
}

#[test]
fn a_lesson_takes_its_steps_and_back_restores_the_state() {
    let file = root().join("scenes/lessons/fast_crack.ron");
    let (lesson, scene) = read_lesson(&file).unwrap();
    let (built, _) = load(Some(&scene), &lighter(&lesson.set)).unwrap();
    let mut app = headless_viewer(built, Some(LessonState::new(lesson, file)));
    app.update();
    assert!(sim(&app).playback.paused, "a lesson starts paused");
    assert_eq!(opts(&app).range.mode, RangeMode::Typed(0.0, 1e-4), "step 1's range");
    // Step 2: the loading runs, the crack waits at its start.
    send(&mut app, C::LessonNext);
    assert_eq!(app.world().resource::<LessonState>().current, 1);
    send(&mut app, C::SetStepsPerTick(400));
    for _ in 0..20 {
        app.update();
    }
    assert!(sim(&app).program.holding());
    assert_eq!(opts(&app).energy_focus.as_deref(), Some("strain"));
    let at_crack_start = sim(&app).world.step;
    // Step 3: the crack at 0.1 c_R, to pause half way to the equator.
    send(&mut app, C::LessonNext);
    let c_r = app.world().resource::<ViewerScene>().c_r().unwrap();
    let s = sim(&app);
    assert!((s.world.crack.as_ref().unwrap().speed - 0.1 * c_r).abs() < 1e-9 * c_r);
    assert!(s.playback.pause_at_length.is_some() && !s.program.holding());
    for _ in 0..5 {
        app.update();
    }
    assert!(sim(&app).world.step > at_crack_start);
    // Back: the state step 3 was entered from, paused.
    send(&mut app, C::LessonBack);
    let s = sim(&app);
    assert_eq!(app.world().resource::<LessonState>().current, 1);
    assert!(s.playback.paused && s.program.holding());
    assert_eq!(s.world.step, at_crack_start);
    assert_eq!(opts(&app).energy_focus.as_deref(), Some("strain"));
}

#[test]
fn the_fast_crack_lesson_ends_with_the_slow_run_above_the_fast_one_on_the_ratio_plot() {
    // The lesson's point: the slower crack passes the larger share of the released energy to
    // its tip. Stepped through as a teacher would, each step run until it pauses or waits.
    let file = root().join("scenes/lessons/fast_crack.ron");
    let (lesson, scene) = read_lesson(&file).unwrap();
    let (built, _) = load(Some(&scene), &lighter(&lesson.set)).unwrap();
    let mut app = headless_viewer(built, Some(LessonState::new(lesson, file)));
    app.update();
    send(&mut app, C::SetStepsPerTick(400));
    let run_until = |app: &mut App, done: &dyn Fn(&Simulation) -> bool| {
        for _ in 0..200 {
            app.update();
            if done(sim(app)) {
                return;
            }
        }
        panic!("the step never ended");
    };
    send(&mut app, C::LessonNext); // squeeze: the crack waits
    run_until(&mut app, &|s| s.program.holding());
    for _ in 0..2 {
        send(&mut app, C::LessonNext); // the slow crack, paused half way to the equator; then the rerun
        send(&mut app, C::SetStepsPerTick(400));
        run_until(&mut app, &|s| s.playback.paused);
        if app.world().resource::<LessonState>().current == 2 {
            send(&mut app, C::LessonNext); // colour by velocity
        }
    }
    send(&mut app, C::LessonNext); // analyse the fast run
    assert_eq!(app.world().resource::<LessonState>().current, 5);
    let mut runs = app.world_mut().resource_mut::<RatioRuns>();
    runs.wait();
    let mut points: Vec<(f64, f64)> = runs
        .points
        .iter()
        .map(|(v, f)| match v {
            CrackSpeed::Fraction(v) => (*v, f.ratio),
            CrackSpeed::MetresPerSecond(_) => panic!("the scene knows c_R: {v:?}"),
        })
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(points.len(), 2, "{points:?} ({} too short)", runs.too_short);
    assert!(
        (points[0].0 - 0.1).abs() < 1e-9 && (points[1].0 - 0.6).abs() < 1e-9,
        "{points:?}"
    );
    assert!(points[0].1 > points[1].1 && points[1].1 > 0.0, "{points:?}");
}
