//! The data the figures plot, taken from a series: joints paired with
//! their twins, columns over the cycle or over a support phase, the
//! contact modes as shaded bands.  No drawing here.

use gaitlog::{GaitSeries, Interval, Side};
use plotters::style::RGBColor;

use crate::error::VizError;
use crate::panel::{Band, Guide};
use crate::style::{BODY, GUIDE, LEFT, RIGHT};

/// A joint and its mirror twin: `knee` is `left_knee` and `right_knee`.
#[derive(Debug, Clone)]
pub(crate) struct Twin {
    pub name: String,
    /// (side, joint name); a joint with no side or no twin stands alone.
    pub members: Vec<(Option<Side>, String)>,
}

/// The series' joints grouped by twin, in file order, leaving out groups
/// that never move nor push (joints held at zero, such as the hip roll
/// and yaw of a planar plan that lists them).
pub(crate) fn twins(series: &GaitSeries) -> Vec<Twin> {
    let mut out: Vec<Twin> = Vec::new();
    for joint in series.joint_names() {
        let side = Side::of(&joint);
        let base = side
            .map_or(joint.as_str(), |s| &joint[s.prefix().len()..])
            .to_string();
        match out.iter_mut().find(|t| t.name == base) {
            Some(t) => t.members.push((side, joint)),
            None => out.push(Twin {
                name: base,
                members: vec![(side, joint)],
            }),
        }
    }
    let moves = |j: &str| {
        ["q", "tau"].iter().any(|part| {
            series
                .column(&format!("{j}_{part}"))
                .is_some_and(|c| c.iter().any(|v| v.abs() > 1e-9))
        })
    };
    out.retain(|t| t.members.iter().any(|(_, j)| moves(j)));
    out
}

/// The contact points `P` (with a `P_fz` column) of one foot; an error
/// if it has none.
pub(crate) fn contact_points(series: &GaitSeries, side: Side) -> Result<Vec<String>, VizError> {
    let points: Vec<String> = series
        .contact_names()
        .into_iter()
        .filter(|c| Side::of(c) == Some(side))
        .collect();
    if points.is_empty() {
        return Err(VizError::input(format!(
            "the series has no contact forces of the {} foot ({}*_fz columns)",
            side.name(),
            side.prefix()
        )));
    }
    Ok(points)
}

pub(crate) fn colour_of(side: Option<Side>) -> RGBColor {
    match side {
        Some(Side::Left) => LEFT,
        Some(Side::Right) => RIGHT,
        None => BODY,
    }
}

/// (time since the series' start, value) of every row.
pub(crate) fn over_time(series: &GaitSeries, values: &[f64]) -> Vec<(f64, f64)> {
    let t0 = series.t()[0];
    series
        .t()
        .iter()
        .map(|t| t - t0)
        .zip(values.iter().copied())
        .collect()
}

/// The contact modes as bands: left support blue, right orange, double
/// support grey, flight unshaded.
pub(crate) fn mode_bands(series: &GaitSeries) -> Vec<Band> {
    series
        .modes
        .iter()
        .filter_map(|m| {
            let colour = match (m.left_contact, m.right_contact) {
                (true, false) => LEFT,
                (false, true) => RIGHT,
                (true, true) => BODY,
                (false, false) => return None,
            };
            Some(Band {
                from: m.start,
                to: m.end,
                colour,
            })
        })
        .collect()
}

/// A dashed line at each mode boundary.
pub(crate) fn mode_guides(series: &GaitSeries) -> Vec<Guide> {
    series
        .boundaries()
        .into_iter()
        .map(|at| Guide {
            at,
            colour: GUIDE,
            label: None,
        })
        .collect()
}

/// (time since the interval's start, value) of the rows of one cycle
/// that fall in `interval`, in time order; a wrapping interval continues
/// from the cycle's end into its start.
pub(crate) fn over_interval(
    series: &GaitSeries,
    interval: Interval,
    values: &[f64],
) -> Vec<(f64, f64)> {
    let t0 = series.t()[0];
    let mut out: Vec<(f64, f64)> = (0..series.cycle_len())
        .filter_map(|i| {
            let d = interval.elapsed(series.t()[i] - t0, series.period)?;
            Some((d, values[i]))
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// `points` (sorted by x) at `x`, linear between neighbours; `None`
/// outside them.
pub(crate) fn interpolate(points: &[(f64, f64)], x: f64) -> Option<f64> {
    let k = points.partition_point(|p| p.0 <= x);
    if k == 0 || (k == points.len() && x > points[k - 1].0) {
        return None;
    }
    let (x0, y0) = points[k - 1];
    let Some(&(x1, y1)) = points.get(k) else {
        return Some(y0);
    };
    Some(y0 + (y1 - y0) * (x - x0) / (x1 - x0))
}

/// Root-mean-square difference of `b` from `a` at `a`'s points where
/// both are defined.
pub(crate) fn rms_difference(a: &[(f64, f64)], b: &[(f64, f64)]) -> Option<f64> {
    let d: Vec<f64> = a
        .iter()
        .filter_map(|&(x, y)| interpolate(b, x).map(|v| (y - v).powi(2)))
        .collect();
    (!d.is_empty()).then(|| (d.iter().sum::<f64>() / d.len() as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_and_rms() {
        let a = [(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)];
        assert_eq!(interpolate(&a, 0.5), Some(0.5));
        assert_eq!(interpolate(&a, 2.0), Some(0.0));
        assert_eq!(interpolate(&a, 2.5), None);
        assert_eq!(interpolate(&a, -0.1), None);
        let b = [(0.0, 1.0), (2.0, 1.0)];
        let r = rms_difference(&b, &a).unwrap();
        assert!((r - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_wrapping_support_runs_through_the_cycle_end() {
        let s = gaitlog::synthetic::SyntheticGait::default()
            .series()
            .unwrap();
        let left = s.support(Side::Left).unwrap();
        assert!(left.wraps());
        let q = s.column("left_knee_q").unwrap();
        let pts = over_interval(&s, left, q);
        // 0.54 .. 0.71 then 0 .. 0.17: 36 rows, elapsed increasing from 0.
        assert_eq!(pts.len(), 36);
        assert!(pts[0].0.abs() < 1e-9 && pts.windows(2).all(|w| w[1].0 > w[0].0));
        assert!(
            (pts[18].1 - q[0]).abs() < 1e-12,
            "0.18 s after touch-down is t = 0"
        );
    }
}
