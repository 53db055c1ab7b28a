//! Method "exact" on the pyramids (at least [`DUAL_MIN_CONTACTS`] contacts): the exact cone's
//! dual Newton method ([`DualNewton`]) with each contact's force the projection of
//! `v_i = B_i^T z` onto its set cut by its normal-force limits: a hard contact's pyramid in
//! closed form ([`Friction::project_onto_pyramid`], `O(1)` whatever `m`), a soft finger's pyramid
//! and a frictionless contact's half-line row by row ([`Friction::project_onto_polytope`], a few
//! rounds of the `O(1)` face lookup).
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
use super::cone_dual::{
    DualNewton, InscribedDual, Plane, Projections, add_rows, drop_direction, fixed, fixed_mut, project_contact,
};
use super::kkt::Kkt;
use super::outcome::Outcome;
use crate::friction::{Friction, FrictionSet, Kind, PyramidPiece, RowsPiece};
use crate::geometry::layout::Layout;
use crate::linalg::{axpy6, dot_first};
use crate::problem::Problem;

/// Contacts from which [`crate::Method::Exact`] on the pyramids runs this method first, whatever
/// the contacts' models. With fewer, the active set's changes (each `O(n d)`, `d = 3n - 6`, and
/// few of them) cost less than the dual method's Newton steps, whose count does not shrink with
/// `n`; from here on the active set's cost grows about as `n^3` and the dual method's as `n`. A
/// fixed rule of the size, so that results do not depend on the machine.
pub(crate) const DUAL_MIN_CONTACTS: usize = 5;

/// Relative residual to which a cold solve first runs the dual of the round cones inscribed in
/// the pyramids (the exact cone's model on the same contacts and limits, each cone of its
/// pyramid's face coefficient `mu'`) before the pyramids' own: a smooth dual whose
/// Newton steps are not cut short by the pyramids' faces, and whose optimum lies near theirs
/// (closer the more faces), so the pyramids' steps start where their pieces are nearly known.
/// Its Newton steps count in the solve's iterations. A rough start suffices: a tighter one costs
/// the cone's last steps and saves few of the pyramids'.
const CONE_START: f64 = 1e-2;

/// Newton steps at most for that start: it takes two to four, and where the round cones cannot
/// hold the wrench that the pyramids can (their sets are smaller) their dual grows without bound
/// and the start is given up for the usual one.
const CONE_START_STEPS: u32 = 6;

/// The pyramids' sets: each hard contact's pyramid, soft finger's pyramid or frictionless
/// contact's half-line, cut by its normal-force limits.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pyramids;

/// The dual Newton method on the pyramids.
pub(crate) type PyramidDual = DualNewton<Pyramids>;

/// Where a contact's projection lands: a hard contact's piece of its pyramid (closed form), or
/// the active rows of another contact's set (found row by row).
#[derive(Clone, Copy, Debug)]
pub(crate) enum PolyPiece {
    Pyramid(PyramidPiece),
    Rows(RowsPiece),
}

impl PolyPiece {
    fn inside(&self) -> bool {
        matches!(self, PolyPiece::Pyramid(PyramidPiece::Inside)) || matches!(self, PolyPiece::Rows(r) if r.count() == 0)
    }
}

/// A hard contact's projection onto its pyramid in closed form, as [`Projections::project`]
/// takes it.
#[inline(always)]
fn project_hard(friction: &Friction, lim: &FrictionSet, v: &[f64; 3]) -> ([f64; 3], PolyPiece) {
    let (x, piece) = friction.project_onto_pyramid(lim, v);
    (x, PolyPiece::Pyramid(piece))
}

/// A contact's projection onto its set row by row, as [`Projections::project`] takes it, from
/// the contact's piece on entry (`guess`). Forces of `NaN` when the rounds run out: a trial point
/// is then rejected, and a solve whose current point has them hands over to the active set.
fn project_rows<const W: usize>(
    friction: &Friction,
    lim: &FrictionSet,
    v: &[f64; W],
    guess: PolyPiece,
) -> ([f64; W], PolyPiece) {
    let guess = match guess {
        PolyPiece::Rows(rows) => rows,
        PolyPiece::Pyramid(_) => RowsPiece::INSIDE,
    };
    match friction.project_onto_polytope(lim, v, &guess) {
        Some((f, piece)) => (f, PolyPiece::Rows(piece)),
        None => ([f64::NAN; W], PolyPiece::Rows(RowsPiece::INSIDE)),
    }
}

