//! The paper's gaits planned end to end (issue 8): the symmetric gait
//! meets every constraint of the paper on the solution itself, the
//! baseline is less symmetric, an impossible configuration ends infeasible
//! with its violated families named, and a bad configuration names its
//! line. Each gait is planned once per test binary.

use dircon::gait::{GaitConfig, GaitKind, GaitProblem};
use dircon::plan::{DEFAULT_URDF, PlanOptions, PlannedGait, output, plan};
use dircon::transcription::Var;
use std::sync::OnceLock;

fn planned(kind: GaitKind) -> &'static PlannedGait {
    static SYMMETRIC: OnceLock<PlannedGait> = OnceLock::new();
    static BASELINE: OnceLock<PlannedGait> = OnceLock::new();
    let cell = match kind {
        GaitKind::Symmetric => &SYMMETRIC,
        GaitKind::Baseline => &BASELINE,
    };
    cell.get_or_init(|| {
        let options = PlanOptions {
            kind,
            ..PlanOptions::default()
        };
        plan(DEFAULT_URDF, &options).expect("the default gait can be attempted")
    })
}

fn value(p: &PlannedGait, var: Var) -> f64 {
    p.z()[p
        .problem()
        .var_index(&var)
        .expect("a variable of the problem")]
}

fn q(p: &PlannedGait, mode: usize, knot: usize, name: &str) -> f64 {
    let i = p.model.joints[p.model.joint_id(name).unwrap()].idx_q;
    value(
        p,
        Var::Q {
            mode,
            knot,
            index: i,
        },
    )
}

fn v(p: &PlannedGait, mode: usize, knot: usize, name: &str) -> f64 {
    let i = p.model.joints[p.model.joint_id(name).unwrap()].idx_v;
    value(
        p,
        Var::V {
            mode,
            knot,
            index: i,
        },
    )
}

fn extra(p: &PlannedGait, name: &str) -> f64 {
    value(p, Var::Extra(name.into()))
}

#[test]
fn the_symmetric_gait_meets_every_constraint_of_the_paper() {
    let p = planned(GaitKind::Symmetric);
    let s = &p.summary;
    assert!(
        s.converged,
        "status {}: {:?}",
        s.status, s.violated_families
    );
    assert!(s.dual_infeasibility <= 1e-6 && s.complementarity <= 1e-6);
    // Every row and bound, evaluated afresh on the solution.
    assert!(s.max_violation <= 1e-6, "{:?}", s.violated_families);
    let tol = 1e-6;
    let c = &p.gait.config;
    // Footholds: x1 - x0 = (0.5 + s)(x2 - x0), |s| <= 0.05.
    let (x0, x1, x2, slack) = (
        extra(p, "x0"),
        extra(p, "x1"),
        extra(p, "x2"),
        extra(p, "slack"),
    );
    assert!((x1 - x0 - (0.5 + slack) * (x2 - x0)).abs() <= tol);
    assert!(slack.abs() <= c.slack_bound + tol);
    // Durations: mode 1 = modes 0 + 2 = H / 2.
    let d = |m: usize| p.trajectory.modes[m].end() - p.trajectory.modes[m].start;
    assert!((d(1) - 0.5 * c.period_s).abs() <= tol);
    assert!((d(0) + d(2) - d(1)).abs() <= tol);
    // State exchange at the ends of modes 0 and 1, every leg joint (the
    // ankle angles are implied by the flat feet, not declared: they must
    // hold all the same).
    let [n0, n1, n2] = c.knots;
    for j in ["hip_pitch", "knee", "ankle"] {
        for (a, b) in [("left", "right"), ("right", "left")] {
            let (ja, jb) = (format!("{a}_{j}"), format!("{b}_{j}"));
            assert!(
                (q(p, 0, n0 - 1, &ja) - q(p, 1, n1 - 1, &jb)).abs() <= tol,
                "q {ja}"
            );
            assert!(
                (v(p, 0, n0 - 1, &ja) - v(p, 1, n1 - 1, &jb)).abs() <= tol,
                "v {ja}"
            );
        }
    }
    // Periodicity: the final state is the initial one, the base a stride
    // ahead (the base rows are implied by the feet and joints, not
    // declared: they must hold all the same).
    for name in p.model.velocity_names() {
        let shift = if name == "base_x" { c.stride_m } else { 0.0 };
        let i = p.model.joints[p.model.joint_id(&name).unwrap()].idx_q;
        let first = value(
            p,
            Var::Q {
                mode: 0,
                knot: 0,
                index: i,
            },
        );
        let last = value(
            p,
            Var::Q {
                mode: 2,
                knot: n2 - 1,
                index: i,
            },
        );
        assert!((last - first - shift).abs() <= tol, "periodic q {name}");
        let first = value(
            p,
            Var::V {
                mode: 0,
                knot: 0,
                index: i,
            },
        );
        let last = value(
            p,
            Var::V {
                mode: 2,
                knot: n2 - 1,
                index: i,
            },
        );
        assert!((last - first).abs() <= tol, "periodic v {name}");
    }
    // What symmetry buys: equal steps and supports.
    let steps = &s.step_length_m;
    assert!((steps.left - steps.right).abs() <= 0.05 * steps.left.max(steps.right));
    assert!((s.support_duration_s.left - s.support_duration_s.right).abs() <= tol);
    assert!(s.peak_torque_nm.overall <= c.torque_limit_nm + tol);
}

