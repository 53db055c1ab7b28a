//! Method "exact": a dual active-set method of the Goldfarb–Idnani family for
//! `min 1/2 ||h||^2  s.t.  c_j^T h >= d_j` (the paper's `R h + b <= 0` with `c_j = -R_j`,
//! `d_j = b_j`). It starts where the paper starts, `h = 0` (`f = f_p`), adds the most violated
//! constraint one at a time while keeping the multipliers non-negative, and ends finitely at the
//! exact optimum or with a Farkas certificate of infeasibility.
//!
//! The Hessian is the identity, so the method needs only `Q R = C_A`, a QR factorisation of the
//! active constraint normals, updated by Givens rotations as constraints enter and leave. It
//! keeps `B = N Q` instead of `Q`: the null-space basis rotated with the factorisation, in force
//! space. Then a constraint of contact `i` has coordinates `Q^T c = -B_i^T a` (three rows of `B`,
//! O(d)), the primal step `N z` is a combination of columns of `B` (O(n d)), and `h` is never
//! needed: the method works on the forces themselves, where the most violated constraint is
//! found in O(1) per contact.

use super::kkt::Kkt;
use super::outcome::Outcome;
use super::stays_put::StaysPut;
use super::warm_map::{Factors, WarmMap};
use crate::linalg::{
    axpy, column, givens, norm, reciprocal_diagonal, rotate, solve_upper, solve_upper_transposed, two_columns,
};
use crate::problem::{Constraint, Problem, Scan, Worst};
use crate::report::Status;

/// The method stops when no constraint is violated by more than this fraction of `||f||` (per
/// unit row norm): round-off level for pyramids.
const TERMINATION: f64 = 1e-13;

/// A constraint whose normal has less than this fraction of its length outside the span of the
/// active normals counts as linearly dependent on them.
const DEPENDENT: f64 = 1e-12;

/// The iterate between two steps of [`ActiveSet::run`], for its caller's look.
pub(crate) struct Iterate<'a> {
    /// The active constraints and their multipliers (scaling of `1/2 ||h||^2`).
    pub active: &'a [Constraint],
    pub multipliers: &'a [f64],
    /// The forces, which the caller may replace when it ends the solve.
    pub forces: &'a mut [f64],
    /// Their scan: the most violated constraint, violations, `||f||`.
    pub scan: Scan,
}

/// How adding one constraint ended.
enum Step {
    Added,
    Infeasible,
    IterationLimit,
}

/// State of the exact method, kept between solves for warm starts.
#[derive(Clone, Debug)]
pub(crate) struct ActiveSet {
    cols: usize,
    d: usize,
    /// `B = N Q` (`cols x d`, column-major).
    b: Vec<f64>,
    /// `R` (upper triangular, leading dimension `cols`).
    r: Vec<f64>,
    active: Vec<Constraint>,
    /// Multipliers of the active constraints (scaling of `1/2 ||h||^2`).
    u: Vec<f64>,
    /// `Q^T c` of the constraint being added, then scratch for triangular solves.
    dv: Vec<f64>,
    /// Reciprocals of `R`'s diagonal.
    inv: Vec<f64>,
    /// Primal step in force space, `N z`.
    zf: Vec<f64>,
    dir: Vec<f64>,
    g: Vec<f64>,
    /// The warm start for an active set that stays put,
    map: WarmMap,
    /// and for one that stays put while the grasp or the limits change.
    stays: StaysPut,
    factored: bool,
    /// The problem scale of the factorisation and of the active rows.
    scale: f64,
}

impl ActiveSet {
    pub(crate) fn new(cols: usize) -> Self {
        ActiveSet {
            cols,
            d: 0,
            b: vec![0.0; cols * cols],
            r: vec![0.0; cols * cols],
            active: Vec::with_capacity(cols),
            u: Vec::with_capacity(cols),
            dv: vec![0.0; cols],
            inv: vec![0.0; cols],
            zf: vec![0.0; cols],
            dir: vec![0.0; cols],
            g: vec![0.0; cols],
            map: WarmMap::new(cols),
            stays: StaysPut::new(cols),
            factored: false,
            scale: 1.0,
        }
    }

    /// Forget the active set: the next solve starts cold from `f = f_p`.
    pub(crate) fn reset(&mut self) {
        self.active.clear();
        self.u.clear();
        self.factored = false;
    }

    /// The geometry changed: keep the active constraints' labels, refactor before the next solve.
    pub(crate) fn invalidate(&mut self) {
        self.factored = false;
    }

