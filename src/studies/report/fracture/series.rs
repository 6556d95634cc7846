//! A speed series of one scene: what to run (a [`SeriesPlan`]), what each speed gives (a
//! [`SpeedPoint`]), and the run itself: the stages before the crack once, then the crack stage
//! from that state at every speed, and one quasi-static growth for all of them (G_I0 does not
//! depend on the speed). A finished series is kept in `DIR/series/<key>.ron` for `--resume`.

use super::kept::{CHECKPOINT_MINUTES, Identity, Keep, Kept};
use crate::dem::{Action, CrackSpeed, Program, Status, World};
use crate::error::{Error, Result};
use crate::fracture::reference::{freund_g, plane_strain_equivalent};
use crate::fracture::{FractureRow, analyse_shared};
use crate::runner::{HeadlessOptions, RunOutcome, run_headless_from};
use crate::scene::schema::CheckpointEvery;
use crate::scene::schema::RayleighVariant;
use crate::scene::{Built, build_scene, parse_scene};
use std::path::Path;
use std::time::Instant;

/// How long the crack stage of each speed runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CrackRun {
    /// the scene's crack-stage step count at every speed (the strip plate: as its continuum
    /// reference was run)
    AsScene,
    /// until each front has grown by this much [m] (the same crack, and window, at every speed)
    Extension(f64),
    /// until the fronts reach the path's end, every path beam released (a sphere's meridian:
    /// both fronts at the bottom pole)
    PathEnd,
}

/// What a series' ratios are compared with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reference {
    /// Freund's exact g(v), in the plane state of the scene's crack (`rayleigh`) with the
    /// lattice's calibrated ν
    Freund,
    /// a table of (v/c_R, ratio): the continuum answer of the strip plate (physics.md §8)
    Table(&'static [(f64, f64)]),
    /// none (the spheres: the project's own result)
    None,
}

impl Reference {
    /// The reference ratio at `v` (a fraction of c_R) for a lattice of Poisson ratio `nu` in
    /// plane strain (`plane_strain`) or plane stress.
    fn at(&self, v: f64, nu: f64, plane_strain: bool) -> Option<f64> {
        match self {
            Reference::Freund => Some(freund_g(v, if plane_strain { nu } else { plane_strain_equivalent(nu) })),
            Reference::Table(t) => t.iter().find(|p| (p.0 - v).abs() < 1e-9).map(|p| p.1),
            Reference::None => None,
        }
    }
}

/// One series to run: a scene, its overrides, the speeds and how long each crack runs.
#[derive(Clone, Debug)]
pub struct SeriesPlan<'a> {
    /// short name (the CSV's first column, `curves_<key>.csv`)
    pub key: String,
    /// what it is, for tables and plots
    pub label: String,
    /// the scene's source text
    pub scene: &'a str,
    /// its file name (for messages and relative paths)
    pub file: &'a str,
    /// `--set` overrides
    pub overrides: Vec<String>,
    /// fractions of c_R
    pub speeds: Vec<f64>,
    /// how long each crack stage runs
    pub run: CrackRun,
    /// what the ratios are compared with
    pub reference: Reference,
}

/// One speed of a series.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpeedPoint {
    /// v/c_R [-]
    pub speed_over_c_r: f64,
    /// G_ID/G_I0 over the window [-]
    pub ratio: f64,
    /// the series' reference at this speed [-] (None for the spheres)
    pub reference: Option<f64>,
    /// 1 − v/c_R [-]
    pub one_minus: f64,
    /// ΔD/(−ΔΠ) over the whole crack of the run [-]
    pub ratio_whole_crack: f64,
    /// D/U_0 [-]
    pub d_over_u0: f64,
    /// η_test = D/W at the run's full extent [-] (None in series saved before it was
    /// computed)
    #[serde(default)]
    pub eta_test: Option<f64>,
    /// the share of D from path beams in compression [-]
    pub compressive_share: f64,
    /// the share of D that was those beams' axial energy [-]
    pub axial_compressive_share: f64,
    /// mean G_ID over the window [J/m²]
    pub g_id: f64,
    /// mean G_I0 over the window [J/m²]
    pub g_i0: f64,
    /// the window [a_1, a_2] per front [m]
    pub window: [f64; 2],
    /// steps of the crack stage
    pub crack_steps: u64,
    /// wall time of the crack stage [s]
    pub wall_time_s: f64,
    /// largest relative energy-balance error of the crack stage [-]
    pub energy_balance_error: f64,
}

