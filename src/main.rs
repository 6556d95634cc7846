//! The `shellcrack` command line: view (default), run, build, calibrate, sweep, correct, report, check, bench.

use clap::{Parser, Subcommand};
use shellcrack::output::prepare_output_dir;
use shellcrack::runner::{HeadlessOptions, run_headless_from};
use shellcrack::scene::{build_scene, load_scene};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

/// DEM simulation and visualiser of the dynamic fracture of thin hollow spheres.
#[derive(Parser)]
#[command(name = "shellcrack", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// refuse a scene whose elements would need more memory than this [GiB] (default: this
    /// machine's memory)
    #[arg(long, global = true, value_name = "GIB")]
    memory_limit: Option<f64>,
}

/// A scene in, results out: the arguments `run` and `build` share.
#[derive(clap::Args)]
struct SceneIo {
    /// scene file (.ron)
    scene: PathBuf,
    /// output directory
    #[arg(long)]
    out: PathBuf,
    /// overwrite a non-empty output directory
    #[arg(long)]
    force: bool,
    /// override a scene field, e.g. --set time_step.safety=0.2 (repeatable)
    #[arg(long = "set", value_name = "PATH=VALUE")]
    set: Vec<String>,
    /// no progress bar
    #[arg(long)]
    quiet: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Open the interactive visualiser (the default command).
    View {
        /// scene file (default: the built-in scene)
        scene: Option<PathBuf>,
        /// override a scene field, e.g. --set time_step.safety=0.2 (repeatable)
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        /// save a screenshot to this PNG after --frames frames, then exit
        #[arg(long, value_name = "PNG")]
        screenshot: Option<PathBuf>,
        /// frames to render before the screenshot
        #[arg(long, default_value_t = 60)]
        frames: u32,
        /// DEM steps per displayed frame (default: about 180 000 beam-steps' worth)
        #[arg(long)]
        steps_per_frame: Option<u64>,
        #[command(flatten)]
        look: Look,
    },
    /// Run a scene headless and write energies.csv and summary.json; or continue an
    /// interrupted run from its checkpoint (--resume).
    Run {
        /// scene file (.ron)
        #[arg(required_unless_present = "resume")]
        scene: Option<PathBuf>,
        /// output directory
        #[arg(long, required_unless_present = "resume")]
        out: Option<PathBuf>,
        /// overwrite a non-empty output directory
        #[arg(long)]
        force: bool,
        /// override a scene field, e.g. --set time_step.safety=0.2 (repeatable)
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        /// no progress bar
        #[arg(long)]
        quiet: bool,
        /// solver threads (default: all cores)
        #[arg(long)]
        threads: Option<usize>,
        /// continue the run in DIR from its checkpoint (DIR/checkpoint.bin); it ends as the
        /// run would have ended had it never stopped
        #[arg(long, value_name = "DIR", conflicts_with_all = ["scene", "out", "force", "set"])]
        resume: Option<PathBuf>,
    },
    /// Build a scene's geometry only: write lattice.json (statistics) and lattice.vtu (ParaView).
    Build {
        #[command(flatten)]
        io: SceneIo,
    },
    /// Calibrate beam parameters for a scene's packing recipe by virtual tension tests: print
    /// E/E_μ and ν against r_μ, and the E_μ, r_μ that give the scene's target E and ν.
    Calibrate {
        /// scene file (.ron) with a Packing geometry
        scene: PathBuf,
        /// override a scene field (repeatable)
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        /// also write the table and the result to DIR/calibration.json
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run a scene over a grid of parameters (a sweep file), cases in parallel, resumable: one
    /// folder per case and a combined sweep.csv.
    Sweep {
        /// sweep file (.ron): (scene: "..", fixed: [..], parameters: [("crack.speed", ["Fraction(0.1)", ..]), ..])
        sweep: PathBuf,
        /// output directory (cases already finished there are not rerun)
        #[arg(long)]
        out: PathBuf,
        /// run case N alone (a task of a job array; `--combine` writes sweep.csv afterwards)
        #[arg(long, value_name = "N")]
        case: Option<usize>,
        /// print the cases (index, folder, overrides) and exit
        #[arg(long)]
        list: bool,
        /// write DIR/sweep.slurm, a Slurm job-array script with one task per case, and exit
        #[arg(long)]
        slurm: bool,
        /// write DIR/sweep.csv from the case folders in DIR (after the tasks have run)
        #[arg(long)]
        combine: bool,
    },
    /// Correct fracture tests for crack speed: G_Idc = G_I0 × G_ID/G_I0(v), the ratio
    /// interpolated on the simulated curve of each test's thickness ratio, with uncertainties.
    Correct {
        /// tests (CSV): name, thickness_ratio, speed_m_s or speed_over_c_R, speed_sd, and
        /// G_I0_J_m2 + G_I0_sd_J_m2 or force_displacement + crack_area_m2 + crack_area_sd_m2
        tests: PathBuf,
        /// folder(s) with the simulated sphere curves: a `report fracture` folder (its
        /// fracture_sphere.csv) or a sweep folder of sphere crack runs (case-*/summary.json)
        #[arg(long, required = true)]
        curves: Vec<PathBuf>,
        /// write the corrected table (CSV) here as well as printing it
        #[arg(long)]
        out: Option<PathBuf>,
        /// overwrite an existing --out file
        #[arg(long)]
        force: bool,
    },
    /// Run a validation report and write its table (Markdown), numbers (CSV) and plot (PNG).
    Report {
        /// which report
        #[arg(value_enum)]
        which: ReportKind,
        /// output directory
        #[arg(long)]
        out: PathBuf,
        /// a smaller, faster version (minutes)
        #[arg(long)]
        quick: bool,
        /// `report fracture` only: run the series of this key, or else every series whose key
        /// contains this text (repeatable; `waves` for the wave speeds), e.g. `--only
        /// sphere_rt080` (the keys: `--only list`)
        #[arg(long, value_name = "KEY")]
        only: Vec<String>,
        /// `report fracture` only: take each series finished earlier in --out with the same
        /// plan from its `series/<key>.ron` instead of running it again
        #[arg(long)]
        resume: bool,
    },
    /// Validate a scene and print what it builds, without running it.
    Check {
        /// scene file (.ron)
        scene: PathBuf,
        /// override a scene field (repeatable)
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
    },
    /// Measure solver throughput on a random lattice with 1 thread and with all threads; with
    /// --static, the static solvers side by side on crack scenes instead.
    Bench {
        /// elements in the bench lattice
        #[arg(long, default_value_t = 60_000)]
        elements: usize,
        /// steps timed per stage
        #[arg(long, default_value_t = 200)]
        steps: u64,
        /// print JSON (a list, one object per thread count, or per scene and solver)
        #[arg(long)]
        json: bool,
        /// time one load step and one crack-growth increment of crack scenes with each static
        /// solver, from the same state (default scenes: the plate and both crack spheres)
        #[arg(long = "static")]
        statics: bool,
        /// a crack scene for --static (repeatable)
        #[arg(long, value_name = "SCENE")]
        scene: Vec<PathBuf>,
        /// override a field of the --static scenes (repeatable)
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        /// the static solvers to time (repeatable; default both)
        #[arg(long, value_enum)]
        solver: Vec<SolverArg>,
        /// crack growth of the increment per front [m]
        #[arg(long, default_value_t = 1e-3)]
        growth: f64,
        /// profile the step of a scene's world (the first --scene): the time of each stage
        /// over --steps steps with 1 and with all threads, and of one energy record
        #[arg(long)]
        profile: bool,
    },
}

/// How the viewer starts out (all can be changed in the window).
#[derive(clap::Args, Clone, Debug, Default)]
struct Look {
    /// colour by: displacement, velocity, stress (largest normal stress of the beams) or axial
    /// (axial beam stress, tension positive, on a diverging map)
    #[arg(long, default_value = "displacement")]
    colour: String,
    /// a fixed colour range: LO:HI in SI units (m, m/s or Pa), e.g. 0:2e-5, or crack-start (the
    /// range of the state at the crack start, held); default: each frame's own range
    #[arg(long, value_name = "LO:HI|crack-start", allow_hyphen_values = true)]
    range: Option<String>,
    /// open a lesson (a RON file in scenes/lessons/): its scene, captions and steps
    #[arg(long, value_name = "LESSON")]
    lesson: Option<PathBuf>,
    /// record a movie: a PNG frame every --movie-every steps into this folder, and movie.mp4
    /// when ffmpeg is on the PATH
    #[arg(long, value_name = "DIR")]
    movie: Option<PathBuf>,
    /// DEM steps between two movie frames
    #[arg(long, default_value_t = 20, value_name = "N")]
    movie_every: u64,
    /// a `report fracture` folder whose ratio curve the ratio plot shows (default:
    /// assets/fracture_sphere.csv when it is there)
    #[arg(long, value_name = "DIR")]
    curves: Option<PathBuf>,
    /// clipping plane: AXIS:FRACTION, e.g. y:0.5 hides what lies beyond half the box along y
    #[arg(long, value_name = "AXIS:FRACTION")]
    clip: Option<String>,
    /// draw the beams as well as the elements
    #[arg(long)]
    beams: bool,
}

/// Static solvers.
#[derive(Clone, Copy, clap::ValueEnum)]
enum SolverArg {
    /// assembled tangent, sparse Cholesky
    Direct,
    /// matrix-free conjugate gradients
    NewtonCg,
}

/// Reports.
#[derive(Clone, Copy, clap::ValueEnum)]
enum ReportKind {
    /// G_ID/G_I0 against v/c_R: the K-field plate against Freund's exact g(v), the lattice's wave speeds, the strip plate against its continuum answer, the release-law study and the hollow spheres' curves (fracture.md, fracture_plate.csv/png, fracture_sphere.csv/png, waves.csv, curves_*.csv)
    Fracture,
    /// the elastic validations (plate, bar, sphere) at several resolutions: error against wall time (elastic.md, elastic.csv, elastic.png)
    Elastic,
}

/// Why a command failed; its exit code is decided here and nowhere else.
#[derive(Debug)]
enum Failure {
    /// bad input: a scene, an override, an option, an input file (exit 2)
    Input(String),
    /// an I/O or output-folder problem, or another failure (exit 1)
    Other(String),
    /// the simulation blew up, or a stage could not be carried out (exit 3)
    Run(String),
    /// stopped by SIGINT or SIGTERM, its results up to then written (exit 130)
    Interrupted(String),
}

impl Failure {
    fn code(&self) -> u8 {
        match self {
            Failure::Other(_) => 1,
            Failure::Input(_) => 2,
            Failure::Run(_) => 3,
            Failure::Interrupted(_) => 130,
        }
    }

