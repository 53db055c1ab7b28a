//! Newton polish for the exact cone. The cutting-plane active-set method converges on the
//! cone's optimum only linearly (each tangent plane halves the angular error), so once it has
//! identified which contacts sit on their cones, Newton's method on the KKT system of
//!
//! `min ||h||^2  s.t.  ||ft_i(h)|| - mu_i fn_i(h) = 0 (contacts on the cone), l_j(h) = 0 (active limits)`
//!
//! converges quadratically. Its answer is accepted only if it is a KKT point of the whole
//! problem — non-negative multipliers, every other contact inside its cone and limits — which by
//! convexity makes it the global optimum; otherwise the cutting planes simply continue.
//!
//! The Hessian of the Lagrangian is `2I + sum_i (lambda_i / rho_i) p_i p_i^T` (the cone's
//! curvature is rank one: `p_i` is the tangential direction orthogonal to the force), a
//! low-rank update of `2I`: each step factors two matrices of the size of its row set, never one
//! of size `d`.

use crate::friction::Kind;
use crate::linalg::{axpy, cholesky, cholesky_solve, dot, norm, solve_lower, solve_lower_transposed};
use crate::problem::{Constraint, Problem, Scan};

/// At most this many Newton steps; from a good start it needs three or four.
const MAX_STEPS: u32 = 8;

/// Newton stops when the KKT residual is below this fraction of `||f||`: the cutting planes'
/// own termination level, so both paths end equally close to the cone. (One more quadratic
/// step from there would only reach round-off.)
const CONVERGED: f64 = crate::active_set::CONE_TERMINATION;

/// A multiplier above `-NEGATIVE * ||f||` counts as non-negative (round-off).
const NEGATIVE: f64 = 1e-12;

/// A contact with active cone planes whose force is below this fraction of `||f||` sits at its
/// cone's apex, where the cone is not smooth: it is held at zero force instead.
const APEX: f64 = 1e-6;

/// One equality of the Newton system.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Row {
    /// Contact on its cone's smooth surface: `||ft|| - mu fn = 0`.
    Cone(usize),
    /// Component `k` of a contact at its cone's apex: `f_ik = 0`. Its three multipliers `nu`
    /// must satisfy `-nu` in the dual cone, `mu ||nu_t|| <= -nu_n`.
    Apex(usize, usize),
    /// An active normal-force limit.
    Limit(usize, Kind),
}

/// What a successful polish reports.
pub(crate) struct Polished {
    pub steps: u32,
    pub kkt: f64,
    pub active: u32,
    /// The scan of the polished forces that verified them.
    pub scan: Scan,
}

/// Buffers of the polish, sized once for `cols = 3n` force components.
#[derive(Clone, Debug)]
pub(crate) struct ConeNewton {
    rows: Vec<Row>,
    /// Rows whose curvature enters the Hessian in the current step.
    curved: Vec<usize>,
    lambda: Vec<f64>,
    next: Vec<f64>,
    value: Vec<f64>,
    /// Constraint gradients in h-space, one column of length `d` per row.
    jac: Vec<f64>,
    /// `W = L^{-1} V^T J^T` of a step (`kv x k`, column-major).
    w: Vec<f64>,
    /// The cone's curvature direction of each row in h-space (zero for linear rows),
    curvature: Vec<f64>,
    /// and its weight `lambda / rho` is taken from `rho`, the row's tangential force.
    rho: Vec<f64>,
    /// `M = 2 D^{-1} + V^T V` of a step, then its Cholesky factor `L`.
    m: Vec<f64>,
    schur: Vec<f64>,
    h: Vec<f64>,
    /// `t = L^{-1} V^T h` of a step.
    t: Vec<f64>,
    scratch: Vec<f64>,
    /// The polished forces, valid after a successful polish.
    pub(crate) f: Vec<f64>,
}

