//! Newton polish for the exact cone. The cutting-plane active-set method converges on the
//! cone's optimum only linearly (each tangent plane halves the angular error), so once it has
//! identified which contacts sit on their cones, Newton's method on the KKT system of
//!
//! `min ||f||^2  s.t.  G f = -w,  ||ft_i|| - mu_i fn_i = 0 (contacts on the cone), l_j(f) = 0 (active limits)`
//!
//! converges quadratically. Its answer is accepted only if it is a KKT point of the whole
//! problem — non-negative multipliers, every other contact inside its cone and limits — which by
//! convexity makes it the global optimum; otherwise the cutting planes simply continue.
//!
//! The steps are taken in force space, where everything but equilibrium is per contact. The
//! Hessian of the Lagrangian, `2I + sum_i (lambda_i / rho_i) p_i p_i^T` (`p_i`: the tangential
//! direction orthogonal to the force), is block diagonal and inverted in closed form, and so is
//! the rows' Jacobian; each contact's unknowns are eliminated locally, leaving one system in the
//! equilibrium multipliers of the size of `G`'s rank (at most 6). The equilibrium rows are taken
//! in the reduction's basis, `V^T D G`, whose Gram matrix is diagonal, so contacts without rows
//! add nothing to that system: a step costs `O(n)`, whatever the grasp's size.

use super::cone_dual::perpendiculars;
use super::kkt::Kkt;
use super::outcome::Optimum;
use crate::friction::Kind;
use crate::geometry::layout::Layout;
use crate::linalg::{add_outer6_lower, axpy6, dot6, ldl, ldl_forward, ldl_solve, norm};
use crate::problem::{Constraint, Problem};

/// At most this many Newton steps; from a good start it needs three or four.
const MAX_STEPS: u32 = 8;

/// A multiplier above `-NEGATIVE * ||f||` counts as non-negative (round-off).
const NEGATIVE: f64 = 1e-12;

/// A contact with active cone planes whose force is below this fraction of `||f||` sits at its
/// cone's apex, where the cone is not smooth: it is held at zero force instead.
const APEX: f64 = 1e-6;

/// Rows per contact at most: its cone (or its components at the apex) and its limits.
const MAX_ROWS: usize = 4;

/// A contact's local vector, padded with zeros beyond its components.
type Local = [f64; 4];

fn dot4(a: &Local, b: &Local) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

/// One equality of the Newton system, of one contact.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Row {
    /// On the cone's smooth surface: `||ft|| - mu fn = 0`.
    Cone,
    /// Component `k` at the cone's apex: `f_k = 0`. The multipliers `nu` of every component
    /// must satisfy `-nu` in the dual cone, `mu ||nu_t|| <= -nu_n`.
    Apex(usize),
    /// An active normal-force limit.
    Limit(Kind),
}

/// A contact with rows, and the pieces of a step it contributes.
#[derive(Clone, Copy, Debug)]
struct ContactRows {
    contact: usize,
    /// The contact's first component in the force vector, and its number of components.
    offset: usize,
    width: usize,
    rows: usize,
    row: [Row; MAX_ROWS],
    lambda: [f64; MAX_ROWS],
    /// Row gradients and values at the current forces.
    a: [Local; MAX_ROWS],
    value: [f64; MAX_ROWS],
    /// Cone row: the tangential directions orthogonal to the force (`perps` of them: one for a
    /// hard contact, two for a soft finger), whose projector `P` makes the curvature term, and
    /// `rho = ||ft||`.
    perp: [Local; 2],
    perps: usize,
    rho: f64,
    /// Of a step: `H^{-1} = (I - kappa P) / 2`, `Y = H^{-1} J^T` (one column per row),
    /// the factor `L D L^T` of `T = J Y` (padded to `MAX_ROWS` with the identity, so every
    /// size runs the same unrolled code; `1 / D` on its diagonal), the columns `v_r` of
    /// `Y L^{-T}`, which make `M = H^{-1} - Y T^{-1} Y^T = H^{-1} - sum_r v_r v_r^T / D_r`, and
    /// `u = 2 M f_i + Y T^{-1} g`.
    kappa: f64,
    y: [Local; MAX_ROWS],
    t: [[f64; MAX_ROWS]; MAX_ROWS],
    v: [Local; MAX_ROWS],
    u: Local,
}

