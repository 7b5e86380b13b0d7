//! The primal-dual iterate and the function values at it (scaled problem).

/// Point, multipliers and the values the QP needs there.
#[derive(Clone, Debug)]
pub(crate) struct Iterate {
    /// Variables (never scaled).
    pub z: Vec<f64>,
    /// Scaled constraint multipliers (`> 0`: upper bound active).
    pub lambda: Vec<f64>,
    /// Scaled bound multipliers (`> 0`: upper bound active).
    pub mu: Vec<f64>,
    /// Scaled objective.
    pub f: f64,
    /// Scaled gradient.
    pub grad: Vec<f64>,
    /// Scaled constraint values.
    pub c: Vec<f64>,
    /// Scaled Jacobian values (triplet order).
    pub jac: Vec<f64>,
    /// l1 violation `V(z)`.
    pub violation: f64,
}

impl Iterate {
    pub fn new(n: usize, m: usize, nnz_jac: usize) -> Self {
        Self {
            z: vec![0.0; n],
            lambda: vec![0.0; m],
            mu: vec![0.0; n],
            f: 0.0,
            grad: vec![0.0; n],
            c: vec![0.0; m],
            jac: vec![0.0; nnz_jac],
            violation: 0.0,
        }
    }
}

/// A trial point of the line search: only what the merit function needs.
#[derive(Clone, Debug)]
pub(crate) struct TrialPoint {
    pub z: Vec<f64>,
    pub f: f64,
    pub c: Vec<f64>,
    pub violation: f64,
}

/// Clips `z` into `[lower, upper]`.
pub(crate) fn project(z: &mut [f64], lower: &[f64], upper: &[f64]) {
    for ((zj, &lo), &up) in z.iter_mut().zip(lower).zip(upper) {
        *zj = zj.clamp(lo, up);
    }
}
