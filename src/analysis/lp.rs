//! A small dense revised simplex for `max c . x` subject to `A x = b`, `x >= 0`, in buffers sized
//! once: the grasp analyses are linear programs of a few rows (six equilibrium rows, a
//! normalisation row, the normal-force limits) over the contacts' edge generators as columns.
//!
//! Two phases (artificial variables, then the costs), Dantzig's entering rule with Bland's rule
//! after a run of degenerate pivots (the analyses' right-hand sides are mostly zero, so
//! degenerate pivots are the rule, and Bland's rule cannot cycle), and columns added while it
//! runs: a smooth set (the exact cone) has infinitely many generators, and a caller's `generate`
//! hook adds, at each optimum of the columns so far, the generators that price out best at the
//! current duals (column generation: the optimum over all generators is reached when none
//! improves).

/// Basis labels at and above this are artificial variables: `ARTIFICIAL + r` is row `r`'s.
const ARTIFICIAL: usize = usize::MAX / 2;
/// Reduced costs above this (the costs are of order one) let a column enter.
const PRICE_TOLERANCE: f64 = 1e-13;
/// Reduced costs above this let the generation hook add a column: above the entering
/// tolerance, so that every column added enters.
const GENERATION_TOLERANCE: f64 = 1e-12;
/// Pivot elements at or below this in magnitude are treated as zero (columns and right-hand
/// sides are scaled to order one by the callers).
const PIVOT_TOLERANCE: f64 = 1e-11;
/// Artificial variables left above this after phase one make the program infeasible.
const FEASIBILITY_TOLERANCE: f64 = 1e-10;
/// Degenerate pivots in a row after which Bland's rule replaces Dantzig's.
const BLAND_AFTER: usize = 12;

/// How a linear program ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LpEnd {
    /// Optimal over every column the hook would add.
    Optimal,
    /// No `x >= 0` satisfies `A x = b`: the phase-one duals are a Farkas certificate.
    Infeasible,
    /// The objective grows without bound along a ray of the columns held.
    Unbounded,
    /// The pivot limit or the column capacity was reached first (round-off on a degenerate
    /// program, or a smooth set needing more generators than the capacity).
    Stalled,
}

/// Rows every column holds densely (the equilibrium rows); below them a column has at most
/// [`SPARSE`] nonzeros (a generator's normalisation or limit rows, a slack's one entry), so that
/// the columns take `O(capacity_columns)` memory whatever the number of rows.
const DENSE: usize = 6;
const SPARSE: usize = 2;

/// One column of `A`, rows multiplied by their `sign`.
#[derive(Clone, Copy, Debug)]
struct Column {
    dense: [f64; DENSE],
    /// `(row, value)` below the dense rows; `row == usize::MAX`: unused.
    sparse: [(usize, f64); SPARSE],
}

impl Column {
    /// `v . column` for a vector over the rows.
    fn dot(&self, v: &[f64]) -> f64 {
        let mut s: f64 = self.dense.iter().zip(v).map(|(a, b)| a * b).sum();
        for &(r, a) in &self.sparse {
            if r != usize::MAX {
                s += a * v[r];
            }
        }
        s
    }
}

/// The program and its basis, in buffers of `capacity_rows x capacity_columns`.
#[derive(Clone, Debug)]
pub(crate) struct Lp {
    capacity_rows: usize,
    capacity_columns: usize,
    rows: usize,
    columns: usize,
    a: Vec<Column>,
    cost: Vec<f64>,
    /// `+1` or `-1` per row, making the right-hand side nonnegative.
    sign: Vec<f64>,
    /// Basic variable of each row: a column index or `ARTIFICIAL + row`.
    basis: Vec<usize>,
    /// Row of each basic column, `usize::MAX` for a nonbasic one.
    row_of: Vec<usize>,
    /// `B^{-1}`, row-major with leading dimension `capacity_rows`.
    binv: Vec<f64>,
    xb: Vec<f64>,
    pi: Vec<f64>,
    alpha: Vec<f64>,
    phase_one: bool,
    /// Whether the hook tried to add a column beyond the capacity.
    full: bool,
}

