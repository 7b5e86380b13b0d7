//! Initial guesses: from a user's trajectory, interpolated, and perturbed.

mod hopper;
use dircon::transcription::*;
use hopper::*;

#[test]
fn guess_from_a_trajectory_samples_it_at_the_knots() {
    let p = Dircon::new(&hopper(), drop_and_land(6)).unwrap();
    let state = |t: f64| {
        let q = vec![0.1 * t, 1.0 - 0.5 * t * t, 0.0, 0.2 * t, 0.0];
        let v = vec![0.1, -t, 0.0, 0.2, 0.0];
        (q, v)
    };
    let z = p.guess_from_trajectory(state);
    let traj = Trajectory::from_solution(&p, &z);
    for mt in &traj.modes {
        for k in &mt.knots {
            let (q, v) = state(k.t);
            for i in 0..5 {
                assert!((k.q[i] - q[i]).abs() < 1e-12, "q at t = {}", k.t);
                assert!((k.v[i] - v[i]).abs() < 1e-12);
            }
            assert!(
                (k.a[1] + 1.0).abs() < 1e-6,
                "acceleration from the velocities: {}",
                k.a[1]
            );
        }
    }
}

#[test]
fn perturbed_guesses_are_seeded_and_inside_the_bounds() {
    let p = Dircon::new(&hopper(), drop_and_land(6)).unwrap();
    let z0 = p.interpolated_guess(&[0.0, 1.0, 0.0, 0.0, 0.0], &[0.0, 0.6, 0.0, 0.0, 0.0]);
    let (mut a, mut b, mut c) = (z0.clone(), z0.clone(), z0.clone());
    p.perturb(&mut a, 7, 0.5);
    p.perturb(&mut b, 7, 0.5);
    p.perturb(&mut c, 8, 0.5);
    assert_eq!(a, b, "the same seed gives the same guess");
    assert_ne!(a, c, "another seed gives another guess");
    assert_ne!(a, z0);
    for (i, x) in a.iter().enumerate() {
        assert!(
            *x >= p.lower[i] && *x <= p.upper[i],
            "{} outside its bounds",
            p.variable_name(i)
        );
    }
}
