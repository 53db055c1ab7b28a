//! Each contact's set as the analyses see it: the local forces of unit normal component, given by
//! their generators (edges) and their support function. Every analysis reaches a contact through
//! [`ContactSet`] only: a hard contact's pyramid or Coulomb cone, a soft finger's pyramid or
//! elliptic set, a frictionless contact's normal.
//!
//! Local forces and dual directions are [`Local`]: `[fn, ft1, ft2]` (hard), `[fn, ft1, ft2, tau']`
//! (soft, in the solver's scaled torsion `tau' = mu tau / gamma`, where the elliptic set is the
//! round cone `||(ft1, ft2, tau')|| <= mu fn`), `[fn]` (frictionless), padded with zeros.

use crate::friction::{Friction, FrictionSet, Kind, Shape};
use crate::linalg::dot;
use crate::settings::FrictionModel;
use std::f64::consts::PI;

/// A contact's local force or dual direction, zero beyond its components.
pub(crate) type Local = [f64; 4];

/// Directions `(cos phi_j, sin phi_j)` of a regular polygon's vertices, `phi_j = (2 j + 1) pi / m`:
/// the edges of the friction model's pyramid between its faces `2 pi k / m` and `2 pi (k + 1) / m`
/// (docs/design.md §7).
#[derive(Clone, Debug)]
pub(crate) struct EdgeTable {
    directions: Vec<[f64; 2]>,
    /// `1 / cos(pi / m)`: an edge's tangential length over the faces' friction coefficient.
    stretch: f64,
}

impl EdgeTable {
    /// The `m` edge directions of an `m`-faced pyramid (none for the exact cone, `m = 0`).
    pub(crate) fn new(m: usize) -> Self {
        let phi = |j: usize| (2 * j + 1) as f64 * PI / m as f64;
        EdgeTable {
            directions: (0..m).map(|j| [phi(j).cos(), phi(j).sin()]).collect(),
            stretch: if m > 0 { 1.0 / (PI / m as f64).cos() } else { 1.0 },
        }
    }

    /// Number of edges `m`.
    pub(crate) fn len(&self) -> usize {
        self.directions.len()
    }

    /// `max_k (cos theta_k t1 + sin theta_k t2)` over the pyramid's face normals
    /// `theta_k = phi_k - pi / m` (half a face step from the edges), and 0 when larger.
    fn face_reach(&self, t1: f64, t2: f64) -> f64 {
        let (s0, c0) = (PI / self.len() as f64).sin_cos();
        self.directions
            .iter()
            .map(|[c, s]| (c * c0 + s * s0) * t1 + (s * c0 - c * s0) * t2)
            .fold(0.0, f64::max)
    }
}

/// The point of `points` of largest `p . g` (the first of equals), with that value.
fn farthest<const N: usize>(points: &[[f64; N]], g: &[f64]) -> ([f64; N], f64) {
    let mut best = ([0.0; N], f64::NEG_INFINITY);
    for p in points {
        let t = dot(p, g);
        if t > best.1 {
            best = (*p, t);
        }
    }
    best
}

/// A soft finger's pyramid at `mu' fn = 1`: the polytope `c . x <= 1` over the face directions `c`
/// of the friction model's grid (docs/design.md §8), `x = (ft1, ft2, tau')`. The grid is the
/// faces of the `m` azimuths `theta_k = 2 pi k / m` on the latitudes strictly between the poles,
/// and the two poles. Its vertices lie on the half-way meridians, the hard pyramid's edge
/// directions `phi_j` of [`EdgeTable`]: in such a meridian plane a face of latitude `l` and
/// either adjacent azimuth reads `cos(lat_l) cos(pi / m) r + sin(lat_l) z = 1`, a tangent line of
/// one ellipse, so every latitude's line is part of the boundary and the vertices are the
/// intersections `(r_l, z_l)` of adjacent latitudes' lines: `(r_l cos phi_j, r_l sin phi_j, z_l)`,
/// `m` per pair of adjacent latitudes (the unit test checks them against every triple of faces).
#[derive(Clone, Debug)]
pub(crate) struct SoftPolytope {
    /// The half-way meridians, the edge directions of the hard pyramid of as many faces.
    edges: EdgeTable,
    /// `(cos lat_l, sin lat_l)` of the grid's latitudes, south pole to north pole.
    latitudes: Vec<[f64; 2]>,
    /// `(r_l, z_l)`: where the lines of latitudes `l` and `l + 1` meet in a half-way meridian.
    meridian: Vec<[f64; 2]>,
    /// The model's `mu' / mu` for soft fingers (1 outer, `1 / R` inner).
    mu_scale: f64,
}

