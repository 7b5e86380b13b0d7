//! Every constraint family checked on the solution itself, not trusted
//! from the solver's status: the rows evaluated afresh at the solution and
//! the variable bounds (joint ranges, speed and torque limits), each
//! family's largest violation by name (`dynamics`, `collocation`,
//! `exchange_q`, `bounds.u`, ...).

use crate::sqp::Nlp;
use crate::transcription::DirconNlp;
use std::collections::BTreeMap;

/// The family of a row or variable name: up to the first `[` or `.`.
fn family(name: &str) -> &str {
    let end = name.find(['[', '.']).unwrap_or(name.len());
    &name[..end]
}

/// Largest violation per family at `z` (zero for a family that holds).
pub fn violations_by_family(nlp: &mut DirconNlp, z: &[f64]) -> BTreeMap<String, f64> {
    let m = nlp.num_constraints();
    let (mut c, mut lo, mut hi) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    nlp.constraints(z, &mut c);
    nlp.constraint_bounds(&mut lo, &mut hi);
    let mut out: BTreeMap<String, f64> = BTreeMap::new();
    let mut record = |name: String, value: f64, lo: f64, hi: f64| {
        let violation = (lo - value).max(value - hi).max(0.0);
        let violation = if violation.is_nan() {
            f64::INFINITY
        } else {
            violation
        };
        let e = out.entry(name).or_insert(0.0);
        *e = e.max(violation);
    };
    for i in 0..m {
        let name = nlp.constraint_name(i).unwrap_or_default();
        record(family(&name).to_string(), c[i], lo[i], hi[i]);
    }
    let p = &nlp.problem;
    for (j, &x) in z.iter().enumerate() {
        let name = p.variable_name(j);
        record(
            format!("bounds.{}", family(&name)),
            x,
            p.lower[j],
            p.upper[j],
        );
    }
    out
}

/// The families violated by more than `tol`, worst first.
pub fn violated(families: &BTreeMap<String, f64>, tol: f64) -> Vec<(String, f64)> {
    let mut v: Vec<(String, f64)> = families
        .iter()
        .filter(|(_, x)| **x > tol)
        .map(|(n, &x)| (n.clone(), x))
        .collect();
    v.sort_by(|a, b| b.1.total_cmp(&a.1));
    v
}
