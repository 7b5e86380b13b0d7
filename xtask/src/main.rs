//! `cargo xtask test`: the one command that runs every test.
use anyhow::{Result, bail};
use std::process::Command;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("test") => run_tests(),
        _ => bail!("usage: cargo xtask test"),
    }
}

fn run_tests() -> Result<()> {
    let status = Command::new(env!("CARGO")).args(["test", "--workspace"]).status()?;
    if !status.success() {
        bail!("cargo test --workspace failed");
    }
    Ok(())
}
