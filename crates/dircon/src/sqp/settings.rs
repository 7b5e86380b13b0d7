//! Solver settings, with the defaults argued where they are not obvious.
//! Everything here is plain data (`Clone`, `Debug`, serde), so a caller can
//! keep settings in a configuration file.

use serde::{Deserialize, Serialize};

use super::error::SqpError;
pub use super::filter::FilterSettings;

/// How much the solver prints, to the writer given by
/// [`SqpSolver::set_log_writer`](super::SqpSolver::set_log_writer) (standard
/// output by default).  The iteration history is also returned as data in
/// [`SqpSolution::history`](super::SqpSolution::history) at every verbosity.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Verbosity {
    /// Nothing.
    #[default]
    Quiet,
    /// A summary when the solve ends.
    Summary,
    /// The iteration table, IPOPT-like, and the summary.
    Iterations,
    /// Also a line for every QP fallback, elastic switch and line-search retry.
    Detailed,
}

/// Where the Hessian of the quadratic model comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum HessianMode {
    /// The exact (caller's) Hessian when the problem gives a structure,
    /// otherwise dense damped BFGS.
    #[default]
    Auto,
    /// The caller's Hessian; an error if the problem gives none.
    Exact,
    /// Dense damped BFGS (Powell's damping keeps it positive definite), even
    /// if the problem has a Hessian.  Costs O(n^2) memory and QP non-zeros:
    /// for small problems only (see [`SqpSettings::max_dense_quasi_newton`]).
    QuasiNewton,
}

/// The sparse LDL^T factorisation Clarabel uses inside its interior-point QP
/// solves.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum QpLinearSolver {
    /// Clarabel's built-in QDLDL: the default, measured as fast or faster
    /// than faer on the banded collocation QPs of the `sqp_scaling` example
    /// (cart-pole, 200 to 1,600 knots: 0.9-1.3x faer's Clarabel time; the
    /// KKT factors are too thin for faer's supernodes to pay off).
    #[default]
    Qdldl,
    /// faer's sparse LDL^T inside Clarabel (feature `faer-sparse`).
    Faer,
}

/// Gradient-based scaling of the objective and of each constraint row, as
/// IPOPT does it: a function whose largest gradient entry at the initial
/// point exceeds `max_gradient` is scaled down so that it equals
/// `max_gradient`; functions are never scaled up.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScalingSettings {
    /// Off: every factor is 1.
    pub enabled: bool,
    /// Target for the largest gradient entry (IPOPT: 100).
    pub max_gradient: f64,
    /// Smallest factor ever applied (IPOPT: 1e-8).
    pub min_factor: f64,
}

impl Default for ScalingSettings {
    fn default() -> Self {
        Self {
            enabled: true,
            max_gradient: 100.0,
            min_factor: 1e-8,
        }
    }
}

/// The QP subproblems solved by Clarabel.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct QpSettings {
    /// Clarabel's linear solver.
    pub linear_solver: QpLinearSolver,
    /// QP tolerance when the NLP is close to converged.  The QP multipliers
    /// become the NLP multipliers, so this must sit well below `tol_dual`.
    pub tol_tight: f64,
    /// QP tolerance far from the solution: an inexact QP step is as good a
    /// descent direction there and takes fewer interior-point iterations.
    pub tol_loose: f64,
    /// The QP tolerance is `forcing * (current KKT error)`, clipped to
    /// `[tol_tight, tol_loose]` (an inexact-Newton forcing sequence).
    pub forcing: f64,
    /// Clarabel iteration limit per QP.
    pub max_iter: u32,
    /// Clarabel's Ruiz equilibration (computed once, on the first QP).
    pub equilibrate: bool,
    /// Clarabel's static KKT regularisation (its default: 1e-8).
    pub static_regularization: f64,
    /// Clarabel refines its KKT solves (iterative refinement) only in QPs
    /// solved to a tolerance below this. The looser QPs far from the
    /// solution do without: on the gait's seeds about a third of Clarabel's
    /// time, with the same SQP and Clarabel iteration counts (measured).
    pub refine_below_tol: f64,
    /// Solve every QP in elastic (S-l1QP) form, not only inconsistent ones.
    /// Larger QPs; for experiments.
    pub always_elastic: bool,
}

