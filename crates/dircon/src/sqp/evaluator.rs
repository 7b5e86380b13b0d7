//! The caller's callbacks seen through the scaling, timed, counted and
//! checked: every value that comes back is finite, or the solve ends with an
//! error that names the callback, the entry and (where the problem names
//! them) its row and column.

use std::time::Duration;

use super::core::traits::ScaledProblem;
use super::error::{Callback, SqpError};
use super::info::{Counters, Stopwatch};
use super::pattern::JacobianPattern;
use super::problem::Nlp;
use super::scaling::ScalingFactors;

/// Scaled evaluations of one problem.
pub(crate) struct Evaluator<'a, P: Nlp> {
    nlp: &'a mut P,
    scaling: ScalingFactors,
    jac: &'a JacobianPattern,
    hess_triplets: &'a [(usize, usize)],
    lambda_user: Vec<f64>,
    /// The SQP iteration, for error messages.
    pub iteration: usize,
    pub time: Duration,
    pub counters: Counters,
}

impl<'a, P: Nlp> Evaluator<'a, P> {
    pub fn new(
        nlp: &'a mut P,
        jac: &'a JacobianPattern,
        hess_triplets: &'a [(usize, usize)],
    ) -> Self {
        let m = jac.m;
        Self {
            nlp,
            scaling: ScalingFactors::identity(m),
            jac,
            hess_triplets,
            lambda_user: vec![0.0; m],
            iteration: 0,
            time: Duration::ZERO,
            counters: Counters::default(),
        }
    }

    pub fn set_scaling(&mut self, scaling: ScalingFactors) {
        self.scaling = scaling;
    }

    pub fn scaling(&self) -> &ScalingFactors {
        &self.scaling
    }

    pub fn nlp(&self) -> &P {
        self.nlp
    }

    /// Scaled objective.
    pub fn objective(&mut self, z: &[f64]) -> Result<f64, SqpError> {
        let sw = Stopwatch::start();
        let f = self.nlp.objective(z);
        sw.stop_into(&mut self.time);
        self.counters.objective += 1;
        if !f.is_finite() {
            return Err(self.non_finite(Callback::Objective, 0, f));
        }
        Ok(f * self.scaling.objective)
    }

    /// Scaled gradient.
    pub fn gradient(&mut self, z: &[f64], grad: &mut [f64]) -> Result<(), SqpError> {
        self.gradient_unscaled(z, grad)?;
        self.scaling.scale_gradient(grad);
        Ok(())
    }

    /// Unscaled gradient (for computing the scaling itself).
    pub fn gradient_unscaled(&mut self, z: &[f64], grad: &mut [f64]) -> Result<(), SqpError> {
        let sw = Stopwatch::start();
        self.nlp.gradient(z, grad);
        sw.stop_into(&mut self.time);
        self.counters.gradient += 1;
        self.check(Callback::Gradient, grad)
    }

    /// Scaled constraint values.
    pub fn constraints(&mut self, z: &[f64], c: &mut [f64]) -> Result<(), SqpError> {
        let sw = Stopwatch::start();
        self.nlp.constraints(z, c);
        sw.stop_into(&mut self.time);
        self.counters.constraints += 1;
        self.check(Callback::Constraints, c)?;
        self.scaling.scale_constraints(c);
        Ok(())
    }

    /// Scaled Jacobian values.
    pub fn jacobian(&mut self, z: &[f64], values: &mut [f64]) -> Result<(), SqpError> {
        self.jacobian_unscaled(z, values)?;
        self.scaling.scale_jacobian(self.jac, values);
        Ok(())
    }

    /// Unscaled Jacobian values.
    pub fn jacobian_unscaled(&mut self, z: &[f64], values: &mut [f64]) -> Result<(), SqpError> {
        let sw = Stopwatch::start();
        self.nlp.jacobian_values(z, values);
        sw.stop_into(&mut self.time);
        self.counters.jacobian += 1;
        self.check(Callback::Jacobian, values)
    }

