//! Friction models as per-contact linear constraints `a . f_i <= rhs` on the local force
//! `f_i = [fn, ft1, ft2]`: pyramid faces, tangent planes of the exact Coulomb cone, normal-force
//! limits. The exact cone is the intersection of its infinitely many tangent planes; a method
//! asks for the most violated one at the current forces, which is found in O(1) per contact just
//! like the nearest face of a pyramid.

use crate::linalg::max;
use crate::settings::FrictionModel;
use std::f64::consts::PI;

/// One constraint of one contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Kind {
    /// Face `k` of the pyramid: `cos(theta_k) ft1 + sin(theta_k) ft2 - mu' fn <= 0`,
    /// `theta_k = 2 pi k / m`.
    Face(u32),
    /// Tangent plane of the Coulomb cone along the unit tangential direction `(c, s)`:
    /// `c ft1 + s ft2 - mu fn <= 0`.
    ConePlane { c: f64, s: f64 },
    /// `fn >= fmin`, i.e. `-fn <= -fmin`.
    MinNormal,
    /// `fn <= fmax`.
    MaxNormal,
}

/// One contact's constraints examined at some forces.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Examined {
    /// The constraint of largest violation per unit row norm,
    pub kind: Kind,
    /// and that normalised value (negative: satisfied).
    pub value: f64,
    /// Largest raw violation `max(0, a . f - rhs)`.
    pub violation: f64,
    /// Violation `max(0, ||ft|| - mu fn)` of the true Coulomb cone.
    pub cone_violation: f64,
}

/// The per-contact data the constraints depend on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Limits {
    /// Friction coefficient `mu` of the contact.
    pub mu: f64,
    /// `1 / sqrt(1 + mu'^2)`: normalises the friction rows (set with `mu`, see
    /// [`Friction::set_mu`]).
    pub inv_row_norm: f64,
    pub fmin: f64,
    pub fmax: f64,
}

impl Limits {
    pub(crate) fn has_min(&self) -> bool {
        self.fmin > 0.0
    }
    pub(crate) fn has_max(&self) -> bool {
        self.fmax.is_finite()
    }
}

/// The friction model's constraint rows: a regular pyramid of `m` faces with its face
/// directions tabulated once, or the exact cone.
#[derive(Clone, Debug)]
pub(crate) struct Friction {
    cone: bool,
    cos: Vec<f64>,
    sin: Vec<f64>,
    /// `mu' / mu`: 1 for the outer pyramid, `cos(pi/m)` for the inner one.
    mu_scale: f64,
    /// Faces per radian, `m / 2 pi`, and the distance from a face's angle (in faces) within
    /// which the cheap angle names that face for sure (see [`Friction::worst_face`]): constants
    /// of the model, kept off the per-contact path's chain of dependent operations.
    per_radian: f64,
    sure: f64,
}

impl Friction {
    pub(crate) fn new(model: FrictionModel, faces: u32) -> Self {
        let cone = model == FrictionModel::ExactCone;
        let m = if cone { 0 } else { faces as usize };
        let theta = |k: usize| 2.0 * PI * k as f64 / m as f64;
        let per_radian = m as f64 / (2.0 * PI);
        Friction {
            cone,
            cos: (0..m).map(|k| theta(k).cos()).collect(),
            sin: (0..m).map(|k| theta(k).sin()).collect(),
            mu_scale: match model {
                FrictionModel::InnerPyramid => (PI / m as f64).cos(),
                _ => 1.0,
            },
            per_radian,
            sure: 0.5 - ANGLE_ERROR * per_radian,
        }
    }

    pub(crate) fn is_cone(&self) -> bool {
        self.cone
    }

    /// Sets a contact's friction coefficient with the row normalisation that depends on it.
    pub(crate) fn set_mu(&self, lim: &mut Limits, mu: f64) {
        lim.mu = mu;
        lim.inv_row_norm = 1.0 / (1.0 + (self.mu_scale * mu).powi(2)).sqrt();
    }

    /// Pyramid faces (0 for the cone).
    pub(crate) fn faces(&self) -> usize {
        self.cos.len()
    }

