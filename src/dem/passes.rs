//! The two passes over the elements in a step (physics.md §4): the first half kick and the
//! drift before the force stage, the second half kick and the health check after it.
//!
//! Four consecutive free elements run side by side in lanes (`dem::lanes`); any other
//! element, and a batch with a lane off the common path of the rotation update, run one at a
//! time. Both take the same IEEE operations in the same order (the integrator's functions are
//! generic over [`Real`]), so an element's state is the same to the bit whichever ran, and
//! does not depend on where a thread's share of elements begins. On x86-64 with AVX2 both
//! passes are compiled a second time for AVX2 (`dem::avx`) and chosen at run time
//! (`dem::kernels`), as the force stage is.

use super::elements::Motion;
use super::integrator::{drift, half_kick, rotate, rotate_common};
use super::lanes::{LANES, Lanes4};
use super::real::{Real, V3};
use glam::{DQuat, DVec3};

/// The time step of a half kick and its damping.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Kick {
    /// time step h [s]
    pub dt: f64,
    /// the damping decay factor of a half step, `e^{−α h/2}`, if damped
    pub decay: Option<f64>,
}

/// What a pass reads of a run of consecutive elements: one entry per element in each slice.
#[derive(Clone, Copy)]
pub(crate) struct Body<'a> {
    /// how each moves
    pub motion: &'a [Motion],
    /// mass [kg]
    pub mass: &'a [f64],
    /// moment of inertia [kg·m²]
    pub inertia: &'a [f64],
    /// force [N]
    pub force: &'a [DVec3],
    /// torque [N·m]
    pub torque: &'a [DVec3],
}

/// What the first half moves, for a run of consecutive elements: positions [m], velocities
/// [m/s], orientations and angular velocities [rad/s].
pub(crate) struct Moving<'a> {
    pub x: &'a mut [DVec3],
    pub v: &'a mut [DVec3],
    pub q: &'a mut [DQuat],
    pub w: &'a mut [DVec3],
}

/// What the second half kicks (velocities [m/s] and angular velocities [rad/s]) and what its
/// check reads besides (positions [m] and radii [m]), for a run of consecutive elements.
pub(crate) struct Kicked<'a> {
    pub v: &'a mut [DVec3],
    pub w: &'a mut [DVec3],
    pub x: &'a [DVec3],
    pub r: &'a [f64],
}

