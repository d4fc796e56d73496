//! Gap rows: the linearised contact constraints that both drivers consume (DESIGN.md §2,
//! "Contact detection").
//!
//! A contact couple (an interface node pair, later a node-to-segment pair) is described at the
//! current iterate u by its frame (unit normal n̂ from the *bottom* side to the *top* side, unit
//! tangent t̂) and linearised in the displacement increment Δu:
//!
//! ```text
//! gap     g(u + Δu)  ≈ g + G_n Δu ≥ 0            (mm; g > 0 open, g < 0 penetrating)
//! slip    ξ(u + Δu)  ≈ ξ₀ + G_t Δu                (mm; tangential relative displacement since
//!                                                  the last committed state, along t̂)
//! forces  f_contact  = G_nᵀ λ_n + G_tᵀ λ_t        (N, on the DOFs; λ_n ≥ 0 pushes the faces
//!                                                  apart, λ_t acts on the top face along t̂)
//! ```
//!
//! For a node pair (bottom node b, top node t, positions x = X + u) with the frame held fixed
//! over the increment:
//!
//! ```text
//! g   = n̂·(x_t − x_b),        G_n = [−n̂ at b, +n̂ at t]
//! ξ₀  = t̂·((x_t − x_b) − (x_t − x_b)_committed),   G_t = [−t̂ at b, +t̂ at t]
//! ```
//!
//! The frame's own variation (∂n̂/∂u · (x_t − x_b)) is left out: it is proportional to the
//! relative displacement of the pair, which is zero in the normal direction while in contact
//! and of the order of the slip in the tangential one, divided by the element length (small
//! sliding). A kernel that has the exact gradient can build its row with
//! [`GapRow::from_gradients`] instead.
//!
//! Rows are stored in *global* DOF numbering (node k has DOFs 2k, 2k+1); the QP maps them onto
//! the free equations and drops prescribed DOFs (a rigid obstacle is a node whose DOFs are all
//! prescribed). Forces λ are per row in N (for the whole width W); the pressure is λ_n / area.

use crate::{Error, Result};

/// One linearised contact constraint in global DOF numbering.
#[derive(Debug, Clone, PartialEq)]
pub struct GapRow {
    /// Normal gap g at the current iterate (mm): > 0 open, < 0 penetrating.
    pub gap: f64,
    /// Gradient G_n = ∂g/∂u as (global DOF, coefficient) pairs.
    pub normal: Vec<(usize, f64)>,
    /// Gradient G_t = ∂ξ/∂u of the tangential relative displacement, (global DOF, coefficient).
    pub tangent: Vec<(usize, f64)>,
    /// Coulomb coefficient μ ≥ 0 of the couple (0: frictionless, the tangent is not used).
    pub friction: f64,
    /// Tangential relative displacement ξ₀ accumulated since the last committed state, before
    /// this iteration (mm). Stick means ξ₀ + G_t Δu = 0 at the end of the step.
    pub slip_increment: f64,
    /// Area the couple stands for (mm², including the width W): pressure = λ_n / area; the
    /// explicit driver's penalty force is α_n · area · ⟨−g⟩.
    pub area: f64,
}

/// A node pair with its current frame: the interface elements' released points are the first
/// producers; node-to-segment contact produces the same rows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodePair {
    /// Bottom node (the normal points away from it).
    pub bottom: usize,
    /// Top node.
    pub top: usize,
    /// Current unit normal n̂, from the bottom face to the top face.
    pub normal: [f64; 2],
    /// Current unit tangent t̂ (orthogonal to n̂).
    pub tangent: [f64; 2],
    /// Normal gap g = n̂·(x_t − x_b) at the current iterate (mm).
    pub gap: f64,
    /// Tangential relative displacement since the last committed state, t̂·Δ(x_t − x_b) (mm).
    pub slip_increment: f64,
    /// Area the pair stands for (mm²).
    pub area: f64,
    /// Coulomb coefficient μ.
    pub friction: f64,
}