impl Lp {
    /// Buffers for programs of up to `rows` rows and `columns` columns.
    pub(crate) fn new(rows: usize, columns: usize) -> Self {
        Lp {
            capacity_rows: rows,
            capacity_columns: columns,
            rows: 0,
            columns: 0,
            a: vec![
                Column {
                    dense: [0.0; DENSE],
                    sparse: [(usize::MAX, 0.0); SPARSE],
                };
                columns
            ],
            cost: vec![0.0; columns],
            sign: vec![1.0; rows],
            basis: vec![0; rows],
            row_of: vec![usize::MAX; columns],
            binv: vec![0.0; rows * rows],
            xb: vec![0.0; rows],
            pi: vec![0.0; rows],
            alpha: vec![0.0; rows],
            phase_one: true,
            full: false,
        }
    }

    /// Starts a program with right-hand side `b` and no columns; the basis is all artificial.
    pub(crate) fn start(&mut self, b: &[f64]) {
        assert!(b.len() <= self.capacity_rows, "more rows than the capacity");
        self.rows = b.len();
        self.columns = 0;
        self.full = false;
        let ld = self.capacity_rows;
        self.binv.fill(0.0);
        for (r, &br) in b.iter().enumerate() {
            self.sign[r] = if br < 0.0 { -1.0 } else { 1.0 };
            self.xb[r] = br.abs();
            self.basis[r] = ARTIFICIAL + r;
            self.binv[r * ld + r] = 1.0;
        }
    }

    /// Makes the held column `j`, the unit column of a row `r` below the dense ones with a
    /// nonnegative right-hand side (a slack), basic in `r` in place of the row's artificial
    /// variable: the basis stays the identity and the row feasible, so a program whose other rows
    /// have zero right-hand sides needs no phase one.
    pub(crate) fn make_basic(&mut self, j: usize) {
        let Column { dense, sparse } = &self.a[j];
        let (r, v) = sparse[0];
        debug_assert!(dense.iter().all(|&x| x == 0.0) && sparse[1].0 == usize::MAX);
        debug_assert!(v == 1.0 && self.basis[r] == ARTIFICIAL + r);
        self.basis[r] = j;
        self.row_of[j] = r;
    }

    /// Number of columns held.
    pub(crate) fn num_columns(&self) -> usize {
        self.columns
    }

    /// Appends a column (all its rows: the first [`DENSE`], then at most [`SPARSE`] nonzeros)
    /// with its cost; returns its index, or `None` when the capacity is full.
    pub(crate) fn push(&mut self, column: &[f64], cost: f64) -> Option<usize> {
        debug_assert_eq!(column.len(), self.rows);
        if self.columns == self.capacity_columns {
            self.full = true;
            return None;
        }
        let j = self.columns;
        let mut c = Column {
            dense: std::array::from_fn(|r| if r < self.rows { column[r] * self.sign[r] } else { 0.0 }),
            sparse: [(usize::MAX, 0.0); SPARSE],
        };
        let mut k = 0;
        for (r, &v) in column.iter().enumerate().skip(DENSE) {
            if v != 0.0 {
                c.sparse[k] = (r, v * self.sign[r]);
                k += 1;
            }
        }
        self.a[j] = c;
        self.cost[j] = cost;
        self.row_of[j] = usize::MAX;
        self.columns += 1;
        Some(j)
    }

    /// Appends a column (as [`Lp::push`]) only if it would enter at the current duals; returns
    /// whether it was added. For the generation hook.
    pub(crate) fn push_if_improving(&mut self, column: &[f64], cost: f64) -> bool {
        let price: f64 = column
            .iter()
            .enumerate()
            .filter(|&(_, &v)| v != 0.0)
            .map(|(r, &v)| self.pi[r] * v * self.sign[r])
            .sum();
        self.phase_cost(cost) - price > GENERATION_TOLERANCE && self.push(column, cost).is_some()
    }

