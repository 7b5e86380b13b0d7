//! Subcommands and the mapping of failures to exit codes.

mod model;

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
    /// Print a model's links, joints, mass and frames, and evaluate its dynamics.
    Model(model::ModelArgs),
}

/// Why a command failed; each kind has its exit code.
#[derive(Debug)]
pub enum Failure {
    /// A bad file, configuration or argument (exit 2).
    BadInput(anyhow::Error),
    /// A bug (exit 1).
    Internal(anyhow::Error),
}

impl Failure {
    pub fn code(&self) -> u8 {
        match self {
            Failure::Internal(_) => 1,
            Failure::BadInput(_) => 2,
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::BadInput(e) | Failure::Internal(e) => write!(f, "{e:#}"),
        }
    }
}

pub fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Model(args) => model::run(args),
    }
}
