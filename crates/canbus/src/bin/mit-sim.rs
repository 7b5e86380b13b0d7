//! `mit-sim`: simulated MIT drivers for every joint of a bus map, answering
//! on a SocketCAN interface until SIGINT or SIGTERM.
//!
//! ```text
//! mit-sim --iface vcan0 --config models/can.toml
//! mit-sim --iface vcan0 --config models/can.toml --physics --trajectory out/trajectory.csv
//! ```
//!
//! With `--physics` (built with the `physics` feature) the drivers move
//! the whole robot of the URDF in crates/sim's physics instead of one
//! inertia each: it hangs on a gantry until the gait's first sample is
//! commanded, then walks on the ground; the stop prints (and `--summary`
//! writes) whether it fell and how far it walked.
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

/// A line for standard error, written as far as it can be: `eprintln!`
/// panics when standard error is a pipe whose reader has gone
/// (`mit-sim ... 2>&1 | tee`, the `tee` killed), and the process then
/// ended with a panic's 101 instead of the exit code of its stop.
macro_rules! note {
    ($($arg:tt)*) => {{
        let _ = writeln!(std::io::stderr().lock(), $($arg)*);
    }};
}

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
    /// Back the drivers with the whole-robot physics of crates/sim (needs
    /// the `physics` feature: `cargo build -p canbus --features physics`).
    #[arg(long, requires = "trajectory")]
    physics: bool,
    /// The gait the runtime will play (`dircon plan`'s trajectory.csv): the
    /// physics releases the robot into its initial state.
    #[arg(long)]
    trajectory: Option<PathBuf>,
    /// The robot [default: biped.urdf beside the bus map].
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// Simulation settings, crates/sim's TOML [default: its real-time
    /// settings, `SimConfig::real_time`: 1 ms physics step, one solver
    /// iteration].
    #[arg(long)]
    sim_config: Option<PathBuf>,
    /// Write the physics summary (fell or not, distance) as JSON here.
    #[arg(long)]
    summary: Option<PathBuf>,
    /// Slow time: the drivers' clock (integration, watchdog, physics) runs
    /// N times slower than wall time, for a physics too slow for real time
    /// (an emulated VM); run the runtime with the same --slow-time.  Only
    /// on a virtual CAN interface.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1000))]
    slow_time: u32,
}

#[cfg(feature = "physics")]
use canbus::sim::physics::PhysicsRobot as Physics;

/// Stands in for the physics in a build without it (never constructed).
#[cfg(not(feature = "physics"))]
enum Physics {}

#[cfg(not(feature = "physics"))]
impl Physics {
    fn watch(&mut self, _: Duration, _: &[canbus::sim::SimDriver]) {}
}

/// The drivers of `map`: each with its own rigid joint, or all behind the
/// physics with `--physics`.
#[cfg(feature = "physics")]
fn drivers(
    args: &Args,
    map: &BusMap,
    config: &std::path::Path,
) -> Result<(SimServer, Option<Physics>), (u8, String)> {
    if !args.physics {
        return Ok((SimServer::from_config(map), None));
    }
    let bad = |m: String| (EXIT_BAD_INPUT, m);
    let urdf = args
        .urdf
        .clone()
        .unwrap_or_else(|| config.with_file_name("biped.urdf"));
    let traj = args
        .trajectory
        .as_deref()
        .ok_or_else(|| bad("--physics needs --trajectory".into()))?;
    let (physics, drivers) = Physics::load(map, &urdf, traj, args.sim_config.as_deref())
        .map_err(|e| bad(e.to_string()))?;
    Ok((SimServer::new(drivers), Some(physics)))
}

#[cfg(not(feature = "physics"))]
fn drivers(
    args: &Args,
    map: &BusMap,
    _: &std::path::Path,
) -> Result<(SimServer, Option<Physics>), (u8, String)> {
    if args.physics {
        return Err((
            EXIT_BAD_INPUT,
            "--physics: this mit-sim was built without the `physics` feature \
             (cargo build -p canbus --features physics)"
                .into(),
        ));
    }
    Ok((SimServer::from_config(map), None))
}

/// Prints the physics summary and writes it where `--summary` says.
#[cfg(feature = "physics")]
fn finish(args: &Args, physics: &Physics) -> Result<(), (u8, String)> {
    note!("mit-sim: physics: {}", physics.summary());
    match &args.summary {
        Some(path) => physics
            .write_summary(path)
            .map_err(|e| (1, format!("cannot write {}: {e}", path.display()))),
        None => Ok(()),
    }
}

/// The ready line's note on the physics: its step and how much faster
/// than real time it runs here (measured on 200 steps).
#[cfg(feature = "physics")]
fn physics_note(physics: &Physics) -> Result<String, (u8, String)> {
    let rtf = physics
        .real_time_factor(200)
        .map_err(|e| (1, format!("measuring the physics: {e}")))?;
    Ok(format!(
        ", physics step {:.2} ms, real-time factor {rtf:.2}",
        1e3 * physics.step()
    ))
}

#[cfg(not(feature = "physics"))]
fn physics_note(physics: &Physics) -> Result<String, (u8, String)> {
    match *physics {}
}

#[cfg(not(feature = "physics"))]
fn finish(_: &Args, physics: &Physics) -> Result<(), (u8, String)> {
    match *physics {}
}

const EXIT_BAD_INPUT: u8 = 2;
const EXIT_FAULT: u8 = 4;
const EXIT_INTERRUPTED: u8 = 130;

fn main() -> ExitCode {
    let args = Args::parse();
    if args.list_presets {
        // `writeln!`, not `println!`: a reader that has gone
        // (`mit-sim --list-presets | head`) ends the list, not in a panic.
        let mut out = std::io::stdout().lock();
        for p in PRESETS {
            let r = &p.ranges;
            let _ = writeln!(
                out,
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
            note!("mit-sim: error: {msg}");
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

    canbus::vcan::check_slow_time(iface, args.slow_time).map_err(bad)?;
    let (mut server, mut physics) = drivers(args, &map, config)?;
    server.set_slow_time(args.slow_time);
    let mut bus =
        SocketCanBus::open(iface, &server.command_ids()).map_err(|e| bad(e.to_string()))?;
    let ids: Vec<String> = map.joints.iter().map(|j| j.can_id.to_string()).collect();
    let mut note = match &physics {
        Some(p) => physics_note(p)?,
        None => String::new(),
    };
    if args.slow_time > 1 {
        note += &format!(
            ", SLOW TIME x{0}: the drivers' clock runs {0} times slower than wall time",
            args.slow_time
        );
    }
    // As for the presets: the drivers serve on whether anyone reads this.
    let _ = writeln!(
        std::io::stdout(),
        "mit-sim: ready: serving {} drivers on {iface} (CAN ids {}){note}",
        map.joints.len(),
        ids.join(",")
    );
    let _ = std::io::stdout().flush();

    let result = server.serve_with(&mut bus, &stop, &mut |now, d| {
        if let Some(p) = physics.as_mut() {
            p.watch(now, d);
        }
    });
    if let Some(p) = &physics {
        finish(args, p)?;
    }
    for (j, d) in map.joints.iter().zip(server.drivers()) {
        let s = d.stats();
        note!(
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
        note!(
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
            note!("mit-sim: interrupted (SIGINT), stopped");
            Ok(ExitCode::from(EXIT_INTERRUPTED))
        }
        Ok(()) => Ok(ExitCode::SUCCESS),
    }
}
