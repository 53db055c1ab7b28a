//! The solution methods, and the one place that decides which of them run for a solver's
//! settings and in what order ([`Methods`]). Each method works on the [`Problem`] and hands back
//! an [`Outcome`]; the KKT residual they report has one convention ([`kkt`]).

pub(crate) mod active_set;
pub(crate) mod cone_dual;
pub(crate) mod cone_polish;
pub(crate) mod dual_gradient;
pub(crate) mod exact_cone;
pub(crate) mod kkt;
pub(crate) mod outcome;
pub(crate) mod pyramid_dual;
pub(crate) mod stays_put;
pub(crate) mod warm_map;

pub(crate) use outcome::Outcome;

use crate::problem::Problem;
use crate::report::Status;
use crate::settings::{FrictionModel, Method, Settings};
use active_set::ActiveSet;
use dual_gradient::DualGradient;
use exact_cone::ExactCone;
use pyramid_dual::{DUAL_MIN_CONTACTS, ExactPyramids};

/// Friction-model tolerance of the exact methods' acceptance test, relative to `||f||`. The
/// methods themselves stop at `1e-13` (pyramids) and `1e-12` (the cone); this is the guarantee
/// behind every [`Status::Optimal`].
pub const EXACT_ACCEPTANCE: f64 = 1e-9;

/// The methods a solver runs, chosen once from its settings, with their state (kept between
/// solves for warm starts).
#[derive(Clone, Debug)]
pub(crate) enum Methods {
    /// Pyramids, method exact with fewer than [`DUAL_MIN_CONTACTS`] contacts, or method active
    /// set: the dual active-set method. (Every variant's
    /// state is boxed: the dispatcher stays one pointer, whichever methods a solver runs.)
    ActiveSet(Box<ActiveSet>),
    /// The exact cone: its dual Newton method, then cutting planes with a Newton polish.
    ExactCone(Box<ExactCone>),
    /// The paper's dual gradient, with an active-set method of its own that only certifies
    /// infeasibility, always from a cold start (so the check depends on nothing but the problem).
    DualGradient(Box<Gradient>),
    /// The exact cone by the active-set method alone: cutting planes with the Newton polish,
    /// without the dual Newton method first.
    CuttingPlanes(Box<ExactCone>),
    /// Pyramids with at least [`DUAL_MIN_CONTACTS`] contacts (of any models), method exact: the
    /// dual Newton method, then the active set where it stalls.
    PyramidDual(Box<ExactPyramids>),
}

/// The paper's dual gradient (constant or adaptive step) with its certificate of infeasibility.
#[derive(Clone, Debug)]
pub(crate) struct Gradient {
    gradient: DualGradient,
    certificate: ActiveSet,
    /// The certificate's forces, which the gradient's solve does not use.
    scratch: Vec<f64>,
    /// The variable step of the paper's future work instead of its constant one.
    adaptive: bool,
}

impl Methods {
    /// The methods for the problem's contacts and these (validated) settings, all their buffers
    /// allocated.
    pub(crate) fn new(p: &Problem, settings: &Settings) -> Self {
        let (layout, cols) = (p.layout(), p.layout().num_forces());
        let cone = settings.friction_model == FrictionModel::ExactCone;
        match settings.method {
            Method::DualGradient | Method::AdaptiveGradient => Methods::DualGradient(Box::new(Gradient {
                gradient: DualGradient::new(p),
                certificate: ActiveSet::new(cols),
                scratch: vec![0.0; cols],
                adaptive: settings.method == Method::AdaptiveGradient,
            })),
            Method::Exact if cone => Methods::ExactCone(Box::new(ExactCone::new(layout))),
            Method::ActiveSet if cone => Methods::CuttingPlanes(Box::new(ExactCone::new(layout))),
            // Below `DUAL_MIN_CONTACTS` contacts the active set alone costs less.
            Method::Exact if p.num_contacts() >= DUAL_MIN_CONTACTS => {
                Methods::PyramidDual(Box::new(ExactPyramids::new(layout)))
            }
            Method::Exact | Method::ActiveSet => Methods::ActiveSet(Box::new(ActiveSet::new(cols))),
        }
    }

