//! The series `report fracture` runs: the K-field plate at 2, 3 and 4 elements through and
//! the release-law study, the strip plate against its continuum answer, and the hollow
//! spheres at their resolutions (physics.md §8) — their scenes, overrides and speeds.

use super::series::{CrackRun, Reference, SeriesPlan};

/// The K-field plate scene (the shipped `scenes/plate_kfield.ron`).
pub(super) const KFIELD_SCENE: &str = include_str!("../../../../scenes/plate_kfield.ron");

pub(super) const KFIELD_FILE: &str = "scenes/plate_kfield.ron";

/// The strip plate crack scene (`scenes/plate_crack.ron`).
const STRIP_SCENE: &str = include_str!("../../../../scenes/plate_crack.ron");

const STRIP_FILE: &str = "scenes/plate_crack.ron";

/// The hollow sphere crack scenes.
pub(super) const SPHERE_080: &str = include_str!("../../../../scenes/sphere_rt080_crack.ron");

const SPHERE_043: &str = include_str!("../../../../scenes/sphere_rt043_crack.ron");

/// The crack extension every K-field run grows by [m]: 2Δ for the start, then the 2 mm window.
const KFIELD_EXTENSION: f64 = 3.5e-3;

/// Overrides that make the K-field plate `w` × `w` [m] with its 1 mm frame and the tip at its
/// centre, and the window from 1.5 to 3.5 mm ahead of it.
fn kfield_size(w: f64) -> Vec<String> {
    let h = 0.5 * w;
    vec![
        format!("geometry.domain=Plate(size: ({w}, {w}), thickness: 1e-3)"),
        format!(
            "groups.1.region=Not(Box(min: (1e-3, 1e-3, -1.0), max: ({}, {}, 1.0)))",
            w - 1e-3,
            w - 1e-3
        ),
        format!("crack.path=Plane(start: (0.0, {h}, 0.0), normal: (0.0, 1.0, 0.0), direction: (1.0, 0.0, 0.0))"),
        format!("crack.initial_length={h}"),
        format!("crack.window=Some(({}, {}))", h + 1.5e-3, h + 3.5e-3),
    ]
}

/// A K-field series: `through` elements through the thickness, `extra` overrides.
pub(super) fn kfield(
    key: String,
    label: String,
    through: u32,
    speeds: Vec<f64>,
    extra: Vec<String>,
) -> SeriesPlan<'static> {
    let mut overrides = vec![format!("geometry.element=ThroughThickness({through}.0)")];
    overrides.extend(extra);
    SeriesPlan {
        key,
        label,
        scene: KFIELD_SCENE,
        file: KFIELD_FILE,
        overrides,
        speeds,
        run: CrackRun::Extension(KFIELD_EXTENSION),
        reference: Reference::Freund,
    }
}

/// The K-field series: 0.2–0.8 c_R on the scene's 40 mm plate, and 0.1 c_R on a 76 mm one
/// (its reflection returns at 3.7 mm of crack growth; on 40 mm at 1.9 mm), at 2, 3 and 4
/// through. Quick: 2 through at 0.3 and 0.6 c_R.
pub(super) fn kfield_plans(quick: bool) -> Vec<SeriesPlan<'static>> {
    if quick {
        return vec![kfield(
            "kfield_2_through".into(),
            "K-field, 2 through".into(),
            2,
            vec![0.3, 0.6],
            vec!["crack.static_increments=4".into()],
        )];
    }
    let mut plans = Vec::new();
    for n in [2, 3, 4] {
        plans.push(kfield(
            format!("kfield_{n}_through"),
            format!("K-field, {n} through"),
            n,
            vec![0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8],
            Vec::new(),
        ));
        plans.push(kfield(
            format!("kfield_{n}_through_slow"),
            format!("K-field, {n} through, 76 mm plate"),
            n,
            vec![0.1],
            kfield_size(76e-3),
        ));
    }
    plans
}

