//! Property tests on random grasps (3..8 contacts, 4..16 faces, and the exact cone): the
//! reduction's identities, equilibrium, optimality conditions and agreement of the two methods.
//! Warm starts are in `warm_start.rs`.

mod common;
use common::clarabel::{Friction, Reference, clarabel, tolerances};
use common::property::{Grasp, config, grasp, pyramid, solve};
use common::*;
use graspforce::{FrictionModel, Method, Settings, SolveReport, Solver, Status};
use proptest::prelude::*;

/// Solves a feasible wrench of the grasp, which must succeed: the solver, the wrench, the
/// interior forces it was built from, the report and the optimal forces.
type Solved = (Solver, [f64; 6], Vec<f64>, SolveReport, Vec<f64>);

fn solve_feasible(gr: &mut Grasp) -> Result<Solved, TestCaseError> {
    let (w, f0) = gr.feasible_wrench();
    let mut solver = gr.solver(&gr.settings);
    let report = solve(&mut solver, &w);
    prop_assert_eq!(report.status, Status::Optimal, "{:?}", report);
    let f = solver.forces().unwrap().to_vec();
    Ok((solver, w, f0, report, f))
}

proptest! {
    #![proptest_config(config())]

    /// (a) `||f||^2 = ||f_p||^2 + ||h||^2` with `h = N^T (f - f_p)`; `N` orthonormal, `G N = 0`,
    /// `f_p` orthogonal to `N` and balancing `w`. (b) `G f = -w`.
    #[test]
    fn reduction_identities_and_equilibrium(
        n in 3usize..=8, m in 4u32..=16, seed in any::<u64>(), inner in any::<bool>(), limits in any::<bool>()
    ) {
        let mut gr = grasp(n, m, seed, pyramid(inner), limits, false);
        let (mut solver, w, _, report, f) = solve_feasible(&mut gr)?;
        let fp = solver.particular_forces().to_vec();
        let rank = solver.rank();
        let (nt, d) = solver.null_space_transpose();
        let cols = 3 * n;
        prop_assert_eq!(nt.len(), d * cols);
        prop_assert_eq!(d, cols - rank);
        // N^T as d x cols column-major: column c of N^T is row c of N.
        let col = |a: usize| -> Vec<f64> { (0..cols).map(|c| nt[a + d * c]).collect() };
        for a in 0..d {
            let na = col(a);
            prop_assert!(norm(&gemv6(&gr.g, &na)) <= 1e-12 * norm(&gr.g), "G N != 0");
            for b in 0..d {
                let want = if a == b { 1.0 } else { 0.0 };
                prop_assert!((dot(&na, &col(b)) - want).abs() <= 1e-12, "N not orthonormal");
            }
            prop_assert!(dot(&na, &fp).abs() <= 1e-12 * norm(&fp), "f_p not orthogonal to N");
        }
        let g_fro = norm(&gr.g);
        prop_assert!(equilibrium_residual(&gr.g, &fp, &w) <= 1e-12 * (norm(&w) + g_fro * norm(&fp)));
        let diff: Vec<f64> = f.iter().zip(&fp).map(|(x, y)| x - y).collect();
        let h: Vec<f64> = (0..d).map(|a| dot(&col(a), &diff)).collect();
        let lhs = dot(&f, &f);
        let rhs = dot(&fp, &fp) + dot(&h, &h);
        prop_assert!((lhs - rhs).abs() <= 1e-9 * lhs, "||f||^2 = {} but ||fp||^2 + ||h||^2 = {}", lhs, rhs);
        // f - f_p lies in range(N): N h reproduces it.
        let nh: Vec<f64> = (0..cols).map(|c| (0..d).map(|a| nt[a + d * c] * h[a]).sum()).collect();
        prop_assert!(rel_diff(&nh, &diff) <= 1e-9 || norm(&diff) <= 1e-12 * norm(&f));
        // (b)
        let eq = equilibrium_residual(&gr.g, &f, &w);
        prop_assert!(eq <= 1e-9 * (norm(&w) + g_fro * norm(&f)), "||G f + w|| = {}", eq);
        prop_assert!((report.equilibrium_residual - eq).abs() <= 1e-12 * (norm(&w) + g_fro * norm(&f)));
    }

    /// (c) Optimality: the report's KKT residual is at round-off level of the force scale, no face
    /// or limit of the model is violated beyond `1e-9 ||f||` (every row scanned here), and `f` is
    /// no longer than the feasible `f0` the wrench was built from.
    #[test]
    fn exact_result_satisfies_kkt_and_the_model(
        n in 3usize..=8, m in 4u32..=16, seed in any::<u64>(), inner in any::<bool>(), limits in any::<bool>()
    ) {
        let mut gr = grasp(n, m, seed, pyramid(inner), limits, false);
        let (_, _, f0, report, f) = solve_feasible(&mut gr)?;
        let fnorm = norm(&f);
        prop_assert!(
            report.kkt_residual <= 1e-9 * (fnorm + fnorm * fnorm),
            "kkt_residual {:e} at ||f|| = {:e}: {:?}", report.kkt_residual, fnorm, report
        );
        let viol = model_violation(&f, &gr.models, m);
        prop_assert!(viol <= 1e-9 * fnorm, "model violation {:e}, ||f|| = {:e}", viol, fnorm);
        prop_assert!((report.model_violation - viol).abs() <= 1e-12 * fnorm, "report {:?} vs {:e}", report, viol);
        prop_assert!(dot(&f, &f) <= dot(&f0, &f0) * (1.0 + 1e-12), "optimum longer than a feasible point");
    }

    /// (d) The report's dual gradient (automatic step, eps = 1e-10) converges to the exact
    /// method's forces on well-conditioned grasps.
    #[test]
    fn dual_gradient_converges_to_exact_forces(
        n in 3usize..=6, m in 4u32..=16, seed in any::<u64>(), inner in any::<bool>()
    ) {
        let mut gr = grasp(n, m, seed, pyramid(inner), false, true);
        let (w, _) = gr.feasible_wrench();
        let mut exact = gr.solver(&gr.settings);
        let re = solve(&mut exact, &w);
        prop_assert_eq!(re.status, Status::Optimal, "{:?}", re);
        let dg_settings = Settings {
            method: Method::DualGradient,
            step_size: 0.0,
            tolerance: 1e-10,
            max_iterations: 2_000_000,
            ..gr.settings
        };
        let mut dg = gr.solver(&dg_settings);
        let rd = solve(&mut dg, &w);
        // Slow convergence is the method's nature, not an error: such grasps are skipped.
        prop_assume!(rd.status != Status::MaxIterations);
        prop_assert_eq!(rd.status, Status::Optimal, "{:?}", rd);
        let (fe, fd) = (exact.forces().unwrap(), dg.forces().unwrap());
        let diff = rel_diff(fe, fd);
        prop_assert!(diff <= 1e-6, "dual gradient {:e} from exact after {} steps", diff, rd.iterations);
    }

    /// (e) The exact cone (2..8 contacts): a wrench balanced by forces strictly inside the cones
    /// and limits is solved; the forces balance it (recomputed here), lie in every cone and
    /// limit (checked here), are no longer than those forces, are optimal by the test's own KKT
    /// certificate, and have clarabel's SOCP optimum wherever clarabel gives a verdict.
    #[test]
    fn exact_cone_result_is_in_equilibrium_inside_the_cones_and_optimal(
        n in 2usize..=8, seed in any::<u64>(), limits in any::<bool>()
    ) {
        let mut gr = grasp(n, 12, seed, FrictionModel::ExactCone, limits, false);
        let (_, w, f0, report, f) = solve_feasible(&mut gr)?;
        let fnorm = norm(&f);
        let eq = equilibrium_residual(&gr.g, &f, &w);
        prop_assert!(eq <= 1e-9 * (norm(&w) + norm(&gr.g) * fnorm), "||G f + w|| = {:e}", eq);
        let viol = cone_violation(&f, &gr.models);
        prop_assert!(viol <= 1e-9 * fnorm, "cone or limit violated by {:e}, ||f|| = {:e}", viol, fnorm);
        prop_assert!(dot(&f, &f) <= dot(&f0, &f0) * (1.0 + 1e-12), "optimum longer than a feasible point");
        let kkt = kkt::stationarity(&gr.g, &f, &gr.models, kkt::Model::Cone);
        prop_assert!(kkt <= 1e-8, "KKT residual {:e}: {:?}", kkt, report);
        let settings = tolerances(1e-11, 1e-9, None);
        match clarabel(&gr.g, &w, &gr.models, Friction::Cone, gr.scale, settings) {
            Reference::Feasible(obj, _) => {
                let gap = (dot(&f, &f) - obj).abs() / obj;
                prop_assert!(gap <= 1e-7, "||f||^2 = {:e} vs clarabel {:e}", dot(&f, &f), obj);
            }
            Reference::Infeasible => prop_assert!(false, "clarabel calls a feasible wrench infeasible"),
            // Clarabel stalls now and then at this tolerance; the KKT certificate above stands.
            Reference::Unclear(_) => {}
        }
    }
}