    fn message(&self) -> &str {
        match self {
            Failure::Input(m) | Failure::Other(m) | Failure::Run(m) | Failure::Interrupted(m) => m,
        }
    }
}

/// The library's errors know whose fault they are ([`shellcrack::error::Kind`]): that
/// decides the exit code.
impl From<shellcrack::Error> for Failure {
    fn from(e: shellcrack::Error) -> Self {
        use shellcrack::error::Kind;
        let message = e.to_string();
        match e.kind() {
            Kind::Input => Failure::Input(message),
            Kind::Run => Failure::Run(message),
            Kind::Other => Failure::Other(message),
        }
    }
}

impl From<shellcrack::scene::SceneError> for Failure {
    fn from(e: shellcrack::scene::SceneError) -> Self {
        shellcrack::Error::from(e).into()
    }
}

impl From<shellcrack::memory::OverLimit> for Failure {
    fn from(e: shellcrack::memory::OverLimit) -> Self {
        shellcrack::Error::from(e).into()
    }
}

/// An output that cannot be written, as a [`Failure`].
fn unwritable(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Failure {
    let f = shellcrack::Error::write(path);
    move |e| f(e).into()
}

/// Bad input, as a `Result`.
fn bad<T>(msg: impl std::fmt::Display) -> Result<T, Failure> {
    Err(Failure::Input(msg.to_string()))
}

/// Prints a scene's warnings.
fn warn(loaded: &shellcrack::scene::LoadedScene) {
    for w in &loaded.warnings {
        eprintln!("warning: {w}");
    }
}

/// The most solver threads worth asking for: more than four per core only costs.
fn max_threads() -> usize {
    4 * std::thread::available_parallelism().map_or(1, |n| n.get())
}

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

/// What stderr shows without `RUST_LOG`: warnings, and progress worth waiting for.
const STDERR_LOG: &str = "warn,shellcrack::progress=info";

/// The run's log file once its folder is ready; what is logged before (building the scene)
/// waits in `pending` (at most [`PENDING_LOG`] bytes).
struct RunLog {
    file: Option<std::fs::File>,
    pending: Vec<u8>,
}

static RUN_LOG: std::sync::Mutex<RunLog> = std::sync::Mutex::new(RunLog {
    file: None,
    pending: Vec::new(),
});

/// What the run log keeps before its file exists [bytes].
const PENDING_LOG: usize = 1 << 20;

/// The writer of the log file layer: the run's log file, or the pending buffer.
struct RunLogWriter;

impl std::io::Write for RunLogWriter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let mut guard = RUN_LOG.lock().unwrap_or_else(|e| e.into_inner());
        let log = &mut *guard;
        match &mut log.file {
            Some(f) => f.write_all(buf)?,
            None if log.pending.len() + buf.len() <= PENDING_LOG => log.pending.extend_from_slice(buf),
            None => {}
        }
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Opens the run's log file at `path` (after what it holds when `append`) and writes what was
/// logged before into it.
fn open_run_log(path: &std::path::Path, append: bool) -> Result<(), Failure> {
    use std::io::Write;
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .write(true)
        .append(append)
        .truncate(!append)
        .open(path)
        .map_err(unwritable(path))?;
    let mut log = RUN_LOG.lock().unwrap_or_else(|e| e.into_inner());
    f.write_all(&std::mem::take(&mut log.pending))
        .map_err(unwritable(path))?;
    log.file = Some(f);
    Ok(())
}

/// Starts the logs: stderr filtered by `RUST_LOG` (default [`STDERR_LOG`]), and the run log
/// at `info` (or `RUST_LOG`): the stages, warnings and static-solver notes, written to a
/// run's `run.log` once [`open_run_log`] names it. Once per process; not for the viewer,
/// which has bevy's.
fn init_logs() {
    use tracing_subscriber::{EnvFilter, Layer, fmt, prelude::*};
    let filter = |default: &str| EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(default));
    let stderr = fmt::layer()
        .with_writer(std::io::stderr)
        .without_time()
        .with_filter(filter(STDERR_LOG));
    let file = fmt::layer()
        .with_writer(|| RunLogWriter)
        .with_ansi(false)
        .with_filter(filter("info"));
    let _ = tracing_subscriber::registry().with(stderr).with(file).try_init();
}

fn dispatch(cli: Cli) -> Result<(), Failure> {
    if !matches!(cli.command, Some(Command::View { .. }) | None) {
        init_logs();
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
                (Some(dir), ..) => resume_run(dir, quiet),
                (None, Some(scene), Some(out)) => run(SceneIo {
                    scene,
                    out,
                    force,
                    set,
                    quiet,
                }),
                _ => bad("run needs a scene and --out, or --resume DIR"),
            }
        }
        Command::Build { io } => build(io),
        Command::Calibrate { scene, set, out } => calibrate(scene, set, out),
        Command::Report {
            which,
            out,
            quick,
            only,
            resume,
        } => report(which, out, quick, only, resume),
        Command::Correct {
            tests,
            curves,
            out,
            force,
        } => correct(tests, curves, out, force),
        Command::Sweep {
            sweep,
            out,
            case,
            list,
            slurm,
            combine,
        } => run_sweep(sweep, out, case, list, slurm, combine),
        Command::Check { scene, set } => check(scene, set),
        Command::Bench {
            json,
            statics: true,
            scene,
            set,
            solver,
            growth,
            ..
        } => bench_static(json, scene, set, solver, growth),
        Command::Bench {
            json,
            profile: true,
            scene,
            set,
            steps,
            ..
        } => bench_profile(json, scene, set, steps),
        Command::Bench {
            elements, steps, json, ..
        } => bench(elements, steps, json),
        Command::View {
            scene,
            set,
            screenshot,
            frames,
            steps_per_frame,
            look,
        } => view(scene, set, screenshot, frames, steps_per_frame, look),
    }
}

