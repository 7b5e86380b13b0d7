//! Bad problem declarations get a clear error before anything is solved.

mod hopper;
use dircon::transcription::*;
use hopper::*;

fn err(spec: DirconSpec) -> TranscriptionError {
    match Dircon::new(&hopper(), spec) {
        Ok(_) => panic!("accepted a bad declaration"),
        Err(e) => e,
    }
}

#[test]
fn unknown_contact_frame() {
    let mut spec = drop_and_land(5);
    spec.modes[1].contacts[0].points[0].frame = "heel".into();
    let e = err(spec);
    assert_eq!(
        e,
        TranscriptionError::UnknownFrame {
            mode: "stance".into(),
            frame: "heel".into()
        }
    );
    assert!(e.to_string().contains("heel"));
}

#[test]
fn mode_with_one_knot() {
    let mut spec = drop_and_land(5);
    spec.modes[0].knots = 1;
    assert_eq!(
        err(spec),
        TranscriptionError::TooFewKnots {
            mode: "flight".into(),
            knots: 1
        }
    );
}

#[test]
fn empty_time_step_bounds() {
    let mut spec = drop_and_land(5);
    spec.modes[1].h_min = 0.05;
    spec.modes[1].h_max = 0.01;
    assert!(matches!(
        err(spec),
        TranscriptionError::EmptyTimeStep { .. }
    ));
    let mut spec = drop_and_land(5);
    spec.modes[0].h_min = 0.0;
    assert!(matches!(
        err(spec),
        TranscriptionError::EmptyTimeStep { .. }
    ));
}

#[test]
fn limits_with_lower_above_upper() {
    let mut spec = drop_and_land(5);
    spec.limits.position.push(("hip".into(), 0.5, -0.5));
    let e = err(spec);
    assert!(
        matches!(e, TranscriptionError::InvertedBounds { ref name, .. } if name == "hip"),
        "{e}"
    );
    let mut spec = drop_and_land(5);
    spec.extra_variables[0].lower = 2.0;
    assert!(matches!(
        err(spec),
        TranscriptionError::InvertedBounds { .. }
    ));
}

#[test]
fn unknown_names() {
    let mut spec = drop_and_land(5);
    spec.actuated.push("elbow".into());
    assert_eq!(err(spec), TranscriptionError::UnknownJoint("elbow".into()));
    let mut spec = drop_and_land(5);
    spec.linear_constraints.push(LinearConstraint {
        name: "late".into(),
        terms: vec![(
            Var::Q {
                mode: 1,
                knot: 9,
                index: 0,
            },
            1.0,
        )],
        lower: 0.0,
        upper: 0.0,
    });
    assert!(matches!(
        err(spec),
        TranscriptionError::NoSuchKnot { knot: 9, .. }
    ));
}