/// A speed series of one scene.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpeedSeries {
    /// short name, the first column of the CSV files
    pub key: String,
    /// what was run
    pub label: String,
    /// elements
    pub elements: usize,
    /// beams
    pub beams: usize,
    /// release length Δ [m]
    pub release_length: f64,
    /// release exponent p [-]
    pub release_exponent: f64,
    /// the Rayleigh speed the fractions refer to [m/s]
    pub c_r: f64,
    /// the lattice's calibrated Poisson ratio [-]
    pub poisson: f64,
    /// shell thickness ratio e/r_m (spheres) [-]
    pub thickness_ratio: Option<f64>,
    /// the platens' speed during each crack stage [m/s] (0: held, a static test)
    #[serde(default)]
    pub platen_speed: f64,
    /// the mean force of the platens along their normals when the crack starts [N] (None
    /// without platens, or in series saved before it was kept)
    #[serde(default)]
    pub start_force: Option<f64>,
    /// the points, in the order of the speeds asked
    pub points: Vec<SpeedPoint>,
    /// wall time of building the scene and the stages before the crack [s]
    pub preload_wall_time_s: f64,
    /// wall time of the one quasi-static growth [s]
    pub static_wall_time_s: f64,
    /// its equilibria
    pub static_equilibria: usize,
    /// the largest residual they ended at [-]
    pub static_max_residual: f64,
    /// the direct solver's factor [bytes] (None for Newton-CG)
    pub factor_bytes: Option<usize>,
    /// the process's peak resident memory when the series ended [bytes]
    pub peak_memory_bytes: Option<u64>,
    /// that peak is the series' own (the peak was reset when it began), not the process's so far
    pub peak_memory_own: bool,
    /// each speed's curve over the crack length (the rows of `fracture.csv`)
    #[serde(skip)]
    pub curves: Vec<Vec<FractureRow>>,
    /// the git commit of the program that ran the series (`SHELLCRACK_GIT_COMMIT`)
    #[serde(default)]
    pub git_commit: String,
}

/// A finished series as `report fracture` keeps it, in `DIR/series/<key>.ron` (RON, which
/// keeps NaN and every digit of an f64), for `--resume`: the plan it ran (as text), the
/// series, and its curves.
#[derive(serde::Serialize, serde::Deserialize)]
struct SavedSeries {
    plan: String,
    series: SpeedSeries,
    curves: Vec<Vec<FractureRow>>,
}

/// What identifies a plan's results: everything it runs (the scene text, overrides, speeds,
/// run length and reference), not the program's version.
fn plan_text(p: &SeriesPlan) -> String {
    format!("{p:?}")
}

/// Where a finished series is kept.
pub(super) fn saved_path(dir: &Path, key: &str) -> std::path::PathBuf {
    dir.join("series").join(format!("{key}.ron"))
}

/// Keeps a finished series for `--resume`.
pub(super) fn save_series(dir: &Path, p: &SeriesPlan, s: &SpeedSeries) -> Result<()> {
    let path = saved_path(dir, &s.key);
    let saved = SavedSeries {
        plan: plan_text(p),
        series: s.clone(),
        curves: s.curves.clone(),
    };
    let folder = dir.join("series");
    std::fs::create_dir_all(&folder).map_err(Error::write(&folder))?;
    let text = ron::to_string(&saved).map_err(|e| Error::Other(format!("{}: {e}", path.display())))?;
    crate::output::write_atomic(&path, &text).map_err(Error::write(&path))
}

/// The series `p` finished earlier in `dir`, if its plan is the same.
pub(super) fn load_series(dir: &Path, p: &SeriesPlan) -> Option<SpeedSeries> {
    let text = std::fs::read_to_string(saved_path(dir, &p.key)).ok()?;
    let saved: SavedSeries = ron::from_str(&text).ok()?;
    (saved.plan == plan_text(p)).then_some(SpeedSeries {
        curves: saved.curves,
        ..saved.series
    })
}

impl SpeedSeries {
    /// The platens' work up to the crack's start, W_0 [J] (the first row of its first curve;
    /// None without curves): the loading, in the measure a test's G_I0 = W/A gives.
    pub fn start_work(&self) -> Option<f64> {
        self.curves.first().and_then(|c| c.first()).map(|r| r.work)
    }

    /// Wall time of the whole series [s].
    pub fn wall_time_s(&self) -> f64 {
        self.preload_wall_time_s + self.static_wall_time_s + self.points.iter().map(|p| p.wall_time_s).sum::<f64>()
    }

