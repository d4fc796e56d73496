//! Unit tests of the Q9 solid element.
use super::*;
use crate::kernel::{Request, Tangent};
use crate::material::ply::YC_CLASSIC;
use crate::material::{SectionLaw, SectionModel, t300_1034c};
use nalgebra::{DMatrix, DVector};

fn section(angle: f64, model: SectionModel) -> Arc<SectionLaw> {
    Arc::new(SectionLaw::new(&t300_1034c(YC_CLASSIC), angle, model).unwrap())
}

/// Q9 nodes of the bilinear image of the reference square with the given corners, with the
/// mid-side and centre nodes optionally pushed off by `bulge` (curved edges).
fn quad(corners: [[f64; 2]; 4], bulge: f64) -> [[f64; 2]; 9] {
    let mut x = [[0.0; 2]; 9];
    for (a, p) in crate::element::shape::Q9_NODES.iter().enumerate() {
        let n = [
            0.25 * (1.0 - p[0]) * (1.0 - p[1]),
            0.25 * (1.0 + p[0]) * (1.0 - p[1]),
            0.25 * (1.0 + p[0]) * (1.0 + p[1]),
            0.25 * (1.0 - p[0]) * (1.0 + p[1]),
        ];
        for r in 0..2 {
            x[a][r] = (0..4).map(|c| n[c] * corners[c][r]).sum();
        }
        if a >= 4 {
            x[a][0] += bulge * (a as f64 - 5.5);
            x[a][1] -= 0.7 * bulge * (a as f64 - 6.0);
        }
    }
    x
}

fn evaluate(e: &Quad9, u: &[f64], tangent: Tangent) -> Output {
    let mut out = Output::new(18);
    let req = Request { tangent, dt: 0.0 };
    e.evaluate(&req, u, &[], &mut [], &mut out).unwrap();
    out
}

fn distorted(kin: Kinematics, angle_deg: f64) -> Quad9 {
    let x = quad([[0.0, 0.0], [2.2, 0.3], [2.5, 1.4], [-0.2, 1.1]], 0.08);
    let phi = 0.35;
    Quad9::new(
        0,
        std::array::from_fn(|i| i),
        x,
        section(angle_deg, SectionModel::PlaneStrain),
        move |p| phi + 0.1 * p[0],
        3.0,
        kin,
    )
    .unwrap()
}

/// A smooth, finite (not infinitesimal) pre-deformation.
fn predeformation(e: &Quad9, scale: f64) -> Vec<f64> {
    let _ = e;
    (0..18)
        .map(|i| scale * (0.3 * (i as f64 * 1.7).sin() + 0.05 * i as f64))
        .collect()
}

/// The consistent tangent equals central differences of the internal force. Central
/// differences with h = 1e-6 · (element size) have truncation error O(h²) ~ 1e-12 and round-off
/// ~1e-16/h ~ 1e-10 relative, so 1e-6 leaves margin while catching any missing term (the
/// geometric stiffness alone is ~1e-2 of K at this pre-deformation).
#[test]
fn tangent_matches_finite_differences_linear_and_nonlinear() {
    for kin in [Kinematics::Linear, Kinematics::TotalLagrangian] {
        for angle in [0.0, 30.0, 90.0] {
            let e = distorted(kin, angle);
            let u = predeformation(&e, 0.05);
            let k = evaluate(&e, &u, Tangent::Consistent).tangent;
            let h = 1e-6;
            let mut err: f64 = 0.0;
            let norm = k.iter().map(|v| v * v).sum::<f64>().sqrt();
            for j in 0..18 {
                let (mut up, mut um) = (u.clone(), u.clone());
                up[j] += h;
                um[j] -= h;
                let fp = evaluate(&e, &up, Tangent::None).force;
                let fm = evaluate(&e, &um, Tangent::None).force;
                for i in 0..18 {
                    let fd = (fp[i] - fm[i]) / (2.0 * h);
                    err += (fd - k[i * 18 + j]).powi(2);
                }
            }
            let rel = err.sqrt() / norm;
            assert!(
                rel < 1e-6,
                "{kin:?} {angle}°: relative tangent error {rel:.3e}"
            );
        }
    }
}

