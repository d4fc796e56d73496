//! The zero-thickness interface element between two plies.
//!
//! Two faces of `m` nodes each (m = 2 for linear, 3 for quadratic edges of Q9 plies), initially
//! coincident: the *bottom* face `b_0 … b_{m−1}` and the *top* face `t_0 … t_{m−1}`, with `t_i`
//! on top of `b_i`. The top face lies to the left of the direction b_0 → b_{m−1} (the normal
//! points from bottom to top). The element is integrated at its nodes (Newton–Cotes/Lobatto:
//! trapezoid for m = 2, Simpson for m = 3), which decouples the points and avoids spurious
//! traction oscillations.
//!
//! At nodal point i (reference coordinate ξ_i, weight w_i):
//!
//! ```text
//! x̄_j = X_j + ½(u_bj + u_tj)                 mid-line position of node pair j
//! a   = Σ_j N_j'(ξ_i) x̄_j,   ℓ = |a|,  t̂ = a/ℓ,  n̂ = (−t̂_y, t̂_x)     co-rotated frame
//! Δ   = u_ti − u_bi                          relative displacement (faces coincide at X)
//! δ_t = t̂·Δ,   δ_n = n̂·Δ = t̂·(QᵀΔ),  Qᵀ Δ = (Δ_y, −Δ_x)
//! f   = Σ_i w_i |X'(ξ_i)| W  Σ_k τ_k ∂δ_k/∂u          τ = law(δ) (MPa), W the width
//! K   = Σ_i w_i |X'(ξ_i)| W [ Σ_kl ∂δ_k/∂u D_kl ∂δ_l/∂u + Σ_k τ_k ∂²δ_k/∂u² ]
//! ```
//!
//! Both components have the form φ(a, w) = a·w/|a| with w linear in u, so
//! ∂φ/∂w = t̂, ∂φ/∂a = P w with P = (I − t̂t̂ᵀ)/ℓ, and
//! ∂²φ/∂a² = −(w aᵀ + a wᵀ + (a·w) I)/ℓ³ + 3 (a·w) a aᵀ/ℓ⁵, ∂²φ/∂a∂w = P, ∂²φ/∂w² = 0.
//! Tractions are per unit *reference* area (W |X'| dξ). A rigid rotation moves both faces and
//! the frame together, so it changes neither δ nor the traction.
//!
//! Under linear kinematics ([`InterfaceElement::use_reference_frame`]) the frame is that of the
//! reference mid-line, a = Σ_j N_j'(ξ_i) X_j: δ is then linear in u, ∂a/∂u = 0 and the
//! geometric term vanishes, so a bonded interface is a linear spring like the small-strain
//! solids beside it (not objective, as they are not).

use crate::element::quadrature::nodal_rule;
use crate::element::shape::{line2_derivative, line3_derivative};
use crate::interface::law::{InterfaceLaw, PointState};
use crate::kernel::{Energies, Kernel, Output, Request, Tangent};
use crate::{Error, Result};

/// How a released point (committed damage D = 1) of a cohesive interface carries contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ReleasedContact {
    /// Through the law: penalty normal contact and Coulomb friction with a penalty stick
    /// spring (the explicit driver, and the quasi-static driver's `contact = "penalty"`).
    #[default]
    Penalty,
    /// Through gap rows handled by the driver (the quasi-static contact QP): the kernel gives
    /// a released point no traction, no stiffness and no stored energy; its trial state keeps
    /// the committed one with the new opening (`src/contact/interface_rows.rs`).
    Rows,
}

#[path = "element_batch.rs"]
pub mod batch;
#[path = "element_intact.rs"]
mod intact;

/// Largest number of nodes per face.
const MAX_FACE: usize = 3;

