//! The logger thread: records from the loop become MCAP messages.
//!
//! Crash safety: the file is chunked and the current chunk is closed and
//! handed to the kernel at least every [`FLUSH_INTERVAL`] (the mcap crate
//! buffers an open chunk in memory and writes it whole), so a process that
//! is killed loses at most that much; everything before sits in complete
//! chunks that a linear reader, or `runtime recover`, reads back.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use canbus::BusMap;
use gaitlog::{McapLog, Topic, message};
use serde_json::{Value, json};
use thiserror::Error;

use super::{Event, LogSender, Record, channel, json as j, schema};
use crate::sequence::{Phase, Setpoint};

/// Chunks are closed at least this often.
pub const FLUSH_INTERVAL: Duration = Duration::from_millis(500);
/// A chunk this large is closed early (the interval normally comes first).
const CHUNK_LIMIT: u64 = 4 << 20;

#[derive(Debug, Error)]
pub enum LogError {
    #[error("cannot create log file {}: {source}", path.display())]
    Create {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("writing log {}: {source}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: mcap::McapError,
    },
    #[error("the logger thread panicked")]
    Panicked,
}

/// What the log needs besides the records.
pub struct RunInfo {
    pub map: BusMap,
    pub period_ns: u64,
    /// The `run` metadata record: configuration, trajectory hash, version.
    pub metadata: BTreeMap<String, String>,
    /// (path, URDF text) for `/robot_description`.
    pub urdf: Option<(String, String)>,
}

#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LogSummary {
    pub messages: u64,
    pub flushes: u64,
}

pub struct LogHandle {
    path: PathBuf,
    thread: JoinHandle<Result<LogSummary, LogError>>,
}

impl LogHandle {
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Waits for the logger to write everything queued and close the file
    /// (drop every [`LogSender`] first).
    pub fn finish(self) -> Result<LogSummary, LogError> {
        self.thread.join().unwrap_or(Err(LogError::Panicked))
    }
}

/// Creates the file, writes the header, schemas, channels, metadata and
/// robot description, and starts the logger thread.  Errors here come
/// before the run, when they can still stop it.
pub fn start(path: &Path, info: RunInfo) -> Result<(LogSender, LogHandle), LogError> {
    let file = File::create(path).map_err(|source| LogError::Create {
        path: path.to_path_buf(),
        source,
    })?;
    let werr = |source| LogError::Write {
        path: path.to_path_buf(),
        source,
    };
    let library = concat!("runtime ", env!("CARGO_PKG_VERSION"));
    let mut w = McapLog::create(
        BufWriter::new(file),
        library,
        Some(CHUNK_LIMIT),
        &schema::TOPICS,
    )
    .map_err(werr)?;
    w.metadata(schema::META_RUN, info.metadata).map_err(werr)?;
    if let Some((p, urdf)) = &info.urdf {
        let msg = message::robot_description(urdf, p);
        w.put(schema::ROBOT_DESCRIPTION.name, 0, &msg)
            .map_err(werr)?;
    }
    // Schemas, channels and the description are on disk before the run.
    w.flush().map_err(werr)?;
    let log = Mcap::new(w, info.period_ns, info.map);
    let (tx, rx) = channel(super::CHANNEL_CAPACITY);
    let p = path.to_path_buf();
    let thread = std::thread::Builder::new()
        .name("logger".into())
        .spawn(move || log.run(rx, &p))
        .map_err(|source| LogError::Create {
            path: path.to_path_buf(),
            source,
        })?;
    Ok((
        tx,
        LogHandle {
            path: path.to_path_buf(),
            thread,
        },
    ))
}

/// The logger's state: the open log and the current period's assembly.
struct Mcap {
    w: McapLog<BufWriter<File>>,
    period_ns: u64,
    map: BusMap,
    /// This period's references, per joint.
    refs: Vec<Option<Setpoint>>,
    /// Latest measured state, per joint.
    states: Vec<Option<(f32, f32, f32)>>,
    end: Option<Value>,
    flushes: u64,
}

impl Mcap {
    fn new(w: McapLog<BufWriter<File>>, period_ns: u64, map: BusMap) -> Self {
        let n = map.joints.len();
        Self {
            w,
            period_ns,
            map,
            refs: vec![None; n],
            states: vec![None; n],
            end: None,
            flushes: 0,
        }
    }