impl Default for QpSettings {
    fn default() -> Self {
        Self {
            linear_solver: QpLinearSolver::default(),
            tol_tight: 1e-9,
            tol_loose: 1e-6,
            forcing: 1e-3,
            max_iter: 200,
            equilibrate: true,
            static_regularization: 1e-8,
            refine_below_tol: 1e-6,
            always_elastic: false,
        }
    }
}

/// The equality-constrained QP shortcut: once the active set settles, the
/// QP is solved as one sparse KKT system by faer (with the previous QP's
/// active set, corrected a few times primal-dual active-set style) instead
/// of a full interior-point solve; it falls back to Clarabel when the guess
/// does not verify.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EqpSettings {
    /// Use the shortcut.
    pub enabled: bool,
    /// Active-set corrections tried before falling back to Clarabel. A
    /// correction that changes few coordinates costs a solve and a small
    /// dense update (`kkt/update.rs`), a Clarabel QP 10-25 factorisations
    /// of a larger matrix: on seeds 1-20 of the gait 24 corrections instead
    /// of 6 took 46 Clarabel QPs instead of 68 (767 interior-point
    /// iterations instead of 1059) for 99 more factorisations of the
    /// shortcut's matrix; 9, 12 and 16 were in between (measured).
    pub max_active_set_changes: usize,
    /// Rows whose change of active/inactive status is allowed per
    /// correction, beyond which the guess is abandoned (a large change means
    /// the active set has not settled, and Clarabel is the better tool).
    pub max_changes_per_correction: usize,
    /// Factor applied to the last iteration's Hessian shift for the first
    /// try (a shift that gives the right inertia is kept). The shift damps
    /// the steps far from a solution, so how fast it fades sets how soon
    /// they become Newton steps: on the default gait 19 iterations with a
    /// third (IPOPT's factor), 14 with a fifth, 11 with a tenth, and a
    /// twentieth is no faster; starting from zero every time, 87
    /// (measured; BENCHMARKS.md has the seeds).
    pub shift_decrease: f64,
}

impl Default for EqpSettings {
    fn default() -> Self {
        Self {
            enabled: true,
            max_active_set_changes: 24,
            max_changes_per_correction: usize::MAX,
            shift_decrease: 0.1,
        }
    }
}

/// Backtracking line search on the l1 merit function.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LineSearchSettings {
    /// Armijo fraction of the predicted merit reduction.
    pub armijo: f64,
    /// Smallest step length before the line search gives up.
    pub min_step: f64,
    /// Try a second-order correction when the full step is rejected
    /// (cures the Maratos effect).
    pub second_order_correction: bool,
}

impl Default for LineSearchSettings {
    fn default() -> Self {
        Self {
            armijo: 1e-4,
            min_step: 1e-10,
            second_order_correction: true,
        }
    }
}

/// How trial points are accepted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Globalization {
    /// Filter line search (see `filter.rs`).
    #[default]
    Filter,
    /// Line search on the l1 exact penalty function (see `merit.rs`).
    L1Merit,
}

/// The l1 penalty parameter: of the merit function (when that is the
/// globalisation) and, always, of the elastic slacks of an elastic QP.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PenaltySettings {
    /// Initial value (scaled problem).
    pub initial: f64,
    /// The QP step must predict a merit decrease of at least this fraction
    /// of `penalty * (infeasibility reduction)` (Byrd-Nocedal rule).
    pub rho: f64,
    /// Largest value.
    pub max: f64,
    /// Smallest value.
    pub min: f64,
    /// Let the penalty come down towards its floor (Powell's rule).
    pub allow_decrease: bool,
    /// A QP step that would need a penalty more than this many times the
    /// current one is replaced by the elastic step (the linearisation is
    /// consistent but nearly inconsistent, and the step absurdly long).
    pub elastic_trigger: f64,
    /// Steering: an elastic step must achieve at least this fraction of the
    /// best achievable linearised infeasibility reduction.
    pub steering_fraction: f64,
}

