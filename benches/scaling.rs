//! Scaling with the number of contacts `n` and pyramid faces `m`: random feasible grasps (fixed
//! seed, see `common::random_grasp`), cold solves, graspforce's exact method against the peers
//! on the same problems.
//!
//! Benchmark ids, parameter `n`:
//! * `scaling/gf_m{m}/{n}`: outer pyramid, exact method; `scaling/gf_cone/{n}`: exact cone.
//! * `scaling_peers/{peer}_m{m}/{n}`, `scaling_peers/clarabel_socp_cone/{n}`: setup + solve;
//!   `..._solve_...`: the solve phase only.

mod common;

use common::*;
use criterion::{BenchmarkId, Criterion, SamplingMode};
use std::hint::black_box;

const CONTACTS: [usize; 4] = [3, 5, 10, 20];
const FACES: [u32; 5] = [4, 8, 16, 32, 64];

fn models() -> impl Iterator<Item = Model> {
    FACES.into_iter().map(Model::Pyramid).chain([Model::Cone])
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let grasps: Vec<Grasp> = CONTACTS
        .iter()
        .map(|&n| random_grasp(n, SCALING_SEED + n as u64, &FACES))
        .collect();

    let mut records = Vec::new();
    let mut group = c.benchmark_group("scaling");
    for model in models() {
        for grasp in &grasps {
            let n = grasp.num_contacts();
            let mut s = grasp.solved(&model.settings());
            let r = *s.report();
            println!(
                "{} {}: ||f|| = {:.10}, {} iterations, {} active",
                grasp.name,
                model.label(),
                r.force_norm,
                r.iterations,
                r.active_constraints
            );
            records.push(
                Record::new()
                    .str("model", &model.label())
                    .num("n", n as f64)
                    .num("force_norm", r.force_norm)
                    .num("iterations", r.iterations as f64)
                    .num("active_constraints", r.active_constraints as f64),
            );
            let w = grasp.wrench;
            group.bench_with_input(BenchmarkId::new(format!("gf_{}", model.label()), n), &w, |b, w| {
                b.iter(|| black_box(cold_solve(&mut s, black_box(w))))
            });
        }
    }
    group.finish();

    // The peers take milliseconds at n = 20: fewer, equal-length samples.
    let mut accuracy = Vec::new();
    let mut group = c.benchmark_group("scaling_peers");
    group.sample_size(20).sampling_mode(SamplingMode::Flat);
    for model in models() {
        for grasp in &grasps {
            let n = grasp.num_contacts();
            for peer in Peer::all(grasp, model) {
                let case = format!("n={n} {}", model.label());
                accuracy.push(
                    check_peer(&case, grasp, &peer)
                        .num("n", n as f64)
                        .str("model", &model.label()),
                );
                let w = grasp.wrench;
                let full = format!("{}_{}", peer.name(), model.label());
                group.bench_with_input(BenchmarkId::new(full, n), &w, |b, w| {
                    b.iter(|| black_box(peer.setup_and_solve(black_box(w))))
                });
                let mut inst = peer.setup(&w);
                let phase = format!("{}_solve_{}", peer.name(), model.label());
                group.bench_with_input(BenchmarkId::new(phase, n), &w, |b, w| {
                    b.iter(|| {
                        inst.set_wrench(black_box(w));
                        inst.solve();
                    })
                });
            }
        }
    }
    group.finish();
    write_records("scaling_graspforce", &records);
    write_records("scaling_accuracy", &accuracy);
    c.final_summary();
}
