//! Cart-pole swing-up by trapezoidal direct collocation: a sparse optimal-
//! control NLP of any size, shared by `tests/optimal_control.rs` and the
//! `sqp_scaling` example (included with `#[path]`).
//!
//! Model (Kelly, "An Introduction to Trajectory Optimization", 2017): cart
//! mass 2 kg, pole mass 0.5 kg, pole length 0.5 m; the pole hangs at
//! theta = 0 and is up at theta = pi.  Task: move the cart 1 m and swing the
//! pole up in 2 s, |u| <= 20 N, |x| <= 2 m, minimising the integral of u^2.
//!
//! Variables per knot k: `[x, theta, xdot, thetadot, u]`.  Rows per
//! interval: four trapezoidal defects.  Boundary states are fixed through
//! variable bounds (lower = upper), which exercises the solver's fixed-
//! variable rows.  Derivatives are exact: the accelerations depend on
//! (theta, thetadot, u) only, and a 3-variable hyper-dual number gives their
//! gradients and Hessians.
#![allow(dead_code)]

use dircon::sqp::Nlp;

const MC: f64 = 2.0;
const MP: f64 = 0.5;
const L: f64 = 0.5;
const G: f64 = 9.81;
const T: f64 = 2.0;
const DIST: f64 = 1.0;
const UMAX: f64 = 20.0;
const XMAX: f64 = 2.0;

/// Value, gradient and Hessian with respect to (theta, thetadot, u).
#[derive(Clone, Copy, Debug)]
struct D3 {
    v: f64,
    g: [f64; 3],
    h: [[f64; 3]; 3],
}

impl D3 {
    fn var(v: f64, i: usize) -> Self {
        let mut g = [0.0; 3];
        g[i] = 1.0;
        Self {
            v,
            g,
            h: [[0.0; 3]; 3],
        }
    }
    fn cst(v: f64) -> Self {
        Self {
            v,
            g: [0.0; 3],
            h: [[0.0; 3]; 3],
        }
    }
    fn add(self, o: Self) -> Self {
        let mut r = self;
        r.v += o.v;
        for i in 0..3 {
            r.g[i] += o.g[i];
            for j in 0..3 {
                r.h[i][j] += o.h[i][j];
            }
        }
        r
    }
    fn scale(self, c: f64) -> Self {
        let mut r = self;
        r.v *= c;
        for i in 0..3 {
            r.g[i] *= c;
            for j in 0..3 {
                r.h[i][j] *= c;
            }
        }
        r
    }
    fn mul(self, o: Self) -> Self {
        let mut r = Self::cst(self.v * o.v);
        for i in 0..3 {
            r.g[i] = self.v * o.g[i] + o.v * self.g[i];
            for j in 0..3 {
                r.h[i][j] = self.v * o.h[i][j]
                    + o.v * self.h[i][j]
                    + self.g[i] * o.g[j]
                    + o.g[i] * self.g[j];
            }
        }
        r
    }
    fn chain(self, f: f64, df: f64, d2f: f64) -> Self {
        let mut r = Self::cst(f);
        for i in 0..3 {
            r.g[i] = df * self.g[i];
            for j in 0..3 {
                r.h[i][j] = df * self.h[i][j] + d2f * self.g[i] * self.g[j];
            }
        }
        r
    }
    fn sin(self) -> Self {
        self.chain(self.v.sin(), self.v.cos(), -self.v.sin())
    }
    fn cos(self) -> Self {
        self.chain(self.v.cos(), -self.v.sin(), -self.v.cos())
    }
    fn recip(self) -> Self {
        let v = self.v;
        self.chain(1.0 / v, -1.0 / (v * v), 2.0 / (v * v * v))
    }
}

/// Cart and pole accelerations at (theta, thetadot, u).
fn accelerations(theta: f64, omega: f64, u: f64) -> (D3, D3) {
    let th = D3::var(theta, 0);
    let om = D3::var(omega, 1);
    let uu = D3::var(u, 2);
    let (s, c) = (th.sin(), th.cos());
    let om2 = om.mul(om);
    let s2 = s.mul(s);
    // denominator: mc + mp (1 - cos^2) = mc + mp sin^2
    let den = D3::cst(MC).add(s2.scale(MP)).recip();
    let ax = s
        .mul(om2)
        .scale(L * MP)
        .add(uu)
        .add(c.mul(s).scale(MP * G))
        .mul(den);
    let at = c
        .mul(s)
        .mul(om2)
        .scale(L * MP)
        .add(uu.mul(c))
        .add(s.scale((MC + MP) * G))
        .mul(den)
        .scale(-1.0 / L);
    (ax, at)
}

/// The swing-up problem with `knots` knots.
pub struct CartPole {
    pub knots: usize,
    h: f64,
}

impl CartPole {
    pub fn new(knots: usize) -> Self {
        assert!(knots >= 2);
        Self {
            knots,
            h: T / (knots - 1) as f64,
        }
    }

    fn idx(k: usize, c: usize) -> usize {
        5 * k + c
    }

