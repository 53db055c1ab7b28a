//! The Ferrari-Canny epsilon quality: the radius of the largest origin-centred ball inside the
//! grasp wrench space `W` (torques divided by a length), by the expanding-polytope algorithm
//! (EPA) driven by `W`'s support function (docs/design.md §7).
//!
//! A polytope `P` of support points of `W` (so `P ⊂ W`) grows from a simplex: at each step the
//! facet of `P` nearest the origin, at distance `d` along its unit normal `n`, is pushed out to
//! the support point of `W` along `n`. Every step bounds epsilon: `d <= epsilon` (the ball of
//! radius `min d` lies in `P`) and `epsilon <= h_W(n)` (the ball lies in the half-space
//! `n . x <= h_W(n)`). A polyhedral `W` ends exactly, when the support point is already on the
//! nearest facet (`h_W(n) = d`); a smooth one (the exact cone) when the bounds meet to the
//! requested tolerance, its support points on `W`'s boundary refining only the facets near the
//! minimiser.
//!
//! The facets know their neighbours across each ridge, so a step walks from the nearest facet
//! over the facets the new point sees (a connected set) to their horizon, and links the new
//! facets to each other by walking over the seen facets around their ridges; a queue ordered by
//! distance (stale entries skipped) gives the nearest facet, and removed facets' slots are
//! reused. A step is checked whole (room in the buffers, proper new facets that close up)
//! before anything changes, so a polytope that cannot grow further still bounds epsilon.

use super::{ContactSet, Grasp, Local};
use crate::error::{Error, invalid};
use crate::linalg::dot6;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The norm bounding the contacts' normal forces in the grasp wrench space.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum QualityNorm {
    /// `sum_i fn_i <= 1`: the space is the convex hull of every contact's unit-normal-force set.
    L1,
    /// `fn_i <= 1` for each contact: the Minkowski sum of the contacts' sets.
    LInfinity,
}

/// Dimension of the wrench space.
const D: usize = 6;
/// Support points the polytope may hold, and live facets.
const MAX_VERTICES: usize = 4096;
const MAX_FACETS: usize = 1 << 15;
/// New facets one step may make (the horizon's ridges).
const MAX_HORIZON: usize = 4096;
/// Facets a step may take as seen to avoid flat new facets.
const FORCED: usize = 32;
/// Seen facets a walk around a horizon ridge's face may cross before the step is refused.
const WALK: usize = 256;
/// Room of the nearest-facet queue: the live facets and the removed ones not yet popped.
const QUEUE: usize = 2 * MAX_FACETS;
/// The bounds' relative gap at which a polyhedral space has ended: the support point lies on
/// the nearest facet up to round-off.
pub(crate) const POLYHEDRAL_GAP: f64 = 1e-13;
/// Round-off of a facet's distance relative to the size of its points.
const ROUND_OFF: f64 = 1e-15;
/// A facet is seen from a point beyond its plane by more than this, relative to the point's size.
const VISIBLE: f64 = 1e-13;
/// A plane through a facet's points may miss them by this, relative to their largest norm.
const PLANE_ROUND_OFF: f64 = 4e-15;

/// A facet of the polytope: its vertices, the facets across its ridges, its unit outward normal
/// and signed distance from the origin.
#[derive(Clone, Copy, Debug)]
struct Facet {
    vertices: [u32; D],
    /// `neighbours[k]`: the facet sharing the ridge without `vertices[k]`.
    neighbours: [u32; D],
    normal: [f64; D],
    distance: f64,
    /// Bumped when the slot is freed, so that the queue's entries for it are recognised as stale.
    generation: u32,
    live: bool,
    /// The step that last looked at it: `2 r` seen and not visible, `2 r + 1` visible.
    mark: u32,
    /// For a visible facet of the current step: the horizon entry made on its ridge without
    /// `vertices[k]`, when that ridge is on the horizon.
    horizon: [u32; D],
}

/// A facet in the nearest-facet queue (a max-heap: the greatest entry is the nearest facet).
#[derive(Clone, Copy, Debug)]
struct Entry {
    distance: f64,
    slot: u32,
    generation: u32,
}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .distance
            .total_cmp(&self.distance)
            .then_with(|| other.slot.cmp(&self.slot))
            .then_with(|| other.generation.cmp(&self.generation))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Entry {}

