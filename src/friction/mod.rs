//! Friction models as per-contact linear constraints `a . f_i <= rhs` on the local force `f_i`
//! (`[fn, ft1, ft2]` of a hard contact, `[fn, ft1, ft2, tau']` of a soft one, `[fn]` of a
//! frictionless one): pyramid faces, tangent planes of the exact Coulomb cone, normal-force
//! limits. The exact cone is the intersection of its infinitely many tangent planes; a method
//! asks for the most violated one at the current forces, which is found in O(1) per contact just
//! like the nearest face of a pyramid.
//!
//! A soft contact's torsion enters scaled, `tau' = mu tau / gamma` (a force), so that its
//! elliptic set is the round cone `||(ft1, ft2, tau')|| <= mu fn` and its pyramids are polyhedra
//! around that cone (see [`SoftFaces`]).

mod projection;

pub(crate) use projection::{Piece, project_onto_cone};

mod polytope_projection;

pub(crate) use polytope_projection::RowsPiece;

mod pyramid_projection;

pub(crate) use pyramid_projection::PyramidPiece;

use crate::geometry::layout::Layout;
use crate::linalg::max;
use crate::settings::FrictionModel;
use std::f64::consts::PI;

mod soft;

pub(crate) use soft::SoftFaces;

/// A constraint row on a contact's local force, padded with zeros beyond its components.
pub(crate) type Row = [f64; 4];

/// What a contact's friction set constrains (its contact model, without the torsion length,
/// which only scales the grasp matrix's torsion column).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Shape {
    /// `[fn, ft1, ft2]` in the friction model.
    Hard,
    /// `[fn, ft1, ft2, tau']` in the friction model's version for soft fingers.
    Soft,
    /// `[fn]`, only `fn >= 0` and the limits.
    Frictionless,
}

impl Shape {
    /// Components of the local force.
    pub(crate) fn components(self) -> usize {
        match self {
            Shape::Hard => 3,
            Shape::Soft => 4,
            Shape::Frictionless => 1,
        }
    }
}

/// One constraint of one contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Kind {
    /// Face `k` of the pyramid: `cos(theta_k) ft1 + sin(theta_k) ft2 - mu' fn <= 0`,
    /// `theta_k = 2 pi k / m` (hard contacts); face `k` of [`SoftFaces`] (soft contacts).
    Face(u32),
    /// Tangent plane of the Coulomb cone along the unit tangential direction `(c, s, t)`:
    /// `c ft1 + s ft2 + t tau' - mu fn <= 0` (`t = 0` for a hard contact).
    ConePlane { c: f64, s: f64, t: f64 },
    /// `fn >= fmin`, i.e. `-fn <= -fmin` (for a frictionless contact also when `fmin = 0`).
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
    /// Violation of the contact's exact set: `max(0, ||ft|| - mu fn)` (hard),
    /// `max(0, ||(ft, tau')|| - mu fn)` (soft), `max(0, -fn)` (frictionless).
    pub cone_violation: f64,
}

/// The per-contact data the constraints depend on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FrictionSet {
    /// Friction coefficient `mu` of the contact.
    pub mu: f64,
    /// `1 / sqrt(1 + mu'^2)`: normalises the friction rows (set with `mu`, see
    /// [`Friction::set_mu`]).
    pub inv_row_norm: f64,
    pub fmin: f64,
    pub fmax: f64,
    pub shape: Shape,
}

impl FrictionSet {
    /// Whether the row `fn >= fmin` exists: a positive minimum, or a frictionless contact (whose
    /// only constraint besides a maximum is `fn >= 0`).
    pub(crate) fn has_min(&self) -> bool {
        self.fmin > 0.0 || self.shape == Shape::Frictionless
    }
    pub(crate) fn has_max(&self) -> bool {
        self.fmax.is_finite()
    }

