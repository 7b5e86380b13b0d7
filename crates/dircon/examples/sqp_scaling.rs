//! How the SQP solver's cost grows with problem size, and what its options
//! buy: cart-pole swing-up by trapezoidal collocation at 50 to 1,600 knots.
//!
//! ```text
//! cargo run --release -p dircon --example sqp_scaling
//! cargo run --release -p dircon --example sqp_scaling -- --knots 400 --repeat 5
//! ```
//!
//! Flags: `--knots N` (one size), `--repeat N` (median of N solves),
//! `--default` (default settings only), `--all` (also the Clarabel-only
//! variants beyond 100 knots: minutes), `--verbose` (iteration tables).
//!
//! For each size it reports iterations, total time, time per iteration and
//! where the time goes, for: the default settings; Clarabel's QDLDL instead
//! of faer; and without the equality-QP shortcut (every step a Clarabel QP).

#[path = "support/cartpole.rs"]
mod cartpole;

use std::time::Instant;

use cartpole::CartPole;
use dircon::sqp::{QpLinearSolver, SqpSettings, SqpSolution, SqpSolver};

struct Variant {
    name: &'static str,
    settings: SqpSettings,
}

fn variants() -> Vec<Variant> {
    let default = SqpSettings::default();
    let mut qdldl = SqpSettings::default();
    qdldl.qp.linear_solver = QpLinearSolver::Qdldl;
    let mut faer = SqpSettings::default();
    faer.qp.linear_solver = QpLinearSolver::Faer;
    let mut no_eqp = SqpSettings::default();
    no_eqp.eqp.enabled = false;
    let mut no_eqp_qdldl = no_eqp.clone();
    no_eqp_qdldl.qp.linear_solver = QpLinearSolver::Qdldl;
    let mut no_eqp_faer = no_eqp.clone();
    no_eqp_faer.qp.linear_solver = QpLinearSolver::Faer;
    vec![
        Variant {
            name: "default",
            settings: default,
        },
        Variant {
            name: "clarabel qdldl",
            settings: qdldl,
        },
        Variant {
            name: "clarabel faer",
            settings: faer,
        },
        Variant {
            name: "no shortcut, qdldl",
            settings: no_eqp_qdldl,
        },
        Variant {
            name: "no shortcut, faer",
            settings: no_eqp_faer,
        },
    ]
}

fn solve(knots: usize, settings: &SqpSettings) -> (SqpSolution, f64, f64) {
    let mut nlp = CartPole::new(knots);
    let t0 = Instant::now();
    let mut solver = SqpSolver::new(&nlp, settings.clone()).expect("valid problem");
    let setup = t0.elapsed().as_secs_f64();
    let z0 = nlp.initial_guess();
    let t1 = Instant::now();
    let sol = solver.solve(&mut nlp, &z0, None).expect("no error");
    (sol, setup, t1.elapsed().as_secs_f64())
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .and_then(|v| v.parse::<usize>().ok())
    };
    let sizes: Vec<usize> = match arg("--knots") {
        Some(k) => vec![k],
        None => vec![50, 100, 200, 400, 800, 1600],
    };
    let repeat = arg("--repeat").unwrap_or(3).max(1);
    let verbose = args.iter().any(|a| a == "--verbose");
    let only_default = args.iter().any(|a| a == "--default");
    // The Clarabel-only variants take minutes beyond 100 knots.
    let all = args.iter().any(|a| a == "--all");

    println!("cart-pole swing-up, trapezoidal collocation; median of {repeat} solves");
    println!(
        "{:>6} {:>7} {:>20} {:>18} {:>5} {:>9} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8} {:>6}",
        "knots",
        "vars",
        "variant",
        "status",
        "iter",
        "setup ms",
        "solve ms",
        "ms/iter",
        "eval",
        "qp bld",
        "clarabel",
        "faer",
        "eqp"
    );
    for &knots in &sizes {
        for mut variant in variants() {
            if only_default && variant.name != "default" {
                continue;
            }
            if !all && knots > 100 && variant.name.starts_with("no shortcut") {
                continue;
            }
            if verbose {
                variant.settings.verbosity = dircon::sqp::Verbosity::Detailed;
            }
            let mut totals = Vec::new();
            let mut last = None;
            for _ in 0..repeat {
                let (sol, setup, total) = solve(knots, &variant.settings);
                totals.push(total);
                last = Some((sol, setup));
            }
            let (sol, setup) = last.expect("repeat >= 1");
            let total = median(&mut totals);
            let t = &sol.timings;
            println!(
                "{:>6} {:>7} {:>20} {:>18} {:>5} {:>9.1} {:>9.1} {:>9.2} {:>8.1} {:>8.1} {:>8.1} {:>8.1} {:>6}",
                knots,
                5 * knots,
                variant.name,
                if sol.status.is_converged() {
                    "ok".to_string()
                } else {
                    format!("{:?}", sol.status)
                },
                sol.iterations,
                setup * 1e3,
                total * 1e3,
                total * 1e3 / sol.iterations.max(1) as f64,
                t.function_evaluation * 1e3,
                t.qp_build * 1e3,
                t.qp_solve * 1e3,
                t.linear_algebra * 1e3,
                sol.counters.eqp_steps,
            );
        }
    }
    println!();
    println!("structure sizes (grow linearly with the knots):");
    for &knots in &sizes {
        let nlp = CartPole::new(knots);
        let s = SqpSolver::new(&nlp, SqpSettings::default())
            .expect("valid")
            .qp_statistics();
        println!(
            "  {knots:>5} knots: QP {} vars x {} rows, A nnz {}, P nnz {}, KKT nnz {}, KKT factor nnz {}",
            s.qp_variables, s.qp_rows, s.qp_nnz_a, s.qp_nnz_p, s.kkt_nnz, s.kkt_factor_nnz
        );
    }
}
