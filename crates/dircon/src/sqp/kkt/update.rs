//! An active-set change as a Schur-complement update of the factored KKT
//! matrix instead of a new factorisation.
//!
//! A correction round of the shortcut changes a few rows and bounds of the
//! guess (1 to 20 on the gait) in a matrix of 3,316 columns whose LDL^T
//! costs about 4 ms; one solve with the factor for each changed
//! coordinate, all in one pass over the factor, costs a fraction of that.
//!
//! With `F` the factored (equilibrated, regularised) matrix of the base
//! active set and `G` the new one, both scaled by the base's `S`, the two
//! differ only in the rows and columns of the changed coordinates `P`
//! (`k` of them). The bordered matrix
//!
//! ```text
//!     [ F    E    Gh   ]     E  = I[:, P]
//!     [ E'   0    0    ]     Gh = G[:, P] with the rows P zeroed
//!     [ Gh'  0    G_PP ]
//! ```
//!
//! holds `x_P = 0` in `F`'s coordinates (through `E`) and puts `G`'s
//! columns `P` back as new unknowns (`Gh`, `G_PP`): its solution is `G`'s,
//! read off `x` outside `P` and off the third block on `P`. Eliminating `F`
//! leaves the `2k x 2k` Schur complement `S = [0 0; 0 G_PP] - C' F^-1 C`,
//! `C = [E Gh]`, so a solve is one solve with `F` and a dense one of size
//! `2k`. Inertia (Haynsworth): the bordered matrix has `In(F) + In(S)`, and
//! it is `G` plus `k` hyperbolic pairs, so `G` has the inertia of `F` when
//! `S` has `k` positive and `k` negative eigenvalues.
//!
//! Only `k` of the `2k` columns of `F^-1 C` need a solve: a changed
//! coordinate is a decoupled unit ("dummy") row in exactly one of `F` and
//! `G` (an inactive row, a pinned variable), where `F^-1 e_p = e_p / F_pp`
//! or `Gh`'s column is zero. The refinement in `KktSystem::solve` still
//! runs against the exact new matrix, so the update changes how the
//! solution is found, not which solution.

use nalgebra::{DMatrix, DVector};

use super::super::factor::{Inertia, SymmetricFactor};
use super::super::pattern::JacobianPattern;
use super::super::qp::ActiveSet;
use super::KktSystem;

/// What the factor `F` was computed for.
pub(super) struct Base {
    pub fixed: Vec<bool>,
    pub active_row: Vec<bool>,
    /// `F`'s diagonal (the dummies' pivots).
    pub diag: Vec<f64>,
    pub inertia: Inertia,
}

/// The border over `F` for the current active set.
pub(super) struct Border {
    /// The changed coordinates `P`.
    changed: Vec<usize>,
    /// `Gh`'s columns, sparse (`E`'s are the unit vectors of `changed`).
    gh: Vec<Vec<(usize, f64)>>,
    /// `F^-1 C`, column-major, `dim x 2k` (`E`'s columns first).
    y: Vec<f64>,
    /// LU factors of `S`.
    schur: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
}

impl KktSystem {
    /// Switches to the active set `active` by a Schur-complement update
    /// of the last full factorisation (same `W` and `J`); returns the new
    /// matrix's inertia, or `None` when the update does not apply (no
    /// factor, more than `max_changes` coordinates changed, a singular
    /// Schur complement). After `None` the system must be factored again
    /// before a solve.
    pub fn update_active_set(
        &mut self,
        pattern: &JacobianPattern,
        active: &ActiveSet,
        max_changes: usize,
    ) -> Option<Inertia> {
        let base = self.base.as_ref()?;
        let n = self.n;
        let is_fixed = |j: usize| active.vars[j] != super::Active::No;
        let is_active = |i: usize| active.rows[i] != super::Active::No;
        let changed: Vec<usize> = (0..n)
            .filter(|&j| is_fixed(j) != base.fixed[j])
            .chain(
                (0..self.m)
                    .filter(|&i| is_active(i) != base.active_row[i])
                    .map(|i| n + i),
            )
            .collect();
        if changed.len() > max_changes {
            return None;
        }
        let base_inertia = base.inertia;
        self.assemble(pattern, active);
        if changed.is_empty() {
            self.border = None;
            return Some(base_inertia);
        }
        let border = self.build_border(changed);
        let Some((border, s_inertia)) = border else {
            self.base = None;
            self.border = None;
            return None;
        };
        let k = border.changed.len();
        self.border = Some(border);
        Some(Inertia {
            positive: (base_inertia.positive + s_inertia.0).checked_sub(k)?,
            negative: (base_inertia.negative + s_inertia.1).checked_sub(k)?,
            zero: base_inertia.zero,
        })
    }

