//! Cross-driver consistency: a bend loaded slowly under the explicit driver fails at the
//! quasi-static first-failure load, in the same mode and at the same place.
//!
//! Reference: the quasi-static driver's first failure of the same case (same model, same
//! kernels, same failure detector, same load: the force applied at the load point). The explicit
//! load differs from it by the dynamic error of a finite loading time, which for an undamped
//! smooth step of n fundamental periods falls as n⁻² (`src/study/compare.rs`); the zero-rate
//! extrapolation removes that term.
//!
//! Cases: `cases/verification/bend-cross-driver-{out,in}.toml`, the α = 90°, R/H = 1 bend with
//! two 0.5 mm plies (coarse, so the explicit runs take seconds), outward (fails by
//! delamination) and inward (fails in-plane: the Tsai–Hill route of the detector). `delam
//! compare` with its defaults: loading times 4 and 8 T₁, no damping.
//!
//! Measured (this machine, 2026-12): outward QS 13.7788 N, n=4 −0.697 %, n=8 −0.171 %, zero
//! rate +0.005 %; inward QS 28.7054 N (Tsai–Hill at the recovered ply-surface stresses),
//! n=4 −0.624 %, n=8 −0.162 %, zero rate −0.008 %; same interface point / solid element as the
//! quasi-static run; K/U at failure 3.1e-3 (n=4) and 7.7e-4 (n=8). Bounds, each a small multiple of what is measured:
//! - zero-rate load within 0.3 % (the full cells reach 0.04 %, docs/verification.md §7.2; the
//!   residue is the higher terms of the rate expansion and the 10-step failure sampling);
//! - the slow run (n=8) within 0.5 % (3× its 0.17 %), the fast one (n=4) within 1.5 % (2×);
//! - the trend: the error falls by a factor 2.5–8 from n=4 to n=8 (n⁻² predicts 4; measured
//!   4.1 and 3.9);
//! - K/U at the slow run's failure below 1e-2 (13× the measured 7.7e-4).
use std::path::Path;

use delam::case::Case;
use delam::study::compare::{CompareOptions, compare};

fn check(name: &str, mode: &str) {
    let case = Case::load(Path::new(&format!("cases/verification/{name}.toml"))).unwrap();
    let out = std::env::temp_dir().join(format!("delam-{name}-{}", std::process::id()));
    let c = compare(&case, &out, &CompareOptions::default(), &mut |l| {
        eprintln!("{l}")
    })
    .unwrap();
    eprintln!("{}", delam::study::compare::table(&c));
    assert_eq!(c.loading_periods, vec![4.0, 8.0], "the documented default");
    assert_eq!(c.failure_mode_quasi_static, mode);
    assert_eq!(c.failure_mode_explicit, mode);
    for r in &c.explicit_runs {
        assert_eq!(r.failure_mode, mode, "n = {}", r.loading_periods);
    }
    let (qs_site, ex_site) = (
        c.failure_site_quasi_static.as_ref().unwrap(),
        c.failure_site_explicit.as_ref().unwrap(),
    );
    assert_eq!(
        (qs_site.element, qs_site.point),
        (ex_site.element, ex_site.point),
        "the same point fails first"
    );
    let d = c.first_failure_diff_percent.unwrap();
    assert!(
        d.abs() < 0.3,
        "zero-rate load {d:+.3} % from the quasi-static one"
    );
    let e4 = c.explicit_runs[0].first_failure_diff_percent.unwrap();
    let e8 = c.explicit_runs[1].first_failure_diff_percent.unwrap();
    assert!(
        e4.abs() < 1.5 && e8.abs() < 0.5,
        "n=4 {e4:+.3} %, n=8 {e8:+.3} %"
    );
    let ratio = e4 / e8;
    assert!(
        (2.5..8.0).contains(&ratio),
        "the dynamic error falls as about n^-2: ratio {ratio}"
    );
    let ku = c.explicit_runs[1].kinetic_to_internal_at_failure.unwrap();
    assert!(ku < 1e-2, "K/U at failure {ku:.3e}");
    // The files a user reads.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("compare.json")).unwrap()).unwrap();
    for key in [
        "first_failure_load_quasi_static",
        "first_failure_load_explicit",
        "first_failure_diff_percent",
        "failure_mode_quasi_static",
        "failure_mode_explicit",
        "failure_site_quasi_static",
        "failure_site_explicit",
        "peak_load_quasi_static",
        "peak_load_explicit",
        "peak_load_diff_percent",
        "max_kinetic_to_internal",
        "loading_periods",
        "wall_time_quasi_static_s",
        "wall_time_explicit_s",
    ] {
        assert!(!json[key].is_null(), "compare.json has {key}");
    }
    let curves = std::fs::read_to_string(out.join("curves.csv")).unwrap();
    assert!(curves.lines().any(|l| l.starts_with("quasi-static,")));
    assert!(curves.lines().any(|l| l.starts_with("explicit-n8,")));
    assert!(out.join("compare.png").is_file());
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn outward_bend_delaminates_at_the_quasi_static_load() {
    check("bend-cross-driver-out", "delamination");
}

#[test]
fn inward_bend_fails_in_plane_at_the_quasi_static_load() {
    check("bend-cross-driver-in", "in-plane");
}
