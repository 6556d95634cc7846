//! Four `f64` lanes, `F4`: the [`Real`] that runs the beam law on four beams at once.
//!
//! `F4` is `wide::f64x4`: explicit vector instructions, two 128-bit SSE2 ones per operation
//! in portable x86-64 code, and the force stage is compiled a second time with AVX2 enabled
//! and chosen at run time (`dem::forces`). Every lane does exactly the IEEE operations that
//! the `f64` law does, in the same order: nothing here fuses a multiply and an add, negation
//! flips the sign bit, and `+ − × ÷ √` are correctly rounded in every instruction set. So a
//! beam computed in a lane is bit for bit the beam computed alone, whichever copy runs and
//! wherever a thread's share of beams begins.

use super::beam_law::{BeamStiffness, Stiffness};
use super::real::{Q, Real, V3};
use glam::{DQuat, DVec3};
use std::ops::{Add, Div, Mul, Neg, Sub};
use wide::{CmpLt, f64x4};

/// Number of lanes.
pub const LANES: usize = 4;

/// The width in bits of the vector instructions the step's lanes run on this machine: 256
/// with AVX2 (`dem::avx`), else 128 (SSE2, or the target's portable code).
pub fn simd_width() -> u32 {
    if avx2() { 256 } else { 128 }
}

/// Whether the CPU has AVX2 (the answer is cached by the standard library).
#[inline]
pub(crate) fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Four lanes of `f64` that the force stage can gather beams into and read loads out of, and
/// the element passes load four consecutive elements into.
pub trait Lanes4: Real + Mul<f64, Output = Self> + From<f64> {
    /// Lane `k` from `f(k)`.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// The four lanes.
    fn lanes(self) -> [f64; LANES];

    /// `s[0..4]`, one per lane.
    #[inline(always)]
    fn load(s: &[f64]) -> Self {
        Self::from_fn(|n| s[n])
    }
    /// `v[0..4]`, one vector per lane.
    #[inline(always)]
    fn load_v3(v: &[DVec3]) -> V3<Self> {
        Self::gather_v3(&v[..LANES], [0, 1, 2, 3])
    }
    /// `q[0..4]`, one quaternion per lane.
    #[inline(always)]
    fn load_q(q: &[DQuat]) -> Q<Self> {
        Self::gather_q(&q[..LANES], [0, 1, 2, 3])
    }
    /// `v[idx[n]]` in lane n.
    #[inline(always)]
    fn gather_v3(v: &[DVec3], idx: [usize; LANES]) -> V3<Self> {
        V3::new(
            Self::from_fn(|n| v[idx[n]].x),
            Self::from_fn(|n| v[idx[n]].y),
            Self::from_fn(|n| v[idx[n]].z),
        )
    }
    /// `q[idx[n]]` in lane n.
    #[inline(always)]
    fn gather_q(q: &[DQuat], idx: [usize; LANES]) -> Q<Self> {
        Q {
            v: V3::new(
                Self::from_fn(|n| q[idx[n]].x),
                Self::from_fn(|n| q[idx[n]].y),
                Self::from_fn(|n| q[idx[n]].z),
            ),
            w: Self::from_fn(|n| q[idx[n]].w),
        }
    }
    /// The constants of beams `s[0..4]`, one beam per lane.
    #[inline(always)]
    fn load_stiffness(s: &[BeamStiffness]) -> Stiffness<Self> {
        Stiffness {
            k_axial: Self::from_fn(|n| s[n].k_axial),
            k_bend: Self::from_fn(|n| s[n].k_bend),
            k_torsion: Self::from_fn(|n| s[n].k_torsion),
            l0: Self::from_fn(|n| s[n].l0),
        }
    }
    /// Writes lane `n` of `x` to `out[n]`, n < 4.
    #[inline(always)]
    fn store_v3(x: V3<Self>, out: &mut [DVec3]) {
        let (a, b, c) = (x.x.lanes(), x.y.lanes(), x.z.lanes());
        for (n, o) in out[..LANES].iter_mut().enumerate() {
            *o = DVec3::new(a[n], b[n], c[n]);
        }
    }
    /// Writes lane `n` of `q` to `out[n]`, n < 4.
    #[inline(always)]
    fn store_q(q: Q<Self>, out: &mut [DQuat]) {
        let (a, b, c, d) = (q.v.x.lanes(), q.v.y.lanes(), q.v.z.lanes(), q.w.lanes());
        for (n, o) in out[..LANES].iter_mut().enumerate() {
            *o = DQuat::from_xyzw(a[n], b[n], c[n], d[n]);
        }
    }
}

