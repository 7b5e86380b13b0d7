//! The equality-QP shortcut.
//!
//! An interior-point QP solve costs 10-25 factorisations of the QP's KKT
//! matrix, however close the previous QP's solution was: Clarabel cannot be
//! warm-started.  Near an NLP solution the active set stops changing, and the
//! QP solution is then the solution of one linear system, the KKT system of
//! the equality QP on that active set.  This module solves that system with
//! faer (fixed structure, see `kkt.rs`), then *verifies* it as a QP solution:
//! every inactive row and bound satisfied by the linearisation, every active
//! multiplier of the right sign.  A failed check corrects the guess the
//! primal-dual active-set way (add the violated rows, drop the wrong-sign
//! ones) and tries again, a few times at most; then the caller falls back to
//! Clarabel.  A verified answer is an exact KKT point of the QP, so the
//! shortcut changes the cost of a step, not the step (a row that would go
//! in and out of the active set, duplicating active ones, is judged as
//! well as those are met: see `Dropped`).
//!
//! The Hessian is used unconvexified: the KKT matrix only needs the inertia
//! `(n, m)`, i.e. positive curvature on the null space of the active
//! constraints, which holds near a strict local solution.  Wrong inertia is
//! corrected by `W = H + delta I` with IPOPT's rule.  This is what restores
//! the fast local convergence that the full-space shift of `convexify.rs`
//! costs the Clarabel steps.

use super::kkt::{KktSolution, KktSystem};
use super::pattern::{JacobianPattern, dot, sym_upper_times};
use super::qp::{Active, ActiveSet, QpData};
use super::settings::{EqpSettings, RegularizationSettings};
use super::structure::ProblemStructure;

/// Linearised feasibility tolerance of the check (scaled units).
const FEAS_TOL: f64 = 1e-9;
/// The tolerance to which the KKT solve meets the active rows, relative
/// to [`FEAS_TOL`]: near-dependent active rows are met only this well.
const ACTIVE_ROW_TOL: f64 = 1e3 * FEAS_TOL;
/// Multiplier sign tolerance of the check.
const SIGN_TOL: f64 = 1e-9;

/// Active-set changes (counted from the last full factorisation) up to
/// which a correction round updates the factor (`kkt/update.rs`) instead
/// of factoring again.
const MAX_UPDATE_CHANGES: usize = 16;

/// A verified equality-QP step.
pub(crate) struct EqpStep {
    pub d: Vec<f64>,
    pub lambda: Vec<f64>,
    pub mu: Vec<f64>,
    pub active: ActiveSet,
    pub delta: f64,
    pub corrections: usize,
    /// Hessian shifts the step's first factorisation tried, the last the
    /// one that gave its matrix the inertia `(n, m)`.
    pub shift_trials: u32,
}

/// Why the shortcut gave up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum EqpFailure {
    /// No shift up to the limit gave the KKT matrix the inertia (n, m).
    Inertia,
    /// The solve produced non-finite values.
    Solve,
    /// The active rows could not be satisfied (dependent, inconsistent).
    ActiveRows,
    /// The guess needed more corrections than allowed.
    Corrections { last_changes: usize },
}

/// The data of the QP at the iterate, and what the shortcut needs besides.
pub(crate) struct EqpData<'a> {
    /// The QP, its Hessian the unshifted one on the Hessian pattern.
    pub qp: QpData<'a>,
    /// The Hessian pattern's diagonal slots (where a shift goes).
    pub hess_diag: &'a [usize],
    /// The iterate's constraint multipliers: the KKT solve's starting
    /// estimate (see [`KktSystem::solve`]).
    pub lambda: &'a [f64],
}

/// Right-hand sides of the equality QP for an active set: row targets
/// `J_i d = r_i` and pinned steps `d_j = t_j`.
pub(crate) fn targets(
    s: &ProblemStructure,
    active: &ActiveSet,
    z: &[f64],
    c: &[f64],
    con_lower: &[f64],
    con_upper: &[f64],
) -> (Vec<f64>, Vec<f64>) {
    let r = (0..s.m)
        .map(|i| match active.rows[i] {
            Active::Upper => con_upper[i] - c[i],
            Active::Lower | Active::Equal => con_lower[i] - c[i],
            Active::No => 0.0,
        })
        .collect();
    let t = (0..s.n)
        .map(|j| match active.vars[j] {
            Active::Upper => s.var_upper[j] - z[j],
            Active::Lower => s.var_lower[j] - z[j],
            Active::Equal | Active::No => 0.0,
        })
        .collect();
    (r, t)
}

