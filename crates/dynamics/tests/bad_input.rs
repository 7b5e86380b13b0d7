//! Bad input gets a clear error that names the element, never a panic.

mod common;
use common::*;
use dynamics::{Data, DynamicsError, RootJoint, build_model, crba, rnea};

const LINK: &str = r#"<inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>"#;

fn robot(body: &str) -> String {
    format!(r#"<robot name="r">{body}</robot>"#)
}

fn link(name: &str) -> String {
    format!(r#"<link name="{name}">{LINK}</link>"#)
}

fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><axis xyz="0 1 0"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
    )
}

fn err(urdf: &str) -> DynamicsError {
    build_model(urdf, RootJoint::Fixed, &[]).unwrap_err()
}

#[test]
fn urdf_that_does_not_parse() {
    assert!(matches!(
        err("<robot name='x'><link name="),
        DynamicsError::UrdfParse(_)
    ));
}

#[test]
fn missing_links_are_named() {
    let e = err(&robot(
        &(link("a") + &joint("j", "revolute", "nowhere", "a")),
    ));
    assert_eq!(
        e,
        DynamicsError::MissingParentLink {
            joint: "j".into(),
            link: "nowhere".into()
        }
    );
    let e = err(&robot(&(link("a") + &joint("j", "revolute", "a", "ghost"))));
    assert_eq!(
        e,
        DynamicsError::MissingChildLink {
            joint: "j".into(),
            link: "ghost".into()
        }
    );
    assert!(e.to_string().contains("ghost"));
}

#[test]
fn several_roots_and_loops() {
    let e = err(&robot(&(link("a") + &link("b"))));
    assert!(
        matches!(e, DynamicsError::SeveralRoots(ref r) if r.len() == 2),
        "{e}"
    );
    let two_parents = link("a")
        + &link("b")
        + &link("c")
        + &joint("j1", "revolute", "a", "c")
        + &joint("j2", "revolute", "b", "c");
    assert!(matches!(
        err(&robot(&two_parents)),
        DynamicsError::KinematicLoop { .. }
    ));
    let cycle = link("r")
        + &link("b")
        + &link("c")
        + &joint("j1", "revolute", "b", "c")
        + &joint("j2", "revolute", "c", "b");
    assert!(matches!(
        err(&robot(&cycle)),
        DynamicsError::KinematicLoop { .. }
    ));
}

#[test]
fn bad_inertias_are_named() {
    let neg = r#"<link name="a"><inertial><mass value="-2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>"#;
    assert_eq!(
        err(&robot(neg)),
        DynamicsError::NonPositiveMass {
            link: "a".into(),
            mass: -2.0
        }
    );
    let zero = r#"<link name="a"><inertial><mass value="0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>"#;
    assert!(matches!(
        err(&robot(zero)),
        DynamicsError::NonPositiveMass { .. }
    ));
    let indefinite = r#"<link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="-0.1" iyz="0" izz="0.1"/></inertial></link>"#;
    assert!(
        matches!(err(&robot(indefinite)), DynamicsError::InvalidInertia { ref link, .. } if link == "a")
    );
    let triangle = r#"<link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.5"/></inertial></link>"#;
    assert!(matches!(
        err(&robot(triangle)),
        DynamicsError::InvalidInertia { .. }
    ));
}

#[test]
fn unsupported_joint_inside_the_tree() {
    for kind in ["floating", "planar", "spherical"] {
        let e = err(&robot(
            &(link("a") + &link("b") + &joint("odd", kind, "a", "b")),
        ));
        assert!(
            matches!(e, DynamicsError::UnsupportedJoint { ref joint, .. } if joint == "odd"),
            "{e}"
        );
    }
}

#[test]
fn unknown_names_and_limits() {
    let e = build_model(BIPED, RootJoint::Planar, &[("left_elbow".into(), 0.0)]).unwrap_err();
    assert_eq!(e, DynamicsError::UnknownLockedJoint("left_elbow".into()));
    assert_eq!(
        planar_biped().frame_id("nose").unwrap_err(),
        DynamicsError::UnknownFrame("nose".into())
    );
    let inverted = robot(
        &(link("a") + &link("b") + &joint("j", "revolute", "a", "b"))
            .replace(r#"lower="-1" upper="1""#, r#"lower="1" upper="-1""#),
    );
    assert!(matches!(
        err(&inverted),
        DynamicsError::InvalidLimits { .. }
    ));
}

#[test]
fn wrong_argument_sizes_and_non_unit_quaternions() {
    let model = planar_biped();
    let mut data = Data::new(&model);
    let e = crba(&model, &mut data, &[0.0; 8]).unwrap_err();
    assert_eq!(
        e,
        DynamicsError::WrongSize {
            what: "q",
            expected: 9,
            got: 8
        }
    );
    let e = rnea(&model, &mut data, &[0.0; 9], &[0.0; 10], &[0.0; 9]).unwrap_err();
    assert!(matches!(e, DynamicsError::WrongSize { what: "v", .. }));
    let mut q = [0.0; 9];
    q[4] = f64::NAN;
    assert!(matches!(
        crba(&model, &mut data, &q).unwrap_err(),
        DynamicsError::NonFinite {
            what: "q",
            index: 4
        }
    ));

    let free = free_biped();
    let mut data = Data::new(&free);
    let mut q = free.neutral();
    q[6] = 0.9;
    assert!(matches!(
        crba(&free, &mut data, q.as_slice()).unwrap_err(),
        DynamicsError::NonUnitQuaternion { .. }
    ));
}
