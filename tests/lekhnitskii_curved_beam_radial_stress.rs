//! The radial (interlaminar normal) stress of a curved laminate under a pure moment against
//! Lekhnitskii's anisotropic closed form, the one ASTM D6415 uses for the curved-beam test.
//!
//! **Reference.** S. G. Lekhnitskii, *Anisotropic Plates* (1968), §§ 31–33, and *Theory of
//! Elasticity of an Anisotropic Body* (1981), pp. 66–78; ASTM D6415/D6415M, Appendix X1; the
//! isotropic limit is Golovin's solution (Timoshenko & Goodier 1970, §29). The closed form and
//! its own checks live in `delam::analytical::curved_beam` (equations in its doc comment).
//!
//! ```text
//!   clamped (u = 0)
//!   |=================.              clamped leg, L = 4H, 0 ≤ y ≤ 1
//!   |===============.   `.           arc: centre (4, −1), r_i = R = 1, r_o = 2 mm, 90°
//!                    `.   \   ↙ 45°  the section compared: σ_r(r) at the Gauss points
//!                      |   |         nearest the 45° ray against Lekhnitskii's σ_r(r)
//!                      |   |         loaded leg, L = 4H, 5 ≤ x ≤ 6
//!                      |___|
//!                     −P   +P        a couple on the end section: M = P × lever > 0 opens
//!                                    the bend (radial tension)
//! ```
//!
//! **Model.** `cases/verification/curved-beam-moment.toml`: the Table 2 bend a90-rh1
//! (R = H = 1 mm, 90° arc, legs 4H, W = 1 mm), [0_8] T300/1034-C at the shipped cases' mesh
//! density (24 elements along the arc, 16 per leg, 8 through the thickness), one body
//! (`bodies = "group"`: no interface perturbs the element), plane stress (Lekhnitskii's
//! setting: κ = √(E1/E3) = 3.588 for 0° plies), linear kinematics (the closed form is a
//! small-displacement solution; with linear kinematics the comparison is independent of the
//! load's size; total-Lagrangian kinematics would add geometric stiffening and turn the dead
//! couple on a rotating end into something slightly different from a pure moment). The couple: +P along
//! +y on the nodes of the outer half of the end section, −P on the inner half; the test
//! computes M = Σ (x F_y − y F_x) from the resolved nodal forces and checks ΣF = 0.
//! Supports: the clamped leg's start section fixed in x and y.
//!
//! **Checked** (measured values in `docs/verification.md` §3, "Curved beam under a pure moment").
//! 1. *The bend at the cases' density* — at the 45° section (the Gauss rays at 45° ± 0.42°,
//!    3 points per element through the thickness) the largest σ_r is within 2 % of the
//!    closed-form maximum (the issue's tolerance; measured +1.76 %). Over the refinements
//!    ×1, ×2, ×4 (all directions) the peak error and the largest pointwise error
//!    |σ_r,FE − σ_r(r)| / σ_r,max both decrease. The section carries the applied moment, with
//!    an error of the 3-point Gauss rule on the FE hoop stress, −W∫σ_θ r dr vs M, that must
//!    fall at least 2.5× per halving of h (it is a discretisation error: measured 1.2 %,
//!    0.30 %, 0.075 %, i.e. h²); there is no shear (|τ_rθ| ≤ 0.2 % of σ_r,max: 45° is a
//!    symmetry section). Saint-Venant: doubling both legs changes σ_r at 45° by less than
//!    0.05 % of σ_r,max (measured 1e-5), so the legs are long enough for the clamp and the
//!    load introduction to have died out. What no leg length removes is the disturbance of
//!    the arc–leg junctions (the curved beam's σ_r must fall to the straight leg's zero): on
//!    the refined meshes σ_r,max at 45° tends to about +1.2 % above Lekhnitskii's, because
//!    self-equilibrated disturbances decay slowly in a strongly orthotropic strip (their decay
//!    length grows like H √(E1/G13)). Check 2 shows that the 1.2 % is the problem's, not the
//!    element's.
//! 2. *The exact boundary-value problem* — the same arc without junctions (legs of 10⁻⁶ mm:
//!    the generator needs legs; a 1 μm straight piece still disturbs the arc's ends by 0.6 %,
//!    10⁻⁵ mm and less by nothing measurable), loaded by Lekhnitskii's own end traction
//!    t = σ_θ(r) (consistent nodal forces, 5-point Gauss per quadratic edge) and supported as
//!    the closed form's symmetry section (u_x = 0 on the start section, u_y = 0 at its inner
//!    corner). Its continuum solution *is* the closed form, so the FE error over every Gauss
//!    point of the arc must go to zero: it must fall at least 2.5× per halving of h (Q9
//!    Gauss-point stresses converge as h², 4×; measured 3.3× and 3.6×; a first-order or
//!    locking element gives 2× or less) and be below 0.5 % of σ_r,max on the finest mesh
//!    (measured 0.20 %).
//! 3. *Ply by ply* — [0_8] as eight bodies joined by bonded cohesive interfaces with
//!    α = 50 E3/t: σ_r,max at 45° within 2 % of the closed form, and σ_r/M within 0.2 % of
//!    σ_r,max/M of the single body at every Gauss point of the section (an interface adds
//!    1/50 of a ply's through-thickness compliance; measured 0.05 %).
//! 4. *Plane strain* — the same closed form with the plane-strain reduced compliances,
//!    κ′ = √(a′_rr/a′_θθ), a′_rr = (1 − ν23²)/E3 (E2 = E3), a′_θθ = (1 − ν12² E2/E1)/E1,
//!    κ′ = 3.435: σ_r,max at 45° within 2 % (measured +1.50 %; against the plane-stress κ it
//!    is +1.76 %, so the peak alone cannot tell the two sections apart). What tells them
//!    apart: at every arc Gauss point, the plane-strain run equals a plane-stress run whose
//!    constants are the plane-strain reduction done by hand in the test (1/E1 = a′_11,
//!    1/E3 = a′_33, ν13 = −a′_13 E1), to 1e-10 of max |σ_θ| (measured 1.5e-11), and differs
//!    from the plane-stress run with the original constants by at least 4e-3 (measured 8.8e-3).
//!    A plane-strain section that used the plane-stress constants fails both.
//! 5. The shipped case runs through `delam run`'s entry point (`quasi_static::run`) and
//!    writes its summary and CSV.
//! 6. *R/H = 4* (issue 14 item 5) — the same bend re-dimensioned to r_i = 4, r_o = 5 mm at the
//!    Table 2 rh4 cells' density: σ_r,max at 45° within 0.3 % of Lekhnitskii on three meshes
//!    (measured −0.007, +0.083, −0.005 %: the junctions, 3.5 H of arc away, leave under 0.1 %),
//!    the pointwise error h² (0.96, 0.25, 0.063 %).
//! 7. *ASTM D6415* (issue 14 item 5) — a D6415-type specimen (r_i = 6.4 mm, t = 6 mm, w = 25 mm)
//!    under a pure couple: the standard's thin-beam formula σ_r = 3·CBS/(2t√(r_i r_o)) beside
//!    Lekhnitskii (+1.88 %) and delam (delam +1.67 % above Lekhnitskii, so within 0.2–0.6 % of
//!    the formula, by a coincidence of the two effects).
//!
//! **Tolerances.** 2 % on σ_r,max is the issue's. The rates (≥ 2.5× per halving) sit between
//! first order (2×) and the Q9's second order (4×). The 0.2 % on τ_rθ and on the ply-by-ply
//! difference and the 0.05 % on the leg length are a tenth or less of the 2 % budget: a
//! disturbance that size would be worth knowing about; the measured values are 10–40× below.
use std::path::Path;

