//! Geometry generators: the curved bend, the straight beam and the delamination specimens
//! (DCB, ENF, MMB), each a [`Strip`] plus named node sets and directions for loads.

use std::collections::BTreeMap;
use std::f64::consts::PI;

use super::layup::{group_plies, parse_layup};
use super::schema::{
    AlphaReading, BeamEnds, BendLoadDirection, BendLoading, BodySplit, Geometry, Laminate,
    RefineZone, SpecimenGeometry, Support,
};
use crate::mesh::strip::{Segment, Strip, StripCrack, StripLayer, StripSegment};
use crate::mesh::{Body, Mesh};
use crate::{Error, Result};

/// A generated mesh and what loads can refer to.
#[derive(Debug, Clone)]
pub struct Generated {
    /// The mesh, with named node and edge sets.
    pub mesh: Mesh,
    /// Named unit directions (e.g. `bend-load`).
    pub directions: BTreeMap<String, [f64; 2]>,
    /// Supports the generator implies (e.g. a beam's clamped ends).
    pub supports: Vec<Support>,
}

/// Bodies of a laminate, bottom to top.
pub fn layers(laminate: &Laminate) -> Result<Vec<StripLayer>> {
    let plies = parse_layup("laminate.layup", &laminate.layup)?;
    let t = laminate.ply_thickness;
    if !(t > 0.0 && t.is_finite()) {
        return Err(Error::invalid(
            "laminate.ply_thickness",
            t,
            "a positive thickness in mm",
        ));
    }
    if laminate.elements_per_body == 0 {
        return Err(Error::invalid(
            "laminate.elements_per_body",
            0,
            "at least 1 element through each body",
        ));
    }
    let groups: Vec<(f64, usize)> = match laminate.bodies {
        BodySplit::Ply => plies.iter().map(|&a| (a, 1)).collect(),
        BodySplit::Group => group_plies(&plies)
            .iter()
            .map(|g| (g.angle_deg, g.plies))
            .collect(),
    };
    Ok(groups
        .iter()
        .enumerate()
        .map(|(i, &(angle, n))| StripLayer {
            body: Body {
                name: format!("body-{i}"),
                material: laminate.material.clone(),
                fibre_angle_deg: angle,
            },
            thickness: n as f64 * t,
            elements: laminate.elements_per_body,
        })
        .collect())
}

fn positive(field: &str, v: f64) -> Result<()> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(field, v, "a positive finite value"))
    }
}

fn count(field: &str, n: usize) -> Result<()> {
    if n > 0 {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            0,
            "at least 1 element (a zero mesh density)",
        ))
    }
}

/// Split a straight length into segments at the given stations, with elements in
/// proportion to length (at least one each).
fn straight_segments(length: f64, elements: usize, stations: &[f64]) -> Vec<StripSegment> {
    refined_segments(length, elements, stations, None)
}

/// [`straight_segments`] with the segments inside `zone` meshed with elements of at most its
/// `element` length (the zone's ends are stations).
fn refined_segments(
    length: f64,
    elements: usize,
    stations: &[f64],
    zone: Option<RefineZone>,
) -> Vec<StripSegment> {
    let mut stations = stations.to_vec();
    stations.extend(zone.iter().flat_map(|z| [z.from, z.to]));
    let mut cuts: Vec<f64> = stations
        .iter()
        .copied()
        .filter(|&s| s > 1e-9 * length && s < length * (1.0 - 1e-9))
        .collect();
    cuts.push(0.0);
    cuts.push(length);
    cuts.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-9 * length);
    cuts.windows(2)
        .map(|w| {
            let l = w[1] - w[0];
            let mid = 0.5 * (w[0] + w[1]);
            let base = ((elements as f64 * l / length).round() as usize).max(1);
            let elements = match zone {
                Some(z) if mid > z.from && mid < z.to => base.max((l / z.element).ceil() as usize),
                _ => base,
            };
            StripSegment {
                segment: Segment::Line { length: l },
                elements,
                tied: false,
            }
        })
        .collect()
}

/// Check a specimen's `refine` zone against its length.
fn check_zone(zone: &RefineZone, length: f64) -> Result<()> {
    positive("geometry.refine.element", zone.element)?;
    if !(zone.from >= 0.0 && zone.from < zone.to && zone.to <= length) {
        return Err(Error::invalid(
            "geometry.refine",
            format!("from = {}, to = {}", zone.from, zone.to),
            format!("a zone inside the specimen, 0 ≤ from < to ≤ {length} mm"),
        ));
    }
    if zone.element > zone.to - zone.from {
        return Err(Error::invalid(
            "geometry.refine.element",
            zone.element,
            format!("at most the zone's length, {} mm", zone.to - zone.from),
        ));
    }
    Ok(())
}

