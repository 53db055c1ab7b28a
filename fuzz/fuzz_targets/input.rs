//! Turns fuzzer bytes into grasp problems that are mostly sensible, sometimes hostile (NaN, inf,
//! 1e308, zero vectors, degenerate counts), and checks every success independently of the
//! library's own report, and warm-started optima against cold ones.

use graspforce::{Contact, ContactModel, FrictionModel, Method, Settings, Solver, Status};

pub struct Bytes<'a>(pub &'a [u8]);

impl Bytes<'_> {
    pub fn byte(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }

    /// Mostly a value in [-2, 2]; sometimes a special one.
    pub fn f64(&mut self) -> f64 {
        let sel = self.byte();
        let raw = u16::from_le_bytes([self.byte(), self.byte()]);
        let plain = raw as f64 / 16384.0 - 2.0;
        match sel {
            0..=219 => plain,
            220 => f64::NAN,
            221 => f64::INFINITY,
            222 => f64::NEG_INFINITY,
            223 => 0.0,
            224 => 1e308,
            225 => -1e308,
            226 => 1e-308,
            227 => plain * 1e9,
            228 => plain * 1e-9,
            229 => plain * 1e100,
            _ => f64::from_bits(u64::from(raw) << 48 | u64::from(raw)),
        }
    }

    pub fn vec3(&mut self) -> [f64; 3] {
        [self.f64(), self.f64(), self.f64()]
    }

    pub fn contact(&mut self) -> Contact {
        let position = self.vec3();
        let normal = self.vec3();
        let tangent = if self.byte() < 128 { [0.0; 3] } else { self.vec3() };
        let friction = self.f64().abs() + if self.byte() < 250 { 0.05 } else { 0.0 };
        Contact {
            position,
            normal,
            tangent,
            friction,
        }
    }

    pub fn settings(&mut self) -> Settings {
        let friction_model = match self.byte() % 3 {
            0 => FrictionModel::OuterPyramid,
            1 => FrictionModel::InnerPyramid,
            _ => FrictionModel::ExactCone,
        };
        let method = match self.byte() % 8 {
            0 => Method::DualGradient,
            1 => Method::AdaptiveGradient,
            2 => Method::ActiveSet,
            _ => Method::Exact,
        };
        let limits = self.byte();
        Settings {
            friction_model,
            pyramid_faces: u32::from(self.byte() % 70),
            method,
            step_size: if self.byte() < 200 { 0.0 } else { self.f64() },
            tolerance: 1e-6,
            max_iterations: 1 + u32::from(self.byte()) * 8,
            min_normal_force: if limits & 1 == 1 { self.f64().abs() } else { 0.0 },
            max_normal_force: if limits & 2 == 2 {
                self.f64().abs() * 10.0
            } else {
                f64::INFINITY
            },
        }
    }

    pub fn wrench(&mut self) -> [f64; 6] {
        std::array::from_fn(|_| self.f64())
    }

    /// A soft finger's torsion: mostly a length in [0.005, 0.5], sometimes any `f64()` (NaN,
    /// infinities, 0, negative, 1e308, subnormal).
    pub fn torsion(&mut self) -> f64 {
        if self.byte() < 200 {
            0.005 + self.f64().abs() / 4.0
        } else {
            self.f64()
        }
    }

    /// A contact model kind as the C ABI reads it: mostly 0..=2, sometimes an unknown one.
    pub fn model_kind(&mut self) -> u32 {
        match self.byte() {
            0..=249 => u32::from(self.byte() % 3),
            250 => u32::MAX,
            other => u32::from(other),
        }
    }

    /// A contact model for the Rust API (whose enum has no unknown kinds): hard, soft with a
    /// fuzzed torsion, or frictionless.
    pub fn model(&mut self) -> ContactModel {
        match self.byte() % 3 {
            0 => ContactModel::Hard,
            1 => ContactModel::Soft {
                torsion: self.torsion(),
            },
            _ => ContactModel::Frictionless,
        }
    }
}

/// Whether the library must accept a soft finger's torsion (docs/design.md section 8: finite,
/// positive, at most 1e100 as every magnitude).
pub fn torsion_accepted(torsion: f64) -> bool {
    torsion > 0.0 && torsion <= 1e100
}

/// Unit face directions in `(ft1, ft2, tau')` of a soft finger's pyramid of `m` azimuths
/// (docs/design.md section 8): `m` azimuths on each latitude strictly between the poles,
/// `2 ceil(m / 4) - 1` of them, and the two poles.
fn soft_directions(m: usize) -> Vec<[f64; 3]> {
    use std::f64::consts::PI;
    let q = m.div_ceil(4);
    let delta = PI / (2 * q) as f64;
    let mut out = vec![[0.0, 0.0, -1.0], [0.0, 0.0, 1.0]];
    for l in 1..2 * q {
        let phi = -PI / 2.0 + l as f64 * delta;
        for k in 0..m {
            let th = 2.0 * PI * k as f64 / m as f64;
            out.push([phi.cos() * th.cos(), phi.cos() * th.sin(), phi.sin()]);
        }
    }
    out
}

