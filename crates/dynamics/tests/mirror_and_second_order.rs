//! The left/right mirror map, and exact second derivatives through the same
//! generic algorithms on hyper-dual numbers.

mod common;
use common::*;
use dynamics::derivatives::{DerivativeData, rnea_derivatives_ad};
use dynamics::{Data, MirrorMap, forward_kinematics, frame_placement, rnea};
use nalgebra::DVector;
use num_dual::HyperDual64;

#[test]
fn mirror_map_swaps_legs_and_flips_roll_and_yaw() {
    let model = build_full();
    let map = MirrorMap::new(&model).unwrap();
    let names = model.velocity_names();
    let idx = |n: &str| names.iter().position(|x| x == n).unwrap();
    for (l, r, s) in [
        ("left_hip_roll", "right_hip_roll", -1.0),
        ("left_hip_yaw", "right_hip_yaw", -1.0),
        ("left_hip_pitch", "right_hip_pitch", 1.0),
        ("left_knee", "right_knee", 1.0),
        ("left_ankle", "right_ankle", 1.0),
    ] {
        assert_eq!(map.partner[idx(l)], idx(r));
        assert_eq!(map.partner[idx(r)], idx(l));
        assert_eq!(map.sign[idx(l)], s, "{l}");
    }
    // A mirrored configuration puts each foot where the other foot's mirror
    // image was: (x, y, z) -> (x, -y, z).
    let mut data = Data::new(&model);
    let mut r = rng(21);
    for _ in 0..20 {
        let q = random_q(&model, &mut r);
        let qm = map.mirror_q(&model, &q);
        forward_kinematics(&model, &mut data, q.as_slice()).unwrap();
        let left = frame_placement(&model, &data, model.frame_id("left_toe").unwrap())
            .unwrap()
            .translation;
        forward_kinematics(&model, &mut data, qm.as_slice()).unwrap();
        let right = frame_placement(&model, &data, model.frame_id("right_toe").unwrap())
            .unwrap()
            .translation;
        assert!(
            (left.x - right.x).abs() < 1e-12
                && (left.y + right.y).abs() < 1e-12
                && (left.z - right.z).abs() < 1e-12
        );
    }
}

fn build_full() -> dynamics::Model {
    dynamics::build_model(BIPED, dynamics::RootJoint::FreeFlyer, &[]).unwrap()
}

#[test]
fn hyper_dual_rnea_gives_exact_second_derivatives() {
    // d2 tau / dq_i dq_j from hyper-dual numbers equals the finite
    // difference of the exact first derivative d tau / dq_j.
    let model = planar_biped();
    let dual = model.cast::<HyperDual64>();
    let mut ddata = Data::new(&dual);
    let mut dd = DerivativeData::new(&model);
    let mut r = rng(22);
    let q = random_q(&model, &mut r);
    let v = random_vec(model.nv, 2.0, &mut r);
    let a = random_vec(model.nv, 5.0, &mut r);
    let lift = |x: &DVector<f64>| x.iter().map(|&x| HyperDual64::from(x)).collect::<Vec<_>>();
    let (vv, aa) = (lift(&v), lift(&a));
    for (i, j) in [(2, 2), (3, 5), (4, 4), (2, 7)] {
        let mut qq = lift(&q);
        qq[i].eps1 = 1.0;
        qq[j].eps2 = 1.0;
        let tau = rnea(&dual, &mut ddata, &qq, &vv, &aa).unwrap().clone();
        let h = 1e-6;
        let mut col = |s: f64| {
            let mut qs = q.clone();
            qs[i] += s;
            rnea_derivatives_ad(
                &model,
                &mut dd,
                qs.as_slice(),
                v.as_slice(),
                a.as_slice(),
                None,
            )
            .unwrap();
            dd.dtau_dq.column(j).into_owned()
        };
        let fd = (col(h) - col(-h)) / (2.0 * h);
        for k in 0..model.nv {
            assert!(
                (tau[k].eps1eps2 - fd[k]).abs() < 1e-5,
                "({i},{j}) row {k}: {} vs {}",
                tau[k].eps1eps2,
                fd[k]
            );
        }
    }
}
