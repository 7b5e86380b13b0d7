//! Helpers shared by the runtime's integration tests: a plausible periodic
//! gait (until `dircon plan` exists), temporary files, decoding what went
//! over the bus back to joint side, and simulated drivers that misbehave on
//! purpose.  Each test binary uses a part of them.
#![allow(dead_code)]

pub mod checks;
pub mod faulty;
pub mod frames;
pub mod loopback;

use std::f64::consts::TAU;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};

use canbus::BusMap;
use runtime::{Plan, TrajectoryFile};

/// The robot's bus map, compiled in: the VM that runs the vcan tests has
/// the test binaries, not necessarily the source tree.
pub const BUS_MAP: &str = include_str!("../../../../models/can.toml");

/// The joints a planar gait drives (hip roll and yaw are held at zero).
pub const PLANAR: [&str; 6] = [
    "left_hip_pitch",
    "left_knee",
    "left_ankle",
    "right_hip_pitch",
    "right_knee",
    "right_ankle",
];

/// The paper's gait period (section 5.2) and stride.
pub const PERIOD_S: f64 = 0.72;
pub const STRIDE_M: f64 = 0.2;
pub const ROWS: usize = 72;

pub fn bus_map() -> BusMap {
    BusMap::parse(BUS_MAP, Path::new("models/can.toml")).expect("models/can.toml is valid")
}

/// A periodic gait cycle in the CONVENTIONS layout: sinusoids per joint
/// (the right leg half a cycle behind the left), the base advancing by one
/// stride per cycle, contact forces.  The torques are what the simulated
/// drivers' joint models need to follow the positions (inertia times
/// acceleration plus damping, reflected through the gear), so that a run
/// tracks well only if torque, gear ratio and direction all arrive right.
pub fn gait_csv(map: &BusMap) -> String {
    let mut head = vec!["t".to_string()];
    head.extend(gaitlog::trajectory::BASE_COLUMNS.map(String::from));
    for j in PLANAR {
        head.extend([format!("{j}_q"), format!("{j}_v"), format!("{j}_tau")]);
    }
    for side in ["left", "right"] {
        for p in ["heel", "toe"] {
            head.extend([format!("{side}_{p}_fx"), format!("{side}_{p}_fz")]);
        }
    }
    let w = TAU / PERIOD_S;
    let mut out = head.join(",") + "\n";
    for i in 0..ROWS {
        let t = i as f64 * 0.01;
        let vx = STRIDE_M / PERIOD_S;
        let mut row = vec![t, vx * t, 0.9, 0.0, vx, 0.0, 0.0];
        for name in PLANAR {
            let (amp, offset, lag) = shape(name);
            let right = name.starts_with("right_");
            let ph = w * t + lag + if right { TAU / 2.0 } else { 0.0 };
            let (q, v, a) = (
                offset + amp * ph.sin(),
                amp * w * ph.cos(),
                -amp * w * w * ph.sin(),
            );
            let j = map.joint(name).expect("planar joint on the bus map");
            let g2 = f64::from(j.gear_ratio * j.gear_ratio);
            let tau = f64::from(j.sim.inertia) * g2 * a + f64::from(j.sim.damping) * g2 * v;
            row.extend([q, v, tau]);
        }
        let stance = (w * t).sin().max(0.0);
        row.extend([0.0, 90.0 * stance, 0.0, 90.0 * stance]);
        row.extend([0.0, 90.0 * (1.0 - stance), 0.0, 90.0 * (1.0 - stance)]);
        let cells: Vec<String> = row.iter().map(|x| format!("{x:.6}")).collect();
        out += &cells.join(",");
        out.push('\n');
    }
    out
}

/// (amplitude, offset, phase lag) of each joint's sinusoid, rad.
fn shape(name: &str) -> (f64, f64, f64) {
    if name.ends_with("hip_pitch") {
        (0.3, 0.0, 0.0)
    } else if name.ends_with("knee") {
        (0.25, 0.35, 0.6)
    } else {
        (0.12, 0.0, 1.2)
    }
}

/// A fresh directory for one test's files (kept, for post-mortems).
pub fn temp_dir(name: &str) -> PathBuf {
    static N: AtomicU32 = AtomicU32::new(0);
    let n = N.fetch_add(1, Ordering::SeqCst);
    let d = std::env::temp_dir().join(format!("runtime-test-{}-{n}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("create a temp dir");
    d
}

/// Writes `text` to `dir/name` and returns the path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write a test file");
    p
}

/// Settings for quick runs: short moves and ramps, two cycles.
pub fn quick_settings(cycles: u32) -> runtime::Settings {
    runtime::Settings {
        cycles,
        move_time: 0.3,
        ramp_time: 0.2,
        ..runtime::Settings::default()
    }
}

/// The same settings as command-line options.
pub fn quick_args(cycles: u32) -> Vec<String> {
    [
        "--cycles",
        &cycles.to_string(),
        "--move-time",
        "0.3",
        "--ramp-time",
        "0.2",
    ]
    .map(String::from)
    .to_vec()
}

/// The plan the runtime makes of [`gait_csv`] with the default hold.
pub fn plan() -> Plan {
    let map = bus_map();
    let t = TrajectoryFile::parse(&gait_csv(&map), Path::new("t.csv")).unwrap();
    Plan::new(&map, &t, &runtime::Settings::default().hold, "can.toml").unwrap()
}
