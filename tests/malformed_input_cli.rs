//! Malformed input through the `delam` binary (issue 13 item 5): every case below is refused
//! with exit code 2 (bad input, never 1 or a panic), a message on stderr that names the field
//! (each listed fragment must appear), and no words of Rust or of the kernel ("expected
//! usize", "as i128", "os error", "panicked", "Box(["). `check` must reject everything `run`
//! would: the cases are run through `check`, and the ones marked `Both` through `run` too.
//!
//! Bases: the shipped bend (quasi-static), the Grady beam (explicit), the Gmsh quarter bend
//! (with its `.msh` copied beside the case so that the mesh can be edited too).
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_delam");
const BEND: &str = "cases/chang-springer/bend-a90-rh1-out.toml";
const GRADY: &str = "cases/impact/grady-beam.toml";
const GMSH: &str = "cases/gmsh/quarter-bend.toml";
const MSH: &str = "tests/data/gmsh/quarter-bend.msh";

/// Which commands must refuse the case.
#[derive(Clone, Copy, PartialEq)]
enum Cmd {
    Check,
    Both,
}

struct Bad {
    base: &'static str,
    /// Edits of the case text.
    edits: Vec<(&'static str, &'static str)>,
    /// Edits of the `.msh` text (Gmsh base only).
    msh: Vec<(&'static str, &'static str)>,
    cmd: Cmd,
    /// Fragments the message must contain.
    names: Vec<&'static str>,
}

fn bad(base: &'static str, edits: &[(&'static str, &'static str)], names: &[&'static str]) -> Bad {
    Bad {
        base,
        edits: edits.to_vec(),
        msh: vec![],
        cmd: Cmd::Check,
        names: names.to_vec(),
    }
}

fn both(mut b: Bad) -> Bad {
    b.cmd = Cmd::Both;
    b
}

