//! Solid element kernels of the plies: the 9-node Lagrange quad (Q9) and its building blocks.
pub mod q9;
pub mod q9_batch;
pub mod quadrature;
pub mod recovery;
pub mod shape;

pub use q9::{Kinematics, PointStress, Quad9};
