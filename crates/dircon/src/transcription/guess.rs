//! Initial guesses: straight-line interpolation between two poses, a
//! user's motion with its inputs and forces by inverse dynamics, and a
//! seeded random perturbation of a guess (the paper started from
//! normalised random trajectories).

use super::point::{PointEval, PointForce};
use super::problem::Dircon;
use nalgebra::DMatrix;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

impl Dircon {
    /// A guess whose configuration moves in a straight line from `q_start`
    /// to `q_end` over the whole sequence (time steps at the middle of their
    /// bounds), velocities from that motion, zero accelerations and inputs,
    /// normal forces sharing the weight, extras at their initial values.
    pub fn interpolated_guess(&self, q_start: &[f64], q_end: &[f64]) -> Vec<f64> {
        let l = &self.layout;
        let mut z = vec![0.0; l.n];
        let hs: Vec<f64> = self
            .spec
            .modes
            .iter()
            .map(|m| 0.5 * (m.h_min + m.h_max))
            .collect();
        let total: f64 = self
            .spec
            .modes
            .iter()
            .zip(&hs)
            .map(|(m, h)| (m.knots - 1) as f64 * h)
            .sum();
        let weight = self.model.total_mass() * 9.81;
        let mut t = 0.0;
        for (m, ks) in l.knots.iter().enumerate() {
            z[l.h[m]] = hs[m] / l.h_ref[m];
            let normals = self.normal_slots(m);
            for (k, kv) in ks.iter().enumerate() {
                let s = if total > 0.0 { t / total } else { 0.0 };
                for i in 0..l.nv {
                    z[kv.q + i] = q_start[i] + s * (q_end[i] - q_start[i]);
                    z[kv.v + i] = (q_end[i] - q_start[i]) / total.max(1e-9);
                }
                for &slot in &normals {
                    z[kv.lambda + slot] = weight / normals.len() as f64;
                }
                if k + 1 < ks.len() {
                    let iv = &l.intervals[m][k];
                    for &slot in &normals {
                        z[iv.lambda_bar + slot] = weight / normals.len() as f64;
                    }
                    t += hs[m];
                }
            }
        }
        for (e, (_, idx)) in self.spec.extra_variables.iter().zip(&l.extras) {
            z[*idx] = e.initial;
        }
        self.project(&mut z);
        z
    }

    /// A guess from a user's trajectory: `state(t)` gives the configuration
    /// and velocity at time `t` (the time steps at the middle of their
    /// bounds set the knot times); accelerations by differences of the
    /// velocities, inputs and contact forces by inverse dynamics (see
    /// [`Dircon::fill_inverse_dynamics`]).
    pub fn guess_from_trajectory(&self, state: impl Fn(f64) -> (Vec<f64>, Vec<f64>)) -> Vec<f64> {
        let l = &self.layout;
        let mut z = self.interpolated_guess(&state(0.0).0, &state(0.0).0);
        let mut start = 0.0;
        for (m, ks) in l.knots.iter().enumerate() {
            let h = z[l.h[m]] * l.h_ref[m];
            for (k, kv) in ks.iter().enumerate() {
                let t = start + h * k as f64;
                let (q, v) = state(t);
                let (_, v_next) = state(t + 1e-4);
                for i in 0..l.nv {
                    if !(m > 0 && k == 0) {
                        z[kv.q + i] = q[i];
                    }
                    z[kv.v + i] = v[i];
                    z[kv.a + i] = (v_next[i] - v[i]) / 1e-4;
                }
            }
            start += h * (ks.len() - 1) as f64;
        }
        self.fill_inverse_dynamics(&mut z);
        self.project(&mut z);
        z
    }