    /// The friction constraint of largest value at `f`: nearest pyramid face, or the cone's
    /// tangent plane along the tangential force (any plane when that force is zero).
    /// Returns it with its value `a . f - rhs` and the Coulomb cone's violation.
    fn worst_friction(&self, lim: &Limits, f: &[f64; 3]) -> (Kind, f64, f64) {
        if self.cone {
            let rho = tangential_norm(f);
            let (c, s) = if rho > 0.0 {
                let inv = 1.0 / rho;
                (f[1] * inv, f[2] * inv)
            } else {
                (1.0, 0.0)
            };
            let raw = rho - lim.mu * f[0];
            (Kind::ConePlane { c, s }, raw, raw.max(0.0))
        } else {
            let (k, tangential) = self.worst_face(f);
            (
                Kind::Face(k),
                tangential - self.mu_scale * lim.mu * f[0],
                cone_violation(lim.mu, f),
            )
        }
    }

    /// Row `a` and right-hand side of a constraint.
    pub(crate) fn row(&self, kind: Kind, lim: &Limits) -> ([f64; 3], f64) {
        match kind {
            Kind::Face(k) => {
                let k = k as usize;
                ([-self.mu_scale * lim.mu, self.cos[k], self.sin[k]], 0.0)
            }
            Kind::ConePlane { c, s } => ([-lim.mu, c, s], 0.0),
            Kind::MinNormal => ([-1.0, 0.0, 0.0], -lim.fmin),
            Kind::MaxNormal => ([1.0, 0.0, 0.0], lim.fmax),
        }
    }

    /// Value `a . f - rhs` of a constraint (positive: violated).
    pub(crate) fn value(&self, kind: Kind, lim: &Limits, f: &[f64]) -> f64 {
        let (a, rhs) = self.row(kind, lim);
        a[0] * f[0] + a[1] * f[1] + a[2] * f[2] - rhs
    }

    /// The face of largest value for the tangential force `(ft1, ft2)`: the one whose angle is
    /// nearest `atan2(ft2, ft1)`. O(1), whatever `m`: a cheap angle (error < 1e-5 rad, below
    /// half the face spacing for every `m <= 4096`) names a face to within one, and the exact
    /// values of that face and its two neighbours decide.
    /// Returns the face with its tangential part `cos ft1 + sin ft2`.
    pub(crate) fn worst_face(&self, f: &[f64; 3]) -> (u32, f64) {
        let m = self.faces();
        // In [-m/2, m/2]: one wrap-around step brings any neighbour into [0, m).
        let x = approx_atan2(f[2], f[1]) * self.per_radian;
        // Rounding half away from zero by a truncating cast: `f64::round` is a library call on
        // baseline x86-64, and the neighbour check below absorbs any tie.
        let k = (x + 0.5f64.copysign(x)) as isize;
        let wrap = |j: isize| {
            (if j < 0 {
                j + m as isize
            } else if j >= m as isize {
                j - m as isize
            } else {
                j
            }) as usize
        };
        let tangential = |k: usize| self.cos[k] * f[1] + self.sin[k] * f[2];
        let mut best = (wrap(k), 0.0);
        best.1 = tangential(best.0);
        // Away from a tie between two faces, the cheap angle names the nearest face for sure.
        if (x - k as f64).abs() <= self.sure {
            return (best.0 as u32, best.1);
        }
        for j in [wrap(k - 1), wrap(k + 1)] {
            let t = tangential(j);
            if t > best.1 {
                best = (j, t);
            }
        }
        (best.0 as u32, best.1)
    }

    /// The constraints of one contact at `f`, searched once: the most violated per unit row norm
    /// (normalising keeps contacts with different `mu` comparable) and the largest raw violation.
    pub(crate) fn examine(&self, lim: &Limits, f: &[f64; 3]) -> Examined {
        let (face, raw, cone_violation) = self.worst_friction(lim, f);
        let mut e = Examined {
            kind: face,
            value: raw * lim.inv_row_norm,
            violation: max(0.0, raw),
            cone_violation,
        };
        let mut limit = |kind: Kind, v: f64| {
            e.violation = max(e.violation, v);
            if v > e.value {
                (e.kind, e.value) = (kind, v);
            }
        };
        if lim.has_min() {
            limit(Kind::MinNormal, lim.fmin - f[0]);
        }
        if lim.has_max() {
            limit(Kind::MaxNormal, f[0] - lim.fmax);
        }
        e
    }

