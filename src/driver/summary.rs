//! `summary.json`: the stable result keys of a run (both drivers).

use std::path::Path;

use serde::Serialize;

use crate::{Error, Result};

/// One event of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Event {
    /// `initiation` (first Chang–Springer d ≥ 1), `release` (first fully released point),
    /// `in-plane` (first Tsai–Hill ≥ 1), `buckling`, `peak`, ...
    pub kind: String,
    /// Time (s) or, for the quasi-static driver, the load factor.
    pub time: f64,
    /// Load (N) at the event (the reaction or applied force of the load set).
    pub load: f64,
}

/// The summary of a run. Keys are stable: scripts and the CI read them.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Summary {
    /// `running` (written first, when the run starts), then `complete` or `failed` when it
    /// ends. A folder whose summary still says `running` while no process holds its lock
    /// (`.delam.lock`) is the folder of a run that was killed.
    pub status: String,
    /// Case file path.
    pub case: String,
    /// `quasi-static` or `explicit`.
    pub driver: String,
    /// `delamination`, `in-plane` or `none`.
    pub failure_mode: String,
    /// Load at the first failure of either kind (N), null if none.
    pub first_failure_load: Option<f64>,
    /// First failure load / (W·H) (MPa).
    pub first_failure_load_normalised: Option<f64>,
    /// Load at the first delamination (interface index d ≥ 1) (N).
    pub delamination_load: Option<f64>,
    /// Load at the first in-plane failure (Tsai–Hill ≥ 1) (N).
    pub in_plane_failure_load: Option<f64>,
    /// Peak load of the load–displacement curve (N).
    pub peak_load: Option<f64>,
    /// Relative energy balance error (where defined).
    pub energy_balance_error: Option<f64>,
    /// Wall-clock time of the run (s).
    pub wall_time_s: f64,
    /// Events in order.
    pub events: Vec<Event>,
    /// Laminate thickness H (mm) and width W (mm) used for the normalisation.
    pub thickness: f64,
    /// Width W (mm).
    pub width: f64,
    /// Where the first failure occurred (the site of the largest index at the last intact
    /// state), null if none.
    pub first_failure_site: Option<crate::driver::first_failure::FailureSite>,
    /// Explicit runs: the largest kinetic / internal energy ratio K/U once U has reached 1 %
    /// of its largest value (up to the first failure when the run stops there).
    pub kinetic_to_internal_max: Option<f64>,
    /// Explicit runs: K/U at the failure sample that found the first failure.
    pub kinetic_to_internal_at_failure: Option<f64>,
    /// Free-form notes (e.g. which Yc the material used).
    pub notes: Vec<String>,
}

/// `status` of a run in progress.
pub const RUNNING: &str = "running";
/// `status` of a run that ended normally (whatever it found: failure loads are results).
pub const COMPLETE: &str = "complete";
/// `status` of a run that stopped on an error (the notes say which).
pub const FAILED: &str = "failed";

impl Summary {
    /// Write the summary with `status` (one of [`RUNNING`], [`COMPLETE`], [`FAILED`]).
    pub fn write_with_status(&mut self, dir: &Path, status: &str) -> Result<()> {
        self.status = status.to_string();
        self.write(dir)
    }

    /// Write `summary.json` atomically (temporary file, then rename).
    pub fn write(&self, dir: &Path) -> Result<()> {
        let text = serde_json::to_string_pretty(self)
            .map_err(|e| Error::Computation(format!("summary: {e}")))?;
        write_atomic(&dir.join("summary.json"), text.as_bytes())
    }
}

pub use crate::output::atomic::write_atomic;