/// Build the mesh of a generator geometry.
pub fn generate(geometry: &Geometry, laminate: Option<&Laminate>) -> Result<Generated> {
    let need = || {
        laminate.ok_or_else(|| {
            Error::invalid(
                "laminate",
                "missing",
                "a [laminate] table for a generated geometry",
            )
        })
    };
    let mut directions = BTreeMap::new();
    let mut supports = Vec::new();
    let mesh = match geometry {
        Geometry::Bend {
            inner_radius,
            angle_deg,
            alpha_is,
            leg_length,
            elements_arc,
            elements_leg,
            tied_legs,
            loading,
            load_direction,
        } => {
            positive("geometry.inner_radius", *inner_radius)?;
            positive("geometry.leg_length", *leg_length)?;
            count("geometry.elements_arc", *elements_arc)?;
            count("geometry.elements_leg", *elements_leg)?;
            if !(*angle_deg > 0.0 && *angle_deg < 180.0) {
                return Err(Error::invalid(
                    "geometry.angle_deg",
                    angle_deg,
                    "a bend angle strictly between 0 and 180 degrees",
                ));
            }
            let turn = match alpha_is {
                AlphaReading::BetweenLegs => PI - angle_deg.to_radians(),
                AlphaReading::ArcSpan => angle_deg.to_radians(),
            };
            // The base curve is the inner surface: the arc turns right (centre below it).
            let leg = |tied| StripSegment {
                segment: Segment::Line {
                    length: *leg_length,
                },
                elements: *elements_leg,
                tied,
            };
            let strip = Strip {
                origin: [0.0, 0.0],
                direction: 0.0,
                segments: vec![
                    leg(*tied_legs),
                    StripSegment {
                        segment: Segment::Arc {
                            radius: *inner_radius,
                            angle: -turn,
                        },
                        elements: *elements_arc,
                        tied: false,
                    },
                    leg(*tied_legs),
                ],
                layers: layers(need()?)?,
                cracks: vec![],
            };
            let mut mesh = strip.mesh()?;
            let end_dir = -turn;
            let outward_normal = [-end_dir.sin(), end_dir.cos()];
            let sign = if *loading == BendLoading::Outward {
                1.0
            } else {
                -1.0
            };
            let d = match load_direction {
                BendLoadDirection::PerpendicularToLeg => outward_normal,
                BendLoadDirection::ParallelToClampedLeg => {
                    // ±x, the sense that opens the bend for outward loading.
                    [if outward_normal[0] >= 0.0 { 1.0 } else { -1.0 }, 0.0]
                }
            };
            directions.insert("bend-load".to_string(), [sign * d[0], sign * d[1]]);
            alias(&mut mesh, "start", "clamped");
            alias(&mut mesh, "end", "load");
            mesh
        }
        Geometry::Beam {
            length,
            elements,
            ends,
            cracks,
            impact_at,
        } => {
            positive("geometry.length", *length)?;
            count("geometry.elements", *elements)?;
            let mut stations: Vec<f64> = cracks.iter().flat_map(|c| [c.from, c.to]).collect();
            if let Some(x) = impact_at {
                if !(*x >= 0.0 && *x <= *length) {
                    return Err(Error::invalid(
                        "geometry.impact_at",
                        x,
                        format!("a position on the beam, 0 to {length} mm"),
                    ));
                }
                stations.push(*x);
            }
            let strip = Strip {
                origin: [0.0, 0.0],
                direction: 0.0,
                segments: straight_segments(*length, *elements, &stations),
                layers: layers(need()?)?,
                cracks: cracks
                    .iter()
                    .map(|c| StripCrack {
                        boundary: c.interface,
                        from: c.from,
                        to: c.to,
                    })
                    .collect(),
            };
            let mut mesh = strip.mesh()?;
            alias(&mut mesh, "start", "left");
            alias(&mut mesh, "end", "right");
            if let Some(x) = impact_at {
                let n = nearest(&mesh, "top", [*x, strip.thickness()]);
                mesh.node_sets.insert("impact".into(), vec![n]);
            }
            match ends {
                BeamEnds::Clamped => {
                    supports.push(Support {
                        set: "left".into(),
                        fix: vec!["x".into(), "y".into()],
                    });
                    supports.push(Support {
                        set: "right".into(),
                        fix: vec!["x".into(), "y".into()],
                    });
                }
                BeamEnds::SimplySupported => {
                    supports.push(Support {
                        set: "start-bottom".into(),
                        fix: vec!["x".into(), "y".into()],
                    });
                    supports.push(Support {
                        set: "end-bottom".into(),
                        fix: vec!["y".into()],
                    });
                }
                BeamEnds::Free => {}
            }
            directions.insert("down".into(), [0.0, -1.0]);
            directions.insert("up".into(), [0.0, 1.0]);
            mesh
        }
        Geometry::Dcb(s) => specimen("dcb", s, need()?, &mut directions)?,
        Geometry::Enf(s) => specimen("enf", s, need()?, &mut directions)?,
        Geometry::Mmb(s) => specimen("mmb", s, need()?, &mut directions)?,
        Geometry::Gmsh { .. } => {
            return Err(Error::invalid(
                "geometry.kind",
                "gmsh",
                "a generator here; Gmsh files are read by the case loader",
            ));
        }
    };
    Ok(Generated {
        mesh,
        directions,
        supports,
    })
}

