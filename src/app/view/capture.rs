//! Pictures of the window: the screenshot of screenshot mode (N frames after the specimen is
//! first drawn, then exit, printing the frame timings), the Screenshot command's PNG in
//! `screenshots/`, and movies — a PNG frame every N DEM steps into a folder, from the first
//! frame that shows the specimen, encoded to `movie.mp4` when `ffmpeg` is on the PATH once the
//! movie stops (the viewer closing stops it).

use super::timing::{FrameClock, PHASES, PhaseClock, RenderClock, SyncTimer, WARM_UP_FRAMES};
use crate::app::command::Requests;
use crate::app::render::SpecimenDrawn;
use crate::app::sim::Simulation;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured, save_to_disk};
use std::path::PathBuf;

/// Screenshot mode: render `frames` frames, save the window to `path`, print the timings, exit.
#[derive(Resource, Default)]
pub struct ScreenshotPlan {
    path: Option<PathBuf>,
    frames: u32,
    frame: u32,
    taken: bool,
    done: bool,
}

impl ScreenshotPlan {
    /// Screenshot mode when `path` is given.
    pub fn new(path: Option<PathBuf>, frames: u32) -> Self {
        Self {
            path,
            frames,
            ..default()
        }
    }

    /// Whether the viewer runs in screenshot mode.
    pub fn active(&self) -> bool {
        self.path.is_some()
    }
}

/// Whether screenshot mode's screenshot has been captured.
#[derive(Resource, Default)]
pub struct Captured(bool);

/// The timings screenshot mode prints.
#[derive(bevy::ecs::system::SystemParam)]
pub struct Timings<'w> {
    timer: Res<'w, SyncTimer>,
    clock: Res<'w, FrameClock>,
    render: Res<'w, RenderClock>,
    phases: Res<'w, PhaseClock>,
}

/// Screenshot mode's system: after the frames, the screenshot; once it is on disk, the
/// timings and the crack's state on stdout, and exit.
pub fn screenshot_plan(
    mut commands: Commands,
    mut plan: ResMut<ScreenshotPlan>,
    captured: Option<Res<Captured>>,
    t: Timings,
    sim: Res<Simulation>,
    drawn: Res<SpecimenDrawn>,
    mut exit: MessageWriter<AppExit>,
) {
    let Timings {
        timer,
        clock,
        render,
        phases,
    } = t;
    let Some(path) = plan.path.clone() else { return };
    // The frames count from the first that shows the specimen (the DEM waits for it too).
    if !drawn.0 {
        return;
    }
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
        let n = timer.frames.max(1);
        let (ms, panel) = (1e3 * timer.seconds / n as f64, 1e3 * timer.panel / n as f64);
        println!(
            "the viewer's own systems, wall-clock time per frame (buffer fill {:.2} ms and the panel's layout {panel:.2} ms; main world only): {ms:.2} ms, mean over {n} frames",
            ms - panel
        );
        let f = clock.frames.max(1) as f64;
        println!(
            "whole frame on the main thread outside the DEM step (wall clock): {:.2} ms (main schedule {:.2} ms + render extraction {:.2} ms; DEM {:.2} ms), mean over {} frames after {WARM_UP_FRAMES} warm-up frames",
            1e3 * (clock.main + clock.extraction) / f,
            1e3 * clock.main / f,
            1e3 * clock.extraction / f,
            1e3 * clock.dem / f,
            clock.frames
        );
        let n = phases.frames.max(1) as f64;
        let parts: Vec<String> = PHASES
            .iter()
            .zip(phases.seconds)
            .map(|(name, t)| format!("{name} {:.2}", 1e3 * t / n))
            .collect();
        println!("main schedule by phase, ms per frame: {}", parts.join(", "));
        let r = render.0.lock().expect("not poisoned");
        println!(
            "render schedule (render thread, ExtractCommands to PostCleanup, pipelined): {:.2} ms, mean over {} frames after {WARM_UP_FRAMES} warm-up frames",
            1e3 * r.seconds / r.frames.max(1) as f64,
            r.frames
        );
        drop(r);
        if let Some(c) = &sim.world.crack {
            let released = c.released(&sim.world.beams);
            println!(
                "crack: step {}, a = {:.3e} m per front, {released} of {} path beams released",
                sim.world.step,
                c.length,
                c.beams.len()
            );
        }
        if let Some(r) = &sim.world.rupture {
            println!(
                "rupture: step {}, {} of {} beams broken",
                sim.world.step,
                r.broken(),
                r.owned()
            );
        }
        exit.write(AppExit::Success);
    }
}

/// DEM steps between movie frames for a movie started in the window (`--movie-every`).
#[derive(Resource, Clone, Copy, Debug)]
pub struct MovieEvery(pub u64);

/// Starts or stops a movie when a command asked: a new one goes to
/// `<save_dir>/movies/<scene>-<time>/`.
pub fn toggle_movie(
    mut commands: Commands,
    mut requests: ResMut<Requests>,
    movie: Option<ResMut<Movie>>,
    every: Res<MovieEvery>,
    scene: Res<crate::app::scene::ViewerScene>,
) {
    if !std::mem::take(&mut requests.movie) {
        return;
    }
    match movie {
        Some(mut m) if m.recording => {
            m.stop();
        }
        _ => commands.insert_resource(Movie::new(scene.output_dir("movies"), every.0)),
    }
}

