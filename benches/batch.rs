//! Batch solving: 10,000 seeded candidate grasps of 3 to 6 contacts (`tests/candidates`: 60%
//! feasible by construction, 15% far too heavy, 25% random unit wrenches), outer pyramid m = 12,
//! exact method, normal force at most 10, every grasp solved cold.
//!
//! Benchmark ids `batch_10k/{loop,threads_1,threads_2,c_threads_1}`: one criterion iteration
//! solves all 10,000 grasps. `loop` is the single-threaded baseline a caller writes without the
//! batch: one solver per contact count, and per grasp `set_contacts`, `reset_warm_start`,
//! `set_wrench`, `solve` and the forces copied out (NaN when none are held), the same outputs the
//! batch writes. `threads_N` is `Batch::solve` on N threads; `c_threads_1` is `gf_batch_solve`
//! on one thread (the C layer converts reports and statuses after the core's call).
//!
//! In benchmark mode, the modes are then also timed in alternating rounds (this machine's speed
//! drifts within seconds, and alternating exposes every mode to the same drift), and the two
//! ratios of the targets are printed and written to `target/graspforce-bench/batch.json`:
//! the 2-thread speed-up `threads_1 / threads_2` and the batch call's per-grasp overhead
//! `threads_1 / loop - 1`.

#[path = "../tests/candidates/mod.rs"]
mod candidates;
mod common;

use candidates::{CANDIDATE_FMAX, Candidates, candidates};
use common::{Record, benchmarking, median, write_records};
use criterion::{Criterion, Throughput};
use graspforce::ffi::*;
use graspforce::{Batch, Error, Settings, SolveReport, Solver, Status};
// The test fixtures, for the candidate generator.
use common::fixtures::*;
use std::hint::black_box;
use std::time::Instant;

/// Seed of the candidates.
const SEED: u64 = 0xca4d_1da7e;
/// Grasps per call.
const GRASPS: usize = 10_000;
/// Alternating rounds of the ratio timing.
const ROUNDS: usize = 25;

/// The outputs of one call over every grasp.
struct Outputs {
    forces: Vec<f64>,
    reports: Vec<SolveReport>,
    outcomes: Vec<Result<(), Error>>,
}

impl Outputs {
    fn new(c: &Candidates) -> Self {
        Outputs {
            forces: vec![0.0; 3 * c.contacts.len()],
            reports: vec![SolveReport::default(); c.num_grasps()],
            outcomes: vec![Ok(()); c.num_grasps()],
        }
    }
}

/// The baseline: one solver per contact count (3..=6), each grasp loaded, reset and solved.
fn solve_loop(c: &Candidates, solvers: &mut [Solver], out: &mut Outputs) {
    for g in 0..c.num_grasps() {
        let contacts = c.grasp(g);
        let s = &mut solvers[contacts.len() - 3];
        s.set_contacts(contacts).unwrap();
        s.reset_warm_start();
        s.set_wrench(&c.wrenches[g]).unwrap();
        let r = s.solve();
        let f = &mut out.forces[3 * c.offsets[g]..3 * c.offsets[g + 1]];
        match s.last_iterate() {
            Ok((held, _)) => f.copy_from_slice(held),
            Err(_) => f.fill(f64::NAN),
        }
        out.reports[g] = r;
        out.outcomes[g] = r.status.result();
    }
}

fn solve_batch(c: &Candidates, batch: &Batch, out: &mut Outputs) {
    batch
        .solve(
            &c.contacts,
            &c.offsets,
            &c.wrenches,
            &mut out.forces,
            &mut out.reports,
            &mut out.outcomes,
        )
        .unwrap();
}

/// The candidates in the C layout, and the outputs `gf_batch_solve` writes.
struct COutputs {
    contacts: Vec<GfContact>,
    forces: Vec<f64>,
    reports: Vec<GfReport>,
    statuses: Vec<u32>,
}

fn solve_c(c: &Candidates, batch: *mut GfBatch, out: &mut COutputs) {
    // SAFETY: a live handle; every buffer holds the length passed with it.
    let status = unsafe {
        gf_batch_solve(
            batch,
            out.contacts.as_ptr(),
            out.contacts.len(),
            c.offsets.as_ptr(),
            c.num_grasps(),
            c.wrenches.as_ptr().cast(),
            out.forces.as_mut_ptr(),
            out.forces.len(),
            out.reports.as_mut_ptr(),
            out.reports.len(),
            out.statuses.as_mut_ptr(),
            out.statuses.len(),
        )
    };
    assert_eq!(status, GfStatus::GfOk);
}

