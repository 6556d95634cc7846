//! The interactive visualiser (feature `gui`): the same `SimPlugin` as headless runs, with a
//! window, elements drawn as low-poly spheres and beams as one line-list mesh, both coloured
//! by displacement (or velocity) magnitude with viridis, an orbit camera and an egui panel.
//!
//! Elements share one mesh; their colour is one of `BINS` shared materials, so they batch
//! into at most `BINS` draw calls. Beams are one mesh whose positions and colours are
//! rewritten in place each frame.

use super::sim::{SimPlugin, Simulation};
use crate::output::colormap::{bin, viridis};
use crate::output::{Summary, write_energies, write_summary};
use crate::scene::{Built, build_scene, load_scene, parse_scene};
use bevy::asset::RenderAssetUsages;
use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll, MouseScrollUnit};
use bevy::mesh::PrimitiveTopology;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured, save_to_disk};
use bevy_egui::input::EguiWantsInput;
use bevy_egui::{EguiContexts, EguiPlugin, EguiPrimaryContextPass, egui};
use std::path::{Path, PathBuf};

/// Colour bins (shared element materials).
const BINS: usize = 48;
/// Scene metres → view units (millimetres), so that f32 and the camera's near plane are
/// comfortable at the scale of these specimens.
const VIEW_SCALE: f32 = 1000.0;
/// The built-in scene.
const DEFAULT_SCENE: &str = include_str!("../../scenes/crack_demo.ron");

/// What the colour shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColourBy {
    /// |x − x_ref| [m]
    Displacement,
    /// |v| [m/s]
    Velocity,
}

/// Display options.
#[derive(Resource, Debug)]
pub struct ViewOptions {
    /// draw elements
    pub show_elements: bool,
    /// draw beams
    pub show_beams: bool,
    /// displacement amplification factor [-]
    pub amplification: f32,
    /// what the colour shows
    pub colour_by: ColourBy,
    /// top of the colour range (None: automatic)
    pub range: Option<f64>,
    /// clip away elements with y above this fraction of the box (1 = no clipping)
    pub clip: f32,
    /// help window open
    pub help: bool,
    /// draw fully released beams (dark red) instead of hiding them
    pub show_released: bool,
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self { show_elements: true, show_beams: false, amplification: 100.0, colour_by: ColourBy::Displacement, range: None, clip: 1.0, help: false, show_released: false }
    }
}

/// The scene being shown and how to rebuild it.
#[derive(Resource)]
struct SceneState {
    built: Built,
    label: String,
    available: Vec<PathBuf>,
    overrides: Vec<String>,
    error: Option<String>,
    recording_from: Option<usize>,
    last_saved: Option<String>,
    colour_max: f64,
    /// centre and diagonal of the elements' reference positions, in view units
    bounds: (Vec3, f32),
    /// hold the crack until the user starts it (not in screenshot mode)
    hold_crack: bool,
    /// DEM steps per fixed tick chosen on the command line
    steps_per_tick: Option<u64>,
}

#[derive(Resource)]
struct Palette(Vec<Handle<StandardMaterial>>);

#[derive(Resource)]
struct Shapes {
    sphere: Handle<Mesh>,
    beams: Handle<Mesh>,
    beam_material: Handle<StandardMaterial>,
}

#[derive(Component)]
struct ElementView(usize);

#[derive(Component)]
struct BeamView;

/// Entities that show the scene (despawned when another scene is loaded).
type ViewEntities = Or<(With<ElementView>, With<BeamView>)>;

#[derive(Component)]
struct OrbitCamera {
    target: Vec3,
    distance: f32,
    yaw: f32,
    pitch: f32,
    home: (Vec3, f32),
}

#[derive(Resource, Default)]
struct ScreenshotPlan {
    path: Option<PathBuf>,
    frames: u32,
    frame: u32,
    taken: bool,
    done: bool,
}

/// CPU time of the main-world systems outside the DEM step (element and beam sync, UI) [s].
#[derive(Resource, Default)]
struct SyncTimer {
    seconds: f64,
    frames: u32,
}

#[derive(Resource, Default)]
struct FrameStats {
    frame_ms: f32,
    steps_per_s: f64,
    last_step: u64,
    last_time: Option<std::time::Instant>,
}

