//! Newton's method on the dual of `max_wrench` for smooth sets (docs/design.md §7).
//!
//! The program's dual is `min_y sum_i psi_i(sigma_i(y))  s.t.  d . y = 1`, with
//! `sigma_i(y) = max_{e in K_i, e_n = 1} -(D G_i e) . y` (for a round cone
//! `-a_0 . y + mu ||(a_k . y)_k||`, `a_k = D G_i e_k`) and `psi_i(t) = fmax_i t` above 0,
//! `fmin_i t` below. Once the column generation's forces show which contacts press at a limit
//! (a fixed weight on `sigma_i`), which between them (`sigma_i(y) = 0`, the normal force its
//! multiplier), and which sit strictly inside their cone (`a_k . y = 0` for every tangential
//! `k`), the optimal `y` solves a smooth system of at most 12 unknowns, and Newton's method
//! reaches it in a few steps where the generation would take dozens of rounds. The result is
//! used through its Lagrangian bound, its best edges and, when it converged to forces inside
//! their sets and limits, the multiple those forces hold: a wrong guess of the structure costs
//! time, never the answer.

use super::Grasp;
use super::sets::{ContactSet, Local};
use crate::linalg::{add_outer6_lower, axpy6, dot, norm};

/// Newton steps at most.
const STEPS: usize = 8;
/// The shortest fraction of a Newton step the backtracking tries.
const MIN_STEP: f64 = 0.25;
/// After this many steps, a residual above [`SLOW_DECREASE`] times the first ends the method.
const SLOW_STEPS: usize = 3;
/// See [`SLOW_STEPS`]: Newton's method converges fast from a right structure, or not at all.
const SLOW_DECREASE: f64 = 1e-3;
/// Relative residual at which Newton's method has converged.
const CONVERGED: f64 = 1e-14;
/// A contact whose force uses more than this fraction of its friction counts as on its cone's
/// boundary (a generation's combined force lies just inside).
const ON_BOUNDARY: f64 = 0.95;
/// Relative distance of a normal force from a limit within which it counts as at the limit.
const AT_LIMIT: f64 = 1e-9;
/// Added to the Hessian's diagonal, relative to its size: the directions no condition fixes
/// (a degenerate optimum's face of duals) stay where the generation's duals put them.
const REGULARISATION: f64 = 1e-12;
/// Damping of the Hessian's diagonal per unit residual (see [`Dual::newton`]).
const DAMPING: f64 = 0.1;
/// Relative violation of a set or limit that the polished forces may show (round-off).
const FEASIBLE: f64 = 1e-12;
/// Weight of the multipliers' distance from the generation's (see [`System::condition`]).
const PROXIMAL: f64 = 1e-13;
/// Unknowns at most: `y` and six conditions (more would over-determine `y`).
const SIZE: usize = 12;

/// What the dual asks of one contact, from where its force lies.
#[derive(Clone, Copy, Debug)]
enum Role {
    /// `weight * sigma_i(y)` in the objective (the contact at a limit, on its cone's boundary).
    Weighted(f64),
    /// `sigma_i(y) = 0` (on the boundary, between its limits).
    Balanced,
    /// `a_k . y = 0` for the tangential `k` (inside its cone), and for the normal too when
    /// between its limits; at a limit, `weight * (-a_0 . y)` in the objective.
    Inside { weight: Option<f64> },
}

/// A used contact as the Newton system reads it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Part {
    role: Role,
    contact: usize,
    /// `a_k = D G_i e_k` for the contact's components `k < width`.
    a: [[f64; 6]; 4],
    width: usize,
    /// The cone's coefficient (unused for a frictionless contact).
    mu: f64,
}

impl Default for Part {
    fn default() -> Self {
        Part {
            role: Role::Balanced,
            contact: 0,
            a: [[0.0; 6]; 4],
            width: 0,
            mu: 0.0,
        }
    }
}

impl Part {
    /// The components whose conditions this part adds, from the first.
    fn conditions(&self) -> std::ops::Range<usize> {
        match self.role {
            Role::Weighted(_) => 0..0,
            Role::Balanced => 0..1,
            Role::Inside { weight } => usize::from(weight.is_some())..self.width,
        }
    }
}

/// The problem's pieces that the Newton system reads.
pub(super) struct Dual<'a> {
    pub(super) grasp: &'a Grasp<'a>,
    /// `s`'s column `d`.
    pub(super) d: &'a [f64; 6],
    /// Contact `i`'s limits in the program's units.
    pub(super) limits: &'a dyn Fn(usize) -> (f64, f64),
}

