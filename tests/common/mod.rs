//! Fixtures shared by the integration tests: the report's grasp (docs/design.md §2).
#![allow(dead_code)]

use graspforce::{Contact, Settings, Solver};

pub mod clarabel;
pub mod kkt;
pub mod property;

pub const S3: f64 = 1.7320508075688772;

/// The report's grasp matrix with exact entries, column-major 6 x 9 (contact 3's frame is the
/// report's left-handed one).
pub fn report_grasp_matrix() -> Vec<f64> {
    let rows: [[f64; 9]; 6] = [
        [-S3 / 2.0, 0.5, 0.0, 1.0, 0.0, 0.0, -S3 / 2.0, 0.5, 0.0],
        [-0.5, -S3 / 2.0, 0.0, 0.0, 1.0, 0.0, 0.5, S3 / 2.0, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0],
        [0.0, 0.0, 1.5 * S3, 0.0, 0.0, 0.0, 0.0, 0.0, -1.5 * S3],
        [0.0, 0.0, -0.5, 0.0, 0.0, 1.0, 0.0, 0.0, -0.5],
        [2.0, -S3, 0.0, 0.0, -1.0, 0.0, -2.0, S3, 0.0],
    ];
    (0..9).flat_map(|c| (0..6).map(move |r| rows[r][c])).collect()
}

/// The report's contacts as geometry (right-handed frames, so contact 3's `ft2` flips sign).
pub fn report_contacts() -> [Contact; 3] {
    [
        Contact {
            position: [0.5, 1.5 * S3, 0.0],
            normal: [-S3 / 2.0, -0.5, 0.0],
            tangent: [0.5, -S3 / 2.0, 0.0],
            friction: 0.3,
        },
        Contact {
            position: [-1.0, 0.0, 0.0],
            normal: [1.0, 0.0, 0.0],
            tangent: [0.0, 1.0, 0.0],
            friction: 0.3,
        },
        Contact {
            position: [0.5, -1.5 * S3, 0.0],
            normal: [-S3 / 2.0, 0.5, 0.0],
            tangent: [0.5, S3 / 2.0, 0.0],
            friction: 0.3,
        },
    ]
}

pub const EX1: [f64; 6] = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0];
pub const EX2: [f64; 6] = [1.0, -2.0, 5.0, -4.0, 1.0, 2.0];

/// A contact from its four fields, in order.
pub fn contact(position: [f64; 3], normal: [f64; 3], tangent: [f64; 3], friction: f64) -> Contact {
    Contact {
        position,
        normal,
        tangent,
        friction,
    }
}

pub fn report_solver(settings: &Settings) -> Solver {
    Solver::from_grasp_matrix(&report_grasp_matrix(), &[0.3; 3], settings).unwrap()
}

/// The rotation of Example 3 on the report's grasp: 100 wrenches `(cos a, sin a, 0, 0, 0, 0)`,
/// warm started, each optimal: the forces and reports.
pub fn example3_rotation(settings: &Settings) -> (Vec<Vec<f64>>, Vec<graspforce::SolveReport>) {
    let mut s = report_solver(settings);
    let (mut forces, mut reports) = (vec![], vec![]);
    for k in 0..100 {
        let a = 2.0 * std::f64::consts::PI * k as f64 / 100.0;
        s.set_wrench(&[a.cos(), a.sin(), 0.0, 0.0, 0.0, 0.0]).unwrap();
        let r = s.solve();
        assert_eq!(r.status, graspforce::Status::Optimal, "step {k}: {r:?}");
        forces.push(s.forces().unwrap().to_vec());
        reports.push(r);
    }
    (forces, reports)
}

pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

// ---------------------------------------------------------------------------------------------
// Random grasps shared by `reference.rs`, `properties.rs` and `alloc.rs`. Everything is driven by
// a small deterministic PRNG, so a seed names a case.
// ---------------------------------------------------------------------------------------------

use graspforce::{FrictionModel, contact_frame};
use std::f64::consts::PI;

/// splitmix64: tiny, fast, good enough for test data, and deterministic across platforms.
#[derive(Clone, Debug)]
pub struct SplitMix(u64);

impl SplitMix {
    pub fn new(seed: u64) -> Self {
        SplitMix(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// `10^u` with `u` uniform in `[lo, hi)`.
    pub fn log_range(&mut self, lo: f64, hi: f64) -> f64 {
        10f64.powf(self.range(lo, hi))
    }

    /// Uniform integer in `lo..=hi`.
    pub fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next_u64() % (hi - lo + 1) as u64) as usize
    }

