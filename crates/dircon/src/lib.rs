//! Symmetric DIRCON gait planner.

pub mod gait;
pub mod plan;
pub mod sqp;
pub mod transcription;
