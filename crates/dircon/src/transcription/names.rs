//! Human-readable names of the decision variables, for reports.

use super::problem::Dircon;

impl Dircon {
    /// The name of variable `j`, e.g. `q[mode 1][knot 3].left_knee`.
    pub fn variable_name(&self, j: usize) -> String {
        let l = &self.layout;
        let names = self.model.velocity_names();
        let within = |start: usize, n: usize| j >= start && j < start + n;
        for (m, ks) in l.knots.iter().enumerate() {
            for (k, kv) in ks.iter().enumerate() {
                let tag = format!("[mode {m}][knot {k}]");
                if within(kv.q, l.nv) && !(m > 0 && k == 0) {
                    return format!("q{tag}.{}", names[j - kv.q]);
                }
                if within(kv.v, l.nv) {
                    return format!("v{tag}.{}", names[j - kv.v]);
                }
                if within(kv.a, l.nv) {
                    return format!("a{tag}.{}", names[j - kv.a]);
                }
                if within(kv.u, l.nu) {
                    return format!("u{tag}.{}", self.spec.actuated[j - kv.u]);
                }
                if within(kv.lambda, l.slots[m].len()) {
                    return format!("lambda{tag}[{}]", j - kv.lambda);
                }
            }
            for (i, iv) in l.intervals[m].iter().enumerate() {
                let n = l.slots[m].len();
                if within(iv.lambda_bar, n) {
                    return format!("lambda_bar[mode {m}][interval {i}][{}]", j - iv.lambda_bar);
                }
                if within(iv.gamma, n) {
                    return format!("gamma[mode {m}][interval {i}][{}]", j - iv.gamma);
                }
            }
            if j == l.h[m] {
                return format!("h_ratio[mode {m}]");
            }
            if m > 0 && within(l.impulse[m - 1], l.slots[m].len()) {
                return format!("impulse[transition {}][{}]", m - 1, j - l.impulse[m - 1]);
            }
        }
        l.extras
            .iter()
            .find(|(_, i)| *i == j)
            .map(|(n, _)| n.clone())
            .unwrap_or_else(|| format!("z[{j}]"))
    }
}
