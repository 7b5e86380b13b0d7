//! Every output of the crate from `trajectory.csv` files alone (the
//! contact modes inferred from the forces), for trying the figures
//! without the `dircon` binary:
//!
//! ```sh
//! cargo run -p viz --example plot_plan -- OUT_DIR PLAN.csv [BASELINE.csv]
//! ```
//!
//! With no CSV it draws the synthetic gait (and a limping variant).

use std::path::Path;

use gaitlog::synthetic::SyntheticGait;
use viz::{FigureOptions, Gait, GaitSeries, Robot};

const URDF: &str = include_str!("../../../models/biped.urdf");

fn load(path: Option<&String>, asymmetry: f64) -> Result<GaitSeries, Box<dyn std::error::Error>> {
    Ok(match path {
        Some(p) => {
            let s = GaitSeries::read_csv(Path::new(p))?;
            let modes = s.infer_modes(1.0);
            s.with_modes(modes)?
        }
        None => SyntheticGait {
            asymmetry,
            ..SyntheticGait::default()
        }
        .series()?,
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = Path::new(args.first().map_or("plots", String::as_str));
    let plan = load(args.get(1), 0.0)?;
    let other = load(args.get(2), 0.03)?;
    let robot = Robot::planar_for(URDF, &plan)?;
    let options = FigureOptions::default();
    let a = Gait::new("symmetric", &plan)?;
    let b = Gait::new("baseline", &other)?;
    let mut files = viz::write_plan_figures(&a, &robot, &options, out)?;
    files.extend(viz::write_compare_figures(
        [&a, &b],
        &robot,
        &options,
        &out.join("compare"),
    )?);
    files.push(viz::write_plan_animation(
        &a,
        &robot,
        3,
        &out.join("walk.gif"),
    )?);
    files.push(viz::write_run_animation(
        "baseline as a run",
        &other,
        Some(&plan),
        &robot,
        &out.join("run.gif"),
    )?);
    files.extend(viz::write_tracking_figure(&plan, &other, out)?);
    for f in files {
        println!("{}", f.display());
    }
    Ok(())
}
