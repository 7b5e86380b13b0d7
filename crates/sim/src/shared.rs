//! One physics world behind many per-joint driver models.
//!
//! canbus's simulated MIT drivers each own a `JointModel` and call
//! `step(torque, dt)` on it at their own step (100 us), then read
//! `position()` and `velocity()`.  A robot is one coupled system, so here
//! all joints share one [`SimRobot`] (`Arc<Mutex<..>>`) and each driver
//! gets a [`JointHandle`] with exactly those three methods.  A handle's
//! `step` records its torque and advances its own clock; the world takes a
//! physics step once every attached handle's clock has passed it, applying
//! each joint's mean torque over that step.  Drivers that tick in lockstep
//! therefore see the PD law closed at the physics rate; a driver that runs
//! ahead only sees the world catch up when the others arrive.
//!
//! Joints without a handle keep whatever [`Drive`] the robot had (the
//! caller sets them, e.g. the hip roll and yaw held by PD at zero).
//!
//! `sim` does not depend on canbus (canbus's `mit-sim` is the one that
//! links both), so the trait impl lives on canbus's side:
//!
//! ```ignore
//! impl canbus::sim::JointModel for PhysicsJoint {   // newtype over sim::JointHandle
//!     fn step(&mut self, torque: f32, dt: f32) { self.0.step(torque, dt) }
//!     fn position(&self) -> f32 { self.0.position() }
//!     fn velocity(&self) -> f32 { self.0.velocity() }
//! }
//! ```

use crate::driver::Drive;
use crate::error::Result;
use crate::robot::SimRobot;
use std::sync::{Arc, Mutex, MutexGuard};

/// Joint side to actuator side, as canbus's joint configuration maps them:
/// `p_motor = direction * (q - zero_offset) * gear_ratio`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorMap {
    pub direction: f64,
    pub zero_offset: f64,
    pub gear_ratio: f64,
}

impl ActuatorMap {
    pub const IDENTITY: Self = Self {
        direction: 1.0,
        zero_offset: 0.0,
        gear_ratio: 1.0,
    };

    fn position(&self, q: f64) -> f64 {
        self.direction * (q - self.zero_offset) * self.gear_ratio
    }
    fn velocity(&self, v: f64) -> f64 {
        self.direction * v * self.gear_ratio
    }
    /// The joint torque of an actuator torque (the gear multiplies it).
    fn joint_torque(&self, t: f64) -> f64 {
        self.direction * t * self.gear_ratio
    }
    fn actuator_torque(&self, tau: f64) -> f64 {
        if self.gear_ratio == 0.0 {
            0.0
        } else {
            self.direction * tau / self.gear_ratio
        }
    }
}

struct Slot {
    joint: usize,
    attached: bool,
    /// This handle's clock, ns on the robot's time line: integer, so that
    /// a million f32 steps of 100 us still add up to 100 s exactly.
    time: u64,
    /// Torque impulse and time submitted since the last physics step.
    impulse: f64,
    pending: f64,
    last: f64,
}

struct Shared {
    robot: SimRobot,
    slots: Vec<Slot>,
    /// The robot's time, ns (physics steps taken times the step).
    now: u64,
    diverged: bool,
}

fn nanos(seconds: f64) -> u64 {
    (seconds * 1e9).round().max(0.0) as u64
}

impl Shared {
    /// Physics steps while every attached handle is past the next one.
    fn advance(&mut self) {
        let h = self.robot.step_size();
        let step = nanos(h).max(1);
        while !self.diverged {
            let ready = self
                .slots
                .iter()
                .filter(|s| s.attached)
                .map(|s| s.time)
                .min();
            match ready {
                Some(t) if t >= self.now + step => {}
                _ => return,
            }
            for s in self.slots.iter_mut().filter(|s| s.attached) {
                let tau = if s.pending > 0.0 {
                    s.impulse / s.pending
                } else {
                    s.last
                };
                let used = s.pending.min(h);
                s.impulse -= tau * used;
                s.pending -= used;
                s.last = tau;
                // The slot's joint was checked when the handle was made.
                let _ = self.robot.set_drive(s.joint, Drive::Torque(tau));
            }
            self.now += step;
            if self.robot.step().is_err() {
                self.diverged = true;
            }
        }
    }
}

