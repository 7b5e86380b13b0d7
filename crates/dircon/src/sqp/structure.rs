//! The problem's dimensions, bounds and patterns, read from the callbacks
//! and checked once at the door: every later stage can trust them.

use super::error::SqpError;
use super::pattern::{JacobianPattern, check_in_range};
use super::problem::{BoundKind, Nlp};

/// What the solver knows of a problem before evaluating anything.
#[derive(Clone, Debug)]
pub(crate) struct ProblemStructure {
    pub n: usize,
    pub m: usize,
    pub var_lower: Vec<f64>,
    pub var_upper: Vec<f64>,
    pub con_lower: Vec<f64>,
    pub con_upper: Vec<f64>,
    pub var_kind: Vec<BoundKind>,
    pub con_kind: Vec<BoundKind>,
    pub jac: JacobianPattern,
    /// The caller's Hessian triplets, if it gives a Hessian.
    pub hess_triplets: Option<Vec<(usize, usize)>>,
}

impl ProblemStructure {
    pub fn read<P: Nlp>(nlp: &P) -> Result<Self, SqpError> {
        let n = nlp.num_variables();
        let m = nlp.num_constraints();
        if n == 0 {
            return Err(SqpError::NoVariables);
        }
        let mut var_lower = vec![f64::NEG_INFINITY; n];
        let mut var_upper = vec![f64::INFINITY; n];
        nlp.variable_bounds(&mut var_lower, &mut var_upper);
        let mut con_lower = vec![f64::NEG_INFINITY; m];
        let mut con_upper = vec![f64::INFINITY; m];
        nlp.constraint_bounds(&mut con_lower, &mut con_upper);
        let var_kind = check_bounds(nlp, "variable", &var_lower, &var_upper)?;
        let con_kind = check_bounds(nlp, "constraint", &con_lower, &con_upper)?;
        let jac = JacobianPattern::new(m, n, &nlp.jacobian_structure())?;
        let hess_triplets = nlp.hessian_structure();
        if let Some(h) = &hess_triplets {
            check_in_range("Hessian", h, n, n)?;
        }
        Ok(Self {
            n,
            m,
            var_lower,
            var_upper,
            con_lower,
            con_upper,
            var_kind,
            con_kind,
            jac,
            hess_triplets,
        })
    }

    /// Checks that `nlp` still has the structure the solver was built for.
    pub fn check_same<P: Nlp>(&self, nlp: &P) -> Result<(), SqpError> {
        let other = Self::read(nlp)?;
        let what = if other.n != self.n {
            "number of variables"
        } else if other.m != self.m {
            "number of constraints"
        } else if other.jac.rows != self.jac.rows || other.jac.cols != self.jac.cols {
            "Jacobian structure"
        } else if other.hess_triplets != self.hess_triplets {
            "Hessian structure"
        } else if other.var_kind != self.var_kind || other.con_kind != self.con_kind {
            "which bounds are finite"
        } else {
            return Ok(());
        };
        Err(SqpError::StructureChanged(what.to_string()))
    }

    /// Re-reads the bound values (their pattern of finiteness is fixed).
    pub fn refresh_bounds<P: Nlp>(&mut self, nlp: &P) {
        nlp.variable_bounds(&mut self.var_lower, &mut self.var_upper);
        nlp.constraint_bounds(&mut self.con_lower, &mut self.con_upper);
    }
}

fn check_bounds<P: Nlp>(
    nlp: &P,
    what: &'static str,
    lower: &[f64],
    upper: &[f64],
) -> Result<Vec<BoundKind>, SqpError> {
    let mut kinds = Vec::with_capacity(lower.len());
    for (index, (&lo, &up)) in lower.iter().zip(upper).enumerate() {
        let bad =
            lo.is_nan() || up.is_nan() || lo > up || lo == f64::INFINITY || up == f64::NEG_INFINITY;
        if bad {
            let name = match what {
                "variable" => nlp.variable_name(index),
                _ => nlp.constraint_name(index),
            };
            return Err(SqpError::InvalidBounds {
                what,
                index,
                name: name.map(|s| format!(" ({s})")).unwrap_or_default(),
                lower: lo,
                upper: up,
            });
        }
        kinds.push(BoundKind::of(lo, up));
    }
    Ok(kinds)
}
