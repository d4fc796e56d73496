//! One Newton iteration of the shipped bend case `bend-a90-rh1-out` (8 plies, 448 Q9,
//! 392 interface elements, 5 376 free DOFs): parallel assembly of force + consistent tangent,
//! and the numeric sparse Cholesky factorization with the symbolic analysis reused.
//!
//! One contact iteration of the shipped ENF (`cases/verification/enf-t300-first-delamination.toml`: 960 Q9, a 40 mm crack
//! whose released points make 81 contact couples with μ = 0.3, so 162 columns on 324 contact
//! equations): the numeric Cholesky with the fill-reducing order and with the contact
//! equations ordered last (the driver's order once contact rows exist), the numeric LU the
//! driver falls back to for an unsymmetric (softening) tangent, the bordered factorization
//! that replaces it (secant Cholesky + Woodbury on a 20-equation border) and one solve with
//! each, the condensation
//! S = C K⁻¹ Cᵀ by column solves and from the factor's trailing block, a cold QP on it
//! (clarabel), a whole QP iteration (factorization + condensation + QP), and one active-set
//! solve with every couple closed and sticking (the Newton driver's usual correction) both ways.
use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
#[path = "support/newton_state.rs"]
mod newton_state;
use delam::case::Case;
use delam::contact::{
    CondensedSystem, ContactProblem, Friction, InterfaceCouples, QpSettings, touched_equations,
};
use delam::driver::contact_step::active_set_correction;
use delam::interface::element::ReleasedContact;
use delam::kernel::{Request, Tangent};
use delam::linear::CholeskySolver;
use delam::model::Model;
use delam::model::assembly::Assembly;
use newton_state::newton_state;

fn bench(c: &mut Criterion) {
    let (mut model, mut asm, u) = newton_state("cases/chang-springer/bend-a90-rh1-out.toml");
    let req = Request {
        tangent: Tangent::Consistent,
        dt: 1.0,
    };
    let mut f = vec![0.0; model.dof_count()];
    c.bench_function("bend_assembly_force_tangent", |b| {
        b.iter(|| {
            asm.evaluate(&mut model, black_box(&u), req).unwrap();
            asm.force_into(&model, &mut f);
            black_box(asm.tangent().val()[0]);
        })
    });
    // The reference state: the tangent there is positive definite.
    let zero = vec![0.0; model.dof_count()];
    asm.evaluate(&mut model, &zero, req).unwrap();
    let mut solver = CholeskySolver::new(asm.tangent()).unwrap();
    c.bench_function("bend_cholesky_numeric", |b| {
        b.iter(|| solver.factorize(black_box(asm.tangent())).unwrap())
    });
}

