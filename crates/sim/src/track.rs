//! Offline tracking of a planned gait: the loop behind `dircon simulate`.
//!
//! The robot starts from the plan's first row (base and joints, positions
//! and velocities).  Every 10 ms the next row becomes every driver's
//! set-point: planned position and velocity, the configured gains, the
//! planned torque (scaled by `feedforward`) as feedforward; joints the plan
//! does not name (hip roll and yaw) are held at zero.  Between two rows the
//! PD law runs at every physics step ([`crate::robot`]).  The cycle
//! repeats `cycles` times; the planned base advances by the stride each
//! cycle.

use crate::config::SimConfig;
use crate::driver::{Drive, SetPoint};
use crate::error::{Result, SimError};
use crate::fall::{Fall, FallDetector, FallReason};
use crate::gait::FootTracker;
use crate::log::{LogSample, SimLog};
use crate::metrics::{Metrics, specific_resistance};
use crate::model::BuildOptions;
use crate::plan::Plan;
use crate::report::{self, PeakTorque, Report};
use crate::robot::{RobotOptions, SimRobot};
use crate::trajectory::{SAMPLE_PERIOD, Trajectory};
use dynamics::RootJoint;
use std::collections::BTreeMap;

/// What a tracked run produced.
pub struct TrackOutcome {
    pub report: Report,
    pub log: SimLog,
}

/// The robot of `urdf` with the planar root on the ground, as `config`
/// says.
pub fn planar_robot(urdf: &str, config: &SimConfig) -> Result<SimRobot> {
    config.validate()?;
    let options = RobotOptions {
        build: BuildOptions {
            root: RootJoint::Planar,
            locks: config.locked.iter().map(|n| (n.clone(), 0.0)).collect(),
            fixed_base_position: [0.0; 3],
            joint_limits: config.joint_limits,
            friction: config.friction,
        },
        ground: true,
        step: config.step,
        solver_iterations: config.solver_iterations,
        contact_force_threshold: config.contact.force_threshold,
    };
    SimRobot::new(urdf, &options)
}

/// The planar robot at the plan's initial state (positions, and
/// velocities if `moving`), every actuated joint holding its first set-
/// point by its own PD (planned position, configured gains, planned torque
/// as feedforward; hip roll and yaw at zero).  The starting point for a
/// robot that something else drives from then on, e.g. the simulated
/// drivers of `mit-sim --physics` through a [`crate::SharedRobot`].
pub fn robot_at_start(
    urdf: &str,
    trajectory: &Trajectory,
    config: &SimConfig,
    moving: bool,
) -> Result<SimRobot> {
    let mut robot = planar_robot(urdf, config)?;
    let plan = Plan::new(&robot, trajectory, config)?;
    let v0 = if moving {
        plan.v0.clone()
    } else {
        vec![0.0; plan.v0.len()]
    };
    robot.set_state(&plan.q0, &v0)?;
    for (&j, sp) in plan
        .joints
        .iter()
        .zip(plan.setpoints(0, config.feedforward))
    {
        robot.set_setpoint(j, sp)?;
    }
    Ok(robot)
}

/// Tracks `trajectory` (one gait cycle, CONVENTIONS.md) on the robot of
/// `urdf` for `config.cycles` cycles.
pub fn track(urdf: &str, trajectory: &Trajectory, config: &SimConfig) -> Result<TrackOutcome> {
    track_with_progress(urdf, trajectory, config, |_, _| {})
}

