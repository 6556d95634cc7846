//! The graded bar of `report elastic` (issue 30, lever 3): does the calibration hold across a
//! change of element size, and does a wave cross it without reflection? A bar of coarse
//! elements on one side and elements half as large on the other (`scenes/validation/
//! bar_graded.ron`), against the uniform bars of each size built from the same scene:
//! - its static modulus against the series of the uniform bars' own moduli;
//! - a Gaussian pulse driven into the coarse end (a frictionless piston whose velocity is a
//!   Gaussian in time, σ/c₀ long, c₀ = √(E_coarse/ρ)), timed in each part (the centroid of
//!   v_x² at two stations) against √(E/ρ) of the uniform bar of that size;
//! - the energy that comes back into the coarse part once a reflection from the size change
//!   would be halfway back, minus what a uniform coarse bar has there at the same time (the
//!   lattice's own scattering and dispersion), over the pulse's energy: the reflected share.
//!
//! Why a driven end and not a travelling wave set up at t = 0: a displacement field imposed on
//! the elements is affine, and a random lattice's equilibrium under a strain is not (its
//! elements and their rotations relax); the excess, half of the strain energy here, stays
//! where it was put as vibration and swamps what the size change reflects.

use super::cases::{CaseResult, Solved, axial_modulus, build};
use crate::dem::World;
use crate::error::{Error, Result};
use crate::scene::schema::{CalibrationSpecimen, DomainSpec, Geometry, GradingSpec, Scene};
use std::time::Instant;

const GRADED_SCENE: (&str, &str) = (
    "scenes/validation/bar_graded.ron",
    include_str!("../../../../scenes/validation/bar_graded.ron"),
);

/// The pulse's length: the standard deviation σ of its Gaussian [m], and its peak velocity [m/s].
const SIGMA: f64 = 4e-3;
const PEAK: f64 = 1e-3;

/// The bar's length, width, the size change's position (mid-transition) [m] and the two
/// element sizes across (coarse, fine), from its scene.
struct Layout {
    length: f64,
    width: f64,
    change: f64,
    across: (f64, f64),
}

fn layout(s: &Scene) -> Result<Layout> {
    let bad = |m: &str| Error::Other(format!("{}: {m}", GRADED_SCENE.0));
    let Geometry::Packing {
        domain: DomainSpec::Box { size: [l, b, _], .. },
        element,
        grading:
            Some(GradingSpec::Band {
                point,
                half_width,
                transition,
                element: fine,
                ..
            }),
        ..
    } = &s.geometry
    else {
        return Err(bad("the graded bar is a Box packing with a Band"));
    };
    let across = |e: &crate::scene::schema::ElementSize| b / (2.0 * e.mean_radius(*b));
    Ok(Layout {
        length: *l,
        width: *b,
        change: point[0] - half_width - 0.5 * transition,
        across: (across(element), across(fine)),
    })
}

/// Kinetic and strain energy of the part of the bar below `x` (elements by their reference
/// position, beams by their midpoint) [J].
fn energy_below(w: &World, x: f64) -> f64 {
    let e = &w.elements;
    let kinetic: f64 = (0..e.len())
        .filter(|&k| e.reference[k].x < x)
        .map(|k| {
            0.5 * e.mass[k] * e.velocity[k].length_squared()
                + 0.5 * e.inertia[k] * e.angular_velocity[k].length_squared()
        })
        .sum();
    let strain: f64 = (0..w.beams.len())
        .filter(|&b| {
            let (i, j) = (w.beams.i[b] as usize, w.beams.j[b] as usize);
            0.5 * (e.reference[i].x + e.reference[j].x) < x
        })
        .map(|b| w.beam_load(b).energy.total())
        .sum();
    kinetic + strain
}

/// What a pulse run measured: the pulse's energy, the energy back in the coarse part and the
/// pulse's arrivals at the stations [s].
struct Pulse {
    incident: f64,
    back: f64,
    arrivals: Vec<f64>,
}

/// The pulse's timing for rod speed `c0` [m/s]: its duration τ = σ/c₀ and the time t₀ = 4τ its
/// drive peaks [s]; the pulse's centre is at c₀(t − t₀).
fn timing(c0: f64) -> (f64, f64) {
    let tau = SIGMA / c0;
    (tau, 4.0 * tau)
}

