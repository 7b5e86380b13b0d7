//! Sparsity patterns: the caller's triplets turned, once, into compressed
//! sparse column (CSC) structures, with the map from every triplet to the
//! slot of the CSC value array it adds into.  Per iteration the solver only
//! scatters values through these maps; no symbolic work is repeated.

use super::error::SqpError;

/// A CSC pattern under construction: entries are pushed in any order with
/// duplicates allowed; `build` sorts them, merges duplicates and tells where
/// each pushed entry went.
#[derive(Default)]
pub(crate) struct CscBuilder {
    entries: Vec<(usize, usize)>, // (col, row)
}

/// A finished CSC pattern (rows sorted within each column, no duplicates).
#[derive(Clone, Debug)]
pub(crate) struct CscPattern {
    pub nrows: usize,
    pub ncols: usize,
    pub colptr: Vec<usize>,
    pub rowval: Vec<usize>,
}

/// `items` reordered stably by `key` (in `0..buckets`).
fn counting_sort(items: &[usize], buckets: usize, key: impl Fn(usize) -> usize) -> Vec<usize> {
    let mut next = vec![0usize; buckets + 1];
    for &k in items {
        next[key(k) + 1] += 1;
    }
    for b in 0..buckets {
        next[b + 1] += next[b];
    }
    let mut out = vec![0usize; items.len()];
    for &k in items {
        let b = key(k);
        out[next[b]] = k;
        next[b] += 1;
    }
    out
}

impl CscBuilder {
    /// Adds an entry; returns its handle (the order of pushes).
    pub fn push(&mut self, row: usize, col: usize) -> usize {
        self.entries.push((col, row));
        self.entries.len() - 1
    }

    /// Sorts and merges; returns the pattern and, for every handle, its slot.
    /// The handles are sorted by (column, row) with two stable counting
    /// sorts (by row, then by column): on the gait, one comparison sort of
    /// all of them was nearly half of the solver's set-up (callgrind: 483
    /// million instructions in `SqpSolver::new`; a counting sort by column,
    /// then comparison sorts within the columns, 262 million).
    pub fn build(self, nrows: usize, ncols: usize) -> (CscPattern, Vec<usize>) {
        let all: Vec<usize> = (0..self.entries.len()).collect();
        let by_row = counting_sort(&all, nrows, |k| self.entries[k].1);
        let order = counting_sort(&by_row, ncols, |k| self.entries[k].0);
        let mut slots = vec![0; self.entries.len()];
        let mut colptr = vec![0usize; ncols + 1];
        let mut rowval = Vec::with_capacity(self.entries.len());
        let mut last: Option<(usize, usize)> = None;
        for &k in &order {
            let entry = self.entries[k];
            if last != Some(entry) {
                rowval.push(entry.1);
                colptr[entry.0 + 1] += 1;
                last = Some(entry);
            }
            slots[k] = rowval.len() - 1;
        }
        for j in 0..ncols {
            colptr[j + 1] += colptr[j];
        }
        (
            CscPattern {
                nrows,
                ncols,
                colptr,
                rowval,
            },
            slots,
        )
    }
}

impl CscPattern {
    pub fn nnz(&self) -> usize {
        self.rowval.len()
    }

    /// The same pattern with `extra` empty columns (and rows) appended, as
    /// the Hessian block of a QP with elastic variables.
    pub fn padded(&self, extra: usize) -> CscPattern {
        let mut colptr = self.colptr.clone();
        let last = *colptr.last().unwrap_or(&0);
        colptr.extend(std::iter::repeat_n(last, extra));
        CscPattern {
            nrows: self.nrows + extra,
            ncols: self.ncols + extra,
            colptr,
            rowval: self.rowval.clone(),
        }
    }
}

/// The Hessian of the Lagrangian as the solver stores it: the upper
/// triangle in CSC form, always with the full diagonal present (so that a
/// shift `delta * I` never changes the structure).
#[derive(Clone, Debug)]
pub(crate) struct HessianPattern {
    pub csc: CscPattern,
    /// Slot of each caller triplet.
    pub triplet_slot: Vec<usize>,
    /// Slot of each diagonal entry.
    pub diag_slot: Vec<usize>,
}

/// The first of a caller's triplets outside an `nrows x ncols` matrix, as
/// the error that names it.
pub(crate) fn check_in_range(
    pattern: &'static str,
    triplets: &[(usize, usize)],
    nrows: usize,
    ncols: usize,
) -> Result<(), SqpError> {
    match triplets.iter().position(|&(r, c)| r >= nrows || c >= ncols) {
        Some(entry) => Err(SqpError::PatternOutOfRange {
            pattern,
            entry,
            row: triplets[entry].0,
            col: triplets[entry].1,
            nrows,
            ncols,
        }),
        None => Ok(()),
    }
}

impl HessianPattern {
    /// From caller triplets in either triangle.
    pub fn new(n: usize, triplets: &[(usize, usize)]) -> Result<Self, SqpError> {
        let mut builder = CscBuilder::default();
        check_in_range("Hessian", triplets, n, n)?;
        let handles: Vec<usize> = triplets
            .iter()
            .map(|&(r, c)| builder.push(r.min(c), r.max(c)))
            .collect();
        let diag_handles: Vec<usize> = (0..n).map(|j| builder.push(j, j)).collect();
        let (csc, slots) = builder.build(n, n);
        Ok(Self {
            csc,
            triplet_slot: handles.iter().map(|&h| slots[h]).collect(),
            diag_slot: diag_handles.iter().map(|&h| slots[h]).collect(),
        })
    }

