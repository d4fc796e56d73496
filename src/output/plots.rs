//! The pictures of a results folder, drawn from what the folder holds (so `delam plot DIR`
//! redraws them at any time, and every run draws them when it ends):
//!
//! | file | from | what |
//! |---|---|---|
//! | `load_displacement.png` | `load_displacement.csv` or `history.csv` | load (N) against the load-point displacement (mm); first failure, growth onset and peak marked with their loads |
//! | `crack_length.png` | `load_displacement.csv` | load against the crack length (released front and energy-equivalent length of every ply boundary whose front moved) |
//! | `energies.png` | `history.csv` | the energy terms of the balance (N·mm) against time (μs) |
//! | `histories.png` | `history.csv` | the displacements of the history sets (mm) against time (μs) |
//! | `compare.png` | `curves.csv`, `compare.json` | `delam compare`'s overlay: every run's curve, first failures marked |
//! | `table2.png` | `table.json` | `delam table chang-springer`: F/(W·H) of every cell, ours beside the paper's |
//!
//! Folders below a folder (the runs of `compare`, the cells of `table`), down to three levels,
//! are drawn too.

use std::path::{Path, PathBuf};

use serde_json::Value;

use super::chart::{Bars, COLOURS, Chart, Mark, Series, write_bars_png, write_chart_png};
use crate::{Error, Result};

/// Picture size (pixels).
const SIZE: (u32, u32) = (900, 600);

/// The name a case is shown by: its file name without the extension.
pub fn case_name(case_path: &str) -> String {
    Path::new(case_path).file_stem().map_or_else(
        || case_path.to_string(),
        |s| s.to_string_lossy().into_owned(),
    )
}

/// A CSV table read back: header names and rows (a non-numeric field reads as NaN).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows of values.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Read the CSV at `path`.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::File {
            file: path.display().to_string(),
            message: format!("cannot read: {}", crate::error::io_reason(&e)),
        })?;
        let mut lines = text.lines();
        let header = lines
            .next()
            .unwrap_or("")
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let rows = lines
            .filter(|l| !l.trim().is_empty())
            .map(|l| {
                l.split(',')
                    .map(|v| v.trim().parse().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect();
        Ok(Self { header, rows })
    }

    /// The column named `name`, if present.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.header.iter().position(|h| h == name)?;
        Some(
            self.rows
                .iter()
                .map(|r| r.get(k).copied().unwrap_or(f64::NAN))
                .collect(),
        )
    }
}

fn read_json(path: &Path) -> Result<Value> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::File {
        file: path.display().to_string(),
        message: format!("cannot read: {}", crate::error::io_reason(&e)),
    })?;
    serde_json::from_str(&text).map_err(|e| Error::File {
        file: path.display().to_string(),
        message: format!("not a delam JSON file: {e}"),
    })
}

/// The point of `curve` (x = displacement, y = load) where the load first reaches `p`,
/// interpolated linearly in the segment that crosses it; beyond the curve's largest load
/// (e.g. by the CSV's rounding of a peak that is the failure), the point of that largest load
/// scaled to `p` (the linear extrapolation the failure indices make) — not the curve's last
/// point, which after a failure lies on the falling branch.
pub fn point_at_load(curve: &[(f64, f64)], p: f64) -> Option<(f64, f64)> {
    for w in curve.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        if (y0 - p) * (y1 - p) <= 0.0 && y1 != y0 {
            let t = (p - y0) / (y1 - y0);
            return Some((x0 + t * (x1 - x0), p));
        }
    }
    let &(x, y) = curve
        .iter()
        .filter(|(x, y)| *y != 0.0 && x.is_finite() && y.is_finite())
        .max_by(|a, b| (a.1 * p.signum()).total_cmp(&(b.1 * p.signum())))?;
    Some((x * p / y, p))
}

