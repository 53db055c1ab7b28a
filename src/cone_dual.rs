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
//! A contact on its set's boundary leaves the Hessian its normal direction as free, which holds
//! only up to its tangent plane: a step that drives the contact across that plane (into its
//! cone, or across a narrow cone to the far side) is taken with the piecewise model that makes
//! the contact follow `v` beyond the plane, for the contact the step drives furthest across: a
//! rank-one change of the same factorisation ([`ConeDual::cross`]). It halved the trials of the
//! report's Example 1 (10 evaluations in 6 steps to 5 in 4) and saves 10% of the steps over
//! random grasps.
//!
//! A dual that grows without bound means the wrench cannot be held; this method does not try to
//! prove it. When it does not converge within its step limit (infeasible wrenches, degenerate
//! grasps) the cutting-plane active-set method takes over from scratch and settles the case with
//! its Farkas certificate.

use crate::active_set::Converged;
use crate::friction::{Kind, Limits, Piece, project_onto_cone};
use crate::linalg::{axpy6, dot3, dot6, ldl, ldl_solve, transposed_norm};
use crate::problem::{Problem, contact_columns, local_mut};

/// Newton steps at most; from `f_p` the report's Examples 1 and 2 need 4 and 8, random grasps of
/// 3 to 20 contacts 3 to 7 (90%; median 5, mean 5.3 with the few that the cutting planes finish).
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
/// grasp can hold grows without bound while the residual levels off (measured: a steady value
/// after 4 to 6 steps), whereas converging solves halve it faster (a window of 3 abandoned 24 of
/// 296 feasible random grasps still in their global phase, 5 abandons 4).
const STALLED: f64 = 0.5;
const WINDOW: usize = 5;

/// Levenberg–Marquardt damping per unit relative residual (see [`ConeDual::step`]): its start,
/// bounds and factors. Starts measured on 360 random grasps and Example 1: 0.01 (Example 1 in
/// 6 steps, 292 of 296 feasible grasps converged) beats 0.1 (9 steps, 288) and 1 (8, 292, more
/// steps on average); 0 (no damping) leaves Example 1 to the cutting planes.
const LM_START: f64 = 0.01;
const LM_MIN: f64 = 1e-6;
const LM_MAX: f64 = 1e12;
const LM_UP: f64 = 4.0;
const LM_DOWN: f64 = 3.0;

/// Sufficient gain of `theta`, as a fraction of the model's prediction, for a step to be
/// accepted.
const ARMIJO: f64 = 1e-4;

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

/// State of the method, sized once for `n` contacts.
#[derive(Clone, Debug)]
pub(crate) struct ConeDual {
    /// The last solve's multipliers, and the problem scale they belong to, if it converged.
    warm: Option<([f64; 6], f64)>,
    target: [f64; 6],
    /// `1 / sigma^2` on the range rows, 0 outside.
    inv_gram: [f64; 6],
    /// Levenberg–Marquardt factor of the current solve.
    lm: f64,
    /// Forces and projection pieces at the current point, and at a trial point.
    f: Vec<f64>,
    pieces: Vec<Piece>,
    trial_f: Vec<f64>,
    trial_pieces: Vec<Piece>,
    /// Per contact, the plane its piece at the current point holds it on, if one (set with the
    /// Hessian).
    planes: Vec<Option<Plane>>,
}

/// The one row a contact's piece holds it on (the cone's tangent plane on the surface, a
/// normal-force limit): `x = B_i a` and `scale = 1 / ||a||^2`, so that the row's multiplier
/// after a step `dz` is `lambda + scale x . dz` to first order, and `lambda` now.
#[derive(Clone, Copy, Debug)]
struct Plane {
    x: [f64; 6],
    scale: f64,
    lambda: f64,
}

impl ConeDual {
    pub(crate) fn new(cols: usize) -> Self {
        ConeDual {
            warm: None,
            target: [0.0; 6],
            inv_gram: [0.0; 6],
            lm: LM_START,
            f: vec![0.0; cols],
            pieces: vec![Piece::Inside; cols / 3],
            trial_f: vec![0.0; cols],
            trial_pieces: vec![Piece::Inside; cols / 3],
            planes: vec![None; cols / 3],
        }
    }