/// A ridge of the current step's horizon: the new facet through it and the new vertex.
#[derive(Clone, Copy, Debug)]
struct Ridge {
    /// The ridge's vertices, sorted, then the new vertex (the largest).
    vertices: [u32; D],
    /// The seen facet the ridge belonged to, and its vertex off the ridge.
    inside: u32,
    apex: u32,
    /// The facet across the ridge (not seen from the new vertex), and which of its neighbours
    /// is `inside`.
    outside: u32,
    outside_side: u8,
    normal: [f64; D],
    distance: f64,
    /// The new facets across the ridges through the new vertex (indices into the horizon).
    neighbours: [u32; D - 1],
}

/// Why a step's horizon was not found: a new facet would be flat (the facet across its ridge
/// given), or the polytope stops.
enum Horizon {
    Flat(u32),
    End(End),
}

/// Why the polytope stopped growing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum End {
    /// The bounds met the requested gap, or the support point lay on the nearest facet.
    Met,
    /// The next step would outgrow the buffers.
    Full,
    /// The next step's new facets were flat or did not close up (round-off).
    Degenerate,
}

/// Bounds on the radius of the largest origin-centred ball in a space, and how they ended.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounds {
    pub lower: f64,
    pub upper: f64,
    pub end: End,
    /// The largest norm of the starting simplex's points: the space's size.
    pub size: f64,
    /// The unit normal of the polytope's nearest facet at the end.
    pub normal: [f64; D],
}

/// The epsilon quality's buffers, allocated by the first epsilon call of a solver: the polytope,
/// and for the exact cone the polygons inscribed in its contacts' cones.
#[derive(Clone, Debug)]
pub(crate) struct Epa {
    polytope: Polytope,
    polygons: Polygons,
}

impl Epa {
    /// Buffers for `n` contacts.
    pub(crate) fn new(n: usize) -> Self {
        Epa {
            polytope: Polytope::new(),
            polygons: Polygons::new(n),
        }
    }

    /// Bounds on the radius of the largest origin-centred ball in `space`: grown until
    /// `upper - lower <= gap upper` (to the round-off of the points' size), the support point
    /// lies on the nearest facet, or the buffers are full.
    pub(crate) fn epsilon(&mut self, space: &impl WrenchSpace, gap: f64) -> Result<Bounds, Error> {
        self.polytope.grow(space, gap)
    }
}

/// The polytope's buffers.
#[derive(Clone, Debug)]
struct Polytope {
    vertices: Vec<[f64; D]>,
    /// Facet slots; removed facets' slots are reused through `free`.
    facets: Vec<Facet>,
    free: Vec<u32>,
    queue: BinaryHeap<Entry>,
    /// The current step's seen facets and horizon.
    seen: Vec<u32>,
    horizon: Vec<Ridge>,
    interior: [f64; D],
    step: u32,
}

impl Polytope {
    fn new() -> Self {
        Polytope {
            vertices: Vec::with_capacity(MAX_VERTICES),
            facets: Vec::with_capacity(MAX_FACETS),
            free: Vec::with_capacity(MAX_FACETS),
            queue: BinaryHeap::with_capacity(QUEUE),
            seen: Vec::with_capacity(MAX_FACETS),
            horizon: Vec::with_capacity(MAX_HORIZON),
            interior: [0.0; D],
            step: 0,
        }
    }
}

/// The grasp wrench space through its support function.
pub(crate) trait WrenchSpace {
    /// `h_W(u)` and a point of `W` attaining it.
    fn support(&self, u: &[f64; D]) -> (f64, [f64; D]);
}

/// The grasp's wrench space under a norm, torque rows divided by a length.
pub(crate) struct Contacts<'a> {
    pub grasp: &'a Grasp<'a>,
    pub torque_scale: f64,
    pub norm: QualityNorm,
}

