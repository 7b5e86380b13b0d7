//! The QP subproblem in Clarabel's form, assembled into CSC structures that
//! are built once.
//!
//! Clarabel solves `min 1/2 x'Px + q'x  s.t.  Ax + s = b, s in K`.  For the
//! step `d` at the iterate `z`, with scaled `c`, `J`, gradient `g` and the
//! (convexified) Hessian `H`:
//!
//! ```text
//!   zero cone:     J_i d  = l_i - c_i          equality rows
//!                  d_j    = 0                  fixed variables
//!   nonnegative:   J_i d <= u_i - c_i          rows with a finite upper bound
//!                 -J_i d <= c_i - l_i          rows with a finite lower bound
//!                  d_j   <= u_j - z_j         variables with a finite upper bound
//!                 -d_j   <= z_j - l_j         variables with a finite lower bound
//! ```
//!
//! Infinite bounds give no row at all, so the QP is as lean as the problem.
//!
//! The **elastic** form (SNOPT's elastic mode, the S-l1QP of Fletcher) adds
//! non-negative slacks to every constraint row, two for an equality, one per
//! finite side of an inequality, penalised linearly in the objective:
//! `J_i d - p_i + n_i = l_i - c_i`, `J_i d - w_i <= u_i - c_i`, ...; it is
//! always feasible (the variable bounds stay hard and the iterate satisfies
//! them).  With `q = [g; nu 1]` it is the QP model of the l1 merit function;
//! with `q = [0; 1]` and `P = diag(delta)` it measures the best reduction of
//! the linearised infeasibility (the "feasibility QP" of the steering rule).
//!
//! Clarabel's solver object is created on the first solve and then only
//! updated (`update_P/q/A/b`): its symbolic KKT factorisation, ordering and
//! equilibration are computed once per solver and reused.

use std::time::Instant;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT,
    ZeroConeT,
};

use super::convexify::QpHessian;
use super::core::traits::QpSubproblem;
use super::error::SqpError;
use super::pattern::{CscBuilder, CscPattern};
use super::problem::BoundKind;
use super::settings::{QpLinearSolver, QpSettings};
use super::structure::ProblemStructure;

/// One row of the QP.
#[derive(Clone, Copy, Debug)]
enum QpRow {
    ConEqual(usize),
    ConUpper(usize),
    ConLower(usize),
    VarFixed(usize),
    VarUpper(usize),
    VarLower(usize),
    Elastic,
}

/// Which side of a row or variable the QP found active.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Active {
    No,
    Lower,
    Upper,
    /// Equality row or fixed variable.
    Equal,
}

/// The active set of a QP solution: the guess the equality-QP shortcut and
/// the second-order correction work from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct ActiveSet {
    pub rows: Vec<Active>,
    pub vars: Vec<Active>,
}

/// What the QP should minimise.
#[derive(Clone, Copy, Debug)]
pub(crate) enum QpObjective {
    /// `g'd + 1/2 d'Hd` (+ `penalty * sum(slacks)` in the elastic form).
    Model { penalty: f64 },
    /// `sum(slacks) + delta/2 |d|^2`: elastic form only.
    Feasibility { delta: f64 },
}

/// The data of one QP, borrowed from the iterate.
pub(crate) struct QpData<'a> {
    pub z: &'a [f64],
    pub grad: &'a [f64],
    pub c: &'a [f64],
    pub jac: &'a [f64],
    /// Hessian values (upper CSC): for Clarabel the convexified ones on
    /// the QP Hessian pattern, for the equality-QP shortcut the model
    /// Hessian's on its own pattern.
    pub hess: &'a [f64],
    /// Scaled constraint bounds.
    pub con_lower: &'a [f64],
    pub con_upper: &'a [f64],
}

/// Outcome of a Clarabel solve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum QpStatus {
    Solved,
    /// The linearised constraints are inconsistent.
    Infeasible,
    /// The QP is unbounded below (the Hessian needs more regularisation).
    Unbounded,
    /// Iteration/time limit or numerical trouble.
    Failed,
}

/// A solved QP.
pub(crate) struct QpSolution {
    pub status: QpStatus,
    pub clarabel_status: SolverStatus,
    pub d: Vec<f64>,
    /// Scaled constraint multipliers (sign: `> 0` at the upper bound).
    pub lambda: Vec<f64>,
    /// Scaled bound multipliers.
    pub mu: Vec<f64>,
    pub active: ActiveSet,
    pub iterations: u32,
    pub build_seconds: f64,
    pub solve_seconds: f64,
}

