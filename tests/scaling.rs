//! Scale: the answers scale with the wrench and with the object size, and extreme friction or
//! nearly collinear contacts are handled. Every case asserts the verdict it must have and, when
//! optimal, its optimum from an independent reference (clarabel, or the test's own KKT
//! certificate where clarabel is not accurate enough).

mod common;
use common::clarabel::{Friction, Reference, clarabel, tolerances};
use common::*;
use graspforce::{Contact, FrictionModel, RANK_TOLERANCE, Settings, Solver, Status};
use nalgebra::DMatrix;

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

/// Each contact's `mu'` (the cone's own `mu`) and the settings' limits.
fn contact_models(contacts: &[Contact], settings: &Settings) -> Vec<ContactModel> {
    contacts
        .iter()
        .map(|c| ContactModel {
            mu_face: match settings.friction_model {
                FrictionModel::ExactCone => c.friction,
                model => face_mu(model, c.friction, settings.pyramid_faces),
            },
            fmin: settings.min_normal_force,
            fmax: settings.max_normal_force,
        })
        .collect()
}

fn kkt_model(settings: &Settings) -> kkt::Model {
    match settings.friction_model {
        FrictionModel::ExactCone => kkt::Model::Cone,
        _ => kkt::Model::Pyramid(settings.pyramid_faces),
    }
}

/// Clarabel's verdict on the contacts, wrench and settings, computed from the test's own grasp
/// matrix: `Some(||f||)` of the optimum, `None` when infeasible (an unclear answer fails).
fn reference_norm(contacts: &[Contact], settings: &Settings, w: &[f64; 6]) -> Option<f64> {
    let g = grasp_matrix_of(contacts);
    let faces = settings.pyramid_faces;
    let friction = match settings.friction_model {
        FrictionModel::ExactCone => Friction::Cone,
        _ => Friction::Pyramid(faces),
    };
    let models = contact_models(contacts, settings);
    let length = norm(&contacts.iter().map(|c| norm(&c.position)).collect::<Vec<_>>()).max(1e-300);
    // The tolerances of tests/reference.rs and tests/reference_cone.rs (clarabel stalls on the
    // cone at 1e-12).
    let settings = match friction {
        Friction::Pyramid(_) => tolerances(1e-12, 1e-10, Some(1e-10)),
        Friction::Cone => tolerances(1e-11, 1e-9, None),
    };
    match clarabel(&g, w, &models, friction, length, settings) {
        Reference::Feasible(obj, _) => Some(obj.sqrt()),
        Reference::Infeasible => None,
        Reference::Unclear(status) => panic!("clarabel without a verdict: {status:?}"),
    }
}

/// `||f||` equals clarabel's optimum to `1e-8` relative.
fn assert_reference_optimum(norm: f64, contacts: &[Contact], settings: &Settings, w: &[f64; 6], label: &str) {
    let want = reference_norm(contacts, settings, w).unwrap_or_else(|| panic!("{label}: clarabel says infeasible"));
    assert!(
        (norm - want).abs() <= 1e-8 * want,
        "{label} {:?}: ||f|| = {norm} vs clarabel {want}",
        settings.friction_model
    );
}

