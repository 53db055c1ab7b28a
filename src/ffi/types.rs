//! C-visible types and their conversions to and from the core's.

use super::Message;
use crate::error::invalid;
use crate::{Contact, ContactModel, Error, Evaluation, FrictionModel, Method, Settings, SolveReport, Solver, Status};
use std::ffi::CStr;

/// The C enumerations' integers: `ALL` lists every variant in numeric order (the values are
/// `0..ALL.len()`, a unit test checks it against the header), and `TryFrom<u32>` converts a C
/// integer through them (unknown integers are the `Err`), never by transmuting; `From` gives the
/// integer back.
macro_rules! c_enum {
    ($name:ident: $($variant:ident),+ $(,)?) => {
        impl $name {
            /// Every variant, in numeric order.
            pub(crate) const ALL: &[$name] = &[$($name::$variant),+];
        }

        impl From<$name> for u32 {
            fn from(v: $name) -> u32 {
                v as u32
            }
        }

        impl TryFrom<u32> for $name {
            type Error = u32;

            fn try_from(value: u32) -> Result<Self, u32> {
                Self::ALL.iter().copied().find(|&v| u32::from(v) == value).ok_or(value)
            }
        }
    };
}

/// Status of every fallible call. A 32-bit unsigned value; the numbers are stable and part of
/// the ABI. Functions return it; report fields and `gf_status_string` take it as `uint32_t`
/// (the library never reads a C integer as this type: new statuses may be added).
/// cbindgen:prefix-with-name=false
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(clippy::enum_variant_names)]
#[non_exhaustive]
pub enum GfStatus {
    /// Success. After `gf_solver_solve`: the forces are optimal and meet equilibrium and the
    /// friction model within the documented tolerances.
    GfOk = 0,
    /// No forces of the friction model balance the wrench: the wrench lies outside the range of
    /// the grasp matrix, or a Farkas certificate proves the friction constraints (with the
    /// normal-force limits) cannot hold it. Nothing is held for `gf_solver_forces`.
    GfInfeasible = 1,
    /// The iteration limit was reached. `gf_solver_forces` writes the last iterate and returns
    /// this status again.
    GfMaxIterations = 2,
    /// An argument is outside its documented domain: non-finite or above 1e100 in magnitude,
    /// zero normal, tangent parallel to the normal, `friction <= 0`, contact count 0, above 256
    /// or different from the solver's, enumeration integer out of range, `pyramid_faces` not in
    /// 3..4096, `max_iterations == 0`, `tolerance <= 0`, normal-force limits not `0 <= min <= max`.
    GfInvalidArgument = 3,
    /// A required pointer argument is NULL.
    GfNullPointer = 4,
    /// An output buffer's `len` is smaller than the result; nothing was written.
    GfBufferTooSmall = 5,
    /// No forces are held: no solve yet, the contacts, limits or wrench changed since, or the
    /// last solve failed with a status other than `GF_MAX_ITERATIONS` / `GF_DIVERGED`.
    GfNotSolved = 6,
    /// A bug inside the library: a panic was caught at the boundary. The handle stays valid; a
    /// function taking `GfSolver *` dropped its solution and warm start, one taking
    /// `const GfSolver *` changed nothing but the message.
    GfInternalError = 7,
    /// The dual gradient's iterates grow without bound: `step_size` is too large (it must be below
    /// `4 / ||R||_2^2`). `gf_solver_forces` writes the last iterate and returns this status again.
    GfDiverged = 8,
    /// The method stopped but its forces fail the acceptance test (equilibrium or friction model
    /// beyond tolerance): only round-off on a badly conditioned grasp causes this. Nothing is held.
    GfNumericalError = 9,
}

c_enum!(GfStatus: GfOk, GfInfeasible, GfMaxIterations, GfInvalidArgument, GfNullPointer,
    GfBufferTooSmall, GfNotSolved, GfInternalError, GfDiverged, GfNumericalError);

impl GfStatus {
    /// The static name `gf_status_string` returns.
    pub(crate) fn name(self) -> &'static CStr {
        match self {
            GfStatus::GfOk => c"ok",
            GfStatus::GfInfeasible => c"infeasible: no forces of the friction model balance the wrench",
            GfStatus::GfMaxIterations => c"iteration limit reached",
            GfStatus::GfInvalidArgument => c"invalid argument",
            GfStatus::GfNullPointer => c"null pointer",
            GfStatus::GfBufferTooSmall => c"buffer too small",
            GfStatus::GfNotSolved => c"not solved",
            GfStatus::GfInternalError => c"internal error (caught panic)",
            GfStatus::GfDiverged => c"dual gradient diverged (step size too large)",
            GfStatus::GfNumericalError => c"numerical error: forces fail the acceptance test",
        }
    }
}

