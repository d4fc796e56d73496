//! Every shipped case in `cases/` is valid and builds; the quasi-static ones that are not part
//! of another suite test (the Chang–Springer table has `chang_springer_table2.rs`, the impact
//! cases the explicit tests, the specimens `specimens_shipped_defaults_corrected_beam_theory.rs`)
//! run to their end here.
//!
//! Reference for the run: the Gmsh quarter bend fails at a finite load, by delamination (a
//! qualitative check).
use std::path::{Path, PathBuf};

use delam::case::Case;
use delam::case::schema::Driver;
use delam::model::Model;

fn all_cases(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            all_cases(&p, out);
        } else if p.extension().is_some_and(|e| e == "toml") {
            out.push(p);
        }
    }
}

#[test]
fn every_shipped_case_validates_and_builds() {
    let mut cases = Vec::new();
    all_cases(Path::new("cases"), &mut cases);
    assert!(cases.len() >= 14, "found {} cases", cases.len());
    for p in &cases {
        let case = Case::load(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        let model = Model::build(&case).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert!(model.total_mass() > 0.0 && model.stable_time_step().0 > 0.0);
        assert!(case.file.driver.is_some(), "{} has no driver", p.display());
    }
}

/// The shipped specimens (DCB, ENF, MMB) run to their ends with the defaults in
/// `tests/specimens_shipped_defaults_corrected_beam_theory.rs`.
#[test]
fn gmsh_case_runs_to_first_failure() {
    // Delamination at 210 N since the in-plane criterion leaves out one laminate thickness at
    // the clamp (src/model/end_zones.rs): evaluated everywhere, the recovered stresses of the
    // outer ply at the clamped section failed it first, at 128 N, 11° from the clamp; away from
    // it the in-plane index is 0.73 at the last load.
    let path = "cases/gmsh/quarter-bend.toml";
    let case = Case::load(Path::new(path)).unwrap();
    assert!(matches!(case.file.driver, Some(Driver::QuasiStatic(_))));
    let out =
        std::env::temp_dir().join(format!("delam-shipped-{}-quarter-bend", std::process::id()));
    let s = delam::driver::quasi_static::run(&case, &out).unwrap_or_else(|e| panic!("{path}: {e}"));
    assert_eq!(s.failure_mode, "delamination");
    assert!(s.first_failure_load.unwrap() > 0.0);
    assert!(s.growth_onset_load.is_none());
    assert_eq!(s.end.as_deref(), Some("first-failure"));
    assert!(out.join("summary.json").exists() && out.join("load_displacement.csv").exists());
}
