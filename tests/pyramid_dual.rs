//! The pyramids' dispatcher rule through the public API: with at least 5 contacts (of any
//! models), `Method::Exact` runs the dual Newton method in the equilibrium multipliers first (a
//! handful of steps), with fewer it is the active set alone; either way its optima are
//! `Method::ActiveSet`'s.

mod common;
use common::*;
use graspforce::{FrictionModel, Method, Settings, Solver, Status};

/// The default and the active set alone (`Method::ActiveSet`) on the pyramid `model` of `faces`.
fn both_settings(model: FrictionModel, faces: u32) -> [Settings; 2] {
    let exact = Settings {
        friction_model: model,
        pyramid_faces: faces,
        ..Settings::default()
    };
    [
        exact,
        Settings {
            method: Method::ActiveSet,
            ..exact
        },
    ]
}

/// A seeded random feasible grasp of `n` contacts (a wrench made by forces strictly inside the
/// pyramids), solved cold by the default and by the active set alone: both counts, the forces'
/// relative difference.
fn both(n: usize, faces: u32, model: FrictionModel, seed: u64) -> (u32, u32, f64) {
    let mut rng = SplitMix::new(seed);
    let object = Object::random(&mut rng);
    let contacts = random_contacts(&mut rng, &object, n, (0.3, 1.0));
    let mut solvers = both_settings(model, faces).map(|s| Solver::new(&contacts, &s).unwrap());
    let models: Vec<ContactModel> = contacts
        .iter()
        .map(|c| ContactModel {
            mu_face: face_mu(model, c.friction, faces),
            fmin: 0.0,
            fmax: f64::INFINITY,
        })
        .collect();
    let f0 = interior_forces(&mut rng, &models, 1.0);
    let w = wrench_balanced_by(solvers[0].grasp_matrix(), &f0);
    let [rd, ra] = solvers.each_mut().map(|s| {
        s.set_wrench(&w).unwrap();
        s.solve()
    });
    assert_eq!(
        (rd.status, ra.status),
        (Status::Optimal, Status::Optimal),
        "n = {n}, m = {faces}"
    );
    let gap = rel_diff(solvers[0].forces().unwrap(), solvers[1].forces().unwrap());
    (rd.iterations, ra.iterations, gap)
}

#[test]
fn the_dual_method_runs_from_five_contacts_and_finds_the_active_sets_optima() {
    for model in [FrictionModel::OuterPyramid, FrictionModel::InnerPyramid] {
        for (n, faces) in [
            (4, 12),
            (5, 12),
            (7, 12),
            (8, 12),
            (12, 64),
            (20, 64),
            (20, 8),
            (40, 32),
        ] {
            for seed in 0..5 {
                let (steps, changes, gap) = both(n, faces, model, 1000 * n as u64 + seed);
                println!("{model:?} n = {n}, m = {faces}: {steps} vs {changes} changes, {gap:.1e}");
                assert!(gap <= 1e-9, "{model:?} n = {n}, m = {faces}, seed {seed}: {gap:e}");
                if n < 5 {
                    assert_eq!(steps, changes, "the active set alone");
                } else if n >= 8 {
                    // Newton steps (the round cones' and the pyramids'), far fewer than the
                    // active set's changes at this size.
                    assert!(steps <= 15 && steps < changes, "{steps} steps, {changes} changes");
                } else {
                    assert!(steps <= 15, "{steps} steps, {changes} changes");
                }
            }
        }
    }
}

/// A seeded random grasp of `n` contacts, each hard, soft (torsion 0.01-0.1) or frictionless
/// with probabilities 0.4 / 0.4 / 0.2 (at least one soft), positive minima on some contacts and
/// maxima on others when `limits`, a wrench of the unit weight plus small random forces and
/// torques; solved cold by the default and by the active set alone on the `faces`-faced model:
/// both statuses, both counts, the forces' relative difference.
fn mixed(n: usize, faces: u32, model: FrictionModel, limits: bool, seed: u64) -> ([Status; 2], [u32; 2], f64) {
    use graspforce::ContactModel as Model;
    let mut rng = SplitMix::new(seed);
    let object = Object::random(&mut rng);
    let contacts = random_contacts(&mut rng, &object, n, (0.3, 1.0));
    let mut models: Vec<Model> = (0..n)
        .map(|_| match rng.uniform() {
            x if x < 0.4 => Model::Hard,
            x if x < 0.8 => Model::Soft {
                torsion: rng.range(0.01, 0.1),
            },
            _ => Model::Frictionless,
        })
        .collect();
    models[0] = Model::Soft { torsion: 0.05 };
    let mut solvers = both_settings(model, faces).map(|s| Solver::with_models(&contacts, &models, &s).unwrap());
    let (mut min, mut max) = (vec![0.0; n], vec![f64::INFINITY; n]);
    if limits {
        for i in 0..n {
            min[i] = if rng.chance(0.3) { rng.range(0.01, 0.1) } else { 0.0 };
            max[i] = if rng.chance(0.3) {
                rng.range(0.5, 2.0)
            } else {
                f64::INFINITY
            };
        }
    }
    let mut w = [0.0; 6];
    w.iter_mut().for_each(|x| *x = rng.range(-0.1, 0.1));
    w[2] -= 1.0;
    let reports = solvers.each_mut().map(|s| {
        s.set_normal_force_limits(&min, &max).unwrap();
        s.set_wrench(&w).unwrap();
        s.solve()
    });
    let gap = match (solvers[0].forces(), solvers[1].forces()) {
        (Ok(a), Ok(b)) => rel_diff(a, b),
        _ => 0.0,
    };
    (reports.map(|r| r.status), reports.map(|r| r.iterations), gap)
}

