//! Larger sparse problems: trajectory optimisation by direct collocation.

#[path = "../examples/support/cartpole.rs"]
mod cartpole;

use cartpole::{CartPole, DoubleIntegrator};
use dircon::sqp::{Nlp, SqpSettings, SqpSolver, SqpStatus, Verbosity};

fn settings() -> SqpSettings {
    let mut s = SqpSettings::default();
    if std::env::var("SQP_VERBOSE").is_ok() {
        s.verbosity = Verbosity::Iterations;
    }
    s
}

/// Cart-pole swing-up, 400 knots: 2,000 variables, 1,596 defect rows,
/// from straight-line guesses.
#[test]
fn cart_pole_swing_up_converges() {
    let mut nlp = CartPole::new(400);
    assert_eq!(nlp.num_variables(), 2000);
    let mut solver = SqpSolver::new(&nlp, settings()).unwrap();
    let z0 = nlp.initial_guess();
    let sol = solver.solve(&mut nlp, &z0, None).unwrap();
    assert_eq!(
        sol.status,
        SqpStatus::Converged,
        "{:?} after {}",
        sol.status,
        sol.iterations
    );
    assert!(sol.iterations <= 60, "{} iterations", sol.iterations);
    // Checked on the solution, not trusted from the status.
    assert!(
        nlp.max_defect(&sol.z) <= 1e-6,
        "defect {}",
        nlp.max_defect(&sol.z)
    );
    let u_max = (0..400).map(|k| sol.z[5 * k + 4].abs()).fold(0.0, f64::max);
    assert!(u_max <= 20.0 + 1e-9);
    // The pole ends up, the cart at 1 m.
    assert!((sol.z[5 * 399 + 1] - std::f64::consts::PI).abs() < 1e-12);
    assert!(sol.objective > 0.0 && sol.objective.is_finite());
}

/// A convex QP (linear dynamics, quadratic cost): one SQP step solves it.
#[test]
fn double_integrator_is_solved_in_one_step() {
    let mut nlp = DoubleIntegrator::new(500);
    let mut solver = SqpSolver::new(&nlp, settings()).unwrap();
    let z0 = vec![0.0; nlp.num_variables()];
    let sol = solver.solve(&mut nlp, &z0, None).unwrap();
    assert_eq!(sol.status, SqpStatus::Converged);
    assert!(sol.iterations <= 2, "{} iterations", sol.iterations);
    // The continuous optimum moves with u(t) = 6 - 12 t (cost 12); the
    // discretisation is within a fraction of a percent of it.
    assert!((sol.objective - 12.0).abs() < 0.1, "cost {}", sol.objective);
}

/// Per-iteration work grows linearly with the knots: every structure the
/// solver factors or multiplies has a number of non-zeros proportional to
/// them (timings are reported by `cargo run --release -p dircon --example
/// sqp_scaling`; a timing assertion would flake on a shared machine).
#[test]
fn qp_structures_grow_linearly_with_the_knots() {
    let stats: Vec<_> = [100, 200, 400, 800]
        .into_iter()
        .map(|knots| {
            let nlp = CartPole::new(knots);
            SqpSolver::new(&nlp, SqpSettings::default())
                .unwrap()
                .qp_statistics()
        })
        .collect();
    for pair in stats.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        for (what, x, y) in [
            ("QP rows", a.qp_rows, b.qp_rows),
            ("A nnz", a.qp_nnz_a, b.qp_nnz_a),
            ("P nnz", a.qp_nnz_p, b.qp_nnz_p),
            ("KKT nnz", a.kkt_nnz, b.kkt_nnz),
            ("KKT factor nnz", a.kkt_factor_nnz, b.kkt_factor_nnz),
        ] {
            let ratio = y as f64 / x as f64;
            assert!(
                (1.9..=2.2).contains(&ratio),
                "{what} grows by {ratio:.3} when the knots double ({x} -> {y})"
            );
        }
    }
}
