//! An optimality certificate computed by the test, independent of the library: the KKT
//! conditions of `min ||f||^2  s.t.  G f = -w,  friction model,  limits` at given forces.
//! Stationarity is `2 f + G^T y + sum_j lambda_j grad c_j(f) = 0` over the active constraints
//! with `lambda >= 0`; `y` is eliminated by projecting onto null(G), and the best `lambda >= 0`
//! is found by non-negative least squares (Lawson and Hanson). The problem is convex, so a small
//! residual proves `f` optimal (primal feasibility is checked separately by the callers).

use super::{ContactModel, model_rows, norm};
use nalgebra::{DMatrix, DVector};

/// Constraints within this fraction of the force scale of their bound count as active.
const ACTIVE: f64 = 1e-9;
/// Rays of the polar cone at a contact with no force.
const APEX_GENERATORS: usize = 720;

/// The friction model of the constraints.
#[derive(Clone, Copy, Debug)]
pub enum Model {
    /// `m`-faced pyramids of `ContactModel::mu_face`.
    Pyramid(u32),
    /// The Coulomb cone of `ContactModel::mu_face`.
    Cone,
}

/// `||P (2 f + J^T lambda)|| / ||2 f||` for the best `lambda >= 0`, `P` the projector onto
/// null(G): 0 at an exact KKT point.
pub fn stationarity(g: &[f64], f: &[f64], models: &[ContactModel], model: Model) -> f64 {
    let cols = f.len();
    let scale = norm(f).max(1e-300);
    let mut gradients: Vec<DVector<f64>> = vec![];
    for (i, cm) in models.iter().enumerate() {
        let fi = &f[3 * i..3 * i + 3];
        let faces = match model {
            Model::Pyramid(m) => m,
            Model::Cone => 0,
        };
        for (a, rhs) in model_rows(cm, faces) {
            let slack = rhs - (a[0] * fi[0] + a[1] * fi[1] + a[2] * fi[2]);
            if slack <= ACTIVE * scale {
                gradients.push(DVector::from_fn(cols, |k, _| if k / 3 == i { a[k % 3] } else { 0.0 }));
            }
        }
        if let Model::Cone = model {
            let t = fi[1].hypot(fi[2]);
            let mut push = |grad: [f64; 3]| {
                gradients.push(DVector::from_fn(
                    cols,
                    |k, _| if k / 3 == i { grad[k % 3] } else { 0.0 },
                ));
            };
            if norm(fi) <= ACTIVE * scale {
                // At the apex the multiplier may be any v of the polar cone
                // {v_n <= -mu |v_t|}: its axis and APEX_GENERATORS boundary rays span an inner
                // approximation of it (so a small residual still proves optimality).
                push([-1.0, 0.0, 0.0]);
                for k in 0..APEX_GENERATORS {
                    let theta = 2.0 * std::f64::consts::PI * k as f64 / APEX_GENERATORS as f64;
                    push([-cm.mu_face, theta.cos(), theta.sin()]);
                }
            } else if cm.mu_face * fi[0] - t <= ACTIVE * scale {
                push([-cm.mu_face, fi[1] / t, fi[2] / t]);
            }
        }
    }
    let gm = DMatrix::from_column_slice(6, cols, g);
    let svd = gm.clone().svd(false, true);
    let v_t = svd.v_t.as_ref().expect("V requested");
    let smax = svd.singular_values.max();
    let rank = svd.singular_values.iter().filter(|&&s| s > 1e-12 * smax).count();
    // Rows rank.. of V^T span null(G) (V^T is min(6, cols) x cols: complete it when cols > 6).
    let full = if v_t.nrows() < cols {
        let mut m = v_t.clone().insert_rows(v_t.nrows(), cols - v_t.nrows(), 0.0);
        complete_orthonormal_rows(&mut m, v_t.nrows());
        m
    } else {
        v_t.clone()
    };
    let q_t = full.rows(rank, cols - rank).into_owned();
    let b = -(&q_t * DVector::from_column_slice(f)) * 2.0;
    if gradients.is_empty() {
        return b.norm() / (2.0 * scale);
    }
    let a = DMatrix::from_columns(&gradients.iter().map(|grad| &q_t * grad).collect::<Vec<_>>());
    let lambda = nnls(&a, &b);
    (&a * lambda - b).norm() / (2.0 * scale)
}

/// Fills rows `from..` of `m` with an orthonormal basis of the complement of the rows above
/// (Gram–Schmidt on the unit vectors).
fn complete_orthonormal_rows(m: &mut DMatrix<f64>, from: usize) {
    let cols = m.ncols();
    let mut row = from;
    for e in 0..cols {
        if row == m.nrows() {
            break;
        }
        let mut v = DVector::from_fn(cols, |k, _| if k == e { 1.0 } else { 0.0 });
        for _ in 0..2 {
            for r in 0..row {
                let u = m.row(r).transpose();
                v -= &u * u.dot(&v);
            }
        }
        if v.norm() > 1e-6 {
            m.set_row(row, &(v.normalize().transpose()));
            row += 1;
        }
    }
    assert_eq!(row, m.nrows(), "complement not spanned");
}

/// `argmin ||A x - b||` subject to `x >= 0` (Lawson and Hanson's active-set method).
fn nnls(a: &DMatrix<f64>, b: &DVector<f64>) -> DVector<f64> {
    let k = a.ncols();
    let tol = 1e-12 * (1.0 + b.norm()) * (1.0 + a.norm());
    let mut x = DVector::zeros(k);
    let mut passive = vec![false; k];
    for _ in 0..3 * k + 10 {
        let w = a.transpose() * (b - a * &x);
        let Some(t) = (0..k)
            .filter(|&j| !passive[j] && w[j] > tol)
            .max_by(|&i, &j| w[i].total_cmp(&w[j]))
        else {
            return x;
        };
        passive[t] = true;
        loop {
            let s = restricted_least_squares(a, b, &passive);
            if (0..k).all(|j| !passive[j] || s[j] > 0.0) {
                x = s;
                break;
            }
            let alpha = (0..k)
                .filter(|&j| passive[j] && s[j] <= 0.0)
                .map(|j| x[j] / (x[j] - s[j]))
                .fold(f64::INFINITY, f64::min);
            x += (&s - &x) * alpha;
            for j in 0..k {
                if passive[j] && x[j] <= tol {
                    passive[j] = false;
                    x[j] = 0.0;
                }
            }
        }
    }
    x
}

/// Least squares over the passive columns, zero elsewhere.
fn restricted_least_squares(a: &DMatrix<f64>, b: &DVector<f64>, passive: &[bool]) -> DVector<f64> {
    let idx: Vec<usize> = (0..a.ncols()).filter(|&j| passive[j]).collect();
    let sub = DMatrix::from_columns(&idx.iter().map(|&j| a.column(j)).collect::<Vec<_>>());
    let s = sub.svd(true, true).solve(b, 1e-14).expect("SVD solve");
    let mut out = DVector::zeros(a.ncols());
    for (n, &j) in idx.iter().enumerate() {
        out[j] = s[n];
    }
    out
}
