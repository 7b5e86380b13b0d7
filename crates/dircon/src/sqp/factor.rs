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
pub(crate) struct SymmetricFactor {
    n: usize,
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    symbolic: SymbolicCholesky<usize>,
    l_values: Vec<f64>,
    work: MemBuffer,
    /// Right-hand sides `work` has room for in one solve.
    work_columns: usize,
    /// The permuted right-hand side of [`supernodal_ldlt_solve`].
    permuted: Vec<f64>,
    kind: Kind,
}

impl SymmetricFactor {
    /// Symbolic analysis of `pattern` (upper triangle, rows sorted).
    pub fn new(pattern: &CscPattern) -> Result<Self, String> {
        let n = pattern.ncols;
        let colptr = pattern.colptr.clone();
        let rowval = pattern.rowval.clone();
        let symbolic = {
            let sym = SymbolicSparseColMatRef::new_checked(n, n, &colptr, None, &rowval);
            factorize_symbolic_cholesky(
                sym,
                Side::Upper,
                SymmetricOrdering::Amd,
                CholeskySymbolicParams::default(),
            )
            .map_err(|e| format!("symbolic Cholesky failed: {e:?}"))?
        };
        let work =
            MemBuffer::try_new(scratch(&symbolic, 1)).map_err(|_| "out of memory".to_string())?;
        let l_values = vec![0.0; symbolic.len_val()];
        Ok(Self {
            n,
            colptr,
            rowval,
            symbolic,
            l_values,
            work,
            work_columns: 1,
            permuted: vec![0.0; n],
            kind: Kind::None,
        })
    }

    /// Stored entries of the factor.
    pub fn factor_nnz(&self) -> usize {
        self.l_values.len()
    }

    /// Cholesky factorisation; `false` if the matrix is not (numerically)
    /// positive definite.
    pub fn llt(&mut self, values: &[f64]) -> bool {
        let sym =
            SymbolicSparseColMatRef::new_checked(self.n, self.n, &self.colptr, None, &self.rowval);
        let a = SparseColMatRef::new(sym, values);
        let ok = self
            .symbolic
            .factorize_numeric_llt(
                &mut self.l_values,
                a,
                Side::Upper,
                LltRegularization {
                    dynamic_regularization_delta: 0.0,
                    dynamic_regularization_epsilon: 0.0,
                },
                Par::Seq,
                MemStack::new(&mut self.work),
                Spec::<LltParams, f64>::default(),
            )
            .is_ok();
        self.kind = if ok { Kind::Llt } else { Kind::None };
        ok
    }

    /// LDL^T factorisation without pivoting (AMD order); pivots smaller than
    /// `tiny` in magnitude keep their sign and are set to `tiny`.  Returns the
    /// inertia, or `None` on an exactly zero pivot.
    pub fn ldlt(&mut self, values: &[f64], tiny: f64) -> Option<Inertia> {
        let sym =
            SymbolicSparseColMatRef::new_checked(self.n, self.n, &self.colptr, None, &self.rowval);
        let a = SparseColMatRef::new(sym, values);
        let ok = self
            .symbolic
            .factorize_numeric_ldlt(
                &mut self.l_values,
                a,
                Side::Upper,
                LdltRegularization {
                    dynamic_regularization_signs: None,
                    dynamic_regularization_delta: tiny,
                    dynamic_regularization_epsilon: tiny,
                },
                Par::Seq,
                MemStack::new(&mut self.work),
                Spec::<LdltParams, f64>::default(),
            )
            .is_ok();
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
            (Kind::Ldlt, SymbolicCholeskyRaw::Supernodal(s)) => {
                let perm = self.symbolic.perm().map(|p| p.arrays());
                supernodal_ldlt_solve(s, &self.l_values, perm, rhs, &mut self.permuted);
                true
            }
            _ => self.solve_columns_in_place(rhs, 1),
        }
    }

    /// Solves for `columns` right-hand sides at once (`rhs` column-major,
    /// `n x columns`): one pass over the factor for all of them.
    pub fn solve_columns_in_place(&mut self, rhs: &mut [f64], columns: usize) -> bool {
        let n = self.n;
        if columns == 0 {
            return self.kind != Kind::None;
        }
        if columns > self.work_columns {
            let Ok(work) = MemBuffer::try_new(scratch(&self.symbolic, columns)) else {
                return false;
            };
            self.work = work;
            self.work_columns = columns;
        }
        let mat = MatMut::from_column_major_slice_mut(rhs, n, columns);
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
        true
    }
}

