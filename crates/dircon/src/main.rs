//! The `dircon` command line: plan gaits, compare planners, simulate, and
//! look at models. Exit codes follow ../CONVENTIONS.md (see README).

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            cli::console::print_err(format_args!("dircon: error: {e:#}\n"));
            if let cli::Failure::Internal(_) = e {
                cli::console::print_err(
                    "This is a bug; please report it with the command line and input files.\n",
                );
            }
            ExitCode::from(e.code())
        }
    }
}
