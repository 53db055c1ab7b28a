//! A hard contact's pyramid cut by its normal-force limits as a projection: the nearest point of
//! the set to a local point `v`, with the piece of the set it lands on and that piece's
//! multipliers (what the pyramids' dual Newton method evaluates per contact).
//!
//! The pyramid's cross-section at normal force `t` is the regular polygon of inradius `mu' t`
//! whose face normals are `(cos theta_k, sin theta_k)`. The face nearest `vt` in angle (the
//! `O(1)` lookup [`Friction::worst_face`]) names the sector `vt` lies in; in that sector's frame
//! (`a` along the face's normal, `c >= 0` across it, towards the nearer vertex) the squared
//! distance from `vt` to the scaled polygon is `0` inside (`t >= a / mu'`), `(a - mu' t)^2` over
//! the face (`t >= c / h`, `h = mu' tan(pi / m)` the half face width per unit `t`) and
//! `(a - mu' t)^2 + (c - h t)^2` at the vertex, a convex piecewise quadratic in `t`. Adding
//! `(vn - t)^2` and minimising over `t` is a one-dimensional convex problem, so its minimiser over
//! the limits `[fmin, fmax]` is the unconstrained one clamped: the normal force first, then the
//! tangential force is the projection of `vt` onto the polygon at that normal force.

use super::{Friction, FrictionSet, Kind};

/// Where the projection of a point onto a hard contact's pyramid cut by its limits lands (see
/// [`Friction::project_onto_pyramid`]), with the multipliers that write the point minus its
/// projection as a non-negative combination of the active rows' normals of [`Friction::row`].
/// Faces are named by index; `next` is the face adjacent to `k` on the vertex's side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum PyramidPiece {
    /// The point is in the set.
    Inside,
    /// On face `k` alone.
    Face { k: u32, lambda: f64 },
    /// On the edge (a ray from the apex) between faces `k` and `next`.
    Edge { k: u32, next: u32, lambda: [f64; 2] },
    /// On a limit's flat face, `fn` held at the limit and `ft` kept.
    Limit { kind: Kind, lambda: f64 },
    /// On the segment where face `k` meets a limit.
    LimitFace {
        kind: Kind,
        limit: f64,
        k: u32,
        lambda: f64,
    },
    /// At the vertex where the edge between `k` and `next` meets a limit.
    LimitEdge {
        kind: Kind,
        limit: f64,
        k: u32,
        next: u32,
        lambda: [f64; 2],
    },
    /// At the apex (no minimum normal force): `v` lies in the polar cone, the non-negative
    /// combination of the face normals with `lambda[0]` on `k`, `lambda[1]` on `next` and
    /// `lambda[2]` on `(-mu', 0, 0)`, the faces' mean normal (spread over face `k` and the faces
    /// opposite it by [`PyramidPiece::rows`]).
    Apex { k: u32, next: u32, lambda: [f64; 3] },
}

impl PyramidPiece {
    /// The piece of `alpha v` (`alpha > 0`) on a pyramid without normal-force limits: the same
    /// piece with its multipliers times `alpha`.
    pub(crate) fn scale(&mut self, alpha: f64) {
        match self {
            PyramidPiece::Inside => {}
            PyramidPiece::Face { lambda, .. }
            | PyramidPiece::Limit { lambda, .. }
            | PyramidPiece::LimitFace { lambda, .. } => *lambda *= alpha,
            PyramidPiece::Edge { lambda, .. } | PyramidPiece::LimitEdge { lambda, .. } => {
                lambda.iter_mut().for_each(|x| *x *= alpha)
            }
            PyramidPiece::Apex { lambda, .. } => lambda.iter_mut().for_each(|x| *x *= alpha),
        }
    }

