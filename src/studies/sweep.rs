//! Parameter sweeps: one scene run over the grid (cartesian product) of `--set`-style overrides,
//! cases in parallel, one folder per case, resumable (a case with a completed summary.json is
//! not run again), and a combined `sweep.csv`.

use crate::error::{Error, Result};
use crate::runner::SavedState;
use crate::runner::recorders::checkpoint::{self, CHECKPOINT_FILE};
use crate::runner::{Checkpointing, HeadlessOptions, run_headless_from};
use crate::scene::{build_scene, load_scene};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A sweep file (RON): the scene, relative to the sweep file, and the parameter grid.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// scene file, relative to the sweep file
    pub scene: String,
    /// overrides applied to every case, `path=value`
    #[serde(default)]
    pub fixed: Vec<String>,
    /// the grid: a field path and its values (RON text, as after `--set path=`)
    pub parameters: Vec<(String, Vec<String>)>,
}

/// One case of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// folder name, `case-NNN`
    pub name: String,
    /// the value of each parameter, in the sweep's order
    pub values: Vec<String>,
    /// all overrides of the case
    pub overrides: Vec<String>,
}

/// The cases of a sweep, in grid order (the last parameter varies fastest).
pub fn cases(spec: &SweepSpec) -> Vec<Case> {
    let mut out: Vec<Vec<String>> = vec![Vec::new()];
    for (_, values) in &spec.parameters {
        out = out
            .iter()
            .flat_map(|prefix| {
                values
                    .iter()
                    .map(move |v| prefix.iter().cloned().chain([v.clone()]).collect())
            })
            .collect();
    }
    out.into_iter()
        .enumerate()
        .map(|(n, values)| {
            let mut overrides = spec.fixed.clone();
            overrides.extend(
                spec.parameters
                    .iter()
                    .zip(&values)
                    .map(|((p, _), v)| format!("{p}={v}")),
            );
            Case {
                name: format!("case-{n:03}"),
                values,
                overrides,
            }
        })
        .collect()
}

/// Reads a sweep file.
pub fn read_sweep(path: &Path) -> Result<SweepSpec> {
    let text = std::fs::read_to_string(path).map_err(Error::read(path))?;
    let spec: SweepSpec = ron::from_str(&text)
        .map_err(|e| Error::Input(format!("{}:{}: {}", path.display(), e.span.start.line, e.code)))?;
    if spec.parameters.is_empty() || spec.parameters.iter().any(|(_, v)| v.is_empty()) {
        return Err(Error::Input(format!(
            "{}: parameters: give at least one parameter, each with at least one value",
            path.display()
        )));
    }
    Ok(spec)
}

/// The scene a sweep runs: its `scene`, relative to the sweep file.
fn scene_of(spec: &SweepSpec, sweep_file: &Path) -> std::path::PathBuf {
    sweep_file.parent().unwrap_or(Path::new(".")).join(&spec.scene)
}

/// Loads and validates the scene of every case (bad input: the first case that fails, and why).
pub fn validate_cases(spec: &SweepSpec, sweep_file: &Path) -> Result<()> {
    let scene = scene_of(spec, sweep_file);
    for c in &cases(spec) {
        load_scene(&scene, &c.overrides).map_err(|e| Error::from(e).context(&c.name))?;
    }
    Ok(())
}

/// Where a case goes on from: the state of its checkpoint when it has one of the same scene
/// (an interrupted case), and a note saying so; else the start.
fn resume_point(dir: &Path, resolved: &str) -> (Option<SavedState>, String) {
    let path = dir.join(CHECKPOINT_FILE);
    if !path.is_file() {
        return (None, String::new());
    }
    match checkpoint::read(&path) {
        Ok((h, state)) if h.scene == resolved => (Some(state), format!(", resumed from step {}", h.step)),
        Ok(_) => (None, ", run from the start (its checkpoint is of another scene)".into()),
        Err(e) => (None, format!(", run from the start ({e})")),
    }
}

/// A case's summary, if it has one.
fn summary_of(dir: &Path) -> Option<serde_json::Value> {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).ok()?).ok()
}

/// A case that ran to its end, completed or blown up (a deterministic run would blow up
/// again): its summary. An interrupted case, or one without a summary, runs again.
fn finished(dir: &Path) -> Option<serde_json::Value> {
    summary_of(dir).filter(|v| v["status"] != "interrupted")
}

