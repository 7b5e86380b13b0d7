//! Lines for the console, on standard output.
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