/// A QP (normal or elastic form) and its Clarabel solver.
pub(crate) struct ClarabelQp {
    n: usize,
    m: usize,
    n_elastic: usize,
    rows: Vec<QpRow>,
    n_zero: usize,
    a_pattern: CscPattern,
    a_constant: Vec<f64>,
    /// `(jacobian triplet, A slot, sign)`.
    jac_map: Vec<(usize, usize, f64)>,
    p_pattern: CscPattern,
    hess_diag_slots: Vec<usize>,
    p_values: Vec<f64>,
    a_values: Vec<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
    settings: QpSettings,
    solver: Option<DefaultSolver<f64>>,
}

impl ClarabelQp {
    /// Builds the row layout and the CSC patterns of `A` and `P`.
    pub fn new(
        s: &ProblemStructure,
        hess: &QpHessian,
        elastic: bool,
        settings: &QpSettings,
    ) -> Self {
        let (n, m) = (s.n, s.m);
        let mut zero_rows = Vec::new();
        let mut nonneg_rows = Vec::new();
        for (i, kind) in s.con_kind.iter().enumerate() {
            match kind {
                BoundKind::Free => {}
                BoundKind::Equal => zero_rows.push(QpRow::ConEqual(i)),
                _ => {
                    if kind.has_upper() {
                        nonneg_rows.push(QpRow::ConUpper(i));
                    }
                    if kind.has_lower() {
                        nonneg_rows.push(QpRow::ConLower(i));
                    }
                }
            }
        }
        for (j, kind) in s.var_kind.iter().enumerate() {
            match kind {
                BoundKind::Free => {}
                BoundKind::Equal => zero_rows.push(QpRow::VarFixed(j)),
                _ => {
                    if kind.has_upper() {
                        nonneg_rows.push(QpRow::VarUpper(j));
                    }
                    if kind.has_lower() {
                        nonneg_rows.push(QpRow::VarLower(j));
                    }
                }
            }
        }
        let n_zero = zero_rows.len();
        let mut rows = zero_rows;
        rows.extend(nonneg_rows);

        // Row index of each side of each constraint.
        let mut row_eq = vec![usize::MAX; m];
        let mut row_up = vec![usize::MAX; m];
        let mut row_lo = vec![usize::MAX; m];
        for (r, row) in rows.iter().enumerate() {
            match *row {
                QpRow::ConEqual(i) => row_eq[i] = r,
                QpRow::ConUpper(i) => row_up[i] = r,
                QpRow::ConLower(i) => row_lo[i] = r,
                _ => {}
            }
        }

        let mut builder = CscBuilder::default();
        let mut constants: Vec<(usize, f64)> = Vec::new();
        let mut jac_handles = Vec::new();
        for k in 0..s.jac.nnz() {
            let (i, j) = (s.jac.rows[k], s.jac.cols[k]);
            for (r, sign) in [(row_eq[i], 1.0), (row_up[i], 1.0), (row_lo[i], -1.0)] {
                if r != usize::MAX {
                    jac_handles.push((k, builder.push(r, j), sign));
                }
            }
        }
        for (r, row) in rows.iter().enumerate() {
            match *row {
                QpRow::VarFixed(j) | QpRow::VarUpper(j) => {
                    constants.push((builder.push(r, j), 1.0))
                }
                QpRow::VarLower(j) => constants.push((builder.push(r, j), -1.0)),
                _ => {}
            }
        }
        // Elastic slacks: one column each, -1 in its constraint row (and
        // +1 for the second slack of an equality), -1 in its own row.
        let mut n_elastic = 0;
        if elastic {
            let constraint_rows: Vec<(usize, QpRow)> = rows
                .iter()
                .copied()
                .enumerate()
                .filter(|(_, row)| {
                    matches!(
                        row,
                        QpRow::ConEqual(_) | QpRow::ConUpper(_) | QpRow::ConLower(_)
                    )
                })
                .collect();
            for (r, row) in constraint_rows {
                let signs: &[f64] = if matches!(row, QpRow::ConEqual(_)) {
                    &[-1.0, 1.0]
                } else {
                    &[-1.0]
                };
                for &sign in signs {
                    let col = n + n_elastic;
                    constants.push((builder.push(r, col), sign));
                    let own_row = rows.len();
                    rows.push(QpRow::Elastic);
                    constants.push((builder.push(own_row, col), -1.0));
                    n_elastic += 1;
                }
            }
        }
        let (a_pattern, slots) = builder.build(rows.len(), n + n_elastic);
        let mut a_constant = vec![0.0; a_pattern.nnz()];
        for (h, v) in constants {
            a_constant[slots[h]] = v;
        }
        let jac_map = jac_handles
            .into_iter()
            .map(|(k, h, sign)| (k, slots[h], sign))
            .collect();

        let n_nonneg = rows.len() - n_zero;
        let mut cones = Vec::new();
        if n_zero > 0 {
            cones.push(ZeroConeT(n_zero));
        }
        if n_nonneg > 0 {
            cones.push(NonnegativeConeT(n_nonneg));
        }
        let p_pattern = hess.csc.padded(n_elastic);
        Self {
            n,
            m,
            n_elastic,
            n_zero,
            a_values: a_constant.clone(),
            a_constant,
            a_pattern,
            jac_map,
            p_values: vec![0.0; p_pattern.nnz()],
            hess_diag_slots: hess.diag_slot.clone(),
            p_pattern,
            q: vec![0.0; n + n_elastic],
            b: vec![0.0; rows.len()],
            rows,
            cones,
            settings: *settings,
            solver: None,
        }
    }

