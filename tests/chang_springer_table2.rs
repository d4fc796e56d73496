//! Chang & Springer (1986), as tabulated in Table 2 of the source paper: first-failure loads
//! F/(W·H) of curved T300/1034-C bends (α = 90°, 120°; R/H = 1, 2, 4; outward and inward).
//!
//! What is checked, for the eight shipped cases `cases/chang-springer/*.toml` run by the
//! quasi-static driver exactly as `delam table chang-springer` runs them:
//! 1. the failure mode matches the paper in every cell but the two at R/H = 4, outward, which
//!    fail in-plane at the leg–arc junction (more than 3H from the clamp, which the in-plane
//!    criterion leaves out within H: `src/model/end_zones.rs`) with the delamination index
//!    at that load at 0.9 or more (measured 0.99 at 90°, 0.93 at 120°): the two modes within
//!    about 10 % of each other; docs/verification.md §2.2 discusses it;
//! 2. the paper's trends: outward strength grows with R/H at both angles; at R/H = 1 inward
//!    loading is much stronger than outward at both angles (paper: 2.35 and 2.53 times; ours
//!    2.14 and 1.86 with the in-plane stresses recovered at the ply surfaces): asserted as a
//!    ratio above 1.5 — a trend check, not a pin (the pins are item 3);
//! 3. drift: every load stays within 1 % of `tests/reference/chang_springer_table2.json`, the
//!    values of the run documented in docs/verification.md. This pin is a regression guard, not
//!    a validation: the comparison with the paper (−27 % to +18 %) is reported, not asserted,
//!    because the paper leaves the load direction, the meaning of α and the layup open
//!    (docs/verification.md, sensitivity study). 1 % is well above the run-to-run and
//!    platform variation (bit-identical runs; step-size effects ~0.1 %) and well below any
//!    modelling change worth noticing.
use std::path::Path;

use delam::study::chang_springer::{Reading, run_table};

/// The summary's note "delamination not reached: index X at the last load …" and its X.
fn delamination_not_reached(summary: &serde_json::Value) -> Option<(String, f64)> {
    not_reached(summary, "delamination")
}

/// The summary's note "`mode` not reached: index X at the last load …" and its X.
fn not_reached(summary: &serde_json::Value, mode: &str) -> Option<(String, f64)> {
    let note = summary["notes"]
        .as_array()?
        .iter()
        .filter_map(|n| n.as_str())
        .find(|n| n.starts_with(&format!("{mode} not reached")))?
        .to_string();
    let index = note
        .split("index ")
        .nth(1)?
        .split(' ')
        .next()?
        .parse()
        .ok()?;
    Some((note, index))
}

/// The drift guard: `ours` within 1 % of the pin `key` of the reference file.
fn assert_pinned(reference: &serde_json::Value, key: &str, ours: f64) {
    let pinned = reference[key]
        .as_f64()
        .unwrap_or_else(|| panic!("no pin for {key}"));
    assert!(
        (ours - pinned).abs() <= 0.01 * pinned,
        "{key}: {ours} drifted from the pinned {pinned}"
    );
}

