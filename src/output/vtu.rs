//! VTK XML unstructured grids (`.vtu`, ASCII) of a [`Mesh`] with its fields, and PVD
//! collections of them (a time series for ParaView).
//!
//! Cells, in this order:
//!
//! - every solid as a `VTK_BIQUADRATIC_QUAD` (type 28), whose node order — corners 0–3
//!   counter-clockwise, mid-sides 4–7 on edges 0–1, 1–2, 2–3, 3–0, centre 8 — is delam's;
//! - every interface as one line cell on its bottom face: `VTK_QUADRATIC_EDGE` (type 21, node
//!   order end, end, mid) for 3-node faces, `VTK_LINE` (type 3) for 2-node faces.
//!
//! Cell data: `body` (−1 for interfaces), `cell_kind` (0 solid, 1 cohesive interface, 2 tied
//! interface, 3 pre-released crack), `boundary` (the interface's ply boundary, −1 for solids),
//! `fibre_angle_deg` (0 for interfaces), `ply_axis` = (cos φ, sin φ, 0) of the cell's frame at
//! its centre node (0 for interfaces), `interface_normal` = the reference normal of an
//! interface, its bottom face's tangent turned by +90° (0 for solids), then the caller's
//! [`VtuFields::cell_scalars`]. Point data: `set:<name>` (1 in the node set, 0 outside) for
//! every node set, then the caller's scalars and vectors. Vectors are written with three
//! components (z = 0), so that ParaView's *Warp By Vector* takes `displacement` directly; it
//! is also marked the active vector.
//!
//! Files are written to a temporary name in the same folder and renamed, so that a reader
//! (ParaView polling a running job) never sees half a file.

use std::fmt::{Display, Write as _};
use std::path::Path;

use crate::mesh::{InterfaceCell, InterfaceKind, Mesh};
use crate::{Error, Result};

/// VTK cell types.
const VTK_LINE: u8 = 3;
const VTK_QUADRATIC_EDGE: u8 = 21;
const VTK_BIQUADRATIC_QUAD: u8 = 28;

/// Fields written with a mesh: one value per node (point data) or per cell, the cells in the
/// order of the file (solids, then interfaces, each in mesh order).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VtuFields {
    /// Named 2D vectors per node (displacement, velocity, ...), written with z = 0.
    pub point_vectors: Vec<(String, Vec<[f64; 2]>)>,
    /// Named scalars per node.
    pub point_scalars: Vec<(String, Vec<f64>)>,
    /// Named scalars per cell: `mesh.solids.len() + mesh.interfaces.len()` values each.
    pub cell_scalars: Vec<(String, Vec<f64>)>,
}