/// A zero-thickness interface element.
#[derive(Debug, Clone)]
pub struct InterfaceElement {
    id: usize,
    /// Bottom face nodes, then top face nodes.
    nodes: Vec<usize>,
    m: usize,
    x0: [[f64; 2]; MAX_FACE],
    /// dN_j/dξ at point i, `shape_d[i][j]`.
    shape_d: [[f64; MAX_FACE]; MAX_FACE],
    /// Reference area of each nodal point: w_i |X'(ξ_i)| W (mm²).
    area: [f64; MAX_FACE],
    law: InterfaceLaw,
    pre_released: [bool; MAX_FACE],
    released_contact: ReleasedContact,
    /// Tangent vector a of the reference mid-line at each point (mm per unit ξ).
    reference_tangent: [[f64; 2]; MAX_FACE],
    /// Linear kinematics: the frame is the reference one ([`Self::use_reference_frame`]).
    reference_frame: bool,
}

impl InterfaceElement {
    /// Build an element from the bottom and top node numbers (same length, 2 or 3, in the
    /// order along the edge: ends first-to-last with the mid node in the middle for m = 3),
    /// the reference coordinates of the bottom nodes, the law and the width W (mm).
    pub fn new(
        id: usize,
        bottom: &[usize],
        top: &[usize],
        coordinates: &[[f64; 2]],
        law: InterfaceLaw,
        width: f64,
    ) -> Result<Self> {
        let m = bottom.len();
        if top.len() != m || coordinates.len() != m || nodal_rule(m).is_none() {
            return Err(Error::invalid(
                format!("interface element {id}: nodes per face"),
                format!(
                    "{} bottom, {} top, {} coordinates",
                    m,
                    top.len(),
                    coordinates.len()
                ),
                "2 or 3 nodes on each face, with one coordinate per node pair",
            ));
        }
        if !(width > 0.0 && width.is_finite()) {
            return Err(Error::invalid(
                "width",
                width,
                "a positive finite width in mm",
            ));
        }
        let (points, weights) = nodal_rule(m).expect("checked above");
        let mut x0 = [[0.0; 2]; MAX_FACE];
        x0[..m].copy_from_slice(coordinates);
        let mut shape_d = [[0.0; MAX_FACE]; MAX_FACE];
        let mut area = [0.0; MAX_FACE];
        let mut reference_tangent = [[0.0; 2]; MAX_FACE];
        for (i, &xi) in points.iter().enumerate() {
            if m == 2 {
                shape_d[i][..2].copy_from_slice(&line2_derivative(xi));
            } else {
                shape_d[i][..3].copy_from_slice(&line3_derivative(xi));
            }
            let mut a = [0.0; 2];
            for j in 0..m {
                a[0] += shape_d[i][j] * x0[j][0];
                a[1] += shape_d[i][j] * x0[j][1];
            }
            let jac = a[0].hypot(a[1]);
            if !(jac > 0.0) {
                return Err(Error::Computation(format!(
                    "interface element {id}: zero-length edge at its point {i}"
                )));
            }
            area[i] = weights[i] * jac * width;
            reference_tangent[i] = a;
        }
        let mut nodes = bottom.to_vec();
        nodes.extend_from_slice(top);
        Ok(Self {
            id,
            nodes,
            m,
            x0,
            shape_d,
            area,
            law,
            pre_released: [false; MAX_FACE],
            released_contact: ReleasedContact::Penalty,
            reference_tangent,
            reference_frame: false,
        })
    }

    /// Mark the points of this element as an initial crack (released from the start).
    pub fn pre_release(&mut self) {
        self.pre_released = [true; MAX_FACE];
    }

    /// Linear kinematics: measure the opening in the frame of the reference mid-line instead of
    /// the co-rotated one, so that δ is linear in the displacements (the interface of a
    /// `kinematics = "linear"` model).
    pub fn use_reference_frame(&mut self) {
        self.reference_frame = true;
    }

    /// Choose how released points carry contact (see [`ReleasedContact`]).
    pub fn set_released_contact(&mut self, mode: ReleasedContact) {
        self.released_contact = mode;
    }

    /// Bottom and top node of point i.
    pub fn point_nodes(&self, i: usize) -> (usize, usize) {
        (self.nodes[i], self.nodes[self.m + i])
    }