impl ConeNewton {
    pub(crate) fn new(cols: usize) -> Self {
        ConeNewton {
            rows: Vec::with_capacity(cols),
            curved: Vec::with_capacity(cols),
            lambda: vec![0.0; cols],
            next: vec![0.0; cols],
            value: vec![0.0; cols],
            jac: vec![0.0; cols * cols],
            w: vec![0.0; cols * cols],
            curvature: vec![0.0; cols * cols],
            rho: vec![0.0; cols],
            m: vec![0.0; cols * cols],
            schur: vec![0.0; cols * cols],
            h: vec![0.0; cols],
            t: vec![0.0; cols],
            scratch: vec![0.0; cols],
            f: vec![0.0; cols],
        }
    }

    /// Polishes the forces `f` of the active-set method, whose active constraints and
    /// multipliers (scaling `1/2 ||h||^2`) are `active`, `u`, in at most `budget` steps. `Some`
    /// only for a verified optimum, then held in `self.f`.
    pub(crate) fn polish(
        &mut self,
        p: &Problem,
        active: &[Constraint],
        u: &[f64],
        f: &[f64],
        budget: u32,
    ) -> Option<Polished> {
        let max_steps = budget.min(MAX_STEPS);
        self.gather(active, u, f);
        for (s, (&fc, &pc)) in self.scratch.iter_mut().zip(f.iter().zip(&p.fp)) {
            *s = fc - pc;
        }
        p.project(&self.scratch, &mut self.h);
        for steps in 0..=max_steps {
            p.force_from_h(&self.h, &mut self.f);
            let scale = norm(&self.f);
            let worst_value = self.linearise(p)?;
            if steps == 0 {
                self.least_squares_multipliers(p.null_dim());
            }
            let residual = worst_value.max(self.stationarity(p.null_dim()));
            if residual <= CONVERGED * scale {
                return self.verify(p, steps, residual, scale);
            }
            if steps == max_steps || !self.step(p.null_dim()) {
                return None;
            }
        }
        None
    }

    /// One row per contact with a positive multiplier on its cone planes (multipliers summed),
    /// three per contact at its apex, one per active limit; multipliers in the report's scaling
    /// (`2u`, for the apex rows `sum 2u a`, the planes' combined force-space multiplier).
    fn gather(&mut self, active: &[Constraint], u: &[f64], f: &[f64]) {
        self.rows.clear();
        let scale = norm(f);
        for (c, &uj) in active.iter().zip(u) {
            if uj <= 0.0 {
                continue;
            }
            let i = c.contact;
            let at_apex = norm(&f[3 * i..3 * i + 3]) <= APEX * scale;
            match c.kind {
                Kind::ConePlane { .. } if at_apex => {
                    for (k, ak) in c.a.iter().enumerate() {
                        self.accumulate(Row::Apex(i, k), 2.0 * uj * ak);
                    }
                }
                Kind::ConePlane { .. } => self.accumulate(Row::Cone(i), 2.0 * uj),
                other => self.accumulate(Row::Limit(i, other), 2.0 * uj),
            }
        }
    }

    /// Adds `lambda` to the multiplier of `row`, creating the row if new.
    fn accumulate(&mut self, row: Row, lambda: f64) {
        match self.rows.iter().position(|&r| r == row) {
            Some(r) => self.lambda[r] += lambda,
            None => {
                self.lambda[self.rows.len()] = lambda;
                self.rows.push(row);
            }
        }
    }

