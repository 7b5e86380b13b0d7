//! `dircon bench`: the planner's speed benchmark in one command. The gait
//! from the walking guess (what `dircon plan` plans) `--repeats` times,
//! for the median and spread of its solve time and where the time went,
//! then each seed of `--seeds` once. Printed as a table and written as
//! `out/bench.json`, with the speed target said met or not.
//!
//! Every plan is a `dircon plan` of its own process, as a user runs it:
//! later solves in one process were 13 % faster on the gait (medians of
//! eight, 0.379 s against 0.436 s), their memory already paged in (a first
//! solve takes some 15,000 page faults and 40 ms of system time,
//! BENCHMARKS.md), and would flatter the figures.
//!
//! A benchmark, not a test: the machine's load and mode move the figures,
//! so it reports and does not fail on them. As `sweep`, it exits 3 when a
//! plan did not converge, after the table and the file.

use super::Failure;
use super::plan::Problem;
use super::sweep::{ReportArgs, Seeds, number, report, spread};
use anyhow::anyhow;
use clap::Args;
use serde_json::{Value, json};
use std::path::Path;
use std::process::Command;

/// The speed target of the symmetric gait (issue 8): the walking guess's
/// median solve time below this, s ...
const TARGET_MEDIAN_S: f64 = 0.5;
/// ... and every seed's below this, s.
const TARGET_SLOWEST_SEED_S: f64 = 1.0;

#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(flatten)]
    pub problem: Problem,
    /// How many times the walking guess is planned.
    #[arg(long, default_value_t = 12, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub repeats: u32,
    /// The seeds: numbers and A-B ranges, comma-separated (`1-5,9`).
    #[arg(long, default_value = "1-20")]
    pub seeds: Seeds,
    #[command(flatten)]
    pub report: ReportArgs,
}

/// The median of each part of the solve time over the summaries `runs`.
fn split_medians(runs: &[Value]) -> Value {
    let median = |key: &str| spread(&runs.iter().map(|r| number(&r[key])).collect::<Vec<_>>()).0;
    json!({
        "functions": median("seconds_functions"),
        "qp_build": median("seconds_qp_build"),
        "clarabel": median("seconds_clarabel"),
        "faer": median("seconds_faer"),
    })
}

/// Whether the figures meet the speed target: every plan converged (a
/// solve cut short by its iteration limit is fast, not a plan) and both
/// halves below their bounds.
fn target_met(all_converged: bool, median_s: f64, slowest_seed_s: f64) -> bool {
    all_converged && median_s < TARGET_MEDIAN_S && slowest_seed_s < TARGET_SLOWEST_SEED_S
}

/// `bench.json`: the walking guess's runs (their summaries), the seeds'
/// report (as `seeds.json`) and the target.
fn bench_report(walking: &[Value], seeds: &[u64], seeded: Vec<Value>) -> Value {
    let times: Vec<f64> = walking
        .iter()
        .map(|s| number(&s["solve_seconds"]))
        .collect();
    let (median, min, max) = spread(&times);
    let seeds = report("symmetric", seeds, seeded);
    let slowest = number(&seeds["solve_seconds"]["max"]);
    let converged = walking.iter().filter(|s| s["converged"] == true).count();
    let all_converged = converged == walking.len() && seeds["failed_seeds"] == json!([]);
    let runs: Vec<Value> = walking
        .iter()
        .map(|s| {
            json!({
                "converged": s["converged"],
                "iterations": s["iterations"],
                "solve_seconds": s["solve_seconds"],
            })
        })
        .collect();
    json!({
        "walking_guess": {
            "repeats": walking.len(),
            "converged": converged,
            "solve_seconds": { "median": median, "min": min, "max": max },
            "split_seconds_median": split_medians(walking),
            "runs": runs,
        },
        "seeds": seeds,
        "target": {
            "median_below_s": TARGET_MEDIAN_S,
            "slowest_seed_below_s": TARGET_SLOWEST_SEED_S,
            "met": target_met(all_converged, median, slowest),
        },
    })
}

