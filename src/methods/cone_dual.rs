//! Method "exact" on the exact cone, first attempt: semismooth Newton on the dual of
//!
//! `min 1/2 ||f||^2  s.t.  G f = -w,  f_i in K_i`
//!
//! (`K_i`: contact `i`'s Coulomb cone cut by its normal-force limits). For multipliers `z` of
//! the equilibrium rows (taken in the reduction's basis, `B f = t` with `B = V^T D G`, whose Gram
//! matrix is `diag(sigma^2)`), the Lagrangian's minimiser is a projection per contact,
//! `f_i(z) = P_{K_i}(B_i^T z)`, in closed form ([`project_onto_cone`]). The dual function
//! `theta(z) = z . t - 1/2 ||f(z)||^2` is concave and continuously differentiable with gradient
//! `t - B f(z)`, the equilibrium residual. So the method searches only the (at most 6)
//! equilibrium multipliers; every iterate's forces lie in their friction sets and satisfy
//! stationarity by construction, and the iteration only drives the equilibrium residual to zero.
//! Its generalised Hessian is `sum_i B_i J_i B_i^T`, `J_i` the projection's Jacobian (identity
//! inside the cone, zero at the apex, rank two on the surface), assembled in `O(n)` as
//! `diag(sigma^2)` minus low-rank corrections of the contacts on the boundary. Damped
//! (Levenberg–Marquardt) Newton steps accepted on `theta`'s gain converge quadratically at the
//! end; from `f = f_p` (`z = t / sigma^2`) they need a handful of steps.
//!
//! A contact held on one row (its cone's tangent plane, or a normal-force limit) leaves the
//! Hessian that row's direction as free, which holds only up to the plane: a step that drives the
//! contact across it (into its cone, or across a narrow cone to the far side) is taken with the
//! piecewise model in which the contact's force follows `v` along the row beyond the plane, for
//! the first plane the step reaches: a rank-one change of the same factorisation
//! ([`ConeDual::cross`]), which spares the rejected trials that such steps would cost.
//!
//! A dual that grows without bound means the wrench cannot be held; this method does not try to
//! prove it. When it does not converge within its step limit (infeasible wrenches, degenerate
//! grasps) the cutting-plane active-set method takes over from scratch and settles the case with
//! its Farkas certificate.
//!
//! The Newton iteration ([`DualNewton`]) knows the friction sets only through [`Projections`]:
//! each contact's projection with its piece, the curvature the piece loses, its multipliers. The
//! cone's are [`RoundCones`] here; the pyramids' are in [`super::pyramid_dual`].

use super::kkt::Kkt;
use super::outcome::Optimum;
use crate::friction::{Friction, FrictionSet, Kind, Piece, project_onto_cone};
use crate::geometry::layout::Layout;
use crate::linalg::{add_outer6_lower, axpy, axpy6, dot6, ldl, ldl_solve, sub_packed_lower};
use crate::problem::Problem;

/// Newton steps at most: well above what converging solves take from `f_p` (a handful), so a
/// solve that needs more is one whose dual stalls, and the cutting planes finish it.
const MAX_STEPS: u32 = 20;

/// Increases of the damping at most per Newton step (each by `LM_UP`, after one or two rejected
/// trials).
const BACKTRACKS: u32 = 12;

/// Converged when the equilibrium residual (in units of force, `||(B f - t) / sigma||`) is below
/// this fraction of `||f||`: below the cutting planes' 1e-12 for the same grasp, and one
/// quadratic step above round-off.
const CONVERGED: f64 = 1e-13;

/// The Hessian gets `REGULARISATION diag(sigma^2)` added: it is singular when the contacts off
/// their cones' boundaries cannot move every equilibrium row (all at the apex, say), and a
/// Newton step must still be defined there; far below any curvature that matters.
const REGULARISATION: f64 = 1e-12;

/// Abandoned when `WINDOW` steps have not halved the relative residual: the dual of a wrench no
/// grasp can hold grows without bound while the residual levels off, whereas converging solves
/// halve it faster; a shorter window would abandon feasible solves still in their global phase.
const STALLED: f64 = 0.5;
const WINDOW: usize = 5;

/// Levenberg–Marquardt damping per unit relative residual (see [`ConeDual::step`]): its start,
/// bounds and factors. The start is light (a Newton step from `f_p` is usually good), and the
/// step count changes little for starts within a factor of three of it.
const LM_START: f64 = 0.01;
const LM_MIN: f64 = 1e-6;
const LM_MAX: f64 = 1e12;
const LM_UP: f64 = 4.0;
const LM_DOWN: f64 = 3.0;

/// Sufficient gain of `theta`, as a fraction of the model's prediction, for a step to be
/// accepted.
const ARMIJO: f64 = 1e-4;

/// Largest divisor `1 + scale x . (M + damping D)^{-1} x` for which a crossing's step is the
/// rank-one update of the first (see [`ConeDual::cross`]): the term the update subtracts is
/// about that many times the step it leaves, so about six digits of the step are lost at most
/// (a Newton step needs far fewer); beyond, the changed matrix is factored.
const CANCELLATION: f64 = 1e6;

/// A step's crossing of one contact's plane (see [`ConeDual::cross`]): the row's multiplier
/// `lambda` now, its change `change` over the whole step, and the row's `scale`.
#[derive(Clone, Copy, Debug)]
struct Crossing {
    lambda: f64,
    change: f64,
    scale: f64,
}

/// The Newton step's model of `theta`'s gain along the step, `alpha dz`.
#[derive(Clone, Copy, Debug)]
struct Model {
    slope: f64,
    /// `dz . M dz` (undamped, without the crossing's curvature).
    curvature: f64,
    crossing: Option<Crossing>,
}

impl Model {
    /// The model of the step `dz` that solves `(M + damping D + scale x x^T) dz = r - lambda x`
    /// for a crossing, `(M + damping D) dz = r` without; `D = diag(sigma^2)` (`gram`). Its
    /// curvature `dz . M dz` follows from that equation.
    fn new(r: &[f64; 6], dz: &[f64; 6], damping: f64, gram: &[f64; 6], crossing: Option<Crossing>) -> Self {
        let slope = dot6(r, dz);
        let damped = damping * (0..6).map(|j| gram[j] * dz[j] * dz[j]).sum::<f64>();
        // `scale (x . dz)^2 + lambda x . dz`, with `scale x . dz = change`.
        let beyond = crossing.map_or(0.0, |c| c.change * (c.lambda + c.change) / c.scale);
        Model {
            slope,
            curvature: slope - damped - beyond,
            crossing,
        }
    }

    /// The gain at `alpha dz`: the quadratic model, less the crossing contact's curvature beyond
    /// its plane, `min(0, lambda')^2 / (2 scale)`.
    fn gain(&self, alpha: f64) -> f64 {
        let beyond = self.crossing.map_or(0.0, |c| {
            let after = (c.lambda + alpha * c.change).min(0.0);
            0.5 * after * after / c.scale
        });
        alpha * self.slope - 0.5 * alpha * alpha * self.curvature - beyond
    }
}