impl Default for PenaltySettings {
    fn default() -> Self {
        Self {
            initial: 1.0,
            rho: 0.1,
            max: 1e8,
            min: 1e-6,
            allow_decrease: true,
            elastic_trigger: 1e3,
            steering_fraction: 0.1,
        }
    }
}

/// The shift `delta * I` that makes the Hessian positive semidefinite for
/// Clarabel, or gives the EQP's KKT matrix the right inertia.  The update
/// rule is IPOPT's: try no shift, else start from a fraction of the last one
/// and grow it geometrically until the factorisation says yes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RegularizationSettings {
    /// First shift tried when the last iteration needed none.
    pub first: f64,
    /// Smallest non-zero shift.
    pub min: f64,
    /// Largest shift; past it the QP is declared failed.
    pub max: f64,
    /// Growth factor after the first failure when the last shift was zero.
    pub increase_first: f64,
    /// Growth factor otherwise.
    pub increase: f64,
    /// Factor applied to the last shift for the first try.
    pub decrease: f64,
}

impl Default for RegularizationSettings {
    fn default() -> Self {
        Self {
            first: 1e-4,
            min: 1e-20,
            max: 1e20,
            increase_first: 100.0,
            increase: 8.0,
            decrease: 1.0 / 3.0,
        }
    }
}

/// All settings of the SQP solver.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SqpSettings {
    /// Largest scaled constraint violation at convergence.
    pub tol_primal: f64,
    /// Largest scaled stationarity residual at convergence.
    pub tol_dual: f64,
    /// Largest scaled complementarity product at convergence.
    pub tol_complementarity: f64,
    /// Largest unscaled constraint violation at convergence (a safeguard for
    /// rows that scaling shrank; IPOPT's `constr_viol_tol` is 1e-4).
    pub tol_primal_unscaled: f64,
    /// Infeasible-stationarity tolerance: with the constraints violated by
    /// more than `tol_primal`, a point where no step can reduce the
    /// linearised violation by this much (relative) is declared locally
    /// infeasible.
    pub tol_infeasibility: f64,
    /// SQP iteration limit.
    pub max_iter: usize,
    /// Wall-clock limit for one solve, seconds.
    pub time_limit: f64,
    /// Printing.
    pub verbosity: Verbosity,
    /// Hessian source.
    pub hessian: HessianMode,
    /// Largest `n` for which dense BFGS is allowed.
    pub max_dense_quasi_newton: usize,
    /// Initial constraint multipliers, when none are given: least squares
    /// (faer) if true, zero otherwise.
    pub least_squares_multipliers: bool,
    /// Gauss-Newton steps, at most, that move a cold initial point (no
    /// warm start) towards the equality constraints before the first
    /// iteration (`core/projection.rs`); 0: none.  Off by default: it is
    /// for starts far from feasible, and a solver should not move a
    /// caller's point unasked.
    pub initial_projection_steps: usize,
    /// Least-squares initial multipliers larger than this are discarded
    /// (IPOPT's `constr_mult_init_max`).
    pub max_initial_multiplier: f64,
    /// Objective and constraint scaling.
    pub scaling: ScalingSettings,
    /// Clarabel QP subproblems.
    pub qp: QpSettings,
    /// Equality-QP shortcut.
    pub eqp: EqpSettings,
    /// Acceptance of trial points.
    pub globalization: Globalization,
    /// Filter constants.
    pub filter: FilterSettings,
    /// Line search.
    pub line_search: LineSearchSettings,
    /// Merit penalty.
    pub penalty: PenaltySettings,
    /// Hessian regularisation.
    pub regularization: RegularizationSettings,
}

impl Default for SqpSettings {
    fn default() -> Self {
        Self {
            tol_primal: 1e-6,
            tol_dual: 1e-6,
            tol_complementarity: 1e-6,
            tol_primal_unscaled: 1e-4,
            tol_infeasibility: 1e-6,
            max_iter: 300,
            time_limit: f64::INFINITY,
            verbosity: Verbosity::Quiet,
            hessian: HessianMode::Auto,
            max_dense_quasi_newton: 2000,
            least_squares_multipliers: true,
            initial_projection_steps: 0,
            max_initial_multiplier: 1e3,
            scaling: ScalingSettings::default(),
            qp: QpSettings::default(),
            eqp: EqpSettings::default(),
            globalization: Globalization::default(),
            filter: FilterSettings::default(),
            line_search: LineSearchSettings::default(),
            penalty: PenaltySettings::default(),
            regularization: RegularizationSettings::default(),
        }
    }
}

