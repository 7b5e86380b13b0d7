//! The simulation's configuration: TOML with every value built in, so that
//! an empty file (or none) is the default run, and a typo is an error with
//! its line rather than a silently ignored key.
//!
//! # How the default gains were chosen
//!
//! The PD law runs explicitly at the physics rate (as the MIT drivers'
//! firmware does), so the gains are bounded on both sides:
//!
//! - below, by gravity: in single support the stance ankle holds the whole
//!   robot as an inverted pendulum, a negative stiffness of about
//!   `M g h = 18.5 kg * 9.81 * 0.75 m = 136 N m/rad`, so the ankle's `kp`
//!   must be well above that; the knee carries about 60 N m/rad.
//! - above, by the explicit loop's stability: the light foot (about
//!   1.7e-3 kg m^2 about the ankle) needs `kd * step / I` well below 2.
//!
//! The defaults (`kp` 400 on hip pitch, knee and ankle; `kd` 8, 8, 2) sit in
//! the middle of the band measured by `examples/gain_sweep.rs` on the
//! stances of the tests (table in the crate's README.md): with the
//! feedforward, a tenth of every gain still stands on both feet but drifts
//! 0.2-0.3 m; without it, a tenth falls in 0.9 s (the "cannot be tracked"
//! check); 50 times the damping falls in about 1 s, and at a 1 ms step 3
//! times the damping already makes the one-leg stance ring (RMS 0.11 rad),
//! which is why the default step is 0.5 ms.  Hip roll and yaw only hold
//! zero against small lateral loads.  Walking relies on the planned torque
//! as feedforward; the band should be re-measured on the planned gait
//! (`gain_sweep -- out/trajectory.csv`) when the planner produces one.

use crate::error::{Result, SimError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// PD gains of one joint (joint side: N m/rad, N m s/rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    pub kp: f64,
    pub kd: f64,
}

/// When a run counts as a fall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FallConfig {
    /// `base_z` (the hip roll axes' height) below this is a fall, m.  The
    /// robot stands at 0.92 m and the paper's gaits walk above 0.8 m.
    pub min_base_height: f64,
    /// `|base_pitch|` above this is a fall, rad (about 34 deg).
    pub max_pitch: f64,
    /// The links allowed to touch the ground; any other link touching it
    /// is a fall.
    pub allowed_contacts: Vec<String>,
    /// Stop the run at the first fall (the report then covers the time
    /// before it).
    pub stop_on_fall: bool,
}

impl Default for FallConfig {
    fn default() -> Self {
        Self {
            min_base_height: 0.6,
            max_pitch: 0.6,
            allowed_contacts: vec!["left_foot".into(), "right_foot".into()],
            stop_on_fall: true,
        }
    }
}

/// How foot contact is read.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactConfig {
    /// A link touches the ground when the ground pushes it with more
    /// than this, N.
    pub force_threshold: f64,
    /// A foot's contact state changes only after the new state lasted this
    /// long, s: an impact bounces for a few milliseconds, and one bounce
    /// must not count as a step.
    pub debounce: f64,
}