    /// Whether coordinate `p` is a decoupled unit row of the assembled
    /// (new) matrix.
    fn is_dummy(&self, p: usize) -> bool {
        if p < self.n {
            self.fixed[p]
        } else {
            !self.active_row[p - self.n]
        }
    }

    /// Column `p` of the new matrix, scaled by the base's `S`, with the
    /// active rows' regularisation: `(row, value)`.
    fn scaled_column(&self, p: usize) -> Vec<(usize, f64)> {
        let (cp, rv) = (&self.pattern.colptr, &self.pattern.rowval);
        let mut col: Vec<(usize, f64)> = (cp[p]..cp[p + 1])
            .map(|slot| (rv[slot], self.exact[slot]))
            .chain(
                self.row_entries[p]
                    .iter()
                    .map(|&(c, slot)| (c, self.exact[slot])),
            )
            .filter(|&(_, v)| v != 0.0)
            .collect();
        if p >= self.n && self.active_row[p - self.n] {
            match col.iter_mut().find(|(r, _)| *r == p) {
                Some(entry) => entry.1 -= self.delta_c / (self.scale[p] * self.scale[p]),
                None => col.push((p, -self.delta_c / (self.scale[p] * self.scale[p]))),
            }
        }
        for (r, v) in &mut col {
            *v *= self.scale[*r] * self.scale[p];
        }
        col
    }

    /// `F^-1 C`, `S` and its inertia `(positive, negative)`.
    fn build_border(&mut self, changed: Vec<usize>) -> Option<(Border, (usize, usize))> {
        let dim = self.n + self.m;
        let k = changed.len();
        let position = |q: usize| changed.iter().position(|&p| p == q);
        let mut gh = Vec::with_capacity(k);
        let mut g_pp = DMatrix::<f64>::zeros(k, k);
        for (a, &p) in changed.iter().enumerate() {
            let mut col = Vec::new();
            for (r, v) in self.scaled_column(p) {
                match position(r) {
                    Some(b) => g_pp[(b, a)] = v,
                    None => col.push((r, v)),
                }
            }
            gh.push(col);
        }
        // F^-1 C: the dummies' columns by hand, the others in one solve.
        let base = self.base.as_ref()?;
        let mut y = vec![0.0; dim * 2 * k];
        let mut solve_cols: Vec<usize> = Vec::new();
        for (a, &p) in changed.iter().enumerate() {
            if self.is_dummy(p) {
                // Real in F: E's column needs a solve; Gh's is zero.
                solve_cols.push(a);
            } else {
                // A dummy in F: F^-1 e_p = e_p / F_pp; Gh's column needs a solve.
                y[a * dim + p] = 1.0 / base.diag[p];
                solve_cols.push(k + a);
            }
        }
        let mut rhs = vec![0.0; dim * solve_cols.len()];
        for (c, &col) in solve_cols.iter().enumerate() {
            let out = &mut rhs[c * dim..(c + 1) * dim];
            if col < k {
                out[changed[col]] = 1.0;
            } else {
                gh[col - k].iter().for_each(|&(r, v)| out[r] = v);
            }
        }
        if !self
            .factor
            .solve_columns_in_place(&mut rhs, solve_cols.len())
        {
            return None;
        }
        for (c, &col) in solve_cols.iter().enumerate() {
            y[col * dim..(col + 1) * dim].copy_from_slice(&rhs[c * dim..(c + 1) * dim]);
        }
        // S = [0 0; 0 G_PP] - C' Y.
        let mut s = DMatrix::<f64>::zeros(2 * k, 2 * k);
        s.view_mut((k, k), (k, k)).copy_from(&g_pp);
        for b in 0..2 * k {
            let yb = &y[b * dim..(b + 1) * dim];
            for (a, &p) in changed.iter().enumerate() {
                s[(a, b)] -= yb[p];
                s[(k + a, b)] -= gh[a].iter().map(|&(r, v)| v * yb[r]).sum::<f64>();
            }
        }
        let s = (&s + s.transpose()) * 0.5;
        let (positive, negative) = pivoted_inertia(s.clone())?;
        let border = Border {
            changed,
            gh,
            y,
            schur: s.lu(),
        };
        Some((border, (positive, negative)))
    }
}