/// From 5 contacts the default runs the dual method on grasps of soft fingers, hard and
/// frictionless contacts too (each soft finger's pyramid projected row by row), with and without
/// normal-force limits, on both pyramids: the same verdict as the active set alone everywhere and
/// its optima, and on most feasible grasps far fewer Newton steps than the active set's changes.
#[test]
fn the_dual_method_finds_the_active_sets_optima_on_soft_and_frictionless_contacts() {
    let (mut optimal, mut fewer) = (0, 0);
    for model in [FrictionModel::OuterPyramid, FrictionModel::InnerPyramid] {
        for (n, faces) in [(5, 12), (6, 64), (8, 8), (12, 16), (20, 8), (20, 64)] {
            for limits in [false, true] {
                for seed in 0..6 {
                    let seed = 7919 * n as u64 + 31 * faces as u64 + seed + if limits { 100_000 } else { 0 };
                    let ([default, alone], [steps, changes], gap) = mixed(n, faces, model, limits, seed);
                    let at = format!("{model:?} n = {n}, m = {faces}, limits {limits}, seed {seed}");
                    println!("{at}: {default:?} {steps} vs {alone:?} {changes} changes, {gap:.1e}");
                    assert_eq!(
                        std::mem::discriminant(&default),
                        std::mem::discriminant(&alone),
                        "{at}: {default:?} vs {alone:?}"
                    );
                    assert!(gap <= 1e-9, "{at}: {gap:e}");
                    if default == Status::Optimal {
                        optimal += 1;
                        fewer += usize::from(steps <= 10 && steps < changes);
                    }
                }
            }
        }
    }
    println!("{fewer} of {optimal} feasible grasps in at most 10 steps, fewer than the changes");
    assert!(optimal >= 40, "{optimal} feasible grasps");
    assert!(fewer * 10 >= optimal * 8, "{fewer} of {optimal}");
}

/// A solver that starts cold computes what a new one does, bit for bit (what batches rely on):
/// on mixed grasps of 6 and 12 contacts, both pyramids, a solver that solved other wrenches and
/// forgot its warm start, and one that the next cold solve finds with another grasp's pieces,
/// give a new solver's forces and iterations exactly.
#[test]
fn a_cold_solve_owes_nothing_to_earlier_solves() {
    use graspforce::ContactModel as Model;
    for model in [FrictionModel::OuterPyramid, FrictionModel::InnerPyramid] {
        for (n, faces) in [(6, 16), (12, 64)] {
            let mut rng = SplitMix::new(77 + n as u64);
            let object = Object::random(&mut rng);
            let contacts = random_contacts(&mut rng, &object, n, (0.4, 1.0));
            let models: Vec<Model> = (0..n)
                .map(|i| match i % 3 {
                    0 => Model::Soft { torsion: 0.05 },
                    1 => Model::Hard,
                    _ => Model::Frictionless,
                })
                .collect();
            let settings = Settings {
                friction_model: model,
                pyramid_faces: faces,
                ..Settings::default()
            };
            let wrench = |k: usize| {
                let t = k as f64;
                [0.1 * t.sin(), 0.1 * t.cos(), -1.0, 0.02 * t.cos(), 0.01 * t.sin(), 0.01]
            };
            let mut used = Solver::with_models(&contacts, &models, &settings).unwrap();
            for k in 0..6 {
                used.set_wrench(&wrench(k)).unwrap();
                used.solve();
            }
            for k in 6..10 {
                used.reset_warm_start();
                used.set_wrench(&wrench(k)).unwrap();
                let again = used.solve();
                let mut new = Solver::with_models(&contacts, &models, &settings).unwrap();
                new.set_wrench(&wrench(k)).unwrap();
                let fresh = new.solve();
                let at = format!("{model:?} n = {n}, m = {faces}, wrench {k}");
                assert_eq!(
                    (again.status, again.iterations),
                    (fresh.status, fresh.iterations),
                    "{at}"
                );
                if let (Ok(a), Ok(b)) = (used.forces(), new.forces()) {
                    let bits = |f: &[f64]| f.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(a), bits(b), "{at}");
                }
            }
        }
    }
}
