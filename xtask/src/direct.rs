//! The vcan pass on a host that has the interface: the tests run right here.
use crate::cmd;
use crate::workspace::{VCAN_TARGET, Workspace};
use anyhow::{Result, bail};
use std::path::Path;
use std::process::Command;

/// Whether `iface` exists and is up, creating and raising it when it is a
/// vcan name and this process may (`modprobe vcan`, `ip link add`); a
/// kernel without CAN (`Unknown device type`) or a user without the right
/// to create it gives `false`, quietly.
pub fn ensure_interface(iface: &str) -> bool {
    if !exists(iface) && iface.starts_with("vcan") {
        if let Some(modprobe) = cmd::which("modprobe") {
            cmd::succeeds(Command::new(modprobe).arg("vcan"));
        }
        if let Some(ip) = cmd::which("ip") {
            let add = ["link", "add", "dev", iface, "type", "vcan"];
            if cmd::succeeds(Command::new(ip).args(add)) {
                eprintln!("xtask: created {iface}");
            }
        }
    }
    if exists(iface) && !is_up(iface) {
        if let Some(ip) = cmd::which("ip") {
            cmd::succeeds(Command::new(ip).args(["link", "set", iface, "up"]));
        }
        if !is_up(iface) {
            eprintln!("xtask: {iface} exists but is down: `sudo ip link set {iface} up`");
        }
    }
    exists(iface)
}

fn exists(iface: &str) -> bool {
    Path::new("/sys/class/net").join(iface).exists()
}

/// Reads IFF_UP from sysfs.
fn is_up(iface: &str) -> bool {
    let flags = std::fs::read_to_string(format!("/sys/class/net/{iface}/flags"));
    let flags = flags.ok().and_then(|f| {
        let hex = f.trim().trim_start_matches("0x");
        u32::from_str_radix(hex, 16).ok()
    });
    flags.is_some_and(|f| f & 1 != 0)
}

/// `cargo test -p P --test vcan ... -- --test-threads=1 ARGS` with
/// REQUIRE_VCAN=1 and VCAN_IFACE=iface. The builds of the host pass are
/// reused.
pub fn run(cargo: &str, ws: &Workspace, iface: &str, test_args: &[String]) -> Result<()> {
    if !ensure_interface(iface) {
        bail!("interface {iface} does not exist (and could not be created here)");
    }
    eprintln!("xtask: vcan pass on this host's {iface}");
    let mut test = Command::new(cargo);
    test.args(["test", "--no-fail-fast", "--test", VCAN_TARGET]);
    for pkg in &ws.vcan_packages {
        test.args(["--package", &pkg.name]);
    }
    test.args(["--", "--test-threads=1"]).args(test_args);
    cmd::run(test.env("REQUIRE_VCAN", "1").env("VCAN_IFACE", iface))
}