    /// Values, h-space gradients and curvature directions of the rows at `self.f`; returns the
    /// largest `|value|`, or `None` at a cone's apex.
    fn linearise(&mut self, p: &Problem) -> Option<f64> {
        let d = p.null_dim();
        let nt = p.nt();
        let mut worst = 0.0f64;
        for (r, &row) in self.rows.iter().enumerate() {
            let (i, a, value, perp) = match row {
                Row::Cone(i) => {
                    let fi = &self.f[3 * i..3 * i + 3];
                    let rho = (fi[1] * fi[1] + fi[2] * fi[2]).sqrt();
                    if rho.is_nan() || rho <= 0.0 {
                        return None;
                    }
                    let (c, s) = (fi[1] / rho, fi[2] / rho);
                    let mu = p.limits[i].mu;
                    (i, [-mu, c, s], rho - mu * fi[0], Some(([0.0, -s, c], rho)))
                }
                Row::Apex(i, k) => {
                    let mut a = [0.0; 3];
                    a[k] = 1.0;
                    (i, a, self.f[3 * i + k], None)
                }
                Row::Limit(i, kind) => {
                    let (a, _) = p.row(i, kind);
                    (i, a, p.value(i, kind, &self.f), None)
                }
            };
            self.value[r] = value;
            worst = worst.max(value.abs());
            combine(nt, d, i, &a, &mut self.jac[d * r..d * (r + 1)]);
            let col = &mut self.curvature[d * r..d * (r + 1)];
            match perp {
                Some((v, rho)) => {
                    combine(nt, d, i, &v, col);
                    self.rho[r] = rho;
                }
                None => {
                    col.fill(0.0);
                    self.rho[r] = f64::INFINITY;
                }
            }
        }
        Some(worst)
    }

    /// `||2h + J^T lambda||`.
    fn stationarity(&mut self, d: usize) -> f64 {
        for (s, &h) in self.scratch[..d].iter_mut().zip(&self.h) {
            *s = 2.0 * h;
        }
        for (r, &l) in self.lambda[..self.rows.len()].iter().enumerate() {
            axpy(l, &self.jac[d * r..d * (r + 1)], &mut self.scratch[..d]);
        }
        norm(&self.scratch[..d])
    }

    /// The multipliers that best satisfy stationarity at the start, `min ||2h + J^T lambda||`:
    /// the cutting planes' multipliers belong to their polyhedral model, and a poor start costs
    /// Newton steps. Kept as gathered if the rows are numerically dependent.
    fn least_squares_multipliers(&mut self, d: usize) {
        let k = self.rows.len();
        let schur = &mut self.schur[..k * k];
        for a in 0..k {
            let ja = &self.jac[d * a..d * (a + 1)];
            for b in 0..=a {
                schur[a + k * b] = dot(ja, &self.jac[d * b..d * (b + 1)]);
            }
            self.next[a] = -2.0 * dot(ja, &self.h[..d]);
        }
        if cholesky(schur, k) {
            cholesky_solve(schur, k, &mut self.next[..k]);
            self.lambda[..k].copy_from_slice(&self.next[..k]);
        }
    }

