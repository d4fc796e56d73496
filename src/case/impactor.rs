//! `[impactor]`: a body that strikes the laminate with an initial velocity, as an alternative
//! to a force pulse (explicit driver; docs/explicit.md, "Impactor").
//!
//! - `kind = "rigid"`: a rigid cylinder across the width — a circle of radius R in the
//!   section — of mass M (the mass of the impactor for the model's width W), translating
//!   (no rotation: with frictionless contact a circle's contact forces pass through its centre;
//!   with friction the neglected spin is documented), with initial velocity v₀. It acts on the
//!   nodes of a surface node set by penalty contact against its analytic surface (an
//!   Abaqus/LS-DYNA-style rigid analytic surface). Its centre is two extra DOFs after the
//!   mesh's.
//! - `kind = "elastic"`: a meshed rectangular block (Q9, one body of a case material, any
//!   fibre angle) generated here and appended to the mesh, with its initial velocity. It
//!   contacts the laminate through a `[[contact]]` table (for instance `secondary =
//!   "impactor-bottom"`, `main = "top"`). Sets: `impactor` (all its nodes),
//!   `impactor-bottom`, `impactor-top`, `impactor-left`, `impactor-right` (node and edge sets).

use serde::Deserialize;

use super::contact::{finite_vector, friction, positive};
use super::schema::CaseFile;
use crate::mesh::strip::{Segment, Strip, StripLayer, StripSegment};
use crate::mesh::{Body, Mesh};
use crate::{Error, Result};

/// `[impactor]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Impactor {
    /// A rigid circle (cylinder across the width).
    Rigid(RigidImpactor),
    /// A meshed elastic block.
    Elastic(ElasticImpactor),
}

/// `[impactor] kind = "rigid"`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidImpactor {
    /// Radius R (mm).
    pub radius: f64,
    /// Mass M of the impactor for the model's width W (t).
    pub mass: f64,
    /// Initial centre [x, y] (mm).
    pub centre: [f64; 2],
    /// Initial velocity [v_x, v_y] (mm/s).
    pub velocity: [f64; 2],
    /// Node set of the struck surface (the secondary nodes).
    pub surface: String,
    /// Contact penalty α (N/mm³).
    pub penalty: f64,
    /// Coulomb coefficient μ between the impactor and the surface.
    #[serde(default)]
    pub friction: f64,
}

/// `[impactor] kind = "elastic"`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElasticImpactor {
    /// Material (a key of `[materials]`).
    pub material: String,
    /// Bottom-left corner [x, y] (mm).
    pub origin: [f64; 2],
    /// Size [along x, along y] (mm).
    pub size: [f64; 2],
    /// Q9 elements [along x, along y].
    pub elements: [usize; 2],
    /// Fibre angle of the block's material (degrees, as for a ply).
    #[serde(default)]
    pub fibre_angle_deg: f64,
    /// Initial velocity [v_x, v_y] of every node of the block (mm/s).
    #[serde(default)]
    pub velocity: [f64; 2],
}

impl Impactor {
    /// Value checks (the surface set is checked when the mesh exists).
    pub fn validate(&self, f: &CaseFile) -> Result<()> {
        match self {
            Impactor::Rigid(r) => {
                positive("impactor.radius", r.radius, "mm")?;
                positive("impactor.mass", r.mass, "t")?;
                positive("impactor.penalty", r.penalty, "N/mm³")?;
                friction("impactor.friction", r.friction)?;
                finite_vector("impactor.centre", r.centre, "mm")?;
                finite_vector("impactor.velocity", r.velocity, "mm/s")?;
            }
            Impactor::Elastic(e) => {
                if !f.materials.contains_key(&e.material) {
                    return Err(Error::invalid(
                        "impactor.material",
                        format!("\"{}\"", e.material),
                        format!(
                            "a material defined under [materials]: {}",
                            f.materials.keys().cloned().collect::<Vec<_>>().join(", ")
                        ),
                    ));
                }
                finite_vector("impactor.origin", e.origin, "mm")?;
                finite_vector("impactor.velocity", e.velocity, "mm/s")?;
                positive("impactor.size[0]", e.size[0], "mm")?;
                positive("impactor.size[1]", e.size[1], "mm")?;
                for (k, &n) in e.elements.iter().enumerate() {
                    if n == 0 {
                        return Err(Error::invalid(
                            format!("impactor.elements[{k}]"),
                            0,
                            "at least 1 element",
                        ));
                    }
                }
                super::angle("impactor.fibre_angle_deg", e.fibre_angle_deg)?;
            }
        }
        Ok(())
    }
}

impl ElasticImpactor {
    /// Append the block to `mesh` as a new body named `impactor` (no interface with the other
    /// bodies: it meets them only through contact), with its node and edge sets.
    pub fn append_to(&self, mesh: &mut Mesh) -> Result<()> {
        let block = Strip {
            origin: self.origin,
            direction: 0.0,
            segments: vec![StripSegment {
                segment: Segment::Line {
                    length: self.size[0],
                },
                elements: self.elements[0],
                tied: false,
            }],
            layers: vec![StripLayer {
                body: Body {
                    name: "impactor".into(),
                    material: self.material.clone(),
                    fibre_angle_deg: self.fibre_angle_deg,
                },
                thickness: self.size[1],
                elements: self.elements[1],
            }],
            cracks: vec![],
        }
        .mesh()?;
        let offset = mesh.nodes.len();
        let body = mesh.bodies.len();
        if mesh.node_sets.contains_key("impactor") {
            return Err(Error::invalid(
                "impactor",
                "kind = \"elastic\"",
                "a mesh without a node set named \"impactor\" (the block's set)",
            ));
        }
        mesh.nodes.extend_from_slice(&block.nodes);
        mesh.bodies.extend(block.bodies);
        for mut c in block.solids {
            c.nodes = c.nodes.map(|n| n + offset);
            c.body += body;
            mesh.solids.push(c);
        }
        mesh.node_sets.insert(
            "impactor".into(),
            (offset..offset + block.nodes.len()).collect(),
        );
        for (from, to) in [
            ("bottom", "impactor-bottom"),
            ("top", "impactor-top"),
            ("start", "impactor-left"),
            ("end", "impactor-right"),
        ] {
            let nodes = block.node_sets[from].iter().map(|n| n + offset).collect();
            mesh.node_sets.insert(to.into(), nodes);
            let edges = block.edge_sets[from]
                .iter()
                .map(|e| e.map(|n| n + offset))
                .collect();
            mesh.edge_sets.insert(to.into(), edges);
        }
        mesh.check()
    }
}
