//! An overlay PNG of x–y curves (no text, so no font dependency): a light grid at round
//! values, each curve in its colour, and a filled circle per marked point (e.g. the first
//! failure). The figure's legend lives beside it, in the JSON that names its curves
//! (`delam compare` writes `compare.json` with the colours and the grid spacing).

use std::path::Path;

use plotters::prelude::*;

use crate::{Error, Result};

/// One curve of the overlay.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Colour (RGB).
    pub colour: (u8, u8, u8),
    /// Points drawn as filled circles (e.g. the first failure).
    pub marks: Vec<(f64, f64)>,
}

/// A round grid spacing for the span `span`: the smallest of 1, 2, 5 × 10^k not below
/// span/8, giving 3–8 lines.
pub fn grid_spacing(span: f64) -> f64 {
    if !(span > 0.0 && span.is_finite()) {
        return 1.0;
    }
    let raw = span / 8.0;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&g| g >= raw * (1.0 - 1e-12))
        .unwrap_or(10.0 * p)
}

/// Draw `curves` into a `width` × `height` PNG at `path`, the axes from 0 (or the smallest
/// value, if negative) to 5 % beyond the largest. Returns the grid spacing (x, y).
pub fn write_curves_png(
    path: &Path,
    curves: &[Curve],
    width: u32,
    height: u32,
) -> Result<(f64, f64)> {
    let err = |e: String| Error::File {
        file: path.display().to_string(),
        message: e,
    };
    let (mut lo, mut hi) = ([0.0f64; 2], [f64::MIN_POSITIVE; 2]);
    for c in curves {
        for &(x, y) in c.points.iter().chain(&c.marks) {
            if x.is_finite() && y.is_finite() {
                lo = [lo[0].min(x), lo[1].min(y)];
                hi = [hi[0].max(x), hi[1].max(y)];
            }
        }
    }
    let pad = |l: f64, h: f64| (l - 0.05 * (h - l) * f64::from(l < 0.0), h + 0.05 * (h - l));
    let (x0, x1) = pad(lo[0], hi[0]);
    let (y0, y1) = pad(lo[1], hi[1]);
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let mut chart = ChartBuilder::on(&root)
        .margin(24)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| err(e.to_string()))?;
    let grey = RGBColor(220, 220, 220);
    let (gx, gy) = (grid_spacing(x1 - x0), grid_spacing(y1 - y0));
    let mut lines = Vec::new();
    let mut v = (x0 / gx).ceil() * gx;
    while v <= x1 {
        lines.push(vec![(v, y0), (v, y1)]);
        v += gx;
    }
    let mut v = (y0 / gy).ceil() * gy;
    while v <= y1 {
        lines.push(vec![(x0, v), (x1, v)]);
        v += gy;
    }
    chart
        .draw_series(lines.into_iter().map(|l| PathElement::new(l, grey)))
        .map_err(|e| err(e.to_string()))?;
    let frame = vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)];
    chart
        .draw_series(std::iter::once(PathElement::new(frame, BLACK)))
        .map_err(|e| err(e.to_string()))?;
    for c in curves {
        let colour = RGBColor(c.colour.0, c.colour.1, c.colour.2);
        let pts: Vec<(f64, f64)> = c
            .points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect();
        chart
            .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
            .map_err(|e| err(e.to_string()))?;
        chart
            .draw_series(c.marks.iter().map(|&p| Circle::new(p, 5, colour.filled())))
            .map_err(|e| err(e.to_string()))?;
    }
    root.present().map_err(|e| err(e.to_string()))?;
    Ok((gx, gy))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round spacings: 1, 2, 5 × 10^k, 3–8 lines over the span.
    #[test]
    fn grid_spacing_is_round() {
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
        assert!(close(grid_spacing(10.0), 2.0));
        assert!(close(grid_spacing(0.3), 0.05));
        assert!(close(grid_spacing(27.0), 5.0));
        for span in [0.013, 0.7, 3.3, 48.0, 910.0] {
            let n = span / grid_spacing(span);
            assert!((3.0..=8.0).contains(&n), "{span}: {n} lines");
        }
    }

    /// A PNG of the requested size is written.
    #[test]
    fn writes_a_png() {
        let dir = std::env::temp_dir().join(format!("delam-curves-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("c.png");
        let c = Curve {
            points: vec![(0.0, 0.0), (1.0, 2.0), (2.0, 3.0)],
            colour: (200, 0, 0),
            marks: vec![(2.0, 3.0)],
        };
        write_curves_png(&f, &[c], 320, 240).unwrap();
        let bytes = std::fs::read(&f).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        // IHDR width and height, big-endian at bytes 16..24.
        assert_eq!(u32::from_be_bytes(bytes[16..20].try_into().unwrap()), 320);
        assert_eq!(u32::from_be_bytes(bytes[20..24].try_into().unwrap()), 240);
        std::fs::remove_dir_all(&dir).ok();
    }
}
