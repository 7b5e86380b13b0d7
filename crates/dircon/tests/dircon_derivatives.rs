//! The assembled constraint Jacobian and Hessian of the Lagrangian against
//! central finite differences, at random points.

mod hopper;
use dircon::sqp::Nlp;
use dircon::transcription::*;
use hopper::*;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

fn random_point(p: &Dircon, rng: &mut StdRng) -> Vec<f64> {
    let mut z = p.interpolated_guess(&[0.0, 1.0, 0.1, 0.2, 0.05], &[0.1, 0.6, -0.1, -0.2, 0.0]);
    for x in z.iter_mut() {
        *x += rng.random_range(-0.3..0.3);
    }
    // Time-step ratios stay positive.
    for &h in &p.layout.h {
        z[h] = rng.random_range(0.6..1.4);
    }
    z
}

fn dense_jacobian(nlp: &mut DirconNlp, z: &[f64]) -> nalgebra::DMatrix<f64> {
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    let s = nlp.jacobian_structure();
    let mut vals = vec![0.0; s.len()];
    nlp.jacobian_values(z, &mut vals);
    let mut j = nalgebra::DMatrix::zeros(m, n);
    for (&(r, c), v) in s.iter().zip(vals) {
        j[(r, c)] += v;
    }
    j
}

#[test]
fn jacobian_and_hessian_match_finite_differences() {
    let model = hopper();
    let problem = Dircon::new(&model, drop_and_land(4)).unwrap();
    let mut nlp = DirconNlp::new(problem);
    // The exact second derivatives for every subproblem (the default
    // gives the interior-point QPs a projection far from feasibility).
    nlp.curvature = Curvature::Exact;
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    let mut rng = StdRng::seed_from_u64(3);
    for _ in 0..3 {
        let z = random_point(&nlp.problem, &mut rng);
        let j = dense_jacobian(&mut nlp, &z);
        let h = 1e-6;
        let mut worst: f64 = 0.0;
        for c in 0..n {
            let (mut zp, mut zm) = (z.clone(), z.clone());
            zp[c] += h;
            zm[c] -= h;
            let (mut cp, mut cm) = (vec![0.0; m], vec![0.0; m]);
            nlp.constraints(&zp, &mut cp);
            nlp.constraints(&zm, &mut cm);
            for r in 0..m {
                let fd = (cp[r] - cm[r]) / (2.0 * h);
                let err = (fd - j[(r, c)]).abs() / (1.0 + fd.abs());
                if err > worst {
                    worst = err;
                }
                assert!(
                    err < 1e-6,
                    "d {} / d {}: {} vs fd {}",
                    nlp.constraint_name(r).unwrap(),
                    nlp.variable_name(c).unwrap(),
                    j[(r, c)],
                    fd
                );
            }
        }
        eprintln!("jacobian: worst relative error {worst:.1e}");

        // Hessian of sigma f + mu^T c against differences of its gradient.
        let mu: Vec<f64> = (0..m).map(|_| rng.random_range(-2.0..2.0)).collect();
        let columns: Vec<usize> = (0..n).collect();
        let worst = check_hessian_columns(&mut nlp, &z, 0.7, &mu, &columns);
        eprintln!("hessian: worst relative error {worst:.1e}");
    }
}

