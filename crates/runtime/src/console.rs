//! Lines for the console, on standard output and standard error.
//!
//! `println!` panics when standard output is a pipe whose reader has gone
//! (`runtime report run.mcap | head`); the runtime then reported an
//! internal error, and before a run it would not have started it. A
//! reader that has gone is no error here.

use std::fmt;
use std::io::{self, Write};

/// Writes `text` to standard output; `Err` only for a failure other than
/// a reader that has gone (a full disk under a redirection, say).
pub fn write(text: fmt::Arguments<'_>) -> io::Result<()> {
    let mut out = io::stdout().lock();
    match out.write_fmt(text).and_then(|()| out.flush()) {
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
        result => result,
    }
}

/// A line of a run's progress or summary: informational, since the run's
/// log holds the record, so a line that cannot be written does not stop
/// the run (nor is it retried).
macro_rules! say {
    ($($arg:tt)*) => {{
        let _ = $crate::console::write(format_args!("{}\n", format_args!($($arg)*)));
    }};
}
pub(crate) use say;

/// A line for standard error (errors, warnings, the signal thread's
/// notices), written as far as it can be: `eprintln!` panics when standard
/// error is a pipe whose reader has gone (`runtime ... 2>&1 | tee`, the
/// `tee` killed), and a panic in the signal thread, or in the panic hook,
/// aborted the whole process in the middle of a run. Standard error is the
/// last resort, so a line it cannot take is dropped.
pub fn write_err(text: fmt::Arguments<'_>) {
    let mut err = io::stderr().lock();
    let _ = err.write_fmt(text).and_then(|()| err.flush());
}

/// `eprintln!` through [`write_err`].
macro_rules! complain {
    ($($arg:tt)*) => {
        $crate::console::write_err(format_args!("{}\n", format_args!($($arg)*)))
    };
}
pub(crate) use complain;
