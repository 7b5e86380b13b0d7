//! Automatic scaling of the objective and of the constraint rows.
//!
//! IPOPT's gradient-based rule: at the initial point, a function whose
//! largest gradient entry exceeds `max_gradient` (100) is multiplied by
//! `max_gradient / max|grad|` (never by less than `min_factor`); smaller
//! ones are left alone.  Variables are not scaled.  The solver works on the
//! scaled problem throughout: its tolerances, its merit function and its QP
//! data are all scaled, and the multipliers it reports are unscaled on the
//! way out.
//!
//! A row-scaling of a sparse Jacobian needs only one pass over its
//! triplets; no factorisation is involved, so this file uses plain loops.

use serde::{Deserialize, Serialize};

use super::pattern::{JacobianPattern, norm_inf};
use super::settings::ScalingSettings;

/// The factors applied: scaled objective = `objective * f`, scaled row
/// `i` = `constraints[i] * c_i` (bounds scaled alike).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScalingFactors {
    /// Objective factor.
    pub objective: f64,
    /// One factor per constraint row.
    pub constraints: Vec<f64>,
}

impl ScalingFactors {
    /// No scaling.
    pub fn identity(m: usize) -> Self {
        Self {
            objective: 1.0,
            constraints: vec![1.0; m],
        }
    }

    /// The gradient-based factors from the unscaled gradient and Jacobian
    /// values at the initial point.
    pub(crate) fn gradient_based(
        settings: &ScalingSettings,
        grad: &[f64],
        jac: &JacobianPattern,
        jac_values: &[f64],
    ) -> Self {
        if !settings.enabled {
            return Self::identity(jac.m);
        }
        let factor = |max_abs: f64| {
            if max_abs > settings.max_gradient {
                (settings.max_gradient / max_abs).max(settings.min_factor)
            } else {
                1.0
            }
        };
        let mut row_max = vec![0.0f64; jac.m];
        for (k, &v) in jac_values.iter().enumerate() {
            let r = jac.rows[k];
            row_max[r] = row_max[r].max(v.abs());
        }
        Self {
            objective: factor(norm_inf(grad)),
            constraints: row_max.into_iter().map(factor).collect(),
        }
    }

    /// Multiplies the objective's gradient (in place).
    pub(crate) fn scale_gradient(&self, grad: &mut [f64]) {
        if self.objective != 1.0 {
            grad.iter_mut().for_each(|g| *g *= self.objective);
        }
    }

    /// Multiplies constraint values (in place).
    pub(crate) fn scale_constraints(&self, c: &mut [f64]) {
        for (ci, s) in c.iter_mut().zip(&self.constraints) {
            *ci *= s;
        }
    }

    /// Multiplies Jacobian values (in place).
    pub(crate) fn scale_jacobian(&self, jac: &JacobianPattern, values: &mut [f64]) {
        for (k, v) in values.iter_mut().enumerate() {
            *v *= self.constraints[jac.rows[k]];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_large_gradients_are_scaled_down() {
        let jac = JacobianPattern::new(2, 2, &[(0, 0), (1, 1), (1, 0)]).unwrap();
        let s = ScalingFactors::gradient_based(
            &ScalingSettings::default(),
            &[1000.0, 1.0],
            &jac,
            &[50.0, -400.0, 10.0],
        );
        assert_eq!(s.objective, 0.1);
        assert_eq!(s.constraints, vec![1.0, 0.25]);
    }
}
