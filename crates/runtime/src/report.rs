//! `runtime report FILE.mcap`: what a run achieved, from its log alone.
//! Tracking and torque are taken over the streaming phase (the gait), per
//! joint; the specific resistance is the paper's eq. 9,
//! `SR = E / (M g d)` with `E = integral of sum_i |tau_i omega_i| dt` from
//! the drivers' feedback, `M` the robot's mass (run metadata) and `d` the
//! planned distance of the streamed cycles.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use serde::Serialize;
use serde_json::Value;

use crate::log::schema;
use crate::read::{LogContents, ReadError, read_log};

const G: f64 = 9.81;

#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct JointReport {
    pub name: String,
    /// RMS of measured minus planned position while streaming, rad.
    pub tracking_rms_rad: Option<f64>,
    /// Largest |measured torque| while streaming, N m.
    pub peak_torque_nm: f64,
    pub samples: usize,
}

#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Spread {
    pub p50_ns: u64,
    pub p99_ns: u64,
    pub max_ns: u64,
}

#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Report {
    pub outcome: Option<String>,
    /// Set when the file is damaged (a killed run): what follows covers
    /// the readable part.
    pub damage: Option<String>,
    pub commands: usize,
    pub replies: usize,
    pub stream_periods: usize,
    pub cycles_streamed: Option<f64>,
    pub joints: Vec<JointReport>,
    pub energy_j: f64,
    pub mass_kg: Option<f64>,
    pub distance_m: Option<f64>,
    pub specific_resistance: Option<f64>,
    pub wake_latency: Option<Spread>,
    pub compute: Option<Spread>,
    pub overruns: usize,
    pub skipped_slots: u64,
    pub faults: Vec<String>,
    pub events: Vec<String>,
}

pub fn report_file(path: &Path) -> Result<Report, ReadError> {
    Ok(report(&read_log(path)?))
}

fn num(v: &Value) -> Option<f64> {
    v.as_f64()
}

/// Per-period facts: phase, stream sample, skipped slots.
struct Period {
    phase: String,
    sample: Option<u64>,
}

pub fn report(log: &LogContents) -> Report {
    let period_s = log.run_value::<f64>("period_s").unwrap_or(0.01);
    let mut periods: BTreeMap<u64, Period> = BTreeMap::new();
    let (mut latency, mut compute, mut overruns, mut skipped) = (vec![], vec![], 0, 0);
    for m in log.topic(schema::TIMING.name) {
        let j = &m.json;
        let Some(k) = j["k"].as_u64() else { continue };
        periods.insert(
            k,
            Period {
                phase: j["phase"].as_str().unwrap_or("").to_string(),
                sample: j["sample"].as_u64(),
            },
        );
        latency.extend(j["wake_latency_ns"].as_u64());
        compute.extend(j["compute_ns"].as_u64());
        let s = j["skipped_slots"].as_u64().unwrap_or(0);
        overruns += usize::from(s > 0);
        skipped += s;
    }
    let streaming = |k: u64| periods.get(&k).is_some_and(|p| p.phase == "stream");

    // Planned positions per (k, joint), measured states per (k, joint).
    let mut planned: HashMap<(u64, String), f64> = HashMap::new();
    for m in log.topic(schema::REFERENCE.name) {
        let Some(k) = m.json["k"].as_u64().filter(|&k| streaming(k)) else {
            continue;
        };
        for j in m.json["joints"].as_array().into_iter().flatten() {
            if let (Some(n), Some(q)) = (j["name"].as_str(), num(&j["position"])) {
                planned.insert((k, n.to_string()), q);
            }
        }
    }
    let mut measured: BTreeMap<(String, u64), (f64, f64, f64)> = BTreeMap::new();
    let mut replies = 0;
    for m in log.topic(schema::FEEDBACK.name) {
        replies += 1;
        let (j, s) = (&m.json, &m.json["joint_state"]);
        let (Some(k), Some(name)) = (j["k"].as_u64(), j["joint"].as_str()) else {
            continue;
        };
        if let (true, Some(q), Some(v), Some(t)) =
            (streaming(k), num(&s["q"]), num(&s["v"]), num(&s["tau"]))
        {
            measured.insert((name.to_string(), k), (q, v, t));
        }
    }
    let names = joint_names(log, &measured);
    let mut joints = Vec::new();
    let mut energy = 0.0;
    for name in &names {
        let (mut sq, mut n, mut peak) = (0.0, 0usize, 0.0f64);
        let series: Vec<(u64, (f64, f64, f64))> = measured
            .range((name.clone(), 0)..=(name.clone(), u64::MAX))
            .map(|((_, k), s)| (*k, *s))
            .collect();
        for (i, (k, (q, v, tau))) in series.iter().enumerate() {
            peak = peak.max(tau.abs());
            if let Some(p) = planned.get(&(*k, name.clone())) {
                sq += (q - p) * (q - p);
                n += 1;
            }
            // Each sample stands for the time until the next one.
            let next = series.get(i + 1).map_or(k + 1, |(k2, _)| *k2);
            energy += (tau * v).abs() * (next - k).min(10) as f64 * period_s;
        }
        joints.push(JointReport {
            name: name.clone(),
            tracking_rms_rad: (n > 0).then(|| (sq / n as f64).sqrt()),
            peak_torque_nm: peak,
            samples: series.len(),
        });
    }

    let samples: Vec<u64> = periods.values().filter_map(|p| p.sample).collect();
    let per_cycle = log.run_value::<f64>("samples_per_cycle");
    let covered = match (samples.iter().min(), samples.iter().max()) {
        (Some(a), Some(b)) => Some((b - a + 1) as f64),
        _ => None,
    };
    let cycles_streamed = covered.zip(per_cycle).map(|(c, n)| c / n);
    let distance = cycles_streamed
        .zip(log.run_value::<f64>("stride_m"))
        .map(|(c, s)| c * s);
    let mass = log.run_value::<f64>("robot_mass_kg");
    let sr = match (mass, distance) {
        (Some(m), Some(d)) if m > 0.0 && d > 0.0 => Some(energy / (m * G * d)),
        _ => None,
    };

    let mut faults = Vec::new();
    let mut events = Vec::new();
    let mut outcome = None;
    for m in log.topic(schema::EVENTS.name) {
        let reason = m.json["reason"].as_str().unwrap_or("").to_string();
        match m.json["kind"].as_str() {
            Some("fault") => faults.push(reason.clone()),
            Some("finished") => {
                outcome = m.json["detail"]["outcome"].as_str().map(String::from);
            }
            _ => {}
        }
        if m.json["kind"] != "phase" {
            events.push(format!("{:9.3} s  {reason}", m.log_time as f64 * 1e-9));
        }
    }
    Report {
        outcome,
        damage: log.damage.clone(),
        commands: log.topic(schema::COMMAND.name).count(),
        replies,
        stream_periods: periods.values().filter(|p| p.phase == "stream").count(),
        cycles_streamed,
        joints,
        energy_j: energy,
        mass_kg: mass,
        distance_m: distance,
        specific_resistance: sr,
        wake_latency: spread(latency),
        compute: spread(compute),
        overruns,
        skipped_slots: skipped,
        faults,
        events,
    }
}

