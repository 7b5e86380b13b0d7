//! The equality-constrained KKT system on a guessed active set, factored by
//! faer with **one fixed structure** for every active set:
//!
//! ```text
//!     [ W    J' ] [d]   [ -g ]        W: Hessian (or I), n x n
//!     [ J   -D  ] [y] = [  r ]        J: all m constraint rows
//! ```
//!
//! An inactive row keeps its structural entries with value zero and `D = 1`,
//! which forces `y_i = 0`; an active row has its Jacobian row and a tiny
//! `D = delta_c` (regularisation for a rank-deficient active Jacobian).  A
//! variable held at a bound has its row and column of `W` and `J` zeroed and
//! `W_jj = 1`, which pins `d_j`.  So the sparsity never changes and the
//! symbolic factorisation is done once for the whole solve; an active-set
//! guess costs one numeric LDL^T.  Iterative refinement against the
//! unregularised matrix (`D = 0` on active rows) removes the effect of
//! `delta_c` from the solution.
//!
//! What is factored is the matrix equilibrated, `S K S` with `S_ii = 1 /
//! sqrt(max_j |K_ij|)` (one Ruiz pass; same inertia, by Sylvester's law),
//! `delta_c` on its diagonal: the gait's KKT entries span many orders of
//! magnitude, and unequilibrated the first solve's residual was about 1e-4
//! of the right-hand side, a tenth per refinement step; equilibrated, a
//! hundredth per step (measured on the default gait: 132 refinement
//! residuals in all instead of 226). Three passes refined no better and
//! cost more (seeds 1-20: median 1.57 s, max 2.44 s against 1.48 s and
//! 2.11 s).
//!
//! Uses: the equality-QP shortcut (`eqp.rs`), the second-order correction
//! and the least-squares multiplier estimate.

mod pinned;
mod update;

use super::factor::{Inertia, SymmetricFactor};
use super::pattern::{
    CscBuilder, CscPattern, HessianPattern, JacobianPattern, norm_inf, sym_upper_times,
};
use super::qp::{Active, ActiveSet};

/// Regularisation of active rows (in the equilibrated matrix) for the
/// least-change solves: the start's projection and the multiplier
/// estimate, which only ask for a least-squares answer.
const DELTA_C: f64 = 1e-9;

/// Regularisation of active rows for the shortcut's solves, which must
/// meet their active rows. Against `DELTA_C` (LDL^T factorisations counted
/// with a print, 2026-12-24): the default gait 19 instead of 20, seeds 1-20
/// 463 instead of 497 and seeds 21-40 556 instead of 599, in 229 and 252
/// iterations against 233 and 252, as fewer first solves miss nearly
/// dependent active rows and need [`DELTA_C_TIGHT`]. 1e-11 gave 467 on
/// seeds 1-20; 1e-12 took them 298 iterations. Used for every solve (the
/// least-change ones too), 1e-10 also moved the 2 m stride's projected
/// start in its fourth digit, and telling that gait infeasible took 149
/// iterations instead of 24.
const DELTA_C_SHORTCUT: f64 = 1e-10;

/// The tighter regularisation of [`KktSystem::tighten_row_regularization`].
const DELTA_C_TIGHT: f64 = 1e-13;

/// Passes of the KKT matrix's equilibration.
const RUIZ_PASSES: usize = 1;

/// At most this many refinement steps per solve (each one triangular solve
/// and one product with the matrix).
const MAX_REFINEMENT_STEPS: usize = 10;

/// Refinement stops once a step shrinks the residual by less than this
/// factor: near-dependent active rows make it contract slowly, and with
/// the multiplier-shifted right-hand side the residual left is already
/// small in absolute terms.
const SLOW_CONTRACTION: f64 = 0.5;

