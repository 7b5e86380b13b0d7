//! Everything the constraints need at one point of the trajectory (a knot,
//! a collocation point, an impact), with exact first derivatives, generic
//! over the scalar.
//!
//! With `T = f64` it gives values and Jacobians. With `T` a vector dual
//! number seeded along `q` and `v`, the same code gives the derivatives of
//! those Jacobians: the Hessians of the constraints, exactly.

use dynamics::spatial::Scalar;
use dynamics::{
    Data, Model, PointKinematics, forward_kinematics, point_jacobian, point_kinematics,
    rnea_derivatives,
};
use nalgebra::{DMatrix, DVector, Vector3};

/// A force component applied at a registered point along a world axis.
#[derive(Clone, Copy, Debug)]
pub struct PointForce<T> {
    pub point: usize,
    pub axis: usize,
    pub value: T,
}

/// The evaluator and its outputs.
pub struct PointEval<T: Scalar> {
    pub model: Model<T>,
    /// The same model without gravity (impacts: `M(q) (v+ - v-)`).
    pub model_no_gravity: Model<T>,
    pub data: Data<T>,
    /// The registered points (contact and bounded frames).
    pub points: Vec<PointKinematics<T>>,
    /// `RNEA(q, v, a) - sum J_p^T f`.
    pub dynamics: DVector<T>,
    pub d_dynamics_dq: DMatrix<T>,
    pub d_dynamics_dv: DMatrix<T>,
    /// The mass matrix (the derivative with respect to `a`).
    pub mass: DMatrix<T>,
    /// `sum J_p^T gamma` and its derivative with respect to `q`.
    pub jt_gamma: DVector<T>,
    pub d_jt_gamma_dq: DMatrix<T>,
}

impl<T: Scalar> PointEval<T> {
    pub fn new(model: &Model, frames: &[usize]) -> dynamics::Result<Self> {
        let cast: Model<T> = model.cast();
        let mut ng = cast.clone();
        ng.gravity = dynamics::spatial::Motion::zero();
        let points = frames
            .iter()
            .map(|&f| PointKinematics::new(&cast, f))
            .collect::<dynamics::Result<Vec<_>>>()?;
        let nv = model.nv;
        Ok(Self {
            data: Data::new(&cast),
            model: cast,
            model_no_gravity: ng,
            points,
            dynamics: DVector::zeros(nv),
            d_dynamics_dq: DMatrix::zeros(nv, nv),
            d_dynamics_dv: DMatrix::zeros(nv, nv),
            mass: DMatrix::zeros(nv, nv),
            jt_gamma: DVector::zeros(nv),
            d_jt_gamma_dq: DMatrix::zeros(nv, nv),
        })
    }

    /// The kinematics of the listed points only, at `(q, v, a)`: with
    /// `second_order` their velocity, acceleration and derivatives (contact
    /// rows), otherwise their position and Jacobian (frame bounds). No
    /// dynamics: a fraction of the cost of [`PointEval::eval`].
    pub fn eval_points(
        &mut self,
        q: &[T],
        v: &[T],
        a: &[T],
        points: &[usize],
        second_order: bool,
    ) -> dynamics::Result<()> {
        forward_kinematics(&self.model, &mut self.data, q)?;
        for &p in points {
            let pk = &mut self.points[p];
            if second_order {
                point_kinematics(&self.model, &self.data, pk, v, a)?;
            } else {
                point_jacobian(&self.model, &self.data, pk)?;
            }
        }
        Ok(())
    }

    /// `d2 (mu . RNEA(q, v, a)) / dv2` into `self.data.velocity_hessian`:
    /// the same for every `v`, `a` and gravity.
    pub fn velocity_hessian(&mut self, q: &[T], mu: &[T]) -> dynamics::Result<()> {
        dynamics::rnea_velocity_hessian(&self.model, &mut self.data, q, mu)
    }

    /// Evaluates the dynamics at `(q, v, a)` with `forces` (entering as
    /// `- J^T f`) and velocity corrections `gamma` (as `J^T gamma`); the
    /// points they act at get their position and Jacobian.
    pub fn eval(
        &mut self,
        q: &[T],
        v: &[T],
        a: &[T],
        forces: &[PointForce<T>],
        gamma: &[PointForce<T>],
        gravity: bool,
    ) -> dynamics::Result<()> {
        let model = if gravity {
            &self.model
        } else {
            &self.model_no_gravity
        };
        rnea_derivatives(model, &mut self.data, q, v, a, None)?;
        // Once per point: a heel carries two force components.
        let mut seen: Vec<usize> = Vec::with_capacity(4);
        for p in forces.iter().chain(gamma).map(|f| f.point) {
            if !seen.contains(&p) {
                seen.push(p);
                point_jacobian(model, &self.data, &mut self.points[p])?;
            }
        }
        self.dynamics.copy_from(&self.data.tau);
        self.d_dynamics_dq.copy_from(&self.data.dtau_dq);
        self.d_dynamics_dv.copy_from(&self.data.dtau_dv);
        self.mass.copy_from(&self.data.dtau_da);
        let minus_one = -T::one();
        for f in forces {
            let pk = &self.points[f.point];
            let mut e = Vector3::zeros();
            e[f.axis] = f.value;
            for c in 0..self.dynamics.len() {
                self.dynamics[c] -= pk.jacobian[(f.axis, c)] * f.value;
            }
            pk.add_jt_force_derivative(&e, minus_one, &mut self.d_dynamics_dq);
        }
        self.jt_gamma.fill(T::zero());
        self.d_jt_gamma_dq.fill(T::zero());
        for g in gamma {
            let pk = &self.points[g.point];
            let mut e = Vector3::zeros();
            e[g.axis] = g.value;
            for c in 0..self.jt_gamma.len() {
                self.jt_gamma[c] += pk.jacobian[(g.axis, c)] * g.value;
            }
            pk.add_jt_force_derivative(&e, T::one(), &mut self.d_jt_gamma_dq);
        }
        Ok(())
    }
}
