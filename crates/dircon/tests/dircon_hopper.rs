//! DIRCON on a problem that is not a biped gait: a hopper falls, lands
//! (an impact) and comes to rest. The solution is checked against the
//! dynamics crate directly, not only trusted from the solver's status.

mod hopper;
use dircon::sqp::SqpSettings;
use dircon::transcription::*;
use dynamics::{Data, aba, forward_kinematics, frame_jacobian, frame_placement, rnea};
use hopper::*;
use nalgebra::DVector;

fn plan(knots: usize) -> (Dircon, Vec<f64>) {
    let model = hopper();
    let problem = Dircon::new(&model, drop_and_land(knots)).unwrap();
    let z0 = problem.interpolated_guess(&[0.0, 1.0, 0.2, -0.2, 0.0], &[0.0, 0.6, 0.0, 0.0, 0.0]);
    let mut nlp = DirconNlp::new(problem);
    let rank = nlp.equality_rank_check(&z0, 1e-9);
    assert!(
        rank.dependent.is_empty(),
        "redundant rows: {:?}",
        rank.dependent
    );
    let out = solve(&mut nlp, &z0, SqpSettings::default(), true).unwrap();
    let sol = &out.solution;
    assert!(
        sol.status.is_converged(),
        "status {:?} after {} iterations, violation {}",
        sol.status,
        sol.iterations,
        sol.max_violation
    );
    assert!(
        sol.primal_infeasibility <= 1e-6 && sol.dual_infeasibility <= 1e-6,
        "KKT {} {}",
        sol.primal_infeasibility,
        sol.dual_infeasibility
    );
    eprintln!(
        "hopper: {} iterations, objective {:.6}, max violation {:.2e}",
        out.iterations(),
        sol.objective,
        sol.max_violation
    );
    let sol = out.solution;
    (nlp.problem, sol.z)
}

/// `M a + h - B u - J^T lambda` computed from scratch.
fn residual(
    model: &dynamics::Model,
    q: &DVector<f64>,
    v: &DVector<f64>,
    a: &DVector<f64>,
    u: &DVector<f64>,
    f: Option<(f64, f64)>,
) -> f64 {
    let mut data = Data::new(model);
    let mut r = rnea(model, &mut data, q.as_slice(), v.as_slice(), a.as_slice())
        .unwrap()
        .clone();
    r[3] -= u[0];
    r[4] -= u[1];
    if let Some((fx, fz)) = f {
        let foot = model.frame_id("foot").unwrap();
        let j = frame_jacobian(model, &mut data, q.as_slice(), foot)
            .unwrap()
            .clone();
        for c in 0..model.nv {
            r[c] -= j[(0, c)] * fx + j[(2, c)] * fz;
        }
    }
    r.amax()
}

