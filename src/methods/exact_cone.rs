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

    /// The grasp is about to change (see [`ConeDual::before_change`]).
    pub(crate) fn before_change(&mut self, p: &Problem) {
        self.dual.before_change(p);
    }

    /// The geometry changed: the planes refactor before their next solve, the dual method
    /// carries its start over to the new rows.
    pub(crate) fn invalidate(&mut self) {
        self.planes.invalidate();
        self.dual.invalidate();
    }

    pub(crate) fn solve(&mut self, p: &mut Problem, f: &mut [f64], max_iterations: u32) -> Outcome {
        p.update_particular();
        let iterations = match self.dual.solve(p, max_iterations) {
            Ok(optimum) => {
                f.copy_from_slice(self.dual.forces());
                return optimum.outcome(0);
            }
            Err(spent) => spent,
        };
        self.planes_then_polish(p, f, iterations, max_iterations)
    }

    /// The cutting planes with their polish alone, as [`crate::Method::ActiveSet`] asks.
    pub(crate) fn solve_without_dual(&mut self, p: &mut Problem, f: &mut [f64], max_iterations: u32) -> Outcome {
        p.update_particular();
        self.planes_then_polish(p, f, 0, max_iterations)
    }

    /// The fallback, after `iterations` spent by the dual method: the cutting planes from their
    /// warm start, handing over to the polish once they are within [`HANDOFF`] of the cone, and
    /// again after each failed polish once they have cut the violation by [`POLISH_RETRY`].
    fn planes_then_polish(
        &mut self,
        p: &mut Problem,
        f: &mut [f64],
        mut iterations: u32,
        max_iterations: u32,
    ) -> Outcome {
        p.update_null();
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

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::methods::cone_dual::tests::paper_cone;
    use crate::report::Status;

    /// The Euclidean distance between two force vectors.
    pub(crate) fn distance(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
    }

    /// The fallback ends where the dual method ends, and the polish is what ends it: the planes
    /// alone (the same active set, no look) reach the same optimum only in more steps, and the
    /// polished forces are the dual method's to 1e-9 with a KKT residual at round-off.
    #[test]
    fn the_polish_finishes_the_cutting_planes_at_the_dual_methods_optimum() {
        let (ex1, ex2) = ([0.0, 0.0, -1.0, 0.0, 0.0, 0.0], [1.0, -2.0, 5.0, -4.0, 1.0, 2.0]);
        for (w, min, max) in [(ex1, 0.0, f64::INFINITY), (ex2, 0.0, f64::INFINITY), (ex1, 0.5, 9.0)] {
            let mut p = paper_cone(&w, min, max);
            let mut cone = ExactCone::new(p.layout());
            let dual = cone.dual.solve(&p, 100).expect("the dual method converges here");
            let want = cone.dual.forces().to_vec();
            let size = dual.scan.force_norm;

            let mut f = vec![0.0; 9];
            let polished = cone.planes_then_polish(&mut p, &mut f, 0, 100_000);
            assert_eq!(polished.status, Status::Optimal, "{w:?}");
            assert!(distance(&f, &want) <= 1e-9 * size, "{w:?}: {f:?} vs {want:?}");
            assert!(polished.kkt <= 1e-11 * size, "{w:?}: {polished:?}");

            let mut planes = ActiveSet::new(9);
            let (mut g, mut iterations) = (vec![0.0; 9], 0);
            planes.start(&mut p, &mut g, &mut iterations, 100_000);
            let alone = planes.run(&p, &mut g, TERMINATION, &mut iterations, 100_000, |_, _| None);
            assert_eq!(alone.status, Status::Optimal, "{w:?}");
            assert!(distance(&g, &want) <= 1e-6 * size, "{w:?}: {g:?} vs {want:?}");
            assert!(
                polished.iterations < alone.iterations,
                "{w:?}: the polish ends the planes early ({} vs {})",
                polished.iterations,
                alone.iterations
            );
        }
    }
}