/// How a sweep went: cases run now, cases already done, and the cases that did not complete
/// (name and status), now or before.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRun {
    /// cases run now
    pub run: usize,
    /// cases found done
    pub skipped: usize,
    /// `case-NNN (status)` of every case whose summary does not say completed
    pub failed: Vec<String>,
}

/// Runs every case not yet finished (in parallel), then writes `<out>/sweep.csv`. Returns the
/// number of cases run now and skipped. `progress` gets one line per case. Bad input (a case
/// out of range, a case's scene refused) is found before anything runs; a case that could not
/// be built or written fails the sweep after the others have run, with the kind of the first
/// such error.
///
/// With `only = Some(n)` it runs case `n` alone (for one task of a job array) and leaves
/// `sweep.csv` to [`combine`], since other tasks may be writing beside it.
pub fn run_sweep(
    spec: &SweepSpec,
    sweep_file: &Path,
    out: &Path,
    only: Option<usize>,
    progress: &(dyn Fn(String) + Sync),
) -> Result<SweepRun> {
    let scene = scene_of(spec, sweep_file);
    let mut all = cases(spec);
    if let Some(n) = only {
        if n >= all.len() {
            return Err(Error::Input(format!(
                "--case {n}: the sweep has cases 0 to {} (`--list` prints them)",
                all.len() - 1
            )));
        }
        all = vec![all.swap_remove(n)];
    }
    validate_cases(spec, sweep_file)?;
    std::fs::create_dir_all(out).map_err(Error::write(out))?;
    let todo: Vec<&Case> = all.iter().filter(|c| finished(&out.join(&c.name)).is_none()).collect();
    let skipped = all.len() - todo.len();
    let n = all.len();
    // Cases run on plain threads, one per core, each stepping its world on the shared rayon
    // pool (a case is plain rayon work, no bevy app). Not rayon tasks: a worker waiting inside
    // one case's step would steal and start another case, and hold more worlds in memory than
    // there are cores.
    let next = std::sync::atomic::AtomicUsize::new(0);
    let errors = std::sync::Mutex::new(Vec::new());
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(todo.len())
        .max(1);
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(|| {
                while let Some(c) = todo.get(next.fetch_add(1, std::sync::atomic::Ordering::Relaxed)) {
                    if crate::runner::interrupted() {
                        break;
                    }
                    let dir: PathBuf = out.join(&c.name);
                    let run = || -> Result<String> {
                        let loaded = load_scene(&scene, &c.overrides)?;
                        let built = build_scene(&loaded)?;
                        std::fs::create_dir_all(&dir).map_err(Error::write(&dir))?;
                        let case_file = dir.join("case.json");
                        std::fs::write(
                            &case_file,
                            serde_json::to_string_pretty(&c.overrides).expect("serialises"),
                        )
                        .map_err(Error::write(&case_file))?;
                        let checkpointing = Checkpointing::of(&dir, &scene, &loaded)?;
                        let (resume, from) = resume_point(&dir, &checkpointing.scene);
                        let o = run_headless_from(
                            built,
                            resume,
                            &HeadlessOptions {
                                progress: false,
                                vtk_dir: Some(dir.clone()),
                                checkpoint: Some(checkpointing),
                                ..Default::default()
                            },
                        );
                        o.write(&dir).map_err(Error::write(&dir))?;
                        let ratio = o
                            .fracture
                            .as_ref()
                            .map_or(String::new(), |f| format!(", G_ID/G_I0 = {:.3}", f.ratio));
                        Ok(format!(
                            "{}: {} ({}) in {:.1} s{ratio}{from}",
                            c.name,
                            o.summary.status,
                            c.values.join(", "),
                            o.summary.wall_time_s
                        ))
                    };
                    match run() {
                        Ok(line) => progress(line),
                        Err(e) => errors.lock().expect("not poisoned").push(e.context(&c.name)),
                    }
                }
            });
        }
    });
    let mut errors = errors.into_inner().expect("not poisoned");
    errors.sort_by_key(|e| e.to_string());
    if only.is_none() {
        write_table(spec, &all, out)?;
    }
    if let Some(first) = errors.first() {
        let all: Vec<String> = errors.iter().map(|e| e.to_string()).collect();
        return Err(Error::of_kind(first.kind(), all.join("\n")));
    }
    progress(format!("{} cases: {} run now, {skipped} already done", n, todo.len()));
    Ok(SweepRun {
        run: todo.len(),
        skipped,
        failed: not_completed(&all, out),
    })
}

