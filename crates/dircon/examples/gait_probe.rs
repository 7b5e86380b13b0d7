//! A probe of the default symmetric gait (or `baseline`): plans it from the
//! walking guess with the iteration table (`cont` adds time-step
//! continuation). Environment:
//! - `PROBE_CONFIG=FILE.toml` reads a configuration;
//! - `PROBE_CURV=exact|obj|projected|ad<threshold>` picks the curvature
//!   (default: the solver's, adaptive; `PROBE_OBJ_ABOVE` sets the adaptive
//!   one's `objective_only_above`, otherwise the solver's default);
//! - `PROBE_SEED=N` perturbs the guess as `plan --seed N`;
//! - `PROBE_QP=faer` gives Clarabel faer's supernodal LDL^T;
//! - `PROBE_DETAIL=1` prints the solver's detailed log;
//! - `PROBE_GUESS=1` the guess's worst rows, `PROBE_RANK=1` the rank of its
//!   equality rows;
//! - `PROBE_MULT=1` the largest multipliers at the solution and the rank
//!   there;
//! - `PROBE_TIME=1` times the derivative evaluations (and stops),
//!   `PROBE_REPS=N` Hessian evaluations of it (default 5);
//! - `PROBE_TOL_LOOSE`, `PROBE_MAX_CORR`, `PROBE_SHIFT` set the solver's
//!   `qp.tol_loose`, `eqp.max_active_set_changes`, `eqp.shift_decrease`;
//! - `PROBE_SPARSE=1` checks the sparse Jacobian against central
//!   differences (and stops).
use dircon::gait::*;
use dircon::sqp::{SqpSettings, Verbosity};
use dircon::transcription::*;

