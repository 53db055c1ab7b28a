//! Method "exact": a dual active-set method of the Goldfarb–Idnani family for
//! `min 1/2 ||h||^2  s.t.  c_j^T h >= d_j` (the report's `R h + b <= 0` with `c_j = -R_j`,
//! `d_j = b_j`). It starts where the report starts, `h = 0` (`f = f_p`), adds the most violated
//! constraint one at a time while keeping the multipliers non-negative, and ends finitely at the
//! exact optimum or with a Farkas certificate of infeasibility.
//!
//! The Hessian is the identity, so the method needs only `Q R = C_A`, a QR factorisation of the
//! active constraint normals, updated by Givens rotations as constraints enter and leave. The
//! constraints are never formed as a matrix: they are found in force space (O(1) per contact)
//! and carried into h-space one row at a time.

use crate::friction::Kind;
use crate::linalg::{axpy, dot, givens, norm, rotate, two_columns};
use crate::problem::{Problem, Worst};
use crate::report::Status;

/// The method stops when no constraint is violated by more than this fraction of `||f||` (per
/// unit row norm): round-off level for pyramids.
const TERMINATION: f64 = 1e-13;

/// The same for the exact cone, whose tangent planes converge on the optimum: a violation `v`
/// leaves neighbouring planes `sqrt(8 v / mu)` apart in angle, so this keeps the active normals
/// well conditioned (`~1e5`) while staying far below the acceptance tolerance.
const CONE_TERMINATION: f64 = 1e-12;

/// A constraint whose normal has less than this fraction of its length outside the span of the
/// active normals counts as linearly dependent on them.
const DEPENDENT: f64 = 1e-12;

/// What a method returns besides the forces.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Outcome {
    pub status: Status,
    pub iterations: u32,
    /// Stationarity and complementarity part of the KKT residual (report's scaling).
    pub kkt: f64,
    pub active: u32,
}

enum Step {
    Added,
    Infeasible,
    Limit,
}

/// State of the exact method, kept between solves for warm starts.
#[derive(Clone, Debug)]
pub(crate) struct ActiveSet {
    cap: usize,
    d: usize,
    /// `Q` (`d x d`, leading dimension `d`).
    q: Vec<f64>,
    /// `R` (upper triangular, leading dimension `cap`).
    r: Vec<f64>,
    active: Vec<(usize, Kind)>,
    /// Multipliers of the active constraints (scaling of `1/2 ||h||^2`).
    u: Vec<f64>,
    h: Vec<f64>,
    np: Vec<f64>,
    dv: Vec<f64>,
    z: Vec<f64>,
    dir: Vec<f64>,
    g: Vec<f64>,
    factored: bool,
}