impl NodePair {
    /// A pair from the current relative position d = x_t − x_b and the committed one d_c
    /// (mm): g = n̂·d, ξ₀ = t̂·(d − d_c).
    pub fn from_positions(
        (bottom, top): (usize, usize),
        (normal, tangent): ([f64; 2], [f64; 2]),
        relative: [f64; 2],
        committed_relative: [f64; 2],
        area: f64,
        friction: f64,
    ) -> Self {
        let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
        let step = [
            relative[0] - committed_relative[0],
            relative[1] - committed_relative[1],
        ];
        Self {
            bottom,
            top,
            normal,
            tangent,
            gap: dot(normal, relative),
            slip_increment: dot(tangent, step),
            area,
            friction,
        }
    }

    /// The pair's gap row (frame held fixed, see the module notes).
    pub fn row(&self, index: usize) -> Result<GapRow> {
        let field = |name: &str| {
            format!(
                "contact pair {index} (nodes {}, {}): {name}",
                self.bottom, self.top
            )
        };
        let norm = |v: [f64; 2]| v[0].hypot(v[1]);
        for (name, v) in [("normal", self.normal), ("tangent", self.tangent)] {
            if !((norm(v) - 1.0).abs() <= 1e-9) {
                return Err(Error::invalid(
                    field(name),
                    format!("{v:?}"),
                    "a unit vector",
                ));
            }
        }
        let dot = self.normal[0] * self.tangent[0] + self.normal[1] * self.tangent[1];
        if !(dot.abs() <= 1e-9) {
            return Err(Error::invalid(
                field("tangent"),
                format!("{:?} (n̂·t̂ = {dot:e})", self.tangent),
                "a tangent orthogonal to the normal",
            ));
        }
        if self.bottom == self.top {
            return Err(Error::invalid(
                field("nodes"),
                self.top,
                "two different nodes",
            ));
        }
        let (b, t) = (self.bottom, self.top);
        let pair_row = |v: [f64; 2]| {
            vec![
                (2 * b, -v[0]),
                (2 * b + 1, -v[1]),
                (2 * t, v[0]),
                (2 * t + 1, v[1]),
            ]
        };
        let row = GapRow {
            gap: self.gap,
            normal: pair_row(self.normal),
            tangent: pair_row(self.tangent),
            friction: self.friction,
            slip_increment: self.slip_increment,
            area: self.area,
        };
        row.validate(index)?;
        Ok(row)
    }
}

/// Gap rows of node pairs, in order (row i is pair i).
pub fn node_pair_rows(pairs: &[NodePair]) -> Result<Vec<GapRow>> {
    pairs.iter().enumerate().map(|(i, p)| p.row(i)).collect()
}

impl GapRow {
    /// A row from exact gradients over a kernel's DOFs (`dofs[k]` is the global DOF of local
    /// entry k of `normal` and `tangent`); zero coefficients are dropped.
    pub fn from_gradients(
        dofs: &[usize],
        (gap, normal): (f64, &[f64]),
        (slip_increment, tangent): (f64, &[f64]),
        area: f64,
        friction: f64,
    ) -> Result<Self> {
        if normal.len() != dofs.len() || tangent.len() != dofs.len() {
            return Err(Error::invalid(
                "gap row gradients",
                format!(
                    "{} DOFs, {} normal, {} tangent",
                    dofs.len(),
                    normal.len(),
                    tangent.len()
                ),
                "one gradient entry per DOF",
            ));
        }
        let sparse = |g: &[f64]| -> Vec<(usize, f64)> {
            dofs.iter()
                .zip(g)
                .filter(|(_, v)| **v != 0.0)
                .map(|(d, v)| (*d, *v))
                .collect()
        };
        let row = Self {
            gap,
            normal: sparse(normal),
            tangent: sparse(tangent),
            friction,
            slip_increment,
            area,
        };
        row.validate(0)?;
        Ok(row)
    }

    /// Check the numbers of a row (finite gap and coefficients, μ ≥ 0, area > 0).
    pub fn validate(&self, index: usize) -> Result<()> {
        let field = |name: &str| format!("contact row {index}: {name}");
        if !self.gap.is_finite() {
            return Err(Error::invalid(field("gap"), self.gap, "a finite gap in mm"));
        }
        if !self.slip_increment.is_finite() {
            return Err(Error::invalid(
                field("slip_increment"),
                self.slip_increment,
                "a finite slip in mm",
            ));
        }
        if !(self.friction >= 0.0 && self.friction.is_finite()) {
            return Err(Error::invalid(
                field("friction"),
                self.friction,
                "a finite friction coefficient ≥ 0",
            ));
        }
        if !(self.area > 0.0 && self.area.is_finite()) {
            return Err(Error::invalid(
                field("area"),
                self.area,
                "a positive finite area in mm²",
            ));
        }
        for (name, r) in [("normal", &self.normal), ("tangent", &self.tangent)] {
            if let Some((d, v)) = r.iter().find(|(_, v)| !v.is_finite()) {
                return Err(Error::invalid(
                    field(&format!("{name} coefficient of DOF {d}")),
                    v,
                    "a finite number",
                ));
            }
        }
        Ok(())
    }