/// A reason the viewer cannot start.
fn no_display() -> Option<String> {
    #[cfg(target_os = "linux")]
    {
        if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
            return Some(
                "no display found (neither DISPLAY nor WAYLAND_DISPLAY is set): the visualiser needs a desktop session. \
                 Run scenes headless with `shellcrack run <scene.ron> --out <dir>`, or under a virtual display with `xvfb-run -a shellcrack view`"
                    .into(),
            );
        }
    }
    None
}

fn load(scene: Option<&Path>, overrides: &[String]) -> Result<(Built, String), String> {
    let loaded = match scene {
        Some(p) => load_scene(p, overrides).map_err(|e| e.to_string())?,
        None => parse_scene(DEFAULT_SCENE, Path::new("built-in:crack_demo.ron"), overrides).map_err(|e| e.to_string())?,
    };
    let built = build_scene(&loaded).map_err(|e| e.to_string())?;
    let label = scene.map_or_else(|| "built-in: crack_demo".to_string(), |p| p.display().to_string());
    Ok((built, label))
}

fn scene_files() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir("scenes")
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.extension().is_some_and(|e| e == "ron")).collect())
        .unwrap_or_default();
    v.sort();
    v
}

fn new_simulation(built: &Built, hold_crack: bool, steps_per_tick: Option<u64>) -> Simulation {
    let mut sim = Simulation::new(built.world.clone(), built.record_every, Some(built.program.clone()));
    sim.open_ended = true;
    sim.program.hold_before_crack = hold_crack;
    // Keep the DEM within about 12 ms of a frame at ~15 million beam-steps/s.
    sim.playback.steps_per_tick = steps_per_tick.unwrap_or((180_000 / built.world.beams.len().max(1) as u64).clamp(1, 1000));
    sim.playback.paused = false;
    sim
}

/// Opens the visualiser on `scene` (or the built-in scene). With `screenshot`, renders
/// `frames` frames, saves a PNG and exits.
/// `steps_per_tick` overrides the DEM steps per displayed frame. In screenshot mode the crack
/// starts without waiting for the user.
pub fn run_viewer(scene: Option<PathBuf>, overrides: Vec<String>, screenshot: Option<PathBuf>, frames: u32, steps_per_tick: Option<u64>) -> Result<(), String> {
    if let Some(why) = no_display() {
        return Err(why);
    }
    let (built, label) = load(scene.as_deref(), &overrides)?;
    let hold_crack = screenshot.is_none();
    let sim = new_simulation(&built, hold_crack, steps_per_tick);
    let state = SceneState {
        built,
        label,
        available: scene_files(),
        overrides,
        error: None,
        recording_from: None,
        last_saved: None,
        colour_max: 0.0,
        bounds: bounds(&sim),
        hold_crack,
        steps_per_tick,
    };
    App::new()
        .add_plugins(DefaultPlugins.set(WindowPlugin {
            primary_window: Some(Window { title: "shellcrack".into(), resolution: (1280u32, 720u32).into(), ..default() }),
            ..default()
        }))
        .add_plugins(EguiPlugin::default())
        .add_plugins(SimPlugin)
        .insert_resource(ClearColor(Color::srgb(0.12, 0.12, 0.14)))
        // One DEM tick per displayed frame at 60 Hz; after a slow frame at most three ticks
        // catch up, so that a heavy scene slows down instead of freezing the window.
        .insert_resource(Time::<Fixed>::from_hz(60.0))
        .add_systems(Startup, |mut t: ResMut<Time<Virtual>>| t.set_max_delta(std::time::Duration::from_millis(50)))
        .insert_resource(sim)
        .insert_resource(state)
        .insert_resource(ViewOptions::default())
        .insert_resource(ScreenshotPlan { path: screenshot, frames, ..default() })
        .insert_resource(FrameStats::default())
        .insert_resource(SyncTimer::default())
        .add_systems(Startup, setup)
        // sync_beams uses the colour range that sync_elements finds.
        .add_systems(Update, (keyboard, orbit_camera, (sync_elements, sync_beams).chain(), frame_stats, screenshot_plan))
        .add_systems(EguiPrimaryContextPass, panel)
        .run();
    Ok(())
}

fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    sim: Res<Simulation>,
    plan: Res<ScreenshotPlan>,
    state: Res<SceneState>,
) {
    let palette: Vec<Handle<StandardMaterial>> = (0..BINS)
        .map(|k| {
            let c = viridis((k as f64 + 0.5) / BINS as f64);
            materials.add(StandardMaterial { base_color: Color::srgb(c[0], c[1], c[2]), perceptual_roughness: 0.6, ..default() })
        })
        .collect();
    let sphere = meshes.add(Sphere::new(1.0).mesh().ico(1).expect("icosphere"));
    let (pos, col) = beam_vertices(&sim, &ViewOptions::default(), 1.0);
    let beams = meshes.add(
        Mesh::new(PrimitiveTopology::LineList, RenderAssetUsages::default())
            .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, pos)
            .with_inserted_attribute(Mesh::ATTRIBUTE_COLOR, col),
    );
    let beam_material = materials.add(StandardMaterial { base_color: Color::WHITE, unlit: true, ..default() });
    let shapes = Shapes { sphere, beams, beam_material };
    spawn_views(&mut commands, &sim, &shapes, &palette);
    commands.insert_resource(GlobalAmbientLight { brightness: 400.0, ..default() });
    commands.spawn((DirectionalLight { illuminance: 6000.0, ..default() }, Transform::from_xyz(1.0, -2.0, 3.0).looking_at(Vec3::ZERO, Vec3::Z)));
    let (centre, size) = state.bounds;
    let home = (centre, 1.6 * size);
    let mut cam = OrbitCamera { target: centre, distance: home.1, yaw: -0.6, pitch: 0.6, home };
    let t = camera_transform(&mut cam);
    // Multisampling costs four times the frame on a software renderer (the CI screenshot test
    // under lavapipe), so screenshot mode renders without it.
    let msaa = if plan.path.is_some() { Msaa::Off } else { Msaa::Sample4 };
    commands.spawn((Camera3d::default(), msaa, t, cam));
    commands.insert_resource(Palette(palette));
    commands.insert_resource(shapes);
}

fn spawn_views(commands: &mut Commands, sim: &Simulation, shapes: &Shapes, palette: &[Handle<StandardMaterial>]) {
    let e = &sim.world.elements;
    for k in 0..e.len() {
        let p = (e.position[k].as_vec3()) * VIEW_SCALE;
        commands.spawn((
            ElementView(k),
            Mesh3d(shapes.sphere.clone()),
            MeshMaterial3d(palette[0].clone()),
            Transform::from_translation(p).with_scale(Vec3::splat(e.radius[k] as f32 * VIEW_SCALE)),
        ));
    }
    commands.spawn((BeamView, Mesh3d(shapes.beams.clone()), MeshMaterial3d(shapes.beam_material.clone()), Transform::IDENTITY));
}

fn bounds(sim: &Simulation) -> (Vec3, f32) {
    let e = &sim.world.elements;
    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for x in &e.reference {
        lo = lo.min(x.as_vec3());
        hi = hi.max(x.as_vec3());
    }
    (0.5 * (lo + hi) * VIEW_SCALE, ((hi - lo).length() * VIEW_SCALE).max(1.0))
}

fn camera_transform(c: &mut OrbitCamera) -> Transform {
    c.pitch = c.pitch.clamp(-1.55, 1.55);
    let dir = Vec3::new(c.pitch.cos() * c.yaw.cos(), c.pitch.cos() * c.yaw.sin(), c.pitch.sin());
    Transform::from_translation(c.target + c.distance * dir).looking_at(c.target, Vec3::Z)
}

/// The colour quantity of element `k` and the top of its range.
fn colour_value(sim: &Simulation, by: ColourBy, k: usize) -> f64 {
    let e = &sim.world.elements;
    match by {
        ColourBy::Displacement => e.displacement(k).length(),
        ColourBy::Velocity => e.velocity[k].length(),
    }
}

fn colour_top(sim: &Simulation, opts: &ViewOptions) -> f64 {
    opts.range.unwrap_or_else(|| {
        let n = sim.world.elements.len();
        (0..n).map(|k| colour_value(sim, opts.colour_by, k)).fold(0.0f64, f64::max)
    })
}

