//! Static builds of the vcan test binaries and of the workspace binaries
//! they may spawn, for the VM, whose initramfs has no C library.
use crate::cmd;
use crate::workspace::{Package, VCAN_TARGET, Workspace, has_kind};
use anyhow::{Context, Result, bail, ensure};
use serde_json::Value;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The VM is x86-64. Naming the target explicitly makes `RUSTFLAGS` apply
/// only to what is built for it: build scripts and proc-macros, which run
/// on the host, stay dynamic.
pub const TARGET: &str = "x86_64-unknown-linux-gnu";

/// A vcan test executable and the package it tests.
#[derive(Debug)]
pub struct TestExe {
    pub package: Package,
    pub path: PathBuf,
}

#[derive(Debug, Default)]
pub struct StaticBuild {
    pub tests: Vec<TestExe>,
    /// Binaries that the tests may spawn, at the paths `env!("CARGO_BIN_EXE_…")`
    /// gives them.
    pub bins: Vec<PathBuf>,
}

/// Builds the binaries of `ws.bin_packages()` (with `ws.bin_features()`)
/// and the `vcan` test targets of `ws.vcan_packages`, linked statically.
pub fn build(cargo: &str, ws: &Workspace) -> Result<StaticBuild> {
    let mut out = StaticBuild::default();
    let bin_packages = ws.bin_packages();
    if !bin_packages.is_empty() {
        let mut bins = cargo_static(cargo, "build");
        bins.arg("--bins");
        for pkg in bin_packages {
            bins.args(["--package", &pkg.name]);
        }
        let features = ws.bin_features();
        if !features.is_empty() {
            bins.args(["--features", &features.join(",")]);
        }
        collect(&mut bins, ws, &mut out)?;
    }
    let mut tests = cargo_static(cargo, "test");
    tests.args(["--no-run", "--test", VCAN_TARGET]);
    for pkg in &ws.vcan_packages {
        tests.args(["--package", &pkg.name]);
    }
    collect(&mut tests, ws, &mut out)?;

    ensure!(
        !out.tests.is_empty(),
        "the static build gave no vcan test executable"
    );
    for exe in out.tests.iter().map(|t| &t.path).chain(&out.bins) {
        if has_interpreter(exe)? {
            bail!(
                "{} is dynamically linked (it names an ELF interpreter), \
                 but the VM has no C library",
                exe.display()
            );
        }
    }
    Ok(out)
}

/// `cargo SUBCOMMAND --release --target x86_64-unknown-linux-gnu` with
/// `-C target-feature=+crt-static` added to RUSTFLAGS and JSON messages.
///
/// Release, because QEMU's emulation runs the code some 50 times slower
/// than this host, and the physics behind `mit-sim --physics` must keep
/// up with the bus there: the dev profile's opt-level 1 and debug
/// assertions cost it a quarter more time per step (crates/sim README,
/// Speed), and its full debug info makes the initramfs several times
/// larger.  The build is for another target (and RUSTFLAGS) anyway, so it
/// shares nothing with the host pass's dev build.
fn cargo_static(cargo: &str, subcommand: &str) -> Command {
    let mut flags = std::env::var("RUSTFLAGS").unwrap_or_default();
    flags.push_str(" -C target-feature=+crt-static");
    let mut cargo = Command::new(cargo);
    cargo
        .args([subcommand, "--release", "--target", TARGET])
        .arg("--message-format=json-render-diagnostics")
        .env("RUSTFLAGS", flags.trim());
    cargo
}

/// Runs a cargo build and records the executables its messages name.
fn collect(cargo: &mut Command, ws: &Workspace, out: &mut StaticBuild) -> Result<()> {
    eprintln!("xtask: static build: {}", cmd::display(cargo));
    let mut child = cargo
        .stdout(Stdio::piped())
        .spawn()
        .with_context(|| format!("cannot start `{}`", cmd::display(cargo)))?;
    let stdout = child.stdout.take().context("no stdout")?;
    for line in BufReader::new(stdout).lines() {
        let Ok(msg) = serde_json::from_str::<Value>(&line?) else {
            continue;
        };
        if msg["reason"] != "compiler-artifact" {
            continue;
        }
        let Some(exe) = msg["executable"].as_str().map(PathBuf::from) else {
            continue;
        };
        let is_test = msg["profile"]["test"] == true;
        let target = &msg["target"];
        if is_test && target["name"] == VCAN_TARGET && has_kind(target, "test") {
            let id = msg["package_id"].as_str().unwrap_or_default();
            if let Some(pkg) = ws.vcan_packages.iter().find(|p| p.id == id) {
                out.tests.push(TestExe {
                    package: pkg.clone(),
                    path: exe,
                });
            }
        } else if !is_test && has_kind(target, "bin") && !out.bins.contains(&exe) {
            out.bins.push(exe);
        }
    }
    let status = child.wait()?;
    if !status.success() {
        bail!("`{}` failed ({status})", cmd::display(cargo));
    }
    Ok(())
}

/// Whether the ELF executable at `path` has a PT_INTERP program header,
/// i.e. needs the dynamic loader.
fn has_interpreter(path: &Path) -> Result<bool> {
    let elf = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    elf_has_interpreter(&elf).with_context(|| format!("{} is not an x86-64 ELF", path.display()))
}

fn elf_has_interpreter(elf: &[u8]) -> Option<bool> {
    const PT_INTERP: u32 = 3;
    // 64-bit little-endian ELF only: the VM is x86-64.
    if elf.get(..6)? != b"\x7fELF\x02\x01" {
        return None;
    }
    let u16_at = |at: usize| Some(u16::from_le_bytes(elf.get(at..at + 2)?.try_into().ok()?));
    let phoff = u64::from_le_bytes(elf.get(32..40)?.try_into().ok()?) as usize;
    let (entry_size, count) = (u16_at(54)? as usize, u16_at(56)? as usize);
    for i in 0..count {
        let at = phoff + i * entry_size;
        let p_type = u32::from_le_bytes(elf.get(at..at + 4)?.try_into().ok()?);
        if p_type == PT_INTERP {
            return Some(true);
        }
    }
    Some(false)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A minimal ELF64 header followed by program headers of these types.
    fn elf(p_types: &[u32]) -> Vec<u8> {
        let mut elf = vec![0u8; 64];
        elf[..6].copy_from_slice(b"\x7fELF\x02\x01");
        elf[32..40].copy_from_slice(&64u64.to_le_bytes());
        elf[54..56].copy_from_slice(&56u16.to_le_bytes());
        elf[56..58].copy_from_slice(&(p_types.len() as u16).to_le_bytes());
        for p_type in p_types {
            let mut header = [0u8; 56];
            header[..4].copy_from_slice(&p_type.to_le_bytes());
            elf.extend(header);
        }
        elf
    }

    #[test]
    fn tells_a_dynamic_executable_from_a_static_one() {
        const PT_LOAD: u32 = 1;
        assert_eq!(elf_has_interpreter(&elf(&[6, 3, PT_LOAD])), Some(true));
        assert_eq!(elf_has_interpreter(&elf(&[6, PT_LOAD])), Some(false));
        assert_eq!(elf_has_interpreter(&elf(&[3])[..66]), None, "truncated");
        assert_eq!(elf_has_interpreter(b"#!/bin/sh\n"), None);
    }
}
