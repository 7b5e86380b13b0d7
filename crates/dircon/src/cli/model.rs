//! `dircon model`: what the dynamics library makes of a URDF.

use super::Failure;
use super::console::{self, outln};
use anyhow::{Context, anyhow};
use clap::{Args, ValueEnum};
use dynamics::{
    Data, Model, RootJoint, aba, build_model, crba, frame_placement, nonlinear_effects, rnea,
};
use serde_json::{Value, json};
use std::fmt::Write as _;
use std::path::PathBuf;

/// The reference biped, built into the binary.
pub const BIPED_URDF: &str = dircon::plan::DEFAULT_URDF;

#[derive(Copy, Clone, Debug, ValueEnum)]
pub enum Root {
    Fixed,
    Planar,
    Free,
}

#[derive(Args, Debug)]
pub struct ModelArgs {
    /// The URDF file [default: the built-in models/biped.urdf].
    pub urdf: Option<PathBuf>,
    /// How the root link is attached to the world.
    #[arg(long, value_enum, default_value = "free")]
    pub root: Root,
    /// Joints to lock, as NAME=VALUE (radians or metres), comma-separated
    /// [default: none].
    #[arg(long, value_delimiter = ',')]
    pub lock: Vec<String>,
    /// Configuration, comma-separated (nq values) [default: neutral].
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub q: Option<Vec<f64>>,
    /// Velocity, comma-separated (nv values) [default: zero].
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub v: Option<Vec<f64>>,
    /// Acceleration, comma-separated (nv values) [default: zero].
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub a: Option<Vec<f64>>,
    /// Print one JSON object instead of tables.
    #[arg(long)]
    pub json: bool,
}

fn parse_locks(locks: &[String]) -> Result<Vec<(String, f64)>, Failure> {
    locks
        .iter()
        .map(|l| {
            let (name, value) = l
                .split_once('=')
                .ok_or_else(|| anyhow!("--lock `{l}`: expected NAME=VALUE"))?;
            let value: f64 = value
                .trim()
                .parse()
                .with_context(|| format!("--lock `{l}`: `{value}` is not a number"))?;
            Ok((name.trim().to_string(), value))
        })
        .collect::<anyhow::Result<_>>()
        .map_err(Failure::BadInput)
}

pub fn run(args: ModelArgs) -> Result<(), Failure> {
    let text = match &args.urdf {
        Some(path) => std::fs::read_to_string(path)
            .with_context(|| format!("cannot read URDF `{}`", path.display()))
            .map_err(Failure::BadInput)?,
        None => BIPED_URDF.to_string(),
    };
    let root = match args.root {
        Root::Fixed => RootJoint::Fixed,
        Root::Planar => RootJoint::Planar,
        Root::Free => RootJoint::FreeFlyer,
    };
    let locks = parse_locks(&args.lock)?;
    let model = build_model(&text, root, &locks).map_err(|e| Failure::BadInput(e.into()))?;
    let q = args
        .q
        .clone()
        .unwrap_or_else(|| model.neutral().as_slice().to_vec());
    let v = args.v.clone().unwrap_or_else(|| vec![0.0; model.nv]);
    let a = args.a.clone().unwrap_or_else(|| vec![0.0; model.nv]);
    let report = evaluate(&model, &q, &v, &a).map_err(Failure::BadInput)?;
    if args.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&report).map_err(|e| Failure::Internal(e.into()))?
        )
    } else {
        console::print(tables(&model, &report))
    }
}

fn matrix(m: &nalgebra::DMatrix<f64>) -> Value {
    json!(
        (0..m.nrows())
            .map(|r| m.row(r).iter().copied().collect::<Vec<_>>())
            .collect::<Vec<_>>()
    )
}

