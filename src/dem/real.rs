//! The scalars the beam law is written over — `f64` for the time step and forward-mode dual
//! numbers (a value and its gradient) for the law's exact tangent stiffness — and the small
//! 3-vectors and quaternions over them that the law needs.
//!
//! One generic beam law serves both: `f64` compiles to the same arithmetic as hand-written
//! glam code, and `Dual<12>` carries the derivative of every intermediate with respect to the
//! twelve end displacements and rotations, so the tangent is exact to rounding (no finite
//! difference step to choose); `dem::lanes::F4` runs it on four beams at once. The law has
//! no branch on a value: the hemisphere of a quaternion is a [`Real::sign`], the shortest
//! arc's degenerate case a [`Real::where_below`], so that each lane takes its own side.

use glam::{DQuat, DVec3};
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A real number type: `f64`, a dual number, or four `f64` lanes.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
{
    /// A constant (zero derivative).
    fn cst(v: f64) -> Self;
    /// The square root.
    fn sqrt(self) -> Self;
    /// The constant −1 where the value is negative, +1 elsewhere (−0 and NaN give +1).
    fn sign(self) -> Self;
    /// The absolute value.
    fn abs(self) -> Self;
    /// Whether the value (any lane's) is below `limit`.
    fn any_below(self, limit: f64) -> bool;
    /// Whether the value (every lane's) is below `limit` (false for NaN).
    fn all_below(self, limit: f64) -> bool;
    /// `below` where the value is below `limit`, `other` elsewhere (lane by lane).
    fn where_below(self, limit: f64, below: Self, other: Self) -> Self;
}

/// A [`Real`] that is one number: its value can be read.
pub trait Scalar: Real {
    /// The value.
    fn value(self) -> f64;
}

impl Real for f64 {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn sign(self) -> Self {
        if self < 0.0 { -1.0 } else { 1.0 }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn any_below(self, limit: f64) -> bool {
        self < limit
    }
    #[inline(always)]
    fn all_below(self, limit: f64) -> bool {
        self < limit
    }
    #[inline(always)]
    fn where_below(self, limit: f64, below: Self, other: Self) -> Self {
        if self < limit { below } else { other }
    }
}

impl Scalar for f64 {
    #[inline(always)]
    fn value(self) -> f64 {
        self
    }
}

/// A dual number: a value `v` and its derivatives `d` with respect to `N` inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<const N: usize> {
    /// value
    pub v: f64,
    /// ∂value/∂input_k
    pub d: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// Input number `k` with value `v` (derivative 1 along itself).
    pub fn input(v: f64, k: usize) -> Self {
        let mut d = [0.0; N];
        d[k] = 1.0;
        Self { v, d }
    }

    #[inline(always)]
    fn map2(self, o: Self, f: impl Fn(f64, f64) -> f64) -> [f64; N] {
        std::array::from_fn(|k| f(self.d[k], o.d[k]))
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self {
            v: self.v + o.v,
            d: self.map2(o, |a, b| a + b),
        }
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self {
            v: self.v - o.v,
            d: self.map2(o, |a, b| a - b),
        }
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[allow(clippy::suspicious_arithmetic_impl)] // the product rule
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let (a, b) = (self.v, o.v);
        Self {
            v: a * b,
            d: self.map2(o, |da, db| da * b + a * db),
        }
    }
}

impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: f64) -> Self {
        Self {
            v: self.v * s,
            d: self.d.map(|x| x * s),
        }
    }
}

impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[allow(clippy::suspicious_arithmetic_impl)] // the quotient rule
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let (a, b) = (self.v, o.v);
        let inv = 1.0 / b;
        Self {
            v: a * inv,
            d: self.map2(o, |da, db| (da - a * inv * db) * inv),
        }
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}

impl<const N: usize> Real for Dual<N> {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        Self { v, d: [0.0; N] }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        let h = 0.5 / s;
        Self {
            v: s,
            d: self.d.map(|x| x * h),
        }
    }
    #[inline(always)]
    fn sign(self) -> Self {
        Self::cst(self.v.sign())
    }
    #[inline(always)]
    fn abs(self) -> Self {
        if self.v < 0.0 { -self } else { self }
    }
    #[inline(always)]
    fn any_below(self, limit: f64) -> bool {
        self.v < limit
    }
    #[inline(always)]
    fn all_below(self, limit: f64) -> bool {
        self.v < limit
    }
    #[inline(always)]
    fn where_below(self, limit: f64, below: Self, other: Self) -> Self {
        if self.v < limit { below } else { other }
    }
}

