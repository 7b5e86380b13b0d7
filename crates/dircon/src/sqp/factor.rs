//! faer's sparse Cholesky / LDL^T, wrapped for the solver's symmetric
//! matrices: the symbolic analysis (AMD ordering, elimination tree,
//! supernodes) is done once per pattern in `new`; every later factorisation
//! is numeric only.
//!
//! Two uses: `llt` as a positive-definiteness test (it fails on the first
//! non-positive pivot), and `ldlt` with its inertia (the signs of `D`), which
//! by Sylvester's law of inertia tell whether a KKT matrix has the inertia
//! of a well-posed equality QP.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::{LdltParams, LdltRegularization};
use faer::linalg::cholesky::llt::factor::{LltParams, LltRegularization};
use faer::sparse::linalg::amd;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LdltRef, LltRef, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering, factorize_symbolic_cholesky,
    supernodal::{SupernodalLdltRef, SymbolicSupernodalCholesky},
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side, Spec};

use super::pattern::CscPattern;

/// Numbers of positive, negative and zero pivots of an LDL^T factorisation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub(crate) struct Inertia {
    pub positive: usize,
    pub negative: usize,
    pub zero: usize,
}

/// The last factorisation kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    None,
    Llt,
    Ldlt,
}

/// Workspace for either factorisation and for solves with `columns`
/// right-hand sides.
fn scratch(symbolic: &SymbolicCholesky<usize>, columns: usize) -> StackReq {
    StackReq::any_of(&[
        symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Spec::<LltParams, f64>::default()),
        symbolic
            .factorize_numeric_ldlt_scratch::<f64>(Par::Seq, Spec::<LdltParams, f64>::default()),
        symbolic.solve_in_place_scratch::<f64>(columns, Par::Seq),
    ])
}

/// A symmetric sparse matrix pattern (upper triangle) with its symbolic
/// factorisation and the buffers for numeric ones.
///
/// The matrix is handed to faer already in the factor's order, as the
/// triangle it factors (the lower for a supernodal factor, the upper for
/// a simplicial one): given the caller's upper triangle with a
/// fill-reducing permutation, faer permutes and transposes the whole
/// matrix at every numeric factorisation (about 0.4 ms of each 4.4 ms
/// LDL^T of the gait's KKT matrix, perf); here that is a gather through a
/// slot map computed once.
pub(crate) struct SymmetricFactor {
    n: usize,
    /// The permuted matrix's pattern (CSC), the triangle `side`.
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    side: Side,
    /// Slot in the permuted triangle of each of the caller's slots.
    slot_map: Vec<usize>,
    /// The values in the permuted triangle's order.
    permuted_values: Vec<f64>,
    /// The order: the factor's coordinate `i` is the caller's `fwd[i]`, the
    /// caller's `j` is the factor's `inv[j]`.
    fwd: Vec<usize>,
    inv: Vec<usize>,
    /// Symbolic factorisation of the permuted matrix (no further ordering).
    symbolic: SymbolicCholesky<usize>,
    l_values: Vec<f64>,
    work: MemBuffer,
    /// Right-hand sides `work` has room for in one solve.
    work_columns: usize,
    /// The right-hand sides of a solve in the factor's order
    /// (column-major).
    permuted: Vec<f64>,
    /// The one-column solve's copy of a wide supernode's rows below its
    /// diagonal block (see [`supernodal_ldlt_solve`]).
    below: Vec<f64>,
    kind: Kind,
}

