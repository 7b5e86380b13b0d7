//! Everything that is not a clean convergence: infeasible problems, NaNs,
//! bad input at the door, limits, warm starts, logging.

mod common;

use std::io::Write;
use std::sync::{Arc, Mutex};

use common::{AdNlp, DenseProblem, Scalar};
use dircon::sqp::{
    Callback, HessianMode, Nlp, SqpError, SqpSettings, SqpSolver, SqpStatus, Verbosity, WarmStart,
};

const INF: f64 = f64::INFINITY;

/// The unit disk and the half-plane `z0 + z1 >= 3`: no common point.  The
/// violation is stationary at (1/sqrt 2, 1/sqrt 2), where it is 3 - sqrt 2.
struct DiskAndHalfPlane;

impl DenseProblem for DiskAndHalfPlane {
    fn n(&self) -> usize {
        2
    }
    fn m(&self) -> usize {
        2
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-INF; 2], vec![INF; 2])
    }
    fn constraint_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-INF, 3.0], vec![1.0, INF])
    }
    fn f<T: Scalar>(&self, x: &[T]) -> T {
        x[0] * x[0] + x[1]
    }
    fn c<T: Scalar>(&self, x: &[T]) -> Vec<T> {
        vec![x[0] * x[0] + x[1] * x[1], x[0] + x[1]]
    }
}

/// `z0^2 + 1 = 0` besides a harmless equality: infeasible at any point, and
/// stationary for the violation at z0 = 0.
struct NoRoot;

impl DenseProblem for NoRoot {
    fn n(&self) -> usize {
        2
    }
    fn m(&self) -> usize {
        2
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-INF; 2], vec![INF; 2])
    }
    fn constraint_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0, 1.0], vec![0.0, 1.0])
    }
    fn f<T: Scalar>(&self, x: &[T]) -> T {
        x[1] * x[1]
    }
    fn c<T: Scalar>(&self, x: &[T]) -> Vec<T> {
        vec![x[0] * x[0] + 1.0, x[1] + x[0]]
    }
}

/// The parabola `z1 = z0^2` in the box `[-3, 3] x [1, 5]`, nearest to
/// (1, 1), from (0.1, 1): there the linearisation `0.99 - 0.2 d0 + d1 = 0`
/// needs `d0 >= 4.95`, past the box, so the first QP is inconsistent,
/// though the problem is not (its solution is (1, 1)).
struct SteepParabola;

impl DenseProblem for SteepParabola {
    fn n(&self) -> usize {
        2
    }
    fn m(&self) -> usize {
        1
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-3.0, 1.0], vec![3.0, 5.0])
    }
    fn constraint_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0], vec![0.0])
    }
    fn f<T: Scalar>(&self, x: &[T]) -> T {
        let (a, b) = (x[0] - 1.0, x[1] - 1.0);
        a * a + b * b
    }
    fn c<T: Scalar>(&self, x: &[T]) -> Vec<T> {
        vec![x[1] - x[0] * x[0]]
    }
}

/// Names its rows, as the DIRCON layer will.
struct Named<D: DenseProblem>(AdNlp<D>);

impl<D: DenseProblem> Nlp for Named<D> {
    fn num_variables(&self) -> usize {
        self.0.num_variables()
    }
    fn num_constraints(&self) -> usize {
        self.0.num_constraints()
    }
    fn variable_bounds(&self, l: &mut [f64], u: &mut [f64]) {
        self.0.variable_bounds(l, u)
    }
    fn constraint_bounds(&self, l: &mut [f64], u: &mut [f64]) {
        self.0.constraint_bounds(l, u)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.0.jacobian_structure()
    }
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        self.0.hessian_structure()
    }
    fn objective(&mut self, z: &[f64]) -> f64 {
        self.0.objective(z)
    }
    fn gradient(&mut self, z: &[f64], g: &mut [f64]) {
        self.0.gradient(z, g)
    }
    fn constraints(&mut self, z: &[f64], c: &mut [f64]) {
        self.0.constraints(z, c)
    }
    fn jacobian_values(&mut self, z: &[f64], v: &mut [f64]) {
        self.0.jacobian_values(z, v)
    }
    fn hessian_values(&mut self, z: &[f64], s: f64, l: &[f64], v: &mut [f64]) {
        self.0.hessian_values(z, s, l, v)
    }
    fn constraint_name(&self, i: usize) -> Option<String> {
        Some(format!("collocation[mode 1][knot {i}]"))
    }
    fn variable_name(&self, j: usize) -> Option<String> {
        Some(format!("q[{j}]"))
    }
}