impl<const N: usize> Scalar for Dual<N> {
    #[inline(always)]
    fn value(self) -> f64 {
        self.v
    }
}

impl<const N: usize> From<f64> for Dual<N> {
    #[inline(always)]
    fn from(v: f64) -> Self {
        Self::cst(v)
    }
}

/// A 3-vector over a [`Real`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V3<T> {
    /// x
    pub x: T,
    /// y
    pub y: T,
    /// z
    pub z: T,
}

impl<T: Real> V3<T> {
    /// From components.
    #[inline(always)]
    pub fn new(x: T, y: T, z: T) -> Self {
        Self { x, y, z }
    }
    /// A constant vector.
    #[inline(always)]
    pub fn cst(v: DVec3) -> Self {
        Self::new(T::cst(v.x), T::cst(v.y), T::cst(v.z))
    }
    /// Dot product.
    #[inline(always)]
    pub fn dot(self, o: Self) -> T {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Cross product.
    #[inline(always)]
    pub fn cross(self, o: Self) -> Self {
        Self::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    /// Euclidean length.
    #[inline(always)]
    pub fn length(self) -> T {
        self.dot(self).sqrt()
    }
    /// Times a scalar.
    #[inline(always)]
    pub fn scale(self, s: T) -> Self {
        Self::new(self.x * s, self.y * s, self.z * s)
    }
}

impl<T: Scalar> V3<T> {
    /// The values.
    #[inline(always)]
    pub fn value(self) -> DVec3 {
        DVec3::new(self.x.value(), self.y.value(), self.z.value())
    }
}

impl<T: Real> Add for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<T: Real> Sub for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl<T: Real> Neg for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self::new(-self.x, -self.y, -self.z)
    }
}

/// A quaternion `w + x i + y j + z k` over a [`Real`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Q<T> {
    /// vector part
    pub v: V3<T>,
    /// scalar part
    pub w: T,
}

impl<T: Real> Q<T> {
    /// A constant quaternion.
    #[inline(always)]
    pub fn cst(q: DQuat) -> Self {
        Self {
            v: V3::new(T::cst(q.x), T::cst(q.y), T::cst(q.z)),
            w: T::cst(q.w),
        }
    }
    /// 4-dot product.
    #[inline(always)]
    pub fn dot(self, o: Self) -> T {
        self.v.dot(o.v) + self.w * o.w
    }
    /// Times a scalar.
    #[inline(always)]
    pub fn scale(self, s: T) -> Self {
        Self {
            v: self.v.scale(s),
            w: self.w * s,
        }
    }
    /// `below` where `key` is below `limit`, `other` elsewhere (lane by lane).
    #[inline(always)]
    pub fn where_below(key: T, limit: f64, below: Self, other: Self) -> Self {
        let pick = |a: T, b: T| key.where_below(limit, a, b);
        Self {
            v: V3::new(
                pick(below.v.x, other.v.x),
                pick(below.v.y, other.v.y),
                pick(below.v.z, other.v.z),
            ),
            w: pick(below.w, other.w),
        }
    }
    /// Scaled to unit length.
    #[inline(always)]
    pub fn normalize(self) -> Self {
        let s = T::cst(1.0) / self.dot(self).sqrt();
        Self {
            v: self.v.scale(s),
            w: self.w * s,
        }
    }
    /// `self · v · self⁻¹` for a unit quaternion.
    #[inline(always)]
    pub fn rotate(self, x: V3<T>) -> V3<T> {
        let b2 = self.v.dot(self.v);
        x.scale(self.w * self.w - b2) + self.v.scale(x.dot(self.v) * 2.0) + self.v.cross(x).scale(self.w * 2.0)
    }
    /// `self · x̂ · self⁻¹` for a unit quaternion: the first column of [`Q::matrix`], in a
    /// third of the operations of [`Q::rotate`].
    #[inline(always)]
    pub fn axis_x(self) -> V3<T> {
        let (x, y, z, w) = (self.v.x, self.v.y, self.v.z, self.w);
        let (y2, z2) = (y + y, z + z);
        V3::new(T::cst(1.0) - (y * y2 + z * z2), x * y2 + w * z2, x * z2 - w * y2)
    }
    /// The columns of the rotation matrix of a unit quaternion.
    #[inline(always)]
    pub fn matrix(self) -> [V3<T>; 3] {
        let (x, y, z, w) = (self.v.x, self.v.y, self.v.z, self.w);
        let (x2, y2, z2) = (x + x, y + y, z + z);
        let (xx, xy, xz) = (x * x2, x * y2, x * z2);
        let (yy, yz, zz) = (y * y2, y * z2, z * z2);
        let (wx, wy, wz) = (w * x2, w * y2, w * z2);
        let one = T::cst(1.0);
        [
            V3::new(one - (yy + zz), xy + wz, xz - wy),
            V3::new(xy - wz, one - (xx + zz), yz + wx),
            V3::new(xz + wy, yz - wx, one - (xx + yy)),
        ]
    }
}

