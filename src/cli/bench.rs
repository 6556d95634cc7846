//! `shellcrack bench`: the step's throughput, its profile by stage (`--profile`), and the
//! static solvers side by side (`--static`).

use super::args::SolverArg;
use super::failure::{Failure, bad, warn};
use shellcrack::scene::load_scene;
use std::path::PathBuf;

pub fn statics(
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
        shellcrack::studies::bench::statics::DEFAULT_SCENES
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
        rows.extend(shellcrack::studies::bench::statics::bench_scene(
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
        print!("{}", shellcrack::studies::bench::statics::format_static(&rows));
    }
    Ok(())
}

pub fn throughput(elements: usize, steps: u64, json: bool) -> Result<(), Failure> {
    if elements == 0 || steps == 0 {
        return bad("--elements and --steps must be at least 1");
    }
    shellcrack::memory::check_elements(elements as f64)
        .map_err(|e| Failure::Input(format!("--elements {elements}: {e}")))?;
    let results = shellcrack::studies::bench::throughput::run_bench(elements, steps);
    if json {
        println!("{}", serde_json::to_string_pretty(&results).expect("serialises"));
    } else {
        print!("{}", shellcrack::studies::bench::throughput::format_bench(&results));
    }
    Ok(())
}

pub fn profile(json: bool, scenes: Vec<PathBuf>, set: Vec<String>, steps: u64) -> Result<(), Failure> {
    let [scene] = scenes.as_slice() else {
        return bad("bench --profile takes one --scene SCENE");
    };
    if steps == 0 {
        return bad("--steps must be at least 1");
    }
    let loaded = load_scene(scene, &set)?;
    warn(&loaded);
    let built = shellcrack::scene::build_scene(&loaded)?;
    let profiles = shellcrack::studies::bench::throughput::run_profile(&built.world, steps);
    let machine = shellcrack::studies::bench::throughput::machine_figures();
    if json {
        let v = serde_json::json!({ "profiles": profiles, "machine": machine });
        println!("{}", serde_json::to_string_pretty(&v).expect("serialises"));
    } else {
        print!(
            "{}",
            shellcrack::studies::bench::throughput::format_profile(&profiles, built.record_every)
        );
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