use delam::analytical::curved_beam::CurvedBeam;
use delam::case::Case;
use delam::case::schema::{
    Amplitude, BodySplit, Direction, Driver, Geometry, Load, LoadKind, SetSelector, Support,
};
use delam::driver::quasi_static::{QuasiStatic, run};
use delam::kernel::Kernel;
use delam::material::SectionModel;
use delam::mesh::FrameRule;
use delam::model::Model;

const CASE: &str = "cases/verification/curved-beam-moment.toml";
/// Inner and outer radius and width of the shipped case (mm).
const RI: f64 = 1.0;
const RO: f64 = 2.0;
const W: f64 = 1.0;

/// A Gauss point of an arc element: polar coordinates about the arc's centre and the
/// material-frame stresses (σ_nn = σ_r, σ_ss = σ_θ, τ_sn = τ_rθ up to sign).
#[derive(Debug, Clone, Copy)]
struct Point {
    r: f64,
    angle_deg: f64,
    radial: f64,
    hoop: f64,
    shear: f64,
}

/// A solved model: the applied moment and the stresses at every arc Gauss point.
struct Solved {
    moment: f64,
    points: Vec<Point>,
}

fn load() -> Case {
    Case::load(Path::new(CASE)).unwrap()
}

/// The applied moment about the origin of the resolved nodal forces (N·mm); asserts ΣF = 0.
fn applied_moment(model: &Model) -> f64 {
    let (mut fx, mut fy, mut m, mut scale) = (0.0, 0.0, 0.0, 0.0f64);
    for f in &model.loads.forces {
        let p = model.mesh.nodes[f.dof / 2];
        scale = scale.max(f.value.abs());
        if f.dof % 2 == 0 {
            fx += f.value;
            m -= p[1] * f.value;
        } else {
            fy += f.value;
            m += p[0] * f.value;
        }
    }
    assert!(
        fx.hypot(fy) <= 1e-9 * scale,
        "the load is not a pure couple: net force ({fx:e}, {fy:e}) N"
    );
    m
}

