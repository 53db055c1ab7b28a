//! The solve path allocates nothing after construction: `set_wrench`, `solve`, `forces`,
//! `object_forces`, `set_contacts` / `set_grasp_matrix` (same count) and `reset_warm_start` (and `solve_sequence`), for
//! both methods and both pyramids (and the exact method on the exact cone), on the report's grasp and on a 20-contact grasp with 64 faces.
//!
//! A counting global allocator (this file is its own test binary) counts the allocations of the
//! measuring thread only: the harness's other threads allocate concurrently.

mod common;
use common::*;
use graspforce::{Contact, FrictionModel, Method, Settings, Solver, Status};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// Whether this thread is measuring, and what it counted (const-initialised `Cell`s: using
    /// them never allocates).
    static MEASURING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

fn record() {
    // `try_with`: the allocator may run while thread-locals are being torn down.
    let _ = MEASURING.try_with(|m| {
        if m.get() {
            let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        }
    });
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        record();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        record();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        record();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // Freeing is heap traffic too: nothing allocated before the measurement may be dropped.
        record();
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Heap operations (allocations, reallocations, frees) this thread performs inside `f`.
fn heap_operations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    COUNT.with(|c| c.set(0));
    MEASURING.with(|m| m.set(true));
    let r = f();
    MEASURING.with(|m| m.set(false));
    (COUNT.with(|c| c.get()), r)
}

#[test]
fn the_counter_counts() {
    let (n, v) = heap_operations(|| {
        let v: Vec<u8> = Vec::with_capacity(100);
        std::hint::black_box(v)
    });
    assert_eq!(n, 1);
    let (n, _) = heap_operations(move || drop(v));
    assert_eq!(n, 1);
    let (n, _) = heap_operations(|| std::hint::black_box(2 + 2));
    assert_eq!(n, 0);
}

/// What one workload exercised, read after the measurement.
#[derive(Default)]
struct Tally {
    optimal: usize,
    infeasible: usize,
    other: usize,
}

/// The measured workload: for each wrench, `set_wrench`, `solve`, `forces`, `object_forces`;
/// every 7th wrench new geometry (alternating between two), every 11th a warm-start reset.
/// Statuses are written into `statuses` (pre-sized) so that nothing is allocated to keep them.
fn workload(
    solver: &mut Solver,
    geometry: &mut dyn FnMut(&mut Solver, usize),
    wrenches: &[[f64; 6]],
    buf: &mut [f64],
    statuses: &mut [Status],
) -> f64 {
    let mut checksum = 0.0;
    for (k, w) in wrenches.iter().enumerate() {
        if k % 7 == 6 {
            geometry(solver, k);
        }
        if k % 11 == 10 {
            solver.reset_warm_start();
        }
        solver.set_wrench(w).unwrap();
        let report = solver.solve();
        statuses[k] = report.status;
        if let Ok(f) = solver.forces() {
            checksum += f[0];
        }
        if solver.object_forces(buf).is_ok() {
            checksum += buf[0];
        }
    }
    checksum
}

fn run_case(
    name: &str,
    mut solver: Solver,
    geometry: &mut dyn FnMut(&mut Solver, usize),
    wrenches: &[[f64; 6]],
) -> Tally {
    let mut buf = vec![0.0; 3 * solver.num_contacts()];
    let mut statuses = vec![Status::NotSolved; wrenches.len()];
    let (ops, checksum) = heap_operations(|| workload(&mut solver, geometry, wrenches, &mut buf, &mut statuses));
    assert_eq!(ops, 0, "{name}: {ops} heap operations after construction");
    let mut t = Tally::default();
    for s in &statuses {
        match s {
            Status::Optimal => t.optimal += 1,
            Status::Infeasible(_) => t.infeasible += 1,
            _ => t.other += 1,
        }
    }
    assert!(checksum.is_finite());
    println!(
        "{name}: {} solves, {} optimal, {} infeasible, {} other, 0 heap operations",
        wrenches.len(),
        t.optimal,
        t.infeasible,
        t.other
    );
    t
}

fn all_settings() -> Vec<Settings> {
    let mut v = vec![];
    for method in [Method::Exact, Method::DualGradient] {
        for friction_model in [FrictionModel::OuterPyramid, FrictionModel::InnerPyramid] {
            v.push(Settings {
                method,
                friction_model,
                // Keeps the dual gradient's slow solves (and the test) short; a MaxIterations
                // outcome is as good as any for counting allocations.
                max_iterations: 20_000,
                ..Settings::default()
            });
        }
    }
    // The exact cone (exact method only): its Newton polish runs in the same buffers.
    v.push(Settings {
        friction_model: FrictionModel::ExactCone,
        ..Settings::default()
    });
    v
}

