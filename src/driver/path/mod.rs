//! Path following of the quasi-static driver: what each load step aims at.
//!
//! A step from the converged state (u₀, λ₀) solves the equilibrium r(u, λ) = f_int(u) − λF_ref
//! = 0 together with one path equation g(u, λ) = 0 that a [`PathControl`] chooses:
//!
//! | control | g(u, λ) | step size |
//! |---|---|---|
//! | [`DisplacementControl`] | cᵀu − c* (c the first load's control displacement) | Δc |
//! | [`LoadFactorControl`] | λ − λ* (λ fixed: no border) | Δλ |
//! | [`DissipationPath`] | ½(λ₀F_refᵀu − λF_refᵀu₀) − Δτ ([`super::arc_length`]) | Δτ |
//!
//! The driver ([`super::quasi_static::QuasiStatic::solve`]) is the same for all of them:
//! **predict** ([`PathControl::predict`] moves (u, λ) to the step's first iterate and sets g),
//! **iterate** (Newton on r with g bordering each correction: K a = −r, K b = F_ref,
//! δλ from [`PathControl::load_correction`], δu = a + δλ b; with contact rows the same g is
//! the QP's control row, [`PathControl::contact_row`]), then **accept**
//! ([`PathControl::accept`], [`PathControl::converged`]: step adaptation, switching) **or cut
//! back** ([`PathControl::failed`]). A new control is a new implementation of the trait.

mod displacement;
mod dissipation;
mod load_factor;

pub use displacement::DisplacementControl;
pub use dissipation::DissipationPath;
pub use load_factor::LoadFactorControl;

use super::arc_length::StateEnergies;
use super::quasi_static::QuasiStatic;
use crate::Result;
use crate::case::schema::{DissipationSettings, StartControl, StepControl};

/// The dissipation settings of `control = "auto"`: the case's `[driver.dissipation]` (or the
/// defaults) starting under displacement control, when the dissipation constraint applies to
/// the model ([`QuasiStatic::dissipation_applies`]); `None` otherwise (plain displacement or
/// load-factor control).
///
/// Why a switch and not a line search: displacement control of a softening specimen meets two
/// obstacles. Where the curve is stable (a DCB), Newton may still cycle once the process zone
/// releases one point after the other (each release is a small local snap-back of the
/// interface); a line search damps the cycle but cannot find a root that does not exist, and
/// where the curve snaps back (an ENF with a₀/L < 0.7, an MMB) no displacement-controlled root
/// exists at all. The dissipation constraint has a root through both, and the model books the
/// dissipation exactly, so the switch needs no parameter beyond the existing defaults.
pub fn automatic_switch(
    qs: &QuasiStatic,
    settings: Option<DissipationSettings>,
) -> Option<DissipationSettings> {
    qs.dissipation_applies().then(|| DissipationSettings {
        start: StartControl::Displacement,
        ..settings.unwrap_or_default()
    })
}

/// A converged state as the controls see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Converged {
    /// Converged steps so far, the unloaded state (step 0) included.
    pub steps: usize,
    /// Load factor, F_refᵀu and the model's energies at the state.
    pub energies: StateEnergies,
}

/// A control ran out of cutbacks (or of any other way to retry): the run stops.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OutOfCutbacks;

/// The path-following control of the quasi-static driver (see the module doc).
pub trait PathControl {
    /// The control of the step under way (after [`PathControl::predict`]): the CSV's `control`.
    fn label(&self) -> StepControl;

    /// Start a step from the converged state `from` at (`u`, `lambda`): move them to the
    /// predictor and set the step's path equation. Prescribed DOFs are set by the driver after.
    fn predict(
        &mut self,
        qs: &mut QuasiStatic,
        from: &Converged,
        u: &mut [f64],
        lambda: &mut f64,
    ) -> Result<()>;

    /// True when (u, λ) meets the step's path equation to round-off.
    fn on_path(&self, qs: &QuasiStatic, u: &[f64], lambda: f64) -> bool;

    /// True when the path equation borders the Newton corrections (the load factor is an
    /// unknown); false when λ stays at the predictor's value.
    fn borders(&self) -> bool;

    /// The load-factor correction δλ = −(g + hᵀa)/(hᵀb + w) of a bordered correction, with
    /// a = −K⁻¹r and b = K⁻¹F_ref on the free equations. An error fails the iteration (the
    /// step is cut back).
    fn load_correction(
        &self,
        qs: &QuasiStatic,
        u: &[f64],
        lambda: f64,
        a: &[f64],
        b: &[f64],
    ) -> Result<f64>;

