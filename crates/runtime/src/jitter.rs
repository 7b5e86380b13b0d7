//! Loop timing statistics without allocating in the loop: fixed histograms
//! (1 us bins) filled as the loop runs, read at the end.

use serde::Serialize;

use crate::clock::Tick;

/// Bins of 1 us up to this; beyond, only the maximum is exact.
const BINS: usize = 50_000;

/// A histogram of durations in microseconds.
pub struct Histogram {
    bins: Vec<u32>,
    count: u64,
    sum_ns: u128,
    max_ns: u64,
}

impl Default for Histogram {
    fn default() -> Self {
        Self {
            bins: vec![0; BINS + 1],
            count: 0,
            sum_ns: 0,
            max_ns: 0,
        }
    }
}

impl Histogram {
    pub fn record(&mut self, ns: u64) {
        let us = (ns / 1000) as usize;
        self.bins[us.min(BINS)] += 1;
        self.count += 1;
        self.sum_ns += u128::from(ns);
        self.max_ns = self.max_ns.max(ns);
    }

    pub fn count(&self) -> u64 {
        self.count
    }

    /// The `p` quantile (0..=1), ns, to the bin's upper edge (so "p99 <= x"
    /// holds); the exact maximum for samples past the last bin.
    pub fn quantile(&self, p: f64) -> u64 {
        if self.count == 0 {
            return 0;
        }
        let rank = ((p * self.count as f64).ceil() as u64).clamp(1, self.count);
        let mut seen = 0u64;
        for (us, &n) in self.bins.iter().enumerate() {
            seen += u64::from(n);
            if seen >= rank {
                return if us == BINS {
                    self.max_ns
                } else {
                    ((us as u64 + 1) * 1000).min(self.max_ns)
                };
            }
        }
        self.max_ns
    }

    pub fn summary(&self) -> Spread {
        Spread {
            p50_ns: self.quantile(0.5),
            p99_ns: self.quantile(0.99),
            max_ns: self.max_ns,
            mean_ns: if self.count == 0 {
                0
            } else {
                (self.sum_ns / u128::from(self.count)) as u64
            },
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub struct Spread {
    pub p50_ns: u64,
    pub p99_ns: u64,
    pub max_ns: u64,
    pub mean_ns: u64,
}

/// The loop's timing: wake-up latency after each deadline, the period
/// between consecutive wake-ups (its deviation from nominal) and the
/// compute time of each period.
#[derive(Default)]
pub struct LoopTiming {
    pub latency: Histogram,
    pub period_error: Histogram,
    pub compute: Histogram,
    period_sum_ns: u128,
    periods: u64,
    last_wake: Option<(u64, u64)>,
}

impl LoopTiming {
    pub fn woke(&mut self, t: &Tick, period_ns: u64) {
        self.latency.record(t.latency_ns());
        if let Some((k, wake)) = self.last_wake
            && t.k == k + 1
        {
            let p = t.wake_ns.saturating_sub(wake);
            self.period_error.record(p.abs_diff(period_ns));
            self.period_sum_ns += u128::from(p);
            self.periods += 1;
        }
        self.last_wake = Some((t.k, t.wake_ns));
    }

    pub fn worked(&mut self, ns: u64) {
        self.compute.record(ns);
    }

    pub fn summary(&self, period_ns: u64, overruns: u64, skipped: u64) -> TimingSummary {
        TimingSummary {
            period_ns,
            mean_period_ns: if self.periods == 0 {
                period_ns
            } else {
                (self.period_sum_ns / u128::from(self.periods)) as u64
            },
            periods: self.latency.count(),
            latency: self.latency.summary(),
            period_jitter: self.period_error.summary(),
            compute: self.compute.summary(),
            overruns,
            skipped_slots: skipped,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct TimingSummary {
    pub period_ns: u64,
    pub mean_period_ns: u64,
    pub periods: u64,
    pub latency: Spread,
    pub period_jitter: Spread,
    pub compute: Spread,
    pub overruns: u64,
    pub skipped_slots: u64,
}

/// `1.234 ms` or `56 us`.
pub fn fmt_ns(ns: u64) -> String {
    if ns >= 1_000_000 {
        format!("{:.3} ms", ns as f64 / 1e6)
    } else {
        format!("{} us", ns / 1000)
    }
}

impl std::fmt::Display for TimingSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = |x: &Spread| {
            format!(
                "p50 {}, p99 {}, max {}",
                fmt_ns(x.p50_ns),
                fmt_ns(x.p99_ns),
                fmt_ns(x.max_ns)
            )
        };
        writeln!(
            f,
            "period {} (measured mean {}, {} periods); period jitter {}",
            fmt_ns(self.period_ns),
            fmt_ns(self.mean_period_ns),
            self.periods,
            s(&self.period_jitter)
        )?;
        writeln!(f, "wake-up latency {}", s(&self.latency))?;
        writeln!(
            f,
            "busy per period (send, await replies, checks) {}",
            s(&self.compute)
        )?;
        write!(
            f,
            "overruns {} ({} slots skipped)",
            self.overruns, self.skipped_slots
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_bound_the_samples() {
        let mut h = Histogram::default();
        for us in 1..=100u64 {
            h.record(us * 1000 + 500);
        }
        let s = h.summary();
        assert_eq!(s.p50_ns, 51_000);
        assert_eq!(s.p99_ns, 100_000);
        assert_eq!(s.max_ns, 100_500);
        h.record(1_000_000_000);
        assert_eq!(h.quantile(1.0), 1_000_000_000);
        assert_eq!(Histogram::default().quantile(0.5), 0);
    }

    #[test]
    fn periods_are_measured_between_consecutive_slots_only() {
        let mut t = LoopTiming::default();
        let tick = |k, wake_ns| Tick {
            k,
            deadline_ns: k * 10_000_000,
            wake_ns,
            skipped: 0,
        };
        t.woke(&tick(0, 50_000), 10_000_000);
        t.woke(&tick(1, 10_070_000), 10_000_000);
        t.woke(&tick(3, 30_060_000), 10_000_000);
        let s = t.summary(10_000_000, 1, 1);
        assert_eq!(s.periods, 3);
        assert_eq!(s.mean_period_ns, 10_020_000);
        assert_eq!(s.period_jitter.max_ns, 20_000);
        assert_eq!(s.latency.max_ns, 70_000);
    }
}
