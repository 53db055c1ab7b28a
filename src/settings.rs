//! Solver settings: one struct, every field with its documented default, and `validate()`.

use crate::domain::{MAX_MAGNITUDE, MAX_PYRAMID_FACES};
use crate::error::{Error, invalid};

/// Which set of contact forces counts as "not slipping". New models may be added: match with a
/// wildcard arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FrictionModel {
    /// The paper's pyramid: `m` faces tangent to the Coulomb cone, edges outside it by
    /// `1/cos(pi/m)`. Reproduces the paper's numbers.
    OuterPyramid,
    /// The conservative pyramid: edges on the Coulomb cone (`mu * cos(pi/m)` on the faces), so every
    /// accepted force lies inside the true cone.
    InnerPyramid,
    /// The exact (nonlinear) Coulomb cone `sqrt(ft1^2 + ft2^2) <= mu fn`. Exact method only;
    /// `pyramid_faces` is ignored.
    ExactCone,
}

/// How the reduced problem `min ||h||^2 s.t. R h + b <= 0` is solved. New methods may be added:
/// match with a wildcard arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Method {
    /// Dual active-set method (Goldfarb–Idnani family): finite termination at the exact optimum,
    /// Farkas certificate for infeasible wrenches. For pyramids with 5 or more contacts (of any
    /// models), and for the exact cone, a dual Newton method in the equilibrium multipliers runs
    /// first and hands over to it where it stalls.
    Exact,
    /// The paper's projected gradient ascent on the dual, stopped when `||lambda' - lambda|| < eps`.
    DualGradient,
    /// The paper's dual iteration with the variable step its future work asks for: accelerated
    /// projected gradient ascent with adaptive restart, stopped on the friction model's violation
    /// itself (at most `eps`) and the duality gap (at most `eps ||f||`).
    AdaptiveGradient,
    /// The dual active-set method alone, for comparison with the default: for the pyramids
    /// without the dual Newton method [`Method::Exact`] runs first from 5 contacts; for the
    /// exact cone the cutting planes with their Newton polish, without the dual Newton method.
    ActiveSet,
}

impl Method {
    /// Whether the method is one of the paper's dual iterations (linear constraints only, an
    /// approximate optimum to the tolerance).
    pub fn is_gradient(self) -> bool {
        matches!(self, Method::DualGradient | Method::AdaptiveGradient)
    }
}

/// Everything that configures a solver. Fixed when the solver is created.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Friction model. Default: [`FrictionModel::OuterPyramid`] (the paper's).
    pub friction_model: FrictionModel,
    /// Faces `m` of the pyramid, `3..=4096`. Default: 12 (the paper's).
    pub pyramid_faces: u32,
    /// Solution method. Default: [`Method::Exact`].
    pub method: Method,
    /// Step `alpha` of the dual gradient; `<= 0` means automatic, `alpha = 3 / ||R||_2^2`
    /// (computed from the grasp: 1.5 times the classical `1/L` step, three quarters of the
    /// stability limit `4 / ||R||_2^2`). Default: 0 (automatic). The paper used 0.7. For the
    /// adaptive gradient, the first step (automatic: `2 / ||R||_2^2 = 1/L`); later ones adapt.
    pub step_size: f64,
    /// `eps` of the dual gradient's stop test `||lambda' - lambda|| < eps` (absolute, as in the
    /// paper). The test implies that no friction-model constraint is violated by more than
    /// `eps / alpha` (force units), which is what a dual-gradient success guarantees. The
    /// adaptive gradient stops when no constraint is violated by more than `eps` and the duality
    /// gap is at most `eps ||f||`. Default: 1e-4 (the paper's). The exact methods ignore it:
    /// they stop at round-off level.
    pub tolerance: f64,
    /// Iteration limit, at least 1: gradient steps, or active-set changes of the exact method.
    /// Default: 100000 (the paper's Example 3 needs 13255 steps at one sample).
    pub max_iterations: u32,
    /// Smallest normal force of every contact, in `[0, 1e100]` (a margin against slip). Default: 0.
    pub min_normal_force: f64,
    /// Largest normal force of every contact (actuator limit), `>= min_normal_force` and at most
    /// `1e100`, or `+inf`. Default: `+inf`.
    pub max_normal_force: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            friction_model: FrictionModel::OuterPyramid,
            pyramid_faces: 12,
            method: Method::Exact,
            step_size: 0.0,
            tolerance: 1e-4,
            max_iterations: 100_000,
            min_normal_force: 0.0,
            max_normal_force: f64::INFINITY,
        }
    }
}

