//! Initial guesses: straight-line interpolation between two poses, and a
//! seeded random perturbation of a guess (the paper started from
//! normalised random trajectories).

use super::problem::Dircon;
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
    /// velocities, inputs zero, normal forces sharing the weight.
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
        self.project(&mut z);
        z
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
