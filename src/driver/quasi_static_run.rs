//! The case-level entry points of the quasi-static driver: build the model, run
//! [`QuasiStatic::solve`], and write `load_displacement.csv` (one line per converged step,
//! flushed as it goes), `summary.json` and `final.vtu`.

use std::path::Path;
use std::time::Instant;

use super::QuasiStatic;
use crate::case::Case;
use crate::case::schema::{Driver, LoadKind, StepControl};
use crate::contact::InterfaceCouples;
use crate::driver::first_failure::{FailureEvent, FailureMode};
use crate::driver::summary::{COMPLETE, Event, FAILED, RUNNING, Summary};
use crate::kernel::Tangent;
use crate::model::Model;
use crate::output::CsvWriter;
use crate::output::progress::{self, Report};
use crate::{Error, Result};

impl QuasiStatic<'_> {
    /// Write the free-DOF consistent tangent at displacements `u` in Matrix Market format
    /// (sprs), for users who inspect it offline. Rows and columns are the free equations in
    /// DOF order (2·node + component, prescribed DOFs removed).
    pub fn dump_tangent(&mut self, u: &[f64], lambda: f64, path: &Path) -> Result<()> {
        self.residual(u, lambda, Tangent::Consistent)?;
        self.model.history.discard();
        let k = self.assembly.tangent();
        let n = k.nrows();
        let m = sprs::CsMat::try_new_csc(
            (n, n),
            k.symbolic().col_ptr().to_vec(),
            k.symbolic().row_idx().to_vec(),
            k.val().to_vec(),
        )
        .map_err(|e| Error::Computation(format!("tangent as sprs matrix: {e:?}")))?;
        crate::output::atomic::write_with(path, |tmp| {
            sprs::io::write_matrix_market(tmp, &m).map_err(|e| Error::File {
                file: path.display().to_string(),
                message: crate::error::io_reason(&e),
            })
        })
    }

    /// Write the contact constraint matrix G at displacements `u` in Matrix Market format: one
    /// row per contact couple's normal G_n (rows 0 … m−1), then one per couple's tangent G_t
    /// (rows m … 2m−1), columns the free equations as in `K.mtx`. The couples are the released
    /// node pairs of the committed state; with `contact = "penalty"` or none released, G has
    /// no rows. The gaps g and slips ξ₀ are not in the file (G only).
    pub fn dump_constraints(&mut self, u: &[f64], path: &Path) -> Result<()> {
        let couples = if self.contact_qp {
            InterfaceCouples::from_committed(self.model)
        } else {
            InterfaceCouples::default()
        };
        let rows = couples.rows(self.model, u, u)?;
        let m = rows.len();
        let mut tri = sprs::TriMat::new((2 * m, self.assembly.free_count));
        for (i, row) in rows.iter().enumerate() {
            for (offset, coefficients) in [(0, &row.normal), (m, &row.tangent)] {
                for &(d, c) in coefficients {
                    if let Some(e) = self.equation[d] {
                        tri.add_triplet(offset + i, e, c);
                    }
                }
            }
        }
        let g: sprs::CsMat<f64> = tri.to_csr();
        crate::output::atomic::write_with(path, |tmp| {
            sprs::io::write_matrix_market(tmp, &g).map_err(|e| Error::File {
                file: path.display().to_string(),
                message: crate::error::io_reason(&e),
            })
        })
    }
}

/// Laminate thickness H of a model: the largest distance between nodes of the `bottom` and
/// `top` sets at the clamped end if the generator made them, else the mesh's y extent.
fn laminate_thickness(model: &Model) -> f64 {
    crate::model::end_zones::laminate_thickness(&model.mesh)
}

/// Options of a quasi-static run beyond the case file.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RunOptions {
    /// Write the final free-DOF tangent as `K.mtx` (Matrix Market) beside the results.
    pub dump_matrices: bool,
}

/// Run a quasi-static case: writes `load_displacement.csv` (one line per converged step,
/// flushed as it goes) and `summary.json` into `out_dir`, and `r_curve.csv` with
/// `r_curve.png` (G_R against Δa) when a crack front advanced.
pub fn run(case: &Case, out_dir: &Path) -> Result<Summary> {
    run_with(case, out_dir, RunOptions::default())
}

/// [`run`] with options.
pub fn run_with(case: &Case, out_dir: &Path, options: RunOptions) -> Result<Summary> {
    match run_keeping_partial(case, out_dir, options)? {
        (summary, None) => Ok(summary),
        (_, Some(e)) => Err(e),
    }
}

