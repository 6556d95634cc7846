//! Contract (issue 14): a checkpoint holds the whole state of a run; a run resumed from one
//! ends bit-identical to one never stopped — its rows, its final state and its fracture result
//! — whether the checkpoint was taken in a dynamic stage before the crack or inside the crack
//! stage; a run that ends removes its checkpoint; a damaged file is refused with the reason.

use shellcrack::runner::recorders::checkpoint::{self, CHECKPOINT_FILE};
use shellcrack::runner::{Checkpointing, HeadlessOptions, RunOutcome, run_headless, run_headless_from};
use shellcrack::scene::{build_scene, parse_scene};
use std::path::{Path, PathBuf};

mod common;

/// A small stretched plate with an edge crack: a stretch, an equilibrium, a free run of 60
/// steps, then the crack at 0.3 c_R for 10 µs; a checkpoint every 25 steps.
const PLATE: &str = r#"(version: 1,
    material: Beam(young: 18.8e9, poisson: 0.3, radius_ratio: 0.6, density: 2150.0),
    geometry: Packing(domain: Plate(size: (15e-3, 20e-3), thickness: 1e-3), element: ThroughThickness(2.0), seed: 3),
    groups: [(region: Slab(axis: Y, min: -1.0, max: 0.5e-3), motion: Fixed), (region: Slab(axis: Y, min: 19.5e-3, max: 1.0), motion: Fixed)],
    crack: Some((path: Plane(start: (0.0, 10e-3, 0.0), normal: (0.0, 1.0, 0.0), direction: (1.0, 0.0, 0.0)),
                 speed: Fraction(0.3), initial_length: 4e-3, static_increments: 2)),
    stages: [Stretch(axis: Y, strain: 1e-3), Equilibrium(), Run(Steps(60)), Crack(Duration(10e-6))],
    record: (every: 10, checkpoint: Steps(25)))"#;