impl SymmetricFactor {
    /// Symbolic analysis of `pattern` (upper triangle, rows sorted): AMD
    /// order, then the permuted triangles and the symbolic factor.
    pub fn new(pattern: &CscPattern) -> Result<Self, String> {
        let n = pattern.ncols;
        let mut fwd = vec![0usize; n];
        let mut inv = vec![0usize; n];
        {
            let upper =
                SymbolicSparseColMatRef::new_checked(n, n, &pattern.colptr, None, &pattern.rowval);
            let mut stack = MemBuffer::try_new(amd::order_scratch::<usize>(n, pattern.nnz()))
                .map_err(|_| "out of memory".to_string())?;
            amd::order(
                &mut fwd,
                &mut inv,
                upper,
                amd::Control::default(),
                MemStack::new(&mut stack),
            )
            .map_err(|e| format!("AMD ordering failed: {e:?}"))?;
        }
        // The permuted matrix's triangles without a general sort: entry
        // `(r, c)` goes to column `max(inv r, inv c)` of the permuted upper
        // triangle (rows unsorted), whose transpose is the lower triangle
        // with sorted rows, whose transpose is the upper one sorted (each
        // pass linear; the general builder was 5 ms of the gait's set-up).
        let (upper_unsorted, to_unsorted) = {
            let mut colptr = vec![0usize; n + 1];
            let inv = &inv;
            let entries = (0..n).flat_map(|c| {
                pattern.rowval[pattern.colptr[c]..pattern.colptr[c + 1]]
                    .iter()
                    .map(move |&r| (inv[r].min(inv[c]), inv[r].max(inv[c])))
            });
            entries.clone().for_each(|(_, j)| colptr[j + 1] += 1);
            (0..n).for_each(|j| colptr[j + 1] += colptr[j]);
            let mut next = colptr.clone();
            let mut rowval = vec![0usize; pattern.nnz()];
            let map: Vec<usize> = entries
                .map(|(i, j)| {
                    let slot = next[j];
                    next[j] += 1;
                    rowval[slot] = i;
                    slot
                })
                .collect();
            (
                CscPattern {
                    nrows: n,
                    ncols: n,
                    colptr,
                    rowval,
                },
                map,
            )
        };
        let (lower, unsorted_to_lower) = transpose(&upper_unsorted);
        let (upper, lower_to_upper) = transpose(&lower);
        let symbolic = factorize_symbolic_cholesky(
            SymbolicSparseColMatRef::new_checked(n, n, &upper.colptr, None, &upper.rowval),
            Side::Upper,
            SymmetricOrdering::Identity,
            CholeskySymbolicParams::default(),
        )
        .map_err(|e| format!("symbolic Cholesky failed: {e:?}"))?;
        // The triangle the numeric factorisation reads without copying:
        // the lower for a supernodal factor, the upper for a simplicial one.
        let to_lower: Vec<usize> = to_unsorted.iter().map(|&u| unsorted_to_lower[u]).collect();
        let (side, numeric, slot_map) = match symbolic.raw() {
            SymbolicCholeskyRaw::Supernodal(_) => (Side::Lower, lower, to_lower),
            SymbolicCholeskyRaw::Simplicial(_) => {
                let to_upper = to_lower.iter().map(|&l| lower_to_upper[l]).collect();
                (Side::Upper, upper, to_upper)
            }
        };
        let work =
            MemBuffer::try_new(scratch(&symbolic, 1)).map_err(|_| "out of memory".to_string())?;
        let l_values = vec![0.0; symbolic.len_val()];
        Ok(Self {
            n,
            permuted_values: vec![0.0; numeric.nnz()],
            colptr: numeric.colptr,
            rowval: numeric.rowval,
            side,
            slot_map,
            fwd,
            inv,
            symbolic,
            l_values,
            work,
            work_columns: 1,
            permuted: vec![0.0; n],
            below: vec![0.0; n],
            kind: Kind::None,
        })
    }

    /// Stored entries of the factor.
    pub fn factor_nnz(&self) -> usize {
        self.l_values.len()
    }

