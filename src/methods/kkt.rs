//! The KKT residual every method reports, in one convention: the paper's reduced problem
//! `min ||h||^2  s.t.  R h + b <= 0` with its multipliers `lambda` (the scaling that
//! `GfReport.kkt_residual` documents). Its parts are stationarity `||2h + R^T lambda||`, which is
//! `||N^T (2f + A^T lambda)||` in force space (`N^T f_p = 0`) and does not depend on which
//! orthonormal basis of the null space measures it; complementarity `max |lambda_j (R h + b)_j|`;
//! and the dual sign `max (-lambda_j)^+`. Primal feasibility, `max (R h + b)_j^+`, is the
//! model violation, which the solver adds. Methods whose multipliers belong to
//! `1/2 ||f||^2` pass them as they are, and the residual is scaled once, at the end.

use crate::linalg::{max, transposed_norm};

/// The complementarity and dual-sign parts, accumulated one constraint at a time.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Kkt {
    /// What turns the method's multipliers into the paper's: 1, or 2 for `1/2 ||f||^2`.
    scale: f64,
    complementarity: f64,
    dual: f64,
    active: u32,
}

impl Kkt {
    /// For multipliers of the paper's objective `||f||^2`.
    pub(crate) fn paper() -> Self {
        Kkt::with_scale(1.0)
    }

    /// For multipliers of `1/2 ||f||^2`, half the paper's.
    pub(crate) fn half() -> Self {
        Kkt::with_scale(2.0)
    }

    fn with_scale(scale: f64) -> Self {
        Kkt {
            scale,
            complementarity: 0.0,
            dual: 0.0,
            active: 0,
        }
    }

    /// One constraint: its multiplier `lambda` and value `a . f_i - rhs`.
    #[inline(always)]
    pub(crate) fn row(&mut self, lambda: f64, value: f64) {
        self.complementarity = max(self.complementarity, (lambda * value).abs());
        self.dual = max(self.dual, -lambda);
        self.active += u32::from(lambda > 0.0);
    }

    /// A contact held at its cone's apex (`f_i = 0`) with the multipliers `nu` of its
    /// components (zero beyond them), which must lie in the polar of its cone of friction
    /// coefficient `mu`: `mu ||nu_t|| + nu_n <= 0`; `values` are the components' values.
    pub(crate) fn apex(&mut self, nu: [f64; 4], mu: f64, values: [f64; 4]) {
        for (l, v) in nu.iter().zip(values) {
            self.complementarity = max(self.complementarity, (l * v).abs());
        }
        let tangential = (nu[1] * nu[1] + nu[2] * nu[2] + nu[3] * nu[3]).sqrt();
        self.dual = max(self.dual, mu * tangential + nu[0]);
        self.active += u32::from(nu != [0.0; 4]);
    }

    /// The residual with stationarity `||basis^T g||` for `g = 2f + A^T lambda` (`f + A^T u`
    /// with the multipliers `u` of `1/2 ||f||^2`), `basis` an orthonormal basis of the null
    /// space (`cols x d`, column-major), and the count of constraints with a positive multiplier.
    pub(crate) fn residual(&self, basis: &[f64], d: usize, g: &[f64]) -> (f64, u32) {
        self.with_stationarity(transposed_norm(basis, d, g))
    }

    /// [`Kkt::residual`] with the stationarity `||N^T g||` measured by the caller.
    pub(crate) fn with_stationarity(&self, stationarity: f64) -> (f64, u32) {
        let largest = stationarity.max(self.complementarity).max(self.dual);
        (self.scale * largest, self.active)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An orthonormal basis of two columns in a 3-dimensional force space.
    const BASIS: [f64; 6] = [0.6, 0.8, 0.0, 0.0, 0.0, 1.0];

    /// The same point in both scalings gives the same residual, bit for bit: multipliers `u` of
    /// `1/2 ||f||^2` with `g = f + A^T u` under [`Kkt::half`], and `2u` with `2f + A^T 2u` under
    /// [`Kkt::paper`].
    #[test]
    fn half_and_paper_scalings_agree() {
        let (f, a, u, value) = ([0.3, -1.2, 0.7], [-0.3, 0.8, 0.6], 0.45, -2e-3);
        let (mut half, mut paper) = (Kkt::half(), Kkt::paper());
        half.row(u, value);
        half.row(-1e-3, 0.5);
        paper.row(2.0 * u, value);
        paper.row(-2e-3, 0.5);
        let g: Vec<f64> = (0..3).map(|k| f[k] + u * a[k]).collect();
        let g2: Vec<f64> = (0..3).map(|k| 2.0 * f[k] + 2.0 * u * a[k]).collect();
        assert_eq!(half.residual(&BASIS, 2, &g), paper.residual(&BASIS, 2, &g2));
        // Each part decides once: stationarity here, then complementarity, then the sign.
        let (r, active) = paper.residual(&BASIS, 2, &[0.0; 3]);
        assert_eq!(active, 1);
        assert_eq!(r, (2.0 * u * value).abs().max(2e-3));
    }

    /// Apex multipliers must lie in the polar cone `mu ||nu_t|| + nu_n <= 0`.
    #[test]
    fn apex_multipliers_outside_the_polar_cone_count() {
        let zero = [0.0; 3];
        let residual = |nu: [f64; 4]| {
            let mut k = Kkt::paper();
            k.apex(nu, 0.5, [0.0; 4]);
            k.residual(&BASIS, 2, &zero)
        };
        assert_eq!(residual([-1.0, 0.0, 0.0, 0.0]), (0.0, 1));
        assert_eq!(
            residual([-0.5, 0.6, -0.8, 0.0]),
            (0.0, 1),
            "on the polar cone's surface"
        );
        assert_eq!(
            residual([-0.5, 0.0, 0.6, 0.8]),
            (0.0, 1),
            "a soft finger's, on its surface"
        );
        assert_eq!(residual([-0.25, 1.0, 0.0, 0.0]), (0.25, 1));
        assert_eq!(residual([-0.25, 0.0, 0.0, 1.0]), (0.25, 1));
        assert_eq!(residual([1.0, 0.0, 0.0, 0.0]), (1.0, 1));
        assert_eq!(residual([0.0; 4]), (0.0, 0));
        let mut k = Kkt::half();
        k.apex([1.0, 0.0, 0.0, 0.0], 0.5, [0.0, 3.0, 0.0, 0.0]);
        assert_eq!(
            k.residual(&BASIS, 2, &zero),
            (2.0, 1),
            "doubled, and |nu . f| is 0 here"
        );
    }
}
