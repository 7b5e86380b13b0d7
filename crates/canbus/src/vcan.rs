//! A virtual CAN interface for the tests that need a real SocketCAN bus.
//!
//! Every such test calls [`test_interface`] first.  The interface is named
//! by `VCAN_IFACE` (default `vcan0`); when it is missing we try to create it
//! through netlink (root and a kernel with vcan needed).  When that fails
//! the test is skipped with a plain `vcan tests NOT RUN: <reason>` on
//! stderr, unless `REQUIRE_VCAN=1`, which turns the skip into a failure:
//! CI sets it, so that a test that did not run never passes silently.

use std::path::Path;
use std::sync::OnceLock;

use socketcan::CanInterface;

/// The interface the vcan tests use: `$VCAN_IFACE`, or `vcan0`.
pub fn interface_name() -> String {
    match std::env::var("VCAN_IFACE") {
        Ok(s) if !s.is_empty() => s,
        _ => "vcan0".to_string(),
    }
}

/// Whether a missing interface is a failure (`REQUIRE_VCAN=1`).
pub fn required() -> bool {
    std::env::var("REQUIRE_VCAN").is_ok_and(|v| v == "1")
}

/// Makes sure `name` exists and is up, creating a vcan interface if needed.
/// The error says why it could not.
pub fn ensure_interface(name: &str) -> Result<(), String> {
    let iface = match CanInterface::open(name) {
        Ok(i) => i,
        Err(open_err) => CanInterface::create_vcan(name, None).map_err(|e| {
            format!(
                "interface {name} does not exist ({open_err}) and creating it as vcan \
                 failed ({e}); this needs root and a kernel with CONFIG_CAN_VCAN \
                 (or run the tests in the VM: cargo xtask test)"
            )
        })?,
    };
    match iface.details() {
        Ok(d) if !d.is_up => iface
            .bring_up()
            .map_err(|e| format!("interface {name} is down, and bringing it up failed: {e}")),
        // Up, or netlink cannot tell: opening the socket will.
        _ => Ok(()),
    }
}

/// The interface for a vcan test, or `None` when the test must be skipped
/// (after saying so on stderr).  Panics instead of skipping when
/// `REQUIRE_VCAN=1`.  The set-up is done once per process; every call
/// reports the same outcome.
pub fn test_interface() -> Option<String> {
    static SETUP: OnceLock<Result<String, String>> = OnceLock::new();
    let outcome = SETUP.get_or_init(|| {
        let name = interface_name();
        ensure_interface(&name).map(|()| name)
    });
    match outcome {
        Ok(name) => Some(name.clone()),
        Err(reason) if required() => {
            panic!("vcan tests required (REQUIRE_VCAN=1) but cannot run: {reason}")
        }
        Err(reason) => {
            eprintln!("vcan tests NOT RUN: {reason}");
            None
        }
    }
}

/// Whether `name` is a virtual CAN interface (vcan, vxcan): a network
/// device without hardware (under /sys/devices/virtual/net) that is not a
/// CAN controller either (netlink reports no CAN clock, which every
/// controller driver does, slcan's serial adapters included).
pub fn is_virtual(name: &str) -> bool {
    Path::new("/sys/devices/virtual/net").join(name).exists()
        && CanInterface::open(name)
            .ok()
            .and_then(|i| i.details().ok())
            .is_some_and(|d| d.can.clock.is_none())
}

/// Slow time (`--slow-time N` of `mit-sim` and `runtime`: their clocks run
/// N times slower than wall time, for a physics that cannot keep up with
/// real time) is for simulated drivers on a virtual bus: on a real one,
/// motor drivers would get their commands N times too rarely.  The error
/// says why it is refused.
pub fn check_slow_time(iface: &str, factor: u32) -> Result<(), String> {
    if factor <= 1 || is_virtual(iface) {
        return Ok(());
    }
    Err(format!(
        "--slow-time {factor}: {iface} is not a virtual CAN interface (vcan, vxcan); slow \
         time is only for simulated drivers on a virtual bus"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slow_time_is_refused_but_on_a_virtual_interface() {
        assert!(check_slow_time("no-such-can0", 1).is_ok(), "real time");
        let e = check_slow_time("no-such-can0", 4).unwrap_err();
        assert!(e.contains("not a virtual CAN interface"), "{e}");
    }
}
