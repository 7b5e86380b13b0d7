//! Invariants of the reference biped on many random states.

mod common;
use common::*;
use dynamics::derivatives::{DerivativeData, frame_derivatives, rnea_derivatives_ad};
use dynamics::spatial::Force;
use dynamics::{
    Data, Model, aba, crba, forward_kinematics_va, frame_jacobian, frame_kinematics, rnea,
    rnea_derivatives, rnea_with_forces,
};
use nalgebra::{DMatrix, DVector};

fn models() -> Vec<(&'static str, Model)> {
    vec![("planar", planar_biped()), ("free", free_biped())]
}

#[test]
fn biped_has_the_papers_mass_and_sizes() {
    let m = planar_biped();
    assert_eq!((m.nq, m.nv), (9, 9));
    assert!((m.total_mass() - 18.532).abs() < 1e-9, "{}", m.total_mass());
    let f = free_biped();
    assert_eq!((f.nq, f.nv), (17, 16));
    for name in ["left_heel", "left_toe", "right_heel", "right_toe"] {
        m.frame_id(name).unwrap();
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    for (what, model) in models() {
        let mut data = Data::new(&model);
        let mut r = rng(1);
        for _ in 0..50 {
            let q = random_q(&model, &mut r);
            let mm = crba(&model, &mut data, q.as_slice()).unwrap().clone();
            assert!(
                (&mm - mm.transpose()).amax() < 1e-12,
                "{what}: not symmetric"
            );
            assert!(
                mm.clone().cholesky().is_some(),
                "{what}: not positive definite"
            );
            // Column k of M is RNEA at unit acceleration minus RNEA at zero.
            let zero = vec![0.0; model.nv];
            let g = rnea(&model, &mut data, q.as_slice(), &zero, &zero)
                .unwrap()
                .clone();
            for k in 0..model.nv {
                let mut e = vec![0.0; model.nv];
                e[k] = 1.0;
                let col = rnea(&model, &mut data, q.as_slice(), &zero, &e).unwrap() - &g;
                assert!((col - mm.column(k)).amax() < 1e-10, "{what}: column {k}");
            }
        }
    }
}

#[test]
fn aba_inverts_rnea() {
    for (what, model) in models() {
        let mut data = Data::new(&model);
        let mut r = rng(2);
        for _ in 0..100 {
            let (q, v, a) = random_state(&model, &mut r);
            let tau = rnea(&model, &mut data, q.as_slice(), v.as_slice(), a.as_slice())
                .unwrap()
                .clone();
            let back = aba(
                &model,
                &mut data,
                q.as_slice(),
                v.as_slice(),
                tau.as_slice(),
            )
            .unwrap();
            assert!((back - &a).amax() < 1e-9, "{what}: {}", (back - &a).amax());
        }
    }
}

/// Central differences of `f` along the tangent directions of q.
fn fd_q(
    model: &Model,
    q: &DVector<f64>,
    mut f: impl FnMut(&DVector<f64>) -> DVector<f64>,
) -> DMatrix<f64> {
    let h = 1e-6;
    let mut cols = Vec::new();
    for k in 0..model.nv {
        let mut e = DVector::zeros(model.nv);
        e[k] = h;
        let plus = f(&integrate(model, q, &e));
        let minus = f(&integrate(model, q, &(-e)));
        cols.push((plus - minus) / (2.0 * h));
    }
    DMatrix::from_columns(&cols)
}

fn fd_vec(x: &DVector<f64>, mut f: impl FnMut(&DVector<f64>) -> DVector<f64>) -> DMatrix<f64> {
    let h = 1e-6;
    let cols: Vec<_> = (0..x.len())
        .map(|k| {
            let mut p = x.clone();
            let mut m = x.clone();
            p[k] += h;
            m[k] -= h;
            (f(&p) - f(&m)) / (2.0 * h)
        })
        .collect();
    DMatrix::from_columns(&cols)
}

fn assert_close(what: &str, got: &DMatrix<f64>, want: &DMatrix<f64>) {
    let err = (got - want).amax();
    assert!(
        err < 1e-6,
        "{what}: max error {err:e}\n got {got}\n want {want}"
    );
}

/// A random configuration, velocity and acceleration (at the scales
/// every test here uses).
fn random_state(
    model: &Model,
    r: &mut rand::rngs::StdRng,
) -> (DVector<f64>, DVector<f64>, DVector<f64>) {
    let q = random_q(model, r);
    let v = random_vec(model.nv, 2.0, r);
    let a = random_vec(model.nv, 5.0, r);
    (q, v, a)
}

/// `rnea_derivatives` at `(q, v, a)` with external forces, into `data`.
fn analytical_derivatives(
    model: &Model,
    data: &mut Data<f64>,
    (q, v, a): (&DVector<f64>, &DVector<f64>, &DVector<f64>),
    fext: &[Force<f64>],
) {
    rnea_derivatives(
        model,
        data,
        q.as_slice(),
        v.as_slice(),
        a.as_slice(),
        Some(fext),
    )
    .unwrap();
}

fn random_forces(model: &Model, r: &mut rand::rngs::StdRng) -> Vec<Force<f64>> {
    (0..model.njoints())
        .map(|_| {
            Force::from_vector(&nalgebra::Vector6::from_iterator(
                random_vec(6, 20.0, r).iter().copied(),
            ))
        })
        .collect()
}

#[test]
fn rnea_derivatives_match_finite_differences() {
    for (what, model) in models() {
        let mut data = Data::new(&model);
        let mut fd_data = Data::new(&model);
        let mut r = rng(3);
        for _ in 0..10 {
            let (q, v, a) = random_state(&model, &mut r);
            let fext = random_forces(&model, &mut r);
            analytical_derivatives(&model, &mut data, (&q, &v, &a), &fext);
            let mut tau = |q: &DVector<f64>, v: &DVector<f64>, a: &DVector<f64>| {
                rnea_with_forces(
                    &model,
                    &mut fd_data,
                    q.as_slice(),
                    v.as_slice(),
                    a.as_slice(),
                    &fext,
                )
                .unwrap()
                .clone()
            };
            let here = tau(&q, &v, &a);
            assert!((&data.tau - here).amax() < 1e-10, "{what}: tau by-product");
            assert_close(
                &format!("{what} dtau/dq"),
                &data.dtau_dq,
                &fd_q(&model, &q, |q| tau(q, &v, &a)),
            );
            assert_close(
                &format!("{what} dtau/dv"),
                &data.dtau_dv,
                &fd_vec(&v, |v| tau(&q, v, &a)),
            );
            assert_close(
                &format!("{what} dtau/da"),
                &data.dtau_da,
                &fd_vec(&a, |a| tau(&q, &v, a)),
            );
        }
    }
}

#[test]
fn analytical_and_dual_number_derivatives_agree() {
    for (what, model) in models() {
        let mut data = Data::new(&model);
        let mut dd = DerivativeData::new(&model);
        let mut r = rng(8);
        for _ in 0..20 {
            let (q, v, a) = random_state(&model, &mut r);
            let fext = random_forces(&model, &mut r);
            analytical_derivatives(&model, &mut data, (&q, &v, &a), &fext);
            rnea_derivatives_ad(
                &model,
                &mut dd,
                q.as_slice(),
                v.as_slice(),
                a.as_slice(),
                Some(&fext),
            )
            .unwrap();
            for (name, x, y) in [
                ("dq", &data.dtau_dq, &dd.dtau_dq),
                ("dv", &data.dtau_dv, &dd.dtau_dv),
                ("da", &data.dtau_da, &dd.dtau_da),
            ] {
                assert!((x - y).amax() < 1e-10, "{what} {name}: {}", (x - y).amax());
            }
        }
    }
}

#[test]
fn frame_derivatives_match_finite_differences() {
    for (what, model) in models() {
        let mut data = Data::new(&model);
        let mut dd = DerivativeData::new(&model);
        let mut r = rng(4);
        let frame = model.frame_id("left_toe").unwrap();
        for _ in 0..10 {
            let (q, v, a) = random_state(&model, &mut r);
            frame_derivatives(
                &model,
                &mut dd,
                q.as_slice(),
                v.as_slice(),
                a.as_slice(),
                frame,
            )
            .unwrap();
            let mut fk = |q: &DVector<f64>, v: &DVector<f64>, a: &DVector<f64>| {
                forward_kinematics_va(&model, &mut data, q.as_slice(), v.as_slice(), a.as_slice())
                    .unwrap();
                frame_kinematics(&model, &data, frame).unwrap()
            };
            let pos = fd_q(&model, &q, |q| {
                DVector::from_column_slice(fk(q, &v, &a).position.as_slice())
            });
            assert_close(
                &format!("{what} dpos/dq"),
                &dd.dpos_dq.rows(0, 3).into(),
                &pos,
            );
            let vel = |m: dynamics::spatial::Motion<f64>| {
                DVector::from_column_slice(m.to_vector().as_slice())
            };
            assert_close(
                &format!("{what} dvel/dq"),
                &dd.dvel_dq,
                &fd_q(&model, &q, |q| vel(fk(q, &v, &a).velocity)),
            );
            assert_close(
                &format!("{what} dvel/dv"),
                &dd.dvel_dv,
                &fd_vec(&v, |v| vel(fk(&q, v, &a).velocity)),
            );
            assert_close(
                &format!("{what} dacc/dq"),
                &dd.dacc_dq,
                &fd_q(&model, &q, |q| vel(fk(q, &v, &a).acceleration)),
            );
            assert_close(
                &format!("{what} dacc/dv"),
                &dd.dacc_dv,
                &fd_vec(&v, |v| vel(fk(&q, v, &a).acceleration)),
            );
            assert_close(
                &format!("{what} dacc/da"),
                &dd.dacc_da,
                &fd_vec(&a, |a| vel(fk(&q, &v, a).acceleration)),
            );
            // The velocity Jacobian is the frame Jacobian.
            let jac = frame_jacobian(&model, &mut data, q.as_slice(), frame)
                .unwrap()
                .clone();
            assert_close(&format!("{what} J"), &dd.dvel_dv, &jac);
        }
    }
}

#[test]
fn frame_bias_acceleration_is_jdot_v() {
    // d/dt (J(q) v) at constant v equals the bias acceleration with a = 0.
    for (what, model) in models() {
        let mut data = Data::new(&model);
        let mut r = rng(5);
        let frame = model.frame_id("right_heel").unwrap();
        for _ in 0..10 {
            let q = random_q(&model, &mut r);
            let v = random_vec(model.nv, 2.0, &mut r);
            let zero = vec![0.0; model.nv];
            forward_kinematics_va(&model, &mut data, q.as_slice(), v.as_slice(), &zero).unwrap();
            let bias = frame_kinematics(&model, &data, frame)
                .unwrap()
                .acceleration
                .linear;
            let h = 1e-6;
            let mut jv = |t: f64| {
                let qt = integrate(&model, &q, &(&v * t));
                let j = frame_jacobian(&model, &mut data, qt.as_slice(), frame).unwrap();
                (j * &v).rows(0, 3).into_owned()
            };
            let fd = (jv(h) - jv(-h)) / (2.0 * h);
            assert!((&fd - bias).amax() < 1e-6, "{what}: {fd} vs {bias}");
        }
    }
}

#[test]
fn closed_form_point_derivatives_match_dual_numbers() {
    use dynamics::{PointKinematics, forward_kinematics, point_kinematics};
    let model = planar_biped();
    let mut data = Data::new(&model);
    let mut dd = DerivativeData::new(&model);
    let mut r = rng(9);
    for name in ["left_heel", "right_toe", "base_link"] {
        let frame = model.frame_id(name).unwrap();
        let mut pk = PointKinematics::new(&model, frame).unwrap();
        for _ in 0..10 {
            let (q, v, a) = random_state(&model, &mut r);
            forward_kinematics(&model, &mut data, q.as_slice()).unwrap();
            point_kinematics(&model, &data, &mut pk, v.as_slice(), a.as_slice()).unwrap();
            frame_derivatives(
                &model,
                &mut dd,
                q.as_slice(),
                v.as_slice(),
                a.as_slice(),
                frame,
            )
            .unwrap();
            forward_kinematics_va(&model, &mut data, q.as_slice(), v.as_slice(), a.as_slice())
                .unwrap();
            let fk = frame_kinematics(&model, &data, frame).unwrap();
            assert!(
                (pk.velocity - fk.velocity.linear).amax() < 1e-12,
                "{name} velocity"
            );
            assert!(
                (pk.acceleration - fk.acceleration.linear).amax() < 1e-12,
                "{name} acceleration"
            );
            let lin = |m: &DMatrix<f64>| m.rows(0, 3).into_owned();
            for (what, x, y) in [
                ("J", &pk.jacobian, lin(&dd.dvel_dv)),
                ("dvel/dq", &pk.dvel_dq, lin(&dd.dvel_dq)),
                ("dacc/dq", &pk.dacc_dq, lin(&dd.dacc_dq)),
                ("dacc/dv", &pk.dacc_dv, lin(&dd.dacc_dv)),
            ] {
                assert!((x - &y).amax() < 1e-10, "{name} {what}: {x} vs {y}");
            }
            // d(J^T f)/dq against central differences.
            let f = nalgebra::Vector3::new(3.0, -1.0, 40.0);
            let mut dj = DMatrix::zeros(model.nv, model.nv);
            pk.add_jt_force_derivative(&f, 1.0, &mut dj);
            let fd = fd_q(&model, &q, |q| {
                let jac = frame_jacobian(&model, &mut data, q.as_slice(), frame).unwrap();
                jac.rows(0, 3).transpose() * f
            });
            assert_close(&format!("{name} d(J^T f)/dq"), &dj, &fd);
        }
    }
}
