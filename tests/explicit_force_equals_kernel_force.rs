//! The explicit driver's internal force (SoA Q9 batches, interface fast path, node sums)
//! equals the general kernels' force (the Newton driver's assembly) to round-off.
//!
//! Reference: the general kernel path, [`Kernel::evaluate`] through
//! `model::assembly::Assembly` — the force that the quasi-static driver converges. The lead's
//! cross-driver test holds a converged quasi-static state under the explicit driver and
//! expects it to stay at rest, which needs the two forces to agree to round-off.
//!
//! Problem: the shipped curved bend `cases/chang-springer/bend-a90-rh1-out.toml` (8 plies of
//! curved, non-affine Q9 whose ply axis turns along the arc; 7 cohesive interfaces), under a
//! deformation made of a rigid rotation of 0.4 rad (total Lagrangian only), a smooth bending
//! field and a node-by-node scatter (2e-4 mm at every seventh node, 1e-7 mm elsewhere) that
//! opens and shears the interface points — some far past onset, most intact, so that both the
//! intact fast path and the softening branch run.
//! The same on the straight ENF specimen (`cases/verification/enf-t300-first-delamination.toml`), whose affine elements
//! go into uniform batches (J⁻¹ and Dg once per element). Checked, for linear and
//! total-Lagrangian kinematics: ‖f_explicit − f_kernel‖ / ‖f_kernel‖
//! ≤ 1e-12 and the strain and interface energies to the same relative tolerance.
//! Tolerance: both sides form the displacement gradient H = G J⁻¹ with the same arithmetic,
//! so the strains are equal to the bit; the stress and the force are summed in a different
//! order (w Dg E against w (Dg E), Q ∂N/∂ξ against Bᵀ S), a few ulps of the element terms.
//! The bound, 1e-12, is the one the cross-driver test needs (a converged Newton residual is
//! far larger). Measured: bend 1.0e-16 (linear), 1.5e-16 (total Lagrangian); ENF 1.6e-16,
//! 6.1e-16.

use std::path::Path;

use delam::case::Case;
use delam::element::Kinematics;
use delam::element::q9_batch::Q9Batches;
use delam::kernel::{Request, Tangent};
use delam::model::Model;
use delam::model::assembly::Assembly;
use delam::model::explicit_assembly::ExplicitAssembly;

fn relative(a: &[f64], b: &[f64]) -> f64 {
    let d: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let n: f64 = b.iter().map(|y| y * y).sum();
    (d / n).sqrt()
}

/// Returns (batches, uniform batches) of the case's solids.
fn check(file: &str, kinematics: Kinematics, rotation: f64) -> (usize, usize) {
    let mut case = Case::load(Path::new(file)).unwrap();
    case.file.analysis.kinematics = kinematics;
    let mut model = Model::build(&case).unwrap();
    let (c, s) = (rotation.cos(), rotation.sin());
    let u: Vec<f64> = model
        .mesh
        .nodes
        .iter()
        .enumerate()
        .flat_map(|(n, x)| {
            let rigid = [c * x[0] - s * x[1] - x[0], s * x[0] + c * x[1] - x[1]];
            let bend = [1e-3 * x[0] * x[1], -5e-4 * x[0] * x[0]];
            // Every seventh node far past onset, the others well below it.
            let a = if n % 7 == 0 { 2e-4 } else { 1e-7 };
            let scatter = [a * (n as f64 * 0.37).sin(), a * (n as f64 * 0.91).cos()];
            [
                rigid[0] + bend[0] + scatter[0],
                rigid[1] + bend[1] + scatter[1],
            ]
        })
        .collect();
    let n = model.dof_count();
    let dt = 1e-7;
    let mut general = Assembly::new(&model, &[]).unwrap();
    let e_ref = general
        .evaluate(
            &mut model,
            &u,
            Request {
                tangent: Tangent::None,
                dt,
            },
        )
        .unwrap();
    let mut f_ref = vec![0.0; n];
    general.force_into(&model, &mut f_ref);
    let mut fast = ExplicitAssembly::new(&model).unwrap();
    let mut f = vec![0.0; n];
    let e = fast.evaluate(&mut model, &u, dt, &mut f).unwrap();
    let points = model.history.len() / 9;
    let softening = (0..points)
        .filter(|&p| model.history.trial(9 * p..9 * p + 9)[0] > 0.0)
        .count();
    let err = relative(&f, &f_ref);
    eprintln!(
        "{kinematics:?}: relative force difference {err:.2e}, {softening} of {points} points \
         softening, \
         strain {:.6e} / {:.6e}, interface {:.6e} / {:.6e}",
        e.strain, e_ref.strain, e.interface.stored, e_ref.interface.stored
    );
    assert!(
        softening > 0 && softening < points / 2,
        "some points past onset, most intact: {softening} of {points}"
    );
    assert!(err <= 1e-12, "force differs by {err:e}");
    assert!(((e.strain - e_ref.strain) / e_ref.strain).abs() <= 1e-12);
    let (a, b) = (e.interface.stored, e_ref.interface.stored);
    assert!(((a - b) / b).abs() <= 1e-12);
    let (a, b) = (e.interface.fracture, e_ref.interface.fracture);
    assert!((a - b).abs() <= 1e-12 * b.abs());
    Q9Batches::new(&model.solids).counts()
}

const BEND: &str = "cases/chang-springer/bend-a90-rh1-out.toml";
const ENF: &str = "cases/verification/enf-t300-first-delamination.toml";

#[test]
fn linear_explicit_force_equals_kernel_force() {
    check(BEND, Kinematics::Linear, 0.0);
}

#[test]
fn total_lagrangian_explicit_force_equals_kernel_force_under_rotation() {
    check(BEND, Kinematics::TotalLagrangian, 0.4);
}

/// The straight ENF (`cases/verification/enf-t300-first-delamination.toml`: 960 affine Q9 of 0° plies, a 40 mm initial
/// crack): every batch is uniform (J⁻¹ and Dg stored once per element), and the force is the
/// general kernels' all the same, linear and total Lagrangian under the rotation.
#[test]
fn uniform_batches_of_a_straight_laminate_give_the_kernel_force() {
    for (kinematics, rotation) in [
        (Kinematics::Linear, 0.0),
        (Kinematics::TotalLagrangian, 0.4),
    ] {
        let (batches, uniform) = check(ENF, kinematics, rotation);
        assert_eq!(uniform, batches, "every batch of the ENF should be uniform");
    }
}
