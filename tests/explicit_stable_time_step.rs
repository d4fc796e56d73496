//! Explicit driver: the automatic time step is below the true stability limit 2/ω_max of the
//! assembled model, and a user step above it is an input error naming `driver.time_step`.
//!
//! Reference: central differences are stable for Δt ≤ 2/ω_max, ω_max² the largest eigenvalue
//! of M⁻¹K (Belytschko, Liu & Moran 2000, §6.3). A Rayleigh quotient of M^{-1/2} K M^{-1/2}
//! is a lower bound of ω_max², so a bound ω̄ that is an upper bound must exceed it.
//!
//! Problem: the ENF model of `explicit_energy_balance_enf.rs` (two 1 mm bodies, 0.5 mm Q9,
//! penalty α = 5.7·10⁵ N/mm³), where the solid and the interface-spring frequencies are close:
//! there the smallest per-kernel 2/ω ([`Model::stable_time_step`]) exceeds the true limit (an
//! explicit run at 0.9 of it gained energy and initiated the whole interface within 2 μs).
//! The tangent K is assembled at u = 0 (symmetric there); ω_max² is estimated by 4000 power
//! iterations and the Rayleigh quotient.
//!
//! Checked: (1) the driver's bound ω̄ ≥ √(Rayleigh quotient) (the step is safe), (2) ω̄ is at
//! most 1.10 times it (the bound is not wastefully pessimistic: measured 3.5 % above, so 10 %
//! is about three times the gap; λ_max(A + B) ≤ λ_max(A) + λ_max(B) could overestimate by up
//! to √2 if the two parts peaked in different modes, and a bound that lost its tightness
//! that way — or one that summed instead of combining the kernels — would fail);
//! (3) `driver.time_step` = 1.01 × the automatic step is rejected with the stable value in the
//! message, 0.99 × is accepted.

#[macro_use]
mod common;

use std::path::Path;

use delam::case::Case;
use delam::case::schema::{Driver, ExplicitSettings};
use delam::driver::explicit::ExplicitSolver;
use delam::kernel::{Request, Tangent};
use delam::model::Model;
use delam::model::assembly::Assembly;

const CASE: &str = concat!(
    r#"
[analysis]
section = "plane-stress"
width = 1.0
"#,
    t300_material!(),
    r#"[interface.cohesive]
penalty_normal = 5.7e5
penalty_shear = 5.7e5
strength_normal = 66.5
strength_shear = 133.7
g_ic = 0.2
g_iic = 0.6
bk_eta = 2.0
friction = 0.3
viscosity = 0.0
[laminate]
layup = "[0_2]"
material = "T300"
ply_thickness = 1.0
[geometry]
kind = "enf"
length = 30.0
crack_length = 10.0
half_span = 12.5
elements = 60
[[supports]]
set = "support-left"
fix = ["x", "y"]
[[supports]]
set = "support-right"
fix = ["y"]
[driver]
kind = "explicit"
end_time = 1.0e-6
safety_factor = 0.9
"#
);

/// Largest eigenvalue estimate (Rayleigh quotient after power iteration) of M^{-1/2}KM^{-1/2}.
fn rayleigh_omega_squared(model: &mut Model) -> f64 {
    let prescribed: Vec<usize> = model.loads.prescribed.iter().map(|p| p.dof).collect();
    let mut assembly = Assembly::new(model, &prescribed).unwrap();
    let u = vec![0.0; model.dof_count()];
    let request = Request {
        tangent: Tangent::Consistent,
        dt: 0.0,
    };
    assembly.evaluate(model, &u, request).unwrap();
    let mut inv_sqrt_m = vec![0.0; assembly.free_count];
    for (d, e) in assembly.equation.iter().enumerate() {
        if let Some(e) = e {
            inv_sqrt_m[*e] = 1.0 / model.nodal_mass[d / 2].sqrt();
        }
    }
    let n = assembly.free_count;
    let k = assembly.tangent();
    let (col_ptr, row_idx, val) = (k.symbolic().col_ptr(), k.symbolic().row_idx(), k.val());
    let apply = |x: &[f64], y: &mut [f64]| {
        y.fill(0.0);
        for c in 0..n {
            let xc = x[c] * inv_sqrt_m[c];
            for p in col_ptr[c]..col_ptr[c + 1] {
                y[row_idx[p]] += val[p] * xc;
            }
        }
        for r in 0..n {
            y[r] *= inv_sqrt_m[r];
        }
    };
    // A deterministic, rough start vector (all modes present).
    let mut x: Vec<f64> = (0..n)
        .map(|i| ((i * 7919) % 104_729) as f64 - 52_000.0)
        .collect();
    let mut y = vec![0.0; n];
    let mut lambda = 0.0;
    for _ in 0..4000 {
        let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        x.iter_mut().for_each(|v| *v /= norm);
        apply(&x, &mut y);
        lambda = x.iter().zip(&y).map(|(a, b)| a * b).sum();
        std::mem::swap(&mut x, &mut y);
    }
    lambda
}

#[test]
fn automatic_step_bounds_the_true_highest_frequency() {
    let case = Case::parse(CASE, Path::new("enf-step.toml")).unwrap();
    let mut model = Model::build(&case).unwrap();
    let (bound, what) = model.stable_time_step();
    let omega_rq = rayleigh_omega_squared(&mut model).sqrt();
    let omega_bound = 2.0 / bound;
    println!("omega: Rayleigh {omega_rq:.4e}, bound {omega_bound:.4e} rad/s ({what})");
    assert!(omega_bound >= omega_rq, "{omega_bound} < {omega_rq}");
    // 1.10: about three times the measured 3.5 % gap (see the header).
    assert!(
        omega_bound <= 1.10 * omega_rq,
        "{omega_bound} vs {omega_rq}"
    );
}

#[test]
fn a_user_step_above_the_stable_step_is_an_input_error() {
    let case = Case::parse(CASE, Path::new("enf-step.toml")).unwrap();
    let Some(Driver::Explicit(settings)) = &case.file.driver else {
        panic!("explicit driver expected");
    };
    let model = Model::build(&case).unwrap();
    let automatic = 0.9 * model.stable_time_step().0;
    let too_large = ExplicitSettings {
        time_step: Some(1.01 * automatic),
        ..settings.clone()
    };
    let e = ExplicitSolver::new(model, &too_large).unwrap_err();
    let text = e.to_string();
    assert_eq!(e.exit_code(), 2, "{text}");
    assert!(
        text.contains("driver.time_step") && text.contains(&format!("{automatic:.6e}")),
        "{text}"
    );
    let fine = ExplicitSettings {
        time_step: Some(0.99 * automatic),
        ..settings.clone()
    };
    let solver = ExplicitSolver::new(Model::build(&case).unwrap(), &fine).unwrap();
    assert!(solver.time_step() <= 0.99 * automatic * (1.0 + 1e-12));
    // The ENF has an initial crack: the damaged-interface step applies from the start, and
    // the solver says so (time 0).
    let stable = automatic / 0.9;
    let (t, _, dt) = solver.reduced_time_step().expect("reduced from the start");
    assert_eq!(t, 0.0);
    assert!(dt <= fine.damaged_safety_factor * stable * (1.0 + 1e-12));
}