fn quiet() -> SqpSettings {
    let mut s = SqpSettings::default();
    if std::env::var("SQP_VERBOSE").is_ok() {
        s.verbosity = Verbosity::Detailed;
    }
    s
}

#[test]
fn infeasible_problem_ends_locally_infeasible_and_names_the_rows() {
    let mut nlp = Named(AdNlp::new(DiskAndHalfPlane));
    let mut solver = SqpSolver::new(&nlp, quiet()).unwrap();
    let sol = solver.solve(&mut nlp, &[0.5, 0.5], None).unwrap();
    assert_eq!(
        sol.status,
        SqpStatus::LocalInfeasibility,
        "{:?}",
        sol.status
    );
    assert!(!sol.status.is_converged());
    // The stationary point of the violation.
    let r = 0.5f64.sqrt();
    assert!(
        (sol.z[0] - r).abs() < 1e-3 && (sol.z[1] - r).abs() < 1e-3,
        "z = {:?}",
        sol.z
    );
    let report = sol.infeasibility.expect("a report");
    assert!(!report.violated.is_empty());
    assert!((report.total_violation - (3.0 - 2f64.sqrt())).abs() < 1e-3);
    let text = report.to_string();
    assert!(text.contains("collocation[mode 1][knot"), "{text}");
}

#[test]
fn an_inconsistent_linearisation_is_left_by_an_elastic_step() {
    let mut nlp = AdNlp::new(SteepParabola);
    let mut solver = SqpSolver::new(&nlp, quiet()).unwrap();
    let sol = solver.solve(&mut nlp, &[0.1, 1.0], None).unwrap();
    assert_eq!(sol.status, SqpStatus::Converged, "{:?}", sol.counters);
    assert!((sol.z[0] - 1.0).abs() < 1e-6 && (sol.z[1] - 1.0).abs() < 1e-6);
    assert!(sol.counters.elastic_solves >= 1, "{:?}", sol.counters);
    // Its elastic step removes more than the steering fraction (a tenth)
    // of the whole violation, so the best possible reduction, the
    // feasibility QP's, is never needed.
    assert_eq!(sol.counters.feasibility_solves, 0, "{:?}", sol.counters);
}

#[test]
fn unsatisfiable_equality_is_reported_with_its_name() {
    let mut nlp = Named(AdNlp::new(NoRoot));
    let mut solver = SqpSolver::new(&nlp, quiet()).unwrap();
    let sol = solver.solve(&mut nlp, &[0.3, 2.0], None).unwrap();
    assert_eq!(sol.status, SqpStatus::LocalInfeasibility);
    let report = sol.infeasibility.unwrap();
    assert_eq!(report.violated.len(), 1, "{report}");
    assert_eq!(report.violated[0].index, 0);
    assert_eq!(
        report.violated[0].name.as_deref(),
        Some("collocation[mode 1][knot 0]")
    );
    assert!((report.violated[0].violation - 1.0).abs() < 1e-6);
}

/// A problem that returns a non-finite value from one callback, at one
/// entry, from its `after`-th call on.
struct Poisoned {
    inner: Named<DiskAndHalfPlaneFeasible>,
    callback: Callback,
    index: usize,
    after: usize,
    calls: usize,
    value: f64,
}

/// A feasible variant: Rosenbrock's function on the disk of radius 3 and
/// the half-plane `z0 + z1 >= 3` (active at the solution).
struct DiskAndHalfPlaneFeasible;