fn solve(case: &Case) -> Solved {
    let mut model = Model::build(case).unwrap();
    let moment = applied_moment(&model);
    let Some(Driver::QuasiStatic(settings)) = case.file.driver.clone() else {
        panic!("the case has a quasi-static driver");
    };
    let solution = QuasiStatic::new(&mut model, settings)
        .unwrap()
        .solve(|_| Ok(()))
        .unwrap();
    let u = solution.displacement;
    let mut points = Vec::new();
    for (cell, solid) in model.mesh.solids.iter().zip(&model.solids) {
        let FrameRule::Cylindrical(c) = cell.frame else {
            continue;
        };
        let ue: Vec<f64> = solid
            .nodes()
            .iter()
            .flat_map(|&n| [u[2 * n], u[2 * n + 1]])
            .collect();
        for p in solid.stresses(&ue).unwrap() {
            let (dx, dy) = (p.position[0] - c[0], p.position[1] - c[1]);
            points.push(Point {
                r: dx.hypot(dy),
                angle_deg: dy.atan2(dx).to_degrees(),
                radial: p.through_thickness,
                hoop: p.along_ply,
                shear: p.interlaminar_shear,
            });
        }
    }
    Solved { moment, points }
}

/// The Gauss points on the ray(s) nearest to the polar angle `target` (two rays, one either
/// side, when an element boundary lies on it), sorted by (angle, r).
fn section(points: &[Point], target: f64) -> Vec<Point> {
    let d = points
        .iter()
        .map(|p| (p.angle_deg - target).abs())
        .fold(f64::INFINITY, f64::min);
    let mut s: Vec<Point> = points
        .iter()
        .copied()
        .filter(|p| (p.angle_deg - target).abs() <= d + 1e-6)
        .collect();
    // Points of one ray share their angle up to round-off: order by side of the target ray,
    // then by radius.
    s.sort_by(|a, b| {
        (a.angle_deg > target)
            .cmp(&(b.angle_deg > target))
            .then(a.r.total_cmp(&b.r))
    });
    s
}

/// Errors of a set of points against the closed form, relative to σ_r,max: the largest
/// pointwise error and the error of the largest FE value against the closed-form maximum.
#[derive(Debug, Clone, Copy)]
struct Errors {
    pointwise: f64,
    peak: f64,
}

fn errors(points: &[Point], beam: &CurvedBeam, moment: f64) -> Errors {
    let peak = beam.max_radial_stress(moment);
    let pointwise = points
        .iter()
        .map(|p| (p.radial - beam.radial_stress(p.r, moment)).abs())
        .fold(0.0, f64::max)
        / peak;
    let fe_max = points
        .iter()
        .map(|p| p.radial)
        .fold(f64::NEG_INFINITY, f64::max);
    Errors {
        pointwise,
        peak: fe_max / peak - 1.0,
    }
}

/// −W ∫ σ_θ r dr over one ray of Gauss points sorted by r (3 per element, `elements`
/// elements through the thickness H = r_o − r_i): the 3-point Gauss rule of each element.
fn section_moment(ray: &[Point], elements: usize) -> f64 {
    let h = (RO - RI) / elements as f64;
    let weights = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];
    -W * ray
        .iter()
        .enumerate()
        .map(|(i, p)| weights[i % 3] * 0.5 * h * p.hoop * p.r)
        .sum::<f64>()
}

/// Refine the case's mesh by `f` in every direction.
fn refine(case: &mut Case, f: usize) {
    if let Geometry::Bend {
        elements_arc,
        elements_leg,
        ..
    } = &mut case.file.geometry
    {
        *elements_arc *= f;
        *elements_leg *= f;
    }
    case.file.laminate.as_mut().unwrap().elements_per_body *= f;
}

/// Elements through the thickness of the single-body ([0_8] as one group) case.
fn elements_through(case: &Case) -> usize {
    let l = case.file.laminate.as_ref().unwrap();
    assert_eq!(l.bodies, BodySplit::Group, "one body through the thickness");
    l.elements_per_body
}

/// The closed form for the case's plane-stress section: κ = √(E1/E3) (0° plies).
fn plane_stress_beam(case: &Case) -> CurvedBeam {
    let m = &case.file.materials["T300-1034C"];
    CurvedBeam::from_compliances(RI, RO, W, 1.0 / m.e3, 1.0 / m.e1).unwrap()
}

/// The closed form for a plane-strain section (ε_w = 0; w is axis 2 of a 0° ply): the reduced
/// compliances a′ = a − a_2 a_2ᵀ / a_22, computed here from the engineering constants.
fn plane_strain_beam(case: &Case) -> CurvedBeam {
    let m = &case.file.materials["T300-1034C"];
    let (s11, s22, s33) = (1.0 / m.e1, 1.0 / m.e2, 1.0 / m.e3);
    let (s12, s23) = (-m.nu12 / m.e1, -m.nu23 / m.e2);
    CurvedBeam::from_compliances(RI, RO, W, s33 - s23 * s23 / s22, s11 - s12 * s12 / s22).unwrap()
}

