//! Unit tests of the interface element.
use super::*;
use crate::interface::law::CohesiveParameters;

fn law(friction: f64) -> InterfaceLaw {
    InterfaceLaw::Cohesive(CohesiveParameters::example(friction, 0.0))
}

/// A curved quadratic interface (mid node off the chord), tilted by 0.4 rad.
fn curved(law: InterfaceLaw) -> InterfaceElement {
    let x = [[0.0, 0.0], [0.49, 0.05], [0.95, 0.32]];
    InterfaceElement::new(3, &[0, 1, 2], &[3, 4, 5], &x, law, 2.0).unwrap()
}

/// Element displacements: the bottom face moves by `base(X)`, the top face additionally by
/// the local opening rotated into the current frame (approximately; the exact opening is
/// whatever the element computes).
fn displacement(
    e: &InterfaceElement,
    base: impl Fn([f64; 2]) -> [f64; 2],
    open: &[[f64; 2]],
) -> Vec<f64> {
    let m = e.point_count();
    let mut u = vec![0.0; 4 * m];
    for j in 0..m {
        let b = base(e.x0[j]);
        u[2 * j] = b[0];
        u[2 * j + 1] = b[1];
        // Open along the reference normal of the chord.
        let (c, s) = (
            0.95f64.hypot(0.32).recip() * 0.95,
            0.95f64.hypot(0.32).recip() * 0.32,
        );
        let (dn, dt) = (open[j][0], open[j][1]);
        u[2 * (m + j)] = b[0] + dt * c - dn * s;
        u[2 * (m + j) + 1] = b[1] + dt * s + dn * c;
    }
    u
}

fn run(e: &InterfaceElement, u: &[f64], committed: &[f64], tangent: Tangent) -> (Output, Vec<f64>) {
    let n = 4 * e.point_count();
    let mut out = Output::new(n);
    let mut trial = committed.to_vec();
    e.evaluate(
        &Request { tangent, dt: 1e-6 },
        u,
        committed,
        &mut trial,
        &mut out,
    )
    .unwrap();
    (out, trial)
}

/// Consistent tangent vs central differences of the force, committed state held fixed;
/// returns the relative error (Frobenius norm of the difference over that of the tangent).
/// h = 1e-9 mm on openings of 1e-4–1e-2 mm: truncation ~(h/δ)² is negligible and the
/// round-off of the quotient, ~1e-16·|f|/h, is what remains: measured 1.6e-8 to 2.5e-8 on
/// every branch. The bound 1e-7 is 4–6× that. What it must catch: a missing frame-rotation
/// term (∂t̂/∂u) is ~1e-3; dropping only the frame's curvature term Aᵀ H_k A of the geometric
/// part (the Hessian of the normal's direction) shows as 5.3e-6 on the softening branch,
/// 50× the bound (it passed the former bound of 1e-6 by 5×).
fn check_tangent(e: &InterfaceElement, u: &[f64], committed: &[f64], label: &str) -> f64 {
    let n = u.len();
    let (out, _) = run(e, u, committed, Tangent::Consistent);
    let h = 1e-9;
    let mut err: f64 = 0.0;
    let norm = out.tangent.iter().map(|v| v * v).sum::<f64>().sqrt();
    for j in 0..n {
        let (mut up, mut um) = (u.to_vec(), u.to_vec());
        up[j] += h;
        um[j] -= h;
        let fp = run(e, &up, committed, Tangent::None).0.force;
        let fm = run(e, &um, committed, Tangent::None).0.force;
        for i in 0..n {
            err += ((fp[i] - fm[i]) / (2.0 * h) - out.tangent[i * n + j]).powi(2);
        }
    }
    let rel = err.sqrt() / norm;
    eprintln!("{label}: relative tangent error {rel:.3e}");
    assert!(rel < 1e-7, "{label}: relative tangent error {rel:.3e}");
    rel
}

/// Drive the element to `u` from a fresh (or given) committed state and commit.
fn commit_at(e: &InterfaceElement, u: &[f64], committed: &[f64]) -> Vec<f64> {
    run(e, u, committed, Tangent::None).1
}

fn fresh(e: &InterfaceElement) -> Vec<f64> {
    let mut h = vec![0.0; e.history_len()];
    e.initial_history(&mut h);
    h
}

/// Large rigid motion applied to the whole element (both faces): a rotation by 1.2 rad and
/// a translation.
fn rigid(theta: f64) -> impl Fn([f64; 2]) -> [f64; 2] {
    move |p: [f64; 2]| {
        let (s, c) = theta.sin_cos();
        [
            c * p[0] - s * p[1] - p[0] + 0.3,
            s * p[0] + c * p[1] - p[1] - 0.1,
        ]
    }
}