    /// The active rows with their multipliers, `v - f = sum lambda a` (at most five: the apex's
    /// share of the faces' sum goes to face `k` and the one or two faces opposite it), and their
    /// count; `m` is the pyramid's number of faces.
    pub(crate) fn rows(&self, m: usize) -> ([(Kind, f64); 5], usize) {
        let none = (Kind::MinNormal, 0.0);
        let mut rows = [none; 5];
        let mut count = 0;
        let mut push = |kind: Kind, lambda: f64| {
            // Faces can repeat (`m = 3, 4` at the apex): one row per face.
            match rows[..count].iter_mut().find(|(k, _)| *k == kind) {
                Some(row) => row.1 += lambda,
                None => {
                    rows[count] = (kind, lambda);
                    count += 1;
                }
            }
        };
        match *self {
            PyramidPiece::Inside => {}
            PyramidPiece::Face { k, lambda } => push(Kind::Face(k), lambda),
            PyramidPiece::Edge { k, next, lambda } => {
                push(Kind::Face(k), lambda[0]);
                push(Kind::Face(next), lambda[1]);
            }
            PyramidPiece::Limit { kind, lambda } => push(kind, lambda),
            PyramidPiece::LimitFace { kind, limit, k, lambda } => {
                push(kind, limit);
                push(Kind::Face(k), lambda);
            }
            PyramidPiece::LimitEdge {
                kind,
                limit,
                k,
                next,
                lambda,
            } => {
                push(kind, limit);
                push(Kind::Face(k), lambda[0]);
                push(Kind::Face(next), lambda[1]);
            }
            PyramidPiece::Apex { k, next, lambda } => {
                push(Kind::Face(k), lambda[0]);
                push(Kind::Face(next), lambda[1]);
                // The faces' mean normal `-mu' e_0` is also a combination of face `k` and the
                // faces opposite it: for even `m`, half of `k` and half of `k + m/2`; for odd
                // `m`, `x k + (y/2) (j + j+1)` with `j = k + (m-1)/2`,
                // `x = cos(pi/m) / (1 + cos(pi/m))` and `y = 1 - x` (the opposite edge's midpoint
                // lies at `cos(pi/m)` from the centre).
                let (k, share) = (k as usize, lambda[2]);
                let face = |j: usize| Kind::Face((j % m) as u32);
                if m.is_multiple_of(2) {
                    push(face(k), 0.5 * share);
                    push(face(k + m / 2), 0.5 * share);
                } else {
                    let cos = (std::f64::consts::PI / m as f64).cos();
                    let x = cos / (1.0 + cos);
                    let j = k + (m - 1) / 2;
                    push(face(k), x * share);
                    push(face(j), 0.5 * (1.0 - x) * share);
                    push(face(j + 1), 0.5 * (1.0 - x) * share);
                }
            }
        }
        (rows, count)
    }
}

/// The sector of a tangential point: the nearest face `k` with its normal `(cos, sin)`, the face
/// `next` on the vertex's side, and the point's coordinates `a` along the normal and `c >= 0`
/// across it towards `next`, with `side = +-1` the orientation of that across direction.
#[derive(Clone, Copy, Debug)]
struct Sector {
    k: u32,
    next: u32,
    normal: [f64; 2],
    side: f64,
    a: f64,
    c: f64,
}

impl Friction {
    /// `mu'` of a hard contact's faces: `mu` (outer pyramid) or `mu cos(pi/m)` (inner).
    pub(crate) fn face_mu(&self, lim: &FrictionSet) -> f64 {
        self.mu_scale * lim.mu
    }

    /// `cos(2 pi / m)`, `sin(2 pi / m)` (the angle between adjacent faces' normals) and
    /// `tan(pi / m)`, the half width of a face per unit inradius.
    pub(crate) fn face_angles(&self) -> (f64, f64, f64) {
        let (cos, sin) = (self.cos[1], self.sin[1]);
        (cos, sin, sin / (1.0 + cos))
    }

    /// The unit tangential direction of the edge between adjacent faces `k` and `next`.
    pub(crate) fn edge_direction(&self, k: u32, next: u32) -> [f64; 2] {
        let (k, next) = (k as usize, next as usize);
        let d = [self.cos[k] + self.cos[next], self.sin[k] + self.sin[next]];
        let inv = 1.0 / d[0].hypot(d[1]);
        [d[0] * inv, d[1] * inv]
    }

    /// The sector of `vt = (v[1], v[2])` (see [`Sector`]).
    #[inline(always)]
    fn sector(&self, v: &[f64; 3]) -> Sector {
        let m = self.faces() as u32;
        let (k, a) = self.worst_face(v);
        let normal = [self.cos[k as usize], self.sin[k as usize]];
        let across = normal[0] * v[2] - normal[1] * v[1];
        let (side, next) = if across >= 0.0 {
            (1.0, if k + 1 == m { 0 } else { k + 1 })
        } else {
            (-1.0, if k == 0 { m - 1 } else { k - 1 })
        };
        Sector {
            k,
            next,
            normal,
            side,
            a,
            c: across.abs(),
        }
    }

