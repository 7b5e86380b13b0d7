//! The SQP algorithm, written once against the small interfaces of
//! `traits.rs`; the concrete pieces (Clarabel QPs, faer factorisations, the
//! merit function, the recording) live beside this folder.
pub(crate) mod iterate;
pub(crate) mod least_change;
pub(crate) mod linesearch;
pub(crate) mod multipliers;
pub(crate) mod projection;
pub(crate) mod residuals;
pub(crate) mod solver;
pub(crate) mod stagnation;
pub(crate) mod step;
pub(crate) mod traits;
