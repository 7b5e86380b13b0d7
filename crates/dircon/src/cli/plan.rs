//! `dircon plan`: one gait, its files and its summary.

use super::Failure;
use super::console::{self, outln};
use anyhow::anyhow;
use clap::Args;
use dircon::gait::{GaitConfig, GaitKind};
use dircon::plan::{PlanError, PlanOptions, PlannedGait, output, plan, visuals};
use dircon::sqp::Verbosity;
use std::path::{Path, PathBuf};

/// The problem every planning command solves: the gait's and the robot's
/// files and the solver's limits.
#[derive(Args, Debug, Clone)]
pub struct Problem {
    /// The gait's TOML configuration [default: the built-in parameters of
    /// the paper's section 5.2].
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// The robot's URDF [default: the built-in models/biped.urdf].
    #[arg(long)]
    pub urdf: Option<PathBuf>,
    /// SQP iteration limit of each gait's solve (its stages together).
    #[arg(long, default_value_t = 400)]
    pub max_iter: usize,
    /// Wall-clock limit of each gait's solve (its stages together), s.
    #[arg(long, default_value_t = 600.0)]
    pub time_limit: f64,
}

/// What `plan` and `compare` read: the problem, where to start and how
/// much to print.
#[derive(Args, Debug, Clone)]
pub struct PlanInputs {
    #[command(flatten)]
    pub problem: Problem,
    /// Start from the walking guess perturbed by this seed [default: none,
    /// the walking guess itself].
    #[arg(long)]
    pub seed: Option<u64>,
    /// Hide the solver's iteration table.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Args, Debug)]
pub struct PlanArgs {
    #[command(flatten)]
    pub inputs: PlanInputs,
    /// Plan the original-DIRCON gait (no foothold, duration or state-exchange
    /// constraint, no slack term).
    #[arg(long)]
    pub baseline: bool,
    /// Where the files go.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Print the summary as JSON on stdout (implies --quiet).
    #[arg(long)]
    pub json: bool,
}

fn read(path: &Path, what: &str) -> Result<String, Failure> {
    std::fs::read_to_string(path)
        .map_err(|e| Failure::BadInput(anyhow!("cannot read {what} {}: {e}", path.display())))
}

impl Problem {
    /// Reads the files and checks the limits: the URDF's text and the
    /// options of one solve, which a caller may vary (the seed).
    pub fn load(
        &self,
        kind: GaitKind,
        seed: Option<u64>,
        verbosity: Verbosity,
    ) -> Result<(String, PlanOptions), Failure> {
        let config = match &self.config {
            Some(path) => GaitConfig::from_toml(&read(path, "configuration")?)
                .map_err(|e| Failure::BadInput(anyhow!("{}: {e}", path.display())))?,
            None => GaitConfig::default(),
        };
        let urdf = match &self.urdf {
            Some(path) => read(path, "URDF")?,
            None => dircon::plan::DEFAULT_URDF.to_string(),
        };
        if self.time_limit.is_nan() || self.time_limit <= 0.0 || self.max_iter == 0 {
            return Err(Failure::BadInput(anyhow!(
                "--time-limit and --max-iter must be positive"
            )));
        }
        let options = PlanOptions {
            kind,
            config,
            seed,
            verbosity,
            time_limit: self.time_limit,
            max_iter: self.max_iter,
        };
        Ok((urdf, options))
    }
}

/// Plans; a plan that cannot be attempted is bad input, a solver failure
/// a bug (one that does not converge is neither: its summary says so).
pub fn solve(urdf: &str, options: &PlanOptions) -> Result<PlannedGait, Failure> {
    plan(urdf, options).map_err(|e| match e {
        PlanError::Solver(_) => Failure::Internal(e.into()),
        _ => Failure::BadInput(e.into()),
    })
}

impl PlanInputs {
    /// Reads the files and plans `kind`, with the iteration table unless
    /// `--quiet` or `json`.
    pub fn plan(&self, kind: GaitKind, json: bool) -> Result<PlannedGait, Failure> {
        let verbosity = if self.quiet || json {
            Verbosity::Quiet
        } else {
            Verbosity::Iterations
        };
        let (urdf, options) = self.problem.load(kind, self.seed, verbosity)?;
        solve(&urdf, &options)
    }
}

/// Writes the plan's files into `dir`: the data, then the figures, the
/// animation and the MCAP log.
pub fn write(planned: &PlannedGait, dir: &Path) -> Result<Vec<PathBuf>, Failure> {
    let mut files = output::write_all(planned, dir)
        .map_err(|e| Failure::BadInput(anyhow!("cannot write into {}: {e}", dir.display())))?;
    files.extend(visuals::write_visuals(planned, dir).map_err(Failure::Internal)?);
    Ok(files)
}

/// Exit 3 when the plan did not converge, naming the violated families.
pub fn check_converged(planned: &PlannedGait) -> Result<(), Failure> {
    let s = &planned.summary;
    if s.converged {
        return Ok(());
    }
    let families: Vec<String> = s
        .violated_families
        .iter()
        .take(8)
        .map(|(f, v)| format!("{f} ({v:.2e})"))
        .collect();
    Err(Failure::NotConverged(anyhow!(
        "the {} gait did not converge: status {}{}",
        s.gait,
        s.status,
        if families.is_empty() {
            String::new()
        } else {
            format!("; violated constraint families: {}", families.join(", "))
        }
    )))
}

pub fn run(args: PlanArgs) -> Result<(), Failure> {
    let kind = if args.baseline {
        GaitKind::Baseline
    } else {
        GaitKind::Symmetric
    };
    let planned = args.inputs.plan(kind, args.json)?;
    let files = write(&planned, &args.out)?;
    if args.json {
        let text = serde_json::to_string_pretty(&planned.summary)
            .map_err(|e| Failure::Internal(e.into()))?;
        outln!("{text}")?;
    } else {
        console::print(&planned.summary)?;
        outln!("  wrote {} files into {}", files.len(), args.out.display())?;
    }
    check_converged(&planned)
}