/// Checks 1 and 5: the shipped bend at the 45° section, its refinements, its leg length.
#[test]
fn bend_mid_section_matches_lekhnitskii_at_the_cases_density() {
    let base = load();
    let beam = plane_stress_beam(&base);
    eprintln!(
        "Lekhnitskii: κ = {:.4}, σ_r,max = {:.5} M at r_m = {:.4} mm",
        beam.kappa(),
        beam.max_radial_stress(1.0),
        beam.max_radial_stress_radius()
    );
    eprintln!(
        "refinement | elements arc × thickness | M (N·mm) | FE σ_r,max / exact − 1 | r of FE max | max pointwise error / σ_r,max | section moment error | max |τ| / σ_r,max"
    );
    let mut table = Vec::new();
    for f in [1, 2, 4] {
        let mut case = base.clone();
        refine(&mut case, f);
        let solved = solve(&case);
        let s = section(&solved.points, 45.0);
        let n = elements_through(&case);
        assert_eq!(s.len(), 2 * 3 * n, "two Gauss rays either side of 45°");
        let e = errors(&s, &beam, solved.moment);
        let peak = beam.max_radial_stress(solved.moment);
        let m_fe = [&s[..3 * n], &s[3 * n..]].map(|ray| section_moment(ray, n));
        let m_err = m_fe
            .iter()
            .map(|m| (m / solved.moment - 1.0).abs())
            .fold(0.0, f64::max);
        let shear = s.iter().map(|p| p.shear.abs()).fold(0.0, f64::max) / peak;
        let r_max = s
            .iter()
            .max_by(|a, b| a.radial.total_cmp(&b.radial))
            .unwrap()
            .r;
        eprintln!(
            "×{f} | {} × {n} | {:.4} | {:+.3} % | {r_max:.4} | {:.3} % | {:.3} % | {:.1e}",
            24 * f,
            solved.moment,
            100.0 * e.peak,
            100.0 * e.pointwise,
            100.0 * m_err,
            shear
        );
        assert!(shear <= 2e-3, "×{f}: τ_rθ at 45° is {shear:.2e} σ_r,max");
        table.push((e, m_err));
    }
    let (e0, _) = table[0];
    assert!(
        e0.peak.abs() <= 0.02,
        "σ_r,max at the cases' density is {:+.2} % off Lekhnitskii's",
        100.0 * e0.peak
    );
    for w in table.windows(2) {
        let ((a, ma), (b, mb)) = (w[0], w[1]);
        assert!(
            b.peak.abs() < a.peak.abs() && b.pointwise < a.pointwise,
            "the error must decrease with refinement: {table:?}"
        );
        assert!(
            2.5 * mb <= ma,
            "the section-moment error must fall ≥ 2.5× per halving of h: {table:?}"
        );
    }
    // Saint-Venant: legs twice as long (same density) leave the 45° section unchanged.
    let mut long = base.clone();
    if let Geometry::Bend {
        leg_length,
        elements_leg,
        ..
    } = &mut long.file.geometry
    {
        *leg_length *= 2.0;
        *elements_leg *= 2;
    }
    // The arc moves 4 mm right and the loaded end 4 mm further down.
    long.file.sets.insert(
        "couple-outer".into(),
        SetSelector::Box([[9.53, -9.001], [10.001, -8.999]]),
    );
    long.file.sets.insert(
        "couple-inner".into(),
        SetSelector::Box([[8.999, -9.001], [9.47, -8.999]]),
    );
    let (a, b) = (solve(&base), solve(&long));
    assert!((a.moment - b.moment).abs() <= 1e-12 * a.moment);
    let (sa, sb) = (section(&a.points, 45.0), section(&b.points, 45.0));
    let change = sa
        .iter()
        .zip(&sb)
        .map(|(p, q)| (p.radial - q.radial).abs())
        .fold(0.0, f64::max)
        / beam.max_radial_stress(a.moment);
    eprintln!("legs 4H → 8H: σ_r at 45° changes by {change:.1e} σ_r,max");
    assert!(
        change <= 5e-4,
        "leg length changes σ_r at 45° by {change:.2e} σ_r,max"
    );
    // Check 5: the shipped case through the CLI's driver entry point.
    let out = std::env::temp_dir().join(format!("delam-curved-beam-{}", std::process::id()));
    let summary = run(&base, &out).unwrap();
    assert_eq!(summary.failure_mode, "none");
    assert!(out.join("summary.json").exists() && out.join("load_displacement.csv").exists());
    std::fs::remove_dir_all(&out).ok();
}

