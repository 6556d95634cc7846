//! `shellcrack sweep`: a scene over a grid of parameters, or one case of it, its list, its
//! Slurm script or its combined table.

use super::failure::{Failure, bad, unwritable};
use super::process::catch_interrupts;
use std::path::PathBuf;

pub fn sweep(
    sweep: PathBuf,
    out: PathBuf,
    case: Option<usize>,
    list: bool,
    slurm: bool,
    combine: bool,
) -> Result<(), Failure> {
    let spec = shellcrack::studies::sweep::read_sweep(&sweep)?;
    let n = shellcrack::studies::sweep::cases(&spec).len();
    if [case.is_some(), list, slurm, combine].iter().filter(|&&b| b).count() > 1 {
        return bad("--case, --list, --slurm and --combine go one at a time");
    }
    if list {
        print!("{}", shellcrack::studies::sweep::list(&spec));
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
        let failed = shellcrack::studies::sweep::combine(&spec, &sweep, &out)?;
        println!(
            "{}: {n} cases gathered in {}",
            sweep.display(),
            out.join("sweep.csv").display()
        );
        return did_not_complete(failed);
    }
    if slurm {
        shellcrack::studies::sweep::validate_cases(&spec, &sweep)?;
        std::fs::create_dir_all(&out).map_err(unwritable(&out))?;
        let path = out.join("sweep.slurm");
        std::fs::write(&path, shellcrack::studies::sweep::slurm_script(&spec, &sweep, &out))
            .map_err(unwritable(&path))?;
        println!(
            "{}: {n} tasks; submit with `sbatch {}`",
            sweep.display(),
            path.display()
        );
        return Ok(());
    }
    let t = std::time::Instant::now();
    catch_interrupts();
    let r = shellcrack::studies::sweep::run_sweep(&spec, &sweep, &out, case, &|line| eprintln!("{line}"))?;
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
    if shellcrack::interrupt::requested() {
        return Err(Failure::Interrupted(format!(
            "interrupted: the running cases wrote checkpoints, and the same command goes on from them ({} case(s) not completed)",
            r.failed.len()
        )));
    }
    did_not_complete(r.failed)
}
