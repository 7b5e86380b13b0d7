//! Globalisation: the l1 exact penalty merit function
//! `phi(z) = f(z) + nu * V(z)`, `V(z) = sum_i dist(c_i(z), [l_i, u_i])`
//! (scaled problem; the variable bounds are never violated, since every
//! step respects them).
//!
//! Why l1 and not a filter: the elastic QP *is* the QP model of this merit
//! function (slack penalty = `nu`), so one parameter ties the inconsistent-
//! linearisation cure, the step acceptance and the infeasibility detection
//! together (Fletcher's S-l1QP); a filter needs a separate restoration phase
//! for the same job.
//!
//! Penalty update (Byrd-Nocedal, Nocedal & Wright eq. 18.36): the step's
//! predicted merit reduction
//! `pred = -(g'd + 1/2 d'Hd) + nu (V - V_lin(d))` must be at least
//! `rho nu (V - V_lin(d))`; see `update_penalty` for the floor and the
//! (bounded) decrease.  Keeping `nu` as small as the step allows matters: a
//! needlessly large `nu` makes the line search crawl along the constraints.

use super::core::traits::MeritFunction;
use super::settings::PenaltySettings;

/// l1 violation (sum) and largest violation of `c` against `[lower, upper]`.
pub(crate) fn violation(c: &[f64], lower: &[f64], upper: &[f64]) -> (f64, f64) {
    let mut sum = 0.0;
    let mut max = 0.0f64;
    for ((&ci, &lo), &up) in c.iter().zip(lower).zip(upper) {
        let v = (lo - ci).max(ci - up).max(0.0);
        sum += v;
        max = max.max(v);
    }
    (sum, max)
}

/// The Byrd-Nocedal penalty a step needs (0 if it reduces no infeasibility).
pub(crate) fn needed_penalty(
    gd: f64,
    curv: f64,
    infeas_reduction: f64,
    settings: &PenaltySettings,
) -> f64 {
    if infeas_reduction > 0.0 {
        (gd + curv.max(0.0)) / ((1.0 - settings.rho) * infeas_reduction)
    } else {
        0.0
    }
}

/// The merit function's state: its penalty parameter.
#[derive(Clone, Copy, Debug)]
pub(crate) struct L1Merit {
    pub penalty: f64,
}

impl L1Merit {
    pub fn new(settings: &PenaltySettings) -> Self {
        Self {
            penalty: settings.initial,
        }
    }

    /// `pred` with the current penalty.
    fn predicted_reduction(&self, model_decrease: f64, infeas_reduction: f64) -> f64 {
        model_decrease + self.penalty * infeas_reduction
    }
}

impl MeritFunction for L1Merit {
    /// `phi` for a scaled objective and an l1 violation.
    fn value(&self, f: f64, violation: f64) -> f64 {
        f + self.penalty * violation
    }

    fn penalty(&self) -> f64 {
        self.penalty
    }

    fn set_penalty(&mut self, penalty: f64) {
        self.penalty = penalty;
    }

    /// Updates the penalty for a step with first-order objective change
    /// `gd = g'd`, curvature term `curv = 1/2 d'Hd` (unshifted Hessian),
    /// linearised infeasibility reduction `infeas_reduction = V - V_lin(d)`
    /// and largest QP multiplier `max_multiplier`; returns the predicted
    /// merit reduction `pred = -(gd + max(curv, 0)) + nu * infeas_reduction`.
    ///
    /// The Byrd-Nocedal rule sets a floor, and so does
    /// `1.5 |lambda_QP|_inf` (below `|lambda*|_inf` the l1 function is not
    /// exact, and full steps near the solution get rejected).  Above the
    /// floor the penalty may come down, halving its distance to the floor
    /// per iteration (Powell's rule): a penalty raised far from the solution
    /// otherwise makes the line search reject the long, curved steps that
    /// converge fast (measured on HS27: 300+ iterations with a monotone
    /// penalty of 22 against a multiplier of 0.04).
    fn update_penalty(
        &mut self,
        gd: f64,
        curv: f64,
        infeas_reduction: f64,
        max_multiplier: f64,
        settings: &PenaltySettings,
    ) -> f64 {
        let objective_change = gd + curv.max(0.0);
        let floor = (1.5 * max_multiplier)
            .max(1.01 * needed_penalty(gd, curv, infeas_reduction, settings))
            .clamp(settings.min, settings.max);
        if floor > self.penalty {
            self.penalty = floor;
        } else if settings.allow_decrease {
            self.penalty = floor.max(0.5 * (self.penalty + floor));
        }
        self.predicted_reduction(-objective_change, infeas_reduction)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sqp::core::traits::MeritFunction;

    #[test]
    fn violation_counts_both_sides() {
        let (sum, max) = violation(&[0.0, 3.0, 1.0], &[1.0, 0.0, 0.0], &[2.0, 2.0, 2.0]);
        assert_eq!((sum, max), (2.0, 1.0));
    }

    #[test]
    fn penalty_grows_until_the_step_predicts_enough_reduction() {
        let settings = PenaltySettings::default();
        let mut merit = L1Merit::new(&settings);
        // Objective model increases by 5, infeasibility drops by 1.
        let pred = merit.update_penalty(5.0, 0.0, 1.0, 0.0, &settings);
        assert!(merit.penalty > 5.0 / 0.9);
        assert!(pred >= settings.rho * merit.penalty * 1.0 - 1e-12);
        let before = merit.penalty;
        // A step that needs no penalty lets it come down halfway to the floor.
        merit.update_penalty(-1.0, 0.0, 1.0, 1.0, &settings);
        assert!((merit.penalty - 0.5 * (before + 1.5)).abs() < 1e-12);
        // Never below 1.5 |lambda|.
        for _ in 0..100 {
            merit.update_penalty(-1.0, 0.0, 1.0, 1.0, &settings);
        }
        assert!((merit.penalty - 1.5).abs() < 1e-9);
    }
}
