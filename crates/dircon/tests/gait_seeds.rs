//! Robustness of the planner (issue 8): from the walking guess perturbed
//! by seeds 1 to 20 (`dircon plan --seed N`), at least 18 converge to KKT
//! tolerance, each with its constraints met on the solution. About two
//! minutes in release on two cores; its own binary so that it runs beside
//! the other gait tests.

use dircon::plan::{DEFAULT_URDF, PlanOptions, plan};

#[test]
fn at_least_18_of_20_seeds_converge() {
    let mut failed = Vec::new();
    for seed in 1..=20 {
        let options = PlanOptions {
            seed: Some(seed),
            ..PlanOptions::default()
        };
        let p = plan(DEFAULT_URDF, &options).expect("a seeded gait can be attempted");
        let s = &p.summary;
        if s.converged {
            assert!(
                s.max_violation <= 1e-6,
                "seed {seed}: converged with violation {:e} in {:?}",
                s.max_violation,
                s.violated_families
            );
        } else {
            failed.push((seed, s.status.clone()));
        }
    }
    assert!(failed.len() <= 2, "did not converge: {failed:?}");
}
