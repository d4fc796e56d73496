//! A VTU time series: `vtu/step-NNNNNNN.vtu` files and their PVD index `snapshots.pvd`,
//! rewritten after every snapshot so that a stopped run leaves a readable series.

use std::path::{Path, PathBuf};

use super::{VtuFields, write_mesh_vtu, write_pvd};
use crate::Result;
use crate::mesh::Mesh;

/// The snapshots of a run written so far.
pub struct VtuSeries {
    dir: PathBuf,
    entries: Vec<(f64, String)>,
}

impl VtuSeries {
    /// A series in `out_dir` (the `vtu/` folder is made on the first snapshot).
    pub fn new(out_dir: &Path) -> Self {
        Self {
            dir: out_dir.to_path_buf(),
            entries: Vec::new(),
        }
    }

    /// Write the snapshot of step `step` at time (or load factor) `time`, and the index.
    pub fn write(&mut self, step: usize, time: f64, mesh: &Mesh, fields: &VtuFields) -> Result<()> {
        let sub = self.dir.join("vtu");
        super::folder::create_dir(&sub)?;
        let name = format!("vtu/step-{step:07}.vtu");
        write_mesh_vtu(&self.dir.join(&name), mesh, fields)?;
        self.entries.push((time, name));
        write_pvd(&self.dir.join("snapshots.pvd"), &self.entries)
    }

    /// Snapshots written so far.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True before the first snapshot.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}
