//! A consistency check, not a verification: the shipped impact cases run in the suite
//! (`cases/impact/grady-beam.toml` and `cases/impact/grady-beam-uncracked.toml`, as shipped
//! except that they stop at 10 μs; the full runs take about a minute and a half and
//! `explicit_grady_figures.rs` runs them), and two delam runs are compared with each other.
//! No independent reference enters (the file was `explicit_grady_beam_short.rs`, listed as
//! verification; issue 14 item 6 renamed it for what it is).
//!
//! The argument that the two runs must agree is causality: in the first 10 μs the impact
//! pulse (a half-sine of 200 μs, so still a ramp ≈ P π t/T) has only started to bend the beam
//! under the load; the crack lies 20 mm away, beyond the reach of any signal that could return
//! to the midspan by then with more than a small amplitude. So the midspan deflection of the
//! cracked, total-Lagrangian run equals that of the uncracked linear run within 1 % (the
//! deflection is ~10⁻² mm, 1/200 of the thickness: geometric nonlinearity is far below 1 %).
//! A bug common to both runs (the element, the mass, the integrator) passes this test; the
//! explicit driver's references are in the other `explicit_*` tests (docs/verification.md §4).
//!
//! Checked besides: both runs write `history.csv` with the documented columns (the crack pair
//! columns only for the cracked run) and `summary.json` with driver `explicit`; the energy
//! balance error is below 10⁻³; nothing initiates in 10 μs (the events list is empty).

use std::path::{Path, PathBuf};

use delam::case::Case;
use delam::case::schema::Driver;
use delam::driver::explicit::run;

fn shortened(name: &str) -> Case {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("cases/impact")
        .join(name);
    let mut case = Case::load(&path).unwrap();
    if let Some(Driver::Explicit(s)) = &mut case.file.driver {
        s.end_time = 10e-6;
    }
    case
}

fn last(dir: &Path, column: &str) -> (f64, String) {
    let text = std::fs::read_to_string(dir.join("history.csv")).unwrap();
    let header = text.lines().next().unwrap().to_string();
    let i = header
        .split(',')
        .position(|h| h == column)
        .unwrap_or_else(|| panic!("{column} in {header}"));
    let v = text.lines().last().unwrap().split(',').nth(i).unwrap();
    (v.parse().unwrap(), header)
}

#[test]
fn shipped_impact_cases_run_and_agree_before_the_crack_matters() {
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let (dc, du) = (
        tmp.join("grady-short-cracked"),
        tmp.join("grady-short-uncracked"),
    );
    let cracked = run(&shortened("grady-beam.toml"), &dc).unwrap();
    let uncracked = run(&shortened("grady-beam-uncracked.toml"), &du).unwrap();
    let (wc, hc) = last(&dc, "impact_uy");
    let (wu, hu) = (last(&du, "impact_uy").0, last(&du, "impact_uy").1);
    println!("midspan at 10 us: cracked {wc:.6e} mm, uncracked linear {wu:.6e} mm");
    assert!(wu < -1e-3, "the beam moves down: {wu}");
    assert!((wc / wu - 1.0).abs() < 0.01, "{wc} vs {wu}");
    assert!(hc.contains("crack_opening") && !hu.contains("crack_opening"));
    for h in [&hc, &hu] {
        for col in [
            "time",
            "load0_force",
            "reaction_y",
            "energy_error",
            "delaminated_length",
        ] {
            assert!(h.split(',').any(|c| c == col), "{col}");
        }
    }
    for (s, d) in [(&cracked, &dc), (&uncracked, &du)] {
        assert_eq!(s.driver, "explicit");
        assert!(s.energy_balance_error.unwrap() < 1e-3, "{s:?}");
        assert!(s.events.is_empty(), "{:?}", s.events);
        let json = std::fs::read_to_string(d.join("summary.json")).unwrap();
        assert!(json.contains("\"driver\": \"explicit\""));
    }
}
