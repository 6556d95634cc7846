//! Contract: a host's own source of interrupts (`interrupt::also_ask`, as the Python module
//! adds Python's SIGINT handling) is asked at every check: one answer `true` is one request
//! (stop at the next safe point), two make it urgent; `clear` lets the next work run. A test
//! binary of its own: the requests are process-wide.

use shellcrack::interrupt;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Signals the source has seen and not yet reported.
static PENDING: AtomicUsize = AtomicUsize::new(0);

fn source() -> bool {
    PENDING
        .fetch_update(Ordering::SeqCst, Ordering::SeqCst, |n| n.checked_sub(1))
        .is_ok()
}

#[test]
fn a_hosts_interrupts_are_requests_until_cleared() {
    interrupt::also_ask(source);
    assert!(!interrupt::requested() && !interrupt::urgent());
    PENDING.store(1, Ordering::SeqCst);
    assert!(interrupt::requested(), "one signal of the host is a request");
    assert!(!interrupt::urgent(), "one request is not urgent");
    PENDING.store(1, Ordering::SeqCst);
    assert!(interrupt::urgent(), "a second signal makes it urgent");
    interrupt::clear();
    assert!(!interrupt::requested(), "cleared, the next work runs");

    // A stepped scene stops at its next safe point, and runs again once cleared.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let loaded = shellcrack::scene::load_scene(&root.join("scenes/bar_bending.ron"), &[]).unwrap();
    let built = shellcrack::scene::build_scene(&loaded).unwrap();
    let mut r = shellcrack::runner::Runner::new(built.world, built.record_every, Some(built.program));
    PENDING.store(1, Ordering::SeqCst);
    r.advance(50);
    assert_eq!(r.world.step, 0, "stopped before its first piece");
    interrupt::clear();
    r.advance(50);
    assert_eq!(r.world.step, 50);
}