impl SoftPolytope {
    /// The polytope of `model`'s soft fingers with `m` azimuths (empty for the exact cone,
    /// `m = 0`), from the friction model's own face rows: the latitudes from the faces of
    /// azimuth 0 (the grid's faces are `m` per latitude, south to north, azimuth 0 first, then
    /// the south and the north pole), each vertex solved from three of its faces.
    pub(crate) fn new(model: FrictionModel, m: usize) -> Self {
        let friction = Friction::new(model, m as u32);
        let faces = friction.faces_of(Shape::Soft);
        if faces == 0 {
            return SoftPolytope {
                edges: EdgeTable::new(0),
                latitudes: Vec::new(),
                meridian: Vec::new(),
                mu_scale: 1.0,
            };
        }
        let row = |id: usize| friction.row(Kind::Face(id as u32), &UNIT_SOFT).0;
        let rings = (faces - 2) / m;
        // Face of latitude l (0 and rings + 1: the poles) and azimuth k.
        let face = |l: usize, k: usize| {
            let a = row(match l {
                0 => rings * m,
                l if l > rings => rings * m + 1,
                l => (l - 1) * m + k % m,
            });
            [a[1], a[2], a[3]]
        };
        let (s, c) = (PI / m as f64).sin_cos();
        let meridian = (0..=rings)
            .map(|l| {
                // Three faces through the vertex on the meridian pi / m (a pole is one face).
                let v = if l == 0 {
                    unit_solve([face(0, 0), face(1, 0), face(1, 1)])
                } else {
                    unit_solve([face(l, 0), face(l, 1), face(l + 1, 0)])
                };
                [c * v[0] + s * v[1], v[2]]
            })
            .collect();
        SoftPolytope {
            edges: EdgeTable::new(m),
            latitudes: (0..rings + 2).map(|l| [face(l, 0)[0], face(l, 0)[2]]).collect(),
            meridian,
            mu_scale: -row(0)[0],
        }
    }

    /// The vertex `(r d, z)` of largest `g . x`, `d` among the edge directions, with that value.
    fn farthest(&self, g: &[f64]) -> (Local, f64) {
        let (d, t) = farthest(&self.edges.directions, &g[..2]);
        let ([r, z], h) = farthest(&self.meridian, &[t, g[2]]);
        ([0.0, r * d[0], r * d[1], z], h)
    }
}

/// A soft finger's friction data with `mu = 1`, to read the face rows' directions and `mu' / mu`.
const UNIT_SOFT: FrictionSet = FrictionSet {
    mu: 1.0,
    inv_row_norm: 1.0,
    fmin: 0.0,
    fmax: f64::INFINITY,
    shape: Shape::Soft,
};

/// The point `x` with `a_k . x = 1` for the three rows `a_k` (Cramer's rule).
fn unit_solve(a: [[f64; 3]; 3]) -> [f64; 3] {
    let cross = |u: &[f64; 3], v: &[f64; 3]| {
        [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ]
    };
    let t = [cross(&a[1], &a[2]), cross(&a[2], &a[0]), cross(&a[0], &a[1])];
    let det = dot(&a[0], &t[0]);
    std::array::from_fn(|k| (t[0][k] + t[1][k] + t[2][k]) / det)
}

/// The tables one friction model's contact sets read, made once per workspace.
#[derive(Clone, Debug)]
pub(crate) struct SetTables {
    model: FrictionModel,
    edges: EdgeTable,
    soft: SoftPolytope,
}

impl SetTables {
    /// Tables of `model` with `faces` pyramid faces for hard contacts and as many azimuths for
    /// soft fingers (ignored for the exact cone).
    pub(crate) fn new(model: FrictionModel, faces: usize) -> Self {
        let m = if model == FrictionModel::ExactCone { 0 } else { faces };
        SetTables {
            model,
            edges: EdgeTable::new(m),
            soft: SoftPolytope::new(model, m),
        }
    }

    /// The set of a contact with friction data `s`, at its own coefficient.
    pub(crate) fn set(&self, s: &FrictionSet) -> ContactSet<'_> {
        let mu = s.mu;
        match (s.shape, self.model) {
            (Shape::Frictionless, _) => ContactSet::Frictionless,
            (shape, FrictionModel::ExactCone) => ContactSet::Cone {
                mu,
                width: shape.components(),
            },
            (Shape::Hard, FrictionModel::OuterPyramid) => ContactSet::HardPyramid {
                mu_face: mu,
                edges: &self.edges,
            },
            (Shape::Hard, FrictionModel::InnerPyramid) => ContactSet::HardPyramid {
                mu_face: mu * (PI / self.edges.len() as f64).cos(),
                edges: &self.edges,
            },
            (Shape::Soft, _) => ContactSet::SoftPyramid {
                mu_face: self.soft.mu_scale * mu,
                polytope: &self.soft,
            },
        }
    }
}

