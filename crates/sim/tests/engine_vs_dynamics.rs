//! The engine against our own dynamics: released from the same state with
//! zero torque and no ground, rapier's multibody follows an RK4
//! integration of `dynamics::aba` (step 0.1 ms, whose own error is far
//! below what is checked here) for one second.
//!
//! Rapier integrates with semi-implicit Euler in f32, so its error is
//! first order in the step (its default 4 solver substeps per step make
//! the integration step a quarter of the physics step).  Measured from a
//! state that swings every joint (the largest travels 3 rad in the
//! second): with the base fixed, max position error 6.3e-3 rad at a 1 ms
//! step and 1.2e-3 rad at 0.2 ms (5 times less for a 5 times smaller step:
//! first order), 2.6e-2 rad at 1 ms with one substep (the real-time
//! settings behind simulated drivers, `SimConfig::real_time`: 4 times the
//! error for a 4 times longer integration step); the planar root in free
//! flight, 6.4e-4 rad at 0.5 ms.  The tolerances are these with a margin
//! of 2.5.  They have teeth: one shank 1 % heavier in
//! the engine than in the reference gives 1.1e-2 rad at 0.2 ms, four times
//! the tolerance (`a_one_percent_mass_error_fails_the_check`).

mod common;

use common::{URDF, rk4_free};
use dynamics::RootJoint;
use sim::{BuildOptions, PhysicsModel};

/// Rapier's solver iterations (substeps) per step: its default, as the
/// offline simulation runs.
const ITERATIONS: usize = 4;

/// Runs the engine from (q0, v0) for `duration` at step `dt` with
/// `iterations` solver iterations, zero torque.
fn engine(
    urdf: &str,
    options: &BuildOptions,
    q0: &[f64],
    v0: &[f64],
    (dt, iterations): (f64, usize),
    duration: f64,
) -> (Vec<f64>, Vec<f64>) {
    let mut p = PhysicsModel::build(urdf, options).unwrap();
    p.world_mut().integration_parameters.num_solver_iterations = iterations;
    p.set_state(q0, v0).unwrap();
    let zero = vec![0.0; q0.len()];
    for _ in 0..(duration / dt).round() as usize {
        p.set_joint_forces(&zero).unwrap();
        p.step(dt);
    }
    (p.positions(), p.velocities())
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Position and velocity tolerances at 1 ms and 0.2 ms steps.
const TOL_1MS: (f64, f64) = (1.5e-2, 4e-2);
const TOL_02MS: (f64, f64) = (3e-3, 8e-3);
/// At 1 ms with one solver iteration (`SimConfig::real_time`).
const TOL_RT: (f64, f64) = (6.5e-2, 1.6e-1);

/// A state that moves every joint, asymmetric between the legs.
fn state(n: usize) -> (Vec<f64>, Vec<f64>) {
    let q = (0..n)
        .map(|i| 0.15 * ((i * 7 % 5) as f64 - 2.0) + 0.05)
        .collect();
    let v = (0..n).map(|i| 0.8 * ((i * 3 % 4) as f64 - 1.5)).collect();
    (q, v)
}

/// Max position and velocity errors of the engine (built from `urdf`,
/// stepping `step`: the step and the solver iterations) against ABA on the
/// reference URDF, after one second.
fn errors(urdf: &str, options: &BuildOptions, step: (f64, usize)) -> (f64, f64) {
    let model = dynamics::build_model(URDF, options.root, &options.locks).unwrap();
    let (q0, v0) = state(model.nv);
    let (q_ref, v_ref) = rk4_free(&model, &q0, &v0, 1e-4, 1.0);
    let (q, v) = engine(urdf, options, &q0, &v0, step, 1.0);
    let (eq, ev) = (
        max_abs_diff(&q, q_ref.as_slice()),
        max_abs_diff(&v, v_ref.as_slice()),
    );
    let travel = max_abs_diff(&q0, q_ref.as_slice());
    println!(
        "{:?} root, step {step:?}: max |q - q_aba| = {eq:.2e} rad, max |v - v_aba| = {ev:.2e} \
         rad/s (largest joint travel {travel:.2} rad)",
        options.root
    );
    assert!(travel > 0.3, "the state must move: travel {travel}");
    (eq, ev)
}

fn check(options: &BuildOptions, step: (f64, usize), tol_q: f64, tol_v: f64) {
    let (eq, ev) = errors(URDF, options, step);
    assert!(eq < tol_q, "position error {eq:.2e} >= {tol_q:e}");
    assert!(ev < tol_v, "velocity error {ev:.2e} >= {tol_v:e}");
}

fn fixed() -> BuildOptions {
    BuildOptions {
        root: RootJoint::Fixed,
        joint_limits: false,
        ..Default::default()
    }
}

#[test]
fn fixed_base_follows_aba_at_1ms() {
    check(&fixed(), (1e-3, ITERATIONS), TOL_1MS.0, TOL_1MS.1);
}

/// At the settings of the physics behind simulated drivers
/// (`SimConfig::real_time`: 1 ms, one solver iteration).
#[test]
fn fixed_base_follows_aba_at_the_real_time_settings() {
    let c = sim::SimConfig::real_time();
    check(&fixed(), (c.step, c.solver_iterations), TOL_RT.0, TOL_RT.1);
}

#[test]
fn fixed_base_follows_aba_at_0_2ms() {
    check(&fixed(), (2e-4, ITERATIONS), TOL_02MS.0, TOL_02MS.1);
}

/// The planar root (x, z, pitch as three joints) maps onto the same
/// coordinates: a robot thrown in the air without ground.
#[test]
fn planar_root_follows_aba_in_free_flight() {
    let options = BuildOptions {
        root: RootJoint::Planar,
        joint_limits: false,
        ..Default::default()
    };
    check(&options, (5e-4, ITERATIONS), 2e-3, 2e-3);
}

/// The check has teeth: an engine whose left shank is 1 % heavier than the
/// reference's fails it.
#[test]
fn a_one_percent_mass_error_fails_the_check() {
    let heavier = URDF.replacen("<mass value=\"1.597\"/>", "<mass value=\"1.613\"/>", 1);
    assert_ne!(heavier, URDF);
    let (eq, _) = errors(&heavier, &fixed(), (2e-4, ITERATIONS));
    assert!(eq > TOL_02MS.0, "a 1 % mass error gives only {eq:.2e} rad");
}
