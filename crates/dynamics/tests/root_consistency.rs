//! The same URDF under every root kind gives consistent numbers: the planar
//! model equals the free-flyer model restricted to the sagittal plane.

mod common;
use common::*;
use dynamics::{Data, RootJoint, build_model, crba, frame_placement, kinetic_energy, rnea};
use nalgebra::{DMatrix, DVector, Vector3};

/// Maps a planar state (x, z, pitch, joints) to the free flyer's.
struct Embedding {
    q: DVector<f64>,
    v: DVector<f64>,
    a: DVector<f64>,
    /// v_free = P v_planar.
    p: DMatrix<f64>,
}

fn embed(qp: &DVector<f64>, vp: &DVector<f64>, ap: &DVector<f64>) -> Embedding {
    let nj = qp.len() - 3;
    let (x, z, th) = (qp[0], qp[1], qp[2]);
    let mut q = DVector::zeros(7 + nj);
    q[0] = x;
    q[2] = z;
    q[4] = (th / 2.0).sin();
    q[6] = (th / 2.0).cos();
    q.rows_mut(7, nj).copy_from(&qp.rows(3, nj));
    // Body-frame base velocity: R^T (xdot, 0, zdot), angular (0, thdot, 0).
    let (s, c) = th.sin_cos();
    let rt = nalgebra::Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c);
    let mut p = DMatrix::zeros(6 + nj, 3 + nj);
    let ex = rt * Vector3::x();
    let ez = rt * Vector3::z();
    for r in 0..3 {
        p[(r, 0)] = ex[r];
        p[(r, 1)] = ez[r];
    }
    p[(4, 2)] = 1.0;
    for k in 0..nj {
        p[(6 + k, 3 + k)] = 1.0;
    }
    let v = &p * vp;
    // d/dt (R^T v_w) = R^T a_w - w x v_body.
    let mut a = &p * ap;
    let w = Vector3::new(0.0, vp[2], 0.0);
    let vb = Vector3::new(v[0], v[1], v[2]);
    let corr = w.cross(&vb);
    for r in 0..3 {
        a[r] -= corr[r];
    }
    Embedding { q, v, a, p }
}

#[test]
fn planar_model_is_the_free_flyer_in_the_sagittal_plane() {
    let locks = planar_locks();
    let planar = build_model(BIPED, RootJoint::Planar, &locks).unwrap();
    let free = build_model(BIPED, RootJoint::FreeFlyer, &locks).unwrap();
    let fixed = build_model(BIPED, RootJoint::Fixed, &locks).unwrap();
    assert_eq!((planar.nv, free.nv, fixed.nv), (9, 12, 6));
    let (mut dp, mut df, mut dx) = (Data::new(&planar), Data::new(&free), Data::new(&fixed));
    let mut r = rng(7);
    for _ in 0..30 {
        let qp = random_q(&planar, &mut r);
        let vp = random_vec(9, 2.0, &mut r);
        let ap = random_vec(9, 5.0, &mut r);
        let e = embed(&qp, &vp, &ap);

        let mp = crba(&planar, &mut dp, qp.as_slice()).unwrap().clone();
        let mf = crba(&free, &mut df, e.q.as_slice()).unwrap().clone();
        assert!((&mp - e.p.transpose() * &mf * &e.p).amax() < 1e-10);

        let tp = rnea(
            &planar,
            &mut dp,
            qp.as_slice(),
            vp.as_slice(),
            ap.as_slice(),
        )
        .unwrap()
        .clone();
        let tf = rnea(
            &free,
            &mut df,
            e.q.as_slice(),
            e.v.as_slice(),
            e.a.as_slice(),
        )
        .unwrap()
        .clone();
        assert!(
            (&tp - e.p.transpose() * &tf).amax() < 1e-9,
            "{tp} vs {}",
            e.p.transpose() * &tf
        );

        let kp = kinetic_energy(&planar, &mut dp, qp.as_slice(), vp.as_slice()).unwrap();
        let kf = kinetic_energy(&free, &mut df, e.q.as_slice(), e.v.as_slice()).unwrap();
        assert!((kp - kf).abs() < 1e-10);

        for name in ["left_toe", "right_heel", "base_link", "left_thigh"] {
            let a = frame_placement(&planar, &dp, planar.frame_id(name).unwrap()).unwrap();
            let b = frame_placement(&free, &df, free.frame_id(name).unwrap()).unwrap();
            assert!((a.translation - b.translation).amax() < 1e-12, "{name}");
            assert!((a.rotation - b.rotation).amax() < 1e-12, "{name}");
        }

        // With the base at rest and at the origin, the fixed-base model's
        // joint torques are the planar model's joint rows.
        let mut q0 = qp.clone();
        q0.rows_mut(0, 3).fill(0.0);
        let mut v0 = vp.clone();
        v0.rows_mut(0, 3).fill(0.0);
        let mut a0 = ap.clone();
        a0.rows_mut(0, 3).fill(0.0);
        let tp0 = rnea(
            &planar,
            &mut dp,
            q0.as_slice(),
            v0.as_slice(),
            a0.as_slice(),
        )
        .unwrap()
        .clone();
        let tx = rnea(
            &fixed,
            &mut dx,
            &q0.as_slice()[3..],
            &v0.as_slice()[3..],
            &a0.as_slice()[3..],
        )
        .unwrap()
        .clone();
        assert!((tp0.rows(3, 6) - tx).amax() < 1e-10);
    }
}