/// Ctrl-C or SIGTERM: a headless run stops at the end of its tick and writes a checkpoint and
/// what it has; a second one exits at once.
fn catch_interrupts() {
    let _ = ctrlc::set_handler(|| {
        if shellcrack::runner::interrupt() {
            std::process::exit(130);
        }
    });
}

/// The solver's thread pool: `threads` threads, or one per core.
fn start_threads(threads: Option<usize>) -> Result<(), Failure> {
    if let Some(t) = threads {
        if t == 0 || t > max_threads() {
            return bad(format!(
                "--threads {t}: must lie in 1..={} (four per core of this machine)",
                max_threads()
            ));
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build_global()
            .map_err(|e| Failure::Other(format!("cannot start {t} threads: {e}")))?;
    }
    Ok(())
}

fn run(io: SceneIo) -> Result<(), Failure> {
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
fn resume_run(dir: PathBuf, quiet: bool) -> Result<(), Failure> {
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
fn run_to_end(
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

fn build(io: SceneIo) -> Result<(), Failure> {
    let SceneIo {
        scene,
        out,
        force,
        set,
        quiet,
    } = io;
    let loaded = load_scene(&scene, &set)?;
    warn(&loaded);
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
        )
    })
    .map_err(unwritable(&out))?;
    println!("{}", report.text);
    Ok(())
}

fn report(which: ReportKind, out: PathBuf, quick: bool, only: Vec<String>, resume: bool) -> Result<(), Failure> {
    match which {
        ReportKind::Fracture => {
            if only.iter().any(|k| k == "list") {
                for key in shellcrack::report::fracture::series_keys() {
                    println!("{key}");
                }
                return Ok(());
            }
            shellcrack::report::fracture::check_only(&only)?;
            shellcrack::report::report_fracture(&out, quick, &only, resume, &|line| eprintln!("{line}"))?;
            println!("fracture report in {}", out.join("fracture.md").display());
        }
        ReportKind::Elastic => {
            if !only.is_empty() || resume {
                return bad("--only and --resume are for `report fracture`; `report elastic` runs whole");
            }
            let (_, failed) = shellcrack::report::elastic::report_elastic(&out, quick, &|line| eprintln!("{line}"))?;
            if !failed.is_empty() {
                eprintln!(
                    "warning: {} run(s) did not finish; the report lists them and why",
                    failed.len()
                );
            }
            println!("elastic report in {}", out.join("elastic.md").display());
        }
    }
    Ok(())
}

fn correct(tests: PathBuf, curves: Vec<PathBuf>, out: Option<PathBuf>, force: bool) -> Result<(), Failure> {
    if let Some(p) = &out
        && p.exists()
        && !force
    {
        return Err(Failure::Other(format!(
            "{} exists; pass --force to overwrite it",
            p.display()
        )));
    }
    let mut points = Vec::new();
    for dir in &curves {
        points.extend(shellcrack::correct::read_curves(dir)?);
    }
    let rows = shellcrack::correct::correct(&tests, &points)?;
    let csv = shellcrack::correct::to_csv(&rows);
    print!("{csv}");
    if let Some(p) = out {
        std::fs::write(&p, &csv).map_err(unwritable(&p))?;
    }
    Ok(())
}

fn run_sweep(
    sweep: PathBuf,
    out: PathBuf,
    case: Option<usize>,
    list: bool,
    slurm: bool,
    combine: bool,
) -> Result<(), Failure> {
    let spec = shellcrack::sweep::read_sweep(&sweep)?;
    let n = shellcrack::sweep::cases(&spec).len();
    if [case.is_some(), list, slurm, combine].iter().filter(|&&b| b).count() > 1 {
        return bad("--case, --list, --slurm and --combine go one at a time");
    }
    if list {
        print!("{}", shellcrack::sweep::list(&spec));
        return Ok(());
    }
    let did_not_complete = |failed: Vec<String>| {
        if failed.is_empty() {
            Ok(())
        } else {
            Err(Failure::Run(format!(
                "{} case(s) did not complete: {} (sweep.csv lists them; their folders hold what they wrote)",
                failed.len(),
                failed.join(", ")
            )))
        }
    };
    if combine {
        let failed = shellcrack::sweep::combine(&spec, &out)?;
        println!(
            "{}: {n} cases gathered in {}",
            sweep.display(),
            out.join("sweep.csv").display()
        );
        return did_not_complete(failed);
    }
    if slurm {
        shellcrack::sweep::validate_cases(&spec, &sweep)?;
        std::fs::create_dir_all(&out).map_err(unwritable(&out))?;
        let path = out.join("sweep.slurm");
        std::fs::write(&path, shellcrack::sweep::slurm_script(&spec, &sweep, &out)).map_err(unwritable(&path))?;
        println!(
            "{}: {n} tasks; submit with `sbatch {}`",
            sweep.display(),
            path.display()
        );
        return Ok(());
    }
    let t = std::time::Instant::now();
    catch_interrupts();
    let r = shellcrack::sweep::run_sweep(&spec, &sweep, &out, case, &|line| eprintln!("{line}"))?;
    println!(
        "{}: {} cases run, {} already done, in {:.1} s; {}",
        sweep.display(),
        r.run,
        r.skipped,
        t.elapsed().as_secs_f64(),
        if case.is_some() {
            "`--combine` gathers sweep.csv once every case has run".to_string()
        } else {
            format!("table in {}", out.join("sweep.csv").display())
        }
    );
    if shellcrack::runner::interrupted() {
        return Err(Failure::Interrupted(format!(
            "interrupted: the running cases wrote checkpoints, and the same command goes on from them ({} case(s) not completed)",
            r.failed.len()
        )));
    }
    did_not_complete(r.failed)
}

fn check(scene: PathBuf, set: Vec<String>) -> Result<(), Failure> {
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

fn bench_static(
    json: bool,
    scene: Vec<PathBuf>,
    set: Vec<String>,
    solver: Vec<SolverArg>,
    growth: f64,
) -> Result<(), Failure> {
    if !(growth > 0.0 && growth.is_finite()) {
        return bad("--growth must be a positive length in metres");
    }
    let scenes: Vec<PathBuf> = if scene.is_empty() {
        shellcrack::bench_static::DEFAULT_SCENES
            .iter()
            .map(PathBuf::from)
            .collect()
    } else {
        scene
    };
    let solvers: Vec<shellcrack::dem::StaticSolver> = if solver.is_empty() {
        vec![
            shellcrack::dem::StaticSolver::Direct,
            shellcrack::dem::StaticSolver::NewtonCg,
        ]
    } else {
        solver
            .iter()
            .map(|s| match s {
                SolverArg::Direct => shellcrack::dem::StaticSolver::Direct,
                SolverArg::NewtonCg => shellcrack::dem::StaticSolver::NewtonCg,
            })
            .collect()
    };
    let mut rows = Vec::new();
    for file in &scenes {
        rows.extend(shellcrack::bench_static::bench_scene(
            file,
            &set,
            &solvers,
            growth,
            &|line| eprintln!("{line}"),
        )?);
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&rows).expect("serialises"));
    } else {
        print!("{}", shellcrack::bench_static::format_static(&rows));
    }
    Ok(())
}

