//! Contract: a host's own source of interrupts (`interrupt::also_ask`, as the Python module
//! adds Python's SIGINT handling) is asked at every check: one answer `true` is one request
//! (stop at the next safe point), two make it urgent; `clear` lets the next work run. A test
//! binary of its own: the requests are process-wide.

mod common;

use shellcrack::interrupt;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Signals the source has seen and not yet reported.
static PENDING: AtomicUsize = AtomicUsize::new(0);

/// Checks the source answers `false` to before it reports the pending signals.
static QUIET: AtomicUsize = AtomicUsize::new(0);

fn source() -> bool {
    let take = |c: &AtomicUsize| {
        c.fetch_update(Ordering::SeqCst, Ordering::SeqCst, |n| n.checked_sub(1))
            .is_ok()
    };
    !take(&QUIET) && take(&PENDING)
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

    // A quasi-static growth whose last increment's solve is cut by a second request ends
    // interrupted, without that increment: never a growth taken as whole with a solve stopped
    // half way. The checks: the growth's before its increment, then the solve's before each
    // Newton step; the two signals come at the solve's first and second.
    let mut built = shellcrack::scene::build_scene(
        &shellcrack::scene::parse_scene(common::CRACKED_PLATE, &root.join("t.ron"), &[]).unwrap(),
    )
    .unwrap();
    built.program = shellcrack::dem::Program::new(built.program.actions[..2].to_vec(), None);
    built.steps = 0;
    let start = shellcrack::runner::run_headless(built, &Default::default()).sim.world;
    let grow = || shellcrack::fracture::quasi_static_growth(&start, &[5e-3], 1e-9, &Default::default(), &|_, _| {});
    let whole = grow().expect("no stop requested");
    assert!(whole[0].evaluations > 2, "{whole:?}");
    QUIET.store(1, Ordering::SeqCst);
    PENDING.store(2, Ordering::SeqCst);
    let cut = grow();
    assert_eq!(cut, Err(shellcrack::fracture::Interrupted { done: 0, of: 1 }));
    interrupt::clear();
}