    /// `sum of a a^T` over the rows of one contact (3 x 3, row-major): its block of `A^T A`.
    pub(crate) fn gram(&self, lim: &Limits) -> [[f64; 3]; 3] {
        let mut m = [[0.0; 3]; 3];
        let mut add = |a: [f64; 3]| {
            for r in 0..3 {
                for c in 0..3 {
                    m[r][c] += a[r] * a[c];
                }
            }
        };
        for k in 0..self.faces() {
            add(self.row(Kind::Face(k as u32), lim).0);
        }
        if lim.has_min() {
            add([-1.0, 0.0, 0.0]);
        }
        if lim.has_max() {
            add([1.0, 0.0, 0.0]);
        }
        m
    }
}

/// Where the projection of a point onto a contact's friction set lands (see
/// [`project_onto_cone`]), with the multipliers that write the point minus its projection as a
/// combination of the active rows' normals `a` of [`Friction::row`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Piece {
    /// The point is in the set.
    Inside,
    /// On a limit's flat face: `fn` held at the limit, `ft` kept.
    Limit { kind: Kind, lambda: f64 },
    /// On the cone's smooth surface, along the unit tangential direction `u`, with the
    /// tangential force shrunk by `ratio = ||ft|| / ||vt||`.
    Surface { u: [f64; 2], ratio: f64, lambda: f64 },
    /// On the circle where the cone meets a limit: both rows active.
    Rim {
        u: [f64; 2],
        ratio: f64,
        lambda: f64,
        kind: Kind,
        limit: f64,
    },
    /// At the apex (no minimum normal force): the point `v` lies in the polar cone, and is the
    /// multiplier vector of the non-smooth apex.
    Apex { v: [f64; 3] },
}

impl Piece {
    /// The active rows with their multipliers, `v - f = sum lambda a`, and their count (none
    /// inside the set and at the apex, whose multipliers are `v` itself).
    pub(crate) fn rows(&self) -> ([(Kind, f64); 2], usize) {
        let cone = |u: [f64; 2]| Kind::ConePlane { c: u[0], s: u[1] };
        let none = (Kind::MinNormal, 0.0);
        match *self {
            Piece::Inside | Piece::Apex { .. } => ([none; 2], 0),
            Piece::Limit { kind, lambda } => ([(kind, lambda), none], 1),
            Piece::Surface { u, lambda, .. } => ([(cone(u), lambda), none], 1),
            Piece::Rim {
                u, lambda, kind, limit, ..
            } => ([(cone(u), lambda), (kind, limit)], 2),
        }
    }
}

/// The Euclidean projection of `v` onto a contact's friction set for the exact cone: the
/// Coulomb cone `||ft|| <= mu fn` cut by the normal-force limits `fmin <= fn <= fmax`, a solid of
/// revolution about the normal. So it is the projection of `(vn, ||vt||)` onto a trapezoid in a
/// plane, in closed form, with one square root and at most one division.
// Inlined: returning its force and piece through memory cost far more than its arithmetic
// (measured, Example 1 exact cone: 2.23 -> 1.60 us per solve for 2% fewer instructions, so the
// time went to the round trip through memory, not to work).
#[inline(always)]
pub(crate) fn project_onto_cone(lim: &Limits, v: &[f64; 3]) -> ([f64; 3], Piece) {
    let (mu, vn, rho) = (lim.mu, v[0], tangential_norm(v));
    let held = |kind: Kind, level: f64, lambda: f64| ([level, v[1], v[2]], Piece::Limit { kind, lambda });
    // On a rim at normal force `level`: the tangential force scaled onto the cone, and the
    // multipliers from `v - f = limit a_limit + lambda a_cone`.
    let rim = |kind: Kind, level: f64| {
        let inv = 1.0 / rho;
        let u = [v[1] * inv, v[2] * inv];
        let ratio = mu * level * inv;
        let lambda = rho - mu * level;
        let side = if kind == Kind::MaxNormal { 1.0 } else { -1.0 };
        let limit = side * (vn - level + mu * lambda);
        let piece = Piece::Rim {
            u,
            ratio,
            lambda,
            kind,
            limit,
        };
        ([level, ratio * v[1], ratio * v[2]], piece)
    };
    if rho <= mu * vn {
        // Inside the unlimited cone: at most a limit is violated.
        return if vn > lim.fmax {
            if rho <= mu * lim.fmax {
                held(Kind::MaxNormal, lim.fmax, vn - lim.fmax)
            } else {
                rim(Kind::MaxNormal, lim.fmax)
            }
        } else if vn < lim.fmin {
            held(Kind::MinNormal, lim.fmin, lim.fmin - vn)
        } else {
            (*v, Piece::Inside)
        };
    }
    // Normal force of the projection onto the unlimited cone's surface, `(vn + mu rho) / (1 + mu^2)`
    // (`inv_row_norm^2 = 1 / (1 + mu^2)` for the cone).
    let s = (vn + mu * rho) * lim.inv_row_norm * lim.inv_row_norm;
    if s <= lim.fmin {
        if !lim.has_min() {
            ([0.0; 3], Piece::Apex { v: *v })
        } else if rho <= mu * lim.fmin {
            held(Kind::MinNormal, lim.fmin, lim.fmin - vn)
        } else {
            rim(Kind::MinNormal, lim.fmin)
        }
    } else if s >= lim.fmax {
        rim(Kind::MaxNormal, lim.fmax)
    } else {
        let inv = 1.0 / rho;
        let u = [v[1] * inv, v[2] * inv];
        let ratio = mu * s * inv;
        let lambda = (rho - mu * vn) * lim.inv_row_norm * lim.inv_row_norm;
        ([s, ratio * v[1], ratio * v[2]], Piece::Surface { u, ratio, lambda })
    }
}

