//! Example 3: the wrench `(cos a, sin a, 0, 0, 0, 0)` turns once in 100 steps; each step is a
//! control cycle. Warm: the solver keeps its active set / multipliers from the previous step (the
//! trajectory is cyclic, so step 0 follows step 99). Cold: `reset_warm_start` before every step.
//!
//! Benchmark ids `trajectory_ex3/{exact,dual_report}_{warm,cold}`: one criterion iteration is one
//! step (the next of the trajectory), so the estimate is the time per step. Outside criterion,
//! printed and written to `target/graspforce-bench/trajectory.json`: iterations per step (median,
//! max) and the time of each of the 100 steps measured individually over many laps (median over
//! laps per step; then the median and the max over the steps), warm and cold laps alternating.

mod common;

use common::*;
use criterion::Criterion;
use graspforce::{Settings, SolveReport, Status};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Time spent on the per-step timing of one (method, warm/cold) case, in benchmark mode.
const STEP_TIMING_BUDGET: Duration = Duration::from_millis(1500);

/// One control step.
#[inline]
fn step(s: &mut graspforce::Solver, w: &[f64; 6], warm: bool) -> SolveReport {
    if warm {
        s.set_wrench(w).unwrap();
        s.solve()
    } else {
        cold_solve(s, w)
    }
}

/// Reports of one lap (after one lap of warm-up, so a warm lap starts warm at step 0).
fn lap_reports(s: &mut graspforce::Solver, traj: &[[f64; 6]], warm: bool) -> Vec<SolveReport> {
    for w in traj {
        step(s, w, warm);
    }
    traj.iter().map(|w| step(s, w, warm)).collect()
}

/// Median over `laps` laps of each step's time, in ns, for a warm and a cold solver (index 0
/// and 1), their laps alternating (one warm-up lap of each first): this machine's speed drifts by
/// tens of percent from second to second, and alternating laps expose both modes to the same
/// drift, so their ratio is not decided by when each was measured.
fn step_medians(solvers: &mut [graspforce::Solver; 2], traj: &[[f64; 6]], laps: usize) -> [Vec<f64>; 2] {
    let mut t = [0, 1].map(|_| vec![Vec::with_capacity(laps); traj.len()]);
    for lap in 0..=laps {
        for (mode, s) in solvers.iter_mut().enumerate() {
            for (k, w) in traj.iter().enumerate() {
                let t0 = Instant::now();
                black_box(step(s, black_box(w), mode == 0));
                let dt = t0.elapsed().as_nanos() as f64;
                if lap > 0 {
                    t[mode][k].push(dt);
                }
            }
        }
    }
    t.map(|per_step| per_step.iter().map(|v| median(v)).collect())
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let traj = ex3_trajectory();
    let grasp = Grasp::report("ex3", traj[0]);
    let mut records = Vec::new();
    let mut group = c.benchmark_group("trajectory_ex3");
    for (method, settings) in [("exact", Settings::default()), ("dual_report", Settings::paper())] {
        let modes = [("warm", true), ("cold", false)];
        let mut solvers = modes.map(|_| grasp.solver(&settings));
        let mut lap_time = 0.0;
        let mut iterations = Vec::new();
        for ((mode, warm), s) in modes.iter().zip(solvers.iter_mut()) {
            let reports = lap_reports(s, &traj, *warm);
            assert!(
                reports.iter().all(|r| r.status == Status::Optimal),
                "{method}_{mode}: a step failed"
            );
            iterations.push(reports.iter().map(|r| r.iterations as f64).collect::<Vec<f64>>());
            let t0 = Instant::now();
            lap_reports(s, &traj, *warm);
            lap_time += t0.elapsed().as_secs_f64() / 2.0;
        }
        let laps = if benchmarking() {
            ((STEP_TIMING_BUDGET.as_secs_f64() / lap_time) as usize).clamp(20, 5000)
        } else {
            2
        };
        let per_step = step_medians(&mut solvers, &traj, laps);
        for (((mode, warm), s), (iters, per_step)) in modes
            .iter()
            .zip(solvers.iter_mut())
            .zip(iterations.iter().zip(&per_step))
        {
            let id = format!("{method}_{mode}");
            let max_iters = iters.iter().cloned().fold(0.0, f64::max);
            let mean_iters = iters.iter().sum::<f64>() / iters.len() as f64;
            let (worst_k, worst) = per_step
                .iter()
                .cloned()
                .enumerate()
                .fold((0, 0.0), |m, (k, t)| if t > m.1 { (k, t) } else { m });
            println!(
                "ex3 {id}: iterations per step median {} max {max_iters} mean {mean_iters:.1}; \
                 step time over {laps} laps (alternating with {}): median of steps {:.0} ns, worst step {worst_k} at {worst:.0} ns",
                median(iters),
                if *warm { "cold" } else { "warm" },
                median(per_step),
            );
            records.push(
                Record::new()
                    .str("method", method)
                    .str("mode", mode)
                    .num("iterations_median", median(iters))
                    .num("iterations_max", max_iters)
                    .num("iterations_mean", mean_iters)
                    .num("laps", laps as f64)
                    .num("step_ns_median", median(per_step))
                    .num("step_ns_worst", worst)
                    .num("worst_step", worst_k as f64),
            );

            let mut k = 0;
            group.bench_function(&id, |b| {
                b.iter(|| {
                    k = (k + 1) % traj.len();
                    black_box(step(s, black_box(&traj[k]), *warm))
                })
            });
        }
    }
    group.finish();
    write_records("trajectory", &records);
    c.final_summary();
}