/// Write `mesh` and `fields` as a VTK XML unstructured grid (ASCII) at `path`.
///
/// Errors: a field of the wrong length, a repeated array name or a non-finite value
/// (ParaView cannot read `NaN` from ASCII) is bad input naming the array; a file that cannot
/// be written names the path.
pub fn write_mesh_vtu(path: &Path, mesh: &Mesh, fields: &VtuFields) -> Result<()> {
    check_fields(mesh, fields)?;
    let (n_points, n_cells) = (mesh.nodes.len(), mesh.solids.len() + mesh.interfaces.len());
    let mut xml = String::with_capacity(200 * n_cells + 60 * n_points + 1024);
    xml.push_str("<?xml version=\"1.0\"?>\n");
    xml.push_str(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n",
    );
    xml.push_str("  <UnstructuredGrid>\n");
    let _ = writeln!(
        xml,
        "    <Piece NumberOfPoints=\"{n_points}\" NumberOfCells=\"{n_cells}\">"
    );
    point_data(&mut xml, mesh, fields);
    cell_data(&mut xml, mesh, fields);
    xml.push_str("      <Points>\n");
    array(
        &mut xml,
        "Float64",
        "Points",
        3,
        mesh.nodes.iter().map(|&p| Vector(p)),
    );
    xml.push_str("      </Points>\n");
    cells(&mut xml, mesh);
    xml.push_str("    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    write_atomically(path, &xml)
}

/// `<PointData>`: the node sets as 0/1 flags, the caller's scalars and vectors.
fn point_data(xml: &mut String, mesh: &Mesh, fields: &VtuFields) {
    let displacement = fields
        .point_vectors
        .iter()
        .any(|(n, _)| n == "displacement");
    xml.push_str(if displacement {
        "      <PointData Vectors=\"displacement\">\n"
    } else {
        "      <PointData>\n"
    });
    let mut flags = vec![0u8; mesh.nodes.len()];
    for (name, set) in &mesh.node_sets {
        flags.fill(0);
        for &v in set {
            if let Some(f) = flags.get_mut(v) {
                *f = 1;
            }
        }
        array(xml, "Int32", &format!("set:{name}"), 1, flags.iter());
    }
    for (name, values) in &fields.point_scalars {
        array(xml, "Float64", name, 1, values.iter().map(|&v| Number(v)));
    }
    for (name, values) in &fields.point_vectors {
        array(xml, "Float64", name, 3, values.iter().map(|&v| Vector(v)));
    }
    xml.push_str("      </PointData>\n");
}

/// `<CellData>`: one value per cell, solids then interfaces.
fn cell_data(xml: &mut String, mesh: &Mesh, fields: &VtuFields) {
    let (solids, interfaces) = (mesh.solids.iter(), mesh.interfaces.iter());
    xml.push_str("      <CellData Scalars=\"cell_kind\">\n");
    let body = solids
        .clone()
        .map(|c| c.body as i64)
        .chain(interfaces.clone().map(|_| -1));
    array(xml, "Int32", "body", 1, body);
    let kind = |c: &InterfaceCell| match (c.pre_released, c.kind) {
        (true, _) => 3,
        (false, InterfaceKind::Cohesive) => 1,
        (false, InterfaceKind::Tied) => 2,
    };
    array(
        xml,
        "Int32",
        "cell_kind",
        1,
        solids
            .clone()
            .map(|_| 0)
            .chain(interfaces.clone().map(kind)),
    );
    let boundary = solids
        .clone()
        .map(|_| -1)
        .chain(interfaces.clone().map(|c| c.boundary as i64));
    array(xml, "Int32", "boundary", 1, boundary);
    let angle = solids
        .clone()
        .map(|c| mesh.bodies.get(c.body).map_or(0.0, |b| b.fibre_angle_deg));
    array(
        xml,
        "Float64",
        "fibre_angle_deg",
        1,
        angle.chain(interfaces.clone().map(|_| 0.0)).map(Number),
    );
    let axis = solids.clone().map(|c| {
        let phi = c.frame.angle_at(mesh.nodes[c.nodes[8]]);
        Vector([phi.cos(), phi.sin()])
    });
    array(
        xml,
        "Float64",
        "ply_axis",
        3,
        axis.chain(interfaces.clone().map(|_| Vector([0.0; 2]))),
    );
    let normal = interfaces.map(|c| {
        let (p, q) = (
            mesh.nodes[c.bottom[0]],
            mesh.nodes[c.bottom[c.bottom.len() - 1]],
        );
        let (tx, ty) = (q[0] - p[0], q[1] - p[1]);
        let l = tx.hypot(ty);
        Vector(if l > 0.0 { [-ty / l, tx / l] } else { [0.0; 2] })
    });
    array(
        xml,
        "Float64",
        "interface_normal",
        3,
        solids.map(|_| Vector([0.0; 2])).chain(normal),
    );
    for (name, values) in &fields.cell_scalars {
        array(xml, "Float64", name, 1, values.iter().map(|&v| Number(v)));
    }
    xml.push_str("      </CellData>\n");
}

/// `<Cells>`: the solids as biquadratic quads, the interfaces as lines on their bottom face.
fn cells(xml: &mut String, mesh: &Mesh) {
    let n_cells = mesh.solids.len() + mesh.interfaces.len();
    let mut connectivity = Vec::with_capacity(9 * mesh.solids.len() + 3 * mesh.interfaces.len());
    let (mut offsets, mut types) = (Vec::with_capacity(n_cells), Vec::with_capacity(n_cells));
    for c in &mesh.solids {
        connectivity.extend_from_slice(&c.nodes);
        offsets.push(connectivity.len());
        types.push(VTK_BIQUADRATIC_QUAD);
    }
    for c in &mesh.interfaces {
        if let [a, m, b] = c.bottom[..] {
            connectivity.extend_from_slice(&[a, b, m]);
            types.push(VTK_QUADRATIC_EDGE);
        } else {
            connectivity.extend_from_slice(&c.bottom);
            types.push(VTK_LINE);
        }
        offsets.push(connectivity.len());
    }
    xml.push_str("      <Cells>\n");
    array(xml, "Int64", "connectivity", 1, connectivity.iter());
    array(xml, "Int64", "offsets", 1, offsets.iter());
    array(xml, "UInt8", "types", 1, types.iter());
    xml.push_str("      </Cells>\n");
}

/// Write a PVD collection at `path`: one data set per entry (time in s, file name relative to
/// the PVD's folder), in the given order.
pub fn write_pvd(path: &Path, entries: &[(f64, String)]) -> Result<()> {
    let mut xml = String::with_capacity(80 * entries.len() + 200);
    xml.push_str("<?xml version=\"1.0\"?>\n");
    xml.push_str("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
    xml.push_str("  <Collection>\n");
    for (i, (time, file)) in entries.iter().enumerate() {
        if !time.is_finite() {
            return Err(Error::invalid(
                format!("{}: entry {i} ({file}): time", path.display()),
                time,
                "a finite time",
            ));
        }
        let _ = writeln!(
            xml,
            "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>",
            Number(*time),
            escape(file)
        );
    }
    xml.push_str("  </Collection>\n</VTKFile>\n");
    write_atomically(path, &xml)
}

/// Lengths, names and values of the caller's fields.
fn check_fields(mesh: &Mesh, fields: &VtuFields) -> Result<()> {
    let (n_points, n_cells) = (mesh.nodes.len(), mesh.solids.len() + mesh.interfaces.len());
    let solids = mesh.solids.iter().map(|c| &c.nodes[..]);
    let faces = mesh.interfaces.iter().map(|c| &c.bottom[..]);
    for (i, nodes) in solids.chain(faces).enumerate() {
        let count_ok = if i < mesh.solids.len() {
            true
        } else {
            (2..=3).contains(&nodes.len())
        };
        if !count_ok || nodes.iter().any(|&v| v >= n_points) {
            return Err(Error::Computation(format!(
                "vtu: cell {i} (solids, then interfaces) has nodes {nodes:?} ({n_points} nodes)"
            )));
        }
    }
    let mut point_names: Vec<String> = mesh.node_sets.keys().map(|n| format!("set:{n}")).collect();
    let builtin = [
        "body",
        "cell_kind",
        "boundary",
        "fibre_angle_deg",
        "ply_axis",
        "interface_normal",
    ];
    let mut cell_names: Vec<String> = builtin.map(String::from).to_vec();
    for (name, v) in &fields.point_vectors {
        let values = v.iter().flatten().copied();
        check_array(
            name,
            "point vector",
            v.len(),
            n_points,
            2,
            values,
            &mut point_names,
        )?;
    }
    for (name, v) in &fields.point_scalars {
        let values = v.iter().copied();
        check_array(
            name,
            "point scalar",
            v.len(),
            n_points,
            1,
            values,
            &mut point_names,
        )?;
    }
    for (name, v) in &fields.cell_scalars {
        let values = v.iter().copied();
        check_array(
            name,
            "cell scalar",
            v.len(),
            n_cells,
            1,
            values,
            &mut cell_names,
        )?;
    }
    Ok(())
}

/// One array of the caller: `len` tuples (`expected` wanted) of `components` finite values, and
/// a name not in `names` (then added to it).
fn check_array(
    name: &str,
    what: &str,
    len: usize,
    expected: usize,
    components: usize,
    mut values: impl Iterator<Item = f64>,
    names: &mut Vec<String>,
) -> Result<()> {
    let field = format!("vtu {what} '{name}'");
    if len != expected {
        let per = if what == "cell scalar" {
            "cell (solids, then interfaces)"
        } else {
            "node"
        };
        return Err(Error::invalid(
            field,
            format!("{len} values"),
            format!("{expected}: one per {per}"),
        ));
    }
    if let Some((i, v)) = values.by_ref().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::invalid(
            format!("{field}[{}]", i / components),
            v,
            "finite values",
        ));
    }
    if names.iter().any(|n| n == name) {
        return Err(Error::invalid(
            field,
            name,
            "a name not used by another array",
        ));
    }
    names.push(name.to_string());
    Ok(())
}

