//! The walking motion the solver starts from: the base moving forward at
//! the gait's mean speed, the stance foot flat on its foothold, the swing
//! foot flat on a smooth arc from one foothold to the next (zero speed at
//! lift-off and touchdown, so no impact), the leg joints by inverse
//! kinematics of the heel and toe. With the inputs and forces that
//! inverse dynamics gives it, every constraint but friction and the
//! clearance nearly holds; the straight-line guess violated the contact
//! rows by 11.6 and the solver's first step was a leap (see
//! `Dircon::fill_inverse_dynamics`).

use super::symmetric::{GaitProblem, LEG_JOINTS};
use crate::transcription::Dircon;
use dynamics::{Data, Model, forward_kinematics, frame_placement};

/// Where the heel is and how high the foot is lifted at one instant.
#[derive(Clone, Copy, Debug)]
struct FootTarget {
    heel_x: f64,
    height: f64,
}

/// Fraction of a leg's full length the guess stretches it to at most
/// (the default gait's guess reaches 0.971, so this leaves it as it was).
const REACH_MARGIN: f64 = 0.99;

/// One leg's joints and contact frames.
struct Leg {
    /// Configuration indices of hip pitch, knee and ankle.
    joints: [usize; 3],
    heel: usize,
    toe: usize,
    /// Joint id of the hip pitch.
    hip: usize,
    /// Hip to knee plus knee to ankle, in the sagittal plane.
    reach: f64,
    /// The ankle's offset from the heel (x, z) with the foot flat.
    heel_to_ankle: (f64, f64),
}

/// The walking motion of a gait problem.
pub struct WalkingMotion<'a> {
    model: &'a Model,
    standing: Vec<f64>,
    legs: [Leg; 2],
    /// Mode boundaries: left lift-off `t1`, left touchdown `t2`, period.
    t1: f64,
    t2: f64,
    period: f64,
    stride: f64,
    lift: f64,
}

/// A swing from `from` to `to` at phase `s` in [0, 1]: minimum jerk in x,
/// `64 s^3 (1 - s)^3` of the lift in height, both with zero speed and zero
/// acceleration at the ends (an acceleration at lift-off would ask the
/// stance foot to pull on the ground in the knot's inverse dynamics).
fn swing(from: f64, to: f64, s: f64, lift: f64) -> FootTarget {
    let s = s.clamp(0.0, 1.0);
    FootTarget {
        heel_x: from + (to - from) * s.powi(3) * (10.0 - 15.0 * s + 6.0 * s * s),
        height: lift * 64.0 * (s * (1.0 - s)).powi(3),
    }
}

fn stance(x: f64) -> FootTarget {
    FootTarget {
        heel_x: x,
        height: 0.0,
    }
}

/// `target`, or where the leg can put the heel nearest to it. A foot
/// target beyond the leg's reach (a stride too long for the legs) has no
/// pose; the inverse kinematics then wandered, its poses jumped from one
/// instant to the next, and the guess's differenced velocities and
/// accelerations were huge (collocation rows of 5e9 on a 2 m stride, which
/// the infeasibility report then named as the cause). Pulled to
/// [`REACH_MARGIN`] of the leg's length toward the hip, the ankle keeps the
/// knee a little bent (16 degrees for equal links) and the guess a smooth
/// motion whose feet miss their footholds.
fn within_reach(leg: &Leg, hip: (f64, f64), target: FootTarget) -> FootTarget {
    let (dx, dz) = leg.heel_to_ankle;
    let (ax, az) = (target.heel_x + dx - hip.0, target.height + dz - hip.1);
    let distance = ax.hypot(az);
    let longest = REACH_MARGIN * leg.reach;
    if distance <= longest {
        return target;
    }
    let scale = longest / distance;
    FootTarget {
        heel_x: hip.0 + ax * scale - dx,
        height: hip.1 + az * scale - dz,
    }
}