impl Lanes4 for F4 {
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Self(f64x4::new(std::array::from_fn(f)))
    }
    #[inline(always)]
    fn lanes(self) -> [f64; LANES] {
        self.0.to_array()
    }
}

/// Four `f64`, one per beam of a batch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct F4(pub f64x4);

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for F4 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                Self(self.0 $op o.0)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Mul<f64> for F4 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: f64) -> Self {
        Self(self.0 * f64x4::splat(s))
    }
}

impl Neg for F4 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self(self.0 ^ f64x4::splat(-0.0))
    }
}

impl From<f64> for F4 {
    #[inline(always)]
    fn from(v: f64) -> Self {
        Self(f64x4::splat(v))
    }
}

impl Real for F4 {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        Self(f64x4::splat(v))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Self(self.0.sqrt())
    }
    #[inline(always)]
    fn sign(self) -> Self {
        let negative = self.0.cmp_lt(f64x4::ZERO);
        Self(negative.blend(f64x4::splat(-1.0), f64x4::ONE))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Self(self.0.abs())
    }
    #[inline(always)]
    fn any_below(self, limit: f64) -> bool {
        self.0.cmp_lt(f64x4::splat(limit)).any()
    }
    #[inline(always)]
    fn all_below(self, limit: f64) -> bool {
        self.0.cmp_lt(f64x4::splat(limit)).all()
    }
    #[inline(always)]
    fn where_below(self, limit: f64, below: Self, other: Self) -> Self {
        Self(self.0.cmp_lt(f64x4::splat(limit)).blend(below.0, other.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_by_hand() {
        let f4 = |v: [f64; 4]| F4(f64x4::new(v));
        let bits = |x: F4| x.lanes().map(f64::to_bits);
        let a = f4([1.0, -2.0, 4.0, -0.0]);
        let b = f4([2.0, 2.0, 0.5, 1.0]);
        assert_eq!((a + b).lanes(), [3.0, 0.0, 4.5, 1.0]);
        assert_eq!((a - b).lanes(), [-1.0, -4.0, 3.5, -1.0]);
        assert_eq!(bits(a * b), [2.0, -4.0, 2.0, -0.0].map(f64::to_bits));
        assert_eq!((a / b).lanes(), [0.5, -1.0, 8.0, -0.0]);
        assert_eq!((a * 3.0).lanes(), [3.0, -6.0, 12.0, -0.0]);
        // Negation flips the sign bit, zeros included (as `-x` does on one f64).
        assert_eq!(bits(-a), [-1.0, 2.0, -4.0, 0.0].map(f64::to_bits));
        assert_eq!(f4([4.0, 9.0, 0.25, 2.0]).sqrt().lanes(), [2.0, 3.0, 0.5, 2f64.sqrt()]);
        // −0 is not negative, as in the scalar law's `w >= 0` test.
        assert_eq!(a.sign().lanes(), [1.0, -1.0, 1.0, 1.0]);
        assert!(a.any_below(-1.0) && !a.any_below(-2.0));
        assert!(a.all_below(4.5) && !a.all_below(4.0) && !f4([0.0, 0.0, f64::NAN, 0.0]).all_below(1.0));
        assert_eq!(bits(a.abs()), [1.0, 2.0, 4.0, 0.0].map(f64::to_bits));
        assert_eq!(a.where_below(0.0, b, F4::cst(7.0)).lanes(), [7.0, 2.0, 7.0, 7.0]);
        assert_eq!(F4::from_fn(|k| k as f64).lanes(), [0.0, 1.0, 2.0, 3.0]);
    }
}