/// One `dircon plan` in a process of its own (this binary), its files in
/// `out`; its summary. A plan that did not converge still has one (exit
/// 3); any other failure is the child's, with what it said.
fn plan_in_own_process(problem: &Problem, seed: Option<u64>, out: &Path) -> Result<Value, Failure> {
    let exe = std::env::current_exe()
        .map_err(|e| Failure::Internal(anyhow!("cannot find this program to run it: {e}")))?;
    let mut cmd = Command::new(exe);
    cmd.args(["plan", "--json", "--out"]).arg(out);
    cmd.args(["--max-iter", &problem.max_iter.to_string()]);
    cmd.args(["--time-limit", &problem.time_limit.to_string()]);
    if let Some(path) = &problem.config {
        cmd.arg("--config").arg(path);
    }
    if let Some(path) = &problem.urdf {
        cmd.arg("--urdf").arg(path);
    }
    if let Some(seed) = seed {
        cmd.args(["--seed", &seed.to_string()]);
    }
    let child = cmd
        .output()
        .map_err(|e| Failure::Internal(anyhow!("cannot run dircon plan: {e}")))?;
    let said = String::from_utf8_lossy(&child.stderr);
    let summary = match child.status.code() {
        Some(0 | 3) => serde_json::from_slice::<Value>(&child.stdout).ok(),
        _ => None,
    };
    match (summary, child.status.code()) {
        (Some(v), _) => Ok(v),
        (None, Some(2)) => Err(Failure::BadInput(anyhow!("{}", said.trim()))),
        (None, _) => Err(Failure::Internal(anyhow!(
            "dircon plan ended with {}: {}",
            child.status,
            said.trim()
        ))),
    }
}

fn table(r: &Value) -> String {
    let w = &r["walking_guess"];
    let seeds = &r["seeds"];
    let f = number;
    let t = &w["solve_seconds"];
    let parts = &w["split_seconds_median"];
    let slowest = seeds["seeds"].as_array().and_then(|all| {
        all.iter()
            .max_by(|a, b| f(&a["solve_seconds"]).total_cmp(&f(&b["solve_seconds"])))
    });
    let mut s = format!(
        "walking guess, {} plans ({} converged): solve time median {:.3} s, min {:.3} s, max {:.3} s\n",
        w["repeats"],
        w["converged"],
        f(&t["median"]),
        f(&t["min"]),
        f(&t["max"])
    );
    s += &format!(
        "  medians: functions {:.3} s, QP build {:.3} s, Clarabel {:.3} s, faer {:.3} s\n",
        f(&parts["functions"]),
        f(&parts["qp_build"]),
        f(&parts["clarabel"]),
        f(&parts["faer"])
    );
    let st = &seeds["solve_seconds"];
    s += &format!(
        "seeds, {} plans ({} converged): solve time median {:.3} s, min {:.3} s, max {:.3} s",
        seeds["count"],
        seeds["converged"],
        f(&st["median"]),
        f(&st["min"]),
        f(&st["max"])
    );
    if let Some(x) = slowest {
        s += &format!(" (seed {}, {} iterations)", x["seed"], x["iterations"]);
    }
    let target = &r["target"];
    s += &format!(
        "\ntarget (median below {} s, every seed below {} s, every plan converged): {}\n",
        target["median_below_s"],
        target["slowest_seed_below_s"],
        if target["met"] == true {
            "met"
        } else {
            "not met"
        }
    );
    s
}

pub fn run(args: BenchArgs) -> Result<(), Failure> {
    // The inputs are read here first, so that a bad one is told once.
    args.problem.load(
        dircon::gait::GaitKind::Symmetric,
        None,
        dircon::sqp::Verbosity::Quiet,
    )?;
    let starts: Vec<Option<u64>> = std::iter::repeat_n(None, args.repeats as usize)
        .chain(args.seeds.0.iter().map(|&s| Some(s)))
        .collect();
    let files = args.report.out.join("bench-plans");
    let bar = super::progress::bar(starts.len() as u64, !args.report.quiet);
    let mut summaries = Vec::with_capacity(starts.len());
    for (k, &seed) in starts.iter().enumerate() {
        let start = seed.map_or("the walking guess".to_string(), |s| format!("seed {s}"));
        bar.set_message(format!("planning {start} ({} of {})", k + 1, starts.len()));
        summaries.push(plan_in_own_process(&args.problem, seed, &files)?);
        bar.inc(1);
    }
    bar.finish_and_clear();
    let seeded = summaries.split_off(args.repeats as usize);
    let report = bench_report(&summaries, &args.seeds.0, seeded);
    let path = args.report.emit("bench.json", &report, || table(&report))?;
    let walking = &report["walking_guess"];
    let failed = walking["repeats"].as_u64().unwrap_or(0)
        - walking["converged"].as_u64().unwrap_or(0)
        + report["seeds"]["failed_seeds"]
            .as_array()
            .map_or(0, |f| f.len() as u64);
    match failed {
        0 => Ok(()),
        n => Err(Failure::NotConverged(anyhow!(
            "{n} of {} plans did not converge (see {})",
            starts.len(),
            path.display()
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_target_needs_every_plan_converged_and_both_halves_below_their_bounds() {
        assert!(target_met(true, 0.43, 0.78));
        assert!(!target_met(false, 0.43, 0.78));
        assert!(!target_met(true, 0.5, 0.78));
        assert!(!target_met(true, 0.43, 1.0));
        assert!(!target_met(true, 0.43, f64::NAN));
    }
}
