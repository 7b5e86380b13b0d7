//! `dynamics::Dual`, the planner's dual number, against num_dual's: the
//! same derivatives of the elementary functions, and the same RNEA
//! derivatives through the generic algorithms.

mod common;
use common::*;
use dynamics::{Data, Dual, rnea_derivatives};
use nalgebra::{ComplexField, RealField};
use num_dual::{Derivative, DualSVec64};

type Own = Dual<3>;
type Theirs = DualSVec64<3>;

/// The input `x` seeded along direction `k` of three, in both types.
fn seeded(x: f64, k: usize) -> (Own, Theirs) {
    (
        Own::seeded(x, k),
        Theirs::new(x, Derivative::some(nalgebra::SVector::ith(k, 1.0))),
    )
}

fn parts(t: &Theirs) -> (f64, [f64; 3]) {
    let eps = t.eps.0.map_or([0.0; 3], |e| [e[0], e[1], e[2]]);
    (t.re, eps)
}

fn assert_same(own: Own, theirs: Theirs, what: &str) {
    let (re, eps) = parts(&theirs);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * (1.0 + b.abs());
    assert!(close(own.re, re), "{what}: value {} against {re}", own.re);
    for (k, (o, t)) in own.eps.iter().zip(eps).enumerate() {
        assert!(close(*o, t), "{what}: derivative {k} {o} against {t}");
    }
}

#[test]
fn elementary_functions_have_num_duals_derivatives() {
    for &x in &[0.3, 0.77, 1.9] {
        let (a, ta) = seeded(x, 0);
        let (b, tb) = seeded(0.5 * x + 0.2, 1);
        // A value with derivatives in two directions.
        let (c, tc) = (a * b + a, ta * tb + ta);
        let cases: Vec<(&str, Own, Theirs)> = vec![
            ("add", a + b, ta + tb),
            ("sub", a - b, ta - tb),
            ("mul", c * b, tc * tb),
            ("div", c / b, tc / tb),
            ("neg", -c, -tc),
            ("recip", c.recip(), tc.recip()),
            ("sqrt", c.sqrt(), tc.sqrt()),
            ("sin", c.sin(), tc.sin()),
            ("cos", c.cos(), tc.cos()),
            ("tan", c.tan(), tc.tan()),
            ("exp", c.exp(), tc.exp()),
            ("ln", c.ln(), tc.ln()),
            ("powi 3", c.powi(3), tc.powi(3)),
            ("powi 5", c.powi(5), tc.powi(5)),
            ("atan", c.atan(), tc.atan()),
            (
                "asin",
                (a * Own::constant(0.3)).asin(),
                (ta * Theirs::from(0.3)).asin(),
            ),
            (
                "acos",
                (a * Own::constant(0.3)).acos(),
                (ta * Theirs::from(0.3)).acos(),
            ),
            ("tanh", c.tanh(), tc.tanh()),
            ("cbrt", c.cbrt(), tc.cbrt()),
            ("atan2", c.atan2(-b), tc.atan2(-tb)),
            ("abs", (-c).abs(), ComplexField::abs(-tc)),
            ("max", RealField::max(a, b), RealField::max(ta, tb)),
            ("min", RealField::min(a, b), RealField::min(ta, tb)),
        ];
        for (what, own, theirs) in cases {
            assert_same(own, theirs, what);
        }
        let (s, co) = c.sin_cos();
        let (ts, tco) = tc.sin_cos();
        assert_same(s, ts, "sin_cos.0");
        assert_same(co, tco, "sin_cos.1");
    }
}

#[test]
fn a_derivative_matches_a_central_difference() {
    // Independent of num_dual: d/dx of x^2 sin(x) / (1 + x) at a few points.
    let f = |x: Own| x * x * x.sin() / (Own::constant(1.0) + x);
    for &x in &[0.2, 1.1, 2.5] {
        let d = f(Own::seeded(x, 2)).eps[2];
        let h = 1e-6;
        let fd = (f(Own::constant(x + h)).re - f(Own::constant(x - h)).re) / (2.0 * h);
        assert!((d - fd).abs() < 1e-8, "{d} against {fd}");
    }
}

#[test]
fn rnea_derivatives_over_both_dual_types_agree() {
    // The planner's Hessian pass: the analytic derivatives over nine
    // directions, the positions seeded.
    type Own9 = Dual<9>;
    type Theirs9 = DualSVec64<9>;
    let model = planar_biped();
    let mut r = rng(5);
    let q = random_q(&model, &mut r);
    let v = random_vec(model.nv, 1.0, &mut r);
    let a = random_vec(model.nv, 1.0, &mut r);
    let own_model = model.cast::<Own9>();
    let their_model = model.cast::<Theirs9>();
    let mut own_data = Data::new(&own_model);
    let mut their_data = Data::new(&their_model);
    let qo: Vec<Own9> = q
        .iter()
        .enumerate()
        .map(|(k, &x)| Own9::seeded(x, k))
        .collect();
    let qt: Vec<Theirs9> = q
        .iter()
        .enumerate()
        .map(|(k, &x)| Theirs9::new(x, Derivative::some(nalgebra::SVector::ith(k, 1.0))))
        .collect();
    let vo: Vec<Own9> = v.iter().map(|&x| Own9::constant(x)).collect();
    let ao: Vec<Own9> = a.iter().map(|&x| Own9::constant(x)).collect();
    let vt: Vec<Theirs9> = v.iter().map(|&x| Theirs9::from(x)).collect();
    let at: Vec<Theirs9> = a.iter().map(|&x| Theirs9::from(x)).collect();
    rnea_derivatives(&own_model, &mut own_data, &qo, &vo, &ao, None).unwrap();
    rnea_derivatives(&their_model, &mut their_data, &qt, &vt, &at, None).unwrap();
    let mut worst: f64 = 0.0;
    let mut compare = |o: &Own9, t: &Theirs9| {
        let scale = 1.0 + t.re.abs();
        worst = worst.max((o.re - t.re).abs() / scale);
        let eps = t.eps.0.unwrap_or_default();
        for k in 0..9 {
            worst = worst.max((o.eps[k] - eps[k]).abs() / scale);
        }
    };
    for i in 0..model.nv {
        compare(&own_data.tau[i], &their_data.tau[i]);
        for j in 0..model.nv {
            compare(&own_data.dtau_dq[(i, j)], &their_data.dtau_dq[(i, j)]);
            compare(&own_data.dtau_dv[(i, j)], &their_data.dtau_dv[(i, j)]);
            compare(&own_data.dtau_da[(i, j)], &their_data.dtau_da[(i, j)]);
        }
    }
    // The same arithmetic in the same order: equal up to rounding.
    assert!(worst < 1e-13, "largest relative difference {worst:e}");
}
