//! DIRCON (Posa, Kuindersma and Tedrake, 2016): constrained direct
//! collocation over a sequence of contact modes joined by impact
//! ("virtual") knots, as a problem for the SQP solver. It knows robots
//! through `dynamics` and nothing of gaits: a gait is a [`DirconSpec`].

mod blocks;
mod build_blocks;
mod curvature;
mod diagnostics;
mod error;
mod guess;
mod hessian;
mod layout;
mod names;
mod nlp;
mod objective;
mod point;
mod problem;
pub mod solution;
mod solve;
mod sparsity;
pub mod spec;

pub use curvature::Curvature;
pub use diagnostics::RankReport;
pub use error::TranscriptionError;
pub use layout::{ForceSlot, IntervalVars, KnotVars, Layout};
pub use nlp::DirconNlp;
pub use problem::{Dircon, LinearRow};
pub use solution::{Knot, ModeTrajectory, Trajectory};
pub use solve::{DirconSolve, solve};
pub use spec::*;
