//! The paper's reduction `f = f_p + N h`: particular solution `f_p = -G^+ w` and an orthonormal
//! null-space basis `N` of the grasp matrix. A well-conditioned grasp (nearly all of them) is
//! factored by one QR of `(D G)^T` (modified Gram–Schmidt); the others by a rank-revealing SVD,
//! slower but accurate to round-off relative to each singular value, which a rank decision and a
//! grasp near singular need.

use crate::linalg::{axpy, axpy6, complement6, dot6, gram_schmidt6, householder_qr6, jacobi_svd, norm};

/// Singular values at or below this fraction of the largest one count as zero. Decided on the
/// grasp matrix with its torque rows divided by the grasp's length scale, so that the rank does
/// not depend on the unit of length. A grasp this close to singular would need forces `1e10`
/// times the wrench along its weak direction: reporting the direction as unresistable is the
/// honest answer.
pub const RANK_TOLERANCE: f64 = 1e-10;

/// Grasps whose smallest kept singular value is below this fraction of the largest compute `f_p`
/// through the SVD's factors instead of the explicit pseudo-inverse `P`. `P` has norm
/// `1 / sigma_min`: forming `P w` leaves round-off of `eps ||P|| ||w||` in every direction of
/// force space, which `G` maps to an equilibrium residual of about `eps sigma_max / sigma_min`
/// relative to the acceptance test's scale (below `1e-12` of it above this ratio, `1e-6` at the
/// rank cut). Through the factors, the round-off of each singular direction stays in that
/// direction, where `G` scales it back by its `sigma_j`: the residual stays at round-off
/// (backward stable). The factored product costs more, so well-conditioned grasps keep the
/// explicit one.
const FACTORED_BELOW: f64 = 1e-4;

/// Which factorisation describes the current grasp.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Factors {
    /// `(D G)^T = Q_1 R` by Gram–Schmidt, full rank, `||R||_F ||R^-1||_F <= 1 / FACTORED_BELOW`:
    /// `range_columns` holds `Q_1`, `tri` `R` and `tri_inv` `R^-1`.
    Qr,
    /// The SVD: `usig` holds `(D G)^T V`, `v` holds `V`.
    Svd,
}

/// The reduction of one grasp matrix, in buffers sized once for `cols = 3n` columns.
#[derive(Clone, Debug)]
pub(crate) struct Reduction {
    cols: usize,
    rank: usize,
    factors: Factors,
    /// `R` and `R^-1` of [`Factors::Qr`] (upper triangular, `tri[k][j] = R_kj`).
    tri: [[f64; 6]; 6],
    tri_inv: [[f64; 6]; 6],
    /// Length scale `L` dividing the torque rows (`D = diag(1, 1, 1, 1/L, 1/L, 1/L)`).
    length: f64,
    /// `(D G)^T V` of [`Factors::Svd`]: columns are `sigma_j u_j` (`cols x 6`).
    usig: Vec<f64>,
    /// One row per force component: the orthonormal range basis (`Q_1`, or the SVD's `u_j`),
    /// then its Householder reflectors once `N` is built.
    reflectors: Vec<[f64; 6]>,
    v: [f64; 36],
    in_range: [bool; 6],
    /// `-(D G)^+ D` (`cols x 6`), one row per force component: `f_p[c] = pinv[c] . w`;
    pinv: Vec<[f64; 6]>,
    /// whether it still belongs to an earlier grasp: with the QR it is built on demand
    /// ([`Reduction::update_pseudo_inverse`]), since `f_p` comes from the factors.
    pinv_stale: bool,
    /// `N^T` (`d x cols`, column-major, leading dimension `d`): a contact's rows are contiguous.
    nt: Vec<f64>,
    /// `N` (`cols x d`, column-major): each basis vector is contiguous.
    n: Vec<f64>,
    /// Columns of `B`, one per force component: the equilibrium rows in a basis where their
    /// Gram matrix is diagonal, `B = V^T D G` (zero in the rows outside the range) or
    /// `B = Q_1^T = R^-T D G` (the first six columns of `Q`, transposed),
    range_columns: Vec<[f64; 6]>,
    /// and that diagonal, `sigma_j^2` (0 outside the range) or 1.
    range_gram: [f64; 6],
    /// The reflectors' `2 / ||v||^2`.
    tau: [f64; 6],
    /// Whether the kept singular values span more than `1 / FACTORED_BELOW`.
    ill_conditioned: bool,
    /// Whether `N` (and `N^T`) still belong to an earlier grasp: they are built on demand
    /// ([`Reduction::update_null`]), since the dual Newton methods do without them.
    null_stale: bool,
}