impl Contacts<'_> {
    /// `S v`: `v` with its torque rows divided by the length.
    fn scaled(&self, v: &[f64; D]) -> [f64; D] {
        std::array::from_fn(|k| if k < 3 { v[k] } else { v[k] / self.torque_scale })
    }

    fn columns(&self) -> &[[f64; D]] {
        self.grasp.g.as_chunks::<D>().0
    }

    /// `G_i e` for contact `i`'s local force `e`, added to `out` (rows not scaled).
    fn add_wrench(&self, i: usize, e: &[f64], out: &mut [f64; D]) {
        let columns = self.columns();
        for (c, &ec) in self.grasp.layout.range(i).zip(e) {
            for k in 0..D {
                out[k] += columns[c][k] * ec;
            }
        }
    }

    /// `G_i^T v`: contact `i`'s local direction of `u` for `v = S u`.
    fn local_of_scaled(&self, i: usize, v: &[f64; D]) -> Local {
        let columns = self.columns();
        let mut g = [0.0; 4];
        for (gc, c) in g.iter_mut().zip(self.grasp.layout.range(i)) {
            *gc = dot6(&columns[c], v);
        }
        g
    }

    /// `G_i^T S u`: contact `i`'s local direction of `u`.
    fn local(&self, i: usize, u: &[f64; D]) -> Local {
        self.local_of_scaled(i, &self.scaled(u))
    }

    /// The support along `u` of the space whose contact `i` has, for the local direction `g`,
    /// the best local force (of unit normal component) `point(i, g)`.
    fn support_with(&self, u: &[f64; D], point: impl Fn(usize, &Local) -> Local) -> (f64, [f64; D]) {
        let v = self.scaled(u);
        let mut best: Option<(f64, usize, Local)> = None;
        let mut sum = (0.0, [0.0; D]);
        for i in 0..self.grasp.num_contacts() {
            let g = self.local_of_scaled(i, &v);
            let e = point(i, &g);
            let h = dot4(&g, &e);
            match self.norm {
                QualityNorm::L1 => {
                    if best.is_none_or(|(b, _, _)| h > b) {
                        best = Some((h, i, e));
                    }
                }
                QualityNorm::LInfinity => {
                    if h > 0.0 {
                        sum.0 += h;
                        self.add_wrench(i, &e, &mut sum.1);
                    }
                }
            }
        }
        match (self.norm, best) {
            (QualityNorm::L1, Some((h, i, e))) if h > 0.0 => {
                let mut p = [0.0; D];
                self.add_wrench(i, &e, &mut p);
                (h, self.scaled(&p))
            }
            // The origin belongs to the space (all forces zero).
            (QualityNorm::L1, _) => (0.0, [0.0; D]),
            (QualityNorm::LInfinity, _) => (sum.0, self.scaled(&sum.1)),
        }
    }
}

impl WrenchSpace for Contacts<'_> {
    fn support(&self, u: &[f64; D]) -> (f64, [f64; D]) {
        self.support_with(u, |i, g| self.grasp.set(i).best_edge(g))
    }
}

/// A unit normal to the hyperplane through `points` (6 of them), oriented away from `inside`,
/// with the plane's signed distance from the origin; `None` when the points are affinely
/// dependent (to round-off).
fn hyperplane(points: [&[f64; D]; D], inside: &[f64; D]) -> Option<([f64; D], f64)> {
    // Orthonormal basis of the differences (modified Gram-Schmidt).
    let mut basis = [[0.0; D]; D - 1];
    let mut scale: f64 = 0.0;
    for (j, p) in points[1..].iter().enumerate() {
        let mut v: [f64; D] = std::array::from_fn(|k| p[k] - points[0][k]);
        scale = scale.max(dot6(&v, &v).sqrt());
        project_out(&mut v, &basis[..j]);
        let n = dot6(&v, &v).sqrt();
        if n <= 1e-12 * scale {
            return None;
        }
        basis[j] = v.map(|x| x / n);
    }
    // The axis farthest from the span (largest residual `1 - sum_j b_j[axis]^2`), made
    // orthogonal to it (twice, for round-off).
    let axis = (0..D)
        .map(|k| (k, 1.0 - basis.iter().map(|b| b[k] * b[k]).sum::<f64>()))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(0, |(k, _)| k);
    let mut normal = unit(axis);
    project_out(&mut normal, &basis);
    project_out(&mut normal, &basis);
    let n = dot6(&normal, &normal).sqrt();
    let mut normal = normal.map(|x| x / n);
    let offset = dot6(&normal, points[0]);
    if dot6(&normal, inside) > offset {
        normal = normal.map(|x| -x);
    }
    Some((normal, dot6(&normal, points[0])))
}