impl ContactRows {
    fn new(contact: usize, offset: usize, width: usize) -> Self {
        ContactRows {
            contact,
            offset,
            width,
            rows: 0,
            row: [Row::Cone; MAX_ROWS],
            lambda: [0.0; MAX_ROWS],
            a: [[0.0; 4]; MAX_ROWS],
            value: [0.0; MAX_ROWS],
            perp: [[0.0; 4]; 2],
            perps: 0,
            rho: f64::INFINITY,
            kappa: 0.0,
            y: [[0.0; 4]; MAX_ROWS],
            t: [[0.0; MAX_ROWS]; MAX_ROWS],
            v: [[0.0; 4]; MAX_ROWS],
            u: [0.0; 4],
        }
    }

    /// The contact's components in the force vector `f`, padded.
    fn local(&self, f: &[f64]) -> Local {
        let mut x = [0.0; 4];
        x[..self.width].copy_from_slice(&f[self.offset..self.offset + self.width]);
        x
    }

    /// Adds `row` if new; `false` if the contact has no room for it.
    fn add(&mut self, row: Row) -> bool {
        if self.row[..self.rows].contains(&row) {
            return true;
        }
        if self.rows == MAX_ROWS {
            return false;
        }
        self.row[self.rows] = row;
        self.rows += 1;
        true
    }

    /// Values and gradients of the rows at the contact's force `fi`; `None` on a cone row with
    /// no tangential force (the apex, where the cone is not smooth).
    fn linearise(&mut self, p: &Problem, fi: &Local) -> Option<f64> {
        let mut worst = 0.0f64;
        for r in 0..self.rows {
            let (a, value) = match self.row[r] {
                Row::Cone => {
                    let rho = (fi[1] * fi[1] + fi[2] * fi[2] + fi[3] * fi[3]).sqrt();
                    if rho.is_nan() || rho <= 0.0 {
                        return None;
                    }
                    let inv = 1.0 / rho;
                    let u = [fi[1] * inv, fi[2] * inv, fi[3] * inv];
                    let mu = p.friction_set(self.contact).mu;
                    let q = if self.width == 4 {
                        perpendiculars::<4>(&u)
                    } else {
                        perpendiculars::<3>(&u)
                    };
                    self.perps = self.width - 2;
                    self.perp = q.map(|q| [0.0, q[0], q[1], q[2]]);
                    self.rho = rho;
                    ([-mu, u[0], u[1], u[2]], rho - mu * fi[0])
                }
                Row::Apex(k) => {
                    let mut a = [0.0; 4];
                    a[k] = 1.0;
                    (a, fi[k])
                }
                Row::Limit(kind) => {
                    let (a, rhs) = p.row(self.contact, kind);
                    (a, dot4(&a, fi) - rhs)
                }
            };
            (self.a[r], self.value[r]) = (a, value);
            worst = worst.max(value.abs());
        }
        Some(worst)
    }

    /// `kappa = w / (2 + w)` of `H^{-1}`, `w = lambda / rho` of the cone row (Sherman–Morrison,
    /// `P` being a projector). A negative multiplier, a transient of the iteration, adds no
    /// curvature, keeping `H` definite; so does a step without curvature.
    fn kappa(&self, curvature: bool) -> f64 {
        let cone = self.row[..self.rows].iter().position(|&r| r == Row::Cone);
        let w = match cone {
            Some(r) if curvature => (self.lambda[r] / self.rho).max(0.0),
            _ => 0.0,
        };
        w / (2.0 + w)
    }

    /// `H^{-1} x`.
    fn inverse_hessian(&self, x: &Local) -> Local {
        let mut out = x.map(|c| 0.5 * c);
        for q in &self.perp[..self.perps] {
            let qx = 0.5 * self.kappa * dot4(q, x);
            for (o, qc) in out.iter_mut().zip(q) {
                *o -= qc * qx;
            }
        }
        out
    }

    /// `M x`.
    fn apply_m(&self, x: &Local) -> Local {
        let mut out = self.inverse_hessian(x);
        for (r, v) in self.v[..self.rows].iter().enumerate() {
            let vx = dot4(v, x) * self.t[r][r];
            for (o, vc) in out.iter_mut().zip(v) {
                *o -= vc * vx;
            }
        }
        out
    }

