//! Simulated MIT drivers: [`SimDriver`] is one driver's state machine,
//! [`SimServer`] answers for many of them on one [`crate::bus::Bus`].

mod driver;
mod joint;
#[cfg(feature = "physics")]
pub mod physics;
mod server;

pub use driver::{DEFAULT_STEP, DEFAULT_WATCHDOG, DriverParams, DriverStats, Mode, SimDriver};
pub use joint::{JointModel, RigidJoint};
pub use server::{ServerStats, SimHandle, SimServer};

use crate::config::{BusMap, JointConfig};

impl SimDriver {
    /// A driver as the bus map describes it, with a [`RigidJoint`] that
    /// starts at the joint's configured initial position.
    pub fn from_config(j: &JointConfig, map: &BusMap) -> Self {
        let q0 = j.motor_position(j.sim.initial_position);
        let model = RigidJoint::new(
            f64::from(j.sim.inertia),
            f64::from(j.sim.damping),
            q0.into(),
        );
        Self::with_model(j, map, Box::new(model))
    }

    /// A driver as the bus map describes it (ids, ranges, watchdog, step,
    /// torque limit) moving `model`.
    pub fn with_model(j: &JointConfig, map: &BusMap, model: Box<dyn JointModel>) -> Self {
        let mut p = DriverParams::new(j.can_id, j.master_id, j.ranges);
        p.reply_len = j.reply_len;
        p.watchdog = map.sim.watchdog();
        p.step = map.sim.step();
        p.torque_limit = j.sim.torque_limit.unwrap_or(j.ranges.t.max);
        Self::new(p, model)
    }
}

impl SimServer {
    /// Drivers for every joint of the bus map.
    pub fn from_config(map: &BusMap) -> Self {
        Self::new(
            map.joints
                .iter()
                .map(|j| SimDriver::from_config(j, map))
                .collect(),
        )
    }
}
