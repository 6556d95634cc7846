//! The frame's main-thread time, by the wall clock (a core taken by other threads counts):
//! the viewer's own systems (`SyncTimer`: buffers and panel), the whole main-thread frame
//! outside the DEM step (`FrameClock`: the main schedule less the fixed loop, plus the render
//! world's extraction), and the displayed frame rate and step rate (`FrameStats`). Screenshot
//! mode prints them.

use crate::app::sim::Simulation;
use bevy::prelude::*;

/// Wall-clock time of the viewer's own main-world systems outside the DEM step (element and
/// beam sync, UI) [s].
#[derive(Resource, Default)]
pub struct SyncTimer {
    /// total [s]
    pub seconds: f64,
    /// of which the panel's layout [s]
    pub panel: f64,
    /// frames counted
    pub frames: u32,
}

/// The whole frame's wall-clock time on the main thread outside the DEM step: the main schedule
/// from `First` to `Last` less the fixed-timestep loop (the DEM), plus the render world's
/// extraction [s]. (The render world's own work runs on the render thread, pipelined.)
#[derive(Resource, Default)]
pub struct FrameClock {
    frame_start: Option<std::time::Instant>,
    fixed_start: Option<std::time::Instant>,
    fixed: f64,
    extract: f64,
    /// the last main schedule's (time outside the DEM, DEM time), until extraction is added
    pending: Option<(f64, f64)>,
    /// frames measured
    pub frames: u32,
    /// main schedule outside the DEM, in all [s]
    pub main: f64,
    /// DEM steps, in all [s]
    pub dem: f64,
    /// render-world extraction, in all [s]
    pub extraction: f64,
}

/// Frames skipped before `FrameClock` starts counting (start-up, pipeline compilation).
pub const WARM_UP_FRAMES: u32 = 5;

/// The displayed frame time and the DEM step rate.
#[derive(Resource, Default)]
pub struct FrameStats {
    /// frame time, smoothed [ms]
    pub frame_ms: f32,
    /// DEM steps per second over the last half second
    pub steps_per_s: f64,
    last_step: u64,
    last_time: Option<std::time::Instant>,
}

/// The render world's schedule time per frame, from the start of `ExtractCommands` to the end
/// of `PostCleanup` (on the render thread, pipelined with the next main schedule): frames
/// counted and the total [s], shared by the two worlds.
#[derive(Resource, Clone, Default)]
pub struct RenderClock(pub std::sync::Arc<std::sync::Mutex<RenderTotals>>);

/// What [`RenderClock`] has counted.
#[derive(Debug, Default)]
pub struct RenderTotals {
    /// when this frame's render schedule began
    start: Option<std::time::Instant>,
    /// frames counted (after the warm-up frames)
    pub frames: u32,
    /// render schedule time over them [s]
    pub seconds: f64,
    /// frames seen in all
    seen: u32,
}

/// Marker schedules run between the main schedules, each noting the time: how the main
/// schedule's time divides among First, PreUpdate, the fixed loop, Update, PostUpdate and
/// Last.
#[derive(bevy::ecs::schedule::ScheduleLabel, Debug, Clone, PartialEq, Eq, Hash)]
struct Mark(usize);

/// The main schedules between the marks.
pub const PHASES: [&str; 6] = ["First", "PreUpdate", "fixed loop (DEM)", "Update", "PostUpdate", "Last"];

/// Time per phase of the main schedule, summed over the counted frames [s].
#[derive(Resource, Default, Debug)]
pub struct PhaseClock {
    /// when the last mark ran
    last: Option<std::time::Instant>,
    /// total per phase [s]
    pub seconds: [f64; 6],
    /// frames counted
    pub frames: u32,
    /// frames seen
    seen: u32,
}

/// Mark `k` runs before phase `k` (and mark 6 after the last): it adds the time since the
/// previous mark to phase `k − 1`.
fn mark(k: usize) -> impl FnMut(ResMut<PhaseClock>) {
    move |mut c: ResMut<PhaseClock>| {
        let now = std::time::Instant::now();
        if k == 0 {
            c.seen += 1;
            if c.seen > WARM_UP_FRAMES {
                c.frames += 1;
            }
        } else if let Some(t) = c.last
            && c.seen > WARM_UP_FRAMES
        {
            c.seconds[k - 1] += now.duration_since(t).as_secs_f64();
        }
        c.last = Some(now);
    }
}

/// Measures `FrameClock`: timestamps at the start (`First`) and end (`Last`) of the main
/// schedule and around the fixed-timestep loop, and the render world's extraction, wrapped.
pub struct FrameClockPlugin;

impl Plugin for FrameClockPlugin {
    fn build(&self, app: &mut App) {
        use bevy::app::{MainScheduleOrder, RunFixedMainLoopSystems};
        // Marks before First and after each main schedule.
        app.init_resource::<PhaseClock>();
        // Each mark is a timestamp: on the main thread, not handed to the task pool (seven
        // schedules handed there cost about a millisecond a frame under lavapipe).
        for k in 0..=6 {
            let mut schedule = Schedule::new(Mark(k));
            schedule.set_executor(bevy::ecs::schedule::SingleThreadedExecutor::new());
            app.add_schedule(schedule);
            app.add_systems(Mark(k), mark(k));
        }
        {
            let mut order = app.world_mut().resource_mut::<MainScheduleOrder>();
            order.insert_before(First, Mark(0));
            order.insert_after(First, Mark(1));
            order.insert_after(PreUpdate, Mark(2));
            order.insert_after(RunFixedMainLoop, Mark(3));
            order.insert_after(Update, Mark(4));
            order.insert_after(PostUpdate, Mark(5));
            order.insert_after(Last, Mark(6));
        }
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
        use bevy::render::{Render, RenderSystems};
        let clock = RenderClock::default();
        app.insert_resource(clock.clone());
        let Some(render) = app.get_sub_app_mut(bevy::render::RenderApp) else {
            return;
        };
        render.insert_resource(clock).add_systems(
            Render,
            (
                (|c: Res<RenderClock>| c.0.lock().expect("not poisoned").start = Some(std::time::Instant::now()))
                    .in_set(RenderSystems::ExtractCommands),
                (|c: Res<RenderClock>| {
                    let mut t = c.0.lock().expect("not poisoned");
                    t.seen += 1;
                    if let Some(s) = t.start.take()
                        && t.seen > WARM_UP_FRAMES
                    {
                        t.frames += 1;
                        t.seconds += s.elapsed().as_secs_f64();
                    }
                })
                .in_set(RenderSystems::PostCleanup),
            ),
        );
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

pub fn frame_stats(time: Res<Time>, sim: Res<Simulation>, mut stats: ResMut<FrameStats>) {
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
