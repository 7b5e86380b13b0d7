//! Forward-mode dual numbers of a fixed width: `re + sum_k eps_k e_k`.
//!
//! The algorithms are generic over [`Scalar`](crate::spatial::Scalar), so
//! running them on `Dual<N>` seeded along `N` directions gives their
//! directional derivatives along all of them in one pass. The planner's
//! Hessian does exactly that (nine directions over the analytic RNEA
//! derivatives), and its time is mostly dual arithmetic.
//!
//! Why not `num_dual::DualSVec64<N>`, which the tests still use as the
//! independent cross-check: its derivative part is an `Option` of a
//! nalgebra vector, so every operation branches on it and goes through
//! nalgebra's generic loops, and a value is 88 bytes for nine directions.
//! Here the part is a plain array, always present, whose loops the
//! compiler unrolls and vectorises: a chain of cross products ran three to
//! five times faster than over `DualSVec64<9>` (measured, 2026-12-22, in
//! `BENCHMARKS.md`). The arithmetic is written in the same order as
//! num_dual's (the product rule as `a' b + b' a`, the quotient as
//! `(a' b - b' a) / b / b`), so the two give the same values up to the
//! sign of zero, where num_dual skips an absent part.
//!
//! Comparisons, `max`, `min`, `abs` and the like act on the real part and
//! carry the derivative of the branch taken, as everywhere in forward-mode
//! differentiation.

use approx::{AbsDiffEq, RelativeEq, UlpsEq};
use nalgebra::{ComplexField, Field, RealField, SimdValue};
use num_traits::{FromPrimitive, Num, One, Signed, Zero};
use simba::scalar::SubsetOf;
use std::fmt;
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

/// A value and its derivatives along `N` directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<const N: usize> {
    pub re: f64,
    pub eps: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// A constant: no derivative.
    #[inline(always)]
    pub const fn constant(re: f64) -> Self {
        Self { re, eps: [0.0; N] }
    }

    /// The input seeded along direction `k` with unit derivative.
    #[inline]
    pub fn seeded(re: f64, k: usize) -> Self {
        let mut eps = [0.0; N];
        eps[k] = 1.0;
        Self { re, eps }
    }

    /// `f(self)` for `f(re) = f0` and `f'(re) = f1`.
    #[inline(always)]
    fn chain(&self, f0: f64, f1: f64) -> Self {
        Self {
            re: f0,
            eps: self.eps.map(|e| e * f1),
        }
    }

    #[inline(always)]
    fn zip(a: &[f64; N], b: &[f64; N], f: impl Fn(f64, f64) -> f64) -> [f64; N] {
        std::array::from_fn(|k| f(a[k], b[k]))
    }
}

impl<const N: usize> Default for Dual<N> {
    fn default() -> Self {
        Self::constant(0.0)
    }
}

impl<const N: usize> fmt::Display for Dual<N> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} + {:?}ε", self.re, self.eps)
    }
}

impl<const N: usize> PartialOrd for Dual<N> {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        self.re.partial_cmp(&other.re)
    }
}

// ---- arithmetic ----
//
// The product, quotient and remainder rules use the other operations on
// the parts (clippy's `suspicious_arithmetic_impl` is allowed there).

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self {
            re: self.re + o.re,
            eps: Self::zip(&self.eps, &o.eps, |a, b| a + b),
        }
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self {
            re: self.re - o.re,
            eps: Self::zip(&self.eps, &o.eps, |a, b| a - b),
        }
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline(always)]
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn mul(self, o: Self) -> Self {
        Self {
            re: self.re * o.re,
            eps: Self::zip(&self.eps, &o.eps, |a, b| a * o.re + b * self.re),
        }
    }
}

impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline(always)]
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn div(self, o: Self) -> Self {
        let inv = o.re.recip();
        Self {
            re: self.re * inv,
            eps: Self::zip(&self.eps, &o.eps, |a, b| {
                (a * o.re - b * self.re) * inv * inv
            }),
        }
    }
}

/// The remainder of the real parts; its derivative is the dividend's
/// minus the divisor's times the (locally constant) quotient.
impl<const N: usize> Rem for Dual<N> {
    type Output = Self;
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn rem(self, o: Self) -> Self {
        let q = (self.re / o.re).trunc();
        Self {
            re: self.re % o.re,
            eps: Self::zip(&self.eps, &o.eps, |a, b| a - q * b),
        }
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self {
            re: -self.re,
            eps: self.eps.map(|e| -e),
        }
    }
}