#[test]
fn the_baseline_converges_and_is_less_symmetric() {
    let b = planned(GaitKind::Baseline);
    assert!(b.summary.converged, "baseline: {}", b.summary.status);
    let sym = planned(GaitKind::Symmetric)
        .summary
        .joint_symmetry_rms_rad
        .overall;
    let base = b.summary.joint_symmetry_rms_rad.overall;
    assert!(
        sym < 0.5 * base,
        "symmetric {sym} rad against baseline {base} rad"
    );
}

#[test]
fn the_trajectory_file_follows_the_conventions() {
    let p = planned(GaitKind::Symmetric);
    let csv = output::trajectory_csv(p);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header[..7],
        [
            "t",
            "base_x",
            "base_z",
            "base_pitch",
            "base_vx",
            "base_vz",
            "base_pitch_rate"
        ]
    );
    for j in &p.gait.spec.actuated {
        for s in ["q", "v", "tau"] {
            assert!(header.contains(&format!("{j}_{s}").as_str()), "{j}_{s}");
        }
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.iter().all(|r| r.len() == header.len()));
    // 100 Hz over the whole cycle, both ends.
    assert_eq!(rows.len(), 73);
    for (k, r) in rows.iter().enumerate() {
        assert!((r[0] - 0.01 * k as f64).abs() < 1e-9);
    }
    // The torques by first-order hold equal the knot inputs at the knots.
    let knot = &p.trajectory.modes[0].knots[0];
    let tau = header.iter().position(|h| *h == "left_knee_tau").unwrap();
    let j = p
        .gait
        .spec
        .actuated
        .iter()
        .position(|n| n == "left_knee")
        .unwrap();
    assert!((rows[0][tau] - knot.u[j]).abs() < 1e-8);
}

/// Plans `config` (at most 150 iterations) and checks that it ends
/// infeasible, naming the families that stay violated; returns the
/// iterations it took.
fn assert_infeasible(config: GaitConfig) -> usize {
    let options = PlanOptions {
        config,
        max_iter: 150,
        ..PlanOptions::default()
    };
    let p = plan(DEFAULT_URDF, &options).unwrap();
    assert!(!p.summary.converged);
    assert_eq!(
        p.summary.status, "infeasible",
        "after {} iterations: {:?}",
        p.summary.iterations, p.summary.violated_families
    );
    assert!(!p.summary.violated_families.is_empty());
    p.summary.iterations
}

#[test]
fn an_impossible_stride_ends_infeasible_and_names_what_stays_violated() {
    // 2 m in 0.72 s, with legs 0.8 m long. Every step after the second is
    // an elastic one; with the objective's curvature alone in their QPs
    // (the adaptive curvature's first stage) it took 49 iterations to tell,
    // with the constraints' projected curvature back in them 24.
    let iterations = assert_infeasible(GaitConfig {
        stride_m: 2.0,
        ..GaitConfig::default()
    });
    assert!(iterations <= 30, "{iterations} iterations");
}

#[test]
fn a_one_newton_metre_torque_limit_ends_infeasible() {
    // The legs cannot carry the robot on 1 N m: every linearisation is
    // inconsistent and the violation stalls near 1 after some forty elastic
    // steps (before the stall was judged in windows, the solve ran to its
    // iteration limit, 424 iterations and over two minutes).
    assert_infeasible(GaitConfig {
        torque_limit_nm: 1.0,
        ..GaitConfig::default()
    });
}

#[test]
fn the_iteration_limit_holds_for_the_whole_solve() {
    // Four iterations are far too few for the gait; the adaptive stage
    // stops at the limit, and the polishing stage after it (which used to
    // get four more) has none left.
    let options = PlanOptions {
        max_iter: 4,
        ..PlanOptions::default()
    };
    let p = plan(DEFAULT_URDF, &options).unwrap();
    assert_eq!(p.summary.status, "iteration_limit");
    assert_eq!(p.summary.iterations, 4);
}

