//! The interactive visualiser (feature `gui`): `SimPlugin` stepping a `Runner`, with a
//! window, elements drawn as low-poly spheres and beams as one line-list mesh, both coloured
//! by displacement or velocity magnitude or beam stress with viridis, a clipping plane, an
//! orbit camera and an egui panel.
//!
//! Elements share one mesh and one material and carry their colour value as a `MeshTag`, so
//! they draw in one call (`render.rs`). Beams are one mesh whose positions and colours are
//! rewritten in place each frame.

use super::render::{BeamLineMaterial, ElementMaterial, NO_CLIP, ViewMaterialsPlugin, linear};
use super::sim::{SimPlugin, SimSystems, Simulation};
use crate::output::colormap::{tag, viridis};
use crate::output::{Summary, write_energies, write_summary};
use crate::scene::{Built, build_scene, load_scene, parse_scene};
use bevy::asset::RenderAssetUsages;
use bevy::camera::visibility::NoFrustumCulling;
use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll, MouseScrollUnit};
use bevy::mesh::{MeshTag, PrimitiveTopology};
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured, save_to_disk};
use bevy_egui::input::EguiWantsInput;
use bevy_egui::{EguiContexts, EguiPlugin, EguiPrimaryContextPass, egui};
use std::path::{Path, PathBuf};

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
    /// largest normal stress of a beam, axial plus bending [Pa]; an element shows the largest
    /// of its beams
    BeamStress,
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
    /// clipping plane across `clip_axis` at this fraction of the box: what lies beyond it is
    /// not drawn (1 = no clipping)
    pub clip: f32,
    /// axis of the clipping plane's normal (0 x, 1 y, 2 z)
    pub clip_axis: usize,
    /// help window open
    pub help: bool,
    /// draw fully released beams (dark red) instead of hiding them
    pub show_released: bool,
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self {
            show_elements: true,
            show_beams: false,
            amplification: 100.0,
            colour_by: ColourBy::Displacement,
            range: None,
            clip: 1.0,
            clip_axis: 1,
            help: false,
            show_released: false,
        }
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
struct Shapes {
    sphere: Handle<Mesh>,
    beams: Handle<Mesh>,
    element_material: Handle<ElementMaterial>,
    beam_material: Handle<BeamLineMaterial>,
}

/// The colour values of this frame: per element, and per beam when colouring by stress.
#[derive(Resource, Default)]
struct ColourField {
    element: Vec<f64>,
    beam: Option<Vec<f64>>,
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

/// The whole frame's CPU time on the main thread outside the DEM step: the main schedule
/// from `First` to `Last` less the fixed-timestep loop (the DEM), plus the render world's
/// extraction [s]. (The render world's own work runs on the render thread, pipelined.)
#[derive(Resource, Default)]
struct FrameClock {
    frame_start: Option<std::time::Instant>,
    fixed_start: Option<std::time::Instant>,
    fixed: f64,
    extract: f64,
    /// the last main schedule's (time outside the DEM, DEM time), until extraction is added
    pending: Option<(f64, f64)>,
    /// frames measured and the totals
    frames: u32,
    main: f64,
    dem: f64,
    extraction: f64,
}

/// Frames skipped before `FrameClock` starts counting (start-up, pipeline compilation).
const WARM_UP_FRAMES: u32 = 5;

#[derive(Resource, Default)]
struct FrameStats {
    frame_ms: f32,
    steps_per_s: f64,
    last_step: u64,
    last_time: Option<std::time::Instant>,
}

/// Measures `FrameClock`: timestamps at the start (`First`) and end (`Last`) of the main
/// schedule and around the fixed-timestep loop, and the render world's extraction, wrapped.
struct FrameClockPlugin;

impl Plugin for FrameClockPlugin {
    fn build(&self, app: &mut App) {
        use bevy::app::RunFixedMainLoopSystems;
        app.insert_resource(FrameClock::default())
            .add_systems(First, frame_begin)
            .add_systems(Last, frame_end)
            .add_systems(
                RunFixedMainLoop,
                (
                    (|mut c: ResMut<FrameClock>| c.fixed_start = Some(std::time::Instant::now()))
                        .in_set(RunFixedMainLoopSystems::BeforeFixedMainLoop),
                    (|mut c: ResMut<FrameClock>| {
                        if let Some(t) = c.fixed_start.take() {
                            c.fixed += t.elapsed().as_secs_f64();
                        }
                    })
                    .in_set(RunFixedMainLoopSystems::AfterFixedMainLoop),
                ),
            );
    }

