//! A torque-free flight of the free-floating robot (no gravity) conserves
//! kinetic energy and spatial momentum to the integrator's order.

mod common;
use common::*;
use dynamics::spatial::Force;
use dynamics::{Data, Model, aba, kinetic_energy};
use nalgebra::{DVector, Quaternion, UnitQuaternion, Vector3, Vector6};

/// The configuration rate of the free flyer: p' = R v, quat' = quat (w/2).
fn qdot(model: &Model, q: &DVector<f64>, v: &DVector<f64>) -> DVector<f64> {
    let mut out = DVector::zeros(model.nq);
    let quat = Quaternion::new(q[6], q[3], q[4], q[5]);
    let rot = UnitQuaternion::new_unchecked(quat);
    let pd = rot * Vector3::new(v[0], v[1], v[2]);
    let qd = quat * Quaternion::new(0.0, v[3], v[4], v[5]) * 0.5;
    out.rows_mut(0, 3).copy_from(&pd);
    out[3] = qd.i;
    out[4] = qd.j;
    out[5] = qd.k;
    out[6] = qd.w;
    out.rows_mut(7, model.nq - 7)
        .copy_from(&v.rows(6, model.nv - 6));
    out
}

fn normalized(mut q: DVector<f64>) -> DVector<f64> {
    let n = q.rows(3, 4).norm();
    for k in 3..7 {
        q[k] /= n;
    }
    q
}

fn accel(model: &Model, data: &mut Data<f64>, q: &DVector<f64>, v: &DVector<f64>) -> DVector<f64> {
    let zero = vec![0.0; model.nv];
    aba(model, data, q.as_slice(), v.as_slice(), &zero)
        .unwrap()
        .clone()
}

/// World-frame spatial momentum, summed over the bodies.
fn momentum(
    model: &Model,
    data: &mut Data<f64>,
    q: &DVector<f64>,
    v: &DVector<f64>,
) -> Vector6<f64> {
    kinetic_energy(model, data, q.as_slice(), v.as_slice()).unwrap();
    let mut h = Force::zero();
    for (i, j) in model.joints.iter().enumerate() {
        h += data.o_m_i[i].act_force(&j.inertia.apply(&data.v[i]));
    }
    h.to_vector()
}

/// RK4 over one second; returns the worst energy and momentum drift.
fn drift(model: &Model, dt: f64) -> (f64, f64) {
    let mut data = Data::new(model);
    let mut r = rng(11);
    let mut q = random_q(model, &mut r);
    let mut v = random_vec(model.nv, 1.5, &mut r);
    let e0 = kinetic_energy(model, &mut data, q.as_slice(), v.as_slice()).unwrap();
    let h0 = momentum(model, &mut data, &q, &v);
    let (mut de, mut dh) = (0.0f64, 0.0f64);
    let steps = (1.0 / dt).round() as usize;
    for _ in 0..steps {
        let k1q = qdot(model, &q, &v);
        let k1v = accel(model, &mut data, &q, &v);
        let q2 = normalized(&q + &k1q * (dt / 2.0));
        let v2 = &v + &k1v * (dt / 2.0);
        let k2q = qdot(model, &q2, &v2);
        let k2v = accel(model, &mut data, &q2, &v2);
        let q3 = normalized(&q + &k2q * (dt / 2.0));
        let v3 = &v + &k2v * (dt / 2.0);
        let k3q = qdot(model, &q3, &v3);
        let k3v = accel(model, &mut data, &q3, &v3);
        let q4 = normalized(&q + &k3q * dt);
        let v4 = &v + &k3v * dt;
        let k4q = qdot(model, &q4, &v4);
        let k4v = accel(model, &mut data, &q4, &v4);
        q = normalized(&q + (k1q + &k2q * 2.0 + &k3q * 2.0 + k4q) * (dt / 6.0));
        v = &v + (k1v + &k2v * 2.0 + &k3v * 2.0 + k4v) * (dt / 6.0);
        let e = kinetic_energy(model, &mut data, q.as_slice(), v.as_slice()).unwrap();
        de = de.max((e - e0).abs() / e0);
        dh = dh.max((momentum(model, &mut data, &q, &v) - h0).amax() / h0.amax());
    }
    (de, dh)
}

#[test]
fn torque_free_flight_conserves_energy_and_momentum() {
    let mut model = free_biped();
    model.gravity = dynamics::spatial::Motion::zero();
    let (e1, h1) = drift(&model, 4e-3);
    let (e2, h2) = drift(&model, 2e-3);
    eprintln!(
        "dt 4 ms: energy {e1:.2e} momentum {h1:.2e}; dt 2 ms: energy {e2:.2e} momentum {h2:.2e}"
    );
    assert!(e2 < 1e-6 && h2 < 1e-6, "drift too large: {e2:e} {h2:e}");
    // Fourth-order integrator: halving the step cuts the drift ~16x.
    assert!(e1 / e2 > 8.0, "energy drift ratio {}", e1 / e2);
}
