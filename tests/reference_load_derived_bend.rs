//! A bend with no guessed load (issue 13, item 6): the shipped Table 2 cases with their
//! `value` removed, run with the reference load delam derives (`src/driver/reference_load.rs`:
//! 3 × the linear first-failure load).
//!
//! References:
//! - the linear first-failure load P₁ against the independent peer (scikit-fem, K = 8,
//!   `tests/data/peer/skfem_table2_linear.json`, docs/verification.md §2.5);
//! - the first-failure load of the run with the derived load against the same case run with
//!   its shipped, hand-written load (51 N and 87 N, about 4 × the failure load): the failure
//!   load must not depend on the reference load, since the driver lands on the failure.
//!
//! Also through the CLI: `delam check` prints the derived value; a case whose load cannot be
//! derived (an explicit case) is refused with exit 2 naming `loads[0].value`.
use std::path::{Path, PathBuf};

use delam::case::Case;
use delam::driver::reference_load::{FACTOR, derive, linear_first_failure};

const BIN: &str = env!("CARGO_BIN_EXE_delam");

fn fresh(tag: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("reference-load-{tag}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The shipped case's text without its load `value` line.
fn without_value(name: &str) -> (String, PathBuf) {
    let path = PathBuf::from(format!("cases/chang-springer/{name}.toml"));
    let text = std::fs::read_to_string(&path).unwrap();
    let short: Vec<&str> = text
        .lines()
        .filter(|l| !l.trim_start().starts_with("value ="))
        .collect();
    assert_eq!(
        short.len() + 1,
        text.lines().count(),
        "{name}: one value line"
    );
    (short.join("\n"), path)
}

/// The converged peer's linear first-failure load F/(W H) (MPa) of a cell: the smaller of
/// its two modes at its finest mesh.
fn peer(name: &str) -> f64 {
    let text = std::fs::read_to_string("tests/data/peer/skfem_table2_linear.json").unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let cell = v["cells"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == name)
        .unwrap();
    let fine = cell["meshes"].as_array().unwrap().last().unwrap();
    assert_eq!(fine["refine"], 8);
    fine["delamination_load_mpa"]
        .as_f64()
        .unwrap()
        .min(fine["in_plane_load_mpa"].as_f64().unwrap())
}

fn first_failure(case: &Case, tag: &str) -> (String, f64) {
    let s = delam::driver::quasi_static::run(case, &fresh(tag)).unwrap();
    // The summary records the defaults the run used, the derived load among them.
    for d in &case.defaults {
        assert!(s.notes.contains(&format!("default {d}")), "{:?}", s.notes);
    }
    (s.failure_mode.to_string(), s.first_failure_load.unwrap())
}

#[test]
fn a_bend_without_a_load_value_fails_where_the_shipped_one_does() {
    // (cell, W H in mm²: the peer's F/(W H) times W H is a load in N). R/H 4 is the cell
    // where geometric nonlinearity moves the failure most (+16 %, and to in-plane failure).
    for (name, wh) in [
        ("bend-a90-rh1-out", 1.0),
        ("bend-a90-rh2-out", 1.0),
        ("bend-a90-rh4-out", 1.0),
    ] {
        let (text, path) = without_value(name);
        let mut case = Case::parse(&text, &path).unwrap();
        assert!(case.file.loads[0].value_omitted());
        let p1 = linear_first_failure(&case).unwrap();
        // Measured +0.09 % (R/H 1), +0.05 % (R/H 2) and −0.00 % (R/H 4) against the converged
        // peer: delam's linear delamination loads at the shipped density (§2.5). Bound 0.3 %,
        // §2.5's for the same figures.
        let diff = p1.value / (peer(name) * wh) - 1.0;
        println!(
            "{name}: linear first failure {:.4} N ({}), peer {diff:+.4e}",
            p1.value, p1.mode
        );
        assert_eq!(p1.mode, "delamination", "{name}");
        assert!(diff.abs() < 3e-3, "{name}: {diff:+.3e}");

        derive(&mut case).unwrap();
        let v = case.file.loads[0].value;
        // Rounded to 4 digits: within 5e-4 relative of 3 P₁.
        assert!((v / (FACTOR * p1.value) - 1.0).abs() < 5e-4, "{name}: {v}");
        assert!(
            case.defaults
                .iter()
                .any(|d| d.starts_with("loads[0].value = ")),
            "{:?}",
            case.defaults
        );
        let derived = first_failure(&case, &format!("{name}-derived"));
        let shipped = first_failure(&Case::load(&path).unwrap(), &format!("{name}-shipped"));
        // The driver lands within LANDING_TOLERANCE = 0.1 % of the crossing, for either
        // reference load, and then extrapolates homogeneously; measured +3.3e-6 (R/H 1),
        // −9.5e-6 (R/H 2) and −2.4e-6 (R/H 4, in-plane first). Bound 1e-4: a few times the
        // largest, far below the 0.1 % a failure found without landing could differ by.
        assert_eq!(derived.0, shipped.0, "{name}: the same first mode");
        let (derived, shipped) = (derived.1, shipped.1);
        let d = derived / shipped - 1.0;
        println!(
            "{name}: derived value {v} N, first failure {derived:.4} N, shipped {shipped:.4} N, {d:+.3e}"
        );
        assert!(d.abs() < 1e-4, "{name}: {derived} vs {shipped}");
    }
}

#[test]
fn check_prints_the_derived_load_and_an_explicit_case_must_write_it() {
    let dir = fresh("cli");
    let (text, _) = without_value("bend-a90-rh1-out");
    let case = dir.join("bend.toml");
    std::fs::write(&case, &text).unwrap();
    let out = std::process::Command::new(BIN)
        .args(["check", case.to_str().unwrap()])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("default        loads[0].value = ")
            && stdout.contains("the linear first-failure load"),
        "{stdout}"
    );
    // An explicit case: the load's value is a physical input, never derived.
    let grady = std::fs::read_to_string("cases/impact/grady-beam.toml").unwrap();
    let short: Vec<&str> = grady
        .lines()
        .filter(|l| !l.trim_start().starts_with("value ="))
        .collect();
    let case = dir.join("grady.toml");
    std::fs::write(&case, short.join("\n")).unwrap();
    let out = std::process::Command::new(BIN)
        .args(["check", case.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("value") && stderr.contains("missing"),
        "{stderr}"
    );
}