fn lock(m: &Mutex<Shared>) -> MutexGuard<'_, Shared> {
    // A panic elsewhere while holding the lock leaves a consistent world
    // (each step is applied whole); keep serving it.
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The robot shared by every joint's driver.
#[derive(Clone)]
pub struct SharedRobot {
    inner: Arc<Mutex<Shared>>,
}

impl SharedRobot {
    pub fn new(robot: SimRobot) -> Self {
        Self {
            inner: Arc::new(Mutex::new(Shared {
                now: nanos(robot.time()),
                robot,
                slots: Vec::new(),
                diverged: false,
            })),
        }
    }

    /// A handle for joint `name`, converting with `map`; from now on the
    /// joint is driven by the handle's torques.
    pub fn joint(&self, name: &str, map: ActuatorMap) -> Result<JointHandle> {
        let mut s = lock(&self.inner);
        let joint = s.robot.joint_index(name)?;
        s.robot.set_drive(joint, Drive::Torque(0.0))?;
        let time = s.now;
        s.slots.push(Slot {
            joint,
            attached: true,
            time,
            impulse: 0.0,
            pending: 0.0,
            last: 0.0,
        });
        Ok(JointHandle {
            shared: self.inner.clone(),
            slot: s.slots.len() - 1,
            joint,
            map,
        })
    }

    /// Runs `f` on the robot (to read its state, log it, or drive the
    /// joints that have no handle).
    pub fn with<R>(&self, f: impl FnOnce(&mut SimRobot) -> R) -> R {
        f(&mut lock(&self.inner).robot)
    }

    /// Whether the physics diverged (the world then stops advancing).
    pub fn diverged(&self) -> bool {
        lock(&self.inner).diverged
    }
}

/// One joint of a [`SharedRobot`], in actuator units: what a simulated
/// driver steps and reads.
pub struct JointHandle {
    shared: Arc<Mutex<Shared>>,
    slot: usize,
    joint: usize,
    map: ActuatorMap,
}

impl JointHandle {
    /// Applies actuator torque `torque` (N m) for `dt` seconds.
    pub fn step(&mut self, torque: f32, dt: f32) {
        let dt = f64::from(dt.max(0.0));
        let tau = self.map.joint_torque(f64::from(torque));
        let mut s = lock(&self.shared);
        let slot = &mut s.slots[self.slot];
        slot.time += nanos(dt);
        if tau.is_finite() {
            slot.impulse += tau * dt;
        }
        slot.pending += dt;
        s.advance();
    }

    /// Actuator position, rad.
    pub fn position(&self) -> f32 {
        let s = lock(&self.shared);
        self.map.position(s.robot.joint_state(self.joint).q) as f32
    }

    /// Actuator velocity, rad/s.
    pub fn velocity(&self) -> f32 {
        let s = lock(&self.shared);
        self.map.velocity(s.robot.joint_state(self.joint).v) as f32
    }

    /// Actuator torque the physics applied in its last step, N m.
    pub fn torque(&self) -> f32 {
        let s = lock(&self.shared);
        self.map
            .actuator_torque(s.robot.joint_state(self.joint).tau) as f32
    }

    /// The robot joint this handle drives.
    pub fn joint(&self) -> usize {
        self.joint
    }
}

impl Drop for JointHandle {
    /// A dropped driver no longer holds the world back, and its joint goes
    /// limp (no driver, no torque) until someone sets another drive.
    fn drop(&mut self) {
        let mut s = lock(&self.shared);
        s.slots[self.slot].attached = false;
        let _ = s.robot.set_drive(self.joint, Drive::Torque(0.0));
        s.advance();
    }
}
