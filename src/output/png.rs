//! A PNG picture of a mesh: solid cells outlined and tinted by body, interface cells drawn
//! over them (red: cohesive, grey: tied, black: initial crack), ply-axis ticks at the cell
//! centres, node-set nodes as dots. Pictures at least [`MIN_TEXT_WIDTH`] px wide have axes in
//! mm (frame, ticks at round values, labels and titles in the built-in stroke font,
//! [`super::font`]; equal scales in x and y) and a legend row above the plot naming each
//! colour. Used by `delam mesh --png` and for the pictures in docs/.

use std::path::Path;

use plotters::prelude::*;

use super::chart::{grid_spacing, tick_label};
use super::font::{Anchor, draw_text, text_width};
use crate::mesh::{InterfaceKind, Mesh};
use crate::{Error, Result};

/// Narrower pictures are drawn without axes and legend (the mesh alone).
pub const MIN_TEXT_WIDTH: u32 = 320;

/// Margins (px) of a picture with text: left, right, top (legend), bottom.
const MARGINS: [f64; 4] = [64.0, 18.0, 34.0, 46.0];

/// Where a picture puts the mesh: the shown range [lo − pad, hi + pad] (mm), the margins,
/// the plot's size and the picture's height (px), the scale (px per mm).
struct Layout {
    lo: [f64; 2],
    hi: [f64; 2],
    pad: f64,
    text: bool,
    margins: [f64; 4],
    plot: (f64, f64),
    height: u32,
    scale: f64,
}

fn layout(mesh: &Mesh, width: u32, window: Option<[f64; 4]>) -> Layout {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &mesh.nodes {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if let Some(w) = window {
        (lo, hi) = ([w[0], w[1]], [w[2], w[3]]);
    }
    let text = width >= MIN_TEXT_WIDTH;
    let margins = if text { MARGINS } else { [0.0; 4] };
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-12);
    let pad = 0.04 * span;
    let (sx, sy) = (hi[0] - lo[0] + 2.0 * pad, hi[1] - lo[1] + 2.0 * pad);
    let plot_w = f64::from(width) - margins[0] - margins[1];
    let plot_h = (plot_w * sy / sx).round().clamp(50.0, 4000.0);
    Layout {
        lo,
        hi,
        pad,
        text,
        margins,
        plot: (plot_w, plot_h),
        height: (plot_h + margins[2] + margins[3]) as u32,
        scale: plot_w / sx,
    }
}

/// Draw `mesh` into a `width`-pixel-wide PNG; `highlight` names node sets to mark; `window`
/// ([x_min, y_min, x_max, y_max], mm) zooms on a part of the mesh.
pub fn write_mesh_png(
    path: &Path,
    mesh: &Mesh,
    width: u32,
    highlight: &[&str],
    window: Option<[f64; 4]>,
) -> Result<()> {
    let l = layout(mesh, width, window);
    super::atomic::write_with(path, |tmp| {
        let root = BitMapBackend::new(tmp, (width, l.height)).into_drawing_area();
        render(&root, mesh, highlight, &l).map_err(|e| Error::File {
            file: path.display().to_string(),
            message: e,
        })
    })
}

fn render<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    mesh: &Mesh,
    highlight: &[&str],
    l: &Layout,
) -> std::result::Result<(), String> {
    let [ml, _, mt, _] = l.margins;
    let (plot_w, plot_h) = l.plot;
    let px = |p: [f64; 2]| -> (i32, i32) {
        (
            (ml + (p[0] - l.lo[0] + l.pad) * l.scale) as i32,
            (mt + plot_h - (p[1] - l.lo[1] + l.pad) * l.scale) as i32,
        )
    };
    draw(root, mesh, highlight, &px, [l.lo, l.hi], l.pad)?;
    if l.text {
        axes(
            root,
            [l.lo, l.hi],
            l.pad,
            &px,
            [ml, mt, plot_w, plot_h],
            highlight,
        )?;
    }
    root.present().map_err(|e| e.to_string())
}

