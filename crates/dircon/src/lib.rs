//! Symmetric DIRCON gait planner.

pub mod gait;
pub mod sqp;
pub mod transcription;