    /// Hessian of the scaled Lagrangian `s_f f + sum_i lambda[i] s_i c_i`
    /// for scaled multipliers `lambda`.
    pub fn hessian(
        &mut self,
        z: &[f64],
        lambda: &[f64],
        values: &mut [f64],
    ) -> Result<(), SqpError> {
        self.timed_lagrangian(lambda, |nlp, s, l| nlp.hessian_values(z, s, l, values));
        self.counters.hessian += 1;
        self.check(Callback::Hessian, values)
    }

    /// The caller's convex stand-in for [`Evaluator::hessian`] at the same
    /// arguments, its elastic mode's if `elastic`; `false` if it has none
    /// (`values` then untouched).
    pub fn convex_hessian(
        &mut self,
        z: &[f64],
        lambda: &[f64],
        elastic: bool,
        values: &mut [f64],
    ) -> Result<bool, SqpError> {
        let given = self.timed_lagrangian(lambda, |nlp, s, l| {
            if elastic {
                nlp.elastic_hessian_values(z, s, l, values)
            } else {
                nlp.convex_hessian_values(z, s, l, values)
            }
        });
        if given {
            self.check(Callback::Hessian, values)?;
        }
        Ok(given)
    }

    /// `call(nlp, objective scale, caller's multipliers)`, timed: the two
    /// Hessian callbacks take the Lagrangian's weights in the caller's
    /// units.
    fn timed_lagrangian<R>(
        &mut self,
        lambda: &[f64],
        call: impl FnOnce(&mut P, f64, &[f64]) -> R,
    ) -> R {
        self.scale_multipliers(lambda);
        let sw = Stopwatch::start();
        let out = call(self.nlp, self.scaling.objective, &self.lambda_user);
        sw.stop_into(&mut self.time);
        out
    }

    /// `lambda_user = S lambda`: the caller's multipliers of the unscaled rows.
    fn scale_multipliers(&mut self, lambda: &[f64]) {
        for ((lu, l), s) in self
            .lambda_user
            .iter_mut()
            .zip(lambda)
            .zip(&self.scaling.constraints)
        {
            *lu = l * s;
        }
    }

    fn check(&self, callback: Callback, values: &[f64]) -> Result<(), SqpError> {
        match values.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(index) => Err(self.non_finite(callback, index, values[index])),
        }
    }

    fn non_finite(&self, callback: Callback, index: usize, value: f64) -> SqpError {
        let location = match callback {
            Callback::Objective => String::new(),
            Callback::Gradient => format!(" (variable{})", self.var_label(index)),
            Callback::Constraints => format!(" (constraint{})", self.row_label(index)),
            Callback::Jacobian => format!(
                " = (row{}, column{})",
                self.row_label(self.jac.rows[index]),
                self.var_label(self.jac.cols[index])
            ),
            Callback::Hessian => {
                let (r, c) = self.hess_triplets.get(index).copied().unwrap_or((0, 0));
                format!(" = (row{}, column{})", self.var_label(r), self.var_label(c))
            }
        };
        SqpError::NonFinite {
            callback,
            index,
            location,
            value,
            iteration: self.iteration,
        }
    }

    fn row_label(&self, i: usize) -> String {
        match self.nlp.constraint_name(i) {
            Some(name) => format!(" {i} `{name}`"),
            None => format!(" {i}"),
        }
    }

    fn var_label(&self, j: usize) -> String {
        match self.nlp.variable_name(j) {
            Some(name) => format!(" {j} `{name}`"),
            None => format!(" {j}"),
        }
    }
}

impl<P: Nlp> ScaledProblem for Evaluator<'_, P> {
    fn objective(&mut self, z: &[f64]) -> Result<f64, SqpError> {
        Evaluator::objective(self, z)
    }
    fn gradient(&mut self, z: &[f64], out: &mut [f64]) -> Result<(), SqpError> {
        Evaluator::gradient(self, z, out)
    }
    fn constraints(&mut self, z: &[f64], out: &mut [f64]) -> Result<(), SqpError> {
        Evaluator::constraints(self, z, out)
    }
    fn jacobian(&mut self, z: &[f64], out: &mut [f64]) -> Result<(), SqpError> {
        Evaluator::jacobian(self, z, out)
    }
    fn set_iteration(&mut self, iteration: usize) {
        self.iteration = iteration;
    }
}
