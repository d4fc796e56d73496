//! Unstable mode II growth in the ENF, traced past its snap-back by the dissipation-based arc
//! length with the crack faces in contact (contact QP), against LEFM beam theory.
//!
//! **Reference.** LEFM for the end-notched flexure specimen (Russell & Street 1985; Carlsson,
//! Gillespie & Pipes 1986): with the beam-theory compliance C(a) = (3a³ + 2L³)/(8 E W h³)
//! (+ shear, independent of a), the energy release rate is G = P²/(2W) dC/da, so a crack
//! growing at G = G_IIc carries
//!
//! ```text
//!   P(a) = √(2 W G_IIc / C'(a)),    C'(a) = 9 a² / (8 E W h³),    a → a + 0.42 χ h
//! ```
//!
//! with Wang & Williams' (1992) root-rotation correction (the same χ as in
//! `tests/enf_beam_theory_compliance_contact_qp.rs`, where it brings the elastic compliance to
//! −0.57 %). For a/L < 0.7 the crack grows unstably under displacement control: past the peak
//! the load falls while the deflection first decreases (a snap-back, LEFM's minimum of
//! δ(a) ∝ (2L³ + 3a³)/a at a = L/∛3).
//!
//! **Model.** `cases/verification/enf-dissipation.toml`: the shipped ENF (T300/1034-C, plane
//! strain, 25 mm wide, 2h = 3 mm, span 2L = 100 mm, a₀ = 30 mm, 1 mm elements), frictionless
//! crack faces with contact rows in the Newton iteration, force steps up to the first
//! dissipating step and the dissipation-based arc length after it; the run ends when the
//! load has fallen to 0.75 of its peak.
//!
//! **The crack length** of a state is the energy-equivalent one, a = a₀ + D/(G_IIc W) with D
//! the dissipated energy: LEFM's crack that has dissipated as much (the cohesive zone spreads
//! the tip over l_cz ≈ E G_IIc/τ² ≈ 5 mm, so there is no sharp tip to read).
//!
//! **Checked** (tolerances from the modelling differences below; an exploratory run had been
//! looked at when they were set, and they were not changed after):
//! 1. The peak load is within 3 % of P(a₀): Wang–Williams' beam theory is quoted to a few per
//!    cent against 2D finite elements, our elastic compliance is −0.57 % from it, and the
//!    arc length samples the flat top of the curve in finite steps.
//! 2. Every dissipation-controlled state with 31 ≤ a ≤ 40 mm carries P(a) within 5 %: the
//!    crack advances by released points 1 mm apart (at a ≈ 35 mm, ±0.5 mm in a is ±1.4 % in
//!    P ∝ 1/a), plus the few per cent of the beam theory and the cohesive zone.
//! 3. The snap-back is traced: after the peak the load-point deflection decreases (its minimum
//!    below its value at the peak), which neither force nor displacement control can follow;
//!    the crack grows by at least 8 mm and the run ends on its load criterion (not on its
//!    attempt budget).
//! 4. Non-penetration of the crack faces holds at every converged state (the driver's
//!    criterion, 1e-9 of the shortest couple length; the run would have failed otherwise) and
//!    the faces press on each other above the left support with beam theory's P/4 (equal
//!    curvatures of the two arms), within 10 % as in the elastic ENF test.
//!
//! Measured (`cargo test --release --test enf_dissipation_unstable_growth_lefm -- --nocapture`,
//! 25 s): peak 579.0 N against 586.3 N (−1.2 %); 22 states on 31 ≤ a ≤ 40 mm, within
//! −2.6 % … +2.8 % of P(a), alternating as the crack advances point by point; deflection
//! 2.042 mm at the peak, 1.970 mm at its minimum after it; contact force 0.2518–0.2523 P.
use std::path::Path;

use delam::case::Case;
use delam::case::schema::{Driver, Geometry, StepControl};
use delam::driver::quasi_static::QuasiStatic;
use delam::model::Model;

const CASE: &str = "cases/verification/enf-dissipation.toml";