/// The dual at one `z`.
#[derive(Clone, Copy, Debug)]
struct Point {
    z: [f64; 6],
    theta: f64,
    /// Gradient `t - B f(z)`.
    r: [f64; 6],
    /// `||r / sigma||`.
    residual: f64,
    /// `||f(z)||`.
    size: f64,
}

/// What the dual Newton method needs of a friction model: each contact's force as the projection
/// of `v_i = B_i^T z` onto its set, with the piece of the set it lands on; the curvature that
/// piece takes from the Hessian; the multipliers it gives the KKT residual.
pub(crate) trait Projections {
    /// Where one contact's projection lands, with its multipliers.
    type Piece: Copy + std::fmt::Debug;
    /// The piece every contact starts on.
    const INSIDE: Self::Piece;
    /// Planes per contact: rows of a piece whose release the step may model (see
    /// [`DualNewton::cross`]).
    const PLANES: usize;

    /// Each contact's force `f_i = P(B_i^T z)` into `f` and its piece into `pieces`, its term
    /// `-B_i f_i` added to `r`; returns `||f||^2`. `pieces` holds, on entry, pieces of a point
    /// evaluated before in the same solve (or [`Projections::INSIDE`]), which a projection may
    /// start from.
    fn project(p: &Problem, z: &[f64; 6], f: &mut [f64], pieces: &mut [Self::Piece], r: &mut [f64; 6]) -> f64;

    /// Subtracts `B_i (I - J_i) B_i^T` from `m`'s lower triangle for each contact on its set's boundary (`J_i`
    /// the projection's Jacobian), and sets each contact's [`Projections::PLANES`] planes (in
    /// contact order): rows the piece holds it on, which a step may release.
    fn lose_curvature(p: &Problem, pieces: &[Self::Piece], planes: &mut [Option<Plane>], m: &mut [[f64; 6]; 6]);

    /// Adds each contact's active rows times their multipliers (of `1/2 ||f||^2`) to `g`, and
    /// their complementarity and signs at the forces `f` to `kkt`.
    fn multipliers(p: &Problem, pieces: &[Self::Piece], f: &[f64], g: &mut [f64], kkt: &mut Kkt);

    /// Whether two pieces are the same piece of a contact's set.
    fn same_piece(a: &Self::Piece, b: &Self::Piece) -> bool;

    /// The piece of `alpha v` for `alpha > 0`, given that of `v`, on a set without normal-force
    /// limits (a cone, onto which the projection is positively homogeneous): its multipliers
    /// scale with `alpha`.
    fn scale(piece: &mut Self::Piece, alpha: f64);
}

/// The dual Newton method on the exact cone.
pub(crate) type ConeDual = DualNewton<RoundCones>;

/// State of the method, sized once for `n` contacts.
#[derive(Clone, Debug)]
pub(crate) struct DualNewton<S: Projections> {
    /// The last solve's multipliers, and the problem scale they belong to, if it converged.
    warm: Option<([f64; 6], f64)>,
    /// Whether the grasp changed since: the multipliers then start from [`DualNewton::unprojected`].
    moved: bool,
    /// `B^T z` of the warm multipliers on the grasp before the change, in the contacts' own
    /// frames: the point each contact's force is the projection of, which contacts that move with
    /// their frames keep.
    unprojected: Vec<f64>,
    target: [f64; 6],
    /// `1 / sigma^2` on the range rows, 0 outside.
    inv_gram: [f64; 6],
    /// Levenberg–Marquardt factor of the current solve.
    lm: f64,
    /// Forces and projection pieces at the current point, and at a trial point.
    f: Vec<f64>,
    pieces: Vec<S::Piece>,
    trial_f: Vec<f64>,
    trial_pieces: Vec<S::Piece>,
    /// Per contact, [`Projections::PLANES`] rows its piece at the current point holds it on, if
    /// any (set with the Hessian).
    planes: Vec<Option<Plane>>,
}

/// A row a contact's piece holds it on (the cone's tangent plane on the surface, a normal-force
/// limit, a pyramid's face): `x = B_i q` and `scale = 1 / ||q||^2`, `q` the part of the row's
/// normal `a` orthogonal to the piece's other rows' normals (`a` itself when it is the only row),
/// so that the row's multiplier after a step `dz` is `lambda + scale x . dz` to first order, and
/// `lambda` now; releasing the row gives back the curvature `scale x x^T`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Plane {
    pub x: [f64; 6],
    pub scale: f64,
    pub lambda: f64,
}

impl Plane {
    /// The row's linearised multiplier after the step `dz`.
    fn after(&self, dz: &[f64; 6]) -> f64 {
        self.lambda + self.scale * dot6(&self.x, dz)
    }
}

impl<S: Projections> DualNewton<S> {
    /// State for contacts laid out as `layout`.
    pub(crate) fn new(layout: &Layout) -> Self {
        let (n, cols) = (layout.num_contacts(), layout.num_forces());
        DualNewton {
            warm: None,
            moved: false,
            unprojected: vec![0.0; cols],
            target: [0.0; 6],
            inv_gram: [0.0; 6],
            lm: LM_START,
            f: vec![0.0; cols],
            pieces: vec![S::INSIDE; n],
            trial_f: vec![0.0; cols],
            trial_pieces: vec![S::INSIDE; n],
            planes: vec![None; n * S::PLANES],
        }
    }

    /// Forget the warm start.
    pub(crate) fn reset(&mut self) {
        self.warm = None;
    }

    /// The grasp is about to change: keeps the warm multipliers' unprojected forces on it (on
    /// the grasp they belong to: after a first change without a solve, those are kept).
    pub(crate) fn before_change(&mut self, p: &Problem) {
        if self.moved {
            return;
        }
        if let Some((z, _)) = self.warm {
            let (columns, _) = p.range_rows();
            for (v, col) in self.unprojected.iter_mut().zip(columns) {
                *v = dot6(col, &z);
            }
        }
    }

    /// The grasp changed: the next solve starts from the multipliers of the new rows that come
    /// closest to the unprojected forces kept by [`DualNewton::before_change`]
    /// (`z = (B B^T)^-1 B v`), so that a start follows contacts that move and turn with their
    /// frames.
    pub(crate) fn invalidate(&mut self) {
        self.moved = true;
    }

    /// The warm start's multipliers on the current grasp.
    fn warm_multipliers(&mut self, p: &Problem, z: [f64; 6]) -> [f64; 6] {
        if !std::mem::take(&mut self.moved) {
            return z;
        }
        let (columns, _) = p.range_rows();
        let mut y = [0.0; 6];
        for (col, &v) in columns.iter().zip(&self.unprojected) {
            axpy6(v, col, &mut y);
        }
        std::array::from_fn(|j| y[j] * self.inv_gram[j])
    }

    /// Whether the next solve starts from a previous one's multipliers (of the problem's scale).
    pub(crate) fn is_warm(&self, p: &Problem) -> bool {
        matches!(self.warm, Some((_, scale)) if scale == p.scale())
    }

