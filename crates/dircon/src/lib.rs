//! Symmetric DIRCON gait planner.