/// Friction model integers of `GfOptions::friction_model` (read as `uint32_t` and range-checked;
/// new models may be added).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum GfFrictionModel {
    /// The paper's pyramid: faces tangent to the Coulomb cone (edges outside it by `1/cos(pi/m)`).
    OuterPyramid = 0,
    /// The conservative pyramid: edges on the cone, so accepted forces lie inside the true cone.
    InnerPyramid = 1,
    /// The exact (nonlinear) Coulomb cone; method exact only (with the dual gradient:
    /// `GF_INVALID_ARGUMENT`). `pyramid_faces` is ignored.
    ExactCone = 2,
}

c_enum!(GfFrictionModel: OuterPyramid, InnerPyramid, ExactCone);

/// Method integers of `GfOptions::method` (read as `uint32_t` and range-checked; new methods may
/// be added).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum GfMethod {
    /// Exact method (default): the dual active-set method, finite termination at the optimum;
    /// for pyramids with 5 or more contacts (of any models), and for the exact cone a dual Newton
    /// method first, which hands over to it where it stalls.
    Exact = 0,
    /// The paper's projected gradient ascent on the dual.
    DualGradient = 1,
    /// The paper's dual iteration with an adaptive step (accelerated, with restarts), stopped on
    /// the model violation itself (`<= tolerance`) and the duality gap (`<= tolerance ||f||`).
    AdaptiveGradient = 2,
    /// The dual active-set method alone, without the dual Newton method (for the exact cone:
    /// cutting planes and polish), for comparison with the default.
    ActiveSet = 3,
}

c_enum!(GfMethod: Exact, DualGradient, AdaptiveGradient, ActiveSet);

/// One point contact with friction, in the object frame.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GfContact {
    /// Contact point.
    pub position: [f64; 3],
    /// Inward normal; normalised by the library; zero is `GF_INVALID_ARGUMENT`.
    pub normal: [f64; 3],
    /// First tangent `t1`. All zero: chosen deterministically by the library (the object axis
    /// least aligned with the normal, made orthogonal to it); otherwise Gram-Schmidt'ed against
    /// the normal. `t2 = normal x t1`.
    pub tangent: [f64; 3],
    /// Friction coefficient, `0 < mu <= 1e100`.
    pub friction: f64,
}

/// Contact model integers of `GfContactModel::kind` (read as `uint32_t` and range-checked; new
/// models may be added).
/// cbindgen:prefix-with-name=false
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(clippy::enum_variant_names)]
#[non_exhaustive]
pub enum GfContactKind {
    /// Point contact with friction: 3 components `[fn, ft1, ft2]`.
    GfContactHard = 0,
    /// Soft finger: 4 components `[fn, ft1, ft2, tau]`, `tau` the moment about the inward normal
    /// (needs `torsion`).
    GfContactSoft = 1,
    /// Normal force only: 1 component `[fn]`, `fn >= 0`.
    GfContactFrictionless = 2,
}

c_enum!(GfContactKind: GfContactHard, GfContactSoft, GfContactFrictionless);

/// The force model of one contact (`gf_solver_create_with_models`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GfContactModel {
    /// `GF_CONTACT_*`: 0 hard, 1 soft finger, 2 frictionless.
    pub kind: u32,
    /// Soft fingers only (ignored otherwise): `gamma`, a length, finite and `> 0`: the largest
    /// `|tau|` per unit normal force when there is no tangential force. With the exact cone the
    /// set is `(ft1^2 + ft2^2) / mu^2 + tau^2 / gamma^2 <= fn^2`.
    pub torsion: f64,
}

impl GfContactModel {
    /// The core's model, or `InvalidArgument` for an unknown kind.
    pub(crate) fn to_model(self) -> Result<ContactModel, Error> {
        match GfContactKind::try_from(self.kind) {
            Ok(GfContactKind::GfContactHard) => Ok(ContactModel::Hard),
            Ok(GfContactKind::GfContactSoft) => Ok(ContactModel::Soft { torsion: self.torsion }),
            Ok(GfContactKind::GfContactFrictionless) => Ok(ContactModel::Frictionless),
            Err(k) => invalid(format!(
                "contact model kind {k} (must be 0 hard, 1 soft, 2 frictionless)"
            )),
        }
    }
}

