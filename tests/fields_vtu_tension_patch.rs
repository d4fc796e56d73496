//! Complete fields (issue 13 item 3): a quasi-static run with `[output] vtu = true` writes one
//! VTU per converged step and their PVD index, and `final.vtu`, with stresses and strains in
//! the fibre axes, the Tsai–Hill index at the nodes and the interface cells' traction,
//! separation, damage, Chang–Springer index and state. The files are read back as ParaView
//! would (every array's tuple count against the piece's points or cells) and a field is
//! checked against a closed form.
//!
//! Model: a free strip, [0_2] of T300/1034-C (two bodies, one cohesive interface), L = 10 mm,
//! H = 2 × 0.5 mm, W = 1 mm, plane stress, linear kinematics; x fixed on the left end, y at
//! its bottom corner; a force P = 100 N along x spread uniformly over the right end. The
//! stress is uniform uniaxial tension, so in the fibre axes (1 = x for 0° plies, 2 = width,
//! 3 = thickness):
//!
//! ```text
//! σ11 = P/(W H) = 100 MPa, the other components 0;
//! ε11 = σ11/E1, ε22 = −ν12 σ11/E1, ε33 = −ν13 σ11/E1;
//! √(Tsai–Hill) = σ11/Xt;  interface traction 0, Chang–Springer index 0, state 0 (bonded).
//! ```
//!
//! Tolerance 1e-9 of σ11 (or of the strain): Q9 elements reproduce a uniform stress exactly,
//! so what remains is the solver's round-off (residual tolerance 1e-10 relative) and the
//! 17-digit ASCII round trip.
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_delam");
const P: f64 = 100.0;
const E1: f64 = 146_800.0;
const NU12: f64 = 0.3;
const NU13: f64 = 0.3;
const XT: f64 = 1730.0;

/// The case; `through`: pull the top surface up instead of the right end along x.
fn case_text(through: bool) -> String {
    let (supports, load) = if through {
        (
            "[[supports]]\nset = \"bottom\"\nfix = [\"y\"]\n[[supports]]\nset = \"start-bottom\"\nfix = [\"x\"]\n",
            "set = \"top\"\nkind = \"force\"\ndirection = [0.0, 1.0]\n",
        )
    } else {
        (
            "[[supports]]\nset = \"left\"\nfix = [\"x\"]\n[[supports]]\nset = \"start-bottom\"\nfix = [\"y\"]\n",
            "set = \"right\"\nkind = \"force\"\ndirection = [1.0, 0.0]\n",
        )
    };
    format!(
        r#"title = "tension patch"
[analysis]
section = "plane-stress"
width = 1.0
kinematics = "linear"
[materials.T300]
e1 = {E1}
e2 = 11400.0
e3 = 11400.0
g12 = 6184.0
g13 = 6184.0
g23 = 4380.0
nu12 = {NU12}
nu13 = {NU13}
nu23 = 0.3
density = 1.55e-9
[materials.T300.strengths]
xt = {XT}
xc = 1380.0
yt = 66.5
yc = 268.2
s = 133.7
interlaminar_normal = 66.5
interlaminar_shear = 133.7
[interface.cohesive]
penalty_normal = 1.0e6
penalty_shear = 1.0e6
strength_normal = 66.5
strength_shear = 133.7
g_ic = 0.2
g_iic = 0.6
bk_eta = 2.0
friction = 0.3
viscosity = 0.0
[laminate]
layup = "[0_2]"
material = "T300"
ply_thickness = 0.5
[geometry]
kind = "beam"
length = 10.0
elements = 4
ends = "free"
{supports}[[loads]]
{load}value = {P}
[driver]
kind = "quasi-static"
steps = 3
residual_tolerance = 1e-10
[output]
vtu = true
"#
    )
}

/// A VTU read back: the piece's point and cell counts and every data array by name
/// (values flattened, with its number of components).
struct Vtu {
    points: usize,
    cells: usize,
    point_data: Vec<(String, usize, Vec<f64>)>,
    cell_data: Vec<(String, usize, Vec<f64>)>,
}

fn attr(tag: &str, name: &str) -> String {
    let key = format!("{name}=\"");
    let i = tag.find(&key).unwrap_or_else(|| panic!("{name} in {tag}")) + key.len();
    tag[i..i + tag[i..].find('"').unwrap()].to_string()
}

