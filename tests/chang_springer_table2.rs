//! Chang & Springer (1986), as tabulated in Table 2 of the source paper: first-failure loads
//! F/(W·H) of curved T300/1034-C bends (α = 90°, 120°; R/H = 1, 2, 4; outward and inward).
//!
//! What is checked, for the eight shipped cases `cases/chang-springer/*.toml` run by the
//! quasi-static driver exactly as `delam table chang-springer` runs them:
//! 1. the failure mode matches the paper in every cell but one (α = 120°, R/H = 4, outward),
//!    where the delamination index is 0.942 at our in-plane failure load (the run lands on
//!    that failure, `land_on_first_failure`): the modes are within 6 % of each other,
//!    asserted as an index of at least 0.9 (within 10 %, the paper's "practically
//!    simultaneous"); docs/verification.md discusses it;
//! 2. the paper's trends: outward strength grows with R/H at both angles; at R/H = 1 inward
//!    loading is about twice as strong as outward at both angles (paper: 2.35 and 2.53; ours
//!    2.33 and 2.00): asserted as a ratio above 1.8, the paper's "about twice" with a 10 %
//!    margin below our lower ratio — a trend check, not a pin (the pins are item 3);
//! 3. drift: every load stays within 1 % of `tests/reference/chang_springer_table2.json`, the
//!    values of the run documented in docs/verification.md. This pin is a regression guard, not
//!    a validation: the comparison with the paper (−27 % to +18 %) is reported, not asserted,
//!    because the paper leaves the load direction, the meaning of α and the layup open
//!    (docs/verification.md, sensitivity study). 1 % is well above the run-to-run and
//!    platform variation (bit-identical runs; step-size effects ~0.1 %) and well below any
//!    modelling change worth noticing.
use std::path::Path;

use delam::study::chang_springer::{Reading, run_table};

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
        if (r.alpha_deg, r.r_over_h, r.loading.as_str()) == (120, 4, "outward") {
            // In-plane first, delamination index ≥ 0.9 at that load (see the summary note).
            let summary: serde_json::Value = serde_json::from_str(
                &std::fs::read_to_string(out.join("bend-a120-rh4-out/summary.json")).unwrap(),
            )
            .unwrap();
            let note = summary["notes"]
                .as_array()
                .unwrap()
                .iter()
                .filter_map(|n| n.as_str())
                .find(|n| n.starts_with("delamination not reached"))
                .unwrap()
                .to_string();
            let index: f64 = note
                .split("index ")
                .nth(1)
                .unwrap()
                .split(' ')
                .next()
                .unwrap()
                .parse()
                .unwrap();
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
        assert!(ratio > 1.8, "inward / outward = {ratio} at α = {a}");
    }
    let reference: serde_json::Value =
        serde_json::from_str(include_str!("reference/chang_springer_table2.json")).unwrap();
    for r in &rows {
        let key = format!("a{}-rh{}-{}", r.alpha_deg, r.r_over_h, r.loading);
        let pinned = reference[&key]
            .as_f64()
            .unwrap_or_else(|| panic!("no pin for {key}"));
        let ours = r.load.unwrap();
        assert!(
            (ours - pinned).abs() <= 0.01 * pinned,
            "{key}: {ours} drifted from the pinned {pinned}"
        );
    }
}
