//! The objective: the effort term `w h sum ||u||^2` (cubic, because the
//! time step is a variable) and a sum of squared affine residuals
//! `w (a^T z - b)^2` (smoothness, state costs, slack terms).

/// `weight * (sum coef * z - target)^2`; each variable appears once in
/// `terms` (see [`SquaredTerm::new`]).
#[derive(Clone, Debug)]
pub struct SquaredTerm {
    pub weight: f64,
    pub terms: Vec<(usize, f64)>,
    pub target: f64,
}

/// `weight * z[h] * sum z[u]^2` for one mode's knots (`z[h]` the time-step
/// ratio, `weight` including the nominal step).
#[derive(Clone, Debug)]
pub struct EffortTerm {
    pub weight: f64,
    pub h: usize,
    pub u: Vec<usize>,
}

#[derive(Clone, Debug, Default)]
pub struct Objective {
    pub effort: Vec<EffortTerm>,
    pub squares: Vec<SquaredTerm>,
}

impl SquaredTerm {
    /// Merges repeated variables so that the Hessian's pairs are distinct.
    pub fn new(weight: f64, terms: &[(usize, f64)], target: f64) -> Self {
        let mut merged: Vec<(usize, f64)> = Vec::new();
        for &(i, c) in terms {
            match merged.iter_mut().find(|(j, _)| *j == i) {
                Some(e) => e.1 += c,
                None => merged.push((i, c)),
            }
        }
        Self {
            weight,
            terms: merged,
            target,
        }
    }

    fn residual(&self, z: &[f64]) -> f64 {
        self.terms.iter().map(|&(i, c)| c * z[i]).sum::<f64>() - self.target
    }
}

impl Objective {
    pub fn value(&self, z: &[f64]) -> f64 {
        let e: f64 = self
            .effort
            .iter()
            .map(|t| t.weight * z[t.h] * t.u.iter().map(|&i| z[i] * z[i]).sum::<f64>())
            .sum();
        let s: f64 = self
            .squares
            .iter()
            .map(|t| t.weight * t.residual(z).powi(2))
            .sum();
        e + s
    }

    pub fn gradient(&self, z: &[f64], g: &mut [f64]) {
        g.fill(0.0);
        for t in &self.effort {
            let h = z[t.h];
            for &i in &t.u {
                g[i] += 2.0 * t.weight * h * z[i];
                g[t.h] += t.weight * z[i] * z[i];
            }
        }
        for t in &self.squares {
            let r = t.residual(z);
            for &(i, c) in &t.terms {
                g[i] += 2.0 * t.weight * r * c;
            }
        }
    }

    /// The Hessian's entries, in the order `hessian_values` writes them.
    pub fn hessian_structure(&self) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for t in &self.effort {
            for &i in &t.u {
                out.push((i, i));
                out.push((i, t.h));
            }
        }
        for t in &self.squares {
            for (a, &(i, _)) in t.terms.iter().enumerate() {
                for &(j, _) in &t.terms[a..] {
                    out.push((i, j));
                }
            }
        }
        out
    }

    /// Writes the values of [`Self::hessian_structure`]'s entries at the
    /// front of `out`; returns how many.
    pub fn hessian_values(&self, z: &[f64], factor: f64, out: &mut [f64]) -> usize {
        let mut k = 0;
        for t in &self.effort {
            for &i in &t.u {
                out[k] = factor * 2.0 * t.weight * z[t.h];
                out[k + 1] = factor * 2.0 * t.weight * z[i];
                k += 2;
            }
        }
        for t in &self.squares {
            for (a, &(_, ci)) in t.terms.iter().enumerate() {
                for &(_, cj) in &t.terms[a..] {
                    out[k] = factor * 2.0 * t.weight * ci * cj;
                    k += 1;
                }
            }
        }
        k
    }
}
