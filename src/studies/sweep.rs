//! Parameter sweeps: one scene run over the grid (cartesian product) of `--set`-style overrides,
//! cases in parallel, one folder per case, resumable, and a combined `sweep.csv`. A case that
//! ran to its end is not run again while its resolved scene is the same: the hash of that
//! scene is kept in its `case.json` once its results are written, so that a sweep whose
//! values changed runs the changed cases again and never lists an old result under new values.

use crate::error::{Error, Result};
use crate::output::lock::{LockMode, lock_folder};
use crate::runner::SavedState;
use crate::runner::recorders::checkpoint::{self, CHECKPOINT_FILE};
use crate::runner::{Checkpointing, HeadlessOptions, run_headless_from};
use crate::scene::{build_scene, load_scene};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The most cases a sweep's grid may have.
pub const MAX_CASES: usize = 100_000;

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
    let text = crate::input::read_text(path).map_err(Error::read(path))?;
    let spec: SweepSpec = ron::from_str(&text)
        .map_err(|e| Error::Input(format!("{}:{}: {}", path.display(), e.span.start.line, e.code)))?;
    if spec.parameters.is_empty() || spec.parameters.iter().any(|(_, v)| v.is_empty()) {
        return Err(Error::Input(format!(
            "{}: parameters: give at least one parameter, each with at least one value",
            path.display()
        )));
    }
    // The grid is made in memory, a case each: its size is known before.
    let size = spec.parameters.iter().map(|(_, v)| v.len() as f64).product::<f64>();
    if size > MAX_CASES as f64 {
        return Err(Error::Input(format!(
            "{}: parameters: a grid of {size:.3e} cases, more than the {MAX_CASES} one sweep runs; split it",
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

/// FNV-1a, 64 bits, as 16 hex digits: a hash of `text` that stays the same from build to
/// build (the standard library's does not promise to).
fn stable_hash(text: &str) -> String {
    let h = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    });
    format!("{h:016x}")
}

/// The hash of each case's resolved scene (every override applied), in the cases' order.
fn case_hashes(scene: &Path, all: &[Case]) -> Result<Vec<String>> {
    all.iter()
        .map(|c| {
            let loaded = load_scene(scene, &c.overrides).map_err(|e| Error::from(e).context(&c.name))?;
            let text = ron::ser::to_string(&loaded.scene)
                .map_err(|e| Error::Other(format!("{}: cannot write the resolved scene: {e}", c.name)))?;
            Ok(stable_hash(&text))
        })
        .collect()
}

/// A case's summary, if it has one of the scene whose hash is `hash` (see [`case_hashes`]).
fn summary_of(dir: &Path, hash: &str) -> Option<serde_json::Value> {
    let case: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("case.json")).ok()?).ok()?;
    if case["scene_hash"] != hash {
        return None;
    }
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).ok()?).ok()
}

/// A case that ran to its end, completed or blown up (a deterministic run would blow up
/// again), of the scene whose hash is `hash`: its summary. An interrupted case, one of other
/// values, or one without a summary, runs again.
fn finished(dir: &Path, hash: &str) -> Option<serde_json::Value> {
    summary_of(dir, hash).filter(|v| v["status"] != "interrupted")
}

