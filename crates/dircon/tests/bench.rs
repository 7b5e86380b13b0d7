//! `dircon bench`: the walking guess's repeated plans, the seeds, the
//! target, each plan a `dircon plan` of its own, and exit 3 when a plan
//! does not converge. The test checks the
//! shape of the output and the target's verdict against the figures, not
//! the planner's speed (BENCHMARKS.md has that).

use serde_json::Value;
use std::process::{Command, Output};

fn bench(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dircon"))
        .arg("bench")
        .args(args)
        .output()
        .expect("run dircon")
}

fn out_dir(name: &str) -> String {
    let d = std::env::temp_dir().join(format!("dircon-bench-{}-{name}", std::process::id()));
    d.display().to_string()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Solves cut short by their iteration limit are quick, but no plan: the
/// target is not met, and the exit is 3.
#[test]
fn unconverged_plans_exit_3_and_do_not_meet_the_target() {
    let dir = out_dir("unconverged");
    let out = bench(&[
        "--repeats",
        "2",
        "--seeds",
        "3",
        "--max-iter",
        "2",
        "--out",
        &dir,
        "--json",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(err.contains("3 plans did not converge"), "{err}");
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let file = std::fs::read_to_string(format!("{dir}/bench.json")).unwrap();
    assert_eq!(v, serde_json::from_str::<Value>(&file).unwrap());
    let w = &v["walking_guess"];
    assert_eq!(
        (w["repeats"].as_u64(), w["converged"].as_u64()),
        (Some(2), Some(0))
    );
    assert_eq!(w["runs"].as_array().map(Vec::len), Some(2));
    for part in ["functions", "qp_build", "clarabel", "faer"] {
        assert!(f(&w["split_seconds_median"][part]) >= 0.0, "{part}");
    }
    assert_eq!(v["seeds"]["count"], 1);
    assert_eq!(v["seeds"]["failed_seeds"], serde_json::json!([3]));
    assert_eq!(v["target"]["met"], false);
}

/// Converged plans: exit 0, and the verdict is the figures' (whatever the
/// machine made of them).
#[test]
fn converged_plans_report_the_target_from_their_figures() {
    let dir = out_dir("converged");
    let out = bench(&["--repeats", "1", "--seeds", "1", "--out", &dir]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("walking guess, 1 plans (1 converged)"),
        "{text}"
    );
    assert!(text.contains("seeds, 1 plans (1 converged)"), "{text}");
    assert!(text.contains("(seed 1, "), "{text}");
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{dir}/bench.json")).unwrap())
            .unwrap();
    let median = f(&v["walking_guess"]["solve_seconds"]["median"]);
    let slowest = f(&v["seeds"]["solve_seconds"]["max"]);
    let met = median < 0.5 && slowest < 1.0;
    assert_eq!(v["target"]["met"], met, "{v}");
    let verdict = if met { ": met" } else { ": not met" };
    assert!(text.contains(verdict), "{text}");
    // Each plan ran as `dircon plan`, in a process of its own: the last
    // one's files are there.
    let last: Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{dir}/bench-plans/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        last["solve_seconds"],
        v["seeds"]["seeds"][0]["solve_seconds"]
    );
}

#[test]
fn a_missing_configuration_is_exit_2_naming_it() {
    let dir = out_dir("bad");
    let out = bench(&["--config", "no-such-gait.toml", "--out", &dir]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("no-such-gait.toml"), "{err}");
}