/// The release-law study on the K-field plate at 2 and 3 through: p = 1 and 3 besides the
/// scenes' 2 (Δ = 0.75 mm), Δ = 1.5 diameters (0.5 mm at 3 through) with p = 2, and the frame
/// held at the initial field during the growth; and that held frame on a 60 and an 80 mm
/// plate at 2 through.
pub(super) fn release_plans(quick: bool) -> Vec<SeriesPlan<'static>> {
    if quick {
        return Vec::new();
    }
    let speeds = vec![0.2, 0.3, 0.5, 0.7];
    let mut plans = Vec::new();
    for n in [2, 3] {
        for p in [1, 3] {
            plans.push(kfield(
                format!("kfield_{n}_through_p{p}"),
                format!("K-field, {n} through, p = {p}"),
                n,
                speeds.clone(),
                vec![format!("crack.exponent={p}.0")],
            ));
        }
        plans.push(kfield(
            format!("kfield_{n}_through_held_frame"),
            format!("K-field, {n} through, frame held at the initial field"),
            n,
            speeds.clone(),
            vec!["stages.0=KField(k: 3e5, follow_tip: false)".into()],
        ));
    }
    plans.push(kfield(
        "kfield_3_through_delta_1.5d".into(),
        "K-field, 3 through, Δ = 1.5 diameters (0.5 mm)".into(),
        3,
        speeds.clone(),
        vec!["crack.release_length=0.5e-3".into()],
    ));
    for w in [60, 80] {
        let mut extra = kfield_size(w as f64 * 1e-3);
        extra.push("stages.0=KField(k: 3e5, follow_tip: false)".into());
        plans.push(kfield(
            format!("kfield_2_through_held_frame_{w}mm"),
            format!("K-field, 2 through, frame held, {w} mm plate"),
            2,
            speeds.clone(),
            extra,
        ));
    }
    plans
}

/// The strip plate's continuum ratio (physics.md §8: plane-stress finite elements, E = 4.5 GPa,
/// ν = 0.25, c_R = 834 m/s, this project's release law, D, G_I0 and window), by release.
const STRIP_P1_D050: [(f64, f64); 7] = [
    (0.1, 0.948),
    (0.2, 0.891),
    (0.3, 0.835),
    (0.4, 0.776),
    (0.5, 0.709),
    (0.6, 0.624),
    (0.8, 0.373),
];

const STRIP_P1_D075: [(f64, f64); 7] = [
    (0.1, 0.953),
    (0.2, 0.913),
    (0.3, 0.855),
    (0.4, 0.794),
    (0.5, 0.727),
    (0.6, 0.644),
    (0.8, 0.399),
];

const STRIP_P1_D100: [(f64, f64); 7] = [
    (0.1, 0.955),
    (0.2, 0.927),
    (0.3, 0.871),
    (0.4, 0.809),
    (0.5, 0.741),
    (0.6, 0.658),
    (0.8, 0.416),
];

const STRIP_P2_D075: [(f64, f64); 7] = [
    (0.1, 0.963),
    (0.2, 0.924),
    (0.3, 0.864),
    (0.4, 0.805),
    (0.5, 0.740),
    (0.6, 0.662),
    (0.8, 0.438),
];

