//! Every shipped case in `cases/` is valid and builds; the quasi-static ones that are not part
//! of another suite test (the Chang–Springer table has `chang_springer_table2.rs`, the impact
//! cases the explicit tests) run to their end here.
//!
//! Reference for the runs: a specimen (DCB, ENF, MMB) loaded at its loading points first fails
//! by delamination at the crack tip, not in-plane (the Chang–Springer index at the tip of a
//! sharp crack grows faster than any ply stress), and the Gmsh quarter bend fails at a finite
//! load. These are qualitative checks; the specimen cases are demonstrations of the generators.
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

#[test]
fn specimen_and_gmsh_cases_run_to_first_failure() {
    for (path, mode) in [
        ("cases/specimens/dcb.toml", "delamination"),
        ("cases/specimens/enf.toml", "delamination"),
        ("cases/specimens/mmb.toml", "delamination"),
        // Delamination at 210 N since the in-plane criterion leaves out one laminate thickness
        // at the clamp (src/model/end_zones.rs): evaluated everywhere, the recovered stresses
        // of the outer ply at the clamped section failed it first, at 128 N, 11° from the clamp;
        // away from it the in-plane index is 0.73 at the last load.
        ("cases/gmsh/quarter-bend.toml", "delamination"),
    ] {
        let case = Case::load(Path::new(path)).unwrap();
        assert!(matches!(case.file.driver, Some(Driver::QuasiStatic(_))));
        let out = std::env::temp_dir().join(format!(
            "delam-shipped-{}-{}",
            std::process::id(),
            Path::new(path).file_stem().unwrap().to_string_lossy()
        ));
        let s =
            delam::driver::quasi_static::run(&case, &out).unwrap_or_else(|e| panic!("{path}: {e}"));
        assert_eq!(s.failure_mode, mode, "{path}");
        assert!(s.first_failure_load.unwrap() > 0.0);
        assert!(out.join("summary.json").exists() && out.join("load_displacement.csv").exists());
    }
}
