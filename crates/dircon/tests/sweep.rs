//! `dircon sweep` (issue 4): the seeds' table and `seeds.json`, and exit
//! 3 when a seed does not converge.  Two seeds with an iteration limit
//! far too small to converge keep it short: the test checks the shape of
//! the output, not the planner's robustness.

use serde_json::Value;
use std::process::{Command, Output};

fn sweep(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dircon"))
        .arg("sweep")
        .args(args)
        .output()
        .expect("run dircon")
}

fn out_dir(name: &str) -> String {
    let d = std::env::temp_dir().join(format!("dircon-sweep-{}-{name}", std::process::id()));
    d.display().to_string()
}

#[test]
fn two_seeds_give_the_json_and_exit_3_when_they_fail() {
    let dir = out_dir("json");
    let out = sweep(&["--seeds", "3,5", "--max-iter", "2", "--out", &dir, "--json"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(
        err.contains("did not converge") && err.contains("[3,5]"),
        "{err}"
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let file = std::fs::read_to_string(format!("{dir}/seeds.json")).unwrap();
    assert_eq!(v, serde_json::from_str::<Value>(&file).unwrap());
    assert_eq!(
        (v["gait"].as_str(), v["count"].as_u64()),
        (Some("symmetric"), Some(2))
    );
    assert_eq!(v["converged"], 0);
    assert_eq!(v["failed_seeds"], serde_json::json!([3, 5]));
    let t = &v["solve_seconds"];
    let (lo, mid, hi) = (t["min"].as_f64(), t["median"].as_f64(), t["max"].as_f64());
    assert!(lo <= mid && mid <= hi && lo > Some(0.0), "{t}");
    let seeds = v["seeds"].as_array().unwrap();
    for (s, seed) in seeds.iter().zip([3, 5]) {
        assert_eq!(s["seed"], seed);
        assert_eq!(s["converged"], false);
        assert_eq!(s["status"], "iteration_limit");
        assert!(s["iterations"].as_u64() > Some(0), "{}", s["iterations"]);
        for key in ["solve_seconds", "objective", "max_violation"] {
            assert!(s[key].is_f64(), "{key}: {}", s[key]);
        }
    }
}

#[test]
fn the_table_has_a_row_per_seed_and_the_totals() {
    let dir = out_dir("table");
    let out = sweep(&["--seeds", "1", "--max-iter", "1", "--out", &dir]);
    assert_eq!(out.status.code(), Some(3));
    let text = String::from_utf8_lossy(&out.stdout);
    let header = [
        "seed",
        "converged",
        "status",
        "iterations",
        "seconds",
        "objective",
        "max violation",
    ];
    let lines: Vec<&str> = text.lines().collect();
    assert!(header.iter().all(|h| lines[0].contains(h)), "{text}");
    let row: Vec<&str> = lines[1].split_whitespace().collect();
    assert_eq!(row[..3], ["1", "no", "iteration_limit"], "{text}");
    assert_eq!(row.len(), 7, "{text}");
    assert!(
        lines[2].starts_with("0 of 1 converged; solve time median"),
        "{text}"
    );
    assert!(text.contains("seeds.json"), "{text}");
}

#[test]
fn bad_seeds_are_exit_2() {
    for bad in ["5-1", "x", "1,1"] {
        let out = sweep(&["--seeds", bad, "--out", &out_dir("bad")]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{bad}: {err}");
        assert!(err.contains("--seeds"), "{bad}: {err}");
    }
}