impl DenseProblem for DiskAndHalfPlaneFeasible {
    fn n(&self) -> usize {
        2
    }
    fn m(&self) -> usize {
        2
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-INF; 2], vec![INF; 2])
    }
    fn constraint_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-INF, 3.0], vec![9.0, INF])
    }
    fn f<T: Scalar>(&self, x: &[T]) -> T {
        let a = x[1] - x[0] * x[0];
        a * a * 100.0 + (-x[0] + 1.0) * (-x[0] + 1.0)
    }
    fn c<T: Scalar>(&self, x: &[T]) -> Vec<T> {
        vec![x[0] * x[0] + x[1] * x[1], x[0] + x[1]]
    }
}

impl Poisoned {
    fn new(callback: Callback, index: usize, after: usize, value: f64) -> Self {
        Self {
            inner: Named(AdNlp::new(DiskAndHalfPlaneFeasible)),
            callback,
            index,
            after,
            calls: 0,
            value,
        }
    }
    fn poison(&mut self, which: Callback, out: &mut [f64]) {
        if which == self.callback {
            self.calls += 1;
            if self.calls > self.after {
                out[self.index] = self.value;
            }
        }
    }
}

impl Nlp for Poisoned {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn variable_bounds(&self, l: &mut [f64], u: &mut [f64]) {
        self.inner.variable_bounds(l, u)
    }
    fn constraint_bounds(&self, l: &mut [f64], u: &mut [f64]) {
        self.inner.constraint_bounds(l, u)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.inner.jacobian_structure()
    }
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        self.inner.hessian_structure()
    }
    fn objective(&mut self, z: &[f64]) -> f64 {
        let mut f = [self.inner.objective(z)];
        self.poison(Callback::Objective, &mut f);
        f[0]
    }
    fn gradient(&mut self, z: &[f64], g: &mut [f64]) {
        self.inner.gradient(z, g);
        self.poison(Callback::Gradient, g);
    }
    fn constraints(&mut self, z: &[f64], c: &mut [f64]) {
        self.inner.constraints(z, c);
        self.poison(Callback::Constraints, c);
    }
    fn jacobian_values(&mut self, z: &[f64], v: &mut [f64]) {
        self.inner.jacobian_values(z, v);
        self.poison(Callback::Jacobian, v);
    }
    fn hessian_values(&mut self, z: &[f64], s: f64, l: &[f64], v: &mut [f64]) {
        self.inner.hessian_values(z, s, l, v);
        self.poison(Callback::Hessian, v);
    }
    fn constraint_name(&self, i: usize) -> Option<String> {
        self.inner.constraint_name(i)
    }
    fn variable_name(&self, j: usize) -> Option<String> {
        self.inner.variable_name(j)
    }
}

#[test]
fn the_unpoisoned_problem_converges() {
    let mut nlp = Poisoned::new(Callback::Objective, 0, usize::MAX, f64::NAN);
    let mut solver = SqpSolver::new(&nlp, quiet()).unwrap();
    let sol = solver.solve(&mut nlp, &[1.0, 1.0], None).unwrap();
    assert_eq!(sol.status, SqpStatus::Converged);
}

#[test]
fn non_finite_values_name_their_callback_and_entry() {
    let cases = [
        (Callback::Objective, 0, 3, f64::NAN, ""),
        (Callback::Gradient, 1, 2, f64::INFINITY, "variable 1 `q[1]`"),
        (
            Callback::Constraints,
            1,
            2,
            f64::NAN,
            "constraint 1 `collocation[mode 1][knot 1]`",
        ),
        // Dense Jacobian, row-major: entry 2 is (row 1, column 0).
        (
            Callback::Jacobian,
            2,
            1,
            f64::NEG_INFINITY,
            "(row 1 `collocation[mode 1][knot 1]`, column 0 `q[0]`)",
        ),
        // Lower triangle: entry 1 is (1, 0).
        (
            Callback::Hessian,
            1,
            1,
            f64::NAN,
            "(row 1 `q[1]`, column 0 `q[0]`)",
        ),
    ];
    for (callback, index, after, value, location) in cases {
        let mut nlp = Poisoned::new(callback, index, after, value);
        let mut solver = SqpSolver::new(&nlp, quiet()).unwrap();
        let err = solver.solve(&mut nlp, &[1.0, 1.0], None).unwrap_err();
        let SqpError::NonFinite {
            callback: cb,
            index: ix,
            ..
        } = &err
        else {
            panic!("expected NonFinite, got {err}");
        };
        assert_eq!((*cb, *ix), (callback, index));
        let text = err.to_string();
        assert!(text.contains(&callback.to_string()), "{text}");
        assert!(text.contains(location), "{text} should contain {location}");
    }
}

