//! An overlay PNG of load–displacement curves (`delam compare`'s `compare.png`): each curve in
//! its colour with its legend entry, each marked point (the first failure) labelled with its
//! load, axes titled with their units. A thin layer over [`super::chart`].

use std::path::Path;

use super::chart::{Chart, Mark, Series, write_chart_png};
use crate::Result;

/// One curve of the overlay.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Legend entry, e.g. "quasi-static" or "explicit n=4".
    pub label: String,
    /// Points (displacement mm, load N).
    pub points: Vec<(f64, f64)>,
    /// Colour (RGB).
    pub colour: (u8, u8, u8),
    /// Points drawn as filled circles (the first failure), labelled "first failure P N".
    pub marks: Vec<(f64, f64)>,
}

/// Draw `curves` (load against displacement) under `title` into a `width` × `height` PNG at
/// `path`, the axes from 0 (or the smallest value, if negative) to 5 % beyond the largest.
/// Returns the grid spacing (x, y).
pub fn write_curves_png(
    path: &Path,
    title: &str,
    curves: &[Curve],
    width: u32,
    height: u32,
) -> Result<(f64, f64)> {
    let chart = Chart {
        title: title.to_string(),
        x_label: "load-point displacement (mm)".into(),
        y_label: "load (N)".into(),
        series: curves
            .iter()
            .map(|c| Series {
                label: c.label.clone(),
                points: c.points.clone(),
                colour: c.colour,
                marks: c
                    .marks
                    .iter()
                    .map(|&p| Mark {
                        point: p,
                        label: format!("first failure {:.4} N", p.1),
                    })
                    .collect(),
            })
            .collect(),
    };
    Ok(write_chart_png(path, &chart, width, height)?.grid)
}
