//! The caller's convex stand-in for the Hessian (`Nlp::convex_hessian_values`):
//! asked for only after the Hessian at the same point and multipliers, at
//! most once an iteration, and only when an interior-point QP is solved.

use dircon::sqp::{Nlp, SqpSettings, SqpSolver};

/// `min (x0 - 2)^2 + (x1 - 1)^2` subject to `x0^2 - x1 <= 0` and
/// `x0 + x1 <= 2`: the solution is the vertex (1, 1), objective 1.
#[derive(Default)]
struct Vertex {
    /// Arguments of the last `hessian_values` call.
    last_hessian: Option<(Vec<f64>, Vec<f64>)>,
    hessian_calls: usize,
    convex_calls: usize,
    /// Convex calls whose arguments were not the last Hessian's.
    mismatched: usize,
}

impl Nlp for Vertex {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(-10.0);
        upper.fill(10.0);
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(f64::NEG_INFINITY);
        upper.copy_from_slice(&[0.0, 2.0]);
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        vec![(0, 0), (0, 1), (1, 0), (1, 1)]
    }
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        Some(vec![(0, 0), (1, 1)])
    }
    fn objective(&mut self, z: &[f64]) -> f64 {
        (z[0] - 2.0).powi(2) + (z[1] - 1.0).powi(2)
    }
    fn gradient(&mut self, z: &[f64], grad: &mut [f64]) {
        grad[0] = 2.0 * (z[0] - 2.0);
        grad[1] = 2.0 * (z[1] - 1.0);
    }
    fn constraints(&mut self, z: &[f64], c: &mut [f64]) {
        c[0] = z[0] * z[0] - z[1];
        c[1] = z[0] + z[1];
    }
    fn jacobian_values(&mut self, z: &[f64], values: &mut [f64]) {
        values.copy_from_slice(&[2.0 * z[0], -1.0, 1.0, 1.0]);
    }
    fn hessian_values(&mut self, z: &[f64], obj_factor: f64, lambda: &[f64], values: &mut [f64]) {
        self.hessian_calls += 1;
        self.last_hessian = Some((z.to_vec(), lambda.to_vec()));
        values[0] = 2.0 * obj_factor + 2.0 * lambda[0];
        values[1] = 2.0 * obj_factor;
    }
    fn convex_hessian_values(
        &mut self,
        z: &[f64],
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> bool {
        self.convex_calls += 1;
        if self.last_hessian != Some((z.to_vec(), lambda.to_vec())) {
            self.mismatched += 1;
        }
        values[0] = 2.0 * obj_factor + 2.0 * lambda[0].max(0.0);
        values[1] = 2.0 * obj_factor;
        true
    }
}

#[test]
fn the_stand_in_is_asked_for_only_where_a_qp_is_solved() {
    // From a far point: the first iterations need the interior-point QP
    // (there is no active set to guess yet), the later ones the shortcut.
    let mut nlp = Vertex::default();
    let mut solver = SqpSolver::new(&nlp, SqpSettings::default()).unwrap();
    let sol = solver.solve(&mut nlp, &[-3.0, 5.0], None).unwrap();
    assert!(sol.status.is_converged(), "{:?}", sol.status);
    assert!((sol.z[0] - 1.0).abs() < 1e-6 && (sol.z[1] - 1.0).abs() < 1e-6);
    let counters = &sol.counters;
    assert!(counters.qp_solves >= 1, "no QP was solved: {counters:?}");
    assert!(counters.eqp_steps >= 1, "no shortcut step: {counters:?}");
    assert_eq!(nlp.mismatched, 0, "stand-in asked for at other arguments");
    assert!(
        nlp.convex_calls >= 1,
        "the QPs never asked for the stand-in"
    );
    // One call per iteration that solved a QP, never one per shortcut step.
    assert!(
        nlp.convex_calls <= counters.qp_solves,
        "{} stand-ins for {} QPs",
        nlp.convex_calls,
        counters.qp_solves
    );
    assert!(nlp.convex_calls < nlp.hessian_calls);
}
