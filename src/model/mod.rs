//! The model: a mesh turned into kernels, with supports, loads and history. This is what the
//! drivers see (DESIGN.md §3): internal force and energies for a displacement field, lumped
//! mass and stable time step, tangent stiffness, commit/discard of the history.

pub mod assembly;
pub mod contact;
pub mod end_zones;
pub mod explicit_assembly;
pub mod flush_to_zero;
pub mod loads;
pub mod modal;
pub mod preflight;
pub mod stable_step;

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::case::Case;
use crate::case::geometry::{Generated, generate};
use crate::case::schema::{Geometry, SetSelector};
use crate::element::{Kinematics, Quad9};
use crate::history::History;
use crate::interface::element::InterfaceElement;
use crate::interface::law::InterfaceLaw;
use crate::kernel::Kernel;
use crate::material::{PlyMaterial, SectionLaw};
use crate::mesh::{InterfaceKind, Mesh};
use crate::{Error, Result};

pub use contact::{Dynamics, RigidBody};
pub use loads::{LoadSet, PrescribedDof};

/// A model ready for a driver.
#[derive(Debug)]
pub struct Model {
    /// Geometry and topology.
    pub mesh: Mesh,
    /// Solid kernels, one per `mesh.solids` cell.
    pub solids: Vec<Quad9>,
    /// Interface kernels, one per `mesh.interfaces` cell.
    pub interfaces: Vec<InterfaceElement>,
    /// History of all interface points.
    pub history: History,
    /// Offset of each interface element's slice in the history.
    pub history_offsets: Vec<usize>,
    /// Section law of each body.
    pub sections: Vec<Arc<SectionLaw>>,
    /// Material of each body.
    pub materials: Vec<PlyMaterial>,
    /// Width W (mm).
    pub width: f64,
    /// Kinematics of the solids and interfaces (linear: small strain, interface openings in the
    /// reference frame).
    pub kinematics: Kinematics,
    /// Supports and loads resolved to DOFs.
    pub loads: LoadSet,
    /// One flag per solid: true where the in-plane failure criterion is evaluated (not within
    /// one laminate thickness of a support or a concentrated load, [`end_zones`]).
    pub in_plane_evaluated: Vec<bool>,
    /// Named directions of the geometry generator.
    pub directions: BTreeMap<String, [f64; 2]>,
    /// Lumped nodal masses (t), one per node.
    pub nodal_mass: Vec<f64>,
    /// Node-to-segment contacts, rigid bodies (their DOFs follow the mesh's) and initial
    /// velocities (explicit driver).
    pub dynamics: Dynamics,
    /// What the preflight allows (from the case): the explicit driver checks its step count.
    pub limits: preflight::Limits,
}

impl Model {
    /// Build the model of a validated case.
    pub fn build(case: &Case) -> Result<Self> {
        let file_name = case.path.display().to_string();
        Self::build_inner(case).map_err(|e| e.in_file(&file_name))
    }

