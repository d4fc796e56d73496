//! `delam` command line. No physics lives here: it parses arguments and calls the library.
//!
//! Exit codes: 0 success, 1 the computation failed, 2 bad input.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use delam::case::Case;
use delam::case::schema::Driver;
use delam::model::Model;
use delam::{Error, Result};

#[derive(Parser)]
#[command(
    name = "delam",
    version,
    about = "Delamination of laminated composites by the combined finite/discrete element method",
    after_help = "Units: N, mm, s, tonne (MPa, t/mm³, N·mm, N/mm).\n\
                  Exit codes: 0 success, 1 the computation failed (what was written stays \
                  readable), 2 bad input (the message names the file, the key and the value).\n\
                  Case files, every key with its unit, commands and outputs: docs/user-guide.md."
)]
struct Cli {
    /// No progress output.
    #[arg(long, global = true)]
    quiet: bool,
    /// Progress as one JSON object a line on stdout (each output step), then the summary.
    #[arg(long, global = true)]
    json: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a case, build its model and print a summary.
    Check {
        /// Case file (TOML).
        case: PathBuf,
        /// Accept a model beyond this machine's memory or an absurd explicit step count.
        #[arg(long)]
        allow_large: bool,
    },
    /// Run a case with the driver its [driver] table names (or the one `--driver` picks).
    Run {
        /// Case file (TOML).
        case: PathBuf,
        /// Output directory (created).
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Quasi-static: write the final free-DOF tangent as K.mtx (Matrix Market).
        #[arg(long)]
        dump_matrices: bool,
        /// Clear an output directory that holds an earlier run's results (else refused).
        #[arg(long)]
        overwrite: bool,
        /// Run a model beyond this machine's memory or with an absurd explicit step count.
        #[arg(long)]
        allow_large: bool,
        /// `explicit` runs a quasi-static case under the explicit driver, with the settings
        /// its [driver.explicit] table (or the defaults) derive (docs/user-guide.md, "One
        /// case, either driver"); `quasi-static` insists on the case's own driver.
        #[arg(long, value_parser = ["explicit", "quasi-static"])]
        driver: Option<String>,
    },
    /// Run a quasi-static case under both drivers and compare first failure, mode, place and
    /// peak load: the quasi-static run, then the explicit run at two or more loading times.
    /// Writes compare.json, curves.csv and compare.png; exit 1 beyond --tolerance.
    Compare {
        /// Case file (TOML) with a quasi-static [driver].
        case: PathBuf,
        /// Output directory (created).
        #[arg(long, default_value = "out/compare")]
        out: PathBuf,
        /// Loading times in fundamental periods, e.g. `4,8` (default: [driver.explicit]).
        #[arg(long, value_delimiter = ',')]
        periods: Option<Vec<f64>>,
        /// Exit 1 if the first-failure loads differ by more than this (percent).
        #[arg(long)]
        tolerance: Option<f64>,
        /// Clear an output directory that holds an earlier comparison (else refused).
        #[arg(long)]
        overwrite: bool,
    },
    /// Run a study table: `chang-springer` runs the eight Table 2 bends beside the paper.
    Table {
        /// The table: `chang-springer`.
        #[arg(value_parser = ["chang-springer"])]
        name: String,
        /// Output directory (created): table.json, table.md and one folder per case.
        #[arg(long, default_value = "out/chang-springer")]
        out: PathBuf,
        /// Directory of the bend cases.
        #[arg(long, default_value = "cases/chang-springer")]
        cases: PathBuf,
        /// Override the section model of every cell.
        #[arg(long, value_parser = ["plane-strain", "plane-stress"])]
        section: Option<String>,
        /// Override the end-force direction of every cell.
        #[arg(long, value_parser = ["perpendicular-to-leg", "parallel-to-clamped-leg"])]
        load_direction: Option<String>,
        /// Override the meaning of α in every cell.
        #[arg(long, value_parser = ["between-legs", "arc-span"])]
        alpha_is: Option<String>,
        /// Mesh refinement factor applied to every cell (1 = as shipped).
        #[arg(long, default_value_t = 1)]
        refine: usize,
        /// Run every cell under both drivers (`delam compare` per cell) and add the explicit
        /// column: compare_table.json and compare_table.md (tens of minutes).
        #[arg(long)]
        compare: bool,
        /// With --compare: loading times in fundamental periods (default: each case's).
        #[arg(long, value_delimiter = ',')]
        periods: Option<Vec<f64>>,
        /// Override the kinematics of every cell (shipped: total-lagrangian).
        #[arg(long, value_parser = ["linear", "total-lagrangian"])]
        kinematics: Option<String>,
        /// Clear an output directory that holds an earlier table's results (else refused).
        #[arg(long)]
        overwrite: bool,
    },
    /// Redraw the pictures of a results folder (and of the folders below it) from its CSV and
    /// JSON files: load-displacement, crack length, energies, histories, compare, Table 2.
    Plot {
        /// Results folder (of `run`, `compare` or `table`).
        dir: PathBuf,
    },
    /// Write the model as VTU for ParaView (bodies, interfaces, frames, sets).
    Mesh {
        /// Case file (TOML).
        case: PathBuf,
        /// Output directory (created).
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Also draw `mesh.png` (this many pixels wide).
        #[arg(long)]
        png: Option<u32>,
        /// Node sets to mark in the picture.
        #[arg(long = "mark", value_delimiter = ',')]
        mark: Vec<String>,
        /// Zoom the picture on x_min,y_min,x_max,y_max (mm).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        window: Option<Vec<f64>>,
    },
}