/// Violation `max(0, ||ft|| - mu fn)` of the true Coulomb cone.
pub(crate) fn cone_violation(mu: f64, f: &[f64; 3]) -> f64 {
    max(0.0, tangential_norm(f) - mu * f[0])
}

/// `||(ft1, ft2)||`. Inputs are bounded by `MAX_MAGNITUDE`, so the squares cannot overflow and
/// `hypot`'s scaling is not needed.
fn tangential_norm(f: &[f64; 3]) -> f64 {
    (f[1] * f[1] + f[2] * f[2]).sqrt()
}

/// A bound on [`approx_atan2`]'s error, with a margin over the measured 1e-5.
const ANGLE_ERROR: f64 = 2e-5;

/// `atan2(y, x)` to within 1e-5 rad: octant reduction and an odd minimax polynomial for
/// `atan` on `[0, 1]`. 0 for `(0, 0)`.
fn approx_atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let (lo, hi) = if ax < ay { (ax, ay) } else { (ay, ax) };
    if hi == 0.0 {
        return 0.0;
    }
    let a = lo / hi;
    let s = a * a;
    // Estrin's scheme: the same polynomial in a third of Horner's chain of dependent operations.
    let s2 = s * s;
    let low = 0.99997726 - 0.33262347 * s;
    let mid = 0.19354346 - 0.11643287 * s;
    let high = 0.05265332 - 0.01172120 * s;
    let mut r = a * (low + s2 * (mid + s2 * high));
    if ay > ax {
        r = PI / 2.0 - r;
    }
    if x < 0.0 {
        r = PI - r;
    }
    if y < 0.0 { -r } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `mu = 0.3` with the outer pyramid's row normalisation `1 / sqrt(1 + 0.09)`.
    const LIM: Limits = Limits {
        mu: 0.3,
        inv_row_norm: 0.9578262852211514,
        fmin: 0.0,
        fmax: f64::INFINITY,
    };

    #[test]
    fn rows_follow_design_convention() {
        let p = Friction::new(FrictionModel::OuterPyramid, 12);
        let (a, rhs) = p.row(Kind::Face(3), &LIM);
        assert_eq!(rhs, 0.0);
        assert!((a[0] + 0.3).abs() < 1e-16 && a[1].abs() < 1e-15 && (a[2] - 1.0).abs() < 1e-15);
        let inner = Friction::new(FrictionModel::InnerPyramid, 4);
        let (a, _) = inner.row(Kind::Face(0), &LIM);
        assert!((a[0] + 0.3 * (PI / 4.0).cos()).abs() < 1e-16);
    }

    #[test]
    fn approximate_angle_is_within_1e_minus_5() {
        let mut worst = 0.0f64;
        for step in 0..100_003 {
            let phi = -PI + 2.0 * PI * step as f64 / 100_003.0;
            let (y, x) = (3.0 * phi.sin(), 3.0 * phi.cos());
            let mut err = (approx_atan2(y, x) - y.atan2(x)).abs();
            err = err.min(2.0 * PI - err);
            worst = worst.max(err);
        }
        assert!(worst < 1e-5, "{worst}");
        assert_eq!(approx_atan2(0.0, 0.0), 0.0);
    }

    /// The face `worst_face` picks for a tangential force at angle `phi` has the largest value.
    fn assert_worst_face_is_exact(p: &Friction, m: u32, phi: f64) {
        let f = [1.0, 2.0 * phi.cos(), 2.0 * phi.sin()];
        let fast = p.value(Kind::Face(p.worst_face(&f).0), &LIM, &f);
        let scan = (0..m)
            .map(|k| p.value(Kind::Face(k), &LIM, &f))
            .fold(f64::MIN, f64::max);
        assert!((fast - scan).abs() < 1e-14, "m={m} phi={phi}");
    }

    #[test]
    fn worst_face_equals_scan_for_many_angles_and_face_counts() {
        for m in [3u32, 4, 7, 12, 64, 4096] {
            let p = Friction::new(FrictionModel::OuterPyramid, m);
            for step in 0..997 {
                assert_worst_face_is_exact(&p, m, -PI + 2.0 * PI * step as f64 / 997.0);
            }
        }
    }

    #[test]
    fn worst_face_is_exact_next_to_ties_between_faces() {
        for m in [3u32, 4, 7, 12, 64, 4096] {
            let p = Friction::new(FrictionModel::OuterPyramid, m);
            for k in 0..m.min(50) {
                let tie = 2.0 * PI * (k as f64 + 0.5) / m as f64;
                for offset in [0.0, 1e-9, -1e-9, 1e-6, -1e-6, 1e-5, -1e-5, 3e-5, -3e-5, 1e-3, -1e-3] {
                    assert_worst_face_is_exact(&p, m, tie + offset);
                }
            }
        }
    }

    #[test]
    fn inner_pyramid_inside_cone_outer_contains_cone() {
        let m = 5;
        let inner = Friction::new(FrictionModel::InnerPyramid, m);
        let outer = Friction::new(FrictionModel::OuterPyramid, m);
        for step in 0..360 {
            let phi = 2.0 * PI * step as f64 / 360.0;
            // A force on the cone surface: accepted by the outer pyramid.
            let on = [1.0, 0.3 * phi.cos(), 0.3 * phi.sin()];
            assert!(outer.examine(&LIM, &on).violation < 1e-15);
            // The inner pyramid's boundary point in this direction lies inside the cone.
            let face = inner.worst_face(&on).0;
            let (a, _) = inner.row(Kind::Face(face), &LIM);
            let scale = -a[0] / (a[1] * on[1] + a[2] * on[2]);
            let edge = [1.0, on[1] * scale, on[2] * scale];
            assert!(cone_violation(0.3, &edge) < 1e-15);
        }
    }

    #[test]
    fn limits_enter_only_when_set() {
        let p = Friction::new(FrictionModel::OuterPyramid, 8);
        let lim = Limits {
            mu: 0.5,
            inv_row_norm: 0.8944271909999159,
            fmin: 2.0,
            fmax: 3.0,
        };
        assert_eq!(p.examine(&lim, &[1.0, 0.0, 0.0]).kind, Kind::MinNormal);
        assert_eq!(p.examine(&lim, &[4.0, 0.0, 0.0]).kind, Kind::MaxNormal);
        assert!((p.examine(&lim, &[4.0, 0.0, 0.0]).violation - 1.0).abs() < 1e-15);
        assert_eq!(p.examine(&LIM, &[4.0, 0.0, 0.0]).violation, 0.0);
        let g = p.gram(&lim);
        assert!((g[0][0] - (8.0 * 0.25 + 2.0)).abs() < 1e-12 && (g[1][1] - 4.0).abs() < 1e-12);
    }
}