/// The hyperplane through the ridge that facets `f` (seen from `p`) and `g` (not seen) share,
/// and through `p`: every plane through the ridge combines theirs, and this one is the
/// combination containing `p`. Kept when it passes through `points` (the ridge's, then `p`) to
/// round-off with `inside` behind it; `None` leaves the plane to [`hyperplane`].
fn pencil(f: &Facet, g: &Facet, p: &[f64; D], points: &[&[f64; D]; D], inside: &[f64; D]) -> Option<([f64; D], f64)> {
    let beyond_f = dot6(&f.normal, p) - f.distance;
    let beyond_g = dot6(&g.normal, p) - g.distance;
    let normal: [f64; D] = std::array::from_fn(|k| beyond_f * g.normal[k] - beyond_g * f.normal[k]);
    let n = dot6(&normal, &normal).sqrt();
    // Cancellation would lose the planes' accuracy.
    if n * n < 0.25 * (beyond_f * beyond_f + beyond_g * beyond_g) {
        return None;
    }
    let normal = normal.map(|x| x / n);
    let distance = (beyond_f * g.distance - beyond_g * f.distance) / n;
    // It contains `p` by construction; the ridge's points are checked, against the round-off
    // of points of `p`'s size (a support point's, like theirs).
    let size = dot6(p, p).sqrt();
    let fits = points[..D - 1]
        .iter()
        .all(|x| (dot6(&normal, x) - distance).abs() <= PLANE_ROUND_OFF * size);
    (fits && dot6(&normal, inside) < distance).then_some((normal, distance))
}

/// `v` minus its components along the orthonormal `basis`.
fn project_out(v: &mut [f64; D], basis: &[[f64; D]]) {
    for b in basis {
        let c = dot6(v, b);
        for k in 0..D {
            v[k] -= c * b[k];
        }
    }
}

impl Polytope {
    /// Makes a facet in a free slot (the caller has checked the room) and queues it.
    fn insert(&mut self, vertices: [u32; D], normal: [f64; D], distance: f64) -> u32 {
        let facet = |generation| Facet {
            vertices,
            neighbours: [u32::MAX; D],
            normal,
            distance,
            generation,
            live: true,
            mark: 0,
            horizon: [u32::MAX; D],
        };
        let slot = match self.free.pop() {
            Some(slot) => {
                let generation = self.facets[slot as usize].generation;
                self.facets[slot as usize] = facet(generation);
                slot
            }
            None => {
                self.facets.push(facet(0));
                (self.facets.len() - 1) as u32
            }
        };
        if self.queue.len() == QUEUE {
            // Only stale entries beyond the live facets: rebuilt from those.
            self.queue.clear();
            for (s, f) in self.facets.iter().enumerate().filter(|(_, f)| f.live) {
                self.queue.push(Entry {
                    distance: f.distance,
                    slot: s as u32,
                    generation: f.generation,
                });
            }
        } else {
            self.queue.push(Entry {
                distance,
                slot,
                generation: self.facets[slot as usize].generation,
            });
        }
        slot
    }

