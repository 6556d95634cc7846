//! The cases of `report elastic`: the clamped and simply supported plate, the bar's pulse
//! and the sphere under a point load or between platens, each built from its validation scene
//! at a resolution, brought to equilibrium (static solve or damped relaxation) or run, and
//! measured against its reference.

use super::references::{Support, crossing_time, mindlin_plate_stiffness, reissner_pole_stiffness, shell_dimensions};
use crate::dem::{Motion, World};
use crate::error::{Error, Result};
use crate::material::calibration::Specimen;
use crate::scene::build::{MaterialReport, beam_material, measured_material, packing_recipe, specimen_of};
use crate::scene::schema::{CalibrationSpecimen, DomainSpec, Geometry, GroupMotion, Scene, Shell};
use crate::scene::{build_scene, parse_scene};
use std::path::Path;
use std::time::Instant;

/// The validation scenes: geometry, material and lattice; the report sets the resolution and
/// the time step by overrides and applies the loading in code.
const PLATE_SCENE: (&str, &str) = (
    "scenes/validation/plate_kirchhoff.ron",
    include_str!("../../../../scenes/validation/plate_kirchhoff.ron"),
);

const BAR_SCENE: (&str, &str) = (
    "scenes/validation/bar_pulse.ron",
    include_str!("../../../../scenes/validation/bar_pulse.ron"),
);

pub(super) const SPHERE_SCENE: (&str, &str) = (
    "scenes/validation/sphere_reissner.ron",
    include_str!("../../../../scenes/validation/sphere_reissner.ron"),
);

/// Static tolerance: ‖unbalanced load‖ / ‖beam forces‖ [-].
const STATIC_TOL: f64 = 1e-7;

/// How the equilibrium of a stiffness case is found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// the static solver of the world (by default the direct one; no time step)
    Static,
    /// damped explicit dynamics at this time-step safety factor, until the largest free force
    /// is 1e-4 of the largest reaction (between platens: of the force Reissner expects)
    Relax(f64),
}

/// One run of one validation case.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CaseResult {
    /// case name (`plate_clamped`, `plate_simply_supported`, `bar_pulse`, `sphere_rt080`)
    pub case: String,
    /// what is compared, with its unit
    pub quantity: &'static str,
    /// elements through the thickness (plate, shell) or the width (bar) [-]
    pub through: f64,
    /// the calibration's specimen: `bulk` (a cube) or `wall` (a plate as thick as the wall)
    pub calibration: &'static str,
    /// `static`, or `relax` / `explicit` at `safety`
    pub method: &'static str,
    /// time-step safety factor (None for the static solver) [-]
    pub safety: Option<f64>,
    /// elements
    pub elements: usize,
    /// beams
    pub beams: usize,
    /// time step (None for the static solver) [s]
    pub dt: Option<f64>,
    /// time steps, or force evaluations of the static solver
    pub steps: u64,
    /// wall time, building the lattice included [s]
    pub wall_time_s: f64,
    /// the lattice's E from tension tests [Pa]
    pub young: f64,
    /// the lattice's ν from tension tests [-]
    pub poisson: f64,
    /// analytic value
    pub analytic: f64,
    /// DEM value
    pub dem: f64,
    /// (DEM − analytic) / analytic [-]
    pub error: f64,
    /// the bar's own E from a static tension of the same lattice (bar only) [Pa]
    pub specimen_young: Option<f64>,
    /// (DEM − √(E_specimen/ρ)) / √(E_specimen/ρ): the dynamics alone (bar only) [-]
    pub specimen_error: Option<f64>,
}

/// How a run was solved: its resolution, method, safety factor, steps (or force evaluations)
/// and time step.
pub(super) struct Solved {
    pub(super) through: f64,
    pub(super) calibration: CalibrationSpecimen,
    pub(super) method: &'static str,
    pub(super) safety: Option<f64>,
    pub(super) steps: u64,
    pub(super) dt: Option<f64>,
}