fn check(path: &Path, allow_large: bool) -> Result<()> {
    let mut case = Case::load(path)?;
    case.limits.allow_large = allow_large;
    delam::model::preflight::check_case(&case)?;
    delam::driver::reference_load::derive(&mut case)?;
    let mut model = Model::build(&case)?;
    let size = delam::model::preflight::Size::of_mesh(
        &model.mesh,
        delam::model::preflight::is_explicit(&case),
    );
    let (dt, limit) = model.stable_time_step();
    let cohesive = model
        .mesh
        .interfaces
        .iter()
        .filter(|c| c.kind == delam::mesh::InterfaceKind::Cohesive)
        .count();
    let cracked = model
        .mesh
        .interfaces
        .iter()
        .filter(|c| c.pre_released)
        .count();
    println!("case           {}", path.display());
    if !case.file.title.is_empty() {
        println!("title          {}", case.file.title);
    }
    for d in &case.defaults {
        println!("default        {d}");
    }
    println!("nodes          {}", model.mesh.nodes.len());
    println!("solid elements {} (Q9)", model.solids.len());
    println!("bodies         {}", model.mesh.bodies.len());
    println!(
        "interfaces     {} ({} cohesive, {} tied, {} pre-cracked)",
        model.interfaces.len(),
        cohesive,
        model.interfaces.len() - cohesive,
        cracked
    );
    println!(
        "DOFs           {} ({} prescribed)",
        model.dof_count(),
        model.loads.prescribed.len()
    );
    println!(
        "memory         about {} for a run (estimate; this machine has {})",
        delam::model::preflight::bytes(size.memory_bytes()),
        delam::model::preflight::machine_memory()
            .map_or("an unknown amount".into(), delam::model::preflight::bytes)
    );
    println!("total mass     {:.6e} t", model.total_mass());
    println!(
        "stable step    {:.4e} s ({:.4} us), limited by {limit}",
        dt,
        dt * 1e6
    );
    match delam::model::modal::linear_dynamics(&mut model, 1) {
        Ok(d) => {
            println!(
                "fundamental    T1 = {:.4e} s ({:.4} us), omega1 = {:.4e} rad/s (subspace iteration, {} iterations)",
                d.fundamental_period(),
                d.fundamental_period() * 1e6,
                d.omega[0],
                d.iterations
            );
            if let Some(w) = d.static_displacement {
                println!(
                    "linear static  load-point displacement {w:.6e} mm under the reference load"
                );
            }
        }
        Err(e) => println!("fundamental    not computed: {e}"),
    }
    let plan = delam::driver::validate::check_run(&case, model)?;
    match &case.file.driver {
        Some(Driver::Explicit(e)) => {
            let (steps, step) = plan.explicit.unwrap_or_default();
            println!(
                "explicit steps {steps} of {step:.4e} s to t = {:.4e} s",
                e.end_time
            );
        }
        Some(Driver::QuasiStatic(q)) => println!("driver         quasi-static, {} steps", q.steps),
        None => println!("driver         none"),
    }
    Ok(())
}

