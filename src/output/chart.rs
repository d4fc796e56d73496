//! Labelled charts as PNG: x–y line charts (title, axis titles with units, tick labels at
//! round values, a legend, marked points with their own labels) and grouped bar charts (the
//! Table 2 chart: ours beside the paper). Text is drawn with the built-in stroke font
//! ([`super::font`]); every picture is written atomically.
//!
//! **Ticks.** The spacing g is the smallest of 1, 2, 5 × 10^k not below span/8
//! ([`grid_spacing`]), the labels carry just enough decimals for g; an axis whose values
//! exceed 10⁵ in magnitude or whose spacing is below 10⁻³ is written in units of 10^e
//! (the exponent in the axis title, "×1e-6"), e the power of ten of the largest value.

use std::path::Path;

use plotters::prelude::*;

use super::font::{Anchor, draw_text, text_width};
use crate::{Error, Result};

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

/// A tick label of `v` on a grid of spacing `g`: as many decimals as g needs.
pub fn tick_label(v: f64, g: f64) -> String {
    let decimals = if g >= 1.0 {
        0
    } else {
        (-(g.log10()) - 1e-9).ceil().max(0.0) as usize
    };
    let v = if v.abs() < 1e-9 * g { 0.0 } else { v };
    format!("{v:.decimals$}")
}

/// The power of ten an axis over [lo, hi] with spacing g is written in (0: plain numbers).
pub fn axis_exponent(lo: f64, hi: f64, g: f64) -> i32 {
    let m = lo.abs().max(hi.abs());
    if m > 1e5 || (g < 1e-3 && m > 0.0) {
        m.log10().floor() as i32
    } else {
        0
    }
}

/// A marked point with its label (e.g. "first failure 12.55 N").
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// The point (x, y).
    pub point: (f64, f64),
    /// Its label, drawn beside it.
    pub label: String,
}

/// One curve of a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry.
    pub label: String,
    /// Points (x, y); non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// Colour (RGB).
    pub colour: (u8, u8, u8),
    /// Points drawn as filled circles with their labels.
    pub marks: Vec<Mark>,
}

/// An x–y chart.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// x-axis title with its unit, e.g. "displacement (mm)".
    pub x_label: String,
    /// y-axis title with its unit.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
}

/// Colours of successive curves (red, blue, green, orange, purple, brown, teal, grey).
pub const COLOURS: [(u8, u8, u8); 8] = [
    (200, 30, 30),
    (30, 80, 200),
    (20, 140, 40),
    (230, 130, 0),
    (130, 50, 170),
    (140, 80, 40),
    (0, 150, 150),
    (100, 100, 100),
];

/// What was drawn: the data range and grid spacing of each axis, in the data's units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axes {
    /// x range drawn.
    pub x: (f64, f64),
    /// y range drawn.
    pub y: (f64, f64),
    /// Grid spacing (x, y).
    pub grid: (f64, f64),
}

const MARGIN_LEFT: f64 = 78.0;
const MARGIN_RIGHT: f64 = 24.0;
const MARGIN_TOP: f64 = 40.0;
const MARGIN_BOTTOM: f64 = 58.0;
const TICK_SIZE: f64 = 11.0;
const TITLE_SIZE: f64 = 14.0;

/// Cap height and centre x of a title in a picture `w` px wide over the plot [pl, pr]:
/// [`TITLE_SIZE`], shrunk to fit between 8 px margins if the text is wider; centred over the
/// plot where it fits there, else moved just enough to stay inside the picture.
fn title_layout(title: &str, w: f64, pl: f64, pr: f64) -> (f64, f64) {
    let avail = w - 16.0;
    let tw = text_width(title, TITLE_SIZE);
    let size = if tw > avail {
        TITLE_SIZE * avail / tw
    } else {
        TITLE_SIZE
    };
    let half = 0.5 * text_width(title, size);
    let centre = (0.5 * (pl + pr)).min(w - 8.0 - half).max(8.0 + half);
    (size, centre)
}