impl<T: Scalar> Q<T> {
    /// The values.
    #[inline(always)]
    pub fn value(self) -> DQuat {
        DQuat::from_xyzw(self.v.x.value(), self.v.y.value(), self.v.z.value(), self.w.value())
    }
}

impl<T: Real> Add for Q<T> {
    type Output = Self;
    /// Component-wise sum.
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self {
            v: self.v + o.v,
            w: self.w + o.w,
        }
    }
}

impl<T: Real> Neg for Q<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self { v: -self.v, w: -self.w }
    }
}

impl<T: Real> Mul for Q<T> {
    type Output = Self;
    /// The Hamilton product `self · o`.
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self {
            v: o.v.scale(self.w) + self.v.scale(o.w) + self.v.cross(o.v),
            w: self.w * o.w - self.v.dot(o.v),
        }
    }
}

/// `m · v` with `m` given by its columns.
#[inline(always)]
pub fn mat_vec<T: Real>(m: &[V3<T>; 3], v: V3<T>) -> V3<T> {
    m[0].scale(v.x) + m[1].scale(v.y) + m[2].scale(v.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dual_arithmetic_by_hand() {
        // f(a, b) = a b / (a + b) + √a at a = 1, b = 3: f = 3/4 + 1,
        // ∂f/∂a = b²/(a+b)² + 1/(2√a) = 9/16 + 1/2, ∂f/∂b = a²/(a+b)² = 1/16.
        let a = Dual::<2>::input(1.0, 0);
        let b = Dual::<2>::input(3.0, 1);
        let f = a * b / (a + b) + a.sqrt();
        assert!((f.v - 1.75).abs() < 1e-15);
        assert!((f.d[0] - (9.0 / 16.0 + 0.5)).abs() < 1e-15);
        assert!((f.d[1] - 1.0 / 16.0).abs() < 1e-15);
        // (a − b)·2 and −a.
        let g = (a - b) * 2.0 - (-a);
        assert_eq!((g.v, g.d), (-3.0, [3.0, -2.0]));
    }

    #[test]
    fn vectors_and_quaternions_match_glam() {
        let (a, b) = (DVec3::new(0.3, -1.2, 2.0), DVec3::new(-0.7, 0.4, 0.9));
        let (va, vb) = (V3::<f64>::cst(a), V3::<f64>::cst(b));
        assert!((va.cross(vb).value() - a.cross(b)).length() < 1e-15);
        assert!((va.length() - a.length()).abs() < 1e-15);
        let p = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, -0.5).normalize(), 0.8);
        let q = DQuat::from_axis_angle(DVec3::new(-0.3, 0.2, 1.0).normalize(), -2.1);
        let (qp, qq) = (Q::<f64>::cst(p), Q::<f64>::cst(q));
        assert!((qp * qq).value().abs_diff_eq(p * q, 1e-15));
        assert!((qp.rotate(va).value() - p * a).length() < 1e-14);
        assert!((qp.axis_x().value() - p * DVec3::X).length() < 1e-15);
        let m = qp.matrix();
        assert!((mat_vec(&m, va).value() - glam::DMat3::from_quat(p) * a).length() < 1e-14);
        assert!(Q::<f64>::cst(p * 3.0).normalize().value().abs_diff_eq(p, 1e-15));
    }
}
