//! The gait's parameters (paper section 5.2), as TOML with built-in
//! defaults; unknown keys are errors.

use serde::Deserialize;

/// Everything `dircon plan` reads from `--config`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct GaitConfig {
    /// Duration H of one complete gait (two steps), s.
    pub period_s: f64,
    /// Forward distance of one complete gait, m.
    pub stride_m: f64,
    /// Knots of modes 0, 1, 2 (each mode's ends included; modes 1 and 2
    /// start with the post-impact virtual knot). 10 + 20 + 10 = 40 records:
    /// the paper's 38 knots plus the two virtual knots. Mode 1 is the whole
    /// right support phase (H/2 over 19 intervals); modes 0 and 2 split the
    /// left support phase (9 + 9 intervals).
    pub knots: [usize; 3],
    pub friction: f64,
    /// Swing-foot heel and toe height bound, m.
    pub swing_height_max_m: f64,
    /// Minimum swing-foot heel and toe height away from lift-off and
    /// touchdown, m (0 gives the paper's problem exactly).
    pub clearance_m: f64,
    /// How many knots after lift-off are exempt from the clearance. Three,
    /// not two: a swing foot made to climb the clearance within two knots
    /// of lift-off (38 ms) drove that bound's multiplier to 2.6e4 and the
    /// contact rows' to 4e4 (1.3e4 at most with three); the solver's
    /// endgame then cycled between two points 1e-7 apart in violation (8
    /// to 22 iterations lost on the default gait, 3 of 20 seeds not
    /// converging), and the gait cost more (objective 334.5 against
    /// 214.0). Both gaits walk in simulation (BENCHMARKS.md).
    pub clearance_liftoff_knots: usize,
    /// How many knots before touchdown are exempt from the clearance (with
    /// three here as well, the gait planned fell in simulation after 9 of
    /// 10 cycles: the foot comes down too low too early).
    pub clearance_touchdown_knots: usize,
    /// Torque bound of every actuated joint, N m (the paper's planner prior).
    pub torque_limit_nm: f64,
    /// Joint speed bound, rad/s.
    pub velocity_limit: f64,
    /// The foothold slack's bound: |s| <= slack_bound.
    pub slack_bound: f64,
    pub weights: Weights,
    /// The standing posture of the light initial and final state terms
    /// and of the initial guess: hip pitch, knee, ankle (rad).
    pub standing_pose: [f64; 3],
}

/// The cost weights of the paper's equation 7.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct Weights {
    /// K0: energy, h * sum ||u||^2.
    pub effort: f64,
    /// K1: slack^2.
    pub slack: f64,
    /// K2: smoothness.
    pub smoothness: f64,
    /// The light standing-posture terms at the first and last knot.
    pub posture: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Self {
            effort: 6.5,
            slack: 3.0,
            smoothness: 1.5,
            posture: 0.01,
        }
    }
}

/// The paper's joint speed bound, as it gives it (not 2 pi).
#[allow(clippy::approx_constant)]
const PAPER_VELOCITY_LIMIT: f64 = 6.28;

impl Default for GaitConfig {
    fn default() -> Self {
        Self {
            period_s: 0.72,
            stride_m: 0.2,
            knots: [10, 20, 10],
            friction: 0.6,
            swing_height_max_m: 0.10,
            clearance_m: 0.02,
            clearance_liftoff_knots: 3,
            clearance_touchdown_knots: 2,
            torque_limit_nm: 13.0,
            velocity_limit: PAPER_VELOCITY_LIMIT,
            slack_bound: 0.05,
            weights: Weights::default(),
            standing_pose: [-0.25, 0.5, -0.25],
        }
    }
}

impl GaitConfig {
    /// Parses TOML; the error names the line of a malformed value or an
    /// unknown key.
    pub fn from_toml(text: &str) -> Result<Self, String> {
        let cfg: Self = toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1)
                .map_or(String::new(), |l| format!("line {l}: "));
            format!("{line}{}", e.message())
        })?;
        cfg.validate()?;
        Ok(cfg)
    }

    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("period_s", self.period_s),
            ("stride_m", self.stride_m),
            ("torque_limit_nm", self.torque_limit_nm),
            ("velocity_limit", self.velocity_limit),
            ("swing_height_max_m", self.swing_height_max_m),
        ];
        for (name, v) in positive {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("{name} must be positive, got {v}"));
            }
        }
        if self.knots.iter().any(|&k| k < 3) {
            return Err(format!(
                "every mode needs at least 3 knots, got {:?}",
                self.knots
            ));
        }
        let non_negative = |x: f64| x >= 0.0;
        if ![self.friction, self.clearance_m, self.slack_bound]
            .into_iter()
            .all(non_negative)
        {
            return Err("friction, clearance_m and slack_bound must be non-negative".into());
        }
        Ok(())
    }
}
