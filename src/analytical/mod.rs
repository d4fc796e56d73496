//! Closed-form reference solutions shared by the verification tests and the documentation
//! (DESIGN.md §4, habit 4: "closed forms are code").
//!
//! Each solution states its source, its assumptions and its sign conventions in its own doc
//! comment; the module's unit tests check the solution itself (boundary conditions,
//! equilibrium, limiting cases) independently of the finite-element code.
//!
//! - [`curved_beam`]: radial and circumferential stress in a cylindrically anisotropic
//!   curved beam under a pure end moment (Lekhnitskii; the closed form used by ASTM D6415),
//!   with its isotropic limit (Golovin; Timoshenko & Goodier).
//! - [`beam_theory`]: the root-rotation correction χ of corrected beam theory for the
//!   delamination specimens.

pub mod beam_theory;
pub mod curved_beam;
