//! Every outcome of a solve, and the grasps that stress the method: rank-deficient, redundant,
//! limited, infeasible, divergent.

mod common;
use common::*;
use graspforce::{Contact, Error, FrictionModel, Method, Settings, Solver, Status};

fn antipodal(mu: f64) -> [Contact; 2] {
    [
        Contact {
            position: [-1.0, 0.0, 0.0],
            normal: [1.0, 0.0, 0.0],
            tangent: [0.0; 3],
            friction: mu,
        },
        Contact {
            position: [1.0, 0.0, 0.0],
            normal: [-1.0, 0.0, 0.0],
            tangent: [0.0; 3],
            friction: mu,
        },
    ]
}

fn exact_and_gradient() -> [Settings; 2] {
    [
        Settings::default(),
        Settings {
            method: Method::DualGradient,
            tolerance: 1e-10,
            ..Settings::default()
        },
    ]
}

#[test]
fn two_contact_grasp_is_rank_deficient_but_holds_weight() {
    for settings in exact_and_gradient() {
        let mut s = Solver::new(&antipodal(0.5), &settings).unwrap();
        assert_eq!(s.rank(), 5);
        assert_eq!(s.null_space_transpose().1, 1);
        s.set_wrench(&[0.0, 0.0, -1.0, 0.0, 0.0, 0.0]).unwrap();
        let r = s.solve();
        assert_eq!(r.status, Status::Optimal, "{r:?}");
        // Each finger carries half the weight in friction: ft = 0.5, so fn = ft / mu = 1.
        let f = s.forces().unwrap();
        assert!((f[0] - 1.0).abs() < 1e-6 && (f[3] - 1.0).abs() < 1e-6, "{f:?}");
        assert!(r.model_violation <= 1e-6);
    }
}

#[test]
fn wrench_outside_range_of_grasp_matrix_is_infeasible() {
    for settings in exact_and_gradient() {
        let mut s = Solver::new(&antipodal(0.5), &settings).unwrap();
        // A torque about the axis through both contacts: no point contact resists it.
        s.set_wrench(&[0.0, 0.0, -1.0, 0.3, 0.0, 0.0]).unwrap();
        let r = s.solve();
        assert!(
            matches!(r.status, Status::Infeasible(why) if why.contains("range")),
            "{r:?}"
        );
        // Nothing is held after an infeasible solve (docs/design.md §4).
        assert_eq!(s.forces(), Err(Error::NotSolved));
        assert_eq!(s.last_iterate(), Err(Error::NotSolved));
    }
}

#[test]
fn normal_force_limit_too_low_is_infeasible_with_certificate() {
    for settings in exact_and_gradient() {
        let settings = Settings {
            max_normal_force: 0.1,
            ..settings
        };
        let mut s = report_solver(&settings);
        s.set_wrench(&EX1).unwrap();
        let r = s.solve();
        assert!(
            matches!(r.status, Status::Infeasible(why) if why.contains("Farkas")),
            "{r:?}"
        );
        // The dual gradient recognises the unbounded dual long before its iteration limit.
        assert!(r.iterations < 10_000, "{r:?}");
        assert_eq!(s.forces(), Err(Error::NotSolved));
    }
}

#[test]
fn friction_too_low_for_a_planar_grasp_is_infeasible() {
    // All normals in the plane z = 0: weight along z is held by friction alone, fn <= fmax.
    let settings = Settings {
        max_normal_force: 1.0,
        ..Settings::default()
    };
    let mut s = report_solver(&settings);
    s.set_wrench(&EX1).unwrap();
    assert!(matches!(s.solve().status, Status::Infeasible(_)));
    // The same solver recovers when the limit allows it.
    s.set_normal_force_limits(&[10.0; 3].map(|_| 0.0), &[10.0; 3]).unwrap();
    assert_eq!(s.solve().status, Status::Optimal);
}

#[test]
fn far_oversized_step_that_only_oscillates_is_also_diverged() {
    // 25 times the stability limit: the projection keeps the iterates bounded, they never settle.
    let mut s = report_solver(&Settings {
        step_size: 100.0,
        ..Settings::paper()
    });
    s.set_wrench(&EX1).unwrap();
    let r = s.solve();
    assert_eq!(r.status, Status::Diverged, "{r:?}");
    assert!(r.iterations < 1000, "{r:?}");
}

