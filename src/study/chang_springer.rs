//! `delam table chang-springer`: the eight bend-strength cells of Table 2 of the source paper
//! (after Chang & Springer 1986), run with the quasi-static driver and set beside the paper.
//!
//! Each cell is a shipped case `bend-a{90|120}-rh{1|2|4}-{in|out}.toml`. A [`Reading`]
//! overrides the details the paper leaves open (section model, load direction, meaning of α,
//! kinematics),
//! the same for every cell, for the sensitivity study of docs/verification.md.

use std::path::Path;

use serde::Serialize;

use crate::case::Case;
use crate::case::schema::{AlphaReading, BendLoadDirection, Geometry};
use crate::driver::quasi_static;
use crate::element::Kinematics;
use crate::material::SectionModel;
use crate::{Error, Result};

/// One cell of the paper's Table 2: (α in degrees, R/H, loading, paper F/(WH) in MPa, mode).
pub const TABLE2: [(u32, u32, &str, f64, &str); 8] = [
    (90, 1, "out", 17.0, "D"),
    (90, 2, "out", 23.0, "D"),
    (90, 4, "out", 37.0, "D"),
    (120, 1, "out", 15.0, "D"),
    (120, 2, "out", 24.0, "D"),
    (120, 4, "out", 37.0, "D"),
    (90, 1, "in", 40.0, "I"),
    (120, 1, "in", 38.0, "I"),
];

/// The default directory of the cells (relative to the working directory).
pub const DEFAULT_CASES: &str = "cases/chang-springer";

/// The shipped cells, built into the program so that `delam table` runs from any directory:
/// used when the default directory does not exist where the command runs.
const SHIPPED: [(&str, &str); 8] = [
    (
        "bend-a90-rh1-out",
        include_str!("../../cases/chang-springer/bend-a90-rh1-out.toml"),
    ),
    (
        "bend-a90-rh2-out",
        include_str!("../../cases/chang-springer/bend-a90-rh2-out.toml"),
    ),
    (
        "bend-a90-rh4-out",
        include_str!("../../cases/chang-springer/bend-a90-rh4-out.toml"),
    ),
    (
        "bend-a120-rh1-out",
        include_str!("../../cases/chang-springer/bend-a120-rh1-out.toml"),
    ),
    (
        "bend-a120-rh2-out",
        include_str!("../../cases/chang-springer/bend-a120-rh2-out.toml"),
    ),
    (
        "bend-a120-rh4-out",
        include_str!("../../cases/chang-springer/bend-a120-rh4-out.toml"),
    ),
    (
        "bend-a90-rh1-in",
        include_str!("../../cases/chang-springer/bend-a90-rh1-in.toml"),
    ),
    (
        "bend-a120-rh1-in",
        include_str!("../../cases/chang-springer/bend-a120-rh1-in.toml"),
    ),
];

/// The case of a cell: `cases/NAME.toml`, or the built-in copy when `cases` is the default
/// directory and it is not there.
fn load_cell(cases: &Path, name: &str) -> Result<Case> {
    let path = cases.join(format!("{name}.toml"));
    if !path.exists()
        && cases == Path::new(DEFAULT_CASES)
        && let Some((_, text)) = SHIPPED.iter().find(|(n, _)| *n == name)
    {
        return Case::parse(text, &path);
    }
    Case::load(&path)
}

/// Overrides of the bend's open details, applied to every cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    /// Section model (plane strain or plane stress).
    pub section: Option<SectionModel>,
    /// Direction of the end force.
    pub load_direction: Option<BendLoadDirection>,
    /// Meaning of α.
    pub alpha_is: Option<AlphaReading>,
    /// Kinematics of the solids and interfaces (the shipped cases are total-Lagrangian).
    pub kinematics: Option<Kinematics>,
    /// Mesh refinement factor (1 = the shipped density): multiplies the elements along the arc
    /// and the legs, and through each ply.
    pub refine: usize,
}

impl Default for Reading {
    fn default() -> Self {
        Self {
            section: None,
            load_direction: None,
            alpha_is: None,
            kinematics: None,
            refine: 1,
        }
    }
}

/// A row of `table.json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Row {
    /// Bend angle α (degrees).
    pub alpha_deg: u32,
    /// R/H.
    pub r_over_h: u32,
    /// `outward` or `inward`.
    pub loading: String,
    /// Layup of the case.
    pub layup: String,
    /// The paper's F/(WH) (MPa).
    pub paper_load: f64,
    /// The paper's mode: `D` delamination, `I` in-plane.
    pub paper_mode: String,
    /// Our F/(WH) at first failure (MPa), null if no failure.
    pub load: Option<f64>,
    /// Our mode: `D` or `I` (or `none`).
    pub mode: String,
    /// (load − paper_load)/paper_load × 100.
    pub diff_percent: Option<f64>,
    /// Our delamination load F/(WH) (MPa), if reached.
    pub delamination_load: Option<f64>,
    /// Our in-plane failure load F/(WH) (MPa), if reached.
    pub in_plane_load: Option<f64>,
}

