//! Why the explicit step is reduced once an interface point damages
//! (`delam::driver::explicit::DAMAGED_SAFETY_FACTOR`).
//!
//! Reference: the central-difference map of a unit-mass oscillator on a bilinear spring,
//! stiffness (1 − D)k in opening (x > 0) and k in closing (x < 0) — a damaged interface point
//! (0 < D < 1), or with D → 1 a released one in contact. Each branch alone is stable for
//! ω Δt < 2 (ω² = k/m), but the switching map is not: it has instability tongues, (ω Δt, D)
//! where the amplitude grows without bound, from ω Δt ≈ 1.5. The intact interface (D = 0) is
//! linear and has none. The default step runs the highest, interface-dominated modes at
//! ω̄ Δt = 2 × 0.9 = 1.8 (`safety_factor` 0.9), inside the tongues; at
//! ω̄ Δt = 2 × DAMAGED_SAFETY_FACTOR = 1.0 there are none.
//!
//! Measured (this file's scan, 2026-12-17): the largest growth of the compression amplitude
//! over 300 periods from 30 start phases, at ω Δt = 1.8: 3.2e27 (D = 0.9), 8.9e8 (0.95),
//! 1.1e10 (0.99), 2.1 (0.5), 1.001 for the linear D = 0; at ω Δt = 1.0: at most 1.0037 for
//! every D of the grid. The bounds: growth above 1e3 proves a tongue at 1.8 (exceeded by 6 to
//! 24 orders); 1.05 at 1.0 is over ten times the largest fluctuation measured there (0.37 %),
//! far below any tongue.
//! In the full R/H 4 bend (docs/explicit.md, "Time step after damage") the same mechanism
//! pumped the energy error to 0.98 and inverted an element 30 µs after the first delamination.
use delam::driver::explicit::DAMAGED_SAFETY_FACTOR;

/// Largest compression amplitude in the last 10 periods over that in the first 10, after
/// `periods` periods of the central-difference map started at x = phase·Δt/2, v = −1.
fn growth(omega_dt: f64, damage: f64, phase: f64, periods: f64) -> f64 {
    let dt = omega_dt;
    let opening = 1.0 - damage;
    let (mut x, mut v) = (0.5 * phase * dt, -1.0);
    let period = 2.0 * std::f64::consts::PI;
    let steps = (periods * period / dt) as usize;
    let window = (10.0 * period / dt) as usize;
    let (mut first, mut last) = (0.0f64, 0.0f64);
    for n in 0..steps {
        let f = if x < 0.0 { -x } else { -opening * x };
        v += dt * f;
        x += dt * v;
        if !x.is_finite() {
            return f64::INFINITY;
        }
        if n < window {
            first = first.max(-x);
        }
        if n + window > steps {
            last = last.max(-x);
        }
    }
    last / first
}

fn worst(omega_dt: f64, damage: f64) -> f64 {
    (0..30)
        .map(|k| growth(omega_dt, damage, (k as f64 + 0.5) / 30.0, 300.0))
        .fold(0.0, f64::max)
}

const DAMAGE: [f64; 8] = [0.0, 0.3, 0.5, 0.75, 0.9, 0.95, 0.99, 0.999];

#[test]
fn the_default_intact_step_lies_in_a_tongue_of_the_damaged_spring() {
    let at_default = DAMAGE.iter().map(|&d| worst(1.8, d)).fold(0.0, f64::max);
    assert!(
        at_default > 1e3,
        "largest growth at ω Δt = 1.8: {at_default:e}"
    );
    // The intact (linear) spring is stable there: the growth is the damage's.
    assert!(worst(1.8, 0.0) < 1.05, "{}", worst(1.8, 0.0));
}

#[test]
fn the_damaged_step_has_no_tongue() {
    let omega_dt = 2.0 * DAMAGED_SAFETY_FACTOR;
    for d in DAMAGE {
        let g = worst(omega_dt, d);
        assert!(g < 1.05, "ω Δt = {omega_dt}, D = {d}: growth {g}");
    }
}