fn bench(elements: usize, steps: u64, json: bool) -> Result<(), Failure> {
    if elements == 0 || steps == 0 {
        return bad("--elements and --steps must be at least 1");
    }
    shellcrack::memory::check_elements(elements as f64)
        .map_err(|e| Failure::Input(format!("--elements {elements}: {e}")))?;
    let results = shellcrack::bench::run_bench(elements, steps);
    if json {
        println!("{}", serde_json::to_string_pretty(&results).expect("serialises"));
    } else {
        print!("{}", shellcrack::bench::format_bench(&results));
    }
    Ok(())
}

fn bench_profile(json: bool, scenes: Vec<PathBuf>, set: Vec<String>, steps: u64) -> Result<(), Failure> {
    let [scene] = scenes.as_slice() else {
        return bad("bench --profile takes one --scene SCENE");
    };
    if steps == 0 {
        return bad("--steps must be at least 1");
    }
    let loaded = load_scene(scene, &set)?;
    warn(&loaded);
    let built = shellcrack::scene::build_scene(&loaded)?;
    let profiles = shellcrack::bench::run_profile(&built.world, steps);
    let machine = shellcrack::bench::machine_figures();
    if json {
        let v = serde_json::json!({ "profiles": profiles, "machine": machine });
        println!("{}", serde_json::to_string_pretty(&v).expect("serialises"));
    } else {
        print!("{}", shellcrack::bench::format_profile(&profiles, built.record_every));
        println!(
            "machine: read bandwidth {:.1} GB/s (1 thread), {:.1} GB/s ({} threads); clock about {:.2} GHz (a dependent f64 addition taken as 3 cycles); the beam law in {}-bit vectors",
            machine.read_bandwidth_1 * 1e-9,
            machine.read_bandwidth_all * 1e-9,
            machine.threads,
            machine.clock_estimate * 1e-9,
            machine.force_stage_simd_bits
        );
    }
    Ok(())
}