/// The inner soft pyramid's shrink `R`: the largest radius of the intersections, on the meridian
/// half-way between azimuths, of adjacent latitudes' faces `cos(phi) cos(pi / m) r + sin(phi) z =
/// 1` (the poles `z = -+1`), for `mu fn = 1`.
fn soft_circumradius(m: usize) -> f64 {
    use std::f64::consts::PI;
    let q = m.div_ceil(4);
    let line = |l: usize| {
        if l == 0 || l == 2 * q {
            (0.0, if l == 0 { -1.0 } else { 1.0 })
        } else {
            let phi = -PI / 2.0 + l as f64 * PI / (2 * q) as f64;
            (phi.cos() * (PI / m as f64).cos(), phi.sin())
        }
    };
    (0..2 * q)
        .map(|l| {
            let ((a0, b0), (a1, b1)) = (line(l), line(l + 1));
            let det = a0 * b1 - a1 * b0;
            let (r, z) = ((b1 - b0) / det, (a0 - a1) / det);
            r.hypot(z)
        })
        .fold(0.0, f64::max)
}

/// The largest violation of the friction model of `settings`, every face scanned, each contact
/// read at its offset with its model (docs/design.md section 8): a soft finger's torsion as the
/// force `tau' = mu tau / gamma`, a frictionless contact's `fn >= 0`.
fn model_violation(settings: &Settings, mu: &[f64], models: &[ContactModel], f: &[f64]) -> f64 {
    use std::f64::consts::PI;
    let (fmin, fmax) = (settings.min_normal_force, settings.max_normal_force);
    let m = settings.pyramid_faces as usize;
    let inner = settings.friction_model == FrictionModel::InnerPyramid;
    let mut worst = 0.0f64;
    let mut at = 0;
    for (&mu, model) in mu.iter().zip(models) {
        let fnormal = f[at];
        let friction = match (*model, settings.friction_model) {
            (ContactModel::Frictionless, _) => -fnormal,
            (ContactModel::Hard, FrictionModel::ExactCone) => f[at + 1].hypot(f[at + 2]) - mu * fnormal,
            (ContactModel::Hard, _) => {
                let mu_face = if inner { mu * (PI / m as f64).cos() } else { mu };
                (0..m)
                    .map(|k| {
                        let th = 2.0 * PI * k as f64 / m as f64;
                        th.cos() * f[at + 1] + th.sin() * f[at + 2] - mu_face * fnormal
                    })
                    .fold(f64::MIN, f64::max)
            }
            (ContactModel::Soft { torsion }, model) => {
                let t = [f[at + 1], f[at + 2], mu * f[at + 3] / torsion];
                if model == FrictionModel::ExactCone {
                    norm(&t) - mu * fnormal
                } else {
                    let mu_face = if inner { mu / soft_circumradius(m) } else { mu };
                    soft_directions(m)
                        .iter()
                        .map(|c| c[0] * t[0] + c[1] * t[1] + c[2] * t[2] - mu_face * fnormal)
                        .fold(f64::MIN, f64::max)
                }
            }
            (other, _) => panic!("no set known for the contact model {other:?}"),
        };
        worst = worst.max(friction);
        if fmin > 0.0 {
            worst = worst.max(fmin - fnormal);
        }
        if fmax.is_finite() {
            worst = worst.max(fnormal - fmax);
        }
        at += model.components();
    }
    assert_eq!(at, f.len(), "one block of forces per contact");
    worst
}

/// `||v||`, scaled by the largest entry: forces near 1e-275 (a tiny wrench on a huge grasp) would
/// underflow in their squares and make every relative bound zero.
fn norm(v: &[f64]) -> f64 {
    let big = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if big == 0.0 || !big.is_finite() {
        return big;
    }
    big * v.iter().map(|x| (x / big) * (x / big)).sum::<f64>().sqrt()
}

