//! Velocity Verlet with an exact rotation update: the half kicks and the drift, as pure
//! per-element functions (physics.md §4) over any [`Real`], so that an element alone (`f64`)
//! and four side by side in lanes (`dem::lanes`) take the same operations to the bit.

use super::real::{Q, Real, V3};
use glam::{DQuat, DVec3};

/// Below this `(φ/2)²`, `exp(φ)` is taken by its Taylor series (see [`exp_rotation`]).
const SERIES_BELOW: f64 = 1e-4;
/// Within this of 1, a squared quaternion norm is renormalised by one Newton step.
const NEWTON_WITHIN: f64 = 1e-6;

/// Half kick: `v + h/2 · F/m` (translation) or `ω + h/2 · T/I` (rotation), with `inv_mass`
/// = 1/m [1/kg] or 1/I [1/(kg·m²)].
#[inline(always)]
pub fn half_kick<T: Real>(v: V3<T>, load: V3<T>, inv_mass: T, dt: f64) -> V3<T> {
    v + load.scale(T::cst(0.5 * dt) * inv_mass)
}

/// Drift of the position: `x + h v`.
#[inline(always)]
pub fn drift<T: Real>(x: V3<T>, v: V3<T>, dt: f64) -> V3<T> {
    x + v.scale(T::cst(dt))
}

/// Exact rotation of the orientation `q` by the world-frame rotation vector `ω h`,
/// renormalised: `q ← exp(ω h) q`; `q` itself where `ω h = 0`.
#[inline]
pub fn rotate(q: DQuat, omega: DVec3, dt: f64) -> DQuat {
    match rotate_common(Q::<f64>::cst(q), V3::cst(omega), dt) {
        Some(r) => r.value(),
        None => rotate_any(q, omega, dt),
    }
}

/// [`rotate`] where every lane is on the common path — `φ/2` below 1e-2 (the series) and the
/// product within 1e-6 of unit length (the Newton step) — and `None` where one is not.
#[inline(always)]
pub fn rotate_common<T: Real>(q: Q<T>, omega: V3<T>, dt: f64) -> Option<Q<T>> {
    let phi = omega.scale(T::cst(dt));
    let x2 = phi.dot(phi) * 0.25;
    if !x2.all_below(SERIES_BELOW) {
        return None;
    }
    let r = exp_series(phi, x2) * q;
    let n = r.dot(r);
    if !(n - T::cst(1.0)).abs().all_below(NEWTON_WITHIN) {
        return None;
    }
    let unit = r.scale(T::cst(1.5) - n * 0.5);
    // The sum of |φ|'s components is below the smallest positive f64 only where it is 0.
    let size = phi.x.abs() + phi.y.abs() + phi.z.abs();
    Some(Q::where_below(size, f64::from_bits(1), q, unit))
}

/// [`rotate`] off the common path: a large angle, or a quaternion far from unit length.
#[cold]
fn rotate_any(q: DQuat, omega: DVec3, dt: f64) -> DQuat {
    let phi = omega * dt;
    if phi == DVec3::ZERO {
        q
    } else {
        renormalise(exp_rotation(phi) * q)
    }
}

/// `q / |q|`. A product of unit quaternions is off unit length by rounding only, and there
/// one Newton step for `1/√n`, `(3 − n)/2`, is exact to far below the last bit (its error is
/// of order (n − 1)²), without a square root and a division; any other `q` is divided by
/// its length.
#[inline]
pub fn renormalise(q: DQuat) -> DQuat {
    let n = q.length_squared();
    if (n - 1.0).abs() < NEWTON_WITHIN {
        q * (1.5 - 0.5 * n)
    } else {
        q.normalize()
    }
}