/// The near-legless arc of check 2, loaded by the closed form's end traction, for a mesh
/// refinement `f` of the shipped density.
fn exact_problem(beam: &CurvedBeam, moment: f64, f: usize) -> Case {
    let mut case = load();
    if let Geometry::Bend {
        leg_length,
        elements_leg,
        ..
    } = &mut case.file.geometry
    {
        *leg_length = 1e-6;
        *elements_leg = 1;
    }
    refine(&mut case, f);
    case.file.sets.clear();
    case.file.supports = vec![
        Support {
            set: "start".into(),
            fix: vec!["x".into()],
        },
        Support {
            set: "start-bottom".into(),
            fix: vec!["y".into()],
        },
    ];
    let force = |set: &str, value: f64| Load {
        set: set.into(),
        kind: LoadKind::Force,
        direction: Direction::Vector([0.0, 1.0]),
        value,
        amplitude: Amplitude::Ramp,
    };
    // A first pass only to read the mesh of the loaded end.
    case.file.loads = vec![force("end", 1.0)];
    let model = Model::build(&case).unwrap();
    let centre = model
        .mesh
        .solids
        .iter()
        .find_map(|c| match c.frame {
            FrameRule::Cylindrical(c) => Some(c),
            FrameRule::Fixed(_) => None,
        })
        .unwrap();
    // The end section is horizontal with outward normal −y: t = σ_θ(r) (0, −1), r = x − c_x.
    // Consistent forces of the quadratic edge (end, mid, end), 5-point Gauss per edge.
    let gauss = [
        (-0.906_179_845_938_664, 0.236_926_885_056_189),
        (-0.538_469_310_105_683, 0.478_628_670_499_366),
        (0.0, 0.568_888_888_888_889),
        (0.538_469_310_105_683, 0.478_628_670_499_366),
        (0.906_179_845_938_664, 0.236_926_885_056_189),
    ];
    let mut forces: std::collections::BTreeMap<usize, f64> = Default::default();
    for edge in &model.mesh.edge_sets["end"] {
        let x: Vec<[f64; 2]> = edge.iter().map(|&n| model.mesh.nodes[n]).collect();
        let half = 0.5 * (x[2][0] - x[0][0]).hypot(x[2][1] - x[0][1]);
        for (s, wgt) in gauss {
            let n = [0.5 * s * (s - 1.0), 1.0 - s * s, 0.5 * s * (s + 1.0)];
            let px: f64 = (0..3).map(|a| n[a] * x[a][0]).sum();
            let t = -beam.hoop_stress(px - centre[0], moment);
            for a in 0..3 {
                *forces.entry(edge[a]).or_default() += n[a] * t * W * wgt * half;
            }
        }
    }
    case.file.loads.clear();
    for (node, value) in forces {
        let name = format!("traction-{node}");
        case.file
            .sets
            .insert(name.clone(), SetSelector::Nearest(model.mesh.nodes[node]));
        case.file.loads.push(force(&name, value));
    }
    case
}

/// Check 2: with its exact boundary conditions the FE model converges to the closed form.
#[test]
fn exact_boundary_value_problem_converges_to_lekhnitskii() {
    let beam = plane_stress_beam(&load());
    let moment = 10.0;
    eprintln!(
        "refinement | elements arc × thickness | applied M | max pointwise error over the arc / σ_r,max | at 45° | FE σ_r,max at 45° / exact − 1"
    );
    let mut history = Vec::new();
    for f in [1, 2, 4] {
        let solved = solve(&exact_problem(&beam, moment, f));
        assert!(
            (solved.moment / moment - 1.0).abs() <= 1e-6,
            "the consistent end forces carry M = {} for {moment}",
            solved.moment
        );
        let all = errors(&solved.points, &beam, moment);
        let mid = errors(&section(&solved.points, 45.0), &beam, moment);
        eprintln!(
            "×{f} | {} × {} | {:.6} | {:.3} % | {:.3} % | {:+.4} %",
            24 * f,
            8 * f,
            solved.moment,
            100.0 * all.pointwise,
            100.0 * mid.pointwise,
            100.0 * mid.peak
        );
        history.push(all.pointwise);
    }
    for w in history.windows(2) {
        assert!(
            w[1] * 2.5 <= w[0],
            "the error must fall ≥ 2.5× per halving of h: {history:?}"
        );
    }
    assert!(
        history[2] <= 5e-3,
        "finest-mesh error {:.3} % of σ_r,max",
        100.0 * history[2]
    );
}