macro_rules! assign_ops {
    ($($trait:ident $method:ident $op:tt),*) => {$(
        impl<const N: usize> $trait for Dual<N> {
            #[inline(always)]
            fn $method(&mut self, o: Self) {
                *self = *self $op o;
            }
        }
    )*};
}
assign_ops!(AddAssign add_assign +, SubAssign sub_assign -, MulAssign mul_assign *,
    DivAssign div_assign /, RemAssign rem_assign %);

// ---- num-traits ----

impl<const N: usize> Zero for Dual<N> {
    fn zero() -> Self {
        Self::constant(0.0)
    }
    fn is_zero(&self) -> bool {
        self.re == 0.0 && self.eps.iter().all(|e| *e == 0.0)
    }
}

impl<const N: usize> One for Dual<N> {
    fn one() -> Self {
        Self::constant(1.0)
    }
}

impl<const N: usize> Num for Dual<N> {
    type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;
    fn from_str_radix(s: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        f64::from_str_radix(s, radix).map(Self::constant)
    }
}

impl<const N: usize> FromPrimitive for Dual<N> {
    fn from_i64(n: i64) -> Option<Self> {
        f64::from_i64(n).map(Self::constant)
    }
    fn from_u64(n: u64) -> Option<Self> {
        f64::from_u64(n).map(Self::constant)
    }
    fn from_f64(n: f64) -> Option<Self> {
        Some(Self::constant(n))
    }
}

impl<const N: usize> Signed for Dual<N> {
    fn abs(&self) -> Self {
        if Signed::is_positive(&self.re) {
            *self
        } else {
            -*self
        }
    }
    fn abs_sub(&self, other: &Self) -> Self {
        if self.re > other.re {
            *self - *other
        } else {
            Self::zero()
        }
    }
    fn signum(&self) -> Self {
        Self::constant(self.re.signum())
    }
    fn is_positive(&self) -> bool {
        Signed::is_positive(&self.re)
    }
    fn is_negative(&self) -> bool {
        Signed::is_negative(&self.re)
    }
}

// ---- approx (on the real part) ----

impl<const N: usize> AbsDiffEq for Dual<N> {
    type Epsilon = Self;
    fn default_epsilon() -> Self {
        Self::constant(f64::default_epsilon())
    }
    fn abs_diff_eq(&self, other: &Self, epsilon: Self) -> bool {
        self.re.abs_diff_eq(&other.re, epsilon.re)
    }
}

impl<const N: usize> RelativeEq for Dual<N> {
    fn default_max_relative() -> Self {
        Self::constant(f64::default_max_relative())
    }
    fn relative_eq(&self, other: &Self, epsilon: Self, max_relative: Self) -> bool {
        self.re.relative_eq(&other.re, epsilon.re, max_relative.re)
    }
}

impl<const N: usize> UlpsEq for Dual<N> {
    fn default_max_ulps() -> u32 {
        f64::default_max_ulps()
    }
    fn ulps_eq(&self, other: &Self, epsilon: Self, max_ulps: u32) -> bool {
        self.re.ulps_eq(&other.re, epsilon.re, max_ulps)
    }
}

// ---- simba: a scalar of one lane, and its embeddings ----

impl<const N: usize> SimdValue for Dual<N> {
    const LANES: usize = 1;
    type Element = Self;
    type SimdBool = bool;
    fn splat(val: Self) -> Self {
        val
    }
    fn extract(&self, _: usize) -> Self {
        *self
    }
    unsafe fn extract_unchecked(&self, _: usize) -> Self {
        *self
    }
    fn replace(&mut self, _: usize, val: Self) {
        *self = val;
    }
    unsafe fn replace_unchecked(&mut self, _: usize, val: Self) {
        *self = val;
    }
    fn select(self, cond: bool, other: Self) -> Self {
        if cond { self } else { other }
    }
}

impl<const N: usize> Field for Dual<N> {}

impl<const N: usize> SubsetOf<Dual<N>> for Dual<N> {
    fn to_superset(&self) -> Self {
        *self
    }
    fn from_superset_unchecked(element: &Self) -> Self {
        *element
    }
    fn is_in_subset(_: &Self) -> bool {
        true
    }
}