    /// The Euclidean projection of a hard contact's local point `v` onto its pyramid (this
    /// model's faces) cut by its normal-force limits, in closed form in `O(1)` whatever `m`.
    #[inline(always)]
    pub(crate) fn project_onto_pyramid(&self, lim: &FrictionSet, v: &[f64; 3]) -> ([f64; 3], PyramidPiece) {
        let s = self.sector(v);
        let (cos2, sin2, tan) = self.face_angles();
        let mu = self.face_mu(lim);
        let h = mu * tan;
        let vn = v[0];
        // The unconstrained minimiser of `(vn - t)^2 + dist(vt, t polygon)^2` with its piece:
        // 0 inside, 1 on the face, 2 at the vertex.
        let (t, piece) = if mu * vn >= s.a {
            (vn, 0)
        } else {
            let face = (vn + mu * s.a) * lim.inv_row_norm * lim.inv_row_norm;
            if h * face >= s.c {
                (face, 1)
            } else {
                ((vn + mu * s.a + h * s.c) / (1.0 + mu * mu + h * h), 2)
            }
        };
        // The tangential force at normal force `level` on piece `piece`, and the tangential
        // multipliers `(lambda_k, lambda_next)` of `vt` minus it.
        let tangential = |level: f64, piece: u8| -> ([f64; 2], [f64; 2]) {
            let (da, dc) = match piece {
                0 => (0.0, 0.0),
                1 => (s.a - mu * level, 0.0),
                _ => (s.a - mu * level, s.c - h * level),
            };
            let next = dc / sin2;
            let lambda = [da - next * cos2, next];
            // `vt - ft = da n + dc side n_perp`, `n_perp = (-n2, n1)`.
            let (n, w) = (s.normal, s.side * dc);
            ([v[1] - da * n[0] + w * n[1], v[2] - da * n[1] - w * n[0]], lambda)
        };
        let (kind, level) = if t < lim.fmin {
            (Kind::MinNormal, lim.fmin)
        } else if t > lim.fmax {
            (Kind::MaxNormal, lim.fmax)
        } else {
            let (ft, lambda) = tangential(t, piece);
            let piece = match piece {
                0 => PyramidPiece::Inside,
                1 => PyramidPiece::Face {
                    k: s.k,
                    lambda: lambda[0],
                },
                _ => PyramidPiece::Edge {
                    k: s.k,
                    next: s.next,
                    lambda,
                },
            };
            return ([t, ft[0], ft[1]], piece);
        };
        if kind == Kind::MinNormal && !lim.has_min() {
            // `t < 0`: `v` is in the polar cone. `vn = -mu' sum lambda`, `vt` the tangential
            // parts' combination, the rest of the sum on the faces' sum.
            let (_, lambda) = tangential(0.0, 2);
            let total = -vn / mu;
            let lambda = [lambda[0], lambda[1], total - lambda[0] - lambda[1]];
            return (
                [0.0; 3],
                PyramidPiece::Apex {
                    k: s.k,
                    next: s.next,
                    lambda,
                },
            );
        }
        // Held at the limit: the friction piece at that normal force.
        let piece = if mu * level >= s.a {
            0
        } else if h * level >= s.c {
            1
        } else {
            2
        };
        let (ft, lambda) = tangential(level, piece);
        // `vn - level = side_limit lambda_limit - mu' (lambda_k + lambda_next)`.
        let sign = if kind == Kind::MaxNormal { 1.0 } else { -1.0 };
        let limit = sign * (vn - level + mu * (lambda[0] + lambda[1]));
        let piece = match piece {
            0 => PyramidPiece::Limit { kind, lambda: limit },
            1 => PyramidPiece::LimitFace {
                kind,
                limit,
                k: s.k,
                lambda: lambda[0],
            },
            _ => PyramidPiece::LimitEdge {
                kind,
                limit,
                k: s.k,
                next: s.next,
                lambda,
            },
        };
        ([level, ft[0], ft[1]], piece)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::Shape;
    use crate::settings::FrictionModel;

    fn limits(friction: &Friction, mu: f64, fmin: f64, fmax: f64) -> FrictionSet {
        let mut lim = FrictionSet {
            mu,
            inv_row_norm: 1.0,
            fmin,
            fmax,
            shape: Shape::Hard,
        };
        friction.set_mu(&mut lim, mu);
        lim
    }

    /// Whether `f` satisfies every row of the set within `slack`, by scanning all `m` faces.
    fn inside(friction: &Friction, lim: &FrictionSet, f: &[f64; 3], slack: f64) -> bool {
        let faces = (0..friction.faces() as u32).all(|k| friction.value(Kind::Face(k), lim, f) <= slack);
        faces && f[0] >= lim.fmin - slack && f[0] <= lim.fmax + slack
    }

    /// A deterministic spread of points: a lattice over a box, shifted off the symmetry axes.
    fn points() -> impl Iterator<Item = [f64; 3]> {
        let axis = |k: i32| k as f64 * 0.37 + 0.011;
        (-6..=6).flat_map(move |a| (-6..=6).flat_map(move |b| (-6..=6).map(move |c| [axis(a), axis(b), axis(c)])))
    }

    /// Points of the set's boundary and inside it near the pieces: a lattice of normal forces
    /// times a fine ring of tangential directions at several fractions of the face's reach.
    fn set_samples(friction: &Friction, lim: &FrictionSet) -> Vec<[f64; 3]> {
        let mut out = Vec::new();
        let mu = friction.face_mu(lim);
        let top = if lim.fmax.is_finite() { lim.fmax } else { 3.0 };
        for i in 0..=24 {
            let t = lim.fmin + (top - lim.fmin) * i as f64 / 24.0;
            for j in 0..360 {
                let phi = 2.0 * std::f64::consts::PI * j as f64 / 360.0;
                for frac in [0.0, 0.5, 1.0, 1.5] {
                    let f = [t, frac * mu * t * phi.cos(), frac * mu * t * phi.sin()];
                    // Scale radially onto the polygon when outside it.
                    let worst = (0..friction.faces() as u32)
                        .map(|k| friction.value(Kind::Face(k), lim, &[0.0, f[1], f[2]]))
                        .fold(0.0f64, f64::max);
                    let shrink = if worst > mu * t && worst > 0.0 {
                        mu * t / worst
                    } else {
                        1.0
                    };
                    out.push([t, f[1] * shrink, f[2] * shrink]);
                }
            }
        }
        out
    }

    /// The projection is in the set, no sampled point of the set is nearer, and `v - f` is the
    /// piece's combination of active row normals with non-negative multipliers (the projection's
    /// optimality conditions, which make it unique), on a lattice of points for several face
    /// counts, friction coefficients, limits and both pyramids.
    #[test]
    fn projection_onto_the_limited_pyramid_is_the_nearest_point_with_its_multipliers() {
        let mut seen = std::collections::HashSet::new();
        for model in [FrictionModel::OuterPyramid, FrictionModel::InnerPyramid] {
            for m in [3u32, 4, 5, 8, 12, 64] {
                let friction = Friction::new(model, m);
                for (mu, fmin, fmax) in [
                    (0.3, 0.0, f64::INFINITY),
                    (0.5, 0.4, 1.1),
                    (2.0, 0.0, 0.8),
                    (0.3, 0.5, 0.5),
                    (1.0, 0.0, 0.0),
                ] {
                    let lim = limits(&friction, mu, fmin, fmax);
                    let samples = set_samples(&friction, &lim);
                    for v in points() {
                        let (f, piece) = friction.project_onto_pyramid(&lim, &v);
                        let at = format!("{model:?} m={m} mu={mu} [{fmin}, {fmax}] {v:?} -> {f:?} {piece:?}");
                        assert!(inside(&friction, &lim, &f, 1e-13), "{at}");
                        let dist = |x: &[f64; 3]| (0..3).map(|k| (x[k] - v[k]).powi(2)).sum::<f64>();
                        assert!(samples.iter().all(|x| dist(x) >= dist(&f) - 1e-12), "{at}");
                        let mut rest: [f64; 3] = std::array::from_fn(|k| v[k] - f[k]);
                        let (rows, count) = piece.rows(m as usize);
                        for &(kind, lambda) in &rows[..count] {
                            assert!(lambda >= -1e-13, "{at}: {kind:?} multiplier {lambda}");
                            // An active row holds with equality.
                            let value = friction.value(kind, &lim, &f);
                            assert!(value.abs() <= 1e-13, "{at}: {kind:?} value {value}");
                            let (a, _) = friction.row(kind, &lim);
                            (0..3).for_each(|k| rest[k] -= lambda * a[k]);
                        }
                        assert!(rest.iter().all(|r| r.abs() < 1e-12), "{at}: {rest:?}");
                        seen.insert(std::mem::discriminant(&piece));
                    }
                }
            }
        }
        assert_eq!(seen.len(), 7, "every piece was exercised");
    }
}