impl Projections for Pyramids {
    type Piece = PolyPiece;
    const INSIDE: PolyPiece = PolyPiece::Rows(RowsPiece::INSIDE);
    /// An edge's two faces, or a face and a limit.
    const PLANES: usize = 2;

    fn project(p: &Problem, z: &[f64; 6], f: &mut [f64], pieces: &mut [PolyPiece], r: &mut [f64; 6]) -> f64 {
        let (columns, _) = p.range_rows();
        let friction = p.friction();
        let mut squares = 0.0;
        if p.all_hard() {
            let contacts = Layout::hard_contacts(columns).iter().zip(Layout::hard_contacts_mut(f));
            for (((g, fi), piece), lim) in contacts.zip(pieces.iter_mut()).zip(p.friction_sets()) {
                squares += project_contact(g, z, fi, piece, r, |v| project_hard(friction, lim, v));
            }
            return squares;
        }
        for (i, (piece, lim)) in pieces.iter_mut().zip(p.friction_sets()).enumerate() {
            let range = p.layout().range(i);
            let (g, fi) = (&columns[range.clone()], &mut f[range]);
            let guess = *piece;
            squares += match g.len() {
                3 => project_contact::<3, _>(fixed(g), z, fixed_mut(fi), piece, r, |v| project_hard(friction, lim, v)),
                4 => project_contact::<4, _>(fixed(g), z, fixed_mut(fi), piece, r, |v| {
                    project_rows(friction, lim, v, guess)
                }),
                _ => project_contact::<1, _>(fixed(g), z, fixed_mut(fi), piece, r, |v| {
                    project_rows(friction, lim, v, guess)
                }),
            };
        }
        squares
    }

    fn lose_curvature(p: &Problem, pieces: &[PolyPiece], planes: &mut [Option<Plane>], m: &mut [[f64; 6]; 6]) {
        let friction = p.friction();
        let contacts = p.friction_sets().iter().zip(pieces).zip(planes.as_chunks_mut::<2>().0);
        if p.all_hard() {
            let (columns, _) = p.range_rows();
            for (((lim, piece), planes), g) in contacts.zip(Layout::hard_contacts(columns)) {
                *planes = lose_poly_curvature(friction, piece, lim, g, m);
            }
            return;
        }
        for (i, ((lim, piece), planes)) in contacts.enumerate() {
            let g = p.contact_columns(i);
            *planes = match g.len() {
                3 => lose_poly_curvature::<3>(friction, piece, lim, fixed(g), m),
                4 => lose_poly_curvature::<4>(friction, piece, lim, fixed(g), m),
                _ => lose_poly_curvature::<1>(friction, piece, lim, fixed(g), m),
            };
        }
    }

    fn multipliers(p: &Problem, pieces: &[PolyPiece], f: &[f64], g: &mut [f64], kkt: &mut Kkt) {
        let faces = p.friction().faces();
        for (i, piece) in pieces.iter().enumerate() {
            let (rows, count) = match piece {
                PolyPiece::Pyramid(piece) => piece.rows(faces),
                PolyPiece::Rows(piece) => piece.rows(),
            };
            let range = p.layout().range(i);
            add_rows(
                p.friction(),
                p.friction_set(i),
                &rows[..count],
                &f[range.clone()],
                &mut g[range],
                kkt,
            );
        }
    }

    fn same_piece(a: &PolyPiece, b: &PolyPiece) -> bool {
        match (a, b) {
            (PolyPiece::Pyramid(a), PolyPiece::Pyramid(b)) => same_pyramid_piece(a, b),
            (PolyPiece::Rows(a), PolyPiece::Rows(b)) => a.same_rows(b),
            (a, b) => a.inside() && b.inside(),
        }
    }

    fn scale(piece: &mut PolyPiece, alpha: f64) {
        match piece {
            PolyPiece::Pyramid(piece) => piece.scale(alpha),
            PolyPiece::Rows(piece) => piece.scale(alpha),
        }
    }
}