/// The strip plate at 2 and 3 through against its continuum table: p = 2 at Δ = 0.75 mm (the
/// scene's), and p = 1 at Δ = 0.5, 0.75 and 1 mm at 2 through.
pub(super) fn strip_plans(quick: bool) -> Vec<SeriesPlan<'static>> {
    if quick {
        return Vec::new();
    }
    let speeds = vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8];
    let strip = |key: &str, label: &str, extra: &[&str], table: &'static [(f64, f64)]| SeriesPlan {
        key: key.into(),
        label: label.into(),
        scene: STRIP_SCENE,
        file: STRIP_FILE,
        overrides: extra.iter().map(|s| s.to_string()).collect(),
        speeds: speeds.clone(),
        run: CrackRun::AsScene,
        reference: Reference::Table(table),
    };
    vec![
        strip(
            "strip_2_through",
            "strip, 2 through, p = 2, Δ = 0.75 mm",
            &[],
            &STRIP_P2_D075,
        ),
        strip(
            "strip_3_through",
            "strip, 3 through, p = 2, Δ = 0.75 mm",
            &["geometry.element=ThroughThickness(3.0)"],
            &STRIP_P2_D075,
        ),
        strip(
            "strip_2_through_p1_0.5mm",
            "strip, 2 through, p = 1, Δ = 0.5 mm",
            &["crack.exponent=1.0", "crack.release_length=0.5e-3"],
            &STRIP_P1_D050,
        ),
        strip(
            "strip_2_through_p1_0.75mm",
            "strip, 2 through, p = 1, Δ = 0.75 mm",
            &["crack.exponent=1.0"],
            &STRIP_P1_D075,
        ),
        strip(
            "strip_2_through_p1_1mm",
            "strip, 2 through, p = 1, Δ = 1 mm",
            &["crack.exponent=1.0", "crack.release_length=1e-3"],
            &STRIP_P1_D100,
        ),
    ]
}

/// The suffix of the sphere series whose released faces pass through each other.
pub(super) const WITHOUT_CONTACT: &str = "_without_contact";

/// The sphere series: Rt = 0.08 at 2, 3 and 4 through, Rt = 0.043 at 2 and 3 through, with
/// the face contact; both at 2 through without it. Each crack runs along the whole meridian,
/// both fronts to the bottom pole, as the tests' cracks split the sphere (issue 28).
pub(super) fn sphere_plans(quick: bool) -> Vec<SeriesPlan<'static>> {
    if quick {
        return Vec::new();
    }
    // The tests' speeds (0.08–0.14 c_R) and their brackets, then the fast ones.
    let speeds = vec![0.05, 0.08, 0.10, 0.12, 0.14, 0.17, 0.20, 0.3, 0.5, 0.7];
    let sphere = |key: &str, label: &str, scene: &'static str, file: &'static str, through: u32| SeriesPlan {
        key: key.into(),
        label: label.into(),
        scene,
        file,
        overrides: vec![format!("geometry.element=ThroughThickness({through}.0)")],
        speeds: speeds.clone(),
        run: CrackRun::PathEnd,
        reference: Reference::None,
    };
    let without_contact = |mut p: SeriesPlan<'static>| {
        p.key += WITHOUT_CONTACT;
        p.label += ", without face contact";
        p.overrides.push("crack.face_contact=false".into());
        p
    };
    let rt080 = |through: u32| {
        sphere(
            &format!("sphere_rt080_{through}_through"),
            &format!("sphere Rt = 0.08, {through} through"),
            SPHERE_080,
            "scenes/sphere_rt080_crack.ron",
            through,
        )
    };
    let rt043 = |through: u32| {
        sphere(
            &format!("sphere_rt043_{through}_through"),
            &format!("sphere Rt = 0.043, {through} through"),
            SPHERE_043,
            "scenes/sphere_rt043_crack.ron",
            through,
        )
    };
    // Shortest first after the 2-through pair, which the report runs early; then the shells
    // loaded as the tests were.
    let mut plans = vec![
        rt080(2),
        rt043(2),
        without_contact(rt080(2)),
        rt080(3),
        without_contact(rt043(2)),
        rt080(4),
        rt043(3),
    ];
    for through in [2, 3] {
        for shell in [rt080(through), rt043(through)] {
            for how in [
                TestLoading::Static,
                TestLoading::Dynamic,
                TestLoading::StaticWork,
                TestLoading::DynamicWork,
            ] {
                plans.push(as_tested(shell.clone(), how));
            }
        }
    }
    plans
}

