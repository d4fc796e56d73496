//! Newton's method with the consistent tangent converges quadratically near the solution, on a
//! large-rotation problem.
//!
//! **Reference.** The local convergence theorem of Newton's method (Kantorovich; e.g. Dennis &
//! Schnabel, *Numerical Methods for Unconstrained Optimization and Nonlinear Equations*, 1983,
//! Thm. 5.2.1; Wriggers, *Nonlinear Finite Element Methods*, 2008, §5.1): with a Lipschitz
//! tangent that is the exact derivative of the residual, the error obeys
//! ‖e_{k+1}‖ ≤ C ‖e_k‖² once the iterate is close enough, so any norm equivalent to the error
//! falls as q_{k+1} ≈ C q_k² and log q_{k+1} / log q_k → 2. An inconsistent tangent (a missing
//! geometric term, a frame rotation left out of an interface's derivative) gives linear
//! convergence instead, q_{k+1} ≈ ρ q_k, whose log ratio tends to 1.
//!
//! ```text
//!   clamped                                    [0_4], one body per ply, 3 bonded interfaces
//!   |==============================.           leg 20 mm, H = 1 mm
//!   |============================.   `.        arc: inner radius 10 mm, 90°
//!                                 `.   \
//!                                   |   |      leg 20 mm
//!                                   |   |
//!                                   |___|  → F = 8 N, dead (fixed direction +x, opening)
//!                                   tip section rotates by 35°
//! ```
//!
//! **Model.** `cases/verification/newton-large-rotation.toml`: T300/1034-C, plane strain,
//! total-Lagrangian kinematics, supports: the clamped leg's start section fixed; load: the end
//! section of the other leg, F perpendicular to it, force control (`control = "force"`) in 20
//! steps; defaults for the tolerances (‖r‖ ≤ 1e-8 of the reference), no cutback allowed.
//!
//! **Checked.**
//! 1. It is a large-rotation problem: the tip section rotates by more than 30°; the interfaces
//!    stay below Chang–Springer onset (largest index < 1) and every step converges without a
//!    cutback, so every kernel stays on its smooth branch.
//! 2. Every step starts near its solution in Newton's sense: the first correction does not
//!    grow the energy norm by more than 10× (E_1 ≤ 10 E_0). E_1/E_0 estimates the constant
//!    C relative to the step's scale (Kantorovich's h²); it grows with the square of the step
//!    (4 steps: 139×; 8: 35×; 20: 5.6×), and the log ratio is 2 + log C / log q, so a large C
//!    hides the rate until q is far smaller than the round-off floor leaves room for.
//! 3. The rate: in every step, for the last iteration pair above round-off,
//!    log E_{k+1} / log E_k ≥ 1.8, with E_k = |Δu_kᵀ r_k| / |Δu_0ᵀ r_0| the energy norm of the
//!    step (`StepRecord::energies`, the driver's own energy criterion). The log ratio is
//!    2 + log C / log E_k, so 1.8 allows C up to E_k^(−0.2) (≈ 6 at 1e-4, 40 at 1e-8; measured
//!    1.85–2.01); linear convergence with factor ρ gives 1 + log ρ / log E_k, which sinks
//!    towards 1 as E_k → 0 (ρ = 0.01 at 1e-6: 1.33).
//!
//! **Why the energy norm and not ‖r‖.** The relative residuals are recorded and printed, but in
//! a slender laminate they are a poor measure of the error: r ≈ K e weights the error by K², and
//! the membrane and interface-penalty modes are stiffer than bending by (L/H)² and more, so a
//! small bending error hides behind a large membrane residual and the other way round. In the
//! last step, for instance, ‖r‖ goes 7.2e-5 → 3.4e-5 → 9.8e-11 while E goes
//! 1.7e-4 → 2.8e-8: the residual's last pair above the floor has a log ratio of 1.08, the next
//! one lands on the floor. E ≈ eᵀKe weights every mode by its own stiffness once.
//!
//! **The round-off floor.** u itself is stored to ε|u| per component, so no solver gets the
//! residual below about ε ‖ |K| |u| ‖ (|K|, |u|: entry-wise absolute values, summed over the
//! kernels, ε = 2.2e-16), relative to the driver's reference max(λ‖F‖, ‖reactions‖): ≈ 6e-10
//! here (an upper estimate; the residual is seen to stall near 1e-10). A pair counts only if
//! the residual of its second iterate is at least 10× this floor, so that E_{k+1} (built from
//! that residual) carries at most ~10 % of round-off — a shift of the log ratio by < 0.01.
//! The floor is evaluated at the final state and applied to every step (both the floor and the
//! reference scale with the load).
use std::path::Path;