/// Newton's method's end: duals whose Lagrangian bound the caller takes, and when it converged
/// to forces in their sets and limits, the multiple `s` they hold (a lower bound).
pub(super) struct Polished {
    pub(super) y: [f64; 6],
    pub(super) value: Option<f64>,
}

/// The linear system of one Newton step: `J dz = r`, `z = (y, multipliers)`, `r` the residual.
struct System {
    j: [[f64; SIZE]; SIZE],
    r: [f64; SIZE],
    /// Conditions so far (rows after the first six).
    p: usize,
    /// The point and the first multipliers.
    z: [f64; SIZE],
    start: [f64; SIZE],
}

impl System {
    /// The multiplier of the next condition.
    fn lambda(&self) -> f64 {
        self.z[6 + self.p]
    }

    /// A condition with gradient `a` and value `value`: its column and row of `J`, its value in
    /// `r`, and `lambda a` in the stationarity rows. A proximal term `PROXIMAL (lambda -
    /// lambda_0)` keeps the multipliers that the conditions leave free (a degenerate optimum's
    /// face of forces) at the generation's, whose forces lie in their sets.
    fn condition(&mut self, a: &[f64; 6], value: f64) {
        let row = 6 + self.p;
        let lambda = self.z[row];
        for k in 0..6 {
            self.j[row][k] = a[k];
            self.j[k][row] = a[k];
            self.r[k] += lambda * a[k];
        }
        self.j[row][row] = -PROXIMAL;
        self.r[row] = value - PROXIMAL * (lambda - self.start[row]);
        self.p += 1;
    }
}

