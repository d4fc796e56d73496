//! The impact delamination-buckling case at full resolution (the paper's §6.2, Figs. 7–8):
//! runs `cases/impact/grady-beam.toml` and `cases/impact/grady-beam-uncracked.toml` as shipped
//! and writes the figure data into `docs/figures/impact/` (then `python3
//! docs/figures/impact/plot.py` draws the PNGs). Ignored in the suite: it takes about two
//! minutes on two cores. Run it with
//!
//! ```text
//! cargo test --release --test explicit_grady_figures -- --ignored --nocapture
//! ```
//!
//! Reference for the assertion: the clamped Euler buckling strain of the delaminated layer,
//! ε_E = π² t² / (3 a²) (Timoshenko & Gere, *Theory of Elastic Stability*, 1961, §2.4: a
//! column with both ends clamped, P = 4π²EI/a², over EA with I/A = t²/12). The onset of local
//! buckling in the cracked run (the `buckling` event) must come within 15 % (the issue's
//! tolerance) of the time at which, in the uncracked run with the same total-Lagrangian
//! kinematics, the lowest layer's compressive strain over the crack reaches ε_E.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use delam::case::Case;
use delam::driver::explicit::run;
use delam::element::Kinematics;

const T_LAYER: f64 = 0.5;
const CRACK: (f64, f64) = (2.0, 20.0);

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn table(dir: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(dir.join("history.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn column(t: &(Vec<String>, Vec<Vec<f64>>), name: &str) -> Vec<f64> {
    let i =
        t.0.iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name}"));
    t.1.iter().map(|r| r[i]).collect()
}

/// CSV text: the header, then one row per entry of the columns; the first column is a time
/// in s written in μs.
fn csv_text(header: &str, columns: &[Vec<f64>]) -> String {
    let mut text = format!("{header}\n");
    for i in 0..columns[0].len() {
        let row: Vec<String> = columns
            .iter()
            .enumerate()
            .map(|(k, c)| {
                if k == 0 {
                    format!("{:.3}", c[i] * 1e6)
                } else {
                    format!("{:.6e}", c[i])
                }
            })
            .collect();
        text.push_str(&row.join(","));
        text.push('\n');
    }
    text
}

/// Piecewise-linear interpolation of (t, y) at the times `at` (clamped at the ends).
fn interpolate(t: &[f64], y: &[f64], at: &[f64]) -> Vec<f64> {
    at.iter()
        .map(|&x| {
            let k = t.partition_point(|&v| v < x).clamp(1, t.len() - 1);
            let s = ((x - t[k - 1]) / (t[k] - t[k - 1])).clamp(0.0, 1.0);
            y[k - 1] + s * (y[k] - y[k - 1])
        })
        .collect()
}

/// First time at which the lowest layer's compressive strain over the crack reaches ε_E.
fn euler_time(t: &(Vec<String>, Vec<Vec<f64>>)) -> Option<f64> {
    let a = CRACK.1 - CRACK.0;
    let eps = std::f64::consts::PI.powi(2) * T_LAYER * T_LAYER / (3.0 * a * a);
    let time = column(t, "time");
    let u0 = column(t, "layer0-crack-start_ux");
    let u1 = column(t, "layer0-crack-end_ux");
    (0..time.len())
        .find(|&i| -(u1[i] - u0[i]) / a >= eps)
        .map(|i| time[i])
}

#[test]
#[ignore = "full-resolution impact runs, about two minutes; writes docs/figures/impact"]
fn grady_beam_figures_and_buckling_onset() {
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let cracked_case = Case::load(&root().join("cases/impact/grady-beam.toml")).unwrap();
    let linear_case = Case::load(&root().join("cases/impact/grady-beam-uncracked.toml")).unwrap();
    let mut nonlinear_case = linear_case.clone();
    nonlinear_case.file.analysis.kinematics = Kinematics::TotalLagrangian;
    let (cracked_dir, linear_dir, nonlinear_dir) = (
        tmp.join("grady-cracked"),
        tmp.join("grady-uncracked-linear"),
        tmp.join("grady-uncracked-tl"),
    );
    let cracked = run(&cracked_case, &cracked_dir).unwrap();
    run(&linear_case, &linear_dir).unwrap();
    run(&nonlinear_case, &nonlinear_dir).unwrap();
    let c = table(&cracked_dir);
    let l = table(&linear_dir);
    let n = table(&nonlinear_dir);

    let figures = root().join("docs/figures/impact");
    std::fs::create_dir_all(&figures).unwrap();
    let cols: Vec<Vec<f64>> = [
        "time",
        "crack_lower_uy",
        "crack_upper_uy",
        "crack_lower_vy",
        "crack_upper_vy",
        "crack_opening",
    ]
    .iter()
    .map(|k| column(&c, k))
    .collect();
    let fig7 = csv_text(
        "time_us,lower_uy_mm,upper_uy_mm,lower_vy_mm_per_s,upper_vy_mm_per_s,opening_mm",
        &cols,
    );
    std::fs::write(figures.join("fig7_crack_middle.csv"), fig7).unwrap();
    let (tc, wc) = (column(&c, "time"), column(&c, "impact_uy"));
    // The runs have different steps: their rows are within half a step of the same times;
    // interpolate the uncracked runs onto the cracked run's times.
    let wl = interpolate(&column(&l, "time"), &column(&l, "impact_uy"), &tc);
    let wn = interpolate(&column(&n, "time"), &column(&n, "impact_uy"), &tc);
    let mut fig8 = String::from(
        "time_us,uncracked_linear_uy_mm,uncracked_total_lagrangian_uy_mm,delamination_uy_mm\n",
    );
    let mut peak_diff: f64 = 0.0;
    let mut peak: f64 = 0.0;
    for i in 0..tc.len() {
        fig8.push_str(&format!(
            "{:.3},{:.6e},{:.6e},{:.6e}\n",
            tc[i] * 1e6,
            wl[i],
            wn[i],
            wc[i]
        ));
        peak = peak.max(wl[i].abs());
        peak_diff = peak_diff.max((wl[i] - wc[i]).abs());
    }
    std::fs::write(figures.join("fig8_midpoint.csv"), fig8).unwrap();
    let e: Vec<Vec<f64>> = [
        "time",
        "external_work",
        "strain_energy",
        "interface_energy",
        "kinetic_energy",
        "fracture_energy",
        "friction_energy",
        "energy_error",
        "delaminated_length",
    ]
    .iter()
    .map(|k| column(&c, k))
    .collect();
    let energy = csv_text(
        "time_us,external_work,strain_energy,interface_energy,kinetic_energy,fracture_energy,friction_energy,energy_error,delaminated_length_mm",
        &e,
    );
    std::fs::write(figures.join("energy_cracked.csv"), energy).unwrap();
    let summaries: HashMap<&str, serde_json::Value> = [
        ("cracked", &cracked_dir),
        ("uncracked_linear", &linear_dir),
        ("uncracked_total_lagrangian", &nonlinear_dir),
    ]
    .into_iter()
    .map(|(k, d)| {
        let s = std::fs::read_to_string(d.join("summary.json")).unwrap();
        (k, serde_json::from_str(&s).unwrap())
    })
    .collect();
    std::fs::write(
        figures.join("summaries.json"),
        serde_json::to_string_pretty(&summaries).unwrap(),
    )
    .unwrap();

    let buckling = cracked
        .events
        .iter()
        .find(|e| e.kind == "buckling")
        .expect("the cracked run buckles")
        .time;
    let euler_nl = euler_time(&n).expect("the uncracked strain reaches the Euler strain");
    let euler_lin = euler_time(&l);
    println!(
        "buckling {:.2} us; Euler strain reached at {:.2} us (uncracked TL), {:?} us (linear); \
         events {:?}; energy error {:?}; midpoint: peak {peak:.4} mm, largest difference \
         linear-uncracked vs delamination {peak_diff:.4} mm",
        buckling * 1e6,
        euler_nl * 1e6,
        euler_lin.map(|t| t * 1e6),
        cracked.events,
        cracked.energy_balance_error
    );
    assert!(
        (buckling / euler_nl - 1.0).abs() < 0.15,
        "{buckling} vs {euler_nl}"
    );
    // The event times docs/explicit.md §6 and docs/verification.md §4 give (μs), asserted
    // (issue 14 item 6: they were only printed). These are delam's own figures, not a
    // reference: the check is that the documented figures are the ones the shipped case
    // produces. Tolerance 0.2 μs: the figures are printed to 0.1 μs, and the explicit step is
    // 0.0061 μs, so a change of the code that moves an event by two printed digits fails.
    let at = |kind: &str| {
        cracked
            .events
            .iter()
            .find(|e| e.kind == kind)
            .unwrap_or_else(|| panic!("a {kind} event"))
            .time
            * 1e6
    };
    for (kind, documented) in [
        ("initiation", 75.6),
        ("release", 125.4),
        ("buckling", 141.0),
    ] {
        let t = at(kind);
        assert!(
            (t - documented).abs() < 0.2,
            "{kind} at {t:.2} μs, documented {documented} μs"
        );
    }
    for (t, documented) in [(Some(euler_nl), 137.0), (euler_lin, 134.0)] {
        let t = t.expect("the Euler strain is reached") * 1e6;
        assert!(
            (t - documented).abs() < 0.2,
            "Euler strain at {t:.2} μs, documented {documented} μs"
        );
    }
}
