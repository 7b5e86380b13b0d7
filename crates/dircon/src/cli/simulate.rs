//! `dircon simulate`: being written (issue 10).

use super::Failure;

#[derive(clap::Args, Debug)]
pub struct SimulateArgs {}

pub fn run(_args: SimulateArgs) -> Result<(), Failure> {
    Err(Failure::Internal(anyhow::anyhow!(
        "`dircon simulate` is not written yet"
    )))
}