    fn put(&mut self, topic: Topic, t_ns: u64, v: &Value) -> mcap::McapResult<()> {
        self.w.put(topic.name, t_ns, v)
    }

    fn run(mut self, rx: Receiver<Record>, path: &Path) -> Result<LogSummary, LogError> {
        let werr = |source| LogError::Write {
            path: path.to_path_buf(),
            source,
        };
        let mut failed: Option<mcap::McapError> = None;
        let mut last_flush = Instant::now();
        loop {
            let wait = FLUSH_INTERVAL.saturating_sub(last_flush.elapsed());
            let rec = match rx.recv_timeout(wait) {
                Ok(r) => Some(r),
                Err(RecvTimeoutError::Timeout) => None,
                Err(RecvTimeoutError::Disconnected) => break,
            };
            // After a write error, keep draining (the loop must never see
            // a full channel because the disk failed) but write no more.
            if failed.is_some() {
                continue;
            }
            let mut r = rec.map_or(Ok(()), |rec| self.record(rec));
            if r.is_ok() && last_flush.elapsed() >= FLUSH_INTERVAL {
                r = self.w.flush();
                self.flushes += 1;
                last_flush = Instant::now();
            }
            if let Err(e) = r {
                failed = Some(e);
            }
        }
        if let Some(e) = failed {
            return Err(werr(e));
        }
        if let Some(end) = self.end.take() {
            let metadata = end
                .as_object()
                .map(|o| {
                    o.iter()
                        .map(|(k, v)| (k.clone(), v.to_string()))
                        .collect::<BTreeMap<_, _>>()
                })
                .unwrap_or_default();
            self.w
                .metadata(schema::META_RUN_END, metadata)
                .map_err(werr)?;
        }
        let flushes = self.flushes;
        let messages = self.w.finish().map_err(werr)?;
        Ok(LogSummary { messages, flushes })
    }

    fn record(&mut self, rec: Record) -> mcap::McapResult<()> {
        match rec {
            Record::Command(c) => {
                if c.kind == super::FrameKind::Command {
                    self.refs[c.joint] = Some(c.reference);
                }
                let v = j::command(&c, &self.map);
                self.put(schema::COMMAND, c.t_ns, &v)
            }
            Record::Feedback(f) => {
                if let Ok((i, _, s)) = &f.decoded {
                    self.states[*i] = Some((s.q, s.v, s.tau));
                }
                let v = j::feedback(&f, &self.map);
                self.put(schema::FEEDBACK, f.t_ns, &v)
            }
            Record::Period(p) => self.period(&p),
            Record::Event(e) => {
                let (v, _) = j::event(&e, &self.map);
                if let Event::Finished(_) = e.event {
                    self.end = Some(v["detail"].clone());
                }
                self.put(schema::EVENTS, e.t_ns, &v)
            }
        }
    }

    /// The end of a period: its reference, the measured joint states and
    /// its timing.
    fn period(&mut self, p: &super::PeriodRecord) -> mcap::McapResult<()> {
        let (reference, states) = {
            let names = self.map.joints.iter().map(|j| j.name.as_str());
            let reference =
                (self.refs.iter().any(Option::is_some) && p.phase != Phase::Done).then(|| {
                    let joints = names
                        .clone()
                        .zip(&self.refs)
                        .filter_map(|(n, r)| r.map(|r| (n, r.q, r.v, r.tau)));
                    let extra = json!({
                        "k": p.k, "phase": p.phase.name(), "sample": p.sample,
                        "cycle": p.sample.map(|s| s / p.cycle_len.max(1)), "base_x": p.base_x,
                    });
                    message::joint_states(p.deadline_ns, joints, extra)
                });
            let states = self.states.iter().any(Option::is_some).then(|| {
                let joints = names
                    .zip(&self.states)
                    .filter_map(|(n, s)| s.map(|(q, v, t)| (n, q, v, t)));
                message::joint_states(p.end_ns, joints, json!({"k": p.k}))
            });
            (reference, states)
        };
        self.refs.fill(None);
        if let Some(v) = reference {
            self.put(schema::REFERENCE, p.deadline_ns, &v)?;
        }
        if let Some(v) = states {
            self.put(schema::JOINT_STATES, p.end_ns, &v)?;
        }
        let v = j::timing(p, self.period_ns);
        self.put(schema::TIMING, p.deadline_ns, &v)
    }
}