/// Solver options. Start from `gf_options_default()` and change fields.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GfOptions {
    /// `GF_FRICTION_MODEL_*`: 0 outer pyramid (the paper's, default), 1 inner pyramid, 2 exact
    /// Coulomb cone (method exact only).
    pub friction_model: u32,
    /// Pyramid faces `m`, 3..4096. Default 12.
    pub pyramid_faces: u32,
    /// `GF_METHOD_*`: 0 exact (default), 1 dual gradient (the paper's), 2 adaptive gradient (the
    /// paper's iteration with a variable step), 3 active set alone.
    pub method: u32,
    /// `alpha` of the dual gradient; `<= 0` means automatic (`3 / ||R||_2^2`). Default 0.
    pub step_size: f64,
    /// `eps` of the dual gradient's stop test `||lambda' - lambda|| < eps`; a dual-gradient
    /// success guarantees friction-model violations below `eps / alpha`. The adaptive gradient
    /// stops at violations below `eps` and a duality gap below `eps ||f||`. Default 1e-4 (the
    /// paper's). The exact methods stop at round-off level whatever this says.
    pub tolerance: f64,
    /// Iteration limit, >= 1: gradient steps or active-set changes. Default 100000.
    pub max_iterations: u32,
    /// Smallest normal force of every contact, in `[0, 1e100]`. Default 0.
    pub min_normal_force: f64,
    /// Largest normal force of every contact, >= `min_normal_force` and <= 1e100, or `INFINITY`.
    /// Default `INFINITY`.
    pub max_normal_force: f64,
}

/// Figures of one solve.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GfReport {
    /// A `GfStatus` value.
    pub status: u32,
    /// Gradient steps (dual gradient) or active-set changes (exact; 0 when the warm start's
    /// active set was already optimal); on the exact cone, dual Newton steps plus, if that
    /// method handed over, cutting planes and polish steps.
    pub iterations: u32,
    /// `||f||`.
    pub force_norm: f64,
    /// `||G f + w||`.
    pub equilibrium_residual: f64,
    /// Largest violation of the chosen friction model, in force units (0 if inside).
    pub model_violation: f64,
    /// Largest violation of the contacts' exact sets, in force units (0 if inside every one):
    /// `||ft|| - mu fn` (hard), `||(ft1, ft2, mu tau / gamma)|| - mu fn` (soft finger), `-fn`
    /// (frictionless).
    pub cone_violation: f64,
    /// Optimality (KKT) residual of the paper's reduced problem `min ||h||^2 s.t. R h + b <= 0`,
    /// with its multipliers `lambda`: the largest of the stationarity `||2h + R^T lambda||`, the
    /// complementarity `max |lambda_j (R h + b)_j|`, the dual sign `max (-lambda_j)^+` and the
    /// model violation.
    pub kkt_residual: f64,
    /// Constraints with a positive multiplier.
    pub active_constraints: u32,
}

/// Figures of forces checked with `gf_solver_evaluate`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GfEvaluation {
    /// `||f||`.
    pub force_norm: f64,
    /// `||G f + w||`.
    pub equilibrium_residual: f64,
    /// Largest violation of the solver's friction model (0 if inside).
    pub model_violation: f64,
    /// Largest violation of the contacts' exact sets, as `GfReport::cone_violation` (0 if inside).
    pub cone_violation: f64,
}

/// An opaque solver handle. Created by `gf_solver_create*`, released by `gf_solver_destroy`.
///
/// Thread safety: a handle may move between threads but must be used by one thread at a time
/// (every function, including those taking `const GfSolver *`, may update its error message).
/// Distinct handles are fully independent and can be used in parallel.
///
/// Opaque: C sees only pointers to it (it is not `repr(C)` and never passed by value), so its
/// contents are not part of the ABI.
pub struct GfSolver {
    pub(crate) solver: Solver,
    pub(crate) message: Message,
    /// Set by [`inject_panic_for_tests`]: the next call on the handle panics inside its guard.
    #[cfg(feature = "fault-injection")]
    fault: std::cell::Cell<bool>,
}

impl GfSolver {
    pub(crate) fn new(solver: Solver) -> Self {
        GfSolver {
            solver,
            message: Message::new(),
            #[cfg(feature = "fault-injection")]
            fault: std::cell::Cell::new(false),
        }
    }

