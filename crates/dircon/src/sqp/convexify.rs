//! Making the QP Hessian positive definite for Clarabel.
//!
//! Clarabel's interior-point method needs a convex QP.  The Hessian of the
//! Lagrangian is in general indefinite far from a solution, and even at a
//! solution it is only positive definite on the tangent space of the active
//! constraints.  Two remedies, tried in this order, each verified by a
//! sparse Cholesky factorisation (faer; symbolic analysis done once, so an
//! attempt costs one numeric factorisation of an `n x n` matrix, cheap next
//! to a QP solve; success proves positive definiteness, so no eigenvalue
//! estimate is needed):
//!
//! 1. `P = H + sigma J_E'J_E` (augmented-Lagrangian convexification over
//!    the equality rows `E`): exact, it changes no QP solution; it works
//!    when `H` is positive definite on the equality rows' null space.
//! 2. `P = H + sigma J_E'J_E + delta I` with IPOPT's rule for `delta` (try
//!    a third of the last shift; grow by 100 the first time, by 8 after).
//!
//! Why not the shift alone (measured): on the cart-pole swing-up at 100
//! knots the multiplier-weighted dynamics Hessians need `delta` of 1e2 to
//! 1e4 for full-space definiteness, and the QP steps shrink to gradient
//! steps: hundreds of iterations.  Why not a Gershgorin bound: it is a
//! bound on the same full-space shift, only larger.  Why not an eigenvalue
//! clip: it needs a dense eigendecomposition.  Near the solution the
//! equality-QP shortcut (`eqp.rs`), which needs positive curvature only on
//! the active constraints' null space, takes over with the unmodified
//! Hessian.

use super::factor::SymmetricFactor;
use super::pattern::{CscPattern, HessianPattern, JacobianPattern};
use super::settings::RegularizationSettings;

/// The QP Hessian `P = H + sigma J_E'J_E + delta I`: its pattern (the model
/// Hessian's, the diagonal, and the products of the equality rows' entries)
/// and the maps that fill it.
pub(crate) struct QpHessian {
    pub csc: CscPattern,
    pub diag_slot: Vec<usize>,
    /// Model-Hessian slot -> P slot.
    h_to_p: Vec<usize>,
    /// Every product `J_a J_b` of two entries of one equality row.
    pairs: Vec<Product>,
}

/// One product `weight J_a J_b` of two Jacobian entries (triplets `a`, `b`)
/// into slot `slot` of `P`, in 16 bytes: the gait has some 434,000, read
/// at every convexification, and as four 8-byte fields they were 14 MB.
#[derive(Clone, Copy, Debug)]
struct Product {
    slot: u32,
    a: u32,
    b: u32,
    weight: f32,
}