fn file_error(path: &Path) -> impl Fn(String) -> Error + '_ {
    move |e| Error::File {
        file: path.display().to_string(),
        message: format!("cannot draw the picture: {e}"),
    }
}

fn rgb(c: (u8, u8, u8)) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// The data range of the chart's points and marks: from 0 (or the smallest value, if
/// negative) to 5 % beyond the largest.
fn range(chart: &Chart) -> ((f64, f64), (f64, f64)) {
    let (mut lo, mut hi) = ([0.0f64; 2], [f64::NEG_INFINITY; 2]);
    for s in &chart.series {
        for &(x, y) in s.points.iter().chain(s.marks.iter().map(|m| &m.point)) {
            if x.is_finite() && y.is_finite() {
                lo = [lo[0].min(x), lo[1].min(y)];
                hi = [hi[0].max(x), hi[1].max(y)];
            }
        }
    }
    let pad = |l: f64, h: f64| {
        let h = if h > l { h } else { l + 1.0 };
        (l - 0.05 * (h - l) * f64::from(l < 0.0), h + 0.05 * (h - l))
    };
    (pad(lo[0], hi[0].max(lo[0])), pad(lo[1], hi[1].max(lo[1])))
}

/// Draw `chart` into a `width` × `height` PNG at `path` (atomically).
pub fn write_chart_png(path: &Path, chart: &Chart, width: u32, height: u32) -> Result<Axes> {
    let (xr, yr) = range(chart);
    let mut axes = None;
    super::atomic::write_with(path, |tmp| {
        let root = BitMapBackend::new(tmp, (width, height)).into_drawing_area();
        axes = Some(draw_chart(&root, chart, xr, yr).map_err(file_error(path))?);
        Ok(())
    })?;
    Ok(axes.expect("drawn"))
}

