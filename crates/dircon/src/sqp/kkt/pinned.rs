//! The products of a solve that involve only the pinned variables.
//!
//! A variable held at its bound enters a solve twice: its step `t_j`
//! moves over to the right-hand side as `W t` and `J t`, and its
//! multiplier is read off stationarity, `mu_j = -(g + W d + J' y)_j`.
//! Only a handful of the gait's 1,657 variables are pinned at a time (2 to
//! 17 on the default gait), so both go through the pinned columns alone.
//! They were two whole products with `W` (96,938 entries) per solve, and
//! going through the columns saved 87 million of the default gait's 4.21
//! billion instructions (callgrind, 2026-12-24).

use super::super::pattern::{CscPattern, JacobianPattern};

/// Column access to `W` (both triangles) and to `J`.
pub(super) struct PinnedColumns {
    /// For each variable `j`, the `(row, slot)` of every entry of column
    /// `j` of the symmetric `W`, slots of the Hessian's upper triangle.
    hess: Vec<Vec<(usize, usize)>>,
    /// For each variable `j`, the `(row, triplet)` of `J`'s entries in
    /// column `j`.
    jac: Vec<Vec<(usize, usize)>>,
}

impl PinnedColumns {
    pub fn new(hess: &CscPattern, jac: &JacobianPattern) -> Self {
        let n = hess.ncols;
        let mut hess_cols = vec![Vec::new(); n];
        for j in 0..n {
            for p in hess.colptr[j]..hess.colptr[j + 1] {
                let i = hess.rowval[p];
                hess_cols[j].push((i, p));
                if i != j {
                    hess_cols[i].push((j, p));
                }
            }
        }
        let mut jac_cols = vec![Vec::new(); n];
        for (k, (&r, &c)) in jac.rows.iter().zip(&jac.cols).enumerate() {
            jac_cols[c].push((r, k));
        }
        Self {
            hess: hess_cols,
            jac: jac_cols,
        }
    }

    /// `wt = W t` and `jt = J t` for a `t` that is zero off `pinned`.
    pub fn products(
        &self,
        pinned: &[usize],
        (w, jac): (&[f64], &[f64]),
        t: &[f64],
        wt: &mut [f64],
        jt: &mut [f64],
    ) {
        wt.fill(0.0);
        jt.fill(0.0);
        for &j in pinned {
            for &(i, p) in &self.hess[j] {
                wt[i] += w[p] * t[j];
            }
            for &(r, k) in &self.jac[j] {
                jt[r] += jac[k] * t[j];
            }
        }
    }

    /// `(W d + J' y)_j`.
    pub fn stationarity(&self, j: usize, (w, jac): (&[f64], &[f64]), d: &[f64], y: &[f64]) -> f64 {
        let wd: f64 = self.hess[j].iter().map(|&(i, p)| w[p] * d[i]).sum();
        let jy: f64 = self.jac[j].iter().map(|&(r, k)| jac[k] * y[r]).sum();
        wd + jy
    }
}

#[cfg(test)]
mod tests {
    use super::super::super::pattern::{HessianPattern, sym_upper_times};
    use super::*;

    #[test]
    fn the_pinned_columns_give_the_whole_products_entries() {
        // W upper: (0,0) 2, (0,2) -1, (1,1) 3, (1,2) 0.5, (2,2) 4;
        // J: rows (0: x0 + 2 x2), (1: -x1).
        let h = HessianPattern::new(3, &[(0, 0), (0, 2), (1, 1), (1, 2), (2, 2)]).unwrap();
        let w_trip = [2.0, -1.0, 3.0, 0.5, 4.0];
        let mut w = vec![0.0; h.csc.nnz()];
        for (t, v) in h.triplet_slot.iter().zip(w_trip) {
            w[*t] += v;
        }
        let jac = JacobianPattern::new(2, 3, &[(0, 0), (0, 2), (1, 1)]).unwrap();
        let jv = [1.0, 2.0, -1.0];
        let cols = PinnedColumns::new(&h.csc, &jac);
        let pinned = [2];
        let t = [0.0, 0.0, 0.7];
        let (mut wt, mut jt) = (vec![9.0; 3], vec![9.0; 2]);
        cols.products(&pinned, (&w, &jv), &t, &mut wt, &mut jt);
        let mut full_wt = vec![0.0; 3];
        sym_upper_times(&h.csc, &w, &t, &mut full_wt);
        let mut full_jt = vec![0.0; 2];
        jac.times(&jv, &t, &mut full_jt);
        assert_eq!(wt, full_wt);
        assert_eq!(jt, full_jt);
        // Row 2 of W d + J' y, against the whole products.
        let (d, y) = ([0.3, -1.2, 2.0], [0.5, -4.0]);
        let mut full = vec![0.0; 3];
        sym_upper_times(&h.csc, &w, &d, &mut full);
        jac.add_transpose_times(&jv, &y, &mut full);
        for j in 0..3 {
            let got = cols.stationarity(j, (&w, &jv), &d, &y);
            assert!(
                (got - full[j]).abs() < 1e-15,
                "{j}: {got} against {}",
                full[j]
            );
        }
    }
}