/// The fixed-structure KKT matrix and its factorisation.
pub(crate) struct KktSystem {
    n: usize,
    m: usize,
    pattern: CscPattern,
    /// `W`'s and `J`'s columns, for the pinned variables' products.
    pinned_columns: pinned::PinnedColumns,
    /// Row and column of each slot.
    slot_rc: Vec<(usize, usize)>,
    nnz_h: usize,
    var_diag: Vec<usize>,
    con_diag: Vec<usize>,
    jac_slot: Vec<usize>,
    values: Vec<f64>,
    /// `values` with `D = 0` on active rows, for refinement.
    exact: Vec<f64>,
    factor: SymmetricFactor,
    /// The unmasked `W` and `J` of the last assembly.
    w_full: Vec<f64>,
    jac_full: Vec<f64>,
    fixed: Vec<bool>,
    active_row: Vec<bool>,
    scratch: Vec<f64>,
    resid: Vec<f64>,
    /// `D` of the active rows.
    delta_c: f64,
    /// Symmetric equilibration `S` of the factored matrix `S K S`.
    scale: Vec<f64>,
    row_max: Vec<f64>,
    /// Diagonal slot of every coordinate (variables, then rows).
    diag_slot: Vec<usize>,
    /// The upper triangle by rows: for row `r`, the `(column, slot)` of its
    /// entries right of the diagonal (a column of the symmetric matrix is
    /// its stored column plus this row).
    row_entries: Vec<Vec<(usize, usize)>>,
    /// What the factor `F` holds: the active set, the factored diagonal
    /// and the inertia of the last full factorisation.
    base: Option<update::Base>,
    /// The Schur-complement update in use over `F`, if the active set
    /// changed since (see `update.rs`).
    border: Option<update::Border>,
    /// Numeric LDL^T factorisations done.
    pub factorizations: usize,
}

/// Solution of one KKT solve.
pub(crate) struct KktSolution {
    pub d: Vec<f64>,
    /// Multipliers of the rows (zero for inactive rows).
    pub y: Vec<f64>,
    /// Multipliers of the pinned variables (zero for the others).
    pub mu: Vec<f64>,
}

impl KktSystem {
    pub fn new(hess: &HessianPattern, jac: &JacobianPattern) -> Result<Self, String> {
        let (n, m) = (jac.n, jac.m);
        let mut b = CscBuilder::default();
        // The Hessian block first, in its own CSC order, so that its slots
        // keep their numbers.
        for j in 0..n {
            for p in hess.csc.colptr[j]..hess.csc.colptr[j + 1] {
                b.push(hess.csc.rowval[p], j);
            }
        }
        let jac_handles: Vec<usize> = (0..jac.nnz())
            .map(|k| b.push(jac.cols[k], n + jac.rows[k]))
            .collect();
        let con_handles: Vec<usize> = (0..m).map(|i| b.push(n + i, n + i)).collect();
        let (pattern, slots) = b.build(n + m, n + m);
        let nnz_h = hess.csc.nnz();
        let mut slot_rc = vec![(0, 0); pattern.nnz()];
        for c in 0..pattern.ncols {
            for p in pattern.colptr[c]..pattern.colptr[c + 1] {
                slot_rc[p] = (pattern.rowval[p], c);
            }
        }
        let factor = SymmetricFactor::new(&pattern)?;
        let con_diag: Vec<usize> = con_handles.iter().map(|&h| slots[h]).collect();
        let diag_slot = hess.diag_slot.iter().chain(&con_diag).copied().collect();
        let mut row_entries = vec![Vec::new(); n + m];
        for c in 0..pattern.ncols {
            for p in pattern.colptr[c]..pattern.colptr[c + 1] {
                if pattern.rowval[p] < c {
                    row_entries[pattern.rowval[p]].push((c, p));
                }
            }
        }
        Ok(Self {
            n,
            m,
            slot_rc,
            nnz_h,
            var_diag: hess.diag_slot.clone(),
            con_diag,
            jac_slot: jac_handles.iter().map(|&h| slots[h]).collect(),
            values: vec![0.0; pattern.nnz()],
            exact: vec![0.0; pattern.nnz()],
            factor,
            w_full: vec![0.0; nnz_h],
            jac_full: vec![0.0; jac.nnz()],
            fixed: vec![false; n],
            active_row: vec![false; m],
            scratch: vec![0.0; n + m],
            resid: vec![0.0; n + m],
            delta_c: DELTA_C,
            scale: vec![1.0; n + m],
            row_max: vec![0.0; n + m],
            diag_slot,
            row_entries,
            base: None,
            border: None,
            factorizations: 0,
            pinned_columns: pinned::PinnedColumns::new(&hess.csc, jac),
            pattern,
        })
    }

