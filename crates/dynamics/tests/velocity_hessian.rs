//! The closed-form velocity Hessian of `mu . RNEA` against inverse dynamics
//! itself: RNEA is quadratic in `v`, so second differences of `mu . tau`
//! with unit steps are its Hessian up to rounding, with no derivative code
//! involved.

mod common;
use common::*;
use dynamics::{Data, DynamicsError, Model, rnea, rnea_velocity_hessian};
use nalgebra::DVector;

fn check(model: &Model, seed: u64) {
    let mut data = Data::new(model);
    let mut r = rng(seed);
    let nv = model.nv;
    let mut worst: f64 = 0.0;
    for _ in 0..10 {
        let q = random_q(model, &mut r);
        let v = random_vec(nv, 2.0, &mut r);
        let a = random_vec(nv, 2.0, &mut r);
        let mu = random_vec(nv, 1.5, &mut r);
        rnea_velocity_hessian(model, &mut data, q.as_slice(), mu.as_slice()).unwrap();
        let h = data.velocity_hessian.clone();
        let unit = |k: usize| DVector::from_fn(nv, |i, _| if i == k { 1.0 } else { 0.0 });
        let mut mu_tau = |v: &DVector<f64>| {
            rnea(model, &mut data, q.as_slice(), v.as_slice(), a.as_slice())
                .unwrap()
                .dot(&mu)
        };
        let base = mu_tau(&v);
        for j in 0..nv {
            for k in 0..nv {
                let (ej, ek) = (unit(j), unit(k));
                let both = mu_tau(&(&v + &ej + &ek));
                let one = mu_tau(&(&v + &ej));
                let other = mu_tau(&(&v + &ek));
                let second = both - one - other + base;
                let err = (second - h[(j, k)]).abs() / (1.0 + second.abs());
                worst = worst.max(err);
                assert!(err < 1e-9, "H[{j}, {k}] = {} against {second}", h[(j, k)]);
            }
        }
    }
    eprintln!("velocity Hessian: worst relative error {worst:.1e}");
}

#[test]
fn the_velocity_hessian_is_the_second_difference_of_inverse_dynamics() {
    check(&planar_biped(), 5);
    // The free flyer's six columns share one body: the pairs within a
    // joint and across joints both appear.
    check(&free_biped(), 6);
}

#[test]
fn a_multiplier_of_the_wrong_length_is_refused() {
    let model = planar_biped();
    let mut data = Data::new(&model);
    let q = random_q(&model, &mut rng(1));
    let e = rnea_velocity_hessian(&model, &mut data, q.as_slice(), &[1.0; 3]).unwrap_err();
    assert!(matches!(e, DynamicsError::WrongSize { what: "mu", .. }));
}