#[test]
fn tangent_matches_finite_differences_on_every_branch() {
    let e = curved(law(0.4));
    let base = rigid(0.3);
    let h0 = fresh(&e);
    // Bonded: openings well below the onset (Y/α = 6.65e-4 mm).
    let u = displacement(&e, &base, &[[2e-4, 1e-4], [1e-4, -2e-4], [3e-4, 2e-4]]);
    check_tangent(&e, &u, &h0, "bonded");
    // Softening from the undamaged state: openings past the onset, short of λ_f.
    let u = displacement(&e, &base, &[[1.5e-3, 5e-4], [2e-3, 1e-3], [1.2e-3, -8e-4]]);
    check_tangent(&e, &u, &h0, "softening");
    // Unloading: commit a softened state, then come back part of the way.
    let hs = commit_at(&e, &u, &h0);
    let u = displacement(&e, &base, &[[8e-4, 2e-4], [1e-3, 5e-4], [6e-4, -4e-4]]);
    check_tangent(&e, &u, &hs, "unloading");
    // Contact: compression at the damaged points.
    let u = displacement(&e, &base, &[[-3e-4, 1e-4], [-2e-4, 2e-4], [-4e-4, -1e-4]]);
    check_tangent(&e, &u, &hs, "contact");
    // Release fully (openings far past λ_f), then close under pressure with small sliding.
    let big = displacement(&e, &base, &[[0.1, 0.05], [0.1, 0.05], [0.1, 0.05]]);
    let hr = commit_at(&e, &big, &hs);
    let close = displacement(&e, &base, &[[-3e-4, 0.05], [-3e-4, 0.05], [-3e-4, 0.05]]);
    let hc = commit_at(&e, &close, &hr);
    let u = displacement(
        &e,
        &base,
        &[
            [-3e-4, 0.05 + 1e-5],
            [-2.5e-4, 0.05 + 1e-5],
            [-3.5e-4, 0.05 - 1e-5],
        ],
    );
    check_tangent(&e, &u, &hc, "stick");
    let u = displacement(
        &e,
        &base,
        &[
            [-3e-4, 0.05 + 2e-3],
            [-2.5e-4, 0.05 + 2e-3],
            [-3.5e-4, 0.05 - 2e-3],
        ],
    );
    check_tangent(&e, &u, &hc, "slip");
}

/// A bonded interface under a large rigid rotation (1.2 rad) and translation carries zero
/// traction: the force is zero to round-off (1e-9 N against α·A·(1 mm) = 1e5 N of scale).
#[test]
fn bonded_interface_under_rigid_rotation_has_zero_traction() {
    let e = curved(law(0.0));
    let u = displacement(&e, rigid(1.2), &[[0.0, 0.0]; 3]);
    let (out, _) = run(&e, &u, &fresh(&e), Tangent::None);
    assert!(out.force.iter().all(|f| f.abs() < 1e-9), "{:?}", out.force);
    for d in e.openings(&u) {
        assert!(d[0].abs() < 1e-15 && d[1].abs() < 1e-15);
    }
}

/// The co-rotated frame: an opened element rotated rigidly keeps its local openings
/// (1e-12 relative) and its force rotates with it.
#[test]
fn openings_are_invariant_under_rigid_rotation() {
    let x = [[0.0, 0.0], [0.5, 0.0], [1.0, 0.0]];
    let e = InterfaceElement::new(0, &[0, 1, 2], &[3, 4, 5], &x, law(0.0), 1.0).unwrap();
    let mut u = vec![0.0; 12];
    for j in 0..3 {
        u[2 * (3 + j)] = 1e-4; // δ_t
        u[2 * (3 + j) + 1] = 2e-4; // δ_n
    }
    let d0 = e.openings(&u);
    assert!((d0[1][0] - 2e-4).abs() < 1e-16 && (d0[1][1] - 1e-4).abs() < 1e-16);
    let theta = 2.0f64;
    let (s, c) = theta.sin_cos();
    let mut ur = vec![0.0; 12];
    for node in 0..6 {
        let p = x[node % 3];
        let cur = [p[0] + u[2 * node], p[1] + u[2 * node + 1]];
        ur[2 * node] = c * cur[0] - s * cur[1] - p[0];
        ur[2 * node + 1] = s * cur[0] + c * cur[1] - p[1];
    }
    for (a, b) in d0.iter().zip(e.openings(&ur)) {
        assert!(
            (a[0] - b[0]).abs() < 1e-12 * a[0].abs() && (a[1] - b[1]).abs() < 1e-12 * a[1].abs()
        );
    }
}