/// Edges of a pyramid the programs start from.
const START_EDGES: usize = 8;
/// Directions of the inscribed pyramid a smooth cone's column generation starts from.
const CONE_START: [[f64; 2]; 4] = [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]];

/// One contact's set at unit normal force, with its friction coefficient scaled.
#[derive(Clone, Copy, Debug)]
pub(crate) enum ContactSet<'a> {
    /// A hard contact's pyramid: faces `cos(theta_k) ft1 + sin(theta_k) ft2 <= mu_face fn`.
    HardPyramid { mu_face: f64, edges: &'a EdgeTable },
    /// The round cone `||f[1..width]|| <= mu fn`: a hard contact's Coulomb cone (`width` 3) or a
    /// soft finger's elliptic set in the scaled torsion (`width` 4).
    Cone { mu: f64, width: usize },
    /// A soft finger's pyramid: `c . (ft1, ft2, tau') <= mu_face fn` over the grid's faces `c`.
    SoftPyramid { mu_face: f64, polytope: &'a SoftPolytope },
    /// A frictionless contact: `[fn]`, one generator.
    Frictionless,
}

impl ContactSet<'_> {
    /// The same set with its friction coefficient multiplied by `k`. A soft finger's whole
    /// tangential and torsional set scales (its `gamma` with its `mu`, docs/design.md §7); a
    /// frictionless contact's set has no friction to scale.
    pub(crate) fn scaled(self, k: f64) -> Self {
        match self {
            ContactSet::HardPyramid { mu_face, edges } => ContactSet::HardPyramid {
                mu_face: k * mu_face,
                edges,
            },
            ContactSet::Cone { mu, width } => ContactSet::Cone { mu: k * mu, width },
            ContactSet::SoftPyramid { mu_face, polytope } => ContactSet::SoftPyramid {
                mu_face: k * mu_face,
                polytope,
            },
            ContactSet::Frictionless => ContactSet::Frictionless,
        }
    }

    /// The contact's components.
    pub(crate) fn width(&self) -> usize {
        match *self {
            ContactSet::HardPyramid { .. } => 3,
            ContactSet::Cone { width, .. } => width,
            ContactSet::SoftPyramid { .. } => 4,
            ContactSet::Frictionless => 1,
        }
    }

    /// Number of generators (`usize::MAX` for the cone's infinitely many).
    pub(crate) fn generators(&self) -> usize {
        match *self {
            ContactSet::HardPyramid { edges, .. } => edges.len(),
            ContactSet::Cone { .. } => usize::MAX,
            ContactSet::SoftPyramid { polytope, .. } => polytope.edges.len() * polytope.meridian.len(),
            ContactSet::Frictionless => 1,
        }
    }

    /// Calls `edge` with each generator the analyses start from (local forces of unit normal
    /// component): up to [`START_EDGES`] of a pyramid's edges, evenly spread; for the cone, an
    /// inscribed square (and for a soft finger's the two pure torsions). The programs add the
    /// others they need through [`ContactSet::best_edge`], so their columns do not grow with the
    /// number of faces.
    pub(crate) fn for_each_edge(&self, mut edge: impl FnMut(&Local)) {
        match *self {
            ContactSet::HardPyramid { mu_face, edges } => {
                let r = mu_face * edges.stretch;
                let m = edges.directions.len();
                for k in 0..m.min(START_EDGES) {
                    let [c, s] = edges.directions[k * m / m.min(START_EDGES)];
                    edge(&[1.0, r * c, r * s, 0.0]);
                }
            }
            ContactSet::Cone { mu, width } => {
                for [c, s] in CONE_START {
                    edge(&[1.0, mu * c, mu * s, 0.0]);
                }
                if width == 4 {
                    edge(&[1.0, 0.0, 0.0, mu]);
                    edge(&[1.0, 0.0, 0.0, -mu]);
                }
            }
            ContactSet::SoftPyramid { mu_face, polytope } => {
                let (m, count) = (polytope.edges.len(), self.generators());
                for k in 0..count.min(START_EDGES) {
                    let v = k * count / count.min(START_EDGES);
                    let ([c, s], [r, z]) = (polytope.edges.directions[v % m], polytope.meridian[v / m]);
                    edge(&[1.0, mu_face * r * c, mu_face * r * s, mu_face * z]);
                }
            }
            ContactSet::Frictionless => edge(&[1.0, 0.0, 0.0, 0.0]),
        }
    }

    /// The generator `e` (unit normal component) maximising `g . e` for the local dual direction
    /// `g`: the column a program adds (column generation).
    pub(crate) fn best_edge(&self, g: &Local) -> Local {
        match *self {
            ContactSet::HardPyramid { mu_face, edges } => {
                let r = mu_face * edges.stretch;
                let (d, _) = farthest(&edges.directions, &g[1..3]);
                [1.0, r * d[0], r * d[1], 0.0]
            }
            ContactSet::Cone { mu, width } => {
                let rho = dot(&g[1..width], &g[1..width]).sqrt();
                let mut e = [1.0, mu, 0.0, 0.0];
                if rho > 0.0 {
                    for (ek, gk) in e[1..width].iter_mut().zip(&g[1..width]) {
                        *ek = mu * gk / rho;
                    }
                }
                e
            }
            ContactSet::SoftPyramid { mu_face, polytope } => {
                let (v, _) = polytope.farthest(&g[1..]);
                [1.0, mu_face * v[1], mu_face * v[2], mu_face * v[3]]
            }
            ContactSet::Frictionless => [1.0, 0.0, 0.0, 0.0],
        }
    }

    /// For a smooth cone, the generator on the ray of the held force `f` pushed out to the
    /// boundary (same normal component and tangential direction): where a column generation
    /// whose combined force `f` is strictly inside converges to. `None` for the polyhedral sets,
    /// whose generators [`ContactSet::best_edge`] reaches, and for `f` without a tangential part.
    pub(crate) fn edge_through(&self, f: &Local) -> Option<Local> {
        let ContactSet::Cone { mu, width } = *self else {
            return None;
        };
        let rho = dot(&f[1..width], &f[1..width]).sqrt();
        if !(f[0] > 0.0 && rho > 0.0) {
            return None;
        }
        let mut e = [1.0, 0.0, 0.0, 0.0];
        for (ek, fk) in e[1..width].iter_mut().zip(&f[1..width]) {
            *ek = mu * fk / rho;
        }
        Some(e)
    }

    /// The support function `h(g) = max g . f` over the set's forces of unit normal component.
    pub(crate) fn support(&self, g: &Local) -> f64 {
        match *self {
            ContactSet::HardPyramid { mu_face, edges } => {
                g[0] + mu_face * edges.stretch * farthest(&edges.directions, &g[1..3]).1
            }
            ContactSet::Cone { mu, width } => g[0] + mu * dot(&g[1..width], &g[1..width]).sqrt(),
            ContactSet::SoftPyramid { mu_face, polytope } => g[0] + mu_face * polytope.farthest(&g[1..]).1,
            ContactSet::Frictionless => g[0],
        }
    }

    /// The friction the local force `f` uses: the smallest `k >= 0` with `f` in the set with its
    /// friction scaled by `k`, times `fn` (so `f` lies in the scaled set iff this is `<= k fn`);
    /// 0 for a frictionless contact.
    pub(crate) fn friction_use(&self, f: &Local) -> f64 {
        match *self {
            ContactSet::HardPyramid { mu_face, edges } => edges.face_reach(f[1], f[2]) / mu_face,
            ContactSet::Cone { mu, width } => dot(&f[1..width], &f[1..width]).sqrt() / mu,
            ContactSet::SoftPyramid { mu_face, polytope } => {
                // Each latitude's largest face has the largest azimuthal reach (cos lat >= 0).
                let reach = polytope.edges.face_reach(f[1], f[2]);
                farthest(&polytope.latitudes, &[reach, f[3]]).1 / mu_face
            }
            ContactSet::Frictionless => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pyramid_edges_lie_on_its_faces_and_attain_its_support() {
        let table = EdgeTable::new(6);
        let set = ContactSet::HardPyramid {
            mu_face: 0.5,
            edges: &table,
        };
        let mut n = 0;
        set.for_each_edge(|e| {
            n += 1;
            // Each edge uses exactly the set's friction: on two faces.
            assert!((set.friction_use(e) - 1.0).abs() < 1e-15, "{e:?}");
        });
        assert_eq!(n, 6);
        // Support along a face normal (theta = 0): the face's own bound mu_face.
        assert!((set.support(&[0.0, 1.0, 0.0, 0.0]) - 0.5).abs() < 1e-15);
        assert!((set.support(&[1.0, 0.0, 0.0, 0.0]) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn cone_best_edge_attains_its_support() {
        for set in [
            ContactSet::Cone { mu: 0.7, width: 3 },
            ContactSet::Cone { mu: 0.7, width: 4 },
            ContactSet::Frictionless,
        ] {
            let g = [0.3, -0.4, 1.2, 0.9];
            let g = std::array::from_fn(|k| if k < set.width() { g[k] } else { 0.0 });
            let e = set.best_edge(&g);
            assert!((dot(&g, &e) - set.support(&g)).abs() < 1e-15, "{set:?}");
            let on_boundary = if set.width() > 1 { 1.0 } else { 0.0 };
            assert!((set.friction_use(&e) - on_boundary).abs() < 1e-15, "{set:?}");
        }
    }

    /// Every face direction of the grid, by the friction model's rows (no use of their order).
    fn all_faces(model: FrictionModel, m: usize) -> Vec<[f64; 3]> {
        let friction = Friction::new(model, m as u32);
        (0..friction.faces_of(Shape::Soft))
            .map(|id| {
                let a = friction.row(Kind::Face(id as u32), &UNIT_SOFT).0;
                [a[1], a[2], a[3]]
            })
            .collect()
    }

    fn vertices(p: &SoftPolytope) -> Vec<[f64; 3]> {
        p.meridian
            .iter()
            .flat_map(|[r, z]| p.edges.directions.iter().map(move |[c, s]| [r * c, r * s, *z]))
            .collect()
    }

    fn next(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    /// The soft pyramid's vertices against a brute force over every triple of faces: each lies
    /// on at least three faces and inside all of them, every feasible triple's point is one of
    /// them, and the support over them is the brute-force maximum in many directions.
    #[test]
    fn soft_pyramid_vertices_are_the_polytope_of_its_faces() {
        for model in [FrictionModel::OuterPyramid, FrictionModel::InnerPyramid] {
            for m in [3, 4, 5, 6, 8, 12, 16] {
                let tables = SetTables::new(model, m);
                let faces = all_faces(model, m);
                let mine = vertices(&tables.soft);
                assert_eq!(mine.len(), 2 * m.div_ceil(4) * m, "m = {m}");
                for v in &mine {
                    let values: Vec<f64> = faces.iter().map(|c| dot(c, v)).collect();
                    assert!(values.iter().all(|&x| x <= 1.0 + 1e-12), "m={m} {v:?}");
                    let on = values.iter().filter(|&&x| (x - 1.0).abs() <= 1e-12).count();
                    assert!(on >= 3, "m={m} {v:?} on {on} faces");
                }
                let mut brute = vec![];
                for (i, a) in faces.iter().enumerate() {
                    for (j, b) in faces.iter().enumerate().skip(i + 1) {
                        for c in faces.iter().skip(j + 1) {
                            let v = unit_solve([*a, *b, *c]);
                            if v.iter().all(|x| x.is_finite()) && faces.iter().all(|d| dot(d, &v) <= 1.0 + 1e-9) {
                                brute.push(v);
                            }
                        }
                    }
                }
                for v in &brute {
                    let near = mine.iter().any(|w| (0..3).all(|k| (v[k] - w[k]).abs() < 1e-9));
                    assert!(near, "m={m}: vertex {v:?} missing");
                }
                let mut seed = 0x5eed_0000 + m as u64;
                for _ in 0..500 {
                    let u = [next(&mut seed), next(&mut seed), next(&mut seed)];
                    let best = |points: &[[f64; 3]]| points.iter().map(|v| dot(v, &u)).fold(f64::MIN, f64::max);
                    let set = tables.set(&FrictionSet { mu: 0.8, ..UNIT_SOFT });
                    let ContactSet::SoftPyramid { mu_face, .. } = set else {
                        panic!("a soft pyramid")
                    };
                    let g = [0.25, u[0], u[1], u[2]];
                    assert!(
                        (set.support(&g) - (0.25 + mu_face * best(&brute))).abs() < 1e-12,
                        "m={m}"
                    );
                    // The best edge attains the support and lies on the set's boundary.
                    let e = set.best_edge(&g);
                    assert!((dot(&g, &e) - set.support(&g)).abs() < 1e-12);
                    assert!((set.friction_use(&e) - 1.0).abs() < 1e-12);
                    // Friction use: the largest face value over mu_face, by every face.
                    let f = [0.5, u[1], u[2], u[0]];
                    let reach = faces.iter().map(|c| dot(c, &f[1..])).fold(0.0, f64::max);
                    assert!((set.friction_use(&f) - reach / mu_face).abs() < 1e-12, "m={m}");
                }
            }
        }
    }
}