    /// The next solve starts at the multipliers `z` (on the current grasp), as a cold one would
    /// from there (see [`DualNewton::forget_pieces`]).
    pub(crate) fn start_at(&mut self, p: &Problem, z: [f64; 6]) {
        (self.warm, self.moved) = (Some((z, p.scale())), false);
        self.forget_pieces();
    }

    /// Every contact back on [`Projections::INSIDE`]: the pieces a projection may start from
    /// ([`Projections::project`]) then owe nothing to earlier solves, so that a solver that
    /// starts cold computes what a new one does, bit for bit.
    fn forget_pieces(&mut self) {
        self.pieces.fill(S::INSIDE);
        self.trial_pieces.fill(S::INSIDE);
    }

    /// The forces of the last converged solve.
    pub(crate) fn forces(&self) -> &[f64] {
        &self.f
    }

    /// Solves in at most `budget` Newton steps, from the last solve's multipliers when there are
    /// any. `Ok` only when converged (forces in [`ConeDual::forces`]), else `Err` with the steps
    /// spent.
    pub(crate) fn solve(&mut self, p: &Problem, budget: u32) -> Result<Optimum, u32> {
        self.prepare(p);
        let point = match self.warm.take() {
            // A change of scale means the wrench changed by orders of magnitude: nothing to keep.
            Some((z, scale)) if scale == p.scale() => {
                let z = self.warm_multipliers(p, z);
                self.evaluate(p, z, false)
            }
            _ => self.cold_start(p),
        };
        let (point, steps, converged) = self.iterate(p, point, budget, CONVERGED);
        if !converged {
            return Err(steps);
        }
        (self.warm, self.moved) = (Some((point.z, p.scale())), false);
        Ok(self.converged(p, steps))
    }

    /// Newton steps from the cold start until the relative residual is below `tolerance`: the
    /// multipliers reached, for another model's dual to start from (`None` when the budget ran
    /// out or the dual stalled first), with the steps taken. Forces and warm start are left
    /// undefined.
    pub(crate) fn approach(&mut self, p: &Problem, budget: u32, tolerance: f64) -> (Option<[f64; 6]>, u32) {
        self.warm = None;
        self.prepare(p);
        let start = self.cold_start(p);
        let (point, steps, reached) = self.iterate(p, start, budget, tolerance);
        (reached.then_some(point.z), steps)
    }

    /// The solve's constants: the target `t = B f_p` and `1 / sigma^2`.
    fn prepare(&mut self, p: &Problem) {
        let (columns, gram) = p.range_rows();
        self.target = [0.0; 6];
        for (col, &fc) in columns.iter().zip(p.fp()) {
            axpy6(fc, col, &mut self.target);
        }
        self.inv_gram = gram.map(|g| if g > 0.0 { 1.0 / g } else { 0.0 });
    }

    /// Damped Newton steps from `point` until its relative residual is below `tolerance`: the
    /// last point, the steps, and whether it got there (not when the budget ran out, the dual
    /// stalled or overflowed, or no damping gained).
    fn iterate(&mut self, p: &Problem, mut point: Point, budget: u32, tolerance: f64) -> (Point, u32, bool) {
        self.lm = LM_START;
        let mut steps = 0;
        // The least relative residual up to each of the last `WINDOW` points, oldest first.
        let mut history = [f64::INFINITY; WINDOW];
        loop {
            // Overflow (an extreme grasp) ends the attempt too.
            if !(point.size.is_finite() && point.residual.is_finite()) {
                return (point, steps, false);
            }
            if point.residual <= tolerance * point.size {
                return (point, steps, true);
            }
            let relative = point.residual / point.size;
            if relative > STALLED * history[0] || steps >= budget.min(MAX_STEPS) {
                return (point, steps, false);
            }
            history.rotate_left(1);
            history[WINDOW - 1] = relative.min(history[WINDOW - 2]);
            steps += 1;
            match self.step(p, point) {
                Some(next) => point = next,
                None => return (point, steps, false),
            }
        }
    }

    /// The cold start: `z0` with `B^T z0 = f_p` (`f_p` lies in the range of `B^T`, whose rows
    /// are orthogonal), moved to the best point `alpha z0` of its ray. Projecting `f_p` shrinks
    /// the forces that leave the sets, and the ray gives them back the scale the wrench needs
    /// (for a symmetric pinch the best multiple is the optimum itself). Without normal-force
    /// limits the sets are cones, `f(alpha z0) = alpha f(z0)`, so the dual along the ray,
    /// `alpha z0 . t - alpha^2 ||f(z0)||^2 / 2`, peaks at `alpha = z0 . t / ||f(z0)||^2`, where
    /// the forces, pieces and gradient follow from `z0`'s without projecting again; with limits
    /// that multiple is only a guess, projected and kept if its dual value is higher.
    fn cold_start(&mut self, p: &Problem) -> Point {
        self.forget_pieces();
        let z0: [f64; 6] = std::array::from_fn(|j| self.target[j] * self.inv_gram[j]);
        let start = self.evaluate(p, z0, false);
        let alpha = dot6(&z0, &self.target) / (start.size * start.size);
        if !(alpha.is_finite() && alpha > 0.0 && alpha != 1.0) {
            return start;
        }
        if p.conic() {
            return self.scale_point(&start, alpha);
        }
        let scaled = self.evaluate(p, z0.map(|x| alpha * x), true);
        if scaled.theta <= start.theta {
            return start;
        }
        std::mem::swap(&mut self.f, &mut self.trial_f);
        std::mem::swap(&mut self.pieces, &mut self.trial_pieces);
        scaled
    }

    /// The current point `point` moved to `alpha z` on sets that are cones: forces and
    /// multipliers times `alpha`, gradient `t - alpha (t - r)`.
    fn scale_point(&mut self, point: &Point, alpha: f64) -> Point {
        self.f.iter_mut().for_each(|x| *x *= alpha);
        self.pieces.iter_mut().for_each(|piece| S::scale(piece, alpha));
        let r: [f64; 6] = std::array::from_fn(|j| self.target[j] - alpha * (self.target[j] - point.r[j]));
        let size = alpha * point.size;
        Point {
            z: point.z.map(|x| alpha * x),
            theta: alpha * dot6(&point.z, &self.target) - 0.5 * size * size,
            r,
            residual: self.residual(&r),
            size,
        }
    }

