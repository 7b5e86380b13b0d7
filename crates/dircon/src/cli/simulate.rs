//! `dircon simulate`: the planned gait tracked by PD drivers in rapier3d
//! for N cycles (paper section 5.2; crates/sim does the work), the report
//! printed and written to `summary.json`; `--compare` simulates the
//! symmetric and the baseline gait and prints section 5.4's comparison.
//! Beside each summary: the run's MCAP log (`sim.mcap`, the topics of the
//! runtime's logs), planned against simulated joint positions
//! (`plots/tracking.png`, the paper's Figure 6) and the run animated over
//! its plan (`sim.gif`).  A bar on standard error shows the cycles
//! simulated unless `--quiet`.
//!
//! Exit codes: 2 for a missing or malformed trajectory, configuration or
//! URDF (the message names the file and line), 3 when the robot fell (the
//! plan cannot be walked: as with a plan that did not converge, the output
//! is written but the gait is not usable), 1 for a bug.

use super::Failure;
use super::console::{self, outln};
use anyhow::anyhow;
use sim::trajectory::TrajectoryError;
use sim::{Report, SimConfig, SimError, Trajectory};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    /// The gait cycle to play: `dircon plan`'s 100 Hz trajectory.csv.
    #[arg(long, default_value = "out/trajectory.csv")]
    pub trajectory: PathBuf,
    /// Gait cycles to play [default: the configuration's, 10].
    #[arg(long)]
    pub cycles: Option<usize>,
    /// Where summary.json, sim.mcap, sim.gif and plots/ go (with
    /// --compare: in symmetric/ and baseline/).
    #[arg(long, default_value = "out/sim")]
    pub out: PathBuf,
    /// Simulation settings: crates/sim's TOML (step, gains per joint,
    /// friction, fall thresholds) [default: built in].
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// The robot's URDF [default: the built-in models/biped.urdf].
    #[arg(long)]
    pub urdf: Option<PathBuf>,
    /// Multiply every PD gain by this (0.1: drivers too soft to track).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub gain_scale: f64,
    /// Track with PD alone, without the planned torque as feedforward.
    #[arg(long)]
    pub no_feedforward: bool,
    /// Simulate the symmetric and the baseline gait and compare them.
    #[arg(long)]
    pub compare: bool,
    /// With --compare: the symmetric gait's trajectory.
    #[arg(long, default_value = "out/trajectory.csv")]
    pub symmetric: PathBuf,
    /// With --compare: the baseline gait's trajectory.
    #[arg(long, default_value = "out/baseline/trajectory.csv")]
    pub baseline: PathBuf,
    /// Print the summary as JSON on stdout instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Print nothing but errors (the files are still written).
    #[arg(long)]
    pub quiet: bool,
}

/// The paper's section 5.4, measured in its simulation, for reference:
/// (specific resistance, peak torque N m) of the symmetric gait and the
/// baseline.
const PAPER: [(&str, f64, f64); 2] = [("symmetric", 0.772, 8.4), ("baseline", 1.299, 10.2)];