/// The report's wrenches: Examples 1 and 2, the rotation of Example 3, and random ones (some of
/// which the three contacts cannot balance).
fn report_wrenches() -> Vec<[f64; 6]> {
    let mut rng = SplitMix::new(7);
    let mut v = vec![EX1, EX2];
    for k in 0..50 {
        let a = 2.0 * std::f64::consts::PI * k as f64 / 50.0;
        v.push([a.cos(), a.sin(), 0.0, 0.0, 0.0, 0.0]);
    }
    while v.len() < 100 {
        if v.len() % 5 == 0 {
            // Beyond three contacts of fmax = REPORT_FMAX (at most 3 * 1.05 * REPORT_FMAX of force).
            let d = rng.unit3();
            v.push([500.0 * d[0], 500.0 * d[1], 500.0 * d[2], 0.0, 0.0, 0.0]);
        } else {
            v.push(std::array::from_fn(|_| rng.normal()));
        }
    }
    v
}

/// Normal-force limit on the report's grasp, so that some wrenches are infeasible.
const REPORT_FMAX: f64 = 100.0;

fn moved(contacts: &[Contact], rng: &mut SplitMix, by: f64) -> Vec<Contact> {
    contacts
        .iter()
        .map(|c| {
            let (dp, dn) = (rng.unit3(), rng.unit3());
            Contact {
                position: std::array::from_fn(|k| c.position[k] + by * dp[k]),
                normal: std::array::from_fn(|k| c.normal[k] + by * dn[k]),
                ..*c
            }
        })
        .collect()
}

#[test]
fn report_grasp_solves_without_allocating() {
    let wrenches = report_wrenches();
    let contacts = report_contacts().to_vec();
    let alt = moved(&contacts, &mut SplitMix::new(11), 1e-3);
    let g = report_grasp_matrix();
    let mut g_alt = g.clone();
    g_alt
        .iter_mut()
        .enumerate()
        .for_each(|(i, x)| *x += 1e-4 * ((i % 5) as f64 - 2.0));
    for settings in all_settings() {
        let settings = Settings {
            max_normal_force: REPORT_FMAX,
            ..settings
        };
        // Geometry path, new contacts now and then.
        let solver = Solver::new(&contacts, &settings).unwrap();
        let mut geometry = |s: &mut Solver, k: usize| {
            let c = if (k / 7).is_multiple_of(2) { &alt } else { &contacts };
            s.set_contacts(c).unwrap();
        };
        let name = format!("report contacts, {:?}/{:?}", settings.method, settings.friction_model);
        let t = run_case(&name, solver, &mut geometry, &wrenches);
        assert!(
            t.optimal >= 50 && t.infeasible >= 5,
            "{name}: workload did not exercise both verdicts"
        );
        // Grasp-matrix path, new matrices now and then.
        let solver = Solver::from_grasp_matrix(&g, &[0.3; 3], &settings).unwrap();
        let mut geometry = |s: &mut Solver, k: usize| {
            let m = if (k / 7).is_multiple_of(2) { &g_alt } else { &g };
            s.set_grasp_matrix(m, &[0.3; 3]).unwrap();
        };
        let name = format!("report matrix, {:?}/{:?}", settings.method, settings.friction_model);
        let t = run_case(&name, solver, &mut geometry, &wrenches);
        assert!(
            t.optimal >= 50 && t.infeasible >= 5,
            "{name}: workload did not exercise both verdicts"
        );
    }
}

/// The report's grasp with a soft finger, a frictionless contact and a hard one, on every
/// setting (the exact cone's methods and the soft pyramids included): nothing allocated either.
#[test]
fn mixed_contact_models_solve_without_allocating() {
    let wrenches = report_wrenches();
    let contacts = report_contacts().to_vec();
    let alt = moved(&contacts, &mut SplitMix::new(13), 1e-3);
    use graspforce::ContactModel as Model;
    let models = [Model::Soft { torsion: 0.05 }, Model::Frictionless, Model::Hard];
    for settings in all_settings() {
        let settings = Settings {
            max_normal_force: REPORT_FMAX,
            ..settings
        };
        let solver = Solver::with_models(&contacts, &models, &settings).unwrap();
        let mut geometry = |s: &mut Solver, k: usize| {
            let c = if (k / 7).is_multiple_of(2) { &alt } else { &contacts };
            s.set_contacts(c).unwrap();
        };
        let name = format!("mixed models, {:?}/{:?}", settings.method, settings.friction_model);
        let t = run_case(&name, solver, &mut geometry, &wrenches);
        assert!(
            t.optimal >= 20 && t.infeasible >= 5,
            "{name}: workload did not exercise both verdicts"
        );
    }
}