/// Joints in bus-map order (from the metadata), else as they appear.
fn joint_names(
    log: &LogContents,
    measured: &BTreeMap<(String, u64), (f64, f64, f64)>,
) -> Vec<String> {
    let from_meta: Option<Vec<String>> = log
        .metadata
        .get(schema::META_RUN)
        .and_then(|m| m.get("joints"))
        .and_then(|j| serde_json::from_str::<Value>(j).ok())
        .and_then(|v| {
            v.as_array().map(|a| {
                a.iter()
                    .filter_map(|j| j["name"].as_str().map(String::from))
                    .collect()
            })
        });
    from_meta.unwrap_or_else(|| {
        let mut names: Vec<String> = measured.keys().map(|(n, _)| n.clone()).collect();
        names.dedup();
        names
    })
}

fn spread(mut x: Vec<u64>) -> Option<Spread> {
    if x.is_empty() {
        return None;
    }
    x.sort_unstable();
    let q = |p: f64| x[((p * x.len() as f64).ceil() as usize).clamp(1, x.len()) - 1];
    Some(Spread {
        p50_ns: q(0.5),
        p99_ns: q(0.99),
        max_ns: x[x.len() - 1],
    })
}

impl std::fmt::Display for Report {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::jitter::fmt_ns;
        if let Some(d) = &self.damage {
            writeln!(f, "DAMAGED LOG (killed run?): read up to: {d}")?;
        }
        writeln!(
            f,
            "outcome: {}",
            self.outcome.as_deref().unwrap_or("unknown (no end record)")
        )?;
        writeln!(
            f,
            "{} commands, {} replies, {} streaming periods ({} cycles)",
            self.commands,
            self.replies,
            self.stream_periods,
            self.cycles_streamed
                .map_or("?".into(), |c| format!("{c:.2}"))
        )?;
        writeln!(
            f,
            "{:<18} {:>14} {:>16}",
            "joint", "tracking RMS", "peak torque"
        )?;
        for j in &self.joints {
            let rms = j
                .tracking_rms_rad
                .map_or("-".to_string(), |r| format!("{r:.4} rad"));
            writeln!(f, "{:<18} {rms:>14} {:>12.3} N m", j.name, j.peak_torque_nm)?;
        }
        let opt =
            |x: Option<f64>, unit: &str| x.map_or("unknown".into(), |x| format!("{x:.3}{unit}"));
        writeln!(
            f,
            "energy {:.3} J, mass {}, distance {}: specific resistance {}",
            self.energy_j,
            opt(self.mass_kg, " kg"),
            opt(self.distance_m, " m"),
            opt(self.specific_resistance, "")
        )?;
        for (what, s) in [
            ("wake-up latency", &self.wake_latency),
            ("compute", &self.compute),
        ] {
            if let Some(s) = s {
                writeln!(
                    f,
                    "{what}: p50 {}, p99 {}, max {}",
                    fmt_ns(s.p50_ns),
                    fmt_ns(s.p99_ns),
                    fmt_ns(s.max_ns)
                )?;
            }
        }
        writeln!(
            f,
            "overruns {} ({} slots skipped)",
            self.overruns, self.skipped_slots
        )?;
        if self.faults.is_empty() {
            writeln!(f, "faults: none")?;
        }
        for x in &self.faults {
            writeln!(f, "{x}")?;
        }
        writeln!(f, "events:")?;
        for e in &self.events {
            writeln!(f, "  {e}")?;
        }
        Ok(())
    }
}
