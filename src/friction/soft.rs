//! The soft finger's pyramids: polyhedra around its round cone `||(ft1, ft2, tau')|| <= mu fn`
//! (`tau' = mu tau / gamma`, the scaled torsion).
//!
//! The faces are tangent planes of that cone along unit directions `c` of the sphere of
//! `(ft1, ft2, tau')`, `c . (ft1, ft2, tau') - mu' fn <= 0`, on a grid: the pyramid's `m`
//! azimuths `theta_k = 2 pi k / m` on the latitudes `phi_l = -pi/2 + l delta` strictly between
//! the poles, `delta = pi / (2 ceil(m / 4))` (about the azimuths' spacing on the equator), and
//! the two poles (pure torsion). `m = 3, 4` give the equator and the poles alone (a prism);
//! doubling a multiple of 4 keeps every face (the face sets are nested).
//!
//! The outer model (`mu' = mu`) contains the round cone; the inner one is the outer one shrunk
//! by its circumradius `R` (`mu' = mu / R`), inside the cone. On this grid the outer polytope's
//! vertices lie on the meridians half-way between azimuths, where the faces of two adjacent
//! latitudes meet, so `R` is the largest of those points' radii, in closed form.
//!
//! The most violated face is found in O(1) as for a hard contact's pyramid: every latitude's best
//! face has the azimuth nearest the tangential force's (the hard lookup), and along that
//! meridian the best latitude is the one nearest the direction's.

use super::{ANGLE_ERROR, Kind, approx_atan2};
use crate::settings::FrictionModel;
use std::f64::consts::{FRAC_PI_2, PI};

/// The face grid of the soft fingers' pyramids for one friction model and `m`.
#[derive(Clone, Debug)]
pub(crate) struct SoftFaces {
    /// Azimuths (0 for the exact cone: no faces).
    m: usize,
    /// `cos` and `sin` of the latitudes `phi_l`, `l = 0..=2 q` with `q = ceil(m / 4)`: `l = 0`
    /// and `l = 2 q` are the poles, the others carry `m` faces each.
    lat_cos: Vec<f64>,
    lat_sin: Vec<f64>,
    /// `1 / delta`, and the distance from a latitude (in spacings) within which the cheap angle
    /// names it for sure.
    per_radian: f64,
    sure: f64,
    /// `mu' / mu`.
    mu_scale: f64,
}

impl SoftFaces {
    pub(crate) fn new(model: FrictionModel, m: usize) -> Self {
        if m == 0 {
            return SoftFaces {
                m,
                lat_cos: Vec::new(),
                lat_sin: Vec::new(),
                per_radian: 0.0,
                sure: 0.0,
                mu_scale: 1.0,
            };
        }
        let q = m.div_ceil(4);
        let delta = PI / (2 * q) as f64;
        let phi = |l: usize| if l == q { 0.0 } else { -FRAC_PI_2 + l as f64 * delta };
        let mut lat_cos: Vec<f64> = (0..=2 * q).map(|l| phi(l).cos()).collect();
        let lat_sin: Vec<f64> = (0..=2 * q).map(|l| phi(l).sin()).collect();
        // The poles exactly: their faces are pure torsion.
        lat_cos[0] = 0.0;
        lat_cos[2 * q] = 0.0;
        let mut faces = SoftFaces {
            m,
            lat_cos,
            lat_sin,
            per_radian: 1.0 / delta,
            sure: 0.5 - ANGLE_ERROR / delta,
            mu_scale: 1.0,
        };
        if model == FrictionModel::InnerPyramid {
            faces.mu_scale = 1.0 / faces.circumradius();
        }
        faces
    }

    /// The outer polytope's circumradius for `mu fn = 1`: the largest radius of the points where
    /// adjacent latitudes' faces meet on a half-way meridian, where the face of latitude `l`
    /// reads `cos(phi_l) cos(pi / m) r + sin(phi_l) z = 1`.
    fn circumradius(&self) -> f64 {
        let half = (PI / self.m as f64).cos();
        let line = |l: usize| (self.lat_cos[l] * half, self.lat_sin[l]);
        (0..self.lat_cos.len() - 1)
            .map(|l| {
                let ((a0, b0), (a1, b1)) = (line(l), line(l + 1));
                let det = a0 * b1 - a1 * b0;
                ((b1 - b0) / det).hypot((a0 - a1) / det)
            })
            .fold(1.0, f64::max)
    }

