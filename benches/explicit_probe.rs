//! The cost of one explicit step as the fastest of many: `cargo bench --bench explicit_probe
//! -- LAYUP THROUGH ALONG PLY_THICKNESS KINEMATICS STEPS` builds the case of
//! `benches/support/explicit_cases.rs` (e.g. `"[0]" 16 300 2.0 linear 300` is the 20 k-node plate),
//! advances it 50 steps, then times STEPS steps one by one and prints the mean and the
//! fastest step in ns per node-step. On a shared machine the fastest step is the one least
//! disturbed by the other processes; docs/performance.md quotes it beside the load average.
//! Threads: the rayon pool (`RAYON_NUM_THREADS`); the steps run on one of its threads.
#[macro_use]
#[path = "../tests/common/mod.rs"]
mod common;
#[path = "support/explicit_cases.rs"]
mod explicit_cases;

use std::time::Instant;

fn main() {
    // `cargo bench` passes `--bench`; the rest are ours.
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    if args.len() != 6 {
        eprintln!("usage: explicit_probe LAYUP THROUGH ALONG PLY_THICKNESS KINEMATICS STEPS");
        std::process::exit(2);
    }
    let number = |i: usize| args[i].parse::<f64>().expect("a number");
    let case = explicit_cases::case(
        &args[0],
        number(1) as usize,
        number(2) as usize,
        number(3),
        &args[4],
    );
    let steps = number(5) as usize;
    let mut solver = explicit_cases::solver(&case);
    let nodes = solver.model().mesh.nodes.len() as f64;
    // On a thread of the pool, as `delam run` steps (`explicit::on_pool`).
    let (mean, best) = delam::driver::explicit::on_pool(|| {
        let start = Instant::now();
        let mut best = f64::INFINITY;
        for _ in 0..steps {
            let t = Instant::now();
            solver.step().expect("a stable step");
            best = best.min(t.elapsed().as_secs_f64());
        }
        (start.elapsed().as_secs_f64() / steps as f64, best)
    });
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "nodes {nodes} mean {:.1} best {:.1} ns/node-step (load {})",
        mean * 1e9 / nodes,
        best * 1e9 / nodes,
        load.split_whitespace().next().unwrap_or("?")
    );
}