fn sync_elements(
    sim: Res<Simulation>,
    opts: Res<ViewOptions>,
    palette: Res<Palette>,
    mut state: ResMut<SceneState>,
    mut q: Query<(&ElementView, &mut Transform, &mut MeshMaterial3d<StandardMaterial>, &mut Visibility)>,
    mut timer: ResMut<SyncTimer>,
) {
    let start = std::time::Instant::now();
    timer.frames += 1;
    let top = colour_top(&sim, &opts);
    state.colour_max = top;
    let e = &sim.world.elements;
    let (centre, size) = state.bounds;
    let clip_y = centre.y + (opts.clip - 0.5) * size;
    for (view, mut t, mut mat, mut vis) in &mut q {
        let k = view.0;
        if k >= e.len() {
            continue;
        }
        let shown = e.reference[k].y as f32 * VIEW_SCALE <= clip_y || opts.clip >= 1.0;
        let want = if opts.show_elements && shown { Visibility::Inherited } else { Visibility::Hidden };
        if *vis != want {
            *vis = want;
        }
        if want == Visibility::Hidden {
            continue;
        }
        let p = (e.reference[k] + e.displacement(k) * opts.amplification as f64).as_vec3() * VIEW_SCALE;
        if t.translation != p {
            t.translation = p;
        }
        let b = bin(colour_value(&sim, opts.colour_by, k), top, BINS);
        if mat.0 != palette.0[b] {
            mat.0 = palette.0[b].clone();
        }
    }
    timer.seconds += start.elapsed().as_secs_f64();
}

fn sync_beams(
    sim: Res<Simulation>,
    opts: Res<ViewOptions>,
    state: Res<SceneState>,
    shapes: Res<Shapes>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut q: Query<&mut Visibility, With<BeamView>>,
    mut timer: ResMut<SyncTimer>,
) {
    let start = std::time::Instant::now();
    for mut v in &mut q {
        let want = if opts.show_beams { Visibility::Inherited } else { Visibility::Hidden };
        if *v != want {
            *v = want;
        }
    }
    if !opts.show_beams {
        return;
    }
    let (pos, col) = beam_vertices(&sim, &opts, state.colour_max);
    if let Some(mut mesh) = meshes.get_mut(&shapes.beams) {
        mesh.insert_attribute(Mesh::ATTRIBUTE_POSITION, pos);
        mesh.insert_attribute(Mesh::ATTRIBUTE_COLOR, col);
    }
    timer.seconds += start.elapsed().as_secs_f64();
}

/// Colour of a partly released beam (release factor between 0 and 1).
const RELEASING: [f32; 4] = [1.0, 0.25, 0.2, 1.0];
/// Colour of a fully released beam, when shown.
const RELEASED: [f32; 4] = [0.45, 0.05, 0.05, 1.0];

/// Line-list vertices (two per beam) and their colours, for colour range `[0, top]`: intact
/// beams by the colour map, releasing ones red, released ones dark red or hidden (a
/// zero-length line).
fn beam_vertices(sim: &Simulation, opts: &ViewOptions, top: f64) -> (Vec<[f32; 3]>, Vec<[f32; 4]>) {
    let (e, b) = (&sim.world.elements, &sim.world.beams);
    let amp = opts.amplification as f64;
    let mut pos = Vec::with_capacity(2 * b.len());
    let mut col = Vec::with_capacity(2 * b.len());
    let at = |k: usize| ((e.reference[k] + e.displacement(k) * amp).as_vec3() * VIEW_SCALE).to_array();
    for k in 0..b.len() {
        let (i, j) = (b.i[k] as usize, b.j[k] as usize);
        let f = b.factor[k];
        if f == 0.0 && !opts.show_released {
            pos.extend([at(i), at(i)]);
            col.extend([RELEASED, RELEASED]);
            continue;
        }
        for end in [i, j] {
            pos.push(at(end));
            col.push(if f == 0.0 {
                RELEASED
            } else if f < 1.0 {
                RELEASING
            } else {
                let c = viridis(colour_value(sim, opts.colour_by, end) / top.max(f64::MIN_POSITIVE));
                [c[0], c[1], c[2], 1.0]
            });
        }
    }
    (pos, col)
}