impl Settings {
    /// The paper's settings: outer pyramid, `m = 12`, dual gradient, `alpha = 0.7`, `eps = 1e-4`.
    pub fn paper() -> Self {
        Settings {
            method: Method::DualGradient,
            step_size: 0.7,
            ..Settings::default()
        }
    }

    /// The paper's settings ([`Settings::paper`]), under the name that also meant the solve
    /// report.
    #[deprecated(since = "0.2.0", note = "renamed `Settings::paper`")]
    pub fn report() -> Self {
        Settings::paper()
    }

    /// Checks every field against its documented domain.
    pub fn validate(&self) -> Result<(), Error> {
        if !(3..=MAX_PYRAMID_FACES).contains(&self.pyramid_faces) {
            return invalid(format!(
                "pyramid_faces = {} (must be 3..={MAX_PYRAMID_FACES})",
                self.pyramid_faces
            ));
        }
        if self.friction_model == FrictionModel::ExactCone && self.method.is_gradient() {
            return invalid(
                "the exact cone needs method exact or active set: the paper's dual gradient handles linear constraints only",
            );
        }
        if !self.step_size.is_finite() {
            return invalid(format!("step_size = {} (must be finite)", self.step_size));
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return invalid(format!("tolerance = {} (must be finite and > 0)", self.tolerance));
        }
        if self.max_iterations == 0 {
            return invalid("max_iterations = 0 (must be >= 1)");
        }
        check_normal_limits(self.min_normal_force, self.max_normal_force)
    }
}

/// Checks one pair of normal-force limits: `0 <= min <= max`, both at most `1e100` in magnitude,
/// `max` may be `+inf`.
pub(crate) fn check_normal_limits(min: f64, max: f64) -> Result<(), Error> {
    if !((0.0..=MAX_MAGNITUDE).contains(&min)) {
        return invalid(format!("min_normal_force = {min} (must be in [0, 1e100])"));
    }
    if max.is_nan() || max < min || (max.is_finite() && max > MAX_MAGNITUDE) {
        return invalid(format!(
            "max_normal_force = {max} (must be >= min_normal_force = {min} and <= 1e100, or +inf)"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_documented_values() {
        let s = Settings::default();
        s.validate().unwrap();
        assert_eq!(s.pyramid_faces, 12);
        assert_eq!(s.method, Method::Exact);
        assert_eq!(s.max_normal_force, f64::INFINITY);
        Settings::paper().validate().unwrap();
    }

    #[test]
    fn each_bad_field_is_refused() {
        let bad = [
            Settings {
                pyramid_faces: 2,
                ..Settings::default()
            },
            Settings {
                pyramid_faces: MAX_PYRAMID_FACES + 1,
                ..Settings::default()
            },
            Settings {
                step_size: f64::NAN,
                ..Settings::default()
            },
            Settings {
                tolerance: 0.0,
                ..Settings::default()
            },
            Settings {
                tolerance: f64::INFINITY,
                ..Settings::default()
            },
            Settings {
                max_iterations: 0,
                ..Settings::default()
            },
            Settings {
                min_normal_force: -1.0,
                ..Settings::default()
            },
            Settings {
                min_normal_force: 2.0,
                max_normal_force: 1.0,
                ..Settings::default()
            },
            Settings {
                max_normal_force: f64::NAN,
                ..Settings::default()
            },
        ];
        for s in bad {
            assert!(matches!(s.validate(), Err(Error::InvalidArgument(_))), "{s:?}");
        }
    }
}