/// One `<DataArray>` of ASCII values (tuples of `components` values each, one `Vector` counts
/// as one tuple), a dozen values to a line.
fn array(
    xml: &mut String,
    ty: &str,
    name: &str,
    components: usize,
    values: impl Iterator<Item = impl Display>,
) {
    let _ = writeln!(
        xml,
        "        <DataArray type=\"{ty}\" Name=\"{}\" NumberOfComponents=\"{components}\" format=\"ascii\">",
        escape(name)
    );
    let per_line = if components == 1 { 12 } else { 4 };
    for (i, v) in values.enumerate() {
        let _ = write!(
            xml,
            "{}{v}",
            if i % per_line == 0 { "          " } else { " " }
        );
        if i % per_line == per_line - 1 {
            xml.push('\n');
        }
    }
    if !xml.ends_with('\n') {
        xml.push('\n');
    }
    xml.push_str("        </DataArray>\n");
}

/// A finite number in its shortest form that reads back exactly, with an exponent when very
/// small or large.
struct Number(f64);

impl Display for Number {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a == 0.0 {
            f.write_str("0")
        } else if (1e-4..1e15).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

/// A 2D vector written as three components (z = 0).
struct Vector([f64; 2]);

impl Display for Vector {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {} 0", Number(self.0[0]), Number(self.0[1]))
    }
}