/// The mesh itself: cells, interfaces, ply axes, marked sets.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    mesh: &Mesh,
    highlight: &[&str],
    px: &dyn Fn([f64; 2]) -> (i32, i32),
    [lo, hi]: [[f64; 2]; 2],
    pad: f64,
) -> std::result::Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let in_view = |p: [f64; 2]| {
        p[0] >= lo[0] - pad && p[0] <= hi[0] + pad && p[1] >= lo[1] - pad && p[1] <= hi[1] + pad
    };
    root.fill(&WHITE).map_err(e)?;
    for c in mesh
        .solids
        .iter()
        .filter(|c| in_view(mesh.nodes[c.nodes[8]]))
    {
        let ring = [0, 4, 1, 5, 2, 6, 3, 7];
        let pts: Vec<(i32, i32)> = ring.iter().map(|&k| px(mesh.nodes[c.nodes[k]])).collect();
        let angle = mesh.bodies[c.body].fibre_angle_deg;
        let tint = PALETTE[(angle.abs() / 45.0).round() as usize % PALETTE.len()];
        root.draw(&Polygon::new(pts.clone(), tint.filled()))
            .map_err(e)?;
        let mut closed = pts.clone();
        closed.push(pts[0]);
        root.draw(&PathElement::new(closed, RGBColor(90, 90, 90)))
            .map_err(e)?;
        let centre = mesh.nodes[c.nodes[8]];
        let phi = c.frame.angle_at(centre);
        let h = 0.25
            * ((mesh.nodes[c.nodes[0]][0] - mesh.nodes[c.nodes[2]][0])
                .hypot(mesh.nodes[c.nodes[0]][1] - mesh.nodes[c.nodes[2]][1]));
        let a = [centre[0] - h * phi.cos(), centre[1] - h * phi.sin()];
        let b = [centre[0] + h * phi.cos(), centre[1] + h * phi.sin()];
        root.draw(&PathElement::new(vec![px(a), px(b)], AXIS))
            .map_err(e)?;
    }
    for c in mesh
        .interfaces
        .iter()
        .filter(|c| in_view(mesh.nodes[c.bottom[0]]))
    {
        let colour = match (c.pre_released, c.kind) {
            (true, _) => BLACK,
            (false, InterfaceKind::Tied) => TIED,
            (false, InterfaceKind::Cohesive) => COHESIVE,
        };
        let pts: Vec<(i32, i32)> = c.bottom.iter().map(|&n| px(mesh.nodes[n])).collect();
        root.draw(&PathElement::new(pts, colour.stroke_width(2)))
            .map_err(e)?;
    }
    for name in highlight {
        if let Some(set) = mesh.node_sets.get(*name) {
            for &n in set.iter().filter(|&&n| in_view(mesh.nodes[n])) {
                root.draw(&Circle::new(px(mesh.nodes[n]), 3, SET.filled()))
                    .map_err(e)?;
            }
        }
    }
    Ok(())
}

const PALETTE: [RGBColor; 4] = [
    RGBColor(200, 220, 255),
    RGBColor(255, 230, 190),
    RGBColor(210, 245, 210),
    RGBColor(240, 210, 240),
];
const AXIS: RGBColor = RGBColor(0, 0, 160);
const TIED: RGBColor = RGBColor(150, 150, 150);
const COHESIVE: RGBColor = RGBColor(220, 0, 0);
const SET: RGBColor = RGBColor(0, 140, 0);

/// The frame with ticks and labels in mm, the axis titles and the legend row: over the plot
/// [x, y, w, h] (px) showing [lo − pad, hi + pad] (mm).
fn axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    [lo, hi]: [[f64; 2]; 2],
    pad: f64,
    px: &dyn Fn([f64; 2]) -> (i32, i32),
    [x, y, w, h]: [f64; 4],
    highlight: &[&str],
) -> std::result::Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let ir = |a: f64, b: f64| (a.round() as i32, b.round() as i32);
    // Clear the margins the cells may have run into, then the frame.
    for r in [
        [0.0, 0.0, x, y + h + 60.0],
        [x + w, 0.0, x + w + 60.0, y + h + 60.0],
        [0.0, 0.0, x + w + 60.0, y],
        [0.0, y + h, x + w + 60.0, y + h + 60.0],
    ] {
        root.draw(&Rectangle::new(
            [ir(r[0], r[1]), ir(r[2], r[3])],
            WHITE.filled(),
        ))
        .map_err(e)?;
    }
    root.draw(&Rectangle::new([ir(x, y), ir(x + w, y + h)], BLACK))
        .map_err(e)?;
    const SIZE: f64 = 10.0;
    for k in 0..2 {
        let (a, b) = (lo[k] - pad, hi[k] + pad);
        let g = grid_spacing(b - a);
        let mut v = (a / g).ceil() * g;
        while v <= b + 1e-9 * g {
            let p = if k == 0 {
                px([v, lo[1]])
            } else {
                px([lo[0], v])
            };
            let label = tick_label(v, g);
            if k == 0 {
                let t = f64::from(p.0);
                root.draw(&PathElement::new(
                    vec![ir(t, y + h), ir(t, y + h - 6.0)],
                    BLACK,
                ))
                .map_err(e)?;
                draw_text(
                    root,
                    &label,
                    (t, y + h + 12.0),
                    SIZE,
                    Anchor::Centre,
                    false,
                    BLACK,
                )?;
            } else {
                let t = f64::from(p.1);
                root.draw(&PathElement::new(vec![ir(x, t), ir(x + 6.0, t)], BLACK))
                    .map_err(e)?;
                draw_text(
                    root,
                    &label,
                    (x - 5.0, t),
                    SIZE,
                    Anchor::Right,
                    false,
                    BLACK,
                )?;
            }
            v += g;
        }
    }
    draw_text(
        root,
        "x (mm)",
        (x + 0.5 * w, y + h + 32.0),
        11.0,
        Anchor::Centre,
        false,
        BLACK,
    )?;
    draw_text(
        root,
        "y (mm)",
        (14.0, y + 0.5 * h),
        11.0,
        Anchor::Centre,
        true,
        BLACK,
    )?;
    // Legend row: what each colour means.
    let mut entries: Vec<(String, RGBColor)> = vec![
        ("cohesive interface".into(), COHESIVE),
        ("tied".into(), TIED),
        ("initial crack".into(), BLACK),
        ("ply fibre axis".into(), AXIS),
    ];
    if !highlight.is_empty() {
        entries.push((format!("set {}", highlight.join(", ")), SET));
    }
    let widths: f64 = entries
        .iter()
        .map(|(l, _)| 22.0 + text_width(l, SIZE) + 14.0)
        .sum();
    let size = if widths > w { SIZE * w / widths } else { SIZE };
    let mut at = x;
    let row = 0.5 * y;
    for (label, colour) in &entries {
        root.draw(&PathElement::new(
            vec![ir(at, row), ir(at + 16.0, row)],
            colour.stroke_width(3),
        ))
        .map_err(e)?;
        draw_text(
            root,
            label,
            (at + 20.0, row),
            size,
            Anchor::Left,
            false,
            BLACK,
        )?;
        at += 22.0 * size / SIZE + text_width(label, size) + 14.0 * size / SIZE;
    }
    Ok(())
}