    fn finish(&self, app: &mut App) {
        let Some(render) = app.get_sub_app_mut(bevy::render::RenderApp) else {
            return;
        };
        if let Some(mut inner) = render.take_extract() {
            render.set_extract(move |main: &mut World, render: &mut World| {
                let t = std::time::Instant::now();
                inner(main, render);
                if let Some(mut c) = main.get_resource_mut::<FrameClock>() {
                    c.extract += t.elapsed().as_secs_f64();
                }
            });
        }
    }
}

/// Closes the previous frame's account (its main schedule and the extraction after it) and
/// starts a new one.
fn frame_begin(mut c: ResMut<FrameClock>, sync: Res<SyncTimer>) {
    if let Some(main) = c.pending.take()
        && sync.frames > WARM_UP_FRAMES
    {
        c.frames += 1;
        c.main += main.0;
        c.dem += main.1;
        c.extraction += c.extract;
    }
    c.extract = 0.0;
    c.fixed = 0.0;
    c.frame_start = Some(std::time::Instant::now());
}

fn frame_end(mut c: ResMut<FrameClock>) {
    if let Some(t) = c.frame_start {
        let all = t.elapsed().as_secs_f64();
        c.pending = Some((all - c.fixed, c.fixed));
    }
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

fn load(scene: Option<&Path>, overrides: &[String]) -> crate::error::Result<(Built, String)> {
    let loaded = match scene {
        Some(p) => load_scene(p, overrides)?,
        None => parse_scene(DEFAULT_SCENE, Path::new("built-in:crack_demo.ron"), overrides)?,
    };
    let built = build_scene(&loaded)?;
    let label = scene.map_or_else(|| "built-in: crack_demo".to_string(), |p| p.display().to_string());
    Ok((built, label))
}

fn scene_files() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir("scenes")
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == "ron"))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

fn new_simulation(built: &Built, hold_crack: bool, steps_per_tick: Option<u64>) -> Simulation {
    let mut sim = Simulation::new(built.world.clone(), built.record_every, Some(built.program.clone()));
    sim.open_ended = true;
    sim.program.hold_before_crack = hold_crack;
    // Keep the DEM within about 12 ms of a frame at ~15 million beam-steps/s.
    sim.playback.steps_per_tick =
        steps_per_tick.unwrap_or((180_000 / built.world.beams.len().max(1) as u64).clamp(1, 1000));
    sim.playback.paused = false;
    sim
}

/// The starting view options from the command line: colour `displacement`, `velocity` or
/// `stress`; clipping plane `AXIS:FRACTION` (x, y or z; 0–1 across the box); beams shown.
pub fn view_options(colour: &str, clip: Option<&str>, beams: bool) -> crate::error::Result<ViewOptions> {
    let bad = |m: String| crate::Error::Input(m);
    let colour_by = match colour {
        "displacement" => ColourBy::Displacement,
        "velocity" => ColourBy::Velocity,
        "stress" => ColourBy::BeamStress,
        other => {
            return Err(bad(format!(
                "--colour {other}: expected displacement, velocity or stress"
            )));
        }
    };
    let (clip, clip_axis) = match clip {
        None => (1.0, 1),
        Some(c) => {
            let bad = || {
                bad(format!(
                    "--clip {c}: expected AXIS:FRACTION with AXIS x, y or z and FRACTION in [0, 1], e.g. y:0.5"
                ))
            };
            let (axis, f) = c.split_once(':').ok_or_else(bad)?;
            let axis = ["x", "y", "z"].iter().position(|a| *a == axis).ok_or_else(bad)?;
            let f: f32 = f.parse().map_err(|_| bad())?;
            if !(0.0..=1.0).contains(&f) {
                return Err(bad());
            }
            (f, axis)
        }
    };
    Ok(ViewOptions {
        colour_by,
        clip,
        clip_axis,
        show_beams: beams,
        ..ViewOptions::default()
    })
}