fn calibrate(scene: PathBuf, set: Vec<String>, out: Option<PathBuf>) -> Result<(), Failure> {
    use shellcrack::material::calibration::{cache_dir, cached_table, invert};
    use shellcrack::scene::schema::Material;
    let loaded = load_scene(&scene, &set)?;
    warn(&loaded);
    let s = &loaded.scene;
    let (young, poisson, density, beam_poisson) = match &s.material {
        Material::Calibrated {
            young,
            poisson,
            density,
            beam_poisson,
        } => (*young, *poisson, *density, *beam_poisson),
        Material::Beam { poisson, density, .. } => (4.5e9, 0.35, *density, *poisson),
    };
    let Some(recipe) = shellcrack::scene::build::packing_recipe(s, beam_poisson) else {
        return bad(format!(
            "{}: geometry: calibration needs a Packing geometry (it calibrates a packing recipe)",
            scene.display()
        ));
    };
    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(0)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let (table, cached) = cached_table(&recipe, &|done, all| {
        bar.set_length(all as u64);
        bar.set_position(done as u64);
    })
    .map_err(|e| Failure::Other(format!("calibration cache {}: {e}", cache_dir().display())))?;
    bar.finish_and_clear();
    println!(
        "recipe {} ({}; {} seeds per row, cube of {} mean diameters)",
        recipe.key(),
        if cached {
            "from the cache"
        } else {
            "computed now, cached"
        },
        table.seeds,
        table.cells
    );
    println!("{:>8} {:>12} {:>10} {:>8} {:>8}", "r_mu", "E/E_mu", "sd", "nu", "sd");
    for r in &table.rows {
        println!(
            "{:>8.3} {:>12.4e} {:>10.2e} {:>8.4} {:>8.4}",
            r.radius_ratio, r.young_ratio, r.young_ratio_sd, r.poisson, r.poisson_sd
        );
    }
    let c = invert(&table, young, poisson);
    let w = shellcrack::material::wave_speeds(c.young, c.poisson, density);
    if !c.poisson_reached {
        println!(
            "target nu = {poisson} is out of reach of this lattice: using the nearest reachable nu = {:.4} (r_mu = {:.3})",
            c.poisson, c.radius_ratio
        );
    }
    println!(
        "for E = {:.4e} Pa, nu = {:.4}: E_mu = {:.4e} Pa, r_mu = {:.4}",
        c.young, c.poisson, c.beam_young, c.radius_ratio
    );
    println!(
        "wave speeds [m/s]: c_d = {:.1} (plane stress {:.1}), c_s = {:.1}, c_R = {:.1} (plane stress {:.1}), bar {:.1}",
        w.c_d, w.c_d_plane_stress, w.c_s, w.c_r, w.c_r_plane_stress, w.c_bar
    );
    if let Some(dir) = out {
        let json = serde_json::json!({ "table": table, "calibrated": c, "wave_speeds": w });
        std::fs::create_dir_all(&dir)
            .and_then(|_| {
                std::fs::write(
                    dir.join("calibration.json"),
                    serde_json::to_string_pretty(&json).expect("serialises"),
                )
            })
            .map_err(unwritable(&dir))?;
    }
    Ok(())
}

#[cfg(feature = "gui")]
fn view(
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
fn view(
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