/// Tries to solve the QP from an active-set guess.  On success the KKT
/// system stays factored with the final active set and `W` (the second-
/// order correction reuses it).
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve_eqp(
    kkt: &mut KktSystem,
    s: &ProblemStructure,
    data: &EqpData<'_>,
    guess: &ActiveSet,
    settings: &EqpSettings,
    reg: &RegularizationSettings,
    w: &mut [f64],
    delta_start: f64,
) -> Result<EqpStep, EqpFailure> {
    let mut active = guess.clone();
    let mut lin = vec![0.0; s.m];
    let mut changes = 0;
    let mut delta = delta_start;
    let mut shift_trials = 0;
    kkt.shortcut_row_regularization();
    // Whether the next solve needs a full factorisation (the first does,
    // and any after the regularisation changed).
    let mut refactor = true;
    let mut dropped = Dropped::new(s);
    let mut corrections = 0;
    for _ in 0..=settings.max_active_set_changes {
        // `met`: the solve meets its active rows; only such a solve can be
        // verified.
        let (sol, met) = loop {
            let updated = !refactor
                && kkt
                    .update_active_set(&s.jac, &active, MAX_UPDATE_CHANGES)
                    .is_some_and(|i| (i.positive, i.negative) == kkt.expected_inertia());
            if !updated {
                let trials;
                (delta, trials) = factor_with_inertia(kkt, s, data, &active, reg, w, delta)
                    .ok_or(EqpFailure::Inertia)?;
                if shift_trials == 0 {
                    shift_trials = trials;
                }
            }
            refactor = false;
            let q = &data.qp;
            let (r, t) = targets(s, &active, q.z, q.c, q.con_lower, q.con_upper);
            // Through a Schur-complement update a solve can lose accuracy
            // that the factor of the matrix itself has: one that fails or
            // misses the active rows is tried again on a new factor.
            let sol = match kkt.solve(q.grad, &r, &t, &s.jac, Some(data.lambda)) {
                Some(sol) => sol,
                None if updated => {
                    refactor = true;
                    continue;
                }
                None => return Err(EqpFailure::Solve),
            };
            s.jac.times(q.jac, &sol.d, &mut lin);
            if active_rows_satisfied(s, q, &active, &lin) {
                break (sol, true);
            }
            if updated {
                refactor = true;
                continue;
            }
            if !kkt.tighten_row_regularization() {
                return Err(EqpFailure::ActiveRows);
            }
            // The solve on the loose factor still says which rows and
            // bounds to change: the round corrects from it, and the next
            // factorisation is the tight one, of the corrected guess. It
            // used to be solved again on a tight factor of the same guess
            // first, a factorisation more per step in the first shortcut
            // steps of the gait (BENCHMARKS.md, 2026-12-24, 09:34).
            refactor = true;
            break (sol, false);
        };
        changes = correct_active_set(s, &data.qp, &sol, &lin, &mut active, &mut dropped);
        if changes == 0 && !met {
            // Verified on a solve that missed its rows: solved again, on
            // the tight factor, before it counts.
            continue;
        }
        if changes == 0 {
            let KktSolution { d, y, mu } = sol;
            let mut lambda = y;
            let mut mu = mu;
            clip_signs(&active, &mut lambda, &mut mu);
            return Ok(EqpStep {
                d,
                lambda,
                mu,
                active,
                delta,
                corrections,
                shift_trials,
            });
        }
        corrections += 1;
        if changes > settings.max_changes_per_correction {
            break;
        }
    }
    Err(EqpFailure::Corrections {
        last_changes: changes,
    })
}

/// Factors `W = H + delta I` with the smallest `delta >= start` on IPOPT's
/// sequence that gives the inertia `(n, m)`; writes `W` into `w` and
/// returns `delta` with the number of shifts tried.  Starting
/// from the last shift (rather than from zero every time) saves one
/// factorisation per iteration on problems whose reduced Hessian stays
/// singular (collocation problems with unpenalised states).
fn factor_with_inertia(
    kkt: &mut KktSystem,
    s: &ProblemStructure,
    data: &EqpData<'_>,
    active: &ActiveSet,
    reg: &RegularizationSettings,
    w: &mut [f64],
    start: f64,
) -> Option<(f64, u32)> {
    let expected = kkt.expected_inertia();
    let mut delta = start;
    for attempt in 0..8 {
        w.copy_from_slice(data.qp.hess);
        for &slot in data.hess_diag {
            w[slot] += delta;
        }
        if let Some(inertia) = kkt.factor(w, data.qp.jac, &s.jac, active)
            && (inertia.positive, inertia.negative) == expected
        {
            return Some((delta, attempt + 1));
        }
        delta = if delta == 0.0 {
            reg.first
        } else if attempt == 0 && start > 0.0 {
            delta * reg.increase
        } else {
            delta * reg.increase_first
        };
    }
    None
}

