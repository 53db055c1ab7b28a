//! Contact geometry: local frames and the grasp matrix.

use crate::domain::MAX_MAGNITUDE;
use crate::error::{Error, invalid};
use crate::linalg::dot3;

/// One point contact with Coulomb friction, in the object frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Contact point.
    pub position: [f64; 3],
    /// Inward normal (into the object); normalised by the library, must not be zero.
    pub normal: [f64; 3],
    /// First tangent `t1`. All zero: chosen deterministically (see [`contact_frame`]); otherwise
    /// Gram–Schmidt'ed against the normal. `t2 = normal x t1`.
    pub tangent: [f64; 3],
    /// Friction coefficient, `0 < mu <= 1e100`.
    pub friction: f64,
}

/// The force model of one contact: which force components it applies, in this order.
///
/// The friction model of the settings (pyramid or exact cone) applies to hard and soft contacts;
/// normal-force limits apply to every model.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[non_exhaustive]
pub enum ContactModel {
    /// Point contact with Coulomb friction: `[fn, ft1, ft2]`.
    #[default]
    Hard,
    /// Soft finger: `[fn, ft1, ft2, tau]`, `tau` the moment about the inward normal. With the
    /// exact cone its set is the ellipsoid model `(ft1^2 + ft2^2) / mu^2 + tau^2 / torsion^2 <=
    /// fn^2`; the objective counts the torsion as the force `mu tau / torsion`.
    Soft {
        /// `gamma > 0`, a length: the largest `|tau|` per unit normal force when there is no
        /// tangential force.
        torsion: f64,
    },
    /// A push without friction (a palm, a slippery surface): `[fn]`, `fn >= 0`. The contact's
    /// friction coefficient is ignored (and not checked).
    Frictionless,
}

impl ContactModel {
    /// Force components of the model: 3 (hard), 4 (soft), 1 (frictionless).
    pub fn components(&self) -> usize {
        match self {
            ContactModel::Hard => 3,
            ContactModel::Soft { .. } => 4,
            ContactModel::Frictionless => 1,
        }
    }

    /// Whether the contact has a friction coefficient (hard and soft contacts).
    pub(crate) fn has_friction(&self) -> bool {
        !matches!(self, ContactModel::Frictionless)
    }

    /// A soft contact's torsion must be finite and positive (at most `1e100`).
    pub(crate) fn validate(&self) -> Result<(), Error> {
        match *self {
            ContactModel::Soft { torsion } if !(torsion > 0.0 && torsion <= MAX_MAGNITUDE) => {
                invalid(format!("soft contact torsion {torsion} (must be > 0 and <= 1e100)"))
            }
            _ => Ok(()),
        }
    }
}

/// A right-handed orthonormal frame `[n, t1, t2]`.
pub type Frame = [[f64; 3]; 3];

pub(crate) fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Unit vector along `v`, or `None` if `v` is zero. Scales first, so `1e308` entries do not
/// overflow the norm.
fn unit(v: &[f64; 3]) -> Option<[f64; 3]> {
    let big = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if big == 0.0 {
        return None;
    }
    let s = [v[0] / big, v[1] / big, v[2] / big];
    let len = dot3(&s, &s).sqrt();
    Some([s[0] / len, s[1] / len, s[2] / len])
}

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// A tangent whose component orthogonal to the normal is below this fraction of its length is
/// refused as parallel to the normal.
const PARALLEL_TANGENT: f64 = 1e-9;

/// The local frame of a contact.
///
/// Without a tangent, `t1` is the object axis least aligned with the normal (lowest index on
/// ties), made orthogonal to it: deterministic and well conditioned.
pub fn contact_frame(normal: &[f64; 3], tangent: &[f64; 3]) -> Result<Frame, Error> {
    if !finite3(normal) || !finite3(tangent) {
        return invalid("contact normal and tangent must be finite");
    }
    let Some(n) = unit(normal) else {
        return invalid("contact normal is zero");
    };
    let seed = if tangent.iter().all(|&x| x == 0.0) {
        let k = (0..3).fold(0, |k, j| if n[j].abs() < n[k].abs() { j } else { k });
        let mut e = [0.0; 3];
        e[k] = 1.0;
        e
    } else {
        match unit(tangent) {
            Some(t) => t,
            None => unreachable!("a non-zero finite vector has a direction"),
        }
    };
    let along = dot3(&seed, &n);
    let ortho = [seed[0] - along * n[0], seed[1] - along * n[1], seed[2] - along * n[2]];
    let t1 = match unit(&ortho) {
        Some(t) if dot3(&ortho, &ortho).sqrt() > PARALLEL_TANGENT => t,
        _ => return invalid("contact tangent is parallel to the normal"),
    };
    Ok([n, t1, cross(&n, &t1)])
}