/// `x <- A^-1 x` for one right-hand side with a supernodal `L D L^T`
/// (`P A P' = L D L^T`, `perm` = `P`'s forward and inverse arrays).
///
/// Why not faer's own solve: most of the KKT matrix's 1,393 supernodes
/// are a single column (1,217 of them on the gait), and faer's solve calls
/// its dense triangular-solve and product kernels once per supernode and
/// pass; that dispatch, not the arithmetic, was most of its 0.66 ms per
/// solve (measured). Plain loops over the same storage (each supernode a
/// column-major block: the unit lower triangle with `D` on its diagonal
/// on top, the rows of its pattern below) do the same arithmetic.
fn supernodal_ldlt_solve(
    s: &SymbolicSupernodalCholesky<usize>,
    l: &[f64],
    perm: Option<(&[usize], &[usize])>,
    x: &mut [f64],
    y: &mut [f64],
) {
    match perm {
        Some((fwd, _)) => y.iter_mut().zip(fwd).for_each(|(yi, &f)| *yi = x[f]),
        None => y.copy_from_slice(x),
    }
    let (begin, end) = (s.supernode_begin(), s.supernode_end());
    let (row_ptr, val_ptr, rows) = (s.col_ptr_for_row_idx(), s.col_ptr_for_val(), s.row_idx());
    let block = |k: usize| {
        let pattern = &rows[row_ptr[k]..row_ptr[k + 1]];
        let width = end[k] - begin[k];
        (begin[k], width, pattern, &l[val_ptr[k]..val_ptr[k + 1]])
    };
    // L z = y, then D.
    for k in 0..s.n_supernodes() {
        let (start, width, pattern, values) = block(k);
        let height = width + pattern.len();
        for j in 0..width {
            let col = &values[j * height..(j + 1) * height];
            let yj = y[start + j];
            for i in j + 1..width {
                y[start + i] -= col[i] * yj;
            }
            for (&r, &v) in pattern.iter().zip(&col[width..]) {
                y[r] -= v * yj;
            }
        }
    }
    for k in 0..s.n_supernodes() {
        let (start, width, pattern, values) = block(k);
        let height = width + pattern.len();
        for j in 0..width {
            y[start + j] /= values[j * height + j];
        }
    }
    // L' x = z.
    for k in (0..s.n_supernodes()).rev() {
        let (start, width, pattern, values) = block(k);
        let height = width + pattern.len();
        for j in (0..width).rev() {
            let col = &values[j * height..(j + 1) * height];
            let mut acc = y[start + j];
            for (&r, &v) in pattern.iter().zip(&col[width..]) {
                acc -= v * y[r];
            }
            for i in j + 1..width {
                acc -= col[i] * y[start + i];
            }
            y[start + j] = acc;
        }
    }
    match perm {
        Some((_, inv)) => x.iter_mut().zip(inv).for_each(|(xi, &v)| *xi = y[v]),
        None => x.copy_from_slice(y),
    }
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
        let n: usize = 300;
        let mut entries = Vec::new();
        for c in 0..n {
            entries.push((c, c));
            // A band in the first half (wide supernodes), a few long-range
            // couplings in the second (narrow ones).
            if c < n / 2 {
                (c.saturating_sub(80)..c).for_each(|r| entries.push((r, c)));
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
        let mut faers = b.clone();
        assert!(f.solve_columns_in_place(&mut faers, 1));
        for (a, c) in ours.iter().zip(&faers) {
            assert!((a - c).abs() <= 1e-12 * (1.0 + c.abs()), "{a} against {c}");
        }
        // And it solves the system: A x = b.
        let mut ax = vec![0.0; n];
        crate::sqp::pattern::sym_upper_times(&p, &values, &ours, &mut ax);
        for (r, bi) in ax.iter().zip(&b) {
            assert!((r - bi).abs() <= 1e-10, "{r} against {bi}");
        }
    }
}