    /// Factors the contact's part of a step and sets `u`; `None` if its rows are dependent.
    /// `g` is the rows' values (Newton) or zero (least squares). Rows beyond `self.rows` have
    /// zero gradient and value, so they drop out.
    fn eliminate(&mut self, fi: &Local, newton: bool) -> Option<()> {
        self.kappa = self.kappa(newton);
        self.y = self.a.map(|a| self.inverse_hessian(&a));
        if self.rows == 1 {
            // The common case, one row: T is a number and L = 1.
            let t = dot4(&self.a[0], &self.y[0]);
            if t.is_nan() || t <= 0.0 {
                return None;
            }
            self.t[0][0] = 1.0 / t;
            self.v[0] = self.y[0];
            let tg = if newton { self.value[0] } else { 0.0 };
            let mf = self.apply_m(fi);
            self.u = std::array::from_fn(|c| 2.0 * mf[c] + self.v[0][c] * tg * self.t[0][0]);
            return Some(());
        }
        for r in 0..MAX_ROWS {
            for s in 0..MAX_ROWS {
                self.t[r][s] = if r >= self.rows && r == s {
                    1.0
                } else {
                    dot4(&self.a[r], &self.y[s])
                };
            }
        }
        if !ldl(&mut self.t) {
            return None;
        }
        for c in 0..4 {
            let mut z = self.y.map(|y| y[c]);
            ldl_forward(&self.t, &mut z);
            for (v, z) in self.v.iter_mut().zip(z) {
                v[c] = z;
            }
        }
        let mut tg = if newton { self.value } else { [0.0; MAX_ROWS] };
        ldl_forward(&self.t, &mut tg);
        let mf = self.apply_m(fi);
        self.u = std::array::from_fn(|c| {
            2.0 * mf[c] + (0..self.rows).map(|r| self.v[r][c] * tg[r] * self.t[r][r]).sum::<f64>()
        });
        Some(())
    }

    /// `G_i (M - I/2) G_i^T = -kappa/2 sum_q (G_i q)(G_i q)^T - sum_r (G_i v_r)(G_i v_r)^T / D_r`,
    /// added to `a` (`g`: the contact's columns).
    fn add_schur(&self, g: &[[f64; 6]], a: &mut [[f64; 6]; 6]) {
        let mut rank_one = |coef: f64, x: &Local| {
            let mut gx = [0.0; 6];
            for (xk, gk) in x.iter().zip(g) {
                axpy6(*xk, gk, &mut gx);
            }
            add_outer6_lower(coef, &gx, a);
        };
        if self.kappa > 0.0 {
            for q in &self.perp[..self.perps] {
                rank_one(-0.5 * self.kappa, q);
            }
        }
        for (r, v) in self.v[..self.rows].iter().enumerate() {
            rank_one(-self.t[r][r], v);
        }
    }

    /// New multipliers `T^{-1} (g - Y^T (2 f_i + G_i^T nu))` from the step's `x = 2 f_i + G_i^T nu`.
    fn multipliers(&mut self, x: &Local, newton: bool) {
        let g = if newton { self.value } else { [0.0; MAX_ROWS] };
        let mut l: [f64; MAX_ROWS] = std::array::from_fn(|r| g[r] - dot4(&self.y[r], x));
        if self.rows == 1 {
            l = [l[0] * self.t[0][0], 0.0, 0.0, 0.0];
        } else {
            ldl_solve(&self.t, &mut l);
        }
        self.lambda = l;
    }

    /// Multipliers of inequalities non-negative, at the apex in the dual cone, within `slack`.
    fn dual_feasible(&self, mu: f64, slack: f64) -> bool {
        let mut nu = [0.0; 4];
        let mut apex = false;
        for r in 0..self.rows {
            match self.row[r] {
                Row::Cone | Row::Limit(_) if self.lambda[r] < -slack => return false,
                Row::Apex(k) => {
                    nu[k] = self.lambda[r];
                    apex = true;
                }
                _ => {}
            }
        }
        !apex || mu * (nu[1] * nu[1] + nu[2] * nu[2] + nu[3] * nu[3]).sqrt() <= -nu[0] + slack
    }
}

/// When the polish stops: after `max_steps` Newton steps, or at a KKT residual below
/// `termination * ||f||`.
#[derive(Clone, Copy, Debug)]
struct Stop {
    max_steps: u32,
    termination: f64,
}

/// Buffers of the polish, sized once for `n` contacts.
#[derive(Clone, Debug)]
pub(crate) struct ConePolish {
    locals: Vec<ContactRows>,
    /// Multipliers of the equilibrium rows.
    nu: [f64; 6],
    /// The equilibrium rows' values `V^T D G f` at the start; steps keep them.
    balance: [f64; 6],
    /// The polished forces, valid after a successful polish.
    f: Vec<f64>,
    next: Vec<f64>,
    /// Sizes of the stationarity terms, per component.
    terms: Vec<f64>,
}