macro_rules! float_subset {
    ($($t:ty),*) => {$(
        /// A float is a constant dual number; a dual number is a float when
        /// it has no derivative.
        impl<const N: usize> SubsetOf<Dual<N>> for $t {
            fn to_superset(&self) -> Dual<N> {
                Dual::constant(*self as f64)
            }
            fn from_superset_unchecked(element: &Dual<N>) -> Self {
                element.re as $t
            }
            fn is_in_subset(element: &Dual<N>) -> bool {
                element.eps.iter().all(|e| *e == 0.0)
            }
        }
    )*};
}
float_subset!(f32, f64);

// ---- the elementary functions ----

impl<const N: usize> ComplexField for Dual<N> {
    type RealField = Self;

    fn from_real(re: Self) -> Self {
        re
    }
    fn real(self) -> Self {
        self
    }
    fn imaginary(self) -> Self {
        Self::zero()
    }
    fn modulus(self) -> Self {
        Signed::abs(&self)
    }
    fn modulus_squared(self) -> Self {
        self * self
    }
    fn argument(self) -> Self {
        if self.re >= 0.0 {
            Self::zero()
        } else {
            Self::constant(std::f64::consts::PI)
        }
    }
    fn norm1(self) -> Self {
        Signed::abs(&self)
    }
    fn scale(self, factor: Self) -> Self {
        self * factor
    }
    fn unscale(self, factor: Self) -> Self {
        self / factor
    }
    fn floor(self) -> Self {
        Self::constant(self.re.floor())
    }
    fn ceil(self) -> Self {
        Self::constant(self.re.ceil())
    }
    fn round(self) -> Self {
        Self::constant(self.re.round())
    }
    fn trunc(self) -> Self {
        Self::constant(self.re.trunc())
    }
    fn fract(self) -> Self {
        Self {
            re: self.re.fract(),
            eps: self.eps,
        }
    }
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
    fn abs(self) -> Self {
        Signed::abs(&self)
    }
    fn hypot(self, other: Self) -> Self {
        (self * self + other * other).sqrt()
    }
    fn recip(self) -> Self {
        let rec = self.re.recip();
        self.chain(rec, -rec * rec)
    }
    fn conjugate(self) -> Self {
        self
    }
    fn sin(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(s, c)
    }
    fn cos(self) -> Self {
        let (s, c) = self.re.sin_cos();
        self.chain(c, -s)
    }
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
    fn tan(self) -> Self {
        let (s, c) = self.sin_cos();
        s / c
    }
    fn asin(self) -> Self {
        self.chain(self.re.asin(), (1.0 - self.re * self.re).sqrt().recip())
    }
    fn acos(self) -> Self {
        self.chain(self.re.acos(), -(1.0 - self.re * self.re).sqrt().recip())
    }
    fn atan(self) -> Self {
        self.chain(self.re.atan(), (1.0 + self.re * self.re).recip())
    }
    fn sinh(self) -> Self {
        self.chain(self.re.sinh(), self.re.cosh())
    }
    fn cosh(self) -> Self {
        self.chain(self.re.cosh(), self.re.sinh())
    }
    fn tanh(self) -> Self {
        let t = self.re.tanh();
        self.chain(t, 1.0 - t * t)
    }
    fn asinh(self) -> Self {
        self.chain(self.re.asinh(), (self.re * self.re + 1.0).sqrt().recip())
    }
    fn acosh(self) -> Self {
        self.chain(self.re.acosh(), (self.re * self.re - 1.0).sqrt().recip())
    }
    fn atanh(self) -> Self {
        self.chain(self.re.atanh(), (1.0 - self.re * self.re).recip())
    }
    fn log(self, base: Self) -> Self {
        self.ln() / base.ln()
    }
    fn log2(self) -> Self {
        self.chain(self.re.log2(), (self.re * std::f64::consts::LN_2).recip())
    }
    fn log10(self) -> Self {
        self.chain(self.re.log10(), (self.re * std::f64::consts::LN_10).recip())
    }
    fn ln(self) -> Self {
        self.chain(self.re.ln(), self.re.recip())
    }
    fn ln_1p(self) -> Self {
        self.chain(self.re.ln_1p(), (1.0 + self.re).recip())
    }
    fn sqrt(self) -> Self {
        let rec = self.re.recip();
        let f0 = self.re.sqrt();
        self.chain(f0, f0 * rec * 0.5)
    }
    fn exp(self) -> Self {
        let f = self.re.exp();
        self.chain(f, f)
    }
    fn exp2(self) -> Self {
        let f = self.re.exp2();
        self.chain(f, f * std::f64::consts::LN_2)
    }
    fn exp_m1(self) -> Self {
        self.chain(self.re.exp_m1(), self.re.exp())
    }
    fn powi(self, n: i32) -> Self {
        match n {
            0 => Self::one(),
            1 => self,
            2 => self * self,
            _ => {
                let pow3 = self.re.powi(n - 3);
                let f0 = pow3 * self.re * self.re * self.re;
                self.chain(f0, pow3 * self.re * self.re * f64::from(n))
            }
        }
    }
    /// `self^n` for a dual exponent: `exp(n ln self)`, the real part
    /// exact.
    fn powf(self, n: Self) -> Self {
        if n.eps.iter().all(|e| *e == 0.0) {
            let f0 = self.re.powf(n.re);
            if n.re == 0.0 {
                return Self::one();
            }
            return self.chain(f0, n.re * self.re.powf(n.re - 1.0));
        }
        let mut r = (n * self.ln()).exp();
        r.re = self.re.powf(n.re);
        r
    }
    fn powc(self, n: Self) -> Self {
        self.powf(n)
    }
    fn cbrt(self) -> Self {
        let f0 = self.re.cbrt();
        self.chain(f0, f0 * self.re.recip() / 3.0)
    }
    fn is_finite(&self) -> bool {
        self.re.is_finite() && self.eps.iter().all(|e| e.is_finite())
    }
    fn try_sqrt(self) -> Option<Self> {
        (self.re >= 0.0).then(|| self.sqrt())
    }
}

