//! A PNG picture of a mesh (no text, so no font dependency): solid cells outlined and tinted
//! by body, interface cells drawn over them (red: cohesive, grey: tied, black: initial crack),
//! ply-axis ticks at the cell centres, node-set nodes as dots. Used by `delam mesh --png` and
//! for the pictures in docs/.

use std::path::Path;

use plotters::prelude::*;

use crate::mesh::{InterfaceKind, Mesh};
use crate::{Error, Result};

/// Draw `mesh` into a `width`-pixel-wide PNG; `highlight` names node sets to mark; `window`
/// ([x_min, y_min, x_max, y_max], mm) zooms on a part of the mesh.
pub fn write_mesh_png(
    path: &Path,
    mesh: &Mesh,
    width: u32,
    highlight: &[&str],
    window: Option<[f64; 4]>,
) -> Result<()> {
    let err = |e: String| Error::File {
        file: path.display().to_string(),
        message: e,
    };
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
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-12);
    let pad = 0.04 * span;
    let (sx, sy) = (hi[0] - lo[0] + 2.0 * pad, hi[1] - lo[1] + 2.0 * pad);
    let height = ((width as f64) * sy / sx).round().clamp(50.0, 4000.0) as u32;
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    let in_view = |p: [f64; 2]| {
        p[0] >= lo[0] - pad && p[0] <= hi[0] + pad && p[1] >= lo[1] - pad && p[1] <= hi[1] + pad
    };
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let scale = width as f64 / sx;
    let px = |p: [f64; 2]| -> (i32, i32) {
        (
            ((p[0] - lo[0] + pad) * scale) as i32,
            (height as f64 - (p[1] - lo[1] + pad) * scale) as i32,
        )
    };
    let palette = [
        RGBColor(200, 220, 255),
        RGBColor(255, 230, 190),
        RGBColor(210, 245, 210),
        RGBColor(240, 210, 240),
    ];
    for c in mesh
        .solids
        .iter()
        .filter(|c| in_view(mesh.nodes[c.nodes[8]]))
    {
        let ring = [0, 4, 1, 5, 2, 6, 3, 7];
        let pts: Vec<(i32, i32)> = ring.iter().map(|&k| px(mesh.nodes[c.nodes[k]])).collect();
        let angle = mesh.bodies[c.body].fibre_angle_deg;
        let tint = palette[(angle.abs() / 45.0).round() as usize % palette.len()];
        root.draw(&Polygon::new(pts.clone(), tint.filled()))
            .map_err(|e| err(e.to_string()))?;
        let mut closed = pts.clone();
        closed.push(pts[0]);
        root.draw(&PathElement::new(closed, RGBColor(90, 90, 90)))
            .map_err(|e| err(e.to_string()))?;
        let centre = mesh.nodes[c.nodes[8]];
        let phi = c.frame.angle_at(centre);
        let h = 0.25
            * ((mesh.nodes[c.nodes[0]][0] - mesh.nodes[c.nodes[2]][0])
                .hypot(mesh.nodes[c.nodes[0]][1] - mesh.nodes[c.nodes[2]][1]));
        let a = [centre[0] - h * phi.cos(), centre[1] - h * phi.sin()];
        let b = [centre[0] + h * phi.cos(), centre[1] + h * phi.sin()];
        root.draw(&PathElement::new(vec![px(a), px(b)], RGBColor(0, 0, 160)))
            .map_err(|e| err(e.to_string()))?;
    }
    for c in mesh
        .interfaces
        .iter()
        .filter(|c| in_view(mesh.nodes[c.bottom[0]]))
    {
        let colour = match (c.pre_released, c.kind) {
            (true, _) => BLACK,
            (false, InterfaceKind::Tied) => RGBColor(150, 150, 150),
            (false, InterfaceKind::Cohesive) => RGBColor(220, 0, 0),
        };
        let pts: Vec<(i32, i32)> = c.bottom.iter().map(|&n| px(mesh.nodes[n])).collect();
        root.draw(&PathElement::new(pts, colour.stroke_width(2)))
            .map_err(|e| err(e.to_string()))?;
    }
    for name in highlight {
        if let Some(set) = mesh.node_sets.get(*name) {
            for &n in set.iter().filter(|&&n| in_view(mesh.nodes[n])) {
                root.draw(&Circle::new(
                    px(mesh.nodes[n]),
                    3,
                    RGBColor(0, 140, 0).filled(),
                ))
                .map_err(|e| err(e.to_string()))?;
            }
        }
    }
    root.present().map_err(|e| err(e.to_string()))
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
