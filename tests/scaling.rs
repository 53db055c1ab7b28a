//! Scale: the answers scale with the wrench and with the object size, and extreme friction or
//! nearly collinear contacts are handled or refused clearly — never a wrong success.

mod common;
use common::*;
use graspforce::{Contact, FrictionModel, Settings, Solver, Status};

fn models() -> [Settings; 3] {
    [
        Settings::default(),
        Settings {
            friction_model: FrictionModel::InnerPyramid,
            pyramid_faces: 7,
            ..Settings::default()
        },
        Settings {
            friction_model: FrictionModel::ExactCone,
            ..Settings::default()
        },
    ]
}

fn solve(contacts: &[Contact], settings: &Settings, w: &[f64; 6]) -> (Status, Vec<f64>) {
    let mut s = Solver::new(contacts, settings).unwrap();
    s.set_wrench(w).unwrap();
    let r = s.solve();
    if r.status == Status::Optimal {
        assert_success_invariants(&s, w, &r);
    }
    (r.status, s.last_iterate().map(|(f, _)| f.to_vec()).unwrap_or_default())
}

/// The acceptance test, recomputed from the forces (not read from the report).
fn assert_success_invariants(s: &Solver, w: &[f64; 6], r: &graspforce::SolveReport) {
    let f = s.forces().unwrap();
    let e = s.evaluate(f).unwrap();
    let g_norm = s.grasp_matrix().iter().map(|x| x * x).sum::<f64>().sqrt();
    let w_norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
    let recomputed = equilibrium_residual(s.grasp_matrix(), f, w);
    assert!((recomputed - e.equilibrium_residual).abs() <= 1e-12 * (w_norm + g_norm * e.force_norm));
    assert!(recomputed <= 1e-9 * (w_norm + g_norm * e.force_norm), "{r:?}");
    assert!(e.model_violation <= 1e-9 * e.force_norm, "{r:?}");
}

#[test]
fn forces_scale_linearly_with_the_wrench_from_1e_minus_9_to_1e9() {
    for settings in models() {
        let (_, base) = solve(&report_contacts(), &settings, &EX2);
        for exp in -9..=9 {
            let s = 10f64.powi(exp);
            let w = EX2.map(|x| x * s);
            let (status, f) = solve(&report_contacts(), &settings, &w);
            assert_eq!(status, Status::Optimal, "scale {s}");
            let scaled: Vec<f64> = base.iter().map(|x| x * s).collect();
            assert!(
                max_abs_diff(&f, &scaled) <= 1e-9 * s * 13.1,
                "scale {s} {:?}",
                settings.friction_model
            );
        }
    }
}

/// Below ~1e-150 the squares of forces underflow; the solver works at an exact power-of-two
/// scale there, so its answers keep scaling with the wrench down to subnormal wrenches. The
/// checks run on the forces scaled back up by a power of two (exact), where they cannot underflow.
#[test]
fn tiny_wrenches_down_to_subnormal_scale_linearly_and_pass_the_acceptance_test() {
    for settings in models() {
        let (_, base) = solve(&report_contacts(), &settings, &EX2);
        for exp in [-100, -160, -200, -250, -300, -305, -310] {
            // Parsed, not `10f64.powi(exp)`: 10^310 overflows, and its reciprocal would be 0.
            let s: f64 = format!("1e{exp}").parse().unwrap();
            assert!(s > 0.0);
            let w = EX2.map(|x| x * s);
            let mut solver = Solver::new(&report_contacts(), &settings).unwrap();
            solver.set_wrench(&w).unwrap();
            let r = solver.solve();
            assert_eq!(
                r.status,
                Status::Optimal,
                "scale {s} {:?}: {r:?}",
                settings.friction_model
            );
            // Up by 2^k, k = -floor(log2 s), in two exact factors: 2^k alone overflows past 1e-308.
            let k = -(s.log2().floor() as i32);
            let (up_a, up_b) = (2f64.powi(k / 2), 2f64.powi(k - k / 2));
            let up = |x: f64| x * up_a * up_b;
            let f: Vec<f64> = solver.forces().unwrap().iter().map(|&x| up(x)).collect();
            let expected: Vec<f64> = base.iter().map(|&x| up(x * s)).collect();
            assert!(
                max_abs_diff(&f, &expected) <= 1e-9 * 13.1,
                "scale {s} {:?}",
                settings.friction_model
            );
            let w_up = w.map(up);
            let g_norm = solver.grasp_matrix().iter().map(|x| x * x).sum::<f64>().sqrt();
            let f_norm = norm(&f);
            let residual = equilibrium_residual(solver.grasp_matrix(), &f, &w_up);
            assert!(residual <= 1e-9 * (norm(&w_up) + g_norm * f_norm), "scale {s}: {r:?}");
            if settings.friction_model == FrictionModel::ExactCone {
                for i in 0..3 {
                    let fi = &f[3 * i..3 * i + 3];
                    assert!(fi[1].hypot(fi[2]) - 0.3 * fi[0] <= 1e-9 * f_norm, "scale {s}: {fi:?}");
                }
            }
            // The report and `evaluate` are in the units of the problem as given.
            assert!((up(r.force_norm) - f_norm).abs() <= 1e-12 * f_norm, "scale {s}: {r:?}");
            let e = solver.evaluate(solver.forces().unwrap()).unwrap();
            assert!((up(e.force_norm) - f_norm).abs() <= 1e-12 * f_norm, "scale {s}: {e:?}");
            assert!(up(e.model_violation) <= 1e-9 * f_norm, "scale {s}: {e:?}");
        }
    }
}