fn main() {
    let urdf = include_str!("../../../models/biped.urdf");
    let model = planar_model(urdf).unwrap();
    let kind = if std::env::args().any(|a| a == "baseline") {
        GaitKind::Baseline
    } else {
        GaitKind::Symmetric
    };
    let config = match std::env::var("PROBE_CONFIG") {
        Ok(path) => GaitConfig::from_toml(&std::fs::read_to_string(path).unwrap()).unwrap(),
        Err(_) => GaitConfig::default(),
    };
    let gp = GaitProblem::new(&model, kind, config).unwrap();
    let problem = Dircon::new(&model, gp.spec.clone()).unwrap();
    let mut z0 = gp.walking_guess(&model, &problem).unwrap();
    if let Ok(seed) = std::env::var("PROBE_SEED") {
        problem.perturb(&mut z0, seed.parse().unwrap(), dircon::plan::SEED_SCALE);
    }
    let mut nlp = DirconNlp::new(problem);
    nlp.curvature = match std::env::var("PROBE_CURV").as_deref() {
        Ok("exact") => Curvature::Exact,
        Ok("obj") => Curvature::ObjectiveOnly,
        Ok(t) if t.starts_with("ad") => match Curvature::default() {
            Curvature::Adaptive {
                objective_only_above,
                ..
            } => Curvature::Adaptive {
                threshold: t[2..].parse().unwrap(),
                objective_only_above,
            },
            other => other,
        },
        Ok("projected") => Curvature::BlockProjected,
        _ => Curvature::default(),
    };
    if let (
        Curvature::Adaptive {
            objective_only_above,
            ..
        },
        Ok(v),
    ) = (&mut nlp.curvature, std::env::var("PROBE_OBJ_ABOVE"))
    {
        *objective_only_above = v.parse().unwrap();
    }
    if std::env::var("PROBE_SPARSE").is_ok() {
        use dircon::sqp::Nlp;
        let m = nlp.num_constraints();
        let st = nlp.jacobian_structure();
        let mut jv = vec![0.0; st.len()];
        nlp.jacobian_values(&z0, &mut jv);
        let mut dense = vec![vec![0.0; m]; z0.len()];
        for (&(r, c), &v) in st.iter().zip(&jv) {
            dense[c][r] += v;
        }
        let (mut cp, mut cm) = (vec![0.0; m], vec![0.0; m]);
        let mut worst = (0.0, 0, 0);
        for j in 0..z0.len() {
            let mut z = z0.clone();
            let e = 1e-6 * (1.0 + z0[j].abs());
            z[j] = z0[j] + e;
            nlp.constraints(&z, &mut cp);
            z[j] = z0[j] - e;
            nlp.constraints(&z, &mut cm);
            for r in 0..m {
                let fd = (cp[r] - cm[r]) / (2.0 * e);
                let err = (fd - dense[j][r]).abs() / (1.0 + fd.abs());
                if err > worst.0 {
                    worst = (err, r, j);
                }
            }
        }
        println!(
            "worst Jacobian error {:.3e} at row {} ({:?}) column {} ({})",
            worst.0,
            worst.1,
            nlp.constraint_name(worst.1),
            worst.2,
            nlp.problem.variable_name(worst.2)
        );
        return;
    }
    if std::env::var("PROBE_TIME").is_ok() {
        use dircon::sqp::Nlp;
        let m = nlp.num_constraints();
        let nh = nlp.hessian_structure().unwrap().len();
        let nj = nlp.jacobian_structure().len();
        let mu = vec![0.3; m];
        println!("Hessian entries {nh}, Jacobian entries {nj}");
        let mut hv = vec![0.0; nh];
        let mut jv = vec![0.0; nj];
        let mut c = vec![0.0; m];
        let mut z = z0.clone();
        for curv in [Curvature::Exact, Curvature::BlockProjected] {
            nlp.curvature = curv;
            let t = std::time::Instant::now();
            for r in 0..5 {
                z[0] += 1e-9 * r as f64;
                nlp.constraints(&z, &mut c);
                nlp.jacobian_values(&z, &mut jv);
            }
            let tj = t.elapsed().as_secs_f64() / 5.0;
            let t = std::time::Instant::now();
            let reps: usize = std::env::var("PROBE_REPS")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(5);
            for _ in 0..reps {
                nlp.hessian_values(&z, 1.0, &mu, &mut hv);
            }
            println!(
                "{curv:?}: c+J {:.1} ms, H {:.1} ms",
                1e3 * tj,
                1e3 * t.elapsed().as_secs_f64() / reps as f64
            );
        }
        return;
    }
    if std::env::var("PROBE_GUESS").is_ok() {
        use dircon::sqp::Nlp;
        let m = nlp.num_constraints();
        let (mut c, mut lo, mut hi) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
        nlp.constraints(&z0, &mut c);
        nlp.constraint_bounds(&mut lo, &mut hi);
        let mut names: Vec<String> = nlp
            .problem
            .blocks
            .iter()
            .flat_map(|b| b.row_names.clone())
            .collect();
        names.extend(nlp.problem.linear.iter().map(|l| l.name.clone()));
        let mut v: Vec<(f64, usize)> = (0..m)
            .map(|i| ((lo[i] - c[i]).max(c[i] - hi[i]).max(0.0), i))
            .collect();
        v.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (x, i) in v.iter().take(25) {
            println!("{x:10.3e} {} = {:.4}", names[*i], c[*i]);
        }
        for (j, x) in z0.iter().enumerate() {
            if x.abs() > 30.0 {
                println!("big {} = {x}", nlp.problem.variable_name(j));
            }
        }
    }
    if std::env::var("PROBE_RANK").is_ok() {
        let t = std::time::Instant::now();
        let rep = nlp.equality_rank_check(&z0, 1e-9);
        println!(
            "rank check {:.2}s: rows {} rank {} dependent {:?}",
            t.elapsed().as_secs_f64(),
            rep.equality_rows,
            rep.rank,
            rep.dependent
        );
    }
    let mut settings = SqpSettings {
        verbosity: if std::env::var("PROBE_DETAIL").is_ok() {
            Verbosity::Detailed
        } else {
            Verbosity::Iterations
        },
        max_iter: 150,
        least_squares_multipliers: false, // as `dircon plan`
        initial_projection_steps: 5,      // as `dircon plan`
        ..SqpSettings::default()
    };
    let number = |name: &str| std::env::var(name).ok().map(|v| v.parse().unwrap());
    if let Some(v) = number("PROBE_TOL_LOOSE") {
        settings.qp.tol_loose = v;
    }
    if let Some(v) = number("PROBE_MAX_CORR") {
        settings.eqp.max_active_set_changes = v as usize;
    }
    if let Some(v) = number("PROBE_PROJECT") {
        settings.initial_projection_steps = v as usize;
    }
    if let Some(v) = number("PROBE_SHIFT") {
        settings.eqp.shift_decrease = v;
    }
    if std::env::var("PROBE_QP").as_deref() == Ok("faer") {
        settings.qp.linear_solver = dircon::sqp::QpLinearSolver::Faer;
    }
    let t = std::time::Instant::now();
    let out = solve(
        &mut nlp,
        &z0,
        settings,
        std::env::args().any(|a| a == "cont"),
    )
    .unwrap();
    if std::env::var("PROBE_MULT").is_ok() {
        use dircon::sqp::Nlp;
        let sol = &out.solution;
        for (l, i) in largest(&sol.constraint_multipliers, 15) {
            println!("row {l:10.3e} {:?}", nlp.constraint_name(i));
        }
        for (l, j) in largest(&sol.bound_multipliers, 10) {
            println!("bound {l:10.3e} {}", nlp.problem.variable_name(j));
        }
        let rep = nlp.equality_rank_check(&sol.z, 1e-7);
        println!(
            "rank at the solution (1e-7): {} of {}, dependent {:?}",
            rep.rank, rep.equality_rows, rep.dependent
        );
    }
    println!(
        "{:?} {} iterations {:.3}s",
        out.solution.status,
        out.iterations(),
        t.elapsed().as_secs_f64()
    );
}

/// The `count` entries of `x` largest in magnitude, with their indices.
fn largest(x: &[f64], count: usize) -> Vec<(f64, usize)> {
    let mut v: Vec<(f64, usize)> = x.iter().enumerate().map(|(i, l)| (l.abs(), i)).collect();
    v.sort_by(|a, b| b.0.total_cmp(&a.0));
    v.truncate(count);
    v
}