/// A bad element: (rank, index in the run, quantity, value); a lower rank is more basic.
pub(crate) type Bad = Option<(u8, usize, &'static str, f64)>;

/// The first half kick (damping decay first) and the drift of the elements `m` under the
/// loads of `body`, batches in lanes `L`. Returns the kinetic energy the decay removed [J],
/// summed in element order.
#[inline(always)]
pub(crate) fn first_half_in<L: Lanes4>(mut m: Moving, body: Body, kick: Kick) -> f64 {
    let mut lost = 0.0;
    let mut s = 0;
    while s < m.x.len() {
        if s + LANES <= m.x.len()
            && all_free(&body.motion[s..s + LANES])
            && let Some(l) = free_first_half::<L>(&mut m, &body, kick, s)
        {
            lost = l.into_iter().fold(lost, |a, b| a + b);
            s += LANES;
            continue;
        }
        let Moving { x, v, q, w } = &mut m;
        lost += half_kick_element(&body, s, &mut v[s], &mut w[s], kick, true);
        match body.motion[s] {
            Motion::Free | Motion::Slide { .. } => {
                x[s] = drift(V3::<f64>::cst(x[s]), V3::cst(v[s]), kick.dt).value();
                q[s] = rotate(q[s], w[s], kick.dt);
            }
            Motion::Fixed => {}
            Motion::Prescribed(vp) => x[s] = drift(V3::<f64>::cst(x[s]), V3::cst(vp), kick.dt).value(),
        }
        s += 1;
    }
    lost
}

/// The second half kick (damping decay after it) of the elements `k` under the new loads of
/// `body`, and their health check, batches in lanes `L`. Returns the kinetic energy the decay
/// removed [J] and the first bad element of the run.
#[inline(always)]
pub(crate) fn second_half_in<L: Lanes4>(mut k: Kicked, body: Body, kick: Kick) -> (f64, Bad) {
    let (x, r) = (k.x, k.r);
    let (mut lost, mut bad): (f64, Bad) = (0.0, None);
    let mut worse = |s: usize, v: DVec3, w: DVec3| {
        if let Some((rank, q, val)) = check(x[s], v, w, body.force[s], body.torque[s], r[s], kick.dt)
            && bad.is_none_or(|(b, ..)| rank < b)
        {
            bad = Some((rank, s, q, val));
        }
    };
    let mut s = 0;
    while s < k.v.len() {
        if s + LANES <= k.v.len() && all_free(&body.motion[s..s + LANES]) {
            let (l, healthy) = free_second_half::<L>(&mut k, &body, kick, s);
            lost = l.into_iter().fold(lost, |a, b| a + b);
            if !healthy {
                for n in s..s + LANES {
                    worse(n, k.v[n], k.w[n]);
                }
            }
            s += LANES;
            continue;
        }
        lost += half_kick_element(&body, s, &mut k.v[s], &mut k.w[s], kick, false);
        worse(s, k.v[s], k.w[s]);
        s += 1;
    }
    (lost, bad)
}

#[inline(always)]
fn all_free(m: &[Motion]) -> bool {
    m.iter().all(|m| matches!(m, Motion::Free))
}

/// [`first_half_in`] of the free elements `s..s + 4` in lanes; `None`, with nothing written,
/// where a lane's rotation is off the common path.
#[inline(always)]
fn free_first_half<L: Lanes4>(m: &mut Moving, body: &Body, kick: Kick, s: usize) -> Option<[f64; LANES]> {
    let Moving { x, v, q, w } = m;
    let e = s..s + LANES;
    let (v1, w1, lost) = kick_in(
        L::load_v3(&v[e.clone()]),
        L::load_v3(&w[e.clone()]),
        L::load_v3(&body.force[e.clone()]),
        L::load_v3(&body.torque[e.clone()]),
        L::load(&body.mass[e.clone()]),
        L::load(&body.inertia[e.clone()]),
        kick,
        true,
        |v| v,
    );
    let q1 = rotate_common(L::load_q(&q[e.clone()]), w1, kick.dt)?;
    L::store_v3(drift(L::load_v3(&x[e.clone()]), v1, kick.dt), &mut x[e.clone()]);
    L::store_v3(v1, &mut v[e.clone()]);
    L::store_v3(w1, &mut w[e.clone()]);
    L::store_q(q1, &mut q[e]);
    Some(lost.lanes())
}

/// [`second_half_in`]'s kick of the free elements `s..s + 4` in lanes, written back. Returns the
/// energy the decay removed per lane, and whether every lane is clearly healthy: finite, and
/// moving less than its radius and turning less than a radian in a step. Where one is not,
/// [`check`] decides.
#[inline(always)]
fn free_second_half<L: Lanes4>(k: &mut Kicked, body: &Body, kick: Kick, s: usize) -> ([f64; LANES], bool) {
    let Kicked { v, w, x, r } = k;
    let e = s..s + LANES;
    let (f, t) = (L::load_v3(&body.force[e.clone()]), L::load_v3(&body.torque[e.clone()]));
    let (v1, w1, lost) = kick_in(
        L::load_v3(&v[e.clone()]),
        L::load_v3(&w[e.clone()]),
        f,
        t,
        L::load(&body.mass[e.clone()]),
        L::load(&body.inertia[e.clone()]),
        kick,
        false,
        |v| v,
    );
    L::store_v3(v1, &mut v[e.clone()]);
    L::store_v3(w1, &mut w[e.clone()]);
    // 0·c is ±0 for a finite c and NaN otherwise, so the sum is below 1 only if all are
    // finite; a − b < 0 only if a < b, both finite. (v and ω are finite where they pass.)
    let p = L::load_v3(&x[e.clone()]);
    let finite = [p, f, t]
        .into_iter()
        .fold(L::cst(0.0), |a, c| a + c.x * 0.0 + c.y * 0.0 + c.z * 0.0);
    let radius = L::load(&r[e]);
    let dt2 = kick.dt * kick.dt;
    let healthy = finite.all_below(1.0)
        && (v1.dot(v1) * dt2 - radius * radius).all_below(0.0)
        && (w1.dot(w1) * dt2 - L::cst(1.0)).all_below(0.0);
    (lost.lanes(), healthy)
}

/// A half kick of `v, w` under `f, t`, with the damping decay before it (`damp_before`) or
/// after it, and `hold` applied to the kicked velocity (the prescribed component of a slide).
/// Returns the new `v`, `ω` and the kinetic energy the decay removed [J].
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn kick_in<T: Real>(
    v: V3<T>,
    w: V3<T>,
    f: V3<T>,
    t: V3<T>,
    m: T,
    i: T,
    kick: Kick,
    damp_before: bool,
    hold: impl Fn(V3<T>) -> V3<T>,
) -> (V3<T>, V3<T>, T) {
    let (mut v, mut w, mut lost) = (v, w, T::cst(0.0));
    if damp_before && let Some(c) = kick.decay {
        lost = lost + decay_energy(&mut v, &mut w, m, i, c);
    }
    v = hold(half_kick(v, f, T::cst(1.0) / m, kick.dt));
    w = half_kick(w, t, T::cst(1.0) / i, kick.dt);
    if !damp_before && let Some(c) = kick.decay {
        lost = lost + decay_energy(&mut v, &mut w, m, i, c);
    }
    (v, w, lost)
}

/// The half kick of element `s` of `body`, `v` and `w` its velocity and angular velocity, as
/// its motion allows (free elements fully, sliding ones but for their prescribed component,
/// held and driven ones not at all), with the damping decay before the kick (`damp_before`,
/// first half) or after it (second half). Returns the kinetic energy the decay removed [J].
#[inline]
fn half_kick_element(body: &Body, s: usize, v: &mut DVec3, w: &mut DVec3, kick: Kick, damp_before: bool) -> f64 {
    let (motion, f, t, m, i) = (
        body.motion[s],
        body.force[s],
        body.torque[s],
        body.mass[s],
        body.inertia[s],
    );
    let slide = match motion {
        Motion::Free => None,
        Motion::Slide { axis, velocity } => Some((axis as usize, velocity)),
        Motion::Fixed | Motion::Prescribed(_) => return 0.0,
    };
    // The prescribed component neither damps nor kicks.
    let hold = |v: V3<f64>| match slide {
        Some((a, _)) => {
            let mut v = v.value();
            v[a] = 0.0;
            V3::cst(v)
        }
        None => v,
    };
    let (v1, w1, lost) = kick_in(
        hold(V3::cst(*v)),
        V3::cst(*w),
        V3::cst(f),
        V3::cst(t),
        m,
        i,
        kick,
        damp_before,
        hold,
    );
    *v = v1.value();
    *w = w1.value();
    if let Some((a, velocity)) = slide {
        v[a] = velocity;
    }
    lost
}

/// Applies the decay factor `c` to `v` and `ω`; returns the kinetic energy removed [J].
#[inline(always)]
fn decay_energy<T: Real>(v: &mut V3<T>, w: &mut V3<T>, m: T, i: T, c: f64) -> T {
    let before = (m * v.dot(*v) + i * w.dot(*w)) * 0.5;
    *v = v.scale(T::cst(c));
    *w = w.scale(T::cst(c));
    before * (1.0 - c * c)
}

/// Health of one element: non-finite values, or a velocity that moves it more than its radius
/// in one step (an explosion). Returns (rank, quantity, value); a lower rank is more basic.
#[inline]
fn check(x: DVec3, v: DVec3, w: DVec3, f: DVec3, t: DVec3, r: f64, dt: f64) -> Option<(u8, &'static str, f64)> {
    let named = [
        ("position", x),
        ("velocity", v),
        ("angular velocity", w),
        ("force", f),
        ("torque", t),
    ];
    for (rank, (name, q)) in named.into_iter().enumerate() {
        if !q.is_finite() {
            let bad = [q.x, q.y, q.z].into_iter().find(|c| !c.is_finite()).unwrap_or(f64::NAN);
            return Some((rank as u8, name, bad));
        }
    }
    // Squared, so that a healthy element costs no square root.
    let dt2 = dt * dt;
    if v.length_squared() * dt2 > r * r {
        return Some((5, "velocity", v.length()));
    }
    if w.length_squared() * dt2 > 1.0 {
        return Some((6, "angular velocity", w.length()));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::kernels::{first_half, second_half};
    use crate::dem::lanes::F4;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// 23 elements (five batches and three left over) at random, mostly free; one held, one
    /// sliding, one driven, one at rest and one spinning through a large angle per step.
    struct Elements {
        x: Vec<DVec3>,
        v: Vec<DVec3>,
        q: Vec<DQuat>,
        w: Vec<DVec3>,
        f: Vec<DVec3>,
        t: Vec<DVec3>,
        r: Vec<f64>,
        m: Vec<f64>,
        i: Vec<f64>,
        motion: Vec<Motion>,
    }

    const H: f64 = 1e-3;

    fn elements(seed: u64) -> Elements {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut vec = |s: f64| {
            DVec3::new(
                rng.random_range(-s..s),
                rng.random_range(-s..s),
                rng.random_range(-s..s),
            )
        };
        let n = 23;
        let mut e = Elements {
            x: (0..n).map(|_| vec(1.0)).collect(),
            v: (0..n).map(|_| vec(1.0)).collect(),
            q: (0..n).map(|_| DQuat::from_scaled_axis(vec(3.0))).collect(),
            w: (0..n).map(|_| vec(10.0)).collect(),
            f: (0..n).map(|_| vec(5.0)).collect(),
            t: (0..n).map(|_| vec(5.0)).collect(),
            r: vec![0.5; n],
            m: (0..n).map(|k| 1.0 + 0.1 * k as f64).collect(),
            i: (0..n).map(|k| 0.2 + 0.01 * k as f64).collect(),
            motion: vec![Motion::Free; n],
        };
        e.motion[2] = Motion::Fixed;
        e.motion[9] = Motion::Slide { axis: 1, velocity: 0.3 };
        e.motion[21] = Motion::Prescribed(DVec3::new(0.1, 0.0, -0.2));
        e.w[5] = DVec3::ZERO;
        e.t[5] = DVec3::ZERO;
        e.w[14] = DVec3::new(0.0, 90.0, 0.0); // φ/2 = 0.045 rad per step: the sin_cos path
        e
    }

    fn body(e: &Elements, run: std::ops::Range<usize>) -> Body<'_> {
        Body {
            motion: &e.motion[run.clone()],
            mass: &e.m[run.clone()],
            inertia: &e.i[run.clone()],
            force: &e.f[run.clone()],
            torque: &e.t[run],
        }
    }

    fn moving<'a>(x: &'a mut [DVec3], v: &'a mut [DVec3], q: &'a mut [DQuat], w: &'a mut [DVec3]) -> Moving<'a> {
        Moving { x, v, q, w }
    }

    fn kicked(e: &mut Elements, n: usize) -> Kicked<'_> {
        Kicked {
            v: &mut e.v,
            w: &mut e.w,
            x: &e.x,
            r: &e.r[..n],
        }
    }

    fn bits<T: Copy + Into<[f64; 3]>>(v: &[T]) -> Vec<[u64; 3]> {
        v.iter().map(|&a| a.into().map(f64::to_bits)).collect()
    }

    /// Both passes on the whole run, in lanes `pass`, against each element alone.
    fn lanes_against_one_at_a_time(decay: Option<f64>, pass: impl Fn(&mut Elements, Kick) -> (f64, f64, Bad)) {
        let kick = Kick { dt: H, decay };
        let mut batched = elements(7);
        let (lost1, lost2, bad) = pass(&mut batched, kick);
        let mut alone = elements(7);
        let (mut l1, mut l2, mut worst): (f64, f64, Bad) = (0.0, 0.0, None);
        for k in 0..alone.x.len() {
            let body = body(&alone, k..k + 1);
            let (mut x, mut v, mut q, mut w) = ([alone.x[k]], [alone.v[k]], [alone.q[k]], [alone.w[k]]);
            l1 += first_half_in::<F4>(moving(&mut x, &mut v, &mut q, &mut w), body, kick);
            let kicked = Kicked {
                v: &mut v,
                w: &mut w,
                x: &x,
                r: &alone.r[k..k + 1],
            };
            let (l, b) = second_half_in::<F4>(kicked, body, kick);
            l2 += l;
            if let Some((rank, _, q, val)) = b
                && worst.is_none_or(|(r, ..)| rank < r)
            {
                worst = Some((rank, k, q, val));
            }
            (alone.x[k], alone.v[k], alone.q[k], alone.w[k]) = (x[0], v[0], q[0], w[0]);
        }
        assert_eq!(bits(&batched.x), bits(&alone.x));
        assert_eq!(bits(&batched.v), bits(&alone.v));
        assert_eq!(bits(&batched.w), bits(&alone.w));
        let qbits = |q: &[DQuat]| q.iter().map(|q| q.to_array().map(f64::to_bits)).collect::<Vec<_>>();
        assert_eq!(qbits(&batched.q), qbits(&alone.q));
        assert_eq!((lost1.to_bits(), lost2.to_bits()), (l1.to_bits(), l2.to_bits()));
        assert_eq!(bad, worst);
        // The element at rest keeps its orientation to the bit; the large angle turned.
        assert_eq!(batched.q[5], elements(7).q[5]);
        assert!((batched.q[14].length() - 1.0).abs() < 1e-15);
    }

    /// Both passes over all of `e`: on the portable lanes, or on the copy the step runs (AVX2
    /// where the CPU has it).
    fn both_passes(e: &mut Elements, kick: Kick, portable: bool) -> (f64, f64, Bad) {
        let n = e.x.len();
        let (f, t) = (e.f.clone(), e.t.clone());
        let (motion, m, i) = (e.motion.clone(), e.m.clone(), e.i.clone());
        let body = Body {
            motion: &motion,
            mass: &m,
            inertia: &i,
            force: &f,
            torque: &t,
        };
        let moved = moving(&mut e.x, &mut e.v, &mut e.q, &mut e.w);
        let lost1 = match portable {
            true => first_half_in::<F4>(moved, body, kick),
            false => first_half(moved, body, kick),
        };
        let (lost2, bad) = match portable {
            true => second_half_in::<F4>(kicked(e, n), body, kick),
            false => second_half(kicked(e, n), body, kick),
        };
        (lost1, lost2, bad)
    }

    #[test]
    fn elements_in_lanes_are_each_element_alone_bit_for_bit() {
        for decay in [None, Some(0.999)] {
            for portable in [true, false] {
                lanes_against_one_at_a_time(decay, |e, kick| both_passes(e, kick, portable));
            }
        }
    }

    #[test]
    fn a_bad_element_in_a_batch_is_found_as_alone() {
        // A NaN torque in one batch and an element moving more than its radius in another:
        // the NaN ranks first, whatever its index.
        let kick = Kick { dt: H, decay: None };
        let mut e = elements(8);
        e.t[17] = DVec3::new(0.0, f64::NAN, 0.0);
        e.v[6] = DVec3::new(900.0, 0.0, 0.0);
        let (_, _, bad) = both_passes(&mut e, kick, true);
        let (rank, k, quantity, _) = bad.expect("two bad elements");
        assert_eq!((rank, k, quantity), (2, 17, "angular velocity"));
        let mut e = elements(8);
        e.v[6] = DVec3::new(900.0, 0.0, 0.0);
        let (_, _, bad) = both_passes(&mut e, kick, true);
        assert_eq!(bad.map(|b| (b.0, b.1, b.2)), Some((5, 6, "velocity")));
        let mut e = elements(8);
        assert_eq!(both_passes(&mut e, kick, true).2, None);
    }

    #[test]
    fn decay_energy_by_hand() {
        // m = 2, I = 1, |v|² = 1, |ω|² = 4: E = 1 + 2 = 3; c = 0.5 removes 3 · 0.75.
        let (mut v, mut w) = (V3::<f64>::cst(DVec3::X), V3::cst(DVec3::new(0.0, 2.0, 0.0)));
        let lost = decay_energy(&mut v, &mut w, 2.0, 1.0, 0.5);
        assert_eq!(lost, 2.25);
        assert_eq!(
            (v.value(), w.value()),
            (DVec3::new(0.5, 0.0, 0.0), DVec3::new(0.0, 1.0, 0.0))
        );
    }
}
