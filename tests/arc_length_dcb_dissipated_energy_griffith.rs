//! The dissipation control takes a DCB crack past the limit point that force control cannot
//! pass, and the energy it dissipates is Griffith's G_c × the cracked area.
//!
//! **Reference.** Griffith's energy balance for a crack growing quasi-statically (Griffith
//! 1921; Anderson, *Fracture Mechanics*, 3rd ed., §2.3): the energy released is G_c per unit
//! of new crack area. For a cohesive interface it holds point by point: a point that goes
//! from bonded to released dissipates exactly G_c of its area (the law books the exact
//! integral, `docs/theory.md` §4.8), and a point of the process zone (damaged, not released)
//! less. So with A_r the area of the points released during the run and A_d that of the
//! points damaged (released ones included),
//!
//! ```text
//! G_Ic A_r  ≤  D  ≤  G_Ic A_d      (pure mode I; the DCB is symmetric)
//! ```
//!
//! and D − G_Ic A_r is the process zone's share.
//!
//! ```text
//!    P ↑  upper arm, 1.5 mm [0]
//!   ══════════╗════════════════════════╗
//!     a0 = 30 ║ cohesive, 0.5 mm elements  (60 mm long, 25 mm wide)
//!   ══════════╝════════════════════════╝
//!    pinned ▲  lower arm                 ▲ roller (y)
//! ```
//!
//! **Model.** `cases/verification/dcb-dissipation.toml`: total-Lagrangian kinematics, plane
//! strain, T300/1034-C, Y = 66.5 MPa, G_Ic = 0.2 N/mm, α = 50 E3 / t; force F_ref = 200 N
//! at the upper arm's load line; `control = "dissipation"` starting under force control; the
//! run ends after 20 × `steps` attempts.
//!
//! **Checked.**
//! 1. Force control alone stops at the limit point (the same case with `control = "force"`
//!    ends in a Newton failure), while the dissipation control passes it: the crack grows by
//!    more than 3 mm and the load falls below 90 % of its peak, on dissipation-controlled
//!    steps only.
//! 2. Griffith: G_Ic A_r ≤ D ≤ G_Ic A_d, with 1e-9 relative slack for round-off. The bounds
//!    are the whole tolerance: their gap is the process zone (measured: 0.5 mm of crack
//!    against 6.25 mm of growth, so the bounds are 8 % apart; D lies 1.8 % above the lower
//!    one). A mixed mode would raise G_c above G_Ic and can break the upper bound, so the
//!    check also guards the mode: the DCB must open in mode I.
//!
//! The run length (20 × `steps` = 400 attempts) sets how far the crack grows; check 1's
//! thresholds (3 mm, 90 %) are below what beam theory gives for the measured growth
//! (P ∝ 1/a: a 6 mm growth from a0 = 30 mm drops the load by 17 %).
use std::path::Path;

use delam::case::Case;
use delam::case::schema::{Driver, QuasiStaticContact, QuasiStaticSettings, StepControl};
use delam::driver::quasi_static::QuasiStatic;
use delam::interface::law::{InterfaceLaw, PointState};
use delam::model::Model;

const CASE: &str = "cases/verification/dcb-dissipation.toml";

fn settings(case: &Case) -> QuasiStaticSettings {
    let Some(Driver::QuasiStatic(s)) = case.file.driver.clone() else {
        panic!("{CASE} has a quasi-static driver");
    };
    s
}

/// (area released during the run, area damaged during the run incl. released, the x
/// extent of the released points) over the cohesive points of the committed history.
fn crack_areas(model: &Model) -> (f64, f64, f64) {
    let (mut released, mut damaged, mut tip) = (0.0, 0.0, f64::NEG_INFINITY);
    for (i, e) in model.interfaces.iter().enumerate() {
        if !matches!(e.law(), InterfaceLaw::Cohesive(_)) {
            continue;
        }
        let o = model.history_offsets[i];
        let c = &model.mesh.interfaces[i];
        for (k, a) in e.point_areas().iter().enumerate() {
            let at = o + k * PointState::LEN;
            let s = PointState::read(model.history.committed(at..at + PointState::LEN));
            // Initial cracks are released with nothing dissipated.
            if s.dissipated_fracture == 0.0 {
                continue;
            }
            damaged += a;
            if s.released() {
                released += a;
                tip = f64::max(tip, model.mesh.nodes[c.bottom[k]][0]);
            }
        }
    }
    (released, damaged, tip)
}