/// Whether two pieces of a hard contact's pyramid are the same piece.
fn same_pyramid_piece(a: &PyramidPiece, b: &PyramidPiece) -> bool {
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

/// [`lose_pyramid_curvature`] or [`lose_rows_curvature`], as the contact's piece is (a contact of
/// `W` components, columns `g`).
#[inline(always)]
fn lose_poly_curvature<const W: usize>(
    friction: &Friction,
    piece: &PolyPiece,
    lim: &FrictionSet,
    g: &[[f64; 6]; W],
    m: &mut [[f64; 6]; 6],
) -> [Option<Plane>; 2] {
    match piece {
        // Only a hard contact lands on a piece of a hard pyramid.
        PolyPiece::Pyramid(piece) => lose_pyramid_curvature(friction, piece, lim, fixed(g.as_slice()), m),
        PolyPiece::Rows(piece) => lose_rows_curvature(friction, piece, lim, g, m),
    }
}

/// The plane of the row of normal `a` and multiplier `lambda` on a piece whose other row, if
/// any, has the normal `other` (see [`Plane`]), seen through the contact's columns `g`.
fn release<const W: usize>(a: [f64; 4], other: Option<[f64; 4]>, lambda: f64, g: &[[f64; 6]; W]) -> Option<Plane> {
    let dot = |x: &[f64; 4], y: &[f64; 4]| dot_first::<W>(x, y);
    let q = other.map_or(a, |b| {
        let along = dot(&a, &b) / dot(&b, &b);
        std::array::from_fn(|k| a[k] - along * b[k])
    });
    let mut x = [0.0; 6];
    for k in 0..W {
        axpy6(q[k], &g[k], &mut x);
    }
    Some(Plane {
        x,
        scale: 1.0 / dot(&q, &q),
        lambda,
    })
}

/// Subtracts `B_i P B_i^T` from `m`, `P` the projector onto the span of the active rows' normals
/// of a piece found row by row (an orthonormal basis of that span by Gram–Schmidt: the rows are
/// independent). Returns the piece's planes: its row when it has one, both rows when two, none
/// from three on.
fn lose_rows_curvature<const W: usize>(
    friction: &Friction,
    piece: &RowsPiece,
    lim: &FrictionSet,
    g: &[[f64; 6]; W],
    m: &mut [[f64; 6]; 6],
) -> [Option<Plane>; 2] {
    let (rows, count) = piece.rows();
    let normals: [[f64; 4]; 4] = std::array::from_fn(|j| {
        if j < count {
            friction.row(rows[j].0, lim).0
        } else {
            [0.0; 4]
        }
    });
    let planes = match count {
        1 => [release(normals[0], None, rows[0].1, g), None],
        2 => [
            release(normals[0], Some(normals[1]), rows[0].1, g),
            release(normals[1], Some(normals[0]), rows[1].1, g),
        ],
        _ => [None; 2],
    };
    let mut basis = [[0.0; 4]; 4];
    for j in 0..count {
        let mut q = normals[j];
        for e in &basis[..j] {
            let along = dot_first::<W>(e, &q);
            (0..W).for_each(|k| q[k] -= along * e[k]);
        }
        let inv = 1.0 / dot_first::<W>(&q, &q).sqrt();
        basis[j] = q.map(|x| x * inv);
        drop_direction(g, 1.0, basis[j], m);
    }
    planes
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
    let face = |k: u32| {
        let a = friction.hard_row(Kind::Face(k), lim).0;
        [a[0], a[1], a[2], 0.0]
    };
    let sign = |kind: Kind| if kind == Kind::MinNormal { -1.0 } else { 1.0 };
    let limit = |kind: Kind| [sign(kind), 0.0, 0.0, 0.0];
    let planes = match *piece {
        PyramidPiece::Face { k, lambda } => [release(face(k), None, lambda, g), None],
        PyramidPiece::Limit { kind, lambda } => [release(limit(kind), None, lambda, g), None],
        PyramidPiece::Edge { k, next, lambda } => [
            release(face(k), Some(face(next)), lambda[0], g),
            release(face(next), Some(face(k)), lambda[1], g),
        ],
        PyramidPiece::LimitFace {
            kind,
            limit: l,
            k,
            lambda,
        } => [
            release(limit(kind), Some(face(k)), l, g),
            release(face(k), Some(limit(kind)), lambda, g),
        ],
        _ => [None; 2],
    };
    let mut drop = |coef: f64, d: [f64; 4]| drop_direction(g, coef, d, m);
    match *piece {
        PyramidPiece::Inside => {}
        PyramidPiece::Face { k, .. } => {
            drop(lim.inv_row_norm * lim.inv_row_norm, face(k));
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

/// The pyramids' strategy: the dual Newton method (cold solves started near the round cones'
/// optimum, see [`CONE_START`]), then the active-set method where it stalls; both keep their
/// warm starts between solves.
#[derive(Clone, Debug)]
pub(crate) struct ExactPyramids {
    dual: PyramidDual,
    /// The round cones inscribed in the pyramids: their dual's optimum starts a cold solve.
    cone: InscribedDual,
    active: ActiveSet,
}

impl ExactPyramids {
    pub(crate) fn new(layout: &Layout) -> Self {
        ExactPyramids {
            dual: PyramidDual::new(layout),
            cone: InscribedDual::new(layout),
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
    /// the dual methods spent (the cone's start and the pyramids', counted in its iterations).
    pub(crate) fn solve(&mut self, p: &mut Problem, f: &mut [f64], max_iterations: u32) -> Outcome {
        p.update_particular();
        let mut spent = 0;
        if !self.dual.is_warm(p) {
            let (z, steps) = self.cone.approach(p, max_iterations.min(CONE_START_STEPS), CONE_START);
            spent = steps;
            if let Some(z) = z {
                self.dual.start_at(p, z);
            }
        }
        match self.dual.solve(p, max_iterations.saturating_sub(spent)) {
            Ok(optimum) => {
                f.copy_from_slice(self.dual.forces());
                optimum.outcome(spent)
            }
            Err(steps) => {
                let spent = spent + steps;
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
                seen.extend(pieces.iter().flatten().filter_map(|piece| match piece {
                    PolyPiece::Pyramid(piece) => Some(discriminant(piece)),
                    PolyPiece::Rows(_) => None,
                }));
            }
        }
        assert_eq!(seen.len(), 7, "every piece was reached");
    }
    /// The same on the paper's grasp with its first contact a soft finger and its third
    /// frictionless (their sets projected row by row), both pyramids, with and without limits:
    /// the soft finger reaches pieces of one to four rows, the frictionless contact its limit and
    /// the inside.
    #[test]
    fn soft_and_frictionless_hessians_are_the_derivatives_of_the_gradient() {
        use crate::ContactModel;
        use crate::geometry::reduction::tests::report_g;
        use crate::settings::Settings;
        let models = [
            ContactModel::Soft { torsion: 0.05 },
            ContactModel::Hard,
            ContactModel::Frictionless,
        ];
        let hard = report_g();
        let mut g = vec![];
        g.extend_from_slice(&hard[..18]);
        g.extend_from_slice(&[0.0, 0.0, 0.0, hard[0], hard[1], hard[2]]);
        g.extend_from_slice(&hard[18..36]);
        g.extend_from_slice(&hard[36..42]);
        let (mut soft_rows, mut frictionless_rows) = (HashSet::new(), HashSet::new());
        for model in [FrictionModel::OuterPyramid, FrictionModel::InnerPyramid] {
            for (min, max) in [(0.0, f64::INFINITY), (0.4, 0.9), (0.0, 0.5)] {
                let settings = Settings {
                    friction_model: model,
                    pyramid_faces: 8,
                    ..Settings::default()
                };
                let mut p = Problem::new(&models, &settings);
                p.set_grasp_matrix(&g, &[0.3; 3]).unwrap();
                p.set_normal_limits(&[min; 3], &[max; 3]).unwrap();
                p.set_wrench(&[0.1, 0.2, -1.0, 0.05, -0.02, 0.03]).unwrap();
                p.update_particular();
                let scales = [1.0, 3.0, 10.0, -2.0, 0.7, -0.3, 0.2, 0.1, 0.05, 0.02];
                let pieces = assert_hessian_is_the_derivative(&mut PyramidDual::new(p.layout()), &p, &scales);
                for point in &pieces {
                    if let (PolyPiece::Rows(soft), PolyPiece::Rows(frictionless)) = (point[0], point[2]) {
                        soft_rows.insert(soft.count());
                        frictionless_rows.insert(frictionless.count());
                    }
                }
            }
        }
        assert!(
            (1..=4).all(|count| soft_rows.contains(&count)),
            "the soft finger's pieces: {soft_rows:?}"
        );
        assert_eq!(
            frictionless_rows,
            HashSet::from([0, 1]),
            "the frictionless contact's pieces"
        );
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