/// [`run_with`], but a run that fails after its first converged step (Newton, the QP, an
/// inverted element) returns its summary, written with status `failed` and holding what the
/// run found before the failure (first failures, events, peak), together with the error.
/// `Err` only when the run fails before that (the case, the model, the files).
pub fn run_keeping_partial(
    case: &Case,
    out_dir: &Path,
    options: RunOptions,
) -> Result<(Summary, Option<Error>)> {
    let start = Instant::now();
    let Some(Driver::QuasiStatic(settings)) = case.file.driver.clone() else {
        return Err(Error::invalid(
            "driver.kind",
            "not quasi-static",
            "a [driver] with kind = \"quasi-static\"",
        ));
    };
    let attempt_budget = crate::driver::path::end::attempt_budget(&settings);
    crate::output::folder::create_dir(out_dir)?;
    let mut model = Model::build(case)?;
    let thickness = laminate_thickness(&model);
    let width = model.width;
    let mut summary = Summary {
        case: case.path.display().to_string(),
        driver: "quasi-static".into(),
        failure_mode: "none".into(),
        thickness,
        width,
        ..Default::default()
    };
    for (name, m) in &case.file.materials {
        summary
            .notes
            .push(format!("material {name}: Yc = {} MPa", m.strengths.yc));
    }
    if case
        .file
        .loads
        .first()
        .is_some_and(|l| l.kind != LoadKind::Force)
    {
        summary
            .notes
            .push("load: reaction on the first load's set".into());
    }
    summary.write_with_status(out_dir, RUNNING)?;
    let csv_path = out_dir.join("load_displacement.csv");
    let crack_columns: String = crate::driver::crack::cracks(&model, false)
        .iter()
        .map(|c| format!(",crack_tip_mm_b{0},crack_equivalent_mm_b{0}", c.boundary))
        .collect();
    let mut csv = CsvWriter::create(
        &csv_path,
        &format!(
            "step,load_factor,load_N,displacement_mm,delamination_index,in_plane_index,iterations,damaged_points,released_points,dissipated_Nmm,control,contact_rows,contact_active,contact_force_N{crack_columns}"
        ),
    )?;
    let contact_rows = settings.contact == crate::case::schema::QuasiStaticContact::Qp;
    let mut step = 0usize;
    let mut last_report = Report {
        driver: "quasi-static",
        ..Report::default()
    };
    let result = {
        let mut solver = QuasiStatic::new(&mut model, settings)?;
        solver.dump_failed_qp_into(out_dir);
        let mut last_lambda = 0.0;
        let mut series = case
            .file
            .output
            .vtu
            .then(|| crate::output::VtuSeries::new(out_dir));
        let result = solver.solve_with_state(|r, model, u| {
            if let Some(series) = series.as_mut() {
                let fields = crate::output::state_fields::state_fields(model, u, contact_rows)?;
                series.write(step, r.load_factor, &model.mesh, &fields)?;
            }
            last_lambda = r.load_factor;
            let cracks: String = r
                .cracks
                .iter()
                .map(|c| format!(",{:.6e},{:.6e}", c.tip, c.equivalent))
                .collect();
            csv.line(&format!(
                "{step},{:.9e},{:.9e},{:.9e},{:.6e},{:.6e},{},{},{},{:.9e},{},{},{},{:.9e}{cracks}",
                r.load_factor,
                r.load,
                r.displacement,
                r.indices.delamination,
                r.indices.in_plane,
                r.residuals.len(),
                r.damaged_points,
                r.released_points,
                r.dissipated,
                match r.control {
                    StepControl::Auto | StepControl::Displacement => "displacement",
                    StepControl::Force => "force",
                    StepControl::Dissipation => "dissipation",
                },
                r.contact_rows,
                r.contact_active,
                r.contact_force
            ))?;
            step += 1;
            last_report = Report {
                driver: "quasi-static",
                step,
                load_factor: Some(r.load_factor),
                load: Some(r.load),
                fraction: r.load_factor,
                damaged_points: r.damaged_points,
                released_points: r.released_points,
                ..Report::default()
            };
            progress::output_step(&last_report);
            Ok(())
        });
        if let (true, Ok(sol)) = (options.dump_matrices, &result) {
            solver.dump_tangent(&sol.displacement, last_lambda, &out_dir.join("K.mtx"))?;
            solver.dump_constraints(&sol.displacement, &out_dir.join("G.mtx"))?;
        }
        let partial = solver.take_partial();
        (result, partial, solver.last_converged().to_vec())
    };
    let (result, partial, last_u) = result;
    progress::finish(&last_report);
    csv.finish()?;
    if case.file.output.vtu {
        let fields = crate::output::state_fields::state_fields(&model, &last_u, contact_rows)?;
        crate::output::write_mesh_vtu(&out_dir.join("final.vtu"), &model.mesh, &fields)?;
    }
    summary.wall_time_s = start.elapsed().as_secs_f64();
    let sol = match result {
        Ok(sol) => sol,
        Err(e) => {
            // What the run found before the failure (first failures, events, peak) stays in
            // the summary: a run past first failure that stops later still reports it.
            let had_steps = partial.as_ref().is_some_and(|sol| !sol.steps.is_empty());
            if let Some(sol) = partial {
                fill_summary(&mut summary, &sol, &model, attempt_budget, out_dir)?;
                summary.end = None;
            }
            summary.notes.push(format!("run failed: {e}"));
            summary.write_with_status(out_dir, FAILED)?;
            return if had_steps {
                Ok((summary, Some(e)))
            } else {
                Err(e)
            };
        }
    };
    fill_summary(&mut summary, &sol, &model, attempt_budget, out_dir)?;
    summary.write_with_status(out_dir, COMPLETE)?;
    Ok((summary, None))
}

