//! The lattice's own wave speeds, measured by pulses in a plate (physics.md §8): the
//! calibrated (bulk) E and ν give c_d, c_s and c_R, but a lattice a few elements thick has its
//! own in-plane stiffness, and a discrete lattice is dispersive.
//!
//! A plate 60 × 40 mm of the crack scenes' thickness and recipe, held to its plane (plane
//! strain, as the K-field plate) or free out of plane (plane stress, as a shell wall), starts
//! with a velocity pulse of width `w` (the standard deviation of a Gaussian) and runs
//! undamped:
//! - dilatational: an explosion at the centre, `v = A (x − x₀)/w · exp(−|x − x₀|²/2w²)`,
//!   timed by the mean radial velocity on rings of radius 4, 8 and 12 mm;
//! - shear: a twist at the centre, the same with `v = A ẑ × (x − x₀)/w · …`, timed by the mean
//!   tangential velocity on the rings;
//! - Rayleigh: `v_y = A exp(−|x − x₀|²/2w²)` at the free edge y = 0 (x₀ 15 mm from the left
//!   end), timed by the mean v_y of the elements within one diameter of that edge at 10, 20
//!   and 30 mm from the source, where the surface wave outgrows the body waves.
//!
//! And along the wall of a shell ([`measure_shell_edge`]): the hollow sphere cut in two along
//! a meridian plane (every beam across it released, as behind a crack), the same edge pulse at
//! the equator, timed 10, 20 and 30 mm along the cut: the Rayleigh speed of a crack face in
//! the wall, where the shell's curvature and its own membrane stiffness both count.
//!
//! The rings stay clear of the waves reflected from the plate's edges until the pulses have
//! passed them. Each station's arrival is the peak of its mean velocity (a parabola through
//! the largest sample and its neighbours) between 0.75 and 1.35 times the time the calibrated
//! speed takes to it (which keeps out the faster body waves ahead of a surface wave); the
//! speed is the least-squares slope of the stations' positions against their arrivals.

use crate::dem::{Motion, World};
use serde::Serialize;

/// Which wave.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum WaveKind {
    /// dilatational (P)
    Dilatational,
    /// shear (S)
    Shear,
    /// Rayleigh, along a free edge
    Rayleigh,
}

/// One measured speed.
#[derive(Clone, Debug, Serialize)]
pub struct MeasuredWave {
    /// the wave
    pub kind: WaveKind,
    /// pulse width (standard deviation of the initial Gaussian) [m]
    pub width: f64,
    /// stations' distances from the pulse's centre [m]
    pub stations: Vec<f64>,
    /// their arrivals [s]
    pub arrivals: Vec<f64>,
    /// the speed [m/s]
    pub speed: f64,
}

/// The plate's size [m].
pub const PLATE: [f64; 2] = [60e-3, 40e-3];
/// The surface source's distance from the left end [m] and the stations' from it.
const EDGE_SOURCE: f64 = 15e-3;
const EDGE_STATIONS: [f64; 3] = [10e-3, 20e-3, 30e-3];
/// The rings' radii around the centre [m].
const RINGS: [f64; 3] = [4e-3, 8e-3, 12e-3];
/// Half-width of the band of elements a station averages [m].
const STATION_HALF_WIDTH: f64 = 0.6e-3;

/// Peak time of the samples `(t, v)` [s]: a parabola through the largest |v| (`signed`: the
/// largest v) and its two neighbours.
fn peak_time(samples: &[(f64, f64)], signed: bool) -> f64 {
    let size = |v: f64| if signed { v } else { v.abs() };
    let k = (0..samples.len())
        .max_by(|&a, &b| size(samples[a].1).total_cmp(&size(samples[b].1)))
        .unwrap_or(0);
    if k == 0 || k + 1 >= samples.len() {
        return samples.get(k).map_or(f64::NAN, |s| s.0);
    }
    let (t0, y0) = samples[k - 1];
    let (t1, y1) = samples[k];
    let (_, y2) = samples[k + 1];
    let (y0, y1, y2) = (size(y0), size(y1), size(y2));
    let denom = y0 - 2.0 * y1 + y2;
    let h = t1 - t0;
    if denom == 0.0 {
        t1
    } else {
        t1 + 0.5 * h * (y0 - y2) / denom
    }
}

/// Least-squares slope of `y` against `x`.
fn slope(x: &[f64], y: &[f64]) -> f64 {
    crate::material::calibration::slope(x, y)
}