impl Dual<'_> {
    /// Contact `i`'s part from its combined force `f` (`None`: unused).
    fn part(&self, i: usize, f: &Local, largest: f64) -> Option<Part> {
        let (lo, hi) = (self.limits)(i);
        // Unused only without a minimum (else it presses at its minimum, however small).
        if lo == 0.0 && (f[0].is_nan() || f[0] <= AT_LIMIT * largest) {
            return None;
        }
        let at = if f[0] >= hi * (1.0 - AT_LIMIT) {
            Some(hi)
        } else if f[0] <= lo * (1.0 + AT_LIMIT) {
            Some(lo)
        } else {
            None
        };
        let set = self.grasp.set(i);
        let width = set.width();
        let mu = match set {
            ContactSet::Cone { mu, .. } => mu,
            _ => 0.0,
        };
        let boundary = mu > 0.0 && width > 1 && set.friction_use(f) > ON_BOUNDARY * f[0];
        let mut part = Part {
            role: match (boundary, at) {
                (true, Some(w)) => Role::Weighted(w),
                (true, None) => Role::Balanced,
                (false, weight) => Role::Inside { weight },
            },
            contact: i,
            width,
            mu,
            ..Part::default()
        };
        for (k, ak) in part.a[..width].iter_mut().enumerate() {
            let mut e = [0.0; 4];
            e[k] = 1.0;
            self.grasp.wrench(i, &e, ak);
        }
        Some(part)
    }

    /// Newton's method from the duals `y` and the contacts' forces (which give the structure and
    /// the first multipliers), `parts` a buffer of one entry per contact; `None` when the
    /// structure has more conditions than `y` has components or Newton's method fails.
    pub(super) fn solve(&self, forces: &[Local], y: &[f64; 6], value: f64, parts: &mut [Part]) -> Option<Polished> {
        let largest = forces.iter().fold(0.0, |s: f64, f| s.max(f[0]));
        let mut used = 0;
        for (i, f) in forces.iter().enumerate() {
            if let Some(part) = self.part(i, f, largest) {
                parts[used] = part;
                used += 1;
            }
        }
        let parts = &mut parts[..used];
        let first = self.newton(parts, forces, y, value)?;
        if first.value.is_some() {
            return Some(first);
        }
        // A contact on its cone's boundary in the generation's forces may lie inside at the
        // optimum (its friction not all used), where its tangential dual vanishes and the
        // boundary's system is singular: once more with the boundary contact whose friction
        // weighs least in its support at `y` taken as inside.
        let Some(k) = weakest(parts, y) else { return Some(first) };
        parts[k].role = match parts[k].role {
            Role::Weighted(w) => Role::Inside { weight: Some(w) },
            _ => Role::Inside { weight: None },
        };
        let second = self.newton(parts, forces, y, value);
        Some(second.filter(|p| p.value.is_some()).unwrap_or(first))
    }

    /// Newton's method on the structure `parts` from the duals `y`, the forces (the first
    /// multipliers) and the program's value.
    fn newton(&self, parts: &[Part], forces: &[Local], y: &[f64; 6], value: f64) -> Option<Polished> {
        let mut z = [0.0; SIZE];
        z[..6].copy_from_slice(y);
        // First multipliers: the stationarity rows read `-D G f - nu d = 0`, so a balanced
        // contact's is its normal force (its gradient is `-D G_i e`), an inside one's its force
        // components negated; d's is `-s`.
        let mut p = 0;
        for part in parts {
            let sign = if let Role::Balanced = part.role { 1.0 } else { -1.0 };
            for k in part.conditions() {
                if 6 + p >= SIZE - 1 {
                    return None;
                }
                z[6 + p] = sign * forces[part.contact][k];
                p += 1;
            }
        }
        z[6 + p] = -value;
        let size = 7 + p;
        let start = z;
        let mut system = self.system(parts, &z, &start)?;
        let mut residual = norm(&system.r[..size]);
        let first = residual;
        for step in 0..STEPS {
            let scale = z[6..size].iter().fold(1.0, |s: f64, x| s.max(x.abs()));
            if residual <= CONVERGED * scale {
                return Some(Polished {
                    y: std::array::from_fn(|k| z[k]),
                    value: self.feasible(parts, &z).then(|| -z[size - 1]),
                });
            }
            // Newton's method converges fast or (a wrong structure) not at all.
            if step >= SLOW_STEPS && residual > SLOW_DECREASE * first {
                break;
            }
            // Levenberg-Marquardt damping: along a degenerate optimum's face of duals the
            // Hessian vanishes, and an undamped step would leave the face for its edge.
            for k in 0..6 {
                system.j[k][k] += DAMPING * residual;
            }
            let step = solve_dense(&mut system.j, &mut system.r, size)?;
            // Backtracking on the residual's norm: from the generation's crude forces the full
            // step can overshoot a cone's curvature.
            let mut t = 1.0;
            loop {
                let trial: [f64; SIZE] = std::array::from_fn(|k| z[k] - t * step[k]);
                if let Some(next) = self.system(parts, &trial, &start) {
                    let r = norm(&next.r[..size]);
                    if r < (1.0 - 1e-4 * t) * residual {
                        (z, system, residual) = (trial, next, r);
                        break;
                    }
                }
                t *= 0.5;
                if t < MIN_STEP {
                    return Some(Polished {
                        y: std::array::from_fn(|k| z[k]),
                        value: None,
                    });
                }
            }
        }
        Some(Polished {
            y: std::array::from_fn(|k| z[k]),
            value: None,
        })
    }

    /// Whether the forces that Newton's method's multipliers `z` give lie in their sets and
    /// limits (a contact on its cone's boundary takes its best edge for `y`, so only its normal
    /// force needs a check); they balance `s = -z_d` to the converged residual.
    fn feasible(&self, parts: &[Part], z: &[f64; SIZE]) -> bool {
        let mut p = 6;
        parts.iter().all(|part| {
            let range = part.conditions();
            let multipliers = &z[p..p + range.len()];
            p += range.len();
            let (lo, hi) = (self.limits)(part.contact);
            let within = |fn_: f64| fn_ >= lo - FEASIBLE * (1.0 + lo) && fn_ <= hi + FEASIBLE * (1.0 + hi);
            match part.role {
                Role::Weighted(_) => true,
                Role::Balanced => within(multipliers[0]),
                Role::Inside { weight } => {
                    let fn_ = weight.unwrap_or_else(|| -multipliers[0]);
                    let tangential = &multipliers[usize::from(weight.is_none())..];
                    within(fn_) && dot(tangential, tangential).sqrt() <= part.mu * fn_ * (1.0 + FEASIBLE)
                }
            }
        })
    }

    /// The Newton system at `z`.
    fn system(&self, parts: &[Part], z: &[f64; SIZE], start: &[f64; SIZE]) -> Option<System> {
        let y: [f64; 6] = std::array::from_fn(|k| z[k]);
        let mut s = System {
            j: [[0.0; SIZE]; SIZE],
            r: [0.0; SIZE],
            p: 0,
            z: *z,
            start: *start,
        };
        for part in parts {
            let a = &part.a;
            match part.role {
                Role::Inside { weight } => {
                    if let Some(w) = weight {
                        for k in 0..6 {
                            s.r[k] -= w * a[0][k];
                        }
                    }
                    for k in part.conditions() {
                        s.condition(&a[k], dot(&a[k], &y));
                    }
                }
                Role::Weighted(_) | Role::Balanced => {
                    let (sigma, gradient, hessian) = cone_support(&a[..part.width], part.mu, &y)?;
                    let weight = match part.role {
                        Role::Weighted(w) => {
                            for k in 0..6 {
                                s.r[k] += w * gradient[k];
                            }
                            w
                        }
                        _ => {
                            let lambda = s.lambda();
                            s.condition(&gradient, sigma);
                            lambda
                        }
                    };
                    // The Hessian's lower triangle, mirrored into the symmetric block of `J`.
                    for p in 0..6 {
                        for q in 0..=p {
                            s.j[p][q] += weight * hessian[p][q];
                            if q < p {
                                s.j[q][p] += weight * hessian[p][q];
                            }
                        }
                    }
                }
            }
        }
        s.condition(self.d, dot(self.d, &y) - 1.0);
        let size: f64 = (0..6).map(|k| s.j[k][k].abs()).sum::<f64>().max(1.0);
        for k in 0..6 {
            s.j[k][k] += REGULARISATION * size;
        }
        Some(s)
    }
}