    /// Number of QP rows.
    pub fn num_rows(&self) -> usize {
        self.rows.len()
    }

    /// Number of QP variables (step plus elastic slacks).
    pub fn num_variables(&self) -> usize {
        self.n + self.n_elastic
    }

    /// Non-zeros of `A` and of `P` (upper triangle).
    pub fn nnz(&self) -> (usize, usize) {
        (self.a_pattern.nnz(), self.p_pattern.nnz())
    }

    /// Scatters the iterate's data into the QP arrays.
    fn assemble_data(&mut self, s: &ProblemStructure, data: &QpData<'_>, objective: QpObjective) {
        self.a_values.copy_from_slice(&self.a_constant);
        for &(k, slot, sign) in &self.jac_map {
            self.a_values[slot] += sign * data.jac[k];
        }
        for (r, row) in self.rows.iter().enumerate() {
            self.b[r] = match *row {
                QpRow::ConEqual(i) => data.con_lower[i] - data.c[i],
                QpRow::ConUpper(i) => data.con_upper[i] - data.c[i],
                QpRow::ConLower(i) => data.c[i] - data.con_lower[i],
                QpRow::VarFixed(_) => 0.0,
                QpRow::VarUpper(j) => (s.var_upper[j] - data.z[j]).max(0.0),
                QpRow::VarLower(j) => (data.z[j] - s.var_lower[j]).max(0.0),
                QpRow::Elastic => 0.0,
            };
        }
        match objective {
            QpObjective::Model { penalty } => {
                self.p_values.copy_from_slice(data.hess);
                self.q[..self.n].copy_from_slice(data.grad);
                self.q[self.n..].fill(penalty);
            }
            QpObjective::Feasibility { delta } => {
                self.p_values.fill(0.0);
                for &slot in &self.hess_diag_slots {
                    self.p_values[slot] = delta;
                }
                self.q[..self.n].fill(0.0);
                self.q[self.n..].fill(1.0);
            }
        }
    }

    fn clarabel_settings(&self, tol: f64, time_left: f64) -> DefaultSettings<f64> {
        let method = match self.settings.linear_solver {
            QpLinearSolver::Qdldl => "qdldl",
            QpLinearSolver::Faer => "faer",
        };
        DefaultSettings::<f64> {
            verbose: false,
            max_iter: self.settings.max_iter,
            time_limit: time_left.max(1e-3),
            tol_gap_abs: tol,
            tol_gap_rel: tol,
            tol_feas: tol,
            tol_infeas_abs: tol.min(1e-8),
            tol_infeas_rel: tol.min(1e-8),
            tol_ktratio: (tol * 1e2).min(1e-6),
            // Data updates need the full structure.
            presolve_enable: false,
            input_sparse_dropzeros: false,
            equilibrate_enable: self.settings.equilibrate,
            static_regularization_constant: self.settings.static_regularization,
            static_regularization_enable: self.settings.static_regularization > 0.0,
            direct_solve_method: method.to_string(),
            max_threads: 1,
            iterative_refinement_enable: tol < self.settings.refine_below_tol,
            ..DefaultSettings::default()
        }
    }