/// Saves the window to `screenshots/shellcrack-<time>.png` when a command asked; says where.
pub fn take_requested(
    mut commands: Commands,
    mut requests: ResMut<Requests>,
    mut scene: ResMut<crate::app::scene::ViewerScene>,
) {
    if !std::mem::take(&mut requests.screenshot) {
        return;
    }
    let dir = scene.save_dir.join("screenshots");
    if let Err(e) = std::fs::create_dir_all(&dir) {
        scene.last_saved = Some(format!("cannot create {}: {e}", dir.display()));
        return;
    }
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_millis());
    let p = dir.join(format!("shellcrack-{stamp}.png"));
    commands
        .spawn(Screenshot::primary_window())
        .observe(save_to_disk(p.clone()));
    scene.last_saved = Some(p.display().to_string());
}

/// A movie being recorded: a PNG frame every `every` DEM steps into `dir`.
#[derive(Resource, Debug)]
pub struct Movie {
    /// the folder of the frames (and of movie.mp4)
    pub dir: PathBuf,
    /// DEM steps between frames
    pub every: u64,
    /// recording (false once stopped)
    pub recording: bool,
    /// frames asked for
    pub frames: u32,
    /// the step of the next frame
    next: Option<u64>,
    /// frames drawn since the element pipeline became ready (the first frames may come before
    /// the specimen's buffers: a first movie frame without the specimen was seen under load)
    settled: u8,
    /// what happened to the movie, for the panel
    pub status: String,
}

impl Movie {
    /// A movie into `dir`, a frame every `every` steps (at least 1).
    pub fn new(dir: PathBuf, every: u64) -> Self {
        Self {
            dir,
            every: every.max(1),
            recording: true,
            frames: 0,
            next: None,
            settled: 0,
            status: String::new(),
        }
    }

    /// The frame file `k` (1-based), as ffmpeg's pattern `frame_%05d.png` reads it.
    pub fn frame_path(&self, k: u32) -> PathBuf {
        self.dir.join(format!("frame_{k:05}.png"))
    }

    /// Stops recording and encodes the frames into `movie.mp4` when ffmpeg is on the PATH;
    /// says what it did.
    pub fn stop(&mut self) -> String {
        self.recording = false;
        self.status = encode(&self.dir, self.frames);
        self.status.clone()
    }
}

/// Encodes `dir/frame_%05d.png` into `dir/movie.mp4` at 30 frames/s with ffmpeg (H.264,
/// yuv420p, the size padded to even); says what it did.
pub fn encode(dir: &std::path::Path, frames: u32) -> String {
    if frames == 0 {
        return "no frames recorded".into();
    }
    let out = dir.join("movie.mp4");
    let run = std::process::Command::new("ffmpeg")
        .args(["-y", "-loglevel", "error", "-framerate", "30", "-i"])
        .arg(dir.join("frame_%05d.png"))
        .args(["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p"])
        .arg(&out)
        .output();
    match run {
        Ok(o) if o.status.success() => format!("{frames} frames in {}; encoded {}", dir.display(), out.display()),
        Ok(o) => format!(
            "{frames} frames in {}; ffmpeg failed: {}",
            dir.display(),
            String::from_utf8_lossy(&o.stderr).trim()
        ),
        Err(_) => format!("{frames} frames in {} (no ffmpeg on the PATH: no MP4)", dir.display()),
    }
}

/// Frames a movie waits after the element pipeline is ready before its first frame.
const SETTLE_FRAMES: u8 = 2;

/// Records the movie's frames: a screenshot each time the DEM passes another `every` steps;
/// when the viewer exits, stops the movie.
pub fn movie_frames(
    mut commands: Commands,
    movie: Option<ResMut<Movie>>,
    sim: Res<Simulation>,
    drawn: Res<SpecimenDrawn>,
    mut exits: MessageReader<AppExit>,
) {
    let Some(mut movie) = movie else { return };
    if exits.read().next().is_some() {
        if movie.recording {
            // The last frames are on disk by now: screenshot mode exits once its own
            // screenshot, asked for after them, is saved.
            let said = movie.stop();
            println!("movie: {said}");
        }
        return;
    }
    if !movie.recording || !drawn.0 {
        return;
    }
    if movie.settled < SETTLE_FRAMES {
        movie.settled += 1;
        return;
    }
    let step = sim.world.step;
    let next = *movie.next.get_or_insert(step);
    if step < next {
        return;
    }
    if movie.frames == 0
        && let Err(e) = std::fs::create_dir_all(&movie.dir)
    {
        movie.recording = false;
        movie.status = format!("cannot create {}: {e}", movie.dir.display());
        return;
    }
    movie.frames += 1;
    let p = movie.frame_path(movie.frames);
    commands.spawn(Screenshot::primary_window()).observe(save_to_disk(p));
    movie.next = Some(step + movie.every);
}