impl ActiveSet {
    pub(crate) fn new(cols: usize) -> Self {
        ActiveSet {
            cap: cols,
            d: 0,
            q: vec![0.0; cols * cols],
            r: vec![0.0; cols * cols],
            active: Vec::with_capacity(cols),
            u: Vec::with_capacity(cols),
            h: vec![0.0; cols],
            np: vec![0.0; cols],
            dv: vec![0.0; cols],
            z: vec![0.0; cols],
            dir: vec![0.0; cols],
            g: vec![0.0; cols],
            factored: false,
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

    pub(crate) fn solve(&mut self, p: &Problem, f: &mut [f64], max_iterations: u32) -> Outcome {
        if !self.factored || self.d != p.null_dim() {
            self.refactor(p);
        }
        let mut iterations = 0;
        self.warm_start(p, &mut iterations);
        p.force_from_h(&self.h, f);
        loop {
            let worst = p.worst(f);
            let termination = if p.friction.is_cone() {
                CONE_TERMINATION
            } else {
                TERMINATION
            };
            if worst.value <= termination * norm(f) {
                return self.finish(p, f, Status::Optimal, iterations);
            }
            if iterations >= max_iterations {
                return self.finish(p, f, Status::MaxIterations, iterations);
            }
            match self.add(p, f, worst, &mut iterations, max_iterations) {
                Step::Added => {}
                Step::Infeasible => {
                    let why = "no forces of the friction model balance the wrench (Farkas certificate)";
                    return self.finish(p, f, Status::Infeasible(why), iterations);
                }
                Step::Limit => return self.finish(p, f, Status::MaxIterations, iterations),
            }
        }
    }

    /// Loads `np = c = -N_i^T a` for a constraint and returns its norm.
    fn load_normal(&mut self, p: &Problem, contact: usize, kind: Kind) -> f64 {
        let (a, _) = p.row(contact, kind);
        p.row_in_h(contact, &a, -1.0, &mut self.np);
        norm(&self.np[..self.d])
    }

    /// `dv = Q^T np`; returns the norm of its part outside the active span.
    fn load_dv(&mut self, q: usize) -> f64 {
        let d = self.d;
        for k in 0..d {
            self.dv[k] = dot(&self.q[d * k..d * (k + 1)], &self.np[..d]);
        }
        norm(&self.dv[q..d])
    }

    /// Appends the constraint whose `dv` is loaded as column `q` of `R`, rotating `Q`.
    fn append(&mut self, q: usize) {
        let d = self.d;
        for k in (q + 1..d).rev() {
            let (c, s) = givens(self.dv[k - 1], self.dv[k]);
            self.dv[k - 1] = c * self.dv[k - 1] + s * self.dv[k];
            self.dv[k] = 0.0;
            let (a, b) = two_columns(&mut self.q, d, k - 1, k);
            rotate(c, s, a, b);
        }
        let cap = self.cap;
        self.r[cap * q..cap * q + q + 1].copy_from_slice(&self.dv[..q + 1]);
    }

    /// Removes active constraint `l`, restoring `R` to triangular form.
    fn remove(&mut self, l: usize) {
        let (cap, d, q) = (self.cap, self.d, self.active.len());
        self.active.remove(l);
        self.u.remove(l);
        for j in l..q - 1 {
            let (dst, src) = two_columns(&mut self.r, cap, j, j + 1);
            dst[..j + 2].copy_from_slice(&src[..j + 2]);
        }
        for k in l..q - 1 {
            let (c, s) = givens(self.r[k + cap * k], self.r[k + 1 + cap * k]);
            for j in k..q - 1 {
                let (x, y) = (self.r[k + cap * j], self.r[k + 1 + cap * j]);
                self.r[k + cap * j] = c * x + s * y;
                self.r[k + 1 + cap * j] = -s * x + c * y;
            }
            let (a, b) = two_columns(&mut self.q, d, k, k + 1);
            rotate(c, s, a, b);
        }
    }

    /// Solves `R x = dv[..q]` into `dir`.
    fn back_substitute(&mut self, q: usize) {
        let cap = self.cap;
        for i in (0..q).rev() {
            let s: f64 = (i + 1..q).map(|j| self.r[i + cap * j] * self.dir[j]).sum();
            self.dir[i] = (self.dv[i] - s) / self.r[i + cap * i];
        }
    }

    /// Rebuilds `Q R` from the labels of the active set (after a geometry change), dropping
    /// constraints that no longer exist or became dependent.
    fn refactor(&mut self, p: &Problem) {
        self.d = p.null_dim();
        let d = self.d;
        self.q[..d * d].fill(0.0);
        for k in 0..d {
            self.q[k * d + k] = 1.0;
        }
        let mut keep = 0;
        for j in 0..self.active.len() {
            let (i, kind) = self.active[j];
            if !p.exists(i, kind) {
                continue;
            }
            let len = self.load_normal(p, i, kind);
            if self.load_dv(keep) > DEPENDENT * len {
                self.append(keep);
                self.active[keep] = (i, kind);
                keep += 1;
            }
        }
        self.active.truncate(keep);
        self.u.clear();
        self.u.resize(keep, 0.0);
        self.factored = true;
    }

    /// Computes the optimum of the equality-constrained problem on the active set, dropping
    /// constraints with negative multipliers until the start is dual feasible (the method's
    /// invariant). With an unchanged active set this is two triangular solves.
    fn warm_start(&mut self, p: &Problem, iterations: &mut u32) {
        let (d, cap) = (self.d, self.cap);
        loop {
            let q = self.active.len();
            for j in 0..q {
                let (i, kind) = self.active[j];
                // d_j = a . fp_i - rhs, the report's b_j.
                self.dv[j] = p.value(i, kind, &p.fp);
            }
            for i in 0..q {
                let s: f64 = (0..i).map(|k| self.r[k + cap * i] * self.dv[k]).sum();
                self.dv[i] = (self.dv[i] - s) / self.r[i + cap * i];
            }
            self.back_substitute(q);
            let worst = (0..q).fold(None, |best: Option<usize>, j| match best {
                Some(b) if self.dir[b] <= self.dir[j] => Some(b),
                _ if self.dir[j] < 0.0 => Some(j),
                _ => best,
            });
            if let Some(l) = worst {
                self.remove(l);
                *iterations += 1;
                continue;
            }
            self.u.copy_from_slice(&self.dir[..q]);
            self.h[..d].fill(0.0);
            for k in 0..q {
                axpy(self.dv[k], &self.q[d * k..d * (k + 1)], &mut self.h[..d]);
            }
            return;
        }
    }

    /// Step 2 of the method: moves towards satisfying `worst`, dropping blocking constraints,
    /// until it can be added. Ends infeasible when it can be neither added nor approached.
    fn add(&mut self, p: &Problem, f: &mut [f64], worst: Worst, iterations: &mut u32, limit: u32) -> Step {
        let d = self.d;
        let len = self.load_normal(p, worst.contact, worst.kind);
        let mut u_new = 0.0;
        loop {
            let q = self.active.len();
            let outside = self.load_dv(q);
            self.z[..d].fill(0.0);
            for k in q..d {
                axpy(self.dv[k], &self.q[d * k..d * (k + 1)], &mut self.z[..d]);
            }
            self.back_substitute(q);
            let (t1, l) = (0..q)
                .filter(|&j| self.dir[j] > 0.0)
                .map(|j| (self.u[j] / self.dir[j], j))
                .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a });
            let slack = -p.value(worst.contact, worst.kind, f);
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
                axpy(t, &self.z[..d], &mut self.h[..d]);
                p.force_from_h(&self.h, f);
            }
            if t2 <= t1 {
                self.append(q);
                self.active.push((worst.contact, worst.kind));
                self.u.push(u_new);
                return Step::Added;
            }
            self.remove(l);
            if *iterations >= limit {
                return Step::Limit;
            }
        }
    }

    fn finish(&mut self, p: &Problem, f: &[f64], status: Status, iterations: u32) -> Outcome {
        // Stationarity h - sum u_j c_j = N^T (f - f_p + sum u_j a_j), in the report's scaling x2.
        let cols = p.cols();
        for c in 0..cols {
            self.g[c] = f[c] - p.fp[c];
        }
        let mut complementarity = 0.0f64;
        for (&(i, kind), &u) in self.active.iter().zip(&self.u) {
            let (a, _) = p.row(i, kind);
            axpy(u, &a, &mut self.g[3 * i..3 * i + 3]);
            complementarity = complementarity.max(2.0 * u * p.value(i, kind, f).abs());
        }
        p.project(&self.g[..cols], &mut self.z);
        let stationarity = 2.0 * self.z[..self.d].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let dual = self.u.iter().fold(0.0f64, |m, &u| m.max(-u));
        Outcome {
            status,
            iterations,
            kkt: stationarity.max(complementarity).max(2.0 * dual),
            active: self.u.iter().filter(|&&u| u > 0.0).count() as u32,
        }
    }
}
