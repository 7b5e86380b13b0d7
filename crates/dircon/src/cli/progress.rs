//! Progress bars for long work (several solves, a simulation): drawn on
//! standard error, so that standard output keeps the tables or the
//! `--json` text, and hidden by indicatif when standard error is not a
//! terminal (logs and pipes stay clean).

use indicatif::{ProgressBar, ProgressFinish, ProgressStyle};

/// A bar of `len` steps, or a hidden one when not `shown`; dropped (an
/// error on the way), it clears itself so that the message stands alone.
pub fn bar(len: u64, shown: bool) -> ProgressBar {
    if !shown {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len).with_finish(ProgressFinish::AndClear);
    if let Ok(style) =
        ProgressStyle::with_template("{bar:30} {pos}/{len} {msg} ({elapsed}, {eta} left)")
    {
        bar.set_style(style);
    }
    bar
}