    /// One damped Newton step (Levenberg–Marquardt): `(M + damping diag(sigma^2)) dz = r` with
    /// `damping = lm * relative residual`, made consistent with the first tangent plane it
    /// crosses ([`ConeDual::cross`]). Far from the solution a Newton step trusts curvature that
    /// is only local (a tangential force shrunk 50-fold onto its cone makes the direction around
    /// the cone nearly free) and overshoots by orders of magnitude; `lm` grows when the dual gains
    /// less than the model predicts and shrinks when it agrees, and since the damping also
    /// vanishes with the residual, convergence stays quadratic. A rejected trial whose contacts
    /// changed pieces (a change the model did not foresee) is first retried once at the
    /// maximiser of the parabola through the dual's values along the same direction. `None` if
    /// no damping gains.
    fn step(&mut self, p: &Problem, point: Point) -> Option<Point> {
        let (_, gram) = p.range_rows();
        let base = self.hessian(p);
        let relative = (point.residual / point.size).min(1.0);
        for _ in 0..=BACKTRACKS {
            let damping = self.lm * relative;
            let Some((dz, model)) = self.newton_step(&base, damping, gram, &point.r) else {
                self.lm = (self.lm * LM_UP).min(LM_MAX);
                continue;
            };
            let mut alpha = 1.0;
            for retry in [false, true] {
                let predicted = model.gain(alpha);
                let trial = self.evaluate(p, std::array::from_fn(|j| point.z[j] + alpha * dz[j]), true);
                let ratio = (trial.theta - point.theta) / predicted;
                // Near the solution theta's gains fall below its round-off; halving the residual
                // then also counts as progress.
                if ratio >= ARMIJO || trial.residual <= 0.5 * point.residual {
                    self.lm = if ratio > 0.75 && !retry {
                        (self.lm / LM_DOWN).max(LM_MIN)
                    } else if ratio < 0.25 || retry {
                        (self.lm * LM_DOWN).min(LM_MAX)
                    } else {
                        self.lm
                    };
                    std::mem::swap(&mut self.f, &mut self.trial_f);
                    std::mem::swap(&mut self.pieces, &mut self.trial_pieces);
                    return Some(trial);
                }
                if retry || self.trial_keeps_pieces() {
                    break;
                }
                let lost = point.theta + model.slope * alpha - trial.theta;
                let best = 0.5 * model.slope * alpha * alpha / lost;
                alpha = if best.is_finite() {
                    best.clamp(0.05 * alpha, 0.5 * alpha)
                } else {
                    0.5 * alpha
                };
            }
            self.lm = (self.lm * LM_UP).min(LM_MAX);
        }
        None
    }

    /// The step `dz` of `(base + damping D) dz = r` (`D = diag(sigma^2)`, `gram`) with its model;
    /// `None` if that matrix is not numerically positive definite.
    fn newton_step(
        &self,
        base: &[[f64; 6]; 6],
        damping: f64,
        gram: &[f64; 6],
        r: &[f64; 6],
    ) -> Option<([f64; 6], Model)> {
        let mut damped = *base;
        for j in 0..6 {
            damped[j][j] += damping * gram[j];
        }
        let mut m = damped;
        if !ldl(&mut m) {
            return None;
        }
        let mut dz = *r;
        ldl_solve(&m, &mut dz);
        let crossing = self.cross(&damped, &m, r, &mut dz, CANCELLATION);
        Some((dz, Model::new(r, &dz, damping, gram, crossing)))
    }

    /// Makes the step `dz` (of `damped = M + damping D` and its factor `m`) consistent with the
    /// first plane it reaches: of the contacts whose row's linearised multiplier it drives below
    /// zero, the one whose multiplier reaches zero earliest along the step (least
    /// `lambda' / lambda`), where the model first stops holding. The model's normal direction
    /// is free only up to that plane: beyond it the contact is inside its set (or on the far
    /// side of a narrow cone), and its force follows `v` along the row (the row's curvature given
    /// back; the rest of the contact's model kept). So the residual's model gains
    /// `-x min(0, lambda')`, and the step solves `(M + damping D + scale x x^T) dz = r - lambda x`,
    /// a rank-one change of the first solve, whose `lambda'` stays negative: it is the first
    /// step's divided by `1 + scale x . (M + damping D)^{-1} x`. Where that divisor exceeds
    /// `cancellation` the rank-one update would cancel most of the first step's digits, and the
    /// changed matrix is factored instead. Without it, an undamped step can carry a contact's
    /// `v` far across a narrow cone whose plane is near, and the damping then has to undo that
    /// trial by trial. Pieces with two rows (a rim) or none (the apex, the inside) are left as
    /// they are.
    fn cross(
        &self,
        damped: &[[f64; 6]; 6],
        m: &[[f64; 6]; 6],
        r: &[f64; 6],
        dz: &mut [f64; 6],
        cancellation: f64,
    ) -> Option<Crossing> {
        let mut first: Option<(Plane, f64)> = None;
        for plane in self.planes.iter().flatten() {
            let after = plane.after(dz);
            if after < 0.0 && first.is_none_or(|(w, a)| after / plane.lambda < a / w.lambda) {
                first = Some((*plane, after));
            }
        }
        let (plane, after) = first?;
        let (x, scale, lambda) = (plane.x, plane.scale, plane.lambda);
        let mut solved = x;
        ldl_solve(m, &mut solved);
        let divisor = 1.0 + scale * dot6(&x, &solved);
        if divisor <= cancellation {
            axpy6(-after / divisor, &solved, dz);
        } else {
            let mut changed = *damped;
            add_outer6_lower(scale, &x, &mut changed);
            if !ldl(&mut changed) {
                return None;
            }
            *dz = *r;
            axpy6(-lambda, &x, dz);
            ldl_solve(&changed, dz);
        }
        Some(Crossing {
            lambda,
            change: plane.after(dz) - lambda,
            scale,
        })
    }

    /// Whether every contact of the trial point is on the same piece of its set as at the
    /// current point.
    fn trial_keeps_pieces(&self) -> bool {
        self.pieces
            .iter()
            .zip(&self.trial_pieces)
            .all(|(a, b)| S::same_piece(a, b))
    }

    /// The negated generalised Hessian `sum_i B_i J_i B_i^T` at the current point, its lower
    /// triangle (all that [`ldl`] reads).
    fn hessian(&mut self, p: &Problem) -> [[f64; 6]; 6] {
        let (_, gram) = p.range_rows();
        let mut m = [[0.0; 6]; 6];
        for j in 0..6 {
            m[j][j] = if gram[j] > 0.0 {
                gram[j] * (1.0 + REGULARISATION)
            } else {
                1.0
            };
        }
        S::lose_curvature(p, &self.pieces, &mut self.planes, &mut m);
        m
    }

    /// Forces, dual value and gradient at `z`, into the trial buffers or the current ones.
    fn evaluate(&mut self, p: &Problem, z: [f64; 6], trial: bool) -> Point {
        let (f, pieces) = if trial {
            (&mut self.trial_f, &mut self.trial_pieces)
        } else {
            (&mut self.f, &mut self.pieces)
        };
        let mut point = Point {
            z,
            theta: 0.0,
            r: self.target,
            residual: 0.0,
            size: 0.0,
        };
        let squares = S::project(p, &z, f, pieces, &mut point.r);
        point.theta = dot6(&z, &self.target) - 0.5 * squares;
        point.size = squares.sqrt();
        point.residual = self.residual(&point.r);
        point
    }