    /// A simplex of support points around an interior point: each new vertex is the support
    /// point, along a direction orthogonal to the vertices so far, farthest from their span.
    fn start(&mut self, space: &impl WrenchSpace) -> Result<f64, Error> {
        self.vertices.clear();
        self.facets.clear();
        self.free.clear();
        self.queue.clear();
        self.step = 0;
        let first = space.support(&unit(0)).1;
        self.vertices.push(first);
        let mut basis = [[0.0; D]; D];
        while self.vertices.len() < D + 1 {
            let basis_len = self.vertices.len() - 1;
            // The axis least in the span of the edges so far.
            let mut best = ([0.0; D], 0.0);
            for axis in 0..D {
                let mut v = unit(axis);
                project_out(&mut v, &basis[..basis_len]);
                project_out(&mut v, &basis[..basis_len]);
                let n = dot6(&v, &v).sqrt();
                if n > best.1 {
                    best = (v.map(|x| x / n), n);
                }
            }
            let d = best.0;
            let (_, plus) = space.support(&d);
            let (_, minus) = space.support(&d.map(|x| -x));
            let along = |p: &[f64; D]| (dot6(&d, p) - dot6(&d, &first)).abs();
            let p = if along(&plus) >= along(&minus) { plus } else { minus };
            if along(&p) <= 1e-12 * (dot6(&p, &p).sqrt() + dot6(&first, &first).sqrt()) {
                // The space is flat along d: no ball fits.
                return Err(Error::Numerical);
            }
            let mut e: [f64; D] = std::array::from_fn(|k| p[k] - first[k]);
            project_out(&mut e, &basis[..basis_len]);
            project_out(&mut e, &basis[..basis_len]);
            let n = dot6(&e, &e).sqrt();
            basis[basis_len] = e.map(|x| x / n);
            self.vertices.push(p);
        }
        self.interior = std::array::from_fn(|k| self.vertices.iter().map(|v| v[k]).sum::<f64>() / (D + 1) as f64);
        let simplex: [u32; D + 1] = std::array::from_fn(|v| v as u32);
        for skip in 0..=D {
            let vertices = without(&simplex, skip);
            let points = vertices.map(|v| &self.vertices[v as usize]);
            let (normal, distance) = hyperplane(points, &self.interior).ok_or(Error::Numerical)?;
            self.insert(vertices, normal, distance);
        }
        // Facet `s` lacks vertex `s`; across its ridge without vertex `t` lies facet `t`.
        for (s, facet) in self.facets.iter_mut().enumerate() {
            for (side, &t) in facet.vertices.iter().enumerate() {
                debug_assert!(t as usize != s);
                facet.neighbours[side] = t;
            }
        }
        Ok(self.vertices.iter().map(|v| dot6(v, v).sqrt()).fold(0.0, f64::max))
    }

    /// The live facet nearest the origin (stale queue entries dropped on the way).
    fn nearest(&mut self) -> Option<u32> {
        while let Some(&top) = self.queue.peek() {
            let f = &self.facets[top.slot as usize];
            if f.live && f.generation == top.generation {
                return Some(top.slot);
            }
            self.queue.pop();
        }
        None
    }

    /// The current step's seen facets and horizon for the new vertex `p`, from `nearest` and
    /// the `forced` facets (taken as seen) on.
    fn find_horizon(&mut self, p: &[f64; D], nearest: u32, forced: &[u32]) -> Result<(), Horizon> {
        let v = self.vertices.len() as u32;
        let tolerance = VISIBLE * dot6(p, p).sqrt();
        self.step += 1;
        let (not_visible, visible) = (2 * self.step, 2 * self.step + 1);
        self.seen.clear();
        self.horizon.clear();
        for &f in std::iter::once(&nearest).chain(forced) {
            self.facets[f as usize].mark = visible;
            self.seen.push(f);
        }
        let mut next = 0;
        while next < self.seen.len() {
            let f = self.seen[next];
            next += 1;
            for side in 0..D {
                let g = self.facets[f as usize].neighbours[side];
                let other = &self.facets[g as usize];
                if other.mark == visible {
                    continue;
                }
                if other.mark != not_visible {
                    if dot6(&other.normal, p) - other.distance > tolerance {
                        self.facets[g as usize].mark = visible;
                        // Live facets fit `seen` (its capacity is the facets').
                        self.seen.push(g);
                        continue;
                    }
                    self.facets[g as usize].mark = not_visible;
                }
                if self.horizon.len() == MAX_HORIZON {
                    return Err(Horizon::End(End::Full));
                }
                // Facets keep their vertices in increasing order (the new vertex is the
                // largest), so their ridges are sorted too.
                let ridge: [u32; D - 1] = without(&self.facets[f as usize].vertices, side);
                debug_assert!(ridge.is_sorted());
                let points: [&[f64; D]; D] = std::array::from_fn(|k| {
                    if k < D - 1 {
                        &self.vertices[ridge[k] as usize]
                    } else {
                        p
                    }
                });
                let (inside, outside) = (&self.facets[f as usize], &self.facets[g as usize]);
                let (normal, distance) = pencil(inside, outside, p, &points, &self.interior)
                    .or_else(|| hyperplane(points, &self.interior))
                    .ok_or(Horizon::Flat(g))?;
                let outside_side = self.facets[g as usize].neighbours.iter().position(|&h| h == f);
                self.facets[f as usize].horizon[side] = self.horizon.len() as u32;
                self.horizon.push(Ridge {
                    vertices: std::array::from_fn(|k| if k < D - 1 { ridge[k] } else { v }),
                    inside: f,
                    apex: self.facets[f as usize].vertices[side],
                    outside: g,
                    outside_side: outside_side.ok_or(Horizon::End(End::Degenerate))? as u8,
                    normal,
                    distance,
                    neighbours: [u32::MAX; D - 1],
                });
            }
        }
        Ok(())
    }

