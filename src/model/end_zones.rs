//! Where the in-plane failure criterion is evaluated: every solid element except those within
//! one laminate thickness H of a node that carries a support or a concentrated load.
//!
//! Why. A boundary condition applied to nodes is an idealisation whose local stresses are not
//! the structure's: the clamped section of a bend, fixed in x and y, stops the plies' Poisson
//! contraction and has singular stresses at its corners; a point force or support is singular
//! under it. With the ply stresses recovered at the nodes ([`crate::element::recovery`]), those
//! values decide the first in-plane failure of a bend at R/H = 4 and fall with every mesh
//! refinement (docs/verification.md §2.4: at the clamp corner the in-plane load drops by 5–7 %
//! per halving of h, without a limit). By Saint-Venant's principle a statically equivalent
//! change of the end condition disturbs the stresses only near it, so the criterion is not
//! evaluated within
//!
//! ```text
//! |x_node − x_bc| < H   for any node of the element and any supported or loaded node
//! ```
//!
//! and the failure reported is the structure's away from its supports and load points. H is
//! the largest extent of a support's or a load's node set — the clamped or loaded section of a
//! strip spans the laminate's thickness there — or, where every such set is a point (the
//! supports and load of a flexure specimen), [`laminate_thickness`]. The delamination index
//! is evaluated everywhere.

use crate::mesh::Mesh;
use crate::model::LoadSet;

/// Laminate thickness H of a mesh: the distance between the nodes of the `start-bottom` and
/// `start-top` sets if the generator made them, else the mesh's extent in y.
pub fn laminate_thickness(mesh: &Mesh) -> f64 {
    let sets = &mesh.node_sets;
    if let (Some(b), Some(t)) = (sets.get("start-bottom"), sets.get("start-top")) {
        let (p, q) = (mesh.nodes[b[0]], mesh.nodes[t[0]]);
        return (p[0] - q[0]).hypot(p[1] - q[1]);
    }
    let ys = mesh.nodes.iter().map(|p| p[1]);
    ys.clone().fold(f64::NEG_INFINITY, f64::max) - ys.fold(f64::INFINITY, f64::min)
}

/// The zones' radius H: the largest bounding-box diagonal of the named node sets (the
/// supports' and loads' sets), or [`laminate_thickness`] where that is zero.
pub fn zone_radius<'a>(mesh: &Mesh, sets: impl IntoIterator<Item = &'a str>) -> f64 {
    let mut radius = 0.0f64;
    for name in sets {
        let Some(nodes) = mesh.node_sets.get(name) else {
            continue;
        };
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for &n in nodes {
            for r in 0..2 {
                lo[r] = lo[r].min(mesh.nodes[n][r]);
                hi[r] = hi[r].max(mesh.nodes[n][r]);
            }
        }
        if lo[0] <= hi[0] {
            radius = radius.max((hi[0] - lo[0]).hypot(hi[1] - lo[1]));
        }
    }
    if radius > 0.0 {
        radius
    } else {
        laminate_thickness(mesh)
    }
}

/// One flag per solid of `mesh`: true where the in-plane criterion is evaluated, i.e. no node
/// of the element lies within `radius` of a node with a prescribed DOF or a nodal force.
pub fn in_plane_evaluated(mesh: &Mesh, loads: &LoadSet, radius: f64) -> Vec<bool> {
    let mut marked: Vec<usize> = loads
        .prescribed
        .iter()
        .map(|p| p.dof / 2)
        .chain(loads.forces.iter().map(|f| f.dof / 2))
        .filter(|&n| n < mesh.nodes.len())
        .collect();
    marked.sort_unstable();
    marked.dedup();
    let points: Vec<[f64; 2]> = marked.iter().map(|&n| mesh.nodes[n]).collect();
    mesh.solids
        .iter()
        .map(|c| {
            !c.nodes.iter().any(|&n| {
                let x = mesh.nodes[n];
                points
                    .iter()
                    .any(|p| (x[0] - p[0]).hypot(x[1] - p[1]) < radius)
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::case::Case;
    use crate::model::Model;

    /// The shipped 90°, R/H = 1 bend (H = 1 mm; clamped section x = 0, 0 ≤ y ≤ 1; loaded end
    /// section y = −5, 5 ≤ x ≤ 6): an element is skipped if a node lies within 1 mm of the
    /// clamp's or the load's nodes. Margins of 0.01 mm either side of the radius, because the
    /// marked nodes are discrete (spacing 0.0625 mm) while the test's bounds are lines.
    #[test]
    fn bend_skips_one_thickness_at_the_clamp_and_at_the_load() {
        let case = Case::load(Path::new("cases/chang-springer/bend-a90-rh1-out.toml")).unwrap();
        let model = Model::build(&case).unwrap();
        assert!((laminate_thickness(&model.mesh) - 1.0).abs() < 1e-12);
        // The clamped and the loaded section both span H = 1 mm.
        assert!((zone_radius(&model.mesh, ["start", "end"]) - 1.0).abs() < 1e-12);
        let (mut skipped, mut kept) = (0, 0);
        for (c, &evaluated) in model.mesh.solids.iter().zip(&model.in_plane_evaluated) {
            let x = c.nodes.map(|n| model.mesh.nodes[n]);
            let near = x.iter().any(|p| p[0] < 0.99 || p[1] < -4.01);
            let far = x.iter().all(|p| p[0] > 1.01 && p[1] > -3.99);
            if near {
                assert!(!evaluated, "{x:?}");
                skipped += 1;
            }
            if far {
                assert!(evaluated, "{x:?}");
                kept += 1;
            }
        }
        // 4 of the 16 elements of each 4 mm leg lie within 1 mm of its end, through 8 plies.
        assert_eq!(skipped, 2 * 4 * 8, "skipped {skipped}");
        assert!(kept > 0);
    }
}