    /// Frame at point i for element displacements `u`: the unit normal n̂ (bottom to top) and
    /// the unit tangent t̂ of the current mid-line (of the reference one under linear
    /// kinematics).
    pub fn point_frame(&self, u: &[f64], i: usize) -> ([f64; 2], [f64; 2]) {
        let (_, a, _) = self.frame(u, i);
        let l = length(a);
        let t = [a[0] / l, a[1] / l];
        ([-t[1], t[0]], t)
    }

    /// The law of the element's points.
    pub fn law(&self) -> &InterfaceLaw {
        &self.law
    }

    /// Element number.
    pub fn id(&self) -> usize {
        self.id
    }

    /// Number of nodal points (= nodes per face).
    pub fn point_count(&self) -> usize {
        self.m
    }

    /// Reference area of each point (mm²).
    pub fn point_areas(&self) -> &[f64] {
        &self.area[..self.m]
    }

    /// Local opening [δ_n, δ_t] at each point for element displacements `u`.
    pub fn openings(&self, u: &[f64]) -> Vec<[f64; 2]> {
        (0..self.m).map(|i| self.frame(u, i).0).collect()
    }

    /// Opening, tangent vector a and relative displacement Δ at point i.
    fn frame(&self, u: &[f64], i: usize) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let m = self.m;
        let mut a = [0.0; 2];
        if self.reference_frame {
            a = self.reference_tangent[i];
        } else {
            for j in 0..m {
                for r in 0..2 {
                    let mid = self.x0[j][r] + 0.5 * (u[2 * j + r] + u[2 * (m + j) + r]);
                    a[r] += self.shape_d[i][j] * mid;
                }
            }
        }
        let d = [u[2 * (m + i)] - u[2 * i], u[2 * (m + i) + 1] - u[2 * i + 1]];
        let l = length(a);
        let t = [a[0] / l, a[1] / l];
        let delta_t = t[0] * d[0] + t[1] * d[1];
        let delta_n = t[0] * d[1] - t[1] * d[0];
        ([delta_n, delta_t], a, d)
    }
}

/// |a| as √(a·a) (no `hypot`: the frame's length is never near overflow or underflow).
fn length(a: [f64; 2]) -> f64 {
    (a[0] * a[0] + a[1] * a[1]).sqrt()
}

/// Gradient of φ(a, w) = a·w/|a| with respect to a, ∂φ/∂a = P w, and P = ∂²φ/∂a∂w =
/// (I − t̂t̂ᵀ)/ℓ; ∂φ/∂w = t̂.
fn phi_gradient(a: [f64; 2], w: [f64; 2]) -> ([f64; 2], [[f64; 2]; 2]) {
    let l = length(a);
    let t = [a[0] / l, a[1] / l];
    let mut p = [[0.0; 2]; 2];
    for r in 0..2 {
        for c in 0..2 {
            let id = if r == c { 1.0 } else { 0.0 };
            p[r][c] = (id - t[r] * t[c]) / l;
        }
    }
    let g = [
        p[0][0] * w[0] + p[0][1] * w[1],
        p[1][0] * w[0] + p[1][1] * w[1],
    ];
    (g, p)
}

/// Hessian ∂²φ/∂a² of φ(a, w) = a·w/|a|.
fn phi_hessian(a: [f64; 2], w: [f64; 2]) -> [[f64; 2]; 2] {
    let l2 = a[0] * a[0] + a[1] * a[1];
    let l = l2.sqrt();
    let l3 = l2 * l;
    let aw = a[0] * w[0] + a[1] * w[1];
    let mut h = [[0.0; 2]; 2];
    for r in 0..2 {
        for c in 0..2 {
            let id = if r == c { 1.0 } else { 0.0 };
            h[r][c] =
                -(w[r] * a[c] + a[r] * w[c] + aw * id) / l3 + 3.0 * aw * a[r] * a[c] / (l3 * l2);
        }
    }
    h
}

