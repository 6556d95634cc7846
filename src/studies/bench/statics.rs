//! `shellcrack bench --static`: one static equilibrium and one increment of the quasi-static
//! crack growth of crack scenes, with each static solver side by side from the same state,
//! and the size of the direct solver's factorisation and the process's peak memory.
//!
//! Per scene: the stages before the crack run once (with the scene's solver); from that
//! state, each solver then solves (1) one more load step, the platens advanced (or the
//! stretch raised) by a tenth of what the stages did, and (2) the crack grown by one
//! increment `growth` [m] per front at that load, which gives G_I0 over the increment.

use crate::dem::{Action, DirectStats, Program, SolveCounts, StaticSolver, Status, World};
use crate::error::{Error, Result};
use crate::runner::{HeadlessOptions, run_headless};
use crate::scene::{build_scene, load_scene};
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// The scenes `bench --static` times by default.
pub const DEFAULT_SCENES: [&str; 3] = [
    "scenes/plate_crack.ron",
    "scenes/sphere_rt080_crack.ron",
    "scenes/sphere_rt043_crack.ron",
];

/// Residual of the benchmark's equilibria (the scenes' default).
const TOLERANCE: f64 = 1e-6;

/// One solve of the benchmark.
#[derive(Clone, Debug, Serialize)]
pub struct SolveTiming {
    /// wall time [s]
    pub wall_s: f64,
    /// force evaluations, Newton steps and factorisations (direct solver)
    #[serde(flatten)]
    pub counts: SolveCounts,
    /// residual reached [-]
    pub residual: f64,
}

/// One scene and solver.
#[derive(Clone, Debug, Serialize)]
pub struct StaticBenchRow {
    /// the scene file
    pub scene: String,
    /// the solver
    pub solver: StaticSolver,
    /// elements
    pub elements: usize,
    /// wall time of the stages before the crack (scene's solver) [s]
    pub preload_s: f64,
    /// one more load step
    pub equilibrium: SolveTiming,
    /// one growth increment
    pub growth: SolveTiming,
    /// G_I0 over the increment [J/m²]
    pub g_i0: f64,
    /// the direct solver's factorisation (None for Newton-CG)
    pub direct: Option<DirectStats>,
    /// the process's peak resident memory after this row [bytes] (Linux; None elsewhere)
    pub peak_memory_bytes: Option<u64>,
}

fn timing(w: &mut World) -> SolveTiming {
    let t = Instant::now();
    let s = w.solve_static(TOLERANCE, 10_000_000);
    SolveTiming {
        wall_s: t.elapsed().as_secs_f64(),
        counts: s.counts,
        residual: s.residual,
    }
}

/// Raises the load of the stages before the crack by a tenth: the platens advance by a tenth
/// of their advance so far, or the last stretch by a tenth of its strain.
fn load_step(w: &mut World, actions: &[Action]) -> Result<()> {
    if !w.platens.is_empty() {
        let t = w.time;
        for p in w.platens.iter_mut() {
            let more = 0.1 * p.advance(t);
            p.origin += more * p.normal;
        }
    } else if let Some(Action::Stretch { axis, strain, about }) =
        actions.iter().rev().find(|a| matches!(a, Action::Stretch { .. }))
    {
        // The stretched state times (1 + 0.1 ε) about the same plane: close to a tenth more.
        for x in w.elements.position.iter_mut() {
            x[*axis] += 0.1 * strain * (x[*axis] - about);
        }
    } else {
        return Err(Error::Input(
            "neither platens nor a Stretch stage: no load to raise".into(),
        ));
    }
    w.compute_forces();
    Ok(())
}

