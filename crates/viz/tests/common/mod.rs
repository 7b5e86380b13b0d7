//! What the figure tests share: the gaits they draw (a real plan kept in
//! gaitlog's tests/data, the synthetic gait, a made-up run) and the
//! checks on the files (decoded PNG, parsed SVG, decoded GIF).
#![allow(dead_code)]

use std::fs::File;
use std::path::{Path, PathBuf};

use gaitlog::synthetic::SyntheticGait;
use viz::style::RGBColor;
use viz::{GaitSeries, Robot};

pub const URDF: &str = include_str!("../../../../models/biped.urdf");

pub fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("viz")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A plan `dircon plan` wrote, its modes read back from its forces.
pub fn real_plan(name: &str) -> GaitSeries {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../gaitlog/tests/data/{name}.csv"));
    let s = GaitSeries::read_csv(&path).unwrap();
    let modes = s.infer_modes(1.0);
    assert_eq!(modes.len(), 3, "{name}: three modes");
    s.with_modes(modes).unwrap()
}

pub fn synthetic(asymmetry: f64) -> GaitSeries {
    SyntheticGait {
        asymmetry,
        ..SyntheticGait::default()
    }
    .series()
    .unwrap()
}

pub fn robot(series: &GaitSeries) -> Robot {
    Robot::planar_for(URDF, series).unwrap()
}

/// A "simulated run" of `cycles` cycles of `plan`: every column of the
/// plan repeated, the joints off by a slow wobble (a tracking error).
pub fn run_of(plan: &GaitSeries, cycles: usize) -> GaitSeries {
    let n = (cycles as f64 * plan.period / 0.01).round() as usize;
    let t: Vec<f64> = (0..=n).map(|k| k as f64 * 0.01).collect();
    let columns = plan
        .names()
        .map(|name| {
            let wobble = if name.ends_with("_q") { 0.02 } else { 0.0 };
            let values = t
                .iter()
                .map(|&t| plan.periodic_value(name, t).unwrap() + wobble * (3.0 * t).sin())
                .collect();
            (name.to_string(), values)
        })
        .collect();
    GaitSeries::from_columns(t, columns).unwrap()
}

/// A decoded RGB(A) image.
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub channels: usize,
    pub data: Vec<u8>,
}

impl Image {
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = (y as usize * self.width as usize + x as usize) * self.channels;
        [self.data[i], self.data[i + 1], self.data[i + 2]]
    }

    /// Pixels within `tolerance` (per channel) of `colour` in the box
    /// `x0..x1, y0..y1`.
    pub fn count(
        &self,
        colour: [u8; 3],
        (x0, x1): (u32, u32),
        (y0, y1): (u32, u32),
        tolerance: i32,
    ) -> usize {
        let mut n = 0;
        for y in y0..y1.min(self.height) {
            for x in x0..x1.min(self.width) {
                let p = self.pixel(x, y);
                if (0..3).all(|c| (p[c] as i32 - colour[c] as i32).abs() <= tolerance) {
                    n += 1;
                }
            }
        }
        n
    }
}

pub fn read_png(path: &Path) -> Image {
    let decoder = png::Decoder::new(File::open(path).unwrap());
    let mut reader = decoder
        .read_info()
        .unwrap_or_else(|e| panic!("{}: not a PNG: {e}", path.display()));
    let mut data = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut data).unwrap();
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let channels = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        other => panic!("{}: colour type {other:?}", path.display()),
    };
    data.truncate(info.buffer_size());
    Image {
        width: info.width,
        height: info.height,
        channels,
        data,
    }
}

pub fn rgb(c: RGBColor) -> [u8; 3] {
    [c.0, c.1, c.2]
}

/// Below the figure's title band: where the panels are.
const TITLE_BAND: u32 = 60;
/// Drawn pixels of one colour a panel region needs to count as data, more
/// than a legend's sample line draws.
pub const DRAWN: usize = 150;

/// Asserts that each equal strip of the image below its title (side by
/// side when `vertical`, else one under another) has each of its
/// colours drawn in it, `strips[k]` naming strip k's: data, not a blank
/// chart.
pub fn assert_drawn(img: &Image, strips: &[Vec<RGBColor>], vertical: bool, what: &str) {
    let k_max = strips.len() as u32;
    for (k, colours) in strips.iter().enumerate() {
        let k = k as u32;
        let (xs, ys) = if vertical {
            let w = img.width / k_max;
            ((k * w, (k + 1) * w), (TITLE_BAND, img.height))
        } else {
            let h = (img.height - TITLE_BAND) / k_max;
            (
                (0, img.width),
                (TITLE_BAND + k * h, TITLE_BAND + (k + 1) * h),
            )
        };
        for c in colours {
            let n = img.count(rgb(*c), xs, ys, 40);
            assert!(n > DRAWN, "{what}: strip {k} has {n} pixels of {c:?}");
        }
    }
}

/// The SVG parses as XML; returns (width, height, text content, number
/// of shapes stroked in the left and right leg colours).
pub struct Svg {
    pub width: u32,
    pub height: u32,
    pub text: String,
    pub left_strokes: usize,
    pub right_strokes: usize,
}

pub fn read_svg(path: &Path) -> Svg {
    use xml::reader::{EventReader, XmlEvent};
    let hex = |c: RGBColor| format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2);
    let (left, right) = (hex(viz::style::LEFT), hex(viz::style::RIGHT));
    let mut svg = Svg {
        width: 0,
        height: 0,
        text: String::new(),
        left_strokes: 0,
        right_strokes: 0,
    };
    let mut depth = 0;
    for e in EventReader::new(File::open(path).unwrap()) {
        match e.unwrap_or_else(|e| panic!("{}: not well-formed XML: {e}", path.display())) {
            XmlEvent::StartElement {
                name, attributes, ..
            } => {
                let attr = |k: &str| {
                    attributes
                        .iter()
                        .find(|a| a.name.local_name == k)
                        .map(|a| a.value.clone())
                };
                if depth == 0 {
                    assert_eq!(name.local_name, "svg", "{}", path.display());
                    svg.width = attr("width").unwrap().parse().unwrap();
                    svg.height = attr("height").unwrap().parse().unwrap();
                }
                match attr("stroke") {
                    Some(s) if s == left => svg.left_strokes += 1,
                    Some(s) if s == right => svg.right_strokes += 1,
                    _ => {}
                }
                depth += 1;
            }
            XmlEvent::EndElement { .. } => depth -= 1,
            XmlEvent::Characters(t) => {
                svg.text.push_str(t.trim());
                svg.text.push('\n');
            }
            _ => {}
        }
    }
    assert_eq!(depth, 0);
    svg
}