    /// Non-zeros of the KKT matrix (upper triangle) and of its factor.
    pub fn nnz(&self) -> (usize, usize) {
        (self.pattern.nnz(), self.factor.factor_nnz())
    }

    /// Fills the matrix for Hessian values `w` (on the Hessian pattern, any
    /// shift included), Jacobian values `jac` and the active set, then
    /// factors it.  Returns the inertia (`None`: singular).  The expected
    /// inertia of a well-posed equality QP is `n` positive, `m` negative.
    pub fn factor(
        &mut self,
        w: &[f64],
        jac: &[f64],
        pattern: &JacobianPattern,
        active: &ActiveSet,
    ) -> Option<Inertia> {
        self.w_full.copy_from_slice(w);
        self.jac_full.copy_from_slice(jac);
        self.assemble(pattern, active);
        self.factor_assembled()
    }

    /// Fills `values` and `exact` from the last `W` and `J` for an active
    /// set (no factorisation, no equilibration).
    fn assemble(&mut self, pattern: &JacobianPattern, active: &ActiveSet) {
        let (n, m) = (self.n, self.m);
        for j in 0..n {
            self.fixed[j] = active.vars[j] != Active::No;
        }
        for i in 0..m {
            self.active_row[i] = active.rows[i] != Active::No;
        }
        // The Hessian's slots come first, in its own order (see `new`).
        let (hessian, rest) = self.values.split_at_mut(self.nnz_h);
        for ((v, &(r, c)), &wp) in hessian.iter_mut().zip(&self.slot_rc).zip(&self.w_full) {
            *v = if self.fixed[r] || self.fixed[c] {
                0.0
            } else {
                wp
            };
        }
        rest.fill(0.0);
        for j in 0..n {
            if self.fixed[j] {
                self.values[self.var_diag[j]] = 1.0;
            }
        }
        for (k, &slot) in self.jac_slot.iter().enumerate() {
            if self.active_row[pattern.rows[k]] && !self.fixed[pattern.cols[k]] {
                self.values[slot] += self.jac_full[k];
            }
        }
        for i in 0..m {
            let slot = self.con_diag[i];
            self.values[slot] = if self.active_row[i] { 0.0 } else { -1.0 };
        }
        self.exact.copy_from_slice(&self.values);
    }

    /// Equilibrates, regularises and factors the assembled matrix; it
    /// becomes the base of later updates.
    fn factor_assembled(&mut self) -> Option<Inertia> {
        self.border = None;
        self.equilibrate();
        for i in 0..self.m {
            if self.active_row[i] {
                self.values[self.con_diag[i]] = -self.delta_c;
            }
        }
        self.factorizations += 1;
        let inertia = self.factor.ldlt(&self.values, 1e-14);
        self.base = inertia.map(|inertia| update::Base {
            fixed: self.fixed.clone(),
            active_row: self.active_row.clone(),
            diag: self.diag_slot.iter().map(|&p| self.values[p]).collect(),
            inertia,
        });
        inertia
    }

    /// Symmetric Ruiz equilibration of `values` in place: passes of `S <- S
    /// / sqrt(max_j |K_ij|)` towards unit row norms, `scale` their product.
    fn equilibrate(&mut self) {
        self.scale.fill(1.0);
        let (colptr, rowval) = (&self.pattern.colptr, &self.pattern.rowval);
        for _ in 0..RUIZ_PASSES {
            // By columns, the column's own maximum in a register: the
            // upper triangle's rows never reach past the column.
            self.row_max.fill(0.0);
            for c in 0..self.pattern.ncols {
                let mut col_max = 0.0f64;
                for p in colptr[c]..colptr[c + 1] {
                    let (a, r) = (self.values[p].abs(), rowval[p]);
                    col_max = col_max.max(a);
                    self.row_max[r] = self.row_max[r].max(a);
                }
                self.row_max[c] = self.row_max[c].max(col_max);
            }
            for (m, s) in self.row_max.iter_mut().zip(&mut self.scale) {
                *m = if *m > 0.0 { 1.0 / m.sqrt() } else { 1.0 };
                *s *= *m;
            }
            for c in 0..self.pattern.ncols {
                let sc = self.row_max[c];
                for p in colptr[c]..colptr[c + 1] {
                    self.values[p] *= self.row_max[rowval[p]] * sc;
                }
            }
        }
    }