#[cfg(test)]
mod cone_tests {
    use super::*;

    #[test]
    fn cone_plane_value_is_the_cone_violation() {
        let cone = Friction::new(FrictionModel::ExactCone, 12);
        let lim = Limits {
            mu: 0.5,
            inv_row_norm: 0.8944271909999159,
            fmin: 0.0,
            fmax: f64::INFINITY,
        };
        for f in [[1.0, 3.0, -4.0], [2.0, 0.1, 0.2], [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0]] {
            let kind = cone.examine(&lim, &f).kind;
            assert!(matches!(kind, Kind::ConePlane { .. }));
            let v = cone.value(kind, &lim, &f);
            let want = f[1].hypot(f[2]) - 0.5 * f[0];
            assert!((v - want).abs() < 1e-15, "{f:?}");
            assert!((cone.examine(&lim, &f).violation - cone_violation(0.5, &f)).abs() < 1e-15);
        }
        assert_eq!(cone.faces(), 0);
    }
}

#[cfg(test)]
mod projection_tests {
    use super::*;

    fn limits(mu: f64, fmin: f64, fmax: f64) -> Limits {
        let cone = Friction::new(FrictionModel::ExactCone, 0);
        let mut lim = Limits {
            mu,
            inv_row_norm: 1.0,
            fmin,
            fmax,
        };
        cone.set_mu(&mut lim, mu);
        lim
    }