    /// Adds vertex `p` (beyond facet `nearest`): the facets it sees (connected, from `nearest`
    /// on, which it always sees: round-off must not leave the point inside every facet) are
    /// replaced by the new vertex joined to their horizon. Nothing changes unless the whole step
    /// fits the buffers and its new facets are proper and close up.
    fn expand(&mut self, p: [f64; D], nearest: u32) -> Result<(), End> {
        if self.vertices.len() == MAX_VERTICES {
            return Err(End::Full);
        }
        // A new facet that would be flat (the point in its ridge's plane, so in the plane of
        // the facet across the ridge too) is avoided by taking that facet as seen as well.
        let mut forced = [0; FORCED];
        let mut count = 0;
        loop {
            match self.find_horizon(&p, nearest, &forced[..count]) {
                Ok(()) => break,
                Err(Horizon::Flat(g)) if count < FORCED && !forced[..count].contains(&g) => {
                    forced[count] = g;
                    count += 1;
                }
                Err(Horizon::Flat(_)) => return Err(End::Degenerate),
                Err(Horizon::End(end)) => return Err(end),
            }
        }
        let visible = 2 * self.step + 1;
        let live = self.facets.len() - self.free.len();
        if live - self.seen.len() + self.horizon.len() > MAX_FACETS {
            return Err(End::Full);
        }
        // The new facets meet across their ridges through `v`: the new facet on horizon ridge
        // `r` (of seen facet `f`) meets, across `S + v` with `S = r - r_i`, the one on the next
        // horizon ridge around `S`, found by walking from `f` over seen facets around `S`.
        for h in 0..self.horizon.len() {
            let new = self.horizon[h];
            for i in 0..D - 1 {
                if self.horizon[h].neighbours[i] != u32::MAX {
                    // Linked from the other side's walk.
                    continue;
                }
                // The walk's facet, its vertex (not in `S`) whose opposite ridge is crossed next,
                // and its other vertex not in `S`.
                let (mut facet, mut across, mut other) = (new.inside, new.vertices[i], new.apex);
                let mut found = None;
                for _ in 0..WALK {
                    let f = &self.facets[facet as usize];
                    let side = f.vertices.iter().position(|&x| x == across).ok_or(End::Degenerate)?;
                    let next = f.neighbours[side];
                    let g = &self.facets[next as usize];
                    if g.mark != visible {
                        // The new facet on ridge `f - across` meets this one across `S + v`
                        // opposite its vertex `other`.
                        found = Some((f.horizon[side], other));
                        break;
                    }
                    // `g` is `f` without `across`, with the vertex opposite their shared ridge.
                    let back = g.neighbours.iter().position(|&x| x == facet).ok_or(End::Degenerate)?;
                    (facet, across, other) = (next, other, g.vertices[back]);
                }
                let (b, other) = match found {
                    Some((b, other)) if (b as usize) < self.horizon.len() && b as usize != h => (b, other),
                    _ => return Err(End::Degenerate),
                };
                let ridge_b = &self.horizon[b as usize].vertices[..D - 1];
                let j = ridge_b.iter().position(|&x| x == other).ok_or(End::Degenerate)?;
                if ![u32::MAX, h as u32].contains(&self.horizon[b as usize].neighbours[j]) {
                    return Err(End::Degenerate);
                }
                self.horizon[h].neighbours[i] = b;
                self.horizon[b as usize].neighbours[j] = h as u32;
            }
        }
        // Commit: the seen facets' slots freed, the new facets made and linked.
        for k in 0..self.seen.len() {
            let f = &mut self.facets[self.seen[k] as usize];
            f.live = false;
            f.generation = f.generation.wrapping_add(1);
            self.free.push(self.seen[k]);
        }
        self.vertices.push(p);
        // `seen` now holds the new facets' slots, in horizon order.
        self.seen.clear();
        for h in 0..self.horizon.len() {
            let new = self.horizon[h];
            let slot = self.insert(new.vertices, new.normal, new.distance);
            self.seen.push(slot);
            let outside = &mut self.facets[new.outside as usize];
            outside.neighbours[new.outside_side as usize] = slot;
        }
        for h in 0..self.horizon.len() {
            let new = self.horizon[h];
            let facet = &mut self.facets[self.seen[h] as usize];
            for side in 0..D - 1 {
                facet.neighbours[side] = self.seen[new.neighbours[side] as usize];
            }
            facet.neighbours[D - 1] = new.outside;
        }
        Ok(())
    }