/// Drives the end of `w` (its elements within `grip` [m] of x = 0, in a frictionless piston
/// along x) at `PEAK · exp(−(t − t₀)²/2τ²)`, then holds it; runs until the last station's window
/// has closed. Measures the pulse's energy once the drive is over, the energy below `cut` [m] at
/// `at` [s], and the
/// centroid in time of the stations' mean v_x² (the elements within `half` [m] of each) within
/// ±3τ of each station's `expected` arrival [s]. The energy back is counted from 2σ off the
/// driven end (the piston's near field stays there in a uniform bar as in a graded one).
#[allow(clippy::too_many_arguments)]
fn pulse(mut w: World, c0: f64, grip: f64, stations: &[(f64, f64)], half: f64, at: f64, cut: f64) -> Result<Pulse> {
    let (tau, t0) = timing(c0);
    let until = stations.iter().map(|s| s.1 + 3.0 * tau).fold(at, f64::max);
    let within = |w: &World, x: f64, d: f64| -> Vec<usize> {
        (0..w.elements.len())
            .filter(|&k| (w.elements.reference[k].x - x).abs() < d)
            .collect()
    };
    let driven = within(&w, 0.0, grip);
    let members: Vec<Vec<usize>> = stations.iter().map(|&(x, _)| within(&w, x, half)).collect();
    if driven.is_empty() || members.iter().any(Vec::is_empty) {
        return Err(Error::Run(
            "a graded bar station or its driven end holds no element".into(),
        ));
    }
    let (mut weight, mut moment) = (vec![0.0; stations.len()], vec![0.0; stations.len()]);
    let (mut incident, mut back) = (None, None);
    while w.time < until {
        let s = (w.time + 0.5 * w.params.dt - t0) / tau;
        let velocity = if s < 4.0 { PEAK * (-0.5 * s * s).exp() } else { 0.0 };
        for &k in &driven {
            w.elements.motion[k] = crate::dem::Motion::Slide { axis: 0, velocity };
        }
        w.refresh_motions();
        if !w.step_once() {
            return Err(Error::Run(format!(
                "the graded bar's pulse stopped at {:.3e} s",
                w.time
            )));
        }
        if incident.is_none() && s >= 4.0 {
            incident = Some(energy_below(&w, f64::INFINITY));
        }
        if back.is_none() && w.time >= at {
            back = Some(energy_below(&w, cut) - energy_below(&w, 2.0 * SIGMA));
        }
        for (s, m) in members.iter().enumerate() {
            if (w.time - stations[s].1).abs() < 3.0 * tau {
                let v = m.iter().map(|&k| w.elements.velocity[k].x).sum::<f64>() / m.len() as f64;
                weight[s] += v * v;
                moment[s] += v * v * w.time;
            }
        }
    }
    Ok(Pulse {
        incident: incident.ok_or_else(|| Error::Run("the graded bar's run ended inside its drive".into()))?,
        back: back.ok_or_else(|| Error::Run("the graded bar's run ended before its measure".into()))?,
        arrivals: moment.iter().zip(&weight).map(|(m, w)| m / w).collect(),
    })
}