    /// True if the row takes part in friction (μ > 0 and a tangent row).
    pub fn has_friction(&self) -> bool {
        self.friction > 0.0 && !self.tangent.is_empty()
    }

    /// Linearised gap g + G_n Δu for a free-equation increment `du` (`equation` maps global
    /// DOFs to free equations; prescribed DOFs do not move within an iteration).
    pub fn gap_after(&self, du: &[f64], equation: &[Option<usize>]) -> f64 {
        self.gap + apply(&self.normal, du, equation)
    }

    /// Linearised slip ξ₀ + G_t Δu for a free-equation increment `du`.
    pub fn slip_after(&self, du: &[f64], equation: &[Option<usize>]) -> f64 {
        self.slip_increment + apply(&self.tangent, du, equation)
    }
}

/// The free equations that `rows` (normal and tangential coefficients) and the extra
/// coefficients `more` touch, sorted and distinct: the contact equations a factor orders last
/// (`CholeskySolver::set_trailing`).
pub fn touched_equations(
    rows: &[GapRow],
    more: &[(usize, f64)],
    equation: &[Option<usize>],
) -> Vec<usize> {
    let mut e: Vec<usize> = rows
        .iter()
        .flat_map(|r| r.normal.iter().chain(&r.tangent))
        .chain(more)
        .filter_map(|&(d, _)| equation[d])
        .collect();
    e.sort_unstable();
    e.dedup();
    e
}

/// Σ c_k du[eq(d_k)] over the free DOFs of a sparse row.
pub(crate) fn apply(row: &[(usize, f64)], du: &[f64], equation: &[Option<usize>]) -> f64 {
    row.iter()
        .filter_map(|&(d, c)| equation.get(d).copied().flatten().map(|e| c * du[e]))
        .sum()
}

/// A linear equality E Δu = value on global DOFs, for instance the displacement control
/// cᵀΔu = Δc of the Newton driver. Its multiplier ν (N) enters the equilibrium as Eᵀν, so
/// when the reference load is F_ref = ρ Eᵀ the load-factor increment is ν/ρ.
#[derive(Debug, Clone, PartialEq)]
pub struct EqualityRow {
    /// Coefficients (global DOF, value).
    pub coefficients: Vec<(usize, f64)>,
    /// Right-hand side (mm).
    pub value: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pair's rows are ±n̂, ±t̂ on its two nodes; gap and slip follow the positions; a
    /// non-unit normal is rejected with the field named.
    #[test]
    fn node_pair_rows_and_checks() {
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let pair =
            NodePair::from_positions((3, 7), ([-s, s], [s, s]), [0.1, 0.3], [0.0, 0.1], 2.0, 0.3);
        assert!((pair.gap - s * 0.2).abs() < 1e-15);
        assert!((pair.slip_increment - s * 0.3).abs() < 1e-15);
        let row = pair.row(0).unwrap();
        assert_eq!(row.normal, vec![(6, s), (7, -s), (14, -s), (15, s)]);
        assert_eq!(row.tangent, vec![(6, -s), (7, -s), (14, s), (15, s)]);
        let equation: Vec<Option<usize>> = (0..16).map(Some).collect();
        let mut du = vec![0.0; 16];
        du[15] = 0.5;
        assert!((row.gap_after(&du, &equation) - (s * 0.2 + 0.5 * s)).abs() < 1e-15);
        let mut bad = pair;
        bad.normal = [1.0, 1.0];
        let e = bad.row(4).unwrap_err().to_string();
        assert!(e.contains("contact pair 4 (nodes 3, 7): normal"), "{e}");
        let mut bad = pair;
        bad.tangent = [-s, s];
        assert!(bad.row(0).unwrap_err().to_string().contains("orthogonal"));
    }
}
