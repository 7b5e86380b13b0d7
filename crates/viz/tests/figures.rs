//! Every figure of a plan, of a comparison and of tracking, from a real
//! plan and from the synthetic gait: each file exists, is a PNG or a
//! well-formed SVG of the stated size, has the legs' colours drawn in
//! every column of panels (not a blank chart), and says what it should.

mod common;

use std::path::PathBuf;

use common::*;
use viz::style::{ACCENT, LEFT, RGBColor, RIGHT};
use viz::{Figure, FigureOptions, Gait, GaitSeries, Supports, VizError};

/// The colours each column (or, for key frames, row) must show.
fn expected(figure: Figure, gaits: usize) -> (Vec<Vec<RGBColor>>, bool) {
    let legs = vec![LEFT, RIGHT];
    let per_gait = match figure {
        Figure::Joints => vec![legs.clone(), legs],
        Figure::Base => vec![vec![ACCENT]],
        Figure::Tracking => vec![vec![LEFT], vec![RIGHT]],
        _ => vec![legs],
    };
    let strips = (0..gaits).flat_map(|_| per_gait.clone()).collect();
    (strips, figure != Figure::KeyFrames)
}

/// Words each figure's SVG must carry (its notes and labels), and how
/// often at least.
fn words(figure: Figure) -> &'static [(&'static str, usize)] {
    match figure {
        Figure::Joints => &[
            ("hip pitch", 2),
            ("knee", 2),
            ("ankle", 2),
            ("joint torques", 1),
        ],
        Figure::Symmetry => &[("RMS difference", 3), ("time since touch-down", 3)],
        Figure::Forces => &[("μ = 0.6", 2), ("peak |fx| / fz", 2)],
        Figure::Base => &[("forward speed", 1), ("stride / period", 1)],
        Figure::Swing => &[("height bound 0.10 m", 1), ("left_toe: highest", 1)],
        Figure::KeyFrames => &[
            // Five in the real plans; the synthetic gait's right foot
            // peaks at the cycle's start, one frame for both.
            ("t = ", 4),
            ("right touch-down, left lift-off", 1),
            ("left touch-down, right lift-off", 1),
            ("mid-swing", 2),
        ],
        Figure::Tracking => &[("RMS tracking error", 6)],
    }
}

/// Checks the PNG and SVG of each figure written for `gaits` gaits.
fn check(files: &[PathBuf], figures: &[Figure], gaits: usize) {
    assert_eq!(files.len(), 2 * figures.len(), "{files:?}");
    for (pair, &figure) in files.chunks(2).zip(figures) {
        let (png, svg) = (&pair[0], &pair[1]);
        assert_eq!(
            png.file_name().unwrap().to_str().unwrap(),
            format!("{}.png", figure.stem())
        );
        assert_eq!(svg.extension().unwrap(), "svg");
        let size = figure.size(gaits as u32);
        let img = read_png(png);
        assert_eq!((img.width, img.height), size, "{}", png.display());
        let (strips, vertical) = expected(figure, gaits);
        assert_drawn(&img, &strips, vertical, &png.display().to_string());
        let s = read_svg(svg);
        assert_eq!((s.width, s.height), size, "{}", svg.display());
        let lines = if figure == Figure::Base { 0 } else { gaits };
        assert!(
            s.left_strokes + s.right_strokes >= 2 * lines,
            "{}: too few lines",
            svg.display()
        );
        for (word, n) in words(figure) {
            let found = s.text.matches(word).count();
            assert!(
                found >= n * gaits,
                "{}: {word:?} {found} times",
                svg.display()
            );
        }
    }
}

#[test]
fn a_real_plan_draws_every_figure() {
    let plan = real_plan("symmetric");
    let robot = robot(&plan);
    let gait = Gait::new("symmetric", &plan).unwrap();
    let dir = out_dir("real");
    let files = viz::write_plan_figures(&gait, &robot, &FigureOptions::default(), &dir).unwrap();
    check(&files, &Figure::PLAN, 1);
}

#[test]
fn the_synthetic_gait_draws_every_figure_with_given_supports() {
    let plan = synthetic(0.0);
    let robot = robot(&plan);
    // Left support: the last quarter of the cycle and the first.
    let supports = Supports {
        left: viz::Interval::new(0.54, 0.18),
        right: viz::Interval::new(0.18, 0.54),
    };
    let from_modes = Supports::from_modes(&plan).unwrap();
    for side in viz::Side::BOTH {
        let (a, b) = (from_modes.get(side), supports.get(side));
        assert!((a.start - b.start).abs() < 1e-9 && (a.end - b.end).abs() < 1e-9);
    }
    let gait = Gait::with_supports("synthetic", &plan, supports).unwrap();
    let dir = out_dir("synthetic");
    let files = viz::write_plan_figures(&gait, &robot, &FigureOptions::default(), &dir).unwrap();
    check(&files, &Figure::PLAN, 1);
}

