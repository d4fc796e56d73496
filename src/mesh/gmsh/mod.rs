//! Import of Gmsh meshes: the `.msh` format 4.1, ASCII (`docs/gmsh.md` tells how to make one).
//!
//! What becomes what:
//!
//! - each physical surface is one body (a ply or ply group), described by a [`GmshBodySpec`];
//!   every physical surface of the file must be listed, and every listed one must exist;
//! - 9-node quadrangles (Gmsh type 10) are taken as they are: Gmsh numbers them corners,
//!   mid-sides, centre, the node order of `crate::element::shape`; 4-node quadrangles (type 3)
//!   are upgraded to Q9 with straight-edge mid-side nodes (shared by neighbours) and a centre;
//! - a cell numbered clockwise (negative Jacobian at its centre, as Gmsh writes the cells of a
//!   surface whose normal points to −z) is renumbered counter-clockwise;
//! - lines (types 1 and 8) of a physical curve become the node set and the edge set named after
//!   the curve; points (type 15) of a physical point become a node set;
//! - nodes shared by different bodies are duplicated, one coincident copy per body, and every
//!   solid edge shared by two bodies gets an [`InterfaceCell`](crate::mesh::InterfaceCell)
//!   (see [`read_msh`]).
//!
//! The code: `reader` parses the text into the file's records with Gmsh's tags, `cells` turns
//! them into counter-clockwise Q9 cells and sets of one raw mesh, `insertion` cuts that mesh into
//! bodies and inserts the interface cells.

mod cells;
mod insertion;
mod reader;
#[cfg(test)]
mod tests;

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::mesh::{FrameRule, InterfaceKind, Mesh};
use crate::{Error, Result};
use reader::MshFile;

/// How one physical surface of a Gmsh file becomes a body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GmshBodySpec {
    /// Name of the physical surface (or its number, for an unnamed physical group).
    pub physical: String,
    /// Material name (key of the case's `materials`).
    pub material: String,
    /// Fibre angle θ in the ply plane, degrees.
    pub fibre_angle_deg: f64,
    /// Orientation of the ply axis in the section.
    pub frame: GmshFrame,
}

/// Orientation of the ply axis s of a body read from Gmsh.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum GmshFrame {
    /// s at a fixed angle from the global x axis (degrees).
    Global {
        /// Angle of s from x, degrees (counter-clockwise).
        angle_deg: f64,
    },
    /// s tangent to circles about a centre, counter-clockwise (a bend's arc).
    Cylindrical {
        /// Centre of the circles (mm).
        centre: [f64; 2],
    },
}

impl GmshFrame {
    /// The frame rule of the solid cells of the body.
    pub fn rule(&self) -> FrameRule {
        match *self {
            GmshFrame::Global { angle_deg } => FrameRule::Fixed(angle_deg.to_radians()),
            GmshFrame::Cylindrical { centre } => FrameRule::Cylindrical(centre),
        }
    }

    pub(crate) fn is_finite(&self) -> bool {
        match *self {
            GmshFrame::Global { angle_deg } => angle_deg.is_finite(),
            GmshFrame::Cylindrical { centre } => centre.iter().all(|c| c.is_finite()),
        }
    }
}

/// Read a Gmsh `.msh` 4.1 ASCII file into a [`Mesh`].
///
/// Bodies are numbered in the order of `bodies`. Nodes are numbered in the order of their Gmsh
/// tags (the nodes of no solid cell are dropped), the copies of a node shared by several bodies
/// next to each other in body order, then the nodes created for 4-node quadrangles.
///
/// Interfaces: every solid edge shared by cells of two different bodies becomes one
/// interface cell of kind `interface_kind` (3 + 3 nodes, end, mid, end). Its *top* face belongs
/// to the body of higher index and runs along that cell's counter-clockwise edge, so the top
/// cell lies to the left of bottom\[0\] → bottom\[2\]: the normal, the tangent turned by +90°,
/// points from the bottom body into the top body. `boundary` numbers the pairs of bodies that
/// meet, in lexicographic order of (lower, higher) body index: for a stack listed bottom to top,
/// boundary k lies between bodies k and k + 1.
///
/// Sets: a physical curve's edge set lists, for every line element and every body that has the
/// line as a cell edge, that cell's edge (end, mid, end, counter-clockwise: the body lies to the
/// left, the outward normal is the tangent turned by −90°), with that body's node copies. So a
/// curve on the boundary of body A lists A's copies only; a curve along an interface lists both
/// faces. The node set holds the nodes of those edges; a physical point's node set holds all the
/// copies of its node.
///
/// The result passes [`Mesh::check`].
pub fn read_msh(
    path: &Path,
    bodies: &[GmshBodySpec],
    interface_kind: InterfaceKind,
) -> Result<Mesh> {
    use crate::case::input_file::{MESH_FILE_CAP, read_capped};
    let bytes = read_capped(path, MESH_FILE_CAP, "a Gmsh .msh file")?;
    let text = String::from_utf8_lossy(&bytes);
    let file = MshFile::parse(path, &text)?;
    let mesh = insertion::build(path, &file, bodies, interface_kind)?;
    // A mesh that fails its checks (an inverted or degenerate cell) is bad input: exit 2.
    mesh.check().map_err(|e| match e {
        Error::Computation(m) => Error::File {
            file: path.display().to_string(),
            message: m,
        },
        other => other,
    })?;
    Ok(mesh)
}