impl Reduction {
    pub(crate) fn new(cols: usize) -> Self {
        Reduction {
            cols,
            rank: 0,
            factors: Factors::Svd,
            tri: [[0.0; 6]; 6],
            tri_inv: [[0.0; 6]; 6],
            length: 1.0,
            usig: vec![0.0; cols * 6],
            v: [0.0; 36],
            in_range: [false; 6],
            pinv: vec![[0.0; 6]; cols],
            pinv_stale: true,
            nt: vec![0.0; cols * cols],
            n: vec![0.0; cols * cols],
            range_columns: vec![[0.0; 6]; cols],
            range_gram: [0.0; 6],
            reflectors: vec![[0.0; 6]; cols],
            tau: [0.0; 6],
            ill_conditioned: false,
            null_stale: true,
        }
    }

    /// Recomputes everything from `g` (6 x cols, column-major): by QR when the grasp is well
    /// conditioned, else by the SVD.
    pub(crate) fn compute(&mut self, g: &[f64]) {
        let cols = self.cols;
        let (force, torque) = g.chunks_exact(6).fold((0.0f64, 0.0f64), |(f, t), col| {
            let square = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
            (f + square(&col[..3]), t + square(&col[3..]))
        });
        self.length = if force > 0.0 && torque > 0.0 {
            (torque / force).sqrt()
        } else {
            1.0
        };
        self.null_stale = true;
        if cols >= 6 && self.factor_qr(g) {
            self.factors = Factors::Qr;
            self.rank = 6;
            self.in_range = [true; 6];
            self.ill_conditioned = false;
            self.range_gram = [1.0; 6];
            self.pinv_stale = true;
            return;
        }
        self.factors = Factors::Svd;
        self.scaled_transpose(g);
        self.compute_svd();
    }

    /// `usig = (D G)^T`, column-major.
    fn scaled_transpose(&mut self, g: &[f64]) {
        let cols = self.cols;
        for j in 0..6 {
            let dj = self.row_scale(j);
            for c in 0..cols {
                self.usig[c + cols * j] = dj * g[j + 6 * c];
            }
        }
    }

    /// `(D G)^T = Q_1 R` by Gram–Schmidt into the range rows, with `R^-1`: `true` if the grasp is
    /// well conditioned enough for them and for the explicit pseudo-inverse
    /// (`||R||_F ||R^-1||_F`, an upper bound on the condition number within a factor `6`, at most
    /// `1 / FACTORED_BELOW`; `Q_1` is then orthonormal to below `1e-11`, which the methods'
    /// round-off tolerates: its rows are combinations of `G`'s to round-off, whatever their Gram
    /// matrix).
    fn factor_qr(&mut self, g: &[f64]) -> bool {
        let d = self.row_scales();
        for (row, col) in self.range_columns.iter_mut().zip(g.chunks_exact(6)) {
            *row = std::array::from_fn(|k| d[k] * col[k]);
        }
        if !gram_schmidt6(&mut self.range_columns, &mut self.tri) {
            return false;
        }
        let diag: [f64; 6] = std::array::from_fn(|k| self.tri[k][k]);
        // The six divisions are independent, and the substitution below multiplies.
        let inv_diag = diag.map(|x| 1.0 / x);
        self.tri_inv = [[0.0; 6]; 6];
        for j in 0..6 {
            self.tri_inv[j][j] = inv_diag[j];
            for i in (0..j).rev() {
                let s: f64 = (i + 1..=j).map(|k| self.tri[i][k] * self.tri_inv[k][j]).sum();
                self.tri_inv[i][j] = -s * inv_diag[i];
            }
        }
        let frobenius = |m: &[[f64; 6]; 6]| m.iter().flatten().map(|x| x * x).sum::<f64>().sqrt();
        let bound = frobenius(&self.tri) * frobenius(&self.tri_inv);
        bound.is_finite() && bound * FACTORED_BELOW <= 1.0
    }