/// Checks a contact of model `model` and returns its frame.
pub(crate) fn validate_contact(c: &Contact, model: &ContactModel) -> Result<Frame, Error> {
    if !finite3(&c.position) {
        return invalid("contact position must be finite");
    }
    if model.has_friction() {
        check_friction(c.friction)?;
    }
    contact_frame(&c.normal, &c.tangent)
}

pub(crate) fn check_friction(mu: f64) -> Result<(), Error> {
    if mu > 0.0 && mu <= MAX_MAGNITUDE {
        Ok(())
    } else {
        invalid(format!("friction coefficient {mu} (must be > 0 and <= 1e100)"))
    }
}

/// Writes the column block of the grasp matrix of one contact (column-major, leading dimension
/// 6, one column per component of `out.len() / 6`): column `k < 3` is `[e_k; p x e_k]` for the
/// frame axes `e = n, t1, t2` (a frictionless contact has only the first), a soft contact's
/// fourth is the torsion's `[0; n]`.
pub(crate) fn grasp_block(position: &[f64; 3], frame: &Frame, out: &mut [f64]) {
    let columns = out.len() / 6;
    for (k, axis) in frame.iter().take(columns).enumerate() {
        let m = cross(position, axis);
        out[6 * k..6 * k + 3].copy_from_slice(axis);
        out[6 * k + 3..6 * k + 6].copy_from_slice(&m);
    }
    if columns == 4 {
        out[18..21].fill(0.0);
        out[21..24].copy_from_slice(&frame[0]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_orthonormal_right_handed(f: &Frame) {
        for i in 0..3 {
            for j in 0..3 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((dot3(&f[i], &f[j]) - want).abs() < 1e-15, "{f:?}");
            }
        }
        let c = cross(&f[0], &f[1]);
        for k in 0..3 {
            assert!((c[k] - f[2][k]).abs() < 1e-15);
        }
    }

    #[test]
    fn frame_normalises_and_gram_schmidts() {
        let f = contact_frame(&[0.0, 0.0, 2.0], &[1.0, 0.0, 1.0]).unwrap();
        assert_eq!(f[0], [0.0, 0.0, 1.0]);
        assert_eq!(f[1], [1.0, 0.0, 0.0]);
        assert_eq!(f[2], [0.0, 1.0, 0.0]);
        assert_orthonormal_right_handed(&f);
    }

    #[test]
    fn automatic_tangent_is_deterministic_and_orthonormal() {
        for n in [
            [1.0, 0.0, 0.0],
            [0.3, -2.0, 0.5],
            [1e-300, 1e-300, 0.0],
            [1e308, 1e308, -1e308],
        ] {
            let a = contact_frame(&n, &[0.0; 3]).unwrap();
            let b = contact_frame(&n, &[0.0; 3]).unwrap();
            assert_eq!(a, b);
            assert_orthonormal_right_handed(&a);
        }
        // Normal along x: the least aligned axis is y (lowest index among the tie y, z).
        assert_eq!(contact_frame(&[1.0, 0.0, 0.0], &[0.0; 3]).unwrap()[1], [0.0, 1.0, 0.0]);
    }

    #[test]
    fn degenerate_frames_are_refused() {
        let zero = contact_frame(&[0.0; 3], &[0.0; 3]);
        assert!(matches!(zero, Err(Error::InvalidArgument(m)) if m.contains("zero")));
        let par = contact_frame(&[0.0, 0.0, 1.0], &[0.0, 0.0, -3.0]);
        assert!(matches!(par, Err(Error::InvalidArgument(m)) if m.contains("parallel")));
        assert!(contact_frame(&[f64::NAN, 0.0, 1.0], &[0.0; 3]).is_err());
        assert!(contact_frame(&[0.0, 0.0, 1.0], &[f64::INFINITY, 0.0, 0.0]).is_err());
    }

    #[test]
    fn grasp_block_matches_report_contact_two() {
        // Contact 2 of the paper: p = (-1, 0, 0), n = x, t1 = y, t2 = z.
        let f = contact_frame(&[1.0, 0.0, 0.0], &[0.0, 1.0, 0.0]).unwrap();
        let mut g = [0.0; 18];
        grasp_block(&[-1.0, 0.0, 0.0], &f, &mut g);
        // Report's columns 4..6: [1 0 0 0 0 0], [0 1 0 0 0 -1], [0 0 1 0 1 0].
        assert_eq!(&g[0..6], &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(&g[6..12], &[0.0, 1.0, 0.0, 0.0, 0.0, -1.0]);
        assert_eq!(&g[12..18], &[0.0, 0.0, 1.0, 0.0, 1.0, 0.0]);
    }
}
