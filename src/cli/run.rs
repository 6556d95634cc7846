//! `shellcrack run`: a scene headless into a folder (energies, fracture analysis, summary,
//! checkpoints), or an interrupted run continued from its checkpoint (`--resume`).

use super::args::SceneIo;
use super::failure::{Failure, bad, unwritable, warn};
use super::logging::open_run_log;
use super::process::catch_interrupts;
use shellcrack::output::prepare_output_dir;
use shellcrack::runner::{HeadlessOptions, run_headless_from};
use shellcrack::scene::{build_scene, load_scene};
use std::io::IsTerminal;
use std::path::PathBuf;

pub fn run(io: SceneIo) -> Result<(), Failure> {
    let SceneIo {
        scene,
        out,
        force,
        set,
        quiet,
    } = io;
    let loaded = load_scene(&scene, &set)?;
    warn(&loaded);
    let built = build_scene(&loaded)?;
    prepare_output_dir(&out, force)?;
    open_run_log(&out.join("run.log"), false)?;
    for w in &loaded.warnings {
        tracing::info!("warning: {w}");
    }
    // What made this folder, before anything runs: the resolved scene beside the results.
    let provenance = shellcrack::output::Provenance::now(&scene);
    let checkpointing = shellcrack::runner::Checkpointing::of(&out, &scene, &loaded)?;
    let resolved_file = out.join("scene.ron");
    shellcrack::output::write_atomic(&resolved_file, &(checkpointing.scene.clone() + "\n"))
        .map_err(unwritable(&resolved_file))?;
    let label = scene.display().to_string();
    run_to_end(
        built,
        None,
        &label,
        &out,
        quiet,
        checkpointing,
        provenance,
        loaded.warnings.len(),
    )
}

/// `run --resume DIR`: the scene of DIR's checkpoint built again, and run on from the
/// checkpoint's state, into DIR.
pub fn resume(dir: PathBuf, quiet: bool) -> Result<(), Failure> {
    use shellcrack::runner::recorders::checkpoint;
    let path = dir.join(checkpoint::CHECKPOINT_FILE);
    if !path.is_file() {
        return bad(format!(
            "{}: no checkpoint here (a run writes one as its scene's record.checkpoint says, and when interrupted)",
            path.display()
        ));
    }
    let (header, state) = checkpoint::read(&path)?;
    let scene_file = PathBuf::from(&header.scene_file);
    let loaded = shellcrack::scene::parse_scene(&header.scene, &scene_file, &[])?;
    warn(&loaded);
    let built = build_scene(&loaded)?;
    if (built.world.elements.len(), built.world.beams.len()) != (state.world.elements.len(), state.world.beams.len()) {
        return bad(format!(
            "{}: its state has {} elements and {} beams, but its scene builds {} and {}: the scene's files changed since",
            path.display(),
            state.world.elements.len(),
            state.world.beams.len(),
            built.world.elements.len(),
            built.world.beams.len()
        ));
    }
    open_run_log(&dir.join("run.log"), true)?;
    let commit = env!("SHELLCRACK_GIT_COMMIT");
    if header.git_commit != commit {
        let w = format!(
            "the checkpoint was written by commit {}, this is {commit}: the run goes on, but may not end bit-identical to one never stopped",
            header.git_commit
        );
        eprintln!("warning: {w}");
        tracing::warn!("{w}");
    }
    let line = format!(
        "resuming from step {} (t = {:.4e} s) of {}",
        header.step,
        header.time,
        path.display()
    );
    tracing::info!("{line}");
    if !quiet {
        eprintln!("{line}");
    }
    let mut provenance = shellcrack::output::Provenance::now(&scene_file);
    provenance.resumed_at_step = Some(header.step);
    let checkpointing = shellcrack::runner::Checkpointing {
        dir: dir.clone(),
        scene_file: header.scene_file.clone(),
        scene: header.scene.clone(),
    };
    let label = header.scene_file.clone();
    run_to_end(
        built,
        Some(state),
        &label,
        &dir,
        quiet,
        checkpointing,
        provenance,
        loaded.warnings.len(),
    )
}

/// Runs `built` (from `resume` when given) into `out`, writes its results and says how it
/// ended.
#[allow(clippy::too_many_arguments)]
pub fn run_to_end(
    built: shellcrack::scene::Built,
    resume: Option<shellcrack::runner::SavedState>,
    label: &str,
    out: &std::path::Path,
    quiet: bool,
    checkpoint: shellcrack::runner::Checkpointing,
    provenance: shellcrack::output::Provenance,
    loaded_warnings: usize,
) -> Result<(), Failure> {
    catch_interrupts();
    let progress = !quiet && std::io::stderr().is_terminal();
    let mut outcome = run_headless_from(
        built,
        resume,
        &HeadlessOptions {
            progress,
            vtk_dir: Some(out.to_path_buf()),
            stream_dir: Some(out.to_path_buf()),
            checkpoint: Some(checkpoint),
            ..Default::default()
        },
    );
    outcome.summary.provenance = Some(provenance);
    outcome.write(out).map_err(unwritable(out))?;
    let s = &outcome.summary;
    for w in s.warnings.iter().skip(loaded_warnings) {
        eprintln!("warning: {w}");
    }
    if s.status == "interrupted" {
        return Err(Failure::Interrupted(format!(
            "{}\n(results up to that state written to {})",
            s.message.as_deref().unwrap_or("interrupted"),
            out.display()
        )));
    }
    if let Some(msg) = &s.message {
        return Err(Failure::Run(format!(
            "{msg}\n(results up to that state written to {})",
            out.display()
        )));
    }
    let done = format!(
        "{label}: {} elements, {} beams, dt = {:.3e} s, {} steps in {:.2} s ({:.3e} beam-steps/s), energy balance error {:.2e}; results in {}",
        s.elements,
        s.beams,
        s.dt,
        s.steps,
        s.wall_time_s,
        s.beam_steps_per_s,
        s.energy_balance_error,
        out.display()
    );
    tracing::info!("{done}");
    println!("{done}");
    Ok(())
}
