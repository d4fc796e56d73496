//! `delam table chang-springer --compare`: the eight Table 2 cells under both drivers, each
//! cell a [`crate::study::compare::compare`] (the quasi-static run, the explicit runs at the
//! case's loading times, the zero-rate extrapolation), with the explicit column beside the
//! quasi-static one.

use std::path::Path;

use serde::Serialize;

use crate::case::Case;
use crate::study::chang_springer::{Reading, TABLE2, apply};
use crate::study::compare::{CompareOptions, compare};
use crate::{Error, Result};

/// A row of `compare_table.json`; loads F/(W·H) in MPa.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct CompareRow {
    /// Bend angle α (degrees).
    pub alpha_deg: u32,
    /// R/H.
    pub r_over_h: u32,
    /// `outward` or `inward`.
    pub loading: String,
    /// The paper's F/(WH) and mode.
    pub paper_load: f64,
    /// `D` or `I`.
    pub paper_mode: String,
    /// Quasi-static first failure F/(WH) and mode.
    pub quasi_static_load: Option<f64>,
    /// `delamination`, `in-plane` or `none`.
    pub quasi_static_mode: String,
    /// Explicit first failure F/(WH) (zero-rate extrapolation where the runs allow it).
    pub explicit_load: Option<f64>,
    /// Mode of the slowest explicit run.
    pub explicit_mode: String,
    /// (explicit − quasi-static)/quasi-static × 100.
    pub diff_percent: Option<f64>,
    /// The two drivers' first failures at the same place.
    pub same_place: bool,
    /// Largest K/U of the explicit runs during loading.
    pub max_kinetic_to_internal: Option<f64>,
    /// Wall times (s).
    pub wall_time_quasi_static_s: f64,
    /// All explicit runs of the cell (s).
    pub wall_time_explicit_s: f64,
}

/// Run every cell of `cases` with `reading` under both drivers into `out/<case>/`; writes
/// `out/compare_table.json` and `out/compare_table.md`. `on_line` hears each run's line.
pub fn run_compare_table(
    cases: &Path,
    out: &Path,
    reading: Reading,
    options: &CompareOptions,
    on_line: &mut dyn FnMut(&str),
) -> Result<Vec<CompareRow>> {
    std::fs::create_dir_all(out).map_err(|e| Error::File {
        file: out.display().to_string(),
        message: e.to_string(),
    })?;
    let mut rows = Vec::new();
    for (alpha, rh, loading, paper_load, paper_mode) in TABLE2 {
        let name = format!("bend-a{alpha}-rh{rh}-{loading}");
        let mut case = Case::load(&cases.join(format!("{name}.toml")))?;
        apply(&mut case, reading);
        on_line(&format!("cell {name}"));
        let c = compare(&case, &out.join(&name), options, on_line)?;
        let wh = c.width_mm * c.thickness_mm;
        let norm = |v: Option<f64>| v.map(|v| v / wh);
        rows.push(CompareRow {
            alpha_deg: alpha,
            r_over_h: rh,
            loading: if loading == "out" {
                "outward"
            } else {
                "inward"
            }
            .into(),
            paper_load,
            paper_mode: paper_mode.into(),
            quasi_static_load: norm(c.first_failure_load_quasi_static),
            quasi_static_mode: c.failure_mode_quasi_static.clone(),
            explicit_load: norm(c.first_failure_load_explicit),
            explicit_mode: c.failure_mode_explicit.clone(),
            diff_percent: c.first_failure_diff_percent,
            same_place: c.same_place,
            max_kinetic_to_internal: c.max_kinetic_to_internal,
            wall_time_quasi_static_s: c.wall_time_quasi_static_s,
            wall_time_explicit_s: c.wall_time_explicit_s,
        });
    }
    let json =
        serde_json::to_string_pretty(&rows).map_err(|e| Error::Computation(e.to_string()))?;
    crate::driver::summary::write_atomic(&out.join("compare_table.json"), json.as_bytes())?;
    crate::driver::summary::write_atomic(
        &out.join("compare_table.md"),
        markdown(&rows).as_bytes(),
    )?;
    Ok(rows)
}

/// The table as Markdown.
pub fn markdown(rows: &[CompareRow]) -> String {
    let f = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.2}"));
    let mut s = String::from(
        "| α (°) | R/H | loading | paper | quasi-static F/(WH) | mode | explicit F/(WH) | mode | diff % | same place | max K/U | wall QS (s) | wall explicit (s) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s += &format!(
            "| {} | {} | {} | {:.0} {} | {} | {} | {} | {} | {} | {} | {} | {:.1} | {:.1} |\n",
            r.alpha_deg,
            r.r_over_h,
            r.loading,
            r.paper_load,
            r.paper_mode,
            f(r.quasi_static_load),
            r.quasi_static_mode,
            f(r.explicit_load),
            r.explicit_mode,
            r.diff_percent.map_or("—".into(), |d| format!("{d:+.2}")),
            if r.same_place { "yes" } else { "no" },
            r.max_kinetic_to_internal
                .map_or("—".into(), |v| format!("{v:.1e}")),
            r.wall_time_quasi_static_s,
            r.wall_time_explicit_s
        );
    }
    s
}
