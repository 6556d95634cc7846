//! Keys → [`ViewerCommand`]s (the panel's buttons send the same ones). The help window lists
//! [`KEYS`].

use crate::app::message::{CameraPreset, ViewerCommand};
use bevy::prelude::*;
use bevy_egui::input::EguiWantsInput;

/// The keys and what they do, for the help window.
pub const KEYS: [(&str, &str); 17] = [
    ("Space", "run / pause"),
    ("S", "single step (pauses)"),
    ("R", "reset to the start of the scene"),
    ("C", "start the crack (when it waits)"),
    ("X", "back to the crack start"),
    ("E / B", "show elements / beams"),
    ("V", "colour by |u|, |v|, beam stress, axial stress"),
    ("L", "hold the colour range of the state now"),
    ("F or 0", "the scene's view (across the crack)"),
    ("1 / 2 / 3", "front / side / top view"),
    ("← / →", "lesson: back / next"),
    ("P", "screenshot"),
    ("M", "start / stop a movie"),
    ("H or F1", "this help"),
    ("left drag", "orbit"),
    ("right or middle drag", "pan"),
    ("wheel", "zoom"),
];

/// The command a key press sends, if any.
pub fn command_of(key: KeyCode) -> Option<ViewerCommand> {
    use ViewerCommand as C;
    Some(match key {
        KeyCode::Space => C::TogglePause,
        KeyCode::KeyS => C::Step,
        KeyCode::KeyR => C::Reset,
        KeyCode::KeyC => C::StartCrack,
        KeyCode::KeyX => C::ResetToCrack,
        KeyCode::KeyE => C::ToggleElements,
        KeyCode::KeyB => C::ToggleBeams,
        KeyCode::KeyV => C::NextColour,
        KeyCode::KeyL => C::HoldRange,
        KeyCode::KeyF | KeyCode::Digit0 => C::Camera(CameraPreset::Home),
        KeyCode::Digit1 => C::Camera(CameraPreset::Front),
        KeyCode::Digit2 => C::Camera(CameraPreset::Side),
        KeyCode::Digit3 => C::Camera(CameraPreset::Top),
        KeyCode::ArrowLeft => C::LessonBack,
        KeyCode::ArrowRight => C::LessonNext,
        KeyCode::KeyP => C::Screenshot,
        KeyCode::KeyM => C::ToggleMovie,
        KeyCode::KeyH | KeyCode::F1 => C::ToggleHelp,
        _ => return None,
    })
}

/// Sends the commands of this frame's key presses (not while egui has the keyboard).
pub fn keyboard(
    keys: Res<ButtonInput<KeyCode>>,
    egui_input: Res<EguiWantsInput>,
    mut out: MessageWriter<ViewerCommand>,
) {
    if egui_input.wants_keyboard_input() {
        return;
    }
    for k in keys.get_just_pressed() {
        if let Some(c) = command_of(*k) {
            out.write(c);
        }
    }
}
