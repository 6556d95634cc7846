//! `shellcrack view`: the interactive visualiser (feature `gui`), or the reason this build
//! has none.

use super::args::Look;
use super::failure::Failure;
#[cfg(not(feature = "gui"))]
use super::failure::bad;
use std::path::PathBuf;

#[cfg(feature = "gui")]
pub fn view(
    scene: Option<PathBuf>,
    set: Vec<String>,
    screenshot: Option<PathBuf>,
    frames: u32,
    steps_per_frame: Option<u64>,
    look: Look,
) -> Result<(), Failure> {
    let options =
        shellcrack::app::options::view_options(&look.colour, look.clip.as_deref(), look.beams, look.range.as_deref())?;
    Ok(shellcrack::app::view::run_viewer(shellcrack::app::view::ViewerArgs {
        scene,
        overrides: set,
        screenshot,
        frames,
        steps_per_tick: steps_per_frame,
        options,
        lesson: look.lesson,
        movie: look.movie,
        movie_every: look.movie_every,
        curves: look.curves,
    })?)
}

#[cfg(not(feature = "gui"))]
pub fn view(
    _: Option<PathBuf>,
    _: Vec<String>,
    _: Option<PathBuf>,
    _: u32,
    _: Option<u64>,
    _: Look,
) -> Result<(), Failure> {
    bad(
        "this build has no visualiser (built without the `gui` feature); run scenes headless with `shellcrack run <scene.ron> --out <dir>`",
    )
}
