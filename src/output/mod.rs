//! Output of a run: VTK snapshots of the mesh and its fields for ParaView, CSV histories,
//! pictures, the results folder (lock, status, clearing) and the atomic writes every writer
//! uses.

pub mod atomic;
pub mod chart;
pub mod csv;
pub mod curves_png;
pub mod folder;
pub mod font;
pub mod plots;
pub mod png;
pub mod progress;
pub mod series;
pub mod sigpipe;
pub mod state_fields;
pub mod vtu;

pub use atomic::write_atomic;
pub use csv::CsvWriter;
pub use folder::ResultsFolder;
pub use series::VtuSeries;
pub use vtu::{VtuFields, write_mesh_vtu, write_pvd};
