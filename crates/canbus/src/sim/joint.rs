//! What a simulated driver moves.  The driver computes the torque (its PD
//! law, saturation); a [`JointModel`] turns torque into motion.  A physics
//! simulator can stand behind the trait later, one joint per driver.

/// The mechanics behind one actuator output, in actuator units (rad, rad/s,
/// N m at the actuator's output shaft).
pub trait JointModel: Send {
    /// Applies `torque` for `dt` seconds.
    fn step(&mut self, torque: f32, dt: f32);
    /// Position, rad.
    fn position(&self) -> f32;
    /// Velocity, rad/s.
    fn velocity(&self) -> f32;
}

/// A rigid inertia with viscous damping: `I dv/dt = tau - b v`, integrated
/// with semi-implicit Euler (velocity first), which stays stable for the
/// PD law as long as `kd dt / I` and `kp dt^2 / I` are well below 1: hence
/// the fine step of the driver.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidJoint {
    /// kg m^2, as seen at the actuator output (rotor and link reflected).
    pub inertia: f64,
    /// N m s/rad.
    pub damping: f64,
    pub q: f64,
    pub v: f64,
}

impl RigidJoint {
    pub fn new(inertia: f64, damping: f64, q0: f64) -> Self {
        Self {
            inertia,
            damping,
            q: q0,
            v: 0.0,
        }
    }
}

impl JointModel for RigidJoint {
    fn step(&mut self, torque: f32, dt: f32) {
        let dt = f64::from(dt);
        let acc = (f64::from(torque) - self.damping * self.v) / self.inertia;
        self.v += acc * dt;
        self.q += self.v * dt;
    }
    fn position(&self) -> f32 {
        self.q as f32
    }
    fn velocity(&self) -> f32 {
        self.v as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_torque_accelerates() {
        let mut j = RigidJoint::new(0.5, 0.0, 0.0);
        for _ in 0..1000 {
            j.step(1.0, 1e-3);
        }
        // a = 2 rad/s^2 for 1 s
        assert!((j.velocity() - 2.0).abs() < 1e-4);
        assert!((j.position() - 1.0).abs() < 1e-2);
    }

    #[test]
    fn damping_slows_down() {
        let mut j = RigidJoint::new(0.1, 1.0, 0.0);
        j.v = 1.0;
        for _ in 0..1000 {
            j.step(0.0, 1e-3);
        }
        assert!(j.velocity().abs() < 1e-3);
    }
}
