//! `cargo xtask test`: the one command that runs every test of the
//! workspace, the SocketCAN (vcan) tests included.
//!
//! 1. The host pass: `cargo test --workspace` (see `host`).
//! 2. The vcan pass: the `vcan` test targets (`tests/vcan.rs` of any
//!    package) with REQUIRE_VCAN=1, one test at a time, on this host's
//!    interface if it has or can create one (`direct`), else in a
//!    throwaway QEMU VM whose kernel has vcan (`vm`).
mod assets;
mod cmd;
mod cpio;
mod direct;
mod host;
mod image;
mod qemu;
mod static_build;
mod vm;
mod workspace;

use anyhow::{Result, bail};
use std::process::ExitCode;
use std::time::Instant;
use workspace::Workspace;

const USAGE: &str = "\
usage: cargo xtask test [--iface IFACE] [--vm | --direct] [--vcan-only]
                        [--package NAME]... [-- TEST-ARGS...]

Runs the workspace tests on the host, then the vcan tests with REQUIRE_VCAN=1
on this host's interface if it has one or may create it, else in a QEMU VM.

  --iface IFACE  the CAN interface for the vcan tests (default: $VCAN_IFACE,
                 else vcan0); implies --direct: use `--iface can0` on real
                 hardware
  --vm           run the vcan tests in the VM even if this host has vcan
  --direct       run them on this host (creating a vcan interface if it
                 may); fail if there is none
  --vcan-only    skip the host pass
  -p, --package NAME
                 run only this package's vcan tests (repeatable)
  TEST-ARGS      passed to each vcan test binary (e.g. a test name filter)

VM settings (environment): ACCEL=tcg|kvm (tcg), VCAN_VM_MEMORY (MiB),
VCAN_VM_CPUS (2), VCAN_VM_BOOT_TIMEOUT (60 s), VCAN_VM_TEST_TIMEOUT (600 s).
The VM's kernel, modules and busybox are cached in <target dir>/vcan-vm/.";

#[derive(Debug, PartialEq)]
enum Mode {
    /// Direct if the interface exists or can be created, else the VM.
    Auto,
    Direct,
    Vm,
}

#[derive(Debug, PartialEq)]
struct Options {
    iface: String,
    mode: Mode,
    host_pass: bool,
    /// Restricts the vcan pass to these packages (none: all).
    packages: Vec<String>,
    test_args: Vec<String>,
}

fn parse_args(args: &[String], env_iface: Option<String>) -> Result<Options> {
    let Some((command, mut rest)) = args.split_first() else {
        bail!("{USAGE}")
    };
    if command != "test" {
        bail!("{USAGE}");
    }
    let mut options = Options {
        iface: env_iface.unwrap_or_else(|| "vcan0".into()),
        mode: Mode::Auto,
        host_pass: true,
        packages: Vec::new(),
        test_args: Vec::new(),
    };
    let mut iface_given = false;
    while let Some((arg, tail)) = rest.split_first() {
        rest = tail;
        match arg.as_str() {
            "--iface" => {
                let Some((iface, tail)) = rest.split_first() else {
                    bail!("--iface needs a name")
                };
                (options.iface, iface_given, rest) = (iface.clone(), true, tail);
            }
            "-p" | "--package" => {
                let Some((name, tail)) = rest.split_first() else {
                    bail!("{arg} needs a package name")
                };
                options.packages.push(name.clone());
                rest = tail;
            }
            "--vm" => options.mode = Mode::Vm,
            "--direct" => options.mode = Mode::Direct,
            "--vcan-only" => options.host_pass = false,
            "--" => {
                options.test_args = rest.to_vec();
                break;
            }
            "-h" | "--help" => {
                println!("{USAGE}");
                std::process::exit(0);
            }
            other => bail!("unknown option {other}\n{USAGE}"),
        }
    }
    if iface_given && options.mode == Mode::Auto {
        options.mode = Mode::Direct;
    }
    Ok(options)
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let options = parse_args(&args, std::env::var("VCAN_IFACE").ok())?;
    // `cargo xtask` runs us through cargo, which names itself in CARGO.
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let started = Instant::now();

    if options.host_pass {
        host::run(&cargo)?;
    }
    let mut ws = Workspace::load(&cargo)?;
    ws.select(&options.packages)?;
    if ws.vcan_packages.is_empty() {
        eprintln!("xtask: no package has a `vcan` test target: no vcan pass");
        return Ok(());
    }
    let names: Vec<&str> = ws.vcan_packages.iter().map(|p| p.name.as_str()).collect();
    eprintln!("xtask: vcan test targets in: {}", names.join(", "));

    let (iface, args) = (options.iface.as_str(), options.test_args.as_slice());
    match options.mode {
        Mode::Vm => vm::run(&cargo, &ws, iface, args)?,
        Mode::Direct => direct::run(&cargo, &ws, iface, args)?,
        Mode::Auto if direct::ensure_interface(iface) => direct::run(&cargo, &ws, iface, args)?,
        Mode::Auto => {
            eprintln!("xtask: this host has no {iface} and cannot create one");
            vm::run(&cargo, &ws, iface, args)?
        }
    }
    eprintln!(
        "xtask: all tests passed in {:.0} s",
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<Options> {
        let args: Vec<String> = args.iter().map(|a| a.to_string()).collect();
        parse_args(&args, None)
    }

    #[test]
    fn defaults_run_everything_and_choose_the_vcan_place_by_themselves() {
        let options = parse(&["test"]).unwrap();
        assert_eq!(
            (options.iface.as_str(), options.mode, options.host_pass),
            ("vcan0", Mode::Auto, true)
        );
    }

    #[test]
    fn a_named_interface_means_this_host() {
        let options = parse(&[
            "test",
            "--iface",
            "can0",
            "--vcan-only",
            "-p",
            "canbus",
            "--",
            "enter",
            "--exact",
        ])
        .unwrap();
        assert_eq!(options.iface, "can0");
        assert_eq!(options.mode, Mode::Direct);
        assert!(!options.host_pass);
        assert_eq!(options.packages, ["canbus"]);
        assert_eq!(options.test_args, ["enter", "--exact"]);
        assert_eq!(
            parse(&["test", "--iface", "vcan1", "--vm"]).unwrap().mode,
            Mode::Vm
        );
    }

    #[test]
    fn bad_command_lines_are_refused() {
        assert!(parse(&[]).is_err());
        assert!(parse(&["build"]).is_err());
        assert!(parse(&["test", "--iface"]).is_err());
        assert!(parse(&["test", "--package"]).is_err());
        assert!(parse(&["test", "--fast"]).is_err());
    }
}