    /// Bounds on the radius of the largest origin-centred ball in `space`: grown until
    /// `upper - lower <= gap upper` (to the round-off of the points' size), the support point
    /// lies on the nearest facet, or the buffers are full.
    fn grow(&mut self, space: &impl WrenchSpace, gap: f64) -> Result<Bounds, Error> {
        let size = self.start(space)?;
        let mut upper = f64::INFINITY;
        loop {
            let slot = self.nearest().ok_or(Error::Numerical)?;
            let nearest = self.facets[slot as usize];
            let (h, p) = space.support(&nearest.normal);
            upper = upper.min(h);
            let lower = nearest.distance;
            let bounds = |end| Bounds {
                lower: lower.clamp(0.0, upper.max(0.0)),
                upper: upper.max(0.0),
                end,
                size,
                normal: nearest.normal,
            };
            // Done when the bounds meet, when the support point lies on the nearest facet
            // (nothing of the space beyond it: its distance is the value), to round-off: of the
            // value, or of the plane through points of the support point's size; or when no
            // ball fits (a half-space through the origin holds the space).
            let round_off = ROUND_OFF * dot6(&p, &p).sqrt();
            // A support point already in the polytope is beyond no facet but by round-off.
            if upper <= 0.0
                || self.vertices.contains(&p)
                || upper - lower <= gap * upper + round_off
                || h - lower <= POLYHEDRAL_GAP * h + round_off
            {
                return Ok(bounds(End::Met));
            }
            if let Err(end) = self.expand(p, slot) {
                return Ok(bounds(end));
            }
        }
    }
}

/// Points each contact's polygon may hold (it starts from the cone's starting edges).
const MAX_POLYGON: usize = 64;

/// For the smooth sets' epsilon (a hard contact's Coulomb cone, a soft finger's elliptic set):
/// points of each such contact's round cone at unit normal force (local forces), the vertices of
/// polytopes inscribed in the cones. A "polygon" is a polygon in the hard cone's two tangential
/// components, a polyhedron in the soft cone's three `(ft1, ft2, tau')`.
#[derive(Clone, Debug)]
struct Polygons {
    /// Contact `i`'s points are `points[MAX_POLYGON * i..][..len[i]]`.
    points: Vec<Local>,
    len: Vec<usize>,
}

impl Polygons {
    fn new(n: usize) -> Self {
        Polygons {
            points: vec![[0.0; 4]; MAX_POLYGON * n],
            len: vec![0; n],
        }
    }

    fn of(&self, i: usize) -> &[Local] {
        &self.points[MAX_POLYGON * i..][..self.len[i]]
    }

    /// Adds `e` to contact `i`'s polygon; false when it is full or already has `e`.
    fn add(&mut self, i: usize, e: Local) -> bool {
        if self.len[i] == MAX_POLYGON || self.of(i).contains(&e) {
            return false;
        }
        self.points[MAX_POLYGON * i + self.len[i]] = e;
        self.len[i] += 1;
        true
    }
}

