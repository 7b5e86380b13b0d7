//! The robustness and speed bench of issue 8: plans the default gait from
//! the walking guess `repeats` times, then from seeds 1 to 20 (the walking
//! guess perturbed, `dircon plan --seed N`), and prints each solve's
//! status, iterations and time, the number converged, and the median and
//! spread of the times.
//!
//! `cargo run --release -p dircon --example seeds [repeats] [first_seed last_seed] [baseline]`

use dircon::gait::GaitKind;
use dircon::plan::{DEFAULT_URDF, PlanOptions, plan};

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn run(label: &str, options: &PlanOptions, times: &mut Vec<f64>) -> bool {
    let p = plan(DEFAULT_URDF, options).expect("the gait can be attempted");
    let s = &p.summary;
    println!(
        "{label:<10} {:<16} {:>4} iterations {:>8.3} s  (functions {:.3} s, QP build {:.3} s, Clarabel {:.3} s, faer {:.3} s)",
        s.status,
        s.iterations,
        s.solve_seconds,
        s.seconds_functions,
        s.seconds_qp_build,
        s.seconds_clarabel,
        s.seconds_faer
    );
    times.push(s.solve_seconds);
    s.converged
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let kind = if args.iter().any(|a| a == "baseline") {
        GaitKind::Baseline
    } else {
        GaitKind::Symmetric
    };
    let numbers: Vec<u64> = args.iter().filter_map(|a| a.parse().ok()).collect();
    let repeats = numbers.first().copied().unwrap_or(3);
    let (first, last) = (
        numbers.get(1).copied().unwrap_or(1),
        numbers.get(2).copied().unwrap_or(20),
    );
    let base = PlanOptions {
        kind,
        ..PlanOptions::default()
    };
    let mut times = Vec::new();
    for r in 0..repeats {
        run(&format!("default {r}"), &base, &mut times);
    }
    if !times.is_empty() {
        let (lo, hi) = (
            times.iter().copied().fold(f64::INFINITY, f64::min),
            times.iter().copied().fold(0.0, f64::max),
        );
        println!(
            "default: median {:.3} s, min {lo:.3} s, max {hi:.3} s",
            median(&mut times)
        );
    }
    let mut times = Vec::new();
    let mut converged = 0;
    for seed in first..=last {
        let options = PlanOptions {
            seed: Some(seed),
            ..base.clone()
        };
        converged += run(&format!("seed {seed}"), &options, &mut times) as usize;
    }
    if !times.is_empty() {
        let (lo, hi) = (
            times.iter().copied().fold(f64::INFINITY, f64::min),
            times.iter().copied().fold(0.0, f64::max),
        );
        println!(
            "seeds {first}..={last}: {converged} of {} converged; median {:.3} s, min {lo:.3} s, max {hi:.3} s",
            last - first + 1,
            median(&mut times)
        );
    }
}
