//! The command line in the user's terms (issue 13 items 1 and 7), through the `delam` binary:
//!
//! 1. `delam --help` states the units, the exit codes and points to the user guide;
//! 2. `delam check CASE | head -1` ends quietly when the reader goes away (SIGPIPE, no panic);
//! 3. `delam mesh --mark nosuch` and `--png 0` are refused (exit 2) before anything is written;
//! 4. progress: `--json` prints one JSON object per converged step of a quasi-static run, then
//!    the summary; without a terminal, plain lines go to stderr and `--quiet` silences them.
//!
//! Behaviours, not figures: each assertion is an exact property of the output.
use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_delam");
const BEND: &str = "cases/chang-springer/bend-a90-rh1-out.toml";

fn fresh(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("delam-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn help_gives_units_exit_codes_and_the_user_guide() {
    let o = Command::new(BIN).arg("--help").output().unwrap();
    assert_eq!(o.status.code(), Some(0));
    let text = String::from_utf8_lossy(&o.stdout);
    for part in [
        "N, mm, s, tonne",
        "Exit codes: 0",
        "2 bad input",
        "docs/user-guide.md",
        "--quiet",
        "--json",
    ] {
        assert!(text.contains(part), "--help lacks {part:?}:\n{text}");
    }
}

#[test]
fn a_closed_pipe_ends_check_quietly() {
    let mut child = Command::new(BIN)
        .args(["check", BEND])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    // The reader is gone (dropped above) after one line, as with `| head -1`.
    let o = child.wait_with_output().unwrap();
    assert!(first.starts_with("case"), "{first}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !err.contains("panicked") && !err.contains("Broken pipe"),
        "{err}"
    );
}

#[test]
fn mesh_picture_requests_are_checked_before_writing() {
    let out = fresh("mesh");
    for (args, names) in [
        (
            vec!["--png", "400", "--mark", "nosuch"],
            vec!["--mark", "nosuch", "clamped"],
        ),
        (vec!["--png", "0"], vec!["--png", "0"]),
        (
            vec!["--png", "400", "--window", "5,0,1,1"],
            vec!["--window"],
        ),
    ] {
        let o = Command::new(BIN)
            .args(["mesh", BEND, "--out", out.to_str().unwrap()])
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        for n in names {
            assert!(err.contains(n), "{args:?}: message lacks {n:?}: {err}");
        }
        assert!(
            !out.join("mesh.vtu").exists(),
            "{args:?}: wrote the VTU before refusing"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn json_progress_has_one_line_per_converged_step_then_the_summary() {
    let out = fresh("json");
    let o = Command::new(BIN)
        .args(["run", BEND, "--out", out.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON ({e}): {l}")))
        .collect();
    let (last, steps) = lines.split_last().unwrap();
    assert_eq!(last["summary"]["status"], "complete");
    assert_eq!(last["summary"]["failure_mode"], "delamination");
    // One line per converged step: as many as load_displacement.csv has rows.
    let csv = std::fs::read_to_string(out.join("load_displacement.csv")).unwrap();
    assert_eq!(steps.len(), csv.lines().count() - 1);
    for (k, s) in steps.iter().enumerate() {
        assert_eq!(s["driver"], "quasi-static");
        assert_eq!(s["step"], k + 1);
        assert!(s["load_factor"].as_f64().unwrap() >= 0.0);
    }
    assert!(steps.last().unwrap()["load_factor"].as_f64().unwrap() > 0.0);
    let _ = std::fs::remove_dir_all(&out);

    // Not a terminal: the end line on stderr; --quiet: nothing.
    let o = Command::new(BIN)
        .args(["run", BEND, "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("step ") && err.contains("damaged"), "{err}");
    let o = Command::new(BIN)
        .args([
            "run",
            BEND,
            "--out",
            out.to_str().unwrap(),
            "--overwrite",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&out);
}
