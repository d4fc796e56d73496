//! The sensitivity table of docs/verification.md §2.3, asserted as the page prints it: the
//! eight Table 2 cells under the shipped reading and under the four readings of what the paper
//! leaves open (`delam table chang-springer` with `--section plane-stress`,
//! `--load-direction perpendicular-to-leg`, `--alpha-is arc-span`, and the last two together).
//!
//! The test reads the table from docs/verification.md (the row of each cell, one column per
//! reading, entries "F/(W H) mode") and runs every cell of every reading, so that a figure on
//! the page that the code no longer produces fails. Tolerance: the page prints F/(W H) to
//! 0.1 MPa, so |ours − printed| ≤ 0.05 MPa plus 1e-9 for the rounding edge; the mode must be the
//! printed one. These are delam's own figures (the readings are delam's, not a reference): the
//! check is that the documentation is the code's, as for the Table 2 pins.
//!
//! Ignored in the suite (40 runs, about 4 minutes on two shared cores):
//! `cargo test --release --test chang_springer_sensitivity -- --ignored --nocapture`.
use std::path::Path;

use delam::case::schema::{AlphaReading, BendLoadDirection};
use delam::material::SectionModel;
use delam::study::chang_springer::{Reading, run_table};

/// The §2.3 table of docs/verification.md: per cell ("90, 1, out"), the five entries
/// (load, mode) in the page's column order.
fn documented() -> Vec<(String, Vec<(f64, String)>)> {
    let text = std::fs::read_to_string("docs/verification.md").unwrap();
    let start = text
        .find("| cell | shipped | `--section plane-stress`")
        .expect("the §2.3 table");
    text[start..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            let cols: Vec<&str> = l.trim_matches('|').split('|').map(str::trim).collect();
            let entries = cols[1..]
                .iter()
                .map(|e| {
                    let (v, m) = e.split_once(' ').unwrap_or_else(|| panic!("{e}"));
                    (v.parse().unwrap(), m.to_string())
                })
                .collect();
            (cols[0].to_string(), entries)
        })
        .collect()
}

#[test]
#[ignore = "40 bend runs, about 4 minutes; run with --ignored"]
fn sensitivity_table_is_the_codes() {
    let table = documented();
    assert_eq!(table.len(), 8, "eight cells");
    let readings = [
        Reading::default(),
        Reading {
            section: Some(SectionModel::PlaneStress),
            ..Reading::default()
        },
        Reading {
            load_direction: Some(BendLoadDirection::PerpendicularToLeg),
            ..Reading::default()
        },
        Reading {
            alpha_is: Some(AlphaReading::ArcSpan),
            ..Reading::default()
        },
        Reading {
            alpha_is: Some(AlphaReading::ArcSpan),
            load_direction: Some(BendLoadDirection::PerpendicularToLeg),
            ..Reading::default()
        },
    ];
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let mut wrong = Vec::new();
    for (k, reading) in readings.into_iter().enumerate() {
        let out = tmp.join(format!("sensitivity-{k}"));
        let _ = std::fs::remove_dir_all(&out);
        let rows = run_table(Path::new("cases/chang-springer"), &out, reading).unwrap();
        for r in &rows {
            let cell = format!(
                "{}, {}, {}",
                r.alpha_deg,
                r.r_over_h,
                if r.loading == "outward" { "out" } else { "in" }
            );
            let (_, entries) = table
                .iter()
                .find(|(c, _)| *c == cell)
                .unwrap_or_else(|| panic!("{cell} in the table"));
            let (printed, mode) = &entries[k];
            let ours = r.load.unwrap();
            println!(
                "reading {k} {cell}: {ours:.3} {} (printed {printed} {mode})",
                r.mode
            );
            if (ours - printed).abs() > 0.05 + 1e-9 || r.mode != *mode {
                wrong.push(format!(
                    "reading {k}, {cell}: {ours:.2} {} against {printed} {mode}",
                    r.mode
                ));
            }
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
}
