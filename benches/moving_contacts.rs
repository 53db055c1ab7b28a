//! A hand controller's tick when the contacts move: four fingertips on a box the hand turns, each
//! sliding a little on its face every tick, the weight plus a small inertial wrench, a minimum
//! normal force. The scene is precomputed (`TICKS` ticks, cyclic): a tick is
//! `set_contacts` (moving only) + `set_wrench` + `solve` + reading the forces, warm-started from
//! the previous tick as a controller runs it.
//!
//! Benchmark ids `moving_contacts/{pyramid,cone}_{fixed,moving}`: one criterion iteration is one
//! tick. Outside criterion, printed and written to `target/graspforce-bench/moving_contacts.json`:
//! each tick timed on its own over many laps of the scene, the laps of the four cases
//! alternating (each timed lap after an untimed one of its own case), then the median (p50) and
//! the 99th percentile (p99) over all timed ticks of a case.

mod common;

use common::*;
use criterion::Criterion;
use graspforce::{Contact, FrictionModel, Settings, Solver, Status};
use std::f64::consts::PI;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Ticks of the scene: 2 s of a 1 kHz loop.
const TICKS: usize = 2000;
/// Time spent on the per-tick timing of one case, in benchmark mode.
const TICK_TIMING_BUDGET: Duration = Duration::from_millis(1500);
/// Box half-extents (m), mass (kg), friction coefficient, minimum normal force (N).
const HALF: [f64; 3] = [0.03, 0.04, 0.05];
const MASS: f64 = 0.5;
const MU: f64 = 0.8;
const MIN_NORMAL: f64 = 0.5;

type Mat3 = [[f64; 3]; 3];

fn mat_vec(r: &Mat3, v: &[f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2])
}

/// Rotation by `a` about the unit axis `u` (Rodrigues).
fn rotation(u: &[f64; 3], a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let k = 3 - i - j;
            let cross = match (i, j) {
                _ if i == j => 0.0,
                _ if (i + 1) % 3 == j => -u[k],
                _ => u[k],
            };
            c * f64::from(i == j) + (1.0 - c) * u[i] * u[j] + s * cross
        })
    })
}

/// One tick of the scene: the contacts in the world frame (object at the origin) and the wrench.
struct Tick {
    contacts: Vec<Contact>,
    wrench: [f64; 6],
}

/// The box turns back and forth about a tilted axis (0.6 rad, 1 s period) while two fingertips on
/// +x and two on -x slide about 5 mm on their faces; the object's acceleration and angular
/// acceleration follow the motion (a small inertial wrench beside the weight).
fn scene() -> Vec<Tick> {
    let norm = (1.0f64 + 0.09 + 0.04).sqrt();
    let axis = [0.3 / norm, 0.2 / norm, 1.0 / norm];
    // Face points and inward normals in the object frame, and each finger's sliding phase.
    let fingers: [([f64; 3], [f64; 3], f64); 4] = [
        ([HALF[0], 0.02, 0.015], [-1.0, 0.0, 0.0], 0.0),
        ([HALF[0], -0.02, 0.01], [-1.0, 0.0, 0.0], 1.3),
        ([-HALF[0], 0.015, 0.0], [1.0, 0.0, 0.0], 2.1),
        ([-HALF[0], -0.01, -0.02], [1.0, 0.0, 0.0], 3.7),
    ];
    let dt = 1e-3;
    let omega = 2.0 * PI;
    (0..TICKS)
        .map(|k| {
            let t = k as f64 * dt;
            let angle = 0.6 * (omega * t).sin();
            let alpha = -0.6 * omega * omega * (omega * t).sin();
            let r = rotation(&axis, angle);
            let contacts = fingers
                .iter()
                .map(|(p, n, phase)| {
                    let slide = 0.005 * (3.0 * omega * t + phase).sin();
                    let local = [p[0], p[1] + slide, p[2] + 0.5 * slide];
                    Contact {
                        position: mat_vec(&r, &local),
                        normal: mat_vec(&r, n),
                        tangent: mat_vec(&r, &[0.0, 1.0, 0.0]),
                        friction: MU,
                    }
                })
                .collect();
            // A box's inertia about its centre, times the angular acceleration about the axis;
            // the centre sways 1 cm along y.
            let inertia = HALF.map(|h| h * h);
            let ix = MASS / 3.0 * (inertia[1] + inertia[2]);
            let iy = MASS / 3.0 * (inertia[0] + inertia[2]);
            let iz = MASS / 3.0 * (inertia[0] + inertia[1]);
            let ay = -0.01 * omega * omega * (omega * t).cos();
            let wrench = [
                0.0,
                -MASS * ay,
                -MASS * 9.81,
                -ix * alpha * axis[0],
                -iy * alpha * axis[1],
                -iz * alpha * axis[2],
            ];
            Tick { contacts, wrench }
        })
        .collect()
}