/// Opens the visualiser on `scene` (or the built-in scene). With `screenshot`, renders
/// `frames` frames, saves a PNG and exits. `options`: how the view starts out.
/// `steps_per_tick` overrides the DEM steps per displayed frame. In screenshot mode the crack
/// starts without waiting for the user.
pub fn run_viewer(
    scene: Option<PathBuf>,
    overrides: Vec<String>,
    screenshot: Option<PathBuf>,
    frames: u32,
    steps_per_tick: Option<u64>,
    options: ViewOptions,
) -> crate::error::Result<()> {
    if let Some(why) = no_display() {
        return Err(crate::Error::Input(why));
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
            primary_window: Some(Window {
                title: "shellcrack".into(),
                resolution: (1280u32, 720u32).into(),
                ..default()
            }),
            ..default()
        }))
        .add_plugins(EguiPlugin::default())
        .add_plugins((ViewMaterialsPlugin, FrameClockPlugin))
        .add_plugins(SimPlugin)
        .insert_resource(ClearColor(Color::srgb(0.12, 0.12, 0.14)))
        // One DEM tick per displayed frame at 60 Hz; after a slow frame at most three ticks
        // catch up, so that a heavy scene slows down instead of freezing the window.
        .insert_resource(Time::<Fixed>::from_hz(60.0))
        .add_systems(Startup, |mut t: ResMut<Time<Virtual>>| {
            t.set_max_delta(std::time::Duration::from_millis(50))
        })
        .insert_resource(sim)
        .insert_resource(state)
        .insert_resource(options)
        .insert_resource(ScreenshotPlan {
            path: screenshot,
            frames,
            ..default()
        })
        .insert_resource(FrameStats::default())
        .insert_resource(SyncTimer::default())
        .insert_resource(ColourField::default())
        .insert_resource(Analysis::default())
        .add_systems(Startup, setup)
        // sync_beams uses the colour range and values that sync_elements finds.
        .add_systems(
            PreUpdate,
            (keyboard, orbit_camera)
                .in_set(SimSystems::Input)
                .after(bevy::input::InputSystems),
        )
        .add_systems(
            Update,
            (
                (sync_elements, sync_beams, sync_clip).chain().in_set(SimSystems::Sync),
                frame_stats,
                screenshot_plan,
            ),
        )
        .add_systems(EguiPrimaryContextPass, panel)
        .run();
    Ok(())
}

fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut element_materials: ResMut<Assets<ElementMaterial>>,
    mut beam_materials: ResMut<Assets<BeamLineMaterial>>,
    sim: Res<Simulation>,
    plan: Res<ScreenshotPlan>,
    state: Res<SceneState>,
) {
    let sphere = meshes.add(Sphere::new(1.0).mesh().ico(1).expect("icosphere"));
    let (pos, col) = beam_vertices(&sim, &ViewOptions::default(), &ColourField::default(), 1.0);
    let beams = meshes.add(
        Mesh::new(PrimitiveTopology::LineList, RenderAssetUsages::default())
            .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, pos)
            .with_inserted_attribute(Mesh::ATTRIBUTE_COLOR, col),
    );
    let element_material = element_materials.add(ElementMaterial::default());
    let beam_material = beam_materials.add(BeamLineMaterial::default());
    let shapes = Shapes {
        sphere,
        beams,
        element_material,
        beam_material,
    };
    spawn_views(&mut commands, &sim, &shapes);
    let (centre, size) = state.bounds;
    let home = (centre, 1.6 * size);
    let mut cam = OrbitCamera {
        target: centre,
        distance: home.1,
        yaw: -0.6,
        pitch: 0.6,
        home,
    };
    let t = camera_transform(&mut cam);
    // Multisampling costs four times the frame on a software renderer (the CI screenshot test
    // under lavapipe), so screenshot mode renders without it.
    let msaa = if plan.path.is_some() { Msaa::Off } else { Msaa::Sample4 };
    // The shaders write the colour map's own colours (lit faces): no tone mapping.
    commands.spawn((Camera3d::default(), Tonemapping::None, msaa, t, cam));
    commands.insert_resource(shapes);
}