/// The inertia `(positive, negative)` of a symmetric matrix by a
/// symmetric elimination with Bunch and Parlett's complete pivoting, or
/// `None` when a zero block is left (singular).
///
/// Not by eigenvalues: the Schur complement `S` is graded. A row active in
/// `F` and dropped in `G` puts entries of the scale of `1 / delta_c` into
/// it (1e9 to 1e12 on the gait), while the twin of an active row added in
/// `G` gives it an eigenvalue of the scale of `delta_c`. A symmetric
/// eigensolver is accurate to about `1e-16` of the largest eigenvalue, so
/// the small one came out at noise level, or as exactly zero, and the
/// update was refused for a full factorisation. Seeds 1-20 took 555
/// LDL^T that way and take 493 now, in the same iterations; the default
/// gait's refused updates, traced, all factored with the expected
/// inertia. Eliminating the largest pivots first leaves the small ones
/// their own scale.
fn pivoted_inertia(mut a: DMatrix<f64>) -> Option<(usize, usize)> {
    // Bunch and Parlett's ratio: a 2x2 pivot only when every diagonal
    // entry is below `ALPHA` times the largest off-diagonal one, which
    // makes the block's determinant negative (one eigenvalue of each sign).
    const ALPHA: f64 = 0.640_388_203_202_208; // (1 + sqrt 17) / 8
    let mut left: Vec<usize> = (0..a.nrows()).collect();
    let (mut positive, mut negative) = (0, 0);
    while !left.is_empty() {
        let (mut diag, mut diag_at) = (0.0f64, left[0]);
        let (mut off, mut off_at) = (0.0f64, (left[0], left[0]));
        for (x, &i) in left.iter().enumerate() {
            if a[(i, i)].abs() > diag {
                (diag, diag_at) = (a[(i, i)].abs(), i);
            }
            for &j in &left[x + 1..] {
                if a[(i, j)].abs() > off {
                    (off, off_at) = (a[(i, j)].abs(), (i, j));
                }
            }
        }
        if !(diag > 0.0 || off > 0.0) {
            return None;
        }
        if diag >= ALPHA * off {
            let p = diag_at;
            let pivot = a[(p, p)];
            if pivot > 0.0 {
                positive += 1;
            } else {
                negative += 1;
            }
            left.retain(|&i| i != p);
            for &i in &left {
                let f = a[(i, p)] / pivot;
                for &j in &left {
                    a[(i, j)] -= f * a[(p, j)];
                }
            }
        } else {
            let (p, q) = off_at;
            let (app, apq, aqq) = (a[(p, p)], a[(p, q)], a[(q, q)]);
            let det = app * aqq - apq * apq;
            positive += 1;
            negative += 1;
            left.retain(|&i| i != p && i != q);
            for &i in &left {
                // [a_ip a_iq] times the block's inverse.
                let fp = (a[(i, p)] * aqq - a[(i, q)] * apq) / det;
                let fq = (a[(i, q)] * app - a[(i, p)] * apq) / det;
                for &j in &left {
                    a[(i, j)] -= fp * a[(p, j)] + fq * a[(q, j)];
                }
            }
        }
    }
    Some((positive, negative))
}

