//! The viewer's one command message: everything a key, a button or a lesson step can ask of
//! the viewer, as a [`ViewerCommand`] that `command::apply_commands` applies.

use super::options::ColourBy;
use crate::dem::CrackSpeed;
use bevy::prelude::*;
use std::path::PathBuf;

/// A camera view to go to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CameraPreset {
    /// the scene's own view: across the crack path when there is one
    Home,
    /// looking along +y
    Front,
    /// looking along −x
    Side,
    /// looking down −z
    Top,
}

/// Everything a key, a button or a lesson step can ask of the viewer.
#[derive(Message, Clone, Debug, PartialEq)]
pub enum ViewerCommand {
    /// run or pause
    TogglePause,
    /// run
    Run,
    /// pause
    Pause,
    /// one DEM step (pauses)
    Step,
    /// back to the start of the scene
    Reset,
    /// release the crack that waits at its start
    StartCrack,
    /// back to the state at the crack start, the crack waiting again
    ResetToCrack,
    /// the crack speed (brought within its bound: a front runs at most at c_R)
    SetCrackSpeed(CrackSpeed),
    /// pause once the fronts have run this share of the crack path (None: do not)
    PauseAtFront(Option<f64>),
    /// DEM steps per fixed tick
    SetStepsPerTick(u64),
    /// show or hide the elements
    ToggleElements,
    /// show or hide the beams
    ToggleBeams,
    /// show the beams (true) or hide them
    ShowBeams(bool),
    /// what the colour shows
    SetColour(ColourBy),
    /// the next colour quantity
    NextColour,
    /// hold the colour range of the state now
    HoldRange,
    /// a colour range that follows each frame
    FrameRange,
    /// a fixed colour range [lo, hi] in SI units
    SetRange(f64, f64),
    /// the displacement amplification (stops choosing it from the crack start)
    SetAmplification(f32),
    /// the energy plot's line to stand out (None: all alike)
    FocusEnergy(Option<String>),
    /// a camera view
    Camera(CameraPreset),
    /// the help window
    ToggleHelp,
    /// save a screenshot of the window
    Screenshot,
    /// start a movie (a PNG frame every so many steps), or stop the one recording
    ToggleMovie,
    /// start or stop recording the energies (stopping saves them)
    ToggleRecord,
    /// fracture analysis of the crack run so far (G_I0 by quasi-static growth, the ratio)
    AnalyseRun,
    /// open a scene (None: the built-in one)
    LoadScene(Option<PathBuf>),
    /// the lesson's next step
    LessonNext,
    /// the lesson's previous step (its state restored)
    LessonBack,
}
