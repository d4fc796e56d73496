//! Cross-driver consistency on two full Table 2 cells (issue 10): the explicit first failure
//! of `cases/chang-springer/bend-a90-rh4-out.toml` (geometrically nonlinear; in-plane at the
//! recovered ply-surface stresses, with the delamination index at 0.99) and
//! `bend-a90-rh1-in.toml` (in-plane) matches the quasi-static one.
//!
//! Reference: the quasi-static driver's first failure of the same case (see
//! tests/cross_driver_bend_first_failure.rs for the argument). `delam compare` defaults:
//! loading times 4 and 8 T₁, undamped, zero-rate extrapolation in n⁻².
//!
//! Measured (docs/verification.md §7.2): 90°/1/in −0.635 % (n=4), −0.172 % (n=8), −0.018 %
//! at zero rate; 90°/4/out −1.030 % (n=4), −0.230 % (n=8), +0.036 % at zero rate; the same
//! solid element as the quasi-static run in both. Bounds: the 1 % on the
//! first-failure load (zero rate), the same mode and place, and the trend
//! |error(n=8)| < |error(n=4)|.
//!
//! Ignored: each cell takes 4–15 minutes on 2 cores (147 k–300 k explicit steps per run).
//! Run: `cargo test --release --test cross_driver_table2_cells -- --ignored`.
use std::path::Path;

use delam::case::Case;
use delam::study::compare::{CompareOptions, compare, table};

fn check(name: &str, mode: &str) {
    let case = Case::load(Path::new(&format!("cases/chang-springer/{name}.toml"))).unwrap();
    let out = std::env::temp_dir().join(format!("delam-cross-{name}-{}", std::process::id()));
    let c = compare(&case, &out, &CompareOptions::default(), &mut |l| {
        eprintln!("{l}")
    })
    .unwrap();
    eprintln!("{}", table(&c));
    assert_eq!(c.failure_mode_quasi_static, mode);
    assert_eq!(c.failure_mode_explicit, mode);
    let (a, b) = (
        c.failure_site_quasi_static.as_ref().unwrap(),
        c.failure_site_explicit.as_ref().unwrap(),
    );
    assert_eq!((a.element, a.point), (b.element, b.point), "same place");
    let d = c.first_failure_diff_percent.unwrap();
    assert!(d.abs() < 1.0, "zero-rate first failure {d:+.3} % off");
    let e: Vec<f64> = c
        .explicit_runs
        .iter()
        .map(|r| r.first_failure_diff_percent.unwrap().abs())
        .collect();
    assert!(e[1] < e[0], "slower loading comes closer: {e:?}");
    std::fs::remove_dir_all(&out).ok();
}

#[test]
#[ignore = "4-15 minutes: cargo test --release --test cross_driver_table2_cells -- --ignored"]
fn bend_a90_rh4_out_explicit_first_failure_is_the_quasi_static_one() {
    check("bend-a90-rh4-out", "in-plane");
}

#[test]
#[ignore = "4-15 minutes: cargo test --release --test cross_driver_table2_cells -- --ignored"]
fn bend_a90_rh1_in_explicit_first_failure_is_the_quasi_static_one() {
    check("bend-a90-rh1-in", "in-plane");
}

/// The whole table (issue 10 item 5): `delam table chang-springer --compare`, all eight
/// cells, as shipped (reading of the paper as in docs/verification.md §2.1).
///
/// Measured (2026-12-17, docs/verification.md §7.2, "The whole table"): the zero-rate
/// explicit first failure within −0.02 … +0.04 % of the quasi-static one in every cell, the
/// same mode and the same place in all eight. Bound: 0.2 % (5× the largest measured), the
/// same mode and place in every cell. 50 minutes at load 12–20 (452 s of CPU).
#[test]
#[ignore = "about 10 minutes idle, 50 under load: cargo test --release --test cross_driver_table2_cells -- --ignored"]
fn whole_table_explicit_column_matches_the_quasi_static_one() {
    use delam::study::chang_springer::Reading;
    use delam::study::table_compare::{markdown, run_compare_table};
    let out = std::env::temp_dir().join(format!("delam-cross-table-{}", std::process::id()));
    let rows = run_compare_table(
        Path::new("cases/chang-springer"),
        &out,
        Reading::default(),
        &CompareOptions::default(),
        &mut |l| eprintln!("{l}"),
    )
    .unwrap();
    eprintln!("{}", markdown(&rows));
    assert_eq!(rows.len(), 8);
    for r in &rows {
        let cell = format!("{}°/{}/{}", r.alpha_deg, r.r_over_h, r.loading);
        assert_eq!(r.quasi_static_mode, r.explicit_mode, "{cell}");
        assert!(r.same_place, "{cell}: not the same place");
        let d = r.diff_percent.unwrap();
        assert!(
            d.abs() < 0.2,
            "{cell}: zero-rate first failure {d:+.3} % off"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}
