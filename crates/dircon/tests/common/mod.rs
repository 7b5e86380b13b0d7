//! Test support: small dense problems written once as generic formulas,
//! with exact first and second derivatives from a forward-mode hyper-dual
//! number (value, gradient, Hessian), so that every Hock-Schittkowski
//! problem gets its exact Hessian of the Lagrangian without hand-written
//! derivatives.
#![allow(dead_code)]

use std::ops::{Add, Div, Mul, Neg, Sub};

use dircon::sqp::Nlp;

/// Largest number of variables of a problem written with [`Hd`].
pub const MAX_N: usize = 12;

/// A number carrying its gradient and Hessian with respect to up to
/// [`MAX_N`] variables.
#[derive(Clone, Copy, Debug)]
pub struct Hd {
    pub v: f64,
    pub g: [f64; MAX_N],
    pub h: [[f64; MAX_N]; MAX_N],
}

impl Hd {
    pub fn constant(v: f64) -> Self {
        Self {
            v,
            g: [0.0; MAX_N],
            h: [[0.0; MAX_N]; MAX_N],
        }
    }
    pub fn variable(v: f64, index: usize) -> Self {
        let mut x = Self::constant(v);
        x.g[index] = 1.0;
        x
    }
    /// `f(self)` given `f`, `f'` and `f''` at the value.
    fn chain(self, f: f64, df: f64, d2f: f64) -> Self {
        let mut out = Self::constant(f);
        for i in 0..MAX_N {
            out.g[i] = df * self.g[i];
            for j in 0..MAX_N {
                out.h[i][j] = df * self.h[i][j] + d2f * self.g[i] * self.g[j];
            }
        }
        out
    }
}

/// What the problem formulas may use.
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    fn val(self) -> f64;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn exp(self) -> Self;
    fn ln(self) -> Self;
    fn sqrt(self) -> Self;
    fn powi(self, n: i32) -> Self;
}