    /// The coefficient of the contact's round cone: `mu`, 0 for a frictionless contact (whose
    /// set is the cone of no tangential force).
    pub(crate) fn cone_mu(&self) -> f64 {
        if self.shape == Shape::Frictionless {
            0.0
        } else {
            self.mu
        }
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
    /// The soft fingers' faces (pyramid models).
    soft: SoftFaces,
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
            soft: SoftFaces::new(model, m),
        }
    }

    pub(crate) fn is_cone(&self) -> bool {
        self.cone
    }

    /// Sets a contact's friction coefficient with the row normalisation that depends on it (a
    /// frictionless contact's rows are the limits' alone, of unit norm).
    pub(crate) fn set_mu(&self, lim: &mut FrictionSet, mu: f64) {
        lim.mu = mu;
        let scaled = self.faces_mu(lim);
        lim.inv_row_norm = 1.0 / (1.0 + scaled * scaled).sqrt();
    }

    /// The coefficient `mu'` of a contact's faces: `mu` times the model's scale for its shape
    /// (1 for the outer pyramid and the exact cone), 0 for a frictionless contact.
    fn faces_mu(&self, lim: &FrictionSet) -> f64 {
        match lim.shape {
            Shape::Hard => self.mu_scale * lim.mu,
            Shape::Soft => self.soft.mu_scale() * lim.mu,
            Shape::Frictionless => 0.0,
        }
    }

    /// A contact's set with the round cone inscribed in its pyramid, of coefficient `mu'` (the
    /// set's row normalisation is already `mu'`'s, so that the cone's rows are normalised too);
    /// on the outer pyramid and the exact cone the set itself.
    pub(crate) fn inscribed(&self, lim: &FrictionSet) -> FrictionSet {
        FrictionSet {
            mu: self.faces_mu(lim),
            ..*lim
        }
    }

    /// Pyramid faces of a hard contact (0 for the cone).
    pub(crate) fn faces(&self) -> usize {
        self.cos.len()
    }

    /// Pyramid faces of a contact of shape `shape` (0 for the cone).
    pub(crate) fn faces_of(&self, shape: Shape) -> usize {
        match shape {
            Shape::Hard => self.faces(),
            Shape::Soft => self.soft.len(),
            Shape::Frictionless => 0,
        }
    }

    /// The friction constraint of largest value at `f`: nearest pyramid face, or the cone's
    /// tangent plane along the tangential force (any plane when that force is zero).
    /// Returns it with its value `a . f - rhs` and the Coulomb cone's violation.
    #[inline(always)]
    fn worst_friction(&self, lim: &FrictionSet, f: &[f64; 3]) -> (Kind, f64, f64) {
        if self.cone {
            let rho = tangential_norm(f);
            let (c, s) = if rho > 0.0 {
                let inv = 1.0 / rho;
                (f[1] * inv, f[2] * inv)
            } else {
                (1.0, 0.0)
            };
            let raw = rho - lim.mu * f[0];
            (Kind::ConePlane { c, s, t: 0.0 }, raw, raw.max(0.0))
        } else {
            let (k, tangential) = self.worst_face(f);
            (
                Kind::Face(k),
                tangential - self.mu_scale * lim.mu * f[0],
                cone_violation(lim.mu, f),
            )
        }
    }

    /// Row `a` and right-hand side of a constraint of a hard contact.
    pub(crate) fn hard_row(&self, kind: Kind, lim: &FrictionSet) -> ([f64; 3], f64) {
        match kind {
            Kind::Face(k) => {
                let k = k as usize;
                ([-self.mu_scale * lim.mu, self.cos[k], self.sin[k]], 0.0)
            }
            Kind::ConePlane { c, s, .. } => ([-lim.mu, c, s], 0.0),
            Kind::MinNormal => ([-1.0, 0.0, 0.0], -lim.fmin),
            Kind::MaxNormal => ([1.0, 0.0, 0.0], lim.fmax),
        }
    }

    /// Row `a` (zero beyond the contact's components) and right-hand side of a constraint.
    pub(crate) fn row(&self, kind: Kind, lim: &FrictionSet) -> (Row, f64) {
        match (lim.shape, kind) {
            (Shape::Soft, Kind::Face(k)) => {
                let c = self.soft.direction(k, &self.cos, &self.sin);
                ([-self.soft.mu_scale() * lim.mu, c[0], c[1], c[2]], 0.0)
            }
            (Shape::Soft, Kind::ConePlane { c, s, t }) => ([-lim.mu, c, s, t], 0.0),
            _ => {
                let (a, rhs) = self.hard_row(kind, lim);
                ([a[0], a[1], a[2], 0.0], rhs)
            }
        }
    }

    /// Value `a . f - rhs` of a constraint (positive: violated) at a contact's local force.
    pub(crate) fn value(&self, kind: Kind, lim: &FrictionSet, f: &[f64]) -> f64 {
        if lim.shape == Shape::Hard {
            let (a, rhs) = self.hard_row(kind, lim);
            return a[0] * f[0] + a[1] * f[1] + a[2] * f[2] - rhs;
        }
        let (a, rhs) = self.row(kind, lim);
        a.iter().zip(f).map(|(a, f)| a * f).sum::<f64>() - rhs
    }

    /// The face of largest value for the tangential force `(ft1, ft2)`: the one whose angle is
    /// nearest `atan2(ft2, ft1)`. O(1), whatever `m`: a cheap angle (error < 1e-5 rad, below
    /// half the face spacing for every `m <= 4096`) names a face to within one, and the exact
    /// values of that face and its two neighbours decide.
    /// Returns the face with its tangential part `cos ft1 + sin ft2`.
    // Inlined into the per-contact scans (hard and soft), as it was when it had one caller.
    #[inline(always)]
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

    /// The constraints of the contact whose local force starts at `f[o]`, searched once: the
    /// most violated per unit row norm (normalising keeps contacts with different `mu`
    /// comparable) and the largest raw violation.
    #[inline(always)]
    pub(crate) fn examine_at(&self, lim: &FrictionSet, f: &[f64], o: usize) -> Examined {
        match lim.shape {
            Shape::Hard => self.examine(lim, Layout::hard(f, o)),
            Shape::Soft => {
                let fi: &[f64; 4] = f[o..o + 4].try_into().expect("four components");
                let tangential = (fi[1] * fi[1] + fi[2] * fi[2] + fi[3] * fi[3]).sqrt();
                let cone_violation = max(0.0, tangential - lim.mu * fi[0]);
                let (face, raw) = if self.cone {
                    // The tangent plane along the tangential force (any plane when it is zero).
                    let u = if tangential > 0.0 {
                        let inv = 1.0 / tangential;
                        [fi[1] * inv, fi[2] * inv, fi[3] * inv]
                    } else {
                        [1.0, 0.0, 0.0]
                    };
                    (
                        Kind::ConePlane {
                            c: u[0],
                            s: u[1],
                            t: u[2],
                        },
                        tangential - lim.mu * fi[0],
                    )
                } else {
                    self.soft.worst(fi, |t| self.worst_face(t), lim.mu)
                };
                self.with_limits(lim, fi[0], face, raw, cone_violation)
            }
            Shape::Frictionless => self.with_limits(lim, f[o], Kind::MinNormal, f64::NEG_INFINITY, max(0.0, -f[o])),
        }
    }

    /// [`Friction::examine_at`] of a hard contact.
    pub(crate) fn examine(&self, lim: &FrictionSet, f: &[f64; 3]) -> Examined {
        let (face, raw, cone_violation) = self.worst_friction(lim, f);
        self.with_limits(lim, f[0], face, raw, cone_violation)
    }

    /// The friction constraint `face` of raw value `raw` examined together with the normal-force
    /// limits at the normal force `fn_`.
    #[inline(always)]
    fn with_limits(&self, lim: &FrictionSet, fn_: f64, face: Kind, raw: f64, cone_violation: f64) -> Examined {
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
            limit(Kind::MinNormal, lim.fmin - fn_);
        }
        if lim.has_max() {
            limit(Kind::MaxNormal, fn_ - lim.fmax);
        }
        e
    }

    /// `sum of a a^T` over the rows of one contact (4 x 4, row-major, zero beyond its
    /// components): its block of `A^T A`.
    pub(crate) fn gram(&self, lim: &FrictionSet) -> [[f64; 4]; 4] {
        let mut m = [[0.0; 4]; 4];
        let add = |m: &mut [[f64; 4]; 4], a: Row| {
            for r in 0..4 {
                for c in 0..4 {
                    m[r][c] += a[r] * a[c];
                }
            }
        };
        if lim.shape == Shape::Soft {
            let (count, diagonal) = self.soft.direction_moments();
            let mu = self.soft.mu_scale() * lim.mu;
            m[0][0] += count * mu * mu;
            for k in 0..3 {
                m[k + 1][k + 1] += diagonal[k];
            }
        } else {
            for k in 0..self.faces_of(lim.shape) {
                add(&mut m, self.row(Kind::Face(k as u32), lim).0);
            }
        }
        // The normal-force rows `-+ e_0`.
        m[0][0] += f64::from(u8::from(lim.has_min()) + u8::from(lim.has_max()));
        m
    }
}

