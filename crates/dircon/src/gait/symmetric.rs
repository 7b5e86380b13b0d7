//! The symmetric three-phase gait of the paper (section 3) and its
//! baseline, the original DIRCON planner (section 5.3), as declarations.
//!
//! Modes: 0 left support, 1 right support, 2 left support; flat two-point
//! feet (heel x and z, toe z: three independent rows, so a flat foot gives
//! no redundant row). Periodicity ties only the joints: with both ends in
//! left support and the footholds a stride apart, the base's position and
//! velocity rows would follow from the foot and joint rows (redundant rows
//! ruin convergence, issue 7).

use super::config::GaitConfig;
use crate::transcription::{
    Anchor, Axis, Contact, ContactAxis, ContactPoint, Costs, DirconSpec, ExtraVariable, FrameBound,
    LimitOverrides, LinearConstraint, Mode, StateCost, Var,
};
use dynamics::{Data, Model, RootJoint, build_model, forward_kinematics, frame_placement};

/// The joints locked at zero in the planar model.
pub const PLANAR_LOCKS: [&str; 4] = [
    "left_hip_roll",
    "left_hip_yaw",
    "right_hip_roll",
    "right_hip_yaw",
];

/// The paper's planar 9-DoF model of a biped URDF.
pub fn planar_model(urdf: &str) -> dynamics::Result<Model> {
    let locks: Vec<(String, f64)> = PLANAR_LOCKS.iter().map(|n| (n.to_string(), 0.0)).collect();
    build_model(urdf, RootJoint::Planar, &locks)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GaitKind {
    Symmetric,
    Baseline,
}

pub(crate) const LEG_JOINTS: [&str; 3] = ["hip_pitch", "knee", "ankle"];

/// A gait problem: its declaration and what the outputs need to know.
pub struct GaitProblem {
    pub kind: GaitKind,
    pub config: GaitConfig,
    pub spec: DirconSpec,
    /// The standing configuration with the left heel at x = 0.
    pub standing: Vec<f64>,
}

fn foot(side: &str, foothold: &str, friction: f64) -> Contact {
    let z = || ContactAxis {
        axis: Axis::Z,
        anchor: Anchor::Fixed(0.0),
    };
    Contact {
        name: format!("{side}_foot"),
        points: vec![
            ContactPoint {
                frame: format!("{side}_heel"),
                axes: vec![
                    ContactAxis {
                        axis: Axis::X,
                        anchor: Anchor::Variable {
                            name: foothold.into(),
                            offset: 0.0,
                        },
                    },
                    z(),
                ],
            },
            ContactPoint {
                frame: format!("{side}_toe"),
                axes: vec![z()],
            },
        ],
        friction,
        normal: Axis::Z,
    }
}

fn eq(name: String, terms: Vec<(Var, f64)>, value: f64) -> LinearConstraint {
    LinearConstraint {
        name,
        terms,
        lower: value,
        upper: value,
    }
}

impl GaitProblem {
    pub fn new(model: &Model, kind: GaitKind, config: GaitConfig) -> Result<Self, String> {
        config.validate()?;
        let c = &config;
        let [n0, n1, n2] = c.knots;
        let half = 0.5 * c.period_s;
        let idx = |name: &str| {
            model
                .joint_id(name)
                .map(|j| model.joints[j].idx_v)
                .map_err(|e| e.to_string())
        };
        // Left support is split between modes 0 and 2; each part may take
        // 30 % to 170 % of half of it. Right support (mode 1) takes H/2 in
        // the symmetric gait; in the baseline, any share of H.
        let h_side = |n: usize| {
            (
                0.3 * 0.5 * half / (n - 1) as f64,
                1.7 * 0.5 * half / (n - 1) as f64,
            )
        };
        let (h0, h2) = (h_side(n0), h_side(n2));
        let h1 = match kind {
            GaitKind::Symmetric => (half / (n1 - 1) as f64, half / (n1 - 1) as f64),
            GaitKind::Baseline => (0.3 * half / (n1 - 1) as f64, 1.7 * half / (n1 - 1) as f64),
        };
        let mode = |name: &str, side: &str, foothold: &str, knots: usize, h: (f64, f64)| Mode {
            name: name.into(),
            contacts: vec![foot(side, foothold, c.friction)],
            knots,
            h_min: h.0,
            h_max: h.1,
        };
        let modes = vec![
            mode("left_support_0", "left", "x0", n0, h0),
            mode("right_support", "right", "x1", n1, h1),
            mode("left_support_2", "left", "x2", n2, h2),
        ];
        let extra = |name: &str, lower: f64, upper: f64| ExtraVariable {
            name: name.into(),
            lower,
            upper,
            initial: 0.0,
        };
        let mut extras = vec![
            extra("x0", 0.0, 0.0),
            extra("x1", -1.0, 1.0),
            extra("x2", -1.0, 1.0),
        ];
        let mut linear = vec![eq(
            "stride".into(),
            vec![
                (Var::Extra("x2".into()), 1.0),
                (Var::Extra("x0".into()), -1.0),
            ],
            c.stride_m,
        )];
        let last = [n0 - 1, n1 - 1, n2 - 1];
        // Periodicity of the joints; the base follows (module docs).
        for side in ["left", "right"] {
            for j in LEG_JOINTS {
                let i = idx(&format!("{side}_{j}"))?;
                for (what, make) in [("q", 0usize), ("v", 1)] {
                    let var = |mode, knot| match make {
                        0 => Var::Q {
                            mode,
                            knot,
                            index: i,
                        },
                        _ => Var::V {
                            mode,
                            knot,
                            index: i,
                        },
                    };
                    linear.push(eq(
                        format!("periodic_{what}.{side}_{j}"),
                        vec![(var(2, last[2]), 1.0), (var(0, 0), -1.0)],
                        0.0,
                    ));
                }
            }
        }
        if kind == GaitKind::Symmetric {
            extras.push(extra("slack", -c.slack_bound, c.slack_bound));
            // x1 - x0 = (0.5 + s)(x2 - x0), with x2 - x0 the stride: linear.
            linear.push(eq(
                "foothold".into(),
                vec![
                    (Var::Extra("x1".into()), 1.0),
                    (Var::Extra("x0".into()), -1.0),
                    (Var::Extra("slack".into()), -c.stride_m),
                ],
                0.5 * c.stride_m,
            ));
            linear.push(eq(
                "duration".into(),
                vec![
                    (Var::H { mode: 0 }, (n0 - 1) as f64),
                    (Var::H { mode: 2 }, (n2 - 1) as f64),
                ],
                half,
            ));
            // State exchange at the ends of modes 0 and 1. Both ends are
            // double-support instants (the stance foot and the landing foot
            // flat on the ground); given the hip and knee angles, the two
            // flat-foot conditions fix both ankles, so exchanging the ankle
            // angles too would add two redundant rows (found by the rank
            // check). The ankle velocities are exchanged.
            for j in LEG_JOINTS {
                let (l, r) = (idx(&format!("left_{j}"))?, idx(&format!("right_{j}"))?);
                for (a, b, tag) in [(l, r, "left_to_right"), (r, l, "right_to_left")] {
                    if j != "ankle" {
                        linear.push(eq(
                            format!("exchange_q.{tag}.{j}"),
                            vec![
                                (
                                    Var::Q {
                                        mode: 0,
                                        knot: last[0],
                                        index: a,
                                    },
                                    1.0,
                                ),
                                (
                                    Var::Q {
                                        mode: 1,
                                        knot: last[1],
                                        index: b,
                                    },
                                    -1.0,
                                ),
                            ],
                            0.0,
                        ));
                    }
                    linear.push(eq(
                        format!("exchange_v.{tag}.{j}"),
                        vec![
                            (
                                Var::V {
                                    mode: 0,
                                    knot: last[0],
                                    index: a,
                                },
                                1.0,
                            ),
                            (
                                Var::V {
                                    mode: 1,
                                    knot: last[1],
                                    index: b,
                                },
                                -1.0,
                            ),
                        ],
                        0.0,
                    ));
                }
            }
        } else {
            linear.push(eq(
                "duration".into(),
                vec![
                    (Var::H { mode: 0 }, (n0 - 1) as f64),
                    (Var::H { mode: 1 }, (n1 - 1) as f64),
                    (Var::H { mode: 2 }, (n2 - 1) as f64),
                ],
                c.period_s,
            ));
        }
        let frame_bounds = swing_bounds(c);
        let actuated: Vec<String> = ["left", "right"]
            .iter()
            .flat_map(|s| LEG_JOINTS.iter().map(move |j| format!("{s}_{j}")))
            .collect();
        let standing = standing_pose(model, c)?;
        let mut posture = Vec::new();
        for (mode, knot) in [(0, 0), (2, last[2])] {
            let coordinates = (3..model.nv).map(|i| (i, standing[i])).collect();
            posture.push(StateCost {
                mode,
                knot,
                coordinates,
                weight: c.weights.posture,
            });
        }
        let spec = DirconSpec {
            modes,
            limits: LimitOverrides {
                position: Vec::new(),
                velocity: actuated
                    .iter()
                    .map(|n| (n.clone(), c.velocity_limit))
                    .collect(),
                effort: actuated
                    .iter()
                    .map(|n| (n.clone(), c.torque_limit_nm))
                    .collect(),
            },
            actuated,
            extra_variables: extras,
            linear_constraints: linear,
            frame_bounds,
            costs: Costs {
                effort: c.weights.effort,
                smoothness: c.weights.smoothness,
                state: posture,
                extra_quadratic: if kind == GaitKind::Symmetric {
                    vec![("slack".into(), c.weights.slack)]
                } else {
                    vec![]
                },
            },
        };
        Ok(Self {
            kind,
            config,
            spec,
            standing,
        })
    }
}

/// Swing-foot heel and toe heights: never below the ground, at most the
/// bound, and at least the clearance away from lift-off and touchdown.
fn swing_bounds(c: &GaitConfig) -> Vec<FrameBound> {
    let [n0, n1, n2] = c.knots;
    let mut out = Vec::new();
    // (mode, swinging side, knots since lift-off at knot 0, knots to touchdown at knot 0)
    let phases = [
        (0, "right", n2 - 1, n0 - 1),
        (1, "left", 0, n1 - 1),
        (2, "right", 0, n2 - 1 + n0 - 1),
    ];
    for (mode, side, since0, until0) in phases {
        let n = c.knots[mode];
        for point in ["heel", "toe"] {
            let (mut clear, mut free) = (Vec::new(), Vec::new());
            for k in 0..n {
                let since = since0 + k;
                let until = until0 - k.min(until0);
                if since == 0 || until == 0 {
                    continue; // on the ground: the contact rows hold it
                }
                if since >= c.clearance_liftoff_knots && until >= c.clearance_touchdown_knots {
                    clear.push(k);
                } else {
                    free.push(k);
                }
            }
            for (knots, lower, tag) in [(clear, c.clearance_m, "clearance"), (free, 0.0, "height")]
            {
                if knots.is_empty() {
                    continue;
                }
                out.push(FrameBound {
                    name: format!("swing_{tag}.{side}_{point}"),
                    mode,
                    knots,
                    frame: format!("{side}_{point}"),
                    axis: Axis::Z,
                    lower,
                    upper: c.swing_height_max_m,
                });
            }
        }
    }
    out
}

/// The standing configuration: both legs in the standing pose, soles on
/// the ground, the left heel at x = 0.
fn standing_pose(model: &Model, c: &GaitConfig) -> Result<Vec<f64>, String> {
    let mut q = vec![0.0; model.nv];
    for side in ["left", "right"] {
        for (j, v) in LEG_JOINTS.iter().zip(c.standing_pose) {
            let id = model
                .joint_id(&format!("{side}_{j}"))
                .map_err(|e| e.to_string())?;
            q[model.joints[id].idx_q] = v;
        }
    }
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &q).map_err(|e| e.to_string())?;
    let heel = model.frame_id("left_heel").map_err(|e| e.to_string())?;
    let p = frame_placement(model, &data, heel)
        .map_err(|e| e.to_string())?
        .translation;
    q[0] = -p.x;
    q[1] = -p.z;
    Ok(q)
}
