//! `dircon sweep`: one gait planned from many seeds (the walking guess
//! perturbed, as `dircon plan --seed N`), to see how robust and how fast
//! the planner is: a table per seed, how many converged, the median and
//! spread of the solve times, and all of it in `seeds.json`.
//!
//! Only the summaries are kept, no gait files: `dircon plan --seed N`
//! writes those of a seed worth looking at.  Exit 3 when any seed did not
//! converge (after the table and `seeds.json`), as for one plan, so that
//! a script sees a planner that is not robust.

use super::Failure;
use super::console::{self, outln};
use super::plan::{Problem, solve};
use anyhow::anyhow;
use clap::Args;
use dircon::gait::GaitKind;
use dircon::plan::{PlanOptions, Summary};
use dircon::sqp::Verbosity;
use serde_json::{Value, json};
use std::path::PathBuf;
use std::str::FromStr;

#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    pub problem: Problem,
    /// The seeds: numbers and A-B ranges, comma-separated (`1-5,9`).
    #[arg(long, default_value = "1-20")]
    pub seeds: Seeds,
    /// Plan the original-DIRCON gait instead of the symmetric one.
    #[arg(long)]
    pub baseline: bool,
    #[command(flatten)]
    pub report: ReportArgs,
}

/// Where a command of many plans writes its JSON report, and what it
/// prints: `sweep` and `bench`.
#[derive(Args, Debug)]
pub struct ReportArgs {
    /// Where the report goes (sweep: seeds.json, bench: bench.json).
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Print the report on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Print nothing but errors and --json (no bar, no table).
    #[arg(long)]
    pub quiet: bool,
}

impl ReportArgs {
    /// Writes `report` as `name` and prints it (`--json`) or the `table`
    /// (unless `--quiet`); returns the file's path.
    pub fn emit(
        &self,
        name: &str,
        report: &Value,
        table: impl FnOnce() -> String,
    ) -> Result<PathBuf, Failure> {
        let (path, text) = super::write_json(&self.out, name, report)?;
        if self.json {
            outln!("{text}")?;
        } else if !self.quiet {
            console::print(table())?;
            outln!("  wrote {}", path.display())?;
        }
        Ok(path)
    }
}

/// The most seeds one sweep takes (each solve takes seconds).
const MAX_SEEDS: u64 = 10_000;

/// A list of distinct seeds, in the order given.
#[derive(Clone, Debug, PartialEq)]
pub struct Seeds(pub Vec<u64>);

impl FromStr for Seeds {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let number = |s: &str| {
            s.trim()
                .parse::<u64>()
                .map_err(|_| format!("`{s}` is not a seed (a number >= 0)"))
        };
        let mut seeds = Vec::new();
        for part in text.split(',') {
            let (a, b) = match part.split_once('-') {
                Some((a, b)) => (number(a)?, number(b)?),
                None => (number(part)?, number(part)?),
            };
            if b < a || (b - a) >= MAX_SEEDS || seeds.len() as u64 + (b - a) >= MAX_SEEDS {
                return Err(format!(
                    "`{part}`: expected A-B with A <= B, at most {MAX_SEEDS} seeds in all"
                ));
            }
            for seed in a..=b {
                if seeds.contains(&seed) {
                    return Err(format!("seed {seed} is given twice"));
                }
                seeds.push(seed);
            }
        }
        Ok(Seeds(seeds))
    }
}

/// Median, least and largest of `v` (not empty).
pub(super) fn spread(v: &[f64]) -> (f64, f64, f64) {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let median = if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    };
    (median, v[0], v[n - 1])
}

