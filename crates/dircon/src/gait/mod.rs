//! The paper's gait problems as DIRCON declarations: the symmetric
//! three-phase gait and the original-DIRCON baseline.

pub mod config;
pub mod motion;
pub mod symmetric;

pub use config::{GaitConfig, Weights};
pub use motion::WalkingMotion;
pub use symmetric::{GaitKind, GaitProblem, PLANAR_LOCKS, planar_model};