fn main() {
    let c = candidates(SEED, GRASPS, (3, 6), false);
    let settings = Settings {
        max_normal_force: CANDIDATE_FMAX,
        ..Settings::default()
    };
    let template: Vec<_> = (3..=6)
        .map(|n| c.grasp((0..GRASPS).find(|&g| c.grasp(g).len() == n).unwrap()).to_vec())
        .collect();
    let mut solvers: Vec<Solver> = template.iter().map(|t| Solver::new(t, &settings).unwrap()).collect();
    let batches = [1, 2].map(|t| Batch::new(t, &settings).unwrap());
    let options = GfOptions {
        max_normal_force: CANDIDATE_FMAX,
        ..gf_options_default()
    };
    let mut c_batch = std::ptr::null_mut();
    // SAFETY: readable options, writable output.
    assert_eq!(unsafe { gf_batch_create(1, &options, &mut c_batch) }, GfStatus::GfOk);
    let mut c_out = COutputs {
        contacts: c.contacts.iter().map(GfContact::from).collect(),
        forces: vec![0.0; 3 * c.contacts.len()],
        reports: vec![GfReport::default(); GRASPS],
        statuses: vec![0; GRASPS],
    };

    // Every mode computes the same bits.
    let mut reference = Outputs::new(&c);
    solve_loop(&c, &mut solvers, &mut reference);
    let bits = |f: &[f64]| f.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for batch in &batches {
        let mut out = Outputs::new(&c);
        solve_batch(&c, batch, &mut out);
        assert_eq!(
            bits(&out.forces),
            bits(&reference.forces),
            "{} threads",
            batch.num_threads()
        );
        assert_eq!(format!("{:?}", out.reports), format!("{:?}", reference.reports));
        assert_eq!(out.outcomes, reference.outcomes);
    }
    solve_c(&c, c_batch, &mut c_out);
    assert_eq!(bits(&c_out.forces), bits(&reference.forces), "C ABI");
    let optimal = reference.reports.iter().filter(|r| r.status == Status::Optimal).count();
    println!("batch_10k: {optimal} of {GRASPS} grasps optimal, the rest infeasible");

    let mut criterion = Criterion::default().sample_size(10).configure_from_args();
    {
        let mut group = criterion.benchmark_group("batch_10k");
        group.throughput(Throughput::Elements(GRASPS as u64));
        let mut out = Outputs::new(&c);
        group.bench_function("loop", |b| b.iter(|| solve_loop(black_box(&c), &mut solvers, &mut out)));
        for batch in &batches {
            let name = format!("threads_{}", batch.num_threads());
            group.bench_function(name, |b| b.iter(|| solve_batch(black_box(&c), batch, &mut out)));
        }
        group.bench_function("c_threads_1", |b| {
            b.iter(|| solve_c(black_box(&c), c_batch, &mut c_out))
        });
        group.finish();
    }
    criterion.final_summary();

    if benchmarking() {
        let mut out = Outputs::new(&c);
        let mut times: [Vec<f64>; 3] = Default::default();
        for _ in 0..ROUNDS {
            for (mode, t) in times.iter_mut().enumerate() {
                let t0 = Instant::now();
                match mode {
                    0 => solve_loop(&c, &mut solvers, &mut out),
                    m => solve_batch(&c, &batches[m - 1], &mut out),
                }
                t.push(t0.elapsed().as_secs_f64());
            }
        }
        let [l, t1, t2] = times.map(|t| median(&t));
        let per_grasp = |t: f64| 1e9 * t / GRASPS as f64;
        let (speedup, overhead) = (t1 / t2, t1 / l - 1.0);
        println!(
            "batch_10k, medians of {ROUNDS} alternating rounds: loop {:.0} ns/grasp, 1 thread {:.0} ns, \
             2 threads {:.0} ns; 2-thread speed-up {speedup:.2}x, batch overhead {:+.1}%",
            per_grasp(l),
            per_grasp(t1),
            per_grasp(t2),
            100.0 * overhead
        );
        write_records(
            "batch",
            &[Record::new()
                .num("grasps", GRASPS as f64)
                .num("loop_ns_per_grasp", per_grasp(l))
                .num("threads_1_ns_per_grasp", per_grasp(t1))
                .num("threads_2_ns_per_grasp", per_grasp(t2))
                .num("speedup_2_threads", speedup)
                .num("overhead_1_thread", overhead)],
        );
    }
    // SAFETY: the live handle, destroyed once.
    unsafe { gf_batch_destroy(c_batch) };
}