/// The marks of a load–displacement curve from a summary: first failure (or growth onset)
/// and the peak.
fn curve_marks(curve: &[(f64, f64)], summary: &Value) -> Vec<Mark> {
    let get = |k: &str| summary.get(k).and_then(Value::as_f64);
    let mut marks = Vec::new();
    for (key, what) in [
        ("first_failure_load", "first failure"),
        ("growth_onset_load", "growth onset"),
    ] {
        if let Some(p) = get(key)
            && let Some(point) = point_at_load(curve, p)
        {
            let mode = summary
                .get("failure_mode")
                .and_then(Value::as_str)
                .filter(|_| key == "first_failure_load")
                .map_or(String::new(), |m| format!(" ({m})"));
            marks.push(Mark {
                point,
                label: format!("{what}{mode} {p:.4} N"),
            });
        }
    }
    if let Some(&peak) = curve
        .iter()
        .filter(|p| p.1.is_finite())
        .max_by(|a, b| a.1.total_cmp(&b.1))
        && peak.1 > 0.0
    {
        marks.push(Mark {
            point: peak,
            label: format!("peak {:.4} N", peak.1),
        });
    }
    marks
}

fn pairs(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    x.iter().copied().zip(y.iter().copied()).collect()
}

fn nonzero(v: &[f64]) -> bool {
    v.iter().any(|x| x.is_finite() && *x != 0.0)
}

/// Draw every picture of the results folder `dir` (and of the folders below it, down to
/// [`DEPTH`] levels); returns the files written.
pub fn plot_folder(dir: &Path) -> Result<Vec<PathBuf>> {
    plot_tree(dir, 0)
}

/// How deep below the folder given pictures are looked for (a table's `compare` cells sit at
/// depth 2).
const DEPTH: usize = 3;

fn plot_tree(dir: &Path, depth: usize) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let summary_path = dir.join("summary.json");
    let summary = if summary_path.is_file() {
        Some(read_json(&summary_path)?)
    } else {
        None
    };
    let empty = Value::Null;
    let s = summary.as_ref().unwrap_or(&empty);
    let name = s
        .get("case")
        .and_then(Value::as_str)
        .map(case_name)
        .unwrap_or_default();
    if dir.join("load_displacement.csv").is_file() {
        let t = Table::read(&dir.join("load_displacement.csv"))?;
        written.extend(quasi_static(dir, &name, &t, s)?);
    }
    if dir.join("history.csv").is_file() {
        let t = Table::read(&dir.join("history.csv"))?;
        written.extend(explicit(dir, &name, &t, s)?);
    }
    if dir.join("compare.json").is_file() && dir.join("curves.csv").is_file() {
        written.push(compare(dir)?);
    }
    if dir.join("table.json").is_file() {
        written.push(table2(dir)?);
    }
    let mut subs: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| Error::File {
            file: dir.display().to_string(),
            message: format!("cannot read the folder: {}", crate::error::io_reason(&e)),
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.is_dir()
                && !p
                    .file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with('.'))
        })
        .collect();
    subs.sort();
    for sub in subs.into_iter().filter(|_| depth < DEPTH) {
        written.extend(plot_tree(&sub, depth + 1)?);
    }
    Ok(written)
}

/// Draw `dir/file` titled "`name`: `what`" with axis titles `x` and `y` (units included).
fn draw(
    dir: &Path,
    file: &str,
    (name, what): (&str, &str),
    (x, y): (&str, &str),
    series: Vec<Series>,
) -> Result<PathBuf> {
    let path = dir.join(file);
    let chart = Chart {
        title: format!("{name}: {what}"),
        x_label: x.into(),
        y_label: y.into(),
        series,
    };
    write_chart_png(&path, &chart, SIZE.0, SIZE.1)?;
    Ok(path)
}

/// `load_displacement.png` of `curve` (displacement, load) with the summary's marks.
fn load_displacement(
    dir: &Path,
    name: &str,
    driver: &str,
    curve: Vec<(f64, f64)>,
    s: &Value,
) -> Result<PathBuf> {
    draw(
        dir,
        "load_displacement.png",
        (name, &format!("load against displacement ({driver})")),
        ("load-point displacement (mm)", "load (N)"),
        vec![Series {
            label: String::new(),
            marks: curve_marks(&curve, s),
            points: curve,
            colour: COLOURS[1],
        }],
    )
}

