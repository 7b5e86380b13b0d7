//! The true sparsity of each block's Jacobian, found once.
//!
//! A block's local Jacobian is a dense `rows x vars` matrix, but many of its
//! entries are zero whatever the point (a collocation block's position rows
//! do not depend on the inputs or forces, no row on the base's x ...). The
//! QP carried those zeros: on the gait 73k Jacobian entries of which 30k
//! are not identically zero, and Clarabel's factorisations were half of the
//! solve. An entry that is exactly zero at a generic point (pseudo-random
//! inside the bounds) is zero everywhere but on a set of measure zero, so it
//! is dropped. (The Hessian keeps each block's dense pattern: restricting
//! it to the variables it touches, measured on the gait, sent the solver
//! down another path that stalled.)

use super::nlp::BlockEval;
use super::problem::Dircon;

/// What one block keeps.
#[derive(Clone, Debug)]
pub(crate) struct BlockSparsity {
    /// Local (row, var) Jacobian entries, row by row.
    pub jacobian: Vec<(usize, usize)>,
}

/// A number in [0, 1) that depends on `i` in no regular way (the golden
/// ratio's multiples, fractional parts).
fn scatter(i: usize) -> f64 {
    ((i as f64 + 0.5) * 0.618_033_988_749_895).fract()
}

/// A generic point inside the bounds.
fn generic_point(p: &Dircon) -> Vec<f64> {
    (0..p.layout.n)
        .map(|j| {
            let (lo, hi) = (p.lower[j], p.upper[j]);
            let s = 0.25 + 0.5 * scatter(j);
            match (lo.is_finite(), hi.is_finite()) {
                (true, true) => lo + s * (hi - lo),
                (true, false) => lo + 0.5 + s,
                (false, true) => hi - 0.5 - s,
                (false, false) => s - 0.5,
            }
        })
        .collect()
}

/// Finds every block's sparsity.
pub(crate) fn detect(p: &mut Dircon, evals: &mut [BlockEval]) -> Vec<BlockSparsity> {
    let z = generic_point(p);
    let mut out = Vec::with_capacity(evals.len());
    for (b, ev) in evals.iter_mut().enumerate() {
        p.eval_block(b, &z, ev);
        let (nr, nz) = (ev.jz.nrows(), ev.jz.ncols());
        let mut jacobian = Vec::new();
        for r in 0..nr {
            for c in 0..nz {
                // A non-finite sample keeps the entry: never drop by accident.
                if ev.jz[(r, c)] != 0.0 {
                    jacobian.push((r, c));
                }
            }
        }
        out.push(BlockSparsity { jacobian });
    }
    out
}