fn read_vtu(path: &Path) -> Vtu {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.starts_with("<?xml"), "{}", path.display());
    assert!(text.trim_end().ends_with("</VTKFile>"));
    let piece = &text[text.find("<Piece").unwrap()..];
    let piece_tag = &piece[..piece.find('>').unwrap()];
    let points = attr(piece_tag, "NumberOfPoints").parse().unwrap();
    let cells = attr(piece_tag, "NumberOfCells").parse().unwrap();
    let section = |open: &str, close: &str| {
        let a = text.find(open).unwrap();
        let b = text[a..].find(close).unwrap() + a;
        text[a..b].to_string()
    };
    let arrays = |block: String| {
        let mut out = Vec::new();
        let mut rest = block.as_str();
        while let Some(i) = rest.find("<DataArray") {
            let tag_end = i + rest[i..].find('>').unwrap();
            let tag = &rest[i..tag_end];
            let end = tag_end + rest[tag_end..].find("</DataArray>").unwrap();
            let values: Vec<f64> = rest[tag_end + 1..end]
                .split_whitespace()
                .map(|v| v.parse().unwrap())
                .collect();
            let comps = attr(tag, "NumberOfComponents").parse().unwrap();
            out.push((attr(tag, "Name"), comps, values));
            rest = &rest[end..];
        }
        out
    };
    Vtu {
        points,
        cells,
        point_data: arrays(section("<PointData", "</PointData>")),
        cell_data: arrays(section("<CellData", "</CellData>")),
    }
}

impl Vtu {
    /// Every array holds one tuple per point (cell).
    fn check_counts(&self) {
        for (name, comps, v) in &self.point_data {
            assert_eq!(v.len(), comps * self.points, "point array {name}");
        }
        for (name, comps, v) in &self.cell_data {
            assert_eq!(v.len(), comps * self.cells, "cell array {name}");
        }
    }

    fn point(&self, name: &str) -> &[f64] {
        &self.point_data.iter().find(|a| a.0 == name).unwrap().2
    }

    fn cell(&self, name: &str) -> &[f64] {
        &self.cell_data.iter().find(|a| a.0 == name).unwrap().2
    }
}