fn quasi_static(dir: &Path, name: &str, t: &Table, s: &Value) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let (Some(w), Some(p)) = (t.column("displacement_mm"), t.column("load_N")) else {
        return Ok(written);
    };
    written.push(load_displacement(
        dir,
        name,
        "quasi-static",
        pairs(&w, &p),
        s,
    )?);
    let mut series = Vec::new();
    for (b, h) in t.header.iter().enumerate() {
        let Some(boundary) = h.strip_prefix("crack_tip_mm_b") else {
            continue;
        };
        let tip: Vec<f64> = t.rows.iter().map(|r| r[b]).collect();
        let moved = tip
            .iter()
            .any(|&x| x.is_finite() && (x - tip[0]).abs() > 1e-9);
        if !moved {
            continue;
        }
        let colour = COLOURS[series.len() / 2 % COLOURS.len()];
        series.push(Series {
            label: format!("boundary {boundary}: released front"),
            points: pairs(&tip, &p),
            colour,
            marks: vec![],
        });
        if let Some(eq) = t.column(&format!("crack_equivalent_mm_b{boundary}")) {
            let faded = (colour.0 / 2 + 127, colour.1 / 2 + 127, colour.2 / 2 + 127);
            series.push(Series {
                label: format!("boundary {boundary}: energy-equivalent"),
                points: pairs(&eq, &p),
                colour: faded,
                marks: vec![],
            });
        }
    }
    if !series.is_empty() {
        written.push(draw(
            dir,
            "crack_length.png",
            (name, "load against crack length"),
            ("crack length, position along x (mm)", "load (N)"),
            series,
        )?);
    }
    Ok(written)
}

/// The energy columns of `history.csv` and their legend entries.
const ENERGIES: [(&str, &str); 11] = [
    ("external_work", "external work"),
    ("strain_energy", "strain energy"),
    ("kinetic_energy", "kinetic energy"),
    ("interface_energy", "interface elastic energy"),
    ("fracture_energy", "fracture"),
    ("friction_energy", "friction"),
    ("viscous_energy", "viscous"),
    ("damping_energy", "damping"),
    ("contact_energy", "contact elastic energy"),
    ("contact_friction_energy", "contact friction"),
    ("energy_error", "balance error"),
];

/// The non-zero columns `(column, legend entry)` of `t` against the times `us`, coloured in
/// turn.
fn over_time(
    t: &Table,
    us: &[f64],
    columns: impl Iterator<Item = (String, String)>,
) -> Vec<Series> {
    columns
        .filter_map(|(col, label)| {
            let v = t.column(&col)?;
            nonzero(&v).then_some((v, label))
        })
        .enumerate()
        .map(|(k, (v, label))| Series {
            label,
            points: pairs(us, &v),
            colour: COLOURS[k % COLOURS.len()],
            marks: vec![],
        })
        .collect()
}

fn explicit(dir: &Path, name: &str, t: &Table, s: &Value) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let Some(time) = t.column("time") else {
        return Ok(written);
    };
    let us: Vec<f64> = time.iter().map(|t| t * 1e6).collect();
    let series = over_time(
        t,
        &us,
        ENERGIES.iter().map(|(c, l)| (c.to_string(), l.to_string())),
    );
    if !series.is_empty() {
        written.push(draw(
            dir,
            "energies.png",
            (name, "energies (explicit)"),
            ("time (μs)", "energy (N·mm)"),
            series,
        )?);
    }
    let sets = t
        .header
        .iter()
        .filter(|h| h.ends_with("_ux") || h.ends_with("_uy") || h.as_str() == "crack_opening")
        .map(|h| (h.clone(), h.clone()));
    let series = over_time(t, &us, sets);
    if !series.is_empty() {
        written.push(draw(
            dir,
            "histories.png",
            (name, "displacement histories (explicit)"),
            ("time (μs)", "displacement (mm)"),
            series,
        )?);
    }
    if let (Some(w), Some(p)) = (t.column("displacement_mm"), t.column("load_N"))
        && nonzero(&w)
        && nonzero(&p)
    {
        written.push(load_displacement(dir, name, "explicit", pairs(&w, &p), s)?);
    }
    Ok(written)
}