/// A total-Lagrangian element rotated rigidly by 90° (and by 37°) has zero internal force:
/// |f| / (E·area) at the level of round-off (1e-10), whereas a linear element would see strains
/// of order 1.
#[test]
fn rigid_rotation_gives_zero_internal_force() {
    let e = distorted(Kinematics::TotalLagrangian, 30.0);
    let x = quad([[0.0, 0.0], [2.2, 0.3], [2.5, 1.4], [-0.2, 1.1]], 0.08);
    for theta in [std::f64::consts::FRAC_PI_2, 37f64.to_radians()] {
        let (s, c) = theta.sin_cos();
        let u: Vec<f64> = (0..18)
            .map(|i| {
                let p = x[i / 2];
                if i % 2 == 0 {
                    c * p[0] - s * p[1] - p[0]
                } else {
                    s * p[0] + c * p[1] - p[1]
                }
            })
            .collect();
        let f = evaluate(&e, &u, Tangent::None).force;
        let fmax = f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            fmax < 1e-10 * 146800.0,
            "rotation {theta}: max |f| = {fmax:e}"
        );
    }
    // The linear element is not objective: the same 90° rotation gives a large force.
    let lin = distorted(Kinematics::Linear, 30.0);
    let u: Vec<f64> = (0..18)
        .map(|i| {
            if i % 2 == 0 {
                -x[i / 2][1] - x[i / 2][0]
            } else {
                x[i / 2][0] - x[i / 2][1]
            }
        })
        .collect();
    let f = evaluate(&lin, &u, Tangent::None).force;
    assert!(f.iter().fold(0.0f64, |m, v| m.max(v.abs())) > 100.0);
}

/// Small dense solver for tests: assemble elements, fix `fixed` DOFs to `values`, solve.
fn solve(elements: &[Quad9], ndof: usize, fixed: &[(usize, f64)], load: &[f64]) -> DVector<f64> {
    let mut k = DMatrix::<f64>::zeros(ndof, ndof);
    let u0 = vec![0.0; 18];
    for e in elements {
        let t = evaluate(e, &u0, Tangent::Consistent).tangent;
        let dofs: Vec<usize> = e.nodes().iter().flat_map(|&n| [2 * n, 2 * n + 1]).collect();
        for i in 0..18 {
            for j in 0..18 {
                k[(dofs[i], dofs[j])] += t[i * 18 + j];
            }
        }
    }
    let mut rhs = DVector::from_column_slice(load);
    let mut is_fixed = vec![None; ndof];
    for &(d, v) in fixed {
        is_fixed[d] = Some(v);
    }
    for d in 0..ndof {
        if let Some(v) = is_fixed[d] {
            for i in 0..ndof {
                rhs[i] -= k[(i, d)] * v;
            }
        }
    }
    for d in 0..ndof {
        if let Some(v) = is_fixed[d] {
            for i in 0..ndof {
                k[(i, d)] = 0.0;
                k[(d, i)] = 0.0;
            }
            k[(d, d)] = 1.0;
            rhs[d] = v;
        }
    }
    k.lu().solve(&rhs).unwrap()
}

/// Patch test (Irons): a 2 × 2 patch of distorted, curved-edged Q9 elements with a linear
/// displacement field prescribed on its boundary reproduces the field inside and a constant
/// stress everywhere, to round-off (1e-9 relative to the strain of 1e-3).
#[test]
fn patch_test_linear_field_gives_constant_stress() {
    // 5 × 5 grid of nodes with an interior node moved off centre.
    let mut grid = [[[0.0; 2]; 5]; 5];
    for (i, row) in grid.iter_mut().enumerate() {
        for (j, p) in row.iter_mut().enumerate() {
            *p = [j as f64 * 0.5, i as f64 * 0.5];
        }
    }
    // Distort: move the patch's centre node and bend the mid-side nodes.
    grid[2][2] = [1.13, 0.87];
    grid[1][2][0] += 0.06;
    grid[2][1][1] -= 0.05;
    grid[3][2][0] -= 0.04;
    grid[2][3][1] += 0.07;
    grid[1][1] = [0.55, 0.47];
    grid[3][3] = [1.45, 1.52];
    let id = |i: usize, j: usize| i * 5 + j;
    let sec = section(30.0, SectionModel::PlaneStress);
    let mut elements = Vec::new();
    for (ei, ej) in [(0, 0), (0, 2), (2, 0), (2, 2)] {
        let loc = [
            (0, 0),
            (0, 2),
            (2, 2),
            (2, 0),
            (0, 1),
            (1, 2),
            (2, 1),
            (1, 0),
            (1, 1),
        ];
        let nodes = loc.map(|(di, dj)| id(ei + di, ej + dj));
        let x = loc.map(|(di, dj)| grid[ei + di][ej + dj]);
        elements
            .push(Quad9::new(0, nodes, x, sec.clone(), |_| 0.2, 1.0, Kinematics::Linear).unwrap());
    }
    let field = |p: [f64; 2]| {
        [
            1e-3 * (0.1 + 1.0 * p[0] + 0.4 * p[1]),
            1e-3 * (-0.2 + 0.3 * p[0] - 0.5 * p[1]),
        ]
    };
    let mut fixed = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            if i == 0 || j == 0 || i == 4 || j == 4 {
                let v = field(grid[i][j]);
                fixed.push((2 * id(i, j), v[0]));
                fixed.push((2 * id(i, j) + 1, v[1]));
            }
        }
    }
    let u = solve(&elements, 50, &fixed, &[0.0; 50]);
    for i in 1..4 {
        for j in 1..4 {
            let v = field(grid[i][j]);
            assert!((u[2 * id(i, j)] - v[0]).abs() < 1e-12);
            assert!((u[2 * id(i, j) + 1] - v[1]).abs() < 1e-12);
        }
    }
    let mut reference: Option<PointStress> = None;
    for e in &elements {
        let ue: Vec<f64> = e
            .nodes()
            .iter()
            .flat_map(|&n| [u[2 * n], u[2 * n + 1]])
            .collect();
        for s in e.stresses(&ue).unwrap() {
            let r = *reference.get_or_insert(s);
            for (a, b) in [
                (s.along_ply, r.along_ply),
                (s.through_thickness, r.through_thickness),
                (s.interlaminar_shear, r.interlaminar_shear),
            ] {
                assert!((a - b).abs() < 1e-9 * r.along_ply.abs(), "{a} vs {b}");
            }
        }
    }
    assert!(reference.unwrap().along_ply.abs() > 1.0);
}

