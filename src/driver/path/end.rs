//! Where a quasi-static run ends, and why ([`Outcome`]).
//!
//! After every accepted step the run ends at the first of:
//!
//! | outcome | condition |
//! |---|---|
//! | `full-load` | λ = 1 (only without an end key below) |
//! | `end-displacement` | the control displacement reaches `end_displacement` (its sign included) |
//! | `end-crack-length` | a ply boundary's released front reaches x = `end_crack_length` |
//! | `separated` | a ply boundary is released over its whole length, or the load has fallen below `end_load_fraction` of its peak under dissipation control |
//! | `first-failure` | `stop_at_first_failure` and a first failure ([`stops`]: with an end key, the growth of an initial crack from its tip does not stop the run) |
//!
//! A step that cannot be converged after the specimen has separated (the load below
//! `end_load_fraction` of its peak with the crack grown, or a boundary wholly released: the
//! loose arm leaves the tangent singular) also ends the run as `separated`, with what was
//! converged before. With an end key or `until_separated`, λ = 1 is not an end: the reference
//! load only scales the first step.

use serde::Serialize;

use crate::case::schema::QuasiStaticSettings;
use crate::driver::quasi_static::{Solution, StepRecord};

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    /// The full reference load, λ = 1.
    FullLoad,
    /// `end_displacement` reached.
    EndDisplacement,
    /// `end_crack_length` reached.
    EndCrackLength,
    /// The specimen has separated (or carries no more load).
    Separated,
    /// The first failure of intact material, with `stop_at_first_failure`.
    FirstFailure,
    /// The attempt budget ran out first.
    AttemptsExhausted,
}

impl Outcome {
    /// The name in `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::FullLoad => "full-load",
            Outcome::EndDisplacement => "end-displacement",
            Outcome::EndCrackLength => "end-crack-length",
            Outcome::Separated => "separated",
            Outcome::FirstFailure => "first-failure",
            Outcome::AttemptsExhausted => "attempts-exhausted",
        }
    }
}

/// Fraction of the peak load below which a grown crack counts as separated when no further
/// step converges (the default `end_load_fraction`, 0.01, as a fallback when the run is not
/// under dissipation control).
const SEPARATED_LOAD_FRACTION: f64 = 0.01;

/// True when an end key (`end_displacement`, `end_crack_length`, `until_separated`) replaces
/// λ = 1 as the end of the run.
pub fn has_end_key(s: &QuasiStaticSettings) -> bool {
    s.end_displacement.is_some() || s.end_crack_length.is_some() || s.until_separated
}

/// Attempts (converged steps and cutbacks) a run may take: 20 × `steps`, or 200 × `steps`
/// when an end key bounds the run (a crack grown to its end takes hundreds of steps).
pub fn attempt_budget(s: &QuasiStaticSettings) -> usize {
    if has_end_key(s) {
        200 * s.steps
    } else {
        20 * s.steps
    }
}

/// True when the first failures found so far stop a run with `stop_at_first_failure`: an
/// in-plane failure, or a delamination, except the growth of an initial crack from its tip
/// when an end key asks the run to go on (`docs/user-guide.md`).
pub fn stops(s: &QuasiStaticSettings, sol: &Solution) -> bool {
    sol.in_plane_failure_load.is_some()
        || (sol.delamination_load.is_some() && !(sol.growth_onset && has_end_key(s)))
}

/// The outcome after an accepted step, if the run ends there. `steps` are the converged
/// steps so far (the last is the step just accepted), `broken` the dissipation control's
/// end (the load fallen below `end_load_fraction` of its peak), `failed` a first failure of
/// intact material with `stop_at_first_failure`, `full` the full load reached.
pub fn after_step(
    s: &QuasiStaticSettings,
    steps: &[StepRecord],
    broken: bool,
    failed: bool,
    full: bool,
) -> Option<Outcome> {
    let last = steps.last()?;
    if failed {
        return Some(Outcome::FirstFailure);
    }
    if let Some(end) = s.end_displacement
        && last.displacement * end.signum() >= end.abs() * (1.0 - 1e-12)
    {
        return Some(Outcome::EndDisplacement);
    }
    if let Some(end) = s.end_crack_length
        && last.cracks.iter().any(|c| c.tip >= end)
    {
        return Some(Outcome::EndCrackLength);
    }
    if broken || last.cracks.iter().any(|c| c.separated) {
        return Some(Outcome::Separated);
    }
    (full && !has_end_key(s)).then_some(Outcome::FullLoad)
}

