//! `shellcrack check`: a scene validated and built, what it builds printed, nothing run.

use super::failure::{Failure, warn};
use shellcrack::scene::{build_scene, load_scene};
use std::path::PathBuf;

pub fn check(scene: PathBuf, set: Vec<String>) -> Result<(), Failure> {
    let loaded = load_scene(&scene, &set)?;
    warn(&loaded);
    let b = build_scene(&loaded)?;
    for w in b.warnings.iter().skip(loaded.warnings.len()) {
        eprintln!("warning: {w}");
    }
    println!(
        "{}: valid; {} elements, {} beams, dt = {:.3e} s (critical {:.3e} s), {} steps",
        scene.display(),
        b.world.elements.len(),
        b.world.beams.len(),
        b.world.params.dt,
        b.world.params.dt_critical,
        b.steps
    );
    Ok(())
}