#[test]
fn force_control_stops_at_the_limit_point() {
    let case = Case::load(Path::new(CASE)).unwrap();
    let mut s = settings(&case);
    s.control = StepControl::Force;
    s.dissipation = None;
    let mut model = Model::build(&case).unwrap();
    let result = QuasiStatic::new(&mut model, s).unwrap().solve(|_| Ok(()));
    let err = result.expect_err("force control passed the limit point");
    eprintln!("force control: {err}");
    assert!(err.to_string().contains("did not converge"), "{err}");
}

#[test]
fn dissipation_control_grows_the_crack_and_dissipates_g_c_per_area() {
    grows_the_crack_and_dissipates_g_c_per_area(None);
}

/// The same run and checks with the released crack faces as contact rows of the QP driver
/// (`contact = "qp"`): the dissipation constraint then enters the contact corrections as a
/// control equation with a load-factor term (docs/contact.md §8). The DCB's faces open, so
/// every row stays open and the path is the penalty run's (measured: the same load to 1e-12).
#[test]
fn dissipation_control_with_contact_rows_grows_the_crack_and_dissipates_g_c_per_area() {
    grows_the_crack_and_dissipates_g_c_per_area(Some(QuasiStaticContact::Qp));
}

fn grows_the_crack_and_dissipates_g_c_per_area(contact: Option<QuasiStaticContact>) {
    let case = Case::load(Path::new(CASE)).unwrap();
    let g_ic = case.file.interface.cohesive.g_ic;
    let a0 = match &case.file.geometry {
        delam::case::schema::Geometry::Dcb(g) => g.crack_length,
        _ => panic!("{CASE} is a DCB"),
    };
    let mut s = settings(&case);
    assert_eq!(s.control, StepControl::Dissipation);
    if let Some(c) = contact {
        s.contact = c;
    }
    let mut model = Model::build(&case).unwrap();
    let sol = QuasiStatic::new(&mut model, s)
        .unwrap()
        .solve(|_| Ok(()))
        .unwrap();
    // Check 1: past the limit point on dissipation-controlled steps.
    let peak = sol.steps.iter().map(|r| r.load).fold(0.0, f64::max);
    let at_peak = sol.steps.iter().position(|r| r.load == peak).unwrap();
    let last = sol.steps.last().unwrap();
    let (released, damaged, tip) = crack_areas(&model);
    let width = case.file.analysis.width;
    eprintln!(
        "{} states; peak {peak:.3} N at state {at_peak}; last: {:.3} N ({:.1} % of the peak), u = {:.4} mm; crack tip {tip:.3} mm (a0 = {a0}), released {:.3} mm², damaged {:.3} mm²",
        sol.steps.len(),
        last.load,
        100.0 * last.load / peak,
        last.displacement,
        released,
        damaged
    );
    assert!(tip - a0 > 3.0, "the crack grew by {:.2} mm", tip - a0);
    // The run ends on its attempt budget (20 × steps), not on a broken specimen, and says so.
    assert!(sol.attempts_exhausted);
    assert!(
        last.load < 0.9 * peak,
        "the load did not fall past the peak"
    );
    let fallen: Vec<_> = sol.steps[at_peak..]
        .iter()
        .filter(|r| r.load < 0.99 * peak)
        .collect();
    assert!(!fallen.is_empty());
    // The peak is passed under dissipation control. Where no dissipating root is found (the
    // steps are rejected until the cutbacks run out) the control switches back and the start
    // control reloads the specimen by a step, so a few later states may be force-controlled:
    // measured 1 of 263.
    assert_eq!(fallen[0].control, StepControl::Dissipation);
    let start_control = fallen
        .iter()
        .filter(|r| r.control != StepControl::Dissipation)
        .count();
    assert!(
        start_control * 50 <= fallen.len(),
        "{start_control} of {} states past the peak under the start control",
        fallen.len()
    );
    // Check 2: Griffith.
    let d = last.dissipated;
    let (low, high) = (g_ic * released, g_ic * damaged);
    eprintln!(
        "D = {d:.5} N·mm; G_Ic A_r = {low:.5}, G_Ic A_d = {high:.5} N·mm; D / (G_Ic A_r) = {:.4}; process zone {:.3} mm of crack",
        d / low,
        (damaged - released) / width
    );
    assert!(d >= low * (1.0 - 1e-9), "D = {d} below G_Ic A_r = {low}");
    assert!(d <= high * (1.0 + 1e-9), "D = {d} above G_Ic A_d = {high}");
}