/// Redraw `compare.png` from `curves.csv` (`run, displacement_mm, load_N`) and the first
/// failures of `compare.json`.
fn compare(dir: &Path) -> Result<PathBuf> {
    let c = read_json(&dir.join("compare.json"))?;
    let text = std::fs::read_to_string(dir.join("curves.csv")).map_err(|e| Error::File {
        file: dir.join("curves.csv").display().to_string(),
        message: format!("cannot read: {}", crate::error::io_reason(&e)),
    })?;
    let mut runs: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let [run, w, p] = f[..] else { continue };
        let (Ok(w), Ok(p)) = (w.parse::<f64>(), p.parse::<f64>()) else {
            continue;
        };
        match runs.last_mut() {
            Some((r, pts)) if r == run => pts.push((w, p)),
            _ => runs.push((run.to_string(), vec![(w, p)])),
        }
    }
    let explicit = c.get("explicit_runs").and_then(Value::as_array);
    // `plot_colours`: "quasi-static: #000000", ... in the order of the curves.
    let colours: Vec<(u8, u8, u8)> = c
        .get("plot_colours")
        .and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .filter_map(|v| {
                    let hex = v.as_str()?.rsplit('#').next()?;
                    let n = u32::from_str_radix(hex, 16).ok()?;
                    Some(((n >> 16) as u8, (n >> 8) as u8, n as u8))
                })
                .collect()
        })
        .unwrap_or_default();
    let curves: Vec<super::curves_png::Curve> = runs
        .into_iter()
        .enumerate()
        .map(|(k, (run, points))| {
            let load = if k == 0 {
                c.get("first_failure_load_quasi_static")
            } else {
                explicit
                    .and_then(|e| e.get(k - 1))
                    .and_then(|r| r.get("first_failure_load"))
            }
            .and_then(Value::as_f64);
            super::curves_png::Curve {
                label: run.replace("explicit-n", "explicit n="),
                marks: load
                    .and_then(|p| point_at_load(&points, p))
                    .into_iter()
                    .collect(),
                points,
                colour: colours
                    .get(k)
                    .copied()
                    .unwrap_or(COLOURS[k % COLOURS.len()]),
            }
        })
        .collect();
    let name = c
        .get("case")
        .and_then(Value::as_str)
        .map(case_name)
        .unwrap_or_default();
    let file = dir.join("compare.png");
    super::curves_png::write_curves_png(
        &file,
        &format!("{name}: quasi-static and explicit"),
        &curves,
        SIZE.0,
        SIZE.1,
    )?;
    Ok(file)
}

