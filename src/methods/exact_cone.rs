//! The exact cone's strategy: the dual Newton method first ([`ConeDual`]: a handful of `O(n)`
//! steps on at most 6 multipliers); where it does not converge (infeasible wrenches, degenerate
//! grasps), the active-set method with the cone's tangent planes as its constraints (cutting
//! planes, which end at the optimum or with a Farkas certificate), polished by Newton's method
//! on the KKT system once the planes have found which contacts sit on their cones
//! ([`ConePolish`]), and polished again after a failed attempt once the planes have cut the
//! violation further.

use super::active_set::{ActiveSet, Iterate};
use super::cone_dual::ConeDual;
use super::cone_polish::ConePolish;
use super::outcome::Outcome;
use crate::geometry::layout::Layout;
use crate::problem::Problem;

/// The cutting planes stop when no tangent plane is violated by more than this fraction of
/// `||f||`, and the polish stops at the same level, so both paths end equally close to the cone.
/// A violation `v` leaves neighbouring planes `sqrt(8 v / mu)` apart in angle, so this keeps the
/// active normals well conditioned (`~1e5`) while staying far below the acceptance tolerance.
const TERMINATION: f64 = 1e-12;

/// Below this violation (relative to `||f||`) the cutting planes have found which contacts sit on
/// their cones (above it they often have not), and the polish takes over.
const HANDOFF: f64 = 1e-3;

/// A failed polish (a start outside Newton's region, or the wrong contacts on their cones) is
/// tried again once the planes have cut the violation by this factor, at most this many times.
const POLISH_RETRY: f64 = 1e-1;
const POLISH_ATTEMPTS: u32 = 5;

/// The three methods' state, kept between solves for warm starts.
#[derive(Clone, Debug)]
pub(crate) struct ExactCone {
    dual: ConeDual,
    planes: ActiveSet,
    polish: ConePolish,
}

impl ExactCone {
    pub(crate) fn new(layout: &Layout) -> Self {
        ExactCone {
            dual: ConeDual::new(layout),
            planes: ActiveSet::new(layout.num_forces()),
            polish: ConePolish::new(layout),
        }
    }

    /// Forget the warm starts.
    pub(crate) fn reset(&mut self) {
        self.dual.reset();
        self.planes.reset();
    }

    /// The geometry changed: the planes refactor before their next solve (the dual method's
    /// multipliers stay a valid start).
    pub(crate) fn invalidate(&mut self) {
        self.planes.invalidate();
    }

    pub(crate) fn solve(&mut self, p: &mut Problem, f: &mut [f64], max_iterations: u32) -> Outcome {
        p.update_particular();
        let mut iterations = match self.dual.solve(p, max_iterations) {
            Ok(optimum) => {
                f.copy_from_slice(self.dual.forces());
                return optimum.outcome(0);
            }
            Err(spent) => spent,
        };
        self.planes.start(p, f, &mut iterations, max_iterations);
        let (mut handoff, mut attempts) = (HANDOFF, POLISH_ATTEMPTS);
        let polish = &mut self.polish;
        let p = &*p;
        let look = |it: Iterate<'_>, iterations: &mut u32| {
            let (worst, size) = (it.scan.worst.value, it.scan.force_norm);
            if attempts == 0 || worst > handoff * size {
                return None;
            }
            attempts -= 1;
            let budget = max_iterations.saturating_sub(*iterations);
            match polish.polish(p, it.active, it.multipliers, it.forces, budget, TERMINATION) {
                Ok(optimum) => {
                    it.forces.copy_from_slice(polish.forces());
                    Some(optimum.outcome(*iterations))
                }
                Err(spent) => {
                    *iterations += spent;
                    handoff = worst / size * POLISH_RETRY;
                    None
                }
            }
        };
        self.planes
            .run(p, f, TERMINATION, &mut iterations, max_iterations, look)
    }
}
