//! Real-time set-up of the process: lock memory (no page faults in the
//! loop) and run the loop thread under SCHED_FIFO.  Both need privileges
//! (root, CAP_SYS_NICE / CAP_IPC_LOCK, or rtprio / memlock limits); without
//! them the run goes on with a plain note, because a development machine
//! or a simulated bus works without them, only with more jitter.

use nix::sys::mman::{MlockAllFlags, mlockall};
use serde::Serialize;

/// What the set-up achieved, for the console and the log's metadata.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct RtStatus {
    /// `Ok(priority)` or why not.
    pub sched_fifo: Result<i32, String>,
    pub mlockall: Result<(), String>,
}

impl RtStatus {
    /// One line per item: what is in force or what to do about it.
    pub fn notes(&self) -> Vec<String> {
        let mut out = Vec::new();
        match &self.sched_fifo {
            Ok(p) => out.push(format!("loop thread runs under SCHED_FIFO priority {p}")),
            Err(e) if e.starts_with("disabled") => out.push(format!("note: no SCHED_FIFO ({e})")),
            Err(e) => out.push(format!(
                "note: no SCHED_FIFO ({e}); the loop runs with normal scheduling and more \
                 jitter. Run as root, or grant CAP_SYS_NICE or an rtprio limit (ulimit -r)"
            )),
        }
        match &self.mlockall {
            Ok(()) => out.push("memory locked (mlockall)".to_string()),
            Err(e) if e.starts_with("disabled") => {
                out.push(format!("note: memory not locked ({e})"))
            }
            Err(e) => out.push(format!(
                "note: memory not locked ({e}); page faults may delay the loop. Run as root, \
                 or raise the memlock limit (ulimit -l)"
            )),
        }
        out
    }
}

/// Locks current and future memory (unless `lock` is false), and puts the
/// calling thread under SCHED_FIFO at `priority` (0 = do not).
pub fn setup(priority: i32, lock: bool) -> RtStatus {
    let mlock = if lock {
        mlockall(MlockAllFlags::MCL_CURRENT | MlockAllFlags::MCL_FUTURE)
            .map_err(|e| format!("mlockall: {e}"))
    } else {
        Err("disabled by --no-mlock".to_string())
    };
    let fifo = if priority <= 0 {
        Err("disabled by --rt-priority 0".to_string())
    } else {
        set_fifo(priority)
    };
    RtStatus {
        sched_fifo: fifo,
        mlockall: mlock,
    }
}

fn set_fifo(priority: i32) -> Result<i32, String> {
    // SAFETY: plain libc calls on the current thread with a valid,
    // initialised sched_param; no memory is shared.
    let (min, max) = unsafe {
        (
            libc::sched_get_priority_min(libc::SCHED_FIFO),
            libc::sched_get_priority_max(libc::SCHED_FIFO),
        )
    };
    let p = priority.clamp(min, max);
    let param = libc::sched_param { sched_priority: p };
    let rc = unsafe { libc::pthread_setschedparam(libc::pthread_self(), libc::SCHED_FIFO, &param) };
    if rc == 0 {
        Ok(p)
    } else {
        Err(format!(
            "pthread_setschedparam: {}",
            nix::errno::Errno::from_raw(rc)
        ))
    }
}

/// Puts the calling thread back to normal scheduling (the loop thread,
/// once the loop is over, so the shutdown work does not hog a CPU).
pub fn leave_fifo() {
    let param = libc::sched_param { sched_priority: 0 };
    // SAFETY: as in set_fifo.  A failure leaves the thread as it was.
    unsafe {
        libc::pthread_setschedparam(libc::pthread_self(), libc::SCHED_OTHER, &param);
    }
}
