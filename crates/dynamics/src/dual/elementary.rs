//! The elementary functions (`ComplexField`, `RealField`) by the chain
//! rule; those the algorithms call (`sqrt`, `sin_cos`, `recip`, `powi`)
//! with their derivatives in the form num_dual writes them.

use super::Dual;
use nalgebra::{ComplexField, RealField};
use num_traits::{One, Signed, Zero};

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
        self.sin_cos().0
    }
    fn cos(self) -> Self {
        self.sin_cos().1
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
            if n.re == 0.0 {
                return Self::one();
            }
            return self.chain(self.re.powf(n.re), n.re * self.re.powf(n.re - 1.0));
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