    /// Builds `-(D G)^+ D = -Q_1 R^-T D` if not done since the grasp changed (the SVD builds it
    /// at once).
    pub(crate) fn update_pseudo_inverse(&mut self) {
        if !self.pinv_stale {
            return;
        }
        let (d, inv) = (self.row_scales(), &self.tri_inv);
        for (p, q) in self.pinv.iter_mut().zip(&self.range_columns) {
            *p = std::array::from_fn(|k| -d[k] * (k..6).map(|j| q[j] * inv[k][j]).sum::<f64>());
        }
        self.pinv_stale = false;
    }

    /// The SVD of `usig`, and everything from it.
    fn compute_svd(&mut self) {
        let cols = self.cols;
        jacobi_svd(&mut self.usig, cols, 6, &mut self.v);
        let sigma: [f64; 6] = std::array::from_fn(|j| norm(&self.usig[cols * j..cols * (j + 1)]));
        let smax = sigma.iter().cloned().fold(0.0, f64::max);
        self.in_range = std::array::from_fn(|j| smax > 0.0 && sigma[j] > RANK_TOLERANCE * smax);
        self.rank = self.in_range.iter().filter(|&&b| b).count();
        let smin = (0..6)
            .filter(|&j| self.in_range[j])
            .map(|j| sigma[j])
            .fold(smax, f64::min);
        self.ill_conditioned = smin < FACTORED_BELOW * smax;

        self.pinv.fill([0.0; 6]);
        self.pinv_stale = false;
        self.range_columns.fill([0.0; 6]);
        self.reflectors.fill([0.0; 6]);
        self.range_gram = [0.0; 6];
        for (r, j) in (0..6).filter(|&j| self.in_range[j]).enumerate() {
            let col = &self.usig[cols * j..cols * (j + 1)];
            for k in 0..6 {
                let coef = -self.v[k + 6 * j] * self.row_scale(k) / (sigma[j] * sigma[j]);
                for c in 0..cols {
                    self.pinv[c][k] += coef * col[c];
                }
            }
            for c in 0..cols {
                self.reflectors[c][r] = col[c] / sigma[j];
                self.range_columns[c][j] = col[c];
            }
            self.range_gram[j] = sigma[j] * sigma[j];
        }
    }

    /// Builds `N` and `N^T` for the current grasp if not done since it changed: the orthogonal
    /// complement of the range, from a Householder QR of its orthonormal basis (`Q_1`, or the
    /// SVD's `u_j` that [`Reduction::compute_svd`] left in `reflectors`).
    pub(crate) fn update_null(&mut self) {
        if !self.null_stale {
            return;
        }
        let (cols, rank) = (self.cols, self.rank);
        if self.factors == Factors::Qr {
            self.reflectors.copy_from_slice(&self.range_columns);
        }
        householder_qr6(&mut self.reflectors, rank, &mut self.tau, &mut [0.0; 6]);
        complement6(&self.reflectors, rank, &self.tau, &mut self.n);
        let d = self.null_dim();
        for k in 0..d {
            for c in 0..cols {
                self.nt[k + d * c] = self.n[c + cols * k];
            }
        }
        self.null_stale = false;
    }

    /// `||N^T g||`, the part of `g` outside the range of `G^T`, without `N`: `g` less its
    /// components along the orthogonal range basis `u_j = (D G)^T v_j / sigma_j`, in place (`g`
    /// is left holding that part). Through the range rows, one pass over the components to
    /// gather the six coefficients and one to subtract them.
    pub(crate) fn null_part_norm(&self, g: &mut [f64]) -> f64 {
        let mut y = [0.0; 6];
        for (col, &x) in self.range_columns.iter().zip(g.iter()) {
            axpy6(x, col, &mut y);
        }
        for (yj, &gram) in y.iter_mut().zip(&self.range_gram) {
            *yj = if gram > 0.0 { *yj / gram } else { 0.0 };
        }
        for (col, x) in self.range_columns.iter().zip(g.iter_mut()) {
            *x -= dot6(col, &y);
        }
        norm(g)
    }

    fn row_scale(&self, row: usize) -> f64 {
        if row < 3 { 1.0 } else { 1.0 / self.length }
    }

    /// The diagonal of `D`.
    fn row_scales(&self) -> [f64; 6] {
        std::array::from_fn(|k| self.row_scale(k))
    }

    pub(crate) fn rank(&self) -> usize {
        self.rank
    }

    /// Dimension `d = 3n - rank` of the null space.
    pub(crate) fn null_dim(&self) -> usize {
        self.cols - self.rank
    }