    /// The grasp or the limits are about to change: the dual Newton methods keep what carries
    /// their start over.
    pub(crate) fn before_geometry_change(&mut self, p: &Problem) {
        match self {
            Methods::ExactCone(c) | Methods::CuttingPlanes(c) => c.before_change(p),
            Methods::PyramidDual(d) => d.before_change(p),
            Methods::ActiveSet(_) | Methods::DualGradient(_) => {}
        }
    }

    /// The grasp or the limits changed: keep the warm starts' labels, refactor before the next
    /// solve (and the dual gradient's step follows the new grasp).
    pub(crate) fn geometry_changed(&mut self, p: &mut Problem) {
        match self {
            Methods::ActiveSet(a) => a.invalidate(),
            Methods::ExactCone(c) | Methods::CuttingPlanes(c) => c.invalidate(),
            Methods::PyramidDual(d) => d.invalidate(),
            Methods::DualGradient(g) => {
                p.update_null();
                g.gradient.update(p)
            }
        }
    }

    /// Forget the warm starts: the next solve starts from `lambda = 0` (`f = f_p`).
    pub(crate) fn reset(&mut self) {
        match self {
            Methods::ActiveSet(a) => a.reset(),
            Methods::ExactCone(c) | Methods::CuttingPlanes(c) => c.reset(),
            Methods::PyramidDual(d) => d.reset(),
            Methods::DualGradient(g) => g.gradient.reset(),
        }
    }

    /// Solves for the problem's wrench into `f`. A wrench outside the range of the grasp matrix
    /// is infeasible before any method runs (its forces are `f_p`).
    // Inlined into the solver's `solve`, its one caller, as the dispatch it is.
    #[inline(always)]
    pub(crate) fn solve(&mut self, p: &mut Problem, f: &mut [f64], settings: &Settings) -> Outcome {
        if !p.wrench_in_range() {
            p.update_particular();
            f.copy_from_slice(p.fp());
            return Outcome::verdict(Status::Infeasible(
                "the wrench is outside the range of the grasp matrix",
            ));
        }
        let limit = settings.max_iterations;
        match self {
            Methods::ActiveSet(a) => a.solve(p, f, limit),
            Methods::ExactCone(c) => c.solve(p, f, limit),
            Methods::CuttingPlanes(c) => c.solve_without_dual(p, f, limit),
            Methods::PyramidDual(d) => d.solve(p, f, limit),
            Methods::DualGradient(g) => {
                let Gradient {
                    gradient,
                    certificate,
                    scratch,
                    adaptive,
                } = &mut **g;
                p.update_null();
                let certify = |p: &mut Problem| {
                    certificate.reset();
                    match certificate.solve(p, scratch, limit).status {
                        Status::Infeasible(why) => Some(why),
                        _ => None,
                    }
                };
                if *adaptive {
                    gradient.solve_adaptive(p, f, settings, certify)
                } else {
                    gradient.solve(p, f, settings, certify)
                }
            }
        }
    }

    /// Largest friction-model violation a successful solve may leave, in force units: exact
    /// methods [`EXACT_ACCEPTANCE`] `* ||f||`; the dual gradient `eps / alpha`, which the paper's
    /// stop test implies (a violated row `j` moves its multiplier by
    /// `alpha * violation_j <= ||lambda' - lambda||`); the adaptive gradient `eps`, its stop test.
    pub(crate) fn model_tolerance(&self, settings: &Settings, force_norm: f64) -> f64 {
        match self {
            Methods::DualGradient(g) if g.adaptive => settings.tolerance,
            Methods::DualGradient(g) => settings.tolerance / g.gradient.step(settings),
            _ => EXACT_ACCEPTANCE * force_norm,
        }
    }
}