    /// The gradient's size in units of force, `||r / sigma||`.
    fn residual(&self, r: &[f64; 6]) -> f64 {
        (0..6).map(|j| r[j] * r[j] * self.inv_gram[j]).sum::<f64>().sqrt()
    }

    /// The KKT residual of the final forces, measured, not assumed ([`super::kkt`]), with each
    /// contact's multipliers (of `1/2 ||f||^2`) from its piece.
    fn converged(&mut self, p: &Problem, steps: u32) -> Optimum {
        let g = &mut self.trial_f;
        g.copy_from_slice(&self.f);
        let mut kkt = Kkt::half();
        S::multipliers(p, &self.pieces, &self.f, g, &mut kkt);
        // Measured against the range basis: this method never needs `N`.
        let (kkt, active) = kkt.with_stationarity(p.null_part_norm(g));
        Optimum {
            steps,
            kkt,
            active,
            scan: p.scan(&self.f),
        }
    }
}

/// The exact cone's sets: each contact's round cone cut by its normal-force limits, projected in
/// closed form by [`project_onto_cone`], for every contact model. `INSCRIBED`: the round cones
/// inscribed in the pyramids instead, of the faces' coefficient `mu'`
/// ([`Friction::inscribed`]): the start of the pyramids' dual Newton method.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RoundCones<const INSCRIBED: bool = false>;

/// The dual Newton method on the round cones inscribed in the pyramids.
pub(crate) type InscribedDual = DualNewton<RoundCones<true>>;

impl<const INSCRIBED: bool> RoundCones<INSCRIBED> {
    /// A contact's set in this model.
    #[inline(always)]
    fn set(friction: &Friction, lim: &FrictionSet) -> FrictionSet {
        if INSCRIBED { friction.inscribed(lim) } else { *lim }
    }
}

impl<const INSCRIBED: bool> Projections for RoundCones<INSCRIBED> {
    type Piece = Piece;
    const INSIDE: Piece = Piece::Inside;
    const PLANES: usize = 1;

    fn project(p: &Problem, z: &[f64; 6], f: &mut [f64], pieces: &mut [Piece], r: &mut [f64; 6]) -> f64 {
        let (columns, _) = p.range_rows();
        let friction = p.friction();
        match p.uniform_width() {
            Some(3) => project_uniform::<3, INSCRIBED>(p, columns, z, f, pieces, r),
            Some(4) => project_uniform::<4, INSCRIBED>(p, columns, z, f, pieces, r),
            _ => {
                let mut squares = 0.0;
                for (i, (piece, lim)) in pieces.iter_mut().zip(p.friction_sets()).enumerate() {
                    let lim = &Self::set(friction, lim);
                    let range = p.layout().range(i);
                    let (g, fi) = (&columns[range.clone()], &mut f[range]);
                    squares += match g.len() {
                        3 => {
                            project_contact::<3, _>(fixed(g), z, fixed_mut(fi), piece, r, |v| project_onto_cone(lim, v))
                        }
                        4 => {
                            project_contact::<4, _>(fixed(g), z, fixed_mut(fi), piece, r, |v| project_onto_cone(lim, v))
                        }
                        _ => {
                            project_contact::<1, _>(fixed(g), z, fixed_mut(fi), piece, r, |v| project_onto_cone(lim, v))
                        }
                    };
                }
                squares
            }
        }
    }

    fn lose_curvature(p: &Problem, pieces: &[Piece], planes: &mut [Option<Plane>], m: &mut [[f64; 6]; 6]) {
        let (columns, _) = p.range_rows();
        let friction = p.friction();
        let contacts = p.friction_sets().iter().zip(pieces).zip(planes.iter_mut());
        match p.uniform_width() {
            Some(3) => {
                for (((lim, piece), plane), g) in contacts.zip(columns.as_chunks::<3>().0) {
                    *plane = lose_cone_curvature(piece, &Self::set(friction, lim), g, None, m);
                }
            }
            Some(4) => {
                let soft = columns.as_chunks::<4>().0.iter().zip(p.tangential_grams());
                for (((lim, piece), plane), (g, t)) in contacts.zip(soft) {
                    *plane = lose_cone_curvature(piece, &Self::set(friction, lim), g, Some(t), m);
                }
            }
            _ => {
                for (i, ((lim, piece), plane)) in contacts.enumerate() {
                    let lim = &Self::set(friction, lim);
                    let g = p.contact_columns(i);
                    *plane = match g.len() {
                        3 => lose_cone_curvature::<3>(piece, lim, fixed(g), None, m),
                        4 => lose_cone_curvature::<4>(piece, lim, fixed(g), Some(p.tangential_gram(i)), m),
                        _ => lose_cone_curvature::<1>(piece, lim, fixed(g), None, m),
                    };
                }
            }
        }
    }

    fn multipliers(p: &Problem, pieces: &[Piece], f: &[f64], g: &mut [f64], kkt: &mut Kkt) {
        let friction = p.friction();
        for ((i, piece), lim) in pieces.iter().enumerate().zip(p.friction_sets()) {
            let (rows, count) = piece.rows();
            let (lim, range) = (Self::set(friction, lim), p.layout().range(i));
            let gi = &mut g[range.clone()];
            add_rows(friction, &lim, &rows[..count], &f[range], gi, kkt);
            if let Piece::Apex { v } = *piece {
                // Multipliers of `f_i = 0`: `v` itself, which must lie in the polar cone.
                axpy(1.0, &v, gi);
                kkt.apex(v, lim.mu, [0.0; 4]);
            }
        }
    }

    fn same_piece(a: &Piece, b: &Piece) -> bool {
        std::mem::discriminant(a) == std::mem::discriminant(b)
    }

    fn scale(piece: &mut Piece, alpha: f64) {
        piece.scale(alpha);
    }
}

/// [`RoundCones::project`] where every contact has `W` components: the per-contact tables split
/// into chunks of `W`, without a contact's range looked up and its width dispatched.
fn project_uniform<const W: usize, const INSCRIBED: bool>(
    p: &Problem,
    columns: &[[f64; 6]],
    z: &[f64; 6],
    f: &mut [f64],
    pieces: &mut [Piece],
    r: &mut [f64; 6],
) -> f64 {
    let contacts = columns.as_chunks::<W>().0.iter().zip(f.as_chunks_mut::<W>().0);
    let mut squares = 0.0;
    let friction = p.friction();
    for (((g, fi), piece), lim) in contacts.zip(pieces.iter_mut()).zip(p.friction_sets()) {
        let lim = RoundCones::<INSCRIBED>::set(friction, lim);
        squares += project_contact(g, z, fi, piece, r, |v| project_onto_cone(&lim, v));
    }
    squares
}

