//! Errors: bad input found at the door, and non-finite values met while
//! solving.  A run that merely fails to converge is not an error: it ends
//! with a [`SqpStatus`](super::SqpStatus) in the solution.

use std::fmt;

/// The callback that produced a value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Callback {
    /// [`Nlp::objective`](super::Nlp::objective)
    Objective,
    /// [`Nlp::gradient`](super::Nlp::gradient)
    Gradient,
    /// [`Nlp::constraints`](super::Nlp::constraints)
    Constraints,
    /// [`Nlp::jacobian_values`](super::Nlp::jacobian_values)
    Jacobian,
    /// [`Nlp::hessian_values`](super::Nlp::hessian_values)
    Hessian,
}

impl fmt::Display for Callback {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = match self {
            Callback::Objective => "objective",
            Callback::Gradient => "gradient",
            Callback::Constraints => "constraints",
            Callback::Jacobian => "jacobian_values",
            Callback::Hessian => "hessian_values",
        };
        f.write_str(name)
    }
}

/// Why a solve could not start or could not go on.
#[derive(Debug, thiserror::Error)]
pub enum SqpError {
    /// A vector or a pattern has the wrong length.
    #[error("{what}: expected length {expected}, got {got}")]
    DimensionMismatch {
        /// What was measured.
        what: String,
        /// The length the solver expected.
        expected: usize,
        /// The length it got.
        got: usize,
    },

    /// The problem has no variables.
    #[error("the problem has no variables")]
    NoVariables,

    /// A bound is NaN, or lower > upper, or an infinite bound points the wrong way.
    #[error("invalid bounds on {what} {index}{name}: lower = {lower}, upper = {upper}")]
    InvalidBounds {
        /// `"variable"` or `"constraint"`.
        what: &'static str,
        /// Its index.
        index: usize,
        /// `" (name)"` when the problem names it, else empty.
        name: String,
        /// The lower bound given.
        lower: f64,
        /// The upper bound given.
        upper: f64,
    },

    /// A sparsity-pattern entry lies outside the matrix.
    #[error("{pattern} entry {entry} is ({row}, {col}), outside the {nrows} x {ncols} matrix")]
    PatternOutOfRange {
        /// `"Jacobian"` or `"Hessian"`.
        pattern: &'static str,
        /// Position of the entry in the pattern.
        entry: usize,
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
        /// Rows of the matrix.
        nrows: usize,
        /// Columns of the matrix.
        ncols: usize,
    },

    /// The initial point or a warm-start multiplier is NaN or infinite.
    #[error("{what}[{index}] is {value}: initial values must be finite")]
    NonFiniteInput {
        /// `"z0"`, `"constraint multipliers"` or `"bound multipliers"`.
        what: &'static str,
        /// The entry.
        index: usize,
        /// The value found.
        value: f64,
    },

    /// A callback returned NaN or an infinity.
    #[error(
        "callback `{callback}` returned {value} at entry {index}{location} \
         (SQP iteration {iteration})"
    )]
    NonFinite {
        /// Which callback.
        callback: Callback,
        /// The entry of its output (0 for the objective).
        index: usize,
        /// Row/column (and names) of that entry, when it has some, e.g.
        /// ``" = (row 3 `defect[2]`, column 7)"``.
        location: String,
        /// The value returned.
        value: f64,
        /// The SQP iteration it happened in.
        iteration: usize,
    },

    /// The problem was built with one structure and solved with another.
    #[error("the problem's structure changed since the solver was built: {0}")]
    StructureChanged(String),

    /// A setting is out of range.
    #[error("invalid setting `{name}`: {reason}")]
    InvalidSettings {
        /// The field.
        name: &'static str,
        /// What is wrong with it.
        reason: String,
    },

    /// Clarabel refused to set up a QP (should not happen for valid input).
    #[error("QP solver setup failed: {0}")]
    QpSetup(String),
}