/// Largest picture width (pixels).
pub const MAX_WIDTH: u32 = 20_000;

/// Check a picture request before anything is written: a width of 1 to [`MAX_WIDTH`] pixels,
/// marked node sets that exist, a window with x_min < x_max and y_min < y_max.
pub fn check_request(
    mesh: &Mesh,
    width: u32,
    highlight: &[&str],
    window: Option<[f64; 4]>,
) -> Result<()> {
    if !(1..=MAX_WIDTH).contains(&width) {
        return Err(Error::invalid(
            "--png",
            width,
            format!("a picture width of 1 to {MAX_WIDTH} pixels"),
        ));
    }
    for name in highlight {
        if !mesh.node_sets.contains_key(*name) {
            let known: Vec<&str> = mesh.node_sets.keys().map(String::as_str).collect();
            return Err(Error::invalid(
                "--mark",
                name,
                format!("a node set of the model: one of {}", known.join(", ")),
            ));
        }
    }
    if let Some(w) = window
        && !(w.iter().all(|v| v.is_finite()) && w[0] < w[2] && w[1] < w[3])
    {
        return Err(Error::invalid(
            "--window",
            format!("{},{},{},{}", w[0], w[1], w[2], w[3]),
            "x_min,y_min,x_max,y_max (mm) with x_min < x_max and y_min < y_max",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;
    use crate::model::Model;

    /// Pixels of an RGB buffer inside [x0, x1) × [y0, y1) that pass `pick`.
    fn count(
        buf: &[u8],
        width: u32,
        (x0, y0, x1, y1): (u32, u32, u32, u32),
        pick: impl Fn(&[u8]) -> bool,
    ) -> usize {
        (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| 3 * (y * width + x) as usize))
            .filter(|&k| pick(&buf[k..k + 3]))
            .count()
    }

    /// The mesh picture has axes and a legend (issue 13): the bottom margin holds the x tick
    /// labels and title, the left one the y labels and title, the top row the legend with its
    /// red cohesive-interface entry; a picture narrower than MIN_TEXT_WIDTH has no margins.
    #[test]
    fn mesh_picture_has_axes_and_a_legend() {
        let case = Case::load(Path::new("cases/chang-springer/bend-a90-rh1-out.toml")).unwrap();
        let model = Model::build(&case).unwrap();
        let width = 600;
        let l = layout(&model.mesh, width, None);
        let mut buf = vec![0u8; 3 * (width * l.height) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (width, l.height)).into_drawing_area();
            render(&root, &model.mesh, &["load"], &l).unwrap();
        }
        let dark = |p: &[u8]| p.iter().all(|&c| c < 128);
        let red = |p: &[u8]| p[0] > 180 && p[1] < 60 && p[2] < 60;
        let bottom = (l.margins[0] as u32, l.height - 40, width, l.height);
        let left = (0, l.margins[2] as u32, 56, l.height - l.margins[3] as u32);
        let top = (0, 0, width, 30);
        // Measured 242 (bottom), 197 (left), 64 red and 751 dark (legend) stroke pixels;
        // bounds about half of each: no text at all gives 0.
        assert!(count(&buf, width, bottom, dark) > 120);
        assert!(count(&buf, width, left, dark) > 100);
        assert!(count(&buf, width, top, red) > 30);
        assert!(count(&buf, width, top, dark) > 350);
        let small = layout(&model.mesh, MIN_TEXT_WIDTH - 1, None);
        assert_eq!(small.margins, [0.0; 4]);
    }
}