/// Check 3: eight bodies with bonded interfaces (α = 50 E3/t) give the single body's σ_r.
#[test]
fn plies_with_stiff_interfaces_do_not_perturb_the_radial_stress() {
    let base = load();
    let beam = plane_stress_beam(&base);
    let mut plies = base.clone();
    let l = plies.file.laminate.as_mut().unwrap();
    l.bodies = BodySplit::Ply;
    l.elements_per_body = 1;
    let alpha = plies.file.interface.cohesive.penalty_normal;
    let m = &base.file.materials["T300-1034C"];
    assert!((alpha / (50.0 * m.e3 / l.ply_thickness) - 1.0).abs() < 1e-9);
    // The two halves of the end section hold different node counts when plies duplicate the
    // interface nodes, so the lever arm, hence M, differs: compare σ_r per unit moment.
    let (one, eight) = (solve(&base), solve(&plies));
    let (s1, s8) = (section(&one.points, 45.0), section(&eight.points, 45.0));
    assert_eq!(s1.len(), s8.len());
    let peak = beam.max_radial_stress(one.moment);
    let difference = s1
        .iter()
        .zip(&s8)
        .map(|(p, q)| {
            assert!((p.r - q.r).abs() < 1e-9);
            (p.radial / one.moment - q.radial / eight.moment).abs()
        })
        .fold(0.0, f64::max)
        * one.moment
        / peak;
    let e = errors(&s8, &beam, eight.moment);
    eprintln!(
        "eight plies: FE σ_r,max / exact − 1 = {:+.3} %, pointwise {:.3} %; differs from one body by {:.3e} σ_r,max",
        100.0 * e.peak,
        100.0 * e.pointwise,
        difference
    );
    assert!(
        e.peak.abs() <= 0.02,
        "ply-by-ply σ_r,max off by {:+.2} %",
        100.0 * e.peak
    );
    assert!(
        difference <= 2e-3,
        "interfaces change σ_r by {difference:.2e} σ_r,max"
    );
}

/// Check 4: in plane strain the closed form holds with the reduced compliances, and the run is
/// told apart from plane stress: it must equal, at every arc Gauss point, a plane-stress run
/// whose constants are the plane-strain reduction done here by hand, and differ from the
/// plane-stress run with the original constants.
#[test]
fn plane_strain_uses_the_reduced_compliances() {
    let mut case = load();
    case.file.analysis.section = SectionModel::PlaneStrain;
    let (strain, stress) = (plane_strain_beam(&case), plane_stress_beam(&case));
    let solved = solve(&case);
    let s = section(&solved.points, 45.0);
    let e = errors(&s, &strain, solved.moment);
    let e_wrong = errors(&s, &stress, solved.moment);
    eprintln!(
        "plane strain: κ′ = {:.4} (plane stress κ = {:.4}); FE σ_r,max / exact − 1 = {:+.3} % with κ′, {:+.3} % with κ",
        strain.kappa(),
        stress.kappa(),
        100.0 * e.peak,
        100.0 * e_wrong.peak
    );
    assert!(
        e.peak.abs() <= 0.02,
        "plane-strain σ_r,max off by {:+.2} %",
        100.0 * e.peak
    );
    // The peak at 45° cannot tell κ′ from κ (they move σ_r,max by 0.25 %, less than the
    // junctions' +1.2 %). The whole field can: ε_w = 0 is, for the section, a plane-stress
    // problem with the reduced compliances a′ = a − a_w a_wᵀ/a_ww (w = material axis 2 of the
    // 0° plies), which only a′_11, a′_13, a′_33 and G13 enter. A plane-stress material with
    // 1/E1 = a′_11, 1/E3 = a′_33, ν13 = −a′_13 E1 (ν12 = ν23 = 0: they only set the width
    // strain, which plane stress leaves free) must give the plane-strain run's stresses.
    let mut reduced = load();
    assert_eq!(reduced.file.analysis.section, SectionModel::PlaneStress);
    {
        let m = reduced.file.materials.get_mut("T300-1034C").unwrap();
        let (s11, s22, s33) = (1.0 / m.e1, 1.0 / m.e2, 1.0 / m.e3);
        let (s12, s13, s23) = (-m.nu12 / m.e1, -m.nu13 / m.e1, -m.nu23 / m.e2);
        let a11 = s11 - s12 * s12 / s22;
        let a33 = s33 - s23 * s23 / s22;
        let a13 = s13 - s12 * s23 / s22;
        m.e1 = 1.0 / a11;
        m.e3 = 1.0 / a33;
        m.nu13 = -a13 / a11;
        m.nu12 = 0.0;
        m.nu23 = 0.0;
    }
    let same = solve(&reduced);
    let plain = solve(&load());
    assert_eq!(solved.points.len(), same.points.len());
    assert_eq!(solved.points.len(), plain.points.len());
    let scale = solved
        .points
        .iter()
        .map(|p| p.hoop.abs())
        .fold(0.0, f64::max);
    let largest_difference = |other: &Solved| {
        solved
            .points
            .iter()
            .zip(&other.points)
            .map(|(p, q)| {
                assert!((p.r - q.r).abs() < 1e-12 && (p.angle_deg - q.angle_deg).abs() < 1e-9);
                (p.radial - q.radial)
                    .abs()
                    .max((p.hoop - q.hoop).abs())
                    .max((p.shear - q.shear).abs())
            })
            .fold(0.0, f64::max)
            / scale
    };
    let (d_same, d_plain) = (largest_difference(&same), largest_difference(&plain));
    eprintln!(
        "plane strain vs plane stress with the reduced constants: {d_same:.2e}; \
         with the original constants: {d_plain:.2e} (of max |σ_θ|)"
    );
    // 1e-10: the two runs solve the same equations with differently rounded constants (a
    // relative 1e-16 each, amplified by the conditioning of the solve): measured 1.5e-11.
    assert!(
        d_same <= 1e-10,
        "plane strain ≠ plane stress with the reduced compliances: {d_same:.2e}"
    );
    // The original plane-stress constants must be visibly different (a′_11 differs from a_11
    // by ν12² E2/E1 = 0.7 %, a′_33 from a_33 by ν23² = 9 %): measured 8.8e-3 of max |σ_θ|,
    // 6e8 times the identity's round-off; the bound is about half the measured value.
    assert!(
        d_plain >= 4e-3,
        "plane strain and plane stress give the same stresses: {d_plain:.2e}"
    );
}

