//! The host pass: every test of the workspace, as a developer runs them.
use crate::cmd;
use anyhow::Result;
use std::process::Command;

/// Runs `cargo test --workspace --no-fail-fast` without REQUIRE_VCAN.
///
/// The vcan targets are not excluded: where no interface exists (CI) they
/// say so and skip, where one does (a workstation with vcan0) they run
/// here too, just as under a plain `cargo test`. Either way the vcan pass
/// that follows runs them again with REQUIRE_VCAN=1, one test at a time,
/// where a missing interface is a failure. Excluding one target by name
/// would mean listing every other target by hand (cargo has no
/// `--exclude-test`), so a few seconds of repetition is the better price.
pub fn run(cargo: &str) -> Result<()> {
    eprintln!("xtask: host pass: cargo test --workspace");
    cmd::run(
        Command::new(cargo)
            .args(["test", "--workspace", "--no-fail-fast"])
            .env_remove("REQUIRE_VCAN"),
    )
}