/// A contact's active rows `(kind, lambda)` of its set `lim` at its forces `fi`: `lambda a` added
/// to its part `gi` of the stationarity vector, the rows' complementarity and signs to `kkt`.
pub(crate) fn add_rows(
    friction: &Friction,
    lim: &FrictionSet,
    rows: &[(Kind, f64)],
    fi: &[f64],
    gi: &mut [f64],
    kkt: &mut Kkt,
) {
    for &(kind, lambda) in rows {
        let (a, _) = friction.row(kind, lim);
        axpy(lambda, &a, gi);
        kkt.row(lambda, friction.value(kind, lim, fi));
    }
}

/// A contact's part of [`Projections::project`]: its force `f_i = project(B_i^T z)` and piece
/// (`g` its `W` columns of `B^T`), its term `-B_i f_i` of the gradient `r`; returns `||f_i||^2`.
#[inline(always)]
pub(crate) fn project_contact<const W: usize, P>(
    g: &[[f64; 6]; W],
    z: &[f64; 6],
    fi: &mut [f64; W],
    piece: &mut P,
    r: &mut [f64; 6],
    project: impl FnOnce(&[f64; W]) -> ([f64; W], P),
) -> f64 {
    let v: [f64; W] = std::array::from_fn(|k| dot6(&g[k], z));
    let (x, pc) = project(&v);
    for k in 0..W {
        axpy6(-x[k], &g[k], r);
    }
    *fi = x;
    *piece = pc;
    x.iter().map(|a| a * a).sum()
}

/// Subtracts `coef x x^T` from `m`'s lower triangle for `x = B_i d`, the force-space direction `d` (padded to
/// four, zero beyond the contact's `W` components) seen through the contact's columns `g`;
/// returns `x`.
#[inline(always)]
pub(crate) fn drop_direction<const W: usize>(
    g: &[[f64; 6]; W],
    coef: f64,
    d: [f64; 4],
    m: &mut [[f64; 6]; 6],
) -> [f64; 6] {
    let mut x = [0.0; 6];
    for k in 0..W {
        axpy6(d[k], &g[k], &mut x);
    }
    add_outer6_lower(-coef, &x, m);
    x
}

/// A contact's `W` components (or columns) of a per-component slice of that length.
pub(crate) fn fixed<const W: usize, T>(values: &[T]) -> &[T; W] {
    values.try_into().expect("the contact's components")
}

/// [`fixed`], mutable.
pub(crate) fn fixed_mut<const W: usize, T>(values: &mut [T]) -> &mut [T; W] {
    values.try_into().expect("the contact's components")
}

/// Subtracts `B_i (I - J_i) B_i^T` from `m`: what contact `i` (of `W` components, columns `g`)
/// on its set's boundary takes from the interior's `B_i B_i^T` (the sum of those over all
/// contacts being `diag(sigma^2)`). `tangential` is a soft finger's `T_i` (see
/// [`Problem::tangential_gram`]), `None` for other contacts. Returns the plane of a piece held
/// on one row.
#[inline(always)]
fn lose_cone_curvature<const W: usize>(
    piece: &Piece,
    lim: &FrictionSet,
    g: &[[f64; 6]; W],
    tangential: Option<&[f64; 21]>,
    m: &mut [[f64; 6]; 6],
) -> Option<Plane> {
    match *piece {
        Piece::Inside => None,
        // `fn` fixed, `ft` free.
        Piece::Limit { kind, lambda } => {
            let sign = if kind == Kind::MinNormal { -1.0 } else { 1.0 };
            let x = drop_direction(g, 1.0, [sign, 0.0, 0.0, 0.0], m);
            Some(Plane { x, scale: 1.0, lambda })
        }
        // The surface's normal `(-mu, u) / sqrt(1 + mu^2)` is lost, and the tangential directions
        // around the cone move by `ratio` only.
        Piece::Surface { u, ratio, lambda } => {
            let scale = lim.inv_row_norm * lim.inv_row_norm;
            let x = drop_direction(g, scale, [-lim.mu, u[0], u[1], u[2]], m);
            shrink_around(g, &u, 1.0 - ratio, tangential, m);
            Some(Plane { x, scale, lambda })
        }
        // Only the motion around the rim is left, scaled by `ratio`.
        Piece::Rim { u, ratio, .. } => {
            drop_direction(g, 1.0, [1.0, 0.0, 0.0, 0.0], m);
            drop_direction(g, 1.0, [0.0, u[0], u[1], u[2]], m);
            shrink_around(g, &u, 1.0 - ratio, tangential, m);
            None
        }
        Piece::Apex { .. } => {
            for k in 0..W {
                let mut d = [0.0; 4];
                d[k] = 1.0;
                drop_direction(g, 1.0, d, m);
            }
            None
        }
    }
}

/// Subtracts `loss B_i Q B_i^T` from `m`, `Q` the projector onto the tangential directions
/// orthogonal to the unit tangential direction `u` (those around the cone, which the projection
/// onto its surface shrinks). A hard contact has one, `(-u2, u1)`; for a soft finger `Q` is the
/// tangential identity less `u u^T`, so `B_i Q B_i^T = T_i - x x^T` with `x = B_i (0, u)`: one
/// rank-one term and the fixed `T_i` instead of two directions built around `u`.
#[inline(always)]
fn shrink_around<const W: usize>(
    g: &[[f64; 6]; W],
    u: &[f64; 3],
    loss: f64,
    tangential: Option<&[f64; 21]>,
    m: &mut [[f64; 6]; 6],
) {
    match tangential {
        Some(t) => {
            sub_packed_lower(loss, t, m);
            drop_direction(g, -loss, [0.0, u[0], u[1], u[2]], m);
        }
        None if W == 3 => {
            drop_direction(g, loss, [0.0, -u[1], u[0], 0.0], m);
        }
        None => {}
    }
}