    /// `-(D G)^+ D`, one row per force component: `f_p[c] = pinv[c] . w`
    /// ([`Reduction::update_pseudo_inverse`] must have run since the grasp changed).
    pub(crate) fn pseudo_inverse(&self) -> &[[f64; 6]] {
        debug_assert!(!self.pinv_stale, "P read before it was built");
        &self.pinv
    }

    /// `N^T`, `d x cols`, column-major with leading dimension `d` ([`Reduction::update_null`]
    /// must have run since the grasp changed).
    pub(crate) fn nt(&self) -> &[f64] {
        debug_assert!(!self.null_stale, "N read before it was built");
        &self.nt[..self.null_dim() * self.cols]
    }

    /// `N`, `cols x d`, column-major (as [`Reduction::nt`]).
    pub(crate) fn n(&self) -> &[f64] {
        debug_assert!(!self.null_stale, "N read before it was built");
        &self.n[..self.null_dim() * self.cols]
    }

    /// The equilibrium rows `V^T D G f = -V^T D w` by force component, with their diagonal
    /// Gram matrix.
    pub(crate) fn range_rows(&self) -> (&[[f64; 6]], &[f64; 6]) {
        (&self.range_columns, &self.range_gram)
    }

    /// Whether the grasp is ill-conditioned enough for [`Reduction::particular`] to avoid the
    /// explicit pseudo-inverse (see [`FACTORED_BELOW`]); other products with it, such as the warm
    /// start's map, are then inaccurate too.
    pub(crate) fn ill_conditioned(&self) -> bool {
        self.ill_conditioned
    }

    /// Writes `f_p = -G^+ w`: through the QR's factors (`-Q_1 R^-T D w`), through the SVD's
    /// factors on an ill-conditioned grasp (see [`FACTORED_BELOW`]), through the explicit
    /// pseudo-inverse otherwise.
    pub(crate) fn particular(&self, w: &[f64; 6], fp: &mut [f64]) {
        match self.factors {
            Factors::Qr => {
                let dw: [f64; 6] = std::array::from_fn(|k| w[k] * self.row_scale(k));
                let y: [f64; 6] = std::array::from_fn(|j| (0..=j).map(|k| self.tri_inv[k][j] * dw[k]).sum());
                for (fc, q) in fp.iter_mut().zip(&self.range_columns) {
                    *fc = -dot6(q, &y);
                }
            }
            Factors::Svd if self.ill_conditioned => self.particular_factored(w, fp),
            Factors::Svd => {
                for (fc, row) in fp.iter_mut().zip(&self.pinv) {
                    *fc = dot6(row, w);
                }
            }
        }
    }

    /// `f_p = -(D G)^+ D w = -sum_j u_j (v_j . D w) / sigma_j` over the range.
    fn particular_factored(&self, w: &[f64; 6], fp: &mut [f64]) {
        let cols = self.cols;
        fp.fill(0.0);
        let dw: [f64; 6] = std::array::from_fn(|k| w[k] * self.row_scale(k));
        for j in (0..6).filter(|&j| self.in_range[j]) {
            let y: f64 = (0..6).map(|k| self.v[k + 6 * j] * dw[k]).sum();
            axpy(-y / self.range_gram[j], &self.usig[cols * j..cols * (j + 1)], fp);
        }
    }

    /// A unit wrench `u` with `u^T G = 0` (the grasp cannot act along it), when the rank is
    /// below 6: the row scaling applied to the right singular vector of the smallest singular value
    /// outside the range.
    pub(crate) fn left_null_vector(&self) -> Option<[f64; 6]> {
        let j = (0..6).find(|&j| !self.in_range[j])?;
        let u: [f64; 6] = std::array::from_fn(|k| self.v[k + 6 * j] * self.row_scale(k));
        let n = norm(&u);
        Some(u.map(|x| x / n))
    }