/// The summary's findings from a solution (complete, or the converged part of a failed run):
/// failure loads, modes, sites and notes, the end, cracks, peak and events; writes
/// `r_curve.csv`.
fn fill_summary(
    summary: &mut Summary,
    sol: &super::Solution,
    model: &Model,
    attempt_budget: usize,
    out_dir: &Path,
) -> Result<()> {
    let (width, thickness) = (summary.width, summary.thickness);
    for e in [sol.failure.delamination, sol.failure.in_plane]
        .into_iter()
        .flatten()
    {
        let what = match e.mode {
            FailureMode::Delamination if sol.growth_onset => {
                "growth onset at the initial crack's tip"
            }
            FailureMode::Delamination => "first delamination",
            FailureMode::InPlane => "first in-plane failure",
        };
        summary
            .notes
            .push(format!("{what}: {}", e.site(model).description));
    }
    // Growth of an initial crack from its tip is not a failure of intact material; of the
    // rest, the first failure is the one that occurred first (not the one at the lower load:
    // past a collapse a broken ply fails at a lower load than the failure that broke it).
    let intact_delamination = sol.failure.delamination.filter(|_| !sol.growth_onset);
    let first = FailureEvent::earlier(intact_delamination, sol.failure.in_plane);
    summary.first_failure_site = first.or(sol.failure.delamination).map(|e| e.site(model));
    if let Some(last) = sol.steps.last() {
        for (name, index, reached) in [
            (
                "delamination",
                last.indices.delamination,
                sol.delamination_load.is_some(),
            ),
            (
                "in-plane",
                last.indices.in_plane,
                sol.in_plane_failure_load.is_some(),
            ),
        ] {
            // Below 1e-3 the index is round-off or far from failure: no extrapolation.
            if !reached && index >= 1e-3 {
                summary.notes.push(format!("{name} not reached: index {index:.4} at the last load {:.4} N (a linear extrapolation would give {:.4} N)", last.load, last.load / index));
            }
        }
    }
    if sol.attempts_exhausted {
        let lambda = sol.steps.last().map_or(0.0, |s| s.load_factor);
        summary.notes.push(format!(
            "the run ended after all its {} attempts (converged steps and cutbacks; 20 × steps, 200 × steps with an end key) at load factor {lambda:.6}, before the full load or a stop condition: raise driver.steps to go further",
            attempt_budget
        ));
    }
    write_r_curves(&sol.steps, width, &out_dir.join("r_curve.csv"))?;
    summary.end = Some(
        sol.end
            .unwrap_or(crate::driver::path::end::Outcome::AttemptsExhausted)
            .name()
            .into(),
    );
    summary.cracks = sol
        .steps
        .last()
        .map(|r| r.cracks.clone())
        .unwrap_or_default();
    summary.delamination_load = sol.delamination_load;
    summary.in_plane_failure_load = sol.in_plane_failure_load;
    summary.peak_load = sol
        .steps
        .iter()
        .map(|s| s.load)
        .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))));
    if sol.growth_onset {
        summary.growth_onset_load = sol.delamination_load;
    }
    if sol.growth_onset && sol.in_plane_failure_load.is_none() {
        summary.failure_mode = "delamination".into();
    }
    if let Some(e) = first {
        summary.failure_mode = e.mode.name().into();
        summary.first_failure_load = Some(e.load);
        summary.first_failure_load_normalised = Some(e.load / (width * thickness));
    }
    // Quasi-static event "time" is the load factor; the events are listed in the order they
    // occurred (step number, and the interpolation fraction within the step for a failure).
    let delamination = if sol.growth_onset {
        "growth-onset"
    } else {
        "initiation"
    };
    let mut events: Vec<(f64, Event)> = [
        (delamination, sol.failure.delamination),
        ("in-plane", sol.failure.in_plane),
    ]
    .into_iter()
    .filter_map(|(kind, e)| {
        e.map(|e| {
            let event = Event {
                kind: kind.into(),
                time: e.at,
                load: e.load,
            };
            (e.occurrence, event)
        })
    })
    .collect();
    let step_event = |kind: &str, (i, s): (usize, &super::StepRecord)| {
        let event = Event {
            kind: kind.into(),
            time: s.load_factor,
            load: s.load,
        };
        (i as f64, event)
    };
    if let Some(r) = sol
        .steps
        .iter()
        .enumerate()
        .find(|(_, s)| s.released_points > sol.steps[0].released_points)
    {
        events.push(step_event("release", r));
    }
    // The peak of the curve up to the run's end (the run stops there, so no later reload).
    if let Some(p) = sol
        .steps
        .iter()
        .enumerate()
        .filter(|(_, s)| s.load > 0.0)
        .max_by(|a, b| a.1.load.total_cmp(&b.1.load))
    {
        events.push(step_event("peak", p));
    }
    events.sort_by(|a, b| a.0.total_cmp(&b.0));
    summary.events = events.into_iter().map(|(_, e)| e).collect();
    Ok(())
}

