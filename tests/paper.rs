//! The report's three examples (docs/design.md §2): the dual gradient reproduces the printed numbers,
//! the exact method finds the true optimum of the same problem.

mod common;
use common::*;
use graspforce::{Method, Settings, Solver, Status};

const EX1_PRINTED: [f64; 9] = [1.1108, 0.0891, 0.3333, 1.8348, 0.0, 0.3333, 1.1108, 0.0891, 0.3333];
const EX2_PRINTED: [f64; 9] = [
    4.1229, -1.1030, -0.5635, 8.9113, -0.8877, -2.3333, 7.0107, 0.5643, -2.1031,
];

/// Table 1: rotation index (of 100), printed forces, printed norm.
const TABLE1: [(usize, [f64; 9], f64); 4] = [
    (
        0,
        [0.4918, -0.1476, 0.0, -0.0001, 0.0000, 0.0, 0.4921, -0.1476, 0.0],
        0.7265,
    ),
    (
        25,
        [0.9763, 0.2930, 0.0, 1.4582, -0.4375, 0.0, 0.7472, -0.2242, 0.0],
        1.9913,
    ),
    (
        50,
        [-0.0001, 0.0000, 0.0, 0.9999, 0.0000, 0.0, -0.0001, 0.0000, 0.0],
        0.9999,
    ),
    (
        75,
        [0.7471, -0.2242, 0.0, 1.4582, 0.4375, 0.0, 0.9763, 0.2930, 0.0],
        1.9913,
    ),
];

fn solved(settings: &Settings, w: &[f64; 6]) -> (Solver, graspforce::SolveReport) {
    let mut s = report_solver(settings);
    s.set_wrench(w).unwrap();
    let r = s.solve();
    assert_eq!(r.status, Status::Optimal, "{r:?}");
    (s, r)
}

#[test]
fn example1_dual_gradient_reproduces_report() {
    let (s, r) = solved(&Settings::paper(), &EX1);
    let f = s.forces().unwrap();
    assert!(max_abs_diff(f, &EX1_PRINTED) < 1e-4, "{f:?}");
    assert!(r.iterations.abs_diff(730) <= 5, "iterations {}", r.iterations);
    assert!((r.force_norm - 2.4867).abs() < 1e-4);
}

#[test]
fn example2_dual_gradient_reproduces_report() {
    let (s, r) = solved(&Settings::paper(), &EX2);
    assert!(max_abs_diff(s.forces().unwrap(), &EX2_PRINTED) < 1.5e-3);
    assert!((r.force_norm - 12.5725).abs() < 1.5e-3);
    println!("Example 2: {} iterations (report: 888)", r.iterations);
}

#[test]
fn example3_dual_gradient_matches_table1() {
    let (forces, reports) = example3_rotation(&Settings::paper());
    for (k, printed, norm) in TABLE1 {
        assert!(max_abs_diff(&forces[k], &printed) < 1.5e-3, "step {k}: {:?}", forces[k]);
        assert!((reports[k].force_norm - norm).abs() < 1.5e-3);
    }
    let its: Vec<u32> = reports.iter().map(|r| r.iterations).collect();
    let mean = its.iter().sum::<u32>() as f64 / 100.0;
    println!(
        "Example 3: mean {mean} iterations, max {} (report: 216, 2545)",
        its.iter().max().unwrap()
    );
}

#[test]
fn exact_method_finds_true_pyramid_optimum() {
    // The default (the dual Newton method) and the active set alone, to the optima's ten digits.
    let alone = Settings {
        method: Method::ActiveSet,
        ..Settings::default()
    };
    for (settings, (w, norm)) in [Settings::default(), alone]
        .into_iter()
        .flat_map(|s| [(s, (EX1, 2.4872326232)), (s, (EX2, 12.5732000947))])
    {
        let (s, r) = solved(&settings, &w);
        assert!((r.force_norm - norm).abs() < 1e-10, "{r:?}");
        assert!(r.kkt_residual <= 1e-10, "{r:?}");
        assert!(r.model_violation <= 1e-12 * r.force_norm, "{r:?}");
        assert!(r.equilibrium_residual <= 1e-12 * r.force_norm);
        // The report's printed forces stop early: a lower norm, a hair outside the pyramid.
        let printed = if w == EX1 { EX1_PRINTED } else { EX2_PRINTED };
        let e = s.evaluate(&printed).unwrap();
        println!(
            "printed forces: norm {} < {}, pyramid violation {:.2e}",
            e.force_norm, r.force_norm, e.model_violation
        );
        assert!(e.force_norm < r.force_norm);
        assert!(e.model_violation > 1e-5);
    }
}

