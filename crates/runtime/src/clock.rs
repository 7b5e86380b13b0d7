//! The loop's clock: absolute deadlines on CLOCK_MONOTONIC, slept to with
//! `clock_nanosleep(TIMER_ABSTIME)`.  Deadlines are `epoch + k * period`,
//! computed, never accumulated, so sleeping late once does not shift every
//! later period.  A slot whose deadline has passed before the loop got to
//! sleep for it is skipped (and counted) rather than run late: the drivers
//! see a missing period, never a burst of them.
//!
//! Slow time ([`Ticker::slowed`], `--slow-time N`, virtual buses only): the
//! run's clock runs N times slower than CLOCK_MONOTONIC, so each 10 ms
//! period of the run lasts N x 10 ms of wall time.  Every time the loop
//! sees (deadlines, wake-ups, receive windows, the log's times) is on the
//! run's clock, so the schedule, the timeouts counted in periods and the
//! log are those of a 100 Hz run.

use std::time::{Duration, Instant};

use nix::errno::Errno;
use nix::sys::time::TimeSpec;
use nix::time::{ClockId, ClockNanosleepFlags, clock_gettime, clock_nanosleep};

/// Monotonic time, ns.  `clock_gettime(CLOCK_MONOTONIC)` cannot fail on
/// Linux; should it, 0 makes the next wait return at once.
fn monotonic_ns() -> u64 {
    clock_gettime(ClockId::CLOCK_MONOTONIC)
        .map(|t| t.tv_sec() as u64 * 1_000_000_000 + t.tv_nsec() as u64)
        .unwrap_or(0)
}

/// One period's start.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Tick {
    /// Slot index; consecutive unless slots were skipped.
    pub k: u64,
    /// The slot's deadline, ns since the epoch.
    pub deadline_ns: u64,
    /// When the loop woke, ns since the epoch.
    pub wake_ns: u64,
    /// Slots skipped just before this one.
    pub skipped: u64,
}

impl Tick {
    pub fn latency_ns(&self) -> u64 {
        self.wake_ns.saturating_sub(self.deadline_ns)
    }
}

pub struct Ticker {
    period_ns: u64,
    /// Wall ns per ns of the run's clock (1 but in slow time).
    slow_time: u64,
    epoch_ns: u64,
    epoch: Instant,
    next: u64,
    /// Times a slot was missed, and slots skipped in all.
    pub overruns: u64,
    pub skipped: u64,
}

impl Ticker {
    /// Slot 0's deadline is now; the epoch of every log time.
    pub fn new(period_ns: u64) -> Self {
        Self::slowed(period_ns, 1)
    }

    /// A ticker whose clock runs `slow_time` times slower than wall time.
    pub fn slowed(period_ns: u64, slow_time: u32) -> Self {
        // Instant is CLOCK_MONOTONIC on Linux; taken back to back, the two
        // epochs agree to well under a microsecond.
        let epoch = Instant::now();
        let epoch_ns = monotonic_ns();
        Self {
            period_ns,
            slow_time: u64::from(slow_time.max(1)),
            epoch_ns,
            epoch,
            next: 0,
            overruns: 0,
            skipped: 0,
        }
    }

    pub fn period_ns(&self) -> u64 {
        self.period_ns
    }

    /// ns since the epoch.
    pub fn now_ns(&self) -> u64 {
        monotonic_ns().saturating_sub(self.epoch_ns) / self.slow_time
    }

    /// The `Instant` of a time since the epoch, for the bus's deadlines.
    pub fn instant_at(&self, ns: u64) -> Instant {
        self.epoch + Duration::from_nanos(ns * self.slow_time)
    }

    /// Sleeps until the next slot's deadline and returns it.
    pub fn wait(&mut self) -> Tick {
        let mut k = self.next;
        let now = self.now_ns();
        let mut skipped = 0;
        if k > 0 && now >= k * self.period_ns {
            // Late for slot k: it is skipped with every other slot whose
            // deadline has passed.
            let next = now / self.period_ns + 1;
            skipped = next - k;
            k = next;
            self.overruns += 1;
            self.skipped += skipped;
        }
        let deadline_ns = k * self.period_ns;
        let abs = self.epoch_ns + deadline_ns * self.slow_time;
        let ts = TimeSpec::new((abs / 1_000_000_000) as i64, (abs % 1_000_000_000) as i64);
        // EINTR: sleep again to the same absolute deadline; any other
        // result (done, or an error no retry fixes) goes on.
        while clock_nanosleep(
            ClockId::CLOCK_MONOTONIC,
            ClockNanosleepFlags::TIMER_ABSTIME,
            &ts,
        ) == Err(Errno::EINTR)
        {}
        self.next = k + 1;
        Tick {
            k,
            deadline_ns,
            wake_ns: self.now_ns(),
            skipped,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_follow_absolute_deadlines() {
        let mut t = Ticker::new(2_000_000);
        let first = t.wait();
        assert_eq!((first.k, first.skipped), (0, 0));
        let mut last = first;
        for _ in 0..5 {
            let tick = t.wait();
            assert!(tick.wake_ns >= tick.deadline_ns);
            assert_eq!(tick.deadline_ns, tick.k * 2_000_000);
            last = tick;
        }
        assert!(last.k >= 5);
    }

    #[test]
    fn slow_time_stretches_the_periods_on_the_wall() {
        let start = Instant::now();
        let mut t = Ticker::slowed(1_000_000, 5);
        let mut last = t.wait();
        for _ in 0..4 {
            last = t.wait();
        }
        // 1 ms periods on the run's clock, each 5 ms on the wall.
        assert!(last.k >= 4, "{last:?}");
        assert_eq!(last.deadline_ns, last.k * 1_000_000);
        assert!(last.wake_ns >= last.deadline_ns);
        assert!(start.elapsed() >= Duration::from_nanos(5 * last.deadline_ns));
        assert!(u128::from(t.now_ns()) * 5 <= start.elapsed().as_nanos());
    }

    #[test]
    fn a_late_loop_skips_slots_instead_of_bursting() {
        let mut t = Ticker::new(2_000_000);
        t.wait();
        std::thread::sleep(Duration::from_millis(7));
        let tick = t.wait();
        // Slots 1 to 3 (deadlines 2, 4, 6 ms) passed during the 7 ms.
        assert!(tick.skipped >= 3, "{tick:?}");
        assert_eq!(tick.k, tick.skipped + 1);
        assert!(tick.deadline_ns >= 7_000_000);
        assert_eq!((t.overruns, t.skipped), (1, tick.skipped));
        let next = t.wait();
        assert_eq!((next.k, next.skipped), (tick.k + 1, 0));
    }
}