/// A uniform bonded normal opening δ on a straight element gives a total top-face force
/// α δ W L: the nodal weights integrate the constant exactly.
#[test]
fn uniform_opening_force_integrates_exactly() {
    let (l, w, dn) = (2.0, 3.0, 1e-4);
    for m in [2usize, 3] {
        let x: Vec<[f64; 2]> = (0..m)
            .map(|j| [l * j as f64 / (m - 1) as f64, 0.0])
            .collect();
        let bottom: Vec<usize> = (0..m).collect();
        let top: Vec<usize> = (m..2 * m).collect();
        let e = InterfaceElement::new(0, &bottom, &top, &x, law(0.0), w).unwrap();
        let mut u = vec![0.0; 4 * m];
        for j in 0..m {
            u[2 * (m + j) + 1] = dn;
        }
        let (out, _) = run(&e, &u, &fresh(&e), Tangent::None);
        let top_force: f64 = (0..m).map(|j| out.force[2 * (m + j) + 1]).sum();
        let expected = 1e5 * dn * w * l;
        assert!(
            (top_force - expected).abs() < 1e-12 * expected,
            "m = {m}: {top_force} vs {expected}"
        );
        assert!((out.energies.stored - 0.5 * 1e5 * dn * dn * w * l).abs() < 1e-12);
    }
}

/// The spring frequency bound: a 2-node element with equal masses m at both faces, α, A = W L/2
/// per point: ω = sqrt(α A · 2/m).
#[test]
fn max_frequency_of_penalty_spring() {
    let e = InterfaceElement::new(
        0,
        &[0, 1],
        &[2, 3],
        &[[0.0, 0.0], [1.0, 0.0]],
        law(0.0),
        2.0,
    )
    .unwrap();
    let m = 1e-6;
    let omega = e.max_frequency(&[m; 4]);
    assert!((omega - (1e5 * 1.0 * 2.0 / m).sqrt()).abs() < 1e-9 * omega);
}

/// Wrong node counts are rejected with a message naming the element.
#[test]
fn bad_node_counts_are_rejected() {
    let err = InterfaceElement::new(9, &[0, 1], &[2], &[[0.0, 0.0], [1.0, 0.0]], law(0.0), 1.0)
        .unwrap_err();
    assert!(err.to_string().contains("interface element 9"), "{err}");
}

/// Linear kinematics (`use_reference_frame`): a bonded element is a linear spring. The force
/// of a superposition is the sum of the forces (round-off, 1e-12 of the force scale), the
/// tangent is the same matrix at any displacement and equals the central differences, and the
/// openings are the reference-frame projections of Δ (a rigid rotation now strains it: the
/// reference frame is not objective, as small-strain solids are not).
#[test]
fn reference_frame_element_is_a_linear_spring() {
    let mut e = curved(law(0.0));
    e.use_reference_frame();
    let h0 = fresh(&e);
    let u1 = displacement(&e, rigid(0.3), &[[2e-4, 1e-4], [1e-4, -2e-4], [3e-4, 2e-4]]);
    let u2 = displacement(
        &e,
        rigid(-0.2),
        &[[-1e-4, 3e-4], [2e-4, 1e-4], [-2e-4, -1e-4]],
    );
    let sum: Vec<f64> = u1.iter().zip(&u2).map(|(a, b)| a + b).collect();
    let (o1, _) = run(&e, &u1, &h0, Tangent::Consistent);
    let (o2, _) = run(&e, &u2, &h0, Tangent::Consistent);
    let (os, _) = run(&e, &sum, &h0, Tangent::Consistent);
    let scale = os.force.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for i in 0..os.force.len() {
        assert!((os.force[i] - o1.force[i] - o2.force[i]).abs() < 1e-12 * scale);
    }
    let kscale = o1.tangent.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (a, b) in o1.tangent.iter().zip(&o2.tangent) {
        assert!((a - b).abs() < 1e-12 * kscale, "tangent depends on u");
    }
    check_tangent(&e, &sum, &h0, "reference frame");
    // Reference frame: δ = (n̂₀·Δ, t̂₀·Δ) with the frame of the undeformed mid-line. The same
    // relative displacement Δ with a 0.3 rad rigid rotation of the mid-line gives the same
    // openings here, and different ones in the co-rotated frame (by about 0.3 |Δ|).
    let open = [[1e-3, 2e-4]; 3];
    let still = displacement(&e, |_| [0.0, 0.0], &open);
    let turned = displacement(&e, rigid(0.3), &open);
    let co_rotated = curved(law(0.0));
    let pairs = e.openings(&still).into_iter().zip(e.openings(&turned));
    let co_pairs = co_rotated
        .openings(&still)
        .into_iter()
        .zip(co_rotated.openings(&turned));
    for ((a, b), (c, d)) in pairs.zip(co_pairs) {
        assert!((a[0] - b[0]).abs() < 1e-15 && (a[1] - b[1]).abs() < 1e-15);
        assert!((c[0] - d[0]).abs().max((c[1] - d[1]).abs()) > 1e-4);
    }
}
