//! Plans the default symmetric gait (or `baseline`) from the straight-line
//! guess with the iteration table; `cont` adds time-step continuation.
//! Work in progress: the default gait does not converge yet (see the
//! closing note of this change and issue 8).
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
    let gp = GaitProblem::new(&model, kind, GaitConfig::default()).unwrap();
    let problem = Dircon::new(&model, gp.spec.clone()).unwrap();
    let mut end = gp.standing.clone();
    end[0] += gp.config.stride_m;
    let z0 = problem.interpolated_guess(&gp.standing, &end);
    let mut nlp = DirconNlp::new(problem);
    let t = std::time::Instant::now();
    let rep = nlp.equality_rank_check(&z0, 1e-9);
    println!(
        "rank check {:.2}s: rows {} rank {} dependent {:?}",
        t.elapsed().as_secs_f64(),
        rep.equality_rows,
        rep.rank,
        rep.dependent
    );
    let settings = SqpSettings {
        verbosity: Verbosity::Iterations,
        max_iter: 150,
        ..SqpSettings::default()
    };
    let t = std::time::Instant::now();
    let out = solve(
        &mut nlp,
        &z0,
        settings,
        std::env::args().any(|a| a == "cont"),
    )
    .unwrap();
    println!(
        "{:?} {} iterations {:.3}s",
        out.solution.status,
        out.iterations(),
        t.elapsed().as_secs_f64()
    );
}
