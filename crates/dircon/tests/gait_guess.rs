//! The walking guess the gait solves start from.

use dircon::gait::*;
use dircon::transcription::*;

const URDF: &str = include_str!("../../../models/biped.urdf");

/// The walking guess of the symmetric gait of `config`, as a trajectory.
fn guess(config: GaitConfig) -> Trajectory {
    let model = planar_model(URDF).unwrap();
    let gait = GaitProblem::new(&model, GaitKind::Symmetric, config).unwrap();
    let problem = Dircon::new(&model, gait.spec.clone()).unwrap();
    let z = gait.walking_guess(&model, &problem).unwrap();
    Trajectory::from_solution(&problem, &z)
}

/// The largest joint speed and acceleration at the knots.
fn fastest(t: &Trajectory) -> (f64, f64) {
    let knots = t.modes.iter().flat_map(|m| &m.knots);
    knots.fold((0.0, 0.0), |(v, a), k| {
        (v.max(k.v.amax()), a.max(k.a.amax()))
    })
}

#[test]
fn a_stride_beyond_the_legs_reach_still_gives_a_smooth_guess() {
    // 2 m in 0.72 s puts the feet out of the legs' reach at most knots.
    // The guess's accelerations were up to 3.0e7 rad/s^2 (the inverse
    // kinematics wandering), 4.2e3 with the targets pulled within reach;
    // the default gait's are 88.
    let (_, a) = fastest(&guess(GaitConfig::default()));
    assert!(a < 200.0, "the default gait's guess: {a}");
    let (v, a) = fastest(&guess(GaitConfig {
        stride_m: 2.0,
        ..GaitConfig::default()
    }));
    assert!(v.is_finite() && a.is_finite());
    assert!(a < 1e4, "the 2 m stride's guess: {a}");
}