/// `r_curve.csv`: the R-curve ([`crate::driver::crack::r_curve`]) of every ply boundary whose
/// crack front advanced, `boundary, step, delta_a_mm, delta_a_equivalent_mm, dissipated_Nmm,
/// g_r_N_per_mm`; not written when no front moved.
fn write_r_curves(steps: &[super::StepRecord], width: f64, path: &Path) -> Result<()> {
    let cracks: Vec<_> = steps.iter().map(|s| s.cracks.clone()).collect();
    let boundaries: Vec<usize> = cracks
        .first()
        .map(|c| c.iter().map(|c| c.boundary).collect())
        .unwrap_or_default();
    let mut text = String::from(
        "boundary,step,delta_a_mm,delta_a_equivalent_mm,dissipated_Nmm,g_r_N_per_mm\n",
    );
    let mut any = false;
    let mut curves = Vec::new();
    for (i, b) in boundaries.into_iter().enumerate() {
        let rows = crate::driver::crack::r_curve(&cracks, b, width);
        for r in &rows {
            any = true;
            text.push_str(&format!(
                "{b},{},{:.6e},{:.6e},{:.6e},{:.6e}\n",
                r[0] as usize, r[1], r[2], r[3], r[4]
            ));
        }
        // The PNG leaves out the first row, which carries the process zone built before the
        // front moved (above G_c, it would flatten the rest of the curve).
        curves.push(crate::output::chart::Series {
            label: format!("ply boundary {b}"),
            points: rows.iter().skip(1).map(|r| (r[1], r[4])).collect(),
            colour: R_CURVE_COLOURS[i % R_CURVE_COLOURS.len()],
            marks: Vec::new(),
        });
    }
    if !any {
        return Ok(());
    }
    crate::output::write_atomic(path, text.as_bytes())?;
    let chart = crate::output::chart::Chart {
        title: "R-curve".into(),
        x_label: "crack growth of the released front (mm)".into(),
        y_label: "G_R (N/mm)".into(),
        series: curves,
    };
    crate::output::chart::write_chart_png(&path.with_extension("png"), &chart, 900, 600).map(|_| ())
}

/// Colours of the R-curves of successive ply boundaries in `r_curve.png`.
const R_CURVE_COLOURS: [(u8, u8, u8); 4] = [
    (31, 119, 180),
    (214, 39, 40),
    (44, 160, 44),
    (148, 103, 189),
];