impl InterfaceElement {
    /// Force (and tangent, when `tangent` is given: row-major n × n, with the consistent or
    /// the secant law stiffness as `secant` says), added into the buffers (zeroed by the
    /// caller); the energies. The one evaluation behind [`Kernel::evaluate`] and
    /// [`Kernel::force`].
    #[allow(clippy::too_many_arguments)]
    fn evaluate_points(
        &self,
        dt: f64,
        u: &[f64],
        committed: &[f64],
        trial: &mut [f64],
        force: &mut [f64],
        mut tangent: Option<&mut [f64]>,
        secant: bool,
    ) -> Result<Energies> {
        let m = self.m;
        let n = 4 * m;
        let mut energies = Energies::default();
        for i in 0..m {
            let (delta, a, d) = self.frame(u, i);
            if !(delta[0].is_finite() && delta[1].is_finite()) {
                return Err(Error::Computation(format!(
                    "interface element {}: non-finite opening at point {i}",
                    self.id
                )));
            }
            let range = i * PointState::LEN..(i + 1) * PointState::LEN;
            // Row mode: the driver's gap rows carry a released point; it keeps its committed
            // state (with the new opening) and gives no traction, stiffness or stored energy.
            let carried_by_rows = self.released_contact == ReleasedContact::Rows
                && matches!(self.law, InterfaceLaw::Cohesive(_))
                && PointState::read(&committed[range.clone()]).released();
            let resp = if carried_by_rows {
                let mut state = PointState::read(&committed[range.clone()]);
                state.opening = delta;
                state.write(&mut trial[range.clone()]);
                None
            } else {
                Some(self.law.evaluate(
                    delta,
                    &committed[range.clone()],
                    &mut trial[range.clone()],
                    dt,
                ))
            };
            let state = PointState::read(&trial[range]);
            let area = self.area[i];
            energies.stored += area * resp.map_or(0.0, |r| r.stored_energy);
            energies.fracture += area * state.dissipated_fracture;
            energies.friction += area * state.dissipated_friction;
            energies.viscous += area * state.dissipated_viscous;
            let Some(resp) = resp else {
                continue;
            };
            // w_t = Δ, w_n = QᵀΔ = (Δ_y, −Δ_x).
            let w = [[d[1], -d[0]], d];
            let l = length(a);
            let t = [a[0] / l, a[1] / l];
            // ∂Δ/∂u: −I at bottom node i, +I at top node i. ∂a/∂u: ½ N_j' I at both faces.
            // ∂w_n/∂u = Qᵀ ∂Δ/∂u. Build ∂δ_k/∂u (dense rows of length n ≤ 12).
            let mut grad = [[0.0; 4 * MAX_FACE]; 2];
            let mut projector = [[[0.0; 2]; 2]; 2];
            for k in 0..2 {
                let (ga, p) = phi_gradient(a, w[k]);
                projector[k] = p;
                // ∂φ/∂w · ∂w/∂u: for k = t, t̂·dΔ; for k = n, t̂·QᵀdΔ = (t_y, −t_x)... as a row on dΔ:
                let tw = if k == 0 { [-t[1], t[0]] } else { t };
                for r in 0..2 {
                    grad[k][2 * i + r] -= tw[r];
                    grad[k][2 * (m + i) + r] += tw[r];
                }
                if self.reference_frame {
                    continue;
                }
                for j in 0..m {
                    let s = 0.5 * self.shape_d[i][j];
                    for r in 0..2 {
                        grad[k][2 * j + r] += ga[r] * s;
                        grad[k][2 * (m + j) + r] += ga[r] * s;
                    }
                }
            }
            for c in 0..n {
                force[c] += area * (resp.traction[0] * grad[0][c] + resp.traction[1] * grad[1][c]);
            }
            let Some(kt) = tangent.as_deref_mut() else {
                continue;
            };
            let dmat = if secant { resp.secant } else { resp.tangent };
            for r in 0..n {
                let g0 = dmat[0][0] * grad[0][r] + dmat[1][0] * grad[1][r];
                let g1 = dmat[0][1] * grad[0][r] + dmat[1][1] * grad[1][r];
                for c in 0..n {
                    kt[r * n + c] += area * (g0 * grad[0][c] + g1 * grad[1][c]);
                }
            }
            // Geometric part Σ_k τ_k ∂²δ_k/∂u². With A = ∂a/∂u (2 × n) and Ω_k = ∂w_k/∂u:
            // ∂²φ = Ω_kᵀ P A + Aᵀ P Ω_k + Aᵀ H_k A. A = 0 in the reference frame.
            if self.reference_frame {
                continue;
            }
            let mut amat = [[0.0; 4 * MAX_FACE]; 2];
            for j in 0..m {
                let s = 0.5 * self.shape_d[i][j];
                for r in 0..2 {
                    amat[r][2 * j + r] = s;
                    amat[r][2 * (m + j) + r] = s;
                }
            }
            for k in 0..2 {
                let tau = resp.traction[k];
                if tau == 0.0 {
                    continue;
                }
                let (h, p) = (phi_hessian(a, w[k]), projector[k]);
                // Ω_t = ∂Δ/∂u, Ω_n = Qᵀ ∂Δ/∂u with Qᵀ = [[0, 1], [−1, 0]].
                let mut omega = [[0.0; 4 * MAX_FACE]; 2];
                for r in 0..2 {
                    omega[r][2 * i + r] = -1.0;
                    omega[r][2 * (m + i) + r] = 1.0;
                }
                if k == 0 {
                    omega = [omega[1], omega[0].map(|v| -v)];
                }
                for r in 0..n {
                    let pa = [
                        p[0][0] * amat[0][r] + p[0][1] * amat[1][r],
                        p[1][0] * amat[0][r] + p[1][1] * amat[1][r],
                    ];
                    let ha = [
                        h[0][0] * amat[0][r] + h[0][1] * amat[1][r],
                        h[1][0] * amat[0][r] + h[1][1] * amat[1][r],
                    ];
                    let po = [
                        p[0][0] * omega[0][r] + p[0][1] * omega[1][r],
                        p[1][0] * omega[0][r] + p[1][1] * omega[1][r],
                    ];
                    for c in 0..n {
                        let v = po[0] * amat[0][c]
                            + po[1] * amat[1][c]
                            + pa[0] * omega[0][c]
                            + pa[1] * omega[1][c]
                            + ha[0] * amat[0][c]
                            + ha[1] * amat[1][c];
                        kt[r * n + c] += area * tau * v;
                    }
                }
            }
        }
        Ok(energies)
    }
}