impl Default for ContactConfig {
    fn default() -> Self {
        Self {
            force_threshold: 1.0,
            debounce: 0.02,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Physics step, s: at most 1 ms; the PD law is evaluated every step.
    pub step: f64,
    /// Gait cycles to play.
    pub cycles: usize,
    /// Friction coefficient of the ground and of the robot's boxes.
    pub friction: f64,
    /// Scale of the planned torque used as feedforward (1: the plan's
    /// torque, 0: PD only).
    pub feedforward: f64,
    /// Rapier's solver iterations (substeps) per physics step.
    pub solver_iterations: usize,
    /// Evaluate the PD law at every physics step, as the MIT drivers do.
    /// `false` computes the torque once per 10 ms set-point and holds it:
    /// the scheme that is unstable on this robot, kept to measure that.
    pub pd_every_step: bool,
    /// Enforce the URDF's joint position limits.
    pub joint_limits: bool,
    /// Joints locked at zero instead of held by their PD (e.g. the hip
    /// roll and yaw joints, to simulate the paper's planar model exactly).
    pub locked: Vec<String>,
    /// Gains by joint: a full joint name, or a name without its `left_` or
    /// `right_` prefix for both legs (the full name wins).
    pub gains: BTreeMap<String, Gains>,
    pub fall: FallConfig,
    pub contact: ContactConfig,
}

impl Default for SimConfig {
    fn default() -> Self {
        let g = |kp, kd| Gains { kp, kd };
        Self {
            step: 5e-4,
            cycles: 10,
            friction: 0.6,
            feedforward: 1.0,
            solver_iterations: 4,
            pd_every_step: true,
            joint_limits: true,
            locked: Vec::new(),
            gains: BTreeMap::from([
                ("hip_roll".into(), g(300.0, 4.0)),
                ("hip_yaw".into(), g(200.0, 3.0)),
                ("hip_pitch".into(), g(400.0, 8.0)),
                ("knee".into(), g(400.0, 8.0)),
                ("ankle".into(), g(400.0, 2.0)),
            ]),
            fall: FallConfig::default(),
            contact: ContactConfig::default(),
        }
    }
}

impl SimConfig {
    /// The settings of a world that must keep up with a bus in real time
    /// (`mit-sim --physics`): the defaults at a 1 ms physics step with one
    /// solver iteration instead of four.  Rapier rebuilds the multibody's
    /// mass matrix at every iteration (most of a step's cost), so this is
    /// three times faster (39 against 114 us a step on the planned gait,
    /// `examples/realtime.rs`); the integration is first order in the
    /// iteration's length, so its error in free motion is four times
    /// larger (`tests/engine_vs_dynamics.rs`), while the tracked gait and
    /// stances, closed by the drivers' PD, walk and stand the same
    /// (`tests/tracking.rs` runs its stances at both settings).
    pub fn real_time() -> Self {
        Self {
            step: 1e-3,
            solver_iterations: 1,
            ..Self::default()
        }
    }

    /// Parses TOML; `origin` names the text in errors (a path, or
    /// "built-in").  Keys not given keep their defaults, except `gains`,
    /// whose entries are merged into the default table.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self> {
        let parsed: PartialGains = toml::from_str(text).map_err(|e| SimError::ConfigParse {
            origin: origin.to_string(),
            message: e.to_string(),
        })?;
        let mut config: SimConfig = toml::from_str(text).map_err(|e| SimError::ConfigParse {
            origin: origin.to_string(),
            message: e.to_string(),
        })?;
        let mut gains = SimConfig::default().gains;
        gains.extend(parsed.gains.unwrap_or_default());
        config.gains = gains;
        config.validate()?;
        Ok(config)
    }

    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| SimError::ConfigRead {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// The gains of joint `name`, if the table has them.
    pub fn gains_for(&self, name: &str) -> Option<Gains> {
        self.gains.get(name).copied().or_else(|| {
            let bare = name
                .strip_prefix("left_")
                .or_else(|| name.strip_prefix("right_"))?;
            self.gains.get(bare).copied()
        })
    }

    /// Every gain multiplied by `factor` (the "gains cut to a tenth" check).
    pub fn scale_gains(&mut self, factor: f64) {
        for g in self.gains.values_mut() {
            g.kp *= factor;
            g.kd *= factor;
        }
    }

    /// Checks ranges; names are checked against the robot when it is built.
    pub fn validate(&self) -> Result<()> {
        let bad = |m: String| Err(SimError::ConfigInvalid(m));
        if !(self.step > 0.0 && self.step <= 1e-3) {
            return bad(format!("step = {} s; it must be in (0, 0.001]", self.step));
        }
        let per_sample = crate::trajectory::SAMPLE_PERIOD / self.step;
        if (per_sample - per_sample.round()).abs() > 1e-6 {
            return bad(format!(
                "step = {} s does not divide the 10 ms sample period",
                self.step
            ));
        }
        if self.cycles == 0 {
            return bad("cycles = 0; play at least one cycle".into());
        }
        if !(self.friction >= 0.0 && self.friction.is_finite()) {
            return bad(format!("friction = {}; it must be >= 0", self.friction));
        }
        if !self.feedforward.is_finite() {
            return bad("feedforward must be finite".into());
        }
        if self.solver_iterations == 0 {
            return bad("solver_iterations = 0; rapier needs at least one".into());
        }
        for (name, g) in &self.gains {
            if !(g.kp >= 0.0 && g.kd >= 0.0 && g.kp.is_finite() && g.kd.is_finite()) {
                return bad(format!(
                    "gains.{name}: kp = {}, kd = {}; both must be finite and >= 0",
                    g.kp, g.kd
                ));
            }
        }
        let f = &self.fall;
        if !(f.min_base_height.is_finite() && f.max_pitch > 0.0 && f.max_pitch.is_finite()) {
            return bad("fall: min_base_height must be finite and max_pitch > 0".into());
        }
        let c = &self.contact;
        if !(c.force_threshold >= 0.0 && c.debounce >= 0.0) {
            return bad("contact: force_threshold and debounce must be >= 0".into());
        }
        Ok(())
    }
}

/// Only the gains table, to merge it into the defaults instead of
/// replacing them.
#[derive(Deserialize)]
struct PartialGains {
    gains: Option<BTreeMap<String, Gains>>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_empty_file_is_the_default() {
        assert_eq!(SimConfig::from_toml("", "t").unwrap(), SimConfig::default());
        SimConfig::default().validate().unwrap();
    }

    #[test]
    fn given_keys_override_and_gains_merge() {
        let c = SimConfig::from_toml(
            "step = 0.001\ncycles = 3\n[gains]\nknee = { kp = 10.0, kd = 1.0 }\n\
             left_ankle = { kp = 5.0, kd = 0.1 }\n[fall]\nmax_pitch = 0.4\n",
            "t",
        )
        .unwrap();
        assert_eq!((c.step, c.cycles, c.fall.max_pitch), (0.001, 3, 0.4));
        assert_eq!(
            c.fall.min_base_height,
            FallConfig::default().min_base_height
        );
        assert_eq!(c.gains_for("right_knee").unwrap().kp, 10.0);
        assert_eq!(c.gains_for("left_ankle").unwrap().kp, 5.0);
        assert_eq!(c.gains_for("right_ankle").unwrap().kp, 400.0);
        assert_eq!(c.gains_for("left_hip_pitch").unwrap().kp, 400.0);
        assert!(c.gains_for("tail").is_none());
    }

    #[test]
    fn typos_and_bad_values_are_errors_that_say_where() {
        let e = |s: &str| SimConfig::from_toml(s, "sim.toml").unwrap_err().to_string();
        let typo = e("step = 0.0005\ncycels = 3\n");
        assert!(
            typo.contains("sim.toml") && typo.contains("line 2") && typo.contains("cycels"),
            "{typo}"
        );
        assert!(e("[gains]\nknee = { kp = 1.0, kb = 2.0 }\n").contains("kb"));
        assert!(e("step = 0.01\n").contains("(0, 0.001]"));
        assert!(e("step = 0.0003\n").contains("does not divide"));
        assert!(e("cycles = 0\n").contains("cycles = 0"));
        assert!(e("friction = -1.0\n").contains("friction"));
        assert!(e("[gains]\nknee = { kp = -1.0, kd = 0.0 }\n").contains("gains.knee"));
        assert!(e("step = \"fast\"\n").contains("line 1"));
    }

    #[test]
    fn scaling_gains_scales_every_entry() {
        let mut c = SimConfig::default();
        c.scale_gains(0.1);
        for (name, g) in &c.gains {
            let d = SimConfig::default().gains[name];
            assert!((g.kp - 0.1 * d.kp).abs() < 1e-12 && (g.kd - 0.1 * d.kd).abs() < 1e-12);
        }
    }
}