/// Violation `max(0, ||ft|| - mu fn)` of the true Coulomb cone.
pub(crate) fn cone_violation(mu: f64, f: &[f64; 3]) -> f64 {
    max(0.0, tangential_norm(f) - mu * f[0])
}

/// `||(ft1, ft2)||`. Inputs are bounded by `MAX_MAGNITUDE`, so the squares cannot overflow and
/// `hypot`'s scaling is not needed.
pub(crate) fn tangential_norm(f: &[f64; 3]) -> f64 {
    (f[1] * f[1] + f[2] * f[2]).sqrt()
}

/// A bound on [`approx_atan2`]'s error, with a margin over the measured 1e-5.
pub(crate) const ANGLE_ERROR: f64 = 2e-5;

/// `atan2(y, x)` to within 1e-5 rad: octant reduction and an odd minimax polynomial for
/// `atan` on `[0, 1]`. 0 for `(0, 0)`.
pub(crate) fn approx_atan2(y: f64, x: f64) -> f64 {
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
    const LIM: FrictionSet = FrictionSet {
        mu: 0.3,
        inv_row_norm: 0.9578262852211514,
        fmin: 0.0,
        fmax: f64::INFINITY,
        shape: Shape::Hard,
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
        let lim = FrictionSet {
            mu: 0.5,
            inv_row_norm: 0.8944271909999159,
            fmin: 2.0,
            fmax: 3.0,
            shape: Shape::Hard,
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
        let lim = FrictionSet {
            mu: 0.5,
            inv_row_norm: 0.8944271909999159,
            fmin: 0.0,
            fmax: f64::INFINITY,
            shape: Shape::Hard,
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
