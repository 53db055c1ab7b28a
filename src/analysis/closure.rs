//! Force closure and the friction it needs, both from one linear program, the squeeze test
//! (docs/design.md §7): with weights `c_i > 0` and `w0 = sum_i c_i G_i n_i` the wrench of
//! normal forces `c_i`, a grasp of rank 6 is force closure iff
//!
//! `T = max tau  s.t.  G f = -tau w0,  f_i in K_i,  sum_i fn_i + tau sum_i c_i = 1`
//!
//! is positive: then `f + tau c n` lies strictly inside every set and `G (f + tau c n) = 0`
//! (and conversely, an interior balanced force minus a small multiple of `c n` is such an `f`).
//! When `T = 0`, the program's equilibrium duals are the certificate. The closure test weighs
//! every contact 1; the friction search weighs each by its last normal force.

use super::lp::{Lp, LpEnd};
use super::{Analysis, ForceClosure, Grasp, Local, Work, combined_forces, equilibrium_duals, numerical};
use crate::error::Error;
use crate::problem::Problem;

/// Squeeze margins `T` at or below this (forces normalised to a unit sum of normal
/// components, equilibrium rows to unit largest entry) count as zero: no squeeze.
const SQUEEZE_TOLERANCE: f64 = 1e-10;
/// Support of a contact's set along a certificate, relative to the certificate's size, above
/// which the certificate is not accepted (round-off of the program's duals stays far below).
const CERTIFICATE_TOLERANCE: f64 = 1e-9;
/// Friction factors below this end the search at 0: the grasp is force closure with a
/// billionth of its friction, which no input is precise enough to tell from none (and the
/// search would approach an infimum 0 without reaching it).
const FRICTION_FLOOR: f64 = 1e-9;
/// The relative distance of tau below its bound `1 / sum_i c_i` within which the squeeze
/// program is optimal without generating more columns (round-off of the bound itself).
const BOUND_GAP: f64 = 1e-14;
/// When round-off spoils the squeeze program at a factor `k` (closure being known above it), the
/// grasp not being force closure at `k (1 - FRICTION_ACCURACY)` makes `k` the answer: the
/// infimum to this relative accuracy.
const FRICTION_ACCURACY: f64 = 1e-9;
/// Dinkelbach steps of [`Analysis::min_friction`] before it gives up.
const FRICTION_STEPS: usize = 100;

/// Which generators each contact contributes to the squeeze program.
#[derive(Clone, Copy, Debug)]
enum Generators {
    /// The friction set with its coefficient multiplied by the factor.
    Scaled(f64),
    /// Tangential forces (and a soft finger's torsion) free, the limit of infinite friction: the
    /// normal and `±` each other component.
    Unlimited,
}

/// The squeeze program's optimum.
struct Squeeze {
    margin: f64,
    /// The program's column of `tau`.
    tau: usize,
}

impl Work {
    /// Builds and solves the squeeze program; with `verdict`, it stops at the first optimum of
    /// the columns held, in phase two, with a margin above [`SQUEEZE_TOLERANCE`] (the margin
    /// then only grows: the verdict is the optimum's, from fewer generated columns).
    fn squeeze(&mut self, grasp: &Grasp, generators: Generators, verdict: bool) -> Result<Option<Squeeze>, Error> {
        let Work {
            lp,
            origin,
            column,
            weights,
            ..
        } = self;
        let n = grasp.num_contacts();
        let mut b = [0.0; 7];
        b[6] = 1.0;
        lp.start(&b);
        let mut push = |lp: &mut Lp, column: &mut [f64], i: usize, e: &Local| {
            grasp.wrench(i, e, column);
            column[6] = e[0];
            if let Some(j) = lp.push(&column[..7], 0.0) {
                origin[j] = (i, *e);
            }
        };
        for i in 0..n {
            match generators {
                Generators::Scaled(k) => grasp.set(i).scaled(k).for_each_edge(|e| push(lp, column, i, e)),
                Generators::Unlimited => {
                    push(lp, column, i, &[1.0, 0.0, 0.0, 0.0]);
                    for k in 1..grasp.set(i).width() {
                        for sign in [1.0, -1.0] {
                            let mut e = [0.0; 4];
                            e[k] = sign;
                            push(lp, column, i, &e);
                        }
                    }
                }
            }
        }
        let mut w0 = [0.0; 6];
        for i in 0..n {
            grasp.wrench(i, &[weights[i]], column);
            for k in 0..6 {
                w0[k] += column[k];
            }
        }
        column[..6].copy_from_slice(&w0);
        column[6] = weights[..n].iter().sum();
        // tau <= 1 / sum c_i (normal forces are not negative), its value when w0 = 0.
        let bound = 1.0 / column[6];
        let tau = lp.push(&column[..7], 1.0).expect("room for tau");
        origin[tau] = (usize::MAX, [0.0; 4]);
        let end = lp.solve(&mut |lp: &mut Lp| {
            // Free tangential forces: every generator is there from the start. At its bound,
            // tau is optimal whatever the generators: with w0 = 0 (normals that balance) the
            // duals of the equilibrium rows are free and a smooth set's generation would not end.
            let Generators::Scaled(k) = generators else { return };
            let margin = lp.value(tau);
            if margin >= (1.0 - BOUND_GAP) * bound || (verdict && lp.feasible() && margin > SQUEEZE_TOLERANCE) {
                return;
            }
            let y = equilibrium_duals(lp);
            for i in 0..n {
                // The column that prices lowest minimises G_i^T D y . e.
                let g = grasp.local_dual(i, &y).map(|x| -x);
                let e = grasp.set(i).scaled(k).best_edge(&g);
                grasp.wrench(i, &e, column);
                column[6] = e[0];
                if lp.push_if_improving(&column[..7], 0.0) {
                    origin[lp.num_columns() - 1] = (i, e);
                }
            }
        });
        match end {
            LpEnd::Optimal => Ok(Some(Squeeze {
                margin: lp.value(tau),
                tau,
            })),
            LpEnd::Infeasible => Ok(None),
            // Round-off can end a degenerate program early (free tangential forces reported
            // unbounded, the pivot limit): a feasible point of positive margin still shows
            // closure, only a vanishing margin needs the optimum.
            _ if lp.feasible() && lp.value(tau) > SQUEEZE_TOLERANCE => Ok(Some(Squeeze {
                margin: lp.value(tau),
                tau,
            })),
            other => Err(numerical(other)),
        }
    }