/// [`track`], calling `progress(done, total)` after each of the run's
/// 100 Hz samples, so that a command line can show how far a long run
/// is without this crate drawing anything.
pub fn track_with_progress(
    urdf: &str,
    trajectory: &Trajectory,
    config: &SimConfig,
    mut progress: impl FnMut(usize, usize),
) -> Result<TrackOutcome> {
    let mut robot = planar_robot(urdf, config)?;
    let plan = Plan::new(&robot, trajectory, config)?;
    robot.set_state(&plan.q0, &plan.v0)?;

    let fall_detector = FallDetector::new(&config.fall, &robot)?;
    let mut feet = FootTracker::new(&robot, &config.contact)?;
    let mut metrics = Metrics::new(&robot);
    let mut log = SimLog::new(&robot);
    let stride = trajectory
        .stride()
        .ok_or(SimError::MissingBaseColumn("base_x"))?;
    let substeps = (SAMPLE_PERIOD / config.step).round() as usize;
    let samples = config.cycles * trajectory.cycle_len();
    let x0 = robot.base().map_or(0.0, |b| b.x);
    let mut fall: Option<Fall> = None;

    'run: for k in 0..samples {
        let (row, cycle) = trajectory.row_of(k);
        let setpoints = plan.setpoints(row, config.feedforward);
        for (&j, sp) in plan.joints.iter().zip(&setpoints) {
            metrics.record_tracking(&robot, j, sp.q);
            let drive = if config.pd_every_step {
                Drive::Pd(*sp)
            } else {
                let s = robot.joint_state(j);
                Drive::Torque(sp.torque(s.q, s.v, robot.effort_limit(j)))
            };
            robot.set_drive(j, drive)?;
        }
        log.samples.push(sample(
            &robot,
            &plan,
            &setpoints,
            row,
            cycle as f64 * stride,
            &feet,
        ));
        for _ in 0..substeps {
            let reason = match robot.step() {
                Ok(()) => {
                    metrics.record_step(&robot);
                    feet.update(&robot)?;
                    fall_detector.check(&robot)
                }
                Err(SimError::Diverged { .. }) => Some(FallReason::Diverged),
                Err(e) => return Err(e),
            };
            if let Some(reason) = reason {
                let diverged = reason == FallReason::Diverged;
                fall.get_or_insert_with(|| Fall::new(robot.time(), reason));
                if config.fall.stop_on_fall || diverged {
                    break 'run;
                }
            }
        }
        progress(k + 1, samples);
    }

    let cycle_time = trajectory.cycle_time();
    let distance = robot.base().map_or(0.0, |b| b.x) - x0;
    let planned_distance = config.cycles as f64 * stride;
    let (step_length, per_cycle) = report::steps(&feet.touchdowns, cycle_time);
    let rms: BTreeMap<String, f64> = metrics.tracking_rms().into_iter().collect();
    let peaks = metrics.peak_torques();
    let (peak_joint, peak) = peaks.iter().fold((String::new(), 0.0), |(n, p), (m, q)| {
        if *q > p { (m.clone(), *q) } else { (n, p) }
    });
    let g = robot.physics().gravity().norm();
    let report = Report {
        fell: fall.is_some(),
        completed_cycles: ((robot.time() + 1e-9) / cycle_time).floor() as usize,
        fall,
        cycles: config.cycles,
        cycle_time_s: cycle_time,
        simulated_s: robot.time(),
        physics_step_s: config.step,
        distance_m: distance,
        planned_distance_m: planned_distance,
        distance_ratio: (planned_distance.abs() > 1e-9).then(|| distance / planned_distance),
        stride_m: stride,
        tracking_rms_max_rad: rms.values().copied().fold(0.0, f64::max),
        tracking_rms_rad: rms,
        step_length_asymmetry: step_length.asymmetry(),
        step_length_m: step_length,
        step_lengths_per_cycle: per_cycle,
        support_duration_s: report::support_durations(&feet.stances),
        peak_torque_nm: PeakTorque {
            overall: peak,
            joint: peak_joint,
            joints: peaks.into_iter().collect(),
        },
        energy_j: metrics.energy,
        specific_resistance: specific_resistance(
            metrics.energy,
            robot.physics().total_mass(),
            g,
            distance,
        ),
        touchdowns: feet.touchdowns,
        stances: feet.stances,
    };
    Ok(TrackOutcome { report, log })
}

fn sample(
    robot: &SimRobot,
    plan: &Plan,
    setpoints: &[SetPoint],
    row: usize,
    dx: f64,
    feet: &FootTracker,
) -> LogSample {
    let pick = |x: &[f64]| plan.joints.iter().map(|&j| x[j]).collect::<Vec<f64>>();
    let tau_plan = plan
        .tracks
        .iter()
        .map(|t| t.map_or(0.0, |t| plan.trajectory.joints[t].tau[row]))
        .collect();
    LogSample {
        t: robot.time(),
        q_plan: setpoints.iter().map(|s| s.q).collect(),
        v_plan: setpoints.iter().map(|s| s.v).collect(),
        tau_plan,
        q: pick(robot.positions()),
        v: pick(robot.velocities()),
        tau: pick(robot.applied_torques()),
        base_plan: Some(plan.base_at(row, dx)),
        base: robot.base(),
        foot_contact: feet.on_ground(),
        link_forces: robot
            .link_forces()
            .iter()
            .map(|f| [f.x, f.y, f.z])
            .collect(),
        frames: SimLog::frame_poses(robot),
    }
}
