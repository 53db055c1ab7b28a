//! Method "exact" on the pyramids (every contact hard, at least [`DUAL_MIN_CONTACTS`] of them):
//! the exact cone's dual Newton method ([`DualNewton`]) with each contact's force the projection
//! of `v_i = B_i^T z` onto its pyramid cut by its normal-force limits
//! ([`Friction::project_onto_pyramid`], `O(1)` whatever `m`).
//!
//! The dual `theta(z) = z . t - 1/2 ||f(z)||^2` is then piecewise quadratic in the (at most 6)
//! equilibrium multipliers. Its generalised Hessian is `diag(sigma^2)` minus, per contact on its
//! set's boundary, `B_i P_i B_i^T` with `P_i` the projector onto the span of its active rows'
//! normals: rank one on a face or a limit, two on an edge or where a face meets a limit, three at
//! a vertex of a limit or at the apex. So each step costs `O(n)` for any `m`, and once the pieces
//! are identified one Newton step ends the solve. The damping, the crossing of the first plane a
//! step reaches (a face into the pyramid, a limit), the stall test and the warm start from the
//! last `z` are the cone's; an exact line search would cross up to `m / 2` faces per contact.
//!
//! Where the dual method does not converge within its step limit (infeasible wrenches, whose
//! dual grows without bound; rank-deficient grasps; stalls at apexes or limits) the active-set
//! method takes over from its own warm start and ends at the optimum or with its Farkas
//! certificate ([`ExactPyramids`]).

use super::active_set::ActiveSet;
use super::cone_dual::{DualNewton, Plane, Projections, add_rows, drop_direction, project_contact};
use super::kkt::Kkt;
use super::outcome::Outcome;
use crate::friction::{Friction, FrictionSet, Kind, PyramidPiece};
use crate::geometry::layout::Layout;
use crate::linalg::{axpy6, dot3};
use crate::problem::Problem;

/// Contacts from which [`crate::Method::Exact`] on the pyramids runs this method first (every
/// contact hard). With fewer, the active set's changes (each `O(n d)`, `d = 3n - 6`, and few of
/// them) cost less than the dual method's Newton steps, whose count does not shrink with `n`;
/// from here on the active set's cost grows about as `n^3` and the dual method's as `n`. A fixed
/// rule of the model and the size, so that results do not depend on the machine.
pub(crate) const DUAL_MIN_CONTACTS: usize = 8;

/// The pyramids' sets: each hard contact's pyramid cut by its normal-force limits.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pyramids;

/// The dual Newton method on the pyramids.
pub(crate) type PyramidDual = DualNewton<Pyramids>;

impl Projections for Pyramids {
    type Piece = PyramidPiece;
    const INSIDE: PyramidPiece = PyramidPiece::Inside;
    /// An edge's two faces, or a face and a limit.
    const PLANES: usize = 2;

    fn project(p: &Problem, z: &[f64; 6], f: &mut [f64], pieces: &mut [PyramidPiece], r: &mut [f64; 6]) -> f64 {
        let (columns, _) = p.range_rows();
        let friction = p.friction();
        let contacts = Layout::hard_contacts(columns).iter().zip(Layout::hard_contacts_mut(f));
        let mut squares = 0.0;
        for (((g, fi), piece), lim) in contacts.zip(pieces.iter_mut()).zip(p.friction_sets()) {
            squares += project_contact(g, z, fi, piece, r, |v| friction.project_onto_pyramid(lim, v));
        }
        squares
    }

    fn lose_curvature(p: &Problem, pieces: &[PyramidPiece], planes: &mut [Option<Plane>], m: &mut [[f64; 6]; 6]) {
        let (columns, _) = p.range_rows();
        let contacts = p.friction_sets().iter().zip(pieces).zip(planes.as_chunks_mut::<2>().0);
        for (((lim, piece), planes), g) in contacts.zip(Layout::hard_contacts(columns)) {
            *planes = lose_pyramid_curvature(p.friction(), piece, lim, g, m);
        }
    }

    fn multipliers(p: &Problem, pieces: &[PyramidPiece], f: &[f64], g: &mut [f64], kkt: &mut Kkt) {
        let faces = p.friction().faces();
        for (i, piece) in pieces.iter().enumerate() {
            let (rows, count) = piece.rows(faces);
            add_rows(p, i, &rows[..count], f, &mut g[p.layout().range(i)], kkt);
        }
    }

    fn same_piece(a: &PyramidPiece, b: &PyramidPiece) -> bool {
        use PyramidPiece::*;
        match (*a, *b) {
            (Inside, Inside) | (Apex { .. }, Apex { .. }) => true,
            (Face { k, .. }, Face { k: l, .. }) => k == l,
            (Edge { k, next, .. }, Edge { k: l, next: m, .. }) => (k, next) == (l, m),
            (Limit { kind, .. }, Limit { kind: other, .. }) => kind == other,
            (LimitFace { kind, k, .. }, LimitFace { kind: other, k: l, .. }) => kind == other && k == l,
            (
                LimitEdge { kind, k, next, .. },
                LimitEdge {
                    kind: other,
                    k: l,
                    next: m,
                    ..
                },
            ) => kind == other && (k, next) == (l, m),
            _ => false,
        }
    }