/// The outcome when no further step converges, if the specimen had separated: a boundary
/// wholly released, or the load below 1 % of its peak with a crack grown from its start.
pub fn after_failure(steps: &[StepRecord]) -> Option<Outcome> {
    let (first, last) = (steps.first()?, steps.last()?);
    let peak = steps.iter().map(|r| r.load.abs()).fold(0.0, f64::max);
    let grown = last
        .cracks
        .iter()
        .zip(&first.cracks)
        .any(|(now, then)| now.tip > then.tip);
    let unloaded = peak > 0.0 && last.load.abs() <= SEPARATED_LOAD_FRACTION * peak;
    (last.cracks.iter().any(|c| c.separated) || (grown && unloaded)).then_some(Outcome::Separated)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::driver::crack::Crack;

    fn settings(extra: &str) -> QuasiStaticSettings {
        toml::from_str(&format!("steps = 10\n{extra}")).unwrap()
    }

    fn record(load: f64, displacement: f64, tip: f64, separated: bool) -> StepRecord {
        let crack = Crack {
            boundary: 0,
            initial: 30.0,
            tip,
            equivalent: tip,
            dissipated: 0.0,
            toughness: 1.0,
            mode_ratio: 0.0,
            separated,
        };
        StepRecord::new(
            load / 100.0,
            load,
            displacement,
            Default::default(),
            vec![crack],
        )
    }

    /// Each end key ends the run where it says; without one λ = 1 does, with one it does not;
    /// a first failure ends it first, a wholly released boundary as `separated`.
    #[test]
    fn ends_in_order() {
        let none = settings("");
        let steps = [
            record(0.0, 0.0, 30.0, false),
            record(50.0, 2.0, 31.0, false),
        ];
        assert_eq!(after_step(&none, &steps, false, false, false), None);
        assert_eq!(
            after_step(&none, &steps, false, false, true),
            Some(Outcome::FullLoad)
        );
        assert_eq!(
            after_step(&none, &steps, false, true, true),
            Some(Outcome::FirstFailure)
        );
        let displacement = settings("end_displacement = 2.0");
        assert_eq!(
            after_step(&displacement, &steps, false, false, true),
            Some(Outcome::EndDisplacement)
        );
        let beyond = settings("end_displacement = 2.5");
        assert_eq!(after_step(&beyond, &steps, false, false, true), None);
        let downward = settings("end_displacement = -2.0");
        assert_eq!(after_step(&downward, &steps, false, false, false), None);
        let crack = settings("end_crack_length = 31.0");
        assert_eq!(
            after_step(&crack, &steps, false, false, false),
            Some(Outcome::EndCrackLength)
        );
        let until = settings("until_separated = true");
        assert_eq!(after_step(&until, &steps, false, false, true), None);
        assert_eq!(
            after_step(&until, &steps, true, false, false),
            Some(Outcome::Separated)
        );
        let parted = [record(0.0, 0.0, 30.0, false), record(1.0, 9.0, 60.0, true)];
        assert_eq!(
            after_step(&until, &parted, false, false, false),
            Some(Outcome::Separated)
        );
        assert_eq!(attempt_budget(&none), 200);
        assert_eq!(attempt_budget(&until), 2000);
    }

    /// A step that fails after the load fell below 1 % of its peak with a grown crack, or
    /// with a boundary wholly released, ends the run as separated; one before does not.
    #[test]
    fn failures_after_separation_end_the_run() {
        let peak = record(100.0, 5.0, 30.0, false);
        let start = record(0.0, 0.0, 30.0, false);
        let grown_unloaded = [start.clone(), peak.clone(), record(0.5, 9.0, 55.0, false)];
        assert_eq!(after_failure(&grown_unloaded), Some(Outcome::Separated));
        let loaded = [start.clone(), peak.clone(), record(60.0, 9.0, 45.0, false)];
        assert_eq!(after_failure(&loaded), None);
        let unloaded_intact = [start.clone(), peak, record(0.5, 0.1, 30.0, false)];
        assert_eq!(after_failure(&unloaded_intact), None);
        assert_eq!(
            after_failure(&[start, record(3.0, 9.0, 60.0, true)]),
            Some(Outcome::Separated)
        );
    }
}
