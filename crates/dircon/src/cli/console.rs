//! Text for the console, on standard output and standard error.
//!
//! `println!` panics when standard output is a pipe whose reader has gone
//! (`dircon plan | head`). Here such a reader is no error: every command
//! prints after it has written its files, and the rest of the text has
//! nobody left to read it. Any other failure to write (a full disk under a
//! redirection) is one, and says so.

use super::Failure;
use anyhow::anyhow;
use std::fmt::Display;
use std::io::{self, Write};

/// Writes `text` to standard output (see the module's note).
pub fn print(text: impl Display) -> Result<(), Failure> {
    let mut out = io::stdout().lock();
    match write!(out, "{text}").and_then(|()| out.flush()) {
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
        result => {
            result.map_err(|e| Failure::BadInput(anyhow!("cannot write to standard output: {e}")))
        }
    }
}

/// `println!` through [`print`]: `outln!("{x}")?`.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::cli::console::print(format_args!("{}\n", format_args!($($arg)*)))
    };
}
pub(crate) use outln;

/// Writes `text` to standard error as far as it can: it carries the
/// error that ends the command, and `eprintln!` would panic when standard
/// error is a pipe whose reader has gone (`dircon plan 2>&1 | head -1`),
/// turning the command's own exit code into 101. Standard error is the
/// last resort, so what it cannot take is dropped.
pub fn print_err(text: impl Display) {
    let mut err = io::stderr().lock();
    let _ = write!(err, "{text}").and_then(|()| err.flush());
}
