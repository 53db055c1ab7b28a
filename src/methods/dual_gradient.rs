//! Method "dual gradient": the paper's algorithm, faithfully. Projected gradient ascent on
//! `phi(lambda) = -1/4 lambda' R R' lambda + b' lambda`, `lambda >= 0`, from `lambda = 0` or the
//! previous solution, with a constant step, stopped when `||lambda' - lambda|| < eps`; then
//! `h = -1/2 R' lambda`.
//!
//! `R = A N` is never formed: `R' lambda = N' (A' lambda)` and `R h + b = A f - rhs` are
//! evaluated in force space, where `A` is block diagonal, so a step costs `O(n m + n d)`.
//!
//! Method "adaptive gradient" is the variable step the paper names as future work for its
//! iteration: projected ascent along `d = max(0, lambda + alpha grad) - lambda` with the
//! Barzilai–Borwein step `alpha = ||s||^2 / (s . y)` of the last move (`s` the change of `lambda`,
//! `y` that of the gradient), safeguarded by an exact line search along `d` — the dual is a
//! concave quadratic, so the best fraction of `d` is closed-form, `theta = grad . d / (2 ||df||^2)`
//! with `df` the forces' change along `d`, and every step gains. With a step that varies,
//! `||lambda' - lambda|| < eps` no longer bounds the violation, so it stops on the violation
//! itself, `max (R h + b)_j <= eps`, and on the duality gap `-lambda' (R h + b) <= eps ||f||`.

use super::kkt::Kkt;
use super::outcome::Outcome;
use crate::friction::Kind;
use crate::linalg::{axpy, max_symmetric_eigenvalue};
use crate::problem::Problem;
use crate::report::Status;
use crate::settings::Settings;

/// The automatic step is `AUTO_STEP / ||R||_2^2`.
pub const AUTO_STEP: f64 = 3.0;

/// The adaptive method's first step is `ADAPTIVE_STEP / ||R||_2^2 = 1 / L` (the dual's gradient
/// is Lipschitz with `L = ||R||_2^2 / 2`); its later steps are bounded by `[1e-12, 1e12]` times it.
const ADAPTIVE_STEP: f64 = 2.0;
const STEP_RANGE: f64 = 1e12;

/// Dual values the adaptive method's safeguard remembers, and the fraction of the first-order
/// gain a whole step must keep against the best of them.
const MEMORY: usize = 10;
const ARMIJO: f64 = 1e-4;

/// Steps between checks of the iterates' behaviour (divergence, unbounded dual).
const WINDOW: u32 = 64;

/// State of the dual gradient, kept between solves for warm starts.
#[derive(Clone, Debug)]
pub(crate) struct DualGradient {
    /// Contact `i`'s multiplier slots start at `slots[i]`: its pyramid's faces, then the min and
    /// max normal-force rows.
    slots: Vec<usize>,
    lambda: Vec<f64>,
    /// The adaptive method's gradient and direction, one slot per multiplier, and the forces'
    /// change along the direction.
    gradient: Vec<f64>,
    direction: Vec<f64>,
    df: Vec<f64>,
    /// The adaptive method's step at the end of the last solve (0: none yet).
    last_step: f64,
    g: Vec<f64>,
    h: Vec<f64>,
    gram: Vec<f64>,
    norm_r2: f64,
}

impl DualGradient {
    pub(crate) fn new(p: &Problem) -> Self {
        let cols = p.layout().num_forces();
        let mut slots = vec![0];
        for i in 0..p.num_contacts() {
            slots.push(slots[i] + p.contact_faces(i) + 2);
        }
        let count = slots[slots.len() - 1];
        DualGradient {
            slots,
            lambda: vec![0.0; count],
            gradient: vec![0.0; count],
            direction: vec![0.0; count],
            df: vec![0.0; cols],
            last_step: 0.0,
            g: vec![0.0; cols],
            h: vec![0.0; cols],
            gram: vec![0.0; cols * cols],
            norm_r2: 0.0,
        }
    }

    pub(crate) fn reset(&mut self) {
        self.lambda.fill(0.0);
        self.last_step = 0.0;
    }

