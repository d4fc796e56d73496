//! The shipped ENF specimen's first delamination load is the same with the crack faces'
//! contact as exact QP constraints (`contact = "qp"`, the default) and as penalty springs of
//! the interface law (`contact = "penalty"`).
//!
//! **Reference.** Two formulations of the same frictional contact (μ = 0.3, total-Lagrangian
//! kinematics): the penalty α_n = 1.52e6 N/mm³ lets the faces interpenetrate by p/α_n
//! (a few 1e-7 mm at these pressures), which changes the arms' curvatures by a relative
//! amount of that order; the first-failure load of the two must agree to far better than the
//! step control's resolution. docs/verification.md §5 quotes the two figures.
//!
//! **Model.** `cases/verification/enf-t300-first-delamination.toml` as shipped (20 force steps to 2000 N, stop at the
//! first failure), once as is, once with `contact = "penalty"`.
//!
//! **Checked.** Both runs fail first by delamination; the two loads agree within 0.1 %
//! (measured 0.03 %: 171.82 N against 171.87 N; three times that, the bound still fails if
//! the penalty run takes the 0.8 mm-penetration predictor that gave 170.22 N before the
//! energy-criterion fix, 0.9 % off); each load is within 0.5 % of the figure the docs quote
//! (a drift pin: the figure comes from the step control's extrapolation of the last intact
//! step, whose error is this order, and is re-measured when the control changes).
use std::path::Path;

use delam::case::Case;
use delam::case::schema::{Driver, QuasiStaticContact};

const CASE: &str = "cases/verification/enf-t300-first-delamination.toml";

fn first_delamination(contact: QuasiStaticContact) -> f64 {
    let mut case = Case::load(Path::new(CASE)).unwrap();
    let Some(Driver::QuasiStatic(settings)) = &mut case.file.driver else {
        panic!("quasi-static case");
    };
    settings.contact = contact;
    let out = std::env::temp_dir().join(format!(
        "delam-enf-first-{}-{contact:?}",
        std::process::id()
    ));
    let s = delam::driver::quasi_static::run(&case, &out).unwrap();
    std::fs::remove_dir_all(&out).ok();
    assert_eq!(s.failure_mode, "delamination", "{contact:?}");
    s.delamination_load.unwrap()
}

#[test]
fn enf_first_delamination_is_the_same_with_qp_and_penalty_contact() {
    let qp = first_delamination(QuasiStaticContact::Qp);
    let penalty = first_delamination(QuasiStaticContact::Penalty);
    let diff = penalty / qp - 1.0;
    println!("first delamination: QP {qp:.2} N, penalty {penalty:.2} N ({diff:+.4e})");
    assert!(diff.abs() < 1e-3, "QP {qp} N vs penalty {penalty} N");
    // The figures of docs/verification.md §5 (drift pin, see the header).
    for (what, load, quoted) in [("QP", qp, 171.82), ("penalty", penalty, 171.87)] {
        assert!(
            (load / quoted - 1.0).abs() < 5e-3,
            "{what}: {load:.2} N, docs quote {quoted} N"
        );
    }
}