use delam::case::Case;
use delam::case::schema::{Driver, StepControl};
use delam::driver::quasi_static::QuasiStatic;
use delam::model::Model;

mod common;
use common::round_off_floor;

const CASE: &str = "cases/verification/newton-large-rotation.toml";

/// Rotation (degrees, counter-clockwise) of the loaded end section, from its corner nodes.
fn tip_rotation_deg(model: &Model, u: &[f64]) -> f64 {
    let (t, b) = (
        model.mesh.node_sets["end-top"][0],
        model.mesh.node_sets["end-bottom"][0],
    );
    let (p, q) = (model.mesh.nodes[t], model.mesh.nodes[b]);
    let d0 = [p[0] - q[0], p[1] - q[1]];
    let d1 = [
        d0[0] + u[2 * t] - u[2 * b],
        d0[1] + u[2 * t + 1] - u[2 * b + 1],
    ];
    (d0[0] * d1[1] - d0[1] * d1[0])
        .atan2(d0[0] * d1[0] + d0[1] * d1[1])
        .to_degrees()
}

fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.2e}"))
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn newton_converges_quadratically_on_a_large_rotation_cantilever() {
    let case = Case::load(Path::new(CASE)).unwrap();
    let Some(Driver::QuasiStatic(settings)) = case.file.driver.clone() else {
        panic!("{CASE} has a quasi-static driver");
    };
    assert_eq!(settings.control, StepControl::Force);
    let steps = settings.steps;
    let mut model = Model::build(&case).unwrap();
    let solution = QuasiStatic::new(&mut model, settings)
        .unwrap()
        .solve(|_| Ok(()))
        .unwrap();
    let u = &solution.displacement;
    // Check 1: large rotation, smooth kernels, no cutback (max_cutbacks = 0 in the case).
    let rotation = tip_rotation_deg(&model, u);
    let onset = solution
        .steps
        .iter()
        .map(|s| s.indices.delamination)
        .fold(0.0, f64::max);
    assert_eq!(
        solution.steps.len(),
        steps + 1,
        "every step converged first time"
    );
    assert!(
        (solution.steps[steps].load_factor - 1.0).abs() < 1e-12,
        "the full load was reached"
    );
    let floor = round_off_floor(&model, u, 1.0);
    eprintln!(
        "tip rotation {rotation:.2}°, largest interface index {onset:.3}, round-off floor of ‖r‖ {floor:.1e}"
    );
    assert!(rotation.abs() > 30.0, "tip rotation {rotation:.1}° ≤ 30°");
    assert!(onset < 1.0, "the interfaces reached onset ({onset:.3})");
    eprintln!(
        "step | λ | iterations | E1/E0 | last pair above round-off: E_k → E_k+1, log ratio | ‖r‖ pair, log ratio"
    );
    let mut worst = f64::INFINITY;
    for (i, s) in solution.steps.iter().enumerate().skip(1) {
        let (r, e) = (&s.residuals, &s.energies);
        assert_eq!(
            e.len() + 1,
            r.len(),
            "one correction per iteration but the last"
        );
        eprintln!(
            "  step {i}: residuals {}\n          energies  {}",
            list(r),
            list(e)
        );
        // Check 2: the step starts near its solution.
        assert!(
            e[1] <= 10.0,
            "step {i}: the first correction grows the energy norm {:.1}×",
            e[1]
        );
        // Check 3: the rate of the last pair above round-off.
        let last = (0..e.len() - 1)
            .rev()
            .find(|&k| r[k + 1] >= 10.0 * floor)
            .unwrap_or_else(|| panic!("step {i}: no iteration pair above round-off"));
        let rate = e[last + 1].ln() / e[last].ln();
        let r_last = (0..r.len() - 1)
            .rev()
            .find(|&k| r[k + 1] >= 10.0 * floor)
            .unwrap();
        eprintln!(
            "step {i} | {:.2} | {} | {:.2} | {:.2e} → {:.2e}, {rate:.2} | {:.2e} → {:.2e}, {:.2}",
            s.load_factor,
            r.len(),
            e[1],
            e[last],
            e[last + 1],
            r[r_last],
            r[r_last + 1],
            r[r_last + 1].ln() / r[r_last].ln()
        );
        worst = worst.min(rate);
        assert!(
            rate >= 1.8,
            "step {i}: energy norm {:.2e} → {:.2e}, log ratio {rate:.2} < 1.8",
            e[last],
            e[last + 1]
        );
    }
    eprintln!("smallest asymptotic log ratio over the steps: {worst:.2}");
}
