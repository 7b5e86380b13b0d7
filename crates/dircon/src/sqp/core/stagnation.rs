//! When the filter's iterates stop making progress while the violation
//! still matters: the trigger of the restoration phase besides a failed
//! line search.
//!
//! Progress is a new lowest violation or a new lowest objective, each by a
//! hundredth. The objective counts because the shortcut's Newton steps often
//! lower it for several iterations while the violation grows, and the next
//! Clarabel step restores the violation: with the violation alone counted, a
//! restoration there cost seeds 8, 14 and 34 of the gait 5 to 7 iterations
//! each (and no seed of 1 to 40 gained from it).

/// Iterations without progress after which the iterates stagnate.
pub(crate) const WINDOW: usize = 10;

/// The lowest violation and objective seen, and when either last fell.
#[derive(Clone, Debug)]
pub(crate) struct Stagnation {
    best_violation: f64,
    best_objective: f64,
    last_progress: usize,
}

impl Default for Stagnation {
    fn default() -> Self {
        Self {
            best_violation: f64::INFINITY,
            // Finite, so that the hundredth below it is a number.
            best_objective: f64::MAX,
            last_progress: 0,
        }
    }
}

impl Stagnation {
    /// Records the iterate `(violation, f)` of `iteration`; true when
    /// neither has fallen for [`WINDOW`] iterations.
    pub fn observe(&mut self, iteration: usize, violation: f64, f: f64) -> bool {
        let objective_floor = self.best_objective - 0.01 * self.best_objective.abs().max(1.0);
        if violation < 0.99 * self.best_violation || f < objective_floor {
            self.best_violation = self.best_violation.min(violation);
            self.best_objective = self.best_objective.min(f);
            self.last_progress = iteration;
        }
        iteration >= self.last_progress + WINDOW
    }

    /// Starts afresh from the iterate `(violation, f)` of `iteration` (the
    /// end of a restoration phase).
    pub fn restart(&mut self, iteration: usize, violation: f64, f: f64) {
        *self = Self {
            best_violation: violation,
            best_objective: f,
            last_progress: iteration,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_falling_objective_is_progress_while_the_violation_grows() {
        let mut s = Stagnation::default();
        for k in 0..30 {
            let violation = 1e-3 * 1.5f64.powi(k as i32);
            let f = 1000.0 * 0.95f64.powi(k as i32);
            assert!(!s.observe(k, violation, f), "iteration {k}");
        }
    }

    #[test]
    fn neither_falling_for_ten_iterations_stagnates() {
        let mut s = Stagnation::default();
        assert!(!s.observe(0, 1.0, 10.0));
        // Changes smaller than a hundredth are not progress.
        for k in 1..10 {
            assert!(!s.observe(k, 0.995, 9.95), "iteration {k}");
        }
        assert!(s.observe(10, 0.995, 9.95));
    }

    #[test]
    fn a_falling_violation_is_progress_and_a_restart_resets_the_count() {
        let mut s = Stagnation::default();
        for k in 0..20 {
            assert!(!s.observe(k, 0.9f64.powi(k as i32), 5.0), "iteration {k}");
        }
        assert!(s.observe(30, 1.0, 5.0));
        s.restart(30, 1.0, 5.0);
        assert!(!s.observe(31, 1.0, 5.0));
        assert!(s.observe(40, 1.0, 5.0));
    }

    #[test]
    fn a_negative_objective_needs_a_hundredth_of_its_size() {
        let mut s = Stagnation::default();
        s.restart(0, 1.0, -100.0);
        assert!(!s.observe(5, 1.0, -100.5));
        // -100.5 is less than a hundredth below -100: no progress since 0.
        assert!(s.observe(10, 1.0, -100.5));
        s.restart(0, 1.0, -100.0);
        assert!(!s.observe(9, 1.0, -101.5));
        assert!(!s.observe(10, 1.0, -101.5));
    }
}
