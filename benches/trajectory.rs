//! Example 3: the wrench `(cos a, sin a, 0, 0, 0, 0)` turns once in 100 steps; each step is a
//! control cycle. Warm: the solver keeps its active set / multipliers from the previous step (the
//! trajectory is cyclic, so step 0 follows step 99). Cold: `reset_warm_start` before every step.
//!
//! Benchmark ids `trajectory_ex3/{exact,active_set,dual_report}_{warm,cold}` (`active_set`: the
//! active-set method alone, `Method::ActiveSet`, beside the default): one criterion iteration is
//! one step (the next of the trajectory), so the estimate is the time per step. Outside criterion,
//! printed and written to `target/graspforce-bench/trajectory.json`: iterations per step (median,
//! max) and the time of each of the 100 steps measured individually over many laps (median over
//! laps per step; then the median and the max over the steps), the laps of every method and mode
//! alternating.

mod common;

use common::*;
use criterion::Criterion;
use graspforce::{Method, Settings, SolveReport, Status};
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

/// Median over `laps` laps of each step's time, in ns, for each (solver, warm) case, their laps
/// alternating (one warm-up lap of each first): this machine's speed drifts by tens of percent
/// from second to second, and alternating laps expose every case to the same drift, so their
/// ratios (warm against cold, one method against another) are not decided by when each was
/// measured.
fn step_medians(cases: &mut [(graspforce::Solver, bool)], traj: &[[f64; 6]], laps: usize) -> Vec<Vec<f64>> {
    let mut t = vec![vec![Vec::with_capacity(laps); traj.len()]; cases.len()];
    for lap in 0..=laps {
        for ((s, warm), times) in cases.iter_mut().zip(t.iter_mut()) {
            // An untimed lap first (the trajectory is cyclic, so the solver's state is the
            // same after it): it brings this case's code, data and branch history back, which
            // the other cases' laps evicted (a control loop's solver stays hot). One step was
            // not enough: the first warm steps after a switch still ran up to 1.5x slower.
            for w in traj {
                black_box(step(s, black_box(w), *warm));
            }
            for (w, times) in traj.iter().zip(times.iter_mut()) {
                let t0 = Instant::now();
                black_box(step(s, black_box(w), *warm));
                let dt = t0.elapsed().as_nanos() as f64;
                if lap > 0 {
                    times.push(dt);
                }
            }
        }
    }
    t.iter()
        .map(|per_step| per_step.iter().map(|v| median(v)).collect())
        .collect()
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let traj = ex3_trajectory();
    let grasp = Grasp::report("ex3", traj[0]);
    let mut records = Vec::new();
    let active_set = Settings {
        method: Method::ActiveSet,
        ..Settings::default()
    };
    let methods = [
        ("exact", Settings::default()),
        ("active_set", active_set),
        ("dual_report", Settings::paper()),
    ];
    let modes = [("warm", true), ("cold", false)];
    let mut ids = Vec::new();
    let mut cases = Vec::new();
    let mut iterations = Vec::new();
    let mut lap_time = 0.0;
    for (method, settings) in methods {
        for (mode, warm) in modes {
            let mut s = grasp.solver(&settings);
            let reports = lap_reports(&mut s, &traj, warm);
            assert!(
                reports.iter().all(|r| r.status == Status::Optimal),
                "{method}_{mode}: a step failed"
            );
            iterations.push(reports.iter().map(|r| r.iterations as f64).collect::<Vec<f64>>());
            let t0 = Instant::now();
            lap_reports(&mut s, &traj, warm);
            lap_time += t0.elapsed().as_secs_f64() / 2.0;
            ids.push((method, mode));
            cases.push((s, warm));
        }
    }
    // The budget is per case, as when each was timed on its own.
    let laps = if benchmarking() {
        ((STEP_TIMING_BUDGET.as_secs_f64() * cases.len() as f64 / lap_time) as usize).clamp(20, 5000)
    } else {
        2
    };
    let per_step = step_medians(&mut cases, &traj, laps);
    let mut group = c.benchmark_group("trajectory_ex3");
    for ((((method, mode), (s, warm)), iters), per_step) in
        ids.iter().zip(cases.iter_mut()).zip(&iterations).zip(&per_step)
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
             step time over {laps} laps (alternating with the other cases): median of steps {:.0} ns, worst step {worst_k} at {worst:.0} ns",
            median(iters),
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

        let warm = *warm;
        let mut k = 0;
        group.bench_function(&id, |b| {
            b.iter(|| {
                k = (k + 1) % traj.len();
                black_box(step(s, black_box(&traj[k]), warm))
            })
        });
    }
    group.finish();
    write_records("trajectory", &records);
    c.final_summary();
}