/// A number of a JSON summary (NaN when missing).
pub(super) fn number(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// `seeds.json`: each seed's summary (`summaries`, the keys of
/// summary.json) with its seed, and the totals.
pub(super) fn report(gait: &str, seeds: &[u64], summaries: Vec<Value>) -> Value {
    let times: Vec<f64> = summaries
        .iter()
        .map(|v| number(&v["solve_seconds"]))
        .collect();
    let (median, min, max) = spread(&times);
    let failed: Vec<u64> = seeds
        .iter()
        .zip(&summaries)
        .filter(|(_, v)| v["converged"] != true)
        .map(|(seed, _)| *seed)
        .collect();
    let mut with_seeds = summaries;
    for (v, seed) in with_seeds.iter_mut().zip(seeds) {
        if let Some(map) = v.as_object_mut() {
            map.insert("seed".into(), (*seed).into());
        }
    }
    json!({
        "gait": gait,
        "count": seeds.len(),
        "converged": seeds.len() - failed.len(),
        "failed_seeds": failed,
        "solve_seconds": { "median": median, "min": min, "max": max },
        "seeds": with_seeds,
    })
}

fn table(report: &Value, runs: &[(u64, Summary)]) -> String {
    let mut s = format!(
        "{:>6}  {:<9}  {:<16}  {:>10}  {:>9}  {:>12}  {:>13}\n",
        "seed", "converged", "status", "iterations", "seconds", "objective", "max violation"
    );
    for (seed, r) in runs {
        s += &format!(
            "{seed:>6}  {:<9}  {:<16}  {:>10}  {:>9.3}  {:>12.5e}  {:>13.2e}\n",
            if r.converged { "yes" } else { "no" },
            r.status,
            r.iterations,
            r.solve_seconds,
            r.objective,
            r.max_violation
        );
    }
    let t = &report["solve_seconds"];
    let f = |k: &str| t[k].as_f64().unwrap_or(f64::NAN);
    s += &format!(
        "{} of {} converged; solve time median {:.3} s, min {:.3} s, max {:.3} s\n",
        report["converged"],
        report["count"],
        f("median"),
        f("min"),
        f("max")
    );
    s
}

pub fn run(args: SweepArgs) -> Result<(), Failure> {
    let (kind, gait) = match args.baseline {
        true => (GaitKind::Baseline, "baseline"),
        false => (GaitKind::Symmetric, "symmetric"),
    };
    // Iteration tables of many solves would bury the table: the bar is
    // the progress.
    let (urdf, options) = args.problem.load(kind, None, Verbosity::Quiet)?;
    let bar = super::progress::bar(args.seeds.0.len() as u64, !args.report.quiet);
    let (mut runs, mut converged) = (Vec::new(), 0);
    for &seed in &args.seeds.0 {
        bar.set_message(format!(
            "planning seed {seed} ({converged} converged so far)"
        ));
        let seeded = PlanOptions {
            seed: Some(seed),
            ..options.clone()
        };
        let summary = solve(&urdf, &seeded)?.summary;
        converged += summary.converged as usize;
        runs.push((seed, summary));
        bar.inc(1);
    }
    bar.finish_and_clear();
    let values = runs
        .iter()
        .map(|(_, summary)| serde_json::to_value(summary))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| Failure::Internal(e.into()))?;
    let report = report(gait, &args.seeds.0, values);
    let path = args
        .report
        .emit("seeds.json", &report, || table(&report, &runs))?;
    let failed = &report["failed_seeds"];
    match failed.as_array().map_or(0, Vec::len) {
        0 => Ok(()),
        n => Err(Failure::NotConverged(anyhow!(
            "{n} of {} seeds did not converge: {failed} (see {})",
            runs.len(),
            path.display()
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_are_numbers_and_ranges() {
        let s = |t: &str| t.parse::<Seeds>().map(|s| s.0);
        assert_eq!(s("1-3,9"), Ok(vec![1, 2, 3, 9]));
        assert_eq!(s("7"), Ok(vec![7]));
        assert_eq!(s(" 4 - 5 "), Ok(vec![4, 5]));
        for bad in ["", "3-1", "a", "1-", "1,1", "1-3,2", "0-10000", "-1"] {
            assert!(s(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_spread_is_median_min_max() {
        assert_eq!(spread(&[3.0, 1.0, 2.0]), (2.0, 1.0, 3.0));
        assert_eq!(spread(&[4.0, 1.0, 2.0, 3.0]), (2.5, 1.0, 4.0));
    }
}
