//! The fields of a state for ParaView: what a VTU snapshot of a run holds beside the mesh.
//!
//! **Point data** (nodes of the solids):
//!
//! - `displacement` (mm, vector);
//! - `stress_11`, `stress_22`, `stress_33`, `stress_23`, `stress_13`, `stress_12` (MPa): the
//!   stress in the ply's fibre axes (1 fibre, 2 in-plane transverse, 3 through the thickness;
//!   `src/material/section.rs`), the second Piola–Kirchhoff stress with total-Lagrangian
//!   kinematics;
//! - `strain_11` … `strain_12`: the Green–Lagrange (or small) strain in the same axes, shears
//!   engineering (γ = 2E), the out-of-plane part from the section model (ε_ww = 0 in plane
//!   strain, the contraction in plane stress);
//! - `tsai_hill`: √(Tsai–Hill) of the nodal stress (≥ 1 fails; [`crate::material::failure`]),
//!   everywhere, also within the end zones the failure detector skips (where the idealised
//!   clamp and end load make it singular, and it may exceed 1 without a failure);
//! - `tsai_hill_evaluated`: the same index where the failure detector evaluates it (the
//!   largest over the node's elements outside the end zones, [`Model::in_plane_evaluated`]),
//!   0 at nodes of end-zone elements only: its values ≥ 1 are exactly the nodes the
//!   detector reports as in-plane failure.
//!
//! Nodal values are recovered per element from its 3 × 3 Gauss points
//! ([`crate::element::recovery`], exact for a biquadratic field); at a node shared by elements
//! of one ply the components are averaged and the Tsai–Hill index is the largest of the
//! elements' (as the failure detector takes it). An element the state has inverted
//! contributes nothing (its nodes keep the other elements' values, or 0).
//!
//! **Cell data of the solid cells** (0 on interface cells): `in_plane_evaluated`, 1 where the
//! failure detector evaluates Tsai–Hill, 0 in the end zones within one laminate thickness of
//! a support or a concentrated load ([`crate::model::end_zones`]).
//!
//! **Cell data of the interface cells** (0 on solid cells), over the cell's integration
//! points:
//!
//! - `traction_normal`, `traction_shear` (MPa) and `separation_normal`, `separation_shear`
//!   (mm): the means of the points' traction [t_n, t_t] and opening [δ_n, δ_t] in the
//!   interface's local frame (n the normal of `interface_normal`). The traction is the
//!   interface law's (cohesive, contact penalty and friction); a released point whose contact
//!   the quasi-static QP carries (`contact = "qp"`) has none here (its force is in the CSV's
//!   `contact_force_N`);
//! - `damage`: the largest damage D; `released_points`: how many points are released;
//! - `chang_springer`: the largest Chang–Springer index d = √((α_n⟨δ_n⟩/Y)² + (α_t δ_t/S)²)
//!   of the points not yet released (0 for tied interfaces);
//! - `interface_state`: the most advanced state of a point, [`PointCode`]: 0 bonded
//!   (D = 0), 1 softening (0 < D < 1), 2 released and open, 3 released in contact (closed,
//!   sticking), 4 released and slipping (closed, at the Coulomb limit |t_t| = μ|t_n|).

use crate::Result;
use crate::element::recovery::{extrapolate_to_nodes, extrapolate_vectors};
use crate::interface::law::{CohesiveParameters, InterfaceLaw, PointResponse, PointState};
use crate::kernel::Kernel;
use crate::material::failure::tsai_hill;
use crate::model::Model;

use super::VtuFields;

/// The state of an interface point, as `interface_state` codes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum PointCode {
    /// D = 0.
    Bonded = 0,
    /// 0 < D < 1.
    Softening = 1,
    /// D = 1, open (δ_n > 0).
    Released = 2,
    /// D = 1, closed, sticking.
    Contact = 3,
    /// D = 1, closed, slipping at the Coulomb limit.
    Slip = 4,
}

/// Openings below this (mm) count as closed under the contact QP, which holds δ_n ≥ 0.
const CLOSED: f64 = 1e-9;

