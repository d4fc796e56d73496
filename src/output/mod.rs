//! Output of a run: VTK snapshots of the mesh and its fields for ParaView (more writers — CSV
//! histories, the summary — belong here too).

pub mod csv;
pub mod curves_png;
pub mod png;
pub mod series;
pub mod vtu;

pub use csv::CsvWriter;
pub use series::VtuSeries;
pub use vtu::{VtuFields, write_mesh_vtu, write_pvd};
