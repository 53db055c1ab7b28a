//! Nearly singular grasps: contacts close to one line, with the smallest singular value of the
//! scaled grasp matrix (torque rows divided by the grasp's length scale, as the reduction scales
//! them) swept from `1e-2` down to `2e-10` of the largest, just above the rank cut
//! `RANK_TOLERANCE = 1e-10`.
//!
//! Each grasp is solved with the outer and inner pyramids and the exact cone, on every path a
//! user takes: cold, warm (a second, nearby wrench on the same solver) and after `set_contacts`
//! (a solver built on a well-conditioned version of the grasp that then moves to this one). The
//! wrenches are `-G f*` for forces `f*` strictly inside every model's cones (feasible by
//! construction, with forces of order one), half of them plus a unit component along the grasp's
//! weakest wrench direction, which needs forces of order `1 / sigma_min` (the contacts squeeze
//! along the line; the reference's KKT check confirms that each is held). Every solve must
//! - return `Status::Optimal`,
//! - pass the acceptance test `||G f + w|| <= 1e-9 (||w|| + ||G||_F ||f||)` and stay in its
//!   friction model within `EXACT_ACCEPTANCE ||f||`, both evaluated here in double-double,
//! - match the reference forces and objective `||f||^2` within the accuracy the conditioning
//!   allows any `f64` solver: `ACCURACY * eps * (sigma_max / sigma_min)`, relative (a backward
//!   stable solver's forward error; the inputs alone, rounded to `f64`, move the exact optimum by
//!   `eps` times the condition number).
//!
//! **The reference** is computed in double-double arithmetic (`conditioning/dd.rs`, about 32
//! digits), because general `f64` solvers lose as many digits as the grasp's condition number has
//! (1e10 here). It solves the KKT system of `min 1/2 ||f||^2 s.t. G f = -w, f_i in K_i` on an
//! active set: the friction rows (pyramid faces `cos(theta_k) ft1 + sin(theta_k) ft2 <= mu' fn`,
//! `theta_k = 2 pi k / m`, or the cone surfaces `||ft|| = mu fn`) on which the contacts sit,
//! by Newton's method (one step for the linear faces, a few for the cone's curved surfaces); a
//! contact at its cone's apex is held by `f_i = 0`, its multipliers checked against the polar
//! cone. The `f64` forces only suggest the starting active set and Newton's starting point; rows
//! are added while one is violated and dropped while a multiplier is negative, and the final
//! point is verified in double-double: stationarity, equilibrium, every row of every contact
//! satisfied, every multiplier non-negative, complementarity. A KKT point of this convex problem is its optimum, so the
//! reference does not rest on the library's arithmetic, factorisations or active-set logic. The
//! grasp matrix it uses is the solver's (`Solver::grasp_matrix`: the problem as posed in `f64`),
//! after checking that its columns are these contacts' normals and moments.

#[path = "conditioning/dd.rs"]
mod dd;

use dd::Dd;
use graspforce::{Contact, EQUILIBRIUM_TOLERANCE, EXACT_ACCEPTANCE, FrictionModel, Settings, Solver, Status};
use nalgebra::DMatrix;
use std::f64::consts::{PI, TAU};

const RATIOS: [f64; 7] = [1e-2, 1e-4, 1e-6, 1e-7, 1e-8, 1e-9, 2e-10];
const SEEDS: u64 = 6;
const MU: f64 = 0.5;
const FACES: usize = 12;
const MODELS: [FrictionModel; 3] = [
    FrictionModel::OuterPyramid,
    FrictionModel::InnerPyramid,
    FrictionModel::ExactCone,
];

/// Forward-error allowance per unit `eps * sigma_max / sigma_min`, relative to `||f||`.
const ACCURACY: f64 = 100.0;

/// splitmix64: a seed names a case.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn signed(&mut self) -> f64 {
        2.0 * self.uniform() - 1.0
    }

    /// A force strictly inside the cone of friction `MU` and inside both pyramids of it.
    fn inside_force(&mut self) -> [f64; 3] {
        let fnormal = 0.5 + self.uniform();
        let (radius, angle) = (0.8 * MU * self.uniform() * fnormal, TAU * self.uniform());
        [fnormal, radius * angle.cos(), radius * angle.sin()]
    }
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|x| x / l)
}