    /// The classic poor initial guess: straight lines from start to goal,
    /// zero velocities and forces.
    pub fn initial_guess(&self) -> Vec<f64> {
        let n = self.knots;
        let mut z = vec![0.0; 5 * n];
        for k in 0..n {
            let s = k as f64 / (n - 1) as f64;
            z[Self::idx(k, 0)] = s * DIST;
            z[Self::idx(k, 1)] = s * std::f64::consts::PI;
        }
        z
    }

    /// Largest defect (for checking a solution independently of the solver).
    pub fn max_defect(&mut self, z: &[f64]) -> f64 {
        let mut c = vec![0.0; self.num_constraints()];
        self.constraints(z, &mut c);
        c.iter().fold(0.0f64, |a, v| a.max(v.abs()))
    }

    /// Knot weight of the trapezoidal quadrature.
    fn weight(&self, k: usize) -> f64 {
        if k == 0 || k == self.knots - 1 {
            0.5 * self.h
        } else {
            self.h
        }
    }
}

impl Nlp for CartPole {
    fn num_variables(&self) -> usize {
        5 * self.knots
    }
    fn num_constraints(&self) -> usize {
        4 * (self.knots - 1)
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        let n = self.knots;
        for k in 0..n {
            lower[Self::idx(k, 0)] = -XMAX;
            upper[Self::idx(k, 0)] = XMAX;
            for c in 1..4 {
                lower[Self::idx(k, c)] = f64::NEG_INFINITY;
                upper[Self::idx(k, c)] = f64::INFINITY;
            }
            lower[Self::idx(k, 4)] = -UMAX;
            upper[Self::idx(k, 4)] = UMAX;
        }
        let start = [0.0, 0.0, 0.0, 0.0];
        let goal = [DIST, std::f64::consts::PI, 0.0, 0.0];
        for c in 0..4 {
            lower[Self::idx(0, c)] = start[c];
            upper[Self::idx(0, c)] = start[c];
            lower[Self::idx(n - 1, c)] = goal[c];
            upper[Self::idx(n - 1, c)] = goal[c];
        }
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(0.0);
        upper.fill(0.0);
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let mut s = Vec::new();
        for k in 0..self.knots - 1 {
            let r = 4 * k;
            for (row, pos, vel) in [(r, 0, 2), (r + 1, 1, 3)] {
                for kk in [k, k + 1] {
                    s.push((row, Self::idx(kk, pos)));
                    s.push((row, Self::idx(kk, vel)));
                }
            }
            for (row, vel) in [(r + 2, 2), (r + 3, 3)] {
                for kk in [k, k + 1] {
                    s.push((row, Self::idx(kk, vel)));
                    for c in [1, 3, 4] {
                        if c != vel {
                            s.push((row, Self::idx(kk, c)));
                        }
                    }
                }
            }
        }
        s
    }
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        let mut s = Vec::new();
        for k in 0..self.knots {
            let v = [Self::idx(k, 1), Self::idx(k, 3), Self::idx(k, 4)];
            for i in 0..3 {
                for j in 0..=i {
                    s.push((v[i], v[j]));
                }
            }
        }
        Some(s)
    }
    fn objective(&mut self, z: &[f64]) -> f64 {
        (0..self.knots)
            .map(|k| self.weight(k) * z[Self::idx(k, 4)].powi(2))
            .sum()
    }
    fn gradient(&mut self, z: &[f64], grad: &mut [f64]) {
        grad.fill(0.0);
        for k in 0..self.knots {
            grad[Self::idx(k, 4)] = 2.0 * self.weight(k) * z[Self::idx(k, 4)];
        }
    }
    fn constraints(&mut self, z: &[f64], c: &mut [f64]) {
        let hh = 0.5 * self.h;
        let acc: Vec<(f64, f64)> = (0..self.knots)
            .map(|k| {
                let (ax, at) =
                    accelerations(z[Self::idx(k, 1)], z[Self::idx(k, 3)], z[Self::idx(k, 4)]);
                (ax.v, at.v)
            })
            .collect();
        for k in 0..self.knots - 1 {
            let (a, b) = (Self::idx(k, 0), Self::idx(k + 1, 0));
            c[4 * k] = z[b] - z[a] - hh * (z[a + 2] + z[b + 2]);
            c[4 * k + 1] = z[b + 1] - z[a + 1] - hh * (z[a + 3] + z[b + 3]);
            c[4 * k + 2] = z[b + 2] - z[a + 2] - hh * (acc[k].0 + acc[k + 1].0);
            c[4 * k + 3] = z[b + 3] - z[a + 3] - hh * (acc[k].1 + acc[k + 1].1);
        }
    }
    fn jacobian_values(&mut self, z: &[f64], values: &mut [f64]) {
        let hh = 0.5 * self.h;
        let acc: Vec<(D3, D3)> = (0..self.knots)
            .map(|k| accelerations(z[Self::idx(k, 1)], z[Self::idx(k, 3)], z[Self::idx(k, 4)]))
            .collect();
        // Gradient component of (theta, thetadot, u) for variable component c.
        let comp = |c: usize| match c {
            1 => 0,
            3 => 1,
            _ => 2,
        };
        let mut p = 0;
        for k in 0..self.knots - 1 {
            for _ in 0..2 {
                for sign in [-1.0, 1.0] {
                    values[p] = sign;
                    values[p + 1] = -hh;
                    p += 2;
                }
            }
            for (vel, pick) in [(2, 0), (3, 1)] {
                for (kk, sign) in [(k, -1.0), (k + 1, 1.0)] {
                    let a = if pick == 0 { acc[kk].0 } else { acc[kk].1 };
                    let mut dv = sign;
                    let mut others = Vec::new();
                    for c in [1, 3, 4] {
                        if c == vel {
                            dv -= hh * a.g[comp(c)];
                        } else {
                            others.push(-hh * a.g[comp(c)]);
                        }
                    }
                    values[p] = dv;
                    p += 1;
                    for o in others {
                        values[p] = o;
                        p += 1;
                    }
                }
            }
        }
    }
    fn hessian_values(&mut self, z: &[f64], obj_factor: f64, lambda: &[f64], values: &mut [f64]) {
        let hh = 0.5 * self.h;
        let n = self.knots;
        let mut p = 0;
        for k in 0..n {
            let (ax, at) =
                accelerations(z[Self::idx(k, 1)], z[Self::idx(k, 3)], z[Self::idx(k, 4)]);
            // Rows 4j+2 and 4j+3 of intervals j = k-1 and j = k touch knot k.
            let mut wx = 0.0;
            let mut wt = 0.0;
            for j in [k.wrapping_sub(1), k] {
                if j < n - 1 {
                    wx -= hh * lambda[4 * j + 2];
                    wt -= hh * lambda[4 * j + 3];
                }
            }
            for i in 0..3 {
                for jj in 0..=i {
                    let mut v = wx * ax.h[i][jj] + wt * at.h[i][jj];
                    if i == 2 && jj == 2 {
                        v += obj_factor * 2.0 * self.weight(k);
                    }
                    values[p] = v;
                    p += 1;
                }
            }
        }
    }
    fn constraint_name(&self, i: usize) -> Option<String> {
        let what = ["x", "theta", "xdot", "thetadot"][i % 4];
        Some(format!("defect[{what}][interval {}]", i / 4))
    }
}