/// DCB / ENF / MMB: a straight laminate with a mid-plane crack from x = 0 to a₀.
///
/// Sets: DCB — `load-upper` (x = 0, top), `load-lower` (x = 0, bottom), `clamped` (far end);
/// ENF — `support-left`, `support-right` (bottom, x = ℓ/2 ∓ L), `load-centre` (top, x = ℓ/2);
/// MMB — the ENF sets plus `load-upper` (x = 0, top) where the lever's end load acts.
fn specimen(
    kind: &str,
    s: &SpecimenGeometry,
    laminate: &Laminate,
    directions: &mut BTreeMap<String, [f64; 2]>,
) -> Result<Mesh> {
    positive("geometry.length", s.length)?;
    let elements = s.elements.ok_or_else(|| {
        Error::invalid(
            "geometry.elements",
            "missing",
            "a number of elements (derived from the cohesive zone when a case is read)",
        )
    })?;
    count("geometry.elements", elements)?;
    if !(s.crack_length > 0.0 && s.crack_length < s.length) {
        return Err(Error::invalid(
            "geometry.crack_length",
            s.crack_length,
            format!("a crack inside the specimen, 0 < a₀ < {}", s.length),
        ));
    }
    let layers = layers(laminate)?;
    if layers.len() < 2 || layers.len() % 2 != 0 {
        return Err(Error::invalid(
            "laminate.layup",
            &laminate.layup,
            "an even number of bodies (the crack is at the mid-plane)",
        ));
    }
    let mut stations = vec![s.crack_length];
    let centre = s.length / 2.0;
    let half = if kind == "dcb" {
        if s.half_span.is_some() || s.lever_length.is_some() {
            return Err(Error::invalid(
                "geometry.half_span",
                "given",
                "no span or lever for a DCB",
            ));
        }
        0.0
    } else {
        let l = s.half_span.ok_or_else(|| {
            Error::invalid(
                "geometry.half_span",
                "missing",
                "the half span L (mm) of the ENF/MMB fixture",
            )
        })?;
        if !(l > 0.0 && l <= centre) || s.crack_length <= centre - l {
            return Err(Error::invalid(
                "geometry.half_span",
                l,
                format!("0 < L ≤ {centre} with the crack tip inside the span"),
            ));
        }
        if kind == "mmb" {
            positive("geometry.lever_length", s.lever_length.unwrap_or(f64::NAN))?;
        } else if s.lever_length.is_some() {
            return Err(Error::invalid(
                "geometry.lever_length",
                "given",
                "a lever only for the MMB",
            ));
        }
        stations.extend([centre - l, centre, centre + l]);
        l
    };
    let thickness: f64 = layers.iter().map(|l| l.thickness).sum();
    if let Some(zone) = &s.refine {
        check_zone(zone, s.length)?;
    }
    let strip = Strip {
        origin: [0.0, 0.0],
        direction: 0.0,
        segments: refined_segments(s.length, elements, &stations, s.refine),
        cracks: vec![StripCrack {
            boundary: layers.len() / 2 - 1,
            from: 0.0,
            to: s.crack_length,
        }],
        layers,
    };
    let mut mesh = strip.mesh()?;
    directions.insert("up".into(), [0.0, 1.0]);
    directions.insert("down".into(), [0.0, -1.0]);
    if kind == "dcb" {
        alias(&mut mesh, "start-top", "load-upper");
        alias(&mut mesh, "start-bottom", "load-lower");
        alias(&mut mesh, "end", "clamped");
    } else {
        let l = nearest(&mesh, "bottom", [centre - half, 0.0]);
        let r = nearest(&mesh, "bottom", [centre + half, 0.0]);
        let c = nearest(&mesh, "top", [centre, thickness]);
        mesh.node_sets.insert("support-left".into(), vec![l]);
        mesh.node_sets.insert("support-right".into(), vec![r]);
        mesh.node_sets.insert("load-centre".into(), vec![c]);
        if kind == "mmb" {
            alias(&mut mesh, "start-top", "load-upper");
        }
    }
    Ok(mesh)
}

