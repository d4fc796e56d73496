//! Results folders a user can trust, through the `delam` binary (issue 13 item 4):
//!
//! 1. a run killed with SIGKILL leaves a folder that says so: `summary.json` parses and its
//!    status is `running`, `history.csv` holds only whole rows (each with the header's number
//!    of columns); a second run into that folder is refused (exit 2) with a message saying the
//!    earlier run was killed, and `--overwrite` clears it;
//! 2. a second run into a folder a live run holds is refused (exit 2), naming the live process;
//! 3. a reused folder is refused without `--overwrite`; with it, the earlier run's files are
//!    gone (no `final.vtu` of a run with VTU output beside a run without) and the new summary
//!    says `complete`.
//!
//! These are behaviours, not figures: each assertion is an exact property of the files.
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_delam");

fn fresh(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("delam-folder-it-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A copy of a shipped case with `(from, to)` edits, written into `dir`.
fn case(dir: &Path, shipped: &str, name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(shipped).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{shipped} lacks {from:?}");
        text = text.replacen(from, to, 1);
    }
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn run(case: &Path, out: &Path, extra: &[&str]) -> Output {
    Command::new(BIN)
        .arg("run")
        .arg(case)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

fn status(out: &Path) -> String {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    v["status"].as_str().unwrap().to_string()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn a_killed_run_is_marked_a_live_run_is_exclusive_and_reuse_needs_overwrite() {
    let dir = fresh("kill");
    let out = dir.join("out");
    // The Grady beam for 0.1 s instead of 300 us: minutes of work, killed after a few rows.
    let long = case(
        &dir,
        "cases/impact/grady-beam.toml",
        "long.toml",
        &[("end_time = 300.0e-6", "end_time = 0.1")],
    );
    let mut child = Command::new(BIN)
        .args([
            "run",
            long.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    let rows = |p: &Path| {
        std::fs::read_to_string(p)
            .map(|t| t.lines().count())
            .unwrap_or(0)
    };
    while rows(&out.join("history.csv")) < 3 {
        assert!(
            started.elapsed() < Duration::from_secs(300),
            "no history rows after 300 s"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the long run ended early"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    assert_eq!(status(&out), "running");

    // 2. a live run holds the folder.
    let quick = case(
        &dir,
        "cases/chang-springer/bend-a90-rh1-out.toml",
        "quick.toml",
        &[],
    );
    let second = run(&quick, &out, &["--overwrite"]);
    assert_eq!(second.status.code(), Some(2), "{}", stderr(&second));
    let e = stderr(&second);
    assert!(
        e.contains("--out") && e.contains(&child.id().to_string()) && !e.contains("os error"),
        "{e}"
    );

    // 1. kill it and read the folder.
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(status(&out), "running", "a killed run cannot mark itself");
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let mut lines = history.lines();
    let columns = lines.next().unwrap().split(',').count();
    let mut n = 0;
    for l in lines {
        assert_eq!(l.split(',').count(), columns, "a torn row: {l}");
        for v in l.split(',') {
            v.parse::<f64>()
                .unwrap_or_else(|_| panic!("not a number: {v} in {l}"));
        }
        n += 1;
    }
    assert!(n >= 2, "{n} rows");
    let again = run(&quick, &out, &[]);
    assert_eq!(again.status.code(), Some(2));
    let e = stderr(&again);
    assert!(e.contains("killed") && e.contains("--overwrite"), "{e}");

    // 3. reuse with --overwrite: the killed run's files are gone.
    let with_vtu = case(
        &dir,
        "cases/chang-springer/bend-a90-rh1-out.toml",
        "vtu.toml",
        &[("vtu = false", "vtu = true")],
    );
    let o = run(&with_vtu, &out, &["--overwrite"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        !out.join("history.csv").exists(),
        "the killed run's history is cleared"
    );
    assert!(out.join("final.vtu").exists());
    assert_eq!(status(&out), "complete");
    let o = run(&quick, &out, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("status complete"), "{}", stderr(&o));
    let o = run(&quick, &out, &["--overwrite"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        !out.join("final.vtu").exists(),
        "no stale final.vtu beside the new run"
    );
    assert!(!out.join(".delam.lock").exists(), "the lock is released");
    assert_eq!(status(&out), "complete");
    std::fs::remove_dir_all(&dir).unwrap();
}
