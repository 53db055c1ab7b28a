//! Grasp analysis against one solve of the same grasps: epsilon L1 (outer pyramid, m = 8) on 3-5
//! contacts, force closure and `max_wrench`, each over a list of 32 seeded random grasps per
//! contact count (one criterion iteration: the next grasp of the list). The grasps are written to
//! `target/graspforce-bench/analysis_grasps.json`, where `scripts/bench_analysis.py` computes the
//! same epsilon with scipy's `ConvexHull` (the way open-source planners do) and writes the ratios
//! to `benches/ANALYSIS.md`.
//!
//! Ids: `analysis/{epsilon_l1,force_closure,max_wrench,solve}/n`. `solve` is a cold solve
//! (`reset_warm_start`, then `solve`) of a wrench balanced by forces strictly inside the model.
//! The same grasps on the exact cone, as hard contacts and as elliptic soft fingers (torsion
//! 0.05 of the object's scale), with normal forces of at most 3 (the wrench's own take 1):
//! `analysis_{cone,elliptic}/{force_closure,max_wrench,solve}/n`.

#[path = "../tests/common/mod.rs"]
mod fixtures;

use criterion::Criterion;
use fixtures::{Object, SplitMix, random_contacts};
use graspforce::{Contact, ContactModel, FrictionModel, QualityNorm, Settings, Solver};
use std::fmt::Write as _;
use std::hint::black_box;

const GRASPS: usize = 32;
const FACES: u32 = 8;

fn settings() -> Settings {
    Settings {
        friction_model: FrictionModel::OuterPyramid,
        pyramid_faces: FACES,
        ..Settings::default()
    }
}

/// A solver of the grasp on the exact cone, its contacts hard or soft, normal forces at most 3.
fn cone_solver((contacts, scale, _): &Case, soft: bool) -> Solver {
    let model = if soft {
        ContactModel::Soft { torsion: 0.05 * scale }
    } else {
        ContactModel::Hard
    };
    let settings = Settings {
        friction_model: FrictionModel::ExactCone,
        ..Settings::default()
    };
    let n = contacts.len();
    let mut solver = Solver::with_models(contacts, &vec![model; n], &settings).unwrap();
    solver.set_normal_force_limits(&vec![0.0; n], &vec![3.0; n]).unwrap();
    solver
}

/// Force closure, `max_wrench` and a cold solve on the exact cone, hard and soft, of each grasp's
/// wrench (its forces stay inside the cone, soft fingers adding no torsion).
fn bench_models(c: &mut Criterion, all: &[(usize, Vec<Case>)]) {
    for (name, soft) in [("cone", false), ("elliptic", true)] {
        let mut group = c.benchmark_group(format!("analysis_{name}"));
        for (n, list) in all {
            let mut solvers: Vec<(Solver, [f64; 6])> = list
                .iter()
                .map(|case| {
                    let mut s = cone_solver(case, soft);
                    // Workspaces allocated before timing.
                    s.max_wrench(&case.2).unwrap();
                    (s, case.2)
                })
                .collect();
            let mut k = 0;
            let mut next = move || {
                k = (k + 1) % GRASPS;
                k
            };
            group.bench_function(format!("force_closure/{n}"), |b| {
                b.iter(|| black_box(solvers[next()].0.force_closure().unwrap()))
            });
            group.bench_function(format!("max_wrench/{n}"), |b| {
                b.iter(|| {
                    let (s, w) = &mut solvers[next()];
                    black_box(s.max_wrench(w).unwrap())
                })
            });
            group.bench_function(format!("solve/{n}"), |b| {
                b.iter(|| {
                    let (s, w) = &mut solvers[next()];
                    s.set_wrench(w).unwrap();
                    s.reset_warm_start();
                    black_box(s.solve())
                })
            });
        }
        group.finish();
    }
}

/// One benchmark grasp: contacts, length scale, a wrench balanced by forces inside the cones.
type Case = (Vec<Contact>, f64, [f64; 6]);

/// `GRASPS` force-closure grasps of `n` contacts (others are skipped).
fn grasps(n: usize) -> Vec<Case> {
    let mut rng = SplitMix::new(0x616e_616c + n as u64);
    let mut out = Vec::new();
    while out.len() < GRASPS {
        let object = Object::random(&mut rng);
        let contacts = random_contacts(&mut rng, &object, n, (0.5, 1.2));
        let mut s = Solver::new(&contacts, &settings()).unwrap();
        if !s.force_closure().unwrap().closed {
            continue;
        }
        let f: Vec<f64> = contacts
            .iter()
            .flat_map(|c| [1.0, 0.3 * c.friction, -0.2 * c.friction])
            .collect();
        let g = s.grasp_matrix();
        let w: [f64; 6] = std::array::from_fn(|r| -(0..f.len()).map(|c| g[r + 6 * c] * f[c]).sum::<f64>());
        out.push((contacts, object.scale, w));
    }
    out
}

fn write_grasps(all: &[(usize, Vec<Case>)]) {
    let mut json = String::from("[\n");
    for (n, list) in all {
        for (contacts, scale, _) in list {
            let c: Vec<String> = contacts
                .iter()
                .map(|c| {
                    let frame = graspforce::contact_frame(&c.normal, &c.tangent).unwrap();
                    format!(
                        "{{\"p\": {:?}, \"n\": {:?}, \"t1\": {:?}, \"t2\": {:?}, \"mu\": {:?}}}",
                        c.position, frame[0], frame[1], frame[2], c.friction
                    )
                })
                .collect();
            let _ = writeln!(
                json,
                "{{\"n\": {n}, \"faces\": {FACES}, \"torque_scale\": {scale:?}, \"contacts\": [{}]}},",
                c.join(", ")
            );
        }
    }
    json.pop();
    json.pop();
    json.push_str("\n]\n");
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/graspforce-bench");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("analysis_grasps.json"), json).unwrap();
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let all: Vec<_> = (3..=5).map(|n| (n, grasps(n))).collect();
    write_grasps(&all);
    let mut group = c.benchmark_group("analysis");
    for (n, list) in &all {
        let mut solvers: Vec<(Solver, f64, [f64; 6])> = list
            .iter()
            .map(|(contacts, scale, w)| {
                let mut s = Solver::new(contacts, &settings()).unwrap();
                // Workspaces allocated before timing.
                s.epsilon_quality(QualityNorm::L1, *scale).unwrap();
                (s, *scale, *w)
            })
            .collect();
        let mut k = 0;
        let mut next = move || {
            k = (k + 1) % GRASPS;
            k
        };
        group.bench_function(format!("epsilon_l1/{n}"), |b| {
            b.iter(|| {
                let (s, scale, _) = &mut solvers[next()];
                black_box(s.epsilon_quality(QualityNorm::L1, *scale).unwrap())
            })
        });
        group.bench_function(format!("force_closure/{n}"), |b| {
            b.iter(|| black_box(solvers[next()].0.force_closure().unwrap()))
        });
        group.bench_function(format!("max_wrench/{n}"), |b| {
            b.iter(|| {
                let (s, _, w) = &mut solvers[next()];
                black_box(s.max_wrench(w).unwrap())
            })
        });
        group.bench_function(format!("solve/{n}"), |b| {
            b.iter(|| {
                let (s, _, w) = &mut solvers[next()];
                s.set_wrench(w).unwrap();
                s.reset_warm_start();
                black_box(s.solve())
            })
        });
    }
    group.finish();
    bench_models(&mut c, &all);
    c.final_summary();
}