/// One case: a model, and whether the contacts move (set every tick) or stay as at tick 0.
struct Case {
    id: String,
    solver: Solver,
    moving: bool,
    forces: Vec<f64>,
}

impl Case {
    fn new(model: &str, friction_model: FrictionModel, moving: bool, scene: &[Tick]) -> Self {
        let settings = Settings {
            friction_model,
            min_normal_force: MIN_NORMAL,
            ..Settings::default()
        };
        let solver = Solver::new(&scene[0].contacts, &settings).expect("solver");
        let forces = vec![0.0; solver.num_forces()];
        let mode = if moving { "moving" } else { "fixed" };
        Case {
            id: format!("{model}_{mode}"),
            solver,
            moving,
            forces,
        }
    }

    #[inline]
    fn tick(&mut self, t: &Tick) -> Status {
        if self.moving {
            self.solver.set_contacts(&t.contacts).unwrap();
        }
        self.solver.set_wrench(&t.wrench).unwrap();
        let status = self.solver.solve().status;
        if let Ok(f) = self.solver.forces() {
            self.forces.copy_from_slice(f);
        }
        status
    }
}

/// Every tick's time in ns for each case over `laps` timed laps, the cases' laps alternating.
fn tick_times(cases: &mut [Case], scene: &[Tick], laps: usize) -> Vec<Vec<f64>> {
    let mut times = vec![Vec::with_capacity(laps * scene.len()); cases.len()];
    for _ in 0..laps {
        for (case, times) in cases.iter_mut().zip(times.iter_mut()) {
            for t in scene {
                black_box(case.tick(black_box(t)));
            }
            for t in scene {
                let t0 = Instant::now();
                black_box(case.tick(black_box(t)));
                times.push(t0.elapsed().as_nanos() as f64);
            }
        }
    }
    times
}

fn percentile(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let scene = scene();
    let (mut cases, mut iterations) = (Vec::new(), Vec::new());
    for (model, friction_model) in [
        ("pyramid", FrictionModel::OuterPyramid),
        ("cone", FrictionModel::ExactCone),
    ] {
        for moving in [false, true] {
            let mut case = Case::new(model, friction_model, moving, &scene);
            // The second lap is the one counted: it starts warm from the scene's last tick.
            let mut total = 0;
            for lap in 0..2 {
                for t in &scene {
                    assert_eq!(case.tick(t), Status::Optimal, "{}: a tick failed", case.id);
                    total += lap * case.solver.report().iterations;
                }
            }
            iterations.push(f64::from(total) / TICKS as f64);
            cases.push(case);
        }
    }
    let laps = if benchmarking() {
        let t0 = Instant::now();
        tick_times(&mut cases, &scene, 1);
        let lap = t0.elapsed().as_secs_f64() / cases.len() as f64 / 2.0;
        ((TICK_TIMING_BUDGET.as_secs_f64() / lap) as usize).clamp(5, 500)
    } else {
        1
    };
    let mut times = tick_times(&mut cases, &scene, laps);
    let mut records = Vec::new();
    let mut group = c.benchmark_group("moving_contacts");
    for ((case, times), iterations) in cases.iter_mut().zip(times.iter_mut()).zip(iterations) {
        let (p50, p99) = (percentile(times, 0.5), percentile(times, 0.99));
        println!(
            "moving_contacts {}: tick p50 {p50:.0} ns, p99 {p99:.0} ns over {laps} laps of {TICKS} ticks; \
             {iterations:.2} iterations per tick",
            case.id
        );
        records.push(
            Record::new()
                .str("case", &case.id)
                .num("iterations_mean", iterations)
                .num("laps", laps as f64)
                .num("tick_ns_p50", p50)
                .num("tick_ns_p99", p99),
        );
        let (id, mut k) = (case.id.clone(), 0);
        group.bench_function(&id, |b| {
            b.iter(|| {
                k = (k + 1) % scene.len();
                black_box(case.tick(black_box(&scene[k])))
            })
        });
    }
    group.finish();
    write_records("moving_contacts", &records);
    c.final_summary();
}