    /// `x <- K^-1 x` with the factored `S K S`: `S (S K S)^-1 S x`, through
    /// the Schur-complement update if the active set changed since.
    fn solve_factored(&mut self, x: &mut [f64]) -> bool {
        if self.base.is_none() {
            return false;
        }
        x.iter_mut().zip(&self.scale).for_each(|(v, s)| *v *= s);
        let solved = match &self.border {
            None => self.factor.solve_in_place(x),
            Some(border) => border.solve(&mut self.factor, x),
        };
        if !solved {
            return false;
        }
        x.iter_mut().zip(&self.scale).for_each(|(v, s)| *v *= s);
        true
    }

    /// Switches the next factorisations to a far smaller regularisation of
    /// the active rows; `false` if it already is. For active rows that are
    /// nearly dependent but consistent (the first QPs' active sets on the
    /// gait): `D = 1e-9` left their residual near 1e-5, which refinement
    /// cannot remove (measured), and the shortcut then gave up; at the
    /// shortcut's 1e-10 fewer solves, but still some, miss them.
    pub fn tighten_row_regularization(&mut self) -> bool {
        let loose = self.delta_c > DELTA_C_TIGHT;
        self.delta_c = DELTA_C_TIGHT;
        loose
    }

    /// The least-change solves' regularisation of the active rows.
    pub fn least_change_row_regularization(&mut self) {
        self.delta_c = DELTA_C;
    }

    /// The shortcut's regularisation of the active rows.
    pub fn shortcut_row_regularization(&mut self) {
        self.delta_c = DELTA_C_SHORTCUT;
    }

    /// Expected inertia for a well-posed system.
    pub fn expected_inertia(&self) -> (usize, usize) {
        (self.n, self.m)
    }

    /// Solves for gradient `g`, row targets `r` (used on active rows: the
    /// system imposes `J_i d = r_i`) and pinned steps `t` (used on pinned
    /// variables), with iterative refinement (see [`KktSystem::refine`]).
    ///
    /// With a multiplier estimate `y0` the unknowns are `d` and the change
    /// `y - y0`, so that the right-hand side is the gradient of the
    /// Lagrangian at `y0`, which vanishes at a solution, instead of `g`,
    /// which does not: refinement's relative accuracy then becomes an
    /// absolute accuracy that shrinks with the KKT error, and a few steps
    /// suffice where, near the gait's solution, ten left the residual at
    /// 1e-8 of the right-hand side, contracting by a tenth a step
    /// (measured).
    pub fn solve(
        &mut self,
        g: &[f64],
        r: &[f64],
        t: &[f64],
        pattern: &JacobianPattern,
        y0: Option<&[f64]>,
    ) -> Option<KktSolution> {
        let (n, m) = (self.n, self.m);
        // Right-hand side with the pinned variables' contributions moved over.
        let pinned: Vec<usize> = (0..n).filter(|&j| self.fixed[j]).collect();
        let full = (self.w_full.as_slice(), self.jac_full.as_slice());
        let (mut wt, mut jt) = (vec![0.0; n], vec![0.0; m]);
        self.pinned_columns
            .products(&pinned, full, t, &mut wt, &mut jt);
        // J' y0 on the active rows.
        let mut y_start = vec![0.0; m];
        let mut jty = vec![0.0; n];
        if let Some(y0) = y0 {
            for i in 0..m {
                if self.active_row[i] {
                    y_start[i] = y0[i];
                }
            }
            pattern.add_transpose_times(&self.jac_full, &y_start, &mut jty);
        }
        let mut rhs = vec![0.0; n + m];
        for j in 0..n {
            rhs[j] = if self.fixed[j] {
                t[j]
            } else {
                -g[j] - wt[j] - jty[j]
            };
        }
        for i in 0..m {
            rhs[n + i] = if self.active_row[i] {
                r[i] - jt[i]
            } else {
                0.0
            };
        }
        let mut x = rhs.clone();
        if !self.solve_factored(&mut x) {
            return None;
        }
        self.refine(&rhs, &mut x)?;
        if x.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let d = x[..n].to_vec();
        let y: Vec<f64> = x[n..]
            .iter()
            .zip(&y_start)
            .map(|(dy, y0)| dy + y0)
            .collect();
        // Multipliers of pinned variables from stationarity with the full W, J.
        let full = (self.w_full.as_slice(), self.jac_full.as_slice());
        let mut mu = vec![0.0; n];
        for &j in &pinned {
            mu[j] = -(g[j] + self.pinned_columns.stationarity(j, full, &d, &y));
        }
        Some(KktSolution { d, y, mu })
    }

