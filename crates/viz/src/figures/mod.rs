//! The figures of issue 4, each a function from one gait (or a plan and
//! a run) to columns of panels; [`crate::grid::Grid`] lays one or two
//! gaits' columns out and draws them.

pub(crate) mod base;
pub(crate) mod forces;
pub(crate) mod joints;
pub(crate) mod keyframes;
pub(crate) mod swing;
pub(crate) mod symmetry;
pub(crate) mod tracking;

/// Every figure file the crate writes: its file stem, title and size.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Figure {
    /// Joint positions and torques over the cycle, modes shaded (paper
    /// Figure 4).
    Joints,
    /// Each left joint over its support phase laid over its right twin.
    Symmetry,
    /// Ground reaction forces per foot with the friction-cone bound.
    Forces,
    /// Base height, pitch and forward speed.
    Base,
    /// Heel and toe paths of the swing feet with the height bound.
    Swing,
    /// Stick figures at the transitions and mid-swing (Figures 5, 10).
    KeyFrames,
    /// Planned against simulated joint positions (Figure 6).
    Tracking,
}

impl Figure {
    /// The figures of a plan (and, side by side, of a comparison).
    pub const PLAN: [Figure; 6] = [
        Figure::Joints,
        Figure::Symmetry,
        Figure::Forces,
        Figure::Base,
        Figure::Swing,
        Figure::KeyFrames,
    ];

    pub fn stem(self) -> &'static str {
        match self {
            Figure::Joints => "joints",
            Figure::Symmetry => "symmetry",
            Figure::Forces => "forces",
            Figure::Base => "base",
            Figure::Swing => "swing_feet",
            Figure::KeyFrames => "key_frames",
            Figure::Tracking => "tracking",
        }
    }

    pub fn title(self) -> &'static str {
        match self {
            Figure::Joints => "Joint positions and torques over one cycle",
            Figure::Symmetry => "Symmetry: each joint over its support phase",
            Figure::Forces => "Ground forces and the friction cone",
            Figure::Base => "Base height, pitch and speed",
            Figure::Swing => "Swing-foot paths and the height bound",
            Figure::KeyFrames => "Key frames: transitions and mid-swing",
            Figure::Tracking => "Planned and simulated joint positions",
        }
    }

    /// Width and height in pixels (the SVG's too) for `gaits` gaits side
    /// by side (key frames: one strip under another).
    pub fn size(self, gaits: u32) -> (u32, u32) {
        let g = gaits.max(1);
        match self {
            Figure::Joints => (1100 * g, 900),
            Figure::Symmetry => (640 * g, 900),
            Figure::Forces => (720 * g, 700),
            Figure::Base => (720 * g, 820),
            Figure::Swing => (820 * g, 520),
            Figure::KeyFrames => (1500, 60 + 420 * g),
            Figure::Tracking => (1200, 900),
        }
    }
}

/// `hip_pitch` as a panel title.
pub(crate) fn pretty(name: &str) -> String {
    name.replace('_', " ")
}