    fn scale(piece: &mut PyramidPiece, alpha: f64) {
        piece.scale(alpha);
    }
}

/// Subtracts `B_i P B_i^T` from `m`, `P` the projector onto the span of the active rows'
/// normals of the contact's piece (columns `g`). Returns the piece's planes: its row on a face or
/// a limit; both rows on an edge or where a face meets a limit (each releasing onto the other's
/// piece); none at a vertex of a limit or at the apex.
fn lose_pyramid_curvature(
    friction: &Friction,
    piece: &PyramidPiece,
    lim: &FrictionSet,
    g: &[[f64; 6]; 3],
    m: &mut [[f64; 6]; 6],
) -> [Option<Plane>; 2] {
    let face = |k: u32| friction.hard_row(Kind::Face(k), lim).0;
    let sign = |kind: Kind| if kind == Kind::MinNormal { -1.0 } else { 1.0 };
    // The plane of the row `a` of multiplier `lambda` on a piece whose other row is `other`.
    let release = |a: [f64; 3], other: Option<[f64; 3]>, lambda: f64| {
        let q = other.map_or(a, |b| {
            let along = dot3(&a, &b) / dot3(&b, &b);
            std::array::from_fn(|k| a[k] - along * b[k])
        });
        let mut x = [0.0; 6];
        for k in 0..3 {
            axpy6(q[k], &g[k], &mut x);
        }
        Some(Plane {
            x,
            scale: 1.0 / dot3(&q, &q),
            lambda,
        })
    };
    let limit = |kind: Kind| [sign(kind), 0.0, 0.0];
    let planes = match *piece {
        PyramidPiece::Face { k, lambda } => [release(face(k), None, lambda), None],
        PyramidPiece::Limit { kind, lambda } => [release(limit(kind), None, lambda), None],
        PyramidPiece::Edge { k, next, lambda } => [
            release(face(k), Some(face(next)), lambda[0]),
            release(face(next), Some(face(k)), lambda[1]),
        ],
        PyramidPiece::LimitFace {
            kind,
            limit: l,
            k,
            lambda,
        } => [
            release(limit(kind), Some(face(k)), l),
            release(face(k), Some(limit(kind)), lambda),
        ],
        _ => [None; 2],
    };
    let mut drop = |coef: f64, d: [f64; 4]| drop_direction(g, coef, d, m);
    match *piece {
        PyramidPiece::Inside => {}
        PyramidPiece::Face { k, .. } => {
            let a = face(k);
            drop(lim.inv_row_norm * lim.inv_row_norm, [a[0], a[1], a[2], 0.0]);
        }
        PyramidPiece::Limit { kind, .. } => {
            drop(1.0, [sign(kind), 0.0, 0.0, 0.0]);
        }
        // Only the edge's ray `(1, R u)` is left (`R = mu' / cos(pi/m)` the circumradius per unit
        // normal force): its orthogonal complement is spanned by the tangential `u_perp` and
        // `(-R, u) / sqrt(1 + R^2)`.
        PyramidPiece::Edge { k, next, .. } => {
            let u = friction.edge_direction(k, next);
            let (_, _, tan) = friction.face_angles();
            let radius = friction.face_mu(lim) * (1.0 + tan * tan).sqrt();
            let inv = 1.0 / (1.0 + radius * radius).sqrt();
            drop(1.0, [0.0, -u[1], u[0], 0.0]);
            drop(1.0, [-radius * inv, u[0] * inv, u[1] * inv, 0.0]);
        }
        // The normal and the face's (unit) tangential normal.
        PyramidPiece::LimitFace { k, .. } => {
            let a = face(k);
            drop(1.0, [1.0, 0.0, 0.0, 0.0]);
            drop(1.0, [0.0, a[1], a[2], 0.0]);
        }
        PyramidPiece::LimitEdge { .. } | PyramidPiece::Apex { .. } => {
            for k in 0..3 {
                let mut d = [0.0; 4];
                d[k] = 1.0;
                drop(1.0, d);
            }
        }
    }
    planes
}

/// The pyramids' strategy: the dual Newton method, then the active-set method where it stalls;
/// both keep their warm starts between solves.
#[derive(Clone, Debug)]
pub(crate) struct ExactPyramids {
    dual: PyramidDual,
    active: ActiveSet,
}

impl ExactPyramids {
    pub(crate) fn new(layout: &Layout) -> Self {
        ExactPyramids {
            dual: PyramidDual::new(layout),
            active: ActiveSet::new(layout.num_forces()),
        }
    }