/// Draw `chart` over the data ranges `xr`, `yr` on `root` (any plotters backend).
pub fn draw_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> std::result::Result<Axes, String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let (width, height) = root.dim_in_pixel();
    root.fill(&WHITE).map_err(e)?;
    let (w, h) = (f64::from(width), f64::from(height));
    let (pl, pr, pt, pb) = (MARGIN_LEFT, w - MARGIN_RIGHT, MARGIN_TOP, h - MARGIN_BOTTOM);
    let px = |x: f64| pl + (x - x0) / (x1 - x0) * (pr - pl);
    let py = |y: f64| pb - (y - y0) / (y1 - y0) * (pb - pt);
    let ipt = |x: f64, y: f64| (px(x).round() as i32, py(y).round() as i32);
    let (gx, gy) = (grid_spacing(x1 - x0), grid_spacing(y1 - y0));
    let (ex, ey) = (axis_exponent(x0, x1, gx), axis_exponent(y0, y1, gy));
    let grey = RGBColor(222, 222, 222);
    let black = RGBColor(0, 0, 0);
    // Grid and tick labels: x below the plot, y left of it.
    for (vertical, (lo, hi), g, ex) in [(true, (x0, x1), gx, ex), (false, (y0, y1), gy, ey)] {
        let s = 10f64.powi(ex);
        let mut v = (lo / g).ceil() * g;
        while v <= hi + 1e-9 * g {
            let (line, at, anchor) = if vertical {
                (
                    vec![ipt(v, y0), ipt(v, y1)],
                    (px(v), pb + 14.0),
                    Anchor::Centre,
                )
            } else {
                (
                    vec![ipt(x0, v), ipt(x1, v)],
                    (pl - 6.0, py(v)),
                    Anchor::Right,
                )
            };
            root.draw(&PathElement::new(line, grey)).map_err(e)?;
            let label = tick_label(v / s, g / s);
            draw_text(root, &label, at, TICK_SIZE, anchor, false, black)?;
            v += g;
        }
    }
    let frame = vec![
        ipt(x0, y0),
        ipt(x1, y0),
        ipt(x1, y1),
        ipt(x0, y1),
        ipt(x0, y0),
    ];
    root.draw(&PathElement::new(frame, black)).map_err(e)?;
    // Titles.
    let with_exp = |label: &str, e: i32| {
        if e == 0 {
            label.to_string()
        } else {
            format!("{label} ×1e{e}")
        }
    };
    let (size, centre) = title_layout(&chart.title, w, pl, pr);
    draw_text(
        root,
        &chart.title,
        (centre, 0.5 * pt),
        size,
        Anchor::Centre,
        false,
        black,
    )?;
    draw_text(
        root,
        &with_exp(&chart.x_label, ex),
        (0.5 * (pl + pr), h - 18.0),
        12.0,
        Anchor::Centre,
        false,
        black,
    )?;
    draw_text(
        root,
        &with_exp(&chart.y_label, ey),
        (16.0, 0.5 * (pt + pb)),
        12.0,
        Anchor::Centre,
        true,
        black,
    )?;
    // Curves and marks.
    for s in &chart.series {
        let c = rgb(s.colour);
        let pts: Vec<(i32, i32)> = s
            .points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|&(x, y)| ipt(x, y))
            .collect();
        root.draw(&PathElement::new(pts, c.stroke_width(2)))
            .map_err(e)?;
    }
    // Marks are counted over all curves, so that the labels of marks at one point (the
    // first failures of runs that agree) are stacked, not drawn over each other.
    let mut k = 0usize;
    for s in &chart.series {
        let c = rgb(s.colour);
        for m in s
            .marks
            .iter()
            .filter(|m| m.point.0.is_finite() && m.point.1.is_finite())
        {
            let p = ipt(m.point.0, m.point.1);
            root.draw(&Circle::new(p, 5, c.filled())).map_err(e)?;
            root.draw(&Circle::new(p, 5, black)).map_err(e)?;
            let tw = text_width(&m.label, TICK_SIZE);
            // Right of the point, or left of it if the label would leave the plot.
            let (x, anchor) = if f64::from(p.0) + 10.0 + tw < pr {
                (f64::from(p.0) + 10.0, Anchor::Left)
            } else {
                (f64::from(p.0) - 10.0, Anchor::Right)
            };
            // Alternately below and above the point, each pair one line further out, so
            // that close marks stay readable.
            let side = if k % 2 == 0 { 1.0 } else { -1.0 };
            let dy = side * 14.0 * (1 + k / 2) as f64;
            let y = (f64::from(p.1) + dy).clamp(pt + 8.0, pb - 8.0);
            draw_text(root, &m.label, (x, y), TICK_SIZE, anchor, false, c)?;
            k += 1;
        }
    }
    // Legend, in the upper corner with fewer points under it.
    let named: Vec<&Series> = chart
        .series
        .iter()
        .filter(|s| !s.label.is_empty())
        .collect();
    if !named.is_empty() {
        let lw = named
            .iter()
            .map(|s| text_width(&s.label, TICK_SIZE))
            .fold(0.0, f64::max)
            + 44.0;
        let lh = 18.0 * named.len() as f64 + 8.0;
        let count = |bx: f64| {
            chart
                .series
                .iter()
                .flat_map(|s| &s.points)
                .filter(|&&(x, y)| {
                    let (a, b) = (px(x), py(y));
                    a >= bx && a <= bx + lw && b >= pt && b <= pt + lh + 10.0
                })
                .count()
        };
        let (left, right) = (pl + 10.0, pr - 10.0 - lw);
        let bx = if count(left) <= count(right) {
            left
        } else {
            right
        };
        let by = pt + 10.0;
        let ir = |x: f64, y: f64| (x.round() as i32, y.round() as i32);
        root.draw(&Rectangle::new(
            [ir(bx, by), ir(bx + lw, by + lh)],
            WHITE.filled(),
        ))
        .map_err(e)?;
        root.draw(&Rectangle::new(
            [ir(bx, by), ir(bx + lw, by + lh)],
            RGBColor(150, 150, 150),
        ))
        .map_err(e)?;
        for (k, s) in named.iter().enumerate() {
            let y = by + 13.0 + 18.0 * k as f64;
            root.draw(&PathElement::new(
                vec![ir(bx + 8.0, y), ir(bx + 32.0, y)],
                rgb(s.colour).stroke_width(3),
            ))
            .map_err(e)?;
            draw_text(
                root,
                &s.label,
                (bx + 38.0, y),
                TICK_SIZE,
                Anchor::Left,
                false,
                black,
            )?;
        }
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(Axes {
        x: (x0, x1),
        y: (y0, y1),
        grid: (gx, gy),
    })
}

