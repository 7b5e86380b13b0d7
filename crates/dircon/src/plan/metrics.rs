//! The gait's figures of merit, from the solution's trajectory: specific
//! resistance (paper equation 9), peak torques, step lengths, support
//! durations and the left/right joint symmetry.

use crate::gait::symmetric::LEG_JOINTS;
use crate::transcription::Trajectory;
use dynamics::{Data, Model, forward_kinematics, frame_placement};
use serde::Serialize;
use std::collections::BTreeMap;

/// Standard gravity, as in the model.
const G: f64 = 9.81;
/// Step of the symmetry comparison, s.
const FINE_STEP: f64 = 1e-3;

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PerSide {
    pub left: f64,
    pub right: f64,
}

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PerJoint {
    pub overall: f64,
    pub per_joint: BTreeMap<String, f64>,
}

/// Trapezoids per knot interval in the energy integral (about 1 ms on the
/// gait's 19 ms intervals).
const POWER_SAMPLES: usize = 20;

/// SR = E / (M g d), E the integral of sum |tau_i omega_i| over the
/// Hermite velocities and first-order-hold torques, interval by interval.
///
/// Why by interval: the torques have a kink at every knot and the
/// velocities jump at every impact. On a uniform grid over the cycle, which
/// side of a jump a sample fell on moved with the last bits of the
/// durations, and the SR with it: by 1.4e-3 of itself between two
/// solutions whose objectives differed by 3e-14 of theirs (measured
/// 2026-12-24). Within an interval the integrand is smooth but where a
/// product changes sign.
pub fn specific_resistance(
    traj: &Trajectory,
    actuated_v: &[usize],
    mass: f64,
    distance: f64,
) -> f64 {
    let power = |m: usize, k: usize, s: f64| {
        let (_, v) = traj.state_in(m, k, s);
        let u = traj.input_in(m, k, s);
        actuated_v
            .iter()
            .enumerate()
            .map(|(j, &i)| (u[j] * v[i]).abs())
            .sum::<f64>()
    };
    let mut energy = 0.0;
    for (m, mode) in traj.modes.iter().enumerate() {
        for k in 0..mode.knots.len().saturating_sub(1) {
            let samples: Vec<f64> = (0..=POWER_SAMPLES)
                .map(|i| power(m, k, i as f64 / POWER_SAMPLES as f64))
                .collect();
            let inner: f64 = samples[1..POWER_SAMPLES].iter().sum();
            let ends = 0.5 * (samples[0] + samples[POWER_SAMPLES]);
            energy += mode.h * (ends + inner) / POWER_SAMPLES as f64;
        }
    }
    energy / (mass * G * distance)
}

/// The largest |u| of each input over the knots (first-order hold peaks
/// at knots).
pub fn peak_torque(traj: &Trajectory, names: &[String]) -> PerJoint {
    let mut per_joint = BTreeMap::new();
    for (j, name) in names.iter().enumerate() {
        let peak = traj
            .modes
            .iter()
            .flat_map(|m| m.knots.iter())
            .map(|k| k.u[j].abs())
            .fold(0.0, f64::max);
        per_joint.insert(name.clone(), peak);
    }
    let overall = per_joint.values().copied().fold(0.0, f64::max);
    PerJoint { overall, per_joint }
}

/// The heel's x at a mode's first knot (where that mode's stance foot
/// stands).
fn heel_x(model: &Model, traj: &Trajectory, mode: usize, side: &str) -> dynamics::Result<f64> {
    let mut data = Data::new(model);
    let q = traj.modes[mode].knots[0].q.as_slice().to_vec();
    forward_kinematics(model, &mut data, &q)?;
    let heel = model.frame_id(&format!("{side}_heel"))?;
    Ok(frame_placement(model, &data, heel)?.translation.x)
}

