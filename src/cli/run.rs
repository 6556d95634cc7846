//! `shellcrack run`: a scene headless into a folder (energies, fracture analysis, summary,
//! checkpoints), or an interrupted run continued from its checkpoint (`--resume`).

use super::args::SceneIo;
use super::failure::{Failure, bad, warn};
use super::logging::open_run_log;
use super::process::catch_interrupts;
use shellcrack::output::lock::{LockMode, lock_folder};
use shellcrack::runner::RunFolder;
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
    // The folder is this run's alone from here (a second run on it is refused), and holds the
    // resolved scene beside the results before anything runs.
    let folder = RunFolder::create(&out, force, &scene, &loaded)?;
    open_run_log(&out.join("run.log"), false)?;
    tracing::info!("scene {}: {}", scene.display(), loaded.scene.name);
    for w in &loaded.warnings {
        tracing::info!("warning: {w}");
    }
    let label = scene.display().to_string();
    run_to_end(built, None, &label, folder, quiet, loaded.warnings.len())
}

/// `run --resume DIR`: the scene of DIR's checkpoint built again, and run on from the
/// checkpoint's state, into DIR.
pub fn resume(dir: PathBuf, quiet: bool) -> Result<(), Failure> {
    use shellcrack::runner::recorders::checkpoint;
    let path = dir.join(checkpoint::CHECKPOINT_FILE);
    let none_here = || {
        bad(format!(
            "{}: no checkpoint here (a run writes one as its scene's record.checkpoint says, and when interrupted)",
            path.display()
        ))
    };
    if !dir.is_dir() {
        return none_here();
    }
    // A run still writing the folder keeps it (and its checkpoint) to itself.
    let lock = lock_folder(&dir, LockMode::Exclusive)?;
    if !path.exists() {
        return none_here();
    }
    let (header, state) = checkpoint::read(&path)?;
    let scene_file = PathBuf::from(&header.scene_file);
    let loaded = shellcrack::scene::parse_scene(&header.scene, &scene_file, &[])?;
    same_scene(&dir, &loaded.scene)?;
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
    let folder = RunFolder::held(lock, checkpointing, provenance);
    run_to_end(built, Some(state), &label, folder, quiet, loaded.warnings.len())
}

/// Refuses to resume into `dir` when its `scene.ron` (the scene the folder says its results
/// are of) is not the checkpoint's scene `theirs`: the folder would describe another run than
/// its results. A folder without it is left to the checkpoint.
fn same_scene(dir: &std::path::Path, theirs: &shellcrack::scene::Scene) -> Result<(), Failure> {
    let file = dir.join("scene.ron");
    if !file.exists() {
        return Ok(());
    }
    let ours = shellcrack::scene::load_scene(&file, &[])
        .map_err(|e| Failure::Input(format!("{e} (the checkpoint's scene is in its header)")))?;
    match shellcrack::scene::schema::first_difference(&ours.scene, theirs) {
        None => Ok(()),
        Some((field, here, there)) => bad(format!(
            "{}: differs from the scene of the checkpoint in `{field}` ({here} here, {there} in the checkpoint): its results would not be of the scene it names. Put scene.ron back as it was, or start a new run",
            file.display()
        )),
    }
}

/// Runs `built` (from `resume` when given) into `folder`, writes its results and says how it
/// ended.
pub fn run_to_end(
    built: shellcrack::scene::Built,
    resume: Option<shellcrack::runner::SavedState>,
    label: &str,
    folder: RunFolder,
    quiet: bool,
    loaded_warnings: usize,
) -> Result<(), Failure> {
    catch_interrupts();
    let progress = !quiet && std::io::stderr().is_terminal();
    let summary = folder.run(built, resume, progress)?.summary;
    let out = &folder.dir;
    let s = &summary;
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
