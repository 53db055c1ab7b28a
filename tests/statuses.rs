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
        ..Settings::report()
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
        ..Settings::report()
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
        ..Settings::report()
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
fn reset_warm_start_gives_the_cold_answer() {
    let mut s = report_solver(&Settings::default());
    s.set_wrench(&EX2).unwrap();
    let cold = s.solve();
    s.set_wrench(&EX1).unwrap();
    s.solve();
    s.set_wrench(&EX2).unwrap();
    s.reset_warm_start();
    let again = s.solve();
    assert_eq!(again.iterations, cold.iterations);
    assert_eq!(again.force_norm.to_bits(), cold.force_norm.to_bits());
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

/// Regression: on the report's planar grasp the out-of-plane null-space rows are exactly zero,
/// which once made a Givens update keep `|a|` instead of `a` and turned a warm start into a false
/// infeasibility certificate (found by the threads test). Every warm step must equal the cold one.
#[test]
fn warm_started_sequence_with_exact_zeros_matches_cold_solves() {
    let mut warm = report_solver(&Settings::default());
    for k in 0..700 {
        let a = 2.0 * std::f64::consts::PI * (k % 100) as f64 / 100.0;
        let w = [a.cos(), a.sin(), 0.3 * (k % 7) as f64 - 0.9, 0.0, 0.0, 0.0];
        warm.set_wrench(&w).unwrap();
        let r = warm.solve();
        assert_eq!(r.status, Status::Optimal, "step {k}: {r:?}");
        let mut cold = report_solver(&Settings::default());
        cold.set_wrench(&w).unwrap();
        let c = cold.solve();
        assert!((r.force_norm - c.force_norm).abs() <= 1e-12 * c.force_norm, "step {k}");
        assert!(max_abs_diff(warm.forces().unwrap(), cold.forces().unwrap()) < 1e-10);
    }
}

/// Regression (found by the fuzzer): the cone's Newton steps count as iterations and must stay
/// within the limit.
#[test]
fn every_method_stays_within_its_iteration_limit() {
    for model in [
        FrictionModel::OuterPyramid,
        FrictionModel::InnerPyramid,
        FrictionModel::ExactCone,
    ] {
        for limit in 1..40 {
            let mut s = report_solver(&Settings {
                friction_model: model,
                max_iterations: limit,
                ..Settings::default()
            });
            for w in [EX1, EX2] {
                s.set_wrench(&w).unwrap();
                let r = s.solve();
                assert!(r.iterations <= limit, "{model:?} limit {limit}: {r:?}");
                assert!(matches!(r.status, Status::Optimal | Status::MaxIterations), "{r:?}");
            }
        }
    }
}

/// Regression (found by the fuzzer): dropping warm-start constraints whose multipliers turned
/// negative counts as iterations, and must stay within the limit too. With one iteration per
/// solve the active set grows by one constraint per (unfinished) solve; the third wrench makes
/// both wrong, and dropping both would take two.
#[test]
fn warm_start_drops_stay_within_the_iteration_limit() {
    let big = 1560729980.46875;
    let c = |position, normal, tangent, friction| Contact {
        position,
        normal,
        tangent,
        friction,
    };
    let contacts = [
        c(
            [-0.32159423828125; 3],
            [-2.0, -1.99993896484375, big],
            [big; 3],
            1560729980.51875,
        ),
        c(
            [big, big, -1439270019.53125],
            [big; 3],
            [big, 1560974121.09375, big],
            1560729980.51875,
        ),
        c(
            [big, 1747192382.8125, -1.215087890625],
            [-1.9996337890625, 0.0777587890625, 0.070556640625],
            [0.070556640625, 0.072509765625, 0.070556640625],
            2.04993896484375,
        ),
        c(
            [-2.0, 1.90875244140625, 1.56072998046875],
            [big, 76354980.46875, 0.070556640625],
            [0.070556640625, 1.554931640625, -1970520019.53125],
            1.1125,
        ),
    ];
    let settings = Settings {
        friction_model: FrictionModel::ExactCone,
        max_iterations: 1,
        ..Settings::default()
    };
    let mut s = Solver::new(&contacts, &settings).unwrap();
    let wrenches = [
        [1.56072998046875, big, big, 1.56072998046875, big, big],
        [big, big, big, big, 70556640.625, big],
        [1.24993896484375, 0.064697265625, -1.976318359375, -2.0, -2.0, -2.0],
    ];
    for w in wrenches {
        s.set_wrench(&w).unwrap();
        let r = s.solve();
        assert!(r.iterations <= 1, "{r:?}");
        assert_eq!(r.status, Status::MaxIterations, "{r:?}");
    }
}

/// Regression (found by the fuzzer): after an infeasible solve whose active set held two nearly
/// parallel cone planes, the warm start's multipliers came out NaN and the next solve panicked.
/// A non-finite warm start now gives way to a cold one.
#[test]
fn a_singular_warm_start_falls_back_to_a_cold_start() {
    let c = |position, normal, tangent, friction| Contact {
        position,
        normal,
        tangent,
        friction,
    };
    let z = [0.0; 3];
    let contacts = [
        c(
            [0.697998046875, 0.6903076171875, 0.5504150390625],
            [1e-308, -2.0, 1.5450439453125],
            z,
            2.2650146484375e99,
        ),
        c(
            [1.5347900390625, 1e-308, 1.53125],
            [1.5450439453125, -0.5255126953125, -0.5255126953125],
            [-1.98602294921875, -2.0, -2.0],
            1.9998779296875,
        ),
        c(
            [1.99993896484375, -1.9915771484375, -1986145019.53125],
            [-2.0, -2.0, -1.078125],
            z,
            1.12452392578125,
        ),
        c(
            [-1.07452392578125, -1.07452392578125, 1.08172607421875],
            [1.230712890625, -2.0, -2.0],
            z,
            2.05,
        ),
        c(
            [-2.0; 3],
            [1.9998779296875, -2.057296525813545e304, -5.894157720920748e-260],
            z,
            1986145019.58125,
        ),
        c([-2.0; 3], [-1.99725341796875, -2.0, -2.0], z, 1.128125),
        c(
            [1.074462890625, -1.07452392578125, -1.07452392578125],
            [-1.07452392578125; 3],
            z,
            1.12452392578125,
        ),
        c(
            [-1.07452392578125, -2.0, 1.5450439453125],
            [0.02960205078125, -1.47064208984375, 1.5450439453125],
            [-2.0, 1e-308, 1e-308],
            0.5755126953125,
        ),
    ];
    let settings = Settings {
        friction_model: FrictionModel::ExactCone,
        max_iterations: 1377,
        ..Settings::default()
    };
    let mut s = Solver::new(&contacts, &settings).unwrap();
    let w = [
        1e-308,
        0.58502197265625,
        0.58819580078125,
        0.58819580078125,
        0.58819580078125,
        0.58819580078125,
    ];
    s.set_wrench(&w).unwrap();
    assert!(matches!(s.solve().status, Status::Infeasible(_)));
    s.set_wrench(&[-1.07452392578125, -2.0, -2.0, -2.0, -2.0, 1.9998779296875])
        .unwrap();
    let r = s.solve();
    assert!(r.iterations <= settings.max_iterations, "{r:?}");
    assert!(!matches!(r.status, Status::Optimal) || s.forces().is_ok(), "{r:?}");
}

/// Regression (found by the fuzzer): a warm start carried across a change of the problem's scale
/// (a 1e-308 wrench after one of size 1, solved at scale 2^1000) was multiplied by the scale
/// ratio, the exact cone's dual overflowed, and infinite forces passed the relative acceptance
/// test as `Optimal` (forces out of equilibrium after unscaling). Now the scale change starts
/// cold, an overflowing dual hands over to the cutting planes, and non-finite forces never pass.
#[test]
fn a_warm_start_across_a_change_of_scale_stays_in_equilibrium() {
    let c = |position, normal, friction| Contact {
        position,
        normal,
        tangent: [0.0; 3],
        friction,
    };
    let (a, b) = (-0.8392333984375, 0.8892333984375);
    let mut contacts = vec![
        c([-1.953125, -2.0, -2.0], [-2.0, a, a], b),
        c([a, 1.96966552734375, a], [a; 3], b),
        c([a; 3], [a; 3], b),
        c([a, a, -0.83892822265625], [a; 3], b),
        c([a; 3], [a, -0.1112060546875, 1e-308], 1.58125),
        c(
            [-0.3046875, -1.99951171875, 1.53125],
            [0.00567626953125, -2.0, 1.25201416015625],
            2.04993896484375,
        ),
        c(
            [0.96868896484375, -1.03472900390625, -2.0],
            [1.56072998046875, 1560729980.46875, 1560729980.46875],
            b,
        ),
    ];
    contacts[6].tangent = [1560729980.46875, 1560729980.46875, -839233398.4375];
    let settings = Settings {
        friction_model: FrictionModel::ExactCone,
        max_iterations: 1809,
        max_normal_force: 16.0809326171875,
        ..Settings::default()
    };
    let mut s = Solver::new(&contacts, &settings).unwrap();
    let tiny = 1e-308;
    for w in [[a; 6], [a, 1.5357666015625, tiny, tiny, tiny, tiny], [tiny; 6]] {
        s.set_wrench(&w).unwrap();
        let r = s.solve();
        assert_eq!(r.status, Status::Optimal, "{r:?}");
        assert!(r.force_norm.is_finite(), "{r:?}");
        // Equilibrium recomputed here from the returned forces.
        let (g, f) = (s.grasp_matrix(), s.forces().unwrap());
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let residual: Vec<f64> = (0..6)
            .map(|k| (0..f.len()).map(|j| g[k + 6 * j] * f[j]).sum::<f64>() + w[k])
            .collect();
        assert!(norm(&residual) <= 1e-9 * (norm(&w) + norm(g) * norm(f)), "{r:?}");
    }
}

/// The warm start's affine map (kept while the active set stays put) is rebuilt whenever
/// what it was built from changes: along Example 3's rotation, warm solves give the cold
/// solves' verdicts and forces before and after the normal-force limits change (a binding
/// minimum makes the limits' right-hand sides part of the map; a maximum below what the rotation
/// needs makes some steps infeasible), after the contacts move, and across a change of the
/// problem's scale (wrenches of 1e-200 and 3e-200, one after the other, with minima of 0.5e-200:
/// the scaled minima differ by a power of two between steps).
#[test]
fn warm_starts_follow_changes_of_limits_geometry_and_scale() {
    let settings = Settings::default();
    let mut warm = report_solver(&settings);
    let mut cold = report_solver(&settings);
    let moved: Vec<Contact> = report_contacts()
        .iter()
        .enumerate()
        .map(|(i, c)| Contact {
            position: [c.position[0], c.position[1], 0.2 * i as f64],
            ..*c
        })
        .collect();
    // The number of optimal steps, each checked against the cold solve.
    let compare = |warm: &mut Solver, cold: &mut Solver, size: f64, stage: &str| {
        let mut optimal = 0;
        for k in 0..100 {
            let a = 2.0 * std::f64::consts::PI * k as f64 / 100.0;
            // Alternating magnitudes: tiny wrenches change the problem's scale at every step.
            let size = if k % 2 == 0 { size } else { 3.0 * size };
            let w = [size * a.cos(), size * a.sin(), 0.0, 0.0, 0.0, 0.0];
            warm.set_wrench(&w).unwrap();
            cold.set_wrench(&w).unwrap();
            cold.reset_warm_start();
            let (rw, rc) = (warm.solve(), cold.solve());
            assert_eq!(
                std::mem::discriminant(&rw.status),
                std::mem::discriminant(&rc.status),
                "{stage} {k}: warm {rw:?} cold {rc:?}"
            );
            if rc.status == Status::Optimal {
                optimal += 1;
                let diff = max_abs_diff(warm.forces().unwrap(), cold.forces().unwrap());
                assert!(diff <= 1e-12 * rc.force_norm, "{stage} {k}: warm differs by {diff:e}");
            }
        }
        optimal
    };
    let unlimited = [f64::INFINITY; 3];
    // (stage, minima, maxima, new contacts, wrench size, least number of optimal steps)
    type Stage<'a> = (&'a str, [f64; 3], [f64; 3], Option<&'a [Contact]>, f64, u32);
    let stages: [Stage; 6] = [
        ("report grasp", [0.0; 3], unlimited, None, 1.0, 100),
        ("minimum normal forces", [0.5, 0.0, 0.5], unlimited, None, 1.0, 100),
        (
            "maximum normal force",
            [0.0; 3],
            [f64::INFINITY, 1.4, f64::INFINITY],
            None,
            1.0,
            40,
        ),
        ("moved contacts", [0.5, 0.0, 0.5], unlimited, Some(&moved), 1.0, 100),
        ("tiny wrenches", [0.5e-200, 0.0, 0.5e-200], unlimited, None, 1e-200, 100),
        ("back to unit wrenches", [0.0; 3], unlimited, None, 1.0, 100),
    ];
    for (stage, min, max, contacts, size, least) in stages {
        for s in [&mut warm, &mut cold] {
            s.set_normal_force_limits(&min, &max).unwrap();
            if let Some(c) = contacts {
                s.set_contacts(c).unwrap();
            }
        }
        let optimal = compare(&mut warm, &mut cold, size, stage);
        assert!(optimal >= least, "{stage}: {optimal} optimal steps");
    }
}
