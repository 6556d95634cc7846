//! Contract: a host's own source of interrupts (`interrupt::also_ask`, as the Python module
//! adds Python's SIGINT handling) is asked at every check: one answer `true` is one request
//! (stop at the next safe point), two make it urgent; `clear` lets the next work run. A test
//! binary of its own: the requests are process-wide.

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
    let text = r#"(version: 1,
        material: Beam(young: 18.8e9, poisson: 0.3, radius_ratio: 0.6, density: 2150.0),
        geometry: Packing(domain: Plate(size: (15e-3, 20e-3), thickness: 1e-3), element: ThroughThickness(2.0), seed: 3),
        groups: [(region: All, motion: Planar(Z)),
                 (region: Slab(axis: Y, min: -1.0, max: 0.5e-3), motion: Fixed), (region: Slab(axis: Y, min: 19.5e-3, max: 1.0), motion: Fixed)],
        crack: Some((path: Plane(start: (0.0, 10e-3, 0.0), normal: (0.0, 1.0, 0.0), direction: (1.0, 0.0, 0.0)),
                     speed: Fraction(0.3), initial_length: 4e-3, static_increments: 0, static_tolerance: 1e-9)),
        stages: [Stretch(axis: Y, strain: 1e-3), Equilibrium(tolerance: 1e-9), Crack(Steps(1))],
        record: (every: 10))"#;
    let mut built =
        shellcrack::scene::build_scene(&shellcrack::scene::parse_scene(text, &root.join("t.ron"), &[]).unwrap())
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
