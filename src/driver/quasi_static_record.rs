//! What the quasi-static driver records: one converged step ([`StepRecord`]), the solution
//! ([`Solution`]), and the first-failure loads where a failure index crosses 1.

use super::FailureIndices;
use crate::case::schema::StepControl;
use crate::driver::first_failure::{FirstFailure, Sample};

/// One converged load step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepRecord {
    /// Load factor λ.
    pub load_factor: f64,
    /// Load (N): λ × the first load's value for a force, or the reaction on its set.
    pub load: f64,
    /// Control displacement (mm): mean displacement of the first load's set along its direction.
    pub displacement: f64,
    /// Failure indices at this state.
    pub indices: FailureIndices,
    /// Residual norms ‖r‖ of the iterations (relative to the step's reference).
    pub residuals: Vec<f64>,
    /// Energy norms |Δuᵀ r| of the iterations that computed a correction, relative to the
    /// step's first, |Δu₀ᵀ r₀| (`energies[k]` belongs to the iterate of `residuals[k]`).
    pub energies: Vec<f64>,
    /// Interface points with damage > 0, and fully released (excluding initial cracks).
    pub damaged_points: usize,
    /// Released points (including initial cracks).
    pub released_points: usize,
    /// Energy dissipated by the interfaces since the start, cumulative (N·mm).
    pub dissipated: f64,
    /// The control the step was taken under (`dissipation` only with `control = "dissipation"`).
    pub control: StepControl,
    /// Contact rows (merged released node pairs) of the QP in this step (0 with penalty contact).
    pub contact_rows: usize,
    /// Rows carrying a normal contact force at convergence.
    pub contact_active: usize,
    /// Total normal contact force Σλ_n at convergence (N).
    pub contact_force: f64,
    /// QPs solved in the step (Tresca sweeps included).
    pub qp_solves: usize,
    /// The crack of each cohesive ply boundary ([`crate::driver::crack`]).
    pub cracks: Vec<crate::driver::crack::Crack>,
}

/// What a quasi-static solve produced.
#[derive(Debug, Clone, Default)]
pub struct Solution {
    /// Converged steps in order (step 0 is the unloaded state).
    pub steps: Vec<StepRecord>,
    /// Final displacements (all DOFs).
    pub displacement: Vec<f64>,
    /// Load at first delamination (interpolated to d = 1), N.
    pub delamination_load: Option<f64>,
    /// Load at first in-plane failure (interpolated to Tsai–Hill = 1), N.
    pub in_plane_failure_load: Option<f64>,
    /// Where the first delamination and the first in-plane failure occurred (the indices of
    /// the last step before each).
    pub failure_sites: (Option<FailureIndices>, Option<FailureIndices>),
    /// The first-failure detector fed with every converged step, step 0 included.
    pub failure: FirstFailure,
    /// True if the run used all its 20 × `steps` attempts (converged steps and cutbacks)
    /// before the full load, a stop at failure or a broken specimen: the curve ends early.
    pub attempts_exhausted: bool,
}

/// Feed the converged step `rec` to the first-failure detector (the one both drivers use,
/// [`crate::driver::first_failure`]: the crossing is the homogeneous extrapolation of the last
/// intact step, clamped into the bracket) and copy its findings into the solution.
pub(super) fn record_first_failures(sol: &mut Solution, rec: &StepRecord) {
    sol.failure.observe(Sample {
        at: rec.load_factor,
        load: rec.load,
        displacement: rec.displacement,
        indices: rec.indices,
    });
    sol.delamination_load = sol.failure.delamination.map(|e| e.load);
    sol.in_plane_failure_load = sol.failure.in_plane.map(|e| e.load);
    sol.failure_sites = (
        sol.failure.delamination.map(|e| e.before),
        sol.failure.in_plane.map(|e| e.before),
    );
}