/// Minimum-energy double integrator: the same layout with linear dynamics
/// `xddot = u` (a convex QP: SQP must finish in one step).
pub struct DoubleIntegrator {
    pub knots: usize,
    h: f64,
}

impl DoubleIntegrator {
    pub fn new(knots: usize) -> Self {
        Self {
            knots,
            h: 1.0 / (knots - 1) as f64,
        }
    }
}

impl Nlp for DoubleIntegrator {
    fn num_variables(&self) -> usize {
        3 * self.knots
    }
    fn num_constraints(&self) -> usize {
        2 * (self.knots - 1)
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(f64::NEG_INFINITY);
        upper.fill(f64::INFINITY);
        let n = self.knots;
        for (c, (a, b)) in [(0.0, 1.0), (0.0, 0.0)].into_iter().enumerate() {
            lower[c] = a;
            upper[c] = a;
            lower[3 * (n - 1) + c] = b;
            upper[3 * (n - 1) + c] = b;
        }
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(0.0);
        upper.fill(0.0);
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let mut s = Vec::new();
        for k in 0..self.knots - 1 {
            let (a, b) = (3 * k, 3 * k + 3);
            s.extend([(2 * k, a), (2 * k, b), (2 * k, a + 1), (2 * k, b + 1)]);
            s.extend([
                (2 * k + 1, a + 1),
                (2 * k + 1, b + 1),
                (2 * k + 1, a + 2),
                (2 * k + 1, b + 2),
            ]);
        }
        s
    }
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        Some((0..self.knots).map(|k| (3 * k + 2, 3 * k + 2)).collect())
    }
    fn objective(&mut self, z: &[f64]) -> f64 {
        (0..self.knots).map(|k| self.h * z[3 * k + 2].powi(2)).sum()
    }
    fn gradient(&mut self, z: &[f64], grad: &mut [f64]) {
        grad.fill(0.0);
        for k in 0..self.knots {
            grad[3 * k + 2] = 2.0 * self.h * z[3 * k + 2];
        }
    }
    fn constraints(&mut self, z: &[f64], c: &mut [f64]) {
        let hh = 0.5 * self.h;
        for k in 0..self.knots - 1 {
            let (a, b) = (3 * k, 3 * k + 3);
            c[2 * k] = z[b] - z[a] - hh * (z[a + 1] + z[b + 1]);
            c[2 * k + 1] = z[b + 1] - z[a + 1] - hh * (z[a + 2] + z[b + 2]);
        }
    }
    fn jacobian_values(&mut self, _z: &[f64], values: &mut [f64]) {
        let hh = 0.5 * self.h;
        for k in 0..self.knots - 1 {
            values[8 * k..8 * k + 8].copy_from_slice(&[-1.0, 1.0, -hh, -hh, -1.0, 1.0, -hh, -hh]);
        }
    }
    fn hessian_values(&mut self, _z: &[f64], obj_factor: f64, _lambda: &[f64], values: &mut [f64]) {
        values.fill(2.0 * self.h * obj_factor);
    }
}