#[test]
fn hopper_lands_and_the_solution_satisfies_the_physics() {
    let (problem, z) = plan(8);
    let model = hopper();
    let traj = Trajectory::from_solution(&problem, &z);
    let foot = model.frame_id("foot").unwrap();
    let mut data = Data::new(&model);
    let td_x = traj.extras[0].1;

    // Contact on its manifold at every stance knot, and knot dynamics.
    for (m, mt) in traj.modes.iter().enumerate() {
        for (k, kn) in mt.knots.iter().enumerate() {
            let f = (m == 1).then(|| (kn.lambda[0], kn.lambda[1]));
            let r = residual(&model, &kn.q, &kn.v, &kn.a, &kn.u, f);
            assert!(r < 1e-6, "dynamics at mode {m} knot {k}: {r:e}");
            if m == 1 {
                forward_kinematics(&model, &mut data, kn.q.as_slice()).unwrap();
                let p = frame_placement(&model, &data, foot).unwrap().translation;
                assert!(
                    (p.x - td_x).abs() < 1e-6 && p.z.abs() < 1e-6,
                    "foot at knot {k}: {p}"
                );
            }
        }
        // Dynamics at the collocation points, with the spline's midpoint
        // state and acceleration and the collocation force.
        for i in 0..mt.knots.len() - 1 {
            let (a, b) = (&mt.knots[i], &mt.knots[i + 1]);
            let h = mt.h;
            let qc = (&a.q + &b.q) * 0.5 + (&a.v - &b.v) * (h / 8.0);
            let vc = (&a.v + &b.v) * 0.5 + (&a.a - &b.a) * (h / 8.0);
            let ac = (&b.v - &a.v) * (1.5 / h) - (&a.a + &b.a) * 0.25;
            let uc = (&a.u + &b.u) * 0.5;
            let f = (m == 1).then(|| (mt.lambda_bar[i][0], mt.lambda_bar[i][1]));
            let r = residual(&model, &qc, &vc, &ac, &uc, f);
            assert!(
                r < 1e-6,
                "collocation dynamics at mode {m} interval {i}: {r:e}"
            );
        }
    }

    // The impact map: M (v+ - v-) = J^T Lambda, and the foot stops.
    let pre = traj.modes[0].knots.last().unwrap();
    let post = &traj.modes[1].knots[0];
    assert!(
        (&pre.q - &post.q).amax() == 0.0,
        "the virtual knot shares q"
    );
    let mass = dynamics::crba(&model, &mut data, pre.q.as_slice())
        .unwrap()
        .clone();
    let j = frame_jacobian(&model, &mut data, pre.q.as_slice(), foot)
        .unwrap()
        .clone();
    let imp = &traj.impulses[0];
    let jt = j.row(0).transpose() * imp[0] + j.row(2).transpose() * imp[1];
    let lhs = &mass * (&post.v - &pre.v);
    assert!((lhs - jt).amax() < 1e-6, "impact map");
    assert!(imp[1] > 0.0, "the ground pushes: impulse {imp}");
    let foot_v = &j * &post.v;
    assert!(
        foot_v[0].abs() < 1e-6 && foot_v[2].abs() < 1e-6,
        "foot moving after the impact: {foot_v}"
    );

    // Forward integration of the planned inputs and contact forces over
    // the stance mode (RK4 at a tenth of the knot step, forces by
    // first-order hold as the trajectory gives them) stays close to the
    // planned states. (Over the flight mode the hopper's joints carry no
    // load and the spline is exact, which would check nothing.)
    let stance = &traj.modes[1];
    let steps = 10 * (stance.knots.len() - 1);
    let dt = stance.h / 10.0;
    let (mut q, mut v) = (stance.knots[0].q.clone(), stance.knots[0].v.clone());
    let mut worst: f64 = 0.0;
    let mut acc = |t: f64, q: &DVector<f64>, v: &DVector<f64>| {
        let t = (stance.start + t).min(stance.end() - 1e-12);
        let u = traj.input(t);
        let (_, f) = traj.forces(t);
        let j = frame_jacobian(&model, &mut data, q.as_slice(), foot)
            .unwrap()
            .clone();
        let mut tau = j.row(0).transpose() * f[0] + j.row(2).transpose() * f[1];
        tau[3] += u[0];
        tau[4] += u[1];
        aba(
            &model,
            &mut data,
            q.as_slice(),
            v.as_slice(),
            tau.as_slice(),
        )
        .unwrap()
        .clone()
    };
    for s in 0..steps {
        let t = s as f64 * dt;
        let k1v = acc(t, &q, &v);
        let k1q = v.clone();
        let k2v = acc(
            t + dt / 2.0,
            &(&q + &k1q * (dt / 2.0)),
            &(&v + &k1v * (dt / 2.0)),
        );
        let k2q = &v + &k1v * (dt / 2.0);
        let k3v = acc(
            t + dt / 2.0,
            &(&q + &k2q * (dt / 2.0)),
            &(&v + &k2v * (dt / 2.0)),
        );
        let k3q = &v + &k2v * (dt / 2.0);
        let k4v = acc(t + dt, &(&q + &k3q * dt), &(&v + &k3v * dt));
        let k4q = &v + &k3v * dt;
        q += (k1q + &k2q * 2.0 + &k3q * 2.0 + k4q) * (dt / 6.0);
        v += (k1v + &k2v * 2.0 + &k3v * 2.0 + k4v) * (dt / 6.0);
        if (s + 1) % 10 == 0 {
            let planned = &stance.knots[(s + 1) / 10];
            worst = worst.max((&q - &planned.q).amax());
        }
    }
    eprintln!("stance: forward integration vs plan, worst configuration error {worst:.2e}");
    assert!(
        worst > 0.0 && worst < 5e-3,
        "forward integration drifts {worst:e} from the plan"
    );
}