/// A tiny normal-force minimum with a tiny wrench: the limit holds at its own scale.
#[test]
fn tiny_normal_force_minimum_holds() {
    for settings in models() {
        let fmin = 1e-250;
        let settings = Settings {
            min_normal_force: fmin,
            ..settings
        };
        let mut solver = Solver::new(&report_contacts(), &settings).unwrap();
        solver.set_wrench(&EX1.map(|x| x * 1e-260)).unwrap();
        let r = solver.solve();
        assert_eq!(r.status, Status::Optimal, "{r:?}");
        let f = solver.forces().unwrap();
        for i in 0..3 {
            assert!(f[3 * i] >= fmin * (1.0 - 1e-9), "{f:?}");
        }
    }
}

#[test]
fn forces_are_invariant_under_object_size_from_1e_minus_3_to_1e3() {
    for settings in models() {
        let (_, base) = solve(&report_contacts(), &settings, &EX2);
        for exp in -3..=3 {
            let l = 10f64.powi(exp);
            let contacts = report_contacts().map(|c| Contact {
                position: c.position.map(|x| x * l),
                ..c
            });
            // Torques grow with the lever arm.
            let w = [EX2[0], EX2[1], EX2[2], EX2[3] * l, EX2[4] * l, EX2[5] * l];
            let (status, f) = solve(&contacts, &settings, &w);
            assert_eq!(status, Status::Optimal, "size {l}");
            assert!(
                max_abs_diff(&f, &base) <= 1e-9 * 13.1,
                "size {l}: {:e}",
                max_abs_diff(&f, &base)
            );
        }
    }
}

#[test]
fn friction_from_1e_minus_4_to_1e4_is_handled() {
    for settings in models() {
        for exp in -4..=4 {
            let mu = 10f64.powi(exp);
            let contacts = report_contacts().map(|c| Contact { friction: mu, ..c });
            let (status, f) = solve(&contacts, &settings, &EX1);
            assert_eq!(status, Status::Optimal, "mu {mu}");
            // The weight is held by friction alone: at least 1/(3 mu) of normal force per finger
            // on average for the pyramid's circumscribed faces and the cone.
            let total_fn: f64 = (0..3).map(|i| f[3 * i]).sum();
            assert!(total_fn * mu >= 1.0 - 1e-9, "mu {mu}: {f:?}");
        }
    }
}

#[test]
fn nearly_collinear_contacts_are_solved_or_refused_clearly() {
    for exp in [3, 6, 9, 11, 13, 15] {
        let eps = 10f64.powi(-exp);
        let contacts = [
            Contact {
                position: [-1.0, 0.0, 0.0],
                normal: [1.0, 0.0, 0.0],
                tangent: [0.0; 3],
                friction: 0.5,
            },
            Contact {
                position: [1.0, 0.0, 0.0],
                normal: [-1.0, 0.0, 0.0],
                tangent: [0.0; 3],
                friction: 0.5,
            },
            Contact {
                position: [0.0, eps, 0.0],
                normal: [0.0, -1.0, 0.0],
                tangent: [0.0; 3],
                friction: 0.5,
            },
        ];
        for settings in models() {
            for w in [EX1, [0.0, 0.0, -1.0, 0.1, 0.0, 0.0]] {
                let (status, _) = solve(&contacts, &settings, &w);
                // Success is checked inside `solve`; otherwise the verdict must be a clear one.
                assert!(
                    matches!(status, Status::Optimal | Status::Infeasible(_)),
                    "eps {eps}: {status:?}"
                );
            }
        }
    }
}
