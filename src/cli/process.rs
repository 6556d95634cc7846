//! The process-wide set-up of a command that runs scenes: the solver's thread pool and the
//! handler of SIGINT and SIGTERM.

use super::failure::{Failure, bad, max_threads};

/// Ctrl-C or SIGTERM: a headless run stops at the end of its tick and writes a checkpoint and
/// what it has; a second one exits at once.
pub fn catch_interrupts() {
    let _ = ctrlc::set_handler(|| {
        if shellcrack::runner::interrupt() {
            std::process::exit(130);
        }
    });
}

/// The solver's thread pool: `threads` threads, or one per core.
pub fn start_threads(threads: Option<usize>) -> Result<(), Failure> {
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
