//! What plots, logs and animations of a gait share.
//!
//! - [`GaitSeries`]: the samples of `trajectory.csv` (CONVENTIONS.md) in
//!   memory, by column name, with the contact modes, period and stride
//!   the file cannot carry; built from CSV text or from vectors.
//! - [`Robot`]: the planar model of a URDF and its link tree, giving the
//!   world pose of every link at every sample by the `dynamics` crate's
//!   forward kinematics.
//! - The MCAP layout of every log of the project, plan, simulation and
//!   runtime alike: the shared [`topic`]s, their [`message`] builders and
//!   the [`writer`] that registers and writes them; [`write_plan_mcap`]
//!   writes a plan's log.
//! - [`Trajectory`]: the strict reader of `trajectory.csv` that the
//!   simulator and the runtime play plans from.
//! - [`table`]: the CSV tokeniser under both readers, whose
//!   [`TableFault`](table::TableFault)s name the line and column at fault.
//! - [`python`]: the same logs read by Foxglove's Python reader, for
//!   tests.
//! - [`synthetic`]: a plausible walking gait made from scratch, for tests
//!   and demonstrations that need a gait without planning one.

mod csv;
pub mod error;
pub mod message;
pub mod modes;
pub mod plan;
pub mod python;
pub mod robot;
pub mod series;
pub mod synthetic;
pub mod table;
pub mod topic;
pub mod trajectory;
pub mod writer;

pub use error::{LogError, RobotError, SeriesError};
pub use modes::{Interval, Mode, Side};
pub use plan::{PlanLog, PlanLogOptions, write_plan_mcap};
pub use robot::{Link, Robot, Workspace};
pub use series::GaitSeries;
pub use topic::Topic;
pub use trajectory::{Trajectory, TrajectoryError};
pub use writer::McapLog;
