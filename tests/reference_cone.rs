//! The exact Coulomb cone against an independent conic solver: clarabel's SOCP in force space
//! (`min ||f||^2`, `G f = -w`, `(mu fn, ft1, ft2)` in the second-order cone, normal-force limits)
//! on seeded random grasps, both through the cutting planes alone (large grasps) and with the
//! Newton polish (small ones).

mod common;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use common::*;
use graspforce::{FrictionModel, Settings, Solver, Status};

const CASES: usize = 300;

/// Clarabel's verdict.
#[derive(Debug)]
enum Reference {
    Feasible(f64),
    Infeasible,
    /// Clarabel stopped without a verdict (it does at tight tolerances now and then).
    Unclear,
}

fn clarabel_socp(g: &[f64], w: &[f64; 6], mu: &[f64], fmin: f64, fmax: f64, tol: f64) -> Reference {
    let cols = g.len() / 6;
    let scale = norm(w).max(1e-300);
    let (mut ri, mut ci, mut vi, mut b) = (vec![], vec![], vec![], vec![]);
    for r in 0..6 {
        for c in 0..cols {
            if g[r + 6 * c] != 0.0 {
                ri.push(r);
                ci.push(c);
                vi.push(g[r + 6 * c]);
            }
        }
        b.push(-w[r] / scale);
    }
    let mut row = 6;
    let mut push = |ri: &mut Vec<usize>, ci: &mut Vec<usize>, vi: &mut Vec<f64>, col: usize, v: f64| {
        ri.push(row);
        ci.push(col);
        vi.push(v);
        row += 1;
    };
    let mut limits = 0;
    for i in 0..cols / 3 {
        if fmin > 0.0 {
            push(&mut ri, &mut ci, &mut vi, 3 * i, -1.0);
            b.push(-fmin / scale);
            limits += 1;
        }
        if fmax.is_finite() {
            push(&mut ri, &mut ci, &mut vi, 3 * i, 1.0);
            b.push(fmax / scale);
            limits += 1;
        }
    }
    let mut cones = vec![SupportedConeT::ZeroConeT(6)];
    if limits > 0 {
        cones.push(SupportedConeT::NonnegativeConeT(limits));
    }
    for (i, &m) in mu.iter().enumerate() {
        // s = -A f = (mu fn, ft1, ft2) in the second-order cone.
        push(&mut ri, &mut ci, &mut vi, 3 * i, -m);
        push(&mut ri, &mut ci, &mut vi, 3 * i + 1, -1.0);
        push(&mut ri, &mut ci, &mut vi, 3 * i + 2, -1.0);
        b.extend([0.0; 3]);
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }
    let a = CscMatrix::new_from_triplets(row, cols, ri, ci, vi);
    let mut p = CscMatrix::identity(cols);
    p.nzval.iter_mut().for_each(|x| *x = 2.0);
    let settings = DefaultSettings {
        verbose: false,
        max_iter: 400,
        tol_gap_abs: tol,
        tol_gap_rel: tol,
        tol_feas: tol,
        tol_ktratio: 100.0 * tol,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &vec![0.0; cols], &a, &b, &cones, settings).expect("clarabel setup");
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved => Reference::Feasible(solver.solution.obj_val * scale * scale),
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Reference::Infeasible,
        _ => Reference::Unclear,
    }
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
        if matches!(reference, Reference::Unclear) {
            (reference, allowed) = (clarabel_socp(s.grasp_matrix(), &w, &mu, fmin, fmax, 1e-8), 1e-5);
            loose += 1;
        }
        match (reference, r.status) {
            (Reference::Feasible(obj), Status::Optimal) => {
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
            (Reference::Unclear, _) => unclear += 1,
            (reference, _) => panic!("case {case} (n {n}): clarabel {reference:?}, graspforce {r:?}"),
        }
    }
    println!(
        "{CASES} cone cases ({feasible} feasible, {infeasible} infeasible; {loose} checked at clarabel's 1e-8, {unclear} without its verdict), worst relative objective gap {worst_gap:.3e}"
    );
    assert!(feasible > CASES / 2 && infeasible > 0 && unclear <= CASES / 50);
}