/// The optimal forces of a solve that must succeed, checked against the acceptance test.
fn solve_optimal(contacts: &[Contact], settings: &Settings, w: &[f64; 6], label: &str) -> Vec<f64> {
    let (status, f) = solve(contacts, settings, w);
    assert_eq!(status, Status::Optimal, "{label} {:?}", settings.friction_model);
    f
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

/// The report's grasp holding Example 2 at scale 1, whose optimum clarabel confirms: the answer
/// every scaled solve must reproduce up to the scale.
fn base_solution(settings: &Settings) -> Vec<f64> {
    let base = solve_optimal(&report_contacts(), settings, &EX2, "unscaled");
    assert_reference_optimum(norm(&base), &report_contacts(), settings, &EX2, "unscaled");
    base
}

#[test]
fn forces_scale_linearly_with_the_wrench_from_1e_minus_9_to_1e9() {
    for settings in models() {
        let base = base_solution(&settings);
        for exp in -9..=9 {
            let s = 10f64.powi(exp);
            let w = EX2.map(|x| x * s);
            let f = solve_optimal(&report_contacts(), &settings, &w, &format!("scale {s}"));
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
        let base = base_solution(&settings);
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
        // Optimal: the KKT certificate on the forces and limits scaled up by 2^830 (exact), where
        // their squares do not underflow.
        let up = |x: f64| x * 2f64.powi(415) * 2f64.powi(415);
        let f_up: Vec<f64> = f.iter().map(|&x| up(x)).collect();
        let up_settings = Settings {
            min_normal_force: up(fmin),
            ..settings
        };
        let models = contact_models(&report_contacts(), &up_settings);
        let kkt = kkt::stationarity(solver.grasp_matrix(), &f_up, &models, kkt_model(&settings));
        assert!(kkt <= 1e-8, "{:?}: KKT residual {kkt:e}", settings.friction_model);
    }
}

#[test]
fn forces_are_invariant_under_object_size_from_1e_minus_3_to_1e3() {
    for settings in models() {
        let base = base_solution(&settings);
        for exp in -3..=3 {
            let l = 10f64.powi(exp);
            let contacts = report_contacts().map(|c| Contact {
                position: c.position.map(|x| x * l),
                ..c
            });
            // Torques grow with the lever arm.
            let w = [EX2[0], EX2[1], EX2[2], EX2[3] * l, EX2[4] * l, EX2[5] * l];
            let f = solve_optimal(&contacts, &settings, &w, &format!("size {l}"));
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
            let label = format!("mu {mu}");
            let f = solve_optimal(&contacts, &settings, &EX1, &label);
            assert_reference_optimum(norm(&f), &contacts, &settings, &EX1, &label);
            // The weight is held by friction alone: at least 1/(3 mu) of normal force per finger
            // on average for the pyramid's circumscribed faces and the cone.
            let total_fn: f64 = (0..3).map(|i| f[3 * i]).sum();
            assert!(total_fn * mu >= 1.0 - 1e-9, "mu {mu}: {f:?}");
        }
    }
}

/// Two opposed fingers on the x axis and a third at height `eps` above it.
fn nearly_collinear(eps: f64) -> [Contact; 3] {
    let contact = |position, normal| Contact {
        position,
        normal,
        tangent: [0.0; 3],
        friction: 0.5,
    };
    [
        contact([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
        contact([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        contact([0.0, eps, 0.0], [0.0, -1.0, 0.0]),
    ]
}

/// `sigma_min / sigma_max` of the grasp matrix with its torque rows divided by the grasp's
/// length scale `sqrt(||G_torque||_F^2 / ||G_force||_F^2)`: the ratio `RANK_TOLERANCE` cuts
/// (docs of `graspforce::RANK_TOLERANCE`), computed here with nalgebra's SVD.
fn scaled_conditioning(contacts: &[Contact]) -> f64 {
    let g = grasp_matrix_of(contacts);
    let cols = g.len() / 6;
    let squares = |r: std::ops::Range<usize>| -> f64 {
        (0..cols)
            .map(|c| norm(&g[6 * c + r.start..6 * c + r.end]).powi(2))
            .sum()
    };
    let length = (squares(3..6) / squares(0..3)).sqrt();
    let scaled = DMatrix::from_fn(6, cols, |r, c| g[r + 6 * c] / if r < 3 { 1.0 } else { length });
    let sigma = scaled.singular_values();
    sigma.min() / sigma.max()
}

/// The verdict of each nearly collinear grasp follows from its conditioning. Above the rank cut,
/// `G` has rank 6 and both wrenches are held (the torque about the line by the third finger's
/// friction, with forces growing like `1/eps`): optimal, at clarabel's optimum of the same grasp.
/// At or below it, the grasp is the collinear one (`eps = 0`): the weight is held at that
/// grasp's optimum, and the torque about the line is outside the range of `G`: infeasible.
#[test]
fn nearly_collinear_contacts_get_the_verdict_of_their_rank() {
    let (mut full_rank, mut cut) = (0, 0);
    for exp in [3, 6, 9, 11, 13, 15] {
        let eps = 10f64.powi(-exp);
        let contacts = nearly_collinear(eps);
        let ratio = scaled_conditioning(&contacts);
        // Each grasp is far from the cut, so its verdict is not a matter of round-off.
        assert!(
            !(0.5 * RANK_TOLERANCE..=2.0 * RANK_TOLERANCE).contains(&ratio),
            "eps {eps}: ratio {ratio:e}"
        );
        let rank6 = ratio > RANK_TOLERANCE;
        let reference_grasp = if rank6 { contacts } else { nearly_collinear(0.0) };
        for settings in models() {
            for w in [EX1, [0.0, 0.0, -1.0, 0.1, 0.0, 0.0]] {
                let label = format!("eps {eps} w {w:?}");
                let torque_about_line = w[3] != 0.0;
                if rank6 {
                    // Clarabel misjudges these (forces up to 1e9 times the wrench): the test's own
                    // KKT certificate proves the optimum instead.
                    let f = solve_optimal(&contacts, &settings, &w, &label);
                    let g = grasp_matrix_of(&contacts);
                    let kkt = kkt::stationarity(&g, &f, &contact_models(&contacts, &settings), kkt_model(&settings));
                    assert!(kkt <= 1e-8, "{label}: KKT residual {kkt:e}");
                } else if !torque_about_line {
                    let f = solve_optimal(&contacts, &settings, &w, &label);
                    assert_reference_optimum(norm(&f), &reference_grasp, &settings, &w, &label);
                } else {
                    let (status, _) = solve(&contacts, &settings, &w);
                    assert!(
                        matches!(status, Status::Infeasible(why) if why.contains("range")),
                        "{label}: {status:?}"
                    );
                    assert_eq!(reference_norm(&reference_grasp, &settings, &w), None, "{label}");
                }
            }
        }
        if rank6 {
            full_rank += 1;
        } else {
            cut += 1;
        }
    }
    assert_eq!((full_rank, cut), (3, 3));
}
