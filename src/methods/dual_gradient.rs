//! Method "dual gradient": the paper's algorithm, faithfully. Projected gradient ascent on
//! `phi(lambda) = -1/4 lambda' R R' lambda + b' lambda`, `lambda >= 0`, from `lambda = 0` or the
//! previous solution, with a constant step, stopped when `||lambda' - lambda|| < eps`; then
//! `h = -1/2 R' lambda`.
//!
//! `R = A N` is never formed: `R' lambda = N' (A' lambda)` and `R h + b = A f - rhs` are
//! evaluated in force space, where `A` is block diagonal, so a step costs `O(n m + n d)`.

use super::kkt::Kkt;
use super::outcome::Outcome;
use crate::friction::Kind;
use crate::geometry::layout::Layout;
use crate::linalg::{axpy, max_symmetric_eigenvalue};
use crate::problem::Problem;
use crate::report::Status;
use crate::settings::Settings;

/// The automatic step is `AUTO_STEP / ||R||_2^2`.
pub const AUTO_STEP: f64 = 3.0;

/// Steps between checks of the iterates' behaviour (divergence, unbounded dual).
const WINDOW: u32 = 64;

/// State of the dual gradient, kept between solves for warm starts.
#[derive(Clone, Debug)]
pub(crate) struct DualGradient {
    /// Multiplier slots per contact: `m` faces, then the min and max normal-force rows.
    per_contact: usize,
    lambda: Vec<f64>,
    g: Vec<f64>,
    h: Vec<f64>,
    gram: Vec<f64>,
    norm_r2: f64,
}

impl DualGradient {
    pub(crate) fn new(layout: &Layout, faces: usize) -> Self {
        let (n, cols) = (layout.num_contacts(), layout.num_forces());
        DualGradient {
            per_contact: faces + 2,
            lambda: vec![0.0; n * (faces + 2)],
            g: vec![0.0; cols],
            h: vec![0.0; cols],
            gram: vec![0.0; cols * cols],
            norm_r2: 0.0,
        }
    }

    pub(crate) fn reset(&mut self) {
        self.lambda.fill(0.0);
    }

    /// `||R||_2^2 = lambda_max(sum_i N_i^T (A_i^T A_i) N_i)`, recomputed after any change of the
    /// grasp or the limits. Zeroes the multipliers of constraints that no longer exist.
    pub(crate) fn update(&mut self, p: &Problem) {
        let d = p.null_dim();
        let nt = p.null_basis_transpose();
        self.gram[..d * d].fill(0.0);
        for i in 0..p.num_contacts() {
            let m = p.row_gram(i);
            let o = p.layout().offset(i);
            for (r, mr) in m.iter().enumerate() {
                for (c, &mrc) in mr.iter().enumerate() {
                    let (cr, cc) = (o + r, o + c);
                    for b in 0..d {
                        let coef = mrc * nt[b + d * cc];
                        let col = &mut self.gram[d * b..d * (b + 1)];
                        axpy(coef, &nt[d * cr..d * (cr + 1)], col);
                    }
                }
            }
            let base = i * self.per_contact + p.faces();
            let set = p.friction_set(i);
            if !set.has_min() {
                self.lambda[base] = 0.0;
            }
            if !set.has_max() {
                self.lambda[base + 1] = 0.0;
            }
        }
        self.norm_r2 = if d == 0 {
            0.0
        } else {
            max_symmetric_eigenvalue(&mut self.gram[..d * d], d)
        };
    }

    /// The step the method uses: the given one, or `AUTO_STEP / ||R||_2^2`.
    pub(crate) fn step(&self, settings: &Settings) -> f64 {
        if settings.step_size > 0.0 {
            settings.step_size
        } else if self.norm_r2 > 0.0 {
            AUTO_STEP / self.norm_r2
        } else {
            1.0
        }
    }

    /// The constraints of contact `i` with their multiplier slots.
    fn rows(&self, p: &Problem, i: usize) -> impl Iterator<Item = (usize, Kind)> + use<> {
        let (m, base) = (p.faces(), i * self.per_contact);
        let set = *p.friction_set(i);
        (0..m)
            .map(move |k| (base + k, Kind::Face(k as u32)))
            .chain(set.has_min().then_some((base + m, Kind::MinNormal)))
            .chain(set.has_max().then_some((base + m + 1, Kind::MaxNormal)))
    }

    /// `f = f_p + N h` with `h = -1/2 N^T A^T lambda`.
    fn primal(&mut self, p: &Problem, f: &mut [f64]) {
        self.g.fill(0.0);
        for i in 0..p.num_contacts() {
            for (j, kind) in self.rows(p, i) {
                if self.lambda[j] != 0.0 {
                    let (a, _) = p.row(i, kind);
                    axpy(-0.5 * self.lambda[j], &a, &mut self.g[p.layout().range(i)]);
                }
            }
        }
        p.project(&self.g, &mut self.h);
        p.force_from_h(&self.h, f);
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