    /// The largest |ratio − reference| over the speeds from `lo` to `hi` (fractions of c_R).
    pub fn largest_error(&self, lo: f64, hi: f64) -> Option<f64> {
        self.points
            .iter()
            .filter(|p| p.speed_over_c_r >= lo - 1e-9 && p.speed_over_c_r <= hi + 1e-9)
            .filter_map(|p| p.reference.map(|r| (p.ratio - r).abs()))
            .reduce(f64::max)
    }
}

/// A series' scene built and run to the start of its crack stage.
struct Preloaded {
    /// the scene as built (its programme the whole scene's)
    built: Built,
    /// the state at the start of the crack stage
    state: World,
    /// the scene's crack-stage step count
    scene_steps: u64,
    /// the platens' speed during the crack stage [m/s]
    platen_speed: f64,
    /// the crack's Rayleigh speed [m/s]
    c_r: f64,
    /// the lattice's calibrated Poisson ratio [-]
    poisson: f64,
    /// the crack is in plane strain (`rayleigh: ThreeD`), else plane stress
    plane_strain: bool,
    /// wall time of building and of the stages before the crack [s]
    wall_s: f64,
}

/// Builds the plan's scene and runs the stages before its crack stage, once (or takes up the
/// state `keep` has of them).
fn preload(plan: &SeriesPlan, keep: Option<&Keep>, progress: &dyn Fn(&str)) -> Result<Preloaded> {
    let (label, file) = (&plan.label, plan.file);
    let t0 = Instant::now();
    let loaded = parse_scene(plan.scene, Path::new(file), &plan.overrides)?;
    let plane_strain = matches!(
        loaded.scene.crack.as_ref().map(|c| c.rayleigh),
        Some(RayleighVariant::ThreeD)
    );
    let built = build_scene(&loaded)?;
    let setup = built
        .fracture
        .as_ref()
        .ok_or_else(|| Error::Run(format!("{file}: not a crack scene")))?;
    let c_r = setup
        .c_r
        .ok_or_else(|| Error::Run(format!("{file}: the crack speed needs the lattice's c_R")))?;
    let poisson = built.calibration.as_ref().map_or(f64::NAN, |m| m.calibrated.poisson);
    let k = built
        .program
        .crack_stage()
        .ok_or_else(|| Error::Run(format!("{file}: no Crack stage")))?;
    let Action::Crack {
        steps: scene_steps,
        platen_speed,
    } = built.program.actions[k]
    else {
        unreachable!("crack_stage finds a Crack")
    };
    let id = preload_identity(plan);
    let from = match keep.and_then(|k| k.preload(&id)) {
        Some(Kept::Done(saved)) => {
            progress(&format!(
                "{label}: the state at the crack's start taken from the run cut off"
            ));
            return Ok(Preloaded {
                built,
                state: saved.world,
                scene_steps,
                platen_speed,
                c_r,
                poisson,
                plane_strain,
                wall_s: t0.elapsed().as_secs_f64() + saved.step_wall_s,
            });
        }
        Some(Kept::Running(saved)) => {
            let (stage, steps) = saved.program.position();
            progress(&format!(
                "{label}: the stages before the crack on from their last checkpoint (stage {}, {steps} squeeze steps done)",
                stage + 1
            ));
            Some(saved)
        }
        None => None,
    };
    let mut pre = built.clone();
    pre.program = Program::new(built.program.actions[..k].to_vec(), built.program.damping);
    pre.steps = pre.program.total_steps();
    pre.checkpoint = CheckpointEvery::Minutes(CHECKPOINT_MINUTES);
    let pre_run = run_headless_from(
        pre,
        from,
        &HeadlessOptions {
            skip_quasi_static: true,
            checkpoint: keep.map(|k| k.preload_checkpointing(&id)).transpose()?,
            ..Default::default()
        },
    );
    if pre_run.summary.status == "interrupted" {
        return Err(interrupted(label, "in the stages before the crack"));
    }
    if pre_run.sim.world.status() != &Status::Running {
        return Err(Error::Run(format!(
            "{label}: the stages before the crack stopped: {:?}",
            pre_run.sim.world.status()
        )));
    }
    for line in &pre_run.sim.program.log {
        progress(&format!("{label}: {line}"));
    }
    if let Some(k) = keep {
        k.keep_preload(&id, &pre_run.sim)?;
    }
    Ok(Preloaded {
        built,
        state: pre_run.sim.world,
        scene_steps,
        platen_speed,
        c_r,
        poisson,
        plane_strain,
        wall_s: t0.elapsed().as_secs_f64(),
    })
}

/// One speed's crack run: v/c_R, its steps, its wall time [s] and the run.
type SpeedRun = (f64, u64, f64, RunOutcome);