    /// The dense upper triangle (for dense quasi-Newton).
    pub fn dense(n: usize) -> Self {
        let triplets: Vec<(usize, usize)> =
            (0..n).flat_map(|c| (0..=c).map(move |r| (r, c))).collect();
        // Cannot fail: every entry is in range.
        Self::new(n, &triplets).unwrap_or_else(|_| unreachable!())
    }

    /// Scatters caller values into CSC values (duplicates add).
    pub fn scatter(&self, triplet_values: &[f64], csc_values: &mut [f64]) {
        csc_values.fill(0.0);
        for (&slot, &v) in self.triplet_slot.iter().zip(triplet_values) {
            csc_values[slot] += v;
        }
    }
}

/// The constraint Jacobian's triplets, checked, with products needed by the
/// line search and the KKT measures (no CSC needed: each product is one
/// pass over the triplets).
#[derive(Clone, Debug)]
pub(crate) struct JacobianPattern {
    pub m: usize,
    pub n: usize,
    pub rows: Vec<usize>,
    pub cols: Vec<usize>,
}

impl JacobianPattern {
    pub fn new(m: usize, n: usize, triplets: &[(usize, usize)]) -> Result<Self, SqpError> {
        check_in_range("Jacobian", triplets, m, n)?;
        let (rows, cols) = triplets.iter().copied().unzip();
        Ok(Self { m, n, rows, cols })
    }

    pub fn nnz(&self) -> usize {
        self.rows.len()
    }

    /// `out = J d`.
    pub fn times(&self, values: &[f64], d: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        for k in 0..values.len() {
            out[self.rows[k]] += values[k] * d[self.cols[k]];
        }
    }

    /// `out += J' y`.
    pub fn add_transpose_times(&self, values: &[f64], y: &[f64], out: &mut [f64]) {
        for k in 0..values.len() {
            out[self.cols[k]] += values[k] * y[self.rows[k]];
        }
    }
}

/// `out = H d` for `H` stored as the upper triangle of a symmetric matrix.
pub(crate) fn sym_upper_times(csc: &CscPattern, values: &[f64], d: &[f64], out: &mut [f64]) {
    out.fill(0.0);
    for j in 0..csc.ncols {
        let range = csc.colptr[j]..csc.colptr[j + 1];
        let (rows, vals) = (&csc.rowval[range.clone()], &values[range]);
        // Rows are sorted: the diagonal, if stored, is the column's last.
        let strict = match rows.last() {
            Some(&last) if last == j => rows.len() - 1,
            _ => rows.len(),
        };
        // Column j's own sum in a register (the reflected upper part).
        let (dj, mut own) = (d[j], 0.0);
        for (&i, &v) in rows[..strict].iter().zip(&vals[..strict]) {
            out[i] += v * dj;
            own += v * d[i];
        }
        if strict < rows.len() {
            own += vals[strict] * dj;
        }
        out[j] += own;
    }
}

/// Infinity norm.
pub(crate) fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |acc, x| acc.max(x.abs()))
}

/// Dot product.
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builder_merges_duplicates_and_maps_every_push() {
        let mut b = CscBuilder::default();
        let h0 = b.push(1, 0);
        let h1 = b.push(0, 0);
        let h2 = b.push(1, 0);
        let h3 = b.push(0, 2);
        let (p, slots) = b.build(2, 3);
        assert_eq!(p.colptr, vec![0, 2, 2, 3]);
        assert_eq!(p.rowval, vec![0, 1, 0]);
        assert_eq!(slots[h0], 1);
        assert_eq!(slots[h1], 0);
        assert_eq!(slots[h2], 1);
        assert_eq!(slots[h3], 2);
    }

    #[test]
    fn hessian_pattern_maps_lower_triplets_to_upper_and_adds_diagonal() {
        let h = HessianPattern::new(3, &[(2, 0), (0, 2), (1, 1)]).unwrap();
        assert_eq!(h.triplet_slot[0], h.triplet_slot[1]);
        assert_eq!(h.csc.nnz(), 4);
        let mut vals = vec![0.0; 4];
        h.scatter(&[1.0, 2.0, 5.0], &mut vals);
        let mut out = vec![0.0; 3];
        sym_upper_times(&h.csc, &vals, &[1.0, 1.0, 1.0], &mut out);
        assert_eq!(out, vec![3.0, 5.0, 3.0]);
    }

    #[test]
    fn the_symmetric_product_matches_the_dense_one() {
        // Upper triangle of a 4x4 symmetric matrix, one diagonal entry absent.
        let mut b = CscBuilder::default();
        let entries = [(0, 0), (0, 1), (1, 1), (0, 2), (2, 3), (3, 3), (1, 3)];
        for &(r, c) in &entries {
            b.push(r, c);
        }
        let (csc, slots) = b.build(4, 4);
        let mut values = vec![0.0; csc.nnz()];
        let mut dense = [[0.0f64; 4]; 4];
        for (k, &(r, c)) in entries.iter().enumerate() {
            let v = 1.0 + k as f64 * 0.5;
            values[slots[k]] = v;
            dense[r][c] = v;
            dense[c][r] = v;
        }
        let d = [0.3, -1.2, 2.0, 0.7];
        let mut out = [0.0; 4];
        sym_upper_times(&csc, &values, &d, &mut out);
        for i in 0..4 {
            let expected: f64 = (0..4).map(|j| dense[i][j] * d[j]).sum();
            assert!(
                (out[i] - expected).abs() < 1e-14,
                "{i}: {} against {expected}",
                out[i]
            );
        }
    }

    #[test]
    fn out_of_range_entries_are_reported() {
        assert!(HessianPattern::new(2, &[(2, 0)]).is_err());
        assert!(JacobianPattern::new(1, 2, &[(0, 2)]).is_err());
    }
}
