//! The orbit camera: mouse drags and the wheel change the [`CameraState`] (left: orbit;
//! right or middle: pan; wheel: zoom), and the camera's transform follows that state.

use crate::app::command::CameraState;
use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll, MouseScrollUnit};
use bevy::prelude::*;
use bevy_egui::input::EguiWantsInput;

/// The transform of a camera in `state`, z up.
pub fn transform(state: &CameraState) -> Transform {
    Transform::from_translation(state.target + state.distance * state.direction()).looking_at(state.target, Vec3::Z)
}

/// Spawns the 3D camera.
pub fn spawn_camera(mut commands: Commands, state: Res<CameraState>, plan: Res<super::capture::ScreenshotPlan>) {
    // Multisampling costs four times the frame on a software renderer (the CI screenshot test
    // under lavapipe), so screenshot mode renders without it.
    let msaa = if plan.active() { Msaa::Off } else { Msaa::Sample4 };
    // The shaders write the colour map's own colours (lit faces): no tone mapping.
    commands.spawn((Camera3d::default(), Tonemapping::None, msaa, transform(&state)));
}

/// Mouse input → camera state (not while egui has the pointer).
pub fn orbit(
    buttons: Res<ButtonInput<MouseButton>>,
    motion: Res<AccumulatedMouseMotion>,
    scroll: Res<AccumulatedMouseScroll>,
    egui_input: Res<EguiWantsInput>,
    mut c: ResMut<CameraState>,
    cams: Query<&Transform, With<Camera3d>>,
) {
    if egui_input.wants_pointer_input() || egui_input.is_pointer_over_area() {
        return;
    }
    let d = motion.delta;
    let lines = match scroll.unit {
        MouseScrollUnit::Line => scroll.delta.y,
        MouseScrollUnit::Pixel => scroll.delta.y / 40.0,
    };
    if d == Vec2::ZERO && lines == 0.0 {
        return;
    }
    if buttons.pressed(MouseButton::Left) {
        c.yaw -= d.x * 0.008;
        c.pitch = (c.pitch + d.y * 0.008).clamp(-1.55, 1.55);
    }
    if (buttons.pressed(MouseButton::Right) || buttons.pressed(MouseButton::Middle))
        && let Ok(t) = cams.single()
    {
        let (right, up) = (t.right().as_vec3(), t.up().as_vec3());
        let s = c.distance * 0.0015;
        c.target += (-d.x * right + d.y * up) * s;
    }
    if lines != 0.0 {
        c.distance *= (1.0 - 0.1 * lines).clamp(0.5, 1.5);
    }
}

/// The camera's transform follows the camera state.
pub fn place(c: Res<CameraState>, mut cams: Query<&mut Transform, With<Camera3d>>) {
    if !c.is_changed() {
        return;
    }
    for mut t in &mut cams {
        *t = transform(&c);
    }
}