fn plate() -> shellcrack::scene::Built {
    build_scene(&parse_scene(PLATE, Path::new("plate.ron"), &[]).unwrap()).unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("shellcrack-checkpoint-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn options(dir: &Path, stop_at_step: Option<u64>) -> HeadlessOptions {
    HeadlessOptions {
        checkpoint: Some(Checkpointing {
            dir: dir.to_path_buf(),
            scene_file: "plate.ron".into(),
            scene: PLATE.into(),
        }),
        stop_at_step,
        ..Default::default()
    }
}

/// Everything a run produced that must not depend on whether it stopped on the way, as text
/// (`{:?}` writes each f64 so that it reads back to the same bits).
fn outcome_text(o: &RunOutcome) -> String {
    let mut f = o.fracture.clone().expect("a crack result");
    f.static_wall_time_s = 0.0;
    let w = &o.sim.world;
    format!(
        "{:?}\n{:?}\n{:?}\n{:?}\n{:?}\n{:?}\n{:?}\n{:?}\n{:?}",
        o.summary.energy_balance_error,
        o.sim.rows,
        w.elements.position,
        w.elements.velocity,
        w.elements.orientation,
        w.beams.factor,
        w.ledger,
        f,
        o.sim
            .program
            .log
            .iter()
            .map(|l| l.split(", residual").next().unwrap_or(l))
            .collect::<Vec<_>>()
    )
}

#[test]
fn a_resumed_run_ends_bit_identical_to_one_never_stopped() {
    let whole = run_headless(plate(), &HeadlessOptions::default());
    assert_eq!(whole.summary.status, "completed");
    let crack_stage = whole.sim.program.crack_stage().unwrap();
    let crack_start = whole.sim.program.crack_start.as_ref().unwrap().step;
    let end = whole.sim.world.step;
    assert!(crack_start >= 60 && end > crack_start + 100, "{crack_start} {end}");
    let expected = outcome_text(&whole);
    // Stopped in the free run before the crack, and in the middle of the crack stage.
    for (name, stop) in [("before_crack", 40), ("mid_crack", crack_start + 57)] {
        let dir = tmp(name);
        let first = run_headless(plate(), &options(&dir, Some(stop)));
        assert_eq!(first.summary.status, "interrupted", "{name}");
        assert_eq!(first.sim.world.step, stop);
        let (header, state) = checkpoint::read(&dir.join(CHECKPOINT_FILE)).unwrap();
        assert_eq!((header.step, header.scene.as_str()), (stop, PLATE));
        if name == "mid_crack" {
            assert_eq!(state.program.current, crack_stage);
            let c = state.world.crack.as_ref().unwrap();
            assert!(c.running && c.length > c.initial_length, "the front is on its way");
            assert!(state.program.crack_start.is_some());
        }
        let resumed = run_headless_from(plate(), Some(state), &options(&dir, None));
        assert_eq!(resumed.summary.status, "completed", "{name}");
        assert!(
            outcome_text(&resumed) == expected,
            "{name}: the resumed run differs from the whole one"
        );
        assert!(
            !dir.join(CHECKPOINT_FILE).exists(),
            "a run that ended keeps no checkpoint"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn checkpoints_are_written_as_the_scene_says_and_a_damaged_one_is_refused() {
    let dir = tmp("every");
    // Stopped at step 60: the last scheduled checkpoint was at 50 (every 25 steps), and the
    // stop writes one at 60.
    let o = run_headless(plate(), &options(&dir, Some(60)));
    assert_eq!(o.summary.status, "interrupted");
    assert!(
        o.summary.message.as_deref().unwrap().contains("--resume"),
        "{:?}",
        o.summary.message
    );
    let path = dir.join(CHECKPOINT_FILE);
    let (header, state) = checkpoint::read(&path).unwrap();
    assert_eq!(header.step, 60);
    assert_eq!(state.world.step, 60);
    assert_eq!(state.rows.last().unwrap().step, 60);
    assert!(!dir.join(format!("{CHECKPOINT_FILE}.tmp")).exists());
    // Cut short, or not a checkpoint at all.
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    let e = checkpoint::read(&path).unwrap_err().to_string();
    assert!(e.contains("cut short or damaged"), "{e}");
    std::fs::write(&path, "energies").unwrap();
    let e = checkpoint::read(&path).unwrap_err().to_string();
    assert!(e.contains("not a shellcrack checkpoint"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_resumed_run_goes_on_with_its_vtk_series() {
    let with_vtk =
        || build_scene(&parse_scene(PLATE, Path::new("plate.ron"), &["record.vtk_every=40".into()]).unwrap()).unwrap();
    let (whole, stopped) = (tmp("vtk_whole"), tmp("vtk_stopped"));
    let vtk = |dir: &Path, stop| HeadlessOptions {
        vtk_dir: Some(dir.to_path_buf()),
        ..options(dir, stop)
    };
    let o = run_headless(with_vtk(), &vtk(&whole, None));
    assert_eq!(o.summary.status, "completed");
    let o = run_headless(with_vtk(), &vtk(&stopped, Some(100)));
    assert_eq!(o.summary.status, "interrupted");
    // What the stopped run wrote after its checkpoint would be written again.
    let (_, state) = checkpoint::read(&stopped.join(CHECKPOINT_FILE)).unwrap();
    let o = run_headless_from(with_vtk(), Some(state), &vtk(&stopped, None));
    assert_eq!(o.summary.status, "completed");
    let pvd = |d: &Path| std::fs::read_to_string(d.join("states.pvd")).unwrap();
    assert!(pvd(&whole).lines().count() > 6, "{}", pvd(&whole));
    assert_eq!(pvd(&whole), pvd(&stopped));
    let last = pvd(&whole)
        .lines()
        .rev()
        .nth(1)
        .unwrap()
        .split("file=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap()
        .to_string();
    assert_eq!(
        std::fs::read(whole.join(&last)).unwrap(),
        std::fs::read(stopped.join(&last)).unwrap(),
        "{last}"
    );
    let _ = std::fs::remove_dir_all(&whole);
    let _ = std::fs::remove_dir_all(&stopped);
}

/// The 5 mm sphere of the Rt = 0.08 recipe at 1.5 elements through, squeezed in three static
/// steps to 2e-5 m, then a short free run.
fn squeezed_sphere() -> shellcrack::scene::Built {
    common::small_sphere("[StaticSqueeze(advance: 2e-5, increments: 3), Run(Steps(20))]")
}

/// The checkpointer, and a copy of the checkpoint it wrote after the first step of the static
/// squeeze.
struct AfterFirstSqueezeStep(checkpoint::Checkpointer, PathBuf);

impl shellcrack::runner::Recorder for AfterFirstSqueezeStep {
    fn at_stage_ends(&self) -> bool {
        self.0.at_stage_ends()
    }
    fn see(&mut self, r: &shellcrack::runner::Runner, when: shellcrack::runner::When) {
        let before = self.0.written;
        self.0.see(r, when);
        if self.0.written != before && r.program.position().1 == 1 {
            std::fs::copy(self.0.target.dir.join(CHECKPOINT_FILE), &self.1).unwrap();
        }
    }
}

#[test]
fn a_static_squeeze_cut_off_between_its_steps_resumes_to_the_bits_of_one_never_stopped() {
    use shellcrack::runner::{Recorder, Runner};
    use shellcrack::scene::schema::CheckpointEvery;
    let whole = run_headless(squeezed_sphere(), &HeadlessOptions::default());
    assert_eq!(whole.summary.status, "completed", "{:?}", whole.summary.message);
    // A checkpoint is due at every chance: the runner shows the checkpointer the state
    // between two steps of the squeeze (one world step: 0), where it writes one.
    let dir = tmp("squeeze");
    let target = Checkpointing {
        dir: dir.clone(),
        scene_file: "sphere_squeeze.ron".into(),
        scene: "the 5 mm sphere".into(),
    };
    let first = dir.join("first.bin");
    let mut rec = AfterFirstSqueezeStep(
        checkpoint::Checkpointer::new(target, CheckpointEvery::Minutes(0.0), 0),
        first.clone(),
    );
    let b = squeezed_sphere();
    let mut sim = Runner::new(b.world, b.record_every, Some(b.program));
    sim.advance_recording(u64::MAX, &mut [&mut rec as &mut dyn Recorder]);
    assert!(first.is_file(), "no checkpoint between the squeeze's steps");
    let (header, state) = checkpoint::read(&first).unwrap();
    assert_eq!((header.step, state.program.position()), (0, (0, 1)));
    let resumed = run_headless_from(squeezed_sphere(), Some(state), &HeadlessOptions::default());
    assert_eq!(resumed.summary.status, "completed");
    let text = |o: &RunOutcome| {
        let w = &o.sim.world;
        let log: Vec<_> = o
            .sim
            .program
            .log
            .iter()
            .map(|l| l.split(", residual").next().unwrap())
            .collect();
        format!(
            "{:?}\n{:?}\n{:?}\n{:?}\n{log:?}",
            o.sim.rows, w.elements.position, w.elements.orientation, w.ledger
        )
    };
    assert!(
        text(&resumed) == text(&whole),
        "the resumed squeeze differs from the whole one"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