#[test]
fn table2_modes_trends_and_drift() {
    let out = std::env::temp_dir().join(format!("delam-table2-{}", std::process::id()));
    let rows = run_table(Path::new("cases/chang-springer"), &out, Reading::default()).unwrap();
    let find = |a: u32, rh: u32, l: &str| {
        rows.iter()
            .find(|r| r.alpha_deg == a && r.r_over_h == rh && r.loading == l)
            .unwrap()
    };
    for r in &rows {
        eprintln!(
            "a{} rh{} {}: {:?} {} (paper {} {})",
            r.alpha_deg, r.r_over_h, r.loading, r.load, r.mode, r.paper_load, r.paper_mode
        );
        if (r.r_over_h, r.loading.as_str()) == (4, "outward") {
            // In-plane first at the leg–arc junction, delamination index ≥ 0.9 at that load
            // (see the summary note).
            let summary: serde_json::Value = serde_json::from_str(
                &std::fs::read_to_string(
                    out.join(format!("bend-a{}-rh4-out/summary.json", r.alpha_deg)),
                )
                .unwrap(),
            )
            .unwrap();
            let h = summary["thickness"].as_f64().unwrap();
            let x = summary["first_failure_site"]["position"][0]
                .as_f64()
                .unwrap();
            assert!(
                x > 3.0 * h,
                "a{} rh4 out: in-plane failure at x = {x} mm, not at the leg–arc junction (4H)",
                r.alpha_deg
            );
            let (note, index) = delamination_not_reached(&summary).unwrap();
            assert!(r.mode == "I" && index >= 0.9, "{note}");
        } else {
            assert_eq!(
                r.mode, r.paper_mode,
                "mode of a{} rh{} {}",
                r.alpha_deg, r.r_over_h, r.loading
            );
        }
    }
    for a in [90, 120] {
        let l = |rh| find(a, rh, "outward").load.unwrap();
        assert!(
            l(1) < l(2) && l(2) < l(4),
            "outward strength grows with R/H at α = {a}"
        );
        let ratio = find(a, 1, "inward").load.unwrap() / l(1);
        assert!(ratio > 1.5, "inward / outward = {ratio} at α = {a}");
    }
    let reference: serde_json::Value =
        serde_json::from_str(include_str!("reference/chang_springer_table2.json")).unwrap();
    for r in &rows {
        let key = format!("a{}-rh{}-{}", r.alpha_deg, r.r_over_h, r.loading);
        assert_pinned(&reference, &key, r.load.unwrap());
    }
}

/// The same table under linear kinematics (`delam table chang-springer --kinematics linear`):
/// docs/verification.md §2.2 sets it beside the shipped total-Lagrangian one.
/// Checked: the modes match the paper in every cell but α = 120°, R/H = 4, outward, where the
/// in-plane and delamination loads are within 1 % of each other (measured 36.28 and 36.43:
/// a tie, either mode may come first); every first-failure load within 1 % of its pin
/// (`linear-…` in the reference file; the same drift guard as the shipped table).
#[test]
fn table2_linear_kinematics_modes_and_drift() {
    let out = std::env::temp_dir().join(format!("delam-table2-linear-{}", std::process::id()));
    let reading = Reading {
        kinematics: Some(delam::element::Kinematics::Linear),
        ..Reading::default()
    };
    let rows = run_table(Path::new("cases/chang-springer"), &out, reading).unwrap();
    let reference: serde_json::Value =
        serde_json::from_str(include_str!("reference/chang_springer_table2.json")).unwrap();
    for r in &rows {
        let key = format!("a{}-rh{}-{}", r.alpha_deg, r.r_over_h, r.loading);
        eprintln!(
            "linear {key}: {:?} {} (paper {} {})",
            r.load, r.mode, r.paper_load, r.paper_mode
        );
        if key == "a120-rh4-outward" {
            if let (Some(d), Some(i)) = (r.delamination_load, r.in_plane_load) {
                assert!((d / i - 1.0).abs() < 0.01, "{key}: D {d} vs I {i}");
            } else {
                // One mode only reached: the other's index at that load must be within 1 %.
                let summary: serde_json::Value = serde_json::from_str(
                    &std::fs::read_to_string(out.join("bend-a120-rh4-out/summary.json")).unwrap(),
                )
                .unwrap();
                let other = if r.mode == "I" {
                    "delamination"
                } else {
                    "in-plane"
                };
                let (note, index) = not_reached(&summary, other)
                    .unwrap_or_else(|| panic!("{key}: {:?}", summary["notes"]));
                assert!(index >= 0.99, "{note}");
            }
        } else {
            assert_eq!(r.mode, r.paper_mode, "linear {key}");
        }
        assert_pinned(&reference, &format!("linear-{key}"), r.load.unwrap());
    }
    std::fs::remove_dir_all(&out).ok();
}