    /// Gathers the caller's values (on its upper-triangle pattern) into the
    /// permuted triangle and runs `numeric`, one of faer's numeric
    /// factorisations, on it with the symbolic factor, the factor's values
    /// and the workspace.
    fn factor_with<R>(
        &mut self,
        values: &[f64],
        numeric: impl FnOnce(
            &SymbolicCholesky<usize>,
            &mut [f64],
            SparseColMatRef<'_, usize, f64>,
            Side,
            &mut MemStack,
        ) -> R,
    ) -> R {
        for (&slot, &v) in self.slot_map.iter().zip(values) {
            self.permuted_values[slot] = v;
        }
        let sym =
            SymbolicSparseColMatRef::new_checked(self.n, self.n, &self.colptr, None, &self.rowval);
        let a = SparseColMatRef::new(sym, &self.permuted_values);
        numeric(
            &self.symbolic,
            &mut self.l_values,
            a,
            self.side,
            MemStack::new(&mut self.work),
        )
    }

    /// Cholesky factorisation; `false` if the matrix is not (numerically)
    /// positive definite.
    pub fn llt(&mut self, values: &[f64]) -> bool {
        let ok = self.factor_with(values, |symbolic, l, a, side, stack| {
            symbolic
                .factorize_numeric_llt(
                    l,
                    a,
                    side,
                    LltRegularization {
                        dynamic_regularization_delta: 0.0,
                        dynamic_regularization_epsilon: 0.0,
                    },
                    Par::Seq,
                    stack,
                    Spec::<LltParams, f64>::default(),
                )
                .is_ok()
        });
        self.kind = if ok { Kind::Llt } else { Kind::None };
        ok
    }

    /// LDL^T factorisation without pivoting (AMD order); pivots smaller than
    /// `tiny` in magnitude keep their sign and are set to `tiny`.  Returns the
    /// inertia, or `None` on an exactly zero pivot.
    pub fn ldlt(&mut self, values: &[f64], tiny: f64) -> Option<Inertia> {
        let ok = self.factor_with(values, |symbolic, l, a, side, stack| {
            symbolic
                .factorize_numeric_ldlt(
                    l,
                    a,
                    side,
                    LdltRegularization {
                        dynamic_regularization_signs: None,
                        dynamic_regularization_delta: tiny,
                        dynamic_regularization_epsilon: tiny,
                    },
                    Par::Seq,
                    stack,
                    Spec::<LdltParams, f64>::default(),
                )
                .is_ok()
        });
        if !ok {
            self.kind = Kind::None;
            return None;
        }
        self.kind = Kind::Ldlt;
        Some(self.inertia())
    }

    fn inertia(&self) -> Inertia {
        let mut inertia = Inertia::default();
        let mut count = |d: f64| {
            if d > 0.0 {
                inertia.positive += 1;
            } else if d < 0.0 {
                inertia.negative += 1;
            } else {
                inertia.zero += 1;
            }
        };
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(s) => {
                for j in 0..self.n {
                    count(self.l_values[s.col_ptr()[j]]);
                }
            }
            SymbolicCholeskyRaw::Supernodal(s) => {
                let factor = SupernodalLdltRef::new(s, &self.l_values);
                for k in 0..s.n_supernodes() {
                    let block = factor.supernode(k).val();
                    for j in 0..block.ncols() {
                        count(block[(j, j)]);
                    }
                }
            }
        }
        inertia
    }

    /// Solves with the last successful factorisation; `false` if there is none.
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) -> bool {
        match (self.kind, self.symbolic.raw()) {
            (Kind::None, _) => false,
            (Kind::Ldlt, SymbolicCholeskyRaw::Supernodal(s)) => {
                let y = &mut self.permuted[..self.n];
                y.iter_mut()
                    .zip(&self.fwd)
                    .for_each(|(yi, &f)| *yi = rhs[f]);
                supernodal_ldlt_solve(s, &self.l_values, y, &mut self.below);
                rhs.iter_mut().zip(&self.inv).for_each(|(x, &i)| *x = y[i]);
                true
            }
            _ => self.solve_columns_in_place(rhs, 1),
        }
    }

    /// Solves for `columns` right-hand sides at once (`rhs` column-major,
    /// `n x columns`) with faer's solve: one pass over the factor for all
    /// of them.
    pub fn solve_columns_in_place(&mut self, rhs: &mut [f64], columns: usize) -> bool {
        let n = self.n;
        if self.kind == Kind::None {
            return false;
        }
        if columns == 0 {
            return true;
        }
        if columns > self.work_columns {
            let Ok(work) = MemBuffer::try_new(scratch(&self.symbolic, columns)) else {
                return false;
            };
            self.work = work;
            self.work_columns = columns;
        }
        // Into the factor's order and back.
        self.permuted.resize(n * columns, 0.0);
        for (col, y) in rhs.chunks(n).zip(self.permuted.chunks_mut(n)) {
            y.iter_mut()
                .zip(&self.fwd)
                .for_each(|(yi, &f)| *yi = col[f]);
        }
        let mat = MatMut::from_column_major_slice_mut(&mut self.permuted, n, columns);
        let stack = MemStack::new(&mut self.work);
        match self.kind {
            Kind::None => return false,
            Kind::Llt => LltRef::new(&self.symbolic, &self.l_values).solve_in_place_with_conj(
                Conj::No,
                mat,
                Par::Seq,
                stack,
            ),
            Kind::Ldlt => LdltRef::new(&self.symbolic, &self.l_values).solve_in_place_with_conj(
                Conj::No,
                mat,
                Par::Seq,
                stack,
            ),
        }
        for (col, y) in rhs.chunks_mut(n).zip(self.permuted.chunks(n)) {
            col.iter_mut().zip(&self.inv).for_each(|(x, &i)| *x = y[i]);
        }
        true
    }
}

