//! Typed errors.  Each says what was wrong with which input, so that a
//! caller can tell a bad frame from a dead bus from a bad file.

use std::path::PathBuf;

use thiserror::Error;

/// A frame that cannot be decoded as what it was expected to be.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum DecodeError {
    #[error("{frame} frame with {got} data bytes; expected {expected}")]
    WrongDlc {
        frame: &'static str,
        got: usize,
        expected: &'static str,
    },
    #[error("reply from motor id {id}, which is not on the bus map")]
    UnknownMotor { id: u8 },
    #[error("reply names motor id {got}, but it answers for motor id {expected}")]
    IdMismatch { expected: u8, got: u8 },
    #[error("frame on CAN id {can_id:#05x}, which no driver of the bus map replies on")]
    UnexpectedCanId { can_id: u16 },
    #[error("garbage frame: {reason}")]
    Garbage { reason: &'static str },
}

/// A range that cannot be encoded.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum RangeError {
    #[error("range of {field} is not finite")]
    NotFinite { field: &'static str },
    #[error("range of {field} is empty: min {min} is not below max {max}")]
    Empty {
        field: &'static str,
        min: f32,
        max: f32,
    },
    #[error("gain ranges must not go below zero")]
    NegativeGain,
}

/// A frame that cannot be built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum FrameError {
    #[error("CAN id {id:#x} is not a standard 11-bit id")]
    IdTooLarge { id: u32 },
    #[error("{len} data bytes; a classic CAN frame holds at most 8")]
    TooLong { len: usize },
}

/// Transport failures.  [`BusError::is_fault`] tells which mean the bus can
/// no longer be trusted (the runtime stops on them).
#[derive(Debug, Error)]
pub enum BusError {
    #[error("cannot open CAN interface {iface}: {source}")]
    Open {
        iface: String,
        #[source]
        source: std::io::Error,
    },
    #[error(
        "transmit queue of {iface} is full (ENOBUFS): frames are not leaving; is the bus connected and terminated?"
    )]
    TxQueueFull { iface: String },
    #[error("{iface} is bus-off: the controller stopped after too many errors")]
    BusOff { iface: String },
    #[error("CAN error frame on {iface}: {description}")]
    ErrorFrame { iface: String, description: String },
    #[error(
        "{iface}: the kernel dropped {dropped} received frame(s): this socket's receive queue was full"
    )]
    RxDropped { iface: String, dropped: u32 },
    #[error("I/O error on {iface}: {source}")]
    Io {
        iface: String,
        #[source]
        source: std::io::Error,
    },
    #[error("the in-process bus was closed")]
    Closed,
}

impl BusError {
    /// True for the errors after which no further traffic can be trusted:
    /// a full transmit queue, bus-off, a closed bus, an I/O failure.  An
    /// error frame (e.g. a warning level reached) and frames the kernel
    /// dropped from a full receive queue are reported but are not by
    /// themselves faults: the frames still arriving can be trusted, and a
    /// caller that counts replies sees which ones are missing.
    pub fn is_fault(&self) -> bool {
        !matches!(self, Self::ErrorFrame { .. } | Self::RxDropped { .. })
    }
}

/// A bus map (`models/can.toml`) that cannot be used.
#[derive(Debug, Error)]
pub enum ConfigError {
    #[error("cannot read {}: {source}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: {message}", path.display())]
    Parse { path: PathBuf, message: String },
    #[error("joint {joint}: unknown motor preset {preset:?}; known presets: {known}")]
    UnknownPreset {
        joint: String,
        preset: String,
        known: String,
    },
    #[error("joints {first} and {second} both use CAN id {can_id}")]
    DuplicateCanId {
        can_id: u16,
        first: String,
        second: String,
    },
    #[error("joint name {name} appears twice")]
    DuplicateName { name: String },
    #[error("joint {joint}: {field}: {reason}")]
    Invalid {
        joint: String,
        field: &'static str,
        reason: String,
    },
    #[error("joint {joint}: ranges: {source}")]
    Range {
        joint: String,
        #[source]
        source: RangeError,
    },
    #[error("the bus map has no joints")]
    Empty,
}