/// The planar biped's dynamics and collocation blocks take more seeds than
/// one dual pass holds, so their velocity curvature comes from the closed
/// form of `dynamics::rnea_velocity_hessian` (the hopper's fit one pass):
/// the Hessian's columns of one knot's positions and velocities, which
/// those blocks read, against differences of the Lagrangian's gradient.
#[test]
fn the_bipeds_velocity_curvature_matches_finite_differences() {
    use dircon::gait::*;
    let model = planar_model(include_str!("../../../models/biped.urdf")).unwrap();
    let gait = GaitProblem::new(&model, GaitKind::Symmetric, GaitConfig::default()).unwrap();
    let problem = Dircon::new(&model, gait.spec.clone()).unwrap();
    let mut z = gait.walking_guess(&model, &problem).unwrap();
    let mut rng = StdRng::seed_from_u64(8);
    for x in z.iter_mut() {
        *x += rng.random_range(-0.05..0.05);
    }
    let mut nlp = DirconNlp::new(problem);
    nlp.curvature = Curvature::Exact;
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    let mu: Vec<f64> = (0..m).map(|_| rng.random_range(-2.0..2.0)).collect();
    let columns: Vec<usize> = (0..n)
        .filter(|&c| {
            let name = nlp.variable_name(c).unwrap();
            name.starts_with("q[mode 1][knot 4]") || name.starts_with("v[mode 1][knot 4]")
        })
        .collect();
    assert_eq!(columns.len(), 18);
    let worst = check_hessian_columns(&mut nlp, &z, 0.0, &mu, &columns);
    eprintln!("biped hessian: worst relative error {worst:.1e}");
}

/// The gradient of the Lagrangian `sigma f + mu^T c` at `z`.
fn lagrangian_gradient(nlp: &mut DirconNlp, z: &[f64], sigma: f64, mu: &[f64]) -> Vec<f64> {
    let mut g = vec![0.0; nlp.num_variables()];
    nlp.gradient(z, &mut g);
    g.iter_mut().for_each(|x| *x *= sigma);
    let jac = nlp.jacobian_structure();
    let mut values = vec![0.0; jac.len()];
    nlp.jacobian_values(z, &mut values);
    for (&(r, c), v) in jac.iter().zip(&values) {
        g[c] += v * mu[r];
    }
    g
}

/// Asserts that `columns` of the Hessian of the Lagrangian at `(z, sigma,
/// mu)` match central differences of its gradient to 1e-5 (relative to
/// one plus the difference); returns the worst error.
fn check_hessian_columns(
    nlp: &mut DirconNlp,
    z: &[f64],
    sigma: f64,
    mu: &[f64],
    columns: &[usize],
) -> f64 {
    let n = nlp.num_variables();
    let s = nlp.hessian_structure().unwrap();
    let mut vals = vec![0.0; s.len()];
    nlp.hessian_values(z, sigma, mu, &mut vals);
    let mut hess = nalgebra::DMatrix::<f64>::zeros(n, n);
    for (&(r, c), v) in s.iter().zip(vals) {
        hess[(r, c)] += v;
        if r != c {
            hess[(c, r)] += v;
        }
    }
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    for &c in columns {
        let (mut zp, mut zm) = (z.to_vec(), z.to_vec());
        zp[c] += h;
        zm[c] -= h;
        let gp = lagrangian_gradient(nlp, &zp, sigma, mu);
        let gm = lagrangian_gradient(nlp, &zm, sigma, mu);
        for r in 0..n {
            let fd = (gp[r] - gm[r]) / (2.0 * h);
            let err = (fd - hess[(r, c)]).abs() / (1.0 + fd.abs());
            worst = worst.max(err);
            assert!(
                err < 1e-5,
                "H[{}, {}]: {} vs fd {}",
                nlp.variable_name(r).unwrap(),
                nlp.variable_name(c).unwrap(),
                hess[(r, c)],
                fd
            );
        }
    }
    worst
}

/// The Hessian values at `(z, mu)` under `curvature`, and the convex
/// stand-in that follows them, if any.
fn hessians(
    nlp: &mut DirconNlp,
    curvature: Curvature,
    z: &[f64],
    mu: &[f64],
) -> (Vec<f64>, Option<Vec<f64>>) {
    nlp.curvature = curvature;
    let len = nlp.hessian_structure().unwrap().len();
    let mut exact = vec![0.0; len];
    nlp.hessian_values(z, 0.7, mu, &mut exact);
    let mut convex = vec![0.0; len];
    let given = nlp.convex_hessian_values(z, 0.7, mu, &mut convex);
    (exact, given.then_some(convex))
}

