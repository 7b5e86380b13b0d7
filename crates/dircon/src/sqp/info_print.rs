//! The iteration table and the summary, IPOPT-like.  Printing only: the
//! numbers come from `info.rs` records and the solution.
//!
//! Columns: `iter`, `objective` (unscaled), `inf_pr` and `inf_du` (scaled
//! primal and dual infeasibility), `compl`, `|d|` (step taken), `alpha`,
//! `ls` (merit decision: `f` full step, `s` second-order correction, `b`
//! backtracked, with the number of backtracks), `src` (step source: `q`
//! Clarabel QP, `e` elastic QP, `k` equality-QP shortcut), `lg(rg)`
//! (log10 of the Hessian shift, `-` for none), `penalty`, `qp_it`
//! (Clarabel iterations), `qp_ms` (subproblem time).

use std::io::{self, Write};

use super::info::{IterationRecord, StepSource};
use super::solution::SqpSolution;

/// Problem and QP sizes for the banner.
pub(crate) struct Banner {
    pub n: usize,
    pub m: usize,
    pub nnz_jac: usize,
    pub nnz_hess: usize,
    pub exact_hessian: bool,
    pub qp_rows: usize,
    pub qp_nnz_a: usize,
    pub qp_nnz_p: usize,
}

pub(crate) fn print_banner(out: &mut dyn Write, b: &Banner) -> io::Result<()> {
    writeln!(out, "SQP (Clarabel QP subproblems, faer linear algebra)")?;
    writeln!(
        out,
        "  variables {:>8}   constraints {:>8}   Jacobian nnz {:>9}   Hessian nnz {:>9} ({})",
        b.n,
        b.m,
        b.nnz_jac,
        b.nnz_hess,
        if b.exact_hessian { "exact" } else { "BFGS" }
    )?;
    writeln!(
        out,
        "  QP rows {:>10}   A nnz {:>9}   P nnz {:>9}",
        b.qp_rows, b.qp_nnz_a, b.qp_nnz_p
    )?;
    writeln!(
        out,
        "iter      objective   inf_pr   inf_du    compl      |d|    alpha  ls src lg(rg)  penalty qp_it  qp_ms"
    )
}

/// `x` in C's `%.*e` style (`1.2345e+01`), which lines up in columns.
fn sci(x: f64, precision: usize) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let s = format!("{x:.precision$e}");
    match s.split_once('e') {
        Some((mantissa, exp)) => {
            let e: i32 = exp.parse().unwrap_or(0);
            format!("{mantissa}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
        }
        None => s,
    }
}

pub(crate) fn print_iteration(out: &mut dyn Write, r: &IterationRecord) -> io::Result<()> {
    if r.source == StepSource::None {
        return writeln!(
            out,
            "{:>4} {:>14} {:>8} {:>8} {:>8}        -        -   -  -      - {:>8}     -      -",
            r.iter,
            sci(r.objective, 7),
            sci(r.inf_pr, 2),
            sci(r.inf_du, 2),
            sci(r.complementarity, 2),
            sci(r.penalty, 1)
        );
    }
    let ls = if r.backtracks > 0 {
        format!("{}{}", r.decision.code(), r.backtracks.min(99))
    } else {
        r.decision.code().to_string()
    };
    let rg = if r.regularization > 0.0 {
        format!("{:>6.1}", r.regularization.log10())
    } else {
        "     -".to_string()
    };
    writeln!(
        out,
        "{:>4} {:>14} {:>8} {:>8} {:>8} {:>8} {:>8} {:>3} {:>2} {} {:>8} {:>5} {:>6.1}",
        r.iter,
        sci(r.objective, 7),
        sci(r.inf_pr, 2),
        sci(r.inf_du, 2),
        sci(r.complementarity, 2),
        sci(r.step_norm, 2),
        sci(r.alpha, 2),
        ls,
        r.source.code(),
        rg,
        sci(r.penalty, 1),
        r.qp_iterations,
        r.qp_seconds * 1e3
    )
}

pub(crate) fn print_message(out: &mut dyn Write, iter: usize, message: &str) -> io::Result<()> {
    writeln!(out, "     [{iter}] {message}")
}

pub(crate) fn print_summary(out: &mut dyn Write, s: &SqpSolution) -> io::Result<()> {
    let t = &s.timings;
    let c = &s.counters;
    writeln!(out)?;
    writeln!(
        out,
        "SQP status: {} after {} iterations",
        s.status, s.iterations
    )?;
    writeln!(
        out,
        "  objective {}   max violation {} (unscaled)   inf_du {}   compl {}",
        sci(s.objective, 10),
        sci(s.max_violation, 3),
        sci(s.dual_infeasibility, 3),
        sci(s.complementarity, 3)
    )?;
    writeln!(
        out,
        "  time {:.4} s: functions {:.4} s, QP build {:.4} s, Clarabel {:.4} s, faer {:.4} s",
        t.total, t.function_evaluation, t.qp_build, t.qp_solve, t.linear_algebra
    )?;
    writeln!(
        out,
        "  QP solves {} (elastic {}, feasibility {}), Clarabel iterations {}, EQP steps {} (fallbacks {}), SOC {}/{}, KKT LDL^T {}",
        c.qp_solves,
        c.elastic_solves,
        c.feasibility_solves,
        c.qp_iterations,
        c.eqp_steps,
        c.eqp_fallbacks,
        c.soc_accepted,
        c.soc_tried,
        c.kkt_factorizations
    )?;
    writeln!(
        out,
        "  evaluations: f {}, grad {}, c {}, J {}, H {}; start projection steps {}",
        c.objective, c.gradient, c.constraints, c.jacobian, c.hessian, c.projection_steps
    )?;
    if let Some(report) = &s.infeasibility {
        write!(out, "{report}")?;
    }
    Ok(())
}

/// The iteration log: keeps every record, prints what the verbosity asks.
pub(crate) struct Recorder<'w> {
    pub history: Vec<IterationRecord>,
    verbosity: super::settings::Verbosity,
    out: &'w mut dyn Write,
}

impl<'w> Recorder<'w> {
    pub fn new(verbosity: super::settings::Verbosity, out: &'w mut dyn Write) -> Self {
        Self {
            history: Vec::new(),
            verbosity,
            out,
        }
    }

    pub fn banner(&mut self, banner: &Banner) {
        if self.verbosity >= super::settings::Verbosity::Iterations {
            let _ = print_banner(self.out, banner);
        }
    }

    pub fn summary(&mut self, solution: &SqpSolution) {
        if self.verbosity >= super::settings::Verbosity::Summary {
            let _ = print_summary(self.out, solution);
            let _ = self.out.flush();
        }
    }
}

impl super::core::traits::IterationLog for Recorder<'_> {
    fn record(&mut self, record: IterationRecord) {
        if self.verbosity >= super::settings::Verbosity::Iterations {
            let _ = print_iteration(self.out, &record);
        }
        self.history.push(record);
    }

    fn message(&mut self, iteration: usize, text: &str) {
        if self.verbosity >= super::settings::Verbosity::Detailed {
            let _ = print_message(self.out, iteration, text);
        }
    }
}
