//! The nonlinear program, as the caller describes it: callbacks and sparsity
//! patterns.
//!
//! ```text
//!     minimise    f(z)
//!     subject to  l_c <= c(z) <= u_c      (row i is an equality where l_c[i] == u_c[i])
//!                 l_z <=  z   <= u_z
//! ```
//!
//! Infinite bounds (`f64::INFINITY`, `f64::NEG_INFINITY`) mean "no bound"; the
//! solver builds no QP row for them.
//!
//! The sparsity patterns of the constraint Jacobian and of the Hessian of the
//! Lagrangian are read **once**, when the solver is built
//! ([`SqpSolver::new`](super::SqpSolver::new)); every symbolic structure (the
//! CSC matrices of the QP, the KKT systems factored by faer) is derived from
//! them then and reused at every iteration and by every later solve.

/// The callbacks of a nonlinear program.
///
/// Evaluation callbacks take `&mut self` so that an implementation can cache
/// work shared between them (for instance a dynamics evaluation used by both
/// `constraints` and `jacobian_values` at the same `z`).  They cannot fail:
/// an implementation that cannot evaluate a point writes a NaN, and the solver
/// stops with [`SqpError::NonFinite`](super::SqpError::NonFinite) naming the
/// callback and the entry.
///
/// Multiplier sign convention (the solver's, IPOPT's): the Lagrangian is
/// `L = sigma f(z) + lambda' c(z)`, and at a solution
/// `grad f + J' lambda + mu = 0`, where `lambda[i] > 0` means row `i` is held
/// at its upper bound, `lambda[i] < 0` at its lower bound, and likewise for
/// the bound multipliers `mu` of the variables.
pub trait Nlp {
    /// Number of variables `n` (at least one).
    fn num_variables(&self) -> usize;

    /// Number of constraint rows `m` (may be zero).
    fn num_constraints(&self) -> usize;

    /// Writes the bounds on the variables (`lower.len() == upper.len() == n`).
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]);

    /// Writes the bounds on the constraint rows (`lower.len() == upper.len() == m`).
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]);

    /// The (row, column) positions of the Jacobian's structural non-zeros.
    ///
    /// `jacobian_values` writes one value per entry, in this order.  A
    /// position listed twice is allowed; its values are added.
    fn jacobian_structure(&self) -> Vec<(usize, usize)>;

    /// The (row, column) positions of the Hessian of the Lagrangian, or `None`
    /// when the caller cannot give one (the solver then uses a quasi-Newton
    /// approximation, see [`HessianMode`](super::HessianMode)).
    ///
    /// The Hessian is symmetric: list each off-diagonal pair once, in either
    /// triangle; an entry and its mirror listed both are added.
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        None
    }

    /// The objective `f(z)`.
    fn objective(&mut self, z: &[f64]) -> f64;

    /// The gradient of the objective, dense (`grad.len() == n`).
    fn gradient(&mut self, z: &[f64], grad: &mut [f64]);

    /// The constraint values `c(z)` (`c.len() == m`).
    fn constraints(&mut self, z: &[f64], c: &mut [f64]);

    /// The Jacobian values, one per entry of `jacobian_structure`.
    fn jacobian_values(&mut self, z: &[f64], values: &mut [f64]);

    /// The values of `obj_factor * hess f(z) + sum_i lambda[i] * hess c_i(z)`,
    /// one per entry of `hessian_structure` (exact, or a structured
    /// approximation of the caller's choice).  Only called when
    /// `hessian_structure` returned `Some`.
    fn hessian_values(&mut self, z: &[f64], obj_factor: f64, lambda: &[f64], values: &mut [f64]) {
        let _ = (z, obj_factor, lambda);
        values.fill(0.0);
    }

    /// A stand-in for the Hessian of the Lagrangian at the same arguments,
    /// on the same structure, nearer to convex (for instance each term's
    /// curvature projected onto the positive semidefinite cone), for the
    /// interior-point QPs; `false` (the default) when the caller has none.
    /// Either way the solver convexifies what the QPs get (a shift where
    /// it is still indefinite).
    ///
    /// Why two: the equality-QP shortcut needs only the right inertia on
    /// the active constraints' null space (a shift restores it) and takes
    /// fast steps with the exact Hessian, while a QP solved with a far
    /// from convex Hessian needs a shift so large that its steps vanish.
    /// The solver calls this only after `hessian_values` at the same
    /// point and multipliers, and only when it falls back to a QP, so a
    /// caller can keep what `hessian_values` found and convexify that.
    fn convex_hessian_values(
        &mut self,
        z: &[f64],
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> bool {
        let _ = (z, obj_factor, lambda, values);
        false
    }

    /// The stand-in for the QPs of a step in elastic mode, taken once the
    /// linearisations were inconsistent twice in a row: the constraints
    /// cannot all be met near here, and the step is mostly about their
    /// violation, whose curvature is the constraints'. A caller whose
    /// [`Nlp::convex_hessian_values`] leaves that curvature out far from
    /// feasibility gives it back here; the default is that stand-in.
    fn elastic_hessian_values(
        &mut self,
        z: &[f64],
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> bool {
        self.convex_hessian_values(z, obj_factor, lambda, values)
    }

    /// A human-readable name of constraint row `i`, used in reports
    /// (for instance `collocation[mode 1][knot 3]`).  Called only when a
    /// report is written, never in the iteration loop.
    fn constraint_name(&self, i: usize) -> Option<String> {
        let _ = i;
        None
    }

    /// A human-readable name of variable `j`, used in reports.
    fn variable_name(&self, j: usize) -> Option<String> {
        let _ = j;
        None
    }
}

/// Which side of its bounds a row or a variable is constrained on: this
/// decides which QP rows it produces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BoundKind {
    /// Both bounds infinite: no QP row at all.
    Free,
    /// `l == u`: one row in the zero cone.
    Equal,
    /// Only `l` finite.
    Lower,
    /// Only `u` finite.
    Upper,
    /// Both finite, `l < u`: two rows in the nonnegative cone.
    Range,
}

impl BoundKind {
    pub(crate) fn of(lower: f64, upper: f64) -> Self {
        match (lower.is_finite(), upper.is_finite()) {
            (false, false) => BoundKind::Free,
            (true, false) => BoundKind::Lower,
            (false, true) => BoundKind::Upper,
            (true, true) if lower == upper => BoundKind::Equal,
            (true, true) => BoundKind::Range,
        }
    }
    pub(crate) fn has_lower(self) -> bool {
        matches!(self, BoundKind::Lower | BoundKind::Range)
    }
    pub(crate) fn has_upper(self) -> bool {
        matches!(self, BoundKind::Upper | BoundKind::Range)
    }
}
