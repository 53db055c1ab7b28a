//! The largest holdable multiple of a wrench: one linear program in the contacts' generator
//! weights and the multiple `s` (docs/design.md §7),
//!
//! `max s  s.t.  G f + s d = 0,  f_i in K_i,  fmin_i <= fn_i <= fmax_i`,
//!
//! with a row per finite limit. Unbounded: `+inf`; infeasible: no `s >= 0`.

use super::lp::{Lp, LpEnd};
use super::{Analysis, Grasp, Local, equilibrium_duals, numerical};
use crate::domain::check_magnitude;
use crate::error::{Error, invalid};
use crate::linalg::max;
use crate::problem::Problem;

impl Analysis {
    /// The largest `s >= 0` with `s * direction` holdable, `+inf` when unbounded.
    pub(crate) fn max_wrench(&mut self, problem: &Problem, direction: &[f64; 6]) -> Result<f64, Error> {
        check_magnitude(direction, "direction")?;
        if direction.iter().all(|&x| x == 0.0) {
            return invalid("direction is zero");
        }
        let grasp = Grasp::new(problem, &self.tables);
        let super::Work { lp, column, .. } = &mut self.work;
        let n = grasp.num_contacts();
        // Limit rows, after the six equilibrium rows: contact i's minimum row, then its maximum
        // row, for the limits that bind; right-hand sides divided by the largest limit.
        let mut rows = [[usize::MAX; 2]; crate::MAX_CONTACTS];
        let mut b = [0.0; 6 + 2 * crate::MAX_CONTACTS];
        let mut m = 6;
        let force_scale = (0..n).fold(0.0, |s: f64, i| {
            let (lo, hi) = grasp.limits(i);
            max(s, max(lo, if hi.is_finite() { hi } else { 0.0 }))
        });
        let force_scale = if force_scale > 0.0 { force_scale } else { 1.0 };
        for i in 0..n {
            let (lo, hi) = grasp.limits(i);
            for (slot, (limit, binds)) in [(lo, lo > 0.0), (hi, hi.is_finite())].into_iter().enumerate() {
                if binds {
                    rows[i][slot] = m;
                    b[m] = limit / force_scale;
                    m += 1;
                }
            }
        }
        lp.start(&b[..m]);
        let fill = |column: &mut [f64], i: usize, e: &Local| {
            grasp.wrench(i, e, column);
            column[6..m].fill(0.0);
            for r in rows[i] {
                if r != usize::MAX {
                    column[r] = e[0];
                }
            }
        };
        for i in 0..n {
            grasp.set(i).for_each_edge(|e| {
                fill(column, i, e);
                lp.push(&column[..m], 0.0);
            });
            for (slot, sign) in [(0, -1.0), (1, 1.0)] {
                if rows[i][slot] != usize::MAX {
                    column[..m].fill(0.0);
                    column[rows[i][slot]] = sign;
                    lp.push(&column[..m], 0.0);
                }
            }
        }
        // s's column: the direction, rows scaled, normalised to unit largest entry.
        let mut d = [0.0; 6];
        for k in 0..6 {
            d[k] = direction[k] * grasp.row_scale[k];
        }
        let d_scale = d.iter().fold(0.0, |s: f64, x| max(s, x.abs()));
        column[..m].fill(0.0);
        for k in 0..6 {
            column[k] = d[k] / d_scale;
        }
        let s = lp.push(&column[..m], 1.0).expect("room for s");
        let end = lp.solve(&mut |lp: &mut Lp| {
            let y = equilibrium_duals(lp);
            for i in 0..n {
                let g = grasp.local_dual(i, &y).map(|x| -x);
                let e = grasp.set(i).best_edge(&g);
                fill(column, i, &e);
                lp.push_if_improving(&column[..m], 0.0);
            }
        });
        match end {
            LpEnd::Optimal => Ok(lp.value(s) * force_scale / d_scale),
            LpEnd::Unbounded => Ok(f64::INFINITY),
            LpEnd::Infeasible => Err(Error::Infeasible(
                "no multiple s >= 0 of the direction can be held within the normal-force limits",
            )),
            other => Err(numerical(other)),
        }
    }
}
