//! The largest holdable multiple of a wrench: one linear program in the contacts' generator
//! weights and the multiple `s` (docs/design.md §7),
//!
//! `max s  s.t.  G f + s d = 0,  f_i in K_i,  fmin_i <= fn_i <= fmax_i`,
//!
//! with a row per finite limit. Unbounded: `+inf`; infeasible: no `s >= 0`.
//!
//! Without minima, `f = 0, s = 0` is feasible: the maxima's slacks start basic and the program
//! needs no phase one. On a smooth set (the exact cone, elliptic soft fingers) column generation
//! alone approaches the optimum linearly (each new edge halves the angle between the two that
//! bracket a contact's optimal ray), and at a degenerate optimum (a symmetric pinch at its
//! limits) its duals wander over a face of optimal duals after its forces are optimal. So near
//! the optimum the generation's forces are polished by Newton's method on the dual (`polish.rs`),
//! and the generation stops once the Lagrangian bound at the best duals so far,
//! `s <= sum_i (fmax_i max(0, sigma_i(y)) + fmin_i min(0, sigma_i(y)))` for `d . y = 1`,
//! `sigma_i(y) = max_{e in K_i, e_n = 1} -(D G_i e) . y`, is within [`CERTIFIED_GAP`] of the best
//! value held by forces in their sets (the program's, or the polished forces'); its next columns
//! are priced at the polished duals, which lie near the optimum's once the forces do.

use super::lp::{Lp, LpEnd};
use super::polish::Dual;
use super::{Analysis, Grasp, Local, combined_forces, equilibrium_duals, numerical};
use crate::domain::check_magnitude;
use crate::error::{Error, invalid};
use crate::linalg::{dot, max};
use crate::problem::Problem;

/// Relative gap of the Lagrangian bound below which the generation's forces are polished.
const POLISH_GAP: f64 = 0.05;
/// Relative gap of the Lagrangian bound at which a smooth set's generation stops.
const CERTIFIED_GAP: f64 = 1e-12;

/// The program's rows and how a contact's generator becomes a column.
struct Rows<'a> {
    grasp: &'a Grasp<'a>,
    /// Each contact's minimum and maximum row (`usize::MAX`: the limit does not bind).
    limit_rows: &'a [[usize; 2]],
    /// Number of rows.
    m: usize,
    force_scale: f64,
    /// `s`'s column: the direction, rows scaled, normalised to unit largest entry.
    d: [f64; 6],
    /// The scaled direction's largest entry.
    d_scale: f64,
}

impl<'a> Rows<'a> {
    /// Limit rows after the six equilibrium rows: contact `i`'s minimum row, then its maximum
    /// row, for the limits that bind (into `limit_rows`); the right-hand sides into `b`: zero
    /// for equilibrium, the limits divided by the largest.
    fn new(grasp: &'a Grasp<'a>, direction: &[f64; 6], limit_rows: &'a mut [[usize; 2]], b: &mut [f64]) -> Self {
        let n = grasp.num_contacts();
        let force_scale = (0..n).fold(0.0, |s: f64, i| {
            let (lo, hi) = grasp.limits(i);
            max(s, max(lo, if hi.is_finite() { hi } else { 0.0 }))
        });
        let d: [f64; 6] = std::array::from_fn(|k| direction[k] * grasp.row_scale[k]);
        let d_scale = d.iter().fold(0.0, |s: f64, x| max(s, x.abs()));
        let force_scale = if force_scale > 0.0 { force_scale } else { 1.0 };
        let mut m = 6;
        b[..6].fill(0.0);
        for (i, slots) in limit_rows[..n].iter_mut().enumerate() {
            let (lo, hi) = grasp.limits(i);
            for (slot, (limit, binds)) in [(lo, lo > 0.0), (hi, hi.is_finite())].into_iter().enumerate() {
                slots[slot] = if binds { m } else { usize::MAX };
                if binds {
                    b[m] = limit / force_scale;
                    m += 1;
                }
            }
        }
        Rows {
            grasp,
            limit_rows,
            m,
            force_scale,
            d: d.map(|x| x / d_scale),
            d_scale,
        }
    }

    /// Contact `i`'s limits in the program's units.
    fn scaled_limits(&self, i: usize) -> (f64, f64) {
        let (lo, hi) = self.grasp.limits(i);
        (lo / self.force_scale, hi / self.force_scale)
    }

    /// Contact `i`'s column of the local force `e`, into `column[..m]`.
    fn fill(&self, column: &mut [f64], i: usize, e: &Local) {
        self.grasp.wrench(i, e, column);
        column[6..self.m].fill(0.0);
        for r in self.limit_rows[i] {
            if r != usize::MAX {
                column[r] = e[0];
            }
        }
    }