impl CaseResult {
    /// A run's result: `values` = (analytic, DEM); the wall time counts from `t0`.
    pub(super) fn of(
        case: &str,
        quantity: &'static str,
        solved: Solved,
        w: &World,
        mat: &MaterialReport,
        t0: Instant,
        values: (f64, f64),
    ) -> Self {
        let (analytic, dem) = values;
        Self {
            case: case.into(),
            quantity,
            through: solved.through,
            calibration: match solved.calibration {
                CalibrationSpecimen::Bulk => "bulk",
                CalibrationSpecimen::Wall => "wall",
            },
            method: solved.method,
            safety: solved.safety,
            elements: w.elements.len(),
            beams: w.beams.len(),
            dt: solved.dt,
            steps: solved.steps,
            wall_time_s: t0.elapsed().as_secs_f64(),
            young: mat.calibrated.young,
            poisson: mat.calibrated.poisson,
            analytic,
            dem,
            error: (dem - analytic) / analytic,
            specimen_young: None,
            specimen_error: None,
        }
    }
}

/// A validation scene with `overrides`, built, with the lattice's moduli (bulk: measured by
/// tension tests of its beams on its packing recipe; wall: the wall calibration's) and the
/// scene itself.
pub(super) fn build(scene: (&str, &str), overrides: &[String]) -> Result<(World, MaterialReport, Scene)> {
    let loaded = parse_scene(scene.1, Path::new(scene.0), overrides)?;
    // The beams as the scene gives them, or as its calibration makes them; then the moduli of
    // the lattice at those beams by tension tests (not the calibration's interpolation).
    let (beams, calibration) = beam_material(&loaded)?;
    let recipe = packing_recipe(&loaded.scene, beams.poisson)
        .ok_or_else(|| Error::Other(format!("{}: the validations use a packing", scene.0)))?;
    let built = build_scene(&loaded)?;
    // A wall-calibrated run is compared at its calibration's E and ν (the target E, and ν from
    // a table of four plates per row): two more plates would move the reference by their
    // scatter (±7 % in E at 2 through).
    let mat = match (specimen_of(&loaded.scene), calibration) {
        (Specimen::Wall { .. }, Some(c)) => c,
        _ => measured_material(&recipe, &beams, loaded.scene.material.density()),
    };
    Ok((built.world, mat, loaded.scene))
}

/// The overrides every case sets: elements through the thickness and the time-step safety,
/// and, for `Wall`, the wall calibration.
fn resolution(n: f64, safety: f64, calibration: CalibrationSpecimen) -> Vec<String> {
    let mut o = vec![
        format!("geometry.element=ThroughThickness({n})"),
        format!("time_step.safety={safety}"),
    ];
    if calibration == CalibrationSpecimen::Wall {
        o.push("material.specimen=Wall".into());
    }
    o
}

/// The scene's packed domain.
fn domain(s: &Scene) -> Result<DomainSpec> {
    match &s.geometry {
        Geometry::Packing { domain, .. } => Ok(domain.clone()),
        _ => Err(Error::Other("the validations use a packing".into())),
    }
}

/// Brings `w` to equilibrium by `method`; returns (steps or evaluations, dt) or an error.
/// Relaxation runs at damping `rate` [1/s] until `World::residual` is below `relax_tol` (the
/// largest free force over the largest held reaction, or in newtons when nothing is held).
fn equilibrate(w: &mut World, method: Method, rate: f64, relax_tol: f64) -> Result<(u64, Option<f64>)> {
    match method {
        Method::Static => {
            let s = w.solve_static(STATIC_TOL, 200_000);
            if !s.converged && s.residual > 1e-5 {
                return Err(Error::Run(format!(
                    "static solve stopped at residual {:.1e}",
                    s.residual
                )));
            }
            Ok((s.counts.evaluations as u64, None))
        }
        Method::Relax(_) => {
            let r = w.relax(rate, relax_tol, 2_000_000);
            if !r.converged {
                return Err(Error::Run(format!(
                    "relaxation stopped at residual {:.1e} after {} steps",
                    r.residual, r.steps
                )));
            }
            Ok((r.steps, Some(w.params.dt)))
        }
    }
}

fn method_parts(method: Method) -> (&'static str, Option<f64>, f64) {
    match method {
        Method::Static => ("static", None, 0.3),
        Method::Relax(s) => ("relax", Some(s), s),
    }
}