    /// `mu' / mu`: 1 for the outer model, `1 / R` for the inner one.
    pub(crate) fn mu_scale(&self) -> f64 {
        self.mu_scale
    }

    /// Latitudes that carry `m` faces (all but the poles).
    fn rings(&self) -> usize {
        self.lat_cos.len().saturating_sub(2)
    }

    /// Number of faces: `m` per latitude between the poles, and the two poles.
    pub(crate) fn len(&self) -> usize {
        if self.m == 0 { 0 } else { self.rings() * self.m + 2 }
    }

    /// Face `id` of latitude `l` (`0..=2 q`) and azimuth `k`: the latitudes between the poles in
    /// order, `m` faces each, then the south and the north pole.
    fn id(&self, l: usize, k: u32) -> u32 {
        let last = self.lat_cos.len() - 1;
        let poles = (self.rings() * self.m) as u32;
        match l {
            0 => poles,
            l if l == last => poles + 1,
            l => ((l - 1) * self.m) as u32 + k,
        }
    }

    /// The unit direction `c` of face `id`, from the azimuths' `cos` and `sin` tables.
    pub(crate) fn direction(&self, id: u32, cos: &[f64], sin: &[f64]) -> [f64; 3] {
        let id = id as usize;
        let rings = self.rings() * self.m;
        if id >= rings {
            return [0.0, 0.0, if id == rings { -1.0 } else { 1.0 }];
        }
        let (l, k) = (id / self.m + 1, id % self.m);
        [self.lat_cos[l] * cos[k], self.lat_cos[l] * sin[k], self.lat_sin[l]]
    }

    /// The face of largest value at the local force `f = [fn, ft1, ft2, tau']`, with its raw
    /// value `c . (ft1, ft2, tau') - mu' fn`. `azimuth` is the hard pyramid's face lookup: the
    /// face and its tangential part `cos ft1 + sin ft2` (never negative).
    #[inline(always)]
    pub(crate) fn worst(&self, f: &[f64; 4], azimuth: impl Fn(&[f64; 3]) -> (u32, f64), mu: f64) -> (Kind, f64) {
        let (k, along) = azimuth(&[f[0], f[1], f[2]]);
        let x = (approx_atan2(f[3], along) + FRAC_PI_2) * self.per_radian;
        let last = self.lat_cos.len() - 1;
        let l = ((x + 0.5) as usize).min(last);
        let value = |l: usize| self.lat_cos[l] * along + self.lat_sin[l] * f[3];
        let mut best = (l, value(l));
        if (x - l as f64).abs() > self.sure {
            for j in [l.wrapping_sub(1), l + 1] {
                if j <= last {
                    let v = value(j);
                    if v > best.1 {
                        best = (j, v);
                    }
                }
            }
        }
        (Kind::Face(self.id(best.0, k)), best.1 - self.mu_scale * mu * f[0])
    }