    /// Contact `i`'s best generator for equilibrium duals `y`, with `sigma_i(y)`.
    fn best(&self, y: &[f64; 6], i: usize) -> (Local, f64) {
        let g = self.grasp.local_dual(i, y).map(|x| -x);
        let set = self.grasp.set(i);
        let e = set.best_edge(&g);
        (e, dot(&g, &e))
    }

    /// The Lagrangian bound on the program's value at equilibrium duals `y` (`+inf` when `y`
    /// does not price `s`, or a contact without a maximum would still improve).
    fn bound(&self, y: &[f64; 6]) -> f64 {
        let scale = dot(&self.d, y);
        if scale.is_nan() || scale <= 0.0 {
            return f64::INFINITY;
        }
        let mut bound = 0.0;
        for i in 0..self.grasp.num_contacts() {
            let (_, sigma) = self.best(y, i);
            let (lo, hi) = self.scaled_limits(i);
            bound += if sigma > 0.0 { hi * sigma } else { lo * sigma };
        }
        if bound.is_nan() { f64::INFINITY } else { bound / scale }
    }
}

impl Analysis {
    /// The largest `s >= 0` with `s * direction` holdable, `+inf` when unbounded.
    pub(crate) fn max_wrench(&mut self, problem: &Problem, direction: &[f64; 6]) -> Result<f64, Error> {
        check_magnitude(direction, "direction")?;
        if direction.iter().all(|&x| x == 0.0) {
            return invalid("direction is zero");
        }
        let grasp = Grasp::new(problem, &self.tables);
        let super::Work {
            lp,
            column,
            origin,
            forces,
            parts,
            limit_rows,
            ..
        } = &mut self.work;
        let n = grasp.num_contacts();
        let rows = Rows::new(&grasp, direction, limit_rows, column);
        let m = rows.m;
        lp.start(&column[..m]);
        let mut push = |lp: &mut Lp, column: &[f64], owner: usize, e: Local| {
            let j = lp.push(&column[..m], 0.0);
            if let Some(j) = j {
                origin[j] = (owner, e);
            }
            j
        };
        for i in 0..n {
            grasp.set(i).for_each_edge(|e| {
                rows.fill(column, i, e);
                push(lp, column, i, *e);
            });
            for (slot, sign) in [(0, -1.0), (1, 1.0)] {
                let r = rows.limit_rows[i][slot];
                if r != usize::MAX {
                    column[..m].fill(0.0);
                    column[r] = sign;
                    if let Some(j) = push(lp, column, usize::MAX, [0.0; 4])
                        && slot == 1
                    {
                        // s = 0 without forces is feasible, the maxima's slacks at their limits.
                        lp.make_basic(j);
                    }
                }
            }
        }
        column[..m].fill(0.0);
        column[..6].copy_from_slice(&rows.d);
        let s = lp.push(&column[..m], 1.0).expect("room for s");
        origin[s] = (usize::MAX, [0.0; 4]);
        let smooth = (0..n).any(|i| grasp.set(i).generators() == usize::MAX);
        // The bounds on the optimum so far, and the lower one once they meet.
        let (mut lower, mut best) = (0.0f64, f64::INFINITY);
        let mut certified = None;
        let mut polish_gap = POLISH_GAP;
        let end = lp.solve(&mut |lp: &mut Lp| {
            let y = equilibrium_duals(lp);
            // The duals the next columns are priced at, besides the program's own.
            let mut target = y;
            let polishing = smooth && lp.feasible();
            if polishing {
                combined_forces(lp, origin, &mut forces[..n]);
                let limits = |i: usize| rows.scaled_limits(i);
                let dual = Dual {
                    grasp: &grasp,
                    d: &rows.d,
                    limits: &limits,
                };
                best = best.min(rows.bound(&y));
                lower = lower.max(lp.value(s));
                // The program's units are of order one: gaps are relative above 1, absolute
                // below (an optimum of 0 is certified too).
                let scale = lower.max(1.0);
                // Far from the optimum the forces rarely show its structure; after a failed
                // polish, the generation first closes the gap tenfold.
                let attempt = best - lower <= polish_gap * scale;
                let polished = attempt
                    .then(|| dual.solve(&forces[..n], &y, lp.value(s), &mut parts[..n]))
                    .flatten();
                if attempt && polished.as_ref().is_none_or(|p| p.value.is_none()) {
                    polish_gap = 0.1 * (best - lower) / scale;
                }
                if let Some(p) = &polished {
                    target = p.y;
                    best = best.min(rows.bound(&target));
                    if let Some(value) = p.value {
                        lower = lower.max(value);
                    }
                }
                if best - lower <= CERTIFIED_GAP * scale {
                    certified = Some(lower);
                    return;
                }
            }
            for i in 0..n {
                let through = polishing.then(|| grasp.set(i).edge_through(&forces[i])).flatten();
                let also = (target != y).then(|| rows.best(&y, i).0);
                for e in [Some(rows.best(&target, i).0), through, also].into_iter().flatten() {
                    rows.fill(column, i, &e);
                    if lp.push_if_improving(&column[..m], 0.0) {
                        origin[lp.num_columns() - 1] = (i, e);
                    }
                }
            }
        });
        match end {
            LpEnd::Optimal => Ok(certified.unwrap_or(lp.value(s)) * rows.force_scale / rows.d_scale),
            LpEnd::Unbounded => Ok(f64::INFINITY),
            LpEnd::Infeasible => Err(Error::Infeasible(
                "no multiple s >= 0 of the direction can be held within the normal-force limits",
            )),
            other => Err(numerical(other)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::contact::{Contact, ContactModel};
    use crate::settings::{FrictionModel, Settings};

    /// Opposed soft fingers at `x = -1, 1` (first tangents `y`), `mu = 0.6`, torsion `0.05`,
    /// normal forces at most 2, on the elliptic model: `max_wrench` along `y` or `z` is both
    /// fingers' full friction `2 mu fmax = 2.4`, a degenerate optimum (the moment rows' duals
    /// are free).
    fn pinch() -> (Problem, Analysis) {
        let settings = Settings {
            friction_model: FrictionModel::ExactCone,
            ..Settings::default()
        };
        let models = [ContactModel::Soft { torsion: 0.05 }; 2];
        let mut p = Problem::new(&models, &settings);
        let contacts =
            [([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]), ([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0])].map(|(position, normal)| {
                Contact {
                    position,
                    normal,
                    tangent: [0.0, 1.0, 0.0],
                    friction: 0.6,
                }
            });
        p.set_contacts(2, |i| contacts[i]).unwrap();
        p.set_normal_limits(&[0.0; 2], &[2.0; 2]).unwrap();
        let a = Analysis::new(&p, FrictionModel::ExactCone);
        (p, a)
    }

    #[test]
    fn the_lagrangian_bound_holds_at_any_duals_and_meets_the_optimum() {
        let (p, mut a) = pinch();
        let mut seed = 0x0062_6f75_6e64_u64;
        let mut uniform = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for direction in [[0.0, 1.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0, 0.0, 0.0]] {
            let s = a.max_wrench(&p, &direction).unwrap();
            assert!((s - 2.4).abs() <= 1e-12 * 2.4, "{s}");
            let grasp = Grasp::new(&p, &a.tables);
            let (mut limit_rows, mut b) = ([[0; 2]; 2], [0.0; 10]);
            let rows = Rows::new(&grasp, &direction, &mut limit_rows, &mut b);
            let unscale = rows.force_scale / rows.d_scale;
            let mut tight = f64::INFINITY;
            for _ in 0..2000 {
                let y: [f64; 6] = std::array::from_fn(|_| uniform());
                let bound = rows.bound(&y) * unscale;
                assert!(bound >= s * (1.0 - 1e-12), "{direction:?} {y:?}: {bound} < {s}");
                tight = tight.min(bound);
            }
            // Random duals bound from above only; the polished ones meet the optimum.
            assert!(tight > s * (1.0 + 1e-3), "{tight}");
        }
    }

    #[test]
    fn newton_on_the_dual_certifies_a_degenerate_optimum_from_its_forces() {
        let (p, a) = pinch();
        let grasp = Grasp::new(&p, &a.tables);
        let direction = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0];
        let (mut limit_rows, mut b) = ([[0; 2]; 2], [0.0; 10]);
        let rows = Rows::new(&grasp, &direction, &mut limit_rows, &mut b);
        let unscale = rows.force_scale / rows.d_scale;
        // The optimal forces at unit maximum (each finger's friction along its second tangent,
        // -z and z), and duals off the face of optimal ones (where the squeeze's `y_x` and the
        // moment's `y_my` are free) by 0.01 in each other direction, as a generation's duals
        // near the optimum are: their bound does not certify.
        let mu = 0.6;
        let forces = [[1.0, 0.0, -mu, 0.0], [1.0, 0.0, mu, 0.0]];
        let y0 = [0.05, 0.01, 1.0 / rows.d[2], 0.01, 0.3, -0.01];
        assert!(rows.bound(&y0) * unscale > 2.4 * (1.0 + 1e-6));
        let limits = |i: usize| rows.scaled_limits(i);
        let dual = Dual {
            grasp: &grasp,
            d: &rows.d,
            limits: &limits,
        };
        let mut parts = [super::super::polish::Part::default(); 2];
        let polished = dual.solve(&forces, &y0, 2.0 * mu, &mut parts).expect("a polished dual");
        let value = polished.value.expect("forces in their sets") * unscale;
        assert!((value - 2.4).abs() <= 1e-12 * 2.4, "{value}");
        let bound = rows.bound(&polished.y) * unscale;
        assert!(
            bound >= value * (1.0 - 1e-14) && bound - value <= CERTIFIED_GAP * value,
            "{bound} {value}"
        );
    }
}