impl<const N: usize> RealField for Dual<N> {
    fn is_sign_positive(&self) -> bool {
        self.re.is_sign_positive()
    }
    fn is_sign_negative(&self) -> bool {
        self.re.is_sign_negative()
    }
    fn copysign(self, sign: Self) -> Self {
        if self.re.is_sign_negative() == sign.re.is_sign_negative() {
            self
        } else {
            -self
        }
    }
    fn max(self, other: Self) -> Self {
        if other.re > self.re { other } else { self }
    }
    fn min(self, other: Self) -> Self {
        if other.re < self.re { other } else { self }
    }
    fn clamp(self, min: Self, max: Self) -> Self {
        RealField::min(RealField::max(self, min), max)
    }
    /// `atan(self / other)` differentiated, the real part in the right
    /// quadrant.
    fn atan2(self, other: Self) -> Self {
        let mut r = (self / other).atan();
        r.re = self.re.atan2(other.re);
        r
    }
    fn min_value() -> Option<Self> {
        Some(Self::constant(f64::MIN))
    }
    fn max_value() -> Option<Self> {
        Some(Self::constant(f64::MAX))
    }
    fn pi() -> Self {
        Self::constant(std::f64::consts::PI)
    }
    fn two_pi() -> Self {
        Self::constant(std::f64::consts::TAU)
    }
    fn frac_pi_2() -> Self {
        Self::constant(std::f64::consts::FRAC_PI_2)
    }
    fn frac_pi_3() -> Self {
        Self::constant(std::f64::consts::FRAC_PI_3)
    }
    fn frac_pi_4() -> Self {
        Self::constant(std::f64::consts::FRAC_PI_4)
    }
    fn frac_pi_6() -> Self {
        Self::constant(std::f64::consts::FRAC_PI_6)
    }
    fn frac_pi_8() -> Self {
        Self::constant(std::f64::consts::FRAC_PI_8)
    }
    fn frac_1_pi() -> Self {
        Self::constant(std::f64::consts::FRAC_1_PI)
    }
    fn frac_2_pi() -> Self {
        Self::constant(std::f64::consts::FRAC_2_PI)
    }
    fn frac_2_sqrt_pi() -> Self {
        Self::constant(std::f64::consts::FRAC_2_SQRT_PI)
    }
    fn e() -> Self {
        Self::constant(std::f64::consts::E)
    }
    fn log2_e() -> Self {
        Self::constant(std::f64::consts::LOG2_E)
    }
    fn log10_e() -> Self {
        Self::constant(std::f64::consts::LOG10_E)
    }
    fn ln_2() -> Self {
        Self::constant(std::f64::consts::LN_2)
    }
    fn ln_10() -> Self {
        Self::constant(std::f64::consts::LN_10)
    }
}