    /// Solves the pyramid problem from the warm start: after a change of grasp or limits first
    /// as the same active set's optimum ([`StaysPut`]), then by the method in the null space.
    pub(crate) fn solve(&mut self, p: &mut Problem, f: &mut [f64], max_iterations: u32) -> Outcome {
        if !self.factored
            && !self.active.is_empty()
            && self.scale == p.scale()
            && let Some(outcome) = self.stay_put(p, f)
        {
            return outcome;
        }
        p.update_null();
        let mut iterations = 0;
        self.start(p, f, &mut iterations, max_iterations);
        self.run(p, f, TERMINATION, &mut iterations, max_iterations, |_, _| None)
    }

    /// Sets `f` to the warm start's optimum on its active set (refactored first if the grasp,
    /// the limits or the scale changed); `f_p` is computed only if the start needs it (an
    /// active set that stays put starts from its map of the wrench instead).
    pub(crate) fn start(&mut self, p: &mut Problem, f: &mut [f64], iterations: &mut u32, max_iterations: u32) {
        // The limits' right-hand sides of the active rows are kept at the scale they were added at.
        if !self.factored || self.d != p.null_dim() || self.scale != p.scale() {
            self.refactor(p);
        }
        p.update_pseudo_inverse();
        if !self.start_from_map(p, f) {
            p.update_particular();
            self.warm_start(p, f, iterations, max_iterations);
        }
    }

