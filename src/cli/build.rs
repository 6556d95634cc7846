//! `shellcrack build`: a scene's geometry only, its statistics (`lattice.json`) and lattice
//! (`lattice.vtu`).

use super::args::SceneIo;
use super::failure::{Failure, unwritable, warn};
use shellcrack::output::lock::{LockMode, lock_folder};
use shellcrack::output::prepare_output_dir;
use shellcrack::scene::load_scene;
use std::io::IsTerminal;

pub fn build(io: SceneIo) -> Result<(), Failure> {
    let SceneIo {
        scene,
        out,
        force,
        set,
        quiet,
    } = io;
    let loaded = load_scene(&scene, &set)?;
    warn(&loaded);
    let _lock = lock_folder(&out, LockMode::Exclusive)?;
    prepare_output_dir(&out, force)?;
    let bar = if !quiet && std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(100)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_message("packing");
    let report = shellcrack::scene::lattice_report(&loaded, &|f| bar.set_position((f * 100.0) as u64))?;
    bar.finish_and_clear();
    std::fs::write(
        out.join("lattice.json"),
        serde_json::to_string_pretty(&report.json).expect("serialises") + "\n",
    )
    .and_then(|_| {
        shellcrack::output::vtk::write_lattice_vtu(
            &out.join("lattice.vtu"),
            &report.geometry.arrangement.centres,
            &report.geometry.arrangement.radii,
            &report.geometry.pairs,
            loaded.scene.record.vtk_format,
        )
    })
    .map_err(unwritable(&out))?;
    println!("{}", report.text);
    Ok(())
}
