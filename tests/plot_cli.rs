//! Plots with every run (issue 13 item 2), through the `delam` binary:
//!
//! 1. `delam run` of a quasi-static bend ends with `load_displacement.png` in its folder and
//!    names it on the `plots` line; `--json` keeps stdout JSON only;
//! 2. `delam plot DIR` redraws it (a fresh file, the same size);
//! 3. `delam plot` of a missing folder or of a folder without results is refused (exit 2,
//!    naming DIR and the value).
//!
//! Behaviours, not figures (the pictures' contents are tested in src/output/chart.rs and
//! src/output/plots.rs).
use std::path::PathBuf;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_delam");

fn fresh(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("delam-plot-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The shipped α = 90° bend on a coarse mesh (a second, not the shipped figure).
fn coarse_bend(dir: &std::path::Path) -> PathBuf {
    let text = std::fs::read_to_string("cases/chang-springer/bend-a90-rh1-out.toml")
        .unwrap()
        .replace("elements_arc = 24", "elements_arc = 8")
        .replace("elements_leg = 16", "elements_leg = 4")
        .replace("steps = 40", "steps = 10");
    std::fs::create_dir_all(dir).unwrap();
    let case = dir.join("bend.toml");
    std::fs::write(&case, text).unwrap();
    case
}

fn png_size(f: &std::path::Path) -> (u32, u32) {
    let b = std::fs::read(f).unwrap();
    assert_eq!(&b[1..4], b"PNG", "{}", f.display());
    (
        u32::from_be_bytes(b[16..20].try_into().unwrap()),
        u32::from_be_bytes(b[20..24].try_into().unwrap()),
    )
}

#[test]
fn a_run_draws_its_plots_and_plot_redraws_them() {
    let dir = fresh("run");
    let case = coarse_bend(&dir);
    let out = dir.join("out");
    let o = Command::new(BIN)
        .args(["--quiet", "run"])
        .arg(&case)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{stdout}");
    assert!(
        stdout.contains("plots               load_displacement.png"),
        "{stdout}"
    );
    let png = out.join("load_displacement.png");
    assert_eq!(png_size(&png), (900, 600));
    std::fs::remove_file(&png).unwrap();
    let o = Command::new(BIN).arg("plot").arg(&out).output().unwrap();
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).contains("load_displacement.png"));
    assert_eq!(png_size(&png), (900, 600));

    // --json: every stdout line is JSON, the pictures are still drawn.
    let out2 = dir.join("out-json");
    let o = Command::new(BIN)
        .args(["--json", "run"])
        .arg(&case)
        .arg("--out")
        .arg(&out2)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    for line in String::from_utf8_lossy(&o.stdout).lines() {
        assert!(
            serde_json::from_str::<serde_json::Value>(line).is_ok(),
            "{line}"
        );
    }
    assert!(out2.join("load_displacement.png").is_file());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn plot_of_no_results_is_refused() {
    let dir = fresh("empty");
    let o = Command::new(BIN).arg("plot").arg(&dir).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("DIR") && err.contains(&*dir.to_string_lossy()),
        "{err}"
    );
    std::fs::create_dir_all(&dir).unwrap();
    let o = Command::new(BIN).arg("plot").arg(&dir).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("load_displacement.csv"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
