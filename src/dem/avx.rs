//! The step's lane code — the force stage and both element passes — compiled for 256-bit AVX
//! registers, chosen at run time where the CPU has AVX2 (`dem::kernels`).
//!
//! `A4` is four `f64` in one AVX register. It is private to this module and made only inside
//! the `#[target_feature(enable = "avx2")]` entries below, which the callers enter once AVX2
//! was detected: that is what makes the intrinsics in its methods sound to call. Its
//! arithmetic is that of `lanes::F4` (no fused multiply-add, negation flips the sign bit), so
//! both copies give the same bits; its loads and stores of four consecutive elements are
//! transposes in registers instead of lane-by-lane inserts.

use super::beams::BeamSet;
use super::elements::ElementSet;
use super::forces::{Load3, loads_into};
use super::lanes::{LANES, Lanes4};
use super::passes::{Bad, Body, Kick, Kicked, Moving, first_half_in, second_half_in};
use super::real::{Q, Real, V3};
use glam::{DQuat, DVec3};
use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

// The transposes read and write glam's vectors as packed f64: x, y, z (and w) in order.
const _: () = assert!(size_of::<DVec3>() == 3 * 8 && size_of::<DQuat>() == 4 * 8);

/// Four `f64` in one AVX register (see the module's note on soundness).
#[derive(Clone, Copy, Debug)]
struct A4(__m256d);

macro_rules! op {
    ($tr:ident, $f:ident, $intr:ident) => {
        impl $tr for A4 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                // SAFETY: see `A4`.
                Self(unsafe { $intr(self.0, o.0) })
            }
        }
    };
}
op!(Add, add, _mm256_add_pd);
op!(Sub, sub, _mm256_sub_pd);
op!(Mul, mul, _mm256_mul_pd);
op!(Div, div, _mm256_div_pd);

impl Mul<f64> for A4 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: f64) -> Self {
        self * Self::from(s)
    }
}

impl Neg for A4 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        // SAFETY: see `A4`.
        Self(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
    }
}

impl From<f64> for A4 {
    #[inline(always)]
    fn from(v: f64) -> Self {
        // SAFETY: see `A4`.
        Self(unsafe { _mm256_set1_pd(v) })
    }
}

impl A4 {
    #[inline(always)]
    fn below(self, limit: f64) -> __m256d {
        // SAFETY: see `A4`.
        unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, _mm256_set1_pd(limit)) }
    }
}

