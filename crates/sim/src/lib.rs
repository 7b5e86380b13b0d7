//! Dynamic simulation of the biped of `models/biped.urdf` in rapier3d
//! (issue 10): the planned gait tracked by PD drivers on a flat ground, as
//! the paper's section 5.2 checks every gait before the real robot.
//!
//! - [`track`]: offline tracking of a 100 Hz `trajectory.csv` for N
//!   cycles, returning a [`Report`] (serde, for `summary.json`) and an
//!   in-memory [`SimLog`] for plots, CSV and MCAP ([`mcap`]: the log in
//!   the project's shared MCAP layout); [`track_with_progress`] says how
//!   far it is.
//! - [`SimRobot`]: the stepping interface, one physics step at a time,
//!   joints driven by PD set-points ([`SetPoint`]) or torques.
//! - [`SharedRobot`] / [`JointHandle`]: the whole robot behind per-joint
//!   driver models (canbus's simulated MIT drivers), and the [`Gantry`]
//!   it hangs on until they are powered.
//! - [`Trajectory`]: the CSV reader of CONVENTIONS.md, gaitlog's (the
//!   runtime plays plans through the same one), re-exported.
//! - [`PhysicsModel`]: the rapier multibody built from our own
//!   `dynamics::Model`, read and written in its coordinates.
//!
//! The engine is rapier3d's reduced-coordinate multibody (f32, semi-
//! implicit Euler); `tests/engine_vs_dynamics.rs` checks it against an
//! RK4 integration of our own ABA.

pub mod config;
pub mod driver;
pub mod error;
pub mod fall;
pub mod gait;
pub mod gantry;
pub mod ground;
pub mod log;
pub mod mcap;
pub mod metrics;
pub mod model;
mod plan;
pub mod report;
pub mod robot;
pub mod shared;
pub mod track;
pub use gaitlog::trajectory;

pub use config::{Gains, SimConfig};
pub use driver::{Drive, SetPoint};
pub use error::{Result, SimError};
pub use fall::{Fall, FallDetector, FallReason};
pub use gantry::Gantry;
pub use ground::Ground;
pub use log::{LogSample, SimLog};
pub use model::{BuildOptions, PhysicsModel};
pub use report::Report;
pub use robot::{BaseState, JointState, RobotOptions, SimRobot};
pub use shared::{ActuatorMap, JointHandle, SharedRobot};
pub use track::{TrackOutcome, planar_robot, robot_at_start, track, track_with_progress};
pub use trajectory::Trajectory;