#[test]
fn twenty_contacts_sixty_four_faces_solve_without_allocating() {
    let mut rng = SplitMix::new(0x2064);
    let object = Object::random(&mut rng);
    let contacts = random_contacts(&mut rng, &object, 20, (0.3, 1.0));
    let alt = moved(&contacts, &mut rng, 1e-3 * object.scale);
    let g = grasp_matrix_of(&contacts);
    // Wrenches balanced by interior forces (feasible), drifting smoothly as in a control loop,
    // with every 10th one far too heavy for the normal-force limit (infeasible).
    let models: Vec<ContactModel> = contacts
        .iter()
        .map(|c| ContactModel {
            mu_face: face_mu(FrictionModel::InnerPyramid, c.friction, 64),
            fmin: 0.0,
            fmax: 10.0,
        })
        .collect();
    let base = interior_forces(&mut rng, &models, 1.0);
    let step = interior_forces(&mut rng, &models, 1.0);
    let wrenches: Vec<[f64; 6]> = (0..100)
        .map(|k| {
            if k % 10 == 9 {
                [1e4, 0.0, 0.0, 0.0, 0.0, 0.0]
            } else {
                let t = 0.5 + 0.5 * (k as f64 * 0.1).sin();
                let f: Vec<f64> = base.iter().zip(&step).map(|(a, b)| a * (1.0 - t) + b * t).collect();
                wrench_balanced_by(&g, &f)
            }
        })
        .collect();
    for settings in all_settings() {
        let settings = Settings {
            pyramid_faces: 64,
            max_normal_force: 10.0,
            // About 20 us per dual-gradient step at this size: a short budget and a looser eps keep
            // the test quick while still reaching the stop test on most wrenches.
            max_iterations: 5_000,
            tolerance: 1e-2,
            ..settings
        };
        let solver = Solver::new(&contacts, &settings).unwrap();
        let mut geometry = |s: &mut Solver, k: usize| {
            let c = if (k / 7).is_multiple_of(2) { &alt } else { &contacts };
            s.set_contacts(c).unwrap();
        };
        let name = format!(
            "20 contacts, m = 64, {:?}/{:?}",
            settings.method, settings.friction_model
        );
        let t = run_case(&name, solver, &mut geometry, &wrenches);
        assert!(t.infeasible >= 10, "{name}: the heavy wrenches must be infeasible");
        assert!(t.optimal + t.other >= 90, "{name}");
        if settings.method == Method::Exact {
            assert_eq!(t.optimal, 90, "{name}: the exact method solves every feasible wrench");
        } else {
            assert!(t.optimal > 0 && t.other > 0, "{name}: both stop paths exercised");
        }
    }
}

/// Twenty contacts of every model (soft fingers, hard and frictionless contacts in turn) on both
/// pyramids of 8 and 64 faces, method exact: the dual Newton method with the soft fingers' sets
/// projected row by row, and the active set where it hands over (the heavy wrenches): nothing
/// allocated after construction either.
#[test]
fn twenty_mixed_contacts_solve_without_allocating() {
    use graspforce::ContactModel as Model;
    let mut rng = SplitMix::new(0x5f7);
    let object = Object::random(&mut rng);
    let contacts = random_contacts(&mut rng, &object, 20, (0.3, 1.0));
    let alt = moved(&contacts, &mut rng, 1e-3 * object.scale);
    let models: Vec<Model> = (0..20)
        .map(|i| match i % 3 {
            0 => Model::Soft { torsion: 0.05 },
            1 => Model::Hard,
            _ => Model::Frictionless,
        })
        .collect();
    let wrenches: Vec<[f64; 6]> = (0..100)
        .map(|k| {
            if k % 10 == 9 {
                [1e4, 0.0, 0.0, 0.0, 0.0, 0.0]
            } else {
                let t = k as f64 * 0.1;
                [0.1 * t.sin(), 0.1 * t.cos(), -1.0, 0.02 * t.sin(), 0.0, 0.01]
            }
        })
        .collect();
    for friction_model in [FrictionModel::OuterPyramid, FrictionModel::InnerPyramid] {
        for pyramid_faces in [8, 64] {
            let settings = Settings {
                friction_model,
                pyramid_faces,
                max_normal_force: 10.0,
                ..Settings::default()
            };
            let solver = Solver::with_models(&contacts, &models, &settings).unwrap();
            let mut geometry = |s: &mut Solver, k: usize| {
                let c = if (k / 7).is_multiple_of(2) { &alt } else { &contacts };
                s.set_contacts(c).unwrap();
            };
            let name = format!("20 mixed contacts, m = {pyramid_faces}, {friction_model:?}");
            let t = run_case(&name, solver, &mut geometry, &wrenches);
            assert_eq!((t.optimal, t.infeasible), (90, 10), "{name}");
        }
    }
}

