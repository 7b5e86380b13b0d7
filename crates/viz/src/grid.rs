//! A figure: a title over columns of panels (one column per quantity and
//! gait), drawn to PNG and SVG at a size fixed by the figure's kind.  The
//! side-by-side comparison of two gaits is the same grid with each gait's
//! columns in turn, matching panels sharing their ranges so that the eye
//! compares like with like.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::VizError;
use crate::font::{self, FAMILY};
use crate::panel::{self, Panel, union};
use crate::style::{HEADING_SIZE, TITLE_SIZE};

#[derive(Debug, Clone, Default)]
pub(crate) struct Column {
    pub title: String,
    pub panels: Vec<Panel>,
}

/// How a gait's columns are laid: side by side (time series), or as rows
/// one under another (strips of key frames, which are wide).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Layout {
    Columns,
    Rows,
}

#[derive(Debug, Clone)]
pub(crate) struct Grid {
    pub title: String,
    pub columns: Vec<Column>,
    pub layout: Layout,
    pub size: (u32, u32),
}

impl Grid {
    /// The columns of one or more gaits (the same number each): every
    /// panel is fitted to its data, then panel `r` of column `c` of every
    /// gait gets the union of their ranges.
    pub fn new(title: String, gaits: Vec<Vec<Column>>, layout: Layout, size: (u32, u32)) -> Self {
        let per_gait = gaits.first().map_or(1, |g| g.len().max(1));
        let mut columns: Vec<Column> = gaits.into_iter().flatten().collect();
        for p in columns.iter_mut().flat_map(|c| c.panels.iter_mut()) {
            p.fit();
        }
        for c in 0..per_gait {
            let rows = columns.get(c).map_or(0, |col| col.panels.len());
            for r in 0..rows {
                let (x, y) = columns
                    .iter()
                    .skip(c)
                    .step_by(per_gait)
                    .filter_map(|col| col.panels.get(r))
                    .fold((None, None), |(x, y), p| (union(x, p.x), union(y, p.y)));
                for col in columns.iter_mut().skip(c).step_by(per_gait) {
                    if let Some(p) = col.panels.get_mut(r) {
                        (p.x, p.y) = (x, y);
                    }
                }
            }
        }
        Self {
            title,
            columns,
            layout,
            size,
        }
    }

    /// Draws the grid filling `root`.
    pub fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        root.fill(&WHITE).map_err(err)?;
        let body = root
            .titled(&self.title, (FAMILY, TITLE_SIZE))
            .map_err(err)?;
        let n = self.columns.len().max(1);
        let cells = match self.layout {
            Layout::Columns => body.split_evenly((1, n)),
            Layout::Rows => body.split_evenly((n, 1)),
        };
        for (column, cell) in self.columns.iter().zip(cells) {
            let inner = cell
                .titled(&column.title, (FAMILY, HEADING_SIZE))
                .map_err(err)?;
            let k = column.panels.len().max(1);
            let parts = match self.layout {
                Layout::Columns => inner.split_evenly((k, 1)),
                Layout::Rows => inner.split_evenly((1, k)),
            };
            for (p, part) in column.panels.iter().zip(parts) {
                panel::draw(&part, p)?;
            }
        }
        Ok(())
    }

    /// Writes `dir/stem.png` and `dir/stem.svg`.
    pub fn write(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, VizError> {
        font::ensure()?;
        std::fs::create_dir_all(dir).map_err(|source| VizError::Create {
            path: dir.to_path_buf(),
            source,
        })?;
        let png = dir.join(format!("{stem}.png"));
        let svg = dir.join(format!("{stem}.svg"));
        let drawn = |path: &Path, r: Result<(), String>| {
            r.map_err(|message| VizError::Draw {
                path: path.to_path_buf(),
                message,
            })
        };
        {
            let root = BitMapBackend::new(&png, self.size).into_drawing_area();
            let r = self
                .draw(&root)
                .and_then(|()| root.present().map_err(|e| e.to_string()));
            drawn(&png, r)?;
        }
        {
            let root = SVGBackend::new(&svg, self.size).into_drawing_area();
            let r = self
                .draw(&root)
                .and_then(|()| root.present().map_err(|e| e.to_string()));
            drawn(&svg, r)?;
        }
        Ok(vec![png, svg])
    }
}