impl QpHessian {
    /// Column by column, with a marker per row, instead of through a
    /// [`CscBuilder`]: the equality rows' entries give some 434,000
    /// products on the gait, and sorting them was 26 of the solver's 44 ms
    /// of set-up (measured).
    fn new(
        h: &HessianPattern,
        jac: &JacobianPattern,
        equality_row: &[bool],
    ) -> Result<Self, String> {
        let n = h.csc.ncols;
        // The equality rows' triplets by row, and by column.
        let mut by_row: Vec<Vec<usize>> = vec![Vec::new(); jac.m];
        let mut by_col: Vec<Vec<usize>> = vec![Vec::new(); n];
        for k in 0..jac.nnz() {
            if equality_row[jac.rows[k]] {
                by_row[jac.rows[k]].push(k);
                by_col[jac.cols[k]].push(k);
            }
        }
        let mut colptr = vec![0usize; n + 1];
        let mut rowval: Vec<usize> = Vec::with_capacity(2 * h.csc.nnz());
        let mut h_to_p = vec![0usize; h.csc.nnz()];
        let mut diag_slot = vec![0usize; n];
        // Each equality row of k entries gives k (k + 1) / 2 products.
        let products: usize = by_row.iter().map(|r| r.len() * (r.len() + 1) / 2).sum();
        // P's slots are at most the Hessian's, the diagonal and the products.
        if jac.nnz().max(h.csc.nnz() + n + products) > u32::MAX as usize {
            return Err(format!(
                "the QP Hessian's {products} products of equality-row entries exceed its 32-bit indices"
            ));
        }
        let index32 = |i: usize| i as u32;
        let mut pairs = Vec::with_capacity(products);
        // `slot_of[r]`: the slot of row r in the current column, when
        // `mark[r] == c`.
        let (mut mark, mut slot_of) = (vec![usize::MAX; n], vec![0usize; n]);
        let mut rows: Vec<usize> = Vec::new();
        // This column's products `(col a, a, b, weight)`, until its slots are known.
        let mut column_pairs: Vec<(usize, usize, usize, f64)> = Vec::new();
        for c in 0..n {
            rows.clear();
            let mut add = |r: usize, rows: &mut Vec<usize>| {
                if mark[r] != c {
                    mark[r] = c;
                    rows.push(r);
                }
            };
            (h.csc.colptr[c]..h.csc.colptr[c + 1]).for_each(|p| add(h.csc.rowval[p], &mut rows));
            add(c, &mut rows);
            // Each unordered pair of one row's entries once: `J_a J_b` into
            // `(col a, c)`; two triplets of one row in the same column
            // (summed duplicates) make the cross term `2 J_a J_b`.
            column_pairs.clear();
            for &kb in &by_col[c] {
                for &ka in &by_row[jac.rows[kb]] {
                    let ca = jac.cols[ka];
                    let weight = match (ca < c, ka.cmp(&kb)) {
                        (true, _) => 1.0,
                        (false, std::cmp::Ordering::Equal) if ca == c => 1.0,
                        (false, std::cmp::Ordering::Less) if ca == c => 2.0,
                        _ => continue,
                    };
                    add(ca, &mut rows);
                    column_pairs.push((ca, ka, kb, weight));
                }
            }
            rows.sort_unstable();
            for &r in &rows {
                slot_of[r] = rowval.len();
                rowval.push(r);
            }
            colptr[c + 1] = rowval.len();
            for p in h.csc.colptr[c]..h.csc.colptr[c + 1] {
                h_to_p[p] = slot_of[h.csc.rowval[p]];
            }
            diag_slot[c] = slot_of[c];
            pairs.extend(column_pairs.iter().map(|&(ca, ka, kb, w)| Product {
                slot: index32(slot_of[ca]),
                a: index32(ka),
                b: index32(kb),
                weight: w as f32,
            }));
        }
        let csc = CscPattern {
            nrows: n,
            ncols: n,
            colptr,
            rowval,
        };
        Ok(Self {
            csc,
            diag_slot,
            h_to_p,
            pairs,
        })
    }

    /// Writes `H + delta I` (model-Hessian pattern) into `out`.
    pub fn shifted_model(h: &HessianPattern, hess: &[f64], delta: f64, out: &mut [f64]) {
        out.copy_from_slice(hess);
        for &s in &h.diag_slot {
            out[s] += delta;
        }
    }
}

/// Finds and applies the convexification.
pub(crate) struct Convexifier {
    pub qp_hessian: QpHessian,
    factor: SymmetricFactor,
    base: Vec<f64>,
    jtj: Vec<f64>,
    /// Last non-zero shift (IPOPT's `delta_w_last`).
    last: f64,
    /// Last multiple of `J_E'J_E` that worked.
    last_sigma: f64,
    /// Numeric factorisations done.
    pub factorizations: usize,
}

/// The convexification found.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Convexification {
    pub delta: f64,
    pub sigma: f64,
}

impl Convexifier {
    pub fn new(
        h: &HessianPattern,
        jac: &JacobianPattern,
        equality_row: &[bool],
    ) -> Result<Self, String> {
        let qp_hessian = QpHessian::new(h, jac, equality_row)?;
        let nnz = qp_hessian.csc.nnz();
        Ok(Self {
            factor: SymmetricFactor::new(&qp_hessian.csc)?,
            qp_hessian,
            base: vec![0.0; nnz],
            jtj: vec![0.0; nnz],
            last: 0.0,
            last_sigma: 0.0,
            factorizations: 0,
        })
    }

    /// Forgets the last shift (new solve).
    pub fn reset(&mut self) {
        self.last = 0.0;
        self.last_sigma = 0.0;
    }

