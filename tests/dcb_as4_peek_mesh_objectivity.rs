//! Mesh objectivity of the cohesive DCB's peak: the AS4/PEEK DCB of
//! `dcb_as4_peek_corrected_beam_theory` at 0.5 mm elements, and with 0.25 mm elements over
//! the zone the process zone occupies up to the peak (the `refine` key), each run with the
//! driver's defaults to just past its peak.
//!
//! **Reference.** A cohesive model is mesh-objective once the elements resolve the cohesive
//! zone (Turon et al. 2007: a few elements in it): the peak then converges to a limit, here
//! corrected beam theory's P_c = √(G_Ic b E₁₁ I)/(a₀ + χh) (the test of the 0.5 mm mesh). The
//! mode I cohesive zone of this DCB is about (E₁₁ G_Ic/Y²)^{1/4} h^{3/4} = 2.9 mm: six
//! elements of 0.5 mm, twelve of 0.25 mm.
//!
//! **Model.** `cases/verification/dcb-as4-peek.toml` (`elements = 204`) as shipped, and with
//! `refine = { from = 30, to = 37, element = 0.25 }`; both with `end_crack_length` = 34.4 mm
//! (1.5 mm past a₀: the peak comes as the front starts to move).
//!
//! **Checked** (measured in brackets): each peak within 1 % of P_c [+0.07 %, −0.42 %], and
//! the two within 1 % of each other [0.49 %] — twice what is measured; a mesh that does not
//! resolve the zone fails it: 1 mm elements (three in the zone) peak at 147.55 N, +6.5 %
//! (`delam run` of the case with `elements = 102`). The uniform 0.25 mm mesh (408 elements,
//! three times the CPU time of the refined zone) peaks at 138.17 N, −0.24 %.
use std::path::Path;

use delam::analytical::beam_theory::root_rotation_chi;
use delam::case::Case;
use delam::case::schema::{Driver, Geometry, RefineZone};

mod common;

const CASE: &str = "cases/verification/dcb-as4-peek.toml";

/// The peak load (N) of the case with the refined zone `refine`, if any.
fn peak(refine: Option<RefineZone>) -> f64 {
    let mut case = Case::load(Path::new(CASE)).unwrap();
    let Geometry::Dcb(g) = &mut case.file.geometry else {
        panic!("a DCB case");
    };
    g.refine = refine;
    let Some(Driver::QuasiStatic(s)) = &mut case.file.driver else {
        panic!("a quasi-static case");
    };
    s.end_crack_length = Some(34.4);
    let tag = format!("dcb-mesh-{}", refine.is_some());
    let (summary, ..) = common::run_specimen(&case, &tag);
    assert_eq!(summary.end.as_deref(), Some("end-crack-length"));
    summary.peak_load.unwrap()
}

#[test]
fn dcb_peak_is_mesh_objective_once_the_cohesive_zone_is_resolved() {
    let case = Case::load(Path::new(CASE)).unwrap();
    let m = &case.file.materials["AS4-PEEK"];
    let (b, h, a0): (f64, f64, f64) = (case.file.analysis.width, 1.56, 32.9);
    let ei = m.e1 * b * h.powi(3) / 12.0;
    let p_c = (case.file.interface.cohesive.g_ic * b * ei).sqrt()
        / (a0 + root_rotation_chi(m.e1, m.e2, m.g13) * h);
    let zone = RefineZone {
        from: 30.0,
        to: 37.0,
        element: 0.25,
    };
    let (coarse, fine) = (peak(None), peak(Some(zone)));
    println!(
        "peak: 0.5 mm {coarse:.3} N ({:+.3} %), 0.25 mm zone {fine:.3} N ({:+.3} %), CBT {p_c:.3} N; \
         fine/coarse {:+.3} %",
        100.0 * (coarse / p_c - 1.0),
        100.0 * (fine / p_c - 1.0),
        100.0 * (fine / coarse - 1.0)
    );
    assert!((coarse / p_c - 1.0).abs() < 0.01);
    assert!((fine / p_c - 1.0).abs() < 0.01);
    assert!((fine / coarse - 1.0).abs() < 0.01);
}