/// The code of a point in state `s` with opening `opening` and the law's `response`
/// (`friction` μ); `rows`: its contact is carried by the driver's QP rows (no slip is seen).
pub fn point_code(
    s: &PointState,
    opening: [f64; 2],
    response: &PointResponse,
    friction: f64,
    rows: bool,
) -> PointCode {
    if !s.released() {
        return if s.damage > 0.0 {
            PointCode::Softening
        } else {
            PointCode::Bonded
        };
    }
    let closed = if rows {
        opening[0] <= CLOSED
    } else {
        opening[0] <= 0.0
    };
    if !closed {
        return PointCode::Released;
    }
    let [t_n, t_t] = response.traction;
    let limit = friction * t_n.abs();
    if !rows && limit > 0.0 && t_t.abs() >= limit * (1.0 - 1e-9) {
        PointCode::Slip
    } else {
        PointCode::Contact
    }
}

/// The fields of the state `u` (global displacements) with the committed interface history;
/// `contact_rows`: released points carry contact through the quasi-static QP.
pub fn state_fields(model: &Model, u: &[f64], contact_rows: bool) -> Result<VtuFields> {
    let n_nodes = model.mesh.nodes.len();
    let local = |nodes: &[usize]| -> Vec<f64> {
        nodes
            .iter()
            .flat_map(|&n| [u[2 * n], u[2 * n + 1]])
            .collect()
    };
    let displacement: Vec<[f64; 2]> = (0..n_nodes).map(|n| [u[2 * n], u[2 * n + 1]]).collect();
    // Nodal sums of the element-recovered stress and strain, their counts, the largest index.
    let mut stress = vec![[0.0; 6]; n_nodes];
    let mut strain = vec![[0.0; 6]; n_nodes];
    let mut count = vec![0u32; n_nodes];
    let mut index = vec![0.0f64; n_nodes];
    let mut evaluated_index = vec![0.0f64; n_nodes];
    for (i, s) in model.solids.iter().enumerate() {
        let ue = local(s.nodes());
        // An element the state has inverted (det F ≤ 0, a run that is blowing up) has no
        // stress: it contributes nothing, so that the snapshot of a failing run is written.
        let (Ok(sig), Ok(eps)) = (s.stresses(&ue), s.material_strains(&ue)) else {
            continue;
        };
        let (sig, eps) = (extrapolate_to_nodes(&sig), extrapolate_vectors(&eps));
        let strengths = &model.materials[model.mesh.solids[i].body].strengths;
        for (a, &n) in s.nodes().iter().enumerate() {
            for c in 0..6 {
                stress[n][c] += sig[a].material[c];
                strain[n][c] += eps[a][c];
            }
            count[n] += 1;
            let f = tsai_hill(strengths, &sig[a].material).max(0.0).sqrt();
            index[n] = index[n].max(f);
            if model.in_plane_evaluated[i] {
                evaluated_index[n] = evaluated_index[n].max(f);
            }
        }
    }
    let mut point_scalars = Vec::new();
    for (name, sums) in [("stress", &stress), ("strain", &strain)] {
        for (c, comp) in ["11", "22", "33", "23", "13", "12"].iter().enumerate() {
            let v = sums
                .iter()
                .zip(&count)
                .map(|(s, &k)| if k > 0 { s[c] / f64::from(k) } else { 0.0 })
                .collect();
            point_scalars.push((format!("{name}_{comp}"), v));
        }
    }
    point_scalars.push(("tsai_hill".into(), index));
    point_scalars.push(("tsai_hill_evaluated".into(), evaluated_index));

    let n_solids = model.mesh.solids.len();
    let names = [
        "traction_normal",
        "traction_shear",
        "separation_normal",
        "separation_shear",
        "damage",
        "released_points",
        "chang_springer",
        "interface_state",
    ];
    let mut cells: Vec<Vec<f64>> = names.iter().map(|_| vec![0.0; n_solids]).collect();
    let mut evaluated: Vec<f64> = model
        .in_plane_evaluated
        .iter()
        .map(|&e| f64::from(u8::from(e)))
        .collect();
    evaluated.resize(n_solids + model.interfaces.len(), 0.0);
    let mut scratch = vec![0.0; PointState::LEN];
    for (e, &o) in model.interfaces.iter().zip(&model.history_offsets) {
        let openings = e.openings(&local(e.nodes()));
        let (mut sum, mut worst) = ([0.0f64; 4], [0.0f64; 4]);
        for (k, &opening) in openings.iter().enumerate() {
            let h = model
                .history
                .committed(o + k * PointState::LEN..o + (k + 1) * PointState::LEN);
            let s = PointState::read(h);
            let response = e.law().evaluate(opening, h, &mut scratch, 0.0);
            let (friction, cohesive): (f64, Option<&CohesiveParameters>) = match e.law() {
                InterfaceLaw::Cohesive(p) => (p.friction, Some(p)),
                InterfaceLaw::Tied { .. } => (0.0, None),
            };
            let carried = contact_rows && s.released() && cohesive.is_some();
            let t = if carried { [0.0; 2] } else { response.traction };
            sum = [
                sum[0] + t[0],
                sum[1] + t[1],
                sum[2] + opening[0],
                sum[3] + opening[1],
            ];
            let d = match cohesive {
                Some(p) if !s.released() => p.effective_index(opening),
                _ => 0.0,
            };
            let code = if cohesive.is_some() {
                point_code(&s, opening, &response, friction, contact_rows) as u8
            } else {
                0
            };
            worst = [
                worst[0].max(s.damage),
                worst[1] + f64::from(u8::from(s.released())),
                worst[2].max(d),
                worst[3].max(f64::from(code)),
            ];
        }
        let m = openings.len().max(1) as f64;
        for (c, v) in sum.iter().enumerate() {
            cells[c].push(v / m);
        }
        for (c, v) in worst.iter().enumerate() {
            cells[4 + c].push(*v);
        }
    }
    Ok(VtuFields {
        point_vectors: vec![("displacement".into(), displacement)],
        point_scalars,
        cell_scalars: names
            .iter()
            .map(|n| n.to_string())
            .zip(cells)
            .chain([("in_plane_evaluated".to_string(), evaluated)])
            .collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn response(t: [f64; 2]) -> PointResponse {
        PointResponse {
            traction: t,
            tangent: [[0.0; 2]; 2],
            secant: [[0.0; 2]; 2],
            stored_energy: 0.0,
        }
    }

    /// The five codes from their definitions: damage, then (released) open, closed below the
    /// Coulomb limit, at it; under the QP rows a closed point is in contact, never slipping.
    #[test]
    fn point_codes() {
        let bonded = PointState::default();
        let soft = PointState {
            damage: 0.4,
            ..PointState::default()
        };
        let rel = PointState::pre_released();
        let r0 = response([0.0, 0.0]);
        assert_eq!(
            point_code(&bonded, [1e-4, 0.0], &r0, 0.3, false),
            PointCode::Bonded
        );
        assert_eq!(
            point_code(&soft, [1e-3, 0.0], &r0, 0.3, false),
            PointCode::Softening
        );
        assert_eq!(
            point_code(&rel, [1e-3, 0.0], &r0, 0.3, false),
            PointCode::Released
        );
        // Closed: t_n = −10 MPa, μ = 0.3, limit 3 MPa.
        let stick = response([-10.0, 1.0]);
        let slip = response([-10.0, -3.0]);
        assert_eq!(
            point_code(&rel, [-1e-6, 0.0], &stick, 0.3, false),
            PointCode::Contact
        );
        assert_eq!(
            point_code(&rel, [-1e-6, 0.0], &slip, 0.3, false),
            PointCode::Slip
        );
        assert_eq!(
            point_code(&rel, [0.0, 0.0], &r0, 0.3, true),
            PointCode::Contact
        );
        assert_eq!(
            point_code(&rel, [1e-6, 0.0], &r0, 0.3, true),
            PointCode::Released
        );
    }
}