/// Warm started along the rotation (its equality with cold solves and its cost are in
/// `warm_start.rs`).
#[test]
fn exact_method_on_example3_matches_reference() {
    let (forces, reports) = example3_rotation(&Settings::default());
    assert!((reports[0].force_norm - 0.7265971404).abs() < 1e-9);
    for (k, printed, _) in TABLE1 {
        assert!(max_abs_diff(&forces[k], &printed) < 1.5e-3);
    }
}

#[test]
fn geometry_path_equals_grasp_matrix_path_up_to_contact3_handedness() {
    let mut geo = Solver::new(&report_contacts(), &Settings::default()).unwrap();
    let g = geo.grasp_matrix().to_vec();
    let report_g = report_grasp_matrix();
    for c in 0..9 {
        // Column 8 (t2 of contact 3) has the opposite sign: the report's frame is left-handed.
        let sign = if c == 8 { -1.0 } else { 1.0 };
        for r in 0..6 {
            assert!((g[r + 6 * c] - sign * report_g[r + 6 * c]).abs() < 1e-15);
        }
    }
    geo.set_wrench(&EX2).unwrap();
    let (mut mat, _) = solved(&Settings::default(), &EX2);
    let r = geo.solve();
    assert!((r.force_norm - mat.solve().force_norm).abs() < 1e-12);
    let (fg, fm) = (geo.forces().unwrap(), mat.forces().unwrap());
    for c in 0..9 {
        let sign = if c == 8 { -1.0 } else { 1.0 };
        assert!((fg[c] - sign * fm[c]).abs() < 1e-10);
    }
}

#[test]
fn dual_gradient_auto_step_with_tight_eps_reaches_exact_answer() {
    let settings = Settings {
        method: Method::DualGradient,
        tolerance: 1e-11,
        max_iterations: 1_000_000,
        ..Settings::default()
    };
    for w in [EX1, EX2] {
        let (g, _) = solved(&settings, &w);
        let (e, _) = solved(&Settings::default(), &w);
        assert!(max_abs_diff(g.forces().unwrap(), e.forces().unwrap()) < 1e-8);
    }
    let mut s = report_solver(&settings);
    let (alpha, r2) = s.dual_gradient_step();
    assert!((alpha * r2 - graspforce::AUTO_STEP).abs() < 1e-12);
    // The report's 0.7 lies below the stability limit 4/||R||^2 of this grasp.
    assert!(0.7 < 4.0 / r2);
}

#[test]
fn exact_cone_matches_independent_conic_optimum() {
    let cone = Settings {
        friction_model: graspforce::FrictionModel::ExactCone,
        ..Settings::default()
    };
    let a0 = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    for (w, norm) in [(EX1, 2.5381675613), (EX2, 13.0350990860), (a0, 0.7265971404)] {
        let (s, r) = solved(&cone, &w);
        assert!((r.force_norm - norm).abs() < 1e-9, "{r:?}");
        assert!(r.cone_violation <= 1e-11 * r.force_norm, "{r:?}");
        assert!(r.equilibrium_residual <= 1e-12 * r.force_norm);
        // The cone's optimum costs more force than the outer pyramid's, which it lies inside.
        let (_, outer) = solved(&Settings::default(), &w);
        assert!(r.force_norm >= outer.force_norm - 1e-12);
        let e = s.evaluate(s.forces().unwrap()).unwrap();
        assert_eq!(e.cone_violation, r.cone_violation);
    }
    let refused = Settings {
        method: Method::DualGradient,
        ..cone
    };
    assert!(refused.validate().is_err());
}

#[test]
fn inner_pyramid_forces_lie_inside_the_true_cone() {
    let inner = Settings {
        friction_model: graspforce::FrictionModel::InnerPyramid,
        ..Settings::default()
    };
    for w in [EX1, EX2] {
        let (_, r) = solved(&inner, &w);
        assert!(r.cone_violation <= 1e-12 * r.force_norm, "{r:?}");
        let (_, cone) = solved(
            &Settings {
                friction_model: graspforce::FrictionModel::ExactCone,
                ..Settings::default()
            },
            &w,
        );
        // Inner pyramid inside cone inside outer pyramid: norms ordered.
        assert!(r.force_norm >= cone.force_norm - 1e-9);
    }
}
