//! Any contact's polyhedral set (a soft finger's pyramid, a frictionless contact's limits, a hard
//! contact's pyramid) as a projection computed row by row: the dual active-set method of
//! Goldfarb and Idnani on `min 1/2 ||f - v||^2  s.t.  a_j . f <= b_j`, started at `f = v` with no
//! row active. Each round adds the most violated row, which the friction model's `O(1)` lookup
//! names ([`Friction::examine_at`]) without a scan of the `m` faces, and raises its multiplier
//! until the row holds, dropping on the way the active rows whose multipliers reach zero first.
//! The dual value grows with every round, so no active set repeats and the method ends; the
//! active rows stay linearly independent, at most one per component.
//!
//! A soft finger's pyramid has no closed-form projection like the hard one's
//! ([`Friction::project_onto_pyramid`]): its faces tile a sphere, and the nearest point can sit
//! on any face, edge or vertex of that tiling. The rounds stay few because the lookup picks the
//! face the point leaves most, which is where its projection lands unless it is near an edge.

use super::{Friction, FrictionSet, Kind};
use crate::linalg::{dot_first as dot, ldl, ldl_solve};

/// Active rows at most: one per component of the largest contact (a soft finger's four).
const MAX_ROWS: usize = 4;

/// Rounds at most (a round adds one row, or drops one and tries again). A projection takes a
/// handful; one that takes more is declared failed (its method hands over) rather than trusted.
const MAX_ROUNDS: usize = 64;

/// A row is violated when its value per unit row norm exceeds this fraction of the point's size
/// (`||v||` and the minimum normal force): the projection's round-off, well below the methods'
/// termination.
const SLACK: f64 = 1e-14;

/// A new row counts as independent of the active ones when the part of its normal outside their
/// span keeps at least this fraction of its squared length (a sine of `1e-7`): rows nearer
/// dependence would leave the Gram matrix too ill-conditioned for its multipliers, and the
/// nearest faces of the finest grids (4096 azimuths) stay far above it.
const INDEPENDENT: f64 = 1e-14;

/// Encoding of a row as a `u32` in [`RowsPiece`]: faces by index, the limits past them.
const MIN_NORMAL: u32 = u32::MAX;
const MAX_NORMAL: u32 = u32::MAX - 1;

/// Where the projection onto a polyhedral set lands: its active rows, with the multipliers that
/// write the point minus its projection as their non-negative combination (normals of
/// [`Friction::row`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct RowsPiece {
    ids: [u32; MAX_ROWS],
    lambda: [f64; MAX_ROWS],
    count: usize,
}

impl RowsPiece {
    /// No row active: the point is in the set.
    pub(crate) const INSIDE: RowsPiece = RowsPiece {
        ids: [0; MAX_ROWS],
        lambda: [0.0; MAX_ROWS],
        count: 0,
    };

    fn id(kind: Kind) -> u32 {
        match kind {
            Kind::Face(k) => k,
            Kind::MinNormal => MIN_NORMAL,
            Kind::MaxNormal => MAX_NORMAL,
            Kind::ConePlane { .. } => unreachable!("polyhedral sets have no cone planes"),
        }
    }

    fn kind(id: u32) -> Kind {
        match id {
            MIN_NORMAL => Kind::MinNormal,
            MAX_NORMAL => Kind::MaxNormal,
            k => Kind::Face(k),
        }
    }

    /// Active rows.
    pub(crate) fn count(&self) -> usize {
        self.count
    }

    /// The active rows with their multipliers, and their count (the array as long as
    /// [`super::PyramidPiece::rows`]'s).
    pub(crate) fn rows(&self) -> ([(Kind, f64); 5], usize) {
        let mut rows = [(Kind::MinNormal, 0.0); 5];
        for j in 0..self.count {
            rows[j] = (RowsPiece::kind(self.ids[j]), self.lambda[j]);
        }
        (rows, self.count)
    }

    /// The piece of `alpha v` (`alpha > 0`) on a set that is a cone: the same rows, their
    /// multipliers times `alpha`.
    pub(crate) fn scale(&mut self, alpha: f64) {
        self.lambda[..self.count].iter_mut().for_each(|x| *x *= alpha);
    }

    /// Whether both hold the same rows (in any order).
    pub(crate) fn same_rows(&self, other: &RowsPiece) -> bool {
        self.count == other.count
            && self.ids[..self.count]
                .iter()
                .all(|id| other.ids[..other.count].contains(id))
    }