    fn build_inner(case: &Case) -> Result<Self> {
        let f = &case.file;
        if let Some(size) = preflight::estimate(case)? {
            size.check(case.limits)?;
        }
        let Generated {
            mut mesh,
            directions,
            supports,
        } = match &f.geometry {
            Geometry::Gmsh { file, bodies } => {
                let path = case.directory().join(file);
                let mesh = crate::mesh::gmsh::read_msh(&path, bodies, InterfaceKind::Cohesive)?;
                Generated {
                    mesh,
                    directions: BTreeMap::new(),
                    supports: vec![],
                }
            }
            g => generate(g, f.laminate.as_ref())?,
        };
        if let Some(crate::case::impactor::Impactor::Elastic(block)) = &f.impactor {
            block.append_to(&mut mesh)?;
        }
        preflight::Size::of_mesh(&mesh, preflight::is_explicit(case)).check(case.limits)?;
        for (name, sel) in &f.sets {
            let nodes: Vec<usize> = match sel {
                SetSelector::Nearest(p) => {
                    let d = |n: &usize| (mesh.nodes[*n][0] - p[0]).hypot(mesh.nodes[*n][1] - p[1]);
                    let best = (0..mesh.nodes.len()).min_by(|a, b| d(a).total_cmp(&d(b)));
                    best.into_iter().collect()
                }
                SetSelector::Box([lo, hi]) => (0..mesh.nodes.len())
                    .filter(|&n| {
                        let p = mesh.nodes[n];
                        p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1]
                    })
                    .collect(),
            };
            if nodes.is_empty() {
                return Err(Error::invalid(
                    format!("sets.{name}"),
                    match sel {
                        SetSelector::Nearest(p) => format!("nearest = [{}, {}]", p[0], p[1]),
                        SetSelector::Box([lo, hi]) => format!(
                            "box = [[{}, {}], [{}, {}]] (mm)",
                            lo[0], lo[1], hi[0], hi[1]
                        ),
                    },
                    "a selector that picks at least one node",
                ));
            }
            mesh.node_sets.insert(name.clone(), nodes);
        }
        let mut sections = Vec::new();
        let mut materials = Vec::new();
        for (i, body) in mesh.bodies.iter().enumerate() {
            let m = f.materials.get(&body.material).ok_or_else(|| {
                Error::invalid(
                    format!("body {i} ({}) material", body.name),
                    &body.material,
                    "a material defined under [materials]",
                )
            })?;
            sections.push(Arc::new(SectionLaw::new(
                m,
                body.fibre_angle_deg,
                f.analysis.section,
            )?));
            materials.push(m.clone());
        }
        let width = f.analysis.width;
        let kinematics = f.analysis.kinematics;
        let solids = mesh
            .solids
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let x = c.nodes.map(|n| mesh.nodes[n]);
                let frame = c.frame;
                Quad9::new(
                    i,
                    c.nodes,
                    x,
                    sections[c.body].clone(),
                    move |p| frame.angle_at(p),
                    width,
                    kinematics,
                )
            })
            .collect::<Result<Vec<_>>>()?;
        let cohesive = InterfaceLaw::Cohesive(f.interface.cohesive.clone());
        let k_tied = f
            .interface
            .tied_penalty
            .unwrap_or(f.interface.cohesive.penalty_normal);
        let tied = InterfaceLaw::Tied {
            penalty_normal: k_tied,
            penalty_shear: k_tied,
        };
        let interfaces = mesh
            .interfaces
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let x: Vec<[f64; 2]> = c.bottom.iter().map(|&n| mesh.nodes[n]).collect();
                let law = if c.kind == InterfaceKind::Tied {
                    tied.clone()
                } else {
                    cohesive.clone()
                };
                let mut e = InterfaceElement::new(i, &c.bottom, &c.top, &x, law, width)?;
                if c.pre_released {
                    e.pre_release();
                }
                if kinematics == Kinematics::Linear {
                    e.use_reference_frame();
                }
                Ok(e)
            })
            .collect::<Result<Vec<_>>>()?;
        let mut history_offsets = Vec::with_capacity(interfaces.len());
        let mut len = 0;
        for e in &interfaces {
            history_offsets.push(len);
            len += e.history_len();
        }
        let mut initial = vec![0.0; len];
        for (e, &o) in interfaces.iter().zip(&history_offsets) {
            e.initial_history(&mut initial[o..o + e.history_len()]);
        }
        let mut nodal_mass = vec![0.0; mesh.nodes.len()];
        let mut buf = [0.0; 9];
        for s in &solids {
            buf.fill(0.0);
            s.lumped_mass_into(&mut buf);
            for (k, &n) in s.nodes().iter().enumerate() {
                nodal_mass[n] += buf[k];
            }
        }
        let mut all_supports = supports;
        all_supports.extend(f.supports.iter().cloned());
        let loads = LoadSet::resolve(&mesh, &all_supports, &f.loads, &directions)?;
        let dynamics = contact::resolve(case, &mesh, width)?;
        let radius = end_zones::zone_radius(
            &mesh,
            all_supports
                .iter()
                .map(|s| s.set.as_str())
                .chain(f.loads.iter().map(|l| l.set.as_str())),
        );
        let in_plane_evaluated = end_zones::in_plane_evaluated(&mesh, &loads, radius);
        Ok(Self {
            mesh,
            solids,
            interfaces,
            history: History::new(initial),
            history_offsets,
            sections,
            materials,
            width,
            kinematics,
            loads,
            in_plane_evaluated,
            directions,
            nodal_mass,
            dynamics,
            limits: case.limits,
        })
    }

    /// Number of DOFs of the mesh (two per node).
    pub fn dof_count(&self) -> usize {
        self.mesh.dof_count()
    }

    /// Number of DOFs of the mesh and of the rigid bodies (two per rigid body, after the
    /// mesh's).
    pub fn total_dof_count(&self) -> usize {
        self.mesh.dof_count() + 2 * self.dynamics.rigid_bodies.len()
    }

    /// Lumped mass of DOF `d` (t): the node's, or the rigid body's.
    pub fn dof_mass(&self, d: usize) -> f64 {
        if d < self.mesh.dof_count() {
            self.nodal_mass[d / 2]
        } else {
            self.dynamics
                .rigid_bodies
                .iter()
                .find(|r| r.dofs.contains(&d))
                .map_or(0.0, |r| r.mass)
        }
    }

    /// Total mass (t).
    pub fn total_mass(&self) -> f64 {
        self.nodal_mass.iter().sum()
    }

    /// Stable central-difference step 2/ω̄ (s) of the whole model and what limits it
    /// (see [`stable_step::stable_time_step`]).
    pub fn stable_time_step(&self) -> (f64, String) {
        stable_step::stable_time_step(self)
    }
}