#[test]
fn the_first_shortcut_step_starts_from_the_qp_steps_shift() {
    // The default gait's first step is Clarabel's, on a Hessian shifted by
    // `delta I`; the shortcut's first step then needs a shift too. Started
    // from the QP's, it factors once; started from zero it factored four
    // times (0, 1e-4, 1e-2, then the QP's 1).
    use dircon::sqp::StepSource;
    let p = planned(GaitKind::Symmetric);
    let history: Vec<_> = p.result.stages().flat_map(|s| &s.history).collect();
    let qp = history
        .iter()
        .position(|r| r.source == StepSource::Qp)
        .expect("a Clarabel step");
    let (qp, next) = (history[qp], history[qp + 1]);
    assert!(qp.regularization > 0.0, "{qp:?}");
    assert_eq!(next.source, StepSource::Eqp, "{next:?}");
    assert_eq!(next.shift_trials, 1, "{next:?}");
    assert_eq!(next.regularization, qp.regularization);
}

#[test]
fn a_solve_that_misses_its_active_rows_still_corrects_the_guess() {
    // The first two shortcut steps' first solves miss their active rows
    // on the loose row regularisation. Corrected from those solves, with
    // the tight factorisation kept for the corrected guess, the gait
    // takes 13 LDL^T of the KKT matrix in all; solved again on a tight
    // factor of the same guess first, it took 15, to the same 11
    // iterations (2026-12-24). One more is left to rounding on another
    // processor.
    let p = planned(GaitKind::Symmetric);
    let counters = &p.result.solution.counters;
    assert!(
        counters.kkt_factorizations <= 14,
        "{} LDL^T of the KKT matrix",
        counters.kkt_factorizations
    );
}

#[test]
fn a_bad_configuration_names_its_line() {
    let e = GaitConfig::from_toml("stride_m = 0.2\nbogus = 1\n").unwrap_err();
    assert!(e.contains("line 2") && e.contains("bogus"), "{e}");
    let e = GaitConfig::from_toml("stride_m = 0.2\nperiod_s = \"long\"\n").unwrap_err();
    assert!(e.contains("line 2"), "{e}");
    let e = GaitConfig::from_toml("stride_m = -1\n").unwrap_err();
    assert!(e.contains("stride_m"), "{e}");
    let model = dircon::gait::planar_model(DEFAULT_URDF).unwrap();
    let cfg = GaitConfig {
        knots: [2, 20, 10],
        ..GaitConfig::default()
    };
    assert!(GaitProblem::new(&model, GaitKind::Symmetric, cfg).is_err());
}

/// Issue 4: the figures, the animation and the MCAP log of a planned gait.
#[test]
fn the_plan_is_drawn_and_logged() {
    let p = planned(GaitKind::Symmetric);
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("plan_visuals");
    let _ = std::fs::remove_dir_all(&dir);
    let files = dircon::plan::visuals::write_visuals(p, &dir).unwrap();
    for figure in [
        viz::Figure::Joints,
        viz::Figure::Symmetry,
        viz::Figure::Forces,
        viz::Figure::Base,
        viz::Figure::Swing,
        viz::Figure::KeyFrames,
    ] {
        let (w, h) = figure.size(1);
        let png = dir.join("plots").join(format!("{}.png", figure.stem()));
        assert!(files.contains(&png), "{}", png.display());
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (w, h), "{}", png.display());
        // Drawn: many pixels differ from the background (the first pixel).
        let px = info.line_size / info.width as usize;
        let pixels: Vec<&[u8]> = buf[..info.buffer_size()].chunks(px).collect();
        let drawn = pixels.iter().filter(|c| **c != pixels[0]).count();
        assert!(
            drawn > (w * h / 50) as usize,
            "{}: {drawn} drawn pixels",
            png.display()
        );
        let svg = std::fs::read_to_string(png.with_extension("svg")).unwrap();
        assert!(svg.contains("<svg") && svg.contains(&format!("width=\"{w}\"")));
        assert!(svg.matches("<polyline").count() + svg.matches("<path").count() > 3);
    }
    let gif = std::fs::read(dir.join("walk.gif")).unwrap();
    assert!(gif.starts_with(b"GIF89a") && gif.len() > 10_000);
    // The log: every topic with its schema, one sample per 10 ms over the
    // cycles.
    let buf = std::fs::read(dir.join("plan.mcap")).unwrap();
    let mut counts = std::collections::BTreeMap::<String, (String, usize)>::new();
    for m in mcap::MessageStream::new(&buf).unwrap() {
        let m = m.unwrap();
        let schema = m.channel.schema.as_ref().unwrap().name.clone();
        counts
            .entry(m.channel.topic.clone())
            .or_insert((schema, 0))
            .1 += 1;
    }
    let samples = dircon::plan::visuals::CYCLES * (output::sample_times(0.72).len() - 1) + 1;
    assert_eq!(counts["/robot_description"].1, 1);
    for (topic, schema) in [
        ("/tf", "foxglove.FrameTransforms"),
        ("/joint_states", "foxglove.JointStates"),
        ("/contact_forces", "gaitlog.ContactForces"),
    ] {
        assert_eq!(counts[topic], (schema.to_string(), samples), "{topic}");
    }
    assert!(counts["/events"].1 >= 3);
}