impl Kernel for InterfaceElement {
    fn nodes(&self) -> &[usize] {
        &self.nodes
    }

    fn history_len(&self) -> usize {
        self.m * PointState::LEN
    }

    fn initial_history(&self, out: &mut [f64]) {
        for i in 0..self.m {
            let s = if self.pre_released[i] {
                PointState::pre_released()
            } else {
                PointState::default()
            };
            s.write(&mut out[i * PointState::LEN..(i + 1) * PointState::LEN]);
        }
    }

    fn evaluate(
        &self,
        request: &Request,
        u: &[f64],
        committed: &[f64],
        trial: &mut [f64],
        out: &mut Output,
    ) -> Result<()> {
        let tangent = (request.tangent != Tangent::None).then_some(&mut out.tangent[..]);
        out.energies += self.evaluate_points(
            request.dt,
            u,
            committed,
            trial,
            &mut out.force,
            tangent,
            request.tangent == Tangent::Secant,
        )?;
        Ok(())
    }

    fn force(
        &self,
        dt: f64,
        u: &[f64],
        committed: &[f64],
        trial: &mut [f64],
        force: &mut [f64],
    ) -> Result<Energies> {
        if let Some(energies) = self.force_intact(u, committed, trial, force) {
            return Ok(energies);
        }
        self.evaluate_points(dt, u, committed, trial, force, None, false)
    }

    fn lumped_mass_into(&self, _out: &mut [f64]) {}

    /// ω² = α_max A_i (1/m_b + 1/m_t) for the spring of point i between its two nodes.
    fn max_frequency(&self, nodal_mass: &[f64]) -> f64 {
        let alpha = self.law.max_penalty();
        (0..self.m)
            .map(|i| {
                let (mb, mt) = (nodal_mass[i], nodal_mass[self.m + i]);
                (alpha * self.area[i] * (1.0 / mb + 1.0 / mt)).sqrt()
            })
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
#[path = "element_tests.rs"]
mod tests;