impl SqpSettings {
    /// Checks every numeric field; called by the solver before anything else.
    pub fn validate(&self) -> Result<(), SqpError> {
        let positive = [
            ("tol_primal", self.tol_primal),
            ("tol_dual", self.tol_dual),
            ("tol_complementarity", self.tol_complementarity),
            ("tol_primal_unscaled", self.tol_primal_unscaled),
            ("tol_infeasibility", self.tol_infeasibility),
            ("time_limit", self.time_limit),
            ("max_initial_multiplier", self.max_initial_multiplier),
            ("scaling.max_gradient", self.scaling.max_gradient),
            ("scaling.min_factor", self.scaling.min_factor),
            ("qp.tol_tight", self.qp.tol_tight),
            ("qp.tol_loose", self.qp.tol_loose),
            ("qp.forcing", self.qp.forcing),
            ("line_search.armijo", self.line_search.armijo),
            ("line_search.min_step", self.line_search.min_step),
            ("penalty.initial", self.penalty.initial),
            ("penalty.rho", self.penalty.rho),
            ("penalty.max", self.penalty.max),
            ("penalty.min", self.penalty.min),
            ("penalty.elastic_trigger", self.penalty.elastic_trigger),
            ("penalty.steering_fraction", self.penalty.steering_fraction),
            ("regularization.first", self.regularization.first),
            ("regularization.min", self.regularization.min),
            ("regularization.max", self.regularization.max),
            ("regularization.decrease", self.regularization.decrease),
            ("eqp.shift_decrease", self.eqp.shift_decrease),
        ];
        for (name, value) in positive {
            if value.is_nan() || value <= 0.0 {
                return Err(SqpError::InvalidSettings {
                    name,
                    reason: format!("must be positive, is {value}"),
                });
            }
        }
        let below_one = [
            ("line_search.armijo", self.line_search.armijo),
            ("line_search.min_step", self.line_search.min_step),
            ("penalty.rho", self.penalty.rho),
            ("penalty.steering_fraction", self.penalty.steering_fraction),
            ("regularization.decrease", self.regularization.decrease),
            ("eqp.shift_decrease", self.eqp.shift_decrease),
        ];
        for (name, value) in below_one {
            if value >= 1.0 {
                return Err(SqpError::InvalidSettings {
                    name,
                    reason: format!("must be below 1, is {value}"),
                });
            }
        }
        for (name, value) in [
            ("regularization.increase", self.regularization.increase),
            (
                "regularization.increase_first",
                self.regularization.increase_first,
            ),
        ] {
            if value.is_nan() || value <= 1.0 {
                return Err(SqpError::InvalidSettings {
                    name,
                    reason: format!("must exceed 1, is {value}"),
                });
            }
        }
        if self.qp.tol_tight > self.qp.tol_loose {
            return Err(SqpError::InvalidSettings {
                name: "qp.tol_tight",
                reason: format!("exceeds qp.tol_loose ({})", self.qp.tol_loose),
            });
        }
        if self.qp.max_iter == 0 {
            return Err(SqpError::InvalidSettings {
                name: "qp.max_iter",
                reason: "must be at least 1".into(),
            });
        }
        for (name, value) in [
            ("qp.static_regularization", self.qp.static_regularization),
            ("qp.refine_below_tol", self.qp.refine_below_tol),
        ] {
            if value.is_nan() || value < 0.0 {
                return Err(SqpError::InvalidSettings {
                    name,
                    reason: "must be non-negative".into(),
                });
            }
        }
        if self.regularization.min > self.regularization.first
            || self.regularization.first > self.regularization.max
        {
            return Err(SqpError::InvalidSettings {
                name: "regularization.first",
                reason: "must lie between regularization.min and regularization.max".into(),
            });
        }
        Ok(())
    }
}