#[test]
fn bad_input_is_refused_at_the_door() {
    let nlp = AdNlp::new(DiskAndHalfPlaneFeasible);
    let mut solver = SqpSolver::new(&nlp, SqpSettings::default()).unwrap();
    let mut nlp = nlp;
    // Wrong length of z0.
    let err = solver.solve(&mut nlp, &[1.0], None).unwrap_err();
    assert!(
        matches!(
            err,
            SqpError::DimensionMismatch {
                expected: 2,
                got: 1,
                ..
            }
        ),
        "{err}"
    );
    // NaN in z0.
    let err = solver.solve(&mut nlp, &[1.0, f64::NAN], None).unwrap_err();
    assert!(
        matches!(err, SqpError::NonFiniteInput { index: 1, .. }),
        "{err}"
    );
    // Wrong warm-start lengths.
    let warm = WarmStart {
        constraint_multipliers: &[0.0],
        bound_multipliers: &[0.0, 0.0],
        scaling: None,
    };
    let err = solver.solve(&mut nlp, &[1.0, 1.0], Some(warm)).unwrap_err();
    assert!(matches!(err, SqpError::DimensionMismatch { .. }), "{err}");

    // Bounds with lower > upper, NaN bounds, and an infinite bound on the wrong side.
    struct BadBounds(f64, f64);
    impl Nlp for BadBounds {
        fn num_variables(&self) -> usize {
            1
        }
        fn num_constraints(&self) -> usize {
            0
        }
        fn variable_bounds(&self, l: &mut [f64], u: &mut [f64]) {
            l[0] = self.0;
            u[0] = self.1;
        }
        fn constraint_bounds(&self, _: &mut [f64], _: &mut [f64]) {}
        fn jacobian_structure(&self) -> Vec<(usize, usize)> {
            vec![]
        }
        fn objective(&mut self, z: &[f64]) -> f64 {
            z[0] * z[0]
        }
        fn gradient(&mut self, z: &[f64], g: &mut [f64]) {
            g[0] = 2.0 * z[0];
        }
        fn constraints(&mut self, _: &[f64], _: &mut [f64]) {}
        fn jacobian_values(&mut self, _: &[f64], _: &mut [f64]) {}
        fn variable_name(&self, _: usize) -> Option<String> {
            Some("knee".into())
        }
    }
    for (lo, up) in [(1.0, 0.0), (f64::NAN, 1.0), (INF, INF), (-INF, -INF)] {
        let err = SqpSolver::new(&BadBounds(lo, up), SqpSettings::default())
            .err()
            .unwrap_or_else(|| panic!("bounds [{lo}, {up}] accepted"));
        assert!(
            matches!(err, SqpError::InvalidBounds { index: 0, .. }),
            "{err}"
        );
        assert!(err.to_string().contains("knee"), "{err}");
    }

    // Pattern entries out of range.
    struct BadPattern(bool);
    impl Nlp for BadPattern {
        fn num_variables(&self) -> usize {
            2
        }
        fn num_constraints(&self) -> usize {
            1
        }
        fn variable_bounds(&self, _: &mut [f64], _: &mut [f64]) {}
        fn constraint_bounds(&self, l: &mut [f64], u: &mut [f64]) {
            l[0] = 0.0;
            u[0] = 0.0;
        }
        fn jacobian_structure(&self) -> Vec<(usize, usize)> {
            if self.0 {
                vec![(0, 0), (1, 1)]
            } else {
                vec![(0, 0)]
            }
        }
        fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
            if self.0 {
                Some(vec![(0, 0)])
            } else {
                Some(vec![(0, 2)])
            }
        }
        fn objective(&mut self, _: &[f64]) -> f64 {
            0.0
        }
        fn gradient(&mut self, _: &[f64], g: &mut [f64]) {
            g.fill(0.0)
        }
        fn constraints(&mut self, _: &[f64], c: &mut [f64]) {
            c.fill(0.0)
        }
        fn jacobian_values(&mut self, _: &[f64], v: &mut [f64]) {
            v.fill(1.0)
        }
    }
    let err = SqpSolver::new(&BadPattern(true), SqpSettings::default())
        .err()
        .unwrap();
    assert!(
        matches!(
            err,
            SqpError::PatternOutOfRange {
                pattern: "Jacobian",
                entry: 1,
                row: 1,
                ..
            }
        ),
        "{err}"
    );
    let err = SqpSolver::new(&BadPattern(false), SqpSettings::default())
        .err()
        .unwrap();
    assert!(
        matches!(
            err,
            SqpError::PatternOutOfRange {
                pattern: "Hessian",
                col: 2,
                ..
            }
        ),
        "{err}"
    );

    // Settings: each bad one refused by name.
    let refused = |bad: SqpSettings| -> String {
        match SqpSolver::new(&AdNlp::new(DiskAndHalfPlaneFeasible), bad).err() {
            Some(SqpError::InvalidSettings { name, .. }) => name.to_string(),
            other => panic!("not refused as an invalid setting: {other:?}"),
        }
    };
    let bad = SqpSettings {
        tol_dual: -1.0,
        ..SqpSettings::default()
    };
    assert_eq!(refused(bad), "tol_dual");
    let mut bad = SqpSettings::default();
    bad.qp.refine_below_tol = f64::NAN;
    assert_eq!(refused(bad), "qp.refine_below_tol");
    for shift_decrease in [0.0, 1.0] {
        let mut bad = SqpSettings::default();
        bad.eqp.shift_decrease = shift_decrease;
        assert_eq!(refused(bad), "eqp.shift_decrease");
    }
    let mut no_hessian = AdNlp::new(DiskAndHalfPlaneFeasible);
    no_hessian.with_hessian = false;
    let exact = SqpSettings {
        hessian: HessianMode::Exact,
        ..SqpSettings::default()
    };
    let err = SqpSolver::new(&no_hessian, exact).err().unwrap();
    assert!(
        matches!(
            err,
            SqpError::InvalidSettings {
                name: "hessian",
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn a_changed_structure_is_refused() {
    let nlp = AdNlp::new(DiskAndHalfPlaneFeasible);
    let mut solver = SqpSolver::new(&nlp, SqpSettings::default()).unwrap();
    let mut other = AdNlp::new(NoRoot);
    other.with_hessian = false;
    let err = solver.solve(&mut other, &[1.0, 1.0], None).unwrap_err();
    assert!(matches!(err, SqpError::StructureChanged(_)), "{err}");
}

#[test]
fn iteration_and_time_limits_end_the_solve() {
    let mut nlp = AdNlp::new(DiskAndHalfPlaneFeasible);
    let one = SqpSettings {
        max_iter: 1,
        ..SqpSettings::default()
    };
    let mut solver = SqpSolver::new(&nlp, one).unwrap();
    let sol = solver.solve(&mut nlp, &[3.0, -4.0], None).unwrap();
    assert_eq!(sol.status, SqpStatus::MaxIterations);
    assert_eq!(sol.iterations, 1);

    let no_time = SqpSettings {
        time_limit: 1e-12,
        ..SqpSettings::default()
    };
    let mut solver = SqpSolver::new(&nlp, no_time).unwrap();
    let sol = solver.solve(&mut nlp, &[3.0, -4.0], None).unwrap();
    assert_eq!(sol.status, SqpStatus::MaxTime);
}

#[test]
fn warm_start_from_a_solution_needs_no_iteration() {
    let mut nlp = AdNlp::new(DiskAndHalfPlaneFeasible);
    let mut solver = SqpSolver::new(&nlp, quiet()).unwrap();
    let cold = solver.solve(&mut nlp, &[3.0, -4.0], None).unwrap();
    assert_eq!(cold.status, SqpStatus::Converged);
    assert!(cold.iterations > 2);
    // With the earlier scaling the point is already converged.
    let warm = WarmStart {
        constraint_multipliers: &cold.constraint_multipliers,
        bound_multipliers: &cold.bound_multipliers,
        scaling: Some(&cold.scaling),
    };
    let again = solver.solve(&mut nlp, &cold.z, Some(warm)).unwrap();
    assert_eq!(again.status, SqpStatus::Converged);
    assert_eq!(again.iterations, 0, "{:?}", again.history);
    // Rescaled at the solution (where the gradient is small, so no scaling)
    // the tolerance is stricter; one or two steps reach it.
    let warm = WarmStart {
        scaling: None,
        ..warm
    };
    let again = solver.solve(&mut nlp, &cold.z, Some(warm)).unwrap();
    assert_eq!(again.status, SqpStatus::Converged);
    assert!(again.iterations <= 2, "{:?}", again.history);
    // Multipliers satisfy the documented sign convention: the half-plane
    // row is held at its lower bound, so its multiplier is negative.
    assert!(cold.constraint_multipliers[1] < 0.0);
}

/// A `Write` that appends to a shared buffer.
#[derive(Clone, Default)]
struct Shared(Arc<Mutex<Vec<u8>>>);

impl Write for Shared {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.lock().unwrap().extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn the_iteration_log_follows_the_verbosity() {
    let mut nlp = AdNlp::new(DiskAndHalfPlaneFeasible);
    for (verbosity, expect_table, expect_summary) in [
        (Verbosity::Quiet, false, false),
        (Verbosity::Summary, false, true),
        (Verbosity::Iterations, true, true),
    ] {
        let settings = SqpSettings {
            verbosity,
            ..SqpSettings::default()
        };
        let mut solver = SqpSolver::new(&nlp, settings).unwrap();
        let buffer = Shared::default();
        solver.set_log_writer(Box::new(buffer.clone()));
        let sol = solver.solve(&mut nlp, &[3.0, -4.0], None).unwrap();
        let text = String::from_utf8(buffer.0.lock().unwrap().clone()).unwrap();
        assert_eq!(
            text.contains("inf_pr"),
            expect_table,
            "{verbosity:?}: {text}"
        );
        assert_eq!(
            text.contains("SQP status: converged"),
            expect_summary,
            "{verbosity:?}: {text}"
        );
        // The history is data at every verbosity.
        assert_eq!(sol.history.len(), sol.iterations + 1);
        assert_eq!(sol.history[0].iter, 0);
    }
}

/// The parabola `z1 = z0^2` with `|z0| <= 1/2` and `z1 >= 1`: no common
/// point, and every linearisation inconsistent (it asks for
/// `(z0 + d0)^2 - d0^2 >= 1`).
struct ParabolaOutOfBox;

impl DenseProblem for ParabolaOutOfBox {
    fn n(&self) -> usize {
        2
    }
    fn m(&self) -> usize {
        1
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-0.5, 1.0], vec![0.5, 5.0])
    }
    fn constraint_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0], vec![0.0])
    }
    fn f<T: Scalar>(&self, x: &[T]) -> T {
        x[0] * x[0] + x[1] * x[1]
    }
    fn c<T: Scalar>(&self, x: &[T]) -> Vec<T> {
        vec![x[1] - x[0] * x[0]]
    }
}

#[test]
fn after_two_inconsistent_linearisations_the_elastic_qp_comes_first() {
    let mut nlp = AdNlp::new(ParabolaOutOfBox);
    let mut solver = SqpSolver::new(&nlp, quiet()).unwrap();
    let sol = solver.solve(&mut nlp, &[0.1, 4.0], None).unwrap();
    assert_eq!(
        sol.status,
        SqpStatus::LocalInfeasibility,
        "{:?}",
        sol.status
    );
    // The stationary point of the violation: the box's corner.
    assert!((sol.z[0].abs() - 0.5).abs() < 1e-5 && (sol.z[1] - 1.0).abs() < 1e-9);
    // Three elastic steps (iterations 0, 1 and the last); the Clarabel QP
    // that would only find the linearisation inconsistent again is tried
    // in the first two and skipped in the third (it was 3 of 3).
    assert_eq!(sol.iterations, 2, "{:?}", sol.counters);
    assert_eq!(sol.counters.qp_solves, 2, "{:?}", sol.counters);
    assert_eq!(sol.counters.eqp_fallbacks, 1, "{:?}", sol.counters);
}
