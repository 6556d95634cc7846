//! A series cut off inside a static squeeze before its crack, or inside its quasi-static
//! growth after it, goes on from the last step or equilibrium kept, to the points of a series
//! never stopped.

use super::*;
use crate::runner::recorders::checkpoint::{self, Checkpointer};
use crate::runner::{Recorder, Runner, When};
use crate::studies::report::fracture::plans::SPHERE_080;

/// The Rt = 0.08 crack sphere made small (5 mm, 1.5 elements through, a beam material that
/// needs no calibration), squeezed in three static steps, its crack run 1 mm at 0.3 c_R.
fn small_sphere() -> SeriesPlan<'static> {
    SeriesPlan {
        key: "small_sphere".into(),
        label: "small sphere".into(),
        scene: SPHERE_080,
        file: "scenes/sphere_rt080_crack.ron",
        overrides: [
            "material=Beam(young: 4.5e9, poisson: 0.35, radius_ratio: 0.6, density: 2150.0)",
            "geometry.domain.outer_radius=5e-3",
            "geometry.element=ThroughThickness(1.5)",
            "platens.0.point=(0.0, 0.0, 5e-3)",
            "platens.1.point=(0.0, 0.0, -5e-3)",
            "stages.0=StaticSqueeze(advance: 2e-5, increments: 3)",
        ]
        .map(String::from)
        .to_vec(),
        speeds: vec![0.3],
        run: CrackRun::Extension(1e-3),
        reference: Reference::None,
    }
}

/// Writes the preload's checkpoint, as the runner does, once the squeeze's first step is
/// done (and only then).
struct AtFirstStep(Checkpointer);

impl Recorder for AtFirstStep {
    fn at_stage_ends(&self) -> bool {
        true
    }
    fn see(&mut self, r: &Runner, when: When) {
        if self.0.written.is_none() && r.program.position() == (0, 1) {
            self.0.see(r, when);
        }
    }
}

#[test]
fn a_series_cut_off_in_its_squeeze_goes_on_from_the_squeezes_last_step() {
    let plan = small_sphere();
    let whole = speed_series(&plan, None, &|_| {}).unwrap();
    // The run cut off: its preload checkpoint after the first of the squeeze's three steps.
    let dir = std::env::temp_dir().join(format!("shellcrack-series-squeeze-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let keep = Keep::of(&dir, &plan.key, true);
    let id = preload_identity(&plan);
    let target = keep.preload_checkpointing(&id).unwrap();
    let loaded = parse_scene(plan.scene, Path::new(plan.file), &plan.overrides).unwrap();
    let built = build_scene(&loaded).unwrap();
    let k = built.program.crack_stage().unwrap();
    let program = Program::new(built.program.actions[..k].to_vec(), built.program.damping);
    let mut sim = Runner::new(built.world, built.record_every, Some(program));
    let mut rec = AtFirstStep(Checkpointer::new(target, CheckpointEvery::Minutes(0.0), 0));
    sim.advance_recording(u64::MAX, &mut [&mut rec as &mut dyn Recorder]);
    assert!(rec.0.written.is_some() && rec.0.error.is_none());
    let (_, state) = checkpoint::read(&keep.dir.join("preload").join(checkpoint::CHECKPOINT_FILE)).unwrap();
    assert_eq!(state.program.position(), (0, 1));
    // Resumed: the squeeze goes on from its second step, and the series ends as the whole.
    let said = std::sync::Mutex::new(Vec::new());
    let resumed = speed_series(&plan, Some(&keep), &|l| said.lock().unwrap().push(l.to_string())).unwrap();
    let said = said.into_inner().unwrap().join("\n");
    assert!(
        said.contains("the stages before the crack on from their last checkpoint (stage 1, 1 squeeze steps done)"),
        "{said}"
    );
    // As text: `{:?}` writes every f64 to its bits, NaN (the curves' first row) too.
    let without_walls = |s: &SpeedSeries| {
        let mut p = s.points.clone();
        p.iter_mut().for_each(|p| p.wall_time_s = 0.0);
        format!("{p:?}\n{:?}\n{:?}\n{:?}", s.start_force, s.start_work(), s.curves)
    };
    assert!(
        without_walls(&resumed) == without_walls(&whole),
        "the resumed series differs"
    );
    assert!(keep.dir.join("preload/done.bin").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_series_cut_off_in_its_growth_goes_on_from_the_last_equilibrium_kept() {
    let plan = small_sphere();
    let dir = std::env::temp_dir().join(format!("shellcrack-series-growth-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let keep = Keep::of(&dir, &plan.key, true);
    let whole = speed_series(&plan, Some(&keep), &|_| {}).unwrap();
    let id = growth_identity(&plan);
    let all = keep.growth(&id).expect("the growth kept as it went");
    let lengths: Vec<f64> = all.points.iter().map(|p| p.length).collect();
    assert!(lengths.len() >= 3, "{lengths:?}");
    // The run cut off after the growth's second equilibrium: that part made again from the
    // crack's start, as the series would have kept it.
    let (_, run) = checkpoint::read(&keep.speed_dir(0.3).join("done.bin")).unwrap();
    let start = run.program.crack_start.expect("the crack's start");
    let built = build_scene(&parse_scene(plan.scene, Path::new(plan.file), &plan.overrides).unwrap()).unwrap();
    let fracture = built.fracture.expect("a crack scene");
    let settings = fracture.analysis_settings(fracture.static_increments.max(1));
    let part = crate::fracture::grow(
        crate::fracture::GrowthState::start(&start),
        &lengths[..2],
        settings.tolerance,
        &settings.loading,
        &mut |_| {},
    )
    .unwrap();
    keep.keep_growth(&id, &part).unwrap();
    // Resumed: the growth goes on from its third equilibrium, to the series never stopped.
    let said = std::sync::Mutex::new(Vec::new());
    let resumed = speed_series(&plan, Some(&keep), &|l| said.lock().unwrap().push(l.to_string())).unwrap();
    let said = said.into_inner().unwrap().join("\n");
    let n = lengths.len();
    assert!(said.contains(&format!("quasi-static growth 3/{n}")), "{said}");
    assert!(!said.contains(&format!("quasi-static growth 2/{n}")), "{said}");
    let without_walls = |s: &SpeedSeries| {
        let mut p = s.points.clone();
        p.iter_mut().for_each(|p| p.wall_time_s = 0.0);
        format!("{p:?}\n{:?}", s.curves)
    };
    assert!(
        without_walls(&resumed) == without_walls(&whole),
        "the resumed series differs"
    );
    // Another plan's growth, or one through other lengths, is not taken up.
    let mut other = part.clone();
    other.points[0].length += 1e-6;
    keep.keep_growth(&id, &other).unwrap();
    let said = std::sync::Mutex::new(Vec::new());
    speed_series(&plan, Some(&keep), &|l| said.lock().unwrap().push(l.to_string())).unwrap();
    assert!(
        said.into_inner()
            .unwrap()
            .join("\n")
            .contains(&format!("quasi-static growth 1/{n}"))
    );
    let _ = std::fs::remove_dir_all(&dir);
}