    /// Solves the assembled QP to tolerance `tol`.
    fn solve_assembled(&mut self, tol: f64, time_left: f64) -> Result<QpSolution, SqpError> {
        let build_start = Instant::now();
        let settings = self.clarabel_settings(tol, time_left);
        let mut setup_seconds = 0.0;
        match self.solver.as_mut() {
            Some(solver) => {
                let updated = solver
                    .update_settings(settings)
                    .map_err(|e| e.to_string())
                    .and_then(|_| {
                        solver.update_P(&self.p_values).map_err(|e| e.to_string())?;
                        solver.update_q(&self.q).map_err(|e| e.to_string())?;
                        solver.update_A(&self.a_values).map_err(|e| e.to_string())?;
                        solver.update_b(&self.b).map_err(|e| e.to_string())
                    });
                updated.map_err(SqpError::QpSetup)?;
            }
            None => {
                let p = csc(&self.p_pattern, &self.p_values);
                let a = csc(&self.a_pattern, &self.a_values);
                let setup = Instant::now();
                let solver = DefaultSolver::new(&p, &self.q, &a, &self.b, &self.cones, settings)
                    .map_err(|e| SqpError::QpSetup(e.to_string()))?;
                setup_seconds = setup.elapsed().as_secs_f64();
                self.solver = Some(solver);
            }
        }
        let build_seconds = build_start.elapsed().as_secs_f64() - setup_seconds;
        let solve_start = Instant::now();
        let Some(solver) = self.solver.as_mut() else {
            return Err(SqpError::QpSetup("no Clarabel solver".into()));
        };
        solver.solve();
        let solve_seconds = solve_start.elapsed().as_secs_f64() + setup_seconds;
        let sol = &solver.solution;
        let status = match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => QpStatus::Solved,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                QpStatus::Infeasible
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                QpStatus::Unbounded
            }
            _ => QpStatus::Failed,
        };
        let mut lambda = vec![0.0; self.m];
        let mut mu = vec![0.0; self.n];
        let mut active = ActiveSet {
            rows: vec![Active::No; self.m],
            vars: vec![Active::No; self.n],
        };
        for (r, row) in self.rows.iter().enumerate() {
            let (y, slack) = (sol.z[r], sol.s[r]);
            let is_active = r < self.n_zero || y > slack;
            match *row {
                QpRow::ConEqual(i) => {
                    lambda[i] = y;
                    active.rows[i] = Active::Equal;
                }
                QpRow::ConUpper(i) => {
                    lambda[i] += y;
                    if is_active {
                        active.rows[i] = Active::Upper;
                    }
                }
                QpRow::ConLower(i) => {
                    lambda[i] -= y;
                    if is_active {
                        active.rows[i] = Active::Lower;
                    }
                }
                QpRow::VarFixed(j) => {
                    mu[j] = y;
                    active.vars[j] = Active::Equal;
                }
                QpRow::VarUpper(j) => {
                    mu[j] += y;
                    if is_active {
                        active.vars[j] = Active::Upper;
                    }
                }
                QpRow::VarLower(j) => {
                    mu[j] -= y;
                    if is_active {
                        active.vars[j] = Active::Lower;
                    }
                }
                QpRow::Elastic => {}
            }
        }
        Ok(QpSolution {
            status,
            clarabel_status: sol.status,
            d: sol.x[..self.n].to_vec(),
            lambda,
            mu,
            active,
            iterations: sol.iterations,
            build_seconds,
            solve_seconds,
        })
    }
}

impl QpSubproblem for ClarabelQp {
    fn assemble(&mut self, s: &ProblemStructure, data: &QpData<'_>, objective: QpObjective) {
        self.assemble_data(s, data, objective)
    }
    fn solve(&mut self, tol: f64, time_left: f64) -> Result<QpSolution, SqpError> {
        self.solve_assembled(tol, time_left)
    }
}

fn csc(pattern: &CscPattern, values: &[f64]) -> CscMatrix<f64> {
    CscMatrix::new(
        pattern.nrows,
        pattern.ncols,
        pattern.colptr.clone(),
        pattern.rowval.clone(),
        values.to_vec(),
    )
}