fn msh(edits: &[(&'static str, &'static str)], names: &[&'static str]) -> Bad {
    Bad {
        base: GMSH,
        edits: vec![],
        msh: edits.to_vec(),
        cmd: Cmd::Check,
        names: names.to_vec(),
    }
}

fn replaced(text: &str, edits: &[(&str, &str)], what: &str) -> String {
    let mut s = text.to_string();
    for (from, to) in edits {
        assert!(s.contains(from), "{what} lacks {from:?}");
        s = s.replacen(from, to, 1);
    }
    s
}

/// Write the variant into `dir` and return the case path.
fn write(dir: &Path, b: &Bad) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let mut text = replaced(&std::fs::read_to_string(b.base).unwrap(), &b.edits, b.base);
    if b.base == GMSH {
        text = text.replace("../../tests/data/gmsh/quarter-bend.msh", "m.msh");
        let mesh = replaced(&std::fs::read_to_string(MSH).unwrap(), &b.msh, MSH);
        std::fs::write(dir.join("m.msh"), mesh).unwrap();
    }
    let p = dir.join("case.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// Run `delam ARGS`; return (exit code, stderr).
fn delam(args: &[&str]) -> (Option<i32>, String) {
    let o = Command::new(BIN).args(args).output().unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// What is wrong with the answer to a malformed input (`None`: refused as it should be).
fn refusal_problem(
    label: &str,
    (code, err): (Option<i32>, String),
    names: &[&str],
) -> Option<String> {
    if code != Some(2) {
        return Some(format!("{label}: exit code {code:?}, stderr: {err}"));
    }
    for n in names {
        if !err.contains(n) {
            return Some(format!("{label}: message lacks {n:?}: {err}"));
        }
    }
    for rust in ["expected usize", "as i128", "os error", "panicked", "Box(["] {
        if err.contains(rust) {
            return Some(format!("{label}: message speaks Rust ({rust:?}): {err}"));
        }
    }
    None
}

fn assert_refused(label: &str, answer: (Option<i32>, String), names: &[&str]) {
    if let Some(p) = refusal_problem(label, answer, names) {
        panic!("{p}");
    }
}

fn cases() -> Vec<Bad> {
    vec![
        // ---- types, keys, syntax
        bad(BEND, &[("e1 = 146800.0", "e1 = \"stiff\"")], &["e1"]),
        bad(
            BEND,
            &[("width = 1.0", "width = 1.0\nwidht = 2.0")],
            &["widht"],
        ),
        bad(BEND, &[("nu23 = 0.3", "nu23 = 0.3\nnu32 = 0.3")], &["nu32"]),
        bad(
            BEND,
            &[("e1 = 146800.0", "e1 = 146800.0\ne1 = 1.0")],
            &["e1"],
        ),
        bad(BEND, &[("[analysis]", "[analysis")], &["case.toml", "line"]),
        bad(
            BEND,
            &[("title = \"Chang", "title = 5\nx = \"Chang")],
            &["title"],
        ),
        bad(
            BEND,
            &[("elements_per_body = 1", "elements_per_body = -1")],
            &["elements_per_body"],
        ),
        bad(
            BEND,
            &[("elements_leg = 16", "elements_leg = 2.5")],
            &["elements_leg"],
        ),
        bad(
            BEND,
            &[("elements_arc = 24", "elements_arc = 99999999999999999999")],
            &["elements_arc"],
        ),
        bad(BEND, &[("vtu = false", "vtu = \"yes\"")], &["vtu"]),
        // ---- analysis and materials
        bad(BEND, &[("width = 1.0", "width = 0.0")], &["analysis.width"]),
        bad(BEND, &[("width = 1.0", "width = nan")], &["analysis.width"]),
        bad(
            BEND,
            &[("section = \"plane-strain\"", "section = \"plane\"")],
            &["section"],
        ),
        bad(
            BEND,
            &[(
                "kinematics = \"total-lagrangian\"",
                "kinematics = \"nonlinear\"",
            )],
            &["kinematics"],
        ),
        bad(
            BEND,
            &[("density = 1.55e-9", "density = -1.0")],
            &["density"],
        ),
        bad(BEND, &[("nu12 = 0.3", "nu12 = 5.0")], &["nu12"]),
        bad(BEND, &[("e2 = 11400.0", "e2 = 0.0")], &["e2"]),
        bad(BEND, &[("xt = 1730.0", "xt = -1730.0")], &["xt"]),
        bad(BEND, &[("g23 = 4380.0", "g23 = inf")], &["g23"]),
        // ---- interface
        bad(
            BEND,
            &[("penalty_normal = 4.56e6", "penalty_normal = 0.0")],
            &["penalty_normal"],
        ),
        bad(BEND, &[("g_ic = 0.2", "g_ic = 1e-9")], &["g_ic"]),
        bad(BEND, &[("bk_eta = 2.0", "bk_eta = -2.0")], &["bk_eta"]),
        bad(
            BEND,
            &[("friction = 0.3", "friction = -0.3")],
            &["friction"],
        ),
        bad(
            BEND,
            &[("viscosity = 0.0", "viscosity = -1.0")],
            &["viscosity"],
        ),
        bad(
            BEND,
            &[("tied_penalty = 4.56e6", "tied_penalty = -1.0")],
            &["tied_penalty"],
        ),
        // ---- laminate
        bad(
            BEND,
            &[("layup = \"[0_8]\"", "layup = \"0_8\"")],
            &["laminate.layup"],
        ),
        bad(
            BEND,
            &[("layup = \"[0_8]\"", "layup = \"[0_1000000000]\"")],
            &["laminate.layup", "10000 plies"],
        ),
        bad(
            BEND,
            &[("layup = \"[0_8]\"", "layup = \"[0/90]4000000000s\"")],
            &["laminate.layup", "16000000000"],
        ),
        bad(
            BEND,
            &[("layup = \"[0_8]\"", "layup = \"[1e300_8]\"")],
            &["laminate.layup", "360"],
        ),
        bad(
            BEND,
            &[("layup = \"[0_8]\"", "layup = \"[0_8\"")],
            &["laminate.layup", "']'"],
        ),
        bad(
            BEND,
            &[("layup = \"[0_8]\"", "layup = \"[]\"")],
            &["laminate.layup"],
        ),
        bad(
            BEND,
            &[("layup = \"[0_8]\"", "layup = \"[0_0]\"")],
            &["laminate.layup"],
        ),
        bad(
            BEND,
            &[("material = \"T300-1034C\"", "material = \"nosuch\"")],
            &["nosuch"],
        ),
        bad(
            BEND,
            &[("bodies = \"ply\"", "bodies = \"plies\"")],
            &["bodies"],
        ),
        bad(
            BEND,
            &[("elements_per_body = 1", "elements_per_body = 0")],
            &["elements_per_body"],
        ),
        bad(
            BEND,
            &[("ply_thickness = 0.125", "ply_thickness = -0.125")],
            &["ply_thickness", "-0.125"],
        ),
        // ---- geometry
        both(bad(
            BEND,
            &[("elements_arc = 24", "elements_arc = 1000000000")],
            &["model size", "nodes", "elements"],
        )),
        bad(
            BEND,
            &[("elements_per_body = 1", "elements_per_body = 100000")],
            &["model size", "4.0 TB", "--allow-large"],
        ),
        bad(
            BEND,
            &[("elements_arc = 24", "elements_arc = 0")],
            &["elements_arc"],
        ),
        bad(
            BEND,
            &[("angle_deg = 90.0", "angle_deg = 180.0")],
            &["angle_deg"],
        ),
        bad(
            BEND,
            &[("angle_deg = 90.0", "angle_deg = 1e300")],
            &["angle_deg"],
        ),
        bad(
            BEND,
            &[("inner_radius = 1.0", "inner_radius = -1.0")],
            &["inner_radius"],
        ),
        bad(
            BEND,
            &[("leg_length = 4.0", "leg_length = 0.0")],
            &["leg_length"],
        ),
        bad(
            BEND,
            &[("alpha_is = \"between-legs\"", "alpha_is = \"between\"")],
            &["alpha_is"],
        ),
        bad(
            BEND,
            &[("loading = \"outward\"", "loading = \"sideways\"")],
            &["loading"],
        ),
        bad(
            BEND,
            &[(
                "load_direction = \"parallel-to-clamped-leg\"",
                "load_direction = \"up\"",
            )],
            &["load_direction"],
        ),
        bad(
            BEND,
            &[("kind = \"bend\"", "kind = \"sphere\"")],
            &["sphere"],
        ),
        bad(
            BEND,
            &[(
                "[[supports]]",
                "[sets.s]\nbox = [[10.0, 0.0]]\n\n[[supports]]",
            )],
            &["box", "a list of length 2"],
        ),
        bad(
            BEND,
            &[(
                "[[supports]]",
                "[sets.s]\nbox = [[100.0, 100.0], [101.0, 101.0]]\n\n[[supports]]",
            )],
            &["sets.s", "box = [[100, 100], [101, 101]]"],
        ),
        // ---- supports and loads
        bad(
            BEND,
            &[("set = \"clamped\"", "set = \"nosuch\"")],
            &["nosuch"],
        ),
        bad(
            BEND,
            &[("fix = [\"x\", \"y\"]", "fix = [\"z\"]")],
            &["fix", "z"],
        ),
        bad(BEND, &[("set = \"load\"", "set = \"nosuch\"")], &["nosuch"]),
        bad(
            BEND,
            &[("kind = \"force\"", "kind = \"pressure\"")],
            &["pressure"],
        ),
        bad(
            BEND,
            &[("direction = \"bend-load\"", "direction = \"sideways\"")],
            &["sideways"],
        ),
        bad(
            BEND,
            &[("direction = \"bend-load\"", "direction = [0.0, 0.0]")],
            &["loads[0].direction"],
        ),
        both(bad(
            BEND,
            &[("value = 51 ", "value = 0 ")],
            &["loads[0].value", "0"],
        )),
        both(bad(
            BEND,
            &[("value = 51 ", "value = 1e308 ")],
            &["loads[0].value", "1e308"],
        )),
        bad(
            BEND,
            &[("value = 51 ", "value = nan ")],
            &["loads[0].value"],
        ),
        bad(
            BEND,
            &[("amplitude = \"ramp\"", "amplitude = \"square\"")],
            &["square"],
        ),
        bad(
            BEND,
            &[("amplitude = \"ramp\"", "amplitude = { half-sine = -1.0 }")],
            &["half-sine"],
        ),
        // ---- quasi-static driver
        bad(
            BEND,
            &[("kind = \"quasi-static\"", "kind = \"implicit\"")],
            &["implicit"],
        ),
        bad(BEND, &[("steps = 40", "steps = 0")], &["steps"]),
        bad(
            BEND,
            &[("max_iterations = 25", "max_iterations = 0")],
            &["max_iterations"],
        ),
        bad(
            BEND,
            &[("residual_tolerance = 1e-8", "residual_tolerance = -1.0")],
            &["residual_tolerance"],
        ),
        bad(
            BEND,
            &[(
                "stop_at_first_failure = true",
                "stop_at_first_failure = true\ncontrol = \"arc\"",
            )],
            &["control"],
        ),
        bad(
            BEND,
            &[(
                "stop_at_first_failure = true",
                "stop_at_first_failure = true\ncontact = \"none\"",
            )],
            &["contact"],
        ),
        // ---- explicit driver: what `run` rejects, `check` rejects too
        both(bad(
            GRADY,
            &[(
                "safety_factor = 0.5",
                "safety_factor = 0.5\ntime_step = 1.0",
            )],
            &["driver.time_step", "stable step"],
        )),
        both(bad(
            GRADY,
            &[("output_interval = 0.5e-6", "output_interval = 0.0")],
            &["driver.output_interval"],
        )),
        both(bad(
            GRADY,
            &[("history_sets = [\"impact\"", "history_sets = [\"nosuch\"")],
            &["history_sets", "nosuch"],
        )),
        both(bad(
            GRADY,
            &[("end_time = 300.0e-6", "end_time = 1e9")],
            &["driver.end_time", "explicit steps", "--allow-large"],
        )),
        bad(
            GRADY,
            &[("end_time = 300.0e-6", "end_time = -1.0")],
            &["driver.end_time"],
        ),
        bad(
            GRADY,
            &[("safety_factor = 0.5", "safety_factor = 1.5")],
            &["safety_factor"],
        ),
        bad(
            GRADY,
            &[(
                "safety_factor = 0.5",
                "safety_factor = 0.5\nmass_damping = -1.0",
            )],
            &["mass_damping"],
        ),
        bad(
            GRADY,
            &[("interface = 0, from", "interface = 7, from")],
            &["cracks"],
        ),
        bad(
            GRADY,
            &[("impact_at = 40.0", "impact_at = 1000.0")],
            &["impact_at"],
        ),
        bad(
            GRADY,
            &[("elements = 160 ", "elements = 0 ")],
            &["geometry.elements"],
        ),
        bad(
            GRADY,
            &[(
                "safety_factor = 0.5",
                "safety_factor = 0.5\nfailure_interval = 0.0",
            )],
            &["failure_interval"],
        ),
        // ---- Gmsh case and mesh
        bad(
            GMSH,
            &[("fibre_angle_deg = 0.0", "fibre_angle_deg = 1e300")],
            &["fibre_angle_deg", "1e300"],
        ),
        bad(
            GMSH,
            &[("physical = \"inner\"", "physical = \"nosuch\"")],
            &["nosuch"],
        ),
        bad(
            GMSH,
            &[(
                "file = \"../../tests/data/gmsh/quarter-bend.msh\"",
                "file = \"nosuch.msh\"",
            )],
            &["nosuch.msh"],
        ),
        msh(
            &[("\n5 0 0\n", "\nnan 0 0\n")],
            &["m.msh", "$Nodes", "coordinates"],
        ),
        msh(
            &[("15 45 1 45", "15 4500000000 1 45")],
            &["m.msh", "$Nodes", "4500000000"],
        ),
        msh(&[("15 45 1 45", "15 44 1 45")], &["m.msh", "$Nodes", "44"]),
        msh(&[("4.1 0 8", "2.2 0 8")], &["m.msh", "4.1"]),
        msh(&[("$EndNodes", "$EndNodez")], &["m.msh"]),
    ]
}

#[test]
fn every_malformed_input_is_refused_with_exit_2_naming_the_field() {
    let root = std::env::temp_dir().join(format!("delam-malformed-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let all = cases();
    assert!(all.len() >= 60, "{} cases", all.len());
    // Two at a time: each is a separate process.
    let chunks: Vec<Vec<(usize, &Bad)>> = {
        let v: Vec<(usize, &Bad)> = all.iter().enumerate().collect();
        let half = v.len().div_ceil(2);
        v.chunks(half).map(|c| c.to_vec()).collect()
    };
    let problems = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for chunk in &chunks {
            let (root, problems) = (&root, &problems);
            s.spawn(move || {
                for &(i, b) in chunk {
                    let dir = root.join(format!("case-{i:02}"));
                    let case = write(&dir, b);
                    let label = format!("case {i} {:?} {:?}", b.edits, b.msh);
                    let mut found = refusal_problem(
                        &format!("{label} (check)"),
                        delam(&["check", case.to_str().unwrap()]),
                        &b.names,
                    );
                    if b.cmd == Cmd::Both && found.is_none() {
                        let out = dir.join("out");
                        found = refusal_problem(
                            &format!("{label} (run)"),
                            delam(&[
                                "run",
                                case.to_str().unwrap(),
                                "--out",
                                out.to_str().unwrap(),
                            ]),
                            &b.names,
                        );
                        if out.join("summary.json").exists() {
                            found = Some(format!("{label}: run wrote results"));
                        }
                    }
                    problems.lock().unwrap().extend(found);
                }
            });
        }
    });
    let problems = problems.into_inner().unwrap();
    assert!(
        problems.is_empty(),
        "{} of {} cases:\n{}",
        problems.len(),
        all.len(),
        problems.join("\n\n")
    );
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn files_that_are_not_case_files_are_refused_in_the_users_terms() {
    let dir = std::env::temp_dir().join(format!("delam-malformed-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    if Path::new("/dev/zero").exists() {
        assert_refused(
            "/dev/zero",
            delam(&["check", "/dev/zero"]),
            &["/dev/zero", "larger than 4 MiB"],
        );
    }
    let missing = dir.join("missing.toml");
    assert_refused(
        "missing",
        delam(&["check", missing.to_str().unwrap()]),
        &["missing.toml", "no such file"],
    );
    assert_refused(
        "folder",
        delam(&["check", dir.to_str().unwrap()]),
        &["folder"],
    );
    // A results folder where a file is: named, in the user's words.
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    for sub in ["", "sub"] {
        let out = file.join(sub);
        assert_refused(
            "--out a file",
            delam(&["run", BEND, "--out", out.to_str().unwrap()]),
            &["a-file is a file, not a folder"],
        );
    }
    let binary = dir.join("binary.toml");
    std::fs::write(&binary, [0xff, 0xfe, 0x00, 0x41]).unwrap();
    assert_refused(
        "binary",
        delam(&["check", binary.to_str().unwrap()]),
        &["binary.toml", "UTF-8"],
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