/// `solve_sequence` allocates nothing either: the report's wrenches (feasible and infeasible,
/// so the sequence writes NaN blocks and resets) in one call per settings, buffers sized before.
#[test]
fn a_sequence_solves_without_allocating() {
    let wrenches = report_wrenches();
    for settings in all_settings() {
        let settings = Settings {
            max_normal_force: REPORT_FMAX,
            ..settings
        };
        let mut solver = Solver::new(&report_contacts(), &settings).unwrap();
        let mut forces = vec![0.0; solver.num_forces() * wrenches.len()];
        let mut reports = vec![graspforce::SolveReport::default(); wrenches.len()];
        let (ops, result) = heap_operations(|| solver.solve_sequence(&wrenches, &mut forces, &mut reports));
        result.unwrap();
        let name = format!("sequence, {:?}/{:?}", settings.method, settings.friction_model);
        assert_eq!(ops, 0, "{name}: {ops} heap operations");
        let optimal = reports.iter().filter(|r| r.status == Status::Optimal).count();
        let nan_blocks = forces.chunks(solver.num_forces()).filter(|f| f[0].is_nan()).count();
        assert!(
            optimal >= 50 && nan_blocks >= 5,
            "{name}: {optimal} optimal, {nan_blocks} NaN blocks"
        );
    }
}

/// Through the C ABI too: `gf_solver_solve_sequence` writes `GfReport`s straight from the core's
/// reports and records the first failure's message in place.
#[test]
fn a_sequence_through_the_c_abi_allocates_nothing() {
    use graspforce::ffi::*;
    let wrenches = report_wrenches();
    let contacts = report_contacts().iter().map(GfContact::from).collect::<Vec<_>>();
    let options = GfOptions {
        max_normal_force: REPORT_FMAX,
        ..gf_options_default()
    };
    let mut forces = vec![0.0; 9 * wrenches.len()];
    let mut reports = vec![GfReport::default(); wrenches.len()];
    // SAFETY: every buffer holds the length passed with it; the handle lives until destroyed.
    unsafe {
        let mut h = std::ptr::null_mut();
        assert_eq!(gf_solver_create(contacts.as_ptr(), 3, &options, &mut h), GfStatus::GfOk);
        let (ops, status) = heap_operations(|| {
            gf_solver_solve_sequence(
                h,
                wrenches.as_ptr().cast(),
                wrenches.len(),
                forces.as_mut_ptr(),
                forces.len(),
                reports.as_mut_ptr(),
                reports.len(),
            )
        });
        assert_eq!(status, GfStatus::GfOk);
        assert_eq!(ops, 0, "{ops} heap operations");
        let infeasible = reports
            .iter()
            .filter(|r| r.status == GfStatus::GfInfeasible as u32)
            .count();
        assert!(
            infeasible >= 5,
            "the first failure's message was recorded: {infeasible}"
        );
        gf_solver_destroy(h);
    }
}

// ---- Grasp analysis: nothing after the first call, which allocates the analysis workspace
// (and the first epsilon call, the polytope's) ----

/// Every analysis once, with and without limits, along a few directions.
fn analyse(s: &mut Solver, n: usize) -> usize {
    let mut done = 0;
    for (lo, hi) in [(0.0, f64::INFINITY), (0.1, 2.0)] {
        let (lo, hi) = ([lo; graspforce::MAX_CONTACTS], [hi; graspforce::MAX_CONTACTS]);
        s.set_normal_force_limits(&lo[..n], &hi[..n]).unwrap();
        done += usize::from(s.force_closure().is_ok());
        done += usize::from(s.min_friction().is_ok());
        // A soft finger's pyramid of 64 azimuths has 2048 vertices: the polytope still fits.
        done += usize::from(s.epsilon_quality(graspforce::QualityNorm::L1, 0.5).is_ok());
        for d in [EX1, EX2, [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]] {
            // Infeasible (an error that allocates nothing) or a value: both count.
            done += usize::from(matches!(
                s.max_wrench(&d),
                Ok(_) | Err(graspforce::Error::Infeasible(_))
            ));
        }
    }
    done
}