#[test]
fn adaptive_curvature_gives_the_hessian_and_far_from_feasibility_a_projection() {
    let model = hopper();
    let mut nlp = DirconNlp::new(Dircon::new(&model, drop_and_land(4)).unwrap());
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    let mut rng = StdRng::seed_from_u64(5);
    let z = random_point(&nlp.problem, &mut rng);
    let mu: Vec<f64> = (0..m).map(|_| rng.random_range(-2.0..2.0)).collect();
    let far = Curvature::Adaptive {
        threshold: 1e-2,
        objective_only_above: 1e9,
    };
    let (exact, none) = hessians(&mut nlp, Curvature::Exact, &z, &mu);
    assert!(none.is_none(), "exact curvature has no stand-in");
    let (projected, none) = hessians(&mut nlp, Curvature::BlockProjected, &z, &mu);
    assert!(none.is_none(), "projected curvature is its own stand-in");
    let (adaptive, stand_in) = hessians(&mut nlp, far, &z, &mu);
    assert_eq!(adaptive, exact, "the shortcut gets the exact Hessian");
    let stand_in = stand_in.expect("a random point is far from feasible");
    assert_eq!(stand_in, projected, "the QPs get the block projection");
    assert_ne!(stand_in, exact);
    // A stand-in asked for at other multipliers is found afresh.
    let mu2: Vec<f64> = mu.iter().map(|v| -0.5 * v).collect();
    let (projected2, _) = hessians(&mut nlp, Curvature::BlockProjected, &z, &mu2);
    nlp.curvature = far;
    let mut again = vec![0.0; stand_in.len()];
    assert!(nlp.convex_hessian_values(&z, 0.7, &mu2, &mut again));
    assert_eq!(again, projected2);
    // The constraints' part is positive semidefinite, a sum of projected
    // blocks (the objective's effort term h u^2 is not convex, and stays).
    let mut constraints_part = vec![0.0; stand_in.len()];
    assert!(nlp.convex_hessian_values(&z, 0.0, &mu, &mut constraints_part));
    let mut dense = nalgebra::DMatrix::<f64>::zeros(n, n);
    for (&(r, c), v) in nlp
        .hessian_structure()
        .unwrap()
        .iter()
        .zip(&constraints_part)
    {
        dense[(r, c)] += v;
        if r != c {
            dense[(c, r)] += v;
        }
    }
    let eig = nalgebra::SymmetricEigen::new(dense.clone());
    let scale = dense.abs().max();
    assert!(
        eig.eigenvalues.min() > -1e-9 * scale,
        "{}",
        eig.eigenvalues.min()
    );
    // Once every block nearly holds, the QPs get the Hessian too.
    let near = Curvature::Adaptive {
        threshold: 1e9,
        objective_only_above: 1e9,
    };
    let (_, none) = hessians(&mut nlp, near, &z, &mu);
    assert!(none.is_none());
}

#[test]
fn far_from_feasibility_the_adaptive_curvature_is_the_objectives_alone() {
    let model = hopper();
    let mut nlp = DirconNlp::new(Dircon::new(&model, drop_and_land(4)).unwrap());
    let m = nlp.num_constraints();
    let mut rng = StdRng::seed_from_u64(7);
    let z = random_point(&nlp.problem, &mut rng);
    let mu: Vec<f64> = (0..m).map(|_| rng.random_range(-2.0..2.0)).collect();
    let (objective, _) = hessians(&mut nlp, Curvature::ObjectiveOnly, &z, &mu);
    let (exact, _) = hessians(&mut nlp, Curvature::Exact, &z, &mu);
    assert_ne!(objective, exact, "the constraints have curvature here");
    let staged = Curvature::Adaptive {
        threshold: 1e-2,
        objective_only_above: 1e-1,
    };
    let (far, stand_in) = hessians(&mut nlp, staged, &z, &mu);
    assert_eq!(far, objective, "every subproblem gets the objective's");
    assert!(stand_in.is_none(), "and the QPs no other");
}
