//! The `shellcrack` command line: view (default), run, build, calibrate, sweep, correct,
//! report, check, bench — a dispatcher over `cli/`, one file per command.

mod cli;

use clap::Parser;
use cli::args::{Cli, Command, Look, SceneIo};
use cli::failure::{Failure, bad};
use cli::logging::init_logs;
use cli::process::start_threads;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message());
            ExitCode::from(f.code())
        }
    }
}

/// Runs the command the arguments name.
fn dispatch(cli: Cli) -> Result<(), Failure> {
    if !matches!(cli.command, Some(Command::View { .. }) | None) {
        init_logs();
    }
    if !matches!(cli.command, Some(Command::Run { .. })) {
        // `run` has its own --threads; every command caps RAYON_NUM_THREADS.
        start_threads(None)?;
    }
    if let Some(gib) = cli.memory_limit {
        if !(gib > 0.0 && gib.is_finite()) {
            return bad(format!("--memory-limit {gib}: must be a positive number of GiB"));
        }
        shellcrack::memory::set_limit(gib * 1073741824.0);
    }
    match cli.command.unwrap_or(Command::View {
        scene: None,
        set: vec![],
        screenshot: None,
        frames: 60,
        steps_per_frame: None,
        look: Look::default(),
    }) {
        Command::Run {
            scene,
            out,
            force,
            set,
            quiet,
            threads,
            resume,
        } => {
            start_threads(threads)?;
            match (resume, scene, out) {
                (Some(dir), ..) => cli::run::resume(dir, quiet),
                (None, Some(scene), Some(out)) => cli::run::run(SceneIo {
                    scene,
                    out,
                    force,
                    set,
                    quiet,
                }),
                _ => bad("run needs a scene and --out, or --resume DIR"),
            }
        }
        Command::Build { io } => cli::build::build(io),
        Command::Calibrate { scene, set, out } => cli::calibrate::calibrate(scene, set, out),
        Command::Report {
            which,
            out,
            quick,
            only,
            resume,
        } => cli::report::report(which, out, quick, only, resume),
        Command::Correct {
            tests,
            curves,
            out,
            force,
        } => cli::correct::correct(tests, curves, out, force),
        Command::Sweep {
            sweep,
            out,
            case,
            list,
            slurm,
            combine,
        } => cli::sweep::sweep(sweep, out, case, list, slurm, combine),
        Command::Check { scene, set } => cli::check::check(scene, set),
        Command::Bench {
            json,
            statics: true,
            scene,
            set,
            solver,
            growth,
            ..
        } => cli::bench::statics(json, scene, set, solver, growth),
        Command::Bench {
            json,
            profile: true,
            scene,
            set,
            steps,
            ..
        } => cli::bench::profile(json, scene, set, steps),
        Command::Bench {
            elements, steps, json, ..
        } => cli::bench::throughput(elements, steps, json),
        Command::View {
            scene,
            set,
            screenshot,
            frames,
            steps_per_frame,
            look,
        } => cli::view::view(scene, set, screenshot, frames, steps_per_frame, look),
    }
}
