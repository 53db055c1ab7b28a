//! The Ferrari-Canny epsilon quality: the radius of the largest origin-centred ball inside the
//! grasp wrench space `W` (torques divided by a length), by the expanding-polytope algorithm
//! (EPA) driven by `W`'s support function (docs/design.md §7).
//!
//! A polytope `P` of support points of `W` (so `P ⊂ W`) grows from a simplex: at each step the
//! facet of `P` nearest the origin, at distance `d` along its unit normal `n`, is pushed out to
//! the support point of `W` along `n`. Every step bounds epsilon: `d <= epsilon` (the ball of
//! radius `min d` lies in `P`) and `epsilon <= h_W(n)` (the ball lies in the half-space
//! `n . x <= h_W(n)`). A polyhedral `W` ends exactly, when the support point is already on the
//! nearest facet (`h_W(n) = d`); a smooth one when the bounds meet to the requested tolerance.

use super::{Grasp, Local};
use crate::error::{Error, invalid};
use crate::linalg::dot;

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
/// Support points the polytope may hold, and facets.
const MAX_VERTICES: usize = 4096;
const MAX_FACETS: usize = 1 << 15;
/// The bounds' relative gap at which the polytope has ended: the support point lies on the
/// nearest facet up to round-off.
const POLYHEDRAL_GAP: f64 = 1e-13;
/// Round-off of a facet's distance relative to the size of its points.
const ROUND_OFF: f64 = 1e-15;

/// A facet of the polytope: its vertices, unit outward normal and signed distance from the origin.
#[derive(Clone, Copy, Debug)]
struct Facet {
    vertices: [u32; D],
    normal: [f64; D],
    distance: f64,
}

/// The polytope's buffers, allocated by the first epsilon call of a solver.
#[derive(Clone, Debug)]
pub(crate) struct Epa {
    vertices: Vec<[f64; D]>,
    facets: Vec<Facet>,
    /// The ridges (facets without one vertex, sorted) of the facets a new point sees.
    ridges: Vec<[u32; D - 1]>,
    interior: [f64; D],
}

impl Epa {
    pub(crate) fn new() -> Self {
        Epa {
            vertices: Vec::with_capacity(MAX_VERTICES),
            facets: Vec::with_capacity(MAX_FACETS),
            ridges: Vec::with_capacity(D * MAX_FACETS),
            interior: [0.0; D],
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
    fn row_scale(&self, k: usize) -> f64 {
        if k < 3 { 1.0 } else { 1.0 / self.torque_scale }
    }

    /// `S G_i e` for contact `i`'s local force `e`, added to `out`.
    fn add_wrench(&self, i: usize, e: &[f64], out: &mut [f64; D]) {
        for (c, &ec) in self.grasp.layout.range(i).zip(e) {
            for k in 0..D {
                out[k] += self.grasp.g[6 * c + k] * self.row_scale(k) * ec;
            }
        }
    }
}

impl WrenchSpace for Contacts<'_> {
    fn support(&self, u: &[f64; D]) -> (f64, [f64; D]) {
        let mut best: Option<(f64, usize, Local)> = None;
        let mut sum = (0.0, [0.0; D]);
        for i in 0..self.grasp.num_contacts() {
            let mut g = [0.0; 4];
            for (gc, c) in g.iter_mut().zip(self.grasp.layout.range(i)) {
                *gc = (0..D).map(|k| self.grasp.g[6 * c + k] * self.row_scale(k) * u[k]).sum();
            }
            let set = self.grasp.set(i);
            let e = set.best_edge(&g);
            let h = dot(&g, &e);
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
                (h, p)
            }
            // The origin belongs to the space (all forces zero).
            (QualityNorm::L1, _) => (0.0, [0.0; D]),
            (QualityNorm::LInfinity, _) => sum,
        }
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
        scale = scale.max(dot(&v, &v).sqrt());
        project_out(&mut v, &basis[..j]);
        let n = dot(&v, &v).sqrt();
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
    let n = dot(&normal, &normal).sqrt();
    let mut normal = normal.map(|x| x / n);
    let offset = dot(&normal, points[0]);
    if dot(&normal, inside) > offset {
        normal = normal.map(|x| -x);
    }
    Some((normal, dot(&normal, points[0])))
}

/// `v` minus its components along the orthonormal `basis`.
fn project_out(v: &mut [f64; D], basis: &[[f64; D]]) {
    for b in basis {
        let c = dot(v, b);
        for k in 0..D {
            v[k] -= c * b[k];
        }
    }
}

impl Epa {
    fn facet(&self, vertices: [u32; D]) -> Option<Facet> {
        let p = vertices.map(|v| &self.vertices[v as usize]);
        let (normal, distance) = hyperplane(p, &self.interior)?;
        Some(Facet {
            vertices,
            normal,
            distance,
        })
    }

    fn add_vertex(&mut self, p: [f64; D]) -> Result<u32, Error> {
        if self.vertices.len() == MAX_VERTICES {
            return Err(Error::MaxIterations);
        }
        self.vertices.push(p);
        Ok((self.vertices.len() - 1) as u32)
    }

