//! `mit-sim`: simulated MIT drivers for every joint of a bus map, answering
//! on a SocketCAN interface until SIGINT or SIGTERM.
//!
//! ```text
//! mit-sim --iface vcan0 --config models/can.toml
//! ```
//!
//! Prints `mit-sim: ready ...` on stdout once it listens, so that scripts
//! and tests can wait for it.  Exit codes (CONVENTIONS.md): 0 after SIGTERM
//! or `--duration`, 130 after SIGINT, 2 for bad arguments, a bad bus map or
//! an interface that cannot be opened, 4 when the bus faults (ENOBUFS,
//! bus-off).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::time::Duration;

use canbus::config::BusMap;
use canbus::protocol::PRESETS;
use canbus::sim::SimServer;
use canbus::{BusError, SocketCanBus};
use clap::Parser;
use nix::sys::signal::{SigSet, Signal};

#[derive(Parser)]
#[command(
    version,
    about = "Simulated MIT motor drivers on a SocketCAN interface"
)]
struct Args {
    /// CAN interface to serve on (e.g. vcan0).
    #[arg(long, required_unless_present = "list_presets")]
    iface: Option<String>,
    /// Bus map (models/can.toml).
    #[arg(long, required_unless_present = "list_presets")]
    config: Option<PathBuf>,
    /// Serve only these joints (comma-separated names); default all.
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// Override the bus map's watchdog, milliseconds (0 disables).
    #[arg(long)]
    watchdog_ms: Option<f64>,
    /// Stop by itself after this many seconds.
    #[arg(long)]
    duration: Option<f64>,
    /// List the motor presets and exit.
    #[arg(long)]
    list_presets: bool,
}

const EXIT_BAD_INPUT: u8 = 2;
const EXIT_FAULT: u8 = 4;
const EXIT_INTERRUPTED: u8 = 130;

fn main() -> ExitCode {
    let args = Args::parse();
    if args.list_presets {
        for p in PRESETS {
            let r = &p.ranges;
            println!(
                "{:<14} P ±{} V ±{} KP {}-{} KD {}-{} T ±{} reply {} bytes  ({})",
                p.name,
                r.p.max,
                r.v.max,
                r.kp.min,
                r.kp.max,
                r.kd.min,
                r.kd.max,
                r.t.max,
                p.reply_len,
                p.note
            );
        }
        return ExitCode::SUCCESS;
    }
    match run(&args) {
        Ok(code) => code,
        Err((code, msg)) => {
            eprintln!("mit-sim: error: {msg}");
            ExitCode::from(code)
        }
    }
}

fn run(args: &Args) -> Result<ExitCode, (u8, String)> {
    let bad = |m: String| (EXIT_BAD_INPUT, m);
    let (Some(iface), Some(config)) = (&args.iface, &args.config) else {
        return Err(bad("--iface and --config are required".into()));
    };
    let mut map = BusMap::load(config).map_err(|e| bad(e.to_string()))?;
    if let Some(w) = args.watchdog_ms {
        if !(w.is_finite() && w >= 0.0) {
            return Err(bad(format!("--watchdog-ms {w}: must be 0 or more")));
        }
        map.sim.watchdog_ms = w;
    }
    if !args.only.is_empty() {
        if let Some(n) = args.only.iter().find(|n| map.joint(n).is_none()) {
            return Err(bad(format!(
                "--only: no joint {n:?} in {}",
                config.display()
            )));
        }
        map.joints.retain(|j| args.only.contains(&j.name));
    }

    // Block the stop signals before any thread exists, so that all threads
    // inherit the mask and only the waiting thread receives them.
    let mut signals = SigSet::empty();
    signals.add(Signal::SIGINT);
    signals.add(Signal::SIGTERM);
    signals
        .thread_block()
        .map_err(|e| (1, format!("cannot block signals: {e}")))?;
    let stop = Arc::new(AtomicBool::new(false));
    let got = Arc::new(AtomicI32::new(0));
    {
        let (stop, got) = (stop.clone(), got.clone());
        std::thread::spawn(move || {
            if let Ok(sig) = signals.wait() {
                got.store(sig as i32, Ordering::SeqCst);
            }
            stop.store(true, Ordering::SeqCst);
        });
    }
    if let Some(d) = args.duration {
        if !(d.is_finite() && d >= 0.0) {
            return Err(bad(format!("--duration {d}: must be 0 or more")));
        }
        let stop = stop.clone();
        std::thread::spawn(move || {
            std::thread::sleep(Duration::from_secs_f64(d));
            stop.store(true, Ordering::SeqCst);
        });
    }

    let mut server = SimServer::from_config(&map);
    let mut bus =
        SocketCanBus::open(iface, &server.command_ids()).map_err(|e| bad(e.to_string()))?;
    let ids: Vec<String> = map.joints.iter().map(|j| j.can_id.to_string()).collect();
    println!(
        "mit-sim: ready: serving {} drivers on {iface} (CAN ids {})",
        map.joints.len(),
        ids.join(",")
    );
    let _ = std::io::stdout().flush();

    let result = server.serve(&mut bus, &stop);
    for (j, d) in map.joints.iter().zip(server.drivers()) {
        let s = d.stats();
        eprintln!(
            "mit-sim: {:<16} id {:>3}: {} frames, {} commands, {} enter, {} exit, {} zero, {} malformed, {} watchdog",
            j.name,
            j.can_id,
            s.received,
            s.commands,
            s.enter,
            s.exit,
            s.set_zero,
            s.malformed,
            s.watchdog_trips
        );
    }
    if let Some(e) = &server.stats().last_error_frame {
        eprintln!(
            "mit-sim: {} error frames, last: {e}",
            server.stats().error_frames
        );
    }
    match result {
        Err(e @ (BusError::TxQueueFull { .. } | BusError::BusOff { .. })) => {
            Err((EXIT_FAULT, format!("bus fault, stopped: {e}")))
        }
        Err(e) => Err((EXIT_FAULT, format!("bus failed, stopped: {e}"))),
        Ok(()) if got.load(Ordering::SeqCst) == Signal::SIGINT as i32 => {
            eprintln!("mit-sim: interrupted (SIGINT), stopped");
            Ok(ExitCode::from(EXIT_INTERRUPTED))
        }
        Ok(()) => Ok(ExitCode::SUCCESS),
    }
}
