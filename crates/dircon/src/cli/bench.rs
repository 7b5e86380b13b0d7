//! `dircon bench`: the planner's speed benchmark in one command. The gait
//! from the walking guess (what `dircon plan` plans) `--repeats` times,
//! for the median and spread of its solve time and where the time went,
//! then each seed of `--seeds` once, as `dircon sweep` plans them. Printed
//! as a table and written as `out/bench.json`, with the speed target said
//! met or not.
//!
//! A benchmark, not a test: the machine's load and mode move the figures
//! (BENCHMARKS.md), so it reports and does not fail on them. As `sweep`,
//! it exits 3 when a plan did not converge, after the table and the file.

use super::Failure;
use super::plan::Problem;
use super::sweep::{ReportArgs, Seeds, plan_each, report, spread};
use anyhow::anyhow;
use clap::Args;
use dircon::gait::GaitKind;
use dircon::plan::Summary;
use dircon::sqp::Verbosity;
use serde_json::{Value, json};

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

/// The median of each part of the solve time over `runs`.
fn split_medians(runs: &[Summary]) -> Value {
    let median = |part: fn(&Summary) -> f64| spread(&runs.iter().map(part).collect::<Vec<_>>()).0;
    json!({
        "functions": median(|s| s.seconds_functions),
        "qp_build": median(|s| s.seconds_qp_build),
        "clarabel": median(|s| s.seconds_clarabel),
        "faer": median(|s| s.seconds_faer),
    })
}

/// Whether the figures meet the speed target: every plan converged (a
/// solve cut short by its iteration limit is fast, not a plan) and both
/// halves below their bounds.
fn target_met(all_converged: bool, median_s: f64, slowest_seed_s: f64) -> bool {
    all_converged && median_s < TARGET_MEDIAN_S && slowest_seed_s < TARGET_SLOWEST_SEED_S
}

/// `bench.json`: the walking guess's runs, the seeds' report (as
/// `seeds.json`) and the target.
fn bench_report(walking: &[Summary], seeds: &[(u64, Summary)]) -> Result<Value, Failure> {
    let times: Vec<f64> = walking.iter().map(|s| s.solve_seconds).collect();
    let (median, min, max) = spread(&times);
    let seeds = report("symmetric", seeds)?;
    let slowest = seeds["solve_seconds"]["max"].as_f64().unwrap_or(f64::NAN);
    let converged = walking.iter().filter(|s| s.converged).count();
    let all_converged = converged == walking.len() && seeds["failed_seeds"] == json!([]);
    let runs: Vec<Value> = walking
        .iter()
        .map(|s| {
            json!({
                "converged": s.converged,
                "iterations": s.iterations,
                "solve_seconds": s.solve_seconds,
            })
        })
        .collect();
    Ok(json!({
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
    }))
}

fn table(r: &Value) -> String {
    let w = &r["walking_guess"];
    let seeds = &r["seeds"];
    let f = |v: &Value| v.as_f64().unwrap_or(f64::NAN);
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
    let (urdf, options) = args
        .problem
        .load(GaitKind::Symmetric, None, Verbosity::Quiet)?;
    let shown = !args.report.quiet;
    let walking = plan_each(&urdf, &options, &vec![None; args.repeats as usize], shown)?;
    let starts: Vec<Option<u64>> = args.seeds.0.iter().map(|&s| Some(s)).collect();
    let seeded = plan_each(&urdf, &options, &starts, shown)?;
    let seeds: Vec<(u64, Summary)> = args.seeds.0.iter().copied().zip(seeded).collect();
    let report = bench_report(&walking, &seeds)?;
    let path = args.report.emit("bench.json", &report, || table(&report))?;
    let failed = walking.iter().filter(|s| !s.converged).count()
        + seeds.iter().filter(|(_, s)| !s.converged).count();
    match failed {
        0 => Ok(()),
        n => Err(Failure::NotConverged(anyhow!(
            "{n} of {} plans did not converge (see {})",
            walking.len() + seeds.len(),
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
