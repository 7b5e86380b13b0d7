//! A sparse SQP solver over Clarabel QP subproblems.  It knows nothing of
//! robots: a problem is an [`Nlp`] (callbacks plus sparsity patterns).
//!
//! ```ignore
//! let mut solver = SqpSolver::new(&problem, SqpSettings::default())?; // symbolic work, once
//! let sol = solver.solve(&mut problem, &z0, None)?;                    // any number of times
//! if !sol.status.is_converged() {
//!     if let Some(report) = &sol.infeasibility { eprintln!("{report}"); }
//! }
//! ```
//!
//! Algorithm (one iteration): KKT test on the scaled problem; a step from
//! the equality-QP shortcut on the last active set (faer LDL^T with
//! inertia correction, verified as the QP's solution) or from Clarabel on
//! the convexified QP (`H + sigma J_E'J_E + delta I`), or from the elastic
//! QP when the linearisation is inconsistent; a filter line search (or the
//! l1 merit function) with second-order correction; a restoration phase and
//! local-infeasibility detection when the violation stops decreasing.
//! Before the first, when asked, a cold start is moved a few Gauss-Newton
//! steps towards the equality rows.
//! Layout: `core/` holds the loop against the traits of `core/traits.rs`;
//! each concrete piece has its own file.

// Index loops over several parallel arrays (CSC pointers, values, maps)
// read better than zipped iterators in the numerical kernels.
#![allow(clippy::needless_range_loop)]
pub(crate) mod convexify;
pub mod core;
pub(crate) mod eqp;
pub mod error;
pub(crate) mod evaluator;
pub(crate) mod factor;
pub(crate) mod filter;
pub(crate) mod hessian;
pub mod info;
pub(crate) mod info_print;
pub(crate) mod kkt;
pub(crate) mod merit;
pub(crate) mod pattern;
pub mod problem;
pub(crate) mod qp;
pub mod scaling;
pub mod settings;
pub mod solution;
pub(crate) mod structure;

pub use self::core::solver::{QpStatistics, SqpSolver, WarmStart};
pub use error::{Callback, SqpError};
pub use info::{Counters, IterationRecord, MeritDecision, StepSource, Timings};
pub use problem::Nlp;
pub use scaling::ScalingFactors;
pub use settings::*;
pub use solution::{InfeasibilityReport, SqpSolution, SqpStatus, ViolatedConstraint};