    /// The path equation as the control equation cᵀΔu + dν = value of a contact correction
    /// ([`crate::driver::contact_step::ControlRow`]): `Some((value, d))`, or `None` when λ is
    /// fixed.
    fn contact_row(&self, qs: &QuasiStatic, u: &[f64], lambda: f64) -> Option<(f64, f64)>;

    /// Accept the converged state `to` of the step from `from`, or reject it (it is then cut
    /// back like a step that did not converge).
    fn accept(&self, _from: &Converged, _to: &StateEnergies) -> Result<()> {
        Ok(())
    }

    /// Bookkeeping after an accepted step from `from` to `to` (`increment`: its displacement
    /// increment, all DOFs) that took `iterations` residual evaluations: step adaptation and
    /// switching. Returns true when the control ends the run.
    fn converged(
        &mut self,
        from: &Converged,
        to: &StateEnergies,
        increment: Vec<f64>,
        iterations: usize,
    ) -> bool;

    /// Prepare the retry of a step from `from` that failed or was rejected (cut back, switch).
    fn failed(&mut self, from: &Converged) -> std::result::Result<(), OutOfCutbacks>;

    /// The target and the starting value of the quantity the step under way advances
    /// (control displacement or load factor); (0, 0) where there is none.
    fn progress(&self) -> (f64, f64) {
        (0.0, 0.0)
    }

    /// Aim the next step at `target` (of [`PathControl::progress`]'s quantity) instead of the
    /// usual increment.
    fn aim(&mut self, _target: f64) {}

    /// Shrink the step after a failure, without counting it (the caller counts).
    fn cut_back(&mut self) {}
}

/// The step size of a start control: halved on a cutback, grown × 1.5 (up to its initial
/// size) after a step that converged in at most 5 residual evaluations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Increment {
    /// The current step.
    pub step: f64,
    /// The first (and largest) step.
    pub initial: f64,
}

impl Increment {
    /// A step of `initial`.
    pub fn new(initial: f64) -> Self {
        Self {
            step: initial,
            initial,
        }
    }

    /// After a converged step that took `iterations` residual evaluations.
    pub fn converged(&mut self, iterations: usize) {
        if iterations <= 5 && self.step.abs() < self.initial.abs() {
            self.step = (self.step * 1.5).clamp(-self.initial.abs(), self.initial.abs());
        }
    }

    /// Halve the step.
    pub fn cut_back(&mut self) {
        self.step *= 0.5;
    }
}

/// The step bookkeeping shared by the start controls (displacement and load factor): the
/// step under way (target, starting value, an aimed target), its size and the cutbacks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stepping {
    /// Step size.
    pub increment: Increment,
    /// Failures in a row.
    pub cutbacks: Cutbacks,
    /// Target of the step under way.
    pub target: f64,
    /// Value at the start of the step under way.
    pub start: f64,
    /// A target set by [`PathControl::aim`] for the next step.
    pub aimed: Option<f64>,
}

impl Stepping {
    /// A first step of `initial`.
    pub fn new(initial: f64, max_cutbacks: usize) -> Self {
        Self {
            increment: Increment::new(initial),
            cutbacks: Cutbacks::new(max_cutbacks),
            target: 0.0,
            start: 0.0,
            aimed: None,
        }
    }

    /// Start a step from `current`: the aimed target, else `current` + step (at most
    /// `limit`). Returns the target.
    pub fn begin(&mut self, current: f64, limit: f64) -> f64 {
        self.start = current;
        self.target = self
            .aimed
            .take()
            .unwrap_or((current + self.increment.step).min(limit));
        self.target
    }

    /// After an accepted step of `iterations` residual evaluations.
    pub fn converged(&mut self, iterations: usize) {
        self.cutbacks.count = 0;
        self.increment.converged(iterations);
    }

    /// After a failed step: count it and halve the step, `Err` past the limit.
    pub fn failed(&mut self) -> std::result::Result<(), OutOfCutbacks> {
        self.cutbacks.count_failure()?;
        self.increment.cut_back();
        Ok(())
    }
}

/// Failures in a row, up to a limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cutbacks {
    /// Failures since the last converged step (or reset).
    pub count: usize,
    /// The limit (`max_cutbacks`).
    pub max: usize,
}

impl Cutbacks {
    /// None yet.
    pub fn new(max: usize) -> Self {
        Self { count: 0, max }
    }

    /// Count a failure; `Err` past the limit.
    pub fn count_failure(&mut self) -> std::result::Result<(), OutOfCutbacks> {
        self.count += 1;
        if self.count > self.max {
            Err(OutOfCutbacks)
        } else {
            Ok(())
        }
    }
}
