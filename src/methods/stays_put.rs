//! The active-set method's start after the grasp or the limits changed, for an active set that
//! stays put: the least-norm forces with the equilibrium and the active rows as equalities,
//! `f = f_p + P A^T mu` with `P` the projector onto the null space of `G` (through the
//! reduction's orthogonal range rows, never the basis `N`) and `(A P A^T) mu = rhs - A f_p`,
//! a system of one row per active constraint. So a control tick whose contacts move skips the
//! null-space basis and the active set's factors, which it would otherwise rebuild. The result is
//! taken only when it is the optimum — multipliers non-negative, no constraint violated beyond
//! the method's termination — otherwise the method refactors and starts as before.

use crate::linalg::{axpy6, dot6};
use crate::problem::{Constraint, Problem, Scan};

/// Pivots of the Cholesky factor below this fraction of their diagonal entry count as singular:
/// the active rows are then (nearly) dependent in the null space, and the factored path, which
/// drops such rows, takes over.
const PIVOT: f64 = 1e-8;

/// Buffers for at most `cols` active rows.
#[derive(Clone, Debug)]
pub(crate) struct StaysPut {
    /// `A P A^T`, then its Cholesky factor (lower triangle, column-major, leading dimension `q`).
    m: Vec<f64>,
    /// The right-hand side, then `mu`.
    y: Vec<f64>,
    /// `A B^T`: each active row in the coordinates of the range rows `B`.
    ab: Vec<[f64; 6]>,
}

impl StaysPut {
    pub(crate) fn new(cols: usize) -> Self {
        StaysPut {
            m: vec![0.0; cols * cols],
            y: vec![0.0; cols],
            ab: vec![[0.0; 6]; cols],
        }
    }

    /// Writes the least-norm forces of the active set `active` (rows of the current friction
    /// sets) into `f` and, when they are the optimum, their multipliers into `u`, returning their
    /// scan; `None` otherwise (`f` then holds anything, `u` is untouched). `f_p` must be current.
    pub(crate) fn solve(
        &mut self,
        p: &Problem,
        active: &[Constraint],
        u: &mut [f64],
        f: &mut [f64],
        termination: f64,
    ) -> Option<Scan> {
        let q = active.len();
        if q > f.len() {
            return None;
        }
        let (columns, gram) = p.range_rows();
        let inv_gram = gram.map(|g| if g > 0.0 { 1.0 / g } else { 0.0 });
        self.assemble(p, active, &inv_gram);
        if !cholesky(&mut self.m[..q * q], q) {
            return None;
        }
        cholesky_solve(&self.m[..q * q], q, &mut self.y[..q]);
        let mu = &self.y[..q];
        // The multipliers of `1/2 ||f||^2 + u . (A f - rhs)` are `-mu`.
        if !mu.iter().all(|&m| m <= 0.0) {
            return None;
        }
        // f = f_p + A^T mu - B^T diag(1 / gram) (A B^T)^T mu.
        let mut v = [0.0; 6];
        for (ab, &m) in self.ab.iter().zip(mu) {
            axpy6(m, ab, &mut v);
        }
        let v: [f64; 6] = std::array::from_fn(|k| v[k] * inv_gram[k]);
        f.copy_from_slice(p.fp());
        for (fc, col) in f.iter_mut().zip(columns) {
            *fc -= dot6(col, &v);
        }
        for (c, &m) in active.iter().zip(mu) {
            c.add_to(m, f);
        }
        let scan = p.scan(f);
        // Also refuses a NaN.
        let held = scan.worst.value <= termination * scan.force_norm;
        if !held {
            return None;
        }
        for (uj, &m) in u.iter_mut().zip(mu) {
            *uj = -m;
        }
        Some(scan)
    }

