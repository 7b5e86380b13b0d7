//! Each block's Hessian of `mu^T r`, exactly: the point's curvature in
//! its inputs `y`, then the congruence with the block's map `A`, the map's
//! own curvature and the row scale.
//!
//! Every second derivative of a block involves `q` or `v` (the rows are
//! affine in accelerations, forces and inputs), and the rows are at most
//! quadratic in `v` (rigid-body dynamics and point kinematics are), so:
//! - the columns of the `q` seeds come from dual numbers seeded along
//!   them, run through the analytic first derivatives;
//! - the columns of the `v` seeds of the dynamics, collocation and impact
//!   blocks from the closed-form Hessian of `mu . RNEA` in `v`
//!   ([`dynamics::rnea_velocity_hessian`]): inverse dynamics is their only
//!   curvature in `v`, and it is quadratic there (the `q` rows of those
//!   columns are the `q` columns' by symmetry). Before, differences of
//!   the `f64` first derivatives at `v` and `v + e_j` gave the same
//!   columns at the cost of `nv` derivative passes, as much as the dual
//!   pass itself.
//!
//! Only the seeds whose Hessian row is not identically zero are run. On
//! the gait a foot's height depends on the base pitch and that leg's three
//! joints only, so the frame-bound blocks seed 4 inputs and the contact
//! blocks 8 (the same four positions and velocities): seeds that fit one
//! dual pass all take it. Which seeds, and which entries survive, is found
//! once at a generic point (`sparsity.rs`).

use super::nlp::BlockEval;
use super::point::PointEval;
use super::problem::{Dircon, HESSIAN_CHUNK, HessianDual};
use nalgebra::{DMatrix, DVector};

/// One Hessian thread's evaluators: over dual numbers for the seeds'
/// passes, over `f64` for the blocks' values and the closed-form
/// velocity columns.
pub(crate) struct HessianWorkspace {
    pub dual: PointEval<HessianDual>,
    pub real: PointEval<f64>,
}

impl HessianWorkspace {
    pub fn new(model: &dynamics::Model, frames: &[usize]) -> dynamics::Result<Self> {
        Ok(Self {
            dual: PointEval::new(model, frames)?,
            real: PointEval::new(model, frames)?,
        })
    }
}

/// What a block's Hessian evaluation needs to know of its structure.
#[derive(Clone, Debug)]
pub(crate) struct HessianShape {
    /// The seeded point inputs (indices of `y` among `q`, `v`).
    pub seeds: Vec<usize>,
    /// The local variables with curvature of their own (not only through
    /// the row scale): where a projected Hessian lives.
    pub live: Vec<usize>,
    /// The stored local entries `(i, j)`, `i <= j`.
    pub entries: Vec<(usize, usize)>,
}

impl HessianShape {
    /// Every seed and every entry: the shape before detection.
    pub fn dense(block: &super::blocks::Block) -> Self {
        let nz = block.vars.len();
        Self {
            seeds: (0..2 * block.dims.nv).collect(),
            live: (0..nz).collect(),
            entries: (0..nz).flat_map(|i| (i..nz).map(move |j| (i, j))).collect(),
        }
    }
}