fn orbit_camera(
    buttons: Res<ButtonInput<MouseButton>>,
    motion: Res<AccumulatedMouseMotion>,
    scroll: Res<AccumulatedMouseScroll>,
    egui_input: Res<EguiWantsInput>,
    mut q: Query<(&mut OrbitCamera, &mut Transform)>,
) {
    if egui_input.wants_pointer_input() || egui_input.is_pointer_over_area() {
        return;
    }
    for (mut c, mut t) in &mut q {
        let d = motion.delta;
        if buttons.pressed(MouseButton::Left) {
            c.yaw -= d.x * 0.008;
            c.pitch += d.y * 0.008;
        }
        if buttons.pressed(MouseButton::Right) || buttons.pressed(MouseButton::Middle) {
            let right = t.right().as_vec3();
            let up = t.up().as_vec3();
            let s = c.distance * 0.0015;
            c.target += (-d.x * right + d.y * up) * s;
        }
        let lines = match scroll.unit {
            MouseScrollUnit::Line => scroll.delta.y,
            MouseScrollUnit::Pixel => scroll.delta.y / 40.0,
        };
        if lines != 0.0 {
            c.distance *= (1.0 - 0.1 * lines).clamp(0.5, 1.5);
        }
        *t = camera_transform(&mut c);
    }
}

fn keyboard(
    keys: Res<ButtonInput<KeyCode>>,
    egui_input: Res<EguiWantsInput>,
    mut sim: ResMut<Simulation>,
    mut opts: ResMut<ViewOptions>,
    state: Res<SceneState>,
    mut q: Query<(&mut OrbitCamera, &mut Transform)>,
) {
    if egui_input.wants_keyboard_input() {
        return;
    }
    if keys.just_pressed(KeyCode::Space) {
        sim.playback.paused = !sim.playback.paused;
    }
    if keys.just_pressed(KeyCode::KeyS) {
        sim.playback.paused = true;
        sim.playback.pending_steps += 1;
    }
    if keys.just_pressed(KeyCode::KeyR) {
        *sim = new_simulation(&state.built, state.hold_crack, state.steps_per_tick);
    }
    if keys.just_pressed(KeyCode::KeyC) {
        sim.program.hold_before_crack = false;
    }
    if keys.just_pressed(KeyCode::KeyH) || keys.just_pressed(KeyCode::F1) {
        opts.help = !opts.help;
    }
    if keys.just_pressed(KeyCode::KeyE) {
        opts.show_elements = !opts.show_elements;
    }
    if keys.just_pressed(KeyCode::KeyB) {
        opts.show_beams = !opts.show_beams;
    }
    for (mut c, mut t) in &mut q {
        let view = if keys.just_pressed(KeyCode::KeyF) || keys.just_pressed(KeyCode::Digit0) {
            Some((-0.6, 0.6))
        } else if keys.just_pressed(KeyCode::Digit1) {
            Some((-std::f32::consts::FRAC_PI_2, 0.0)) // front: looking along +y
        } else if keys.just_pressed(KeyCode::Digit2) {
            Some((0.0, 0.0)) // side: looking along −x
        } else if keys.just_pressed(KeyCode::Digit3) {
            Some((-std::f32::consts::FRAC_PI_2, 1.55)) // top: looking down −z
        } else {
            None
        };
        if let Some((yaw, pitch)) = view {
            c.yaw = yaw;
            c.pitch = pitch;
            c.target = c.home.0;
            c.distance = c.home.1;
            *t = camera_transform(&mut c);
        }
    }
}

fn frame_stats(time: Res<Time>, sim: Res<Simulation>, mut stats: ResMut<FrameStats>) {
    let dt = time.delta_secs() * 1000.0;
    stats.frame_ms = if stats.frame_ms == 0.0 { dt } else { 0.9 * stats.frame_ms + 0.1 * dt };
    let now = std::time::Instant::now();
    match stats.last_time {
        Some(t0) if now.duration_since(t0).as_secs_f64() >= 0.5 => {
            let steps = sim.world.step.saturating_sub(stats.last_step);
            stats.steps_per_s = steps as f64 / now.duration_since(t0).as_secs_f64();
            stats.last_step = sim.world.step;
            stats.last_time = Some(now);
        }
        None => {
            stats.last_step = sim.world.step;
            stats.last_time = Some(now);
        }
        _ => {}
    }
}

#[derive(Resource, Default)]
struct Captured(bool);

