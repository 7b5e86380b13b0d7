//! Criterion benchmarks of the core algorithms on the reference biped:
//! the planar 9-DoF model and the free-floating 16-DoF one.
//! Run with `cargo bench -p dynamics`; figures go in BENCHMARKS.md.

use criterion::{Criterion, criterion_group, criterion_main};
use dynamics::derivatives::{DerivativeData, rnea_derivatives_ad};
use dynamics::{Data, Model, RootJoint, aba, build_model, crba, rnea, rnea_derivatives};
use std::hint::black_box;

const BIPED: &str = include_str!("../../../models/biped.urdf");

fn state(model: &Model) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut q = model.neutral();
    for (k, x) in q.iter_mut().enumerate() {
        if model.nq == 17 && (3..7).contains(&k) {
            continue;
        }
        *x += 0.1 * ((k as f64) * 0.7).sin();
    }
    let v = (0..model.nv)
        .map(|k| 0.5 * ((k as f64) * 1.3).cos())
        .collect();
    let a = (0..model.nv).map(|k| ((k as f64) * 0.4).sin()).collect();
    (q.as_slice().to_vec(), v, a)
}

fn bench_model(c: &mut Criterion, label: &str, model: &Model) {
    let mut data = Data::new(model);
    let mut dd = DerivativeData::new(model);
    let (q, v, a) = state(model);
    let tau = rnea(model, &mut data, &q, &v, &a)
        .unwrap()
        .as_slice()
        .to_vec();
    c.bench_function(&format!("{label}/rnea"), |b| {
        b.iter(|| black_box(rnea(model, &mut data, &q, &v, &a).unwrap()[0]))
    });
    c.bench_function(&format!("{label}/crba"), |b| {
        b.iter(|| black_box(crba(model, &mut data, &q).unwrap()[(0, 0)]))
    });
    c.bench_function(&format!("{label}/aba"), |b| {
        b.iter(|| black_box(aba(model, &mut data, &q, &v, &tau).unwrap()[0]))
    });
    c.bench_function(&format!("{label}/rnea_derivatives"), |b| {
        b.iter(|| {
            rnea_derivatives(model, &mut data, &q, &v, &a, None).unwrap();
            black_box(data.dtau_dq[(0, 0)])
        })
    });
    c.bench_function(&format!("{label}/rnea_derivatives_dual_numbers"), |b| {
        b.iter(|| {
            rnea_derivatives_ad(model, &mut dd, &q, &v, &a, None).unwrap();
            black_box(dd.dtau_dq[(0, 0)])
        })
    });
    // The planner's Hessians run these derivatives over dual numbers of
    // nine directions (`dircon::transcription::HessianDual`): one pass as
    // its first, the first nine coordinates of q seeded, v and a plain;
    // over num_dual's type and over the planner's own.
    type Theirs = num_dual::DualSVec64<9>;
    let theirs = |re: f64, k: Option<usize>| match k {
        Some(k) => Theirs::new(
            re,
            num_dual::Derivative::some(nalgebra::SVector::ith(k, 1.0)),
        ),
        None => Theirs::from_re(re),
    };
    bench_dual_pass(
        c,
        &format!("{label}/rnea_derivatives_over_num_dual9"),
        model,
        theirs,
    );
    let own = |re: f64, k: Option<usize>| match k {
        Some(k) => dynamics::Dual::<9>::seeded(re, k),
        None => dynamics::Dual::<9>::constant(re),
    };
    bench_dual_pass(
        c,
        &format!("{label}/rnea_derivatives_over_dual9"),
        model,
        own,
    );
}

/// One pass of the analytic derivatives over a dual type built by `make`
/// (`Some(k)`: seeded along direction `k`; `None`: a constant).
fn bench_dual_pass<T: dynamics::spatial::Scalar>(
    c: &mut Criterion,
    name: &str,
    model: &Model,
    make: impl Fn(f64, Option<usize>) -> T,
) {
    let (q, v, a) = state(model);
    let dual_model = model.cast::<T>();
    let mut dual_data = Data::new(&dual_model);
    let qd: Vec<T> = q
        .iter()
        .enumerate()
        .map(|(k, &re)| make(re, (k < 9).then_some(k)))
        .collect();
    let vd: Vec<T> = v.iter().map(|&x| make(x, None)).collect();
    let ad: Vec<T> = a.iter().map(|&x| make(x, None)).collect();
    c.bench_function(name, |b| {
        b.iter(|| {
            rnea_derivatives(&dual_model, &mut dual_data, &qd, &vd, &ad, None).unwrap();
            black_box(dual_data.dtau_dq[(0, 0)])
        })
    });
}

fn benches(c: &mut Criterion) {
    let locks: Vec<(String, f64)> = [
        "left_hip_roll",
        "left_hip_yaw",
        "right_hip_roll",
        "right_hip_yaw",
    ]
    .iter()
    .map(|n| (n.to_string(), 0.0))
    .collect();
    let planar = build_model(BIPED, RootJoint::Planar, &locks).unwrap();
    let free = build_model(BIPED, RootJoint::FreeFlyer, &[]).unwrap();
    bench_model(c, "planar9", &planar);
    bench_model(c, "free16", &free);
}

criterion_group!(dyn_benches, benches);
criterion_main!(dyn_benches);