    /// Adds the most violated constraint until none is violated by more than `termination`
    /// `* ||f||`, from the iterate [`ActiveSet::start`] left in `f`. Before each step `look`
    /// sees the iterate and may end the solve with an outcome of its own (counting what it
    /// spent in `iterations`); the active set stays as it is either way.
    pub(crate) fn run(
        &mut self,
        p: &Problem,
        f: &mut [f64],
        termination: f64,
        iterations: &mut u32,
        max_iterations: u32,
        mut look: impl FnMut(Iterate<'_>, &mut u32) -> Option<Outcome>,
    ) -> Outcome {
        loop {
            let scan = p.scan(f);
            let (worst, size) = (scan.worst, scan.force_norm);
            if worst.value <= termination * size {
                return self.finish(f, Status::Optimal, *iterations).with_scan(scan);
            }
            if !size.is_finite() {
                // The arithmetic broke down; the next solve starts from scratch.
                let outcome = self.finish(f, Status::Numerical, *iterations);
                self.reset();
                return outcome;
            }
            let iterate = Iterate {
                active: &self.active,
                multipliers: &self.u,
                forces: &mut *f,
                scan,
            };
            if let Some(outcome) = look(iterate, iterations) {
                return outcome;
            }
            if *iterations >= max_iterations {
                return self.finish(f, Status::MaxIterations, *iterations).with_scan(scan);
            }
            match self.add(p, f, worst, iterations, max_iterations) {
                Step::Added => {}
                Step::Infeasible => {
                    let why = "no forces of the friction model balance the wrench (Farkas certificate)";
                    return self.finish(f, Status::Infeasible(why), *iterations);
                }
                Step::IterationLimit => return self.finish(f, Status::MaxIterations, *iterations),
            }
        }
    }

    /// `dv = Q^T c = -B_i^T a` for a constraint of contact `i`; returns `(||c||, ||dv[q..]||)`:
    /// the normal's length and its part outside the span of the `q` active normals.
    fn load_dv(&mut self, c: &Constraint, q: usize) -> (f64, f64) {
        for (j, dv) in self.dv[..self.d].iter_mut().enumerate() {
            *dv = -c.dot(column(&self.b, self.cols, j));
        }
        (norm(&self.dv[..self.d]), norm(&self.dv[q..self.d]))
    }

    /// Appends the constraint whose `dv` is loaded as column `q` of `R`, rotating `B`.
    fn append(&mut self, q: usize) {
        let cols = self.cols;
        for k in (q + 1..self.d).rev() {
            let (c, s) = givens(self.dv[k - 1], self.dv[k]);
            self.dv[k - 1] = c * self.dv[k - 1] + s * self.dv[k];
            self.dv[k] = 0.0;
            let (x, y) = two_columns(&mut self.b, cols, k - 1, k);
            rotate(c, s, x, y);
        }
        self.r[cols * q..cols * q + q + 1].copy_from_slice(&self.dv[..q + 1]);
    }

    /// Removes active constraint `l`, restoring `R` to triangular form.
    fn remove(&mut self, l: usize) {
        let (cols, q) = (self.cols, self.active.len());
        self.active.remove(l);
        self.u.remove(l);
        for j in l..q - 1 {
            let (dst, src) = two_columns(&mut self.r, cols, j, j + 1);
            dst[..j + 2].copy_from_slice(&src[..j + 2]);
        }
        for k in l..q - 1 {
            let (c, s) = givens(self.r[k + cols * k], self.r[k + 1 + cols * k]);
            for j in k..q - 1 {
                let (x, y) = (self.r[k + cols * j], self.r[k + 1 + cols * j]);
                self.r[k + cols * j] = c * x + s * y;
                self.r[k + 1 + cols * j] = -s * x + c * y;
            }
            let (x, y) = two_columns(&mut self.b, cols, k, k + 1);
            rotate(c, s, x, y);
        }
    }

    /// Solves `R x = dv[..q]` into `dir`.
    fn back_substitute(&mut self, q: usize) {
        reciprocal_diagonal(&self.r, self.cols, &mut self.inv[..q]);
        self.solve_r(q);
    }

    /// [`ActiveSet::back_substitute`] with the reciprocals of `R`'s diagonal already in `inv`.
    fn solve_r(&mut self, q: usize) {
        self.dir[..q].copy_from_slice(&self.dv[..q]);
        solve_upper(&self.r, self.cols, &self.inv[..q], &mut self.dir[..q]);
    }

    /// `f = f_p + sum_k y_k B[:, k]` over the first `q` columns, `y = dv[..q]`.
    fn forces_from_basis(&self, p: &Problem, q: usize, f: &mut [f64]) {
        f.copy_from_slice(p.fp());
        for k in 0..q {
            axpy(self.dv[k], column(&self.b, self.cols, k), f);
        }
    }

    /// Rebuilds `B`, `R` and the active rows from the labels of the active set (after a change
    /// of the geometry, the limits or the scale), dropping constraints that no longer exist or
    /// became dependent.
    fn refactor(&mut self, p: &Problem) {
        let (cols, d) = (self.cols, p.null_dim());
        self.d = d;
        self.scale = p.scale();
        self.map.invalidate();
        self.b[..cols * d].copy_from_slice(p.null_basis());
        let mut keep = 0;
        for j in 0..self.active.len() {
            let (i, kind) = (self.active[j].contact, self.active[j].kind);
            if !p.exists(i, kind) {
                continue;
            }
            let c = p.constraint(i, kind);
            let (len, outside) = self.load_dv(&c, keep);
            if outside > DEPENDENT * len {
                self.append(keep);
                self.active[keep] = c;
                keep += 1;
            }
        }
        self.active.truncate(keep);
        self.u.clear();
        self.u.resize(keep, 0.0);
        self.factored = true;
    }

    /// The optimum when the active set stays put across a change of grasp or limits: its rows
    /// taken from the current friction sets (the active set stays unfactored, so that a solve
    /// that needs the factors rebuilds them), the KKT residual measured through the range rows.
    fn stay_put(&mut self, p: &mut Problem, f: &mut [f64]) -> Option<Outcome> {
        for c in self.active.iter_mut() {
            if !p.exists(c.contact, c.kind) {
                return None;
            }
            *c = p.constraint(c.contact, c.kind);
        }
        p.update_particular();
        let scan = self.stays.solve(p, &self.active, &mut self.u, f, TERMINATION)?;
        let kkt = self.active_rows_kkt(f);
        let stationarity = p.null_part_norm(&mut self.g);
        Some(Outcome::measured(Status::Optimal, 0, kkt.with_stationarity(stationarity)).with_scan(scan))
    }

    /// The warm start from the map of an active set that stays put, when it is dual feasible.
    fn start_from_map(&mut self, p: &Problem, f: &mut [f64]) -> bool {
        let fact = Factors {
            cols: self.cols,
            r: &self.r,
            b: &self.b,
        };
        !self.active.is_empty() && self.map.start(p, fact, &self.active, &mut self.u, f)
    }

    /// Computes the optimum of the equality-constrained problem on the active set, dropping
    /// constraints with negative multipliers until the start is dual feasible (the method's
    /// invariant). Runs when the active set's map gave no dual-feasible start (a new active set,
    /// or one that must drop constraints); without drops this is two triangular solves.
    /// Each drop is an iteration; when `limit` leaves none for one, the warm start is given up
    /// for a cold one (`f = f_p`; any rotation of `B` still spans the null space).
    fn warm_start(&mut self, p: &Problem, f: &mut [f64], iterations: &mut u32, limit: u32) {
        loop {
            let q = self.active.len();
            for (dv, c) in self.dv.iter_mut().zip(&self.active) {
                // d_j = a . fp_i - rhs, the paper's b_j.
                *dv = c.value(p.fp());
            }
            // R^T y = d, then u = R^{-1} y.
            reciprocal_diagonal(&self.r, self.cols, &mut self.inv[..q]);
            solve_upper_transposed(&self.r, self.cols, &self.inv[..q], &mut self.dv[..q]);
            self.solve_r(q);
            if !self.dir[..q].iter().all(|u| u.is_finite()) {
                // Round-off left the kept factorisation singular (nearly parallel cone planes,
                // say): start cold.
                self.active.clear();
                self.u.clear();
                continue;
            }
            let most_negative = (0..q)
                .filter(|&j| self.dir[j] < 0.0)
                .min_by(|&a, &b| self.dir[a].total_cmp(&self.dir[b]));
            if let Some(l) = most_negative {
                if *iterations >= limit {
                    self.active.clear();
                    self.u.clear();
                } else {
                    self.remove(l);
                    *iterations += 1;
                }
                continue;
            }
            self.u.copy_from_slice(&self.dir[..q]);
            // h = Q_1 y, so f = f_p + N Q_1 y = f_p + B_1 y.
            self.forces_from_basis(p, q, f);
            return;
        }
    }

    /// Step 2 of the method: moves towards satisfying `worst`, dropping blocking constraints,
    /// until it can be added. Ends infeasible when it can be neither added nor approached.
    // Inlined into `run`, which runs it once per step (a call per step costs more than its
    // bookkeeping saves).
    #[inline(always)]
    fn add(&mut self, p: &Problem, f: &mut [f64], worst: Worst, iterations: &mut u32, limit: u32) -> Step {
        let cols = self.cols;
        let c = p.constraint(worst.contact, worst.kind);
        let mut u_new = 0.0;
        loop {
            let q = self.active.len();
            let (len, outside) = self.load_dv(&c, q);
            self.back_substitute(q);
            let (t1, l) = (0..q)
                .filter(|&j| self.dir[j] > 0.0)
                .map(|j| (self.u[j] / self.dir[j], j))
                .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a });
            let slack = -c.value(f);
            let t2 = if outside > DEPENDENT * len {
                (-slack / (outside * outside)).max(0.0)
            } else {
                f64::INFINITY
            };
            if t1.is_infinite() && t2.is_infinite() {
                return Step::Infeasible;
            }
            *iterations += 1;
            let t = t1.min(t2);
            for j in 0..q {
                self.u[j] -= t * self.dir[j];
            }
            u_new += t;
            if t2.is_finite() {
                // f += t N z, z = Q_2 dv_2.
                self.zf.fill(0.0);
                for k in q..self.d {
                    axpy(self.dv[k], column(&self.b, cols, k), &mut self.zf);
                }
                axpy(t, &self.zf, f);
            }
            if t2 <= t1 {
                self.append(q);
                self.active.push(c);
                self.u.push(u_new);
                return Step::Added;
            }
            self.remove(l);
            if *iterations >= limit {
                return Step::IterationLimit;
            }
        }
    }

    /// The active constraints and their multipliers.
    #[cfg(test)]
    pub(crate) fn active_and_multipliers(&self) -> (Vec<Constraint>, Vec<f64>) {
        (self.active.clone(), self.u.clone())
    }

    // Inlined for the same reason as `WarmMap::start`: it ends every solve.
    #[inline(always)]
    fn finish(&mut self, f: &[f64], status: Status, iterations: u32) -> Outcome {
        // Stationarity measured as ||N^T g|| since N^T f_p = 0 (f_p lies in the row space of G;
        // a start from the map has no f_p), through B = N Q: the same 2-norm, one contiguous dot
        // product per column.
        let kkt = self.active_rows_kkt(f);
        Outcome::measured(status, iterations, kkt.residual(&self.b, self.d, &self.g))
    }

    /// The active rows' part of the KKT residual at `f`, and the stationarity vector
    /// `g = f + sum u_j a_j` in force space, left in `self.g` to be measured in the null space.
    #[inline(always)]
    fn active_rows_kkt(&mut self, f: &[f64]) -> Kkt {
        let mut kkt = Kkt::half();
        self.g.copy_from_slice(f);
        for (c, &u) in self.active.iter().zip(&self.u) {
            c.add_to(u, &mut self.g);
            kkt.row(u, c.value(f));
        }
        kkt
    }
}