impl ConePolish {
    pub(crate) fn new(layout: &Layout) -> Self {
        let cols = layout.num_forces();
        ConePolish {
            locals: Vec::with_capacity(layout.num_contacts()),
            nu: [0.0; 6],
            balance: [0.0; 6],
            f: vec![0.0; cols],
            next: vec![0.0; cols],
            terms: vec![0.0; cols],
        }
    }

    /// Polishes the forces `f` of the active-set method, whose active constraints and
    /// multipliers are `active`, `u`, in at most `budget` steps, until the KKT residual is below
    /// `termination * ||f||` (one more quadratic step from the planes' own level would only reach
    /// round-off). `Ok` only for a verified optimum, then held in [`ConePolish::forces`]; else
    /// `Err` with the steps spent.
    pub(crate) fn polish(
        &mut self,
        p: &Problem,
        active: &[Constraint],
        u: &[f64],
        f: &[f64],
        budget: u32,
        termination: f64,
    ) -> Result<Optimum, u32> {
        let mut steps = 0;
        let stop = Stop {
            max_steps: budget.min(MAX_STEPS),
            termination,
        };
        self.iterate(p, active, u, f, stop, &mut steps).ok_or(steps)
    }

    /// The forces of the last successful polish.
    pub(crate) fn forces(&self) -> &[f64] {
        &self.f
    }

    fn iterate(
        &mut self,
        p: &Problem,
        active: &[Constraint],
        u: &[f64],
        f: &[f64],
        Stop { max_steps, termination }: Stop,
        steps: &mut u32,
    ) -> Option<Optimum> {
        self.gather(active, u, f)?;
        self.f.copy_from_slice(f);
        let (columns, _) = p.range_rows();
        self.balance = [0.0; 6];
        for (col, &fc) in columns.iter().zip(f) {
            axpy6(fc, col, &mut self.balance);
        }
        let mut best = f64::INFINITY;
        loop {
            let scale = norm(&self.f);
            let mut worst = 0.0f64;
            for l in self.locals.iter_mut() {
                let fi = l.local(&self.f);
                worst = worst.max(l.linearise(p, &fi)?);
            }
            if *steps == 0 {
                // The planes' multipliers belong to their polyhedral model: start from those
                // that best satisfy stationarity here, `min ||2f + G^T nu + J^T lambda||`.
                self.step(p, false)?;
            }
            let (stationarity, size) = self.stationarity(p);
            if worst <= termination * scale && stationarity <= termination * size {
                return self.verify(p, *steps, termination, scale);
            }
            // Quadratic convergence shrinks the residual at every step once it has set in; a
            // residual that grows after the first step means the start was outside that region.
            let residual = (worst / scale).max(stationarity / size);
            if *steps == max_steps || (*steps >= 2 && residual > best) {
                return None;
            }
            best = best.min(residual);
            self.step(p, true)?;
            *steps += 1;
        }
    }

    /// One `ContactRows` per contact with a positive multiplier on a cone plane or limit: its cone row
    /// (or one apex row per component when its force is negligible) and its limits.
    fn gather(&mut self, active: &[Constraint], u: &[f64], f: &[f64]) -> Option<()> {
        self.locals.clear();
        let scale = norm(f);
        for (c, _) in active.iter().zip(u).filter(|&(_, &uj)| uj > 0.0) {
            let i = c.contact;
            let l = match self.locals.iter().position(|l| l.contact == i) {
                Some(l) => l,
                None => {
                    self.locals.push(ContactRows::new(i, c.offset, c.width));
                    self.locals.len() - 1
                }
            };
            let fits = match c.kind {
                Kind::ConePlane { .. } if norm(&f[c.offset..c.offset + c.width]) <= APEX * scale => {
                    (0..c.width).all(|k| self.locals[l].add(Row::Apex(k)))
                }
                Kind::ConePlane { .. } => self.locals[l].add(Row::Cone),
                kind => self.locals[l].add(Row::Limit(kind)),
            };
            if !fits {
                return None;
            }
        }
        Some(())
    }

    /// `||2f + G^T nu + J^T lambda||` over all contacts: an upper bound of the reduced
    /// problem's stationarity residual `||N^T (2f + J^T lambda)||`, since `N^T G^T = 0`. Also
    /// returns the size of its terms, `|| |2f| + |G^T nu| + |J^T lambda| ||`: with large
    /// multipliers the sum cancels, and round-off sets a floor relative to that size.
    fn stationarity(&mut self, p: &Problem) -> (f64, f64) {
        let (columns, _) = p.range_rows();
        for (((x, t), col), &fc) in self.next.iter_mut().zip(&mut self.terms).zip(columns).zip(&self.f) {
            let gt = dot6(col, &self.nu);
            (*x, *t) = (2.0 * fc + gt, 2.0 * fc.abs() + gt.abs());
        }
        for l in &self.locals {
            for r in 0..l.rows {
                for k in 0..l.width {
                    let ja = l.lambda[r] * l.a[r][k];
                    self.next[l.offset + k] += ja;
                    self.terms[l.offset + k] += ja.abs();
                }
            }
        }
        (norm(&self.next), norm(&self.terms))
    }

