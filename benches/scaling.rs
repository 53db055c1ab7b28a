//! Scaling with the number of contacts `n` and pyramid faces `m`: random feasible grasps (fixed
//! seed, see `common::random_grasp`), cold solves, graspforce's exact method against the peers
//! on the same problems.
//!
//! Benchmark ids, parameter `n`:
//! * `scaling/gf_m{m}/{n}`: outer pyramid, exact method; `scaling/gf_cone/{n}`: exact cone;
//!   `scaling/gf_active_set_m{m}/{n}`: outer pyramid, the active set alone (`Method::ActiveSet`).
//! * `scaling_peers/{peer}_m{m}/{n}`, `scaling_peers/clarabel_socp_cone/{n}`: setup + solve;
//!   `..._solve_...`: the solve phase only.
//! * `pyramid_dual/{case}/{method}`: the pyramids' default (the dual Newton method, `exact`)
//!   against the active set alone (`active_set`, `Method::ActiveSet`) and Clarabel's solve phase
//!   (`clarabel_solve`): `n20_m64`, `n100_m{8,16,32}`, `n5_m{4..1024}` (the smallest grasps the
//!   dual method takes) and `n8_m{4..1024}` (outer pyramid, cold solves of
//!   random grasps); `soft_n{8,20}_m{8,64}` (soft fingers) and `mixed_n{8,20}_m{8,64}` (soft,
//!   hard and frictionless contacts in turn), with `clarabel_solve` for soft fingers at m = 8 (its
//!   peer rows have no frictionless contacts) and the same grasps
//!   on the elliptic model (`soft_n{n}_elliptic/exact`, `mixed_n{n}_elliptic/exact`).

mod common;

use common::*;
use criterion::{BenchmarkId, Criterion, SamplingMode};
use graspforce::{ContactModel, Method, Settings};
use std::hint::black_box;
use std::time::Duration;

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
    // The default on every model; the active set alone (`Method::ActiveSet`) on the pyramids.
    let cases = models()
        .map(|model| ("exact", model, model.settings()))
        .chain(FACES.into_iter().map(|m| {
            let [_, (method, alone)] = both_methods(Model::Pyramid(m));
            (method, Model::Pyramid(m), alone)
        }));
    for (method, model, settings) in cases {
        let prefix = if method == "exact" { "gf" } else { "gf_active_set" };
        for grasp in &grasps {
            let n = grasp.num_contacts();
            let mut s = grasp.solved(&settings);
            let r = *s.report();
            println!(
                "{} {} {method}: ||f|| = {:.10}, {} iterations, {} active",
                grasp.name,
                model.label(),
                r.force_norm,
                r.iterations,
                r.active_constraints
            );
            records.push(
                Record::new()
                    .str("model", &model.label())
                    .str("method", method)
                    .num("n", n as f64)
                    .num("force_norm", r.force_norm)
                    .num("iterations", r.iterations as f64)
                    .num("active_constraints", r.active_constraints as f64),
            );
            let w = grasp.wrench;
            group.bench_with_input(
                BenchmarkId::new(format!("{prefix}_{}", model.label()), n),
                &w,
                |b, w| b.iter(|| black_box(cold_solve(&mut s, black_box(w)))),
            );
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
    pyramid_dual(&mut c);
    c.final_summary();
}

/// The pyramids' default and the active set alone, with `model`'s faces.
fn both_methods(model: Model) -> [(&'static str, Settings); 2] {
    let exact = model.settings();
    let alone = Settings {
        method: Method::ActiveSet,
        ..exact
    };
    [("exact", exact), ("active_set", alone)]
}

/// The `pyramid_dual` group (see the module's documentation).
fn pyramid_dual(c: &mut Criterion) {
    let mut group = c.benchmark_group("pyramid_dual");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sampling_mode(SamplingMode::Flat);
    let mut cases: Vec<(String, Grasp, Model, bool)> = vec![];
    cases.push((
        "n20_m64".into(),
        random_grasp(20, SCALING_SEED + 20, &[64]),
        Model::Pyramid(64),
        false,
    ));
    for m in [8, 16, 32] {
        let grasp = random_grasp(100, SCALING_SEED + 100, &[8, 16, 32]);
        cases.push((format!("n100_m{m}"), grasp, Model::Pyramid(m), true));
    }
    let many = [4, 8, 16, 32, 64, 128, 256, 512, 1024];
    for n in [5, 8] {
        let grasp = random_grasp(n, SCALING_SEED + n as u64, &many);
        for m in many {
            cases.push((format!("n{n}_m{m}"), grasp.clone(), Model::Pyramid(m), false));
        }
    }
    // Soft fingers (torsion 0.05), alone or beside hard and frictionless contacts in turn: the
    // dual method's row-by-row projections, and the elliptic model's dual Newton method on the
    // same grasp for scale.
    let soft = ContactModel::Soft { torsion: 0.05 };
    let mixed = |i: usize| [soft, ContactModel::Hard, ContactModel::Frictionless][i % 3];
    let mut soft_cases = vec![];
    for n in [8, 20] {
        for (kind, models) in [("soft", vec![soft; n]), ("mixed", (0..n).map(mixed).collect())] {
            let grasp = random_grasp_of(&models, SCALING_SEED + 7 * n as u64, &[8, 64]);
            for m in [8, 64] {
                cases.push((
                    format!("{kind}_n{n}_m{m}"),
                    grasp.clone(),
                    Model::Pyramid(m),
                    m == 8 && kind == "soft",
                ));
            }
            soft_cases.push((format!("{kind}_n{n}_elliptic"), grasp));
        }
    }
    for (case, grasp) in &soft_cases {
        let mut s = grasp.solved(&Model::Cone.settings());
        let w = grasp.wrench;
        group.bench_function(BenchmarkId::new(case, "exact"), |b| {
            b.iter(|| black_box(cold_solve(&mut s, black_box(&w))))
        });
    }
    for (case, grasp, model, clarabel) in &cases {
        for (method, settings) in both_methods(*model) {
            let mut s = grasp.solved(&settings);
            println!("pyramid_dual {case} {method}: {} iterations", s.report().iterations);
            let w = grasp.wrench;
            group.bench_function(BenchmarkId::new(case, method), |b| {
                b.iter(|| black_box(cold_solve(&mut s, black_box(&w))))
            });
        }
        if *clarabel {
            let peer = Peer::new(PeerLib::Clarabel, grasp, *model).expect("clarabel takes pyramids");
            let mut inst = peer.setup(&grasp.wrench);
            group.bench_function(BenchmarkId::new(case, "clarabel_solve"), |b| {
                b.iter(|| {
                    inst.set_wrench(black_box(&grasp.wrench));
                    inst.solve();
                })
            });
        }
    }
    group.finish();
}