    /// The dual value of row `r` at the last basis (of the phase that ended last), in the
    /// program's own row signs.
    pub(crate) fn dual(&self, r: usize) -> f64 {
        self.pi[r] * self.sign[r]
    }

    /// The value of column `j` in the current basic solution.
    pub(crate) fn value(&self, j: usize) -> f64 {
        match self.row_of[j] {
            usize::MAX => 0.0,
            r => self.xb[r],
        }
    }

    /// Whether the basic solution satisfies the program's rows (phase two, to the phase-one
    /// tolerance): every value is then a feasible point, and the objective only grows from it.
    pub(crate) fn feasible(&self) -> bool {
        !self.phase_one
    }

    fn phase_cost(&self, cost: f64) -> f64 {
        if self.phase_one { 0.0 } else { cost }
    }

    fn basic_cost(&self, label: usize) -> f64 {
        if label >= ARTIFICIAL {
            if self.phase_one { -1.0 } else { 0.0 }
        } else {
            self.phase_cost(self.cost[label])
        }
    }

    /// Solves, calling `generate` at each optimum of the columns held (it may add columns with
    /// [`Lp::push_if_improving`], reading [`Lp::dual`]).
    pub(crate) fn solve(&mut self, generate: &mut impl FnMut(&mut Lp)) -> LpEnd {
        for phase_one in [true, false] {
            self.phase_one = phase_one;
            if phase_one && self.infeasibility() == 0.0 {
                continue;
            }
            let end = self.optimise(generate);
            if end != LpEnd::Optimal {
                return end;
            }
            if phase_one && self.infeasibility() > FEASIBILITY_TOLERANCE {
                return LpEnd::Infeasible;
            }
        }
        LpEnd::Optimal
    }

    /// The artificial variables' sum.
    fn infeasibility(&self) -> f64 {
        (0..self.rows)
            .filter(|&r| self.basis[r] >= ARTIFICIAL)
            .map(|r| self.xb[r])
            .sum()
    }

    fn update_duals(&mut self) {
        let ld = self.capacity_rows;
        self.pi[..self.rows].fill(0.0);
        for i in 0..self.rows {
            let c = self.basic_cost(self.basis[i]);
            if c != 0.0 {
                for r in 0..self.rows {
                    self.pi[r] += c * self.binv[i * ld + r];
                }
            }
        }
    }

    fn reduced_cost(&self, j: usize) -> f64 {
        self.phase_cost(self.cost[j]) - self.a[j].dot(&self.pi)
    }

    /// The entering column: largest reduced cost (Dantzig), or the first improving (Bland).
    fn entering(&self, bland: bool) -> Option<usize> {
        let mut best: Option<(usize, f64)> = None;
        for j in (0..self.columns).filter(|&j| self.row_of[j] == usize::MAX) {
            let d = self.reduced_cost(j);
            if d > PRICE_TOLERANCE {
                if bland {
                    return Some(j);
                }
                if best.is_none_or(|(_, b)| d > b) {
                    best = Some((j, d));
                }
            }
        }
        best.map(|(j, _)| j)
    }

    /// The leaving row for `alpha = B^{-1} a_q`: the ratio test (ties to the smallest label), a
    /// basic artificial variable first in phase two (it stays at zero).
    fn leaving(&self) -> Option<usize> {
        let mut best: Option<(usize, f64)> = None;
        for r in 0..self.rows {
            let a = self.alpha[r];
            let artificial = self.basis[r] >= ARTIFICIAL;
            if !self.phase_one && artificial && a.abs() > PIVOT_TOLERANCE {
                return Some(r);
            }
            if a > PIVOT_TOLERANCE {
                let ratio = self.xb[r].max(0.0) / a;
                let better = match best {
                    None => true,
                    Some((b, t)) => ratio < t || (ratio == t && self.basis[r] < self.basis[b]),
                };
                if better {
                    best = Some((r, ratio));
                }
            }
        }
        best.map(|(r, _)| r)
    }