    fn holds(&self, id: u32) -> bool {
        self.ids[..self.count].contains(&id)
    }

    fn remove(&mut self, j: usize, normals: &mut [[f64; MAX_ROWS]; MAX_ROWS]) {
        self.count -= 1;
        let last = self.count;
        self.ids.swap(j, last);
        self.lambda.swap(j, last);
        normals.swap(j, last);
    }
}

impl Friction {
    /// The Euclidean projection of a contact's local point `v` (its `W` components) onto its
    /// polyhedral set, with the piece it lands on; `None` when the rounds run out (round-off
    /// cycling on a degenerate point), so that the caller falls back on a method that needs no
    /// projection. `guess` is the piece of a nearby point: when its rows, held tight at `v`, have
    /// non-negative multipliers, the rounds start from there (usually to stop at once), else from
    /// no row.
    pub(crate) fn project_onto_polytope<const W: usize>(
        &self,
        lim: &FrictionSet,
        v: &[f64; W],
        guess: &RowsPiece,
    ) -> Option<([f64; W], RowsPiece)> {
        let mut normals = [[0.0; MAX_ROWS]; MAX_ROWS];
        let (mut f, mut piece) = self
            .tight(lim, v, guess, &mut normals)
            .unwrap_or((*v, RowsPiece::INSIDE));
        let size = v.iter().map(|x| x * x).sum::<f64>().sqrt() + lim.fmin;
        for _ in 0..MAX_ROUNDS {
            let worst = self.examine_at(lim, &f, 0);
            let id = RowsPiece::id(worst.kind);
            // A row already active shows only round-off.
            if worst.value <= SLACK * size || piece.holds(id) {
                return Some((f, piece));
            }
            let (a, b) = self.row(worst.kind, lim);
            if !raise::<W>(&mut piece, &mut normals, &mut f, id, a, b) {
                return None;
            }
        }
        None
    }

    /// The point `f = v - A^T lambda` that holds the rows of `guess` tight, with its multipliers
    /// (the rows' normals into `normals`), if they are all non-negative: a state the rounds can
    /// start from.
    fn tight<const W: usize>(
        &self,
        lim: &FrictionSet,
        v: &[f64; W],
        guess: &RowsPiece,
        normals: &mut [[f64; MAX_ROWS]; MAX_ROWS],
    ) -> Option<([f64; W], RowsPiece)> {
        let count = guess.count;
        if count == 0 {
            return None;
        }
        let mut piece = *guess;
        for j in 0..count {
            let (a, b) = self.row(RowsPiece::kind(guess.ids[j]), lim);
            normals[j] = a;
            piece.lambda[j] = dot::<W>(&a, v) - b;
        }
        solve_gram::<W>(normals, count, &mut piece.lambda)?;
        if !piece.lambda[..count].iter().all(|&x| x >= 0.0) {
            return None;
        }
        let mut f = *v;
        for j in 0..count {
            for k in 0..W {
                f[k] -= piece.lambda[j] * normals[j][k];
            }
        }
        Some((f, piece))
    }
}

/// Solves `(A A^T) x = x` in place for the first `count` rows `A` of `normals` (the Gram matrix
/// padded with the identity to its fixed size); `None` if the rows are dependent.
fn solve_gram<const W: usize>(
    normals: &[[f64; MAX_ROWS]; MAX_ROWS],
    count: usize,
    x: &mut [f64; MAX_ROWS],
) -> Option<()> {
    if count == 1 {
        let square = dot::<W>(&normals[0], &normals[0]);
        x[0] /= square;
        return (square > 0.0).then_some(());
    }
    let mut gram = [[0.0; MAX_ROWS]; MAX_ROWS];
    for i in 0..MAX_ROWS {
        gram[i][i] = 1.0;
    }
    for i in 0..count {
        for j in 0..=i {
            gram[i][j] = dot::<W>(&normals[i], &normals[j]);
        }
    }
    if !ldl(&mut gram) {
        return None;
    }
    ldl_solve(&gram, x);
    Some(())
}

