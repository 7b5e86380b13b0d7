//! What can go wrong, said so that a user can fix the input: bad files
//! and models are errors with the place at fault, never panics.

use std::path::PathBuf;

use crate::table::TableFault;
use thiserror::Error;

/// A series that cannot be read or built.  `line` is the file's line for
/// CSV text and the 1-based row for vectors.
#[derive(Debug, Error)]
pub enum SeriesError {
    #[error("cannot read {}: {source}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: {source}", path.display())]
    InFile {
        path: PathBuf,
        #[source]
        source: Box<SeriesError>,
    },
    #[error(transparent)]
    Table(#[from] TableFault),
    #[error("the first column must be `t`, found {found:?}")]
    FirstColumn { found: String },
    #[error("column {index} of the header has no name")]
    UnnamedColumn { index: usize },
    #[error("column {name:?} appears twice")]
    DuplicateColumn { name: String },
    #[error("line {row}: column {name} is not a finite number")]
    NotFinite { name: String, row: usize },
    #[error("line {line}: time {t} does not increase")]
    TimeNotIncreasing { line: usize, t: f64 },
    #[error("{rows} sample row(s): a series needs at least two")]
    TooShort { rows: usize },
    #[error("column {name} has {found} values where t has {expected}")]
    ColumnLength {
        name: String,
        found: usize,
        expected: usize,
    },
    #[error("no column {name}")]
    MissingColumn { name: String },
    #[error("mode {mode:?} does not follow the one before it or leaves the cycle [0, {period}] s")]
    BadModes { mode: String, period: f64 },
    #[error("a period of {period} s (and its stride) cannot hold samples spanning {span} s")]
    BadCycle { period: f64, span: f64 },
}

/// A robot model that cannot serve a series.
#[derive(Debug, Error)]
pub enum RobotError {
    #[error("the URDF does not parse: {0}")]
    Urdf(String),
    #[error("the planar model: {0}")]
    Model(#[from] dynamics::DynamicsError),
    #[error(
        "the model needs column {column} (for its coordinate {coordinate}), which the series lacks"
    )]
    MissingColumn { column: String, coordinate: String },
}

/// An MCAP log that cannot be written.
#[derive(Debug, Error)]
pub enum LogError {
    #[error("cannot create {}: {source}", path.display())]
    Create {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("writing {}: {source}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: mcap::McapError,
    },
    #[error(transparent)]
    Robot(#[from] RobotError),
}
