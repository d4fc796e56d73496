//! A patch gives the same stresses under both drivers.
//!
//! Reference: the patch test. A 0° T300 bar (10 × 2 mm, plane strain, linear kinematics,
//! 5 × 2 Q9 elements) held at its start (x on the end section, y at its bottom node) and pulled
//! at its end by P = 100 N as a uniform traction (consistent shares) is in uniform uniaxial
//! stress: σ along the ply = P/(H W) = 50 MPa at every Gauss point, the other components zero.
//! The quasi-static driver gives it to round-off. The explicit run is the one `delam run
//! --driver explicit` derives from the same case: the smooth step of the load point's
//! work-conjugate displacement to its linear static value over 4 T₁, held for 4 T₁, with
//! mass-proportional damping at critical for ω₁ (`damping_ratio = 1`), which damps every
//! mode at the same rate ζ₁ω₁, so the transient has decayed by e^{−2π·8} ≈ 1e-22 at the end
//! (it is damped while loading too).
//!
//! Measured (2026-12-17): explicit end state against the quasi-static stresses, largest
//! difference of any component at any Gauss point 2.5e-14 of P/A (round-off). Bounds: 1e-9
//! for the patch test (round-off of a 10-element solve), and 1e-10 for the explicit state
//! (4000 times the measured round-off, twelve orders above the decayed transient; any
//! difference in the element kernel between the drivers — a factor, a sign, a lost term —
//! would be of order one).
#[macro_use]
mod common;

use std::path::Path;

use delam::case::Case;
use delam::case::schema::Driver;
use delam::driver::cross_driver::derive_explicit;
use delam::driver::explicit::ExplicitSolver;
use delam::driver::quasi_static::QuasiStatic;
use delam::kernel::Kernel;
use delam::model::Model;

const CASE: &str = concat!(
    r#"
title = "Patch: a bar in uniform tension"
[analysis]
section = "plane-strain"
width = 1.0
kinematics = "linear"
"#,
    t300_material!(),
    unused_cohesive_interface!(),
    r#"[laminate]
layup = "[0]"
material = "T300"
ply_thickness = 2.0
bodies = "ply"
elements_per_body = 2
[geometry]
kind = "beam"
length = 10.0
elements = 5
ends = "free"
[[supports]]
set = "start"
fix = ["x"]
[[supports]]
set = "start-bottom"
fix = ["y"]
[[loads]]
set = "end"
kind = "force"
direction = [1.0, 0.0]
value = 100.0
amplitude = "ramp"
[driver]
kind = "quasi-static"
steps = 1
[driver.explicit]
loading_periods = 4
hold_periods = 4
damping_ratio = 1.0
[output]
vtu = false
"#
);

const STRESS: f64 = 100.0 / (2.0 * 1.0);

/// [σ along, through, shear, width] at every Gauss point of every solid.
fn stresses(model: &Model, u: &[f64]) -> Vec<[f64; 4]> {
    let mut out = Vec::new();
    for e in &model.solids {
        let ue: Vec<f64> = e
            .nodes()
            .iter()
            .flat_map(|&n| [u[2 * n], u[2 * n + 1]])
            .collect();
        for s in e.stresses(&ue).unwrap() {
            out.push([
                s.along_ply,
                s.through_thickness,
                s.interlaminar_shear,
                s.width,
            ]);
        }
    }
    out
}

#[test]
fn a_patch_in_uniform_tension_has_the_same_stresses_under_both_drivers() {
    let case = Case::parse(CASE, Path::new("patch.toml")).unwrap();
    // Quasi-static.
    let Some(Driver::QuasiStatic(settings)) = case.file.driver.clone() else {
        panic!("quasi-static case");
    };
    let mut model = Model::build(&case).unwrap();
    let sol = QuasiStatic::new(&mut model, settings)
        .unwrap()
        .solve(|_| Ok(()))
        .unwrap();
    let qs = stresses(&model, &sol.displacement);
    for s in &qs {
        assert!(
            (s[0] / STRESS - 1.0).abs() < 1e-9,
            "quasi-static σ along {}",
            s[0]
        );
        for c in &s[1..3] {
            assert!(c.abs() < 1e-9 * STRESS, "quasi-static σ {s:?}");
        }
    }
    // Explicit, derived from the same case.
    let derived = derive_explicit(&case, None, None).unwrap();
    let Some(Driver::Explicit(x)) = &derived.case.file.driver else {
        panic!("explicit case derived");
    };
    let mut solver = ExplicitSolver::new(Model::build(&derived.case).unwrap(), x).unwrap();
    solver.run_to_end().unwrap();
    let ex = stresses(solver.model(), solver.displacement());
    let worst = qs
        .iter()
        .zip(&ex)
        .flat_map(|(a, b)| (0..4).map(move |k| (a[k] - b[k]).abs() / STRESS))
        .fold(0.0, f64::max);
    eprintln!("largest explicit − quasi-static difference: {worst:.3e} of P/A");
    assert!(
        worst < 1e-10,
        "explicit against quasi-static: {worst:e} of P/A"
    );
}