    /// Number of non-zeros of `P`.
    pub fn nnz(&self) -> usize {
        self.qp_hessian.csc.nnz()
    }

    fn attempt(&mut self, sigma: f64, delta: f64, margin: f64, out: &mut [f64]) -> bool {
        for (o, (b, j)) in out.iter_mut().zip(self.base.iter().zip(&self.jtj)) {
            *o = b + sigma * j;
        }
        for &s in &self.qp_hessian.diag_slot {
            out[s] += delta + margin;
        }
        self.factorizations += 1;
        self.factor.llt(out)
    }

    /// Writes a positive definite `P = H + sigma J_E'J_E + delta I` into
    /// `out` (P pattern).  First `sigma`: adding a multiple of `J_E'J_E`
    /// changes no solution of the QP (on its feasible set `J_E d = -c_E`
    /// the term is constant) and, by Debreu's lemma, makes `P` positive
    /// definite whenever `H` is positive definite on the null space of the
    /// equality rows, the usual case near a solution, so the QP keeps the
    /// true curvature; only if no `sigma` up to `1e3 sigma_0` works is a
    /// shift `delta >= min_delta` searched (IPOPT's rule).  `use_sigma =
    /// false` (elastic QPs, whose equalities are relaxed) searches `delta`
    /// only.  `None` when even `settings.max` is not enough.
    pub fn convexify(
        &mut self,
        hess: &[f64],
        jac: &[f64],
        min_delta: f64,
        use_sigma: bool,
        settings: &RegularizationSettings,
        out: &mut [f64],
    ) -> Option<Convexification> {
        self.base.fill(0.0);
        for (k, &slot) in self.qp_hessian.h_to_p.iter().enumerate() {
            self.base[slot] += hess[k];
        }
        self.jtj.fill(0.0);
        let use_sigma = use_sigma && !self.qp_hessian.pairs.is_empty();
        if use_sigma {
            for p in &self.qp_hessian.pairs {
                self.jtj[p.slot as usize] +=
                    f64::from(p.weight) * jac[p.a as usize] * jac[p.b as usize];
            }
        }
        let scale = self
            .qp_hessian
            .diag_slot
            .iter()
            .fold(1.0f64, |acc, &s| acc.max(self.base[s].abs()));
        let margin = 1e-10 * scale;
        let min_delta = min_delta.max(0.0);
        if self.attempt(0.0, min_delta, margin, out) {
            return Some(self.found(min_delta, 0.0));
        }
        let mut sigma = 0.0;
        if use_sigma {
            let jtj_scale = self
                .qp_hessian
                .diag_slot
                .iter()
                .fold(0.0f64, |acc, &s| acc.max(self.jtj[s]));
            if jtj_scale > 0.0 {
                let sigma0 = scale / jtj_scale;
                let first = if self.last_sigma > 0.0 {
                    self.last_sigma
                } else {
                    sigma0
                };
                for k in 0..4 {
                    sigma = first * 10f64.powi(k);
                    if self.attempt(sigma, min_delta, margin, out) {
                        self.last_sigma = sigma;
                        return Some(self.found(min_delta, sigma));
                    }
                }
            }
        }
        let grow = if self.last == 0.0 {
            settings.increase_first
        } else {
            settings.increase
        };
        let mut delta = if self.last == 0.0 {
            settings.first
        } else {
            (settings.decrease * self.last).max(settings.min)
        }
        .max(min_delta * grow);
        loop {
            if delta > settings.max {
                return None;
            }
            if self.attempt(sigma, delta, margin, out) {
                return Some(self.found(delta, sigma));
            }
            delta *= grow;
        }
    }