    pub fn chance(&mut self, p: f64) -> bool {
        self.uniform() < p
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u = 1.0 - self.uniform();
        let v = self.uniform();
        (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
    }

    pub fn unit3(&mut self) -> [f64; 3] {
        loop {
            let v = [self.normal(), self.normal(), self.normal()];
            let l = norm(&v);
            if l > 1e-3 {
                return [v[0] / l, v[1] / l, v[2] / l];
            }
        }
    }
}

pub fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

pub fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A convex test object: its surface is sampled for contact points, the inward normal is minus
/// the normalised gradient of the implicit function.
#[derive(Clone, Copy, Debug)]
pub enum Shape {
    /// `sum |x_k / a_k|^p = 1`, `p >= 1.5` (an ellipsoid for `p = 2`).
    Superellipsoid { axes: [f64; 3], p: f64 },
    /// `|x_k| <= half_k`.
    Cuboid { half: [f64; 3] },
}

/// A random object: shape, size (`scale` spans two decades) and centre offset from the origin of
/// the object frame.
#[derive(Clone, Copy, Debug)]
pub struct Object {
    pub shape: Shape,
    pub center: [f64; 3],
    pub scale: f64,
}

impl Object {
    pub fn random(rng: &mut SplitMix) -> Self {
        let scale = rng.log_range(-1.0, 1.0);
        let axes = [0; 3].map(|_| scale * rng.range(0.3, 1.0));
        let shape = match rng.int(0, 2) {
            0 => Shape::Superellipsoid { axes, p: 2.0 },
            1 => Shape::Superellipsoid {
                axes,
                p: rng.range(1.5, 6.0),
            },
            _ => Shape::Cuboid { half: axes },
        };
        let center = [0; 3].map(|_| scale * rng.range(-0.5, 0.5));
        Object { shape, center, scale }
    }

    /// A random surface point with its inward unit normal.
    pub fn surface_point(&self, rng: &mut SplitMix) -> ([f64; 3], [f64; 3]) {
        let (x, n) = match self.shape {
            Shape::Superellipsoid { axes, p } => {
                let u = rng.unit3();
                let s: f64 = (0..3).map(|k| (u[k] / axes[k]).abs().powf(p)).sum();
                let t = s.powf(-1.0 / p);
                let x = u.map(|c| c * t);
                let g: [f64; 3] =
                    std::array::from_fn(|k| p * (x[k] / axes[k]).abs().powf(p - 1.0) * x[k].signum() / axes[k]);
                let l = norm(&g);
                (x, g.map(|c| -c / l))
            }
            Shape::Cuboid { half } => {
                let areas = [half[1] * half[2], half[0] * half[2], half[0] * half[1]];
                let pick = rng.uniform() * (areas[0] + areas[1] + areas[2]);
                let k = if pick < areas[0] {
                    0
                } else if pick < areas[0] + areas[1] {
                    1
                } else {
                    2
                };
                let sign = if rng.chance(0.5) { 1.0 } else { -1.0 };
                let mut x = half.map(|h| 0.95 * h * rng.range(-1.0, 1.0));
                x[k] = sign * half[k];
                let mut n = [0.0; 3];
                n[k] = -sign;
                (x, n)
            }
        };
        (std::array::from_fn(|k| self.center[k] + x[k]), n)
    }
}

/// A tangent for a contact: all zero (the library chooses) or a random vector well away from the
/// normal (the library Gram–Schmidts it).
pub fn random_tangent(rng: &mut SplitMix, normal: &[f64; 3]) -> [f64; 3] {
    if rng.chance(0.4) {
        return [0.0; 3];
    }
    loop {
        let t = rng.unit3();
        if dot(&t, normal).abs() < 0.9 {
            let s = rng.log_range(-1.0, 1.0);
            return t.map(|c| c * s);
        }
    }
}

/// `n` contacts on the surface of `object`, friction drawn from `mu_range`.
pub fn random_contacts(rng: &mut SplitMix, object: &Object, n: usize, mu_range: (f64, f64)) -> Vec<Contact> {
    (0..n)
        .map(|_| {
            let (position, normal) = object.surface_point(rng);
            Contact {
                position,
                normal,
                tangent: random_tangent(rng, &normal),
                friction: rng.range(mu_range.0, mu_range.1),
            }
        })
        .collect()
}

/// The grasp matrix computed by the test from docs/design.md §1 (column block `i` is
/// `[[n t1 t2]; [p x n, p x t1, p x t2]]`), 6 x 3n column-major. The frame comes from the
/// library's `contact_frame`, which the caller may check separately.
pub fn grasp_matrix_of(contacts: &[Contact]) -> Vec<f64> {
    let mut g = vec![0.0; 18 * contacts.len()];
    for (i, c) in contacts.iter().enumerate() {
        let frame = contact_frame(&c.normal, &c.tangent).unwrap();
        for (k, axis) in frame.iter().enumerate() {
            let col = 3 * i + k;
            g[6 * col..6 * col + 3].copy_from_slice(axis);
            g[6 * col + 3..6 * col + 6].copy_from_slice(&cross(&c.position, axis));
        }
    }
    g
}

/// `G f` for a 6 x cols column-major `G`.
pub fn gemv6(g: &[f64], f: &[f64]) -> [f64; 6] {
    std::array::from_fn(|r| (0..f.len()).map(|c| g[r + 6 * c] * f[c]).sum())
}

/// The wrench that the forces `f` balance: `w = -G f`.
pub fn wrench_balanced_by(g: &[f64], f: &[f64]) -> [f64; 6] {
    gemv6(g, f).map(|x| -x)
}

/// `||G f + w||`.
pub fn equilibrium_residual(g: &[f64], f: &[f64], w: &[f64; 6]) -> f64 {
    let gf = gemv6(g, f);
    norm(&std::array::from_fn::<f64, 6, _>(|r| gf[r] + w[r]))
}

/// Coefficient `mu'` of the pyramid faces (docs/design.md §1).
pub fn face_mu(model: FrictionModel, mu: f64, faces: u32) -> f64 {
    match model {
        FrictionModel::OuterPyramid => mu,
        FrictionModel::InnerPyramid => mu * (PI / faces as f64).cos(),
        other => panic!("{other:?} has no faces"),
    }
}

/// Per-contact data of the friction model: `mu'` and the normal-force limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactModel {
    pub mu_face: f64,
    pub fmin: f64,
    pub fmax: f64,
}

