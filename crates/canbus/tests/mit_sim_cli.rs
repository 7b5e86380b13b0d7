//! `mit-sim`'s command line without a bus: what it refuses, and how.

use std::path::Path;
use std::process::{Command, Output, Stdio};

fn mit_sim(args: &[&str], stderr: Stdio) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mit-sim"))
        .args(args)
        .stderr(stderr)
        .output()
        .expect("run mit-sim")
}

/// A pipe whose reader has gone.
fn gone() -> Stdio {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    Stdio::from(writer)
}

/// A bus map that does not exist (no bus is opened before it is read).
fn missing_map() -> String {
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join("no-such-map.toml");
    path.to_str().expect("a UTF-8 path").to_string()
}

#[test]
fn a_missing_bus_map_is_refused_with_exit_2_naming_the_file() {
    let missing = missing_map();
    let o = mit_sim(&["--iface", "vcan0", "--config", &missing], Stdio::piped());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("mit-sim: error:"), "{err}");
    assert!(err.contains("no-such-map.toml"), "{err}");
}

/// Standard error a pipe whose reader has gone (`mit-sim ... 2>&1 | tee`,
/// the `tee` killed): the refusal still exits 2. With `eprintln!` it
/// panicked, exit 101, and a script saw a crash instead of bad input.
#[test]
fn a_standard_error_that_has_gone_is_no_panic() {
    let missing = missing_map();
    let o = mit_sim(&["--iface", "vcan0", "--config", &missing], gone());
    assert_eq!(o.status.code(), Some(2), "{o:?}");
}
