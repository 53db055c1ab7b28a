//! The independent reference: the `clarabel` conic solver on the force-space problem of
//! docs/design.md §1, `min ||f||^2  s.t.  G f = -w`, the friction model (pyramid faces, or
//! `(mu fn, ft1, ft2)` in the second-order cone) and the normal-force limits.

use super::{ContactModel, model_rows, norm};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// The friction model of the reference problem.
#[derive(Clone, Copy, Debug)]
pub enum Friction {
    /// `m` faces per contact with the coefficients `ContactModel::mu_face`.
    Pyramid(u32),
    /// The Coulomb cone of `ContactModel::mu_face` (the contact's `mu`).
    Cone,
}

/// What clarabel says about a problem.
#[derive(Clone, Debug)]
pub enum Reference {
    /// Solved: the optimal objective `||f||^2` and the forces.
    Feasible(f64, Vec<f64>),
    Infeasible,
    /// Anything else (reduced accuracy, numerical trouble).
    Unclear(SolverStatus),
}

/// Clarabel's settings at the tolerance `tol` (gap and feasibility) and `infeasible` (the
/// infeasibility certificates; `None`: clarabel's default).
pub fn tolerances(tol: f64, ktratio: f64, infeasible: Option<f64>) -> DefaultSettings<f64> {
    let d = DefaultSettings::default();
    DefaultSettings {
        verbose: false,
        max_iter: 400,
        tol_gap_abs: tol,
        tol_gap_rel: tol,
        tol_feas: tol,
        tol_infeas_abs: infeasible.unwrap_or(d.tol_infeas_abs),
        tol_infeas_rel: infeasible.unwrap_or(d.tol_infeas_rel),
        tol_ktratio: ktratio,
        ..d
    }
}

/// Solves the force-space problem with clarabel. The data are first scaled (forces by `1/||w||`,
/// torque rows by `1/length`), which changes neither the verdict nor the minimiser up to the
/// scale.
pub fn clarabel(
    g: &[f64],
    w: &[f64; 6],
    models: &[ContactModel],
    friction: Friction,
    length: f64,
    settings: DefaultSettings<f64>,
) -> Reference {
    let cols = g.len() / 6;
    let s = norm(w).max(1e-300);
    let row_scale = |r: usize| if r < 3 { 1.0 } else { 1.0 / length };
    let (mut ri, mut ci, mut vi) = (vec![], vec![], vec![]);
    let mut b = vec![];
    for r in 0..6 {
        for c in 0..cols {
            let v = g[r + 6 * c] * row_scale(r);
            if v != 0.0 {
                ri.push(r);
                ci.push(c);
                vi.push(v);
            }
        }
        b.push(-w[r] * row_scale(r) / s);
    }
    let faces = match friction {
        Friction::Pyramid(m) => m,
        Friction::Cone => 0,
    };
    let mut rows = 6;
    // Pyramid faces and limits: linear rows a . f_i <= rhs.
    for (i, cm) in models.iter().enumerate() {
        for (a, rhs) in model_rows(cm, faces) {
            for (k, &ak) in a.iter().enumerate() {
                if ak != 0.0 {
                    ri.push(rows);
                    ci.push(3 * i + k);
                    vi.push(ak);
                }
            }
            b.push(rhs / s);
            rows += 1;
        }
    }
    let mut cones = vec![SupportedConeT::ZeroConeT(6)];
    if rows > 6 {
        cones.push(SupportedConeT::NonnegativeConeT(rows - 6));
    }
    if let Friction::Cone = friction {
        for (i, cm) in models.iter().enumerate() {
            // The slack -A f = (mu fn, ft1, ft2) lies in the second-order cone.
            for (k, v) in [-cm.mu_face, -1.0, -1.0].into_iter().enumerate() {
                ri.push(rows + k);
                ci.push(3 * i + k);
                vi.push(v);
            }
            b.extend([0.0; 3]);
            rows += 3;
            cones.push(SupportedConeT::SecondOrderConeT(3));
        }
    }
    let a = CscMatrix::new_from_triplets(rows, cols, ri, ci, vi);
    let mut p = CscMatrix::identity(cols);
    p.nzval.iter_mut().for_each(|x| *x = 2.0);
    let q = vec![0.0; cols];
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).expect("clarabel setup");
    solver.solve();
    let sol = &solver.solution;
    match sol.status {
        SolverStatus::Solved => {
            let x: Vec<f64> = sol.x.iter().map(|v| v * s).collect();
            Reference::Feasible(sol.obj_val * s * s, x)
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Reference::Infeasible,
        other => Reference::Unclear(other),
    }
}