fn screenshot_plan(mut commands: Commands, mut plan: ResMut<ScreenshotPlan>, captured: Option<Res<Captured>>, timer: Res<SyncTimer>, sim: Res<Simulation>, mut exit: MessageWriter<AppExit>) {
    let Some(path) = plan.path.clone() else { return };
    plan.frame += 1;
    if plan.frame.is_multiple_of(10) {
        info!("frame {}", plan.frame);
    }
    if !plan.taken && plan.frame >= plan.frames {
        plan.taken = true;
        commands.insert_resource(Captured(false));
        commands.spawn(Screenshot::primary_window()).observe(save_to_disk(path.clone())).observe(|_: On<ScreenshotCaptured>, mut c: ResMut<Captured>| c.0 = true);
    }
    if plan.taken && !plan.done && captured.is_some_and(|c| c.0) && path.exists() {
        plan.done = true;
        let (n, ms) = (timer.frames.max(1), 1e3 * timer.seconds / timer.frames.max(1) as f64);
        println!("CPU time per frame outside the DEM step (element and beam sync, UI; main world only): {ms:.2} ms, mean over {n} frames");
        if let Some(c) = &sim.world.crack {
            let released = c.released(&sim.world.beams);
            println!("crack: step {}, a = {:.3e} m per front, {released} of {} path beams released", sim.world.step, c.length, c.beams.len());
        }
        exit.write(AppExit::Success);
    }
}

fn save_recording(sim: &Simulation, state: &SceneState, from: usize) -> Result<String, String> {
    let stamp = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let dir = PathBuf::from("recordings").join(format!("{}-{stamp}", if state.built.name.is_empty() { "scene" } else { &state.built.name }));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let rows = &sim.rows[from.min(sim.rows.len())..];
    write_energies(&dir.join("energies.csv"), rows).map_err(|e| e.to_string())?;
    let summary: Summary = super::headless::summarise(&state.built.name, sim);
    write_summary(&dir.join("summary.json"), &summary).map_err(|e| e.to_string())?;
    Ok(dir.display().to_string())
}