/// Run all cells from the case directory `cases` with a reading; writes each run's output under
/// `out/<case name>/`, then `out/table.json` and `out/table.md`.
pub fn run_table(cases: &Path, out: &Path, reading: Reading) -> Result<Vec<Row>> {
    crate::output::folder::create_dir(out)?;
    let mut rows = Vec::new();
    for (k, (alpha, rh, loading, paper_load, paper_mode)) in TABLE2.into_iter().enumerate() {
        let name = format!("bend-a{alpha}-rh{rh}-{loading}");
        let cell = format!("cell {}/{} {name}", k + 1, TABLE2.len());
        crate::output::progress::set_label(&cell);
        let mut case = load_cell(cases, &name)?;
        apply(&mut case, reading);
        let s = quasi_static::run(&case, &out.join(&name))?;
        let norm = |v: Option<f64>| v.map(|v| v / (s.width * s.thickness));
        let load = s.first_failure_load_normalised;
        crate::output::progress::message(&format!(
            "{cell}: F/(W H) = {} MPa ({}), paper {paper_load} MPa ({paper_mode}), {:.1} s",
            load.map_or("-".into(), |l| format!("{l:.2}")),
            s.failure_mode,
            s.wall_time_s
        ));
        let mode = match s.failure_mode.as_str() {
            "delamination" => "D",
            "in-plane" => "I",
            _ => "none",
        };
        rows.push(Row {
            alpha_deg: alpha,
            r_over_h: rh,
            loading: if loading == "out" {
                "outward".into()
            } else {
                "inward".into()
            },
            layup: case
                .file
                .laminate
                .as_ref()
                .map(|l| l.layup.clone())
                .unwrap_or_default(),
            paper_load,
            paper_mode: paper_mode.into(),
            load,
            mode: mode.into(),
            diff_percent: load.map(|l| 100.0 * (l - paper_load) / paper_load),
            delamination_load: norm(s.delamination_load),
            in_plane_load: norm(s.in_plane_failure_load),
        });
    }
    let json =
        serde_json::to_string_pretty(&rows).map_err(|e| Error::Computation(e.to_string()))?;
    crate::driver::summary::write_atomic(&out.join("table.json"), json.as_bytes())?;
    crate::driver::summary::write_atomic(&out.join("table.md"), markdown(&rows).as_bytes())?;
    Ok(rows)
}

/// Apply a reading to a cell's case.
pub(crate) fn apply(case: &mut Case, reading: Reading) {
    if let Some(s) = reading.section {
        case.file.analysis.section = s;
    }
    if let Some(k) = reading.kinematics {
        case.file.analysis.kinematics = k;
    }
    let k = reading.refine.max(1);
    if let Some(l) = case.file.laminate.as_mut() {
        l.elements_per_body *= k;
    }
    if let Geometry::Bend {
        load_direction,
        alpha_is,
        elements_arc,
        elements_leg,
        ..
    } = &mut case.file.geometry
    {
        *elements_arc *= k;
        *elements_leg *= k;
        if let Some(d) = reading.load_direction {
            *load_direction = d;
        }
        if let Some(a) = reading.alpha_is {
            *alpha_is = a;
        }
    }
}

/// The table as Markdown.
pub fn markdown(rows: &[Row]) -> String {
    let f = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.1}"));
    let mut s = String::from(
        "| α (°) | R/H | loading | layup | paper F/(WH) | paper mode | ours F/(WH) | mode | diff % | delamination | in-plane |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s += &format!(
            "| {} | {} | {} | {} | {:.0} | {} | {} | {} | {} | {} | {} |\n",
            r.alpha_deg,
            r.r_over_h,
            r.loading,
            r.layup,
            r.paper_load,
            r.paper_mode,
            f(r.load),
            r.mode,
            r.diff_percent.map_or("—".into(), |d| format!("{d:+.0}")),
            f(r.delamination_load),
            f(r.in_plane_load)
        );
    }
    s
}

#[cfg(test)]
mod built_in_tests {
    use super::*;

    /// `delam table` outside the repository runs the built-in cells: each cell of the table
    /// has one, and it parses as the case on disk does.
    #[test]
    fn every_cell_has_a_built_in_case_that_parses() {
        for (alpha, rh, loading, ..) in TABLE2 {
            let name = format!("bend-a{alpha}-rh{rh}-{loading}");
            let (_, text) = SHIPPED
                .iter()
                .find(|(n, _)| *n == name)
                .unwrap_or_else(|| panic!("no built-in {name}"));
            let built_in = Case::parse(text, Path::new("built-in.toml")).unwrap();
            let on_disk =
                Case::load(&Path::new(DEFAULT_CASES).join(format!("{name}.toml"))).unwrap();
            assert_eq!(
                format!("{:?}", built_in.file),
                format!("{:?}", on_disk.file),
                "{name}"
            );
        }
    }
}