fn bench_contact(c: &mut Criterion) {
    let case = Case::load(Path::new(
        "cases/verification/enf-t300-first-delamination.toml",
    ))
    .unwrap();
    let mut model = Model::build(&case).unwrap();
    for e in &mut model.interfaces {
        e.set_released_contact(ReleasedContact::Rows);
    }
    let fixed: Vec<usize> = model.loads.prescribed.iter().map(|p| p.dof).collect();
    let mut asm = Assembly::new(&model, &fixed).unwrap();
    let zero = vec![0.0; model.dof_count()];
    let req = Request {
        tangent: Tangent::Consistent,
        dt: 1.0,
    };
    asm.evaluate(&mut model, &zero, req).unwrap();
    let couples = InterfaceCouples::from_committed(&model);
    let rows = couples.rows(&model, &zero, &zero).unwrap();
    // The contact equations, ordered last in the driver's factor (DESIGN.md §2).
    let contact_equations = touched_equations(&rows, &[], &asm.equation);
    // `plain`: fill-reducing order only (the contact columns solved one by one);
    // `trailing`: the contact equations last (S from the factor's trailing block).
    let mut plain = CholeskySolver::new(asm.tangent()).unwrap();
    plain.factorize(asm.assembled()).unwrap();
    let mut trailing = CholeskySolver::new(asm.assembled()).unwrap();
    trailing
        .set_trailing(asm.assembled(), &contact_equations)
        .unwrap();
    trailing.factorize(asm.assembled()).unwrap();
    eprintln!(
        "ENF: {} free equations, {} contact equations; nnz(L) {} (fill-reducing order), {} (contact equations last)",
        asm.free_count,
        contact_equations.len(),
        plain.factor_nnz(),
        trailing.factor_nnz()
    );
    c.bench_function("enf_cholesky_numeric", |b| {
        b.iter(|| plain.factorize(black_box(asm.assembled())).unwrap())
    });
    c.bench_function("enf_cholesky_numeric_contact_last", |b| {
        b.iter(|| trailing.factorize(black_box(asm.assembled())).unwrap())
    });
    // The LU the driver falls back to where softening makes the tangent unsymmetric.
    let mut lu = CholeskySolver::new(asm.assembled()).unwrap();
    lu.factorize_lu(asm.assembled()).unwrap();
    c.bench_function("enf_lu_numeric", |b| {
        b.iter(|| lu.factorize_lu(black_box(asm.assembled())).unwrap())
    });
    // The bordered factorization of an unsymmetric K = M + E, E an unsymmetric perturbation
    // on the 20 contact equations nearest the crack tip (a stand-in for a softening process
    // zone's border, 12–28 equations in the DCB and ENF runs), against the sparse LU above.
    let border: Vec<usize> = contact_equations[contact_equations.len() - 20..].to_vec();
    let m_values = asm.assembled().val().to_vec();
    let pattern = asm.pattern().clone();
    let mut k_values = m_values.clone();
    for j in 0..pattern.ncols() {
        let range = pattern.col_range(j);
        for (&i, idx) in pattern.row_idx()[range.clone()].iter().zip(range) {
            if border.contains(&i) && border.contains(&j) && i != j {
                k_values[idx] *= if i < j { 1.3 } else { 0.8 };
            }
        }
    }
    let k_unsym = faer::sparse::SparseColMatRef::new(pattern.as_ref(), &k_values);
    let m_sym = faer::sparse::SparseColMatRef::new(pattern.as_ref(), &m_values);
    let mut bordered = CholeskySolver::new(m_sym).unwrap();
    bordered.set_trailing(m_sym, &contact_equations).unwrap();
    bordered.factorize_bordered(k_unsym, m_sym).unwrap();
    c.bench_function("enf_bordered_factorization_20", |b| {
        b.iter(|| {
            bordered
                .factorize_bordered(black_box(k_unsym), m_sym)
                .unwrap()
        })
    });
    let mut lu_unsym = CholeskySolver::new(m_sym).unwrap();
    lu_unsym.factorize_lu(k_unsym).unwrap();
    let rhs: Vec<f64> = (0..asm.free_count)
        .map(|i| (i as f64 * 0.37).sin())
        .collect();
    for (label, solver) in [("bordered", &bordered), ("lu", &lu_unsym)] {
        c.bench_function(&format!("enf_unsymmetric_solve_{label}"), |b| {
            b.iter(|| {
                let mut x = rhs.clone();
                solver.solve_in_place(&mut x).unwrap();
                black_box(x[0])
            })
        });
    }
    // The residual of the first step's load at u = 0 (0.07 of the 2 kN reference).
    let mut residual = vec![0.0; asm.free_count];
    for f in &model.loads.forces {
        if let Some(e) = asm.equation[f.dof] {
            residual[e] -= 0.07 * f.value;
        }
    }
    let problem = ContactProblem {
        stiffness: asm.assembled(),
        residual: &residual,
        equation: &asm.equation,
        rows: &rows,
        equalities: &[],
    };
    for (label, solver) in [("column_solves", &plain), ("trailing_block", &trailing)] {
        c.bench_function(&format!("enf_contact_condensation_{label}"), |b| {
            b.iter(|| {
                black_box(
                    CondensedSystem::new(problem, solver)
                        .unwrap()
                        .build_time_s(),
                )
            })
        });
    }
    let system = CondensedSystem::new(problem, &trailing).unwrap();
    let bounds = Friction::Tresca(vec![1.0; rows.len()]);
    c.bench_function("enf_contact_qp_cold", |b| {
        b.iter(|| {
            black_box(
                system
                    .solve(&bounds, &QpSettings::default())
                    .unwrap()
                    .iterations,
            )
        })
    });
    // Warm: the active set of a previous solution (the next Newton iteration's or Tresca
    // sweep's usual case) is tried first, and clarabel is skipped when it is exact.
    let cold = system.solve(&bounds, &QpSettings::default()).unwrap();
    c.bench_function("enf_contact_qp_warm", |b| {
        b.iter(|| {
            black_box(
                system
                    .solve_from(&bounds, &QpSettings::default(), Some(&cold))
                    .unwrap()
                    .iterations,
            )
        })
    });
    // A whole QP iteration as the driver does it: factorization, condensation, cold QP.
    c.bench_function("enf_contact_qp_iteration", |b| {
        b.iter(|| {
            trailing.factorize(black_box(asm.assembled())).unwrap();
            let system = CondensedSystem::new(problem, &trailing).unwrap();
            black_box(
                system
                    .solve(&bounds, &QpSettings::default())
                    .unwrap()
                    .iterations,
            )
        })
    });
    let normal = vec![1.0; rows.len()];
    let tangential = vec![0.0; rows.len()];
    for (label, solver) in [("column_solves", &plain), ("trailing_block", &trailing)] {
        c.bench_function(&format!("enf_contact_active_set_solve_{label}"), |b| {
            b.iter(|| {
                black_box(
                    active_set_correction(
                        solver,
                        &residual,
                        &asm.equation,
                        &rows,
                        &normal,
                        &tangential,
                        None,
                        None,
                        1e-9,
                    )
                    .unwrap()
                    .is_some(),
                )
            })
        });
    }
}

criterion_group!(benches, bench, bench_contact);
criterion_main!(benches);
