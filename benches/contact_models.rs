//! Soft fingers (docs/design.md §8), cold solves: graspforce's exact method on the outer soft
//! pyramid (m = 12: 62 faces per finger) and on the elliptic model (exact cone), against
//! Clarabel on identical problems (the QP of the documented face grid, the SOCP of
//! `(mu fn, ft1, ft2, mu tau / gamma)` in a second-order cone; torsion counted as that force in
//! the objective): Clarabel's solve phase (wrench updated in place, setup excluded), and its
//! setup + solve.
//!
//! Benchmark ids (`soft_pinch/...`, `soft_three_fingers/...`): `gf_m12`, `gf_cone` (solver built
//! once, each iteration `reset_warm_start` + `set_wrench` + `solve`), `clarabel_qp_solve`,
//! `clarabel_socp_solve` (the solve phase, the targets' measure) and `clarabel_qp`,
//! `clarabel_socp` (setup + solve, as the report examples' targets measure it).

mod common;

use common::fixtures::report_contacts;
use common::*;
use criterion::Criterion;
use graspforce::{Contact, ContactModel, Settings, Solver};
use std::hint::black_box;

/// A grasp of soft fingers with torsion `gamma`, its grasp matrix as the library builds it.
fn soft_grasp(name: &str, contacts: &[Contact], gamma: f64, wrench: [f64; 6]) -> Grasp {
    let models = vec![ContactModel::Soft { torsion: gamma }; contacts.len()];
    let solver = Solver::with_models(contacts, &models, &Settings::default()).expect("valid grasp");
    Grasp {
        name: name.to_string(),
        g: solver.grasp_matrix().to_vec(),
        mu: contacts.iter().map(|c| c.friction).collect(),
        models,
        wrench,
    }
}

/// The soft pinch of docs/design.md §8: two soft fingers 2 apart along x, `mu = 0.5`,
/// `gamma = 0.02`, holding a weight with a sideways push and a twist about their axis.
fn soft_pinch() -> Grasp {
    let finger = |x: f64| Contact {
        position: [x, 0.0, 0.0],
        normal: [-x, 0.0, 0.0],
        tangent: [0.0, 1.0, 0.0],
        friction: 0.5,
    };
    soft_grasp(
        "soft_pinch",
        &[finger(-1.0), finger(1.0)],
        0.02,
        [0.0, 0.3, -1.0, 0.02, 0.0, 0.0],
    )
}

/// The report's three contacts (docs/design.md §2) as soft fingers, `gamma = 0.05`, holding
/// Example 1's weight with a twist about the vertical.
fn soft_three_fingers() -> Grasp {
    soft_grasp(
        "soft_three_fingers",
        &report_contacts(),
        0.05,
        [0.0, 0.0, -1.0, 0.0, 0.0, 0.2],
    )
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let mut records = Vec::new();
    let mut accuracy = Vec::new();
    for grasp in [soft_pinch(), soft_three_fingers()] {
        let mut group = c.benchmark_group(grasp.name.clone());
        for (id, model) in [("gf_m12", Model::Pyramid(12)), ("gf_cone", Model::Cone)] {
            let mut s = grasp.solved(&model.settings());
            records.push(graspforce_record(&grasp.name, id, s.report()));
            let w = grasp.wrench;
            group.bench_function(id, |b| b.iter(|| black_box(cold_solve(&mut s, black_box(&w)))));
            let peer = Peer::new(PeerLib::Clarabel, &grasp, model).expect("clarabel takes both models");
            accuracy.push(check_peer(&grasp.name, &grasp, &peer));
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
        group.finish();
    }
    write_records("contact_models_graspforce", &records);
    write_records("contact_models_accuracy", &accuracy);
    c.final_summary();
}