    /// `||R||_2^2 = lambda_max(sum_i N_i^T (A_i^T A_i) N_i)`, recomputed after any change of the
    /// grasp or the limits. Zeroes the multipliers of constraints that no longer exist.
    pub(crate) fn update(&mut self, p: &Problem) {
        let d = p.null_dim();
        let nt = p.null_basis_transpose();
        self.gram[..d * d].fill(0.0);
        for i in 0..p.num_contacts() {
            let m = p.row_gram(i);
            let (o, width) = (p.layout().offset(i), p.layout().components(i));
            for (r, mr) in m.iter().take(width).enumerate() {
                for (c, &mrc) in mr.iter().take(width).enumerate() {
                    let (cr, cc) = (o + r, o + c);
                    for b in 0..d {
                        let coef = mrc * nt[b + d * cc];
                        let col = &mut self.gram[d * b..d * (b + 1)];
                        axpy(coef, &nt[d * cr..d * (cr + 1)], col);
                    }
                }
            }
            let base = self.slots[i] + p.contact_faces(i);
            let set = p.friction_set(i);
            if !set.has_min() {
                self.lambda[base] = 0.0;
            }
            if !set.has_max() {
                self.lambda[base + 1] = 0.0;
            }
        }
        self.last_step = 0.0;
        self.norm_r2 = if d == 0 {
            0.0
        } else {
            max_symmetric_eigenvalue(&mut self.gram[..d * d], d)
        };
    }

    /// The step the method uses: the given one, or `AUTO_STEP / ||R||_2^2`.
    pub(crate) fn step(&self, settings: &Settings) -> f64 {
        self.given_or(settings, AUTO_STEP)
    }

    /// The given step, or `factor / ||R||_2^2` (1 where `R` vanishes).
    fn given_or(&self, settings: &Settings, factor: f64) -> f64 {
        if settings.step_size > 0.0 {
            settings.step_size
        } else if self.norm_r2 > 0.0 {
            factor / self.norm_r2
        } else {
            1.0
        }
    }

    /// The constraints of contact `i` with their multiplier slots.
    fn rows(&self, p: &Problem, i: usize) -> impl Iterator<Item = (usize, Kind)> + use<> {
        rows(&self.slots, p, i)
    }

    /// `f = f_p + N h` with `h = -1/2 N^T A^T lambda`, for the current multipliers.
    fn primal(&mut self, p: &Problem, f: &mut [f64]) {
        primal(p, &self.slots, &self.lambda, (&mut self.g, &mut self.h), f);
    }

    /// One projected ascent step; returns `||lambda' - lambda||`.
    fn ascend(&mut self, p: &Problem, f: &[f64], alpha: f64) -> f64 {
        let mut delta2 = 0.0;
        for i in 0..p.num_contacts() {
            for (j, kind) in self.rows(p, i) {
                let grad = p.value(i, kind, f);
                let next = (self.lambda[j] + alpha * grad).max(0.0);
                delta2 += (next - self.lambda[j]).powi(2);
                self.lambda[j] = next;
            }
        }
        delta2.sqrt()
    }

    /// Solves from the warm start. When the multipliers' steps stop shrinking, `certify` is asked
    /// once whether the wrench is infeasible (the reason if so).
    pub(crate) fn solve(
        &mut self,
        p: &mut Problem,
        f: &mut [f64],
        settings: &Settings,
        mut certify: impl FnMut(&mut Problem) -> Option<&'static str>,
    ) -> Outcome {
        p.update_particular();
        let alpha = self.step(settings);
        let unstable = alpha * self.norm_r2 >= 4.0 * (1.0 - 1e-12);
        let mut window_delta = f64::INFINITY;
        let mut feasibility_checked = false;
        let mut iterations = 0;
        let status = loop {
            self.primal(p, f);
            let delta = self.ascend(p, f, alpha);
            iterations += 1;
            if !delta.is_finite() || delta > 1e150 {
                break Status::Diverged;
            }
            if delta < settings.tolerance {
                self.primal(p, f);
                break Status::Optimal;
            }
            if iterations >= settings.max_iterations {
                break Status::MaxIterations;
            }
            if iterations % WINDOW == 0 {
                // Above the stability limit, iterates that stop settling either grow or, held by
                // the projection, oscillate for ever: both mean the step is too large.
                let settling = delta < 0.5 * window_delta;
                if unstable && !settling {
                    break Status::Diverged;
                }
                // A multiplier step that stops shrinking is the signature of an unbounded dual
                // (an infeasible wrench): confirm once with a certificate.
                if !settling && !feasibility_checked {
                    feasibility_checked = true;
                    if let Some(why) = certify(p) {
                        break Status::Infeasible(why);
                    }
                }
                window_delta = delta;
            }
        };
        self.finish(p, f, status, iterations)
    }