impl<'a> WalkingMotion<'a> {
    pub fn new(model: &'a Model, gait: &GaitProblem, problem: &Dircon) -> Result<Self, String> {
        let joint = |name: String| model.joint_id(&name).map_err(|e| e.to_string());
        let frame = |name: String| model.frame_id(&name).map_err(|e| e.to_string());
        // Link lengths and the flat foot's geometry from the standing pose.
        let mut data = Data::new(model);
        forward_kinematics(model, &mut data, &gait.standing).map_err(|e| e.to_string())?;
        let xz = |j: usize| {
            let p = data.o_m_i[j].translation;
            (p.x, p.z)
        };
        let distance = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).hypot(a.1 - b.1);
        let mut legs = Vec::new();
        for side in ["left", "right"] {
            let mut ids = [0; 3];
            for (slot, j) in ids.iter_mut().zip(LEG_JOINTS) {
                *slot = joint(format!("{side}_{j}"))?;
            }
            let heel = frame(format!("{side}_heel"))?;
            let heel_at = frame_placement(model, &data, heel)
                .map_err(|e| e.to_string())?
                .translation;
            let [hip, knee, ankle] = ids.map(xz);
            legs.push(Leg {
                joints: ids.map(|j| model.joints[j].idx_q),
                heel,
                toe: frame(format!("{side}_toe"))?,
                hip: ids[0],
                reach: distance(hip, knee) + distance(knee, ankle),
                heel_to_ankle: (ankle.0 - heel_at.x, ankle.1 - heel_at.z),
            });
        }
        let durations: Vec<f64> = problem
            .spec
            .modes
            .iter()
            .zip(&problem.layout.h_ref)
            .map(|(m, h)| (m.knots - 1) as f64 * h)
            .collect();
        let c = &gait.config;
        let [right, left] = [legs.pop(), legs.pop()].map(|l| l.expect("two legs"));
        Ok(Self {
            model,
            standing: gait.standing.clone(),
            legs: [left, right],
            t1: durations[0],
            t2: durations[0] + durations[1],
            period: durations.iter().sum(),
            stride: c.stride_m,
            lift: 0.5 * (c.clearance_m + c.swing_height_max_m),
        })
    }

    /// The feet at time `t`: left support on x = 0 then on the stride, the
    /// right foot's swing wrapping around the period.
    fn feet(&self, t: f64) -> [FootTarget; 2] {
        let (t1, t2, period, d) = (self.t1, self.t2, self.period, self.stride);
        let left = if t <= t1 {
            stance(0.0)
        } else if t < t2 {
            swing(0.0, d, (t - t1) / (t2 - t1), self.lift)
        } else {
            stance(d)
        };
        let right_swing = period - t2 + t1;
        let right = if t <= t1 {
            swing(
                -0.5 * d,
                0.5 * d,
                (t + period - t2) / right_swing,
                self.lift,
            )
        } else if t < t2 {
            stance(0.5 * d)
        } else {
            swing(0.5 * d, 1.5 * d, (t - t2) / right_swing, self.lift)
        };
        [left, right]
    }

    /// The configuration at time `t`.
    pub fn configuration(&self, t: f64) -> Vec<f64> {
        let mut q = self.standing.clone();
        // The base passes over the middle of the left support phase at its
        // centre time (the standing pose has the hips over the left heel's
        // foot at x = 0).
        let centre = 0.5 * (self.t1 + self.t2 - self.period);
        q[0] += self.stride * (t - centre) / self.period;
        let mut data = Data::new(self.model);
        // The hips do not move with the legs' joints.
        let hips = forward_kinematics(self.model, &mut data, &q).map(|()| {
            self.legs
                .each_ref()
                .map(|leg| data.o_m_i[leg.hip].translation)
        });
        for (i, (leg, target)) in self.legs.iter().zip(self.feet(t)).enumerate() {
            let target = match &hips {
                Ok(hips) => within_reach(leg, (hips[i].x, hips[i].z), target),
                Err(_) => target,
            };
            self.solve_leg(&mut data, &mut q, leg, target);
        }
        q
    }

    /// Newton's method on the leg's three joints for heel x, heel z and toe
    /// z (a flat foot), with a difference Jacobian: three unknowns, from the
    /// standing pose, converged in a handful of steps.
    fn solve_leg(&self, data: &mut Data<f64>, q: &mut [f64], leg: &Leg, target: FootTarget) {
        let residual = |data: &mut Data<f64>, q: &[f64]| -> Option<nalgebra::Vector3<f64>> {
            forward_kinematics(self.model, data, q).ok()?;
            let heel = frame_placement(self.model, data, leg.heel)
                .ok()?
                .translation;
            let toe = frame_placement(self.model, data, leg.toe).ok()?.translation;
            Some(nalgebra::Vector3::new(
                heel.x - target.heel_x,
                heel.z - target.height,
                toe.z - target.height,
            ))
        };
        for _ in 0..30 {
            let Some(r) = residual(data, q) else { return };
            if r.norm() < 1e-13 {
                return;
            }
            let mut jac = nalgebra::Matrix3::zeros();
            for (c, &i) in leg.joints.iter().enumerate() {
                let saved = q[i];
                q[i] = saved + 1e-7;
                let Some(rp) = residual(data, q) else { return };
                q[i] = saved;
                jac.set_column(c, &((rp - r) / 1e-7));
            }
            let Some(step) = jac.lu().solve(&r) else {
                return;
            };
            for (c, &i) in leg.joints.iter().enumerate() {
                q[i] -= step[c].clamp(-0.3, 0.3);
            }
        }
    }

    /// Configuration and velocity (central differences) at time `t`.
    pub fn state(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let dt = 1e-4;
        let (before, after) = (self.configuration(t - dt), self.configuration(t + dt));
        let v = before
            .iter()
            .zip(&after)
            .map(|(b, a)| (a - b) / (2.0 * dt))
            .collect();
        (self.configuration(t), v)
    }
}

impl GaitProblem {
    /// The initial guess of `problem` (built from this gait's spec): the
    /// walking motion at the knots, inputs and forces by inverse dynamics,
    /// the footholds where the motion puts them.
    pub fn walking_guess(&self, model: &Model, problem: &Dircon) -> Result<Vec<f64>, String> {
        let motion = WalkingMotion::new(model, self, problem)?;
        let mut z = problem.guess_from_trajectory(|t| motion.state(t));
        for (name, value) in [
            ("x1", 0.5 * self.config.stride_m),
            ("x2", self.config.stride_m),
        ] {
            if let Some(i) = problem.layout.extra(name) {
                z[i] = value;
            }
        }
        problem.project(&mut z);
        Ok(z)
    }
}