/// The transpose of a square pattern (rows of the input in any order; the
/// output's come sorted, as its columns are filled in row order), with the
/// output slot of every input slot.
fn transpose(a: &CscPattern) -> (CscPattern, Vec<usize>) {
    let n = a.ncols;
    let mut colptr = vec![0usize; n + 1];
    a.rowval.iter().for_each(|&r| colptr[r + 1] += 1);
    (0..n).for_each(|j| colptr[j + 1] += colptr[j]);
    let mut next = colptr.clone();
    let mut rowval = vec![0usize; a.nnz()];
    let mut map = vec![0usize; a.nnz()];
    for c in 0..n {
        for p in a.colptr[c]..a.colptr[c + 1] {
            let r = a.rowval[p];
            rowval[next[r]] = c;
            map[p] = next[r];
            next[r] += 1;
        }
    }
    let t = CscPattern {
        nrows: n,
        ncols: n,
        colptr,
        rowval,
    };
    (t, map)
}

/// `y <- (L D L^T)^-1 y` for one right-hand side, in the factor's order.
///
/// Why not faer's own solve: most of the KKT matrix's 1,393 supernodes
/// are a single column (1,217 of them on the gait), and faer's solve calls
/// its dense triangular-solve and product kernels once per supernode and
/// pass; that dispatch, not the arithmetic, was most of its 0.66 ms per
/// solve (measured; 0.33 ms with these loops). Plain loops over the same
/// storage (each supernode a column-major block: the unit lower triangle
/// with `D` on its diagonal on top, the rows of its pattern below) do the
/// same arithmetic, each column's value held in a register.
///
/// `below` (at least `y`'s length) holds a wide supernode's rows below its
/// diagonal block, gathered: such a supernode updates (forward) or reads
/// (backward) them once per column, and the gathered copy makes each
/// column's pass a contiguous, vectorisable loop instead of an indexed one
/// per entry (the default gait's solves: 596 to 381 million instructions,
/// callgrind).
fn supernodal_ldlt_solve(
    s: &SymbolicSupernodalCholesky<usize>,
    l: &[f64],
    y: &mut [f64],
    below: &mut [f64],
) {
    let (begin, end) = (s.supernode_begin(), s.supernode_end());
    let (row_ptr, val_ptr, rows) = (s.col_ptr_for_row_idx(), s.col_ptr_for_val(), s.row_idx());
    let block = |k: usize| {
        let pattern = &rows[row_ptr[k]..row_ptr[k + 1]];
        (
            begin[k],
            end[k] - begin[k],
            pattern,
            &l[val_ptr[k]..val_ptr[k + 1]],
        )
    };
    // L z = y, then D.
    for k in 0..s.n_supernodes() {
        let (start, width, pattern, values) = block(k);
        let height = width + pattern.len();
        if width == 1 {
            let yj = y[start];
            for (&r, &v) in pattern.iter().zip(&values[1..]) {
                y[r] -= v * yj;
            }
        } else {
            let below = &mut below[..pattern.len()];
            below.fill(0.0);
            for j in 0..width {
                let col = &values[j * height..(j + 1) * height];
                let yj = y[start + j];
                for i in j + 1..width {
                    y[start + i] -= col[i] * yj;
                }
                for (b, &v) in below.iter_mut().zip(&col[width..]) {
                    *b += v * yj;
                }
            }
            for (&r, &b) in pattern.iter().zip(below.iter()) {
                y[r] -= b;
            }
        }
        for j in 0..width {
            y[start + j] /= values[j * height + j];
        }
    }
    // L' x = z.
    for k in (0..s.n_supernodes()).rev() {
        let (start, width, pattern, values) = block(k);
        let height = width + pattern.len();
        if width == 1 {
            y[start] -= gathered_dot(pattern, &values[1..], y);
            continue;
        }
        let below = &mut below[..pattern.len()];
        for (b, &r) in below.iter_mut().zip(pattern) {
            *b = y[r];
        }
        for j in (0..width).rev() {
            let col = &values[j * height..(j + 1) * height];
            let mut acc = y[start + j] - dense_dot(&col[width..], below);
            for i in j + 1..width {
                acc -= col[i] * y[start + i];
            }
            y[start + j] = acc;
        }
    }
}