impl Real for A4 {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        Self::from(v)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: see `A4`.
        Self(unsafe { _mm256_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn sign(self) -> Self {
        self.where_below(0.0, Self::from(-1.0), Self::from(1.0))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        // SAFETY: see `A4`.
        Self(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
    }
    #[inline(always)]
    fn any_below(self, limit: f64) -> bool {
        // SAFETY: see `A4`.
        unsafe { _mm256_movemask_pd(self.below(limit)) != 0 }
    }
    #[inline(always)]
    fn all_below(self, limit: f64) -> bool {
        // SAFETY: see `A4`.
        unsafe { _mm256_movemask_pd(self.below(limit)) == 0b1111 }
    }
    #[inline(always)]
    fn where_below(self, limit: f64, below: Self, other: Self) -> Self {
        // SAFETY: see `A4`.
        Self(unsafe { _mm256_blendv_pd(other.0, below.0, self.below(limit)) })
    }
}

/// Rows `r0..r3` as columns: the 4×4 transpose.
#[inline(always)]
fn transpose(r: [__m256d; 4]) -> [__m256d; 4] {
    // SAFETY: see `A4` (called only on its behalf).
    unsafe {
        let t0 = _mm256_unpacklo_pd(r[0], r[1]); // a0 b0 a2 b2
        let t1 = _mm256_unpackhi_pd(r[0], r[1]); // a1 b1 a3 b3
        let t2 = _mm256_unpacklo_pd(r[2], r[3]); // c0 d0 c2 d2
        let t3 = _mm256_unpackhi_pd(r[2], r[3]); // c1 d1 c3 d3
        [
            _mm256_permute2f128_pd::<0x20>(t0, t2),
            _mm256_permute2f128_pd::<0x20>(t1, t3),
            _mm256_permute2f128_pd::<0x31>(t0, t2),
            _mm256_permute2f128_pd::<0x31>(t1, t3),
        ]
    }
}

impl Lanes4 for A4 {
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        let v: [f64; LANES] = std::array::from_fn(f);
        // SAFETY: see `A4`; the read is of four f64 in bounds.
        Self(unsafe { _mm256_loadu_pd(v.as_ptr()) })
    }
    #[inline(always)]
    fn lanes(self) -> [f64; LANES] {
        let mut v = [0.0; LANES];
        // SAFETY: see `A4`; the write is of four f64 in bounds.
        unsafe { _mm256_storeu_pd(v.as_mut_ptr(), self.0) };
        v
    }
    #[inline(always)]
    fn load(s: &[f64]) -> Self {
        let s = &s[..LANES];
        // SAFETY: see `A4`; the read is of four f64 in bounds.
        Self(unsafe { _mm256_loadu_pd(s.as_ptr()) })
    }
    #[inline(always)]
    fn load_v3(v: &[DVec3]) -> V3<Self> {
        let p = v[..LANES].as_ptr() as *const f64;
        // SAFETY: see `A4`; the twelve f64 of four DVec3 are read, p[0..4], p[3..7],
        // p[6..10] and p[8..12], all in bounds.
        let [x, y, z, _] = unsafe {
            transpose([
                _mm256_loadu_pd(p),
                _mm256_loadu_pd(p.add(3)),
                _mm256_loadu_pd(p.add(6)),
                // z2 x3 y3 z3 → x3 y3 z3 z2
                _mm256_permute4x64_pd::<0b00_11_10_01>(_mm256_loadu_pd(p.add(8))),
            ])
        };
        V3::new(Self(x), Self(y), Self(z))
    }
    #[inline(always)]
    fn load_q(q: &[DQuat]) -> Q<Self> {
        let p = q[..LANES].as_ptr() as *const f64;
        // SAFETY: see `A4`; the sixteen f64 of four DQuat are read, in bounds.
        let [x, y, z, w] = unsafe {
            transpose([
                _mm256_loadu_pd(p),
                _mm256_loadu_pd(p.add(4)),
                _mm256_loadu_pd(p.add(8)),
                _mm256_loadu_pd(p.add(12)),
            ])
        };
        Q {
            v: V3::new(Self(x), Self(y), Self(z)),
            w: Self(w),
        }
    }
    #[inline(always)]
    fn store_v3(x: V3<Self>, out: &mut [DVec3]) {
        let p = out[..LANES].as_mut_ptr() as *mut f64;
        // SAFETY: see `A4`; rows x y z z go to p[0..4], p[3..7] and p[6..10], each
        // overwriting the last f64 of the one before, and the last row's x y z to
        // p[9..12]: all in bounds, and p[12] is not touched.
        unsafe {
            let [r0, r1, r2, r3] = transpose([x.x.0, x.y.0, x.z.0, x.z.0]);
            _mm256_storeu_pd(p, r0);
            _mm256_storeu_pd(p.add(3), r1);
            _mm256_storeu_pd(p.add(6), r2);
            _mm_storeu_pd(p.add(9), _mm256_castpd256_pd128(r3));
            _mm_store_sd(p.add(11), _mm256_extractf128_pd::<1>(r3));
        }
    }
    #[inline(always)]
    fn store_q(q: Q<Self>, out: &mut [DQuat]) {
        let p = out[..LANES].as_mut_ptr() as *mut f64;
        // SAFETY: see `A4`; the sixteen f64 of four DQuat are written, in bounds.
        unsafe {
            let rows = transpose([q.v.x.0, q.v.y.0, q.v.z.0, q.w.0]);
            for (n, r) in rows.into_iter().enumerate() {
                _mm256_storeu_pd(p.add(4 * n), r);
            }
        }
    }
}

/// [`super::kernels::beam_loads`]'s work on a chunk, on AVX registers.
#[target_feature(enable = "avx2")]
pub(super) fn loads(e: &ElementSet, b: &BeamSet, first: usize, out: &mut [Load3]) {
    loads_into::<A4>(e, b, first, out);
}

/// [`super::kernels::first_half`] on AVX registers.
#[target_feature(enable = "avx2")]
pub(super) fn first_half(m: Moving, body: Body, kick: Kick) -> f64 {
    first_half_in::<A4>(m, body, kick)
}

/// [`super::kernels::second_half`] on AVX registers.
#[target_feature(enable = "avx2")]
pub(super) fn second_half(k: Kicked, body: Body, kick: Kick) -> (f64, Bad) {
    second_half_in::<A4>(k, body, kick)
}
