//! A quasi-static run that goes past its first failure and later stops on a step Newton cannot
//! converge still reports what it found: summary.json (status "failed") holds the first
//! failure (load, mode, place) and the events, the same as a run that stops at the failure.
//!
//! Reference: the same case with `stop_at_first_failure = true` (the same steps up to the
//! failure, so the same interpolated crossing to round-off). Case: the coarse cross-driver bend
//! (`cases/verification/bend-cross-driver-out.toml`) at R/H = 4, which fails in-plane at
//! 26.69 N and delaminates at 28.60 N; past that the delamination is unstable (the whole
//! interface goes, a snap-back that displacement control cannot follow) and the run stops on
//! Newton, at load factor 0.5612 on this machine (2026-12-17). Before the fix the failed
//! summary had `first_failure_load: null` and no events.
use std::path::Path;

use delam::case::Case;
use delam::driver::quasi_static::run;

fn case(stop: bool) -> Case {
    let text = std::fs::read_to_string("cases/verification/bend-cross-driver-out.toml")
        .unwrap()
        .replace("inner_radius = 1.0", "inner_radius = 4.0")
        .replace(
            "stop_at_first_failure = true",
            &format!("stop_at_first_failure = {stop}"),
        );
    Case::parse(&text, Path::new("rh4-coarse.toml")).unwrap()
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn a_run_past_first_failure_keeps_it_in_its_summary() {
    let base = std::env::temp_dir().join(format!("delam-keeps-failure-{}", std::process::id()));
    let (stop_dir, past_dir) = (base.join("stop"), base.join("past"));
    let stopped = run(&case(true), &stop_dir).unwrap();
    let reference = stopped.first_failure_load.unwrap();
    let past = run(&case(false), &past_dir);
    let s = summary(&past_dir);
    // Whether the later steps converge or not, the first failure is the reference's: the
    // same steps lead to it (1e-9: round-off of the same arithmetic).
    let load = s["first_failure_load"]
        .as_f64()
        .expect("first failure in the summary");
    assert!(
        (load - reference).abs() <= 1e-9 * reference,
        "{load} against {reference}"
    );
    assert_eq!(s["failure_mode"], stopped.failure_mode.as_str());
    assert_eq!(
        s["first_failure_site"]["element"],
        serde_json::json!(stopped.first_failure_site.as_ref().unwrap().element)
    );
    let kinds: Vec<&str> = s["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["kind"].as_str().unwrap())
        .collect();
    assert!(
        kinds.contains(&"in-plane") && kinds.contains(&"initiation"),
        "{kinds:?}"
    );
    // The peak is at least the delamination load (the run went past it).
    let peak = s["peak_load"].as_f64().unwrap();
    assert!(peak >= s["delamination_load"].as_f64().unwrap() * (1.0 - 1e-3));
    match past {
        Err(e) => {
            assert_eq!(s["status"], "failed");
            let notes = s["notes"].as_array().unwrap();
            assert!(
                notes
                    .iter()
                    .any(|n| n.as_str().unwrap().contains(&e.to_string()))
            );
        }
        Ok(_) => assert_eq!(s["status"], "complete"),
    }
    let _ = std::fs::remove_dir_all(&base);
}
