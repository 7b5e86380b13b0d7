//! The animated stick figures: a plan walked for several cycles and a
//! simulated run over its plan's ghost decode as GIFs of the stated size
//! and frame rate, with the legs drawn in every frame and the robot seen
//! to move.

mod common;

use common::*;
use viz::style::{LEFT, RIGHT};
use viz::{ANIMATION_SIZE, FRAME_MS, Gait};

/// (frames as RGBA images, frame delay in hundredths of a second).
fn read_gif(path: &std::path::Path) -> (Vec<Image>, Vec<u16>) {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut d = options
        .read_info(std::fs::File::open(path).unwrap())
        .expect("a GIF");
    assert_eq!((d.width() as u32, d.height() as u32), ANIMATION_SIZE);
    let (mut frames, mut delays) = (Vec::new(), Vec::new());
    while let Some(f) = d.read_next_frame().unwrap() {
        // Every frame is whole (the backend redraws all of it).
        assert_eq!(
            (f.width as u32, f.height as u32, f.left, f.top),
            (ANIMATION_SIZE.0, ANIMATION_SIZE.1, 0, 0)
        );
        delays.push(f.delay);
        frames.push(Image {
            width: f.width as u32,
            height: f.height as u32,
            channels: 4,
            data: f.buffer.to_vec(),
        });
    }
    (frames, delays)
}

/// Where the left leg's pixels are, on average, across the frame.
fn left_centre(img: &Image) -> f64 {
    let (mut sum, mut n) = (0.0, 0.0);
    for y in 0..img.height {
        for x in 0..img.width {
            let p = img.pixel(x, y);
            if (0..3).all(|c| (p[c] as i32 - rgb(LEFT)[c] as i32).abs() <= 40) {
                sum += x as f64;
                n += 1.0;
            }
        }
    }
    sum / n
}

fn check_frames(frames: &[Image], delays: &[u16]) {
    assert!(
        delays.iter().all(|&d| d as u32 * 10 == FRAME_MS),
        "{delays:?}"
    );
    for (k, f) in frames.iter().enumerate() {
        for c in [LEFT, RIGHT] {
            let n = f.count(rgb(c), (0, f.width), (0, f.height), 40);
            assert!(n > DRAWN, "frame {k}: {n} pixels of {c:?}");
        }
    }
    // The camera stands still and the robot walks on.
    let (first, last) = (
        left_centre(&frames[0]),
        left_centre(&frames[frames.len() - 1]),
    );
    assert!(last > first + 50.0, "{first} -> {last}");
}

#[test]
fn a_plan_walks_for_three_cycles() {
    let plan = real_plan("symmetric");
    let robot = robot(&plan);
    let gait = Gait::new("symmetric", &plan).unwrap();
    let path = out_dir("walk").join("walk.gif");
    assert_eq!(
        viz::write_plan_animation(&gait, &robot, 3, &path).unwrap(),
        path
    );
    let (frames, delays) = read_gif(&path);
    // 3 cycles of 0.72 s at 25 frames a second.
    assert_eq!(frames.len(), 54);
    check_frames(&frames, &delays);
}

#[test]
fn a_run_plays_over_its_plan() {
    let plan = synthetic(0.0);
    let run = run_of(&plan, 2);
    let robot = robot(&plan);
    let path = out_dir("run").join("run.gif");
    viz::write_run_animation("simulated", &run, Some(&plan), &robot, &path).unwrap();
    let (frames, delays) = read_gif(&path);
    // 1.44 s at 25 frames a second, both ends included.
    assert_eq!(frames.len(), 37);
    check_frames(&frames, &delays);
    // The plan's ghost is drawn too.
    let grey = rgb(viz::style::GUIDE);
    assert!(frames[10].count(grey, (0, 800), (0, 420), 10) > 2 * DRAWN);
}

#[test]
fn an_animation_of_a_bad_series_is_an_error() {
    let plan = synthetic(0.0);
    let robot = robot(&plan);
    let bare = viz::GaitSeries::from_csv("t,base_x\n0,0\n0.01,0.1\n").unwrap();
    let e = viz::write_run_animation("x", &bare, None, &robot, &out_dir("bad").join("a.gif"))
        .unwrap_err();
    assert!(e.to_string().contains("base_z"), "{e}");
    let gait = Gait::new("g", &plan).unwrap();
    let e = viz::write_plan_animation(&gait, &robot, 0, &out_dir("bad").join("b.gif")).unwrap_err();
    assert!(e.to_string().contains("cycles"), "{e}");
}