pub fn run(args: SimulateArgs) -> Result<(), Failure> {
    let urdf = match &args.urdf {
        Some(path) => std::fs::read_to_string(path)
            .map_err(|e| Failure::BadInput(anyhow!("cannot read URDF {}: {e}", path.display())))?,
        None => super::model::BIPED_URDF.to_string(),
    };
    let config = config(&args)?;
    let runs: Vec<(&str, &Path)> = if args.compare {
        vec![("symmetric", &args.symmetric), ("baseline", &args.baseline)]
    } else {
        vec![("", &args.trajectory)]
    };
    let (mut reports, mut files) = (Vec::new(), Vec::new());
    // On standard error, so it shows beside --json too.
    let bar = super::progress::bar((runs.len() * config.cycles) as u64, !args.quiet);
    for (i, (name, path)) in runs.iter().enumerate() {
        let trajectory = Trajectory::load(path).map_err(|e| bad_trajectory(e, path))?;
        let gait = if name.is_empty() {
            "the gait".into()
        } else {
            format!("the {name} gait")
        };
        bar.set_message(format!("cycles of {gait} simulated"));
        let (before, cycle) = (i * config.cycles, trajectory.cycle_len().max(1));
        let outcome = sim::track_with_progress(&urdf, &trajectory, &config, |done, _| {
            bar.set_position((before + done / cycle) as u64)
        })
        .map_err(|e| sim_failure(e, path))?;
        bar.set_position(((i + 1) * config.cycles) as u64);
        bar.set_message(format!("writing the files of {gait}"));
        let summary = summary_json(&outcome.report, path, &config, &args)?;
        let dir = args.out.join(name);
        super::write_json(&dir, "summary.json", &summary)?;
        files.extend(write_outputs(&dir, &urdf, name, path, &outcome)?);
        reports.push((*name, summary, outcome.report));
    }
    bar.finish_and_clear();
    if args.json {
        let value = match reports.as_slice() {
            [(_, one, _)] => one.clone(),
            many => serde_json::Value::Object(
                many.iter()
                    .map(|(n, s, _)| (n.to_string(), s.clone()))
                    .collect(),
            ),
        };
        outln!("{value:#}")?;
    } else if !args.quiet {
        for (name, _, report) in &reports {
            console::print(table(name, report))?;
        }
        if args.compare {
            console::print(comparison(&reports))?;
        }
        for f in &files {
            outln!("  wrote {}", f.display())?;
        }
    }
    fell(&reports)
}

/// The configuration file (or the defaults) with the command line's
/// cycles, gain scale and feedforward applied.
fn config(args: &SimulateArgs) -> Result<SimConfig, Failure> {
    let mut config = match &args.config {
        Some(path) => SimConfig::load(path).map_err(|e| Failure::BadInput(e.into()))?,
        None => SimConfig::default(),
    };
    if let Some(cycles) = args.cycles {
        config.cycles = cycles;
    }
    if !(args.gain_scale.is_finite() && args.gain_scale >= 0.0) {
        return Err(Failure::BadInput(anyhow!(
            "--gain-scale {}: must be a finite number >= 0",
            args.gain_scale
        )));
    }
    config.scale_gains(args.gain_scale);
    if args.no_feedforward {
        config.feedforward = 0.0;
    }
    config.validate().map_err(|e| Failure::BadInput(e.into()))?;
    Ok(config)
}

fn bad_trajectory(e: TrajectoryError, path: &Path) -> Failure {
    match e {
        TrajectoryError::Read { .. } => Failure::BadInput(anyhow!(
            "{e} (plan one first: dircon plan --out {})",
            path.parent()
                .map_or(".".into(), |p| p.display().to_string())
        )),
        e => Failure::BadInput(e.into()),
    }
}

/// A simulation that could not run: the inputs' fault, or ours.
fn sim_failure(e: SimError, path: &Path) -> Failure {
    let internal = matches!(
        e,
        SimError::Engine(_) | SimError::WrongSize { .. } | SimError::NonFinite { .. }
    );
    let e = anyhow!("simulating {}: {e}", path.display());
    if internal {
        Failure::Internal(e)
    } else {
        Failure::BadInput(e)
    }
}

/// The report as JSON, with what was simulated and how.
fn summary_json(
    report: &Report,
    trajectory: &Path,
    config: &SimConfig,
    args: &SimulateArgs,
) -> Result<serde_json::Value, Failure> {
    let mut value = serde_json::to_value(report).map_err(|e| Failure::Internal(e.into()))?;
    if let Some(map) = value.as_object_mut() {
        map.insert("trajectory".into(), trajectory.display().to_string().into());
        map.insert("gain_scale".into(), args.gain_scale.into());
        map.insert("feedforward".into(), config.feedforward.into());
        map.insert("friction".into(), config.friction.into());
    }
    Ok(value)
}

