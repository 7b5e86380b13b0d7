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
//! compiler unrolls and vectorises. One pass of the analytic RNEA
//! derivatives over nine directions took 51 us against 115 us over
//! `DualSVec64<9>` (planar biped, 2026-12-22, `BENCHMARKS.md`). The
//! arithmetic is written in num_dual's order (the product rule as
//! `a' b + b' a`, the quotient as `(a' b - b' a) / b / b`): the two agree
//! to rounding (`tests/dual.rs`), and the planner's objective and
//! iteration counts did not change when it moved from one to the other.
//!
//! Comparisons, `max`, `min`, `abs` and the like act on the real part and
//! carry the derivative of the branch taken, as everywhere in forward-mode
//! differentiation. `traits.rs` holds the traits nalgebra asks of a scalar,
//! `elementary.rs` its functions.

mod elementary;
mod traits;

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

    /// The input seeded along direction `k` (`k < N`) with unit derivative.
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