impl Border {
    /// `x <- G^-1 x` (scaled coordinates) with the factor of `F`.
    pub fn solve(&self, factor: &mut SymmetricFactor, x: &mut [f64]) -> bool {
        let (dim, k) = (x.len(), self.changed.len());
        let b_p: Vec<f64> = self.changed.iter().map(|&p| x[p]).collect();
        self.changed.iter().for_each(|&p| x[p] = 0.0);
        if !factor.solve_in_place(x) {
            return false;
        }
        // r = [0; b_P] - C' x0.
        let mut r = DVector::<f64>::zeros(2 * k);
        for (a, &p) in self.changed.iter().enumerate() {
            r[a] = -x[p];
            r[k + a] = b_p[a] - self.gh[a].iter().map(|&(i, v)| v * x[i]).sum::<f64>();
        }
        let Some(w) = self.schur.solve(&r) else {
            return false;
        };
        for (c, &wc) in w.iter().enumerate() {
            let yc = &self.y[c * dim..(c + 1) * dim];
            x.iter_mut().zip(yc).for_each(|(xi, yi)| *xi -= yi * wc);
        }
        for (a, &p) in self.changed.iter().enumerate() {
            x[p] = w[k + a];
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::super::super::pattern::HessianPattern;
    use super::super::super::qp::Active;
    use super::*;

    /// A small deterministic generator (xorshift), values in [-1, 1).
    struct Numbers(u64);
    impl Numbers {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    const N: usize = 9;
    const M: usize = 7;

    /// A KKT system with a dense Hessian (`shift` on its diagonal, so that
    /// a negative shift makes it indefinite) and a dense Jacobian.
    fn system(
        numbers: &mut Numbers,
        shift: f64,
    ) -> (KktSystem, JacobianPattern, Vec<f64>, Vec<f64>) {
        let hess_triplets: Vec<(usize, usize)> =
            (0..N).flat_map(|c| (0..=c).map(move |r| (r, c))).collect();
        let jac_triplets: Vec<(usize, usize)> =
            (0..M).flat_map(|r| (0..N).map(move |c| (r, c))).collect();
        let hess = HessianPattern::new(N, &hess_triplets).unwrap();
        let jac = JacobianPattern::new(M, N, &jac_triplets).unwrap();
        let h_values: Vec<f64> = hess_triplets
            .iter()
            .map(|&(r, c)| {
                if r == c {
                    3.0 + shift + numbers.next()
                } else {
                    0.5 * numbers.next()
                }
            })
            .collect();
        let mut w = vec![0.0; hess.csc.nnz()];
        hess.scatter(&h_values, &mut w);
        let j_values: Vec<f64> = (0..jac.nnz()).map(|_| numbers.next()).collect();
        (KktSystem::new(&hess, &jac).unwrap(), jac, w, j_values)
    }

    fn active_set(numbers: &mut Numbers) -> ActiveSet {
        let pick = |x: f64, on: Active| if x > 0.2 { on } else { Active::No };
        ActiveSet {
            rows: (0..M)
                .map(|_| pick(numbers.next(), Active::Lower))
                .collect(),
            vars: (0..N)
                .map(|_| pick(numbers.next() - 0.7, Active::Upper))
                .collect(),
        }
    }

    /// Changes of the active set, updated over one factorisation, give the
    /// solution and the inertia of a factorisation of the new matrix, for
    /// positive definite and indefinite Hessians alike.
    #[test]
    fn an_updated_factor_solves_and_counts_inertia_like_a_new_one() {
        let mut numbers = Numbers(0x2545_f491_4f6c_dd1d);
        let mut updates = 0;
        let mut wrong_inertia_seen = false;
        for case in 0..60 {
            let shift = if case % 2 == 0 { 0.0 } else { -3.5 };
            let (mut updated, jac, w, j) = system(&mut numbers, shift);
            let (mut fresh, ..) = system(&mut Numbers(1), 0.0);
            let before = active_set(&mut numbers);
            let after = active_set(&mut numbers);
            updated.factor(&w, &j, &jac, &before);
            let Some(inertia) = updated.update_active_set(&jac, &after, N + M) else {
                continue;
            };
            let full = fresh.factor(&w, &j, &jac, &after).unwrap();
            assert_eq!(
                (inertia.positive, inertia.negative),
                (full.positive, full.negative),
                "case {case}"
            );
            wrong_inertia_seen |= (full.positive, full.negative) != fresh.expected_inertia();
            updates += 1;
            let g: Vec<f64> = (0..N).map(|_| numbers.next()).collect();
            let r: Vec<f64> = (0..M).map(|_| numbers.next()).collect();
            let t: Vec<f64> = (0..N).map(|_| numbers.next()).collect();
            let a = updated.solve(&g, &r, &t, &jac, None).unwrap();
            let b = fresh.solve(&g, &r, &t, &jac, None).unwrap();
            let close = |x: &[f64], y: &[f64]| {
                x.iter()
                    .zip(y)
                    .all(|(p, q)| (p - q).abs() <= 1e-8 * (1.0 + q.abs()))
            };
            assert!(
                close(&a.d, &b.d),
                "case {case}: {:?} against {:?}",
                a.d,
                b.d
            );
            assert!(
                close(&a.y, &b.y),
                "case {case}: {:?} against {:?}",
                a.y,
                b.y
            );
            assert!(close(&a.mu, &b.mu), "case {case}");
        }
        assert!(updates >= 40, "only {updates} updates applied");
        assert!(wrong_inertia_seen, "no case had the wrong inertia");
    }

    /// Nearly dependent active rows on both sides of an update (as the
    /// gait's symmetry makes them): dropping one of a nearly dependent
    /// pair puts entries of the scale of `1 / delta_c` into `S`, adding
    /// the twin of an active row an eigenvalue of the scale of `delta_c`.
    /// The update still applies, with the inertia and the solution of a
    /// factorisation of the new matrix.
    #[test]
    fn an_update_between_nearly_dependent_rows_applies() {
        let mut numbers = Numbers(0x9e37_79b9_7f4a_7c15);
        let (mut updated, jac, w, mut j) = system(&mut numbers, 0.0);
        let twin = |j: &mut Vec<f64>, of: usize, row: usize, numbers: &mut Numbers| {
            for c in 0..N {
                j[row * N + c] = j[of * N + c] + 1e-7 * numbers.next();
            }
        };
        twin(&mut j, 0, 1, &mut numbers);
        twin(&mut j, 2, 3, &mut numbers);
        let (mut fresh, ..) = system(&mut Numbers(1), 0.0);
        let rows = |on: &[usize]| ActiveSet {
            rows: (0..M)
                .map(|i| {
                    if on.contains(&i) {
                        Active::Equal
                    } else {
                        Active::No
                    }
                })
                .collect(),
            vars: vec![Active::No; N],
        };
        let (before, after) = (rows(&[0, 1, 2]), rows(&[0, 2, 3]));
        // The shortcut's regularisation, under which it updates.
        updated.shortcut_row_regularization();
        fresh.shortcut_row_regularization();
        updated.factor(&w, &j, &jac, &before).unwrap();
        let inertia = updated
            .update_active_set(&jac, &after, N + M)
            .expect("the update applies");
        let full = fresh.factor(&w, &j, &jac, &after).unwrap();
        assert_eq!(
            (inertia.positive, inertia.negative),
            (full.positive, full.negative)
        );
        assert_eq!((full.positive, full.negative), fresh.expected_inertia());
        let g: Vec<f64> = (0..N).map(|_| numbers.next()).collect();
        // Targets that every row meets at one point, so that the twins'
        // targets are consistent.
        let point: Vec<f64> = (0..N).map(|_| numbers.next()).collect();
        let r: Vec<f64> = (0..M)
            .map(|i| (0..N).map(|c| j[i * N + c] * point[c]).sum())
            .collect();
        let t = vec![0.0; N];
        let a = updated.solve(&g, &r, &t, &jac, None).unwrap();
        let b = fresh.solve(&g, &r, &t, &jac, None).unwrap();
        // The twins leave the regularised matrix a condition of the order
        // of `1 / delta_c`, so two factorisations of it agree only so far
        // (3e-5 at the shortcut's regularisation of 1e-10; a wrong update
        // is off by the size of the step).
        for (p, q) in a.d.iter().zip(&b.d) {
            assert!(
                (p - q).abs() <= 1e-4 * (1.0 + q.abs()),
                "{:?} against {:?}",
                a.d,
                b.d
            );
        }
    }

    /// More changes than allowed: no update, and the caller factors again.
    #[test]
    fn too_many_changes_are_refused() {
        let mut numbers = Numbers(7);
        let (mut kkt, jac, w, j) = system(&mut numbers, 0.0);
        let none = ActiveSet {
            rows: vec![Active::No; M],
            vars: vec![Active::No; N],
        };
        let all = ActiveSet {
            rows: vec![Active::Equal; M],
            vars: vec![Active::No; N],
        };
        kkt.factor(&w, &j, &jac, &none).unwrap();
        assert!(kkt.update_active_set(&jac, &all, M - 1).is_none());
        assert!(kkt.update_active_set(&jac, &all, M).is_some());
    }
}
