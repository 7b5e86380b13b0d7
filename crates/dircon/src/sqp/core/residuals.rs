//! KKT measures of the scaled problem, IPOPT-style:
//!
//! - primal infeasibility `inf_pr = max_i dist(c_i, [l_i, u_i])`;
//! - dual infeasibility `inf_du = |g + J'lambda + mu|_inf / s_d`, where
//!   `s_d = max(s_max, mean |multiplier|) / s_max` (`s_max = 100`) keeps
//!   large multipliers from making stationarity unreachable in absolute
//!   terms; a multiplier of the wrong sign for its bound counts here too;
//! - complementarity `max |multiplier * gap to its bound|` over the gaps on
//!   the feasible side (a bound's violation is primal infeasibility and
//!   counted there, not twice), scaled alike.

use super::super::problem::BoundKind;
use super::super::structure::ProblemStructure;
use super::iterate::Iterate;
use crate::sqp::pattern::norm_inf;

const S_MAX: f64 = 100.0;

/// The measures at one iterate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct KktResiduals {
    pub inf_pr: f64,
    pub inf_pr_unscaled: f64,
    pub inf_du: f64,
    pub complementarity: f64,
}

impl KktResiduals {
    /// The largest of the three scaled measures.
    pub fn error(&self) -> f64 {
        self.inf_pr.max(self.inf_du).max(self.complementarity)
    }
}

/// Computes the measures; `scratch` has length `n`.
pub(crate) fn kkt_residuals(
    s: &ProblemStructure,
    con_lower: &[f64],
    con_upper: &[f64],
    row_scale: &[f64],
    it: &Iterate,
    scratch: &mut [f64],
) -> KktResiduals {
    let mut inf_pr = 0.0f64;
    let mut inf_pr_unscaled = 0.0f64;
    let mut compl = 0.0f64;
    let mut sign_violation = 0.0f64;
    for i in 0..s.m {
        let c = it.c[i];
        let v = (con_lower[i] - c).max(c - con_upper[i]).max(0.0);
        inf_pr = inf_pr.max(v);
        inf_pr_unscaled = inf_pr_unscaled.max(v / row_scale[i]);
        let (gap_lo, gap_up) = (c - con_lower[i], con_upper[i] - c);
        side_measures(
            s.con_kind[i],
            it.lambda[i],
            gap_lo,
            gap_up,
            &mut compl,
            &mut sign_violation,
        );
    }
    for j in 0..s.n {
        let z = it.z[j];
        let (gap_lo, gap_up) = (z - s.var_lower[j], s.var_upper[j] - z);
        side_measures(
            s.var_kind[j],
            it.mu[j],
            gap_lo,
            gap_up,
            &mut compl,
            &mut sign_violation,
        );
    }
    // Stationarity.
    scratch.copy_from_slice(&it.grad);
    s.jac.add_transpose_times(&it.jac, &it.lambda, scratch);
    for (r, mu) in scratch.iter_mut().zip(&it.mu) {
        *r += mu;
    }
    let mult_sum: f64 = it.lambda.iter().chain(&it.mu).map(|v| v.abs()).sum();
    let count = (s.m + s.n).max(1) as f64;
    let s_d = (S_MAX.max(mult_sum / count)) / S_MAX;
    KktResiduals {
        inf_pr,
        inf_pr_unscaled,
        inf_du: norm_inf(scratch).max(sign_violation) / s_d,
        complementarity: compl / s_d,
    }
}

/// Complementarity and sign violation of one multiplier.
fn side_measures(
    kind: BoundKind,
    mult: f64,
    gap_lo: f64,
    gap_up: f64,
    compl: &mut f64,
    sign_violation: &mut f64,
) {
    match kind {
        BoundKind::Equal => {}
        _ if mult > 0.0 => {
            if kind.has_upper() {
                *compl = compl.max((mult * gap_up.max(0.0)).abs());
            } else {
                *sign_violation = sign_violation.max(mult);
            }
        }
        _ if mult < 0.0 => {
            if kind.has_lower() {
                *compl = compl.max((mult * gap_lo.max(0.0)).abs());
            } else {
                *sign_violation = sign_violation.max(-mult);
            }
        }
        _ => {}
    }
}