impl Dircon {
    /// `sum_r mu_r d2 r / dy2` at the block's point inputs `ev.y` (the
    /// module explains how), over `seeds`; NaN if the model evaluation
    /// fails.
    pub(crate) fn point_hessian(
        &self,
        ws: &mut HessianWorkspace,
        b: usize,
        ev: &BlockEval,
        mu: &[f64],
        seeds: &[usize],
    ) -> DMatrix<f64> {
        let block = &self.blocks[b];
        let (y_re, nv) = (&ev.y[..], block.dims.nv);
        let ny = y_re.len();
        let mut hy = DMatrix::<f64>::zeros(ny, ny);
        // Seeds that fit one dual pass all take it. Past that, a block whose
        // only curvature in `v` is inverse dynamics' takes its velocity
        // block in closed form and dual passes over the positions only;
        // any other block dual passes over all its seeds.
        let closed_form = block
            .dynamics_rows()
            .filter(|_| seeds.len() > HESSIAN_CHUNK);
        let dual_seeds: Vec<usize> = match closed_form {
            Some(_) => seeds.iter().copied().filter(|&s| s < nv).collect(),
            None => seeds.to_vec(),
        };
        let mut y: Vec<HessianDual> = y_re.iter().map(|&v| HessianDual::constant(v)).collect();
        let mut r = vec![HessianDual::constant(0.0); block.rows()];
        let mut jr = DMatrix::from_element(block.rows(), ny, HessianDual::constant(0.0));
        for chunk in dual_seeds.chunks(HESSIAN_CHUNK) {
            for (yi, &v) in y.iter_mut().zip(y_re) {
                *yi = HessianDual::constant(v);
            }
            for (k, &s) in chunk.iter().enumerate() {
                y[s] = HessianDual::seeded(y_re[s], k);
            }
            if block.rows_at(&mut ws.dual, &y, &mut r, &mut jr).is_err() {
                hy.fill(f64::NAN);
                return hy;
            }
            for (row, &m) in mu.iter().enumerate() {
                if m == 0.0 {
                    continue;
                }
                for j in 0..ny {
                    let e = &jr[(row, j)].eps;
                    for (k, &s) in chunk.iter().enumerate() {
                        hy[(j, s)] += m * e[k];
                    }
                }
            }
        }
        if let Some(first) = closed_form {
            if ws
                .real
                .velocity_hessian(&y_re[..nv], &mu[first..first + nv])
                .is_err()
            {
                hy.fill(f64::NAN);
                return hy;
            }
            // A velocity seed's column: its positions' rows by symmetry,
            // its velocities' from the closed form, and nothing else (the
            // rows are affine in every other input).
            let hvv = &ws.real.data.velocity_hessian;
            for &s in seeds.iter().filter(|&&s| s >= nv) {
                for j in 0..nv {
                    hy[(j, s)] = hy[(s, j)];
                    hy[(nv + j, s)] = hvv[(j, s - nv)];
                }
            }
        }
        // Rows of the seeds from symmetry where the partner is unseeded;
        // seeded pairs are averaged (they agree up to rounding). Pairs of
        // unseeded inputs have no curvature.
        let mut seeded = vec![false; ny];
        seeds.iter().for_each(|&s| seeded[s] = true);
        for &i in seeds {
            for j in 0..ny {
                if !seeded[j] {
                    hy[(i, j)] = hy[(j, i)];
                } else if j > i {
                    let s = 0.5 * (hy[(i, j)] + hy[(j, i)]);
                    hy[(i, j)] = s;
                    hy[(j, i)] = s;
                }
            }
        }
        hy
    }

    /// Block `b`'s Hessian `sum_r mu_r d2 r / dz2` (dense, local order)
    /// in the workspace `ws` (one per thread).
    pub(crate) fn block_hessian(
        &self,
        ws: &mut HessianWorkspace,
        b: usize,
        ev: &BlockEval,
        mu: &[f64],
        shape: &HessianShape,
    ) -> DMatrix<f64> {
        let hy = self.point_hessian(ws, b, ev, mu, &shape.seeds);
        let g = point_gradient(ev, mu);
        let mut hz = self.curvature_in_z(b, ev, &g, &hy);
        self.add_row_scale_arrow(b, ev, &g, &mut hz);
        hz
    }

    /// `s (A^T H_y A + sum_i g_i d2 y_i / dz2)`: the point's curvature
    /// carried to the block's variables, with the map's own and the row
    /// scale `s`, but not the row scale's first-order term (an arrow
    /// through the time step). What [`HessianShape::live`] is found from.
    /// `g` is [`point_gradient`].
    pub(crate) fn curvature_in_z(
        &self,
        b: usize,
        ev: &BlockEval,
        g: &[f64],
        hy: &DMatrix<f64>,
    ) -> DMatrix<f64> {
        let block = &self.blocks[b];
        let mut hz = congruence(&ev.a, hy);
        block.map_curvature(&ev.z, g, &mut hz);
        if let Some((s, _, _)) = block.row_scale(&ev.z) {
            hz *= s;
        }
        hz
    }

