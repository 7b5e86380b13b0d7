//! Globalisation by a filter (Fletcher and Leyffer; the line-search form
//! of Waechter and Biegler, as in IPOPT): a trial point is acceptable if it
//! sufficiently reduces the constraint violation `theta` or the objective
//! `f`, and is not dominated by a point of the filter, the set of
//! (violation, objective) pairs the iteration has left behind.  When the
//! iterate is nearly feasible and the step a descent direction for `f`
//! (the switching condition), the objective must decrease Armijo-wise
//! instead, and the filter is not augmented.
//!
//! Why a filter by default, measured: on the cart-pole swing-up the
//! Newton-like steps of the equality-QP shortcut lower `f` while raising
//! `theta` from 1e-2 to 0.3 for one iteration; the l1 merit function, with
//! its penalty above the largest multiplier (400), rejects them and crawls
//! at step length 0.04 for hundreds of iterations (`merit.rs` remains as an
//! option), while the filter accepts them and the next step restores
//! feasibility.

use serde::{Deserialize, Serialize};

/// Constants of the filter line search (IPOPT's defaults).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FilterSettings {
    /// Required fraction of violation decrease (`gamma_theta`).
    pub gamma_theta: f64,
    /// Required objective decrease per unit violation (`gamma_phi`).
    pub gamma_phi: f64,
    /// Armijo fraction for f-type steps (`eta_phi`).
    pub eta_phi: f64,
    /// Switching condition: `alpha (-g'd)^s_phi > delta theta^s_theta`.
    pub delta: f64,
    /// Exponent on the violation in the switching condition.
    pub s_theta: f64,
    /// Exponent on the objective decrease.
    pub s_phi: f64,
    /// Points with violation above `theta_max_factor * max(1, theta_0)` are rejected.
    pub theta_max_factor: f64,
    /// The switching condition applies below `theta_min_factor * max(1, theta_0)`.
    pub theta_min_factor: f64,
}

impl Default for FilterSettings {
    fn default() -> Self {
        Self {
            gamma_theta: 1e-5,
            gamma_phi: 1e-8,
            eta_phi: 1e-8,
            delta: 1.0,
            s_theta: 1.1,
            s_phi: 2.3,
            theta_max_factor: 1e4,
            theta_min_factor: 1e-4,
        }
    }
}

/// The filter and its acceptance tests.
#[derive(Clone, Debug, Default)]
pub(crate) struct Filter {
    entries: Vec<(f64, f64)>,
    theta_max: f64,
    theta_min: f64,
}

/// The verdict on a trial point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Verdict {
    Reject,
    /// Accepted on the objective (f-type): the filter is not augmented.
    AcceptObjective,
    /// Accepted on sufficient decrease: the filter is augmented.
    AcceptFilter,
}

impl Filter {
    /// A new, empty filter for a solve starting with violation `theta0`.
    pub fn new(theta0: f64, settings: &FilterSettings) -> Self {
        Self {
            entries: Vec::new(),
            theta_max: settings.theta_max_factor * theta0.max(1.0),
            theta_min: settings.theta_min_factor * theta0.max(1.0),
        }
    }

    /// Violation below which the switching condition applies.
    pub fn theta_min(&self) -> f64 {
        self.theta_min
    }

    /// Whether `(theta, f)` lies outside the forbidden region.
    pub fn acceptable(&self, theta: f64, f: f64) -> bool {
        theta <= self.theta_max && !self.dominated(theta, f)
    }

    fn dominated(&self, theta: f64, f: f64) -> bool {
        self.entries.iter().any(|&(t, g)| theta >= t && f >= g)
    }

    /// Whether the switching condition holds for the step with slope `gd`.
    pub fn switching(&self, alpha: f64, gd: f64, theta: f64, s: &FilterSettings) -> bool {
        gd < 0.0 && alpha * (-gd).powf(s.s_phi) > s.delta * theta.powf(s.s_theta)
    }

    /// Judges the trial `(theta_t, f_t)` reached with step length `alpha`
    /// from `(theta, f)` along a step of slope `gd`.
    pub fn judge(
        &self,
        (theta, f): (f64, f64),
        (theta_t, f_t): (f64, f64),
        alpha: f64,
        gd: f64,
        s: &FilterSettings,
    ) -> Verdict {
        let slack = 10.0 * f64::EPSILON * f.abs().max(1.0);
        if theta_t > self.theta_max || self.dominated(theta_t, f_t) {
            return Verdict::Reject;
        }
        if theta <= self.theta_min && self.switching(alpha, gd, theta, s) {
            return if f_t <= f + s.eta_phi * alpha * gd + slack {
                Verdict::AcceptObjective
            } else {
                Verdict::Reject
            };
        }
        if theta_t <= (1.0 - s.gamma_theta) * theta || f_t <= f - s.gamma_phi * theta + slack {
            Verdict::AcceptFilter
        } else {
            Verdict::Reject
        }
    }

    /// Adds the current iterate's corner after an `AcceptFilter` step.
    pub fn augment(&mut self, (theta, f): (f64, f64), s: &FilterSettings) {
        let entry = ((1.0 - s.gamma_theta) * theta, f - s.gamma_phi * theta);
        self.entries
            .retain(|&(t, g)| !(t >= entry.0 && g >= entry.1));
        self.entries.push(entry);
    }

    /// The smallest step length worth trying (IPOPT's `alpha_min`).
    pub fn min_step(&self, theta: f64, gd: f64, s: &FilterSettings) -> f64 {
        let gamma_alpha = 0.05;
        if gd < 0.0 {
            let mut a = s.gamma_theta.min(s.gamma_phi * theta / -gd);
            if theta <= self.theta_min {
                a = a.min(s.delta * theta.powf(s.s_theta) / (-gd).powf(s.s_phi));
            }
            gamma_alpha * a
        } else {
            gamma_alpha * s.gamma_theta
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filter_accepts_progress_in_either_measure_and_remembers() {
        let s = FilterSettings::default();
        let mut filter = Filter::new(1.0, &s);
        let here = (0.5, 10.0);
        // Less violation, more objective: acceptable.
        assert_eq!(
            filter.judge(here, (0.1, 11.0), 1.0, 1.0, &s),
            Verdict::AcceptFilter
        );
        // More violation, less objective: acceptable too.
        assert_eq!(
            filter.judge(here, (0.9, 9.0), 1.0, 1.0, &s),
            Verdict::AcceptFilter
        );
        // Worse in both: rejected.
        assert_eq!(
            filter.judge(here, (0.6, 10.5), 1.0, 1.0, &s),
            Verdict::Reject
        );
        filter.augment(here, &s);
        // Now dominated by the remembered corner.
        assert_eq!(
            filter.judge((0.1, 9.0), (0.6, 10.5), 1.0, 1.0, &s),
            Verdict::Reject
        );
    }
}