/// Benchmarks one crack scene with each of `solvers`; `growth` is the crack increment per
/// front [m]; `set` are `--set` overrides; `progress` gets a line per solve.
pub fn bench_scene(
    file: &Path,
    set: &[String],
    solvers: &[StaticSolver],
    growth: f64,
    progress: &dyn Fn(&str),
) -> Result<Vec<StaticBenchRow>> {
    let t = Instant::now();
    let built = build_scene(&load_scene(file, set)?)?;
    let k = built
        .program
        .crack_stage()
        .ok_or_else(|| Error::Input(format!("{}: not a crack scene (no Crack stage)", file.display())))?;
    let actions = built.program.actions[..k].to_vec();
    let mut pre = built.clone();
    pre.program = Program::new(actions.clone(), built.program.damping);
    pre.steps = pre.program.total_steps();
    let run = run_headless(
        pre,
        &HeadlessOptions {
            skip_quasi_static: true,
            ..Default::default()
        },
    );
    if run.sim.world.status() != &Status::Running {
        return Err(Error::Run(format!(
            "{}: the stages before the crack stopped: {:?}",
            file.display(),
            run.sim.world.status()
        )));
    }
    let preload_s = t.elapsed().as_secs_f64();
    let start = run.sim.world;
    progress(&format!(
        "{}: {} elements, stages before the crack in {preload_s:.1} s",
        file.display(),
        start.elements.len()
    ));
    let mut rows = Vec::new();
    for &solver in solvers {
        let mut w = start.clone();
        w.params.statics.solver = solver;
        // A fresh analysis for each solver: the shared one would spare the direct solver its
        // ordering, and time nothing for Newton-CG.
        w.factors = Default::default();
        load_step(&mut w, &actions).map_err(|e| e.context(file.display()))?;
        let equilibrium = timing(&mut w);
        progress(&format!(
            "  {solver:?}: load step in {:.2} s ({} evaluations, {} factorisations)",
            equilibrium.wall_s, equilibrium.counts.evaluations, equilibrium.counts.factorisations
        ));
        let mut g = start.clone();
        g.params.statics.solver = solver;
        g.factors.symbolic = w.factors.symbolic.clone();
        g.factors.numeric = None;
        let crack = g
            .crack
            .as_ref()
            .ok_or_else(|| Error::Other(format!("{}: the crack stage set no crack", file.display())))?;
        let (a0, area0) = (crack.length, crack.area(crack.length));
        let before = g.potential();
        g.set_crack_length(a0 + growth);
        let grown = timing(&mut g);
        let area = g.crack.as_ref().map_or(0.0, |c| c.area(a0 + growth)) - area0;
        let g_i0 = -(g.potential() - before) / area;
        progress(&format!(
            "  {solver:?}: growth increment in {:.2} s ({} evaluations, {} factorisations), G_I0 = {g_i0:.6e} J/m²",
            grown.wall_s, grown.counts.evaluations, grown.counts.factorisations
        ));
        rows.push(StaticBenchRow {
            scene: file.display().to_string(),
            solver,
            elements: start.elements.len(),
            preload_s,
            equilibrium,
            growth: grown,
            g_i0,
            direct: g.direct_solver_stats().filter(|_| solver == StaticSolver::Direct),
            peak_memory_bytes: crate::memory::peak(),
        });
    }
    Ok(rows)
}

/// A plain-text table of the rows, with G_I0 of each solver relative to the first's.
pub fn format_static(rows: &[StaticBenchRow]) -> String {
    let mut s = String::from(
        "scene                              solver    elements  load step [s]  growth [s]  evals (factorisations)  G_I0 [J/m²]   vs first   factor                peak memory\n",
    );
    let mut first: Option<(String, f64)> = None;
    for r in rows {
        if first.as_ref().is_none_or(|f| f.0 != r.scene) {
            first = Some((r.scene.clone(), r.g_i0));
        }
        let rel = first.as_ref().map_or(0.0, |f| (r.g_i0 - f.1) / f.1);
        let factor = r.direct.map_or("-".to_string(), |d| {
            format!(
                "{} dofs, {:.2e} entries ({:.2} GiB), {:.2e} flops",
                d.dofs,
                d.factor_entries as f64,
                d.factor_bytes as f64 / 1073741824.0,
                d.factor_flops
            )
        });
        s += &format!(
            "{:<34} {:<9} {:>8}  {:>13.2}  {:>10.2}  {:>6} + {:>5} ({:>2} + {:>2})  {:>12.6e}  {:>+9.1e}   {factor}   {}\n",
            r.scene,
            format!("{:?}", r.solver),
            r.elements,
            r.equilibrium.wall_s,
            r.growth.wall_s,
            r.equilibrium.counts.evaluations,
            r.growth.counts.evaluations,
            r.equilibrium.counts.factorisations,
            r.growth.counts.factorisations,
            r.g_i0,
            rel,
            r.peak_memory_bytes
                .map_or("-".to_string(), |b| format!("{:.2} GiB", b as f64 / 1073741824.0)),
        );
    }
    s
}
