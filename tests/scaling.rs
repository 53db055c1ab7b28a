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