#[test]
fn two_gaits_draw_side_by_side() {
    let (a, b) = (real_plan("symmetric"), real_plan("baseline"));
    let robot = robot(&a);
    let (ga, gb) = (
        Gait::new("symmetric", &a).unwrap(),
        Gait::new("baseline", &b).unwrap(),
    );
    let dir = out_dir("compare");
    let files =
        viz::write_compare_figures([&ga, &gb], &robot, &FigureOptions::default(), &dir).unwrap();
    check(&files, &Figure::PLAN, 2);
}

#[test]
fn tracking_lays_the_plan_over_a_run() {
    let plan = synthetic(0.0);
    let run = run_of(&plan, 3);
    let dir = out_dir("tracking");
    let files = viz::write_tracking_figure(&plan, &run, &dir).unwrap();
    check(&files, &[Figure::Tracking], 1);
    // A run that is the plan tracks it exactly.
    let same = viz::write_tracking_figure(&plan, &plan, &out_dir("tracking-same")).unwrap();
    assert!(
        read_svg(&same[1])
            .text
            .contains("RMS tracking error 0.0000 rad")
    );
}

/// The check itself can fail: a white image has no data.
#[test]
fn a_blank_image_fails_the_check() {
    let blank = Image {
        width: 200,
        height: 200,
        channels: 3,
        data: vec![255; 200 * 200 * 3],
    };
    let r = std::panic::catch_unwind(|| assert_drawn(&blank, &[vec![LEFT]], true, "blank"));
    assert!(r.is_err());
}

fn without(series: &GaitSeries, drop: &str) -> GaitSeries {
    let cols = series
        .names()
        .filter(|n| !n.starts_with(drop))
        .map(|n| (n.to_string(), series.column(n).unwrap().to_vec()))
        .collect();
    let s = GaitSeries::from_columns(series.t().to_vec(), cols).unwrap();
    s.with_modes(series.modes.clone()).unwrap()
}

#[test]
fn bad_inputs_are_errors_that_say_why() {
    let plan = synthetic(0.0);
    let robot = robot(&plan);
    let gait = Gait::new("g", &plan).unwrap();
    let dir = out_dir("bad");
    let opts = FigureOptions::default();
    let msg = |r: Result<Vec<PathBuf>, VizError>| r.unwrap_err().to_string();

    let no_height = without(&plan, "base_z");
    let g = Gait::new("g", &no_height).unwrap();
    assert!(msg(viz::write_figure(Figure::Base, &[g], &robot, &opts, &dir)).contains("base_z"));

    let no_forces = without(&plan, "left_heel_f");
    let no_forces = without(&no_forces, "left_toe_f");
    let g = Gait::new("g", &no_forces).unwrap();
    assert!(
        msg(viz::write_figure(Figure::Forces, &[g], &robot, &opts, &dir)).contains("left foot")
    );

    let bad = Supports {
        left: viz::Interval::new(0.5, 0.9),
        right: viz::Interval::new(0.1, 0.5),
    };
    assert!(
        Gait::with_supports("g", &plan, bad)
            .unwrap_err()
            .to_string()
            .contains("left support")
    );
    let no_modes = GaitSeries::from_csv("t,a_q\n0,0\n0.01,1\n").unwrap();
    assert!(
        Gait::new("g", &no_modes)
            .unwrap_err()
            .to_string()
            .contains("support")
    );

    let nan = FigureOptions {
        friction: f64::NAN,
        ..opts
    };
    assert!(
        msg(viz::write_figure(
            Figure::Forces,
            &[gait],
            &robot,
            &nan,
            &dir
        ))
        .contains("friction")
    );
    assert!(
        msg(viz::write_figure(
            Figure::Tracking,
            &[gait],
            &robot,
            &opts,
            &dir
        ))
        .contains("tracking")
    );
    assert!(
        msg(viz::write_figure(Figure::Joints, &[], &robot, &opts, &dir)).contains("at least one")
    );

    // An output folder that is a file.
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a_file");
    std::fs::write(&file, "x").unwrap();
    assert!(
        msg(viz::write_figure(
            Figure::Joints,
            &[gait],
            &robot,
            &opts,
            &file
        ))
        .contains("cannot create")
    );

    // A run without a joint the plan has.
    let run = without(&run_of(&plan, 1), "left_knee_q");
    assert!(msg(viz::write_tracking_figure(&plan, &run, &dir)).contains("left_knee_q"));
}