    /// The first step of the adaptive method: the given one, or `ADAPTIVE_STEP / ||R||_2^2`.
    fn adaptive_step(&self, settings: &Settings) -> f64 {
        self.given_or(settings, ADAPTIVE_STEP)
    }

    /// Solves by the adaptive method from the warm start, stopped on the violation and the gap
    /// (module doc). When the violation stops shrinking, `certify` is asked once whether the
    /// wrench is infeasible.
    pub(crate) fn solve_adaptive(
        &mut self,
        p: &mut Problem,
        f: &mut [f64],
        settings: &Settings,
        mut certify: impl FnMut(&mut Problem) -> Option<&'static str>,
    ) -> Outcome {
        p.update_particular();
        let first = self.adaptive_step(settings);
        let eps = settings.tolerance;
        // A warm start keeps the last solve's step too, as it keeps its multipliers.
        let mut alpha = if self.last_step > 0.0 { self.last_step } else { first };
        self.primal(p, f);
        // The dual's last values, relative to its start: a step may lose against the latest one
        // as long as it gains against the best of these (a non-monotone safeguard, which keeps
        // the Barzilai-Borwein steps' speed).
        let mut recent = Recent::default();
        let mut window_violation = f64::INFINITY;
        let mut feasibility_checked = false;
        let mut iterations = 0;
        let status = loop {
            let (violation, gap) = self.gradient_at(p, f);
            if !(violation.is_finite() && gap.is_finite()) {
                break Status::Diverged;
            }
            if violation <= eps && gap <= eps * crate::linalg::norm(f) {
                break Status::Optimal;
            }
            if iterations >= settings.max_iterations {
                break Status::MaxIterations;
            }
            if iterations % WINDOW == 0 && iterations > 0 {
                // The forces follow lambda by steps; recomputing them keeps round-off from
                // accumulating.
                self.primal(p, f);
                // An unbounded dual (an infeasible wrench) leaves the violation where it is:
                // confirm once with a certificate.
                if violation > 0.5 * window_violation && !feasibility_checked {
                    feasibility_checked = true;
                    if let Some(why) = certify(p) {
                        break Status::Infeasible(why);
                    }
                }
                window_violation = violation;
            }
            alpha = self
                .adaptive_step_along(p, f, alpha, &mut recent)
                .clamp(first / STEP_RANGE, first * STEP_RANGE);
            iterations += 1;
        };
        self.last_step = alpha;
        self.finish(p, f, status, iterations)
    }

    /// The dual's gradient at the current multipliers, whose forces are `f` (the rows' values),
    /// into `gradient`; returns the largest violation and the duality gap's magnitude.
    fn gradient_at(&mut self, p: &Problem, f: &[f64]) -> (f64, f64) {
        let (mut violation, mut gap) = (0.0f64, 0.0);
        for i in 0..p.num_contacts() {
            for (j, kind) in rows(&self.slots, p, i) {
                let value = p.value(i, kind, f);
                self.gradient[j] = value;
                violation = violation.max(value);
                gap -= self.lambda[j] * value;
            }
        }
        (violation, gap.abs())
    }

    /// One step: the projected direction at step `alpha`, taken whole if the dual gains enough
    /// against the best of its `recent` values (the latest first), else only to the maximiser
    /// along it; moves `lambda` and `f` and returns the Barzilai–Borwein step of that move.
    fn adaptive_step_along(&mut self, p: &Problem, f: &mut [f64], alpha: f64, recent: &mut Recent) -> f64 {
        let (mut ascent, mut length2) = (0.0, 0.0);
        for ((d, &l), &g) in self.direction.iter_mut().zip(&self.lambda).zip(&self.gradient) {
            *d = (l + alpha * g).max(0.0) - l;
            ascent += g * *d;
            length2 += *d * *d;
        }
        // The forces' change along d: df = N h(d), h(d) = -1/2 N^T A^T d (no f_p).
        direction_forces(
            p,
            &self.slots,
            &self.direction,
            (&mut self.g, &mut self.h),
            &mut self.df,
        );
        let curvature = self.df.iter().map(|x| x * x).sum::<f64>();
        // phi(lambda + theta d) = phi + theta ascent - theta^2 curvature.
        let gain = |theta: f64| theta * ascent - theta * theta * curvature;
        let theta = if gain(1.0) >= recent.best() - recent.latest() + ARMIJO * ascent || curvature <= 0.0 {
            1.0
        } else {
            (0.5 * ascent / curvature).min(1.0)
        };
        recent.push(recent.latest() + gain(theta));
        for (l, d) in self.lambda.iter_mut().zip(&self.direction) {
            *l = (*l + theta * d).max(0.0);
        }
        axpy(theta, &self.df, f);
        // s = theta d and y = 1/2 R R^T s give s . s / s . y = ||d||^2 / (2 ||df||^2).
        if curvature > 0.0 {
            0.5 * length2 / curvature
        } else {
            alpha
        }
    }

