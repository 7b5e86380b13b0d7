//! What a DIRCON problem is made of, as the caller declares it: contact
//! modes, extra variables, linear constraints, frame bounds and costs.
//! Nothing here knows about gaits; the gait problems are declarations of
//! these types.

/// A world axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub fn index(self) -> usize {
        self as usize
    }
    pub fn name(self) -> &'static str {
        ["x", "y", "z"][self as usize]
    }
}

/// Where a constrained contact coordinate must stay.
#[derive(Clone, Debug, PartialEq)]
pub enum Anchor {
    /// At a fixed world coordinate (the ground height, say).
    Fixed(f64),
    /// At an extra decision variable plus an offset (a foothold).
    Variable { name: String, offset: f64 },
}

/// One constrained coordinate of a contact point.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactAxis {
    pub axis: Axis,
    pub anchor: Anchor,
}

/// A point of the model (a frame's origin) held on the ground along some
/// axes. Constrain only independent axes: a flat foot is heel x and z plus
/// toe z, not toe x too (that would be a redundant, rank-deficient row).
#[derive(Clone, Debug, PartialEq)]
pub struct ContactPoint {
    pub frame: String,
    pub axes: Vec<ContactAxis>,
}

/// A group of contact points that share one friction cone (a foot): the
/// sum of its tangential forces stays within `friction` times the sum of its
/// normal forces, and every normal force is non-negative.
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    pub name: String,
    pub points: Vec<ContactPoint>,
    pub friction: f64,
    /// The normal axis (z on flat ground); the others are tangential.
    pub normal: Axis,
}

/// A contact mode: which contacts are active, how many knots, and the
/// bounds of its (uniform) time step.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    pub name: String,
    pub contacts: Vec<Contact>,
    /// Knots of the mode, both ends included (at least two). For every
    /// mode but the first, knot 0 is the post-impact virtual knot: it shares
    /// the configuration of the previous mode's last knot.
    pub knots: usize,
    pub h_min: f64,
    pub h_max: f64,
}

/// A reference to one decision variable.
#[derive(Clone, Debug, PartialEq)]
pub enum Var {
    /// Configuration coordinate (velocity-order index) at a knot.
    Q {
        mode: usize,
        knot: usize,
        index: usize,
    },
    V {
        mode: usize,
        knot: usize,
        index: usize,
    },
    U {
        mode: usize,
        knot: usize,
        index: usize,
    },
    /// The time step of a mode (the mode lasts `(knots - 1) h`).
    H {
        mode: usize,
    },
    Extra(String),
}

/// An extra decision variable (a foothold, a slack).
#[derive(Clone, Debug, PartialEq)]
pub struct ExtraVariable {
    pub name: String,
    pub lower: f64,
    pub upper: f64,
    pub initial: f64,
}

/// `lower <= sum coef * var <= upper`: kept linear, so the QP sees it
/// exactly.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearConstraint {
    pub name: String,
    pub terms: Vec<(Var, f64)>,
    pub lower: f64,
    pub upper: f64,
}

/// `lower <= position(frame)[axis] <= upper` at the given knots of a mode.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameBound {
    pub name: String,
    pub mode: usize,
    pub knots: Vec<usize>,
    pub frame: String,
    pub axis: Axis,
    pub lower: f64,
    pub upper: f64,
}

/// A quadratic penalty on a knot's state: `weight * sum (x_i - target_i)^2`
/// over the listed coordinates (`index < nv` position, `>= nv` velocity).
#[derive(Clone, Debug, PartialEq)]
pub struct StateCost {
    pub mode: usize,
    pub knot: usize,
    pub coordinates: Vec<(usize, f64)>,
    pub weight: f64,
}

/// The objective's terms.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Costs {
    /// `effort * sum_modes h_m sum_knots ||u||^2` (the paper's K0 term).
    pub effort: f64,
    /// `smoothness * sum (||x_k - x_k-1||^2 + ||u_k - u_k-1||^2)` over
    /// consecutive knots of each mode (the paper's K2 term).
    pub smoothness: f64,
    pub state: Vec<StateCost>,
    /// `weight * extra^2` (the paper's K1 slack term).
    pub extra_quadratic: Vec<(String, f64)>,
}

/// Overrides of the URDF's limits, by joint name.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct LimitOverrides {
    pub position: Vec<(String, f64, f64)>,
    pub velocity: Vec<(String, f64)>,
    pub effort: Vec<(String, f64)>,
}

/// The whole declaration of a DIRCON problem.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct DirconSpec {
    pub modes: Vec<Mode>,
    /// Names of the actuated joints (inputs `u`, in this order).
    pub actuated: Vec<String>,
    pub limits: LimitOverrides,
    pub extra_variables: Vec<ExtraVariable>,
    pub linear_constraints: Vec<LinearConstraint>,
    pub frame_bounds: Vec<FrameBound>,
    pub costs: Costs,
}
