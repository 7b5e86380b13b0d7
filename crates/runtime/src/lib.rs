//! Real-time streaming of a planned gait to MIT motor drivers over
//! SocketCAN (issue 3; paper sections 4 and 5.3), and the run's MCAP log.
//!
//! The binary is a thin shell over these modules, one concern each:
//!
//! | module | concern |
//! | --- | --- |
//! | [`config`] | run settings (times, watchdog, margins), in loop periods |
//! | [`trajectory`] | loading and checking `trajectory.csv` |
//! | [`plan`] | the trajectory laid onto the bus map; held joints |
//! | [`sequence`] | the state machine: probe, enter, hold, approach, stream, stand, ramp down, exit; damping on faults |
//! | [`safety`] | faults, per-driver watchdog and reply bookkeeping, clamping |
//! | [`clock`], [`jitter`], [`rt`] | absolute-deadline ticks, timing statistics, SCHED_FIFO/mlockall |
//! | [`engine`] | the real-time loop itself |
//! | [`log`] | records, the bounded channel, the MCAP writer thread |
//! | [`read`], [`report`] | reading logs (whole or damaged), `runtime report` |
//! | [`cli`], [`app`], [`meta`] | the command line, the program, the run's metadata |

pub mod app;
pub mod cli;
pub mod clock;
pub mod config;
mod console;
pub mod engine;
pub mod jitter;
pub mod log;
pub mod meta;
pub mod plan;
pub mod read;
pub mod report;
pub mod rt;
pub mod safety;
pub mod sequence;
pub mod trajectory;

pub use config::Settings;
pub use engine::{Engine, RunResult, exit};
pub use plan::Plan;
pub use sequence::{Outcome, Phase};
pub use trajectory::TrajectoryFile;
