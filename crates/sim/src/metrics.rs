//! Running sums of a simulated run: tracking error per joint, energy
//! (paper equation 9's `E`), peak torques.  Fed every physics step and
//! every 100 Hz sample, summarised into the [`crate::Report`].

use crate::robot::SimRobot;

pub struct Metrics {
    /// Actuated joints: index in the robot and name.
    joints: Vec<(usize, String)>,
    /// Per actuated joint: sum of squared tracking errors, and count.
    sq_err: Vec<f64>,
    tracked: Vec<usize>,
    peak: Vec<f64>,
    /// `integral of sum_i |tau_i omega_i| dt`, J.
    pub energy: f64,
}

impl Metrics {
    pub fn new(robot: &SimRobot) -> Self {
        let names = robot.dof_names();
        let joints: Vec<(usize, String)> = robot
            .actuated()
            .into_iter()
            .map(|i| (i, names[i].to_string()))
            .collect();
        let n = joints.len();
        Self {
            joints,
            sq_err: vec![0.0; n],
            tracked: vec![0; n],
            peak: vec![0.0; n],
            energy: 0.0,
        }
    }

    /// After a physics step: the torques applied during it, at the joint
    /// speeds it ended with.  Absolute power, so that braking costs
    /// energy as on a real motor without regeneration (equation 9).
    pub fn record_step(&mut self, robot: &SimRobot) {
        let tau = robot.applied_torques();
        let v = robot.velocities();
        let mut power = 0.0;
        for (k, &(i, _)) in self.joints.iter().enumerate() {
            power += (tau[i] * v[i]).abs();
            self.peak[k] = self.peak[k].max(tau[i].abs());
        }
        self.energy += power * robot.step_size();
    }

    /// A tracking error sample: `planned` is the plan's position for robot
    /// joint `joint`, compared with the simulated one now.
    pub fn record_tracking(&mut self, robot: &SimRobot, joint: usize, planned: f64) {
        if let Some(k) = self.joints.iter().position(|(i, _)| *i == joint) {
            let e = robot.positions()[joint] - planned;
            self.sq_err[k] += e * e;
            self.tracked[k] += 1;
        }
    }

    /// RMS tracking error per joint that had samples, rad.
    pub fn tracking_rms(&self) -> Vec<(String, f64)> {
        self.joints
            .iter()
            .enumerate()
            .filter(|(k, _)| self.tracked[*k] > 0)
            .map(|(k, (_, name))| {
                (
                    name.clone(),
                    (self.sq_err[k] / self.tracked[k] as f64).sqrt(),
                )
            })
            .collect()
    }

    /// Peak absolute applied torque per actuated joint, N m.
    pub fn peak_torques(&self) -> Vec<(String, f64)> {
        self.joints
            .iter()
            .zip(&self.peak)
            .map(|((_, n), &p)| (n.clone(), p))
            .collect()
    }
}

/// Specific resistance `SR = E / (M g d)` (paper equation 9); `None` when
/// the robot did not move forward (SR is meaningless for `d <= 0`).
pub fn specific_resistance(energy: f64, mass: f64, gravity: f64, distance: f64) -> Option<f64> {
    (distance > 1e-6 && mass > 0.0 && gravity > 0.0).then(|| energy / (mass * gravity * distance))
}

#[cfg(test)]
mod tests {
    #[test]
    fn specific_resistance_is_energy_over_weight_times_distance() {
        let sr = super::specific_resistance(18.532 * 9.81 * 2.0 * 0.772, 18.532, 9.81, 2.0);
        assert!((sr.unwrap() - 0.772).abs() < 1e-12);
        assert_eq!(super::specific_resistance(1.0, 18.5, 9.81, 0.0), None);
        assert_eq!(super::specific_resistance(1.0, 18.5, 9.81, -0.3), None);
    }
}
