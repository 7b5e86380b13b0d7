//! Errors of the simulator; each names the element at fault, so that a bad
//! URDF, configuration or trajectory is reported as such (exit code 2 in
//! the binaries) and never as a panic.

use std::path::PathBuf;
use thiserror::Error;

pub use crate::trajectory::TrajectoryError;

#[derive(Debug, Error)]
pub enum SimError {
    #[error("the robot model cannot be built: {0}")]
    Model(#[from] dynamics::DynamicsError),
    #[error("the URDF does not parse: {0}")]
    UrdfParse(String),
    #[error("link `{link}` has a collision geometry of kind {kind}; only boxes are simulated")]
    UnsupportedGeometry { link: String, kind: String },
    #[error("the free-flyer root is not simulated; use the planar or the fixed root")]
    UnsupportedRoot,
    #[error("{0}")]
    Trajectory(#[from] TrajectoryError),
    #[error("the trajectory names joint `{0}`, which the simulated robot does not have")]
    UnknownTrajectoryJoint(String),
    #[error("the trajectory has no `{0}` column; tracking from the plan's initial state needs it")]
    MissingBaseColumn(&'static str),
    #[error("cannot read configuration {}: {source}", path.display())]
    ConfigRead {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("configuration {origin}: {message}")]
    ConfigParse { origin: String, message: String },
    #[error("configuration: {0}")]
    ConfigInvalid(String),
    #[error("there is no joint named `{0}` in the simulated robot")]
    UnknownJoint(String),
    #[error("there is no frame {0} in the simulated robot")]
    UnknownFrame(String),
    #[error("rapier refused the multibody: {0}")]
    Engine(String),
    #[error("{what} has length {got}, the simulated robot needs {expected}")]
    WrongSize {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("{what} contains a non-finite value at index {index}")]
    NonFinite { what: &'static str, index: usize },
    #[error("the physics diverged at t = {time:.4} s (non-finite state)")]
    Diverged { time: f64 },
}

pub type Result<T> = std::result::Result<T, SimError>;