#[allow(clippy::too_many_arguments)]
fn panel(
    mut contexts: EguiContexts,
    mut commands: Commands,
    mut sim: ResMut<Simulation>,
    mut opts: ResMut<ViewOptions>,
    mut state: ResMut<SceneState>,
    stats: Res<FrameStats>,
    shapes: Res<Shapes>,
    palette: Res<Palette>,
    views: Query<Entity, ViewEntities>,
    mut cams: Query<&mut OrbitCamera>,
    mut timer: ResMut<SyncTimer>,
) -> Result {
    let start = std::time::Instant::now();
    let ctx = contexts.ctx_mut()?;
    let mut reload: Option<Option<PathBuf>> = None;
    egui::Window::new("shellcrack").default_pos([10.0, 10.0]).default_width(330.0).show(ctx, |ui| {
        ui.label(egui::RichText::new(&state.label).strong());
        let w = &sim.world;
        ui.label(format!("{} elements, {} beams, dt = {:.3e} s", w.elements.len(), w.beams.len(), w.dt));
        egui::ComboBox::from_label("scene").selected_text("open…").show_ui(ui, |ui| {
            if ui.selectable_label(false, "built-in: crack_demo").clicked() {
                reload = Some(None);
            }
            for p in state.available.clone() {
                if ui.selectable_label(false, p.display().to_string()).clicked() {
                    reload = Some(Some(p));
                }
            }
        });
        if let Some(e) = &state.error {
            ui.colored_label(egui::Color32::LIGHT_RED, e);
        }
        ui.separator();
        ui.horizontal(|ui| {
            let label = if sim.playback.paused { "▶ Run" } else { "⏸ Pause" };
            if ui.button(label).clicked() {
                sim.playback.paused = !sim.playback.paused;
            }
            if ui.button("Step").clicked() {
                sim.playback.paused = true;
                sim.playback.pending_steps += 1;
            }
            if ui.button("⟲ Reset").clicked() {
                *sim = new_simulation(&state.built, state.hold_crack, state.steps_per_tick);
            }
        });
        let mut spt = sim.playback.steps_per_tick;
        ui.add(egui::Slider::new(&mut spt, 1..=2000).logarithmic(true).text("steps per tick"));
        sim.playback.steps_per_tick = spt;
        ui.label(format!(
            "t = {:.4e} s, step {}   |   {:.0} steps/s   |   frame {:.1} ms",
            sim.world.time, sim.world.step, stats.steps_per_s, stats.frame_ms
        ));
        if let crate::dem::Status::BlownUp(b) = sim.world.status() {
            ui.colored_label(egui::Color32::LIGHT_RED, b.to_string());
        }
        ui.separator();
        ui.horizontal(|ui| {
            ui.checkbox(&mut opts.show_elements, "elements");
            ui.checkbox(&mut opts.show_beams, "beams");
            ui.radio_value(&mut opts.colour_by, ColourBy::Displacement, "|u|");
            ui.radio_value(&mut opts.colour_by, ColourBy::Velocity, "|v|");
        });
        ui.add(egui::Slider::new(&mut opts.amplification, 1.0..=1e5).logarithmic(true).text("amplification ×"));
        ui.add(egui::Slider::new(&mut opts.clip, 0.0..=1.0).text("clip (y)"));
        colour_bar(ui, &opts, state.colour_max);
        ui.separator();
        energy_plot(ui, &sim);
        ui.horizontal(|ui| {
            let recording = state.recording_from.is_some();
            if ui.selectable_label(recording, "⏺ Record").clicked() {
                if let Some(from) = state.recording_from.take() {
                    state.last_saved = Some(save_recording(&sim, &state, from).unwrap_or_else(|e| format!("cannot save: {e}")));
                } else {
                    state.recording_from = Some(sim.rows.len().saturating_sub(1));
                }
            }
            if ui.button("📷 Screenshot").clicked() {
                let _ = std::fs::create_dir_all("screenshots");
                let stamp = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_millis());
                let p = PathBuf::from("screenshots").join(format!("shellcrack-{stamp}.png"));
                commands.spawn(Screenshot::primary_window()).observe(save_to_disk(p.clone()));
                state.last_saved = Some(p.display().to_string());
            }
            if ui.button("? Help").clicked() {
                opts.help = !opts.help;
            }
        });
        if let Some(s) = &state.last_saved {
            ui.label(format!("saved: {s}"));
        }
        crack_controls(ui, &mut sim, &state, &mut opts);
    });
    if opts.help {
        let mut open = true;
        egui::Window::new("Keyboard and mouse").open(&mut open).show(ctx, |ui| {
            egui::Grid::new("keys").show(ui, |ui| {
                for (k, what) in [
                    ("Space", "run / pause"),
                    ("S", "single step (pauses)"),
                    ("R", "reset to the start of the scene"),
                    ("C", "start the crack (when it waits)"),
                    ("E / B", "show elements / beams"),
                    ("F or 0", "reset the view"),
                    ("1 / 2 / 3", "front / side / top view"),
                    ("H or F1", "this help"),
                    ("left drag", "orbit"),
                    ("right or middle drag", "pan"),
                    ("wheel", "zoom"),
                ] {
                    ui.label(egui::RichText::new(k).monospace());
                    ui.label(what);
                    ui.end_row();
                }
            });
        });
        opts.help = open;
    }
    if let Some(scene) = reload {
        match load(scene.as_deref(), &state.overrides) {
            Ok((built, label)) => {
                for e in &views {
                    commands.entity(e).despawn();
                }
                *sim = new_simulation(&built, state.hold_crack, state.steps_per_tick);
                state.built = built;
                state.label = label;
                state.error = None;
                state.recording_from = None;
                spawn_views(&mut commands, &sim, &shapes, &palette.0);
                state.bounds = bounds(&sim);
                let (centre, size) = state.bounds;
                for mut c in &mut cams {
                    c.home = (centre, 1.6 * size);
                    c.target = centre;
                    c.distance = 1.6 * size;
                }
            }
            Err(e) => state.error = Some(e),
        }
    }
    timer.seconds += start.elapsed().as_secs_f64();
    Ok(())
}