fn analysis_models() -> Vec<Settings> {
    [
        (FrictionModel::OuterPyramid, 8),
        (FrictionModel::InnerPyramid, 64),
        (FrictionModel::ExactCone, 12),
    ]
    .into_iter()
    .map(|(friction_model, pyramid_faces)| Settings {
        friction_model,
        pyramid_faces,
        ..Settings::default()
    })
    .collect()
}

#[test]
fn analyses_allocate_only_their_workspace_on_the_first_call() {
    let mut rng = SplitMix::new(0x616c_6c6f);
    let object = Object::random(&mut rng);
    let twenty = random_contacts(&mut rng, &object, 20, (0.2, 1.0));
    // All hard, and mixed: soft fingers, frictionless and hard contacts in turn.
    let mixed = |n: usize| -> Vec<graspforce::ContactModel> {
        (0..n)
            .map(|i| match i % 3 {
                0 => graspforce::ContactModel::Soft { torsion: 0.05 },
                1 => graspforce::ContactModel::Frictionless,
                _ => graspforce::ContactModel::Hard,
            })
            .collect()
    };
    let grasps = [report_contacts().to_vec(), twenty.clone()];
    for settings in analysis_models() {
        for (contacts, models) in grasps
            .iter()
            .flat_map(|c| [(c, vec![graspforce::ContactModel::Hard; c.len()]), (c, mixed(c.len()))])
        {
            let mut s = Solver::with_models(contacts, &models, &settings).unwrap();
            let n = contacts.len();
            let (first, _) = heap_operations(|| s.force_closure());
            assert!(first >= 1, "the first call allocates the workspace");
            let (first, _) = heap_operations(|| s.epsilon_quality(graspforce::QualityNorm::LInfinity, 0.5));
            assert!(first >= 1, "the first epsilon call allocates the polytope");
            let (later, done) = heap_operations(|| analyse(&mut s, n));
            assert_eq!(
                later, 0,
                "{:?} {n} contacts {models:?}: {later} heap operations",
                settings.friction_model
            );
            assert_eq!(done, 12, "{:?} {models:?}", settings.friction_model);
            // Through the C ABI, on a handle of its own.
            let c: Vec<graspforce::ffi::GfContact> = contacts
                .iter()
                .map(|c| graspforce::ffi::GfContact {
                    position: c.position,
                    normal: c.normal,
                    tangent: c.tangent,
                    friction: c.friction,
                })
                .collect();
            let options = graspforce::ffi::GfOptions {
                friction_model: settings.friction_model as u32,
                pyramid_faces: settings.pyramid_faces,
                ..graspforce::ffi::gf_options_default()
            };
            // SAFETY: live handle, buffers of the lengths passed.
            unsafe {
                let mut h = std::ptr::null_mut();
                let kinds: Vec<graspforce::ffi::GfContactModel> = models
                    .iter()
                    .map(|m| match *m {
                        graspforce::ContactModel::Soft { torsion } => {
                            graspforce::ffi::GfContactModel { kind: 1, torsion }
                        }
                        graspforce::ContactModel::Frictionless => {
                            graspforce::ffi::GfContactModel { kind: 2, torsion: 0.0 }
                        }
                        _ => graspforce::ffi::GfContactModel { kind: 0, torsion: 0.0 },
                    })
                    .collect();
                assert_eq!(
                    graspforce::ffi::gf_solver_create_with_models(c.as_ptr(), kinds.as_ptr(), n, &options, &mut h),
                    graspforce::ffi::GfStatus::GfOk
                );
                let (mut closed, mut w, mut k) = (0u32, [0.0; 6], 0.0);
                graspforce::ffi::gf_solver_force_closure(h, &mut closed, w.as_mut_ptr(), 6);
                let (mut lo, mut hi) = (0.0, 0.0);
                graspforce::ffi::gf_solver_epsilon_quality(h, 0, 0.5, &mut lo, &mut hi);
                let (ops, _) = heap_operations(|| {
                    graspforce::ffi::gf_solver_force_closure(h, &mut closed, w.as_mut_ptr(), 6);
                    graspforce::ffi::gf_solver_min_friction(h, &mut k);
                    let (mut lo, mut hi) = (0.0, 0.0);
                    graspforce::ffi::gf_solver_epsilon_quality(h, 0, 0.5, &mut lo, &mut hi);
                    graspforce::ffi::gf_solver_max_wrench(h, EX2.as_ptr(), &mut k)
                });
                assert_eq!(ops, 0, "C ABI: {ops} heap operations");
                graspforce::ffi::gf_solver_destroy(h);
            }
        }
    }
}