    /// Forget the warm starts.
    pub(crate) fn reset(&mut self) {
        self.dual.reset();
        self.active.reset();
    }

    /// The grasp is about to change (see [`DualNewton::before_change`]).
    pub(crate) fn before_change(&mut self, p: &Problem) {
        self.dual.before_change(p);
    }

    /// The geometry changed: the active set refactors before its next solve, the dual method
    /// carries its start over to the new rows.
    pub(crate) fn invalidate(&mut self) {
        self.active.invalidate();
        self.dual.invalidate();
    }

    /// Solves into `f`: the dual method's optimum, or the active set's outcome after the steps
    /// the dual method spent (counted in its iterations).
    pub(crate) fn solve(&mut self, p: &mut Problem, f: &mut [f64], max_iterations: u32) -> Outcome {
        p.update_particular();
        match self.dual.solve(p, max_iterations) {
            Ok(optimum) => {
                f.copy_from_slice(self.dual.forces());
                optimum.outcome(0)
            }
            Err(spent) => {
                p.update_null();
                let mut outcome = self.active.solve(p, f, max_iterations.saturating_sub(spent));
                outcome.iterations += spent;
                outcome
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::cone_dual::tests::{assert_hessian_is_the_derivative, paper_problem};
    use crate::settings::FrictionModel;
    use std::collections::HashSet;
    use std::mem::discriminant;

    /// The generalised Hessian is the derivative of the gradient at points of the paper's grasp
    /// on both pyramids, without and with limits, where the contacts sit on faces, edges,
    /// limits, their intersections and the apex.
    #[test]
    fn hessian_is_the_derivative_of_the_gradient() {
        let mut seen = HashSet::new();
        for model in [FrictionModel::OuterPyramid, FrictionModel::InnerPyramid] {
            for (min, max) in [(0.0, f64::INFINITY), (0.4, 0.9), (0.0, 0.5), (0.2, 0.3)] {
                let p = paper_problem(model, &[0.1, 0.2, -1.0, 0.05, -0.02, 0.03], min, max);
                let scales = [1.0, 3.0, 10.0, -2.0, 0.7, -0.3, 0.2, 0.1, 0.05, 0.02];
                let pieces = assert_hessian_is_the_derivative(&mut PyramidDual::new(p.layout()), &p, &scales);
                seen.extend(pieces.iter().flatten().map(discriminant));
            }
        }
        assert_eq!(seen.len(), 7, "every piece was reached");
    }
}

#[cfg(test)]
mod paper_tests {
    use super::*;
    use crate::methods::cone_dual::tests::paper_problem;
    use crate::methods::exact_cone::tests::distance;
    use crate::report::Status;
    use crate::settings::FrictionModel;

    /// The paper's Examples 1 and 2 on both pyramids (three contacts, where the dispatcher keeps
    /// the active set alone): the dual method converges by itself in 4 Newton steps on Example 1
    /// and 6 (outer) or 9 (inner) on Example 2 (against the active set's 7 and 9 changes), with
    /// a KKT residual at round-off, to the active set's forces, and on the outer pyramid to the
    /// optima of `tests/paper.rs`.
    #[test]
    fn paper_examples_converge_to_the_active_sets_optima() {
        let (ex1, ex2) = ([0.0, 0.0, -1.0, 0.0, 0.0, 0.0], [1.0, -2.0, 5.0, -4.0, 1.0, 2.0]);
        for (model, ex2_steps) in [(FrictionModel::OuterPyramid, 6), (FrictionModel::InnerPyramid, 9)] {
            for (w, steps, changes, optimum) in [(ex1, 4, 7, 2.4872326232), (ex2, ex2_steps, 9, 12.5732000947)] {
                let mut p = paper_problem(model, &w, 0.0, f64::INFINITY);
                let mut dual = PyramidDual::new(p.layout());
                let done = dual.solve(&p, 100).expect("converges");
                let size = done.scan.force_norm;
                assert_eq!(done.steps, steps, "{model:?} {w:?}");
                assert!(done.kkt <= 1e-12 * size, "{model:?} {w:?}: {done:?}");
                // Through either factorisation of the grasp: the mirror-image faces of contacts
                // 1 and 3 tie on Example 1, and round-off must not break the tie.
                for svd in [false, true] {
                    if svd {
                        p.reduce_by_svd();
                        p.update_particular();
                    }
                    let mut active = ActiveSet::new(9);
                    let mut f = vec![0.0; 9];
                    p.update_null();
                    let alone = active.solve(&mut p, &mut f, 100);
                    assert_eq!((alone.status, alone.iterations), (Status::Optimal, changes), "{svd}");
                    assert!(distance(dual.forces(), &f) <= 1e-12 * size, "{model:?} {w:?}");
                }
                if model == FrictionModel::OuterPyramid {
                    assert!((size - optimum).abs() < 1e-10, "{size}");
                }
            }
        }
    }
}