fn spawn_views(commands: &mut Commands, sim: &Simulation, shapes: &Shapes) {
    let e = &sim.world.elements;
    for k in 0..e.len() {
        let p = (e.position[k].as_vec3()) * VIEW_SCALE;
        commands.spawn((
            ElementView(k),
            Mesh3d(shapes.sphere.clone()),
            MeshMaterial3d(shapes.element_material.clone()),
            MeshTag(0),
            // Nearly every element is in view: culling them one by one costs more than it saves.
            NoFrustumCulling,
            Transform::from_translation(p).with_scale(Vec3::splat(e.radius[k] as f32 * VIEW_SCALE)),
        ));
    }
    commands.spawn((
        BeamView,
        Mesh3d(shapes.beams.clone()),
        MeshMaterial3d(shapes.beam_material.clone()),
        Transform::IDENTITY,
    ));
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

/// The colour values of this frame: per element (an element shows the largest stress of its
/// beams when colouring by beam stress), and per beam for beam stress.
fn colour_field(sim: &Simulation, by: ColourBy) -> ColourField {
    let e = &sim.world.elements;
    match by {
        ColourBy::Displacement => ColourField {
            element: (0..e.len()).map(|k| e.displacement(k).length()).collect(),
            beam: None,
        },
        ColourBy::Velocity => ColourField {
            element: e.velocity.iter().map(|v| v.length()).collect(),
            beam: None,
        },
        ColourBy::BeamStress => {
            let stress = sim.world.beam_stresses();
            let b = &sim.world.beams;
            let mut element = vec![0.0f64; e.len()];
            for (k, &s) in stress.iter().enumerate() {
                for end in [b.i[k] as usize, b.j[k] as usize] {
                    element[end] = element[end].max(s);
                }
            }
            ColourField {
                element,
                beam: Some(stress),
            }
        }
    }
}

fn sync_elements(
    sim: Res<Simulation>,
    opts: Res<ViewOptions>,
    mut state: ResMut<SceneState>,
    mut field: ResMut<ColourField>,
    mut q: Query<(&ElementView, &mut Transform, &mut MeshTag, &mut Visibility)>,
    mut timer: ResMut<SyncTimer>,
) {
    let start = std::time::Instant::now();
    timer.frames += 1;
    *field = colour_field(&sim, opts.colour_by);
    let top = opts
        .range
        .unwrap_or_else(|| field.element.iter().cloned().fold(0.0f64, f64::max));
    state.colour_max = top;
    let e = &sim.world.elements;
    let (amp, show, field) = (opts.amplification as f64, opts.show_elements, &*field);
    q.par_iter_mut().for_each(|(view, mut t, mut colour, mut vis)| {
        let k = view.0;
        if k >= e.len() {
            return;
        }
        let want = if show {
            Visibility::Inherited
        } else {
            Visibility::Hidden
        };
        if *vis != want {
            *vis = want;
        }
        if want == Visibility::Hidden {
            return;
        }
        let p = (e.reference[k] + e.displacement(k) * amp).as_vec3() * VIEW_SCALE;
        if t.translation != p {
            t.translation = p;
        }
        let c = tag(field.element[k], top);
        if colour.0 != c {
            colour.0 = c;
        }
    });
    timer.seconds += start.elapsed().as_secs_f64();
}

/// The clipping plane in view units: normal along `clip_axis`, at `clip` of the box.
fn clip_plane(opts: &ViewOptions, bounds: (Vec3, f32)) -> Vec4 {
    if opts.clip >= 1.0 {
        return NO_CLIP;
    }
    let (centre, size) = bounds;
    let mut n = Vec3::ZERO;
    n[opts.clip_axis.min(2)] = 1.0;
    Vec4::new(n.x, n.y, n.z, n.dot(centre) + (opts.clip - 0.5) * size)
}

/// Sends the clipping plane to both materials when it changes.
fn sync_clip(
    opts: Res<ViewOptions>,
    state: Res<SceneState>,
    shapes: Res<Shapes>,
    mut elements: ResMut<Assets<ElementMaterial>>,
    mut beams: ResMut<Assets<BeamLineMaterial>>,
    mut last: Local<Option<Vec4>>,
) {
    let plane = clip_plane(&opts, state.bounds);
    if *last == Some(plane) {
        return;
    }
    *last = Some(plane);
    if let Some(mut m) = elements.get_mut(&shapes.element_material) {
        m.settings.clip = plane;
    }
    if let Some(mut m) = beams.get_mut(&shapes.beam_material) {
        m.settings.clip = plane;
    }
}

#[allow(clippy::too_many_arguments)] // a bevy system: one parameter per resource it touches
fn sync_beams(
    sim: Res<Simulation>,
    opts: Res<ViewOptions>,
    state: Res<SceneState>,
    field: Res<ColourField>,
    shapes: Res<Shapes>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut q: Query<&mut Visibility, With<BeamView>>,
    mut timer: ResMut<SyncTimer>,
) {
    let start = std::time::Instant::now();
    for mut v in &mut q {
        let want = if opts.show_beams {
            Visibility::Inherited
        } else {
            Visibility::Hidden
        };
        if *v != want {
            *v = want;
        }
    }
    if !opts.show_beams {
        return;
    }
    let (pos, col) = beam_vertices(&sim, &opts, &field, state.colour_max);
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

/// Line-list vertices (two per beam) and their linear colours, for colour range `[0, top]`:
/// intact beams by the colour map (their own stress, or the values of their end elements),
/// releasing ones red, released ones dark red or hidden (a zero-length line).
fn beam_vertices(
    sim: &Simulation,
    opts: &ViewOptions,
    field: &ColourField,
    top: f64,
) -> (Vec<[f32; 3]>, Vec<[f32; 4]>) {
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
                linear(RELEASED)
            } else if f < 1.0 {
                linear(RELEASING)
            } else {
                let v = match &field.beam {
                    Some(stress) => stress[k],
                    None => field.element.get(end).copied().unwrap_or(0.0),
                };
                let c = viridis(v / top.max(f64::MIN_POSITIVE));
                linear([c[0], c[1], c[2], 1.0])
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
    if keys.just_pressed(KeyCode::KeyV) {
        opts.colour_by = match opts.colour_by {
            ColourBy::Displacement => ColourBy::Velocity,
            ColourBy::Velocity => ColourBy::BeamStress,
            ColourBy::BeamStress => ColourBy::Displacement,
        };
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
    stats.frame_ms = if stats.frame_ms == 0.0 {
        dt
    } else {
        0.9 * stats.frame_ms + 0.1 * dt
    };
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

fn screenshot_plan(
    mut commands: Commands,
    mut plan: ResMut<ScreenshotPlan>,
    captured: Option<Res<Captured>>,
    timer: Res<SyncTimer>,
    clock: Res<FrameClock>,
    sim: Res<Simulation>,
    mut exit: MessageWriter<AppExit>,
) {
    let Some(path) = plan.path.clone() else { return };
    plan.frame += 1;
    if plan.frame.is_multiple_of(10) {
        info!("frame {}", plan.frame);
    }
    if !plan.taken && plan.frame >= plan.frames {
        plan.taken = true;
        commands.insert_resource(Captured(false));
        commands
            .spawn(Screenshot::primary_window())
            .observe(save_to_disk(path.clone()))
            .observe(|_: On<ScreenshotCaptured>, mut c: ResMut<Captured>| c.0 = true);
    }
    if plan.taken && !plan.done && captured.is_some_and(|c| c.0) && path.exists() {
        plan.done = true;
        let (n, ms) = (timer.frames.max(1), 1e3 * timer.seconds / timer.frames.max(1) as f64);
        println!(
            "CPU time per frame outside the DEM step (element and beam sync, UI; main world only): {ms:.2} ms, mean over {n} frames"
        );
        let f = clock.frames.max(1) as f64;
        println!(
            "whole frame on the main thread outside the DEM step: {:.2} ms (main schedule {:.2} ms + render extraction {:.2} ms; DEM {:.2} ms), mean over {} frames after {WARM_UP_FRAMES} warm-up frames",
            1e3 * (clock.main + clock.extraction) / f,
            1e3 * clock.main / f,
            1e3 * clock.extraction / f,
            1e3 * clock.dem / f,
            clock.frames
        );
        if let Some(c) = &sim.world.crack {
            let released = c.released(&sim.world.beams);
            println!(
                "crack: step {}, a = {:.3e} m per front, {released} of {} path beams released",
                sim.world.step,
                c.length,
                c.beams.len()
            );
        }
        exit.write(AppExit::Success);
    }
}

fn save_recording(sim: &Simulation, state: &SceneState, from: usize) -> crate::error::Result<String> {
    use crate::Error;
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let dir = PathBuf::from("recordings").join(format!(
        "{}-{stamp}",
        if state.built.name.is_empty() {
            "scene"
        } else {
            &state.built.name
        }
    ));
    std::fs::create_dir_all(&dir).map_err(Error::write(&dir))?;
    let rows = &sim.rows[from.min(sim.rows.len())..];
    let energies = dir.join("energies.csv");
    write_energies(&energies, rows).map_err(Error::write(&energies))?;
    let summary: Summary = crate::runner::summarise(&state.built.name, sim);
    let file = dir.join("summary.json");
    write_summary(&file, &summary).map_err(Error::write(&file))?;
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
    mut analysis: ResMut<Analysis>,
    views: Query<Entity, ViewEntities>,
    mut cams: Query<&mut OrbitCamera>,
    mut timer: ResMut<SyncTimer>,
) -> Result {
    let start = std::time::Instant::now();
    let ctx = contexts.ctx_mut()?;
    let mut reload: Option<Option<PathBuf>> = None;
    egui::Window::new("shellcrack")
        .default_pos([10.0, 10.0])
        .default_width(330.0)
        .show(ctx, |ui| {
            ui.label(egui::RichText::new(&state.label).strong());
            let w = &sim.world;
            ui.label(format!(
                "{} elements, {} beams, dt = {:.3e} s",
                w.elements.len(),
                w.beams.len(),
                w.dt
            ));
            egui::ComboBox::from_label("scene")
                .selected_text("open…")
                .show_ui(ui, |ui| {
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
            ui.add(
                egui::Slider::new(&mut spt, 1..=2000)
                    .logarithmic(true)
                    .text("steps per tick"),
            );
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
                ui.radio_value(&mut opts.colour_by, ColourBy::BeamStress, "σ beams");
            });
            ui.add(
                egui::Slider::new(&mut opts.amplification, 1.0..=1e5)
                    .logarithmic(true)
                    .text("amplification ×"),
            );
            ui.horizontal(|ui| {
                ui.add(egui::Slider::new(&mut opts.clip, 0.0..=1.0).text("clip"));
                for (a, name) in ["x", "y", "z"].iter().enumerate() {
                    ui.radio_value(&mut opts.clip_axis, a, *name);
                }
            });
            colour_bar(ui, &opts, state.colour_max);
            ui.separator();
            energy_plot(ui, &sim);
            ui.horizontal(|ui| {
                let recording = state.recording_from.is_some();
                if ui.selectable_label(recording, "⏺ Record").clicked() {
                    if let Some(from) = state.recording_from.take() {
                        state.last_saved =
                            Some(save_recording(&sim, &state, from).unwrap_or_else(|e| format!("cannot save: {e}")));
                    } else {
                        state.recording_from = Some(sim.rows.len().saturating_sub(1));
                    }
                }
                if ui.button("📷 Screenshot").clicked() {
                    let _ = std::fs::create_dir_all("screenshots");
                    let stamp = std::time::SystemTime::now()
                        .duration_since(std::time::UNIX_EPOCH)
                        .map_or(0, |d| d.as_millis());
                    let p = PathBuf::from("screenshots").join(format!("shellcrack-{stamp}.png"));
                    commands
                        .spawn(Screenshot::primary_window())
                        .observe(save_to_disk(p.clone()));
                    state.last_saved = Some(p.display().to_string());
                }
                if ui.button("? Help").clicked() {
                    opts.help = !opts.help;
                }
            });
            if let Some(s) = &state.last_saved {
                ui.label(format!("saved: {s}"));
            }
            crack_controls(ui, &mut sim, &state, &mut opts, &mut analysis);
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
                    ("V", "colour by |u|, |v|, beam stress"),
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
                spawn_views(&mut commands, &sim, &shapes);
                *analysis = Analysis::default();
                state.bounds = bounds(&sim);
                let (centre, size) = state.bounds;
                for mut c in &mut cams {
                    c.home = (centre, 1.6 * size);
                    c.target = centre;
                    c.distance = 1.6 * size;
                }
            }
            Err(e) => state.error = Some(e.to_string()),
        }
    }
    timer.seconds += start.elapsed().as_secs_f64();
    Ok(())
}

/// The crack section of the panel: stage, start, speed in units of c_R, reset to the crack
/// start, and the crack's state with a live G_ID.
fn crack_controls(
    ui: &mut egui::Ui,
    sim: &mut Simulation,
    state: &SceneState,
    opts: &mut ViewOptions,
    analysis: &mut Analysis,
) {
    ui.separator();
    let stages = sim.program.actions.len();
    let stage = match sim.program.stage() {
        Some(a) if sim.program.holding() => format!(
            "stage {}/{stages}: {} — waiting for Start crack",
            sim.program.current + 1,
            a.name()
        ),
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
        if ui
            .add_enabled(sim.program.holding(), egui::Button::new("⚡ Start crack"))
            .clicked()
        {
            sim.program.hold_before_crack = false;
            sim.playback.paused = false;
        }
        if ui
            .add_enabled(
                sim.program.crack_start.is_some(),
                egui::Button::new("⟲ Reset to crack start"),
            )
            .clicked()
        {
            sim.reset_to_crack();
        }
        ui.checkbox(&mut opts.show_released, "show released beams");
    });
    let world = &mut sim.world;
    let crack = world.crack.as_mut().expect("checked");
    if let Some(cr) = c_r {
        let mut f = crack.speed / cr;
        ui.add(egui::Slider::new(&mut f, 0.01..=0.99).text("crack speed v/c_R"));
        crack.speed = f * cr;
        ui.label(format!("v = {:.0} m/s, c_R = {:.0} m/s", crack.speed, cr));
    } else {
        let mut v = crack.speed;
        ui.add(
            egui::Slider::new(&mut v, 1.0..=5000.0)
                .logarithmic(true)
                .text("crack speed [m/s]"),
        );
        crack.speed = v;
    }
    let released = crack.released(&world.beams);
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
    analysis_controls(ui, sim, state, analysis);
}

/// A fracture analysis (G_I0 by quasi-static growth, and the ratio) running on a worker
/// thread so that the window stays live.
#[derive(Resource, Default)]
struct Analysis {
    /// (equilibria done, in all) while it runs
    progress: std::sync::Arc<std::sync::Mutex<(usize, usize)>>,
    /// the worker, until it has finished
    worker: Option<std::thread::JoinHandle<Option<crate::fracture::Fracture>>>,
    /// the last result (None: the crack has not grown far enough)
    result: Option<Option<crate::fracture::Fracture>>,
}

/// "Compute G_I0": grows the crack quasi-statically from the crack-stage start to the length
/// reached so far (the scene's increments), then shows G_ID, G_I0 and their ratio over the
/// window, as `shellcrack run` writes them.
fn analysis_controls(ui: &mut egui::Ui, sim: &Simulation, state: &SceneState, analysis: &mut Analysis) {
    if analysis.worker.as_ref().is_some_and(|w| w.is_finished()) {
        let w = analysis.worker.take().expect("checked");
        analysis.result = Some(w.join().unwrap_or(None));
    }
    let (Some(f), Some(start)) = (&state.built.fracture, &sim.program.crack_start) else {
        ui.label("G_I0 and the ratio: available once the crack stage has begun.");
        return;
    };
    if analysis.worker.is_some() {
        let (done, all) = *analysis.progress.lock().expect("not poisoned");
        ui.add(
            egui::ProgressBar::new(if all > 0 { done as f32 / all as f32 } else { 0.0 })
                .text(format!("G_I0: quasi-static growth, {done} of {all} equilibria")),
        );
        ui.ctx().request_repaint();
    } else if ui
        .button("Compute G_I0 and the ratio (quasi-static growth to the current length)")
        .clicked()
    {
        let settings = f.analysis_settings(f.static_increments.max(1));
        let (start, end, rows) = ((**start).clone(), sim.world.clone(), sim.rows.clone());
        let progress = analysis.progress.clone();
        *progress.lock().expect("not poisoned") = (0, 0);
        analysis.worker = Some(std::thread::spawn(move || {
            crate::fracture::analyse(&start, &end, &rows, &settings, &|done, all| {
                *progress.lock().expect("not poisoned") = (done, all)
            })
        }));
    }
    match &analysis.result {
        Some(Some(r)) => {
            ui.label(format!(
                "over a = {:.2}–{:.2} mm: G_ID = {:.3} J/m², G_I0 = {:.3} J/m², G_ID/G_I0 = {:.3}",
                r.window[0] * 1e3,
                r.window[1] * 1e3,
                r.g_id,
                r.g_i0,
                r.ratio
            ));
        }
        Some(None) => {
            ui.label("no result: the crack has not grown past its window yet");
        }
        None => {}
    }
}

fn colour_bar(ui: &mut egui::Ui, opts: &ViewOptions, top: f64) {
    let (unit, scale, name) = match opts.colour_by {
        ColourBy::Displacement => ("µm", 1e6, "displacement"),
        ColourBy::Velocity => ("mm/s", 1e3, "velocity"),
        ColourBy::BeamStress => ("MPa", 1e-6, "beam stress"),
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
            ui.painter().rect_filled(
                r,
                0.0,
                egui::Color32::from_rgb((c[0] * 255.0) as u8, (c[1] * 255.0) as u8, (c[2] * 255.0) as u8),
            );
        }
        ui.label(format!("{:.3} {unit}  |{name}|", top * scale));
    });
}

