//! `dircon compare`: the symmetric gait against the original-DIRCON
//! baseline, side by side (the paper's Table 4, with the specific
//! resistance, step lengths and support durations).

use super::Failure;
use super::console::outln;
use super::plan::{PlanInputs, check_converged, write};
use clap::Args;
use dircon::gait::GaitKind;
use dircon::plan::Summary;
use serde_json::json;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct CompareArgs {
    #[command(flatten)]
    pub inputs: PlanInputs,
    /// Where the files go: the symmetric gait's in DIR, the baseline's in
    /// DIR/baseline, the comparison in DIR/compare.json.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Print the comparison as JSON on stdout (implies --quiet).
    #[arg(long)]
    pub json: bool,
}

/// The table's rows: label and how to print one summary's value.
type Row = (&'static str, fn(&Summary) -> String);

const ROWS: [Row; 10] = [
    ("status", |s| s.status.clone()),
    ("solving time (s)", |s| format!("{:.3}", s.solve_seconds)),
    ("SQP iterations", |s| s.iterations.to_string()),
    ("max joint input (N m)", |s| {
        format!("{:.3}", s.peak_torque_nm.overall)
    }),
    ("specific resistance", |s| {
        format!("{:.4}", s.specific_resistance)
    }),
    ("step length left (m)", |s| {
        format!("{:.4}", s.step_length_m.left)
    }),
    ("step length right (m)", |s| {
        format!("{:.4}", s.step_length_m.right)
    }),
    ("support left (s)", |s| {
        format!("{:.4}", s.support_duration_s.left)
    }),
    ("support right (s)", |s| {
        format!("{:.4}", s.support_duration_s.right)
    }),
    ("joint symmetry RMS (rad)", |s| {
        format!("{:.4}", s.joint_symmetry_rms_rad.overall)
    }),
];

pub fn run(args: CompareArgs) -> Result<(), Failure> {
    // With the iteration tables shown, they are the progress.
    let bar = super::progress::bar(3, args.inputs.quiet || args.json);
    bar.set_message("planning the symmetric gait");
    let symmetric = args.inputs.plan(GaitKind::Symmetric, args.json)?;
    write(&symmetric, &args.out)?;
    bar.inc(1);
    bar.set_message("planning the baseline");
    let baseline = args.inputs.plan(GaitKind::Baseline, args.json)?;
    write(&baseline, &args.out.join("baseline"))?;
    bar.inc(1);
    bar.set_message("drawing the comparison");
    let figures = dircon::plan::visuals::write_comparison(
        &symmetric,
        &baseline,
        &args.out.join("plots").join("compare"),
    )
    .map_err(Failure::Internal)?;
    bar.finish_and_clear();
    let (s, b) = (&symmetric.summary, &baseline.summary);
    let comparison = json!({ "symmetric": s, "baseline": b });
    let (path, text) = super::write_json(&args.out, "compare.json", &comparison)?;
    if args.json {
        outln!("{text}")?;
    } else {
        outln!("{:<28} {:>14} {:>14}", "", "symmetric", "baseline")?;
        for (label, value) in ROWS {
            outln!("{label:<28} {:>14} {:>14}", value(s), value(b))?;
        }
        outln!("  wrote {} and {} figures", path.display(), figures.len())?;
    }
    check_converged(&symmetric)?;
    check_converged(&baseline)
}