/// The circular plate (radius 10 mm, thickness 0.5 mm, h/a = 0.05) with `n` elements through
/// its thickness, under a central load spread over radius h/2: the central elements are
/// pushed down by 1 µm and held in z, the plate starts from the Kirchhoff shape and reaches
/// equilibrium; the stiffness is their reaction over 1 µm, against Kirchhoff's with Mindlin's
/// shear deflection added (about 2 % at h/a = 0.05).
pub fn plate_case(
    support: Support,
    n: f64,
    calibration: CalibrationSpecimen,
    method: Method,
    seed: u64,
) -> Result<CaseResult> {
    let t0 = Instant::now();
    let (name, safety, s) = method_parts(method);
    let mut overrides = resolution(n, s, calibration);
    overrides.push(format!("geometry.seed={seed}"));
    let scene = parse_scene(PLATE_SCENE.1, Path::new(PLATE_SCENE.0), &overrides)?.scene;
    let DomainSpec::Disc {
        radius: a,
        thickness: h,
    } = domain(&scene)?
    else {
        return Err(Error::Other(format!("{}: the plate case needs a Disc", PLATE_SCENE.0)));
    };
    let clamped = support == Support::Clamped;
    // A clamp is a held annulus h wide outside r = a (holding one ring of elements would
    // leave the rim free to rotate against a few beams); a simple support is the outer ring
    // held in z.
    if clamped {
        overrides.push(format!("geometry.domain.radius={}", a + h));
    }
    let (mut w, mat, _) = build(PLATE_SCENE, &overrides)?;
    let (young, nu) = (mat.calibrated.young, mat.calibrated.poisson);
    let rbar = h / (2.0 * n);
    let w0 = 1e-6;
    let shape = |r: f64| {
        let p = (r / a).max(1e-9);
        if clamped {
            1.0 - p * p + 2.0 * p * p * p.ln()
        } else {
            1.0 - p * p
        }
    };
    let mut centre = Vec::new();
    let e = &mut w.elements;
    for k in 0..e.len() {
        let x = e.reference[k];
        let r = x.truncate().length();
        if clamped && r > a {
            e.motion[k] = Motion::Fixed;
            continue;
        }
        if !clamped && r > a - rbar {
            e.motion[k] = Motion::Slide { axis: 2, velocity: 0.0 };
            continue;
        }
        e.position[k].z -= w0 * shape(r);
        if r < 0.5 * h {
            e.motion[k] = Motion::Slide { axis: 2, velocity: 0.0 };
            centre.push(k);
        }
    }
    w.refresh_motions();
    w.compute_forces();
    // Critical damping of the first mode: ω₁ = 10.2/a² √(D/ρh), rate 2ω₁.
    let d = young * h.powi(3) / (12.0 * (1.0 - nu * nu));
    let rho = young / (mat.wave_speeds.c_bar * mat.wave_speeds.c_bar);
    let omega1 = 10.2 / (a * a) * (d / (rho * h)).sqrt();
    let (steps, dt) = equilibrate(&mut w, method, 2.0 * omega1, 1e-4)?;
    let p: f64 = centre.iter().map(|&k| w.elements.force[k].z).sum();
    let dem = p / w0;
    let analytic = mindlin_plate_stiffness(young, nu, h, a, 0.5 * h, support);
    let case = match support {
        Support::Clamped => "plate_clamped",
        Support::SimplySupported => "plate_simply_supported",
    };
    Ok(CaseResult::of(
        case,
        "stiffness [N/m]",
        Solved {
            through: n,
            calibration,
            method: name,
            safety,
            steps,
            dt,
        },
        &w,
        &mat,
        t0,
        (analytic, dem),
    ))
}

/// Young's modulus of a bar along x from a static tension of the lattice `w` itself [Pa]: a
/// strain of 1e-4, the ends (within `grip` of x = 0 and x = `length`) in sliding grips, the
/// far grip's reaction over the cross-section `area` [m²].
pub fn axial_modulus(w: &World, length: f64, grip: f64, area: f64) -> Result<f64> {
    let mut w = w.clone();
    let strain = 1e-4;
    let (s, f) = crate::material::calibration::pull(&mut w, 0, length, grip, strain);
    if !s.converged && s.residual > 1e-6 {
        return Err(Error::Run(format!(
            "the bar's tension solve stopped at residual {:.1e}",
            s.residual
        )));
    }
    Ok(f / area / strain)
}