/// The run's MCAP log (`sim.mcap`, the runtime's topics), the paper's
/// Figure 6, planned against simulated joint positions
/// (`plots/tracking.png`, `.svg`), and the run animated over its plan's
/// grey ghost (`sim.gif`), beside its summary.
fn write_outputs(
    dir: &Path,
    urdf: &str,
    name: &str,
    trajectory: &Path,
    outcome: &sim::TrackOutcome,
) -> Result<Vec<PathBuf>, Failure> {
    let internal = |what: &str, e: &dyn std::fmt::Display| {
        Failure::Internal(anyhow!("writing {what} in {}: {e}", dir.display()))
    };
    if outcome.log.samples.len() < 2 {
        return Ok(Vec::new());
    }
    let mcap = dir.join("sim.mcap");
    sim::mcap::write_mcap(&mcap, &outcome.log, &outcome.report, urdf)
        .map_err(|e| internal("the log", &e))?;
    let plan =
        gaitlog::GaitSeries::read_csv(trajectory).map_err(|e| Failure::BadInput(e.into()))?;
    let run = sim::mcap::run_series(&outcome.log).map_err(|e| internal("the plot", &e))?;
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).map_err(|e| internal("plots/", &e))?;
    let mut files = vec![mcap];
    files.extend(
        viz::write_tracking_figure(&plan, &run, &plots).map_err(|e| internal("the plot", &e))?,
    );
    // The plan's joints: the run logs the locked hip joints too.
    let robot = gaitlog::Robot::planar_for(urdf, &plan).map_err(|e| internal("sim.gif", &e))?;
    let label = match name {
        "" => "simulated".to_string(),
        name => format!("{name}, simulated"),
    };
    files.push(
        viz::write_run_animation(&label, &run, Some(&plan), &robot, &dir.join("sim.gif"))
            .map_err(|e| internal("sim.gif", &e))?,
    );
    Ok(files)
}

fn opt(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{v:.4}"))
}

/// One run's report, and its step lengths cycle by cycle.
fn table(name: &str, report: &Report) -> String {
    let mut s = String::new();
    if !name.is_empty() {
        let _ = writeln!(s, "== {name} gait ==");
    }
    let _ = write!(s, "{report}");
    let _ = writeln!(s, "step lengths per cycle (m):\n  cycle   left      right");
    for c in &report.step_lengths_per_cycle {
        let _ = writeln!(
            s,
            "  {:>5}   {:<8}  {:<8}",
            c.cycle,
            opt(c.left),
            opt(c.right)
        );
    }
    s
}

/// Section 5.4 from simulation, the paper's figures beside.
fn comparison(reports: &[(&str, serde_json::Value, Report)]) -> String {
    let mut s = String::from("\n== comparison (paper section 5.4) ==\n");
    let _ = writeln!(
        s,
        "{:<11} {:>9} {:>9} {:>9} {:>11} {:>8} {:>7} {:>11} {:>9}",
        "gait", "step L m", "step R m", "asym %", "peak N m", "SR", "fell", "paper SR", "paper Nm"
    );
    for ((name, _, r), (_, sr, peak)) in reports.iter().zip(PAPER) {
        let _ = writeln!(
            s,
            "{:<11} {:>9} {:>9} {:>9} {:>11.3} {:>8} {:>7} {:>11.3} {:>9.1}",
            name,
            opt(r.step_length_m.left),
            opt(r.step_length_m.right),
            r.step_length_asymmetry
                .map_or("-".into(), |a| format!("{:.1}", 100.0 * a)),
            r.peak_torque_nm.overall,
            r.specific_resistance
                .map_or("-".into(), |x| format!("{x:.3}")),
            if r.fell { "yes" } else { "no" },
            sr,
            peak
        );
    }
    s
}

/// Exit 3 when a robot fell, saying which gait, when and why.
fn fell(reports: &[(&str, serde_json::Value, Report)]) -> Result<(), Failure> {
    let falls: Vec<String> = reports
        .iter()
        .filter_map(|(name, _, r)| {
            let f = r.fall.as_ref()?;
            let gait = if name.is_empty() { "the" } else { name };
            Some(format!(
                "{gait} gait fell at t = {:.3} s (cycle {} of {}): {}",
                f.time_s,
                (f.time_s / r.cycle_time_s) as usize + 1,
                r.cycles,
                f.description
            ))
        })
        .collect();
    if falls.is_empty() {
        Ok(())
    } else {
        Err(Failure::NotConverged(anyhow!(
            "the robot fell: {}",
            falls.join("; ")
        )))
    }
}
