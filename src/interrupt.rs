//! A process-wide request to stop, as SIGINT and SIGTERM make it (the command line's handler
//! calls [`request`]): once, long work stops at its next safe point — a batch run at the end
//! of its chunk, a quasi-static growth at its next increment — and writes what it has; twice,
//! a static solve stops at its next Newton step too, so that the results and a checkpoint are
//! still written however long one solve takes. A host that sees interrupts of its own (the
//! Python module: Python's SIGINT handling) adds itself as a source of requests
//! ([`also_ask`]) and clears them when its user goes on ([`clear`]).

use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Requests made so far.
static REQUESTS: AtomicUsize = AtomicUsize::new(0);

/// Another source of requests than [`request`]: asked at every check whether a new one came.
static SOURCE: OnceLock<fn() -> bool> = OnceLock::new();

/// Makes `source` a source of stop requests: every check asks it, and each `true` it answers
/// is one more request. Set once per process (a later call is ignored); the command line sets
/// none.
pub fn also_ask(source: fn() -> bool) {
    let _ = SOURCE.set(source);
}

/// Forgets the requests made so far, so that the next work runs: for a host whose user goes
/// on after an interrupt (a Python session after its KeyboardInterrupt). The command line
/// never calls it: there a request ends the process's work.
pub fn clear() {
    REQUESTS.store(0, Ordering::SeqCst);
}

/// Asks the other source, when there is one, and counts its answer.
fn poll() {
    if SOURCE.get().is_some_and(|ask| ask()) {
        request();
    }
}

/// Asks the work of this process to stop; returns how many requests there are now (1 the
/// first time).
pub fn request() -> usize {
    REQUESTS.fetch_add(1, Ordering::SeqCst) + 1
}

/// Whether a stop was requested: stop at the next safe point.
pub fn requested() -> bool {
    poll();
    REQUESTS.load(Ordering::SeqCst) > 0
}

/// Whether a stop was requested twice: stop now, inside a static solve too.
pub fn urgent() -> bool {
    poll();
    REQUESTS.load(Ordering::SeqCst) > 1
}