/// `case-NNN (status)` of each case of `all` whose summary in `out` does not say completed.
fn not_completed(all: &[Case], out: &Path) -> Vec<String> {
    all.iter()
        .filter_map(|c| {
            let status = summary_of(&out.join(&c.name)).map_or("not run".to_string(), |v| {
                v["status"].as_str().unwrap_or("unknown").to_string()
            });
            (status != "completed").then(|| format!("{} ({status})", c.name))
        })
        .collect()
}

/// Writes `out/sweep.csv` from the case folders there (after the tasks of a job array);
/// returns the cases that did not complete.
pub fn combine(spec: &SweepSpec, out: &Path) -> Result<Vec<String>> {
    let all = cases(spec);
    write_table(spec, &all, out)?;
    Ok(not_completed(&all, out))
}

/// The cases, one line each: index, folder and overrides.
pub fn list(spec: &SweepSpec) -> String {
    cases(spec)
        .iter()
        .enumerate()
        .map(|(n, c)| format!("{n} {} {}\n", c.name, c.overrides.join(" ")))
        .collect()
}

/// A Slurm job-array script that runs each case as one task, with the task's CPUs as its
/// threads, then (`sbatch --dependency=afterany:<job>` on the same script with `combine`)
/// gathers the table.
pub fn slurm_script(spec: &SweepSpec, sweep_file: &Path, out: &Path) -> String {
    let n = cases(spec).len();
    let exe = std::env::current_exe()
        .map(|p| p.display().to_string())
        .unwrap_or_else(|_| "shellcrack".into());
    let abs = |p: &Path| {
        std::path::absolute(p)
            .unwrap_or_else(|_| p.to_path_buf())
            .display()
            .to_string()
    };
    let (sweep, out) = (abs(sweep_file), abs(out));
    format!(
        "#!/bin/bash
# {n} cases of {sweep}, one per task of a job array.
# Submit:  sbatch {out}/sweep.slurm
# Then:    {exe} sweep {sweep} --out {out} --combine   (writes sweep.csv)
#SBATCH --job-name=shellcrack-sweep
#SBATCH --array=0-{last}
#SBATCH --cpus-per-task=2
#SBATCH --output={out}/slurm-%A_%a.out
export RAYON_NUM_THREADS=${{SLURM_CPUS_PER_TASK:-1}}
exec {exe} sweep {sweep} --out {out} --case ${{SLURM_ARRAY_TASK_ID}}
",
        last = n - 1
    )
}

/// Writes `sweep.csv`: one row per case with its parameters and the summary's main figures.
fn write_table(spec: &SweepSpec, all: &[Case], out: &Path) -> Result<()> {
    let path = out.join("sweep.csv");
    let keys = ["speed_over_c_R", "speed_m_s", "G_ID", "G_I0", "ratio"];
    let mut header: Vec<String> = vec!["case".into()];
    header.extend(spec.parameters.iter().map(|(p, _)| p.clone()));
    header.extend(
        "status,elements,beams,steps,wall_time_s,energy_balance_error,speed_over_c_R,speed_m_s,G_ID_J_m2,G_I0_J_m2,ratio"
            .split(',')
            .map(String::from),
    );
    let rows = all.iter().map(|c| {
        let s = summary_of(&out.join(&c.name)).unwrap_or(serde_json::Value::Null);
        let num = |v: &serde_json::Value| v.as_f64().map_or(String::new(), |x| format!("{x:.6e}"));
        let mut row = vec![c.name.clone()];
        row.extend(c.values.iter().cloned());
        row.push(s["status"].as_str().unwrap_or("not run").to_string());
        for k in ["elements", "beams", "steps"] {
            row.push(s[k].to_string());
        }
        row.push(num(&s["wall_time_s"]));
        row.push(num(&s["energy_balance_error"]));
        row.extend(keys.iter().map(|k| num(&s["fracture"][k])));
        row
    });
    std::fs::write(&path, crate::output::csv_text(&header, rows)).map_err(Error::write(&path))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_is_the_cartesian_product() {
        let spec = SweepSpec {
            scene: "s.ron".into(),
            fixed: vec!["record.every=10".into()],
            parameters: vec![
                ("a".into(), vec!["1".into(), "2".into()]),
                ("b".into(), vec!["x".into(), "y".into(), "z".into()]),
            ],
        };
        let c = cases(&spec);
        assert_eq!(c.len(), 6);
        assert_eq!(c[0].overrides, vec!["record.every=10", "a=1", "b=x"]);
        assert_eq!(c[5].values, vec!["2", "z"]);
        assert_eq!(c[5].name, "case-005");
    }
}