    /// The row scale's arrow: `d2 (s r) = s d2 r + ds (e_k grad^T + grad
    /// e_k^T)`, with grad the gradient of the unscaled `mu^T r`, `A^T g`
    /// (`g` is [`point_gradient`]).
    pub(crate) fn add_row_scale_arrow(
        &self,
        b: usize,
        ev: &BlockEval,
        g: &[f64],
        hz: &mut DMatrix<f64>,
    ) {
        if let Some((_, k, ds)) = self.blocks[b].row_scale(&ev.z) {
            let grad = ev.a.transpose() * DVector::from_column_slice(g);
            for c in 0..ev.z.len() {
                hz[(k, c)] += ds * grad[c];
                hz[(c, k)] += ds * grad[c];
            }
        }
    }
}

/// `g = R^T mu`: the gradient of `mu^T r` in the point inputs.
pub(crate) fn point_gradient(ev: &BlockEval, mu: &[f64]) -> Vec<f64> {
    (0..ev.y.len())
        .map(|j| mu.iter().enumerate().map(|(r, m)| m * ev.jr[(r, j)]).sum())
        .collect()
}

/// `A^T H A` visiting only the nonzeros of `A`: the block maps are
/// selections but for the collocation's spline (five entries per row), so
/// the dense product did some twenty times the work.
fn congruence(a: &DMatrix<f64>, h: &DMatrix<f64>) -> DMatrix<f64> {
    let (ny, nz) = a.shape();
    let cols: Vec<Vec<(usize, f64)>> = (0..nz)
        .map(|c| {
            (0..ny)
                .filter_map(|r| {
                    let v = a[(r, c)];
                    (v != 0.0).then_some((r, v))
                })
                .collect()
        })
        .collect();
    // H A, column by column.
    let mut ha = DMatrix::<f64>::zeros(ny, nz);
    for (c, col) in cols.iter().enumerate() {
        for &(r, v) in col {
            ha.column_mut(c).axpy(v, &h.column(r), 1.0);
        }
    }
    DMatrix::from_fn(nz, nz, |i, j| {
        cols[i].iter().map(|&(r, v)| v * ha[(r, j)]).sum()
    })
}

/// The nearest positive semidefinite matrix (Frobenius norm) to `h` on the
/// variables `live`, zero elsewhere: the eigen-decomposition of that
/// principal submatrix with its negative eigenvalues set to zero. The
/// entries outside it are the row scale's arrow, which is dropped.
pub(crate) fn project_psd(h: &DMatrix<f64>, live: &[usize]) -> DMatrix<f64> {
    let n = live.len();
    let sub = DMatrix::from_fn(n, n, |i, j| h[(live[i], live[j])]);
    let eig = nalgebra::SymmetricEigen::new(sub);
    let clipped = eig.eigenvalues.map(|l| l.max(0.0));
    let p = &eig.eigenvectors * DMatrix::from_diagonal(&clipped) * eig.eigenvectors.transpose();
    let mut out = DMatrix::zeros(h.nrows(), h.ncols());
    for (i, &li) in live.iter().enumerate() {
        for (j, &lj) in live.iter().enumerate() {
            out[(li, lj)] = p[(i, j)];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn congruence_matches_the_dense_product() {
        let a = DMatrix::from_fn(5, 4, |i, j| {
            if (i + 2 * j) % 3 == 0 {
                1.0 + i as f64
            } else {
                0.0
            }
        });
        let m = DMatrix::from_fn(5, 5, |i, j| (i as f64 - j as f64).cos());
        let h = &m + m.transpose();
        let dense = a.transpose() * &h * &a;
        assert!((congruence(&a, &h) - dense).abs().max() < 1e-12);
    }

    #[test]
    fn projection_is_psd_on_its_support_and_zero_elsewhere() {
        let h = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 5.0, 2.0, 1.0, 0.0, 5.0, 0.0, 0.0]);
        let p = project_psd(&h, &[0, 1]);
        // [[1, 2], [2, 1]] has eigenvalues 3 and -1: the projection keeps 3.
        assert!((p[(0, 0)] - 1.5).abs() < 1e-12 && (p[(0, 1)] - 1.5).abs() < 1e-12);
        assert_eq!(p[(0, 2)], 0.0);
        assert_eq!(p[(2, 2)], 0.0);
        let eig = nalgebra::SymmetricEigen::new(p);
        assert!(eig.eigenvalues.iter().all(|&l| l > -1e-12));
    }
}