    /// Panics if a test asked for it: proves the panic boundary on real entry points.
    #[cfg(feature = "fault-injection")]
    pub(crate) fn check_fault(&self) {
        if self.fault.take() {
            panic!("fault injected by a test");
        }
    }
}

/// Test hook (Rust only, not part of the C ABI): the Rust solver behind a handle, for checks
/// that compare the two views.
///
/// # Safety
/// `solver` must be a live handle, not used mutably while the reference lives.
#[doc(hidden)]
pub unsafe fn solver_of<'a>(solver: *const GfSolver) -> &'a Solver {
    // SAFETY: as the caller promises.
    unsafe { &(*solver).solver }
}

/// Test hook (Rust only, not part of the C ABI; only with the `fault-injection` feature, which
/// only this package's tests enable): the next call on `solver` panics inside its panic
/// boundary, right after the handle check, which must turn it into `GF_INTERNAL_ERROR` and keep
/// the handle usable.
///
/// # Safety
/// `solver` must be NULL (a no-op) or a live handle not used by another thread during the call.
#[cfg(feature = "fault-injection")]
#[doc(hidden)]
pub unsafe fn inject_panic_for_tests(solver: *const GfSolver) {
    // SAFETY: as the caller promises.
    if let Some(h) = unsafe { solver.as_ref() } {
        h.fault.set(true);
    }
}

impl From<&GfContact> for Contact {
    fn from(c: &GfContact) -> Self {
        Contact {
            position: c.position,
            normal: c.normal,
            tangent: c.tangent,
            friction: c.friction,
        }
    }
}

impl GfOptions {
    pub(crate) fn from_settings(s: &Settings) -> Self {
        GfOptions {
            friction_model: match s.friction_model {
                FrictionModel::OuterPyramid => GfFrictionModel::OuterPyramid as u32,
                FrictionModel::InnerPyramid => GfFrictionModel::InnerPyramid as u32,
                FrictionModel::ExactCone => GfFrictionModel::ExactCone as u32,
            },
            pyramid_faces: s.pyramid_faces,
            method: match s.method {
                Method::Exact => GfMethod::Exact as u32,
                Method::DualGradient => GfMethod::DualGradient as u32,
                Method::AdaptiveGradient => GfMethod::AdaptiveGradient as u32,
                Method::ActiveSet => GfMethod::ActiveSet as u32,
            },
            step_size: s.step_size,
            tolerance: s.tolerance,
            max_iterations: s.max_iterations,
            min_normal_force: s.min_normal_force,
            max_normal_force: s.max_normal_force,
        }
    }

    /// Validated conversion: enumeration integers are checked, never transmuted.
    pub(crate) fn to_settings(self) -> Result<Settings, Error> {
        let friction_model = match GfFrictionModel::try_from(self.friction_model) {
            Ok(GfFrictionModel::OuterPyramid) => FrictionModel::OuterPyramid,
            Ok(GfFrictionModel::InnerPyramid) => FrictionModel::InnerPyramid,
            Ok(GfFrictionModel::ExactCone) => FrictionModel::ExactCone,
            Err(other) => return out_of_range("friction_model", other, GfFrictionModel::ALL.len()),
        };
        let method = match GfMethod::try_from(self.method) {
            Ok(GfMethod::Exact) => Method::Exact,
            Ok(GfMethod::DualGradient) => Method::DualGradient,
            Ok(GfMethod::AdaptiveGradient) => Method::AdaptiveGradient,
            Ok(GfMethod::ActiveSet) => Method::ActiveSet,
            Err(other) => return out_of_range("method", other, GfMethod::ALL.len()),
        };
        let s = Settings {
            friction_model,
            pyramid_faces: self.pyramid_faces,
            method,
            step_size: self.step_size,
            tolerance: self.tolerance,
            max_iterations: self.max_iterations,
            min_normal_force: self.min_normal_force,
            max_normal_force: self.max_normal_force,
        };
        s.validate()?;
        Ok(s)
    }
}

/// The argument error of an enumeration integer outside `0..count`.
fn out_of_range<T>(field: &str, value: u32, count: usize) -> Result<T, Error> {
    invalid(format!("{field} = {value} (must be 0..={})", count - 1))
}

/// The report of no solve (status `GF_NOT_SOLVED`, all figures zero), for callers that need an
/// initialised value before the first `gf_solver_solve`.
impl Default for GfReport {
    fn default() -> Self {
        GfReport::from(&SolveReport::default())
    }
}