/// A free Q9 element has exactly three zero-energy modes (two translations, one rotation):
/// three eigenvalues below 1e-10·λ_max and the fourth above 1e-4·λ_max (the softest
/// deformation mode of this element is ~1e-2·λ_max, so the gap is unambiguous).
#[test]
fn free_element_has_exactly_three_rigid_modes() {
    for angle in [0.0, 90.0] {
        let e = distorted(Kinematics::Linear, angle);
        let k = evaluate(&e, &[0.0; 18], Tangent::Consistent).tangent;
        let eig = SymmetricEigen::new(SMatrix::<f64, 18, 18>::from_row_slice(&k));
        let mut ev: Vec<f64> = eig.eigenvalues.iter().copied().collect();
        ev.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let max = ev[17];
        assert!(ev[..3].iter().all(|v| v.abs() < 1e-10 * max), "{ev:?}");
        assert!(
            ev[3] > 1e-4 * max,
            "fourth eigenvalue {} vs max {max}",
            ev[3]
        );
    }
}

/// Cantilever ply, one Q9 through the thickness, element aspect ratio 10 (and 100, to show
/// there is no shear locking), orthotropic (0° T300/1034-C, plane stress, E₁/G₁₃ ≈ 24), clamped
/// as in beam theory at x = 0, parabolic shear traction P at the tip.
/// Timoshenko: δ = PL³/(3E₁I) + PL/(κG₁₃A), κ = 5/6. The exact deflection is cubic in x and Q9
/// interpolates v quadratically, so the error falls as 1/n² (measured: −3.09 % with 2 elements,
/// −0.78 % with 4, −0.13 % with 10 at aspect 10; −0.25 % with 10 at aspect 100). The design
/// bound is 3 %; each mesh is held to about 1.3–1.6× its measured error instead (1 %, 0.2 %,
/// 0.4 %), so that a change of the element's bending or shear stiffness of a few tenths of a
/// per cent fails; and the error must fall at least 4× from 4 to 10 elements (1/n² gives
/// 6.25×, a first-order error 2.5×).
#[test]
fn cantilever_matches_timoshenko() {
    let sec = section(0.0, SectionModel::PlaneStress);
    let mut errors = Vec::new();
    for (n_el, aspect, bound) in [(4usize, 10.0, 0.01), (10, 10.0, 0.002), (10, 100.0, 0.004)] {
        let (h, w, p) = (1.0, 2.0, 1.0);
        let le = aspect * h;
        let l = le * n_el as f64;
        // Nodes: columns 0..=2n, rows 0..=2 (y = -h/2, 0, h/2).
        let ncol = 2 * n_el + 1;
        let id = |c: usize, r: usize| c * 3 + r;
        let xy = |c: usize, r: usize| [c as f64 * le / 2.0, (r as f64 - 1.0) * h / 2.0];
        let mut elements = Vec::new();
        for e in 0..n_el {
            let c0 = 2 * e;
            let loc = crate::element::shape::Q9_IJ;
            let nodes = loc.map(|(dc, r)| id(c0 + dc, r));
            let x = loc.map(|(dc, r)| xy(c0 + dc, r));
            elements.push(
                Quad9::new(e, nodes, x, sec.clone(), |_| 0.0, w, Kinematics::Linear).unwrap(),
            );
        }
        let ndof = 2 * 3 * ncol;
        // Timoshenko's clamp: the root section stays plane and normal to the axis (u = 0 at
        // every root node), the axis point is held (v = 0 at the mid node); the section may
        // shear there, as in beam theory.
        let mut fixed: Vec<(usize, f64)> = (0..3).map(|r| (2 * id(0, r), 0.0)).collect();
        fixed.push((2 * id(0, 1) + 1, 0.0));
        // Consistent nodal forces of τ(y) = 3P/(2A)(1 − 4y²/h²) on the quadratic tip edge.
        let mut load = vec![0.0; ndof];
        for (g, wg) in GAUSS3_POINTS.iter().zip(GAUSS3_WEIGHTS) {
            let y = g * h / 2.0;
            let tau = 1.5 * p / (w * h) * (1.0 - 4.0 * y * y / (h * h));
            let n = crate::element::shape::line3(*g);
            for r in 0..3 {
                load[2 * id(ncol - 1, r) + 1] += n[r] * tau * w * wg * h / 2.0;
            }
        }
        let u = solve(&elements, ndof, &fixed, &load);
        let tip = u[2 * id(ncol - 1, 1) + 1];
        let m = t300_1034c(YC_CLASSIC);
        let i = w * h.powi(3) / 12.0;
        let reference = p * l.powi(3) / (3.0 * m.e1 * i) + p * l / (5.0 / 6.0 * m.g13 * w * h);
        let err = (tip - reference) / reference;
        eprintln!(
            "cantilever, {n_el} elements of aspect {aspect}: {:+.3} % from Timoshenko",
            100.0 * err
        );
        assert!(
            err.abs() < bound,
            "{n_el} elements of aspect {aspect}: tip {tip:e} vs Timoshenko {reference:e} ({:.2} %)",
            100.0 * err
        );
        errors.push(err.abs());
    }
    assert!(
        errors[0] >= 4.0 * errors[1],
        "the error must fall as 1/n²: {errors:?}"
    );
}

