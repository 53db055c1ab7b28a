//! The pyramids' default (the dual Newton method in the equilibrium multipliers, handing over to
//! the active set where it stalls) against `Method::ActiveSet` alone on the paper's examples:
//! the same optima, and the step counts the README shows for each.

mod common;
use common::*;
use graspforce::{FrictionModel, Method, Settings, Status};

fn settings(model: FrictionModel, method: Method) -> Settings {
    Settings {
        friction_model: model,
        method,
        ..Settings::default()
    }
}

/// Examples 1 and 2 cold on both pyramids: the same forces from both methods (1e-12 relative),
/// with the counts each needs; the dual method's Newton steps are the README's.
#[test]
fn examples_1_and_2_cold_by_both_methods() {
    for (model, want) in [
        (FrictionModel::OuterPyramid, [(4, 7), (8, 9)]),
        (FrictionModel::InnerPyramid, [(4, 7), (8, 9)]),
    ] {
        for (w, (steps, changes)) in [EX1, EX2].into_iter().zip(want) {
            let mut dual = report_solver(&settings(model, Method::Exact));
            let mut alone = report_solver(&settings(model, Method::ActiveSet));
            dual.set_wrench(&w).unwrap();
            alone.set_wrench(&w).unwrap();
            let (rd, ra) = (dual.solve(), alone.solve());
            assert_eq!((rd.status, ra.status), (Status::Optimal, Status::Optimal));
            let gap = rel_diff(dual.forces().unwrap(), alone.forces().unwrap());
            println!(
                "{model:?} {w:?}: {} Newton steps, {} active-set changes, forces {gap:.1e} apart",
                rd.iterations, ra.iterations
            );
            assert!(gap <= 1e-12, "{model:?} {w:?}: {gap:e}");
            assert!(rd.kkt_residual <= 1e-12 * rd.force_norm, "{rd:?}");
            assert_eq!((rd.iterations, ra.iterations), (steps, changes), "{model:?} {w:?}");
        }
    }
}

/// Example 3's rotation warm started: every step's forces equal the active set's (1e-12
/// relative); the counts in all are the README's.
#[test]
fn example_3_warm_by_both_methods() {
    let (fd, rd) = example3_rotation(&Settings::default());
    let (fa, ra) = example3_rotation(&settings(FrictionModel::OuterPyramid, Method::ActiveSet));
    for k in 0..100 {
        let gap = rel_diff(&fd[k], &fa[k]);
        assert!(gap <= 1e-12, "step {k}: {gap:e}");
    }
    let total = |r: &[graspforce::SolveReport]| r.iter().map(|r| r.iterations).sum::<u32>();
    println!(
        "Example 3: {} Newton steps, {} active-set changes in all",
        total(&rd),
        total(&ra)
    );
    assert_eq!((total(&rd), total(&ra)), (321, 15));
}