    /// Iterative refinement of `x` against the unregularised matrix, until
    /// the residual is below 1e-10 of the right-hand side (which, shifted
    /// by the multiplier estimate, vanishes at a solution; 1e-15 took a
    /// third more of faer's time on the default gait for the same iterates)
    /// or a step shrinks it by less than half. Why more than a fixed step
    /// or two: near the gait's solution a few active rows are nearly
    /// dependent (condition about 1e8), and with two steps (and the
    /// unshifted right-hand side) the inexact steps left a floor in the
    /// stationarity near 1e-6, the tolerance itself (measured on the old
    /// default gait and seeds 1-20: 6 of 20 seeds converged and the default
    /// gait only just, at 8.8e-7; refined until the residual stopped
    /// shrinking, 19 of 20 and 4.4e-7).
    fn refine(&mut self, rhs: &[f64], x: &mut [f64]) -> Option<()> {
        let floor = 1e-10 * (1.0 + norm_inf(rhs));
        let mut last = f64::INFINITY;
        for _ in 0..MAX_REFINEMENT_STEPS {
            self.residual(rhs, x);
            let size = norm_inf(&self.resid);
            if size <= floor || size >= SLOW_CONTRACTION * last {
                break;
            }
            last = size;
            let mut corr = self.resid.clone();
            if !self.solve_factored(&mut corr) {
                return None;
            }
            x.iter_mut().zip(&corr).for_each(|(xi, ci)| *xi += ci);
        }
        Some(())
    }

    /// `resid = rhs - K_exact x`.
    fn residual(&mut self, rhs: &[f64], x: &[f64]) {
        self.scratch.fill(0.0);
        sym_upper_times(&self.pattern, &self.exact, x, &mut self.scratch);
        for (r, (b, kx)) in self.resid.iter_mut().zip(rhs.iter().zip(&self.scratch)) {
            *r = b - kx;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `min 1/2 (1e6 x0^2 + 1e-3 x1^2) + g'x` subject to `1e3 x0 + x1 = 1`:
    /// entries twelve orders of magnitude apart.
    #[test]
    fn an_equilibrated_solve_meets_a_badly_scaled_system_exactly() {
        let hess = HessianPattern::new(2, &[(0, 0), (1, 1)]).unwrap();
        let jac = JacobianPattern::new(1, 2, &[(0, 0), (0, 1)]).unwrap();
        let mut kkt = KktSystem::new(&hess, &jac).unwrap();
        let mut w = vec![0.0; hess.csc.nnz()];
        hess.scatter(&[1e6, 1e-3], &mut w);
        let j = [1e3, 1.0];
        let active = ActiveSet {
            rows: vec![Active::Equal],
            vars: vec![Active::No; 2],
        };
        let inertia = kkt.factor(&w, &j, &jac, &active).unwrap();
        assert_eq!((inertia.positive, inertia.negative), kkt.expected_inertia());
        // The scaling moved far from one: the rows differ by 1e9 in size.
        let (lo, hi) = kkt
            .scale
            .iter()
            .fold((f64::MAX, 0.0f64), |(l, h), &s| (l.min(s), h.max(s)));
        assert!(hi / lo >= 1e3, "scale {:?}", kkt.scale);
        let g = [2.0, -3.0];
        let sol = kkt.solve(&g, &[1.0], &[0.0, 0.0], &jac, None).unwrap();
        // Stationarity W d + g + J'y = 0 and feasibility J d = 1.
        let (d, y) = (&sol.d, sol.y[0]);
        let stat = [1e6 * d[0] + g[0] + 1e3 * y, 1e-3 * d[1] + g[1] + y];
        let feas = 1e3 * d[0] + d[1] - 1.0;
        assert!(
            stat[0].abs() < 1e-9 * 1e6 && stat[1].abs() < 1e-9,
            "{stat:?}"
        );
        assert!(feas.abs() < 1e-12, "{feas}");
    }
}
