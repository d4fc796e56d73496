//! One explicit central-difference step (`ExplicitSolver::step`: displacement update, every
//! kernel's internal force, the scatter, the velocity update and the energy account) on the
//! plates of issue 11 and on laminates of the same size with cohesive interfaces.
//!
//! * `plate`: one 0° T300 body (`[laminate] layup = "[0]"`), Q9, linear kinematics (and
//!   total-Lagrangian: `plate-tl`), clamped ends, 5 049 / 19 833 / 78 065 nodes (148 × 8,
//!   300 × 16 and 600 × 32 elements);
//! * `laminate`: the Grady beam's build ("[0_4]", one body per layer, total-Lagrangian)
//!   with three intact cohesive interfaces (α = 1e6 N/mm³), 5 020 / 19 836 / 78 268 nodes (125 × 4·2,
//!   275 × 4·4 and 575 × 4·8 elements).
//!
//! Every node but the clamped ends starts at 1 m/s downwards ([[initial_velocity]]) and the solver is advanced
//! 50 steps before timing, so that the clamps have sent waves in and no value is subnormal.
//! Criterion's throughput is nodes: 1e9 / (nodes/s) is the cost in ns per node-step.
//! Threads: the rayon pool (`RAYON_NUM_THREADS=1 cargo bench --bench explicit` for one).
#[macro_use]
#[path = "../tests/common/mod.rs"]
mod common;
#[path = "support/explicit_cases.rs"]
mod explicit_cases;

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use delam::model::Model;
use explicit_cases::{case, solver};

fn bench(c: &mut Criterion) {
    let sizes: [(&str, &str, usize, usize, f64, &str); 9] = [
        ("plate", "[0]", 8, 148, 2.0, "linear"),
        ("plate", "[0]", 16, 300, 2.0, "linear"),
        ("plate", "[0]", 32, 600, 2.0, "linear"),
        ("plate-tl", "[0]", 8, 148, 2.0, "total-lagrangian"),
        ("plate-tl", "[0]", 16, 300, 2.0, "total-lagrangian"),
        ("plate-tl", "[0]", 32, 600, 2.0, "total-lagrangian"),
        ("laminate", "[0_4]", 2, 125, 0.5, "total-lagrangian"),
        ("laminate", "[0_4]", 4, 275, 0.5, "total-lagrangian"),
        ("laminate", "[0_4]", 8, 575, 0.5, "total-lagrangian"),
    ];
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let mut group = c.benchmark_group("explicit_step");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for (name, layup, through, along, t, kinematics) in sizes {
        let case = case(layup, through, along, t, kinematics);
        let probe = Model::build(&case).unwrap();
        let nodes = probe.mesh.nodes.len();
        let id = format!("{name}/{nodes}");
        // Build the (large) models only for the benches criterion will run.
        if let Some(f) = &filter
            && !format!("explicit_step/{id}").contains(f.as_str())
        {
            continue;
        }
        drop(probe);
        let mut s = solver(&case);
        group.throughput(Throughput::Elements(nodes as u64));
        group.bench_function(id, |b| {
            b.iter(|| {
                s.step().unwrap();
                black_box(s.displacement()[0])
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