    fn optimise(&mut self, generate: &mut impl FnMut(&mut Lp)) -> LpEnd {
        let limit = 50 * (self.capacity_rows + self.capacity_columns) + 1000;
        let mut degenerate = 0;
        for _ in 0..limit {
            self.update_duals();
            let q = match self.entering(degenerate >= BLAND_AFTER) {
                Some(q) => q,
                None => {
                    let before = self.columns;
                    generate(self);
                    if self.full {
                        return LpEnd::Stalled;
                    }
                    if self.columns == before {
                        return LpEnd::Optimal;
                    }
                    continue;
                }
            };
            self.ftran(q);
            let Some(r) = self.leaving() else {
                return LpEnd::Unbounded;
            };
            if self.xb[r] <= PIVOT_TOLERANCE * self.alpha[r].abs() {
                degenerate += 1;
            } else {
                degenerate = 0;
            }
            self.pivot(r, q);
        }
        LpEnd::Stalled
    }

    /// `alpha = B^{-1} a_q`.
    fn ftran(&mut self, q: usize) {
        let ld = self.capacity_rows;
        for i in 0..self.rows {
            self.alpha[i] = self.a[q].dot(&self.binv[i * ld..i * ld + self.rows]);
        }
    }

    fn pivot(&mut self, r: usize, q: usize) {
        let ld = self.capacity_rows;
        let n = self.rows;
        let p = self.alpha[r];
        for c in 0..n {
            self.binv[r * ld + c] /= p;
        }
        let theta = self.xb[r] / p;
        for i in (0..n).filter(|&i| i != r) {
            let f = self.alpha[i];
            if f != 0.0 {
                for c in 0..n {
                    self.binv[i * ld + c] -= f * self.binv[r * ld + c];
                }
                self.xb[i] -= f * theta;
            }
        }
        self.xb[r] = theta;
        let old = self.basis[r];
        if old < ARTIFICIAL {
            self.row_of[old] = usize::MAX;
        }
        self.basis[r] = q;
        self.row_of[q] = r;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_generation(_: &mut Lp) {}

    #[test]
    fn small_program_reaches_its_vertex_optimum() {
        // max x + y s.t. x + 2y + s1 = 4, 3x + y + s2 = 6: optimum (1.6, 1.2), value 2.8.
        let mut lp = Lp::new(2, 4);
        lp.start(&[4.0, 6.0]);
        let x = lp.push(&[1.0, 3.0], 1.0).unwrap();
        let y = lp.push(&[2.0, 1.0], 1.0).unwrap();
        lp.push(&[1.0, 0.0], 0.0).unwrap();
        lp.push(&[0.0, 1.0], 0.0).unwrap();
        assert_eq!(lp.solve(&mut no_generation), LpEnd::Optimal);
        assert!((lp.value(x) - 1.6).abs() < 1e-14 && (lp.value(y) - 1.2).abs() < 1e-14);
    }

    #[test]
    fn infeasible_and_unbounded_programs_are_told_apart() {
        // x - y = -1 and x + y = -1 with x, y >= 0: infeasible.
        let mut lp = Lp::new(2, 2);
        lp.start(&[-1.0, -1.0]);
        lp.push(&[1.0, 1.0], 0.0).unwrap();
        lp.push(&[-1.0, 1.0], 0.0).unwrap();
        assert_eq!(lp.solve(&mut no_generation), LpEnd::Infeasible);
        // max x s.t. x - y = 1: unbounded.
        let mut lp = Lp::new(1, 2);
        lp.start(&[1.0]);
        lp.push(&[1.0], 1.0).unwrap();
        lp.push(&[-1.0], 0.0).unwrap();
        assert_eq!(lp.solve(&mut no_generation), LpEnd::Unbounded);
    }
}
