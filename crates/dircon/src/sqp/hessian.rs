//! The Hessian of the quadratic model: the caller's (exact or structured)
//! Hessian of the Lagrangian, or a dense damped-BFGS approximation.
//!
//! The exact path is the one that must be fast (measured on the gait
//! problem with IPOPT: 50 iterations with the exact Hessian, no convergence
//! in 3,000 with limited-memory quasi-Newton), so it is a plain scatter of
//! the caller's values into the prebuilt CSC slots.  BFGS is for callers
//! that cannot give a Hessian; Powell's damping keeps it positive definite
//! (no convexification needed), and the first update rescales the identity
//! by `y'y / s'y` (Shanno-Phua) so that its size matches the problem's.

use super::error::SqpError;
use super::evaluator::Evaluator;
use super::pattern::{HessianPattern, dot};
use super::problem::Nlp;

/// Where the model Hessian comes from, with its current values.
pub(crate) enum HessianModel {
    Exact {
        triplet_values: Vec<f64>,
    },
    Bfgs {
        n: usize,
        /// Dense, row-major.
        b: Vec<f64>,
        updates: usize,
    },
}

impl HessianModel {
    pub fn exact(nnz: usize) -> Self {
        HessianModel::Exact {
            triplet_values: vec![0.0; nnz],
        }
    }

    pub fn bfgs(n: usize) -> Self {
        let mut b = vec![0.0; n * n];
        for j in 0..n {
            b[j * n + j] = 1.0;
        }
        HessianModel::Bfgs { n, b, updates: 0 }
    }

    pub fn is_exact(&self) -> bool {
        matches!(self, HessianModel::Exact { .. })
    }

    /// Exact path: evaluates the Hessian at `(z, lambda)` (scaled multipliers).
    pub fn evaluate<P: Nlp>(
        &mut self,
        eval: &mut Evaluator<'_, P>,
        z: &[f64],
        lambda: &[f64],
    ) -> Result<(), SqpError> {
        if let HessianModel::Exact { triplet_values } = self {
            eval.hessian(z, lambda, triplet_values)?;
        }
        Ok(())
    }

    /// Exact path: replaces the values by the caller's convex stand-in at
    /// the same arguments, if it has one (see
    /// [`Nlp::convex_hessian_values`], and [`Nlp::elastic_hessian_values`]
    /// if `elastic`); `false` if not (values unchanged).
    pub fn evaluate_convex<P: Nlp>(
        &mut self,
        eval: &mut Evaluator<'_, P>,
        z: &[f64],
        lambda: &[f64],
        elastic: bool,
    ) -> Result<bool, SqpError> {
        match self {
            HessianModel::Exact { triplet_values } => {
                eval.convex_hessian(z, lambda, elastic, triplet_values)
            }
            HessianModel::Bfgs { .. } => Ok(false),
        }
    }

    /// Quasi-Newton path: damped BFGS update with step `s` and change of the
    /// Lagrangian gradient `y`.
    pub fn update(&mut self, s: &[f64], y: &[f64]) {
        let HessianModel::Bfgs { n, b, updates } = self else {
            return;
        };
        let n = *n;
        let ss = dot(s, s);
        if ss <= 1e-300 {
            return;
        }
        let sy = dot(s, y);
        if *updates == 0 && sy > 0.0 {
            let scale = dot(y, y) / sy;
            if scale.is_finite() && scale > 0.0 {
                b.iter_mut().for_each(|v| *v *= scale);
            }
        }
        let mut bs = vec![0.0; n];
        for (i, bsi) in bs.iter_mut().enumerate() {
            *bsi = dot(&b[i * n..(i + 1) * n], s);
        }
        let sbs = dot(s, &bs);
        if sbs <= 0.0 || !sbs.is_finite() {
            return;
        }
        let theta = if sy >= 0.2 * sbs {
            1.0
        } else {
            0.8 * sbs / (sbs - sy)
        };
        let r: Vec<f64> = y
            .iter()
            .zip(&bs)
            .map(|(yi, bsi)| theta * yi + (1.0 - theta) * bsi)
            .collect();
        let sr = dot(s, &r);
        if sr <= 0.0 || !sr.is_finite() {
            return;
        }
        for i in 0..n {
            for j in 0..n {
                b[i * n + j] += r[i] * r[j] / sr - bs[i] * bs[j] / sbs;
            }
        }
        *updates += 1;
    }

    /// Writes the current Hessian into CSC values on `pattern`.
    pub fn csc_values(&self, pattern: &HessianPattern, out: &mut [f64]) {
        match self {
            HessianModel::Exact { triplet_values } => pattern.scatter(triplet_values, out),
            HessianModel::Bfgs { n, b, .. } => {
                let csc = &pattern.csc;
                for c in 0..csc.ncols {
                    for p in csc.colptr[c]..csc.colptr[c + 1] {
                        out[p] = b[csc.rowval[p] * n + c];
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bfgs_satisfies_the_secant_equation_when_curvature_is_positive() {
        let mut h = HessianModel::bfgs(2);
        let s = [1.0, 0.5];
        let y = [2.0, 1.5];
        h.update(&s, &y);
        let HessianModel::Bfgs { b, .. } = &h else {
            unreachable!()
        };
        let bs = [b[0] * s[0] + b[1] * s[1], b[2] * s[0] + b[3] * s[1]];
        assert!((bs[0] - y[0]).abs() < 1e-12 && (bs[1] - y[1]).abs() < 1e-12);
    }

    #[test]
    fn damping_keeps_bfgs_positive_definite_on_negative_curvature() {
        let mut h = HessianModel::bfgs(2);
        h.update(&[1.0, 0.0], &[-1.0, 0.0]);
        let HessianModel::Bfgs { b, .. } = &h else {
            unreachable!()
        };
        assert!(b[0] > 0.0 && b[0] * b[3] - b[1] * b[2] > 0.0);
    }
}