    fn finish(&mut self, p: &Problem, f: &[f64], status: Status, iterations: u32) -> Outcome {
        // The multipliers are the paper's: g = 2f + A^T lambda as it is.
        let mut kkt = Kkt::paper();
        for (gc, &fc) in self.g.iter_mut().zip(f) {
            *gc = 2.0 * fc;
        }
        for i in 0..p.num_contacts() {
            for (j, kind) in self.rows(p, i) {
                let l = self.lambda[j];
                if l > 0.0 {
                    let (a, _) = p.row(i, kind);
                    axpy(l, &a, &mut self.g[p.layout().range(i)]);
                    kkt.row(l, p.value(i, kind, f));
                }
            }
        }
        Outcome::measured(status, iterations, kkt.residual(p.null_basis(), p.null_dim(), &self.g))
    }
}

impl DualGradient {
    pub(crate) fn norm_r2(&self) -> f64 {
        self.norm_r2
    }
}

/// The constraints of contact `i` with their multiplier slots (from `slots[i]`: its faces
/// faces, then the min and max normal-force rows).
fn rows(slots: &[usize], p: &Problem, i: usize) -> impl Iterator<Item = (usize, Kind)> + use<> {
    let (m, base) = (p.contact_faces(i), slots[i]);
    let set = *p.friction_set(i);
    (0..m)
        .map(move |k| (base + k, Kind::Face(k as u32)))
        .chain(set.has_min().then_some((base + m, Kind::MinNormal)))
        .chain(set.has_max().then_some((base + m + 1, Kind::MaxNormal)))
}

/// `h = -1/2 N^T A^T lambda` into `h` (`g`: scratch of the force space).
fn reduced(p: &Problem, slots: &[usize], lambda: &[f64], g: &mut [f64], h: &mut [f64]) {
    g.fill(0.0);
    for i in 0..p.num_contacts() {
        for (j, kind) in rows(slots, p, i) {
            if lambda[j] != 0.0 {
                let (a, _) = p.row(i, kind);
                axpy(-0.5 * lambda[j], &a, &mut g[p.layout().range(i)]);
            }
        }
    }
    p.project(g, h);
}

/// `f = f_p + N h` with `h = -1/2 N^T A^T lambda`, in the scratch buffers `(g, h)`.
fn primal(p: &Problem, slots: &[usize], lambda: &[f64], (g, h): (&mut [f64], &mut [f64]), f: &mut [f64]) {
    reduced(p, slots, lambda, g, h);
    p.force_from_h(h, f);
}

/// The adaptive method's last [`MEMORY`] dual values (relative to its start), in a ring.
#[derive(Clone, Copy, Debug, Default)]
struct Recent {
    values: [f64; MEMORY],
    latest: usize,
}

impl Recent {
    fn latest(&self) -> f64 {
        self.values[self.latest]
    }

    fn best(&self) -> f64 {
        self.values.iter().fold(f64::NEG_INFINITY, |m, &x| m.max(x))
    }

    fn push(&mut self, value: f64) {
        self.latest = (self.latest + 1) % MEMORY;
        self.values[self.latest] = value;
    }
}

/// The forces' change `df = N h(d)`, `h(d) = -1/2 N^T A^T d`, of a change `d` of the
/// multipliers, in the scratch buffers `(g, h)`.
fn direction_forces(p: &Problem, slots: &[usize], d: &[f64], (g, h): (&mut [f64], &mut [f64]), df: &mut [f64]) {
    reduced(p, slots, d, g, h);
    df.fill(0.0);
    p.add_null_combination(h, df);
}