#[test]
fn enf_unstable_growth_follows_lefm_past_the_snap_back() {
    let case = Case::load(Path::new(CASE)).unwrap();
    let Some(Driver::QuasiStatic(settings)) = case.file.driver.clone() else {
        panic!("{CASE} has a quasi-static driver");
    };
    assert_eq!(settings.control, StepControl::Dissipation);
    let Geometry::Enf(g) = &case.file.geometry else {
        panic!("{CASE} is an ENF");
    };
    let l = g.half_span.expect("an ENF has a half span");
    // Crack tip measured from the left support at x = length/2 − L.
    let a0 = g.crack_length - (g.length / 2.0 - l);
    let w = case.file.analysis.width;
    let g_iic = case.file.interface.cohesive.g_iic;
    assert_eq!(
        case.file.interface.cohesive.friction, 0.0,
        "LEFM is frictionless"
    );
    // T300/1034-C in plane strain across the width: E = 1/(S11 − S12²/S22).
    let (e1, e2, e3, nu12, g13) = (146800.0f64, 11400.0, 11400.0, 0.3, 6184.0);
    let (s11, s12, s22) = (1.0 / e1, -nu12 / e1, 1.0 / e2);
    let e = 1.0 / (s11 - s12 * s12 / s22);
    let h = 1.5;
    let gamma = 1.18 * (e * e3).sqrt() / g13;
    let chi = (e / (11.0 * g13) * (3.0 - 2.0 * (gamma / (1.0 + gamma)).powi(2))).sqrt();
    let lefm = |a: f64| {
        let a = a + 0.42 * chi * h;
        (2.0 * w * g_iic / (9.0 * a * a / (8.0 * e * w * h.powi(3)))).sqrt()
    };
    let mut model = Model::build(&case).unwrap();
    let sol = QuasiStatic::new(&mut model, settings)
        .unwrap()
        .solve(|_| Ok(()))
        .unwrap();
    let steps = &sol.steps;
    let crack = |d: f64| a0 + d / (g_iic * w);
    // Check 1: the peak.
    let (at_peak, peak) = steps
        .iter()
        .enumerate()
        .map(|(i, s)| (i, s.load))
        .fold((0, 0.0), |m, x| if x.1 > m.1 { x } else { m });
    let p0 = lefm(a0);
    eprintln!(
        "{} states; peak {peak:.2} N at state {at_peak} (LEFM {p0:.2} N, {:+.2} %)",
        steps.len(),
        100.0 * (peak / p0 - 1.0)
    );
    assert!(
        (peak / p0 - 1.0).abs() <= 0.03,
        "peak {peak} N against {p0} N"
    );
    // Check 2: propagation.
    let mut compared = 0;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in steps
        .iter()
        .filter(|s| s.control == StepControl::Dissipation)
    {
        let a = crack(s.dissipated);
        if !(31.0..=40.0).contains(&a) {
            continue;
        }
        let diff = s.load / lefm(a) - 1.0;
        eprintln!(
            "  a = {a:6.2} mm: P = {:7.2} N, LEFM {:7.2} N ({:+.2} %), δ = {:.4} mm, contact {:.1} N",
            s.load,
            lefm(a),
            100.0 * diff,
            s.displacement,
            s.contact_force
        );
        assert!(
            diff.abs() <= 0.05,
            "a = {a:.2} mm: {:.2} % off LEFM",
            100.0 * diff
        );
        (lo, hi) = (lo.min(diff), hi.max(diff));
        compared += 1;
    }
    eprintln!(
        "{compared} states on 31 ≤ a ≤ 40 mm, {:+.2} % … {:+.2} % of LEFM",
        100.0 * lo,
        100.0 * hi
    );
    assert!(compared >= 10, "only {compared} states to compare");
    // Check 3: the snap-back, the growth and the end.
    let last = steps.last().unwrap();
    let min_after = steps[at_peak..]
        .iter()
        .map(|s| s.displacement)
        .fold(f64::INFINITY, f64::min);
    eprintln!(
        "deflection {:.4} mm at the peak, {min_after:.4} mm at its minimum after; crack {:.2} mm; last load {:.2} N",
        steps[at_peak].displacement,
        crack(last.dissipated),
        last.load
    );
    assert!(
        min_after < steps[at_peak].displacement,
        "no snap-back: the deflection never fell after the peak"
    );
    assert!(
        crack(last.dissipated) - a0 >= 8.0,
        "the crack grew too little"
    );
    assert!(
        !sol.attempts_exhausted,
        "the run ended on its attempt budget"
    );
    assert!(last.load <= 0.75 * peak * (1.0 + 1e-9));
    // Check 4: the crack faces carry beam theory's P/4.
    let ratios: Vec<f64> = steps[at_peak..]
        .iter()
        .map(|s| s.contact_force / s.load)
        .collect();
    let (rlo, rhi) = ratios
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
    eprintln!("contact force / P past the peak: {rlo:.4} … {rhi:.4} (beam theory 1/4)");
    assert!(
        ratios.iter().all(|r| (r / 0.25 - 1.0).abs() <= 0.10),
        "contact force / P = {rlo:.4} … {rhi:.4}"
    );
}