/// What the state at the crack's start depends on: the scene and its overrides.
fn preload_identity(plan: &SeriesPlan) -> Identity {
    Identity {
        file: plan.file.to_string(),
        text: format!("{:?}", (plan.scene, plan.file, &plan.overrides)),
    }
}

/// What a crack run depends on: that, how long its crack runs, and its speed `v` (not the
/// other speeds of the plan: a changed speed list keeps the speeds it still has).
fn speed_identity(plan: &SeriesPlan, v: f64) -> Identity {
    Identity {
        file: plan.file.to_string(),
        text: format!("{:?}", (preload_identity(plan).text, &plan.run, v)),
    }
}

/// What the quasi-static growth depends on: the stages before the crack and how long the
/// cracks run (its lengths, from the runs' ends, are checked when it is taken up).
fn growth_identity(plan: &SeriesPlan) -> Identity {
    Identity {
        file: plan.file.to_string(),
        text: format!("{:?}", (preload_identity(plan).text, &plan.run, "quasi-static growth")),
    }
}

/// A series stopped by a request to stop (`crate::interrupt`), `where`.
fn interrupted(label: &str, at: &str) -> Error {
    Error::Run(format!(
        "{label}: interrupted {at}; `report fracture --resume` goes on from what it kept"
    ))
}

/// The crack stage from the preloaded state at each of the plan's speeds, each kept as it
/// runs and once it ended when there is a `keep` (and taken up from it when resuming).
fn crack_runs(
    plan: &SeriesPlan,
    pre: &Preloaded,
    keep: Option<&Keep>,
    progress: &dyn Fn(&str),
) -> Result<Vec<SpeedRun>> {
    let label = &plan.label;
    let damping = pre.built.program.damping;
    let mut runs = Vec::new();
    for &v in &plan.speeds {
        let t = Instant::now();
        let mut w = pre.state.clone();
        let speed = CrackSpeed::Fraction(v).resolve(Some(pre.c_r)).map_err(Error::Input)?;
        let crack = w
            .crack
            .as_mut()
            .ok_or_else(|| Error::Other("the world has no crack".into()))?;
        crack.speed = speed;
        let steps = match plan.run {
            CrackRun::AsScene => pre.scene_steps,
            CrackRun::Extension(x) => (x / (speed * w.params.dt)).ceil().max(1.0) as u64,
            CrackRun::PathEnd => {
                ((crack.path_length() - crack.length) / (speed * w.params.dt))
                    .ceil()
                    .max(1.0) as u64
                    + 1
            }
        };
        let mut b = pre.built.clone();
        b.world = w;
        b.program = Program::new(
            vec![Action::Crack {
                steps,
                platen_speed: pre.platen_speed,
            }],
            damping,
        );
        b.steps = steps;
        b.checkpoint = CheckpointEvery::Minutes(CHECKPOINT_MINUTES);
        let id = speed_identity(plan, v);
        let (kept, checkpoint) = match keep {
            Some(k) => (k.speed(v, &id), Some(k.checkpointing(v, &id)?)),
            None => (None, None),
        };
        let done = matches!(kept, Some(Kept::Done(_)));
        let from = kept.map(|k| match k {
            Kept::Done(s) => s,
            Kept::Running(s) => {
                progress(&format!(
                    "{label}: v/c_R = {v}: on from step {} of its last checkpoint",
                    s.world.step
                ));
                s
            }
        });
        let r = run_headless_from(
            b,
            from,
            &HeadlessOptions {
                skip_quasi_static: true,
                checkpoint,
                ..Default::default()
            },
        );
        if r.summary.status == "interrupted" {
            return Err(interrupted(label, &format!("at v/c_R = {v}")));
        }
        if r.sim.world.status() != &Status::Running {
            return Err(Error::Run(format!(
                "{label}, v/c_R = {v}: the crack stage stopped: {:?}",
                r.sim.world.status()
            )));
        }
        let wall = r.sim.step_wall_s;
        if done {
            progress(&format!(
                "{label}: v/c_R = {v}: taken from the run cut off ({steps} crack steps in {wall:.1} s)"
            ));
        } else {
            if let Some(k) = keep {
                k.keep_done(v, &id, &r.sim)?;
            }
            progress(&format!(
                "{label}: v/c_R = {v}: {steps} crack steps in {wall:.1} s ({:.1} s in all)",
                t.elapsed().as_secs_f64()
            ));
        }
        runs.push((v, steps, wall, r));
    }
    Ok(runs)
}