    /// Forget the warm start.
    pub(crate) fn reset(&mut self) {
        self.warm = None;
    }

    /// The forces of the last converged solve.
    pub(crate) fn forces(&self) -> &[f64] {
        &self.f
    }

    /// Solves in at most `budget` Newton steps, from the last solve's multipliers when there are
    /// any. `Ok` only when converged (forces in [`ConeDual::forces`]), else `Err` with the steps
    /// spent.
    pub(crate) fn solve(&mut self, p: &Problem, budget: u32) -> Result<Converged, u32> {
        let (columns, gram) = p.range_rows();
        self.target = [0.0; 6];
        for (col, &fc) in columns.iter().zip(p.fp()) {
            axpy6(fc, col, &mut self.target);
        }
        self.inv_gram = gram.map(|g| if g > 0.0 { 1.0 / g } else { 0.0 });
        let z = match self.warm.take() {
            // A change of scale means the wrench changed by orders of magnitude: nothing to keep.
            Some((z, scale)) if scale == p.scale() => z,
            // `B^T z = f_p`: f_p lies in the range of `B^T`, whose rows are orthogonal.
            _ => std::array::from_fn(|j| self.target[j] * self.inv_gram[j]),
        };
        let mut point = self.evaluate(p, z, false);
        self.lm = LM_START;
        let mut steps = 0;
        // The least relative residual up to each of the last `WINDOW` points, oldest first.
        let mut history = [f64::INFINITY; WINDOW];
        loop {
            if !(point.size.is_finite() && point.residual.is_finite()) {
                // Overflow (an extreme grasp): the cutting planes take over.
                return Err(steps);
            }
            if point.residual <= CONVERGED * point.size {
                break;
            }
            let relative = point.residual / point.size;
            if relative > STALLED * history[0] {
                return Err(steps);
            }
            history.rotate_left(1);
            history[WINDOW - 1] = relative.min(history[WINDOW - 2]);
            if steps >= budget.min(MAX_STEPS) {
                return Err(steps);
            }
            steps += 1;
            point = self.step(p, point).ok_or(steps)?;
        }
        self.warm = Some((point.z, p.scale()));
        Ok(self.converged(p, steps))
    }

