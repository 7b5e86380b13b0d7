//! Solving a transcribed problem, with time-step continuation.
//!
//! The time steps enter the collocation nonlinearly, and from a poor
//! initial guess a first SQP step that moves them together with everything
//! else lands where the QPs are badly conditioned (measured on the hopper
//! test: QP failure after two iterations). Solving first with every time
//! step pinned at its initial value, then again with the steps free from
//! that solution (same solver, multipliers warm-started), converges: the
//! first problem is close to a fixed-grid collocation, the second starts
//! near its answer.

use super::nlp::DirconNlp;
use crate::sqp::{SqpError, SqpSettings, SqpSolution, SqpSolver, WarmStart};

/// What [`solve`] did.
#[derive(Debug)]
pub struct DirconSolve {
    pub solution: SqpSolution,
    /// The pinned-time-step stage's solution, when there was one.
    pub pinned: Option<SqpSolution>,
}

impl DirconSolve {
    /// SQP iterations of both stages.
    pub fn iterations(&self) -> usize {
        self.solution.iterations + self.pinned.as_ref().map_or(0, |p| p.iterations)
    }
}

/// Solves from `z0`; with `time_continuation`, in two stages as the module
/// explains (skipped when no time step is free).
pub fn solve(
    nlp: &mut DirconNlp,
    z0: &[f64],
    settings: SqpSettings,
    time_continuation: bool,
) -> Result<DirconSolve, SqpError> {
    let hs = nlp.problem.layout.h.clone();
    let free = hs
        .iter()
        .any(|&h| nlp.problem.lower[h] < nlp.problem.upper[h]);
    if !(time_continuation && free) {
        let solution = SqpSolver::new(nlp, settings)?.solve(nlp, z0, None)?;
        return Ok(DirconSolve {
            solution,
            pinned: None,
        });
    }
    let saved: Vec<(f64, f64)> = hs
        .iter()
        .map(|&h| (nlp.problem.lower[h], nlp.problem.upper[h]))
        .collect();
    for &h in &hs {
        let v = z0[h].clamp(nlp.problem.lower[h], nlp.problem.upper[h]);
        nlp.problem.lower[h] = v;
        nlp.problem.upper[h] = v;
    }
    // Pinned bounds change the QP's structure (equalities instead of
    // ranges), so each stage has its own solver.
    let pinned = SqpSolver::new(nlp, settings.clone()).and_then(|mut s| s.solve(nlp, z0, None));
    for (&h, &(lo, hi)) in hs.iter().zip(&saved) {
        nlp.problem.lower[h] = lo;
        nlp.problem.upper[h] = hi;
    }
    let pinned = pinned?;
    let start = if pinned.status.is_converged() {
        pinned.z.clone()
    } else {
        z0.to_vec()
    };
    let warm = pinned.status.is_converged().then(|| WarmStart {
        constraint_multipliers: &pinned.constraint_multipliers,
        bound_multipliers: &pinned.bound_multipliers,
        scaling: None,
    });
    let solution = SqpSolver::new(nlp, settings)?.solve(nlp, &start, warm)?;
    Ok(DirconSolve {
        solution,
        pinned: Some(pinned),
    })
}
