//! The exact Coulomb cone against an independent conic solver: clarabel's SOCP in force space
//! (`min ||f||^2`, `G f = -w`, `(mu fn, ft1, ft2)` in the second-order cone, normal-force limits)
//! on seeded random grasps, both through the cutting planes alone (large grasps) and with the
//! Newton polish (small ones).

mod common;
use common::clarabel::{Friction, Reference, clarabel, tolerances};
use common::*;
use graspforce::{FrictionModel, Settings, Solver, Status};

const CASES: usize = 300;

/// Every contact's own `mu` with uniform limits.
fn cone_models(mu: &[f64], fmin: f64, fmax: f64) -> Vec<ContactModel> {
    mu.iter().map(|&mu_face| ContactModel { mu_face, fmin, fmax }).collect()
}

/// Clarabel's SOCP at tolerance `tol`.
fn clarabel_socp(g: &[f64], w: &[f64; 6], mu: &[f64], fmin: f64, fmax: f64, tol: f64) -> Reference {
    clarabel(
        g,
        w,
        &cone_models(mu, fmin, fmax),
        Friction::Cone,
        1.0,
        tolerances(tol, 100.0 * tol, None),
    )
}

#[test]
fn exact_cone_agrees_with_clarabel_socp_on_random_grasps() {
    let mut rng = SplitMix::new(0x636f6e65);
    let (mut feasible, mut infeasible, mut unclear, mut loose, mut worst_gap) = (0, 0, 0, 0, 0.0f64);
    for case in 0..CASES {
        let n = rng.int(2, 16);
        let object = Object::random(&mut rng);
        let contacts = random_contacts(&mut rng, &object, n, (0.1, 1.2));
        let (fmin, fmax) = match rng.int(0, 3) {
            0 => (rng.range(0.0, 0.5), f64::INFINITY),
            1 => (0.0, rng.range(0.05, 3.0)),
            _ => (0.0, f64::INFINITY),
        };
        let settings = Settings {
            friction_model: FrictionModel::ExactCone,
            min_normal_force: fmin,
            max_normal_force: fmax,
            ..Settings::default()
        };
        let mut s = Solver::new(&contacts, &settings).unwrap();
        // A wrench balanced by forces strictly inside the cones, scaled at random.
        let f0: Vec<f64> = contacts
            .iter()
            .flat_map(|c| {
                let fnormal = rng.range(0.2, 1.0);
                let t = rng.range(0.0, 0.8) * c.friction * fnormal;
                let a = rng.range(0.0, 6.3);
                [fnormal, t * a.cos(), t * a.sin()]
            })
            .collect();
        let magnitude = rng.log_range(-1.0, 1.0);
        let w = wrench_balanced_by(s.grasp_matrix(), &f0).map(|x| x * magnitude);
        s.set_wrench(&w).unwrap();
        let r = s.solve();
        let mu: Vec<f64> = contacts.iter().map(|c| c.friction).collect();
        // Clarabel now and then stalls at 1e-11; it is then asked again at 1e-8, with a gap
        // allowance to match.
        let (mut reference, mut allowed) = (clarabel_socp(s.grasp_matrix(), &w, &mu, fmin, fmax, 1e-11), 1e-7);
        if matches!(reference, Reference::Unclear(_)) {
            (reference, allowed) = (clarabel_socp(s.grasp_matrix(), &w, &mu, fmin, fmax, 1e-8), 1e-5);
            loose += 1;
        }
        match (reference, r.status) {
            (Reference::Feasible(obj, _), Status::Optimal) => {
                let ours = r.force_norm * r.force_norm;
                let gap = (ours - obj) / obj.max(1e-300);
                assert!(
                    gap.abs() < allowed,
                    "case {case} (n {n}): ours {ours} clarabel {obj} {r:?}"
                );
                assert!(r.cone_violation <= 1e-11 * r.force_norm, "case {case}: {r:?}");
                if allowed < 1e-6 {
                    worst_gap = worst_gap.max(gap.abs());
                }
                feasible += 1;
            }
            (Reference::Infeasible, Status::Infeasible(_)) => infeasible += 1,
            // Without clarabel's verdict the wrench still gets one, and an optimum is proven by
            // the test's own KKT certificate.
            (Reference::Unclear(_), status) => {
                assert!(
                    matches!(status, Status::Optimal | Status::Infeasible(_)),
                    "case {case}: {r:?}"
                );
                if status == Status::Optimal {
                    let models = cone_models(&mu, fmin, fmax);
                    let kkt = kkt::stationarity(s.grasp_matrix(), s.forces().unwrap(), &models, kkt::Model::Cone);
                    assert!(kkt <= 1e-8, "case {case}: KKT residual {kkt:e}");
                }
                unclear += 1;
            }
            (reference, _) => panic!("case {case} (n {n}): clarabel {reference:?}, graspforce {r:?}"),
        }
    }
    println!(
        "{CASES} cone cases ({feasible} feasible, {infeasible} infeasible; {loose} checked at clarabel's 1e-8, {unclear} without its verdict), worst relative objective gap {worst_gap:.3e}"
    );
    assert!(feasible > CASES / 2 && infeasible > 0 && unclear <= CASES / 50);
}