/// Copy node and edge set `from` to the name `to`.
fn alias(mesh: &mut Mesh, from: &str, to: &str) {
    if let Some(v) = mesh.node_sets.get(from).cloned() {
        mesh.node_sets.insert(to.into(), v);
    }
    if let Some(v) = mesh.edge_sets.get(from).cloned() {
        mesh.edge_sets.insert(to.into(), v);
    }
}

/// The node of set `set` nearest to `p`.
pub fn nearest(mesh: &Mesh, set: &str, p: [f64; 2]) -> usize {
    let d = |n: usize| (mesh.nodes[n][0] - p[0]).hypot(mesh.nodes[n][1] - p[1]);
    mesh.node_sets[set]
        .iter()
        .copied()
        .min_by(|&a, &b| d(a).partial_cmp(&d(b)).expect("finite"))
        .expect("non-empty set")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The x positions of the bottom face's nodes of a two-ply DCB with `extra` geometry keys.
    fn bottom_x(extra: &str) -> Result<Vec<f64>> {
        let geometry: Geometry = toml::from_str(&format!(
            "kind = \"dcb\"\nlength = 100.0\ncrack_length = 30.0\nelements = 50\n{extra}"
        ))
        .unwrap();
        let laminate: Laminate = toml::from_str(
            "layup = \"[0_2]\"\nmaterial = \"m\"\nply_thickness = 1.5\nbodies = \"ply\"",
        )
        .unwrap();
        let mesh = generate(&geometry, Some(&laminate))?.mesh;
        let mut x: Vec<f64> = mesh.node_sets["bottom"]
            .iter()
            .map(|&n| mesh.nodes[n][0])
            .collect();
        x.sort_by(|a, b| a.partial_cmp(b).unwrap());
        Ok(x)
    }

    /// A `refine` zone meshes its span with elements of at most `element` (Q9: nodes at half
    /// the element length) and leaves the 2 mm elements of `elements = 50` elsewhere; a zone
    /// outside the specimen or an element longer than the zone is refused, naming the key.
    #[test]
    fn refine_zone_sets_the_element_size_over_its_span() {
        let x = bottom_x("refine = { from = 28.0, to = 40.0, element = 0.5 }").unwrap();
        let spacing = |a: f64, b: f64| {
            x.windows(2)
                .filter(|w| w[0] >= a - 1e-9 && w[1] <= b + 1e-9)
                .map(|w| w[1] - w[0])
                .fold((f64::INFINITY, 0.0f64), |(lo, hi), d| {
                    (lo.min(d), hi.max(d))
                })
        };
        let (lo, hi) = spacing(28.0, 40.0);
        assert!(
            (lo - 0.25).abs() < 1e-9 && (hi - 0.25).abs() < 1e-9,
            "{lo} … {hi}"
        );
        let (lo, hi) = spacing(40.0, 100.0);
        assert!(
            (lo - 1.0).abs() < 1e-9 && (hi - 1.0).abs() < 1e-9,
            "{lo} … {hi}"
        );
        // 24 zone elements and 14 + 30 outside it: 2 × 68 + 1 nodes.
        assert_eq!(x.len(), 2 * (14 + 24 + 30) + 1);
        assert_eq!(bottom_x("").unwrap().len(), 2 * 50 + 1);
        for (extra, field) in [
            (
                "refine = { from = 90.0, to = 110.0, element = 0.5 }",
                "geometry.refine",
            ),
            (
                "refine = { from = 40.0, to = 30.0, element = 0.5 }",
                "geometry.refine",
            ),
            (
                "refine = { from = 28.0, to = 30.0, element = 3.0 }",
                "geometry.refine.element",
            ),
            (
                "refine = { from = 28.0, to = 30.0, element = 0.0 }",
                "geometry.refine.element",
            ),
        ] {
            let e = bottom_x(extra).unwrap_err().to_string();
            assert!(e.contains(field), "{extra}: {e}");
        }
    }
}