    /// One Newton step: `H dh + J^T lambda' = -2h`, `J dh = -g`, through the Schur complement
    /// `S = J H^{-1} J^T`. The Hessian is `H = 2I + V D V^T` (`V`: the curvature directions of
    /// the rows with a positive weight `D = lambda / rho`; a negative multiplier, a transient of
    /// the iteration, contributes none), so `H^{-1} = (I - V M^{-1} V^T) / 2` with
    /// `M = 2 D^{-1} + V^T V` (Woodbury): with `L L^T = M`, `W = L^{-1} V^T J^T`,
    /// `t = L^{-1} V^T h`, it takes `S = (J J^T - W^T W) / 2`, `S lambda' = g - J h + W^T t`, and
    /// `h' = V L^{-T} (t + W lambda' / 2) - J^T lambda' / 2`. Only Gram products of the `k` rows
    /// (`O(k^2 d)`) and `k x k` factorisations: no `d x d` matrix, whatever the grasp's size.
    fn step(&mut self, d: usize) -> bool {
        let k = self.rows.len();
        self.curved.clear();
        for r in 0..k {
            let weight = self.lambda[r] / self.rho[r];
            if weight > 0.0 {
                self.curved.push(r);
            }
        }
        let kv = self.curved.len();
        let m = &mut self.m[..kv * kv];
        for (a, &ra) in self.curved.iter().enumerate() {
            let va = column(&self.curvature, d, ra);
            for (b, &rb) in self.curved.iter().enumerate().take(a + 1) {
                m[a + kv * b] = dot(va, column(&self.curvature, d, rb));
            }
            m[a + kv * a] += 2.0 * self.rho[ra] / self.lambda[ra];
            self.t[a] = dot(va, &self.h[..d]);
            for r in 0..k {
                self.w[a + kv * r] = dot(va, column(&self.jac, d, r));
            }
        }
        if !cholesky(m, kv) {
            return false;
        }
        solve_lower(m, kv, &mut self.t);
        for r in 0..k {
            solve_lower(m, kv, &mut self.w[kv * r..kv * (r + 1)]);
        }
        let schur = &mut self.schur[..k * k];
        for a in 0..k {
            let ja = column(&self.jac, d, a);
            let wa = &self.w[kv * a..kv * (a + 1)];
            for b in 0..=a {
                schur[a + k * b] = 0.5 * (dot(ja, column(&self.jac, d, b)) - dot(wa, &self.w[kv * b..kv * (b + 1)]));
            }
            self.next[a] = self.value[a] - dot(ja, &self.h[..d]) + dot(wa, &self.t[..kv]);
        }
        if !cholesky(schur, k) {
            return false;
        }
        cholesky_solve(schur, k, &mut self.next[..k]);
        let c = &mut self.scratch[..kv];
        c.copy_from_slice(&self.t[..kv]);
        for r in 0..k {
            axpy(0.5 * self.next[r], &self.w[kv * r..kv * (r + 1)], c);
        }
        solve_lower_transposed(m, kv, c);
        self.h[..d].fill(0.0);
        for (&ca, &ra) in c.iter().zip(&self.curved) {
            axpy(ca, column(&self.curvature, d, ra), &mut self.h[..d]);
        }
        for r in 0..k {
            axpy(-0.5 * self.next[r], column(&self.jac, d, r), &mut self.h[..d]);
        }
        self.lambda[..k].copy_from_slice(&self.next[..k]);
        true
    }

    /// Multipliers of inequalities non-negative, those of apex contacts in the dual cone, within
    /// `slack`.
    fn dual_feasible(&self, p: &Problem, slack: f64) -> bool {
        self.rows
            .iter()
            .zip(&self.lambda)
            .enumerate()
            .all(|(r, (&row, &l))| match row {
                Row::Cone(_) | Row::Limit(..) => l >= -slack,
                Row::Apex(i, 0) => {
                    let nu = &self.lambda[r..r + 3];
                    debug_assert!(self.rows[r + 2] == Row::Apex(i, 2));
                    let mu = p.limits[i].mu;
                    mu * (nu[1] * nu[1] + nu[2] * nu[2]).sqrt() <= -nu[0] + slack
                }
                Row::Apex(..) => true,
            })
    }

    /// Accepts a converged point only if it is a KKT point of the whole problem.
    fn verify(&self, p: &Problem, steps: u32, residual: f64, scale: f64) -> Option<Polished> {
        let k = self.rows.len();
        if !self.dual_feasible(p, NEGATIVE * scale) {
            return None;
        }
        let scan = p.scan(&self.f);
        if scan.model_violation > crate::active_set::CONE_TERMINATION * scale {
            return None;
        }
        let complementarity = (0..k)
            .map(|r| (self.lambda[r] * self.value[r]).abs())
            .fold(0.0, f64::max);
        Some(Polished {
            steps,
            kkt: residual.max(complementarity),
            active: self.lambda[..k].iter().filter(|&&l| l > 0.0).count() as u32,
            scan,
        })
    }
}

/// Column `r` of a matrix with `d` rows.
fn column(m: &[f64], d: usize, r: usize) -> &[f64] {
    &m[d * r..d * (r + 1)]
}

/// `out = N_i^T a`: a force-space row of contact `i` carried into h-space.
fn combine(nt: &[f64], d: usize, i: usize, a: &[f64; 3], out: &mut [f64]) {
    out.fill(0.0);
    for (k, &ak) in a.iter().enumerate() {
        let c = 3 * i + k;
        axpy(ak, &nt[d * c..d * (c + 1)], out);
    }
}