impl From<&SolveReport> for GfReport {
    fn from(r: &SolveReport) -> Self {
        GfReport {
            status: status_of(r.status) as u32,
            iterations: r.iterations,
            force_norm: r.force_norm,
            equilibrium_residual: r.equilibrium_residual,
            model_violation: r.model_violation,
            cone_violation: r.cone_violation,
            kkt_residual: r.kkt_residual,
            active_constraints: r.active_constraints,
        }
    }
}

impl From<&Evaluation> for GfEvaluation {
    fn from(e: &Evaluation) -> Self {
        GfEvaluation {
            force_norm: e.force_norm,
            equilibrium_residual: e.equilibrium_residual,
            model_violation: e.model_violation,
            cone_violation: e.cone_violation,
        }
    }
}

/// The status number of a solve outcome.
pub(crate) fn status_of(s: Status) -> GfStatus {
    use super::Failure;
    match s.result() {
        Ok(()) => GfStatus::GfOk,
        Err(e) => e.status(),
    }
}

/// Largest `num_contacts` a solver accepts.
pub const GF_MAX_CONTACTS: usize = 256;
/// Largest `pyramid_faces` accepted.
pub const GF_MAX_PYRAMID_FACES: u32 = 4096;
/// Inputs above this magnitude are `GF_INVALID_ARGUMENT` (squares of forces must not overflow).
pub const GF_MAX_MAGNITUDE: f64 = 1e100;

/// Norm integers of `gf_solver_epsilon_quality` (read as `uint32_t` and range-checked; new
/// norms may be added): what bounds the contacts' normal forces in the grasp wrench space.
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum GfQuality {
    /// The sum of the normal forces is at most 1 (the hull of the contacts' unit sets).
    L1 = 0,
    /// Each normal force is at most 1 (the Minkowski sum of the contacts' sets).
    Linf = 1,
}

c_enum!(GfQuality: L1, Linf);

#[cfg(test)]
mod tests {
    use super::*;

    // cbindgen only exports literal constants: these must track the core's.
    #[test]
    fn c_constants_equal_core_constants() {
        assert_eq!(GF_MAX_CONTACTS, crate::MAX_CONTACTS);
        assert_eq!(GF_MAX_PYRAMID_FACES, crate::MAX_PYRAMID_FACES);
        assert_eq!(GF_MAX_MAGNITUDE, crate::MAX_MAGNITUDE);
    }

    /// The enumerators of `typedef enum { ... } name;` in the committed header, in order.
    fn header_enumerators(name: &str) -> Vec<(String, u32)> {
        let header = include_str!("../../include/graspforce.h");
        let start = header.find(&format!("enum {name}\n")).expect("enum in the header");
        let body = &header[start..start + header[start..].find("};").unwrap()];
        body.lines()
            .filter(|l| l.trim_start().starts_with("GF_"))
            .filter_map(|l| l.trim().strip_suffix(',').and_then(|e| e.split_once(" = ")))
            .map(|(n, v)| (n.to_string(), v.parse().unwrap()))
            .collect()
    }

    /// `ALL` (hence `TryFrom<u32>`) holds exactly the header's enumerators, whose values are
    /// `0..count`; every other integer is refused.
    fn check_all<T: Copy + Into<u32> + TryFrom<u32, Error = u32> + PartialEq + std::fmt::Debug>(name: &str, all: &[T]) {
        let c = header_enumerators(name);
        assert_eq!(c.len(), all.len(), "{name}: {c:?}");
        for (i, (&v, (enumerator, number))) in all.iter().zip(&c).enumerate() {
            assert_eq!((v.into(), *number), (i as u32, i as u32), "{name}::{enumerator}");
            assert_eq!(T::try_from(i as u32), Ok(v));
        }
        for bad in [all.len() as u32, 99, u32::MAX] {
            assert_eq!(T::try_from(bad), Err(bad), "{name}");
        }
    }

    #[test]
    fn every_c_enumeration_converts_exactly_its_header_values() {
        check_all("GfStatus", GfStatus::ALL);
        check_all("GfFrictionModel", GfFrictionModel::ALL);
        check_all("GfMethod", GfMethod::ALL);
    }

    #[test]
    fn quality_norms_convert_exactly_their_header_values() {
        check_all("GfQuality", GfQuality::ALL);
    }
}
