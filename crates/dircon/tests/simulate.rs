//! `dircon simulate` (issue 10) on the default symmetric gait, planned
//! once per test binary through the library: it walks 10 cycles without
//! falling, covers the planned distance within 20 % and steps alike with
//! both legs (within 10 %); with the gains cut to a tenth and no
//! feedforward it falls, exits 3 and says so.  Bad input is exit 2 with
//! the file (and line) named.  The run's animation (`sim.gif`) is a GIF
//! of the run's length with the robot drawn in every frame.

use dircon::plan::{DEFAULT_URDF, PlanOptions, output, plan};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dircon-simulate-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).expect("a temp dir");
    d
}

/// The default symmetric gait's trajectory.csv, planned once.
fn planned() -> &'static Path {
    static FILE: OnceLock<PathBuf> = OnceLock::new();
    FILE.get_or_init(|| {
        let gait = plan(DEFAULT_URDF, &PlanOptions::default()).expect("the gait can be planned");
        assert!(gait.summary.converged, "{}", gait.summary);
        let path = temp_dir("plan").join("trajectory.csv");
        std::fs::write(&path, output::trajectory_csv(&gait)).expect("write the plan");
        path
    })
}

/// Runs `dircon simulate ARGS --json`: exit code, summary, stderr.
fn simulate(args: &[&str]) -> (Option<i32>, Option<Value>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_dircon"))
        .arg("simulate")
        .args(args)
        .arg("--json")
        .output()
        .expect("run dircon");
    let json = serde_json::from_slice(&out.stdout).ok();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    (out.status.code(), json, err)
}

fn f(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number: {}", v[key]))
}

#[test]
fn the_planned_gait_walks_ten_cycles_evenly() {
    let out = temp_dir("walk").join("sim");
    let traj = planned().display().to_string();
    let (code, json, err) = simulate(&["--trajectory", &traj, "--out", &out.display().to_string()]);
    let s = json.unwrap_or_else(|| panic!("no JSON; stderr: {err}"));
    println!("{s:#}");
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(s["fell"], false, "{}", s["fall"]);
    assert_eq!(s["completed_cycles"], 10);
    let ratio = f(&s, "distance_m") / f(&s, "planned_distance_m");
    assert!((ratio - 1.0).abs() <= 0.2, "walked {ratio:.3} of the plan");
    let (l, r) = (
        f(&s["step_length_m"], "left"),
        f(&s["step_length_m"], "right"),
    );
    assert!(l > 0.0 && r > 0.0, "steps {l} {r}");
    assert!((l - r).abs() <= 0.1 * l.max(r), "steps left {l} right {r}");
    // A step per leg in every cycle after the first touchdown.
    let cycles = s["step_lengths_per_cycle"].as_array().unwrap();
    assert!(cycles.len() >= 9, "{} cycles with steps", cycles.len());
    assert!(f(&s, "specific_resistance") > 0.0);
    let written: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(written, s, "summary.json is what --json printed");
    check_animation(&out.join("sim.gif"), f(&s, "simulated_s"));
}

/// Pixels of `colour` (within 40 a channel) in an RGBA frame.
fn count(frame: &[u8], colour: viz::style::RGBColor) -> usize {
    let c = [colour.0, colour.1, colour.2];
    frame
        .chunks_exact(4)
        .filter(|p| (0..3).all(|k| (p[k] as i32 - c[k] as i32).abs() <= 40))
        .count()
}

/// `sim.gif` decodes at viz's size with a frame every 40 ms over the
/// `seconds` simulated, both legs and the plan's grey ghost drawn in every
/// frame, and the robot seen to move.
fn check_animation(path: &Path, seconds: f64) {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut d = options.read_info(file).expect("sim.gif is a GIF");
    assert_eq!((d.width() as u32, d.height() as u32), viz::ANIMATION_SIZE);
    let mut frames = Vec::new();
    while let Some(frame) = d.read_next_frame().expect("a GIF frame") {
        frames.push(frame.buffer.to_vec());
    }
    let expected = (seconds * 1000.0 / viz::FRAME_MS as f64) as usize;
    assert!(
        frames.len().abs_diff(expected) <= 2 && frames.len() > 10,
        "{} frames for {seconds} s",
        frames.len()
    );
    for (k, frame) in frames.iter().enumerate() {
        for c in [viz::style::LEFT, viz::style::RIGHT, viz::style::GUIDE] {
            assert!(count(frame, c) > 150, "frame {k}: {c:?} not drawn");
        }
    }
    assert_ne!(
        frames[0],
        frames[frames.len() / 2],
        "the robot stands still"
    );
}

#[test]
fn gains_cut_to_a_tenth_without_feedforward_fall_and_exit_3() {
    let out = temp_dir("soft").join("sim");
    let traj = planned().display().to_string();
    let (code, json, err) = simulate(&[
        "--trajectory",
        &traj,
        "--out",
        &out.display().to_string(),
        "--gain-scale",
        "0.1",
        "--no-feedforward",
    ]);
    let s = json.unwrap_or_else(|| panic!("no JSON; stderr: {err}"));
    assert_eq!(code, Some(3), "{err}");
    assert_eq!(s["fell"], true);
    let fall = &s["fall"];
    assert!(f(fall, "time_s") < f(&s, "cycle_time_s") * 10.0);
    assert!(fall["description"].as_str().unwrap().len() > 10);
    assert!(err.contains("fell"), "{err}");
    assert!(out.join("summary.json").exists());
}

#[test]
fn bad_input_is_exit_2_naming_the_file_and_line() {
    let dir = temp_dir("bad");
    let missing = dir.join("nothing.csv").display().to_string();
    let (code, _, err) = simulate(&["--trajectory", &missing]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("nothing.csv") && err.contains("dircon plan"),
        "{err}"
    );

    let bad = dir.join("bad.csv");
    let header = "t,base_x,base_z,base_pitch,base_vx,base_vz,base_pitch_rate,left_knee_q,left_knee_v,left_knee_tau";
    std::fs::write(
        &bad,
        format!("{header}\n0,0,0.9,0,0,0,0,0,0,0\n0.01,0,0.9,0,0,0,0,zero,0,0\n"),
    )
    .unwrap();
    let (code, _, err) = simulate(&["--trajectory", &bad.display().to_string()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("bad.csv:3") && err.contains("left_knee_q"),
        "{err}"
    );

    let (code, _, err) = simulate(&["--trajectory", &missing, "--gain-scale", "-1"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("--gain-scale"), "{err}");
}