/// Writes a case's `case.json`: its overrides, and (once its results are written) the hash
/// of its resolved scene, which says they are its results.
fn write_case(dir: &Path, c: &Case, hash: Option<&str>) -> Result<()> {
    let path = dir.join("case.json");
    let v = serde_json::json!({ "overrides": c.overrides, "scene_hash": hash });
    crate::output::write_atomic(&path, &serde_json::to_string_pretty(&v).expect("serialises"))
        .map_err(Error::write(&path))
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
    // One sweep per folder; the tasks of a job array (`only`) share it, a case each.
    let mode = if only.is_some() {
        LockMode::Shared
    } else {
        LockMode::Exclusive
    };
    let _lock = lock_folder(out, mode)?;
    let hashes = case_hashes(&scene, &all)?;
    let todo: Vec<(&Case, &String)> = all
        .iter()
        .zip(&hashes)
        .filter(|(c, h)| finished(&out.join(&c.name), h).is_none())
        .collect();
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
                while let Some(&(c, hash)) = todo.get(next.fetch_add(1, std::sync::atomic::Ordering::Relaxed)) {
                    if crate::interrupt::requested() {
                        break;
                    }
                    let dir: PathBuf = out.join(&c.name);
                    let run = || -> Result<String> {
                        let loaded = load_scene(&scene, &c.overrides)?;
                        let built = build_scene(&loaded)?;
                        let _case = lock_folder(&dir, LockMode::Exclusive)?;
                        // Until its results are written, the folder says they are not this case's.
                        write_case(&dir, c, None)?;
                        let checkpointing = Checkpointing::of(&dir, &scene, &loaded)?;
                        let (resume, from) = resume_point(&dir, &checkpointing.scene);
                        let mut o = run_headless_from(
                            built,
                            resume,
                            &HeadlessOptions {
                                progress: false,
                                vtk_dir: Some(dir.clone()),
                                checkpoint: Some(checkpointing),
                                ..Default::default()
                            },
                        );
                        let (status, wall) = (o.summary.status.clone(), o.summary.wall_time_s);
                        let ratio = o
                            .fracture
                            .as_ref()
                            .map_or(String::new(), |f| format!(", G_ID/G_I0 = {:.3}", f.ratio));
                        o.write(&dir)?;
                        write_case(&dir, c, Some(hash))?;
                        Ok(format!(
                            "{}: {status} ({}) in {wall:.1} s{ratio}{from}",
                            c.name,
                            c.values.join(", "),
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
        write_table(spec, &all, &hashes, out)?;
    }
    if let Some(first) = errors.first() {
        let all: Vec<String> = errors.iter().map(|e| e.to_string()).collect();
        return Err(Error::of_kind(first.kind(), all.join("\n")));
    }
    progress(format!("{} cases: {} run now, {skipped} already done", n, todo.len()));
    Ok(SweepRun {
        run: todo.len(),
        skipped,
        failed: not_completed(&all, &hashes, out),
    })
}

/// `case-NNN (status)` of each case of `all` whose summary in `out` does not say completed.
fn not_completed(all: &[Case], hashes: &[String], out: &Path) -> Vec<String> {
    all.iter()
        .zip(hashes)
        .filter_map(|(c, h)| {
            let status = summary_of(&out.join(&c.name), h).map_or("not run".to_string(), |v| {
                v["status"].as_str().unwrap_or("unknown").to_string()
            });
            (status != "completed").then(|| format!("{} ({status})", c.name))
        })
        .collect()
}

/// Writes `out/sweep.csv` from the case folders there (after the tasks of a job array);
/// returns the cases that did not complete.
pub fn combine(spec: &SweepSpec, sweep_file: &Path, out: &Path) -> Result<Vec<String>> {
    // Not while tasks still write their cases.
    let _lock = lock_folder(out, LockMode::Exclusive)?;
    let all = cases(spec);
    let hashes = case_hashes(&scene_of(spec, sweep_file), &all)?;
    write_table(spec, &all, &hashes, out)?;
    Ok(not_completed(&all, &hashes, out))
}

/// The cases, one line each: index, folder and overrides.
pub fn list(spec: &SweepSpec) -> String {
    cases(spec)
        .iter()
        .enumerate()
        .map(|(n, c)| format!("{n} {} {}\n", c.name, c.overrides.join(" ")))
        .collect()
}

/// `s` as one word for the shell: in single quotes, each `'` as `'\''`; nothing in it is
/// expanded (`$(…)`, `$x`, backquotes, spaces).
pub fn shell_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// A Slurm job-array script that runs each case of the sweep as one task (then `--combine`).
/// Every path in it is shell-quoted; a task's output goes to `slurm-<job>_<task>.out` in the
/// sweep folder by the script's own redirection (an `#SBATCH --output` line is not a shell
/// word, and could not quote a path).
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
    let q = shell_quote;
    let log = q(&format!("{out}/slurm-"));
    format!(
        "#!/bin/bash
# {n} cases of a sweep, one per task of a job array.
# Submit:  sbatch {script}
# Then:    {exe_q} sweep {sweep_q} --out {out_q} --combine   (writes sweep.csv)
#SBATCH --job-name=shellcrack-sweep
#SBATCH --array=0-{last}
#SBATCH --cpus-per-task=2
#SBATCH --output=/dev/null
export RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-1}}\"
exec {exe_q} sweep {sweep_q} --out {out_q} --case \"${{SLURM_ARRAY_TASK_ID}}\" \\
    > {log}\"${{SLURM_ARRAY_JOB_ID:-0}}_${{SLURM_ARRAY_TASK_ID}}\".out 2>&1
",
        script = q(&format!("{out}/sweep.slurm")),
        exe_q = q(&exe),
        sweep_q = q(&sweep),
        out_q = q(&out),
        last = n - 1
    )
}

/// Writes `sweep.csv`: one row per case with its parameters and the summary's main figures.
fn write_table(spec: &SweepSpec, all: &[Case], hashes: &[String], out: &Path) -> Result<()> {
    let path = out.join("sweep.csv");
    let keys = ["speed_over_c_R", "speed_m_s", "G_ID", "G_I0", "ratio"];
    let mut header: Vec<String> = vec!["case".into()];
    header.extend(spec.parameters.iter().map(|(p, _)| p.clone()));
    header.extend(
        "status,elements,beams,steps,wall_time_s,energy_balance_error,speed_over_c_R,speed_m_s,G_ID_J_m2,G_I0_J_m2,ratio"
            .split(',')
            .map(String::from),
    );
    let rows = all.iter().zip(hashes).map(|(c, h)| {
        let s = summary_of(&out.join(&c.name), h).unwrap_or(serde_json::Value::Null);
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

    #[test]
    fn a_quoted_word_expands_nothing() {
        assert_eq!(shell_quote("a b"), "'a b'");
        assert_eq!(shell_quote("it's $(rm -rf ~)"), "'it'\\''s $(rm -rf ~)'");
        assert_eq!(stable_hash(""), "cbf29ce484222325");
        assert_ne!(stable_hash("crack.speed=0.1"), stable_hash("crack.speed=0.2"));
    }
}