fn run(
    path: &Path,
    out: &Path,
    dump_matrices: bool,
    overwrite: bool,
    allow_large: bool,
    driver: Option<&str>,
) -> Result<()> {
    let mut case = Case::load(path)?;
    case.limits.allow_large = allow_large;
    delam::model::preflight::check_case(&case)?;
    delam::driver::reference_load::derive(&mut case)?;
    let _folder = delam::output::ResultsFolder::claim(out, overwrite)?;
    if delam::output::progress::mode() != delam::output::progress::Mode::Json {
        for d in &case.defaults {
            println!("default             {d}");
        }
    }
    let result = run_claimed(&case, out, dump_matrices, driver);
    plot_after(out);
    result
}

fn run_claimed(case: &Case, out: &Path, dump_matrices: bool, driver: Option<&str>) -> Result<()> {
    match (&case.file.driver, driver) {
        (Some(Driver::QuasiStatic(_)), Some("explicit")) => {
            let (s, derived) = delam::driver::cross_driver::run_explicit(case, out, None, None)?;
            for n in derived.notes() {
                println!("{n}");
            }
            print_explicit(&s, out);
            Ok(())
        }
        (Some(Driver::Explicit(_)), Some("quasi-static")) => Err(Error::invalid(
            "--driver",
            "quasi-static",
            "explicit for an explicit case (a quasi-static run needs a quasi-static [driver] \
             with its steps)",
        )),
        (Some(Driver::QuasiStatic(_)), _) => {
            let s = delam::driver::quasi_static::run_with(
                case,
                out,
                delam::driver::quasi_static::RunOptions { dump_matrices },
            )?;
            if delam::output::progress::json_summary(&s) {
                return Ok(());
            }
            println!("failure mode        {}", s.failure_mode);
            let show = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.4}"));
            println!(
                "first failure load  {} N   F/(W H) = {} MPa",
                show(s.first_failure_load),
                show(s.first_failure_load_normalised)
            );
            println!("delamination load   {} N", show(s.delamination_load));
            println!("in-plane load       {} N", show(s.in_plane_failure_load));
            if let Some(g) = s.growth_onset_load {
                println!(
                    "growth onset        {g:.4} N (the initial crack's tip; not a failure of intact material)"
                );
            }
            println!("peak load           {} N", show(s.peak_load));
            for c in s
                .cracks
                .iter()
                .filter(|c| c.initial > 0.0 || c.dissipated > 0.0)
            {
                println!(
                    "crack (boundary {})  tip {:.3} mm, energy-equivalent {:.3} mm (a0 = {:.3} mm)",
                    c.boundary, c.tip, c.equivalent, c.initial
                );
            }
            if let Some(end) = &s.end {
                println!("end                 {end}");
            }
            println!("wall time           {:.2} s", s.wall_time_s);
            println!("wrote               {}", out.join("summary.json").display());
            Ok(())
        }
        (Some(Driver::Explicit(_)), _) => {
            let s = delam::driver::explicit::run(case, out)?;
            print_explicit(&s, out);
            Ok(())
        }
        (None, _) => Err(Error::invalid("driver", "missing", "a [driver] table")),
    }
}

