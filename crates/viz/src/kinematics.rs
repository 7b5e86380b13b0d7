//! What the figures take from the model's forward kinematics: the stick
//! figure of a configuration, the swing feet's paths and the key frames
//! of a cycle (transitions and mid-swing, as the paper's Figures 5 and 10).

use gaitlog::{GaitSeries, Interval, Robot, Side};
use nalgebra::{Isometry3, Point3};

use crate::Supports;
use crate::error::VizError;
use crate::panel::{Guide, Line, Panel};
use crate::samples::contact_points;
use crate::style::{BODY, GUIDE};

/// A point of the sagittal plane: (x, z).
type Planar = (f64, f64);

fn xz(p: &Point3<f64>) -> Planar {
    (p.x, p.z)
}

fn origin(pose: &Isometry3<f64>) -> Planar {
    xz(&Point3::from(pose.translation.vector))
}

/// The stick figure in the x-z plane: a segment from each link's origin
/// to its parent's, the trunk up to the top of its visual, a sole between
/// sibling end links (heel and toe).  A `ghost` is drawn thin and grey
/// behind another figure.
pub(crate) fn stick(robot: &Robot, poses: &[Isometry3<f64>], ghost: bool) -> Vec<Line> {
    let links = robot.links();
    let mut segments: Vec<(Option<Side>, Planar, Planar)> = Vec::new();
    let has_child = |i: usize| links.iter().any(|l| l.parent == Some(i));
    for (i, l) in links.iter().enumerate() {
        let side = Side::of(&l.name);
        match l.parent {
            Some(p) => segments.push((side, origin(&poses[p]), origin(&poses[i]))),
            None => {
                if let Some(c) = l.visual_centre {
                    let top = poses[i] * Point3::new(2.0 * c[0], 2.0 * c[1], 2.0 * c[2]);
                    segments.push((None, origin(&poses[i]), xz(&top)));
                }
            }
        }
        // The sole: this end link to the next end link of the same parent.
        if !has_child(i)
            && let Some(j) =
                (i + 1..links.len()).find(|&j| links[j].parent == l.parent && !has_child(j))
        {
            segments.push((side, origin(&poses[i]), origin(&poses[j])));
        }
    }
    segments
        .into_iter()
        .filter(|(_, a, b)| (a.0 - b.0).hypot(a.1 - b.1) > 1e-6)
        .map(|(side, a, b)| {
            if ghost {
                Line::new(vec![a, b], GUIDE).width(2)
            } else {
                let colour = side.map_or(BODY, crate::style::side_colour);
                Line::new(vec![a, b], colour).width(3).dots()
            }
        })
        .collect()
}

/// A panel of stick figures over the ground line, one metre as long
/// across as up, showing `x` and `z` (m).
pub(crate) fn stick_panel(title: String, lines: Vec<Line>, x: (f64, f64), z: (f64, f64)) -> Panel {
    let mut p = Panel::new(title, "x (m)", "z (m)");
    p.lines = lines;
    p.horizontal.push(Guide {
        at: 0.0,
        colour: GUIDE,
        label: None,
    });
    p.x = Some(x);
    p.y = Some(z);
    p.equal_aspect = true;
    p
}

/// One contact point's path over its foot's swing: (distance moved
/// forward since lift-off, height), and when the foot is highest.
#[derive(Debug, Clone)]
pub(crate) struct SwingPath {
    pub point: String,
    pub side: Side,
    pub path: Vec<(f64, f64)>,
}

/// Both feet's swings.
#[derive(Debug, Clone)]
pub(crate) struct Swings {
    pub paths: Vec<SwingPath>,
    /// Per side, the cycle time at which the foot's highest point peaks.
    pub peaks: Vec<(Side, f64)>,
}

/// The swing of each foot is the rest of the cycle after its support.
pub(crate) fn swing_paths(
    series: &GaitSeries,
    robot: &Robot,
    supports: &Supports,
) -> Result<Swings, VizError> {
    let t0 = series.t()[0];
    let mut data = robot.workspace();
    let mut paths = Vec::new();
    let mut peaks = Vec::new();
    for side in Side::BOTH {
        let points: Vec<(String, usize)> = contact_points(series, side)?
            .into_iter()
            .filter_map(|c| robot.link_index(&c).map(|i| (c, i)))
            .collect();
        if points.is_empty() {
            return Err(VizError::input(format!(
                "no contact point of the {} foot is a link of the URDF",
                side.name()
            )));
        }
        let swing: Interval = supports.get(side).complement();
        let mut rows: Vec<(f64, usize)> = (0..series.cycle_len())
            .filter_map(|i| Some((swing.elapsed(series.t()[i] - t0, series.period)?, i)))
            .collect();
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut tracks = vec![Vec::new(); points.len()];
        let mut peak = (f64::NEG_INFINITY, swing.start);
        for &(_, row) in &rows {
            let t = series.t()[row] - t0;
            // After a swing wraps past the cycle's end, the foot is on
            // the next cycle, one stride ahead.
            let offset = if swing.wraps() && t < swing.start {
                series.stride
            } else {
                0.0
            };
            let poses = robot.poses_at(&mut data, series, row, offset)?;
            for (track, (_, link)) in tracks.iter_mut().zip(&points) {
                let p = origin(&poses[*link]);
                track.push(p);
                if p.1 > peak.0 {
                    peak = (p.1, t);
                }
            }
        }
        for (track, (name, _)) in tracks.into_iter().zip(points) {
            let x0 = track.first().map_or(0.0, |p| p.0);
            paths.push(SwingPath {
                point: name,
                side,
                path: track.into_iter().map(|(x, z)| (x - x0, z)).collect(),
            });
        }
        peaks.push((side, peak.1));
    }
    Ok(Swings { paths, peaks })
}

/// A moment worth a picture: the row nearest to it, and what happens.
#[derive(Debug, Clone)]
pub(crate) struct KeyFrame {
    pub row: usize,
    pub label: String,
}

/// Each mode's start (a transition) and each foot's highest point.
pub(crate) fn key_frames(series: &GaitSeries, peaks: &[(Side, f64)]) -> Vec<KeyFrame> {
    let t0 = series.t()[0];
    let nearest = |t: f64| {
        (0..series.cycle_len())
            .min_by(|&a, &b| {
                let d = |i: usize| (series.t()[i] - t0 - t).abs();
                d(a).total_cmp(&d(b))
            })
            .unwrap_or(0)
    };
    let mut frames: Vec<(f64, KeyFrame)> = Vec::new();
    for (m, mode) in series.modes.iter().enumerate() {
        let change = series.transition(m);
        let label = if change == "no contact change" {
            "cycle start".to_string()
        } else {
            change
        };
        frames.push((
            mode.start,
            KeyFrame {
                row: nearest(mode.start),
                label,
            },
        ));
    }
    for &(side, t) in peaks {
        let label = format!("{} foot mid-swing", side.name());
        frames.push((
            t,
            KeyFrame {
                row: nearest(t),
                label,
            },
        ));
    }
    frames.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Moments on the same sample are one picture with both captions.
    let mut out: Vec<KeyFrame> = Vec::new();
    for (_, f) in frames {
        match out.last_mut() {
            Some(last) if last.row == f.row => {
                last.label.push_str(", ");
                last.label.push_str(&f.label);
            }
            _ => out.push(f),
        }
    }
    out
}