    /// One damped Newton step (Levenberg–Marquardt): `(M + damping diag(sigma^2)) dz = r` with
    /// `damping = lm * relative residual`. Far from the solution a Newton step trusts curvature
    /// that is only local (a tangential force shrunk 50-fold onto its cone makes the direction
    /// around the cone nearly free) and overshoots by orders of magnitude; `lm` grows when the
    /// dual gains less than the model predicts and shrinks when it agrees, and since the damping
    /// also vanishes with the residual, convergence stays quadratic. A rejected trial whose
    /// contacts changed pieces (the model's own assumption broken, typically a contact crossing
    /// into its cone) is first retried once at the maximiser of the parabola through the dual's
    /// values along the same direction. `None` if no damping gains.
    fn step(&mut self, p: &Problem, point: Point) -> Option<Point> {
        let (_, gram) = p.range_rows();
        let base = self.hessian(p);
        let relative = (point.residual / point.size).min(1.0);
        for _ in 0..=BACKTRACKS {
            let damping = self.lm * relative;
            let mut m = base;
            for j in 0..6 {
                m[j][j] += damping * gram[j];
            }
            if !ldl(&mut m) {
                self.lm = (self.lm * LM_UP).min(LM_MAX);
                continue;
            }
            let mut dz = point.r;
            ldl_solve(&m, &mut dz);
            let crossing = self.cross(&m, &mut dz);
            let model = Model::new(&point.r, &dz, damping, gram, crossing);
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

    /// Makes the step `dz` of the factor `m` (of `M + damping D`) consistent with where it takes
    /// the contact that it drives furthest across its plane (its row's linearised multiplier
    /// most negative relative to its own). The model's normal direction is free only up to that
    /// plane: beyond it the contact is inside its set (or on the far side of a narrow cone), and
    /// its force follows `v` along the row. So the residual's model gains `-x min(0, lambda')`,
    /// and the step solves `(M + damping D + scale x x^T) dz = r - lambda x`, a rank-one change
    /// of the first solve (whose `lambda'` stays negative: `lambda'` is the first step's divided
    /// by `1 + scale x . (M + damping D)^{-1} x`). Measured on the report's Example 1: the
    /// undamped step moved the middle contact's `v` 36 force units inward, across a cone whose
    /// plane was 1.2 away (the rejected trials that followed were a third of the solve).
    fn cross(&self, m: &[[f64; 6]; 6], dz: &mut [f64; 6]) -> Option<Crossing> {
        let mut worst: Option<(Plane, f64)> = None;
        for plane in self.planes.iter().flatten() {
            let after = plane.lambda + plane.scale * dot6(&plane.x, dz);
            if after < 0.0 && worst.is_none_or(|(w, a)| after / plane.lambda < a / w.lambda) {
                worst = Some((*plane, after));
            }
        }
        let (Plane { x, scale, lambda }, after) = worst?;
        let mut solved = x;
        ldl_solve(m, &mut solved);
        let crossed = after / (1.0 + scale * dot6(&x, &solved));
        axpy6(-crossed, &solved, dz);
        Some(Crossing {
            lambda,
            change: crossed - lambda,
            scale,
        })
    }

    /// Whether every contact of the trial point is on the same piece of its set as at the
    /// current point.
    fn trial_keeps_pieces(&self) -> bool {
        let kind = std::mem::discriminant::<Piece>;
        self.pieces
            .iter()
            .zip(&self.trial_pieces)
            .all(|(a, b)| kind(a) == kind(b))
    }

    /// The negated generalised Hessian `sum_i B_i J_i B_i^T` at the current point.
    fn hessian(&mut self, p: &Problem) -> [[f64; 6]; 6] {
        let (columns, gram) = p.range_rows();
        let mut m = [[0.0; 6]; 6];
        for j in 0..6 {
            m[j][j] = if gram[j] > 0.0 {
                gram[j] * (1.0 + REGULARISATION)
            } else {
                1.0
            };
        }
        for (i, ((lim, piece), plane)) in p.limits.iter().zip(&self.pieces).zip(&mut self.planes).enumerate() {
            *plane = lose_curvature(piece, lim, contact_columns(columns, i), &mut m);
        }
        m
    }

    /// Forces, dual value and gradient at `z`, into the trial buffers or the current ones.
    fn evaluate(&mut self, p: &Problem, z: [f64; 6], trial: bool) -> Point {
        let (columns, _) = p.range_rows();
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
        let mut squares = 0.0;
        let contacts = columns.as_chunks::<3>().0.iter().zip(f.as_chunks_mut::<3>().0);
        for (((g, fi), piece), lim) in contacts.zip(pieces.iter_mut()).zip(&p.limits) {
            let v = [dot6(&g[0], &z), dot6(&g[1], &z), dot6(&g[2], &z)];
            let (x, pc) = project_onto_cone(lim, &v);
            for k in 0..3 {
                axpy6(-x[k], &g[k], &mut point.r);
            }
            squares += dot3(&x, &x);
            *fi = x;
            *piece = pc;
        }
        point.theta = dot6(&z, &self.target) - 0.5 * squares;
        point.size = squares.sqrt();
        point.residual = (0..6)
            .map(|j| point.r[j] * point.r[j] * self.inv_gram[j])
            .sum::<f64>()
            .sqrt();
        point
    }

    /// The KKT residual of the final forces, measured, not assumed: stationarity
    /// `2 ||N^T (f + sum_j lambda_j a_j)||` with each contact's multipliers from its piece, their
    /// complementarity and sign.
    fn converged(&mut self, p: &Problem, steps: u32) -> Converged {
        let g = &mut self.trial_f;
        g.copy_from_slice(&self.f);
        let (mut complementarity, mut dual, mut active) = (0.0f64, 0.0f64, 0);
        for (i, piece) in self.pieces.iter().enumerate() {
            let mut row = |kind: Kind, lambda: f64| {
                let (a, _) = p.row(i, kind);
                let gi = local_mut(g, i);
                for k in 0..3 {
                    gi[k] += lambda * a[k];
                }
                complementarity = complementarity.max((lambda * p.value(i, kind, &self.f)).abs());
                dual = dual.max(-lambda);
                active += u32::from(lambda > 0.0);
            };
            let (rows, count) = piece.rows();
            rows[..count].iter().for_each(|&(kind, lambda)| row(kind, lambda));
            if let Piece::Apex { v } = *piece {
                // Multipliers of `f_i = 0`: `v` itself, which must lie in the polar cone.
                let gi = local_mut(g, i);
                for k in 0..3 {
                    gi[k] += v[k];
                }
                let mu = p.limits[i].mu;
                dual = dual.max(mu * (v[1] * v[1] + v[2] * v[2]).sqrt() + v[0]);
                active += u32::from(v != [0.0; 3]);
            }
        }
        let stationarity = transposed_norm(p.n(), p.null_dim(), g);
        let scan = p.scan(&self.f);
        Converged {
            steps,
            kkt: 2.0 * stationarity.max(complementarity).max(dual),
            active,
            scan,
        }
    }
}

/// Subtracts `B_i (I - J_i) B_i^T` from `m`: what contact `i` on its set's boundary takes from
/// the interior's `B_i B_i^T` (the sum of those over all contacts being `diag(sigma^2)`).
/// Returns the plane of a piece held on one row.
fn lose_curvature(piece: &Piece, lim: &Limits, g: &[[f64; 6]; 3], m: &mut [[f64; 6]; 6]) -> Option<Plane> {
    let mut drop = |coef: f64, d: [f64; 3]| {
        let mut x = [0.0; 6];
        for (dk, gk) in d.iter().zip(g) {
            axpy6(*dk, gk, &mut x);
        }
        for (row, &xa) in m.iter_mut().zip(&x) {
            axpy6(-coef * xa, &x, row);
        }
        x
    };
    match *piece {
        Piece::Inside => None,
        // `fn` fixed, `ft` free.
        Piece::Limit { kind, lambda } => {
            let sign = if kind == Kind::MinNormal { -1.0 } else { 1.0 };
            let x = drop(1.0, [sign, 0.0, 0.0]);
            Some(Plane { x, scale: 1.0, lambda })
        }
        // The surface's normal `(-mu, u) / sqrt(1 + mu^2)` is lost, and the tangential direction
        // around the cone moves by `ratio` only.
        Piece::Surface { u, ratio, lambda } => {
            let scale = lim.inv_row_norm * lim.inv_row_norm;
            let x = drop(scale, [-lim.mu, u[0], u[1]]);
            drop(1.0 - ratio, [0.0, -u[1], u[0]]);
            Some(Plane { x, scale, lambda })
        }
        // Only the motion around the rim is left, scaled by `ratio`.
        Piece::Rim { u, ratio, .. } => {
            drop(1.0, [1.0, 0.0, 0.0]);
            drop(1.0, [0.0, u[0], u[1]]);
            drop(1.0 - ratio, [0.0, -u[1], u[0]]);
            None
        }
        Piece::Apex { .. } => {
            for k in 0..3 {
                let mut d = [0.0; 3];
                d[k] = 1.0;
                drop(1.0, d);
            }
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reduction::tests::report_g;
    use crate::settings::{FrictionModel, Settings};

    fn report_problem(min: f64, max: f64) -> Problem {
        let settings = Settings {
            friction_model: FrictionModel::ExactCone,
            ..Settings::default()
        };
        let mut p = Problem::new(3, &settings);
        p.set_grasp_matrix(&report_g(), &[0.3; 3]).unwrap();
        p.set_normal_limits(&[min; 3], &[max; 3]).unwrap();
        p.set_wrench(&[0.1, 0.2, -1.0, 0.05, -0.02, 0.03]).unwrap();
        p.update_particular();
        p
    }

    #[test]
    fn hessian_is_the_derivative_of_the_gradient() {
        for (min, max) in [(0.0, f64::INFINITY), (0.4, 0.9), (0.0, 0.5)] {
            let p = report_problem(min, max);
            let mut d = ConeDual::new(9);
            let _ = d.solve(&p, 0);
            for scale in [1.0, 3.0, 10.0, -2.0] {
                let z0: [f64; 6] = std::array::from_fn(|j| scale * (d.target[j] + 0.1 * j as f64));
                d.evaluate(&p, z0, false);
                let m = d.hessian(&p);
                let h = 1e-6;
                for k in 0..6 {
                    let mut zp = z0;
                    zp[k] += h;
                    let mut zm = z0;
                    zm[k] -= h;
                    let (rp, rm) = (d.evaluate(&p, zp, true).r, d.evaluate(&p, zm, true).r);
                    for j in 0..6 {
                        let fd = -(rp[j] - rm[j]) / (2.0 * h);
                        assert!(
                            (fd - m[j][k]).abs() < 1e-6 * (1.0 + m[j][k].abs()),
                            "{min} {max} {scale} ({j},{k}): fd {fd} vs {}",
                            m[j][k]
                        );
                    }
                }
            }
        }
    }

    /// The crossing step solves its piecewise model, `r - (M + damping D) dz - x min(0, lambda')
    /// = 0` with `lambda' = lambda + scale x . dz < 0` for the crossing contact, and
    /// [`Model::gain`] is that model's value along the step.
    #[test]
    fn crossing_step_solves_its_piecewise_model() {
        let mut crossings = 0;
        for (min, max) in [(0.0, f64::INFINITY), (0.4, 0.9), (0.0, 0.5)] {
            for w in [[0.0, 0.0, -1.0, 0.0, 0.0, 0.0], [0.1, 0.2, -1.0, 0.05, -0.02, 0.03]] {
                let mut p = report_problem(min, max);
                p.set_wrench(&w).unwrap();
                p.update_particular();
                let mut d = ConeDual::new(9);
                let _ = d.solve(&p, 0);
                let gram = *p.range_rows().1;
                for (scale, damping) in [(1.0, 0.0), (1.0, 0.01), (3.0, 0.1), (0.5, 0.01)] {
                    let z: [f64; 6] = std::array::from_fn(|j| scale * d.target[j] * d.inv_gram[j]);
                    let point = d.evaluate(&p, z, false);
                    let base = d.hessian(&p);
                    let mut m = base;
                    (0..6).for_each(|j| m[j][j] += damping * gram[j]);
                    let damped = m;
                    assert!(ldl(&mut m));
                    let mut dz = point.r;
                    ldl_solve(&m, &mut dz);
                    let Some(c) = d.cross(&m, &mut dz) else { continue };
                    crossings += 1;
                    // The crossing contact's plane: its multiplier after the step is the model's.
                    let after = |q: &Plane| q.lambda + q.scale * dot6(&q.x, &dz);
                    let close = |q: &&Plane| (after(q) - (c.lambda + c.change)).abs() <= 1e-12 * c.lambda;
                    let plane = d.planes.iter().flatten().find(close).expect("the crossing plane");
                    let after = after(plane);
                    assert!(after < 0.0 && plane.lambda == c.lambda, "{after} {c:?}");
                    let size = point.r.iter().map(|x| x.abs()).fold(0.0, f64::max);
                    for j in 0..6 {
                        let model = point.r[j] - dot6(&damped[j], &dz) - plane.x[j] * after;
                        assert!(model.abs() <= 1e-12 * size, "({j}) {model} of {size}");
                    }
                    let model = Model::new(&point.r, &dz, damping, &gram, Some(c));
                    for alpha in [0.3, 0.7, 1.0] {
                        let quadratic: f64 = (0..6).map(|j| dz[j] * dot6(&base[j], &dz)).sum();
                        let beyond = (plane.lambda + alpha * plane.scale * dot6(&plane.x, &dz)).min(0.0);
                        let expected = alpha * dot6(&point.r, &dz)
                            - 0.5 * alpha * alpha * quadratic
                            - 0.5 * beyond * beyond / plane.scale;
                        let gain = model.gain(alpha);
                        assert!(
                            (gain - expected).abs() <= 1e-12 * expected.abs().max(1.0),
                            "{alpha}: {gain} vs {expected}"
                        );
                    }
                }
            }
        }
        assert!(crossings >= 3, "{crossings} crossings");
    }

    /// The fast path does solve the report's Example 1 (the cutting planes would hide a
    /// regression here), and hands a wrench no grasp holds back within its step limit.
    #[test]
    fn example_1_converges_and_an_impossible_wrench_is_handed_over() {
        let mut p = report_problem(0.0, f64::INFINITY);
        p.set_wrench(&[0.0, 0.0, -1.0, 0.0, 0.0, 0.0]).unwrap();
        p.update_particular();
        let mut d = ConeDual::new(9);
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