    /// `A B^T`, the lower triangle of `A P A^T = A A^T - (A B^T) diag(1 / gram) (A B^T)^T`
    /// (`A A^T` couples only rows of one contact) and the right-hand side `rhs - A f_p`.
    fn assemble(&mut self, p: &Problem, active: &[Constraint], inv_gram: &[f64; 6]) {
        let q = active.len();
        let (columns, _) = p.range_rows();
        for (ab, c) in self.ab.iter_mut().zip(active) {
            *ab = [0.0; 6];
            for (&a, col) in c.a[..c.width].iter().zip(&columns[c.offset..c.offset + c.width]) {
                axpy6(a, col, ab);
            }
        }
        for (j, c) in active.iter().enumerate() {
            let scaled: [f64; 6] = std::array::from_fn(|k| self.ab[j][k] * inv_gram[k]);
            for (l, other) in active[..=j].iter().enumerate() {
                let mut s = -dot6(&scaled, &self.ab[l]);
                if other.contact == c.contact {
                    s += c.a[..c.width]
                        .iter()
                        .zip(&other.a[..c.width])
                        .map(|(x, y)| x * y)
                        .sum::<f64>();
                }
                self.m[j + q * l] = s;
            }
            self.y[j] = -c.value(p.fp());
        }
    }
}

/// In-place Cholesky factorisation `A = L L^T` of the `n x n` lower triangle of `a`
/// (column-major); `false` when a pivot falls below [`PIVOT`] times its diagonal entry.
fn cholesky(a: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let diag = a[j + n * j];
        let pivot = diag - (0..j).map(|k| a[j + n * k] * a[j + n * k]).sum::<f64>();
        // Also refuses a NaN.
        let positive = pivot > PIVOT * diag;
        if !positive {
            return false;
        }
        let l = pivot.sqrt();
        a[j + n * j] = l;
        for i in j + 1..n {
            let s: f64 = (0..j).map(|k| a[i + n * k] * a[j + n * k]).sum();
            a[i + n * j] = (a[i + n * j] - s) / l;
        }
    }
    true
}

/// Solves `L L^T x = b` in place with the factor from [`cholesky`].
fn cholesky_solve(l: &[f64], n: usize, x: &mut [f64]) {
    for j in 0..n {
        x[j] /= l[j + n * j];
        let (head, tail) = x.split_at_mut(j + 1);
        for (xi, &lij) in tail.iter_mut().zip(&l[j + 1 + n * j..n * (j + 1)]) {
            *xi -= lij * head[j];
        }
    }
    for j in (0..n).rev() {
        let s: f64 = (j + 1..n).map(|i| l[i + n * j] * x[i]).sum();
        x[j] = (x[j] - s) / l[j + n * j];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::reduction::tests::report_g;
    use crate::methods::active_set::ActiveSet;
    use crate::methods::cone_dual::tests::paper_problem;
    use crate::methods::exact_cone::tests::distance;
    use crate::report::Status;
    use crate::settings::FrictionModel;

    /// After the report's grasp is loaded again (its geometry "changed"), the stacked system
    /// gives the factored active set's optimum and multipliers, on both pyramids, with and
    /// without limits; for a wrench that changes the active set it gives nothing (a multiplier
    /// turns negative or a row is violated).
    #[test]
    fn the_stacked_system_gives_the_factored_optimum_or_nothing() {
        let w = [0.1, 0.2, -1.0, 0.05, -0.02, 0.03];
        for model in [FrictionModel::OuterPyramid, FrictionModel::InnerPyramid] {
            for (min, max) in [(0.0, f64::INFINITY), (0.2, 3.0)] {
                let mut p = paper_problem(model, &w, min, max);
                let mut a = ActiveSet::new(9);
                let mut f = vec![0.0; 9];
                p.update_null();
                assert_eq!(a.solve(&mut p, &mut f, 100).status, Status::Optimal);
                let (active, u) = a.active_and_multipliers();
                assert!(!active.is_empty());
                p.set_grasp_matrix(&report_g(), &[0.3; 3]).unwrap();
                p.update_particular();
                let mut stays = StaysPut::new(9);
                let (mut g, mut v) = (vec![0.0; 9], vec![0.0; active.len()]);
                let scan = stays.solve(&p, &active, &mut v, &mut g, 1e-13).expect("it stays put");
                let size = scan.force_norm;
                assert!(distance(&f, &g) <= 1e-12 * size, "{model:?} {min}: {f:?} vs {g:?}");
                assert!(
                    u.iter().zip(&v).all(|(x, y)| (x - y).abs() <= 1e-10 * (1.0 + x.abs())),
                    "{u:?} {v:?}"
                );

                p.set_wrench(&[1.0, -2.0, 5.0, -4.0, 1.0, 2.0]).unwrap();
                p.update_particular();
                assert!(
                    stays.solve(&p, &active, &mut v, &mut g, 1e-13).is_none(),
                    "{model:?} {min}"
                );
            }
        }
    }
}
