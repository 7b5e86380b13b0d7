//! Planning one gait end to end: the declaration of `gait`, the walking
//! guess (or a seeded perturbation of it), the SQP solve, and what the
//! outputs need (the solution as a trajectory, the summary, the check of
//! every constraint family on the solution).

pub mod metrics;
pub mod output;
pub mod summary;
pub mod verify;
pub mod visuals;

use crate::gait::{GaitConfig, GaitKind, GaitProblem, planar_model};
use crate::sqp::{SqpError, SqpSettings, Verbosity};
use crate::transcription::{Dircon, DirconNlp, DirconSolve, Trajectory, solve};
use dynamics::Model;
use std::time::Instant;
pub use summary::Summary;
use thiserror::Error;

/// The reference biped, built into the binary so that `dircon plan` runs
/// from anywhere.
pub const DEFAULT_URDF: &str = include_str!("../../../../models/biped.urdf");

/// Relative size of the seeded perturbation of the walking guess (see
/// [`Dircon::perturb`]): a tenth of each bounded variable's range.
pub const SEED_SCALE: f64 = 0.1;

/// What to plan.
#[derive(Clone, Debug)]
pub struct PlanOptions {
    pub kind: GaitKind,
    pub config: GaitConfig,
    /// Start from the walking guess perturbed with this seed.
    pub seed: Option<u64>,
    pub verbosity: Verbosity,
    /// Wall-clock limit of the solve, all its stages together, s.
    pub time_limit: f64,
    /// SQP iteration limit of the solve, all its stages together.
    pub max_iter: usize,
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self {
            kind: GaitKind::Symmetric,
            config: GaitConfig::default(),
            seed: None,
            verbosity: Verbosity::Quiet,
            time_limit: 600.0,
            max_iter: 400,
        }
    }
}

/// Why a plan could not be attempted (a plan that does not converge is not
/// an error: its summary says so).
#[derive(Debug, Error)]
pub enum PlanError {
    #[error("the robot model: {0}")]
    Model(#[from] dynamics::DynamicsError),
    #[error("the gait configuration: {0}")]
    Config(String),
    #[error("the DIRCON transcription: {0}")]
    Transcription(#[from] crate::transcription::TranscriptionError),
    #[error("the solver: {0}")]
    Solver(#[from] SqpError),
}

/// A planned gait and everything the outputs are made from.
pub struct PlannedGait {
    pub model: Model,
    pub gait: GaitProblem,
    pub nlp: DirconNlp,
    pub result: DirconSolve,
    pub trajectory: Trajectory,
    pub summary: Summary,
}

impl PlannedGait {
    pub fn problem(&self) -> &Dircon {
        &self.nlp.problem
    }

    pub fn z(&self) -> &[f64] {
        &self.result.solution.z
    }
}

/// Projection steps of a cold start (`SqpSettings::initial_projection_steps`).
const PROJECTION_STEPS: usize = 5;

/// Plans the gait of `options` for the biped of `urdf`.
pub fn plan(urdf: &str, options: &PlanOptions) -> Result<PlannedGait, PlanError> {
    let model = planar_model(urdf)?;
    let gait = GaitProblem::new(&model, options.kind, options.config.clone())
        .map_err(PlanError::Config)?;
    let problem = Dircon::new(&model, gait.spec.clone())?;
    let mut z0 = gait
        .walking_guess(&model, &problem)
        .map_err(PlanError::Config)?;
    if let Some(seed) = options.seed {
        problem.perturb(&mut z0, seed, SEED_SCALE);
    }
    let mut nlp = DirconNlp::new(problem);
    // The seeded guesses start far from the collocation and contact rows
    // (a scaled violation of 2.7e3-3.1e3 summed over the equality rows,
    // against 176 for the walking guess): up to five projection steps
    // towards them took seeds 1-20 from 292 iterations to 230 and the
    // slowest from 26 to 15, and the 1 N m configuration to its verdict in
    // 24 iterations instead of 74; three did as well on seeds 1-20, ten
    // no better. No step lowers the walking guess's violation, which is
    // kept (2026-12-22, BENCHMARKS.md).
    // No least-squares initial multipliers: at the walking guess both feet's
    // heel and toe rows are nearly dependent, and the estimate is always
    // far over the solver's cap (1.1e4 on the default gait, 1.0e4 on the
    // baseline, 2.9e4 on seed 1; every one of seeds 1-20 over it), so it
    // was discarded for zeros after a factorisation and a solve of the
    // KKT system (13-14 ms of each solve, measured 2026-12-19).
    let settings = SqpSettings {
        verbosity: options.verbosity,
        max_iter: options.max_iter,
        time_limit: options.time_limit,
        least_squares_multipliers: false,
        initial_projection_steps: PROJECTION_STEPS,
        ..SqpSettings::default()
    };
    let started = Instant::now();
    let result = solve(&mut nlp, &z0, settings, false)?;
    let seconds = started.elapsed().as_secs_f64();
    let trajectory = Trajectory::from_solution(&nlp.problem, &result.solution.z);
    let summary = Summary::new(&model, &gait, &mut nlp, &result, &trajectory, seconds);
    Ok(PlannedGait {
        model,
        gait,
        nlp,
        result,
        trajectory,
        summary,
    })
}