#[test]
fn oversized_step_diverges_with_a_clear_status() {
    let mut s = report_solver(&Settings {
        step_size: 5.0,
        ..Settings::paper()
    });
    s.set_wrench(&EX2).unwrap();
    let r = s.solve();
    assert_eq!(r.status, Status::Diverged, "{r:?}");
    assert!(r.iterations < 2000, "{r:?}");
    assert_eq!(s.forces(), Err(Error::Diverged));
    let (f, status) = s.last_iterate().unwrap();
    assert_eq!(status, Status::Diverged);
    assert!(f.iter().all(|x| x.is_finite()));
}

#[test]
fn iteration_limits_stop_both_methods_and_keep_the_last_iterate() {
    let mut g = report_solver(&Settings {
        max_iterations: 10,
        ..Settings::paper()
    });
    g.set_wrench(&EX1).unwrap();
    let r = g.solve();
    assert_eq!((r.status, r.iterations), (Status::MaxIterations, 10));
    assert_eq!(g.forces(), Err(Error::MaxIterations));
    assert_eq!(g.last_iterate().unwrap().1, Status::MaxIterations);

    let mut e = report_solver(&Settings {
        max_iterations: 1,
        ..Settings::default()
    });
    e.set_wrench(&EX2).unwrap();
    let r = e.solve();
    assert_eq!((r.status, r.iterations), (Status::MaxIterations, 1));
    assert_eq!(e.forces(), Err(Error::MaxIterations));
    let (f, status) = e.last_iterate().unwrap();
    assert_eq!(status, Status::MaxIterations);
    // The last iterate balances the wrench (the method moves in the null space only).
    assert!(e.evaluate(f).unwrap().equilibrium_residual < 1e-12);
}

#[test]
fn new_inputs_drop_the_held_solution() {
    let mut s = report_solver(&Settings::default());
    assert_eq!(s.forces(), Err(Error::NotSolved));
    s.set_wrench(&EX1).unwrap();
    assert_eq!(s.forces(), Err(Error::NotSolved));
    s.solve();
    assert!(s.forces().is_ok());
    s.set_wrench(&EX2).unwrap();
    assert_eq!(s.forces(), Err(Error::NotSolved));
    s.solve();
    s.set_grasp_matrix(&report_grasp_matrix(), &[0.3; 3]).unwrap();
    assert_eq!(s.last_iterate(), Err(Error::NotSolved));
    // A refused update changes nothing.
    s.solve();
    assert!(s.set_wrench(&[f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]).is_err());
    assert!(s.forces().is_ok());
}

#[test]
fn zero_wrench_needs_no_force_unless_a_minimum_is_set() {
    let mut s = report_solver(&Settings::default());
    s.set_wrench(&[0.0; 6]).unwrap();
    let r = s.solve();
    assert_eq!((r.status, r.iterations, r.force_norm), (Status::Optimal, 0, 0.0));
    let mut m = report_solver(&Settings {
        min_normal_force: 1.0,
        ..Settings::default()
    });
    m.set_wrench(&[0.0; 6]).unwrap();
    let r = m.solve();
    assert_eq!(r.status, Status::Optimal);
    let f = m.forces().unwrap();
    for i in 0..3 {
        assert!(f[3 * i] >= 1.0 - 1e-12, "{f:?}");
    }
    assert!(r.equilibrium_residual < 1e-12);
}

#[test]
fn per_contact_limits_hold_at_the_optimum() {
    let mut s = report_solver(&Settings::default());
    s.set_wrench(&EX1).unwrap();
    let free = s.solve().force_norm;
    s.set_normal_force_limits(&[0.0, 2.5, 0.0], &[f64::INFINITY, f64::INFINITY, 1.2])
        .unwrap();
    let r = s.solve();
    assert_eq!(r.status, Status::Optimal, "{r:?}");
    let f = s.forces().unwrap();
    assert!(f[3] >= 2.5 - 1e-12 && f[6] <= 1.2 + 1e-12, "{f:?}");
    assert!(r.force_norm > free);
    assert!(r.kkt_residual < 1e-10, "{r:?}");
    // Bad limits are refused and leave the solver as it was.
    assert!(s.set_normal_force_limits(&[1.0, 0.0, 0.0], &[0.5, 1.0, 1.0]).is_err());
    assert!(s.set_normal_force_limits(&[0.0; 2], &[1.0; 2]).is_err());
    assert!(s.forces().is_ok());
}