/// `sum_k a[k] * b[k]` in four independent sums, as [`gathered_dot`]
/// (one generic helper over an index closure for both cost the solves a
/// fifth more instructions, callgrind: the slices' chunks drop the
/// bounds checks).
fn dense_dot(a: &[f64], b: &[f64]) -> f64 {
    let mut sums = [0.0; 4];
    let (a_chunks, b_chunks) = (a.chunks_exact(4), b.chunks_exact(4));
    let (a_rest, b_rest) = (a_chunks.remainder(), b_chunks.remainder());
    for (x, y) in a_chunks.zip(b_chunks) {
        for k in 0..4 {
            sums[k] += x[k] * y[k];
        }
    }
    for (&x, &y) in a_rest.iter().zip(b_rest) {
        sums[0] += x * y;
    }
    (sums[0] + sums[1]) + (sums[2] + sums[3])
}

/// `sum_k values[k] * y[rows[k]]` in four independent sums: one running
/// sum makes each product wait for the last addition (four cycles a term),
/// which was most of the backward solve's time (perf); four keep the
/// adder busy.
fn gathered_dot(rows: &[usize], values: &[f64], y: &[f64]) -> f64 {
    let mut sums = [0.0; 4];
    let (row_chunks, value_chunks) = (rows.chunks_exact(4), values.chunks_exact(4));
    let (row_rest, value_rest) = (row_chunks.remainder(), value_chunks.remainder());
    for (r, v) in row_chunks.zip(value_chunks) {
        for k in 0..4 {
            sums[k] += v[k] * y[r[k]];
        }
    }
    for (&r, &v) in row_rest.iter().zip(value_rest) {
        sums[0] += v * y[r];
    }
    (sums[0] + sums[1]) + (sums[2] + sums[3])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sqp::pattern::CscBuilder;

    fn pattern(entries: &[(usize, usize)], n: usize) -> CscPattern {
        let mut b = CscBuilder::default();
        for &(r, c) in entries {
            b.push(r, c);
        }
        b.build(n, n).0
    }

    #[test]
    fn llt_detects_indefiniteness_and_ldlt_counts_inertia() {
        // [[2, 1, 0], [1, -3, 1], [0, 1, 4]]: one negative eigenvalue.
        let p = pattern(&[(0, 0), (0, 1), (1, 1), (1, 2), (2, 2)], 3);
        let mut f = SymmetricFactor::new(&p).unwrap();
        let values = [2.0, 1.0, -3.0, 1.0, 4.0];
        assert!(!f.llt(&values));
        let inertia = f.ldlt(&values, 1e-14).unwrap();
        assert_eq!((inertia.positive, inertia.negative), (2, 1));
        let mut rhs = vec![3.0, -1.0, 5.0]; // A * [1, 1, 1]
        assert!(f.solve_in_place(&mut rhs));
        for x in rhs {
            assert!((x - 1.0).abs() < 1e-12);
        }
        let pd = [2.0, 1.0, 3.0, 1.0, 4.0];
        assert!(f.llt(&pd));
    }

    /// The hand-written supernodal solve gives faer's solution, on an
    /// indefinite matrix with wide and single-column supernodes.
    #[test]
    fn the_supernodal_solve_agrees_with_faer() {
        let n: usize = 400;
        let mut entries = Vec::new();
        for c in 0..n {
            entries.push((c, c));
            // A wide band in the first three quarters (wide supernodes), a
            // few long-range couplings in the last (narrow ones).
            if c < 3 * n / 4 {
                (c.saturating_sub(150)..c).for_each(|r| entries.push((r, c)));
            } else if c % 3 == 0 {
                entries.push((c / 3, c));
            }
        }
        let p = pattern(&entries, n);
        let mut f = SymmetricFactor::new(&p).unwrap();
        let SymbolicCholeskyRaw::Supernodal(s) = f.symbolic.raw() else {
            panic!("faer chose the simplicial factorisation: the test needs the supernodal one");
        };
        let widths: Vec<usize> = (0..s.n_supernodes())
            .map(|k| s.supernode_end()[k] - s.supernode_begin()[k])
            .collect();
        assert!(
            widths.contains(&1) && widths.iter().any(|&w| w > 4),
            "{widths:?}"
        );
        let mut values = vec![0.0; p.nnz()];
        for c in 0..n {
            for slot in p.colptr[c]..p.colptr[c + 1] {
                let r = p.rowval[slot];
                values[slot] = if r == c {
                    if c % 4 == 1 { -30.0 } else { 30.0 }
                } else {
                    ((r * 7 + c * 13) % 11) as f64 / 11.0 - 0.5
                };
            }
        }
        let inertia = f.ldlt(&values, 1e-14).unwrap();
        assert!(inertia.negative > 0 && inertia.positive > 0);
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut ours = b.clone();
        assert!(f.solve_in_place(&mut ours));
        // faer's solve of the same factor, in the factor's order.
        let mut faers: Vec<f64> = f.fwd.iter().map(|&i| b[i]).collect();
        LdltRef::new(&f.symbolic, &f.l_values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut faers, n, 1),
            Par::Seq,
            MemStack::new(&mut f.work),
        );
        for (j, a) in ours.iter().enumerate() {
            let c = faers[f.inv[j]];
            assert!((a - c).abs() <= 1e-12 * (1.0 + c.abs()), "{a} against {c}");
        }
        // Three right-hand sides at once: the three solves.
        let mut three: Vec<f64> = (0..3 * n).map(|i| (i as f64 * 0.11).cos()).collect();
        let singles: Vec<Vec<f64>> = three
            .chunks(n)
            .map(|col| {
                let mut x = col.to_vec();
                assert!(f.solve_in_place(&mut x));
                x
            })
            .collect();
        assert!(f.solve_columns_in_place(&mut three, 3));
        for (col, single) in three.chunks(n).zip(&singles) {
            for (a, c) in col.iter().zip(single) {
                assert!((a - c).abs() <= 1e-12 * (1.0 + c.abs()), "{a} against {c}");
            }
        }
        // And it solves the system: A x = b.
        let mut ax = vec![0.0; n];
        crate::sqp::pattern::sym_upper_times(&p, &values, &ours, &mut ax);
        for (r, bi) in ax.iter().zip(&b) {
            assert!((r - bi).abs() <= 1e-10, "{r} against {bi}");
        }
    }
}