/// Contacts spread along a line in a random direction, pushing towards the middle in pairs from
/// both ends (so that squeezing is an internal force inside the cones), displaced off the line
/// by `offset` times a random amount: the torque about the line needs tangential forces on that
/// lever, and the grasp's smallest singular value scales with `offset`.
struct Shape {
    center: [f64; 3],
    axes: [[f64; 3]; 3],
    along: Vec<f64>,
    off: Vec<[f64; 2]>,
    normals: Vec<[f64; 3]>,
}

impl Shape {
    fn new(seed: u64) -> Self {
        let mut r = Rng(seed.wrapping_mul(0x2545_F491_4F6C_DD1D) ^ 0x5EED);
        let n = 3 + (seed % 3) as usize;
        let line = unit([r.signed(), r.signed(), r.signed()]);
        let side = unit(cross(&line, &[r.signed(), r.signed(), r.signed()]));
        let axes = [line, side, cross(&line, &side)];
        let local: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let towards = if 2 * i < n { 1.0 } else { -1.0 };
                let (tilt, around) = (0.25 * r.uniform(), TAU * r.uniform());
                [
                    towards * tilt.cos(),
                    tilt.sin() * around.cos(),
                    tilt.sin() * around.sin(),
                ]
            })
            .collect();
        Shape {
            center: [0.5 * r.signed(), 0.5 * r.signed(), 0.5 * r.signed()],
            along: (0..n)
                .map(|i| -1.0 + 2.0 * i as f64 / (n - 1) as f64 + 0.1 * r.signed())
                .collect(),
            off: (0..n).map(|_| [r.signed(), r.signed()]).collect(),
            normals: local.iter().map(|l| combine(&axes, l)).collect(),
            axes,
        }
    }

    fn contacts(&self, offset: f64) -> Vec<Contact> {
        (0..self.along.len())
            .map(|i| {
                let l = [self.along[i], offset * self.off[i][0], offset * self.off[i][1]];
                let p = combine(&self.axes, &l);
                Contact {
                    position: std::array::from_fn(|k| self.center[k] + p[k]),
                    normal: self.normals[i],
                    tangent: [0.0; 3],
                    friction: MU,
                }
            })
            .collect()
    }
}

fn combine(axes: &[[f64; 3]; 3], c: &[f64; 3]) -> [f64; 3] {
    std::array::from_fn(|k| axes[0][k] * c[0] + axes[1][k] * c[1] + axes[2][k] * c[2])
}

/// `sigma_min / sigma_max` of the scaled grasp matrix and the weakest wrench direction (unit,
/// in the units of the wrench), from nalgebra's SVD (`f64`: the ratio is accurate to `1e-6`
/// relative at `2e-10`, which is all the sweep needs).
fn weakest(g: &[f64]) -> (f64, [f64; 6]) {
    let cols = g.len() / 6;
    let (force, torque) = (0..cols).fold((0.0, 0.0), |(f, t), c| {
        let col = &g[6 * c..6 * c + 6];
        let sq = |s: &[f64]| s.iter().map(|x| x * x).sum::<f64>();
        (f + sq(&col[..3]), t + sq(&col[3..]))
    });
    let length = (torque / force).sqrt();
    let scaled = DMatrix::from_fn(6, cols, |r, c| if r < 3 { g[r + 6 * c] } else { g[r + 6 * c] / length });
    let svd = scaled.svd(true, false);
    let (s, u) = (&svd.singular_values, svd.u.as_ref().unwrap());
    let j = s.imin();
    let dir = unit6(std::array::from_fn(
        |k| if k < 3 { u[(k, j)] } else { u[(k, j)] * length },
    ));
    (s.min() / s.max(), dir)
}

fn unit6(v: [f64; 6]) -> [f64; 6] {
    let l = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    v.map(|x| x / l)
}

/// The offset that gives the shape the singular-value ratio `target`, within 1%.
fn calibrate(shape: &Shape, target: f64) -> (Vec<Contact>, f64) {
    let mut offset = target;
    for _ in 0..8 {
        let contacts = shape.contacts(offset);
        let s = Solver::new(&contacts, &Settings::default()).unwrap();
        let (ratio, _) = weakest(s.grasp_matrix());
        if (ratio / target - 1.0).abs() < 0.01 {
            return (contacts, ratio);
        }
        offset *= target / ratio;
    }
    panic!("offset for ratio {target:e} not found");
}