/// Step lengths of the three-mode gait: the right step ends where the
/// right foot lands (mode 1) ahead of the left foot (mode 0), the left step
/// where the left foot lands (mode 2) ahead of the right.
pub fn step_lengths(model: &Model, traj: &Trajectory) -> dynamics::Result<PerSide> {
    let x0 = heel_x(model, traj, 0, "left")?;
    let x1 = heel_x(model, traj, 1, "right")?;
    let x2 = heel_x(model, traj, 2, "left")?;
    Ok(PerSide {
        left: x2 - x1,
        right: x1 - x0,
    })
}

/// Left support is modes 0 and 2, right support mode 1.
pub fn support_durations(traj: &Trajectory) -> PerSide {
    let d = |m: usize| traj.modes[m].end() - traj.modes[m].start;
    PerSide {
        left: d(0) + d(2),
        right: d(1),
    }
}

/// RMS difference between each left-leg joint over the left support phase
/// (mode 2 then mode 0 of the next cycle: one contiguous phase) and its
/// right-leg twin over the right support phase (mode 1), both on a
/// normalised phase so that the two are time-aligned.
pub fn joint_symmetry(model: &Model, traj: &Trajectory) -> dynamics::Result<PerJoint> {
    let period = traj.duration();
    let (t1, t2) = (traj.modes[0].end(), traj.modes[1].end());
    let left_len = period - t2 + t1;
    let n = (left_len.max(t2 - t1) / FINE_STEP).ceil() as usize;
    let mut per_joint = BTreeMap::new();
    let mut total = 0.0;
    for j in LEG_JOINTS {
        let l = model.joints[model.joint_id(&format!("left_{j}"))?].idx_q;
        let r = model.joints[model.joint_id(&format!("right_{j}"))?].idx_q;
        let mut sum = 0.0;
        for i in 0..=n {
            let s = i as f64 / n as f64;
            let tl = t2 + s * left_len;
            // Joints are periodic: past the end, the next cycle's start.
            let tl = if tl > period { tl - period } else { tl };
            let ql = traj.state(tl).0[l];
            let qr = traj.state(t1 + s * (t2 - t1)).0[r];
            sum += (ql - qr).powi(2);
        }
        let mean = sum / (n + 1) as f64;
        total += mean;
        per_joint.insert(j.to_string(), mean.sqrt());
    }
    Ok(PerJoint {
        overall: (total / LEG_JOINTS.len() as f64).sqrt(),
        per_joint,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transcription::{Knot, ModeTrajectory};
    use nalgebra::DVector;

    /// One joint moving at `speed` under `torque` for `knots` knots `h`
    /// apart, from `start`.
    fn mode(start: f64, h: f64, knots: usize, speed: f64, torque: f64) -> ModeTrajectory {
        let v = |x: f64| DVector::from_element(1, x);
        ModeTrajectory {
            h,
            start,
            knots: (0..knots)
                .map(|k| Knot {
                    t: start + h * k as f64,
                    q: v(speed * h * k as f64),
                    v: v(speed),
                    a: v(0.0),
                    u: v(torque),
                    lambda: DVector::zeros(0),
                })
                .collect(),
            lambda_bar: Vec::new(),
            gamma: Vec::new(),
        }
    }

    #[test]
    fn the_energy_integral_is_exact_across_an_impact_off_the_millisecond_grid() {
        // 2 rad/s under 3 N m for 0.36030 s, then -1 rad/s under 3 N m
        // for 0.35970 s: E = 6 * 0.3603 + 3 * 0.3597 J, the velocity
        // jumping between two samples of a 1 ms grid over the cycle.
        let first = mode(0.0, 0.3603 / 10.0, 11, 2.0, 3.0);
        let second = mode(first.end(), 0.3597 / 10.0, 11, -1.0, 3.0);
        let traj = Trajectory {
            modes: vec![first, second],
            impulses: Vec::new(),
            extras: Vec::new(),
        };
        let (mass, distance) = (2.0, 0.5);
        let sr = specific_resistance(&traj, &[0], mass, distance);
        let exact = (6.0 * 0.3603 + 3.0 * 0.3597) / (mass * G * distance);
        assert!((sr - exact).abs() < 1e-12 * exact, "{sr} against {exact}");
    }
}