/// Draw `table2.png` from `table.json` (ours beside the paper, F/(W·H) in MPa).
fn table2(dir: &Path) -> Result<PathBuf> {
    let rows = read_json(&dir.join("table.json"))?;
    let rows = rows.as_array().cloned().unwrap_or_default();
    let f = |r: &Value, k: &str| r.get(k).and_then(Value::as_f64);
    let txt = |r: &Value, k: &str| r.get(k).and_then(Value::as_str).unwrap_or("").to_string();
    let bars = Bars {
        title: "Chang-Springer Table 2: first-failure F/(W H), delam beside the paper".into(),
        y_label: "F/(W H) (MPa)".into(),
        categories: rows
            .iter()
            .map(|r| {
                format!(
                    "α {}, R/H {}\n{} {}/{}",
                    f(r, "alpha_deg").unwrap_or(f64::NAN),
                    f(r, "r_over_h").unwrap_or(f64::NAN),
                    txt(r, "loading"),
                    txt(r, "mode"),
                    txt(r, "paper_mode"),
                )
            })
            .collect(),
        groups: vec![
            ("delam".into(), COLOURS[1]),
            (
                "paper (modes under each cell: delam/paper, D delamination, I in-plane)".into(),
                COLOURS[7],
            ),
        ],
        values: rows
            .iter()
            .map(|r| vec![f(r, "load"), f(r, "paper_load")])
            .collect(),
    };
    let file = dir.join("table2.png");
    write_bars_png(&file, &bars, 1000, 560)?;
    Ok(file)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The point at a load: interpolated inside the curve, scaled beyond it.
    #[test]
    fn point_at_load_interpolates_and_extrapolates() {
        let c = [(0.0, 0.0), (1.0, 10.0), (2.0, 14.0)];
        assert_eq!(point_at_load(&c, 5.0), Some((0.5, 5.0)));
        assert_eq!(point_at_load(&c, 12.0), Some((1.5, 12.0)));
        let (x, y) = point_at_load(&c, 21.0).unwrap();
        assert!((x - 3.0).abs() < 1e-12 && y == 21.0);
        assert_eq!(point_at_load(&[(0.0, 0.0)], 1.0), None);
        // A failure load a rounding above the peak, after which the load fell: scaled from
        // the peak (2, 14), not from the last point (2.1, 9) of the falling branch.
        let c = [(0.0, 0.0), (1.0, 10.0), (2.0, 14.0), (2.1, 9.0)];
        let (x, _) = point_at_load(&c, 14.000001).unwrap();
        assert!((x - 2.0).abs() < 1e-6, "{x}");
    }

    /// A synthetic results tree: a quasi-static run whose crack front moves, an explicit
    /// run, a table and, below the top folder, a comparison: every picture of the module
    /// documentation is written, and the bend whose front did not move gets no crack chart.
    #[test]
    fn every_picture_of_a_results_tree() {
        let dir = std::env::temp_dir().join(format!("delam-plot-tree-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let (qs, ex, cmp) = (dir.join("qs"), dir.join("ex"), dir.join("sub").join("cmp"));
        for d in [&qs, &ex, &cmp] {
            std::fs::create_dir_all(d).unwrap();
        }
        std::fs::write(
            qs.join("summary.json"),
            r#"{"case": "cases/specimens/dcb.toml", "driver": "quasi-static",
                "first_failure_load": null, "growth_onset_load": 60.0, "failure_mode": "none"}"#,
        )
        .unwrap();
        let mut csv = String::from(
            "step,load_N,displacement_mm,control,crack_tip_mm_b0,crack_equivalent_mm_b0,\
             crack_tip_mm_b1,crack_equivalent_mm_b1\n",
        );
        for k in 0..20 {
            let w = 0.5 * f64::from(k);
            let (p, a) = if k < 10 {
                (8.0 * w, 50.0)
            } else {
                (40.0 - 2.0 * (w - 5.0), 50.0 + 2.0 * (w - 5.0))
            };
            csv.push_str(&format!("{k},{p},{w},displacement,0,0,{a},{}\n", a + 0.5));
        }
        std::fs::write(qs.join("load_displacement.csv"), csv).unwrap();
        std::fs::write(
            ex.join("summary.json"),
            r#"{"case": "grady.toml", "driver": "explicit", "first_failure_load": null}"#,
        )
        .unwrap();
        let mut h = String::from(
            "time,impact_uy,external_work,kinetic_energy,strain_energy,load_N,displacement_mm\n",
        );
        for k in 0..50 {
            let t = 1e-6 * f64::from(k);
            let e = 1e12 * t * t;
            h.push_str(&format!(
                "{t},{},{e},{},{},0,0\n",
                -1e3 * t,
                0.5 * e,
                0.5 * e
            ));
        }
        std::fs::write(ex.join("history.csv"), h).unwrap();
        std::fs::write(
            dir.join("table.json"),
            r#"[{"alpha_deg": 90, "r_over_h": 1, "loading": "outward", "paper_load": 17.0,
                 "paper_mode": "D", "load": 12.55, "mode": "D"}]"#,
        )
        .unwrap();
        std::fs::write(
            cmp.join("compare.json"),
            r#"{"case": "bend.toml", "first_failure_load_quasi_static": 10.0,
                "explicit_runs": [{"first_failure_load": 10.1}],
                "plot_colours": ["quasi-static: #000000", "explicit n=4: #e67800"]}"#,
        )
        .unwrap();
        std::fs::write(
            cmp.join("curves.csv"),
            "run,displacement_mm,load_N\nquasi-static,0,0\nquasi-static,1,12\n\
             explicit-n4,0,0\nexplicit-n4,1,11.9\n",
        )
        .unwrap();
        let mut names: Vec<String> = plot_folder(&dir)
            .unwrap()
            .iter()
            .map(|f| f.strip_prefix(&dir).unwrap().display().to_string())
            .collect();
        names.sort();
        assert_eq!(
            names,
            [
                "ex/energies.png",
                "ex/histories.png",
                "qs/crack_length.png",
                "qs/load_displacement.png",
                "sub/cmp/compare.png",
                "table2.png"
            ]
        );
        for n in &names {
            let bytes = std::fs::read(dir.join(n)).unwrap();
            assert_eq!(&bytes[1..4], b"PNG", "{n}");
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    /// A CSV with a text column reads back with NaN there.
    #[test]
    fn table_reads_back() {
        let dir = std::env::temp_dir().join(format!("delam-plots-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("t.csv");
        std::fs::write(&f, "a,control,b\n1,force,2\n3,force,4\n").unwrap();
        let t = Table::read(&f).unwrap();
        assert_eq!(t.column("b"), Some(vec![2.0, 4.0]));
        assert!(t.column("control").unwrap()[0].is_nan());
        assert_eq!(t.column("nosuch"), None);
        std::fs::remove_dir_all(&dir).ok();
    }
}
