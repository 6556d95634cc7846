//! `report elastic`: the elastic validations of physics.md §8 (a circular plate under a central
//! load, a pulse in a long bar, the hollow sphere pushed at its poles by rigid caps and
//! between platens) at several resolutions and time steps, each against its analytic value,
//! with the wall time it took.
//!
//! Every case measures the lattice's own E and ν by tension tests on its packing recipe
//! (`measured_material`), so the analytic values use the moduli the lattice really has.

use crate::dem::{Motion, World};
use crate::error::{Error, Result};
use crate::report::{Frame, Series, Style, plot_png};
use crate::scene::build::{MaterialReport, beam_material, measured_material, packing_recipe};
use crate::scene::schema::{DomainSpec, Geometry, GroupMotion, Scene, Shell};
use crate::scene::{build_scene, parse_scene};
use plotters::style::RGBColor;
use std::f64::consts::PI;
use std::path::Path;
use std::time::Instant;

/// The validation scenes: geometry, material and lattice; the report sets the resolution and
/// the time step by overrides and applies the loading in code.
const PLATE_SCENE: (&str, &str) = (
    "scenes/validation/plate_kirchhoff.ron",
    include_str!("../../scenes/validation/plate_kirchhoff.ron"),
);
const BAR_SCENE: (&str, &str) = (
    "scenes/validation/bar_pulse.ron",
    include_str!("../../scenes/validation/bar_pulse.ron"),
);
const SPHERE_SCENE: (&str, &str) = (
    "scenes/validation/sphere_reissner.ron",
    include_str!("../../scenes/validation/sphere_reissner.ron"),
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

/// The edge of the circular plate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Support {
    /// rim held in position and rotation
    Clamped,
    /// rim held in z only
    SimplySupported,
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
struct Solved {
    through: f64,
    method: &'static str,
    safety: Option<f64>,
    steps: u64,
    dt: Option<f64>,
}

impl CaseResult {
    /// A run's result: `values` = (analytic, DEM); the wall time counts from `t0`.
    fn of(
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

/// Kirchhoff stiffness of a circular plate under a central point force [N/m]: `16πD/a²`
/// clamped, `× (1+ν)/(3+ν)` simply supported, `D = E h³ / (12 (1−ν²))`.
pub fn kirchhoff_plate_stiffness(young: f64, nu: f64, h: f64, a: f64, support: Support) -> f64 {
    let d = young * h.powi(3) / (12.0 * (1.0 - nu * nu));
    let clamped = 16.0 * PI * d / (a * a);
    match support {
        Support::Clamped => clamped,
        Support::SimplySupported => clamped * (1.0 + nu) / (3.0 + nu),
    }
}

/// Reissner's point-load stiffness of one pole of a thin spherical shell [N/m]:
/// `4 E e² / (r_m √(3(1−ν²)))`.
pub fn reissner_pole_stiffness(young: f64, nu: f64, e: f64, r_m: f64) -> f64 {
    4.0 * young * e * e / (r_m * (3.0 * (1.0 - nu * nu)).sqrt())
}

/// A validation scene with `overrides`, built, with the lattice's measured moduli (tension
/// tests on its packing recipe) and the scene itself.
fn build(scene: (&str, &str), overrides: &[String]) -> Result<(World, MaterialReport, Scene)> {
    let loaded = parse_scene(scene.1, Path::new(scene.0), overrides)?;
    // The beams as the scene gives them, or as its calibration makes them; then the moduli of
    // the lattice at those beams by tension tests (not the calibration's interpolation).
    let (beams, _) = beam_material(&loaded)?;
    let recipe = packing_recipe(&loaded.scene, beams.poisson)
        .ok_or_else(|| Error::Other(format!("{}: the validations use a packing", scene.0)))?;
    let built = build_scene(&loaded)?;
    let mat = measured_material(&recipe, &beams, loaded.scene.material.density());
    Ok((built.world, mat, loaded.scene))
}

/// The overrides every case sets: elements through the thickness and the time-step safety.
fn resolution(n: f64, safety: f64) -> Vec<String> {
    vec![
        format!("geometry.element=ThroughThickness({n})"),
        format!("time_step.safety={safety}"),
    ]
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
pub fn plate_case(support: Support, n: f64, method: Method, seed: u64) -> Result<CaseResult> {
    let t0 = Instant::now();
    let (name, safety, s) = method_parts(method);
    let mut overrides = resolution(n, s);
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

/// Stiffness of a circular plate with the transverse shear deflection of Mindlin's theory
/// added to Kirchhoff's [N/m]: the load spread over radius `c` adds
/// `w_s = P (1/2 + ln(a/c)) / (2π κ G h)` at the centre, κ = 5/6, G = E/(2(1+ν)), whatever
/// the support (the shear force is statically determined).
pub fn mindlin_plate_stiffness(young: f64, nu: f64, h: f64, a: f64, c: f64, support: Support) -> f64 {
    let g = young / (2.0 * (1.0 + nu));
    let shear = (0.5 + (a / c).ln()) / (2.0 * PI * 5.0 / 6.0 * g * h);
    1.0 / (1.0 / kirchhoff_plate_stiffness(young, nu, h, a, support) + shear)
}

/// The first time the series (t, v) reaches `level`, interpolated linearly between samples [s].
pub fn crossing_time(t: &[f64], v: &[f64], level: f64) -> Option<f64> {
    (1..t.len()).find(|&k| v[k] >= level).map(|k| {
        if v[k - 1] >= level {
            return t[k - 1];
        }
        t[k - 1] + (t[k] - t[k - 1]) * (level - v[k - 1]) / (v[k] - v[k - 1])
    })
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
    let mut overrides = resolution(n, safety);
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
fn sphere_of(s: &Scene) -> Result<(f64, f64)> {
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

/// Mid-surface radius r_m and wall thickness e of a sphere of outer radius `r_ext` and
/// Rt = e / r_m [m]: `r_ext = r_m + e/2`.
pub fn shell_dimensions(r_ext: f64, rt: f64) -> (f64, f64) {
    let r_m = r_ext / (1.0 + rt / 2.0);
    (r_m, rt * r_m)
}

/// An estimate of the transverse-shear compliance that Reissner's thin-shell stiffness leaves
/// out, relative to it [-]: the plate's `(1/2 + ln(l/c)) / (2π κ G e)` over the bending length
/// `l = √(r_m e) / (3(1−ν²))^¼` of the shell, for a load over radius `c`.
pub fn shell_shear_ratio(young: f64, nu: f64, e: f64, r_m: f64, c: f64) -> f64 {
    let g = young / (2.0 * (1.0 + nu));
    let l = (r_m * e).sqrt() / (3.0 * (1.0 - nu * nu)).powf(0.25);
    (0.5 + (l / c).ln()) / (2.0 * PI * 5.0 / 6.0 * g * e) * reissner_pole_stiffness(young, nu, e, r_m)
}

/// The Rt = 0.08 hollow sphere (r_ext = 14.85 mm) with `n` elements through its wall, its
/// poles pushed together by rigid caps: the elements within e/2 of the axis at each pole are
/// moved 0.5 µm towards the centre and held along the axis; after equilibrium the stiffness
/// is the caps' reaction over the 1 µm approach, against Reissner's two poles in series,
/// `K_pole / 2` (the load spread over the same patch radius e/2 as the plate's).
pub fn sphere_case(n: f64, method: Method, seed: u64) -> Result<CaseResult> {
    let t0 = Instant::now();
    let (name, safety, s) = method_parts(method);
    let mut overrides = resolution(n, s);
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
pub fn sphere_platens_case(n: f64, method: Method, seed: u64) -> Result<CaseResult> {
    let t0 = Instant::now();
    let (name, safety, s) = method_parts(method);
    let mut overrides = resolution(n, s);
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

/// One planned run of the report.
#[derive(Clone, Copy, Debug)]
enum Plan {
    Plate(Support, f64, Method),
    Bar(f64, f64),
    Sphere(f64, Method),
    SpherePlatens(f64, Method),
}

impl Plan {
    fn run(self) -> Result<CaseResult> {
        match self {
            Plan::Plate(s, n, m) => plate_case(s, n, m, 1),
            Plan::Bar(n, safety) => bar_case(n, safety, 1),
            Plan::Sphere(n, m) => sphere_case(n, m, 1),
            Plan::SpherePlatens(n, m) => sphere_platens_case(n, m, 1),
        }
    }

    fn label(self) -> String {
        let m = |m: Method| match m {
            Method::Static => "static".to_string(),
            Method::Relax(s) => format!("relax, safety {s}"),
        };
        match self {
            Plan::Plate(s, n, me) => format!("plate {s:?}, {n} through, {}", m(me)),
            Plan::Bar(n, s) => format!("bar, {n} across, safety {s}"),
            Plan::Sphere(n, me) => format!("sphere Rt 0.08, {n} through, {}", m(me)),
            Plan::SpherePlatens(n, me) => format!("sphere Rt 0.08 between platens, {n} through, {}", m(me)),
        }
    }
}

/// The runs of the report: the quick one (under 3 minutes here) or the full one.
fn plans(quick: bool) -> Vec<Plan> {
    use Method::{Relax, Static};
    use Support::{Clamped, SimplySupported};
    let mut p = Vec::new();
    let through: &[f64] = if quick { &[1.0, 2.0, 3.0] } else { &[1.0, 2.0, 3.0, 4.0] };
    for &n in through {
        p.push(Plan::Plate(Clamped, n, Static));
    }
    for &n in if quick { &[1.0][..] } else { &[1.0, 2.0][..] } {
        for s in [0.3, 0.9] {
            p.push(Plan::Plate(Clamped, n, Relax(s)));
        }
    }
    if !quick {
        for n in [1.0, 2.0, 3.0] {
            p.push(Plan::Plate(SimplySupported, n, Static));
        }
    }
    for &n in if quick {
        &[3.0, 4.0][..]
    } else {
        &[2.0, 3.0, 4.0, 6.0, 8.0][..]
    } {
        for s in [0.3, 0.9] {
            p.push(Plan::Bar(n, s));
        }
    }
    for &n in if quick { &[2.0][..] } else { &[1.0, 2.0, 3.0, 4.0][..] } {
        p.push(Plan::Sphere(n, Static));
    }
    // Between platens by relaxation: with one or two elements in contact the static solver
    // stalls (at 6.5e-5 on the 1-through shell).
    if !quick {
        for n in [1.0, 2.0] {
            for s in [0.3, 0.9] {
                p.push(Plan::SpherePlatens(n, Relax(s)));
            }
        }
    }
    p
}

/// A run that failed: what it was and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Failed {
    /// the run
    pub label: String,
    /// why
    pub reason: String,
}

/// Runs the elastic report and writes `elastic.md`, `elastic.csv` and `elastic.png` into
/// `dir`; returns the runs that finished and those that did not.
pub fn report_elastic(dir: &Path, quick: bool, progress: &dyn Fn(&str)) -> Result<(Vec<CaseResult>, Vec<Failed>)> {
    std::fs::create_dir_all(dir).map_err(Error::write(dir))?;
    let t = Instant::now();
    let plan = plans(quick);
    let (mut done, mut failed) = (Vec::new(), Vec::new());
    for (k, p) in plan.iter().enumerate() {
        match p.run() {
            Ok(r) => {
                progress(&format!(
                    "[{}/{}] {}: error {:+.1} % in {:.1} s",
                    k + 1,
                    plan.len(),
                    p.label(),
                    100.0 * r.error,
                    r.wall_time_s
                ));
                done.push(r);
            }
            Err(reason) => {
                progress(&format!("[{}/{}] {}: failed: {reason}", k + 1, plan.len(), p.label()));
                failed.push(Failed {
                    label: p.label(),
                    reason: reason.to_string(),
                });
            }
        }
    }
    let total = t.elapsed().as_secs_f64();
    write_csv(&dir.join("elastic.csv"), &done)?;
    let md = dir.join("elastic.md");
    std::fs::write(&md, markdown(&done, &failed, quick, total)).map_err(Error::write(&md))?;
    plot(&dir.join("elastic.png"), &done)?;
    Ok((done, failed))
}

fn write_csv(path: &Path, rows: &[CaseResult]) -> Result<()> {
    let header = "case,quantity,through_1,method,safety_1,elements,beams,dt_s,steps,wall_time_s,young_Pa,poisson_1,analytic,dem,error_1,specimen_young_Pa,specimen_error_1";
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.6e}"));
    let lines = rows.iter().map(|r| {
        vec![
            r.case.to_string(),
            r.quantity.to_string(),
            r.through.to_string(),
            r.method.to_string(),
            opt(r.safety),
            r.elements.to_string(),
            r.beams.to_string(),
            opt(r.dt),
            r.steps.to_string(),
            format!("{:.3}", r.wall_time_s),
            format!("{:.6e}", r.young),
            format!("{:.6}", r.poisson),
            format!("{:.6e}", r.analytic),
            format!("{:.6e}", r.dem),
            format!("{:.6}", r.error),
            opt(r.specimen_young),
            opt(r.specimen_error),
        ]
    });
    let csv = crate::output::csv_text(&header.split(',').collect::<Vec<_>>(), lines);
    std::fs::write(path, csv).map_err(Error::write(path))
}

/// What each case compares against, for the Markdown.
fn reference_of(case: &str) -> &'static str {
    match case {
        "plate_clamped" => {
            "Circular plate, a = 10 mm, h = 0.5 mm (h/a = 0.05), clamped (held annulus outside r = a), central load over radius h/2 (rigid punch of 1 µm). Reference: Kirchhoff `16πD/a²` with Mindlin's shear deflection `P (1/2 + ln(a/c)) / (2π κ G h)` added (κ = 5/6, c = h/2)."
        }
        "plate_simply_supported" => {
            "The same plate, its outer ring of elements held in z only. Reference: Kirchhoff `16πD/a² (1+ν)/(3+ν)` plus the same shear deflection. The ring, one element wide but several deep, also resists some rotation: a support between simple and clamped."
        }
        "bar_pulse" => {
            "Bar 40 × 2 × 2 mm, one end set moving at 0.01 m/s; front speed between stations at L/4 and L/2 (half-step crossing of the mean axial velocity). Reference: `√(E/ρ)`."
        }
        "sphere_rt080_platens" => {
            "The same sphere between two rigid frictionless platens (penalty contact, k = 1e8 N/m), each placed touching it and moved 0.5 µm towards the centre; the platen force over the 1 µm approach. Same reference (Reissner); this one includes the local indentation under the contacts."
        }
        "sphere_rt080" => {
            "Hollow sphere Rt = 0.08 (r_ext = 14.85 mm), poles pushed together 1 µm by rigid caps of radius e/2 (elements held along the axis). Reference: Reissner's point-load stiffness per pole `4 E e² / (r_m √(3(1−ν²)))`, two poles in series."
        }
        _ => "",
    }
}

fn markdown(rows: &[CaseResult], failed: &[Failed], quick: bool, total: f64) -> String {
    let mut md = format!(
        "# Elastic validation report{}\n\nEach case measures the lattice's E and ν by tension tests on its packing recipe (the scenes in `scenes/validation/`, on the crack scenes' recipe: `Calibrated(young: 4.5e9, poisson: 0.25)`, dispersion 0.2, solid fraction 0.6, Delaunay gap 0.2, the beams from its calibration) and compares the DEM value with the analytic one at that E and ν (physics.md §8). `static`: the static solver, assembled tangent and sparse Cholesky (steps = force evaluations, no time step); `relax`: damped explicit dynamics until the largest free force is 1e-4 of the largest reaction (between platens, of the force Reissner expects); `explicit`: the undamped time integration. Wall time includes building the lattice and the tension tests. Total {total:.0} s on this machine.\n",
        if quick { " (quick mode)" } else { "" }
    );
    let mut cases: Vec<&str> = rows.iter().map(|r| r.case.as_str()).collect();
    cases.dedup();
    for case in cases {
        let first = rows.iter().find(|r| r.case == case).expect("listed");
        let own = rows.iter().any(|r| r.case == case && r.specimen_young.is_some());
        let extra = if own {
            " E of this bar [Pa] | error against √(E_bar/ρ) |"
        } else {
            ""
        };
        let extra_rule = if own { "---|---|" } else { "" };
        md += &format!(
            "\n## {case}\n\n{}\n\nE = {:.4e} Pa, ν = {:.4}; compared: {}.\n\n",
            reference_of(case),
            first.young,
            first.poisson,
            first.quantity
        );
        if case == "sphere_rt080" {
            // The embedded scene parses: every case above was built from it.
            let sphere = parse_scene(SPHERE_SCENE.1, Path::new(SPHERE_SCENE.0), &[])
                .map_err(Error::from)
                .and_then(|l| sphere_of(&l.scene))
                .expect("the embedded sphere scene");
            let (r_m, e) = shell_dimensions(sphere.0, sphere.1);
            md += &format!(
                "Reissner's thin-shell theory leaves out transverse shear; estimated as for the plate over the shell's bending length, it would add {:.0} % to the compliance at this E and ν (the reference stiffness would be {:.0} % lower).\n\n",
                100.0 * shell_shear_ratio(first.young, first.poisson, e, r_m, 0.5 * e),
                100.0 * (1.0 - 1.0 / (1.0 + shell_shear_ratio(first.young, first.poisson, e, r_m, 0.5 * e)))
            );
        }
        md += &format!(
            "| through | method | safety | elements | beams | dt [s] | steps | wall time [s] | analytic | DEM | error |{extra}\n|---|---|---|---|---|---|---|---|---|---|---|{extra_rule}\n"
        );
        for r in rows.iter().filter(|r| r.case == case) {
            let more = match (own, r.specimen_young, r.specimen_error) {
                (true, Some(e), Some(x)) => format!(" {e:.4e} | {:+.1} % |", 100.0 * x),
                (true, ..) => " – | – |".into(),
                _ => String::new(),
            };
            md += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {:.1} | {:.4e} | {:.4e} | {:+.1} % |{more}\n",
                r.through,
                r.method,
                r.safety.map_or("–".into(), |s| s.to_string()),
                r.elements,
                r.beams,
                r.dt.map_or("–".into(), |d| format!("{d:.3e}")),
                r.steps,
                r.wall_time_s,
                r.analytic,
                r.dem,
                100.0 * r.error
            );
        }
    }
    if !failed.is_empty() {
        md += "\n## Runs that did not finish\n\n";
        for f in failed {
            md += &format!("- {}: {}\n", f.label, f.reason);
        }
    }
    md += "\n![|error| against wall time](elastic.png)\n";
    md
}

/// |error| against wall time, log–log, one line per case and method (points by resolution).
fn plot(path: &Path, rows: &[CaseResult]) -> Result<()> {
    // Ten distinguishable colours (matplotlib's tab10).
    let colours = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    let mut keys: Vec<String> = Vec::new();
    for r in rows {
        let k = format!(
            "{} ({}{})",
            r.case,
            r.method,
            r.safety.map_or(String::new(), |s| format!(" {s}"))
        );
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    let names: Vec<String> = keys.clone();
    let series: Vec<Series> = names
        .iter()
        .enumerate()
        .map(|(i, k)| Series {
            name: k,
            points: rows
                .iter()
                .filter(|r| {
                    &format!(
                        "{} ({}{})",
                        r.case,
                        r.method,
                        r.safety.map_or(String::new(), |s| format!(" {s}"))
                    ) == k
                })
                .map(|r| (r.wall_time_s.max(1e-3).log10(), r.error.abs().max(1e-4).log10()))
                .collect(),
            style: Style::LineMarkers,
            colour: colours[i % colours.len()],
        })
        .collect();
    let (tmin, tmax) = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    let (tmin, tmax) = if tmin.is_finite() {
        (tmin.floor(), tmax.ceil().max(tmin.floor() + 1.0))
    } else {
        (-1.0, 3.0)
    };
    let emin = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold(0.0f64, f64::min);
    // Room below the lowest point for the legend (lower left).
    let ymin = (emin - 1.2).floor().max(-6.0);
    let frame = Frame {
        title: "Elastic validations: error against wall time",
        x_label: "log10 wall time [s]",
        y_label: "log10 |relative error|",
        x: (tmin, tmax),
        y: (ymin, 0.0),
        legend_upper_right: false,
    };
    plot_png(path, &frame, &series)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kirchhoff_by_hand() {
        // E = 1 GPa, ν = 0.3, h = 1 mm, a = 100 mm: D = 1/(12·0.91) = 0.0915751 N·m,
        // 16πD/a² = 460.3066 N/m; simply supported × 1.3/3.3 = 181.3329 N/m.
        assert!((kirchhoff_plate_stiffness(1e9, 0.3, 1e-3, 0.1, Support::Clamped) - 460.3066).abs() < 1e-3);
        assert!((kirchhoff_plate_stiffness(1e9, 0.3, 1e-3, 0.1, Support::SimplySupported) - 181.3329).abs() < 1e-3);
    }

    #[test]
    fn mindlin_by_hand() {
        // E = 1 GPa, ν = 0.25 (G = 0.4 GPa), h = 1 mm, a = 100 mm, c = 0.5 mm: Kirchhoff
        // 446.8043 N/m; shear (1/2 + ln 200)/(2π·5/6·0.4e9·1e-3) = 2.768493e-6 m/N; in series
        // 446.2523 N/m.
        assert!((mindlin_plate_stiffness(1e9, 0.25, 1e-3, 0.1, 0.5e-3, Support::Clamped) - 446.2523).abs() < 1e-3);
    }

    #[test]
    fn reissner_by_hand() {
        // E = 1 GPa, ν = 0, e = 1 mm, r_m = 100 mm: 4·1e9·1e-6/(0.1·√3) = 23094.01 N/m.
        assert!((reissner_pole_stiffness(1e9, 0.0, 1e-3, 0.1) - 23094.01).abs() < 1e-2);
        // r_ext = r_m (1 + Rt/2): Rt = 0.08, r_ext = 10.4 mm → r_m = 10 mm, e = 0.8 mm.
        let (r_m, e) = shell_dimensions(10.4e-3, 0.08);
        assert!((r_m - 10e-3).abs() < 1e-12 && (e - 0.8e-3).abs() < 1e-12);
    }

    #[test]
    fn shell_shear_by_hand() {
        // E = 1 GPa, ν = 0 (G = 0.5 GPa), e = 1 mm, r_m = 100 mm, c = 0.5 mm:
        // l = 0.01/3^¼ = 7.59836 mm; (1/2 + ln(l/c))/(2π·5/6·0.5e9·1e-3) × 23094.01 = 0.028414.
        assert!((shell_shear_ratio(1e9, 0.0, 1e-3, 0.1, 0.5e-3) - 0.028414).abs() < 1e-6);
    }

    #[test]
    fn crossing_is_interpolated() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let v = [0.0, 0.2, 0.6, 1.0];
        // 0.5 lies between 0.2 (t = 1) and 0.6 (t = 2): t = 1.75.
        assert_eq!(crossing_time(&t, &v, 0.5), Some(1.75));
        assert_eq!(crossing_time(&t, &v, 2.0), None);
    }
}
