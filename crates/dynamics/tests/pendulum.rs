//! Closed-form checks: a single and a double pendulum swinging about y.

use dynamics::{Data, RootJoint, aba, build_model, crba, nonlinear_effects, rnea};

const G: f64 = 9.81;

fn link(name: &str, mass: f64, com_z: f64, iyy: f64) -> String {
    format!(
        r#"<link name="{name}"><inertial><origin xyz="0 0 {com_z}"/><mass value="{mass}"/>
        <inertia ixx="{iyy}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{iyy}"/></inertial></link>"#
    )
}

fn joint(name: &str, parent: &str, child: &str, z: f64) -> String {
    format!(
        r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>
        <origin xyz="0 0 {z}"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="10"/></joint>"#
    )
}

#[test]
fn single_pendulum_matches_closed_form() {
    let (m, l, i) = (2.0, 0.7, 0.03);
    let urdf = format!(
        r#"<robot name="p"><link name="world"/>{}{}</robot>"#,
        link("bob", m, -l, i),
        joint("swing", "world", "bob", 0.0)
    );
    let model = build_model(&urdf, RootJoint::Fixed, &[]).unwrap();
    let mut data = Data::new(&model);
    for &th in &[-1.2, -0.3, 0.0, 0.4, 1.1] {
        let mass = crba(&model, &mut data, &[th]).unwrap()[(0, 0)];
        assert!((mass - (i + m * l * l)).abs() < 1e-12);
        let g = rnea(&model, &mut data, &[th], &[0.0], &[0.0]).unwrap()[0];
        assert!((g - m * G * l * th.sin()).abs() < 1e-12, "{g}");
        // A pendulum has no velocity-dependent torque about its own axis.
        let h = nonlinear_effects(&model, &mut data, &[th], &[3.0]).unwrap()[0];
        assert!((h - g).abs() < 1e-12);
        let tau = 0.8;
        let acc = aba(&model, &mut data, &[th], &[3.0], &[tau]).unwrap()[0];
        let expected = (tau - m * G * l * th.sin()) / (i + m * l * l);
        assert!((acc - expected).abs() < 1e-12, "{acc} vs {expected}");
    }
}

#[test]
fn double_pendulum_matches_closed_form() {
    let (m1, l1, c1, i1) = (1.5, 0.5, 0.22, 0.02);
    let (m2, c2, i2) = (0.9, 0.31, 0.011);
    let urdf = format!(
        r#"<robot name="dp"><link name="world"/>{}{}{}{}</robot>"#,
        link("upper", m1, -c1, i1),
        link("lower", m2, -c2, i2),
        joint("shoulder", "world", "upper", 0.0),
        joint("elbow", "upper", "lower", -l1)
    );
    let model = build_model(&urdf, RootJoint::Fixed, &[]).unwrap();
    let mut data = Data::new(&model);
    for &(t1, t2, d1, d2) in &[
        (0.3, -0.7, 1.2, -0.4),
        (-1.0, 1.3, -2.0, 0.5),
        (0.0, 0.0, 0.7, 0.9),
    ] {
        let (s2, cs2) = (f64::sin(t2), f64::cos(t2));
        let m11 = i1 + i2 + m1 * c1 * c1 + m2 * (l1 * l1 + c2 * c2 + 2.0 * l1 * c2 * cs2);
        let m12 = i2 + m2 * (c2 * c2 + l1 * c2 * cs2);
        let m22 = i2 + m2 * c2 * c2;
        let mm = crba(&model, &mut data, &[t1, t2]).unwrap().clone();
        for (got, want) in [
            (mm[(0, 0)], m11),
            (mm[(0, 1)], m12),
            (mm[(1, 0)], m12),
            (mm[(1, 1)], m22),
        ] {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
        let k = m2 * l1 * c2 * s2;
        let g1 = m1 * G * c1 * t1.sin() + m2 * G * (l1 * t1.sin() + c2 * (t1 + t2).sin());
        let g2 = m2 * G * c2 * (t1 + t2).sin();
        let h1 = -k * (2.0 * d1 * d2 + d2 * d2) + g1;
        let h2 = k * d1 * d1 + g2;
        let h = nonlinear_effects(&model, &mut data, &[t1, t2], &[d1, d2])
            .unwrap()
            .clone();
        assert!(
            (h[0] - h1).abs() < 1e-12 && (h[1] - h2).abs() < 1e-12,
            "{h} vs {h1} {h2}"
        );
        let tau = [0.4, -0.2];
        let acc = aba(&model, &mut data, &[t1, t2], &[d1, d2], &tau)
            .unwrap()
            .clone();
        let rhs = nalgebra::Vector2::new(tau[0] - h1, tau[1] - h2);
        let want = nalgebra::Matrix2::new(m11, m12, m12, m22)
            .try_inverse()
            .unwrap()
            * rhs;
        assert!((acc[0] - want[0]).abs() < 1e-10 && (acc[1] - want[1]).abs() < 1e-10);
    }
}