    /// Sets every knot's inputs and contact forces to the least-squares
    /// solution of its dynamics `B u + J^T lambda = RNEA(q, v, a)` (exact
    /// when the columns span the rows, as for a planar biped on one flat
    /// foot: three base rows fix the three force components, the joint rows
    /// the torques), the collocation-point forces to the mean of their
    /// knots', the velocity corrections and impulses to zero. A guess whose
    /// dynamics already hold makes the first SQP step a correction, not a
    /// leap (from zero inputs and shared normal forces, the first step on
    /// the biped's gait was 470 long and the QPs failed after it).
    pub fn fill_inverse_dynamics(&self, z: &mut [f64]) {
        let l = &self.layout;
        let nv = l.nv;
        let mut ev = PointEval::<f64>::new(&self.model, &self.point_frames)
            .expect("the problem's frames were checked when it was built");
        for (m, ks) in l.knots.iter().enumerate() {
            let slots = &l.slots[m];
            let cols = l.nu + slots.len();
            for kv in ks {
                let (q, v, a) = (
                    &z[kv.q..kv.q + nv],
                    &z[kv.v..kv.v + nv],
                    &z[kv.a..kv.a + nv],
                );
                // Zero forces at the slots' points: the dynamics without
                // contact, and the points' Jacobians.
                let at_points: Vec<PointForce<f64>> = slots
                    .iter()
                    .map(|s| PointForce {
                        point: s.point_slot,
                        axis: s.axis.index(),
                        value: 0.0,
                    })
                    .collect();
                if ev.eval(q, v, a, &at_points, &[], true).is_err() {
                    continue; // a non-finite guess: leave it to the solver's checks
                }
                let mut basis = DMatrix::zeros(nv, cols);
                for (j, &c) in self.actuated_v.iter().enumerate() {
                    basis[(c, j)] = 1.0;
                }
                for (s, slot) in slots.iter().enumerate() {
                    let jac = &ev.points[slot.point_slot].jacobian;
                    for c in 0..nv {
                        basis[(c, l.nu + s)] = jac[(slot.axis.index(), c)];
                    }
                }
                // Normal equations with a whisper of damping: unique even
                // when the columns are dependent.
                let mut normal = basis.transpose() * &basis;
                for i in 0..cols {
                    normal[(i, i)] += 1e-9;
                }
                let rhs = basis.transpose() * &ev.dynamics;
                let Some(x) = normal.cholesky().map(|c| c.solve(&rhs)) else {
                    continue;
                };
                z[kv.u..kv.u + l.nu].copy_from_slice(&x.as_slice()[..l.nu]);
                z[kv.lambda..kv.lambda + slots.len()].copy_from_slice(&x.as_slice()[l.nu..]);
            }
            for (k, iv) in l.intervals[m].iter().enumerate() {
                let (a, b) = (ks[k].lambda, ks[k + 1].lambda);
                for s in 0..slots.len() {
                    z[iv.lambda_bar + s] = 0.5 * (z[a + s] + z[b + s]);
                    z[iv.gamma + s] = 0.0;
                }
            }
        }
        for (t, &imp) in l.impulse.iter().enumerate() {
            z[imp..imp + l.slots[t + 1].len()].fill(0.0);
        }
    }

    /// The force components that are normal forces, in mode `m`.
    fn normal_slots(&self, m: usize) -> Vec<usize> {
        let mode = &self.spec.modes[m];
        self.layout.slots[m]
            .iter()
            .enumerate()
            .filter(|(_, s)| s.axis == mode.contacts[s.contact].normal)
            .map(|(k, _)| k)
            .collect()
    }

    /// Adds seeded uniform noise of relative size `scale` to the
    /// configurations, velocities and inputs of `z` (scaled by each
    /// variable's range where it is finite), then projects onto the bounds.
    pub fn perturb(&self, z: &mut [f64], seed: u64, scale: f64) {
        let mut rng = StdRng::seed_from_u64(seed);
        let l = &self.layout;
        for ks in &l.knots {
            for kv in ks {
                for i in (kv.q..kv.q + l.nv)
                    .chain(kv.v..kv.v + l.nv)
                    .chain(kv.u..kv.u + l.nu)
                {
                    let range = self.upper[i] - self.lower[i];
                    let width = if range.is_finite() {
                        range.min(2.0)
                    } else {
                        0.2
                    };
                    z[i] += scale * width * rng.random_range(-0.5..0.5);
                }
            }
        }
        self.project(z);
    }

    /// Clamps `z` into the variable bounds.
    pub fn project(&self, z: &mut [f64]) {
        for (i, x) in z.iter_mut().enumerate() {
            *x = x.clamp(self.lower[i], self.upper[i]);
        }
    }
}