    fn inside(lim: &Limits, f: &[f64; 3], slack: f64) -> bool {
        (f[1] * f[1] + f[2] * f[2]).sqrt() <= lim.mu * f[0] + slack
            && f[0] >= lim.fmin - slack
            && f[0] <= lim.fmax + slack
    }

    /// A deterministic spread of points: a lattice over a box, shifted off the symmetry axes.
    fn points() -> impl Iterator<Item = [f64; 3]> {
        let axis = |k: i32| k as f64 * 0.37 + 0.011;
        (-6..=6).flat_map(move |a| (-6..=6).flat_map(move |b| (-6..=6).map(move |c| [axis(a), axis(b), axis(c)])))
    }

    /// The projection is in the set, no sampled point of the set is nearer, and `v - f` is the
    /// piece's combination of active row normals with non-negative multipliers (the projection's
    /// optimality conditions, which make it unique).
    #[test]
    fn projection_onto_the_limited_cone_is_the_nearest_point_with_its_multipliers() {
        let cone = Friction::new(FrictionModel::ExactCone, 0);
        let mut seen = std::collections::HashSet::new();
        for (mu, fmin, fmax) in [
            (0.3, 0.0, f64::INFINITY),
            (0.5, 0.4, 1.1),
            (2.0, 0.0, 0.8),
            (0.3, 0.5, 0.5),
        ] {
            let lim = limits(mu, fmin, fmax);
            let samples: Vec<[f64; 3]> = points().filter(|x| inside(&lim, x, 0.0)).collect();
            for v in points() {
                let (f, piece) = project_onto_cone(&lim, &v);
                assert!(inside(&lim, &f, 1e-14), "{v:?} -> {f:?}");
                let dist = |x: &[f64; 3]| (0..3).map(|k| (x[k] - v[k]).powi(2)).sum::<f64>();
                assert!(samples.iter().all(|x| dist(x) >= dist(&f) - 1e-12), "{v:?} -> {f:?}");
                let mut rest: [f64; 3] = std::array::from_fn(|k| v[k] - f[k]);
                let mut take = |kind: Kind, lambda: f64| {
                    assert!(lambda >= -1e-14, "{v:?}: {kind:?} multiplier {lambda}");
                    let (a, _) = cone.row(kind, &lim);
                    (0..3).for_each(|k| rest[k] -= lambda * a[k]);
                };
                let (rows, count) = piece.rows();
                rows[..count].iter().for_each(|&(kind, lambda)| take(kind, lambda));
                if let Piece::Apex { v: polar } = piece {
                    assert_eq!(polar, v);
                    assert!(
                        mu * (v[1] * v[1] + v[2] * v[2]).sqrt() <= -v[0] + 1e-14,
                        "{v:?} not polar"
                    );
                    rest = [0.0; 3];
                }
                assert!(
                    rest.iter().all(|r| r.abs() < 1e-13),
                    "{v:?} -> {f:?} {piece:?}: {rest:?}"
                );
                seen.insert(std::mem::discriminant(&piece));
            }
        }
        assert_eq!(seen.len(), 5, "every piece was exercised");
    }
}