impl Scalar for f64 {
    fn val(self) -> f64 {
        self
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
    fn exp(self) -> Self {
        f64::exp(self)
    }
    fn ln(self) -> Self {
        f64::ln(self)
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn powi(self, n: i32) -> Self {
        f64::powi(self, n)
    }
}

impl Add for Hd {
    type Output = Hd;
    fn add(mut self, o: Hd) -> Hd {
        self.v += o.v;
        for i in 0..MAX_N {
            self.g[i] += o.g[i];
            for j in 0..MAX_N {
                self.h[i][j] += o.h[i][j];
            }
        }
        self
    }
}
impl Sub for Hd {
    type Output = Hd;
    fn sub(self, o: Hd) -> Hd {
        self + (-o)
    }
}
impl Neg for Hd {
    type Output = Hd;
    fn neg(self) -> Hd {
        self * -1.0
    }
}
impl Mul for Hd {
    type Output = Hd;
    fn mul(self, o: Hd) -> Hd {
        let mut out = Hd::constant(self.v * o.v);
        for i in 0..MAX_N {
            out.g[i] = self.v * o.g[i] + o.v * self.g[i];
            for j in 0..MAX_N {
                out.h[i][j] = self.v * o.h[i][j]
                    + o.v * self.h[i][j]
                    + self.g[i] * o.g[j]
                    + o.g[i] * self.g[j];
            }
        }
        out
    }
}
impl Div for Hd {
    type Output = Hd;
    fn div(self, o: Hd) -> Hd {
        let inv = o.chain(1.0 / o.v, -1.0 / (o.v * o.v), 2.0 / (o.v * o.v * o.v));
        self * inv
    }
}
impl Add<f64> for Hd {
    type Output = Hd;
    fn add(mut self, c: f64) -> Hd {
        self.v += c;
        self
    }
}
impl Sub<f64> for Hd {
    type Output = Hd;
    fn sub(mut self, c: f64) -> Hd {
        self.v -= c;
        self
    }
}
impl Mul<f64> for Hd {
    type Output = Hd;
    fn mul(mut self, c: f64) -> Hd {
        self.v *= c;
        for i in 0..MAX_N {
            self.g[i] *= c;
            for j in 0..MAX_N {
                self.h[i][j] *= c;
            }
        }
        self
    }
}
impl Div<f64> for Hd {
    type Output = Hd;
    fn div(self, c: f64) -> Hd {
        self * (1.0 / c)
    }
}

impl Scalar for Hd {
    fn val(self) -> f64 {
        self.v
    }
    fn sin(self) -> Self {
        self.chain(self.v.sin(), self.v.cos(), -self.v.sin())
    }
    fn cos(self) -> Self {
        self.chain(self.v.cos(), -self.v.sin(), -self.v.cos())
    }
    fn exp(self) -> Self {
        let e = self.v.exp();
        self.chain(e, e, e)
    }
    fn ln(self) -> Self {
        self.chain(self.v.ln(), 1.0 / self.v, -1.0 / (self.v * self.v))
    }
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.chain(s, 0.5 / s, -0.25 / (s * self.v))
    }
    fn powi(self, n: i32) -> Self {
        let v = self.v;
        let nf = n as f64;
        let d1 = if n == 0 { 0.0 } else { nf * v.powi(n - 1) };
        let d2 = if n <= 1 {
            0.0
        } else {
            nf * (nf - 1.0) * v.powi(n - 2)
        };
        self.chain(v.powi(n), d1, d2)
    }
}

/// A small dense problem written as generic formulas.
pub trait DenseProblem {
    fn n(&self) -> usize;
    fn m(&self) -> usize;
    fn bounds(&self) -> (Vec<f64>, Vec<f64>);
    fn constraint_bounds(&self) -> (Vec<f64>, Vec<f64>);
    fn f<T: Scalar>(&self, x: &[T]) -> T;
    fn c<T: Scalar>(&self, x: &[T]) -> Vec<T>;
}

/// Adapts a [`DenseProblem`] to [`Nlp`] with dense patterns and exact
/// derivatives.
pub struct AdNlp<D: DenseProblem> {
    pub problem: D,
    /// Give the Hessian (exact) or not (the solver then uses BFGS).
    pub with_hessian: bool,
}

impl<D: DenseProblem> AdNlp<D> {
    pub fn new(problem: D) -> Self {
        Self {
            problem,
            with_hessian: true,
        }
    }
    fn seeds(&self, z: &[f64]) -> Vec<Hd> {
        assert!(z.len() <= MAX_N);
        z.iter()
            .enumerate()
            .map(|(i, &v)| Hd::variable(v, i))
            .collect()
    }
}

impl<D: DenseProblem> Nlp for AdNlp<D> {
    fn num_variables(&self) -> usize {
        self.problem.n()
    }
    fn num_constraints(&self) -> usize {
        self.problem.m()
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        let (l, u) = self.problem.bounds();
        lower.copy_from_slice(&l);
        upper.copy_from_slice(&u);
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        let (l, u) = self.problem.constraint_bounds();
        lower.copy_from_slice(&l);
        upper.copy_from_slice(&u);
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let n = self.problem.n();
        (0..self.problem.m())
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .collect()
    }
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        if !self.with_hessian {
            return None;
        }
        let n = self.problem.n();
        Some((0..n).flat_map(|i| (0..=i).map(move |j| (i, j))).collect())
    }
    fn objective(&mut self, z: &[f64]) -> f64 {
        self.problem.f(z)
    }
    fn gradient(&mut self, z: &[f64], grad: &mut [f64]) {
        let f = self.problem.f(&self.seeds(z));
        grad.copy_from_slice(&f.g[..z.len()]);
    }
    fn constraints(&mut self, z: &[f64], c: &mut [f64]) {
        c.copy_from_slice(&self.problem.c(z));
    }
    fn jacobian_values(&mut self, z: &[f64], values: &mut [f64]) {
        let n = z.len();
        for (i, ci) in self.problem.c(&self.seeds(z)).iter().enumerate() {
            values[i * n..(i + 1) * n].copy_from_slice(&ci.g[..n]);
        }
    }
    fn hessian_values(&mut self, z: &[f64], obj_factor: f64, lambda: &[f64], values: &mut [f64]) {
        let n = z.len();
        let x = self.seeds(z);
        let mut h = self.problem.f(&x) * obj_factor;
        for (ci, &l) in self.problem.c(&x).into_iter().zip(lambda) {
            h = h + ci * l;
        }
        let mut k = 0;
        for i in 0..n {
            for j in 0..=i {
                values[k] = h.h[i][j];
                k += 1;
            }
        }
    }
}
