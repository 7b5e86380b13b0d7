//! One full evaluation of the constraints and their Jacobian, and of the
//! Hessian of the Lagrangian, for the 38-knot biped gait problem (the
//! default symmetric gait's shape). `cargo bench -p dircon --bench dircon_eval`.

use criterion::{Criterion, criterion_group, criterion_main};
use dircon::gait::{GaitConfig, GaitKind, GaitProblem, planar_model};
use dircon::sqp::Nlp;
use dircon::transcription::{Curvature, Dircon, DirconNlp};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let urdf = include_str!("../../../models/biped.urdf");
    let model = planar_model(urdf).unwrap();
    let gp = GaitProblem::new(&model, GaitKind::Symmetric, GaitConfig::default()).unwrap();
    let problem = Dircon::new(&model, gp.spec).unwrap();
    let mut end = gp.standing.clone();
    end[0] += 0.2;
    let za = problem.interpolated_guess(&gp.standing, &end);
    let mut zb = za.clone();
    problem.perturb(&mut zb, 1, 0.1);
    let mut nlp = DirconNlp::new(problem);
    nlp.curvature = Curvature::Exact;
    let (m, nj) = (nlp.num_constraints(), nlp.jacobian_structure().len());
    let nh = nlp.hessian_structure().unwrap().len();
    println!(
        "gait problem: {} variables, {m} rows, {nj} Jacobian and {nh} Hessian entries",
        nlp.num_variables()
    );
    let mut cv = vec![0.0; m];
    let mut jv = vec![0.0; nj];
    let mut hv = vec![0.0; nh];
    let mu = vec![0.5; m];
    let mut flip = false;
    c.bench_function("gait38/constraints_and_jacobian", |b| {
        b.iter(|| {
            // Alternate points so that no evaluation is served from cache.
            flip = !flip;
            let z = if flip { &za } else { &zb };
            nlp.constraints(z, &mut cv);
            nlp.jacobian_values(z, &mut jv);
            black_box(jv[0])
        })
    });
    c.bench_function("gait38/hessian_of_lagrangian", |b| {
        b.iter(|| {
            nlp.hessian_values(&za, 1.0, &mu, &mut hv);
            black_box(hv[0])
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