    /// Solves the KKT system linearised at `self.f`: a Newton step (`newton`: forces and
    /// multipliers updated), or, without curvature and with zero targets, the least-squares
    /// multipliers (forces kept). `None` if a system is singular.
    ///
    /// With `A = sum_i G_i M_i G_i^T` and `u_i` from [`ContactRows::eliminate`] (`M_i = I/2`,
    /// `u_i = f_i` for contacts without rows): `A nu = -sum_i G_i u_i`,
    /// `df_i = -M_i G_i^T nu - u_i`; the sum over contacts without rows is
    /// `A = diag(sigma^2) / 2` plus corrections, and `sum_i G_i f_i` is the kept balance.
    fn step(&mut self, p: &Problem, newton: bool) -> Option<()> {
        let (columns, gram) = p.range_rows();
        let mut a = [[0.0; 6]; 6];
        let mut rhs = self.balance.map(|b| -b);
        for j in 0..6 {
            a[j][j] = if gram[j] > 0.0 { 0.5 * gram[j] } else { 1.0 };
        }
        for l in self.locals.iter_mut() {
            let fi = l.local(&self.f);
            l.eliminate(&fi, newton)?;
            let g = p.contact_columns(l.contact);
            l.add_schur(g, &mut a);
            for (k, gk) in g.iter().enumerate() {
                axpy6(fi[k] - l.u[k], gk, &mut rhs);
            }
        }
        if !ldl(&mut a) {
            return None;
        }
        ldl_solve(&a, &mut rhs);
        self.nu = rhs;
        // Contacts without rows: f_i = -G_i^T nu / 2; the others get their own update below.
        for (x, col) in self.next.iter_mut().zip(columns) {
            *x = -0.5 * dot6(col, &self.nu);
        }
        for l in self.locals.iter_mut() {
            let (o, fi) = (l.offset, l.local(&self.f));
            let gt: Local = std::array::from_fn(|k| {
                if k < l.width {
                    dot6(&columns[o + k], &self.nu)
                } else {
                    0.0
                }
            });
            let x: Local = std::array::from_fn(|k| 2.0 * fi[k] + gt[k]);
            l.multipliers(&x, newton);
            let mgt = l.apply_m(&gt);
            for k in 0..l.width {
                self.next[o + k] = fi[k] - mgt[k] - l.u[k];
            }
        }
        if newton {
            self.f.copy_from_slice(&self.next);
        }
        Some(())
    }

    /// Accepts a converged point only if it is a KKT point of the whole problem: multipliers of
    /// the right sign and every contact within `termination * scale` of its set. Its KKT residual
    /// is then measured in the reduced problem, with the rows' multipliers and values.
    fn verify(&mut self, p: &Problem, steps: u32, termination: f64, scale: f64) -> Option<Optimum> {
        let slack = NEGATIVE * scale;
        if !self
            .locals
            .iter()
            .all(|l| l.dual_feasible(p.friction_set(l.contact).mu, slack))
        {
            return None;
        }
        let scan = p.scan(&self.f);
        if scan.model_violation > termination * scale {
            return None;
        }
        let mut kkt = Kkt::paper();
        for (g, &fc) in self.next.iter_mut().zip(&self.f) {
            *g = 2.0 * fc;
        }
        for l in &self.locals {
            let (mut nu, mut values, mut apex) = ([0.0; 4], [0.0; 4], false);
            for r in 0..l.rows {
                match l.row[r] {
                    Row::Apex(k) => (nu[k], values[k], apex) = (l.lambda[r], l.value[r], true),
                    _ => kkt.row(l.lambda[r], l.value[r]),
                }
                for k in 0..l.width {
                    self.next[l.offset + k] += l.lambda[r] * l.a[r][k];
                }
            }
            if apex {
                kkt.apex(nu, p.friction_set(l.contact).mu, values);
            }
        }
        let (kkt, active) = kkt.residual(p.null_basis(), p.null_dim(), &self.next);
        Some(Optimum {
            steps,
            kkt,
            active,
            scan,
        })
    }
}
