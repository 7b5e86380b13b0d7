//! A planar one-legged hopper (base, hip, telescopic leg, foot point): a
//! small test robot for the DIRCON transcription that is not a biped.
#![allow(dead_code)]

use dircon::transcription::*;
use dynamics::{Model, RootJoint, build_model};

pub const HOPPER: &str = r#"<robot name="hopper">
  <link name="base"><inertial><origin xyz="0 0 0"/><mass value="2.0"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="thigh"><inertial><origin xyz="0 0 -0.15"/><mass value="0.3"/>
    <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.001"/></inertial></link>
  <link name="shin"><inertial><origin xyz="0 0 -0.15"/><mass value="0.2"/>
    <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.001"/></inertial></link>
  <link name="foot"/>
  <joint name="hip" type="revolute"><parent link="base"/><child link="thigh"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="30" velocity="20"/></joint>
  <joint name="leg" type="prismatic"><parent link="thigh"/><child link="shin"/>
    <origin xyz="0 0 -0.3"/><axis xyz="0 0 -1"/><limit lower="-0.15" upper="0.15" effort="200" velocity="5"/></joint>
  <joint name="foot_fixed" type="fixed"><parent link="shin"/><child link="foot"/>
    <origin xyz="0 0 -0.3"/></joint>
</robot>"#;

pub fn hopper() -> Model {
    build_model(HOPPER, RootJoint::Planar, &[]).unwrap()
}

pub fn foot_contact() -> Contact {
    Contact {
        name: "foot".into(),
        points: vec![ContactPoint {
            frame: "foot".into(),
            axes: vec![
                ContactAxis {
                    axis: Axis::X,
                    anchor: Anchor::Variable {
                        name: "touchdown_x".into(),
                        offset: 0.0,
                    },
                },
                ContactAxis {
                    axis: Axis::Z,
                    anchor: Anchor::Fixed(0.0),
                },
            ],
        }],
        friction: 1.0,
        normal: Axis::Z,
    }
}

/// Fall from rest at 1 m with the body pitched, land (an impact) and come
/// to rest standing upright: righting the body swings the hip, so the
/// dynamics in stance are nonlinear.
pub fn drop_and_land(knots: usize) -> DirconSpec {
    let fix = |name: &str, var: Var, value: f64| LinearConstraint {
        name: name.into(),
        terms: vec![(var, 1.0)],
        lower: value,
        upper: value,
    };
    let mut linear = Vec::new();
    let start = [0.0, 1.0, 0.2, -0.2, 0.0];
    for (i, &x) in start.iter().enumerate() {
        linear.push(fix(
            &format!("start_q[{i}]"),
            Var::Q {
                mode: 0,
                knot: 0,
                index: i,
            },
            x,
        ));
        linear.push(fix(
            &format!("start_v[{i}]"),
            Var::V {
                mode: 0,
                knot: 0,
                index: i,
            },
            0.0,
        ));
    }
    let last = knots - 1;
    for i in 2..5 {
        linear.push(fix(
            &format!("final_v[{i}]"),
            Var::V {
                mode: 1,
                knot: last,
                index: i,
            },
            0.0,
        ));
    }
    linear.push(fix(
        "final_pitch",
        Var::Q {
            mode: 1,
            knot: last,
            index: 2,
        },
        0.0,
    ));
    DirconSpec {
        modes: vec![
            Mode {
                name: "flight".into(),
                contacts: vec![],
                knots,
                h_min: 0.01,
                h_max: 0.08,
            },
            Mode {
                name: "stance".into(),
                contacts: vec![foot_contact()],
                knots,
                h_min: 0.01,
                h_max: 0.08,
            },
        ],
        actuated: vec!["hip".into(), "leg".into()],
        extra_variables: vec![ExtraVariable {
            name: "touchdown_x".into(),
            lower: -1.0,
            upper: 1.0,
            initial: 0.0,
        }],
        linear_constraints: linear,
        costs: Costs {
            effort: 1.0,
            smoothness: 0.01,
            ..Costs::default()
        },
        ..DirconSpec::default()
    }
}