/// A grouped bar chart: one group per category (its label may hold `\n` for a second line),
/// one bar per entry of `groups` ((legend label, colour)) with `values[category][group]`
/// (a missing value leaves a gap); each bar carries its value.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Bars {
    /// Title above the plot.
    pub title: String,
    /// y-axis title with its unit.
    pub y_label: String,
    /// Category labels.
    pub categories: Vec<String>,
    /// Bar groups: legend label and colour.
    pub groups: Vec<(String, (u8, u8, u8))>,
    /// values[category][group].
    pub values: Vec<Vec<Option<f64>>>,
}

/// Draw `bars` into a `width` × `height` PNG at `path` (atomically). Returns the y grid
/// spacing.
pub fn write_bars_png(path: &Path, bars: &Bars, width: u32, height: u32) -> Result<f64> {
    let mut g = 0.0;
    super::atomic::write_with(path, |tmp| {
        let root = BitMapBackend::new(tmp, (width, height)).into_drawing_area();
        g = draw_bars(&root, bars).map_err(file_error(path))?;
        Ok(())
    })?;
    Ok(g)
}

/// Draw `bars` on `root` (any plotters backend); returns the y grid spacing.
pub fn draw_bars<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    bars: &Bars,
) -> std::result::Result<f64, String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let (width, height) = root.dim_in_pixel();
    root.fill(&WHITE).map_err(e)?;
    let (w, h) = (f64::from(width), f64::from(height));
    let (pl, pr, pt, pb) = (
        MARGIN_LEFT,
        w - MARGIN_RIGHT,
        MARGIN_TOP + 20.0,
        h - MARGIN_BOTTOM - 14.0,
    );
    let top = bars
        .values
        .iter()
        .flatten()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    let y1 = if top > 0.0 { 1.12 * top } else { 1.0 };
    let gy = grid_spacing(y1);
    let py = |y: f64| pb - y / y1 * (pb - pt);
    let ir = |x: f64, y: f64| (x.round() as i32, y.round() as i32);
    let black = RGBColor(0, 0, 0);
    let mut v = 0.0;
    while v <= y1 + 1e-9 * gy {
        root.draw(&PathElement::new(
            vec![ir(pl, py(v)), ir(pr, py(v))],
            RGBColor(222, 222, 222),
        ))
        .map_err(e)?;
        draw_text(
            root,
            &tick_label(v, gy),
            (pl - 6.0, py(v)),
            TICK_SIZE,
            Anchor::Right,
            false,
            black,
        )?;
        v += gy;
    }
    root.draw(&PathElement::new(
        vec![ir(pl, pt), ir(pl, pb), ir(pr, pb)],
        black,
    ))
    .map_err(e)?;
    let n = bars.categories.len().max(1) as f64;
    let slot = (pr - pl) / n;
    let m = bars.groups.len().max(1) as f64;
    let bw = 0.8 * slot / m;
    for (k, cat) in bars.categories.iter().enumerate() {
        let x0 = pl + slot * k as f64 + 0.1 * slot;
        for (j, (_, colour)) in bars.groups.iter().enumerate() {
            let Some(Some(val)) = bars.values.get(k).and_then(|r| r.get(j)) else {
                continue;
            };
            if !val.is_finite() {
                continue;
            }
            let a = x0 + bw * j as f64;
            root.draw(&Rectangle::new(
                [ir(a + 1.0, py(*val)), ir(a + bw - 1.0, pb)],
                rgb(*colour).filled(),
            ))
            .map_err(e)?;
            draw_text(
                root,
                &format!("{val:.1}"),
                (a + 0.5 * bw, py(*val) - 9.0),
                9.0,
                Anchor::Centre,
                false,
                black,
            )?;
        }
        // Shrunk to the slot's width if a line is wider (no label runs into the next).
        let widest = cat
            .lines()
            .map(|l| text_width(l, TICK_SIZE))
            .fold(0.0, f64::max);
        let size = if widest > 0.85 * slot {
            TICK_SIZE * 0.85 * slot / widest
        } else {
            TICK_SIZE
        };
        for (l, line) in cat.lines().enumerate() {
            draw_text(
                root,
                line,
                (pl + slot * (k as f64 + 0.5), pb + 14.0 + 15.0 * l as f64),
                size,
                Anchor::Centre,
                false,
                black,
            )?;
        }
    }
    let (size, centre) = title_layout(&bars.title, w, pl, pr);
    draw_text(
        root,
        &bars.title,
        (centre, 0.5 * MARGIN_TOP),
        size,
        Anchor::Centre,
        false,
        black,
    )?;
    draw_text(
        root,
        &bars.y_label,
        (16.0, 0.5 * (pt + pb)),
        12.0,
        Anchor::Centre,
        true,
        black,
    )?;
    // Legend in a row under the title.
    let mut x = pl + 10.0;
    for (label, colour) in &bars.groups {
        let y = pt - 12.0;
        root.draw(&Rectangle::new(
            [ir(x, y - 6.0), ir(x + 18.0, y + 6.0)],
            rgb(*colour).filled(),
        ))
        .map_err(e)?;
        draw_text(
            root,
            label,
            (x + 24.0, y),
            TICK_SIZE,
            Anchor::Left,
            false,
            black,
        )?;
        x += 24.0 + text_width(label, TICK_SIZE) + 24.0;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(gy)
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

    /// Tick labels carry the decimals of the spacing; large or tiny axes get an exponent.
    #[test]
    fn tick_labels_and_exponents() {
        assert_eq!(tick_label(10.0, 2.0), "10");
        assert_eq!(tick_label(0.15, 0.05), "0.15");
        assert_eq!(tick_label(0.2, 0.1), "0.2");
        assert_eq!(tick_label(-1e-17, 0.1), "0.0");
        assert_eq!(axis_exponent(0.0, 3.0e-4, 5.0e-5), -4);
        assert_eq!(axis_exponent(0.0, 2.0e6, 5.0e5), 6);
        assert_eq!(axis_exponent(0.0, 14.0, 2.0), 0);
    }

    /// Dark pixels of an RGB buffer inside the pixel box [x0, x1) × [y0, y1).
    fn dark(buf: &[u8], width: u32, (x0, y0, x1, y1): (u32, u32, u32, u32)) -> usize {
        let mut n = 0;
        for y in y0..y1 {
            for x in x0..x1 {
                let k = 3 * (y * width + x) as usize;
                n += usize::from(buf[k] < 128 && buf[k + 1] < 128 && buf[k + 2] < 128);
            }
        }
        n
    }

    /// Text is drawn: the title strip, the tick-label column and the x-title strip hold dark
    /// strokes with labels and none without them (the font draws; the layout puts text
    /// where the margins are).
    #[test]
    fn titles_and_tick_labels_are_drawn_in_the_margins() {
        let (w, h) = (400u32, 300u32);
        let draw = |chart: &Chart| {
            let mut buf = vec![0u8; 3 * (w * h) as usize];
            {
                let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
                draw_chart(&root, chart, (0.0, 2.0), (0.0, 4.0)).unwrap();
            }
            buf
        };
        let bare = Chart {
            series: vec![Series {
                label: String::new(),
                points: vec![(0.0, 0.0), (2.0, 4.0)],
                colour: COLOURS[1],
                marks: vec![],
            }],
            ..Chart::default()
        };
        let labelled = Chart {
            title: "LOAD".into(),
            x_label: "displacement (mm)".into(),
            y_label: "load (N)".into(),
            ..bare.clone()
        };
        let (a, b) = (draw(&bare), draw(&labelled));
        let title = (100, 5, 300, 35);
        let x_title = (100, h - 30, 300, h - 4);
        let y_title = (4, 60, 28, 240);
        assert_eq!(dark(&a, w, title), 0);
        assert_eq!(dark(&a, w, x_title), 0);
        assert_eq!(dark(&a, w, y_title), 0);
        // Each title is tens of stroke pixels at 12–14 px.
        assert!(dark(&b, w, title) > 40, "{}", dark(&b, w, title));
        assert!(dark(&b, w, x_title) > 40);
        assert!(dark(&b, w, y_title) > 40);
        // Tick labels left of the plot (0 … 4 on y) are there in both.
        assert!(dark(&a, w, (20, 40, 72, h - 58)) > 40);
    }

    /// A title wider than the picture is shrunk to fit inside it with 8 px to spare (the
    /// Table 2 chart's title, 894 px at 14 px, in an 800 px picture); a short one keeps its
    /// size and stays centred over the plot.
    #[test]
    fn a_long_title_is_shrunk_into_the_picture() {
        let long = "Chang-Springer Table 2: first-failure F/(W H), delam beside the paper";
        let (w, pl, pr) = (800.0, MARGIN_LEFT, 800.0 - MARGIN_RIGHT);
        assert!(text_width(long, TITLE_SIZE) > w, "the case this guards");
        let (size, c) = title_layout(long, w, pl, pr);
        let half = 0.5 * text_width(long, size);
        assert!(size < TITLE_SIZE && c - half >= 8.0 - 1e-9 && c + half <= w - 8.0 + 1e-9);
        assert!((c + half - (w - 8.0)).abs() < 1e-9 || (c - half - 8.0).abs() < 1e-9);
        let (size, c) = title_layout("LOAD", w, pl, pr);
        assert_eq!((size, c), (TITLE_SIZE, 0.5 * (pl + pr)));
    }

    fn png_size(f: &Path) -> (u32, u32) {
        let bytes = std::fs::read(f).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        (
            u32::from_be_bytes(bytes[16..20].try_into().unwrap()),
            u32::from_be_bytes(bytes[20..24].try_into().unwrap()),
        )
    }

    /// A chart and a bar chart of the requested size are written, with the axes' ranges
    /// from 0 to 5 % beyond the largest value, and no temporary file stays behind.
    #[test]
    fn writes_charts() {
        let dir = std::env::temp_dir().join(format!("delam-chart-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("c.png");
        let chart = Chart {
            title: "load against displacement".into(),
            x_label: "displacement (mm)".into(),
            y_label: "load (N)".into(),
            series: vec![Series {
                label: "quasi-static".into(),
                points: vec![(0.0, 0.0), (1.0, 2.0), (2.0, 4.0)],
                colour: COLOURS[0],
                marks: vec![Mark {
                    point: (2.0, 4.0),
                    label: "first failure 4.0 N".into(),
                }],
            }],
        };
        let axes = write_chart_png(&f, &chart, 640, 400).unwrap();
        assert_eq!(png_size(&f), (640, 400));
        assert!((axes.x.1 - 2.1).abs() < 1e-12 && (axes.y.1 - 4.2).abs() < 1e-12);
        let b = dir.join("b.png");
        let bars = Bars {
            title: "Table 2".into(),
            y_label: "F/(W H) (MPa)".into(),
            categories: vec!["a90\nR/H 1".into(), "a120\nR/H 1".into()],
            groups: vec![("delam".into(), COLOURS[0]), ("paper".into(), COLOURS[7])],
            values: vec![vec![Some(12.5), Some(17.0)], vec![None, Some(20.0)]],
        };
        let g = write_bars_png(&b, &bars, 500, 300).unwrap();
        assert_eq!(png_size(&b), (500, 300));
        assert!((g - 5.0).abs() < 1e-12, "{g}");
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with('.'))
            .collect();
        assert!(left.is_empty(), "{left:?}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
