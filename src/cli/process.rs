//! The process-wide set-up of a command that runs scenes: the solver's thread pool and the
//! handler of SIGINT and SIGTERM.

use super::failure::{Failure, bad, max_threads};

/// Ctrl-C or SIGTERM: a headless run stops at its next safe point (the end of its chunk, the
/// next increment of a quasi-static growth) and writes a checkpoint and what it has; a second
/// one stops a static solve at its next Newton step as well; a third exits at once.
pub fn catch_interrupts() {
    let _ = ctrlc::set_handler(|| match shellcrack::interrupt::request() {
        1 => eprintln!("\nstopping at the next safe point to write the results and a checkpoint (again: stop sooner)"),
        2 => eprintln!("\nstopping now, inside a static solve too (again: quit without writing)"),
        _ => std::process::exit(130),
    });
}

/// The solver's thread pool: `threads` threads, or as `RAYON_NUM_THREADS` says (at most four
/// per core: more only costs, and a hundred thousand cannot start), or one per core.
pub fn start_threads(threads: Option<usize>) -> Result<(), Failure> {
    let from_env = std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
        .filter(|&n| n > max_threads());
    let threads = threads.or_else(|| {
        from_env.map(|n| {
            eprintln!(
                "warning: RAYON_NUM_THREADS={n}: more than four threads per core of this machine; using {}",
                max_threads()
            );
            max_threads()
        })
    });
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