fn print_explicit(s: &delam::driver::Summary, out: &Path) {
    if delam::output::progress::json_summary(s) {
        return;
    }
    let show = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.4e}"));
    for e in &s.events {
        println!(
            "event {:<12} t = {:.3} us, load {:.4} N",
            e.kind,
            e.time * 1e6,
            e.load
        );
    }
    if s.failure_mode != "none" {
        println!(
            "first failure        {} at {} N",
            s.failure_mode,
            show(s.first_failure_load)
        );
    }
    println!("energy balance error {}", show(s.energy_balance_error));
    println!("max K/U (loading)    {}", show(s.kinetic_to_internal_max));
    println!("wall time            {:.2} s", s.wall_time_s);
    println!(
        "wrote                {}",
        out.join("summary.json").display()
    );
}

fn compare(
    path: &Path,
    out: &Path,
    periods: Option<&[f64]>,
    tolerance: Option<f64>,
    overwrite: bool,
) -> Result<()> {
    use delam::study::compare::{CompareOptions, compare, table};
    if let Some(t) = tolerance
        && !(t >= 0.0 && t.is_finite())
    {
        return Err(Error::invalid("--tolerance", t, "a percentage >= 0"));
    }
    let mut case = Case::load(path)?;
    delam::model::preflight::check_case(&case)?;
    delam::driver::reference_load::derive(&mut case)?;
    let _folder = delam::output::ResultsFolder::claim(out, overwrite)?;
    let options = CompareOptions {
        periods: periods.map(<[f64]>::to_vec),
    };
    let c = compare(&case, out, &options, &mut |line| println!("{line}"))?;
    print!("{}", table(&c));
    println!("wrote {}", out.join("compare.json").display());
    plot_after(out);
    if let (Some(t), Some(d)) = (tolerance, c.first_failure_diff_percent)
        && d.abs() > t
    {
        return Err(Error::Computation(format!(
            "the first-failure loads differ by {d:+.3} %, more than --tolerance {t} %"
        )));
    }
    if tolerance.is_some() && c.first_failure_diff_percent.is_none() {
        return Err(Error::Computation(
            "no first failure in one of the drivers: nothing to hold to --tolerance".into(),
        ));
    }
    Ok(())
}

fn plot(dir: &Path) -> Result<()> {
    if !dir.is_dir() {
        return Err(Error::invalid(
            "DIR",
            dir.display(),
            "a results folder of `delam run`, `compare` or `table`",
        ));
    }
    let files = delam::output::plots::plot_folder(dir)?;
    if files.is_empty() {
        return Err(Error::invalid(
            "DIR",
            dir.display(),
            "a results folder holding load_displacement.csv, history.csv, curves.csv or \
             table.json",
        ));
    }
    for f in files {
        println!("wrote {}", f.display());
    }
    Ok(())
}

/// Draw the pictures of a finished (or failed) run's folder; a picture that cannot be drawn
/// is reported and does not change the run's exit code.
fn plot_after(out: &Path) {
    match delam::output::plots::plot_folder(out) {
        Ok(files) if delam::output::progress::mode() != delam::output::progress::Mode::Json => {
            let names: Vec<String> = files
                .iter()
                .map(|f| f.strip_prefix(out).unwrap_or(f).display().to_string())
                .collect();
            if !names.is_empty() {
                println!("plots               {}", names.join(", "));
            }
        }
        Ok(_) => {}
        Err(e) => eprintln!("warning: the pictures were not drawn: {e}"),
    }
}

fn mesh(
    path: &Path,
    out: &Path,
    png: Option<u32>,
    mark: &[String],
    window: Option<[f64; 4]>,
) -> Result<()> {
    let case = Case::load(path)?;
    let model = Model::build(&case)?;
    let marks: Vec<&str> = mark.iter().map(String::as_str).collect();
    if let Some(w) = png {
        delam::output::png::check_request(&model.mesh, w, &marks, window)?;
    }
    delam::output::folder::create_dir(out)?;
    let file = out.join("mesh.vtu");
    delam::output::vtu::write_mesh_vtu(&file, &model.mesh, &Default::default())?;
    println!("wrote {}", file.display());
    if let Some(w) = png {
        let file = out.join("mesh.png");
        delam::output::png::write_mesh_png(&file, &model.mesh, w, &marks, window)?;
        println!("wrote {}", file.display());
    }
    Ok(())
}