/// One round of the dual method: raises the multiplier of row `id` (normal `a`, right-hand
/// side `b`, violated at `f`) while the active rows stay tight, dropping each active row whose
/// multiplier reaches zero first, until the new row holds; it then joins the active rows.
/// `false` if no step is possible (an empty set, or round-off: active rows whose Gram matrix
/// does not factor, a step that is not finite).
fn raise<const W: usize>(
    piece: &mut RowsPiece,
    normals: &mut [[f64; MAX_ROWS]; MAX_ROWS],
    f: &mut [f64; W],
    id: u32,
    a: [f64; MAX_ROWS],
    b: f64,
) -> bool {
    let mut raised = 0.0;
    loop {
        let count = piece.count;
        // `r = (A A^T)^-1 A a`: how the active multipliers fall as the new one rises.
        let mut r = [0.0; MAX_ROWS];
        let mut z = a;
        if count > 0 {
            for i in 0..count {
                r[i] = dot::<W>(&normals[i], &a);
            }
            if solve_gram::<W>(normals, count, &mut r).is_none() {
                return false;
            }
            // `z = a - A^T r`, the part of `a` the active rows leave free.
            for i in 0..count {
                for k in 0..W {
                    z[k] -= r[i] * normals[i][k];
                }
            }
        }
        let zz = dot::<W>(&z, &z);
        let value = dot::<W>(&a, f) - b;
        let full = if count < W && zz > INDEPENDENT * dot::<W>(&a, &a) {
            value / zz
        } else {
            f64::INFINITY
        };
        let (partial, drop) = (0..count)
            .filter(|&i| r[i] > 0.0)
            .map(|i| (piece.lambda[i] / r[i], i))
            .fold((f64::INFINITY, count), |best, x| if x.0 < best.0 { x } else { best });
        // Round-off can leave a multiplier a hair below zero when two reach it together: no
        // step goes backwards, and no multiplier stays negative.
        let step = full.min(partial.max(0.0));
        if !step.is_finite() {
            return false;
        }
        for k in 0..W {
            f[k] -= step * z[k];
        }
        for i in 0..count {
            piece.lambda[i] = (piece.lambda[i] - step * r[i]).max(0.0);
        }
        raised += step;
        if full <= partial {
            piece.ids[count] = id;
            piece.lambda[count] = raised;
            normals[count] = a;
            piece.count += 1;
            return true;
        }
        piece.remove(drop, normals);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::Shape;
    use crate::settings::FrictionModel;

    fn set(friction: &Friction, shape: Shape, mu: f64, fmin: f64, fmax: f64) -> FrictionSet {
        let mut lim = FrictionSet {
            mu,
            inv_row_norm: 1.0,
            fmin,
            fmax,
            shape,
        };
        friction.set_mu(&mut lim, mu);
        lim
    }

    /// Every row of the set at `f`, by a scan of all faces and the limits.
    fn all_rows(friction: &Friction, lim: &FrictionSet) -> Vec<Kind> {
        let faces = (0..friction.faces_of(lim.shape) as u32).map(Kind::Face);
        let mut rows: Vec<Kind> = faces.collect();
        if lim.has_min() {
            rows.push(Kind::MinNormal);
        }
        if lim.has_max() {
            rows.push(Kind::MaxNormal);
        }
        rows
    }

    /// The projection's optimality conditions, which make it unique: `f` in the set (every row
    /// scanned), `v - f` the piece's non-negative combination of its rows' normals, each of them
    /// tight.
    fn assert_is_the_projection<const W: usize>(
        friction: &Friction,
        lim: &FrictionSet,
        v: &[f64; W],
        f: &[f64; W],
        piece: &RowsPiece,
        at: &str,
    ) {
        let size = 1.0 + v.iter().map(|x| x.abs()).fold(0.0, f64::max);
        for kind in all_rows(friction, lim) {
            assert!(friction.value(kind, lim, f) <= 1e-13 * size, "{at}: {kind:?} violated");
        }
        let mut rest: [f64; W] = std::array::from_fn(|k| v[k] - f[k]);
        let (rows, count) = piece.rows();
        assert!(count <= W, "{at}");
        for &(kind, lambda) in &rows[..count] {
            assert!(lambda >= -1e-13 * size, "{at}: {kind:?} multiplier {lambda}");
            assert!(
                friction.value(kind, lim, f).abs() <= 1e-13 * size,
                "{at}: {kind:?} not tight"
            );
            let (a, _) = friction.row(kind, lim);
            (0..W).for_each(|k| rest[k] -= lambda * a[k]);
        }
        assert!(rest.iter().all(|r| r.abs() <= 1e-12 * size), "{at}: {rest:?}");
    }

    /// A deterministic spread of points: a lattice over a box, shifted off the symmetry axes.
    fn lattice<const W: usize>() -> Vec<[f64; W]> {
        let axis = |k: i32| k as f64 * 0.41 + 0.013;
        let steps: Vec<f64> = (-4..=4).map(axis).collect();
        let mut out = vec![[0.0; W]];
        for _ in 0..W {
            out = out
                .iter()
                .flat_map(|p| steps.iter().map(move |&x| (p, x)))
                .map(|(p, x)| {
                    let mut q = *p;
                    q.rotate_left(1);
                    q[W - 1] = x;
                    q
                })
                .collect();
        }
        out
    }

    const SETS: [(f64, f64, f64); 5] = [
        (0.3, 0.0, f64::INFINITY),
        (0.5, 0.4, 1.1),
        (2.0, 0.0, 0.8),
        (0.3, 0.5, 0.5),
        (1.0, 0.0, 0.0),
    ];

    /// Soft fingers' pyramids of both models and several face counts, frictionless contacts:
    /// the optimality conditions hold on a lattice of points, and every kind of piece (one row to
    /// four) is reached.
    #[test]
    fn projection_onto_soft_and_frictionless_sets_is_the_nearest_point() {
        let mut counts = [0usize; 5];
        for model in [FrictionModel::OuterPyramid, FrictionModel::InnerPyramid] {
            for m in [3u32, 4, 8, 12, 64] {
                let friction = Friction::new(model, m);
                for (mu, fmin, fmax) in SETS {
                    let lim = set(&friction, Shape::Soft, mu, fmin, fmax);
                    let mut last = RowsPiece::INSIDE;
                    for v in lattice::<4>() {
                        let (f, piece) = friction
                            .project_onto_polytope(&lim, &v, &RowsPiece::INSIDE)
                            .expect("converges");
                        let at = format!("{model:?} m={m} mu={mu} [{fmin}, {fmax}] {v:?} -> {f:?} {piece:?}");
                        assert_is_the_projection(&friction, &lim, &v, &f, &piece, &at);
                        counts[piece.count()] += 1;
                        // Started from the piece of the lattice's previous point, and from its own.
                        for guess in [last, piece] {
                            let (g, warm) = friction.project_onto_polytope(&lim, &v, &guess).expect("converges");
                            assert_is_the_projection(&friction, &lim, &v, &g, &warm, &at);
                            assert!(
                                (0..4).all(|k| (g[k] - f[k]).abs() <= 1e-13 * (1.0 + f[k].abs())),
                                "{at}: {g:?}"
                            );
                        }
                        last = piece;
                    }
                    let lim = set(&friction, Shape::Frictionless, mu, fmin, fmax);
                    for x in [-2.0, -0.1, 0.0, 0.3, 0.5, 0.9, 3.0] {
                        let (f, piece) = friction
                            .project_onto_polytope(&lim, &[x], &RowsPiece::INSIDE)
                            .expect("converges");
                        let want = x.max(fmin).min(fmax);
                        assert!((f[0] - want).abs() < 1e-15, "{x} in [{fmin}, {fmax}]: {f:?}");
                        assert_is_the_projection(&friction, &lim, &[x], &f, &piece, "frictionless");
                    }
                }
            }
        }
        assert!(counts[1..].iter().all(|&c| c > 0), "{counts:?}");
    }

    /// On hard contacts the row-by-row projection is the closed form's
    /// ([`Friction::project_onto_pyramid`]), an independent construction.
    #[test]
    fn row_by_row_projection_equals_the_hard_pyramids_closed_form() {
        for model in [FrictionModel::OuterPyramid, FrictionModel::InnerPyramid] {
            for m in [3u32, 5, 8, 64] {
                let friction = Friction::new(model, m);
                for (mu, fmin, fmax) in SETS {
                    let lim = set(&friction, Shape::Hard, mu, fmin, fmax);
                    for v in lattice::<3>() {
                        let (f, _) = friction
                            .project_onto_polytope(&lim, &v, &RowsPiece::INSIDE)
                            .expect("converges");
                        let (closed, _) = friction.project_onto_pyramid(&lim, &v);
                        let gap = (0..3).map(|k| (f[k] - closed[k]).abs()).fold(0.0, f64::max);
                        assert!(gap < 1e-13, "{model:?} m={m} {v:?}: {f:?} vs {closed:?}");
                    }
                }
            }
        }
    }
}