/// The pyramid rows `(a, rhs)` of one contact, `a . [fn, ft1, ft2] <= rhs`, every face scanned
/// (no shortcut), then the limits where set.
pub fn model_rows(cm: &ContactModel, faces: u32) -> Vec<([f64; 3], f64)> {
    let mut rows: Vec<([f64; 3], f64)> = (0..faces)
        .map(|k| {
            let theta = 2.0 * PI * k as f64 / faces as f64;
            ([-cm.mu_face, theta.cos(), theta.sin()], 0.0)
        })
        .collect();
    if cm.fmin > 0.0 {
        rows.push(([-1.0, 0.0, 0.0], -cm.fmin));
    }
    if cm.fmax.is_finite() {
        rows.push(([1.0, 0.0, 0.0], cm.fmax));
    }
    rows
}

/// Largest `a . f_i - rhs` over every row of every contact, 0 if all hold.
pub fn model_violation(f: &[f64], models: &[ContactModel], faces: u32) -> f64 {
    let mut worst = 0.0f64;
    for (i, cm) in models.iter().enumerate() {
        let fi = &f[3 * i..3 * i + 3];
        for (a, rhs) in model_rows(cm, faces) {
            worst = worst.max(dot(&a, fi) - rhs);
        }
    }
    worst
}

/// Largest `||(ft1, ft2)|| - mu fn` (`mu` = `mu_face`) and limit violation over every contact, 0
/// if all hold.
pub fn cone_violation(f: &[f64], models: &[ContactModel]) -> f64 {
    let mut worst = model_violation(f, models, 0);
    for (i, cm) in models.iter().enumerate() {
        worst = worst.max(f[3 * i + 1].hypot(f[3 * i + 2]) - cm.mu_face * f[3 * i]);
    }
    worst
}

/// A local force strictly inside the pyramid of `mu'` (the tangential part lies in the disc of
/// radius `0.9 mu' fn` that every face contains) and strictly inside the normal-force limits.
pub fn interior_force(rng: &mut SplitMix, cm: &ContactModel, magnitude: f64) -> [f64; 3] {
    let lo = if cm.fmin > 0.0 {
        1.05 * cm.fmin
    } else {
        0.05 * magnitude
    };
    let hi = if cm.fmax.is_finite() {
        0.95 * cm.fmax
    } else {
        lo.max(magnitude) * 2.0
    };
    let fn_ = rng.range(lo, hi.max(lo * 1.0001));
    let r = rng.range(0.0, 0.9) * cm.mu_face * fn_;
    let phi = rng.range(0.0, 2.0 * PI);
    [fn_, r * phi.cos(), r * phi.sin()]
}

/// Stacked interior forces of all contacts.
pub fn interior_forces(rng: &mut SplitMix, models: &[ContactModel], magnitude: f64) -> Vec<f64> {
    models
        .iter()
        .flat_map(|cm| interior_force(rng, cm, magnitude))
        .collect()
}

/// `||a - b|| / max(||a||, ||b||, tiny)`.
pub fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    norm(&d) / norm(a).max(norm(b)).max(1e-300)
}

/// The unit face directions `c` of a soft finger's pyramid with `m` azimuths, from the
/// documented grid: latitudes `-pi/2 + l pi / (2 q)`, `q = ceil(m / 4)`, strictly between the
/// poles, `m` azimuths `2 pi k / m` each, and the two poles.
pub fn soft_faces(m: u32) -> Vec<[f64; 3]> {
    let q = m.div_ceil(4) as usize;
    let mut faces = vec![];
    for l in 1..2 * q {
        let phi = -std::f64::consts::FRAC_PI_2 + l as f64 * PI / (2 * q) as f64;
        for k in 0..m {
            let theta = 2.0 * PI * f64::from(k) / f64::from(m);
            faces.push([phi.cos() * theta.cos(), phi.cos() * theta.sin(), phi.sin()]);
        }
    }
    faces.extend([[0.0, 0.0, -1.0], [0.0, 0.0, 1.0]]);
    faces
}