    /// The face count and the diagonal of `sum c c^T` over the faces (its off-diagonal entries
    /// and `sum c` vanish by the grid's symmetry): what a soft contact's block of `A^T A` needs.
    pub(crate) fn direction_moments(&self) -> (f64, [f64; 3]) {
        let m = self.m as f64;
        let rings = 1..self.lat_cos.len().saturating_sub(1);
        // sum_k cos^2(theta_k) = sum_k sin^2(theta_k) = m / 2 for m >= 3.
        let across: f64 = rings.clone().map(|l| self.lat_cos[l].powi(2)).sum::<f64>() * m / 2.0;
        let along: f64 = rings.map(|l| self.lat_sin[l].powi(2)).sum::<f64>() * m + 2.0;
        (self.len() as f64, [across, across, along])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::Friction;

    fn all_faces(f: &Friction, s: &SoftFaces) -> Vec<[f64; 3]> {
        (0..s.len() as u32).map(|id| s.direction(id, &f.cos, &f.sin)).collect()
    }

    #[test]
    fn grid_sizes_poles_and_unit_directions() {
        for (m, want) in [(3, 3 + 2), (4, 4 + 2), (8, 3 * 8 + 2), (12, 5 * 12 + 2)] {
            let f = Friction::new(FrictionModel::OuterPyramid, m);
            let s = &f.soft;
            assert_eq!(s.len(), want, "m = {m}");
            let dirs = all_faces(&f, s);
            assert_eq!(dirs[s.len() - 2], [0.0, 0.0, -1.0]);
            assert_eq!(dirs[s.len() - 1], [0.0, 0.0, 1.0]);
            for c in &dirs {
                assert!(((c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt() - 1.0).abs() < 1e-15);
            }
            // The equator carries the hard pyramid's faces.
            let equator: Vec<_> = dirs.iter().filter(|c| c[2] == 0.0).collect();
            assert_eq!(equator.len(), m as usize);
        }
    }

    #[test]
    fn doubling_a_multiple_of_four_keeps_every_face() {
        let (f8, f16) = (
            Friction::new(FrictionModel::OuterPyramid, 8),
            Friction::new(FrictionModel::OuterPyramid, 16),
        );
        let fine = all_faces(&f16, &f16.soft);
        for c in all_faces(&f8, &f8.soft) {
            let found = fine.iter().any(|d| (0..3).all(|k| (c[k] - d[k]).abs() < 1e-15));
            assert!(found, "{c:?}");
        }
    }

    #[test]
    fn worst_face_equals_a_scan_of_every_face() {
        for m in [3u32, 4, 7, 8, 12, 64] {
            let f = Friction::new(FrictionModel::OuterPyramid, m);
            let dirs = all_faces(&f, &f.soft);
            let mut seed = 0x9e37_79b9_7f4a_7c15u64;
            let mut next = || {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            };
            for step in 0..4000 {
                let mut t = [next(), next(), next()];
                // Directions on or next to the grid's ties and poles too.
                if step % 4 == 0 {
                    t = dirs[step % dirs.len()];
                    t[2] += 1e-9 * next();
                }
                let force = [0.7, t[0], t[1], t[2]];
                let (kind, raw) = f.soft.worst(&force, |x| f.worst_face(x), 0.4);
                let Kind::Face(id) = kind else { panic!("a face") };
                let value = |c: &[f64; 3]| c[0] * t[0] + c[1] * t[1] + c[2] * t[2];
                let scan = dirs.iter().map(value).fold(f64::MIN, f64::max);
                assert!((value(&dirs[id as usize]) - scan).abs() < 1e-14, "m={m} t={t:?}");
                assert!((raw - (scan - 0.4 * 0.7)).abs() < 1e-14);
            }
        }
    }

    /// The outer polytope's vertices (`mu fn = 1`), each solved from three of its faces: every
    /// face holds at each, and the farthest is the inner model's `1 / mu_scale`; points of the
    /// inner polytope's boundary in many directions lie inside the sphere.
    #[test]
    fn inner_model_is_the_outer_one_shrunk_onto_the_sphere() {
        let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let cross = |a: &[f64; 3], b: &[f64; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        for m in [3u32, 4, 8, 12, 32] {
            let outer = Friction::new(FrictionModel::OuterPyramid, m);
            let inner = Friction::new(FrictionModel::InnerPyramid, m);
            let s = &outer.soft;
            let dirs = all_faces(&outer, s);
            let face = |l: usize, k: u32| s.direction(s.id(l, k), &outer.cos, &outer.sin);
            let mut farthest = 0.0f64;
            for l in 0..s.lat_cos.len() - 1 {
                // The vertex where faces (l, 0), (l, 1) and (l + 1, 0) meet (a pole's faces
                // are one: take (l + 1, 1) then), by Cramer's rule for c . v = 1.
                let (a, b) = (face(l, 0), if l == 0 { face(l + 1, 1) } else { face(l, 1) });
                let c = face(l + 1, 0);
                let det = dot(&a, &cross(&b, &c));
                let terms = [cross(&b, &c), cross(&c, &a), cross(&a, &b)];
                let v: [f64; 3] = std::array::from_fn(|k| (terms[0][k] + terms[1][k] + terms[2][k]) / det);
                for d in &dirs {
                    assert!(dot(d, &v) <= 1.0 + 1e-12, "m={m}: {v:?} outside face {d:?}");
                }
                farthest = farthest.max(dot(&v, &v).sqrt());
            }
            assert!((inner.soft.mu_scale() * farthest - 1.0).abs() < 1e-12, "m={m}");
            for i in 0..2000 {
                let z = -1.0 + 2.0 * (i as f64 + 0.5) / 2000.0;
                let a = i as f64 * 2.399963229728653;
                let r = (1.0 - z * z).sqrt();
                let u = [r * a.cos(), r * a.sin(), z];
                let support = dirs.iter().map(|c| dot(c, &u)).fold(f64::MIN, f64::max);
                // The inner polytope's boundary along u is at distance mu_scale / support.
                assert!(inner.soft.mu_scale() / support <= 1.0 + 1e-12, "m={m} u={u:?}");
            }
        }
    }
}