#[test]
fn duplicated_contacts_give_redundant_constraints_and_share_the_load() {
    let c = report_contacts();
    let doubled = [c[0], c[1], c[2], c[0], c[1], c[2]];
    for model in [FrictionModel::OuterPyramid, FrictionModel::ExactCone] {
        let settings = Settings {
            friction_model: model,
            ..Settings::default()
        };
        let mut single = Solver::new(&c, &settings).unwrap();
        let mut twice = Solver::new(&doubled, &settings).unwrap();
        for w in [EX1, EX2] {
            single.set_wrench(&w).unwrap();
            twice.set_wrench(&w).unwrap();
            let (a, b) = (single.solve(), twice.solve());
            assert_eq!(b.status, Status::Optimal, "{b:?}");
            // Halving every force keeps equilibrium and friction: the norm drops by sqrt 2.
            assert!(
                (b.force_norm - a.force_norm / 2f64.sqrt()).abs() < 1e-9 * a.force_norm,
                "{a:?} {b:?}"
            );
        }
    }
}

#[test]
fn single_contact_can_hold_a_push_along_its_normal_only() {
    let c = [Contact {
        position: [0.0; 3],
        normal: [0.0, 0.0, 1.0],
        tangent: [0.0; 3],
        friction: 0.5,
    }];
    let mut s = Solver::new(&c, &Settings::default()).unwrap();
    assert_eq!(s.rank(), 3);
    s.set_wrench(&[0.0, 0.0, -2.0, 0.0, 0.0, 0.0]).unwrap();
    assert_eq!(s.solve().status, Status::Optimal);
    assert!((s.forces().unwrap()[0] - 2.0).abs() < 1e-12);
    // Pulling needs a negative normal force: infeasible, with d = 0 (nothing to adjust).
    s.set_wrench(&[0.0, 0.0, 2.0, 0.0, 0.0, 0.0]).unwrap();
    assert!(matches!(s.solve().status, Status::Infeasible(_)));
}

/// Regression (found by the fuzzer): the cone's Newton steps count as iterations and must stay
/// within the limit. A solve stopped by the limit used all of it; one that finished has the
/// unlimited optimum; and every method finishes both examples within the largest limit.
#[test]
fn every_method_stays_within_its_iteration_limit() {
    for model in [
        FrictionModel::OuterPyramid,
        FrictionModel::InnerPyramid,
        FrictionModel::ExactCone,
    ] {
        let settings = Settings {
            friction_model: model,
            ..Settings::default()
        };
        let mut unlimited = report_solver(&settings);
        let optima = [EX1, EX2].map(|w| {
            unlimited.set_wrench(&w).unwrap();
            let r = unlimited.solve();
            assert_eq!(r.status, Status::Optimal, "{model:?}: {r:?}");
            r.force_norm
        });
        for limit in 1..40 {
            let mut s = report_solver(&Settings {
                max_iterations: limit,
                ..settings
            });
            for (w, optimum) in [EX1, EX2].into_iter().zip(optima) {
                s.set_wrench(&w).unwrap();
                let r = s.solve();
                assert!(r.iterations <= limit, "{model:?} limit {limit}: {r:?}");
                match r.status {
                    Status::MaxIterations => {
                        assert_eq!(r.iterations, limit, "{model:?}: {r:?}");
                        assert!(limit < 39, "{model:?}: not solved within {limit}: {r:?}");
                    }
                    Status::Optimal => assert!(
                        (r.force_norm - optimum).abs() <= 1e-12 * optimum,
                        "{model:?} limit {limit}: {r:?} vs {optimum}"
                    ),
                    other => panic!("{model:?} limit {limit}: {other:?}"),
                }
            }
        }
    }
}