    /// The part of the (row-scaled) wrench outside the range of the grasp matrix, relative to
    /// the wrench: 0 when the grasp can balance it (always at full rank).
    pub(crate) fn outside(&self, w: &[f64; 6]) -> f64 {
        if self.rank == 6 {
            return 0.0;
        }
        let dw: [f64; 6] = std::array::from_fn(|k| w[k] * self.row_scale(k));
        let outside: f64 = (0..6)
            .filter(|&j| !self.in_range[j])
            .map(|j| (0..6).map(|k| self.v[k + 6 * j] * dw[k]).sum::<f64>().powi(2))
            .sum();
        let total = norm(&dw);
        if total > 0.0 { outside.sqrt() / total } else { 0.0 }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The paper's grasp matrix with exact entries (docs/design.md §2), column-major.
    pub(crate) fn report_g() -> Vec<f64> {
        let s3 = 3f64.sqrt();
        let rows: [[f64; 9]; 6] = [
            [-s3 / 2.0, 0.5, 0.0, 1.0, 0.0, 0.0, -s3 / 2.0, 0.5, 0.0],
            [-0.5, -s3 / 2.0, 0.0, 0.0, 1.0, 0.0, 0.5, s3 / 2.0, 0.0],
            [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0],
            [0.0, 0.0, 1.5 * s3, 0.0, 0.0, 0.0, 0.0, 0.0, -1.5 * s3],
            [0.0, 0.0, -0.5, 0.0, 0.0, 1.0, 0.0, 0.0, -0.5],
            [2.0, -s3, 0.0, 0.0, -1.0, 0.0, -2.0, s3, 0.0],
        ];
        (0..9).flat_map(|c| (0..6).map(move |r| rows[r][c])).collect()
    }

    fn gemv(g: &[f64], f: &[f64]) -> [f64; 6] {
        std::array::from_fn(|r| (0..f.len()).map(|c| g[r + 6 * c] * f[c]).sum())
    }

    #[test]
    fn report_grasp_has_full_rank_and_three_dim_null_space() {
        let g = report_g();
        let mut red = Reduction::new(9);
        red.compute(&g);
        red.update_null();
        assert_eq!(red.rank(), 6);
        assert_eq!(red.null_dim(), 3);
        let nt = red.nt();
        for a in 0..3 {
            let col: Vec<f64> = (0..9).map(|c| nt[a + 3 * c]).collect();
            assert!(gemv(&g, &col).iter().all(|x| x.abs() < 1e-14));
            for b in 0..3 {
                let other: Vec<f64> = (0..9).map(|c| nt[b + 3 * c]).collect();
                let want = if a == b { 1.0 } else { 0.0 };
                assert!((crate::linalg::dot(&col, &other) - want).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn particular_solution_balances_and_is_minimal() {
        let g = report_g();
        let mut red = Reduction::new(9);
        red.compute(&g);
        red.update_null();
        let w = [1.0, -2.0, 5.0, -4.0, 1.0, 2.0];
        let mut fp = vec![0.0; 9];
        assert!(red.outside(&w) < 1e-15);
        red.particular(&w, &mut fp);
        let gf = gemv(&g, &fp);
        for k in 0..6 {
            assert!((gf[k] + w[k]).abs() < 1e-13);
        }
        // Minimal norm: orthogonal to the null space.
        let nt = red.nt();
        for a in 0..3 {
            let s: f64 = (0..9).map(|c| nt[a + 3 * c] * fp[c]).sum();
            assert!(s.abs() < 1e-13);
        }
    }

    impl Reduction {
        /// [`Reduction::compute`] through the SVD whatever the grasp's condition.
        pub(crate) fn compute_by_svd(&mut self, g: &[f64]) {
            self.compute(g);
            self.factors = Factors::Svd;
            self.scaled_transpose(g);
            self.compute_svd();
        }
    }

    /// On the report's grasp and on random ones, the QR's reduction is the SVD's: the same
    /// pseudo-inverse (and the SVD's factored product), the same null space, and orthonormal
    /// rows.
    #[test]
    fn qr_and_svd_reductions_agree() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut random = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut grasps = vec![report_g()];
        for cols in [6, 9, 12, 30] {
            grasps.push((0..6 * cols).map(|_| random()).collect());
        }
        for g in grasps {
            let cols = g.len() / 6;
            let (mut qr, mut svd) = (Reduction::new(cols), Reduction::new(cols));
            qr.compute(&g);
            svd.compute_by_svd(&g);
            assert_eq!((qr.factors, svd.factors), (Factors::Qr, Factors::Svd), "{cols}");
            assert!(!svd.ill_conditioned());
            let w = [1.0, -2.0, 5.0, -4.0, 1.0, 2.0];
            let (mut a, mut b, mut c) = (vec![0.0; cols], vec![0.0; cols], vec![0.0; cols]);
            qr.particular(&w, &mut a);
            svd.particular(&w, &mut b);
            svd.particular_factored(&w, &mut c);
            let size = norm(&b);
            for k in 0..cols {
                assert!((a[k] - b[k]).abs() < 1e-13 * size && (c[k] - b[k]).abs() < 1e-13 * size);
            }
            qr.update_pseudo_inverse();
            let largest = svd.pinv.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
            for (x, y) in qr
                .pseudo_inverse()
                .iter()
                .flatten()
                .zip(svd.pseudo_inverse().iter().flatten())
            {
                assert!((x - y).abs() < 1e-13 * largest, "{x} vs {y}");
            }
            qr.update_null();
            svd.update_null();
            let d = qr.null_dim();
            let projector = |r: &Reduction, i: usize, j: usize| -> f64 {
                (0..d).map(|k| r.nt()[k + d * i] * r.nt()[k + d * j]).sum()
            };
            for i in 0..cols {
                for j in 0..cols {
                    assert!((projector(&qr, i, j) - projector(&svd, i, j)).abs() < 1e-13);
                }
            }
            let (rows, _) = qr.range_rows();
            for j in 0..6 {
                for k in 0..6 {
                    let want = if j == k { 1.0 } else { 0.0 };
                    assert!((rows.iter().map(|q| q[j] * q[k]).sum::<f64>() - want).abs() < 1e-13);
                }
            }
        }
    }

    /// Three contacts 1e-9 off a line along (1, 1, 1) pinch it from both ends; a wrench that
    /// forces of order one hold (`-G f*`). The explicit product leaves a residual far above
    /// round-off, beyond the acceptance test, the factored one does not.
    #[test]
    fn nearly_singular_grasp_takes_the_factored_particular_solution() {
        let (s, h) = (1.0 / 3f64.sqrt(), 0.5f64.sqrt());
        let line = [s, s, s];
        // Normals along the line, first tangents orthogonal to it.
        let frames = [
            (line, [0.0, h, -h]),
            (line.map(|x| -x), [2.0 * h * s, -h * s, -h * s]),
            (line.map(|x| -x), [0.0, h, -h]),
        ]
        .map(|(n, t)| [n, t, crate::geometry::contact::cross(&n, &t)]);
        let off = [[1e-9, 0.0, -1e-9], [0.0, 2e-9, 1e-9], [-1e-9, 1e-9, 0.0]];
        let mut g = vec![0.0; 54];
        for (i, at) in [-1.0, 0.8, 1.1].iter().enumerate() {
            let p: [f64; 3] = std::array::from_fn(|k| at * line[k] + off[i][k]);
            crate::geometry::contact::grasp_block(&p, &frames[i], &mut g[18 * i..18 * (i + 1)]);
        }
        let mut red = Reduction::new(9);
        red.compute(&g);
        red.update_null();
        assert_eq!(red.rank(), 6);
        assert!(red.ill_conditioned());
        let inside = [1.0, 0.1, -0.1, 1.2, 0.0, 0.2, 0.9, -0.1, 0.0];
        let w = gemv(&g, &inside).map(|x| -x);
        let residual = |fp: &[f64]| {
            let gf = gemv(&g, fp);
            norm(&std::array::from_fn::<f64, 6, _>(|k| gf[k] + w[k])) / (norm(&w) + norm(&g) * norm(fp))
        };
        let mut fp = vec![0.0; 9];
        red.particular(&w, &mut fp);
        let explicit: Vec<f64> = red.pinv.iter().map(|row| dot6(row, &w)).collect();
        assert!(residual(&fp) < 1e-15, "{}", residual(&fp));
        // The explicit product would fail the acceptance test.
        let limit = crate::problem::EQUILIBRIUM_TOLERANCE;
        assert!(residual(&explicit) > limit, "{}", residual(&explicit));
    }

    #[test]
    fn two_collinear_contacts_are_rank_deficient_and_detect_outside_wrenches() {
        // Two opposing contacts on the x axis: no torque about x can be resisted.
        let mut g = vec![0.0; 36];
        let frames = [
            [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]],
        ];
        let pos = [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
        for i in 0..2 {
            crate::geometry::contact::grasp_block(&pos[i], &frames[i], &mut g[18 * i..18 * (i + 1)]);
        }
        let mut red = Reduction::new(6);
        red.compute(&g);
        red.update_null();
        assert_eq!(red.rank(), 5);
        assert_eq!(red.null_dim(), 1);
        assert!(red.outside(&[0.0, 0.0, -1.0, 0.0, 0.0, 0.0]) < 1e-15);
        assert!((red.outside(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0]) - 1.0).abs() < 1e-12);
    }
}
