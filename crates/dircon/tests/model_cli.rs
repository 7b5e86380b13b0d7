//! `dircon model`: the JSON it prints, and its errors on bad input.

use serde_json::Value;
use std::process::Command;

fn dircon(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_dircon"))
        .args(args)
        .output()
        .unwrap()
}

const LOCKS: &str = "left_hip_roll=0,left_hip_yaw=0,right_hip_roll=0,right_hip_yaw=0";

#[test]
fn json_has_the_documented_keys_and_the_papers_numbers() {
    let out = dircon(&["model", "--root", "planar", "--lock", LOCKS, "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "nq",
        "nv",
        "joint_names",
        "total_mass",
        "com",
        "mass_matrix",
        "nonlinear_effects",
        "inverse_dynamics",
        "aba",
        "frames",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    assert_eq!(v["nq"], 9);
    assert_eq!(v["nv"], 9);
    assert!((v["total_mass"].as_f64().unwrap() - 18.532).abs() < 1e-9);
    let names: Vec<&str> = v["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap())
        .collect();
    assert_eq!(
        &names[..4],
        &["base_x", "base_z", "base_pitch", "left_hip_pitch"]
    );
    let toe = &v["frames"]["left_toe"]["position"];
    assert!((toe[0].as_f64().unwrap() - 0.12).abs() < 1e-12);
    assert!((toe[2].as_f64().unwrap() + 0.92).abs() < 1e-12);
    // At rest, inverse dynamics is gravity: the base carries the weight.
    let id = v["inverse_dynamics"].as_array().unwrap();
    assert!((id[1].as_f64().unwrap() - 18.532 * 9.81).abs() < 1e-9);
}

#[test]
fn evaluates_a_given_state() {
    let q = "0,0.9,0.1,0.2,-0.3,0.1,-0.2,0.4,0";
    let v = "0.1,0,0.2,1,0,-1,0.5,0,0";
    let a = "0,0,0,1,2,3,4,5,6";
    let out = dircon(&[
        "model", "--root", "planar", "--lock", LOCKS, "--json", "--q", q, "--v", v, "--a", a,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r: Value = serde_json::from_slice(&out.stdout).unwrap();
    // ABA of the inverse dynamics gives the acceleration back.
    let aba: Vec<f64> = r["aba"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let want: Vec<f64> = a.split(',').map(|x| x.parse().unwrap()).collect();
    for (x, y) in aba.iter().zip(&want) {
        assert!((x - y).abs() < 1e-9, "{aba:?}");
    }
}

#[test]
fn bad_input_exits_2_and_names_the_cause() {
    let out = dircon(&["model", "/nonexistent/robot.urdf"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/robot.urdf"));

    let out = dircon(&["model", "--lock", "left_elbow=0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("left_elbow"));

    let out = dircon(&["model", "--root", "planar", "--q", "1,2,3"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("q has length 3"));

    let dir = std::env::temp_dir().join(format!("dircon-model-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let broken = dir.join("broken.urdf");
    std::fs::write(&broken, "<robot name='x'><link name=").unwrap();
    let out = dircon(&["model", broken.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("does not parse"));
}

/// `dircon model | head -0`: standard output a pipe that nobody reads. The
/// tables have no reader, which is no failure: exit 0, no panic (the
/// `println!` of before panicked with exit 101).
#[test]
fn a_reader_that_has_gone_is_no_failure() {
    for json in [false, true] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_dircon"));
        cmd.args(["model", "--root", "planar", "--lock", LOCKS]);
        if json {
            cmd.arg("--json");
        }
        let out = cmd.stdout(writer).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success(),
            "json {json}: {:?}: {stderr}",
            out.status
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

/// `dircon model bad.urdf 2>&1 | head -0`: standard error a pipe that
/// nobody reads. The error has no reader, and the exit code still says
/// bad input (the `eprintln!` of before panicked with exit 101).
#[test]
fn an_error_with_no_reader_still_exits_2() {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let out = Command::new(env!("CARGO_BIN_EXE_dircon"))
        .args(["model", "/nonexistent/robot.urdf"])
        .stderr(writer)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{:?}", out.status);
}