/// Runs the plan's scene once up to its crack stage, then its crack stage at each of the
/// plan's speeds, and one quasi-static growth for all; `progress` gets a line per step. With
/// a `keep`, the states on the way are kept there (and taken up from it when resuming), so
/// that a series cut off goes on where it stopped.
pub fn speed_series(plan: &SeriesPlan, keep: Option<&Keep>, progress: &dyn Fn(&str)) -> Result<SpeedSeries> {
    let label = &plan.label;
    let peak_memory_own = crate::memory::reset_peak();
    let pre = preload(plan, keep, progress)?;
    let runs = crack_runs(plan, &pre, keep, progress)?;
    let setup = pre.built.fracture.as_ref().expect("a crack scene: checked by preload");
    let start = runs
        .first()
        .and_then(|r| r.3.sim.program.crack_start.clone())
        .ok_or_else(|| Error::Other("no crack run".into()))?;
    let settings = setup.analysis_settings(setup.static_increments.max(1));
    let ends: Vec<_> = runs.iter().map(|r| (&r.3.sim.world, r.3.sim.rows.as_slice())).collect();
    let growth_id = growth_identity(plan);
    let mut unkept = false;
    let (results, statics) = analyse_shared(
        &start,
        &ends,
        &settings,
        keep.and_then(|k| k.growth(&growth_id)),
        &mut |g, all| {
            if let Some(Err(e)) = keep.filter(|_| !unkept).map(|k| k.keep_growth(&growth_id, g)) {
                // It would only have saved time after a stop: said once, and on.
                tracing::warn!("{label}: the quasi-static growth is not kept as it goes: {e}");
                unkept = true;
            }
            progress(&format!("{label}: G_I0, quasi-static growth {}/{all}", g.points.len()))
        },
    )
    .map_err(|_| interrupted(label, "in the quasi-static growth"))?;
    // What every result shares: the growth's wall time and the crack's release law and
    // thickness ratio.
    let (static_wall_time_s, release_length, release_exponent, thickness_ratio) = results
        .iter()
        .flatten()
        .map(|f| {
            (
                f.static_wall_time_s,
                f.release_length,
                f.release_exponent,
                f.thickness_ratio,
            )
        })
        .next()
        .ok_or_else(|| Error::Run(format!("{label}: no fracture result")))?;
    let mut points = Vec::new();
    let mut curves = Vec::new();
    for ((v, steps, wall, r), f) in runs.iter().zip(results) {
        let f = f.ok_or_else(|| Error::Run(format!("{label}, v/c_R = {v}: no fracture result")))?;
        curves.push(f.rows.clone());
        let reference = plan.reference.at(*v, pre.poisson, pre.plane_strain);
        progress(&format!(
            "{label}: v/c_R = {v}: G_ID/G_I0 = {:.3}{}",
            f.ratio,
            reference.map_or(String::new(), |g| format!(
                " (reference {g:.3}, difference {:+.3})",
                f.ratio - g
            ))
        ));
        points.push(SpeedPoint {
            speed_over_c_r: *v,
            ratio: f.ratio,
            reference,
            one_minus: 1.0 - v,
            ratio_whole_crack: f.ratio_whole_crack,
            d_over_u0: f.d_over_u0,
            eta_test: Some(f.eta_test),
            compressive_share: f.compressive_share,
            axial_compressive_share: f.axial_compressive_share,
            g_id: f.g_id,
            g_i0: f.g_i0,
            window: f.window,
            crack_steps: *steps,
            wall_time_s: *wall,
            energy_balance_error: r.sim.balance.relative_error(),
        });
    }
    Ok(SpeedSeries {
        key: plan.key.clone(),
        label: label.clone(),
        elements: pre.state.elements.len(),
        beams: pre.state.beams.len(),
        release_length,
        release_exponent,
        c_r: pre.c_r,
        poisson: pre.poisson,
        thickness_ratio,
        platen_speed: pre.platen_speed,
        start_force: pre.state.mean_platen_force(),
        points,
        preload_wall_time_s: pre.wall_s,
        static_wall_time_s,
        static_equilibria: statics.len(),
        static_max_residual: statics.iter().map(|s| s.residual).fold(0.0, f64::max),
        factor_bytes: pre.state.direct_solver_stats().map(|d| d.factor_bytes),
        peak_memory_bytes: crate::memory::peak(),
        peak_memory_own,
        curves,
        git_commit: env!("SHELLCRACK_GIT_COMMIT").into(),
    })
}

#[cfg(test)]
#[path = "series_tests.rs"]
mod tests;
