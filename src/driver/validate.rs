//! One validation for `delam check` and `delam run`: everything a run checks before its
//! first step — the preflight size and step count, the driver's settings, the history sets and
//! output intervals — done without running, so that `check` rejects everything `run` would.

use crate::case::Case;
use crate::case::schema::Driver;
use crate::driver::explicit::ExplicitSolver;
use crate::driver::quasi_static::QuasiStatic;
use crate::model::Model;
use crate::{Error, Result};

/// What a run of the case would do, as far as it is known before the first step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunPlan {
    /// Explicit driver: the number of steps and the time step (s).
    pub explicit: Option<(usize, f64)>,
}

/// Set up the driver of `case` on `model` (as `delam run` does) and check its output settings;
/// the model is consumed. Errors are those `run` would give before its first step.
pub fn check_run(case: &Case, mut model: Model) -> Result<RunPlan> {
    let file = case.path.display().to_string();
    match &case.file.driver {
        Some(Driver::Explicit(settings)) => {
            let solver = ExplicitSolver::new(model, settings).map_err(|e| e.in_file(&file))?;
            crate::driver::explicit::validate(case, &solver)?;
            Ok(RunPlan {
                explicit: Some((solver.step_count(), solver.time_step())),
            })
        }
        Some(Driver::QuasiStatic(settings)) => {
            QuasiStatic::new(&mut model, settings.clone()).map_err(|e| e.in_file(&file))?;
            Ok(RunPlan { explicit: None })
        }
        None => Err(Error::invalid("driver", "missing", "a [driver] table").in_file(&file)),
    }
}
