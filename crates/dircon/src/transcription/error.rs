//! Errors found in a problem declaration before anything is solved.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum TranscriptionError {
    #[error("mode `{mode}` names contact frame `{frame}`, which the model does not have")]
    UnknownFrame { mode: String, frame: String },
    #[error("mode `{mode}` has {knots} knots; a mode needs at least two")]
    TooFewKnots { mode: String, knots: usize },
    #[error(
        "mode `{mode}` has time-step bounds [{lower}, {upper}], which are empty or not positive"
    )]
    EmptyTimeStep {
        mode: String,
        lower: f64,
        upper: f64,
    },
    #[error("{what} `{name}` has lower bound {lower} above upper bound {upper}")]
    InvertedBounds {
        what: &'static str,
        name: String,
        lower: f64,
        upper: f64,
    },
    #[error("there is no joint named `{0}` in the model")]
    UnknownJoint(String),
    #[error("there is no extra variable named `{0}`")]
    UnknownVariable(String),
    #[error("{what} refers to mode {mode} knot {knot}, which does not exist")]
    NoSuchKnot {
        what: String,
        mode: usize,
        knot: usize,
    },
    #[error("{0}")]
    Invalid(String),
    #[error(
        "the model has nq = {nq} and nv = {nv}; DIRCON here needs nq == nv (a fixed or planar root)"
    )]
    UnsupportedModel { nq: usize, nv: usize },
    #[error("dynamics: {0}")]
    Dynamics(#[from] dynamics::DynamicsError),
}
