//! Rigid-body dynamics of URDF robots, in the manner of Pinocchio: an
//! immutable [`Model`] built once from a URDF, a reusable [`Data`]
//! workspace, and the algorithms as plain functions over the two.
//!
//! Every algorithm is generic over the scalar ([`spatial::Scalar`]: `f64`
//! or a dual number), so that forward-mode automatic differentiation gives
//! exact first and second derivatives of the same code
//! ([`derivatives`]).

pub mod algorithms;
pub mod data;
pub mod derivatives;
pub mod dual;
pub mod error;
pub mod model;
pub mod spatial;

pub use algorithms::*;
pub use data::Data;
pub use dual::Dual;
pub use error::{DynamicsError, Result};
pub use model::{Frame, FrameKind, Joint, JointKind, MirrorMap, Model, RootJoint, build_model};