/// A longitudinal pulse in a bar (40 × 2 × 2 mm, `n` elements across its width) at time-step
/// safety `safety`: one end is set moving at 0.01 m/s along the bar (a velocity step), and the
/// front's speed is measured between stations at a quarter and at half the length, from the
/// times the stations' mean axial velocity reaches half the step; against `√(E/ρ)`, and against
/// `√(E_bar/ρ)` with the bar's own static modulus, which separates the dynamics from the
/// softness of a thin lattice.
pub fn bar_case(n: f64, safety: f64, seed: u64) -> Result<CaseResult> {
    let t0 = Instant::now();
    let mut overrides = resolution(n, safety, CalibrationSpecimen::Bulk);
    overrides.push(format!("geometry.seed={seed}"));
    let scene = parse_scene(BAR_SCENE.1, Path::new(BAR_SCENE.0), &overrides)?.scene;
    let DomainSpec::Box { size: [l, b, _], .. } = domain(&scene)? else {
        return Err(Error::Other(format!("{}: the bar case needs a Box", BAR_SCENE.0)));
    };
    let GroupMotion::Velocity([v0, _, _]) = scene
        .groups
        .first()
        .map(|g| g.motion.clone())
        .ok_or_else(|| Error::Other(format!("{}: the driven end is its first group", BAR_SCENE.0)))?
    else {
        return Err(Error::Other(format!(
            "{}: the driven end moves at a velocity",
            BAR_SCENE.0
        )));
    };
    let rbar = b / (2.0 * n);
    // The driven end: one layer of elements.
    overrides.push(format!("groups.0.region=Slab(axis: X, min: -1.0, max: {})", 2.0 * rbar));
    let (mut w, mat, _) = build(BAR_SCENE, &overrides)?;
    let c_bar = mat.wave_speeds.c_bar;
    // A bar only two elements across may hold a floppy element that a static tension cannot
    // settle: its own modulus is then not known, and the front speed still is.
    let own = axial_modulus(&w, l, rbar, b * b).ok();
    let stations = [0.25 * l, 0.5 * l];
    let members: Vec<Vec<usize>> = stations
        .iter()
        .map(|&x| {
            (0..w.elements.len())
                .filter(|&k| (w.elements.reference[k].x - x).abs() < rbar)
                .collect()
        })
        .collect();
    if members.iter().any(|m| m.is_empty()) {
        return Err(Error::Run("a bar station holds no element".into()));
    }
    // Until the front has passed the far station (its first crossing comes before the
    // reflection from the free end, which returns there at 1.5 L / c), at most 4 L / c_bar.
    let (mut times, mut series) = (vec![0.0], vec![vec![0.0], vec![0.0]]);
    let mut crossed = [None, None];
    while crossed[1].is_none() && w.time < 4.0 * l / c_bar && w.step_once() {
        times.push(w.time);
        for ((s, m), c) in series.iter_mut().zip(&members).zip(crossed.iter_mut()) {
            s.push(m.iter().map(|&k| w.elements.velocity[k].x).sum::<f64>() / m.len() as f64);
            if c.is_none() {
                *c = crossing_time(&times, s, 0.5 * v0);
            }
        }
    }
    let (Some(t1), Some(t2)) = (crossed[0], crossed[1]) else {
        return Err(Error::Run(format!(
            "the front did not reach the stations by {:.3e} s",
            w.time
        )));
    };
    let dem = (stations[1] - stations[0]) / (t2 - t1);
    let solved = Solved {
        through: n,
        calibration: CalibrationSpecimen::Bulk,
        method: "explicit",
        safety: Some(safety),
        steps: w.step,
        dt: Some(w.params.dt),
    };
    Ok(CaseResult {
        specimen_young: own,
        // √(E_bar/ρ) = c_bar √(E_bar/E)
        specimen_error: own
            .map(|e| c_bar * (e / mat.calibrated.young).sqrt())
            .map(|c| (dem - c) / c),
        ..CaseResult::of("bar_pulse", "front speed [m/s]", solved, &w, &mat, t0, (c_bar, dem))
    })
}

/// Outer radius [m] and Rt = e / r_m [-] of the validation sphere.
pub(super) fn sphere_of(s: &Scene) -> Result<(f64, f64)> {
    match domain(s)? {
        DomainSpec::HollowSphere {
            outer_radius,
            shell: Shell::Ratio(rt),
        } => Ok((outer_radius, rt)),
        _ => Err(Error::Run(format!(
            "{}: the sphere case needs a HollowSphere with shell: Ratio(..)",
            SPHERE_SCENE.0
        ))),
    }
}

