//! The exact cone's friction set as a projection: the nearest point of a contact's Coulomb cone
//! cut by its normal-force limits, with the piece of the set it lands on and that piece's
//! multipliers (what the cone's dual Newton method evaluates per contact).

use super::{FrictionSet, Kind};

/// Where the projection of a point onto a contact's friction set lands (see
/// [`project_onto_cone`]), with the multipliers that write the point minus its projection as a
/// combination of the active rows' normals `a` of [`Friction::row`]. Tangential vectors have
/// three entries (a hard contact's third is zero), points four (zero beyond the contact's
/// components).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Piece {
    /// The point is in the set.
    Inside,
    /// On a limit's flat face: `fn` held at the limit, `ft` kept.
    Limit { kind: Kind, lambda: f64 },
    /// On the cone's smooth surface, along the unit tangential direction `u`, with the
    /// tangential force shrunk by `ratio = ||ft|| / ||vt||`.
    Surface { u: [f64; 3], ratio: f64, lambda: f64 },
    /// On the circle where the cone meets a limit: both rows active.
    Rim {
        u: [f64; 3],
        ratio: f64,
        lambda: f64,
        kind: Kind,
        limit: f64,
    },
    /// At the apex (no minimum normal force): the point `v` lies in the polar cone, and is the
    /// multiplier vector of the non-smooth apex.
    Apex { v: [f64; 4] },
}

impl Piece {
    /// The piece of `alpha v` (`alpha > 0`) on a cone (no normal-force limits, so no `Limit` or
    /// `Rim`): the same piece with its multipliers times `alpha`.
    pub(crate) fn scale(&mut self, alpha: f64) {
        match self {
            Piece::Inside => {}
            Piece::Limit { lambda, .. } | Piece::Surface { lambda, .. } | Piece::Rim { lambda, .. } => *lambda *= alpha,
            Piece::Apex { v } => v.iter_mut().for_each(|x| *x *= alpha),
        }
    }

    /// The active rows with their multipliers, `v - f = sum lambda a`, and their count (none
    /// inside the set and at the apex, whose multipliers are `v` itself).
    pub(crate) fn rows(&self) -> ([(Kind, f64); 2], usize) {
        let cone = |u: [f64; 3]| Kind::ConePlane {
            c: u[0],
            s: u[1],
            t: u[2],
        };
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

/// The Euclidean projection of a contact's local point `v` (`W` components: 3 hard, 4 soft with
/// the scaled torsion, 1 frictionless) onto its friction set for the exact cone: the round cone
/// `||vt|| <= mu fn` cut by the normal-force limits `fmin <= fn <= fmax` (a frictionless
/// contact's cone has `mu = 0`), a solid of revolution about the normal. So it is the
/// projection of `(vn, ||vt||)` onto a trapezoid in a plane, in closed form, with one square root
/// and at most one division.
// Inlined: as a call, returning its force and piece through memory costs more time than its
// arithmetic.
#[inline(always)]
pub(crate) fn project_onto_cone<const W: usize>(lim: &FrictionSet, v: &[f64; W]) -> ([f64; W], Piece) {
    let (mu, vn) = (lim.cone_mu(), v[0]);
    let rho = v[1..].iter().map(|x| x * x).sum::<f64>().sqrt();
    let held = |kind: Kind, level: f64, lambda: f64| {
        let mut f = *v;
        f[0] = level;
        (f, Piece::Limit { kind, lambda })
    };
    // The unit tangential direction (padded to three) and the point with its tangential part
    // scaled by `ratio` and normal force `level`.
    let direction = |inv: f64| -> [f64; 3] { std::array::from_fn(|k| if k + 1 < W { v[k + 1] * inv } else { 0.0 }) };
    let shrunk =
        |level: f64, ratio: f64| -> [f64; W] { std::array::from_fn(|k| if k == 0 { level } else { ratio * v[k] }) };
    // On a rim at normal force `level`: the tangential force scaled onto the cone, and the
    // multipliers from `v - f = limit a_limit + lambda a_cone`.
    let rim = |kind: Kind, level: f64| {
        let inv = 1.0 / rho;
        let ratio = mu * level * inv;
        let lambda = rho - mu * level;
        let side = if kind == Kind::MaxNormal { 1.0 } else { -1.0 };
        let limit = side * (vn - level + mu * lambda);
        let piece = Piece::Rim {
            u: direction(inv),
            ratio,
            lambda,
            kind,
            limit,
        };
        (shrunk(level, ratio), piece)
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
            let mut polar = [0.0; 4];
            polar[..W].copy_from_slice(v);
            ([0.0; W], Piece::Apex { v: polar })
        } else if rho <= mu * lim.fmin {
            held(Kind::MinNormal, lim.fmin, lim.fmin - vn)
        } else {
            rim(Kind::MinNormal, lim.fmin)
        }
    } else if s >= lim.fmax {
        rim(Kind::MaxNormal, lim.fmax)
    } else {
        let inv = 1.0 / rho;
        let ratio = mu * s * inv;
        let lambda = (rho - mu * vn) * lim.inv_row_norm * lim.inv_row_norm;
        (
            shrunk(s, ratio),
            Piece::Surface {
                u: direction(inv),
                ratio,
                lambda,
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::Friction;
    use crate::settings::FrictionModel;

    fn limits(mu: f64, fmin: f64, fmax: f64) -> FrictionSet {
        let cone = Friction::new(FrictionModel::ExactCone, 0);
        let mut lim = FrictionSet {
            mu,
            inv_row_norm: 1.0,
            fmin,
            fmax,
            shape: crate::friction::Shape::Hard,
        };
        cone.set_mu(&mut lim, mu);
        lim
    }

    fn inside(lim: &FrictionSet, f: &[f64; 3], slack: f64) -> bool {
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
                    assert_eq!(polar[..3], v);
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