/// Escape the XML specials of an attribute value.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// Write `text` to a temporary file beside `path`, then rename it over `path`.
fn write_atomically(path: &Path, text: &str) -> Result<()> {
    super::atomic::write_atomic(path, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Body, FrameRule, SolidCell};
    use std::path::PathBuf;

    /// A fresh folder under the system's temporary directory.
    fn temp_dir(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("delam-vtu-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// The 9 nodes of the square [x0, x0 + 2] × [y0, y0 + 1], delam's Q9 order.
    fn q9_nodes(y0: f64) -> Vec<[f64; 2]> {
        crate::element::shape::Q9_IJ
            .iter()
            .map(|&(i, j)| [i as f64, y0 + 0.5 * j as f64])
            .collect()
    }

    /// Two stacked Q9 cells in two bodies (nodes 0–8 and 9–17) and the interface between
    /// them along y = 1, left to right: bottom = lower cell's nodes 3, 6, 2.
    fn two_cells() -> Mesh {
        let mut nodes = q9_nodes(0.0);
        nodes.extend(q9_nodes(1.0));
        let body = |name: &str, angle: f64| Body {
            name: name.into(),
            material: "T300".into(),
            fibre_angle_deg: angle,
        };
        let mut mesh = Mesh {
            nodes,
            solids: vec![
                SolidCell {
                    nodes: std::array::from_fn(|a| a),
                    body: 0,
                    frame: FrameRule::Fixed(0.0),
                },
                SolidCell {
                    nodes: std::array::from_fn(|a| 9 + a),
                    body: 1,
                    frame: FrameRule::Cylindrical([1.0, 0.0]),
                },
            ],
            interfaces: vec![InterfaceCell {
                bottom: vec![3, 6, 2],
                top: vec![9, 13, 10],
                boundary: 0,
                kind: InterfaceKind::Cohesive,
                pre_released: false,
            }],
            bodies: vec![body("lower", 0.0), body("upper", 90.0)],
            ..Mesh::default()
        };
        mesh.node_sets.insert("bottom".into(), vec![0, 1, 4]);
        mesh.check().unwrap();
        mesh
    }

    /// The values of the `DataArray` named `name`.
    fn data_array<'a>(xml: &'a str, name: &str) -> Vec<&'a str> {
        let at = xml
            .find(&format!("Name=\"{name}\""))
            .unwrap_or_else(|| panic!("no array {name}"));
        let start = at + xml[at..].find('>').unwrap() + 1;
        let end = start + xml[start..].find("</DataArray>").unwrap();
        xml[start..end].split_whitespace().collect()
    }

    fn attribute(xml: &str, key: &str) -> String {
        let at = xml.find(&format!("{key}=\"")).unwrap() + key.len() + 2;
        xml[at..at + xml[at..].find('"').unwrap()].to_string()
    }

    #[test]
    fn two_cells_and_an_interface_are_written_as_vtk_cells() {
        let dir = temp_dir("mesh");
        let mesh = two_cells();
        let u: Vec<[f64; 2]> = mesh.nodes.iter().map(|p| [0.0, 1e-3 * p[0]]).collect();
        let fields = VtuFields {
            point_vectors: vec![("displacement".into(), u)],
            point_scalars: vec![("temperature".into(), vec![20.0; 18])],
            cell_scalars: vec![("damage".into(), vec![0.0, 0.0, 0.25])],
        };
        let path = dir.join("mesh.vtu");
        write_mesh_vtu(&path, &mesh, &fields).unwrap();
        let xml = std::fs::read_to_string(&path).unwrap();
        assert!(xml.starts_with("<?xml") && xml.trim_end().ends_with("</VTKFile>"));
        assert_eq!(attribute(&xml, "NumberOfPoints"), "18");
        assert_eq!(attribute(&xml, "NumberOfCells"), "3");
        assert_eq!(data_array(&xml, "types"), ["28", "28", "21"]);
        assert_eq!(data_array(&xml, "offsets"), ["9", "18", "21"]);
        let connectivity = data_array(&xml, "connectivity");
        assert_eq!(connectivity.len(), 21);
        assert_eq!(
            connectivity[9..18],
            ["9", "10", "11", "12", "13", "14", "15", "16", "17"]
        );
        assert_eq!(
            connectivity[18..],
            ["3", "2", "6"],
            "quadratic edge: end, end, mid"
        );
        assert_eq!(data_array(&xml, "Points").len(), 54);
        assert_eq!(
            data_array(&xml, "Points")[51..54],
            ["1", "1.5", "0"],
            "node 17, the upper centre"
        );
        assert_eq!(data_array(&xml, "body"), ["0", "1", "-1"]);
        assert_eq!(data_array(&xml, "cell_kind"), ["0", "0", "1"]);
        assert_eq!(data_array(&xml, "boundary"), ["-1", "-1", "0"]);
        assert_eq!(data_array(&xml, "fibre_angle_deg"), ["0", "90", "0"]);
        // Upper cell: centre (1, 1.5), frame about (1, 0): φ = 90° + 90°, s = (−1, 0).
        let axis: Vec<f64> = data_array(&xml, "ply_axis")
            .iter()
            .map(|v| v.parse().unwrap())
            .collect();
        let expected = [1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        assert!(
            axis.iter()
                .zip(expected)
                .all(|(a, e)| (a - e).abs() < 1e-12),
            "{axis:?}"
        );
        assert_eq!(data_array(&xml, "interface_normal")[6..], ["0", "1", "0"]);
        assert_eq!(data_array(&xml, "damage"), ["0", "0", "0.25"]);
        let set = data_array(&xml, "set:bottom");
        assert_eq!(set.len(), 18);
        assert_eq!(set.iter().filter(|&&f| f == "1").count(), 3);
        assert_eq!((set[0], set[4], set[3]), ("1", "1", "0"));
        let d = data_array(&xml, "displacement");
        assert_eq!(
            (d.len(), d[4], d[5]),
            (54, "0.002", "0"),
            "3 components, z = 0"
        );
        assert!(xml.contains("<PointData Vectors=\"displacement\">"));
        assert_eq!(data_array(&xml, "temperature").len(), 18);
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["mesh.vtu"], "no temporary file left");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn pre_released_tied_and_linear_interfaces() {
        let dir = temp_dir("kinds");
        let mut mesh = two_cells();
        let mut linear = mesh.interfaces[0].clone();
        (linear.bottom, linear.top) = (vec![3, 2], vec![9, 10]);
        linear.kind = InterfaceKind::Tied;
        let mut crack = mesh.interfaces[0].clone();
        crack.pre_released = true;
        mesh.interfaces.extend([linear, crack]);
        let path = dir.join("kinds.vtu");
        write_mesh_vtu(&path, &mesh, &VtuFields::default()).unwrap();
        let xml = std::fs::read_to_string(&path).unwrap();
        assert_eq!(data_array(&xml, "types"), ["28", "28", "21", "3", "21"]);
        assert_eq!(data_array(&xml, "offsets"), ["9", "18", "21", "23", "26"]);
        assert_eq!(data_array(&xml, "cell_kind"), ["0", "0", "1", "2", "3"]);
        assert!(xml.contains("<PointData>"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn bad_fields_are_rejected_naming_the_array() {
        let dir = temp_dir("bad");
        let mesh = two_cells();
        let path = dir.join("bad.vtu");
        let cells = |v: Vec<f64>| VtuFields {
            cell_scalars: vec![("damage".into(), v)],
            ..VtuFields::default()
        };
        let e = write_mesh_vtu(&path, &mesh, &cells(vec![0.0; 2]))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("vtu cell scalar 'damage' = 2 values: 3: one per cell"),
            "{e}"
        );
        let e = write_mesh_vtu(&path, &mesh, &cells(vec![0.0, f64::NAN, 0.0]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("'damage'[1] = NaN: finite values"), "{e}");
        let e = write_mesh_vtu(
            &path,
            &mesh,
            &VtuFields {
                cell_scalars: vec![("body".into(), vec![0.0; 3])],
                ..VtuFields::default()
            },
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("a name not used by another array"), "{e}");
        let e = write_mesh_vtu(
            &path,
            &mesh,
            &VtuFields {
                point_vectors: vec![("velocity".into(), vec![[0.0; 2]; 17])],
                ..VtuFields::default()
            },
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("vtu point vector 'velocity' = 17 values: 18: one per node"),
            "{e}"
        );
        assert!(!path.exists());
        let mut broken = mesh.clone();
        broken.interfaces[0].bottom = vec![3];
        let e = write_mesh_vtu(&path, &broken, &VtuFields::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("cell 2 (solids, then interfaces) has nodes [3]"),
            "{e}"
        );
        let e =
            write_mesh_vtu(&dir.join("no/such/dir.vtu"), &mesh, &VtuFields::default()).unwrap_err();
        assert!(
            e.to_string().contains("cannot write") && e.to_string().contains("dir.vtu"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn pvd_lists_the_snapshots_and_is_replaced_whole() {
        let dir = temp_dir("pvd");
        let path = dir.join("run.pvd");
        write_pvd(&path, &[(0.0, "run_0000.vtu".into())]).unwrap();
        let entries = vec![
            (0.0, "run_0000.vtu".to_string()),
            (2.5e-6, "run_0001.vtu".into()),
            (5e-6, "a&b.vtu".into()),
        ];
        write_pvd(&path, &entries).unwrap();
        let xml = std::fs::read_to_string(&path).unwrap();
        assert!(xml.contains("<VTKFile type=\"Collection\""));
        let sets: Vec<&str> = xml.lines().filter(|l| l.contains("<DataSet")).collect();
        assert_eq!(sets.len(), 3);
        assert!(
            sets[1].contains("timestep=\"2.5e-6\"") && sets[1].contains("file=\"run_0001.vtu\""),
            "{}",
            sets[1]
        );
        assert!(sets[2].contains("file=\"a&amp;b.vtu\""));
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            1,
            "no temporary file left"
        );
        let e = write_pvd(&path, &[(f64::INFINITY, "x.vtu".into())])
            .unwrap_err()
            .to_string();
        assert!(e.contains("entry 0 (x.vtu): time = inf"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