/// The graded bar at time-step safety `safety`: five rows (the modulus, the pulse's speed in
/// the coarse and in the fine part, the uniform bar's energy back, the reflected share).
pub fn graded_bar_case(safety: f64, seed: u64) -> Result<Vec<CaseResult>> {
    let t0 = Instant::now();
    let base = vec![format!("time_step.safety={safety}"), format!("geometry.seed={seed}")];
    let with = |more: &[String]| [base.clone(), more.to_vec()].concat();
    let (graded, mat, scene) = build(GRADED_SCENE, &base)?;
    let lay = layout(&scene)?;
    let fine_element = format!("geometry.element=ThroughThickness({})", lay.across.1);
    let (coarse, ..) = build(GRADED_SCENE, &with(&["geometry.grading=None".into()]))?;
    // The fine bar's modulus on a quarter of its length (its whole length would be about
    // 68 000 elements).
    let short = format!(
        "geometry.domain=Box(size: ({}, {}, {}))",
        0.25 * lay.length,
        lay.width,
        lay.width
    );
    let (fine, ..) = build(
        GRADED_SCENE,
        &with(&["geometry.grading=None".into(), fine_element, short]),
    )?;
    let (rc, rf) = (0.5 * lay.width / lay.across.0, 0.5 * lay.width / lay.across.1);
    let area = lay.width * lay.width;
    let own = |w: &World, length: f64, grip: f64| axial_modulus(w, length, grip, area);
    let e_graded = own(&graded, lay.length, rc)?;
    let (e_coarse, e_fine) = (own(&coarse, lay.length, rc)?, own(&fine, 0.25 * lay.length, rf)?);
    // In series: the compliances of the parts add (the transition split at its middle).
    let f = lay.change / lay.length;
    let e_series = 1.0 / (f / e_coarse + (1.0 - f) / e_fine);
    let rho = scene.material.density();
    let (c_coarse, c_fine) = ((e_coarse / rho).sqrt(), (e_fine / rho).sqrt());
    // Stations 3σ from the driven end and 2σ short of the size change (coarse), 3σ and 9σ
    // beyond it (fine), before the reflection from the far end comes; the energy measured
    // when a reflection from the change would be centred halfway back, below 2σ short of it.
    // Each station with the time the parts' own rod speeds bring the pulse's centre there.
    let start = timing(c_coarse).1;
    let coarse_at = |x: f64| (x, start + x / c_coarse);
    let fine_at = |x: f64| (x, start + lay.change / c_coarse + (x - lay.change) / c_fine);
    let stations = [
        coarse_at(3.0 * SIGMA),
        coarse_at(lay.change - 2.0 * SIGMA),
        fine_at(lay.change + 3.0 * SIGMA),
        fine_at(lay.change + 9.0 * SIGMA),
    ];
    let at = start + 1.5 * lay.change / c_coarse;
    let cut = lay.change - 2.0 * SIGMA;
    let g = pulse(graded.clone(), c_coarse, rc, &stations, rc, at, cut)?;
    let u = pulse(coarse.clone(), c_coarse, rc, &stations[..2], rc, at, cut)?;
    let speed = |a: usize, b: usize| (stations[b].0 - stations[a].0) / (g.arrivals[b] - g.arrivals[a]);
    let solved = |across: f64, steps: u64, method: &'static str, dt: Option<f64>| Solved {
        through: across,
        calibration: CalibrationSpecimen::Bulk,
        method,
        safety: (method == "explicit").then_some(safety),
        steps,
        dt,
    };
    let steps = (at / graded.params.dt).ceil() as u64;
    let dt = Some(graded.params.dt);
    let row = |case: &str, quantity: &'static str, s: Solved, w: &World, values: (f64, f64)| {
        CaseResult::of(case, quantity, s, w, &mat, t0, values)
    };
    // The pulse's speed in the part `across` elements across: (expected, measured) [m/s].
    let speed_row = |across: f64, values: (f64, f64)| {
        row(
            "graded_bar_speed",
            "pulse speed [m/s]",
            solved(across, steps, "explicit", dt),
            &graded,
            values,
        )
    };
    let reflected = (g.back - u.back) / g.incident;
    let backscatter = u.back / u.incident;
    Ok(vec![
        row(
            "graded_bar_modulus",
            "E of the bar [Pa]",
            solved(lay.across.0, 0, "static", None),
            &graded,
            (e_series, e_graded),
        ),
        speed_row(lay.across.0, (c_coarse, speed(0, 1))),
        speed_row(lay.across.1, (c_fine, speed(2, 3))),
        // No energy expected back: the error columns hold the share itself.
        CaseResult {
            error: backscatter,
            ..row(
                "uniform_bar_backscatter",
                "energy back in the coarse part over the incident [-]",
                solved(lay.across.0, steps, "explicit", dt),
                &coarse,
                (0.0, backscatter),
            )
        },
        CaseResult {
            error: reflected,
            ..row(
                "graded_bar_reflection",
                "reflected energy over the incident [-]",
                solved(lay.across.0, steps, "explicit", dt),
                &graded,
                (0.0, reflected),
            )
        },
    ])
}