/// `-G f + alpha d` for the solver's grasp matrix.
fn wrench(g: &[f64], f: &[f64], alpha: f64, d: &[f64; 6]) -> [f64; 6] {
    std::array::from_fn(|k| alpha * d[k] - (0..f.len()).map(|c| g[k + 6 * c] * f[c]).sum::<f64>())
}

/// The grasp matrix is the grasp of these contacts: normal columns are the unit normals, and
/// every column's lower half is the position's moment of its upper half.
fn check_grasp_matrix(g: &[f64], contacts: &[Contact]) {
    for (i, c) in contacts.iter().enumerate() {
        let n = unit(c.normal);
        for k in 0..3 {
            assert!((g[18 * i + k] - n[k]).abs() <= 1e-15);
        }
        for col in g[18 * i..18 * i + 18].chunks(6) {
            let axis = [col[0], col[1], col[2]];
            let m = cross(&c.position, &axis);
            for k in 0..3 {
                assert!((col[3 + k] - m[k]).abs() <= 4e-16 * (1.0 + c.position.iter().map(|x| x.abs()).sum::<f64>()));
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The reference: KKT points in double-double.
// ---------------------------------------------------------------------------------------------

/// One friction row of contact `contact`: a pyramid face `a . f_i <= 0`, or the cone surface
/// `||ft|| - mu fn <= 0`; or, for a contact at its cone's apex, component `k` of `f_i = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Row {
    Face { contact: usize, a: [f64; 3] },
    Cone { contact: usize },
    Apex { contact: usize, k: usize },
}

impl Row {
    fn contact(&self) -> usize {
        match *self {
            Row::Face { contact, .. } | Row::Cone { contact } | Row::Apex { contact, .. } => contact,
        }
    }

    /// The row's value at `f_i` (positive: violated), its gradient and, for the cone, its
    /// Hessian's tangential block.
    fn eval(&self, fi: &[Dd]) -> (Dd, [Dd; 3], Option<[[Dd; 2]; 2]>) {
        match *self {
            Row::Face { a, .. } => {
                let a = a.map(Dd::from);
                (dd::dot(&a, fi), a, None)
            }
            Row::Cone { .. } => {
                let t = dd::norm(&fi[1..3]);
                let (u1, u2) = (fi[1] / t, fi[2] / t);
                let value = t - Dd::from(MU) * fi[0];
                let one = Dd::from(1.0);
                let h = [
                    [(one - u1 * u1) / t, -(u1 * u2) / t],
                    [-(u1 * u2) / t, (one - u2 * u2) / t],
                ];
                (value, [Dd::from(-MU), u1, u2], Some(h))
            }
            Row::Apex { k, .. } => {
                let mut e = [Dd::ZERO; 3];
                e[k] = Dd::from(1.0);
                (fi[k], e, None)
            }
        }
    }
}

/// `mu' / mu` of the pyramid's faces.
fn face_scale(model: FrictionModel) -> f64 {
    match model {
        FrictionModel::InnerPyramid => (PI / FACES as f64).cos(),
        _ => 1.0,
    }
}

/// Every friction row of the model, for `n` contacts.
fn model_rows(model: FrictionModel, n: usize) -> Vec<Row> {
    let scale = face_scale(model);
    (0..n)
        .flat_map(|contact| -> Vec<Row> {
            if model == FrictionModel::ExactCone {
                return vec![Row::Cone { contact }];
            }
            (0..FACES)
                .map(|k| {
                    let theta = 2.0 * PI * k as f64 / FACES as f64;
                    Row::Face {
                        contact,
                        a: [-scale * MU, theta.cos(), theta.sin()],
                    }
                })
                .collect()
        })
        .collect()
}

struct Reference {
    f: Vec<Dd>,
    objective: Dd,
}

/// A point of the KKT system: forces, multipliers `y` of `G f + w = 0` and `u` of the held rows.
struct Point {
    f: Vec<Dd>,
    y: Vec<Dd>,
    u: Vec<Dd>,
}

/// Newton's method on the KKT system of the rows `active` (held as equalities), from the forces
/// `f0`.
fn kkt_newton(g: &[f64], w: &[f64; 6], active: &[Row], f0: &[Dd]) -> Point {
    let cols = g.len() / 6;
    let q = active.len();
    let size = cols + 6 + q;
    let gd = |k: usize, c: usize| Dd::from(g[k + 6 * c]);
    let mut x: Vec<Dd> = f0.iter().copied().chain(std::iter::repeat_n(Dd::ZERO, 6 + q)).collect();
    for _ in 0..40 {
        let (f, y, u) = (&x[..cols], &x[cols..cols + 6], &x[cols + 6..]);
        let mut jac = vec![vec![Dd::ZERO; size]; size];
        let mut res = vec![Dd::ZERO; size];
        // Stationarity f + G^T y + sum_j u_j grad_j.
        for c in 0..cols {
            jac[c][c] = Dd::from(1.0);
            res[c] = f[c];
            for k in 0..6 {
                jac[c][cols + k] = gd(k, c);
                res[c] = res[c] + gd(k, c) * y[k];
            }
        }
        for (j, row) in active.iter().enumerate() {
            let i = row.contact();
            let (value, grad, hess) = row.eval(&f[3 * i..3 * i + 3]);
            for k in 0..3 {
                jac[3 * i + k][cols + 6 + j] = grad[k];
                jac[cols + 6 + j][3 * i + k] = grad[k];
                res[3 * i + k] = res[3 * i + k] + u[j] * grad[k];
            }
            if let Some(h) = hess {
                for a in 0..2 {
                    for b in 0..2 {
                        jac[3 * i + 1 + a][3 * i + 1 + b] = jac[3 * i + 1 + a][3 * i + 1 + b] + u[j] * h[a][b];
                    }
                }
            }
            res[cols + 6 + j] = value;
        }
        // Equilibrium G f + w.
        for k in 0..6 {
            res[cols + k] = Dd::from(w[k]);
            for c in 0..cols {
                jac[cols + k][c] = gd(k, c);
                res[cols + k] = res[cols + k] + gd(k, c) * f[c];
            }
        }
        let step = dd::solve(jac, res).expect("KKT system of the reference is singular");
        let (size_x, size_step) = (dd::norm(&x[..cols]).to_f64(), dd::norm(&step[..cols]).to_f64());
        for (xi, si) in x.iter_mut().zip(&step) {
            *xi = *xi - *si;
        }
        if size_step <= 1e-30 * size_x {
            break;
        }
    }
    let (f, rest) = x.split_at(cols);
    Point {
        f: f.to_vec(),
        y: rest[..6].to_vec(),
        u: rest[6..].to_vec(),
    }
}

/// The optimum in double-double, from the `f64` solution's active set (see the module's doc).
/// A contact at its cone's apex is held there by three rows `f_i = 0`, whose multipliers must
/// lie in the polar of its friction set.
fn reference(g: &[f64], w: &[f64; 6], model: FrictionModel, start: &[f64]) -> Reference {
    let cols = g.len() / 6;
    let n = cols / 3;
    let rows = model_rows(model, n);
    let size = start.iter().map(|x| x * x).sum::<f64>().sqrt();
    let start: Vec<Dd> = start.iter().map(|&x| Dd::from(x)).collect();
    let local = |f: &[Dd], i: usize| f[3 * i..3 * i + 3].to_vec();
    let mut apex: Vec<bool> = (0..n)
        .map(|i| dd::norm(&local(&start, i)).to_f64() <= 1e-6 * size)
        .collect();
    let mut active: Vec<Row> = rows
        .iter()
        .filter(|r| !apex[r.contact()] && r.eval(&local(&start, r.contact())).0.to_f64() > -1e-7 * size)
        .copied()
        .collect();
    for _ in 0..30 {
        let mut held = active.clone();
        held.extend(
            (0..n)
                .filter(|&i| apex[i])
                .flat_map(|contact| (0..3).map(move |k| Row::Apex { contact, k })),
        );
        let point = kkt_newton(g, w, &held, &start);
        let (f, u) = (&point.f, &point.u);
        let fnorm = dd::norm(f).to_f64();
        let worst = rows
            .iter()
            .filter(|r| !apex[r.contact()] && !active.contains(r))
            .map(|r| (r.eval(&local(f, r.contact())).0.to_f64(), *r))
            .max_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((value, row)) = worst
            && value > 1e-26 * fnorm
        {
            active.push(row);
            continue;
        }
        let negative = (0..active.len()).min_by(|&a, &b| u[a].to_f64().total_cmp(&u[b].to_f64()));
        if let Some(j) = negative
            && u[j].to_f64() < 0.0
        {
            active.remove(j);
            continue;
        }
        let polar = |i: usize| {
            let at = held.iter().position(|r| *r == Row::Apex { contact: i, k: 0 }).unwrap();
            [u[at], u[at + 1], u[at + 2]]
        };
        if let Some(i) = (0..n).find(|&i| apex[i] && polar_margin(model, &polar(i)) < 0.0) {
            apex[i] = false;
            continue;
        }
        verify_kkt(g, w, &rows, &held, &apex, &point);
        let objective = dd::dot(f, f);
        return Reference { f: point.f, objective };
    }
    panic!("the reference's active set did not settle");
}

/// How far inside the polar of the friction set a multiplier `v` of `f_i = 0` lies (negative:
/// outside). Cone: `-v_n - mu ||v_t||`. Pyramid: the polar is generated by the face normals
/// `(-mu', cos theta_k, sin theta_k)`, so `v_t / (-v_n / mu')` must lie in the regular polygon
/// with vertices `theta_k`, whose edges are at distance `cos(pi / m)` from its centre.
fn polar_margin(model: FrictionModel, v: &[Dd; 3]) -> f64 {
    let (vn, vt) = (-v[0], [v[1], v[2]]);
    if model == FrictionModel::ExactCone {
        return (vn - Dd::from(MU) * dd::norm(&vt)).to_f64();
    }
    let mu = Dd::from(face_scale(model) * MU);
    (0..FACES)
        .map(|k| {
            let mid = (2 * k + 1) as f64 * PI / FACES as f64;
            let reach = (vt[0] * Dd::from(mid.cos()) + vt[1] * Dd::from(mid.sin())) * mu;
            (vn * Dd::from((PI / FACES as f64).cos()) - reach).to_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Stationarity, equilibrium, primal and dual feasibility and complementarity, in double-double.
fn verify_kkt(g: &[f64], w: &[f64; 6], rows: &[Row], held: &[Row], apex: &[bool], point: &Point) {
    let (f, y, u) = (&point.f[..], &point.y[..], &point.u[..]);
    let cols = f.len();
    let fnorm = dd::norm(f).to_f64();
    let gnorm = g.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut stationarity = f.to_vec();
    for c in 0..cols {
        for k in 0..6 {
            stationarity[c] = stationarity[c] + Dd::from(g[k + 6 * c]) * y[k];
        }
    }
    for (row, &uj) in held.iter().zip(u) {
        let i = row.contact();
        let (value, grad, _) = row.eval(&f[3 * i..3 * i + 3]);
        assert!(
            value.abs().to_f64() <= 1e-26 * fnorm,
            "held row off its plane: {value:?}"
        );
        // The apex rows' multipliers were checked against the polar cone.
        assert!(
            matches!(row, Row::Apex { .. }) || uj.to_f64() >= 0.0,
            "negative multiplier {uj:?}"
        );
        for k in 0..3 {
            stationarity[3 * i + k] = stationarity[3 * i + k] + uj * grad[k];
        }
    }
    let y_size = dd::norm(y).to_f64() * gnorm;
    assert!(
        dd::norm(&stationarity).to_f64() <= 1e-26 * (fnorm + y_size),
        "stationarity"
    );
    let wnorm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(
        equilibrium_residual(g, w, f).to_f64() <= 1e-26 * (wnorm + gnorm * fnorm),
        "equilibrium"
    );
    for row in rows.iter().filter(|r| !apex[r.contact()]) {
        let i = row.contact();
        let value = row.eval(&f[3 * i..3 * i + 3]).0.to_f64();
        assert!(value <= 1e-26 * fnorm, "row {row:?} violated by {value:e}");
    }
}

fn equilibrium_residual(g: &[f64], w: &[f64; 6], f: &[Dd]) -> Dd {
    let r: Vec<Dd> = (0..6)
        .map(|k| (0..f.len()).fold(Dd::from(w[k]), |s, c| s + Dd::from(g[k + 6 * c]) * f[c]))
        .collect();
    dd::norm(&r)
}

// ---------------------------------------------------------------------------------------------
// The sweep.
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Path {
    Cold,
    Warm,
    SetContacts,
}

/// Which solve: the grasp's singular-value ratio and seed, the model, the path, and whether the
/// wrench has a component along the weakest direction.
#[derive(Clone, Copy, Debug)]
struct Case {
    ratio: f64,
    seed: u64,
    model: FrictionModel,
    path: Path,
    weak: bool,
}

/// One solve's figures against its reference.
#[derive(Debug)]
struct Check {
    case: Case,
    status: Status,
    /// `||G f + w|| / (||w|| + ||G||_F ||f||)`, to compare with `EQUILIBRIUM_TOLERANCE`.
    equilibrium: f64,
    /// Largest friction-row violation over `||f||`.
    violation: f64,
    /// `||f - f_ref|| / ||f_ref||` and the objective's relative error, per unit of the allowance
    /// `eps * sigma_max / sigma_min`.
    forces: f64,
    objective: f64,
}

impl Check {
    fn passes(&self) -> bool {
        self.status == Status::Optimal
            && self.equilibrium <= EQUILIBRIUM_TOLERANCE
            && self.violation <= EXACT_ACCEPTANCE
            && self.forces <= ACCURACY
            && self.objective <= ACCURACY
    }
}

fn check(solver: &Solver, w: &[f64; 6], case: Case) -> Check {
    let report = solver.report();
    let g = solver.grasp_matrix();
    let wnorm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
    let gnorm = g.iter().map(|x| x * x).sum::<f64>().sqrt();
    let (equilibrium, violation, forces, objective) = match solver.forces() {
        // No forces held (a failed solve): the report's figures say how far it was.
        Err(_) => (
            report.equilibrium_residual / (wnorm + gnorm * report.force_norm),
            report.model_violation / report.force_norm,
            f64::INFINITY,
            f64::INFINITY,
        ),
        Ok(forces) => {
            let fd: Vec<Dd> = forces.iter().map(|&x| Dd::from(x)).collect();
            let fnorm = dd::norm(&fd).to_f64();
            // A NaN value (the cone's row at an exact zero force) is skipped: zero is in every cone.
            let violation = model_rows(case.model, forces.len() / 3)
                .iter()
                .map(|r| r.eval(&fd[3 * r.contact()..3 * r.contact() + 3]).0.to_f64())
                .fold(0.0, f64::max);
            let reference = reference(g, w, case.model, forces);
            let allowance = f64::EPSILON / case.ratio;
            let diff: Vec<Dd> = fd.iter().zip(&reference.f).map(|(&a, &b)| a - b).collect();
            let objective = (dd::dot(&fd, &fd) - reference.objective) / reference.objective;
            (
                equilibrium_residual(g, w, &fd).to_f64() / (wnorm + gnorm * fnorm),
                violation / fnorm,
                dd::norm(&diff).to_f64() / reference.objective.sqrt().to_f64() / allowance,
                objective.abs().to_f64() / allowance,
            )
        }
    };
    Check {
        case,
        status: report.status,
        equilibrium,
        violation,
        forces,
        objective,
    }
}

/// Every solve of the sweep.
fn sweep() -> Vec<Check> {
    let mut checks = Vec::new();
    for &target in &RATIOS {
        for seed in 0..SEEDS {
            let shape = Shape::new(seed);
            let (contacts, ratio) = calibrate(&shape, target);
            let probe = Solver::new(&contacts, &Settings::default()).unwrap();
            let g = probe.grasp_matrix().to_vec();
            check_grasp_matrix(&g, &contacts);
            let (_, weak_direction) = weakest(&g);
            let mut r = Rng(seed ^ target.to_bits());
            for weak in [false, true] {
                let inside: Vec<f64> = (0..contacts.len()).flat_map(|_| r.inside_force()).collect();
                let nearby: Vec<f64> = inside.iter().map(|x| x * (1.0 + 0.01 * r.signed())).collect();
                let alpha = if weak { r.signed().signum() } else { 0.0 };
                let w = wrench(&g, &inside, alpha, &weak_direction);
                let w2 = wrench(&g, &nearby, 1.01 * alpha, &weak_direction);
                for model in MODELS {
                    let settings = Settings {
                        friction_model: model,
                        ..Settings::default()
                    };
                    let case = |path| Case {
                        ratio,
                        seed,
                        model,
                        path,
                        weak,
                    };
                    let mut solver = Solver::new(&contacts, &settings).unwrap();
                    solver.set_wrench(&w).unwrap();
                    solver.solve();
                    checks.push(check(&solver, &w, case(Path::Cold)));
                    solver.set_wrench(&w2).unwrap();
                    solver.solve();
                    checks.push(check(&solver, &w2, case(Path::Warm)));

                    let mut moved = Solver::new(&shape.contacts(0.3), &settings).unwrap();
                    let start = wrench(moved.grasp_matrix(), &inside, 0.0, &weak_direction);
                    moved.set_wrench(&start).unwrap();
                    assert_eq!(moved.solve().status, Status::Optimal);
                    moved.set_contacts(&contacts).unwrap();
                    moved.set_wrench(&w).unwrap();
                    moved.solve();
                    checks.push(check(&moved, &w, case(Path::SetContacts)));
                }
            }
        }
    }
    checks
}

#[test]
fn nearly_singular_grasps_solve_to_the_extended_precision_reference_on_every_path() {
    let checks = sweep();
    assert_eq!(checks.len(), RATIOS.len() * SEEDS as usize * 2 * MODELS.len() * 3);
    let failures: Vec<&Check> = checks.iter().filter(|c| !c.passes()).collect();
    for c in &failures {
        eprintln!(
            "ratio {:.1e} seed {} {:?} {:?} weak {}: {:?}, equilibrium {:.1e}, violation {:.1e}, \
             forces {:.1e} and objective {:.1e} x eps/ratio",
            c.case.ratio,
            c.case.seed,
            c.case.model,
            c.case.path,
            c.case.weak,
            c.status,
            c.equilibrium,
            c.violation,
            c.forces,
            c.objective
        );
    }
    for ratio in RATIOS {
        let at: Vec<&Check> = checks
            .iter()
            .filter(|c| (c.case.ratio / ratio - 1.0).abs() < 0.01)
            .collect();
        let worst = |key: fn(&Check) -> f64| at.iter().map(|c| key(c)).fold(0.0, f64::max);
        eprintln!(
            "ratio {ratio:.0e}: worst equilibrium {:.1e}, forces {:.1e} x eps/ratio",
            worst(|c| c.equilibrium),
            worst(|c| c.forces)
        );
    }
    let worst = |key: fn(&Check) -> f64| checks.iter().map(key).fold(0.0, f64::max);
    eprintln!(
        "{} solves, {} failed; worst equilibrium {:.1e}, forces {:.1e} and objective {:.1e} x eps/ratio",
        checks.len(),
        failures.len(),
        worst(|c| c.equilibrium),
        worst(|c| c.forces),
        worst(|c| c.objective)
    );
    assert!(
        failures.is_empty(),
        "{} of {} solves failed",
        failures.len(),
        checks.len()
    );
}

#[test]
fn double_double_carries_about_thirty_two_digits() {
    let third = Dd::from(1.0) / Dd::from(3.0);
    assert!((third * Dd::from(3.0) - Dd::from(1.0)).abs().to_f64() < 1e-31);
    let root = Dd::from(2.0).sqrt();
    assert!((root * root - Dd::from(2.0)).abs().to_f64() < 1e-31);
    // 0.1 is not a double: its double-double square differs from the f64 square's rounding.
    let tenth = Dd::from(0.1);
    let square = tenth * tenth;
    assert!(square.lo != 0.0 && square.hi == 0.1 * 0.1);
    // A Hilbert system (condition 1.6e13 at n = 10) with a known solution of ones, whose
    // right-hand side is exact in double-double: well beyond what f64 elimination resolves.
    let n = 10;
    let a: Vec<Vec<Dd>> = (0..n)
        .map(|i| (0..n).map(|j| Dd::from(1.0) / Dd::from((i + j + 1) as f64)).collect())
        .collect();
    let b: Vec<Dd> = a.iter().map(|row| row.iter().fold(Dd::ZERO, |s, &x| s + x)).collect();
    let x = dd::solve(a, b).unwrap();
    for xi in x {
        assert!((xi - Dd::from(1.0)).abs().to_f64() < 1e-15, "{xi:?}");
    }
}