/// Every number the command reports, as one JSON object.
fn evaluate(model: &Model, q: &[f64], v: &[f64], a: &[f64]) -> anyhow::Result<Value> {
    let mut data = Data::new(model);
    let mass = crba(model, &mut data, q)?.clone();
    let nle = nonlinear_effects(model, &mut data, q, v)?.clone();
    let tau = rnea(model, &mut data, q, v, a)?.clone();
    let ddq = aba(model, &mut data, q, v, tau.as_slice())?.clone();
    let (com, _) = dynamics::center_of_mass(model, &mut data, q, v)?;
    let mut frames = serde_json::Map::new();
    for (k, f) in model.frames.iter().enumerate() {
        let p = frame_placement(model, &data, k)?;
        frames.insert(
            f.name.clone(),
            json!({
                "position": p.translation.as_slice(),
                "rotation": (0..3).map(|r| p.rotation.row(r).iter().copied().collect::<Vec<_>>()).collect::<Vec<_>>(),
                "kind": format!("{:?}", f.kind).to_lowercase(),
            }),
        );
    }
    let joints: Vec<Value> = model
        .joints
        .iter()
        .map(|j| {
            let k = j.idx_v;
            json!({
                "name": j.name,
                "kind": match j.kind {
                    dynamics::JointKind::Revolute { .. } => "revolute",
                    dynamics::JointKind::Prismatic { .. } => "prismatic",
                    dynamics::JointKind::FreeFlyer => "free_flyer",
                },
                "parent": j.parent.map(|p| model.joints[p].name.clone()),
                "lower": finite(model.lower_position_limit[j.idx_q]),
                "upper": finite(model.upper_position_limit[j.idx_q]),
                "velocity_limit": finite(model.velocity_limit[k]),
                "effort_limit": finite(model.effort_limit[k]),
                "mass": j.inertia.mass,
            })
        })
        .collect();
    Ok(json!({
        "name": model.name,
        "root": format!("{:?}", model.root).to_lowercase(),
        "nq": model.nq,
        "nv": model.nv,
        "joint_names": model.velocity_names(),
        "joints": joints,
        "locked": model.locked,
        "total_mass": model.total_mass(),
        "com": com.as_slice(),
        "q": q, "v": v, "a": a,
        "mass_matrix": matrix(&mass),
        "nonlinear_effects": nle.as_slice(),
        "inverse_dynamics": tau.as_slice(),
        "aba": ddq.as_slice(),
        "frames": frames,
    }))
}

/// Infinite limits print as JSON null.
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// `writeln!` into a `String`, which cannot fail.
macro_rules! push_line {
    ($s:expr, $($arg:tt)*) => {
        let _ = writeln!($s, $($arg)*);
    };
}

/// The model's tables and its dynamics at the state, as text.
fn tables(model: &Model, r: &Value) -> String {
    let mut s = String::new();
    push_line!(
        s,
        "model `{}`: root {}, nq = {}, nv = {}",
        model.name,
        r["root"].as_str().unwrap_or(""),
        model.nq,
        model.nv
    );
    push_line!(
        s,
        "total mass {:.4} kg, centre of mass {}",
        model.total_mass(),
        fmt_vec(&r["com"])
    );
    push_line!(
        s,
        "\n{:<18} {:<10} {:>9} {:>9} {:>8} {:>8} {:>8}",
        "joint",
        "kind",
        "lower",
        "upper",
        "vel",
        "effort",
        "mass"
    );
    for j in r["joints"].as_array().into_iter().flatten() {
        let num = |k: &str| j[k].as_f64().map_or("-".to_string(), |x| format!("{x:.3}"));
        push_line!(
            s,
            "{:<18} {:<10} {:>9} {:>9} {:>8} {:>8} {:>8}",
            j["name"].as_str().unwrap_or(""),
            j["kind"].as_str().unwrap_or(""),
            num("lower"),
            num("upper"),
            num("velocity_limit"),
            num("effort_limit"),
            num("mass"),
        );
    }
    push_line!(s, "\n{:<24} {:<6} position (world, m)", "frame", "kind");
    for (name, f) in r["frames"].as_object().into_iter().flatten() {
        push_line!(
            s,
            "{:<24} {:<6} {}",
            name,
            f["kind"].as_str().unwrap_or(""),
            fmt_vec(&f["position"])
        );
    }
    push_line!(s, "\nq                 {}", fmt_vec(&r["q"]));
    push_line!(s, "v                 {}", fmt_vec(&r["v"]));
    push_line!(s, "a                 {}", fmt_vec(&r["a"]));
    push_line!(s, "nonlinear effects {}", fmt_vec(&r["nonlinear_effects"]));
    push_line!(s, "inverse dynamics  {}", fmt_vec(&r["inverse_dynamics"]));
    push_line!(s, "ABA               {}", fmt_vec(&r["aba"]));
    push_line!(s, "mass matrix:");
    for row in r["mass_matrix"].as_array().into_iter().flatten() {
        push_line!(s, "  {}", fmt_vec(row));
    }
    s
}

fn fmt_vec(v: &Value) -> String {
    let items: Vec<String> = v
        .as_array()
        .into_iter()
        .flatten()
        .map(|x| format!("{:>8.4}", x.as_f64().unwrap_or(f64::NAN)))
        .collect();
    format!("[{}]", items.join(" "))
}