/// The unit quaternion of the rotation vector `phi` [rad]: `(cos(φ/2), sin(φ/2) φ̂)`, φ = |phi|.
/// Below φ/2 = 1e-2, as in every time step, by their Taylor series (see [`exp_series`]);
/// above it, by `sin_cos`.
#[inline]
pub fn exp_rotation(phi: DVec3) -> DQuat {
    let x2 = 0.25 * phi.length_squared();
    if x2 < SERIES_BELOW {
        return exp_series(V3::<f64>::cst(phi), x2).value();
    }
    let (cos, sinc) = large_angle(x2);
    let v = (0.5 * sinc) * phi;
    DQuat::from_xyzw(v.x, v.y, v.z, cos)
}

/// `exp(φ)` with `x² = (φ/2)²` below 1e-4: `cos x` and `sin x / x` by their Taylor series to
/// the x⁶ term, whose remainders (x⁸/8! and x⁸/9!) are below 1e-20, under the last bit.
#[inline(always)]
fn exp_series<T: Real>(phi: V3<T>, x2: T) -> Q<T> {
    let one = T::cst(1.0);
    let cos = one - x2 * (T::cst(1.0 / 2.0) - x2 * (T::cst(1.0 / 24.0) - x2 * (1.0 / 720.0)));
    let sinc = one - x2 * (T::cst(1.0 / 6.0) - x2 * (T::cst(1.0 / 120.0) - x2 * (1.0 / 5040.0)));
    Q {
        v: phi.scale(sinc * 0.5),
        w: cos,
    }
}

/// `(cos x, sin x / x)` from `x²`, by the library's `sin_cos`.
#[cold]
fn large_angle(x2: f64) -> (f64, f64) {
    let x = x2.sqrt();
    let (s, c) = x.sin_cos();
    (c, s / x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kick_and_drift_by_hand() {
        // F = 2 N, m = 0.5 kg, h = 0.1 s: Δv = 0.05 · 4 = 0.2 m/s.
        let v = half_kick(V3::<f64>::cst(DVec3::X), V3::cst(DVec3::new(2.0, 0.0, 0.0)), 2.0, 0.1);
        assert!((v.x - 1.2).abs() < 1e-15);
        assert_eq!(drift(V3::cst(DVec3::ZERO), v, 0.5).value(), DVec3::new(0.6, 0.0, 0.0));
    }

    #[test]
    fn exp_rotation_matches_the_axis_angle_form_on_both_sides_of_the_series() {
        // Both branches against glam's axis-angle quaternion, from tiny to large angles,
        // either side of the switch at φ/2 = 1e-2.
        for angle in [1e-12, 1e-6, 1e-3, 0.0199, 0.0201, 0.5, 3.0] {
            let axis = DVec3::new(0.3, -0.5, 0.8).normalize();
            let ours = exp_rotation(angle * axis);
            let glam = DQuat::from_axis_angle(axis, angle);
            assert!(ours.abs_diff_eq(glam, 4e-16), "angle {angle}: {ours:?} vs {glam:?}");
            assert!((ours.length() - 1.0).abs() < 4e-16);
        }
    }

    #[test]
    fn renormalise_by_hand() {
        // Off by rounding: one Newton step lands on unit length; far off: divided by |q|.
        let q = DQuat::from_xyzw(0.6, 0.0, 0.0, 0.8) * (1.0 + 3e-16);
        assert!((renormalise(q).length() - 1.0).abs() <= 2.0 * f64::EPSILON);
        let r = renormalise(DQuat::from_xyzw(0.0, 3.0, 0.0, 4.0));
        assert!(r.abs_diff_eq(DQuat::from_xyzw(0.0, 0.6, 0.0, 0.8), 4e-16));
    }

    #[test]
    fn rotation_is_exact_for_constant_spin() {
        // 1000 steps of ω h = π/1000 about z: a half turn.
        let w = DVec3::new(0.0, 0.0, std::f64::consts::PI);
        let mut q = DQuat::IDENTITY;
        for _ in 0..1000 {
            q = rotate(q, w, 1e-3);
        }
        let x = q * DVec3::X;
        assert!((x - DVec3::NEG_X).length() < 1e-12, "{x:?}");
        assert!((q.length() - 1.0).abs() < 1e-15);
    }
}