/// The shipped case re-dimensioned: a 90° bend of inner radius `ri`, thickness `h` ([0_8] as
/// one body, `through` elements through it), legs `leg`, width `w`, `arc` and `legs` elements
/// along the arc and each leg, with the couple's two sets recomputed for its end section
/// (x = leg + ri … leg + ri + h at y = −ri − leg; the middle node row left out).
fn moment_case(ri: f64, h: f64, leg: f64, w: f64, [arc, legs, through]: [usize; 3]) -> Case {
    let mut case = load();
    case.file.analysis.width = w;
    let l = case.file.laminate.as_mut().unwrap();
    assert_eq!(l.layup, "[0_8]");
    l.ply_thickness = h / 8.0;
    l.elements_per_body = through;
    if let Geometry::Bend {
        inner_radius,
        leg_length,
        elements_arc,
        elements_leg,
        ..
    } = &mut case.file.geometry
    {
        *inner_radius = ri;
        *leg_length = leg;
        *elements_arc = arc;
        *elements_leg = legs;
    }
    let (x0, y) = (leg + ri, -ri - leg);
    // Node spacing through the thickness is h/(2·through); margins of a tenth of it.
    let e = 0.1 * h / (2 * through) as f64;
    let boxed = |a: f64, b: f64| SetSelector::Box([[a, y - e], [b, y + e]]);
    case.file
        .sets
        .insert("couple-outer".into(), boxed(x0 + 0.5 * h + e, x0 + h + e));
    case.file
        .sets
        .insert("couple-inner".into(), boxed(x0 - e, x0 + 0.5 * h - e));
    case
}

/// Item 5 of issue 14, first half: the pure-moment bend at R/H = 4 (r_i = 4, r_o = 5 mm,
/// H = 1 mm, legs 4H, the Table 2 rh4 cells' density: 32 elements along the arc, 16 per leg,
/// 8 through the thickness), plane stress, against Lekhnitskii with ρ = 0.8. At R/H = 4 the
/// 45° section lies 3.5 H of arc from each junction (1.2 H at R/H = 1), so the junctions'
/// disturbance, which kept the R/H = 1 bend at +1.2 % on fine meshes, has decayed further.
/// Checked: σ_r,max at 45° within the tolerance below at ×1 and ×2, the pointwise error over
/// the section small, and both not growing with refinement.
#[test]
fn bend_at_r_over_h_4_matches_lekhnitskii() {
    let (ri, h) = (4.0, 1.0);
    let m = &load().file.materials["T300-1034C"];
    let beam = CurvedBeam::from_compliances(ri, ri + h, W, 1.0 / m.e3, 1.0 / m.e1).unwrap();
    eprintln!(
        "R/H = 4: κ = {:.4}, σ_r,max = {:.5} M at r_m = {:.4} mm",
        beam.kappa(),
        beam.max_radial_stress(1.0),
        beam.max_radial_stress_radius()
    );
    let mut table = Vec::new();
    for f in [1, 2, 4] {
        let case = moment_case(ri, h, 4.0 * h, W, [32 * f, 16 * f, 8 * f]);
        let solved = solve(&case);
        let s = section(&solved.points, 45.0);
        assert_eq!(s.len(), 2 * 3 * 8 * f, "two Gauss rays either side of 45°");
        let e = errors(&s, &beam, solved.moment);
        let shear = s.iter().map(|p| p.shear.abs()).fold(0.0, f64::max)
            / beam.max_radial_stress(solved.moment);
        eprintln!(
            "×{f}: M = {:.4} N·mm, FE σ_r,max / exact − 1 = {:+.3} %, max pointwise error {:.3} % of σ_r,max, max |τ| {shear:.1e}",
            solved.moment,
            100.0 * e.peak,
            100.0 * e.pointwise
        );
        assert!(shear <= 2e-3, "×{f}: τ_rθ at 45° is {shear:.2e} σ_r,max");
        table.push(e);
    }
    // Measured −0.007 % (×1), +0.083 % (×2), −0.005 % (×4): what the junctions leave at 45°
    // is below 0.1 % at R/H = 4 (+1.2 % at R/H = 1), of the size of the discretisation
    // error. 0.3 % is three to four times the largest.
    for (f, e) in [1, 2, 4].iter().zip(&table) {
        assert!(
            e.peak.abs() <= 3e-3,
            "×{f}: σ_r,max at 45° is {:+.3} % off Lekhnitskii's",
            100.0 * e.peak
        );
    }
    // The pointwise error is the element's: 0.96 %, 0.25 %, 0.063 % (h²: 3.8× and 4.0×);
    // it must fall at least 2.5× per halving (between first order, 2×, and Q9's 4×), and be
    // within 1.5 % at the cases' density (1.5× the measured 0.96 %).
    assert!(table[0].pointwise <= 1.5e-2, "{table:?}");
    for w in table.windows(2) {
        assert!(w[0].pointwise >= 2.5 * w[1].pointwise, "{table:?}");
    }
}

