//! In-plane first failure of the Chang–Springer bends is mesh-converged at the shipped
//! density: the ply stresses are recovered at the ply surfaces (nodal extrapolation from the
//! Gauss points, `src/element/recovery.rs`), where Tsai–Hill peaks.
//!
//! **Reference.** A converged refinement: docs/verification.md §2.4 runs the whole table at
//! K = 1, 2, 3, 4 (K multiplies the elements along the arc, the legs and through each ply) and
//! estimates the limit by Richardson extrapolation; this test repeats its first step on the two
//! in-plane cells where the recovery matters most: 90°, R/H = 1, inward (converging from
//! above) and 90°, R/H = 4, outward (from below, an in-plane failure beside the delamination).
//!
//! **Checked.** For K = 1 and K = 2: the failure is in-plane, at the leg–arc junction
//! (x between 3H and 5H: not at the clamp, whose singular corner is left out by
//! `src/model/end_zones.rs`), and the K = 1 load is within 1 % of the K = 2 load (measured
//! +0.38 % and −0.44 %; the Richardson limit of §2.4 is within 0.7 % of K = 1, and with
//! Gauss points only the first refinement moved these loads by 4 %).
use std::path::Path;

use delam::case::Case;
use delam::case::schema::Geometry;

/// First failure (mode, load in N, x of the site over H) of a cell at refinement `k`.
fn first_failure(name: &str, k: usize) -> (String, f64, f64) {
    let mut case = Case::load(Path::new(&format!("cases/chang-springer/{name}.toml"))).unwrap();
    case.file.laminate.as_mut().unwrap().elements_per_body *= k;
    if let Geometry::Bend {
        elements_arc,
        elements_leg,
        ..
    } = &mut case.file.geometry
    {
        *elements_arc *= k;
        *elements_leg *= k;
    }
    let out = std::env::temp_dir().join(format!("delam-inplane-{name}-{k}-{}", std::process::id()));
    let s = delam::driver::quasi_static::run(&case, &out).unwrap();
    std::fs::remove_dir_all(&out).ok();
    let site = s.first_failure_site.unwrap();
    (
        s.failure_mode,
        s.first_failure_load.unwrap(),
        site.position[0] / s.thickness,
    )
}

#[test]
fn in_plane_first_failure_is_converged_at_the_shipped_density() {
    for name in ["bend-a90-rh1-in", "bend-a90-rh4-out"] {
        let (m1, p1, x1) = first_failure(name, 1);
        let (m2, p2, x2) = first_failure(name, 2);
        let diff = p1 / p2 - 1.0;
        println!(
            "{name}: K = 1 {p1:.4} N ({m1}, x = {x1:.2} H), K = 2 {p2:.4} N ({m2}, x = {x2:.2} H): {:+.3} %",
            100.0 * diff
        );
        for (m, x) in [(&m1, x1), (&m2, x2)] {
            assert_eq!(m, "in-plane", "{name}");
            assert!((3.0..5.0).contains(&x), "{name}: failure at x = {x} H");
        }
        // 1 %: the bound on the shipped density's distance from the converged value.
        assert!(diff.abs() < 0.01, "{name}: K = 1 {p1} vs K = 2 {p2}");
    }
}