/// The part on its cone's boundary whose friction weighs least in its support at `y`:
/// `mu ||(a_k . y)_k||` against `|a_0 . y|`.
fn weakest(parts: &[Part], y: &[f64; 6]) -> Option<usize> {
    let weight = |part: &Part| {
        let t: f64 = part.a[1..part.width].iter().map(|a| dot(a, y).powi(2)).sum();
        let friction = part.mu * t.sqrt();
        friction / (friction + dot(&part.a[0], y).abs())
    };
    (0..parts.len())
        .filter(|&k| !matches!(parts[k].role, Role::Inside { .. }))
        .min_by(|&a, &b| weight(&parts[a]).total_cmp(&weight(&parts[b])))
}

/// `sigma(y) = -a_0 . y + mu ||(a_k . y)_k||` of a round cone, its gradient and its Hessian's
/// lower triangle (`None` at the apex of the norm, where it has neither).
fn cone_support(a: &[[f64; 6]], mu: f64, y: &[f64; 6]) -> Option<(f64, [f64; 6], [[f64; 6]; 6])> {
    let t: [f64; 3] = std::array::from_fn(|k| if k + 1 < a.len() { dot(&a[k + 1], y) } else { 0.0 });
    let rho = dot(&t, &t).sqrt();
    if rho.is_nan() || rho <= 0.0 {
        return None;
    }
    let mut along = [0.0; 6];
    for (ak, tk) in a[1..].iter().zip(&t) {
        axpy6(tk / rho, ak, &mut along);
    }
    let gradient: [f64; 6] = std::array::from_fn(|p| -a[0][p] + mu * along[p]);
    let mut hessian = [[0.0; 6]; 6];
    for ak in &a[1..] {
        add_outer6_lower(mu / rho, ak, &mut hessian);
    }
    add_outer6_lower(-mu / rho, &along, &mut hessian);
    Some((-dot(&a[0], y) + mu * rho, gradient, hessian))
}

/// Solves `J x = r` (the first `n` rows and columns) by Gaussian elimination with partial
/// pivoting; `None` when singular.
fn solve_dense(j: &mut [[f64; SIZE]; SIZE], r: &mut [f64; SIZE], n: usize) -> Option<[f64; SIZE]> {
    for c in 0..n {
        let pivot = (c..n).max_by(|&a, &b| j[a][c].abs().total_cmp(&j[b][c].abs()))?;
        if j[pivot][c].is_nan() || j[pivot][c] == 0.0 {
            return None;
        }
        j.swap(c, pivot);
        r.swap(c, pivot);
        for row in c + 1..n {
            let l = j[row][c] / j[c][c];
            if l != 0.0 {
                for k in c..n {
                    j[row][k] -= l * j[c][k];
                }
                r[row] -= l * r[c];
            }
        }
    }
    let mut x = [0.0; SIZE];
    for c in (0..n).rev() {
        let tail: f64 = (c + 1..n).map(|k| j[c][k] * x[k]).sum();
        x[c] = (r[c] - tail) / j[c][c];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}
