//! The true sparsity of each block's Jacobian and Hessian, found once.
//!
//! A block's local Jacobian is a dense `rows x vars` matrix, but many of its
//! entries are zero whatever the point (a collocation block's position rows
//! do not depend on the inputs or forces, no row on the base's x ...). The
//! QP carried those zeros: on the gait 73k Jacobian entries of which 30k
//! are not identically zero, and Clarabel's factorisations were half of the
//! solve. An entry that is exactly zero at a generic point (pseudo-random
//! inside the bounds) is zero everywhere but on a set of measure zero, so it
//! is dropped.
//!
//! The same holds for the Hessian, sampled with generic multipliers: its
//! dual passes seed only the point inputs with curvature, and it keeps the
//! entries that are not identically zero plus the dense square of its live
//! variables (where a projected block fills in). On the gait: 150,144
//! Hessian entries when every pair of a block's variables was kept, 96,938
//! now (the inputs `u` enter linearly and drop out; a foot's kinematics
//! touch only the pitch and that leg's joints).

use super::hessian::{HessianShape, HessianWorkspace, point_gradient};
use super::nlp::BlockEval;
use super::problem::Dircon;

/// What one block keeps.
#[derive(Clone, Debug)]
pub(crate) struct BlockSparsity {
    /// Local (row, var) Jacobian entries, row by row.
    pub jacobian: Vec<(usize, usize)>,
    pub hessian: HessianShape,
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

/// Finds every block's sparsity (`ws`: one thread's evaluators).
pub(crate) fn detect(
    p: &Dircon,
    evals: &mut [BlockEval],
    ws: &mut HessianWorkspace,
) -> Vec<BlockSparsity> {
    let z = generic_point(p);
    let mut out = Vec::with_capacity(evals.len());
    for (b, ev) in evals.iter_mut().enumerate() {
        p.eval_block(&mut ws.real, b, &z, ev);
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
        let hessian = hessian_shape(p, b, ev, ws);
        out.push(BlockSparsity { jacobian, hessian });
    }
    out
}

/// Block `b`'s Hessian shape, from its dense one at the point of `ev`.
fn hessian_shape(p: &Dircon, b: usize, ev: &BlockEval, ws: &mut HessianWorkspace) -> HessianShape {
    let dense = HessianShape::dense(&p.blocks[b]);
    let mu: Vec<f64> = (0..ev.r.len()).map(|r| 0.5 + scatter(r + 31 * b)).collect();
    let hy = p.point_hessian(ws, b, ev, &mu, &dense.seeds);
    let nonzero_row = |h: &nalgebra::DMatrix<f64>, i: usize| h.row(i).iter().any(|&x| x != 0.0);
    let seeds = dense
        .seeds
        .iter()
        .copied()
        .filter(|&i| nonzero_row(&hy, i))
        .collect();
    let g = point_gradient(ev, &mu);
    let core = p.curvature_in_z(b, ev, &g, &hy);
    let live: Vec<usize> = (0..core.nrows())
        .filter(|&i| nonzero_row(&core, i))
        .collect();
    let mut full = core;
    p.add_row_scale_arrow(b, ev, &g, &mut full);
    let mut is_live = vec![false; full.nrows()];
    live.iter().for_each(|&i| is_live[i] = true);
    let entries = dense
        .entries
        .into_iter()
        .filter(|&(i, j)| (is_live[i] && is_live[j]) || full[(i, j)] != 0.0)
        .collect();
    HessianShape {
        seeds,
        live,
        entries,
    }
}