/// How a sphere series was loaded, from its key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum SphereLoading {
    /// the scene's small squeeze
    Scene = 0,
    /// squeezed to the static tests' force
    Static = 1,
    /// squeezed to the dynamic tests' force, the platens moving on during the crack
    Dynamic = 2,
    /// squeezed to the static test's work (its G_I0 times the crack area)
    StaticWork = 3,
    /// squeezed to the dynamic test's work, the platens moving on during the crack
    DynamicWork = 4,
}

/// The loading of the sphere series `key`.
pub(super) fn sphere_loading(key: &str) -> SphereLoading {
    [
        (DYNAMIC_WORK_SUFFIX, SphereLoading::DynamicWork),
        (STATIC_WORK_SUFFIX, SphereLoading::StaticWork),
        (DYNAMIC_SUFFIX, SphereLoading::Dynamic),
        (STATIC_SUFFIX, SphereLoading::Static),
    ]
    .into_iter()
    .find(|(suffix, _)| key.ends_with(suffix))
    .map_or(SphereLoading::Scene, |(_, l)| l)
}

const STATIC_SUFFIX: &str = "_800N";

const DYNAMIC_SUFFIX: &str = "_dynamic";

const STATIC_WORK_SUFFIX: &str = "_testwork";

const DYNAMIC_WORK_SUFFIX: &str = "_testwork_dynamic";

/// The platens' work of each test [J]: its G_I0 (issue 28's table) times the area of the
/// simulated crack at its full extent (both fronts at the bottom pole, 2 through: 5.753e-5 m²
/// for Rt = 0.043, 1.031e-4 m² for Rt = 0.08), since a test's G_I0 is its work over its
/// crack's area and the tests split their spheres. (static, dynamic), per shell.
const TEST_WORK_043: (f64, f64) = (2700.0 * 5.753e-5, 3900.0 * 5.753e-5);

/// See [`TEST_WORK_043`]: the B tests, Rt = 0.08.
const TEST_WORK_080: (f64, f64) = (4000.0 * 1.031e-4, 3400.0 * 1.031e-4);

/// The force the static tests peaked near [N] (issue 28's table: about 800 N).
pub(super) const STATIC_TEST_FORCE: f64 = 800.0;

/// The force the dynamic tests peaked near [N] (about 1 kN).
pub(super) const DYNAMIC_TEST_FORCE: f64 = 1000.0;

/// How a test loaded its sphere.
#[derive(Clone, Copy, Debug)]
enum TestLoading {
    /// squeezed quasi-statically to [`STATIC_TEST_FORCE`], the platens held while it breaks
    Static,
    /// squeezed to [`DYNAMIC_TEST_FORCE`], the platens moving on at the test's speed
    /// (Rt = 0.08: 1.32 m/s, Rt = 0.043: 1.53 m/s) while it breaks
    Dynamic,
    /// squeezed quasi-statically until the platens' work is the static test's (G_I0 · A,
    /// [`TEST_WORK_043`]), the platens held while it breaks
    StaticWork,
    /// squeezed until the platens' work is the dynamic test's, the platens moving on at its
    /// speed while it breaks
    DynamicWork,
}