/// The wrench space of the contacts' polygons (inside the cones' space); contacts of other sets
/// (frictionless) enter with their exact generators.
struct Inscribed<'a> {
    cone: &'a Contacts<'a>,
    polygons: &'a Polygons,
}

impl WrenchSpace for Inscribed<'_> {
    fn support(&self, u: &[f64; D]) -> (f64, [f64; D]) {
        self.cone.support_with(u, |i, g| {
            let set = self.cone.grasp.set(i);
            if !matches!(set, ContactSet::Cone { .. }) {
                return set.best_edge(g);
            }
            let best = self.polygons.of(i).iter().map(|e| (dot4(g, e), *e));
            best.fold(
                (f64::NEG_INFINITY, [1.0, 0.0, 0.0, 0.0]),
                |a, b| if b.0 > a.0 { b } else { a },
            )
            .1
        })
    }
}

impl Epa {
    /// Bounds on the smooth sets' epsilon, grown until `upper - lower <= gap upper` unless the
    /// polygons or the polytope fill their buffers first (the interval reached is returned):
    /// from below the exact epsilon of the space of polygons inscribed in the cones (its space
    /// lies inside the cones' space), from above the cones' support along that epsilon's normal.
    /// The polygons start from the sets' starting generators (a hard cone's inscribed square, a
    /// soft finger's octahedron: that square and the two pure torsions); each round adds to
    /// every polygon the cone's point along that normal.
    pub(crate) fn cone_epsilon(&mut self, cone: &Contacts, gap: f64) -> Result<(f64, f64), Error> {
        let n = cone.grasp.num_contacts();
        for i in 0..n {
            self.polygons.len[i] = 0;
            let polygons = &mut self.polygons;
            cone.grasp.set(i).for_each_edge(|e| {
                polygons.add(i, *e);
            });
        }
        let (mut lower, mut upper) = (0.0f64, f64::INFINITY);
        loop {
            let space = Inscribed {
                cone,
                polygons: &self.polygons,
            };
            let b = match self.polytope.grow(&space, POLYHEDRAL_GAP) {
                Ok(b) => b,
                // A later round that fails to start keeps the interval reached.
                Err(_) if upper.is_finite() => return Ok((lower.min(upper), upper)),
                Err(e) => return Err(e),
            };
            // A polytope that stopped short of the polygons' exact epsilon still bounds it from
            // below, and its normal still guides the next round.
            lower = lower.max(b.lower);
            upper = upper.min(cone.support(&b.normal).0);
            if upper <= 0.0 || upper - lower <= gap * upper {
                return Ok((lower.min(upper), upper));
            }
            let mut added = false;
            for i in 0..n {
                let set = cone.grasp.set(i);
                if matches!(set, ContactSet::Cone { .. }) {
                    added |= self.polygons.add(i, set.best_edge(&cone.local(i, &b.normal)));
                }
            }
            if !added {
                return Ok((lower.min(upper), upper));
            }
        }
    }
}

/// [`crate::linalg::dot`] on local forces (fixed size: unrolled).
fn dot4(a: &Local, b: &Local) -> f64 {
    (a[0] * b[0] + a[2] * b[2]) + (a[1] * b[1] + a[3] * b[3])
}

/// The entries of `from` but the one at `skip`, in order.
fn without<const N: usize, const M: usize>(from: &[u32; N], skip: usize) -> [u32; M] {
    debug_assert!(M + 1 == N);
    let mut out = [0; M];
    out[..skip].copy_from_slice(&from[..skip]);
    out[skip..].copy_from_slice(&from[skip + 1..]);
    out
}

fn unit(axis: usize) -> [f64; D] {
    let mut u = [0.0; D];
    u[axis] = 1.0;
    u
}

/// `torque_scale` as the epsilon quality takes it: a length, finite and positive.
pub(crate) fn check_torque_scale(torque_scale: f64) -> Result<(), Error> {
    if torque_scale > 0.0 && torque_scale <= crate::MAX_MAGNITUDE {
        Ok(())
    } else {
        invalid(format!("torque_scale {torque_scale} (must be > 0 and <= 1e100)"))
    }
}