/// The options of `table` that override every cell's case, as given on the command line.
struct TableOverrides<'a> {
    section: Option<&'a str>,
    direction: Option<&'a str>,
    alpha: Option<&'a str>,
    kinematics: Option<&'a str>,
    refine: usize,
}

fn table(
    out: &Path,
    cases: &Path,
    overrides: TableOverrides,
    compare: Option<Option<&[f64]>>,
    overwrite: bool,
) -> Result<()> {
    let TableOverrides {
        section,
        direction,
        alpha,
        kinematics,
        refine,
    } = overrides;
    let _folder = delam::output::ResultsFolder::claim(out, overwrite)?;
    use delam::case::schema::{AlphaReading, BendLoadDirection};
    use delam::element::Kinematics;
    use delam::material::SectionModel;
    use delam::study::chang_springer::{Reading, markdown, run_table};
    let reading = Reading {
        section: section.map(|s| {
            if s == "plane-stress" {
                SectionModel::PlaneStress
            } else {
                SectionModel::PlaneStrain
            }
        }),
        load_direction: direction.map(|d| {
            if d == "perpendicular-to-leg" {
                BendLoadDirection::PerpendicularToLeg
            } else {
                BendLoadDirection::ParallelToClampedLeg
            }
        }),
        alpha_is: alpha.map(|a| {
            if a == "arc-span" {
                AlphaReading::ArcSpan
            } else {
                AlphaReading::BetweenLegs
            }
        }),
        kinematics: kinematics.map(|k| {
            if k == "linear" {
                Kinematics::Linear
            } else {
                Kinematics::TotalLagrangian
            }
        }),
        refine,
    };
    if let Some(periods) = compare {
        use delam::study::compare::CompareOptions;
        use delam::study::table_compare::{markdown, run_compare_table};
        let options = CompareOptions {
            periods: periods.map(<[f64]>::to_vec),
        };
        let rows = run_compare_table(cases, out, reading, &options, &mut |l| println!("{l}"))?;
        print!("{}", markdown(&rows));
        println!(
            "wrote {} and compare_table.md",
            out.join("compare_table.json").display()
        );
        plot_after(out);
        return Ok(());
    }
    let rows = run_table(cases, out, reading)?;
    print!("{}", markdown(&rows));
    println!("wrote {} and table.md", out.join("table.json").display());
    plot_after(out);
    Ok(())
}

fn main() -> ExitCode {
    delam::output::sigpipe::restore_default_sigpipe();
    let cli = Cli::parse();
    delam::output::progress::install(delam::output::progress::Mode::from_flags(
        cli.quiet, cli.json,
    ));
    let result = match &cli.command {
        Command::Check { case, allow_large } => check(case, *allow_large),
        Command::Run {
            case,
            out,
            dump_matrices,
            overwrite,
            allow_large,
            driver,
        } => run(
            case,
            out,
            *dump_matrices,
            *overwrite,
            *allow_large,
            driver.as_deref(),
        ),
        Command::Compare {
            case,
            out,
            periods,
            tolerance,
            overwrite,
        } => compare(case, out, periods.as_deref(), *tolerance, *overwrite),
        Command::Plot { dir } => plot(dir),
        Command::Mesh {
            case,
            out,
            png,
            mark,
            window,
        } => match window.as_deref() {
            None => mesh(case, out, *png, mark, None),
            Some(&[a, b, c, d]) => mesh(case, out, *png, mark, Some([a, b, c, d])),
            Some(w) => Err(Error::invalid(
                "--window",
                format!("{w:?}"),
                "four numbers x_min,y_min,x_max,y_max (mm)",
            )),
        },
        Command::Table {
            name: _,
            out,
            cases,
            section,
            load_direction,
            alpha_is,
            refine,
            compare,
            periods,
            kinematics,
            overwrite,
        } => table(
            out,
            cases,
            TableOverrides {
                section: section.as_deref(),
                direction: load_direction.as_deref(),
                alpha: alpha_is.as_deref(),
                kinematics: kinematics.as_deref(),
                refine: *refine,
            },
            compare.then_some(periods.as_deref()),
            *overwrite,
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