/// Checks a solve's outcome: within its iteration limit, and every success balanced and inside
/// the friction model of each contact's model (recomputed here, not read from the report).
pub fn check(solver: &mut Solver, w: &[f64; 6], mu: &[f64], models: &[ContactModel], report: graspforce::SolveReport) {
    // The dual gradient's step may build the null-space basis: asked for before the reads below.
    let step = match solver.settings().method {
        Method::DualGradient => solver.dual_gradient_step().0,
        _ => 0.0,
    };
    let solver = &*solver;
    let s = solver.settings();
    assert!(report.iterations <= s.max_iterations, "{report:?}");
    if report.status != Status::Optimal {
        return;
    }
    let f = solver.forces().expect("forces after success");
    let g = solver.grasp_matrix();
    let cols = f.len();
    let residual: f64 = (0..6)
        .map(|r| ((0..cols).map(|c| g[r + 6 * c] * f[c]).sum::<f64>() + w[r]).powi(2))
        .sum::<f64>()
        .sqrt();
    // The solver's variables f' = D f (a soft finger's torsion as the force mu tau / gamma) and
    // their grasp matrix G D^-1: the acceptance test's scale is theirs, which differs from
    // ||G|| ||f|| when mu / gamma is far from 1.
    let mut d = Vec::with_capacity(cols);
    for (&mu, model) in mu.iter().zip(models) {
        d.extend(std::iter::repeat_n(1.0, model.components()));
        if let ContactModel::Soft { torsion } = *model {
            *d.last_mut().unwrap() = mu / torsion;
        }
    }
    let scaled_f: Vec<f64> = f.iter().zip(&d).map(|(x, d)| x * d).collect();
    let scaled_g: Vec<f64> = g.iter().enumerate().map(|(k, x)| x / d[k / 6]).collect();
    let scale = norm(w) + (norm(g) * norm(f)).max(norm(&scaled_g) * norm(&scaled_f));
    assert!(
        residual <= 1.01e-9 * scale,
        "equilibrium {residual:e} vs {scale:e}: {report:?}"
    );
    let violation = model_violation(s, mu, models, f);
    let f = &scaled_f[..];
    let allowed = match s.method {
        Method::Exact | Method::ActiveSet => 1.01e-9 * norm(f),
        Method::DualGradient => 1.01 * s.tolerance / step,
        Method::AdaptiveGradient => 1.01 * s.tolerance,
        other => panic!("no acceptance tolerance known for {other:?}"),
    };
    // Below f64::MIN_POSITIVE this recomputation itself runs in subnormal arithmetic, whose
    // absolute round-off (and the underflow of `norm`) no relative bound covers.
    let floor = f64::MIN_POSITIVE;
    assert!(
        violation <= allowed + 1e-15 * norm(f) + floor,
        "friction {violation:e} > {allowed:e}: {report:?}"
    );
}

/// A warm-started exact solve and a cold one of the same problem reach the same optimum: the
/// objective `||f||` is strictly convex, so two successes that both report KKT and equilibrium
/// residuals at round-off level must agree on it. Checks what the acceptance test cannot:
/// forces in equilibrium and inside the friction model that are not the least ones while the
/// report says they are (a warm start kept stale data once). Ill-conditioned grasps are left
/// out, where the optimum is only as well defined as the residuals allow: reports with residuals
/// far above round-off (found: contacts 1e5 or 3e11 away, forces 1e4 times the wrench,
/// equilibrium residuals of 5e-11 relative, within the acceptance tolerance, whose slack moved
/// the optimum by 5e-6), and residuals that `||G^+||` magnifies beyond 1e-9 of `||f||`. `cold`
/// is a second solver of the same grasp, its wrench `w` set.
pub fn check_against_cold(warm: &Solver, warm_report: &graspforce::SolveReport, cold: &mut Solver, w: &[f64; 6]) {
    let g_norm = norm(warm.grasp_matrix());
    let tight = |r: &graspforce::SolveReport| {
        r.status == Status::Optimal
            && r.kkt_residual <= 1e-9 * r.force_norm
            && r.equilibrium_residual <= 1e-12 * (norm(w) + g_norm * r.force_norm)
    };
    if !matches!(warm.settings().method, Method::Exact | Method::ActiveSet) || !tight(warm_report) {
        return;
    }
    cold.reset_warm_start();
    let cold_report = cold.solve();
    if !tight(&cold_report) {
        return;
    }
    let (a, b) = (warm_report.force_norm, cold_report.force_norm);
    // A grasp whose equilibrium rows differ in scale by orders of magnitude (found: a contact
    // 1.5e9 away beside contacts at 2, torque residuals of 4e-7 that are round-off against the
    // far contact's torques) fixes its optimum only to about ||G^+|| times the equilibrium
    // residual; both solves are right to that, and differed by 1.2e-6 relative.
    let residual = warm_report.equilibrium_residual.max(cold_report.equilibrium_residual);
    if pseudo_inverse_norm(cold) * residual > 1e-9 * a.max(b) {
        return;
    }
    // Both pass the acceptance test (violations up to 1e-9 ||f||), which moves the optimum by
    // as much times the multipliers: a loose relative bound that a wrong optimum still fails.
    assert!(
        (a - b).abs() <= 1e-6 * a.max(b) + f64::MIN_POSITIVE,
        "warm optimum {a:e} vs cold {b:e}: {warm_report:?} vs {cold_report:?}"
    );
}

/// `||G^+||_F >= ||G^+||_2`, from the particular forces of the six unit wrenches (leaves the
/// solver's wrench at the last of them).
fn pseudo_inverse_norm(solver: &mut Solver) -> f64 {
    let mut squares = 0.0;
    for k in 0..6 {
        let mut e = [0.0; 6];
        e[k] = 1.0;
        solver.set_wrench(&e).expect("a unit wrench");
        squares += solver.particular_forces().iter().map(|x| x * x).sum::<f64>();
    }
    squares.sqrt()
}