fn fresh(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("delam-fields-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Run the patch into a fresh folder; returns (folder, output folder).
fn run(through: bool) -> (PathBuf, PathBuf) {
    run_text(
        if through { "through" } else { "along" },
        &case_text(through),
    )
}

/// Run the case `text` into a fresh folder `tag`; returns (folder, output folder).
fn run_text(tag: &str, text: &str) -> (PathBuf, PathBuf) {
    let dir = fresh(tag);
    let case = dir.join("case.toml");
    std::fs::write(&case, text).unwrap();
    let out = dir.join("out");
    let o = Command::new(BIN)
        .args(["--quiet", "run"])
        .arg(&case)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    (dir, out)
}

fn close(v: f64, want: f64, scale: f64, what: &str) {
    assert!(
        (v - want).abs() <= 1e-9 * scale,
        "{what}: {v} against {want}"
    );
}

#[test]
fn tension_patch_series_and_fields_against_the_closed_form() {
    let (dir, out) = run(false);
    // The series: one VTU per converged step (a CSV row each), indexed by the PVD in order.
    let rows = std::fs::read_to_string(out.join("load_displacement.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    let pvd = std::fs::read_to_string(out.join("snapshots.pvd")).unwrap();
    let files: Vec<String> = pvd
        .lines()
        .filter(|l| l.contains("<DataSet"))
        .map(|l| attr(l, "file"))
        .collect();
    assert!(rows >= 4, "{rows} steps");
    assert_eq!(files.len(), rows);
    for f in &files {
        read_vtu(&out.join(f)).check_counts();
    }
    let last = read_vtu(&out.join(files.last().unwrap()));
    let fin = read_vtu(&out.join("final.vtu"));
    fin.check_counts();
    assert_eq!(last.point("stress_11"), fin.point("stress_11"));

    let sigma = P / (1.0 * 1.0);
    for k in 0..fin.points {
        close(fin.point("stress_11")[k], sigma, sigma, "stress_11");
        for c in ["22", "33", "23", "13", "12"] {
            close(fin.point(&format!("stress_{c}"))[k], 0.0, sigma, c);
        }
        let e = sigma / E1;
        close(fin.point("strain_11")[k], e, e, "strain_11");
        close(fin.point("strain_22")[k], -NU12 * e, e, "strain_22");
        close(fin.point("strain_33")[k], -NU13 * e, e, "strain_33");
        close(
            fin.point("tsai_hill")[k],
            sigma / XT,
            sigma / XT,
            "tsai_hill",
        );
    }
    // The interface cells (cell_kind 1): no traction, bonded, index 0; solids carry zeros.
    let kind = fin.cell("cell_kind");
    assert!(kind.contains(&1.0));
    for (k, &c) in kind.iter().enumerate() {
        for name in ["traction_normal", "traction_shear", "chang_springer"] {
            close(fin.cell(name)[k], 0.0, sigma, name);
        }
        assert_eq!(fin.cell("interface_state")[k], 0.0, "cell {k} (kind {c})");
        assert_eq!(fin.cell("damage")[k], 0.0);
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Through-thickness tension: the top surface pulled up by P over L·W = 10 mm², so
/// σ33 = t_n = P/(L W) = 10 MPa everywhere, the interface opens by δ_n = t_n/α_n and its
/// Chang–Springer index is t_n/Y; ε33 = σ33/E3, ε11 = −ν13 σ33/E1, ε22 = −ν23 σ33/E2
/// (E2 = E3); Tsai–Hill (on σ11, σ22, τ12) is 0. Tolerance as above.
#[test]
fn through_thickness_patch_interface_traction_separation_and_index() {
    let (dir, out) = run(true);
    let fin = read_vtu(&out.join("final.vtu"));
    fin.check_counts();
    let (t, alpha, y, e2) = (P / 10.0, 1.0e6, 66.5, 11_400.0);
    for k in 0..fin.points {
        close(fin.point("stress_33")[k], t, t, "stress_33");
        for c in ["11", "22", "23", "13", "12"] {
            close(fin.point(&format!("stress_{c}"))[k], 0.0, t, c);
        }
        close(fin.point("strain_33")[k], t / e2, t / e2, "strain_33");
        close(
            fin.point("strain_11")[k],
            -NU13 * t / E1,
            t / e2,
            "strain_11",
        );
        close(
            fin.point("strain_22")[k],
            -0.3 * t / e2,
            t / e2,
            "strain_22",
        );
        close(fin.point("tsai_hill")[k], 0.0, 1.0, "tsai_hill");
    }
    let kind = fin.cell("cell_kind");
    let mut interfaces = 0;
    for (k, &c) in kind.iter().enumerate().filter(|(_, c)| **c == 1.0) {
        interfaces += 1;
        close(fin.cell("traction_normal")[k], t, t, "traction_normal");
        close(fin.cell("traction_shear")[k], 0.0, t, "traction_shear");
        let d = t / alpha;
        close(fin.cell("separation_normal")[k], d, d, "separation_normal");
        close(fin.cell("separation_shear")[k], 0.0, d, "separation_shear");
        close(
            fin.cell("chang_springer")[k],
            t / y,
            t / y,
            "chang_springer",
        );
        assert_eq!(fin.cell("interface_state")[k], 0.0, "cell {k} (kind {c})");
    }
    assert_eq!(interfaces, 4, "one cohesive cell per element along");
    std::fs::remove_dir_all(&dir).ok();
}

/// The end zones in the fields (issue 13): the shipped 90°, R/H = 4 outward bend, which fails
/// in-plane, run to its first failure with VTU output. `in_plane_evaluated` marks the solids
/// the failure detector evaluates; `tsai_hill_evaluated` is the nodal index there, so its
/// largest value is the detector's last in-plane index (the CSV's `in_plane_index` of the
/// same, last converged step; the detector's maximum lies at a node, on the ply surface),
/// while `tsai_hill` keeps the larger, singular values at the clamp, which the detector skips.
#[test]
fn end_zones_are_marked_and_the_evaluated_index_is_the_detectors() {
    let text = std::fs::read_to_string("cases/chang-springer/bend-a90-rh4-out.toml")
        .unwrap()
        .replace("vtu = false", "vtu = true");
    let (dir, out) = run_text("end-zones", &text);
    let fin = read_vtu(&out.join("final.vtu"));
    fin.check_counts();
    let kind = fin.cell("cell_kind");
    let evaluated = fin.cell("in_plane_evaluated");
    let skipped = (0..fin.cells)
        .filter(|&k| kind[k] == 0.0 && evaluated[k] == 0.0)
        .count();
    // As in src/model/end_zones.rs's test: 4 of the 16 elements of each 4 mm leg lie within
    // H = 1 mm of its end, through 8 plies; the interface cells carry 0.
    assert_eq!(skipped, 2 * 4 * 8);
    assert!((0..fin.cells).all(|k| kind[k] == 0.0 || evaluated[k] == 0.0));
    let csv = std::fs::read_to_string(out.join("load_displacement.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "in_plane_index").unwrap();
    let detector: f64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .nth(col)
        .unwrap()
        .parse()
        .unwrap();
    let max = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    let (all, seen) = (
        max(fin.point("tsai_hill")),
        max(fin.point("tsai_hill_evaluated")),
    );
    println!("detector {detector:.6}, tsai_hill_evaluated max {seen:.6}, tsai_hill max {all:.6}");
    // The same recovered values: equal to the CSV's 7 printed digits.
    assert!((seen / detector - 1.0).abs() < 1e-6, "{seen} vs {detector}");
    assert!(
        detector >= 1.0,
        "the last step has passed the in-plane crossing"
    );
    // The clamp corner: measured 7.2 % above (1.0864 against 1.0138; 27.8 N against 25.7 N
    // evaluated everywhere, docs/verification.md §2.4); bound 2 %, the point being > 1 where
    // the detector does not look.
    assert!(all > 1.02 * seen, "{all} vs {seen}");
    // A node on the edge of a zone takes the largest over its evaluated elements only.
    for (a, e) in fin
        .point("tsai_hill")
        .iter()
        .zip(fin.point("tsai_hill_evaluated"))
    {
        assert!(e <= a, "{e} vs {a}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