/// The Rt = 0.08 hollow sphere (r_ext = 14.85 mm) with `n` elements through its wall, its
/// poles pushed together by rigid caps: the elements within e/2 of the axis at each pole are
/// moved 0.5 µm towards the centre and held along the axis; after equilibrium the stiffness
/// is the caps' reaction over the 1 µm approach, against Reissner's two poles in series,
/// `K_pole / 2` (the load spread over the same patch radius e/2 as the plate's).
pub fn sphere_case(n: f64, calibration: CalibrationSpecimen, method: Method, seed: u64) -> Result<CaseResult> {
    let t0 = Instant::now();
    let (name, safety, s) = method_parts(method);
    let mut overrides = resolution(n, s, calibration);
    overrides.extend([format!("geometry.seed={seed}"), "platens=[]".to_string()]);
    let (mut w, mat, scene) = build(SPHERE_SCENE, &overrides)?;
    let (r_ext, rt) = sphere_of(&scene)?;
    let (young, nu) = (mat.calibrated.young, mat.calibrated.poisson);
    let (r_m, e_wall) = shell_dimensions(r_ext, rt);
    let delta = 1e-6;
    let mut top = Vec::new();
    let e = &mut w.elements;
    for k in 0..e.len() {
        let x = e.reference[k];
        if x.truncate().length() < 0.5 * e_wall {
            e.position[k].z -= 0.5 * delta * x.z.signum();
            e.motion[k] = Motion::Slide { axis: 2, velocity: 0.0 };
            if x.z > 0.0 {
                top.push(k);
            }
        }
    }
    if top.is_empty() {
        return Err(Error::Run("no element at the pole".into()));
    }
    w.refresh_motions();
    w.compute_forces();
    // The lowest shell modes are near the membrane frequency c/r_m: damp at twice that.
    let rate = 2.0 * mat.wave_speeds.c_bar / r_m;
    let (steps, dt) = equilibrate(&mut w, method, rate, 1e-4)?;
    let p: f64 = top.iter().map(|&k| w.elements.force[k].z).sum();
    let dem = p / delta;
    let analytic = 0.5 * reissner_pole_stiffness(young, nu, e_wall, r_m);
    Ok(CaseResult::of(
        "sphere_rt080",
        "stiffness [N/m]",
        Solved {
            through: n,
            calibration,
            method: name,
            safety,
            steps,
            dt,
        },
        &w,
        &mat,
        t0,
        (analytic, dem),
    ))
}

/// The same sphere squeezed between the scene's two rigid frictionless platens (penalty
/// contact, 1e8 N/m in the scene): both placed touching it, then each moved 0.5 µm towards the
/// centre and held; after equilibrium the stiffness is the platen force (the readout of
/// physics.md §5) over their 1 µm approach, against Reissner's two poles in series. Unlike the
/// caps, this includes the local indentation under the contacts.
pub fn sphere_platens_case(n: f64, calibration: CalibrationSpecimen, method: Method, seed: u64) -> Result<CaseResult> {
    let t0 = Instant::now();
    let (name, safety, s) = method_parts(method);
    let mut overrides = resolution(n, s, calibration);
    overrides.push(format!("geometry.seed={seed}"));
    let (mut w, mat, scene) = build(SPHERE_SCENE, &overrides)?;
    let (r_ext, rt) = sphere_of(&scene)?;
    if w.platens.len() != 2 {
        return Err(Error::Other(format!(
            "{}: the platen case needs two platens",
            SPHERE_SCENE.0
        )));
    }
    let (young, nu) = (mat.calibrated.young, mat.calibrated.poisson);
    let (r_m, e_wall) = shell_dimensions(r_ext, rt);
    let delta = 1e-6;
    for p in &mut w.platens {
        p.origin += 0.5 * delta * p.normal;
    }
    w.compute_forces();
    let rate = 2.0 * mat.wave_speeds.c_bar / r_m;
    let analytic = 0.5 * reissner_pole_stiffness(young, nu, e_wall, r_m);
    // Nothing is held: the relaxation's residual is the largest free force [N], here 1e-4 of
    // the force Reissner expects.
    let (steps, dt) = equilibrate(&mut w, method, rate, 1e-4 * analytic * delta)?;
    let f = 0.5 * (w.platen_force[0].length() + w.platen_force[1].length());
    let dem = f / delta;
    Ok(CaseResult::of(
        "sphere_rt080_platens",
        "stiffness [N/m]",
        Solved {
            through: n,
            calibration,
            method: name,
            safety,
            steps,
            dt,
        },
        &w,
        &mat,
        t0,
        (analytic, dem),
    ))
}
