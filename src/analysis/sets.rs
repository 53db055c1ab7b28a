//! Each contact's friction set as the analyses see it: the set of local forces of unit normal
//! component, given by its generators (edges) and its support function. Every analysis reaches a
//! contact through [`ContactSet`] only, so another contact kind (soft finger, frictionless) is
//! one more variant with its own generators, support and friction use.

use std::f64::consts::PI;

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
}

/// Edges of a pyramid the programs start from.
const START_EDGES: usize = 8;
/// Directions of the inscribed pyramid a smooth cone's column generation starts from.
const CONE_START: [[f64; 2]; 4] = [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]];

/// One contact's friction set at unit normal force, with its friction coefficient scaled.
#[derive(Clone, Copy, Debug)]
pub(crate) enum ContactSet<'a> {
    /// A hard contact's pyramid: faces `cos(theta_k) ft1 + sin(theta_k) ft2 <= mu_face fn`.
    HardPyramid { mu_face: f64, edges: &'a EdgeTable },
    /// A hard contact's exact Coulomb cone `||(ft1, ft2)|| <= mu fn`.
    HardCone { mu: f64 },
}

impl ContactSet<'_> {
    /// The same set with its friction coefficient multiplied by `k`.
    pub(crate) fn scaled(self, k: f64) -> Self {
        match self {
            ContactSet::HardPyramid { mu_face, edges } => ContactSet::HardPyramid {
                mu_face: k * mu_face,
                edges,
            },
            ContactSet::HardCone { mu } => ContactSet::HardCone { mu: k * mu },
        }
    }

    /// Calls `edge` with each generator the analyses start from (local forces of unit normal
    /// component): up to [`START_EDGES`] of a pyramid's edges, evenly spread; for the cone, an
    /// inscribed square. The programs add the others they need through [`ContactSet::best_edge`],
    /// so their columns do not grow with the number of faces.
    pub(crate) fn for_each_edge(&self, mut edge: impl FnMut(&[f64])) {
        match *self {
            ContactSet::HardPyramid { mu_face, edges } => {
                let r = mu_face * edges.stretch;
                let m = edges.directions.len();
                for k in 0..m.min(START_EDGES) {
                    let [c, s] = edges.directions[k * m / m.min(START_EDGES)];
                    edge(&[1.0, r * c, r * s]);
                }
            }
            ContactSet::HardCone { mu } => {
                for [c, s] in CONE_START {
                    edge(&[1.0, mu * c, mu * s]);
                }
            }
        }
    }

    /// The generator `e` (unit normal component) maximising `g . e` for the local dual direction
    /// `g`: the column a program adds (column generation).
    pub(crate) fn best_edge(&self, g: &[f64]) -> [f64; 3] {
        match *self {
            ContactSet::HardPyramid { mu_face, edges } => {
                let r = mu_face * edges.stretch;
                let mut best = ([0.0; 2], f64::NEG_INFINITY);
                for d in &edges.directions {
                    let t = d[0] * g[1] + d[1] * g[2];
                    if t > best.1 {
                        best = (*d, t);
                    }
                }
                [1.0, r * best.0[0], r * best.0[1]]
            }
            ContactSet::HardCone { mu } => {
                let rho = (g[1] * g[1] + g[2] * g[2]).sqrt();
                if rho > 0.0 {
                    [1.0, mu * g[1] / rho, mu * g[2] / rho]
                } else {
                    [1.0, mu, 0.0]
                }
            }
        }
    }

    /// The support function `h(g) = max g . f` over the set's forces of unit normal component.
    pub(crate) fn support(&self, g: &[f64]) -> f64 {
        match *self {
            ContactSet::HardPyramid { mu_face, edges } => {
                let r = mu_face * edges.stretch;
                let t = edges
                    .directions
                    .iter()
                    .map(|[c, s]| c * g[1] + s * g[2])
                    .fold(f64::NEG_INFINITY, f64::max);
                g[0] + r * t
            }
            ContactSet::HardCone { mu } => g[0] + mu * (g[1] * g[1] + g[2] * g[2]).sqrt(),
        }
    }

    /// The friction the local force `f` uses: the smallest `k >= 0` with `f` in the set with its
    /// friction scaled by `k`, times `fn` (so `f` lies in the scaled set iff this is `<= k fn`).
    pub(crate) fn friction_use(&self, f: &[f64]) -> f64 {
        match *self {
            ContactSet::HardPyramid { mu_face, edges } => {
                // The faces' normals sit half a face step from the edges: theta_k = phi_k - pi / m.
                let m = edges.directions.len();
                let (s0, c0) = (PI / m as f64).sin_cos();
                let t = edges
                    .directions
                    .iter()
                    .map(|[c, s]| (c * c0 + s * s0) * f[1] + (s * c0 - c * s0) * f[2])
                    .fold(0.0, f64::max);
                t / mu_face
            }
            ContactSet::HardCone { mu } => (f[1] * f[1] + f[2] * f[2]).sqrt() / mu,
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
        assert!((set.support(&[0.0, 1.0, 0.0]) - 0.5).abs() < 1e-15);
        assert!((set.support(&[1.0, 0.0, 0.0]) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn cone_best_edge_attains_its_support() {
        let set = ContactSet::HardCone { mu: 0.7 };
        let g = [0.3, -0.4, 1.2];
        let e = set.best_edge(&g);
        let ge: f64 = g.iter().zip(&e).map(|(a, b)| a * b).sum();
        assert!((ge - set.support(&g)).abs() < 1e-15);
        assert!((set.friction_use(&e) - 1.0).abs() < 1e-15);
    }
}