fn energy_plot(ui: &mut egui::Ui, sim: &Simulation) {
    use egui_plot::{Legend, Line, Plot, PlotPoints};
    // At most about 1 000 points a line (a row is kept every step), the last row included, so
    // that drawing the plot stays cheap on long runs.
    let stride = sim.rows.len().div_ceil(1000).max(1);
    let series = |f: &dyn Fn(&crate::output::EnergyRow) -> f64| -> PlotPoints<'static> {
        let picked = sim
            .rows
            .iter()
            .step_by(stride)
            .chain(sim.rows.last().filter(|_| !(sim.rows.len() - 1).is_multiple_of(stride)));
        picked
            .map(|r| [r.time * 1e3, f(r) * 1e3])
            .collect::<Vec<[f64; 2]>>()
            .into()
    };
    Plot::new("energies")
        .height(150.0)
        .legend(Legend::default())
        .x_axis_label("t [ms]")
        .y_axis_label("mJ")
        .show(ui, |p| {
            p.line(Line::new("kinetic", series(&|r| r.energies.kinetic())));
            p.line(Line::new("strain", series(&|r| r.energies.strain())));
            p.line(Line::new("external work", series(&|r| r.energies.external_work)));
            p.line(Line::new("damping", series(&|r| r.energies.damping)));
            p.line(Line::new("crack", series(&|r| r.energies.crack)));
            // The ledger's drift: balance − its first value (zero for an exact integration).
            let b0 = sim.rows.first().map_or(0.0, |r| r.energies.balance());
            p.line(Line::new("balance drift", series(&|r| r.energies.balance() - b0)));
        });
    ui.label(format!(
        "energy balance error: {:.2e} (max {:.2e})",
        sim.balance.current_relative_error(),
        sim.balance.relative_error()
    ));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn view_options_from_the_command_line() {
        let o = view_options("stress", Some("z:0.25"), true).unwrap();
        assert_eq!(
            (o.colour_by, o.clip, o.clip_axis, o.show_beams),
            (ColourBy::BeamStress, 0.25, 2, true)
        );
        let o = view_options("displacement", None, false).unwrap();
        assert_eq!((o.colour_by, o.clip), (ColourBy::Displacement, 1.0));
        for (c, clip) in [
            ("purple", None),
            ("velocity", Some("w:0.5")),
            ("velocity", Some("y")),
            ("velocity", Some("y:1.5")),
            ("velocity", Some("y:half")),
        ] {
            assert!(view_options(c, clip, false).is_err(), "{c} {clip:?}");
        }
    }

    #[test]
    fn clip_plane_sits_at_the_fraction_of_the_box() {
        // Box centred at (1, 2, 3), diagonal 10: a plane normal to y at 0.75 lies at
        // y = 2 + 0.25 × 10 = 4.5.
        let o = ViewOptions {
            clip: 0.75,
            clip_axis: 1,
            ..ViewOptions::default()
        };
        assert_eq!(
            clip_plane(&o, (Vec3::new(1.0, 2.0, 3.0), 10.0)),
            Vec4::new(0.0, 1.0, 0.0, 4.5)
        );
        assert_eq!(clip_plane(&ViewOptions::default(), (Vec3::ZERO, 1.0)), NO_CLIP);
    }
}