/// Whether the active rows hold with equality (they may not when the
/// active Jacobian is rank-deficient and the targets inconsistent).
fn active_rows_satisfied(
    s: &ProblemStructure,
    data: &QpData<'_>,
    active: &ActiveSet,
    lin: &[f64],
) -> bool {
    (0..s.m).all(|i| {
        let value = data.c[i] + lin[i];
        let target = match active.rows[i] {
            Active::No => return true,
            Active::Upper => data.con_upper[i],
            Active::Lower | Active::Equal => data.con_lower[i],
        };
        (value - target).abs() <= ACTIVE_ROW_TOL * (1.0 + target.abs())
    })
}

/// How often a correction of this solve has dropped each row and bound
/// for a multiplier of the wrong sign.
///
/// A coordinate dropped a second time, and violated once inactive by no
/// more than the active rows are met ([`ACTIVE_ROW_TOL`]), is a degenerate
/// one, not a missed one: it duplicates active rows (on the gait, a swing
/// foot's height limit at a knot that the state exchange or the
/// periodicity ties to another, both active), its multiplier split among
/// them arbitrarily, and its value theirs to within the solve's accuracy.
/// Judged at [`FEAS_TOL`] it went in and out of the active set until the
/// corrections ran out (seed 20 of the gait, 24 rounds). After the first
/// drop the strict tolerance still holds: the looser one from the first
/// drop on took the baseline gait 24 iterations instead of 18 (measured).
struct Dropped {
    rows: Vec<u8>,
    vars: Vec<u8>,
}

impl Dropped {
    fn new(s: &ProblemStructure) -> Self {
        Self {
            rows: vec![0; s.m],
            vars: vec![0; s.n],
        }
    }
}

/// The tolerance of the feasibility at `value` of an inactive coordinate
/// dropped `drops` times.
fn inactive_tol(value: f64, drops: u8) -> f64 {
    let tol = if drops >= 2 { ACTIVE_ROW_TOL } else { FEAS_TOL };
    tol * (1.0 + value.abs())
}

/// Checks the solution as a QP solution and corrects `active`; returns the
/// number of changes (0: verified).
fn correct_active_set(
    s: &ProblemStructure,
    data: &QpData<'_>,
    sol: &KktSolution,
    lin: &[f64],
    active: &mut ActiveSet,
    dropped: &mut Dropped,
) -> usize {
    let mut changes = 0;
    for i in 0..s.m {
        let value = data.c[i] + lin[i];
        let bounds = (data.con_lower[i], data.con_upper[i]);
        let (state, drops) = (&mut active.rows[i], &mut dropped.rows[i]);
        changes += usize::from(correct_one(state, drops, value, bounds, sol.y[i]));
    }
    for j in 0..s.n {
        let value = data.z[j] + sol.d[j];
        let bounds = (s.var_lower[j], s.var_upper[j]);
        let (state, drops) = (&mut active.vars[j], &mut dropped.vars[j]);
        changes += usize::from(correct_one(state, drops, value, bounds, sol.mu[j]));
    }
    changes
}

/// One row's or bound's check: an active one whose multiplier has the
/// wrong sign is dropped (and counted in `drops`), an inactive one its
/// linearisation violates is added. Returns whether `state` changed.
fn correct_one(
    state: &mut Active,
    drops: &mut u8,
    value: f64,
    (lo, up): (f64, f64),
    multiplier: f64,
) -> bool {
    let tol = inactive_tol(value, *drops);
    let next = match *state {
        Active::Upper if multiplier < -SIGN_TOL => Active::No,
        Active::Lower if multiplier > SIGN_TOL => Active::No,
        Active::No if value > up + tol => Active::Upper,
        Active::No if value < lo - tol => Active::Lower,
        _ => return false,
    };
    if next == Active::No {
        *drops = drops.saturating_add(1);
    }
    *state = next;
    true
}

/// Zeroes multipliers within the sign tolerance on the wrong side.
fn clip_signs(active: &ActiveSet, lambda: &mut [f64], mu: &mut [f64]) {
    for (a, l) in active.rows.iter().zip(lambda.iter_mut()) {
        match a {
            Active::Upper => *l = l.max(0.0),
            Active::Lower => *l = l.min(0.0),
            _ => {}
        }
    }
    for (a, m) in active.vars.iter().zip(mu.iter_mut()) {
        match a {
            Active::Upper => *m = m.max(0.0),
            Active::Lower => *m = m.min(0.0),
            _ => {}
        }
    }
}

