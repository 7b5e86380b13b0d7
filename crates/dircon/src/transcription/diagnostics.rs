//! A debug check for redundant equality rows: a rank-deficient equality
//! Jacobian ruins an SQP (inconsistent or ill-posed QPs), so find the rows
//! that depend on the others and name them.

use super::nlp::DirconNlp;
use crate::sqp::Nlp;
use nalgebra::DMatrix;

/// The outcome of [`DirconNlp::equality_rank_check`].
#[derive(Clone, Debug)]
pub struct RankReport {
    pub equality_rows: usize,
    pub rank: usize,
    /// Names of equality rows that are (numerically) combinations of the
    /// rows before them in a column-pivoted QR order.
    pub dependent: Vec<String>,
}

impl DirconNlp {
    /// Column-pivoted QR of the equality rows' Jacobian at `z` (dense: for
    /// debugging, not for every solve). `tol` is relative to the largest
    /// pivot.
    pub fn equality_rank_check(&mut self, z: &[f64], tol: f64) -> RankReport {
        let (n, m) = (self.num_variables(), self.num_constraints());
        let (mut lo, mut hi) = (vec![0.0; m], vec![0.0; m]);
        self.constraint_bounds(&mut lo, &mut hi);
        let eq: Vec<usize> = (0..m).filter(|&i| lo[i] == hi[i]).collect();
        let s = self.jacobian_structure();
        let mut vals = vec![0.0; s.len()];
        self.jacobian_values(z, &mut vals);
        let mut row_of = vec![usize::MAX; m];
        for (k, &r) in eq.iter().enumerate() {
            row_of[r] = k;
        }
        // Columns of J^T are the equality rows.
        let mut jt = DMatrix::<f64>::zeros(n, eq.len());
        for (&(r, c), v) in s.iter().zip(vals) {
            if row_of[r] != usize::MAX {
                jt[(c, row_of[r])] += v;
            }
        }
        let qr = jt.col_piv_qr();
        let rdiag = qr.r().diagonal();
        let max = rdiag.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let rank = rdiag.iter().filter(|d| d.abs() > tol * max).count();
        // Apply the column permutation to the row labels 0..k.
        let mut labels = DMatrix::from_fn(1, eq.len(), |_, j| j as f64);
        qr.p().permute_columns(&mut labels);
        let order: Vec<usize> = labels.iter().map(|v| *v as usize).collect();
        let dependent = order[rank..]
            .iter()
            .map(|&k| {
                self.constraint_name(eq[k])
                    .unwrap_or_else(|| format!("row {}", eq[k]))
            })
            .collect();
        RankReport {
            equality_rows: eq.len(),
            rank,
            dependent,
        }
    }
}
