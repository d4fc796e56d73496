//! Contact: gap rows of contact couples and the contact QP of the Newton driver.
//!
//! - [`gap`]: [`GapRow`] — the linearised gap g + G_nΔu ≥ 0, the tangential slip rows and the
//!   friction coefficient of one couple, in global DOF numbering; built from node pairs with a
//!   frame ([`NodePair`]) or from exact gradients. Both drivers consume them (DESIGN.md §2).
//! - [`qp`]: one Newton iteration with contact as a convex QP solved by clarabel — the
//!   problem ([`ContactProblem`]), the friction model ([`Friction`]: Tresca box or Coulomb
//!   cone), the full (uncondensed) formulation [`solve_full`], status handling and the JSON
//!   dump [`save_problem_json`].
//! - [`interface_rows`]: the released interface points of the committed state as contact
//!   couples merged by node pair ([`InterfaceCouples`]), their rows and friction booking.
//! - [`condense`]: the production path — condensation onto the contact rows
//!   (S = C K⁻¹ Cᵀ, a small dense QP in the contact forces) with the driver's factorization of
//!   K ([`CondensedSystem`], [`solve_condensed`]).
//! - [`compliance`]: S = C K⁻¹ Cᵀ from the factor's trailing block (contact equations ordered
//!   last) or by column solves, shared by the condensed QP and the active-set correction.
//! - [`surface`], [`broad_phase`], [`node_segment`], [`penalty`]: node-to-segment contact —
//!   surfaces from node sets, a uniform-grid broad phase, closest-point projection (gap rows
//!   with exact gradients) and the explicit driver's penalty forces with Coulomb friction
//!   (`docs/explicit.md`).
//!
//! Units: N, mm. The theory and the integration plan for the drivers: `docs/contact.md`.

pub mod broad_phase;
pub mod compliance;
pub mod condense;
pub mod gap;
pub mod interface_rows;
pub mod node_segment;
pub mod penalty;
pub mod qp;
pub mod surface;

pub use condense::{CondensedSystem, solve_condensed};
pub use gap::{EqualityRow, GapRow, NodePair, node_pair_rows, touched_equations};
pub use interface_rows::InterfaceCouples;
pub use qp::{
    ConicProblem, ContactProblem, ContactSolution, Friction, QpSettings, full_problem,
    save_problem_json, solve_full,
};