/// Objectivity of the material frame: the same element rotated rigidly by β with its ply axis
/// rotated by β, under the rotated deformation, gives the same material-frame stresses
/// (round-off, 1e-9 relative); and a rigid rotation superposed on a deformed TL element
/// leaves them unchanged too.
#[test]
fn rotated_frame_gives_same_material_stresses() {
    let x = quad([[0.0, 0.0], [2.0, 0.0], [2.0, 0.5], [0.0, 0.5]], 0.0);
    let sec = section(30.0, SectionModel::PlaneStrain);
    let strain_field = |p: [f64; 2]| [2e-3 * p[0] + 1e-3 * p[1], -5e-4 * p[1] + 3e-4 * p[0] * p[0]];
    let e0 = Quad9::new(
        0,
        std::array::from_fn(|i| i),
        x,
        sec.clone(),
        |_| 0.0,
        1.0,
        Kinematics::TotalLagrangian,
    )
    .unwrap();
    let u0: Vec<f64> = (0..18).map(|i| strain_field(x[i / 2])[i % 2]).collect();
    let s0 = e0.stresses(&u0).unwrap();
    let beta = 1.1f64;
    let (sb, cb) = beta.sin_cos();
    let rot = |v: [f64; 2]| [cb * v[0] - sb * v[1], sb * v[0] + cb * v[1]];
    let xr = x.map(rot);
    let e1 = Quad9::new(
        0,
        std::array::from_fn(|i| i),
        xr,
        sec,
        move |_| beta,
        1.0,
        Kinematics::TotalLagrangian,
    )
    .unwrap();
    let u1: Vec<f64> = (0..18)
        .map(|i| rot(strain_field(x[i / 2]))[i % 2])
        .collect();
    let s1 = e1.stresses(&u1).unwrap();
    // Superpose a rigid rotation γ on the deformed, rotated element: x = R_γ(X + u).
    let gamma = -0.6f64;
    let (sg, cg) = gamma.sin_cos();
    let u2: Vec<f64> = (0..18)
        .map(|i| {
            let a = i / 2;
            let cur = [xr[a][0] + u1[2 * a], xr[a][1] + u1[2 * a + 1]];
            let r = [cg * cur[0] - sg * cur[1], sg * cur[0] + cg * cur[1]];
            r[i % 2] - xr[a][i % 2]
        })
        .collect();
    let s2 = e1.stresses(&u2).unwrap();
    for ((a, b), c) in s0.iter().zip(&s1).zip(&s2) {
        for k in 0..6 {
            let scale = a.material.abs().max();
            assert!((a.material[k] - b.material[k]).abs() < 1e-9 * scale);
            assert!((a.material[k] - c.material[k]).abs() < 1e-9 * scale);
        }
        assert!(a.width.abs() > 0.0, "plane strain carries a width stress");
    }
}

