//! The pyramids' dispatcher rule through the public API: with every contact hard and at least 8
//! of them, `Method::Exact` runs the dual Newton method in the equilibrium multipliers first (a
//! handful of steps), with fewer it is the active set alone; either way its optima are
//! `Method::ActiveSet`'s.

mod common;
use common::*;
use graspforce::{FrictionModel, Method, Settings, Solver, Status};

/// A seeded random feasible grasp of `n` contacts (a wrench made by forces strictly inside the
/// pyramids), solved cold by the default and by the active set alone: both counts, the forces'
/// relative difference.
fn both(n: usize, faces: u32, model: FrictionModel, seed: u64) -> (u32, u32, f64) {
    let mut rng = SplitMix::new(seed);
    let object = Object::random(&mut rng);
    let contacts = random_contacts(&mut rng, &object, n, (0.3, 1.0));
    let exact = Settings {
        friction_model: model,
        pyramid_faces: faces,
        ..Settings::default()
    };
    let alone = Settings {
        method: Method::ActiveSet,
        ..exact
    };
    let mut solvers = [exact, alone].map(|s| Solver::new(&contacts, &s).unwrap());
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
fn the_dual_method_runs_from_eight_hard_contacts_and_finds_the_active_sets_optima() {
    for model in [FrictionModel::OuterPyramid, FrictionModel::InnerPyramid] {
        for (n, faces) in [(7, 12), (8, 12), (12, 64), (20, 64), (20, 8), (40, 32)] {
            for seed in 0..5 {
                let (steps, changes, gap) = both(n, faces, model, 1000 * n as u64 + seed);
                println!("{model:?} n = {n}, m = {faces}: {steps} vs {changes} changes, {gap:.1e}");
                assert!(gap <= 1e-9, "{model:?} n = {n}, m = {faces}, seed {seed}: {gap:e}");
                if n < 8 {
                    assert_eq!(steps, changes, "the active set alone");
                } else {
                    // Newton steps, far fewer than the active set's changes at this size.
                    assert!(steps <= 15 && steps < changes, "{steps} steps, {changes} changes");
                }
            }
        }
    }
}