/// The crack section of the panel: stage, start, speed in units of c_R, reset to the crack
/// start, and the crack's state with a live G_ID.
fn crack_controls(ui: &mut egui::Ui, sim: &mut Simulation, state: &SceneState, opts: &mut ViewOptions) {
    ui.separator();
    let stages = sim.program.actions.len();
    let stage = match sim.program.stage() {
        Some(a) if sim.program.holding() => format!("stage {}/{stages}: {} — waiting for Start crack", sim.program.current + 1, a.name()),
        Some(a) => format!("stage {}/{stages}: {}", sim.program.current + 1, a.name()),
        None => "programme done (free run)".to_string(),
    };
    ui.label(stage);
    if sim.world.crack.is_none() {
        ui.label("this scene has no crack");
        return;
    }
    let c_r = state.built.fracture.as_ref().and_then(|f| f.c_r);
    ui.horizontal(|ui| {
        if ui.add_enabled(sim.program.holding(), egui::Button::new("⚡ Start crack")).clicked() {
            sim.program.hold_before_crack = false;
            sim.playback.paused = false;
        }
        if ui.add_enabled(sim.program.crack_start.is_some(), egui::Button::new("⟲ Reset to crack start")).clicked() {
            sim.reset_to_crack();
        }
        ui.checkbox(&mut opts.show_released, "show released beams");
    });
    let crack = sim.world.crack.as_mut().expect("checked");
    if let Some(cr) = c_r {
        let mut f = crack.speed / cr;
        ui.add(egui::Slider::new(&mut f, 0.01..=0.99).text("crack speed v/c_R"));
        crack.speed = f * cr;
        ui.label(format!("v = {:.0} m/s, c_R = {:.0} m/s", crack.speed, cr));
    } else {
        let mut v = crack.speed;
        ui.add(egui::Slider::new(&mut v, 1.0..=5000.0).logarithmic(true).text("crack speed [m/s]"));
        crack.speed = v;
    }
    let released = crack.released(&sim.world.beams);
    // Live G_ID: dD/dA over the last fifth of the crack's history.
    let h = &crack.history;
    let g = (h.len() > 10).then(|| {
        let (p, q) = (h[h.len() - 1 - h.len() / 5], h[h.len() - 1]);
        let da = crack.area(q.1) - crack.area(p.1);
        if da > 0.0 { (q.2 - p.2) / da } else { f64::NAN }
    });
    ui.label(format!(
        "a = {:.2} mm per front, {released} of {} path beams released, D = {:.3e} J{}",
        crack.length * 1e3,
        crack.beams.len(),
        sim.world.flows.crack,
        g.map_or(String::new(), |g| format!(", G_ID ≈ {g:.3} J/m² (recent)"))
    ));
    ui.label("G_I0 and the ratio need the quasi-static growth: run the scene headless (shellcrack run) for them.");
}

fn colour_bar(ui: &mut egui::Ui, opts: &ViewOptions, top: f64) {
    let (unit, scale, name) = match opts.colour_by {
        ColourBy::Displacement => ("µm", 1e6, "displacement"),
        ColourBy::Velocity => ("mm/s", 1e3, "velocity"),
    };
    ui.horizontal(|ui| {
        ui.label("0");
        let (rect, _) = ui.allocate_exact_size(egui::vec2(160.0, 14.0), egui::Sense::hover());
        let n = 32;
        for k in 0..n {
            let c = viridis((k as f64 + 0.5) / n as f64);
            let x0 = rect.left() + rect.width() * k as f32 / n as f32;
            let x1 = rect.left() + rect.width() * (k + 1) as f32 / n as f32;
            let r = egui::Rect::from_min_max(egui::pos2(x0, rect.top()), egui::pos2(x1, rect.bottom()));
            ui.painter().rect_filled(r, 0.0, egui::Color32::from_rgb((c[0] * 255.0) as u8, (c[1] * 255.0) as u8, (c[2] * 255.0) as u8));
        }
        ui.label(format!("{:.3} {unit}  |{name}|", top * scale));
    });
}

fn energy_plot(ui: &mut egui::Ui, sim: &Simulation) {
    use egui_plot::{Legend, Line, Plot, PlotPoints};
    let series = |f: &dyn Fn(&crate::output::EnergyRow) -> f64| -> PlotPoints<'static> {
        sim.rows.iter().map(|r| [r.time * 1e3, f(r) * 1e3]).collect::<Vec<[f64; 2]>>().into()
    };
    Plot::new("energies").height(150.0).legend(Legend::default()).x_axis_label("t [ms]").y_axis_label("mJ").show(ui, |p| {
        p.line(Line::new("kinetic", series(&|r| r.energies.kinetic())));
        p.line(Line::new("strain", series(&|r| r.energies.strain())));
        p.line(Line::new("external work", series(&|r| r.energies.external_work)));
        p.line(Line::new("damping", series(&|r| r.energies.damping)));
        p.line(Line::new("crack", series(&|r| r.energies.crack)));
    });
    ui.label(format!("energy balance error: {:.2e} (max {:.2e})", sim.balance.current_relative_error(), sim.balance.relative_error()));
}
