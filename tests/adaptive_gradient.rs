//! The adaptive gradient (`Method::AdaptiveGradient`): the paper's dual iteration with the
//! variable step its future work asks for. On the paper's Examples 1 and 2 it takes at least ten
//! times fewer iterations than the paper's constant step and ends at the same forces to the
//! method's tolerance; it stops on the violation itself, so no success leaves the model by more
//! than `eps`, and every success is the exact optimum to the tolerance. The active-set method on
//! its own (`Method::ActiveSet`) gives the default's optima.

mod common;
use common::*;
use graspforce::{FrictionModel, Method, Settings, SolveReport, Solver, Status};

/// Exact optima of the paper's pyramid problem (docs/design.md §2).
const EX1_OPTIMUM: f64 = 2.4872326232;
const EX2_OPTIMUM: f64 = 12.5732000947;

fn adaptive() -> Settings {
    Settings {
        method: Method::AdaptiveGradient,
        ..Settings::default()
    }
}

fn solve(settings: &Settings, w: &[f64; 6]) -> (Vec<f64>, SolveReport) {
    let mut s = report_solver(settings);
    s.set_wrench(w).unwrap();
    let r = s.solve();
    assert_eq!(r.status, Status::Optimal, "{settings:?}: {r:?}");
    (s.forces().unwrap().to_vec(), r)
}

/// Examples 1 and 2: ten times fewer iterations than the constant step, the same forces to the
/// tolerance, the exact optimum's norm to the tolerance, and the model violation within `eps`.
#[test]
fn examples_1_and_2_in_a_tenth_of_the_constant_steps_iterations() {
    for (w, optimum) in [(EX1, EX1_OPTIMUM), (EX2, EX2_OPTIMUM)] {
        let (constant, rc) = solve(&Settings::paper(), &w);
        let (fast, ra) = solve(&adaptive(), &w);
        println!(
            "{w:?}: constant step {} iterations, adaptive {} (norm {:.10} vs optimum {optimum})",
            rc.iterations, ra.iterations, ra.force_norm
        );
        assert!(
            10 * ra.iterations <= rc.iterations,
            "{} vs {}",
            ra.iterations,
            rc.iterations
        );
        assert!(ra.model_violation <= 1e-4, "{ra:?}");
        assert!((ra.force_norm - optimum).abs() <= 1e-3, "{ra:?}");
        assert!(max_abs_diff(&fast, &constant) <= 2e-3, "{fast:?} vs {constant:?}");
    }
}

/// Example 3's turn, warm started: fewer iterations per step than the constant step on average
/// and at worst, every step's forces those of the constant step to the tolerance, every
/// violation within it.
#[test]
fn example_3_turn_in_fewer_iterations_than_the_constant_step() {
    let (fc, rc) = example3_rotation(&Settings::paper());
    let (fa, ra) = example3_rotation(&adaptive());
    let mean = |r: &[SolveReport]| r.iter().map(|x| x.iterations as f64).sum::<f64>() / r.len() as f64;
    let worst = |r: &[SolveReport]| r.iter().map(|x| x.iterations).max().unwrap();
    println!(
        "Example 3: constant step mean {:.1} worst {}, adaptive mean {:.1} worst {}",
        mean(&rc),
        worst(&rc),
        mean(&ra),
        worst(&ra)
    );
    assert!(mean(&ra) < mean(&rc));
    assert!(worst(&ra) < worst(&rc));
    for (k, (a, c)) in fa.iter().zip(&fc).enumerate() {
        assert!(max_abs_diff(a, c) <= 2e-3, "step {k}: {a:?} vs {c:?}");
    }
    assert!(ra.iter().all(|r| r.model_violation <= 1e-4));
}

/// Seeded random grasps of 3 to 20 contacts, automatic step, `tolerance = 1e-6`: every success
/// is the exact method's optimum within the model's tolerance, no wrench the exact method proves
/// infeasible is reported optimal, and most feasible ones converge (the others stop at the
/// iteration limit and say so).
#[test]
fn random_grasps_succeed_only_at_the_optimum() {
    let mut rng = SplitMix::new(0x5eed_ada9);
    let (mut feasible, mut converged, mut worst) = (0, 0, 0);
    for case in 0..120 {
        let object = Object::random(&mut rng);
        let n = rng.int(3, 20);
        let contacts = random_contacts(&mut rng, &object, n, (0.2, 1.0));
        let faces = rng.int(4, 16) as u32;
        let w: [f64; 6] = std::array::from_fn(|_| rng.range(-1.0, 1.0));
        let settings = Settings {
            method: Method::AdaptiveGradient,
            tolerance: 1e-6,
            pyramid_faces: faces,
            ..Settings::default()
        };
        let exact = Settings {
            pyramid_faces: faces,
            ..Settings::default()
        };
        let mut s = Solver::new(&contacts, &settings).unwrap();
        let mut e = Solver::new(&contacts, &exact).unwrap();
        s.set_wrench(&w).unwrap();
        e.set_wrench(&w).unwrap();
        let (r, re) = (s.solve(), e.solve());
        match re.status {
            Status::Optimal => {
                feasible += 1;
                if r.status == Status::MaxIterations {
                    continue;
                }
                assert_eq!(r.status, Status::Optimal, "case {case}: {r:?}");
                assert!(r.model_violation <= 1e-6, "case {case}: {r:?}");
                let gap = (r.force_norm - re.force_norm).abs();
                assert!(gap <= 1e-4 * re.force_norm.max(1.0), "case {case}: {r:?} vs {re:?}");
                converged += 1;
                worst = worst.max(r.iterations);
            }
            Status::Infeasible(_) => assert_ne!(r.status, Status::Optimal, "case {case}: {r:?}"),
            other => panic!("case {case}: exact method {other:?}"),
        }
    }
    println!("{feasible} feasible grasps, {converged} converged, worst {worst} iterations");
    assert!(feasible >= 60, "{feasible}");
    assert!(2 * converged > feasible, "{converged} of {feasible}");
}

/// `Method::ActiveSet` alone reaches the default's optima: for the pyramids it is the default's
/// method, for the exact cone the cutting planes with their polish, without the dual Newton.
#[test]
fn the_active_set_alone_finds_the_defaults_optima() {
    for model in [
        FrictionModel::OuterPyramid,
        FrictionModel::InnerPyramid,
        FrictionModel::ExactCone,
    ] {
        for w in [EX1, EX2] {
            let default = Settings {
                friction_model: model,
                ..Settings::default()
            };
            let alone = Settings {
                method: Method::ActiveSet,
                ..default
            };
            let (fd, rd) = solve(&default, &w);
            let (fa, ra) = solve(&alone, &w);
            assert!(
                max_abs_diff(&fd, &fa) <= 1e-9 * rd.force_norm,
                "{model:?} {w:?}: {fd:?} vs {fa:?}"
            );
            if model == FrictionModel::ExactCone {
                assert_ne!(
                    ra.iterations, rd.iterations,
                    "{model:?} {w:?}: the planes ran, not the dual method"
                );
            } else {
                assert_eq!(ra.iterations, rd.iterations, "{model:?} {w:?}");
            }
        }
    }
    let gradient_on_the_cone = Settings {
        friction_model: FrictionModel::ExactCone,
        method: Method::AdaptiveGradient,
        ..Settings::default()
    };
    assert!(Solver::new(&report_contacts(), &gradient_on_the_cone).is_err());
}