    /// The largest friction use `max_i friction_use_i(f_i) / fn_i` of the squeeze program's
    /// forces `f + tau c n` (friction sets at their own coefficients); their normal components
    /// become the weights `c` of the next squeeze.
    fn friction_needed(&mut self, grasp: &Grasp, s: &Squeeze) -> f64 {
        let n = grasp.num_contacts();
        combined_forces(&self.lp, &self.origin, &mut self.forces[..n]);
        let tau = self.lp.value(s.tau);
        for (f, c) in self.forces[..n].iter_mut().zip(&self.weights) {
            f[0] += tau * c;
        }
        let mut k: f64 = 0.0;
        let mut largest: f64 = 0.0;
        for (i, f) in self.forces[..n].iter().enumerate() {
            k = k.max(grasp.set(i).friction_use(f) / f[0]);
            largest = largest.max(f[0]);
        }
        for (c, f) in self.weights[..n].iter_mut().zip(&self.forces) {
            *c = f[0] / largest;
        }
        k
    }
}

impl Analysis {
    /// Whether the grasp is force closure, with a certificate when not.
    pub(crate) fn force_closure(&mut self, problem: &Problem) -> Result<ForceClosure, Error> {
        let grasp = Grasp::new(problem, &self.tables);
        self.work.weights.fill(1.0);
        if let Some(u) = problem.left_null_vector() {
            return Ok(ForceClosure {
                closed: false,
                wrench: u,
            });
        }
        match self.work.squeeze(&grasp, Generators::Scaled(1.0), true)? {
            Some(s) if s.margin > SQUEEZE_TOLERANCE => Ok(ForceClosure {
                closed: true,
                wrench: [0.0; 6],
            }),
            _ => {
                let y = equilibrium_duals(&self.work.lp);
                // The certificate, checked with each set's exact support function: no force of
                // contact i has a positive component along -D y.
                let size = crate::linalg::norm(&y);
                for i in 0..grasp.num_contacts() {
                    let g = grasp.local_dual(i, &y).map(|x| -x);
                    if grasp.set(i).support(&g) > CERTIFICATE_TOLERANCE * size {
                        return Err(Error::Numerical);
                    }
                }
                Ok(ForceClosure {
                    closed: false,
                    wrench: grasp.unit_wrench(&y)?,
                })
            }
        }
    }

    /// The infimum of the factors `k` on every friction coefficient that make the grasp force
    /// closure (`+inf` when none does).
    pub(crate) fn min_friction(&mut self, problem: &Problem) -> Result<f64, Error> {
        let grasp = Grasp::new(problem, &self.tables);
        if problem.left_null_vector().is_some() {
            return Ok(f64::INFINITY);
        }
        self.work.weights.fill(1.0);
        let positive = |s: &Option<Squeeze>| matches!(s, Some(s) if s.margin > SQUEEZE_TOLERANCE);
        // A squeeze by normal forces alone: force closure for every k > 0.
        // (A spoilt program here only loses the shortcut: the search below reaches 0 too.)
        if matches!(self.work.squeeze(&grasp, Generators::Scaled(0.0), true), Ok(s) if positive(&s)) {
            return Ok(0.0);
        }
        let start = self.work.squeeze(&grasp, Generators::Unlimited, false)?;
        let Some(s) = start.filter(|s| s.margin > SQUEEZE_TOLERANCE) else {
            return Ok(f64::INFINITY);
        };
        // Dinkelbach's iteration: the forces of a positive squeeze at k use at most
        // k' < k of friction, so the grasp is force closure above k'; it ends at the k where the
        // squeeze vanishes (not force closure at k: the infimum).
        let mut k = self.work.friction_needed(&grasp, &s);
        // Set when round-off spoilt the program at `k`, closure above it being known.
        let mut spoilt = None;
        for _ in 0..FRICTION_STEPS {
            if k < FRICTION_FLOOR {
                return Ok(0.0);
            }
            let s = match self.work.squeeze(&grasp, Generators::Scaled(k), false) {
                // At the infimum the program is degenerate (its margin vanishes), and round-off
                // can spoil it: the verdict just below decides instead.
                Err(Error::Numerical) if spoilt.is_none() => {
                    spoilt = Some(k);
                    k *= 1.0 - FRICTION_ACCURACY;
                    continue;
                }
                s => s?,
            };
            let Some(s) = s.filter(|s| s.margin > SQUEEZE_TOLERANCE) else {
                return Ok(spoilt.unwrap_or(k));
            };
            // Closure just below a spoilt factor: the infimum lies lower, the search goes on.
            spoilt = None;
            let next = self.work.friction_needed(&grasp, &s);
            if next >= k {
                return Ok(k);
            }
            k = next;
        }
        Err(Error::MaxIterations)
    }
}
