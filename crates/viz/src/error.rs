//! Why a figure or an animation could not be made, said so that the
//! caller can fix the input; drawing never panics on bad data.

use std::path::PathBuf;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum VizError {
    #[error(transparent)]
    Series(#[from] gaitlog::SeriesError),
    #[error(transparent)]
    Robot(#[from] gaitlog::RobotError),
    #[error("{0}")]
    Input(String),
    #[error("cannot create {}: {source}", path.display())]
    Create {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("drawing {}: {message}", path.display())]
    Draw { path: PathBuf, message: String },
    #[error("the bundled font does not load")]
    Font,
}

impl VizError {
    pub(crate) fn input(message: impl Into<String>) -> Self {
        Self::Input(message.into())
    }
}
