//! The exact method's warm start as an affine map of the wrench.
//!
//! For a fixed set of active constraints, the equality-constrained optimum and its multipliers
//! are affine in the (scaled) wrench: `f = K w + k0`, `u = L w + l0`, with
//! `K = P + B_1 R^{-T} A P`, `L = R^{-1} R^{-T} A P` (`P` the pseudo-inverse map `w -> f_p`, `A`
//! the active rows, `Q R = C_A` and `B_1` the first columns of `B = N Q`), and the offsets from
//! the rows' right-hand sides. A control loop whose active set stays put between steps (most
//! steps of the paper's Example 3) then gets its start from two small matrix-vector products
//! instead of `f_p`, the rows' values and two triangular solves: the same numbers, in one
//! contiguous pass. The map is built the first time a warm start meets an active set, and it is
//! rebuilt whenever the active set changes or is refactored (new grasp, limits or problem scale).

use crate::friction::Kind;
use crate::linalg::{axpy6, dot6};
use crate::problem::{Constraint, Problem};

/// The map of one active set, in buffers sized once for `cols` force components.
#[derive(Clone, Debug)]
pub(crate) struct WarmMap {
    /// Whether the map holds the optimum of the active constraints in `labels` (contact, kind;
    /// in order), for the current factorisation.
    built: bool,
    labels: Vec<(usize, Kind)>,
    /// `K`, one row per force component, and `k0`.
    k: Vec<[f64; 6]>,
    k0: Vec<f64>,
    /// `L`, one row per active constraint (`Y` while the map is built), and `l0`.
    l: Vec<[f64; 6]>,
    l0: Vec<f64>,
}

impl WarmMap {
    pub(crate) fn new(cols: usize) -> Self {
        WarmMap {
            built: false,
            labels: Vec::with_capacity(cols),
            k: vec![[0.0; 6]; cols],
            k0: vec![0.0; cols],
            l: vec![[0.0; 6]; cols],
            l0: vec![0.0; cols],
        }
    }

    /// The active set was refactored (new grasp, limits or scale).
    pub(crate) fn invalidate(&mut self) {
        self.built = false;
    }

    fn matches(&self, active: &[Constraint]) -> bool {
        self.built
            && self.labels.len() == active.len()
            && self
                .labels
                .iter()
                .zip(active)
                .all(|(&(i, kind), c)| i == c.contact && kind == c.kind)
    }

    /// Writes the optimum on `active` into `f` and its multipliers into `u` when they are dual
    /// feasible (all finite and non-negative); `false` otherwise, with `f` untouched and `u`
    /// left as scratch (the caller's general warm start then recomputes both). Always `false` on
    /// an ill-conditioned grasp ([`Problem::ill_conditioned`]): `K` holds the pseudo-inverse,
    /// whose product with the wrench would leave errors of `eps ||P|| ||w||` in the equilibrium
    /// and in the active rows alike, whereas the general start works from `f_p` (computed
    /// through the SVD's factors there) and moves only within the null space.
    // Inlined into `ActiveSet::start`: one frame less on every warm step, where the frame is a
    // visible part of the work.
    #[inline(always)]
    pub(crate) fn start(
        &mut self,
        p: &Problem,
        fact: Factors,
        active: &[Constraint],
        u: &mut [f64],
        f: &mut [f64],
    ) -> bool {
        if p.ill_conditioned() {
            return false;
        }
        if !self.matches(active) {
            self.build(p, fact, active);
        }
        let w = p.wrench();
        let q = active.len();
        for ((uj, lj), l0j) in u.iter_mut().zip(&self.l[..q]).zip(&self.l0) {
            *uj = dot6(lj, w) + l0j;
            // Not dual feasible (NaN fails too).
            if !(0.0..=f64::MAX).contains(uj) {
                return false;
            }
        }
        for ((fc, kc), k0c) in f.iter_mut().zip(&self.k).zip(&self.k0) {
            *fc = dot6(kc, w) + k0c;
        }
        true
    }

    fn build(&mut self, p: &Problem, fact: Factors, active: &[Constraint]) {
        let (q, cols, pinv) = (active.len(), fact.cols, p.pseudo_inverse());
        // Row j of A P, and of the offsets -rhs.
        for (j, c) in active.iter().enumerate() {
            self.l[j] = [0.0; 6];
            for (k, &ak) in c.a[..c.width].iter().enumerate() {
                axpy6(ak, &pinv[c.offset + k], &mut self.l[j]);
            }
            self.l0[j] = -c.rhs;
        }
        // Y = R^{-T} [A P, -rhs]: forward substitution, one row of Y at a time.
        for i in 0..q {
            for k in 0..i {
                let rki = fact.r[k + cols * i];
                let (done, row) = self.l.split_at_mut(i);
                axpy6(-rki, &done[k], &mut row[0]);
                self.l0[i] -= rki * self.l0[k];
            }
            let inv = 1.0 / fact.r[i + cols * i];
            self.l[i] = self.l[i].map(|x| x * inv);
            self.l0[i] *= inv;
        }
        // K = P + B_1 Y, k0 = B_1 y0.
        for c in 0..cols {
            self.k[c] = pinv[c];
            self.k0[c] = 0.0;
            for j in 0..q {
                let bcj = fact.b[c + cols * j];
                axpy6(bcj, &self.l[j], &mut self.k[c]);
                self.k0[c] += bcj * self.l0[j];
            }
        }
        // L = R^{-1} Y: backward substitution.
        for i in (0..q).rev() {
            for j in i + 1..q {
                let rij = fact.r[i + cols * j];
                let (row, later) = self.l.split_at_mut(j);
                axpy6(-rij, &later[0], &mut row[i]);
                self.l0[i] -= rij * self.l0[j];
            }
            let inv = 1.0 / fact.r[i + cols * i];
            self.l[i] = self.l[i].map(|x| x * inv);
            self.l0[i] *= inv;
        }
        self.labels.clear();
        self.labels.extend(active.iter().map(|c| (c.contact, c.kind)));
        self.built = true;
    }
}

/// The active set's factorisation, as [`crate::methods::active_set::ActiveSet`] keeps it.
#[derive(Clone, Copy)]
pub(crate) struct Factors<'a> {
    pub cols: usize,
    /// `R`, upper triangular, leading dimension `cols`.
    pub r: &'a [f64],
    /// `B = N Q`, `cols x d`, column-major.
    pub b: &'a [f64],
}