/// Unit tangential directions orthogonal to the unit tangential direction `u` and to each
/// other: `W - 2` of them (one for a hard contact, `(-u2, u1)`; two for a soft finger, from the
/// axis least aligned with `u`).
pub(crate) fn perpendiculars<const W: usize>(u: &[f64; 3]) -> [[f64; 3]; 2] {
    if W < 4 {
        return [[-u[1], u[0], 0.0], [0.0; 3]];
    }
    let k = (0..3).fold(0, |k, j| if u[j].abs() < u[k].abs() { j } else { k });
    let mut e = [0.0; 3];
    e[k] = 1.0;
    let along = u[k];
    let q: [f64; 3] = std::array::from_fn(|j| e[j] - along * u[j]);
    let len = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
    let q = q.map(|x| x / len);
    let r = [
        u[1] * q[2] - u[2] * q[1],
        u[2] * q[0] - u[0] * q[2],
        u[0] * q[1] - u[1] * q[0],
    ];
    [q, r]
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::geometry::reduction::tests::report_g;
    use crate::linalg::mirror_lower;
    use crate::settings::{FrictionModel, Settings};

    /// The paper's grasp on the exact cone with normal-force limits `[min, max]` and wrench `w`,
    /// its `f_p` computed.
    pub(crate) fn paper_cone(w: &[f64; 6], min: f64, max: f64) -> Problem {
        paper_problem(FrictionModel::ExactCone, w, min, max)
    }

    /// [`paper_cone`] for any friction model (the pyramids with the default 12 faces).
    pub(crate) fn paper_problem(model: FrictionModel, w: &[f64; 6], min: f64, max: f64) -> Problem {
        let settings = Settings {
            friction_model: model,
            ..Settings::default()
        };
        let mut p = Problem::new(&[crate::ContactModel::Hard; 3], &settings);
        p.set_grasp_matrix(&report_g(), &[0.3; 3]).unwrap();
        p.set_normal_limits(&[min; 3], &[max; 3]).unwrap();
        p.set_wrench(w).unwrap();
        p.update_particular();
        p
    }

    fn report_problem(min: f64, max: f64) -> Problem {
        paper_cone(&[0.1, 0.2, -1.0, 0.05, -0.02, 0.03], min, max)
    }

    #[test]
    fn hessian_is_the_derivative_of_the_gradient() {
        for (min, max) in [(0.0, f64::INFINITY), (0.4, 0.9), (0.0, 0.5)] {
            let p = report_problem(min, max);
            assert_hessian_is_the_derivative(&mut ConeDual::new(p.layout()), &p, &[1.0, 3.0, 10.0, -2.0]);
        }
    }

    /// The same with the paper's first and third contacts soft fingers (the torsion column
    /// `[0; n]` added to their columns): their surface and rim pieces lose curvature through
    /// `T_i`, and some points put them there.
    #[test]
    fn soft_fingers_hessian_is_the_derivative_of_the_gradient() {
        let models = [
            crate::ContactModel::Soft { torsion: 0.05 },
            crate::ContactModel::Hard,
            crate::ContactModel::Soft { torsion: 0.2 },
        ];
        let hard = report_g();
        let mut g = vec![];
        for (i, model) in models.iter().enumerate() {
            let block = &hard[18 * i..18 * (i + 1)];
            g.extend_from_slice(block);
            if matches!(model, crate::ContactModel::Soft { .. }) {
                g.extend_from_slice(&[0.0, 0.0, 0.0, block[0], block[1], block[2]]);
            }
        }
        let settings = Settings {
            friction_model: FrictionModel::ExactCone,
            ..Settings::default()
        };
        let mut soft_pieces = [0, 0];
        for (min, max) in [(0.0, f64::INFINITY), (0.4, 0.9), (0.0, 0.5)] {
            let mut p = Problem::new(&models, &settings);
            p.set_grasp_matrix(&g, &[0.3; 3]).unwrap();
            p.set_normal_limits(&[min; 3], &[max; 3]).unwrap();
            p.set_wrench(&[0.1, 0.2, -1.0, 0.05, -0.02, 0.03]).unwrap();
            p.update_particular();
            let seen = assert_hessian_is_the_derivative(&mut ConeDual::new(p.layout()), &p, &[1.0, 3.0, 10.0, -2.0]);
            for pieces in &seen {
                for piece in [&pieces[0], &pieces[2]] {
                    match piece {
                        Piece::Surface { .. } => soft_pieces[0] += 1,
                        Piece::Rim { .. } => soft_pieces[1] += 1,
                        _ => {}
                    }
                }
            }
        }
        assert!(soft_pieces[0] > 0 && soft_pieces[1] > 0, "{soft_pieces:?}");
    }

    /// At `z = scale (t + 0.1 j)` for each scale, at the start (`B^T z = f_p`) and at the optimum,
    /// the negated Hessian is the central difference of the gradient; returns each point's
    /// pieces, to show which ones the points reached.
    pub(crate) fn assert_hessian_is_the_derivative<S: Projections>(
        d: &mut DualNewton<S>,
        p: &Problem,
        scales: &[f64],
    ) -> Vec<Vec<S::Piece>> {
        let _ = d.solve(p, 100);
        let optimum = d.warm.map(|(z, _)| z);
        let start: [f64; 6] = std::array::from_fn(|j| d.target[j] * d.inv_gram[j]);
        let target = d.target;
        let scaled = scales
            .iter()
            .map(|&scale| std::array::from_fn(|j| scale * (target[j] + 0.1 * j as f64)));
        let mut seen = vec![];
        for z0 in scaled.chain([start]).chain(optimum) {
            d.evaluate(p, z0, false);
            seen.push(d.pieces.clone());
            let m = mirror_lower(d.hessian(p));
            let h = 1e-6;
            for k in 0..6 {
                let mut zp = z0;
                zp[k] += h;
                let mut zm = z0;
                zm[k] -= h;
                let (rp, rm) = (d.evaluate(p, zp, true).r, d.evaluate(p, zm, true).r);
                for j in 0..6 {
                    let fd = -(rp[j] - rm[j]) / (2.0 * h);
                    assert!(
                        (fd - m[j][k]).abs() < 1e-6 * (1.0 + m[j][k].abs()),
                        "{z0:?} ({j},{k}): fd {fd} vs {}",
                        m[j][k]
                    );
                }
            }
        }
        seen
    }

    /// At points of the paper's grasp (no limits, limits 1.5-3, a maximum of 1.5; two wrenches;
    /// the start scaled 0.5 to 3, and the optimum), for every damping tried: each plane's linearised
    /// multiplier is the derivative of its piece's multiplier (finite differences); a crossing
    /// step solves its piecewise model `r - (M + damping D) dz - x min(0, lambda') = 0` with
    /// `lambda' < 0` on the first plane the plain step reaches; and [`Model::gain`] is that
    /// model's integral along the step, on both sides of the plane.
    #[test]
    fn crossing_step_solves_its_piecewise_model() {
        let (mut crossings, mut surfaces, mut limits) = (0, 0, 0);
        for (min, max) in [(0.0, f64::INFINITY), (1.5, 3.0), (0.0, 1.5)] {
            for w in [[0.0, 0.0, -1.0, 0.0, 0.0, 0.0], [0.1, 0.2, -1.0, 0.05, -0.02, 0.03]] {
                let mut p = report_problem(min, max);
                p.set_wrench(&w).unwrap();
                p.update_particular();
                let mut d = ConeDual::new(p.layout());
                // The start (`v = f_p`), scaled, and the optimum, where limits hold contacts.
                let _ = d.solve(&p, 100);
                let optimum = d.warm.map_or([0.0; 6], |(z, _)| z);
                let gram = *p.range_rows().1;
                let start: [f64; 6] = std::array::from_fn(|j| d.target[j] * d.inv_gram[j]);
                for z in [start, start.map(|x| 3.0 * x), start.map(|x| 0.5 * x), optimum] {
                    let point = d.evaluate(&p, z, false);
                    let base = d.hessian(&p);
                    let (s, l) = planes_are_derivatives(&mut d, &p, &z);
                    (surfaces, limits) = (surfaces + s, limits + l);
                    for damping in [0.0, 0.01, 0.1] {
                        let (dz, model) = d.newton_step(&base, damping, &gram, &point.r).unwrap();
                        let Some(c) = model.crossing else { continue };
                        crossings += 1;
                        let mut plain = base;
                        (0..6).for_each(|j| plain[j][j] += damping * gram[j]);
                        let damped = plain;
                        assert!(ldl(&mut plain));
                        let mut dz0 = point.r;
                        ldl_solve(&plain, &mut dz0);
                        // The changed matrix factored instead of the rank-one update: the same step.
                        let mut refactored = dz0;
                        d.cross(&damped, &plain, &point.r, &mut refactored, 0.0).unwrap();
                        let norm = dz.iter().map(|x| x.abs()).fold(0.0, f64::max);
                        assert!(
                            (0..6).all(|j| (refactored[j] - dz[j]).abs() <= 1e-9 * norm),
                            "{refactored:?} {dz:?}"
                        );
                        // The plane whose multiplier after the step is the model's.
                        let after = c.lambda + c.change;
                        let close = |q: &&Plane| (q.after(&dz) - after).abs() <= 1e-12 * after.abs();
                        let plane = d.planes.iter().flatten().find(close).expect("the crossing plane");
                        assert!(after < 0.0 && plane.lambda == c.lambda, "{after} {c:?}");
                        let first = plane.after(&dz0) / plane.lambda;
                        for q in d.planes.iter().flatten() {
                            assert!(q.after(&dz0) >= 0.0 || q.after(&dz0) / q.lambda >= first);
                        }
                        let size = point.r.iter().map(|x| x.abs()).fold(0.0, f64::max);
                        for j in 0..6 {
                            let residual = point.r[j] - dot6(&mirror_lower(damped)[j], &dz) - plane.x[j] * after;
                            assert!(residual.abs() <= 1e-12 * size, "({j}) {residual} of {size}");
                        }
                        gain_is_the_models_integral(&model, &point.r, &mirror_lower(base), plane, &dz);
                    }
                }
            }
        }
        assert!(
            crossings >= 10 && surfaces >= 20 && limits >= 5,
            "{crossings} {surfaces} {limits}"
        );
    }

    /// Checks each plane of the point `z` against its piece's multiplier at `z + h e` for a
    /// fixed direction `e`; returns how many surface and limit planes were checked.
    fn planes_are_derivatives(d: &mut ConeDual, p: &Problem, z: &[f64; 6]) -> (u32, u32) {
        let e = [0.3, -0.2, 0.5, 0.1, -0.4, 0.25];
        let h = 1e-7;
        let planes = d.planes.clone();
        let pieces = d.pieces.clone();
        d.evaluate(p, std::array::from_fn(|j| z[j] + h * e[j]), true);
        let (mut surfaces, mut limits) = (0, 0);
        for ((plane, now), moved) in planes.iter().zip(&pieces).zip(&d.trial_pieces) {
            let Some(plane) = plane else { continue };
            let lambda = match (now, moved) {
                (Piece::Surface { .. }, Piece::Surface { lambda, .. }) => {
                    surfaces += 1;
                    lambda
                }
                (Piece::Limit { .. }, Piece::Limit { lambda, .. }) => {
                    limits += 1;
                    lambda
                }
                _ => continue,
            };
            let step = e.map(|x| h * x);
            let expected = plane.after(&step);
            assert!(
                (lambda - expected).abs() <= 1e-6 * (lambda - plane.lambda).abs().max(1e-9),
                "{lambda} vs {expected} ({plane:?})"
            );
        }
        (surfaces, limits)
    }

    /// `gain(0) = 0` and `gain'(alpha) = (r - alpha M dz - x min(0, lambda'(alpha))) . dz`, at
    /// points before and beyond the plane.
    fn gain_is_the_models_integral(model: &Model, r: &[f64; 6], m: &[[f64; 6]; 6], plane: &Plane, dz: &[f64; 6]) {
        assert_eq!(model.gain(0.0), 0.0);
        let reach = plane.lambda / (plane.lambda - plane.after(dz));
        for alpha in [0.5 * reach, 0.5 * (reach + 1.0), 1.0] {
            let lambda = (plane.lambda + alpha * (plane.after(dz) - plane.lambda)).min(0.0);
            let slope: f64 = (0..6)
                .map(|j| (r[j] - alpha * dot6(&m[j], dz) - plane.x[j] * lambda) * dz[j])
                .sum();
            let h = 1e-6;
            let numeric = (model.gain(alpha + h) - model.gain(alpha - h)) / (2.0 * h);
            assert!(
                (numeric - slope).abs() <= 1e-6 * slope.abs().max(model.slope.abs()),
                "{alpha}: {numeric} vs {slope}"
            );
        }
    }

    /// The fast path does solve the paper's Example 1 (the cutting planes would hide a
    /// regression here), and hands a wrench no grasp holds back within its step limit.
    #[test]
    fn example_1_converges_and_an_impossible_wrench_is_handed_over() {
        let mut p = report_problem(0.0, f64::INFINITY);
        p.set_wrench(&[0.0, 0.0, -1.0, 0.0, 0.0, 0.0]).unwrap();
        p.update_particular();
        let mut d = ConeDual::new(p.layout());
        let done = d.solve(&p, 100).expect("converges");
        // Six steps (and three rejected trials) without the crossing step.
        assert!(done.steps <= 4, "{} steps", done.steps);
        assert!(done.kkt < 1e-12, "kkt {}", done.kkt);
        // Contacts 1 and 3 on their cones, contact 2 strictly inside: two active constraints.
        let slack: Vec<f64> = d
            .forces()
            .chunks(3)
            .map(|f| 0.3 * f[0] - (f[1] * f[1] + f[2] * f[2]).sqrt())
            .collect();
        assert!(
            slack[0].abs() < 1e-12 && slack[2].abs() < 1e-12 && slack[1] > 0.01,
            "{slack:?}"
        );
        assert_eq!(done.active, 2);
        let a = p.assess_with(d.forces(), Some(&done.scan));
        assert!(a.equilibrium_residual < 1e-13 && a.model_violation < 1e-15, "{a:?}");
        // The independent conic optimum of `tests/paper.rs`.
        assert!((a.force_norm - 2.5381675613).abs() < 1e-9, "{}", a.force_norm);
        // Example 2: contact 2 settles inside its cone after crossing into it, which the
        // undamped model overshoots (without the retry along the same direction this stalled
        // and handed over after 8 steps).
        p.set_wrench(&[1.0, -2.0, 5.0, -4.0, 1.0, 2.0]).unwrap();
        p.update_particular();
        d.reset();
        let done = d.solve(&p, 100).expect("converges");
        assert!(done.steps <= 10, "{} steps", done.steps);
        let a = p.assess_with(d.forces(), Some(&done.scan));
        assert!((a.force_norm - 13.0350990860).abs() < 1e-9, "{}", a.force_norm);
        // Normal forces of at most 0.1 leave at most 0.03 of friction per contact for a weight
        // of 1.
        p.set_normal_limits(&[0.0; 3], &[0.1; 3]).unwrap();
        p.update_particular();
        assert!(d.solve(&p, 100).is_err());
    }
}