/// Measures `kind` with a pulse of width `width` [m] in `w` (a plate of [`PLATE`]'s size
/// from the origin, at rest and unloaded), undamped; `expected` is the calibrated speed of
/// the kind [m/s], which sets the run's length and the stations' search windows. `w` is
/// consumed.
pub fn measure(mut w: World, kind: WaveKind, width: f64, expected: f64) -> MeasuredWave {
    let n = w.elements.len();
    let mean_r = w.elements.radius.iter().sum::<f64>() / n as f64;
    let centre = glam::DVec3::new(0.5 * PLATE[0], 0.5 * PLATE[1], 0.0);
    let edge_source = glam::DVec3::new(EDGE_SOURCE, 0.0, 0.0);
    let amplitude = 1e-3; // [m/s]: small strains
    // In-plane offset from the source, and the unit vectors radial and tangential there.
    let offset = |x: glam::DVec3, from: glam::DVec3| glam::DVec3::new(x.x - from.x, x.y - from.y, 0.0);
    for k in 0..n {
        let x = w.elements.position[k];
        let v = match kind {
            WaveKind::Dilatational | WaveKind::Shear => {
                let d = offset(x, centre);
                let g = amplitude / width * (-d.length_squared() / (2.0 * width * width)).exp();
                if kind == WaveKind::Dilatational {
                    g * d
                } else {
                    g * glam::DVec3::Z.cross(d)
                }
            }
            WaveKind::Rayleigh => {
                let d = offset(x, edge_source);
                glam::DVec3::Y * amplitude * (-(d.length_squared()) / (2.0 * width * width)).exp()
            }
        };
        w.elements.velocity[k] = v;
        if let Motion::Slide { axis, .. } = w.elements.motion[k] {
            w.elements.velocity[k][axis as usize] = 0.0;
        }
    }
    w.params.damping = None;
    w.refresh_motions();
    // Each station's elements, and the component it averages: (element, unit direction).
    let stations: Vec<f64> = match kind {
        WaveKind::Rayleigh => EDGE_STATIONS.to_vec(),
        _ => RINGS.to_vec(),
    };
    let bands: Vec<Vec<(usize, glam::DVec3)>> = stations
        .iter()
        .map(|&s| {
            (0..n)
                .filter_map(|k| {
                    let x = w.elements.reference[k];
                    match kind {
                        WaveKind::Rayleigh => ((x.x - EDGE_SOURCE - s).abs() <= STATION_HALF_WIDTH
                            && x.y <= 2.0 * mean_r)
                            .then_some((k, glam::DVec3::Y)),
                        _ => {
                            let d = offset(x, centre);
                            let r = d.length();
                            let radial = d / r.max(1e-300);
                            let dir = if kind == WaveKind::Dilatational {
                                radial
                            } else {
                                glam::DVec3::Z.cross(radial)
                            };
                            ((r - s).abs() <= STATION_HALF_WIDTH).then_some((k, dir))
                        }
                    }
                })
                .collect()
        })
        .collect();
    let search = Search {
        width,
        expected,
        late: 1.35,
        signed: false,
    };
    let arrivals = arrivals(&mut w, &bands, &stations, search);
    let speed = slope(&arrivals, &stations);
    MeasuredWave {
        kind,
        width,
        stations,
        arrivals,
        speed,
    }
}

/// How a station's arrival is picked.
#[derive(Clone, Copy)]
struct Search {
    /// pulse width [m]
    width: f64,
    /// the expected speed [m/s]
    expected: f64,
    /// the latest arrival looked at, over the time at the expected speed
    late: f64,
    /// the peak of the positive velocity (the source's sign), not of |v|
    signed: bool,
}

/// Runs `w` undamped until the pulse (width `width` [m], expected speed `expected` [m/s]) has
/// passed the last of `stations` [m], sampling the mean velocity of each band (its elements
/// and the component each contributes), and returns each station's arrival [s]: the peak of
/// its mean velocity between 0.75 and `search.late` times the time the expected speed takes
/// to it, plus two pulse widths.
fn arrivals(w: &mut World, bands: &[Vec<(usize, glam::DVec3)>], stations: &[f64], search: Search) -> Vec<f64> {
    let Search {
        width,
        expected,
        late,
        signed,
    } = search;
    let last = stations[stations.len() - 1];
    let duration = late * last / expected + 4.0 * width / expected;
    let steps = (duration / w.params.dt).ceil() as u64;
    let every = (steps / 2000).max(1);
    let end = w.step + steps;
    let mut samples: Vec<Vec<(f64, f64)>> = vec![Vec::new(); stations.len()];
    while w.step < end && w.status() == &crate::dem::Status::Running {
        w.run(every);
        for (band, out) in bands.iter().zip(samples.iter_mut()) {
            let mean = band
                .iter()
                .map(|&(k, dir)| w.elements.velocity[k].dot(dir))
                .sum::<f64>()
                / band.len().max(1) as f64;
            out.push((w.time, mean));
        }
    }
    samples
        .iter()
        .zip(stations)
        .map(|(s, &x)| {
            let (lo, hi) = (0.75 * x / expected, late * x / expected + 2.0 * width / expected);
            let inside: Vec<(f64, f64)> = s.iter().copied().filter(|p| p.0 >= lo && p.0 <= hi).collect();
            peak_time(&inside, signed)
        })
        .collect()
}