/// A sphere series `plan` loaded as a test was: squeezed through static equilibria (ten
/// steps, large rotations and the platen contact as they come) to the test's peak force or to
/// its work, and, for a dynamic test, the platens moving on at its speed during the crack
/// (then only at the speeds up to 0.20 c_R, where the dynamic tests' cracks ran).
fn as_tested(mut plan: SeriesPlan<'static>, how: TestLoading) -> SeriesPlan<'static> {
    let thin = plan.key.starts_with("sphere_rt043");
    let work = if thin { TEST_WORK_043 } else { TEST_WORK_080 };
    let dynamic = matches!(how, TestLoading::Dynamic | TestLoading::DynamicWork);
    let platens = if thin { 1.53 } else { 1.32 };
    let (target, suffix, label) = match how {
        TestLoading::Static => (
            format!("force: Some({STATIC_TEST_FORCE:e})"),
            STATIC_SUFFIX,
            "squeezed to 800 N".to_string(),
        ),
        TestLoading::Dynamic => (
            format!("force: Some({DYNAMIC_TEST_FORCE:e})"),
            DYNAMIC_SUFFIX,
            format!("squeezed to 1 kN, the platens on at {platens} m/s"),
        ),
        TestLoading::StaticWork => (
            format!("work: Some({:e})", work.0),
            STATIC_WORK_SUFFIX,
            format!("squeezed to the static test's work, {:.3} J", work.0),
        ),
        TestLoading::DynamicWork => (
            format!("work: Some({:e})", work.1),
            DYNAMIC_WORK_SUFFIX,
            format!(
                "squeezed to the dynamic test's work, {:.3} J, the platens on at {platens} m/s",
                work.1
            ),
        ),
    };
    if dynamic {
        plan.overrides.push(format!("crack.platen_speed={platens}"));
        plan.speeds.retain(|s| *s <= 0.2 + 1e-12);
    }
    plan.key += suffix;
    plan.label = format!("{}, {label}", plan.label);
    plan.overrides
        .push(format!("stages.0=StaticSqueeze({target}, increments: 10)"));
    plan
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::parse_scene;
    use crate::scene::schema::Stage;
    use std::path::Path;

    #[test]
    fn the_spheres_as_tested_parse_to_the_tests_loading() {
        let plans = sphere_plans(false);
        for (key, force, platens, speeds) in [
            ("sphere_rt080_2_through_800N", 800.0, 0.0, 10),
            ("sphere_rt043_3_through_800N", 800.0, 0.0, 10),
            ("sphere_rt080_2_through_dynamic", 1000.0, 1.32, 7),
            ("sphere_rt043_2_through_dynamic", 1000.0, 1.53, 7),
        ] {
            let p = plans.iter().find(|p| p.key == key).unwrap_or_else(|| panic!("{key}"));
            assert_eq!(p.speeds.len(), speeds, "{key}");
            let s = parse_scene(p.scene, Path::new(p.file), &p.overrides).unwrap().scene;
            assert!(
                matches!(s.stages[0], Stage::StaticSqueeze { force: Some(f), work: None, advance, .. } if f == force && advance == 0.0),
                "{key}: {:?}",
                s.stages[0]
            );
            assert_eq!(s.crack.as_ref().unwrap().platen_speed, platens, "{key}");
            let loading = if platens > 0.0 {
                SphereLoading::Dynamic
            } else {
                SphereLoading::Static
            };
            assert_eq!(sphere_loading(key), loading);
        }
        assert_eq!(sphere_loading("sphere_rt080_2_through"), SphereLoading::Scene);
        // To the tests' work: G_I0 times the full crack's area (A static: 2.7 kJ/m², 5.753e-5 m²).
        for (key, work, platens, loading) in [
            (
                "sphere_rt043_2_through_testwork",
                0.1553,
                0.0,
                SphereLoading::StaticWork,
            ),
            (
                "sphere_rt043_2_through_testwork_dynamic",
                0.2244,
                1.53,
                SphereLoading::DynamicWork,
            ),
            (
                "sphere_rt080_3_through_testwork",
                0.4124,
                0.0,
                SphereLoading::StaticWork,
            ),
        ] {
            let p = plans.iter().find(|p| p.key == key).unwrap_or_else(|| panic!("{key}"));
            let s = parse_scene(p.scene, Path::new(p.file), &p.overrides).unwrap().scene;
            assert!(
                matches!(s.stages[0], Stage::StaticSqueeze { work: Some(w), force: None, .. } if (w - work).abs() < 1e-4),
                "{key}: {:?}",
                s.stages[0]
            );
            assert_eq!(s.crack.as_ref().unwrap().platen_speed, platens, "{key}");
            assert_eq!(sphere_loading(key), loading);
        }
        // Keys are unique.
        let mut keys: Vec<&str> = plans.iter().map(|p| p.key.as_str()).collect();
        keys.sort();
        keys.dedup();
        assert_eq!(keys.len(), plans.len());
    }
}
