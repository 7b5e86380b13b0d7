//! The command line.  Defaults come from [`Settings::default`], so the help
//! text and the library agree.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::config::{DEFAULT_HOLD, Settings, StandPose};

#[derive(Parser, Debug)]
#[command(
    name = "runtime",
    version,
    about = "Streams a planned 100 Hz gait to MIT motor drivers over SocketCAN, safely, \
             and logs the run to MCAP",
    after_help = "Exit codes: 0 done, 1 internal error, 2 bad input, 4 safety fault (or a \
                  refused start), 130 interrupted after a safe stop.",
    subcommand_negates_reqs = true,
    args_conflicts_with_subcommands = true
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Cmd>,
    #[command(flatten)]
    pub run: RunArgs,
}

#[derive(Subcommand, Debug)]
pub enum Cmd {
    /// Summarise a run's log: tracking RMS and peak torque per joint,
    /// specific resistance, loop jitter, faults.
    Report {
        /// The run's MCAP log.
        file: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Copy the readable part of a damaged log (a killed run) into a new,
    /// complete MCAP file.
    Recover { input: PathBuf, output: PathBuf },
}

#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// CAN interface of the drivers (can0 on the robot, vcan0 with mit-sim).
    #[arg(long, required_unless_present = "dry_run")]
    pub iface: Option<String>,
    /// Run against simulated drivers inside this process instead of a CAN
    /// interface: rehearses the sequence and the log without hardware.
    #[arg(long, conflicts_with = "iface")]
    pub dry_run: bool,
    /// The gait cycle to play: `dircon plan`'s 100 Hz trajectory.csv.
    #[arg(long, default_value = "out/trajectory.csv")]
    pub trajectory: PathBuf,
    /// The bus map.
    #[arg(long, default_value = "models/can.toml")]
    pub config: PathBuf,
    /// Gait cycles to stream.
    #[arg(long, default_value_t = Settings::default().cycles)]
    pub cycles: u32,
    /// MCAP log of the run [default: out/runtime-YYYYMMDD-HHMMSS.mcap, UTC].
    #[arg(long)]
    pub log: Option<PathBuf>,
    /// URDF for /robot_description and the robot's mass [default: biped.urdf
    /// beside the bus map, if it exists].
    #[arg(long)]
    pub urdf: Option<PathBuf>,
    /// The robot's mass for the specific resistance, kg [default: the URDF's
    /// total].
    #[arg(long)]
    pub mass: Option<f64>,
    /// Seconds to move to the first trajectory pose, and to the standing
    /// pose at the end.
    #[arg(long, default_value_t = Settings::default().move_time)]
    pub move_time: f64,
    /// Seconds to ramp the gains up at the start and down at the end.
    #[arg(long, default_value_t = Settings::default().ramp_time)]
    pub ramp_time: f64,
    /// A driver silent for this many 10 ms periods is a fault.
    #[arg(long, default_value_t = Settings::default().watchdog_periods)]
    pub watchdog_periods: u32,
    /// Feedback this far outside a joint's range is a fault, rad.
    #[arg(long, default_value_t = Settings::default().range_margin)]
    pub range_margin: f32,
    /// Damping gain of the safe state (kp = 0), N m s/rad at the joint.
    #[arg(long, default_value_t = Settings::default().damping_kd)]
    pub damping_kd: f32,
    /// Seconds of damping after a fault before exiting motor mode.
    #[arg(long, default_value_t = Settings::default().fault_damping_time)]
    pub fault_damping_time: f64,
    /// Seconds every driver has to answer at the start.
    #[arg(long, default_value_t = Settings::default().startup_timeout)]
    pub startup_timeout: f64,
    /// Periods an enter/exit-motor-mode frame is repeated until confirmed.
    #[arg(long, default_value_t = Settings::default().confirm_periods)]
    pub confirm_periods: u32,
    /// Joints the trajectory may leave out; they are held at zero.
    #[arg(long, value_delimiter = ',', default_value = DEFAULT_HOLD)]
    pub hold: Vec<String>,
    /// The pose the robot is brought to before the gains ramp down.
    #[arg(long, value_enum, default_value_t = StandPose::Zero)]
    pub stand: StandPose,
    /// Slow time, for simulated drivers whose physics cannot keep up with
    /// real time (an emulated VM): the run's clock runs N times slower
    /// than wall time (every period N x 10 ms, every time and timeout with
    /// it; the log's times are the run's).  Only on a virtual CAN
    /// interface, with `mit-sim --slow-time N`.
    #[arg(long, default_value_t = Settings::default().slow_time)]
    pub slow_time: u32,
    /// SCHED_FIFO priority of the loop thread; 0 keeps normal scheduling.
    #[arg(long, default_value_t = 80)]
    pub rt_priority: i32,
    /// Do not lock memory (mlockall).
    #[arg(long)]
    pub no_mlock: bool,
}

impl RunArgs {
    pub fn settings(&self) -> Settings {
        Settings {
            cycles: self.cycles,
            move_time: self.move_time,
            ramp_time: self.ramp_time,
            watchdog_periods: self.watchdog_periods,
            range_margin: self.range_margin,
            damping_kd: self.damping_kd,
            fault_damping_time: self.fault_damping_time,
            startup_timeout: self.startup_timeout,
            confirm_periods: self.confirm_periods,
            hold: self
                .hold
                .iter()
                .filter(|h| !h.is_empty())
                .cloned()
                .collect(),
            stand: self.stand,
            slow_time: self.slow_time,
        }
    }
}
