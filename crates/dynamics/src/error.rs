//! Errors of model building and of the algorithms' argument checks.

use thiserror::Error;

/// Everything that can go wrong in this crate; each names the element at fault.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DynamicsError {
    #[error("the URDF does not parse: {0}")]
    UrdfParse(String),
    #[error("joint `{joint}` names parent link `{link}`, which the URDF does not have")]
    MissingParentLink { joint: String, link: String },
    #[error("joint `{joint}` names child link `{link}`, which the URDF does not have")]
    MissingChildLink { joint: String, link: String },
    #[error("the URDF has several root links (links that are no joint's child): {0:?}")]
    SeveralRoots(Vec<String>),
    #[error("the URDF has no root link: every link is a child, so the joints form a loop")]
    NoRoot,
    #[error("link `{link}` is the child of several joints ({joints:?}): a kinematic loop")]
    KinematicLoop { link: String, joints: Vec<String> },
    #[error("link `{link}` has a non-positive mass {mass}")]
    NonPositiveMass { link: String, mass: f64 },
    #[error("link `{link}` has an inertia that is not physically valid: {reason}")]
    InvalidInertia { link: String, reason: String },
    #[error("joint `{joint}` has type {kind}, which is not supported inside the tree")]
    UnsupportedJoint { joint: String, kind: String },
    #[error("joint `{joint}` has a zero axis")]
    ZeroAxis { joint: String },
    #[error("joint `{joint}` has lower limit {lower} above upper limit {upper}")]
    InvalidLimits {
        joint: String,
        lower: f64,
        upper: f64,
    },
    #[error("there is no joint named `{0}` to lock")]
    UnknownLockedJoint(String),
    #[error("joint `{0}` cannot be locked: only revolute and prismatic joints can")]
    UnlockableJoint(String),
    #[error("there is no frame named `{0}`")]
    UnknownFrame(String),
    #[error("there is no joint named `{0}`")]
    UnknownJoint(String),
    #[error("frame name `{0}` is used twice")]
    DuplicateFrame(String),
    #[error("{what} has length {got}, the model needs {expected}")]
    WrongSize {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("the free-flyer quaternion has norm {norm}, it must be unit (within 1e-6)")]
    NonUnitQuaternion { norm: f64 },
    #[error("{what} contains a non-finite value at index {index}")]
    NonFinite { what: &'static str, index: usize },
}

pub type Result<T> = std::result::Result<T, DynamicsError>;
