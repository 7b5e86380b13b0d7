//! Subcommands and the mapping of failures to exit codes.

mod bench;
mod compare;
pub(crate) mod console;
mod model;
mod plan;
mod progress;
mod simulate;
mod sweep;

use clap::{Parser, Subcommand};
use std::fmt;

/// Full-order symmetric gait planning with DIRCON.
#[derive(Parser, Debug)]
#[command(name = "dircon", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Plan a gait (default: the paper's symmetric gait) and write out/.
    Plan(plan::PlanArgs),
    /// Plan the symmetric gait and the original-DIRCON baseline and compare them.
    Compare(compare::CompareArgs),
    /// Print a model's links, joints, mass and frames, and evaluate its dynamics.
    Model(model::ModelArgs),
    /// Track a planned gait with PD drivers in the rapier3d physics engine.
    Simulate(simulate::SimulateArgs),
    /// Plan one gait from many seeds and tabulate convergence and solve times.
    Sweep(sweep::SweepArgs),
    /// The planner's speed benchmark: the walking guess planned again and again, then the seeds.
    Bench(bench::BenchArgs),
}

/// Why a command failed; each kind has its exit code.
#[derive(Debug)]
pub enum Failure {
    /// A bad file, configuration or argument (exit 2).
    BadInput(anyhow::Error),
    /// A bug (exit 1).
    Internal(anyhow::Error),
    /// The optimisation did not converge or the problem is infeasible
    /// (exit 3).
    NotConverged(anyhow::Error),
}

impl Failure {
    pub fn code(&self) -> u8 {
        match self {
            Failure::Internal(_) => 1,
            Failure::BadInput(_) => 2,
            Failure::NotConverged(_) => 3,
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::BadInput(e) | Failure::Internal(e) | Failure::NotConverged(e) => {
                write!(f, "{e:#}")
            }
        }
    }
}

pub fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Plan(args) => plan::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Model(args) => model::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Bench(args) => bench::run(args),
    }
}

/// Writes `value` as pretty JSON into `dir/name` (making `dir`); returns
/// the path and the text, for `--json` to print.
pub(crate) fn write_json(
    dir: &std::path::Path,
    name: &str,
    value: &serde_json::Value,
) -> Result<(std::path::PathBuf, String), Failure> {
    let path = dir.join(name);
    let text = format!("{value:#}");
    std::fs::create_dir_all(dir)
        .and_then(|()| std::fs::write(&path, format!("{text}\n")))
        .map_err(|e| Failure::BadInput(anyhow::anyhow!("cannot write {}: {e}", path.display())))?;
    Ok((path, text))
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    /// clap's own checks of the definitions (names, conflicts, defaults
    /// that parse); `tests/cli_help.rs` checks the help as printed.
    #[test]
    fn the_command_line_is_well_formed() {
        super::Cli::command().debug_assert();
    }
}