/// `g'd + 1/2 d'Wd` for `W` on the Hessian pattern.
pub(crate) fn model_value(
    hess_csc: &super::pattern::CscPattern,
    w: &[f64],
    grad: &[f64],
    d: &[f64],
    scratch: &mut [f64],
) -> f64 {
    sym_upper_times(hess_csc, w, d, scratch);
    dot(grad, d) + 0.5 * dot(d, scratch)
}

/// Linearised l1 violation `V_lin(d) = sum_i dist(c_i + J_i d, [l_i, u_i])`.
pub(crate) fn linearized_violation(
    jac: &JacobianPattern,
    jac_values: &[f64],
    c: &[f64],
    d: &[f64],
    con_lower: &[f64],
    con_upper: &[f64],
    scratch: &mut [f64],
) -> f64 {
    jac.times(jac_values, d, scratch);
    let mut sum = 0.0;
    for i in 0..c.len() {
        let v = c[i] + scratch[i];
        sum += (con_lower[i] - v).max(v - con_upper[i]).max(0.0);
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sqp::pattern::JacobianPattern;
    use crate::sqp::problem::BoundKind;

    /// One variable and two copies of the row `x <= 0.1`, as the gait's
    /// state exchange makes of two swing-height limits.
    fn twin_rows() -> ProblemStructure {
        ProblemStructure {
            n: 1,
            m: 2,
            var_lower: vec![f64::NEG_INFINITY],
            var_upper: vec![f64::INFINITY],
            con_lower: vec![f64::NEG_INFINITY; 2],
            con_upper: vec![0.1; 2],
            var_kind: vec![BoundKind::Free],
            con_kind: vec![BoundKind::Upper; 2],
            jac: JacobianPattern::new(2, 1, &[(0, 0), (1, 0)]).unwrap(),
            hess_triplets: None,
        }
    }

    /// Corrects `active` for the step whose row values are `value` and
    /// multipliers `y`.
    fn correct(
        s: &ProblemStructure,
        value: [f64; 2],
        y: [f64; 2],
        active: &mut ActiveSet,
        dropped: &mut Dropped,
    ) -> usize {
        let (z, grad, jac, hess) = ([0.0], [0.0], [1.0, 1.0], [1.0]);
        let data = QpData {
            z: &z,
            grad: &grad,
            c: &[0.0, 0.0],
            jac: &jac,
            hess: &hess,
            con_lower: &s.con_lower,
            con_upper: &s.con_upper,
        };
        let sol = KktSolution {
            d: vec![value[0]],
            y: y.to_vec(),
            mu: vec![0.0],
        };
        correct_active_set(s, &data, &sol, &value, active, dropped)
    }

    #[test]
    fn a_twin_row_dropped_twice_is_judged_as_well_as_the_active_rows_are_met() {
        let s = twin_rows();
        let mut active = ActiveSet {
            rows: vec![Active::Upper; 2],
            vars: vec![Active::No],
        };
        let mut dropped = Dropped::new(&s);
        // Both twins active, the multiplier split with a wrong sign on the
        // first: it is dropped. Inactive, it sits on its twin's value,
        // above the bound by the accuracy the active rows are met to: the
        // strict tolerance puts it back, and the two rounds repeat.
        let met = 0.1 - 6e-9;
        let over = 0.1 + 1.5e-8;
        let (split, twin_only) = ([-88.0, 379.0], [0.0, 291.0]);
        assert_eq!(correct(&s, [met, met], split, &mut active, &mut dropped), 1);
        assert_eq!(active.rows[0], Active::No);
        assert_eq!(
            correct(&s, [over, met], twin_only, &mut active, &mut dropped),
            1
        );
        assert_eq!(active.rows[0], Active::Upper);
        assert_eq!(correct(&s, [met, met], split, &mut active, &mut dropped), 1);
        assert_eq!(active.rows[0], Active::No);
        // Dropped a second time: verified, where the rounds went on until
        // the corrections ran out.
        assert_eq!(
            correct(&s, [over, met], twin_only, &mut active, &mut dropped),
            0
        );
        // A real violation still brings the row back.
        let far = 0.1 + 1e-5;
        assert_eq!(
            correct(&s, [far, met], twin_only, &mut active, &mut dropped),
            1
        );
    }
}