/// Item 5 of issue 14, second half: a D6415-type specimen — 90° bend, inner radius 6.4 mm
/// (the standard's), thickness t = 6 mm, unidirectional T300/1034-C ([0_8] as one body, 8
/// elements through), legs 4t, width 25 mm, plane stress, under a pure couple M. Beside each
/// other: delam's σ_r,max at the 45° section, Lekhnitskii's (the exact solution) and the
/// standard's thin-beam formula σ_r = 3·CBS/(2 t √(r_i r_o)), CBS = M/w; and the curved-beam
/// strength at which σ_r reaches the interlaminar strength Y = 66.5 MPa by each.
#[test]
fn d6415_specimen_radial_stress_beside_the_standards_formula() {
    let (ri, t, w) = (6.4, 6.0, 25.0);
    let m = &load().file.materials["T300-1034C"];
    let beam = CurvedBeam::from_compliances(ri, ri + t, w, 1.0 / m.e3, 1.0 / m.e1).unwrap();
    let y = m.strengths.interlaminar_normal;
    let mut results = Vec::new();
    for f in [1, 2] {
        let case = moment_case(ri, t, 4.0 * t, w, [24 * f, 16 * f, 8 * f]);
        let solved = solve(&case);
        let s = section(&solved.points, 45.0);
        let e = errors(&s, &beam, solved.moment);
        let fe = s.iter().map(|p| p.radial).fold(f64::NEG_INFINITY, f64::max);
        let exact = beam.max_radial_stress(solved.moment);
        let d6415 = delam::analytical::curved_beam::approximate_max_radial_stress(
            ri,
            ri + t,
            w,
            solved.moment,
        );
        let cbs = solved.moment / w;
        eprintln!(
            "×{f}: M = {:.3} N·mm, CBS = {cbs:.4} N; σ_r,max: delam {fe:.5}, Lekhnitskii {exact:.5}, D6415 {d6415:.5} MPa; delam/Lekhnitskii − 1 = {:+.3} %, D6415/delam − 1 = {:+.3} %, pointwise {:.3} %; CBS at Y: delam {:.2}, Lekhnitskii {:.2}, D6415 {:.2} N",
            solved.moment,
            100.0 * e.peak,
            100.0 * (d6415 / fe - 1.0),
            100.0 * e.pointwise,
            cbs * y / fe,
            cbs * y / exact,
            cbs * y / d6415,
        );
        results.push((e.peak, d6415 / fe - 1.0, d6415 / exact - 1.0));
    }
    // The standard's formula is the thin-beam limit: at R/t = 1.07 and κ = 3.59 it
    // overestimates the exact peak by +1.88 % (closed form against closed form, the same at
    // every mesh: to 1e-12).
    let (_, _, thin) = results[0];
    assert!((thin - results[1].2).abs() < 1e-12);
    assert!(
        (thin - 0.0188).abs() < 5e-4,
        "D6415 / Lekhnitskii − 1 = {thin:+.5}"
    );
    // delam against Lekhnitskii: +1.67 % (×1), +1.27 % (×2), the R/H = 1 bend's pattern
    // (the junctions, which the pure-moment closed form does not have, 1.1 t of arc from the
    // 45° section here): within the issue's 2 %, and falling with refinement.
    assert!(results[0].0.abs() <= 0.02 && results[1].0.abs() < results[0].0.abs());
    // So delam and the standard's formula agree closely, by a coincidence of two effects of
    // 1–2 % (the formula's thin-beam error and the junctions): +0.21 % (×1), +0.60 % (×2).
    // Bound 1 %: the sum of the two effects' measured spread.
    for (f, r) in [1, 2].iter().zip(&results) {
        assert!(r.1.abs() < 0.01, "×{f}: D6415 / delam − 1 = {:+.4}", r.1);
    }
}