/// HRZ lumped masses are positive and add up to ρ·W·A; on an affine element (a
/// parallelogram: constant det J) they are the closed-form HRZ fractions of ρ·W·A; the
/// element bound on ω_max is the true stability limit of central differences on the free
/// element: 0.98 × 2/ω_max stays bounded over 5000 steps, 1.02 × 2/ω_max grows by orders of
/// magnitude.
#[test]
fn lumped_mass_and_stable_step_are_right() {
    let e = distorted(Kinematics::Linear, 0.0);
    let m = e.nodal_masses();
    assert!(m.iter().all(|&v| v > 0.0));
    let area: f64 = e.points.iter().map(|g| g.weight).sum();
    let rho = 1.55e-9;
    assert!((m.iter().sum::<f64>() - rho * area).abs() < 1e-12 * rho * area);
    // Closed form on a parallelogram, 2 × 1.2 mm, W = 3 mm: the consistent diagonal
    // ∫ρW N_a² dA = ρW det J (∫l_i²)(∫l_j²) with ∫l_±² = 4/15, ∫l_0² = 16/15 over [−1, 1]
    // (3-point Gauss integrates these quartics exactly), whose sum is (24/15)²; scaled to
    // ρWA: corners 1/36, mid-sides 1/9, centre 4/9 of ρWA. 1e-12: round-off of the sums.
    let x = quad([[0.0, 0.0], [2.0, 0.0], [2.6, 1.2], [0.6, 1.2]], 0.0);
    let (w, a) = (3.0, 2.4);
    let sec = section(30.0, SectionModel::PlaneStrain);
    let p = Quad9::new(
        0,
        std::array::from_fn(|i| i),
        x,
        sec,
        |_| 0.2,
        w,
        Kinematics::Linear,
    )
    .unwrap();
    let total = rho * w * a;
    for (node, &mass) in p.nodal_masses().iter().enumerate() {
        let fraction = match node {
            0..=3 => 1.0 / 36.0,
            4..=7 => 1.0 / 9.0,
            _ => 4.0 / 9.0,
        };
        assert!(
            (mass - fraction * total).abs() < 1e-12 * total,
            "node {node}: {mass:e} vs {:e}",
            fraction * total
        );
    }
    let k = evaluate(&e, &[0.0; 18], Tangent::Consistent).tangent;
    let omega = e.max_frequency(&[]);
    let growth = |factor: f64| {
        let dt = factor * 2.0 / omega;
        let mut u: Vec<f64> = (0..18).map(|i| 1e-6 * ((i * 7 % 5) as f64 - 2.0)).collect();
        let mut v = [0.0; 18];
        let mut peak: f64 = 0.0;
        for _ in 0..5000 {
            for i in 0..18 {
                let f: f64 = (0..18).map(|j| k[i * 18 + j] * u[j]).sum();
                v[i] -= dt * f / m[i / 2];
            }
            for i in 0..18 {
                u[i] += dt * v[i];
            }
            peak = peak.max(u.iter().fold(0.0f64, |a, b| a.max(b.abs())));
        }
        peak / 2e-6
    };
    assert!(growth(0.98) < 100.0);
    assert!(growth(1.02) > 1e6);
}

/// An inverted element is rejected at construction with its id in the message.
#[test]
fn inverted_element_is_rejected() {
    let mut x = quad([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], 0.0);
    x.swap(1, 3);
    let err = Quad9::new(
        7,
        std::array::from_fn(|i| i),
        x,
        section(0.0, SectionModel::PlaneStrain),
        |_| 0.0,
        1.0,
        Kinematics::Linear,
    )
    .unwrap_err();
    assert!(err.to_string().contains("element 7"), "{err}");
}
