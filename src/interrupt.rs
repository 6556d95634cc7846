//! A process-wide request to stop, as SIGINT and SIGTERM make it (the command line's handler
//! calls [`request`]): once, long work stops at its next safe point — a batch run at the end
//! of its chunk, a quasi-static growth at its next increment — and writes what it has; twice,
//! a static solve stops at its next Newton step too, so that the results and a checkpoint are
//! still written however long one solve takes.

use std::sync::atomic::{AtomicUsize, Ordering};

/// Requests made so far.
static REQUESTS: AtomicUsize = AtomicUsize::new(0);

/// Asks the work of this process to stop; returns how many requests there are now (1 the
/// first time).
pub fn request() -> usize {
    REQUESTS.fetch_add(1, Ordering::SeqCst) + 1
}

/// Whether a stop was requested: stop at the next safe point.
pub fn requested() -> bool {
    REQUESTS.load(Ordering::SeqCst) > 0
}

/// Whether a stop was requested twice: stop now, inside a static solve too.
pub fn urgent() -> bool {
    REQUESTS.load(Ordering::SeqCst) > 1
}
