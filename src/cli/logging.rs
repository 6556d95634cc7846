//! The logs of a headless command: stderr filtered by `RUST_LOG`, and the run log, kept in
//! memory until the run's folder exists and then written to its `run.log`.

use super::failure::{Failure, unwritable};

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
pub fn open_run_log(path: &std::path::Path, append: bool) -> Result<(), Failure> {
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
pub fn init_logs() {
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
