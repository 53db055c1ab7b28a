//! The report's Examples 1 and 2, cold solves: graspforce's methods and models, the same solve
//! through the C ABI, and the peers (Clarabel QP/SOCP, OSQP QP) on the same problems.
//!
//! Benchmark ids (`report_ex1/...`, `report_ex2/...`):
//! * `gf_exact` (outer pyramid, m = 12), `gf_dual_report` (the report's alpha 0.7, eps 1e-4),
//!   `gf_dual_auto` (automatic step), `gf_cone` (exact cone): solver built once, each iteration
//!   `reset_warm_start` + `set_wrench` + `solve`.
//! * `gf_exact_capi`: the same as `gf_exact` through `gf_solver_reset_warm_start` +
//!   `gf_solver_set_wrench` + `gf_solver_solve`.
//! * `clarabel_qp`, `clarabel_socp`, `osqp_qp`: setup + solve as a user calls them;
//!   `..._solve`: the solve phase only (wrench updated in place, then solve).

mod common;

use common::*;
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion};
use graspforce::ffi::{
    GfReport, GfSolver, GfStatus, gf_options_default, gf_solver_create_from_grasp_matrix, gf_solver_destroy,
    gf_solver_reset_warm_start, gf_solver_set_wrench, gf_solver_solve,
};
use graspforce::{Method, Settings};
use std::hint::black_box;

/// graspforce's configurations measured on each example.
fn graspforce_cases() -> [(&'static str, Settings); 4] {
    [
        ("gf_exact", Model::Pyramid(12).settings()),
        ("gf_dual_report", Settings::paper()),
        (
            "gf_dual_auto",
            Settings {
                method: Method::DualGradient,
                ..Settings::default()
            },
        ),
        ("gf_cone", Model::Cone.settings()),
    ]
}

fn bench_graspforce(group: &mut BenchmarkGroup<WallTime>, grasp: &Grasp, records: &mut Vec<Record>) {
    for (id, settings) in graspforce_cases() {
        let mut s = grasp.solved(&settings);
        records.push(graspforce_record(&grasp.name, id, s.report()));
        let w = grasp.wrench;
        group.bench_function(id, |b| b.iter(|| black_box(cold_solve(&mut s, black_box(&w)))));
    }
}

/// `gf_exact` through the C ABI (default options = outer pyramid, m = 12, exact).
fn bench_capi(group: &mut BenchmarkGroup<WallTime>, grasp: &Grasp) {
    let options = gf_options_default();
    let mut h: *mut GfSolver = std::ptr::null_mut();
    // SAFETY: the grasp's buffers hold 18 n and n values; `h` is written on success only.
    let st = unsafe {
        gf_solver_create_from_grasp_matrix(
            grasp.g.as_ptr(),
            grasp.num_contacts(),
            grasp.mu.as_ptr(),
            &options,
            &mut h,
        )
    };
    assert_eq!(st, GfStatus::GfOk);
    let mut report = GfReport::default();
    // SAFETY: `h` is the live handle created above, used by this thread only; `w` has 6 values.
    let cold = |h: *mut GfSolver, w: &[f64; 6], report: &mut GfReport| unsafe {
        gf_solver_reset_warm_start(h);
        gf_solver_set_wrench(h, w.as_ptr());
        gf_solver_solve(h, report)
    };
    assert_eq!(cold(h, &grasp.wrench, &mut report), GfStatus::GfOk);
    let w = grasp.wrench;
    group.bench_function("gf_exact_capi", |b| {
        b.iter(|| black_box(cold(h, black_box(&w), &mut report)))
    });
    // SAFETY: the live handle created above, destroyed once.
    unsafe { gf_solver_destroy(h) };
}

fn bench_peers(group: &mut BenchmarkGroup<WallTime>, grasp: &Grasp, records: &mut Vec<Record>) {
    for model in [Model::Pyramid(12), Model::Cone] {
        for peer in Peer::all(grasp, model) {
            records.push(check_peer(&grasp.name, grasp, &peer));
            let w = grasp.wrench;
            group.bench_function(peer.name(), |b| {
                b.iter(|| black_box(peer.setup_and_solve(black_box(&w))))
            });
            let mut inst = peer.setup(&w);
            group.bench_function(format!("{}_solve", peer.name()), |b| {
                b.iter(|| {
                    inst.set_wrench(black_box(&w));
                    inst.solve();
                })
            });
        }
    }
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let mut records = Vec::new();
    let mut accuracy = Vec::new();
    for (name, w) in [("ex1", EX1), ("ex2", EX2)] {
        let grasp = Grasp::report(name, w);
        let mut group = c.benchmark_group(format!("report_{name}"));
        bench_graspforce(&mut group, &grasp, &mut records);
        bench_capi(&mut group, &grasp);
        bench_peers(&mut group, &grasp, &mut accuracy);
        group.finish();
    }
    write_records("report_graspforce", &records);
    write_records("report_accuracy", &accuracy);
    c.final_summary();
}
