//! The impact delamination-buckling case at full resolution (the paper's §6.2, Figs. 7–8):
//! runs `cases/impact/grady-beam.toml` and `cases/impact/grady-beam-uncracked.toml` as shipped
//! and writes the figures into `docs/figures/impact/`: the data (CSV), the runs' summaries
//! (without their wall times, so that the files depend on the code only) and the three PNGs,
//! drawn by delam's own charts (`src/output/chart.rs`). Ignored in the suite: it takes about
//! two minutes on two cores. Run it with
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

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use delam::case::Case;
use delam::driver::explicit::run;
use delam::element::Kinematics;
use delam::output::chart::{COLOURS, Chart, Series, draw_chart};
use plotters::prelude::*;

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

/// A chart of curves over time (μs): `curves` are (legend, x, y); the events of the cracked
/// run are drawn as vertical grey lines labelled in the legend.
fn time_chart(
    title: &str,
    y_label: &str,
    curves: &[(&str, &[f64], Vec<f64>)],
    events: &[(String, f64)],
) -> Chart {
    let mut series: Vec<Series> = curves
        .iter()
        .enumerate()
        .map(|(k, (label, x, y))| Series {
            label: label.to_string(),
            points: x.iter().map(|t| t * 1e6).zip(y.iter().copied()).collect(),
            colour: COLOURS[k % COLOURS.len()],
            marks: vec![],
        })
        .collect();
    let (lo, hi) = curves
        .iter()
        .flat_map(|c| c.2.iter().copied())
        .filter(|v| v.is_finite())
        .fold((0.0f64, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    for (k, (kind, t)) in events.iter().enumerate() {
        series.push(Series {
            label: format!("{kind} {:.1} μs", t * 1e6),
            points: vec![(t * 1e6, lo), (t * 1e6, hi)],
            colour: [(150, 150, 150), (100, 100, 100), (40, 40, 40)][k % 3],
            marks: vec![],
        });
    }
    Chart {
        title: title.into(),
        x_label: "time (μs)".into(),
        y_label: y_label.into(),
        series,
    }
}

/// Draw `charts` side by side into one PNG of `width` × `height` (atomically).
fn write_panels(path: &Path, charts: &[Chart], width: u32, height: u32) {
    delam::output::atomic::write_with(path, |tmp| {
        let root = BitMapBackend::new(tmp, (width, height)).into_drawing_area();
        let panels = root.split_evenly((1, charts.len()));
        for (area, chart) in panels.iter().zip(charts) {
            let (x, y) = chart_range(chart);
            draw_chart(area, chart, x, y).map_err(delam::Error::Computation)?;
        }
        root.present()
            .map_err(|e| delam::Error::Computation(e.to_string()))
    })
    .unwrap();
}

/// The data range of a chart: x from its smallest to its largest value, y from the smallest
/// (or 0) to 5 % beyond the largest, 5 % below a negative smallest.
fn chart_range(chart: &Chart) -> ((f64, f64), (f64, f64)) {
    let pts = chart.series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64, 0.0f64);
    for &(x, y) in pts.filter(|(x, y)| x.is_finite() && y.is_finite()) {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    let pad = 0.05 * (y1 - y0).max(1e-30);
    (
        (x0, x1),
        (y0 - pad * f64::from(u8::from(y0 < 0.0)), y1 + pad),
    )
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
    // Sorted by run (a hash map would order the runs differently each time).
    let summaries: BTreeMap<&str, serde_json::Value> = [
        ("cracked", &cracked_dir),
        ("uncracked_linear", &linear_dir),
        ("uncracked_total_lagrangian", &nonlinear_dir),
    ]
    .into_iter()
    .map(|(k, d)| {
        let s = std::fs::read_to_string(d.join("summary.json")).unwrap();
        let mut v: serde_json::Value = serde_json::from_str(&s).unwrap();
        let o = v.as_object_mut().unwrap();
        o.remove("wall_time_s");
        // The case's path from the repository root, not from wherever it is checked out.
        let case = o["case"].as_str().unwrap().to_string();
        let root = format!("{}/", root().display());
        o.insert("case".into(), case.trim_start_matches(&root).into());
        (k, v)
    })
    .collect();
    std::fs::write(
        figures.join("summaries.json"),
        serde_json::to_string_pretty(&summaries).unwrap(),
    )
    .unwrap();

    // The pictures (the paper's Figs. 7 and 8, and the energies of the cracked run).
    let events: Vec<(String, f64)> = cracked
        .events
        .iter()
        .map(|e| (e.kind.clone(), e.time))
        .collect();
    let col = |k: &str| column(&c, k);
    let ms = |v: Vec<f64>| v.into_iter().map(|x| x / 1000.0).collect::<Vec<f64>>();
    write_panels(
        &figures.join("fig7_crack_middle.png"),
        &[
            time_chart(
                "(a) vertical displacements, crack middle",
                "vertical displacement (mm)",
                &[
                    (
                        "node below the crack (lowest layer)",
                        &tc,
                        col("crack_lower_uy"),
                    ),
                    ("node above the crack", &tc, col("crack_upper_uy")),
                ],
                &events,
            ),
            time_chart(
                "(b) vertical velocities, crack middle",
                "vertical velocity (m/s)",
                &[
                    ("below the crack", &tc, ms(col("crack_lower_vy"))),
                    ("above the crack", &tc, ms(col("crack_upper_vy"))),
                ],
                &events,
            ),
        ],
        1320,
        504,
    );
    write_panels(
        &figures.join("fig8_midpoint.png"),
        &[time_chart(
            "Midpoint displacement (top, x = L/2)",
            "midpoint vertical displacement (mm)",
            &[
                ("uncracked, linear", &tc, wl.clone()),
                ("uncracked, total Lagrangian", &tc, wn.clone()),
                ("delamination analysis", &tc, wc.clone()),
            ],
            &[],
        )],
        780,
        504,
    );
    let energies: Vec<(&str, &[f64], Vec<f64>)> = [
        ("external work", "external_work"),
        ("strain energy", "strain_energy"),
        ("kinetic energy", "kinetic_energy"),
        ("fracture energy", "fracture_energy"),
        ("friction energy", "friction_energy"),
        ("interface energy", "interface_energy"),
    ]
    .into_iter()
    .map(|(label, key)| (label, tc.as_slice(), col(key)))
    .collect();
    write_panels(
        &figures.join("energy_cracked.png"),
        &[
            time_chart("(a) energies, cracked run", "energy (N·mm)", &energies, &[]),
            time_chart(
                "(b) |E_in - E_out| / max E so far",
                "relative balance error",
                &[("energy balance error", &tc, col("energy_error"))],
                &[],
            ),
        ],
        1320,
        504,
    );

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
