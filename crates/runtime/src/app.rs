//! The `runtime` program: every input is read and checked before the bus
//! is opened (a bad file never gets as far as a frame), then the log, the
//! signal thread and the real-time set-up, then the loop.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};

use canbus::sim::SimServer;
use canbus::{Bus, BusError, BusMap, ConfigError, MemoryHub, SocketCanBus};
use clap::Parser;
use nix::sys::signal::{SigSet, Signal};
use thiserror::Error;

use crate::cli::{Cli, Cmd, RunArgs};
use crate::config::{PERIOD_NS, Settings, SettingsError};
use crate::console::{self, complain, say};
use crate::engine::{Engine, RunResult, exit};
use crate::log::writer::{self, LogError, RunInfo};
use crate::log::{Event, EventRecord, LogSender, Record};
use crate::plan::{NameMismatch, Plan};
use crate::trajectory::{TrajectoryError, TrajectoryFile};
use crate::{meta, report, rt};

#[derive(Debug, Error)]
pub enum InputError {
    #[error(transparent)]
    Settings(#[from] SettingsError),
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error(transparent)]
    Trajectory(#[from] TrajectoryError),
    #[error(transparent)]
    Names(#[from] NameMismatch),
    #[error("URDF {}: {reason}", path.display())]
    Urdf { path: PathBuf, reason: String },
    #[error("--mass {0}: must be a positive number of kg")]
    Mass(f64),
    #[error("cannot create the log's directory {}: {source}", path.display())]
    LogDir {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error(transparent)]
    Log(#[from] LogError),
    #[error(transparent)]
    Bus(#[from] BusError),
    #[error("{0}")]
    SlowTime(String),
}

/// Everything a run needs, checked.
pub struct Prepared {
    pub settings: Settings,
    pub map: BusMap,
    pub config_path: PathBuf,
    pub config_text: String,
    pub trajectory: TrajectoryFile,
    pub plan: Plan,
    pub urdf: Option<(PathBuf, String)>,
    pub mass: Option<f64>,
    pub log_path: PathBuf,
    pub warnings: Vec<String>,
}

pub fn main() -> ExitCode {
    std::panic::set_hook(Box::new(|info| {
        complain!(
            "runtime: internal error (a bug): {info}\nPlease report it with the command line, \
             its output and the run's log file."
        );
    }));
    let cli = Cli::parse();
    let code = std::panic::catch_unwind(|| match &cli.command {
        Some(Cmd::Report { file, json }) => report_main(file, *json),
        Some(Cmd::Recover { input, output }) => recover_main(input, output),
        None => run_main(&cli.run),
    });
    ExitCode::from(code.unwrap_or(exit::INTERNAL))
}

fn report_main(file: &Path, json: bool) -> u8 {
    match report::report_file(file) {
        Ok(r) if json => match serde_json::to_string_pretty(&r) {
            Ok(s) => printed(console::write(format_args!("{s}\n"))),
            Err(e) => {
                complain!("runtime: error: {e}");
                exit::INTERNAL
            }
        },
        Ok(r) => printed(console::write(format_args!("{r}"))),
        Err(e) => {
            complain!("runtime: error: {e}");
            exit::BAD_INPUT
        }
    }
}

/// The exit code of a command whose output is the point of it: a failure
/// to write it (other than a reader that has gone) is bad input, as in
/// `dircon`.
fn printed(written: std::io::Result<()>) -> u8 {
    match written {
        Ok(()) => exit::OK,
        Err(e) => {
            complain!("runtime: error: cannot write to standard output: {e}");
            exit::BAD_INPUT
        }
    }
}

fn recover_main(input: &Path, output: &Path) -> u8 {
    match crate::read::recover(input, output) {
        Ok(r) => {
            say!(
                "runtime: recovered {} messages and {} metadata records into {}{}",
                r.messages,
                r.metadata,
                output.display(),
                r.damage
                    .map_or(String::new(), |d| format!(" (input damaged: {d})"))
            );
            exit::OK
        }
        Err(e) => {
            complain!("runtime: error: {e}");
            exit::BAD_INPUT
        }
    }
}

fn run_main(args: &RunArgs) -> u8 {
    let prepared = match prepare(args) {
        Ok(p) => p,
        Err(e) => {
            complain!("runtime: error: {e}");
            return exit::BAD_INPUT;
        }
    };
    for w in &prepared.warnings {
        complain!("runtime: warning: {w}");
    }
    // Block the stop signals before any thread exists: every thread
    // inherits the mask, and only the signal thread takes them.
    let mut stop_signals = SigSet::empty();
    stop_signals.add(Signal::SIGINT);
    stop_signals.add(Signal::SIGTERM);
    if let Err(e) = stop_signals.thread_block() {
        complain!("runtime: error: cannot block signals: {e}");
        return exit::INTERNAL;
    }
    let result = match &args.iface {
        Some(iface) => SocketCanBus::open(iface, &prepared.map.reply_ids())
            .map_err(InputError::from)
            .and_then(|bus| execute(bus, &prepared, args, iface, stop_signals)),
        None => {
            let hub = MemoryHub::new();
            let sim = SimServer::from_config(&prepared.map)
                .spawn(hub.endpoint(&prepared.map.command_ids()));
            let bus = hub.endpoint(&prepared.map.reply_ids());
            let r = execute(bus, &prepared, args, "dry-run", stop_signals);
            let _ = sim.stop();
            r
        }
    };
    match result {
        Ok(r) => r.exit_code(),
        Err(e) => {
            complain!("runtime: error: {e}");
            exit::BAD_INPUT
        }
    }
}

/// Reads and checks every input; nothing is opened but files.
pub fn prepare(a: &RunArgs) -> Result<Prepared, InputError> {
    let settings = a.settings();
    settings.validate()?;
    if settings.slow_time > 1 {
        // The in-process drivers of --dry-run run on wall time.
        let iface = a.iface.as_deref().ok_or_else(|| {
            InputError::SlowTime("--slow-time needs --iface (a virtual CAN interface)".into())
        })?;
        canbus::vcan::check_slow_time(iface, settings.slow_time).map_err(InputError::SlowTime)?;
    }
    let config_text = std::fs::read_to_string(&a.config).map_err(|source| ConfigError::Read {
        path: a.config.clone(),
        source,
    })?;
    let map = BusMap::parse(&config_text, &a.config)?;
    let trajectory = TrajectoryFile::load(&a.trajectory)?;
    let plan = Plan::new(
        &map,
        &trajectory,
        &settings.hold,
        &a.config.display().to_string(),
    )?;
    let urdf_path = a.urdf.clone().or_else(|| {
        let p = a.config.parent()?.join("biped.urdf");
        p.exists().then_some(p)
    });
    let urdf = match urdf_path {
        Some(p) => {
            let text = std::fs::read_to_string(&p).map_err(|e| InputError::Urdf {
                path: p.clone(),
                reason: e.to_string(),
            })?;
            Some((p, text))
        }
        None => None,
    };
    let mass = match (a.mass, &urdf) {
        (Some(m), _) if !(m.is_finite() && m > 0.0) => return Err(InputError::Mass(m)),
        (Some(m), _) => Some(m),
        (None, Some((p, text))) => {
            Some(meta::urdf_mass(text).map_err(|reason| InputError::Urdf {
                path: p.clone(),
                reason,
            })?)
        }
        (None, None) => None,
    };
    let log_path = a.log.clone().unwrap_or_else(|| {
        PathBuf::from("out").join(format!("runtime-{}.mcap", meta::utc_stamp()))
    });
    if let Some(dir) = log_path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| InputError::LogDir {
            path: dir.to_path_buf(),
            source,
        })?;
    }
    let warnings = plan.warnings(&map);
    Ok(Prepared {
        settings,
        map,
        config_path: a.config.clone(),
        config_text,
        trajectory,
        plan,
        urdf,
        mass,
        log_path,
        warnings,
    })
}

/// Log, signal thread, real-time set-up, the loop, the summary.
fn execute<B: Bus>(
    bus: B,
    p: &Prepared,
    args: &RunArgs,
    iface: &str,
    stop_signals: SigSet,
) -> Result<RunResult, InputError> {
    let info = RunInfo {
        map: p.map.clone(),
        period_ns: PERIOD_NS,
        metadata: meta::run_metadata(p, iface),
        urdf: p
            .urdf
            .as_ref()
            .map(|(path, text)| (path.display().to_string(), text.clone())),
    };
    let (mut log, handle) = writer::start(&p.log_path, info)?;
    let signals = Arc::new(AtomicU32::new(0));
    {
        let signals = signals.clone();
        std::thread::spawn(move || {
            while let Ok(sig) = stop_signals.wait() {
                let n = signals.fetch_add(1, Ordering::SeqCst) + 1;
                complain!(
                    "runtime: {sig:?}: {}",
                    if n == 1 {
                        "standing down safely (again to damp and stop at once)"
                    } else {
                        "damping and exiting motor mode at once"
                    }
                );
            }
        });
    }
    // Threads started after this inherit SCHED_FIFO; the logger and the
    // signal thread exist already and keep normal scheduling.
    let rt = rt::setup(args.rt_priority, !args.no_mlock);
    for n in rt.notes() {
        complain!("runtime: {n}");
        note(&mut log, n);
    }
    for w in &p.warnings {
        note(&mut log, format!("warning: {w}"));
    }
    if p.settings.slow_time > 1 {
        let n = format!(
            "SLOW TIME x{0}: the run's clock runs {0} times slower than wall time (each \
             10 ms period lasts {1} ms)",
            p.settings.slow_time,
            10 * p.settings.slow_time
        );
        say!("runtime: {n}");
        note(&mut log, n);
    }
    say!(
        "runtime: {} drivers on {iface}; {} x {} samples of {}; log {}",
        p.map.joints.len(),
        p.settings.cycles,
        p.trajectory.cycle.cycle_len(),
        p.trajectory.path.display(),
        p.log_path.display()
    );
    let engine = Engine::new(bus, &p.map, p.plan.clone(), &p.settings, log);
    let (result, _bus) = engine.run(&signals);
    rt::leave_fifo();
    let logged = handle.finish();
    print_summary(&result, p);
    match logged {
        Ok(s) => say!(
            "runtime: log {}: {} messages, {} records dropped",
            p.log_path.display(),
            s.messages,
            result.dropped_log_records
        ),
        Err(e) => complain!("runtime: error: the log is incomplete: {e}"),
    }
    Ok(result)
}

fn note(log: &mut LogSender, text: String) {
    log.send_blocking(Record::Event(EventRecord {
        k: 0,
        t_ns: 0,
        event: Event::Note { text },
    }));
}

fn print_summary(r: &RunResult, p: &Prepared) {
    use crate::sequence::Outcome;
    let what = match r.outcome {
        Outcome::Completed => format!(
            "COMPLETED: {} streaming periods ({} cycles)",
            r.stream_periods, p.settings.cycles
        ),
        Outcome::Interrupted => format!(
            "INTERRUPTED after {} streaming periods; stood down safely",
            r.stream_periods
        ),
        Outcome::Refused => format!(
            "REFUSED: {}",
            r.refusal.map_or(String::new(), |x| x.describe(&p.map))
        ),
        Outcome::Fault => format!(
            "FAULT: {}; every driver damped, then sent exit motor mode",
            r.first_fault
                .map_or(String::new(), |(_, f)| f.describe(&p.map))
        ),
    };
    say!("runtime: {what} (exit code {})", r.exit_code());
    if let Some((j, n)) = r.exit_unconfirmed {
        say!(
            "runtime: WARNING: {n} driver(s) did not confirm exit motor mode, the first {}",
            p.map.joints[j].name
        );
    }
    for line in r.timing.to_string().lines() {
        say!("runtime: {line}");
    }
    for (j, (c, l)) in p
        .map
        .joints
        .iter()
        .zip(r.clamps.iter().zip(&r.limit_clamps))
    {
        if c.total() + l > 0 {
            say!(
                "runtime: {}: {l} commands clamped to the joint limits, {} fields to the \
                 protocol ranges",
                j.name,
                c.total()
            );
        }
    }
    if r.late_replies + r.send_failures + r.bus_warnings > 0 {
        say!(
            "runtime: {} late replies, {} failed sends, {} bus warnings",
            r.late_replies,
            r.send_failures,
            r.bus_warnings
        );
    }
}