/// A great circle of a hollow shell along which every beam is released: the free edge, a
/// crack face, along which [`measure_shell_edge`] times a surface pulse.
#[derive(Clone, Copy, Debug)]
pub struct ShellCut {
    /// the shell's centre [m]
    pub centre: glam::DVec3,
    /// unit normal of the cut's plane, towards the half that is measured
    pub normal: glam::DVec3,
    /// unit vector in that plane from the centre to the pulse's source
    pub source: glam::DVec3,
    /// unit vector in that plane, normal to `source`, towards the stations
    pub towards: glam::DVec3,
    /// the radius of the edge: the wall's mean radius [m]
    pub radius: f64,
}

/// Measures the Rayleigh (edge) wave along the wall of a shell cut in two along `cut`: `w`
/// is the shell, at rest and unloaded, with every beam across the cut already released. A
/// pulse `v = A n exp(−|x − x₀|²/2w²)` (n the cut's normal, tangent to the wall there and
/// normal to the edge, as `v_y` at a plate's free edge) starts at the edge point
/// `x₀ = centre + radius · source` on the measured half, and is timed by the mean velocity along n of the
/// elements within one diameter of the cut at arc lengths 10, 20 and 30 mm from x₀ along the
/// edge. The curved edge couples the pulse to the wall's bending: the stations see a
/// dispersing train whose lobes separate as it travels, so each arrival is the peak of the
/// first lobe, the one of the source's sign (the largest |v| jumps from lobe to lobe), which
/// near the source takes longer to form than on a flat edge.
/// `expected` is the calibrated plane-stress c_R [m/s]. `w` is consumed.
pub fn measure_shell_edge(mut w: World, cut: &ShellCut, width: f64, expected: f64) -> MeasuredWave {
    let n = w.elements.len();
    let mean_r = w.elements.radius.iter().sum::<f64>() / n as f64;
    let amplitude = 1e-3; // [m/s]
    let x0 = cut.centre + cut.radius * cut.source;
    for k in 0..n {
        let x = w.elements.position[k];
        let side = (x - cut.centre).dot(cut.normal);
        w.elements.velocity[k] = if side > 0.0 {
            cut.normal * amplitude * (-(x - x0).length_squared() / (2.0 * width * width)).exp()
        } else {
            glam::DVec3::ZERO
        };
    }
    w.params.damping = None;
    w.refresh_motions();
    let stations = EDGE_STATIONS.to_vec();
    let bands: Vec<Vec<(usize, glam::DVec3)>> = stations
        .iter()
        .map(|&s| {
            (0..n)
                .filter(|&k| {
                    let d = w.elements.reference[k] - cut.centre;
                    let side = d.dot(cut.normal);
                    let arc = cut.radius * d.dot(cut.towards).atan2(d.dot(cut.source));
                    side > 0.0 && side <= 2.0 * mean_r && (arc - s).abs() <= STATION_HALF_WIDTH
                })
                .map(|k| (k, cut.normal))
                .collect()
        })
        .collect();
    // The slower lobes that follow are of the other sign, so the search may reach far: to
    // 1.9 times the calibrated time (the pulse that went the other way round the edge is
    // still 50 mm away from the last station then). Measured on the Rt = 0.08 shell: the same
    // speed (740 m/s with a 0.75 mm pulse, 693 m/s with 3 mm) for ends from 1.6 to 2.7 times
    // the calibrated time; at 1.35 the first station's lobe was cut off (730 m/s).
    let search = Search {
        width,
        expected,
        late: 1.9,
        signed: true,
    };
    let arrivals = arrivals(&mut w, &bands, &stations, search);
    let speed = slope(&arrivals, &stations);
    MeasuredWave {
        kind: WaveKind::Rayleigh,
        width,
        stations,
        arrivals,
        speed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_of_a_sampled_parabola_by_hand() {
        // v = 1 − (t − 0.3)² sampled at 0, 0.1, …, 0.6: the peak at 0.3 exactly; and between
        // samples, v = −(t − 0.25)² + 1 peaks at 0.25.
        let s: Vec<(f64, f64)> = (0..7)
            .map(|k| (0.1 * k as f64, 1.0 - (0.1 * k as f64 - 0.3).powi(2)))
            .collect();
        assert!((peak_time(&s, false) - 0.3).abs() < 1e-12);
        let s: Vec<(f64, f64)> = (0..7)
            .map(|k| (0.1 * k as f64, 1.0 - (0.1 * k as f64 - 0.25).powi(2)))
            .collect();
        assert!((peak_time(&s, false) - 0.25).abs() < 1e-12);
        // Negative peaks count by their size, unless signed.
        let mut s: Vec<(f64, f64)> = s.iter().map(|&(t, v)| (t, -v)).collect();
        assert!((peak_time(&s, false) - 0.25).abs() < 1e-12);
        s.extend((7..11).map(|k| (0.1 * k as f64, 0.5 - (0.1 * k as f64 - 0.8).powi(2))));
        assert!((peak_time(&s, true) - 0.8).abs() < 1e-12, "the largest positive lobe");
    }
}