    /// A simplex of support points around an interior point: each new vertex is the support
    /// point, along a direction orthogonal to the vertices so far, farthest from their span.
    fn start(&mut self, space: &impl WrenchSpace) -> Result<(), Error> {
        self.vertices.clear();
        self.facets.clear();
        let first = space.support(&unit(0)).1;
        self.add_vertex(first)?;
        let mut basis = [[0.0; D]; D];
        while self.vertices.len() < D + 1 {
            let basis_len = self.vertices.len() - 1;
            // The axis least in the span of the edges so far.
            let mut best = ([0.0; D], 0.0);
            for axis in 0..D {
                let mut v = unit(axis);
                project_out(&mut v, &basis[..basis_len]);
                project_out(&mut v, &basis[..basis_len]);
                let n = dot(&v, &v).sqrt();
                if n > best.1 {
                    best = (v.map(|x| x / n), n);
                }
            }
            let d = best.0;
            let (_, plus) = space.support(&d);
            let (_, minus) = space.support(&d.map(|x| -x));
            let along = |p: &[f64; D]| (dot(&d, p) - dot(&d, &first)).abs();
            let p = if along(&plus) >= along(&minus) { plus } else { minus };
            if along(&p) <= 1e-12 * (dot(&p, &p).sqrt() + dot(&first, &first).sqrt()) {
                // The space is flat along d: no ball fits.
                return Err(Error::Numerical);
            }
            let mut e: [f64; D] = std::array::from_fn(|k| p[k] - first[k]);
            project_out(&mut e, &basis[..basis_len]);
            project_out(&mut e, &basis[..basis_len]);
            let n = dot(&e, &e).sqrt();
            basis[basis_len] = e.map(|x| x / n);
            self.add_vertex(p)?;
        }
        self.interior = std::array::from_fn(|k| self.vertices.iter().map(|v| v[k]).sum::<f64>() / (D + 1) as f64);
        let simplex: [u32; D + 1] = std::array::from_fn(|v| v as u32);
        for skip in 0..=D {
            let facet = self.facet(without(&simplex, skip)).ok_or(Error::Numerical)?;
            self.facets.push(facet);
        }
        Ok(())
    }

    /// Adds vertex `p` (outside the polytope, beyond facet `nearest`): removes the facets it
    /// sees (`nearest` always: round-off must not leave the point inside every facet) and joins
    /// it to their horizon (the ridges of exactly one seen facet).
    fn expand(&mut self, p: [f64; D], nearest: usize) -> Result<(), Error> {
        let size = dot(&p, &p).sqrt();
        let v = self.add_vertex(p)?;
        self.ridges.clear();
        let nearest = self.facets[nearest].vertices;
        let mut i = 0;
        while i < self.facets.len() {
            let f = self.facets[i];
            if f.vertices == nearest || dot(&f.normal, &p) - f.distance > 1e-13 * size {
                for skip in 0..D {
                    let mut r: [u32; D - 1] = without(&f.vertices, skip);
                    r.sort_unstable();
                    self.ridges.push(r);
                }
                self.facets.swap_remove(i);
            } else {
                i += 1;
            }
        }
        self.ridges.sort_unstable();
        let mut k = 0;
        while k < self.ridges.len() {
            let mut end = k + 1;
            while end < self.ridges.len() && self.ridges[end] == self.ridges[k] {
                end += 1;
            }
            if end - k == 1 {
                let r = self.ridges[k];
                let vertices = [r[0], r[1], r[2], r[3], r[4], v];
                if let Some(f) = self.facet(vertices) {
                    if self.facets.len() == MAX_FACETS {
                        return Err(Error::MaxIterations);
                    }
                    self.facets.push(f);
                }
            }
            k = end;
        }
        Ok(())
    }

    /// Bounds `(lower, upper)` on the radius of the largest origin-centred ball in `space`, with
    /// the unit normal of the polytope's nearest facet at the end.
    pub(crate) fn epsilon(&mut self, space: &impl WrenchSpace) -> Result<(f64, f64, [f64; D]), Error> {
        let gap = POLYHEDRAL_GAP;
        self.start(space)?;
        let mut upper = f64::INFINITY;
        loop {
            let (index, nearest) = self
                .facets
                .iter()
                .copied()
                .enumerate()
                .min_by(|a, b| a.1.distance.total_cmp(&b.1.distance))
                .ok_or(Error::Numerical)?;
            let (h, p) = space.support(&nearest.normal);
            upper = upper.min(h);
            let lower = nearest.distance;
            // Done when the bounds meet, or when the support point lies on the nearest facet
            // (nothing of the space beyond it: its distance is the value), to round-off: of the
            // value, or of the plane through points of the support point's size.
            let round_off = ROUND_OFF * dot(&p, &p).sqrt();
            if upper - lower <= gap * upper + round_off || h - lower <= gap * h + round_off {
                return Ok((lower.clamp(0.0, upper), upper, nearest.normal));
            }
            self.expand(p, index)?;
        }
    }
}

/// The entries of `from` but the one at `skip`, in order.
fn without<const N: usize, const M: usize>(from: &[u32; N], skip: usize) -> [u32; M] {
    let mut out = [0; M];
    let kept = from.iter().enumerate().filter(|&(k, _)| k != skip);
    for (slot, (_, &v)) in out.iter_mut().zip(kept) {
        *slot = v;
    }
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