    fn found(&mut self, delta: f64, sigma: f64) -> Convexification {
        if delta > 0.0 {
            self.last = delta;
        }
        Convexification { delta, sigma }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `H + sigma J_E'J_E` on the QP pattern against the dense product, with
    /// a duplicate triplet and an inequality row (not in `E`).
    #[test]
    fn the_qp_hessian_holds_the_equality_rows_gram_matrix() {
        let n = 5;
        let h = HessianPattern::new(n, &[(0, 0), (1, 3), (4, 4)]).unwrap();
        let triplets = [
            (0, 0),
            (0, 2),
            (0, 2),
            (0, 4),
            (1, 1),
            (1, 3),
            (2, 1),
            (2, 2),
        ];
        let jac = JacobianPattern::new(3, n, &triplets).unwrap();
        let equality = [true, false, true];
        let q = QpHessian::new(&h, &jac, &equality).unwrap();
        let hv = [2.0, -1.0, 3.0];
        let jv = [1.0, 2.0, 0.5, -1.0, 7.0, 9.0, 3.0, -2.0];
        let sigma = 0.7;
        let mut hess = vec![0.0; h.csc.nnz()];
        h.scatter(&hv, &mut hess);
        let mut p = vec![0.0; q.csc.nnz()];
        for (k, &slot) in q.h_to_p.iter().enumerate() {
            p[slot] += hess[k];
        }
        for pr in &q.pairs {
            let (slot, a, b) = (pr.slot as usize, pr.a as usize, pr.b as usize);
            p[slot] += sigma * f64::from(pr.weight) * jv[a] * jv[b];
        }
        // Dense: H (upper) + sigma J_E'J_E with duplicates summed.
        let mut dense_j = [[0.0; 5]; 3];
        for (&(r, c), &v) in triplets.iter().zip(&jv) {
            dense_j[r][c] += v;
        }
        let mut want = [[0.0; 5]; 5];
        for (&(r, c), &v) in [(0, 0), (1, 3), (4, 4)].iter().zip(&hv) {
            want[r][c] += v;
        }
        for (row, _) in dense_j.iter().zip(equality).filter(|(_, e)| *e) {
            for r in 0..n {
                for c in r..n {
                    want[r][c] += sigma * row[r] * row[c];
                }
            }
        }
        let mut got = [[0.0; 5]; 5];
        for c in 0..n {
            let col = q.csc.colptr[c]..q.csc.colptr[c + 1];
            assert!(q.csc.rowval[col.clone()].windows(2).all(|w| w[0] < w[1]));
            for s in col {
                got[q.csc.rowval[s]][c] = p[s];
            }
            assert_eq!(q.csc.rowval[q.diag_slot[c]], c);
        }
        for r in 0..n {
            for c in r..n {
                assert!(
                    (got[r][c] - want[r][c]).abs() < 1e-12,
                    "({r}, {c}): {} vs {}",
                    got[r][c],
                    want[r][c]
                );
            }
        }
    }

    #[test]
    fn shift_makes_an_indefinite_matrix_positive_definite() {
        // diag(1, -2) with off-diagonal 0.5: smallest eigenvalue about -2.08.
        let h = HessianPattern::new(2, &[(0, 0), (0, 1), (1, 1)]).unwrap();
        let mut vals = vec![0.0; h.csc.nnz()];
        h.scatter(&[1.0, 0.5, -2.0], &mut vals);
        // One equality row d1 = ...: H is positive definite on its null
        // space (d1 = 0), so sigma alone must do.
        let jac = JacobianPattern::new(1, 2, &[(0, 1)]).unwrap();
        let mut c = Convexifier::new(&h, &jac, &[true]).unwrap();
        let mut out = vec![0.0; c.nnz()];
        let settings = RegularizationSettings::default();
        let found = c
            .convexify(&vals, &[1.0], 0.0, true, &settings, &mut out)
            .unwrap();
        assert_eq!(found.delta, 0.0);
        assert!(found.sigma > 2.0, "sigma = {}", found.sigma);
        // Without sigma, a shift beyond the smallest eigenvalue.
        let found = c
            .convexify(&vals, &[1.0], 0.0, false, &settings, &mut out)
            .unwrap();
        assert!(
            found.delta > 2.08 && found.delta < 2.08 * 8.0 * 100.0,
            "delta = {}",
            found.delta
        );
        // A positive definite matrix needs neither.
        h.scatter(&[1.0, 0.5, 2.0], &mut vals);
        let found = c
            .convexify(&vals, &[1.0], 0.0, true, &settings, &mut out)
            .unwrap();
        assert_eq!((found.delta, found.sigma), (0.0, 0.0));
    }
}
