//! Small dense kernels that work in caller-owned buffers, so the reduction and the solvers never
//! allocate after setup. Matrices are column-major slices with an explicit number of rows.

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

pub(crate) fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// The larger of a running maximum `m` (never NaN) and `x`; a NaN `x` is skipped, as by
/// `f64::max`, without the handling of a NaN `m` that `f64::max` pays for on every call of the
/// per-solve path.
pub(crate) fn max(m: f64, x: f64) -> f64 {
    if x > m { x } else { m }
}

/// Column `j` of a column-major matrix with `rows` rows. Indexed rather than taken from
/// `chunks_exact`, whose integer division (tens of cycles) sat on the per-solve path.
pub(crate) fn column(m: &[f64], rows: usize, j: usize) -> &[f64] {
    &m[rows * j..rows * (j + 1)]
}

/// `||M^T x||` for the first `k` columns of a column-major `M` with `x.len()` rows.
pub(crate) fn transposed_norm(m: &[f64], k: usize, x: &[f64]) -> f64 {
    (0..k)
        .map(|j| dot(column(m, x.len(), j), x).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// `y += alpha * x`.
pub(crate) fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += alpha * xi;
    }
}

/// `x . y` over the first `W` components (a contact's, of a row padded to four).
pub(crate) fn dot_first<const W: usize>(x: &[f64; 4], y: &[f64]) -> f64 {
    (0..W).map(|k| x[k] * y[k]).sum()
}

pub(crate) fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// [`dot`] on the six equilibrium rows (fixed size: unrolled).
pub(crate) fn dot6(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    let even = a[0] * b[0] + a[2] * b[2] + a[4] * b[4];
    let odd = a[1] * b[1] + a[3] * b[3] + a[5] * b[5];
    even + odd
}

/// [`axpy`] on the six equilibrium rows.
pub(crate) fn axpy6(alpha: f64, x: &[f64; 6], y: &mut [f64; 6]) {
    for (y, x) in y.iter_mut().zip(x) {
        *y += alpha * x;
    }
}

/// `m += coef x x^T` on the lower triangle of the six equilibrium rows (the Newton systems'
/// rank-one terms): the systems are symmetric and [`ldl`] reads the lower triangle only, so the
/// upper one is left as it is.
// Inlined: it runs per contact inside the Newton systems' assembly, where a call costs more than
// its arithmetic.
#[inline(always)]
pub(crate) fn add_outer6_lower(coef: f64, x: &[f64; 6], m: &mut [[f64; 6]; 6]) {
    for (i, row) in m.iter_mut().enumerate() {
        let scaled = coef * x[i];
        for (entry, &xk) in row[..=i].iter_mut().zip(x) {
            *entry += scaled * xk;
        }
    }
}

/// The lower triangle, packed by rows, of `sum_k c_k c_k^T` over the columns `c_k`.
pub(crate) fn packed_gram(columns: &[[f64; 6]]) -> [f64; 21] {
    let mut t = [0.0; 21];
    for c in columns {
        let mut at = 0;
        for i in 0..6 {
            for k in 0..=i {
                t[at] += c[i] * c[k];
                at += 1;
            }
        }
    }
    t
}

/// `m -= coef T` on `m`'s lower triangle, `T` packed as by [`packed_gram`].
#[inline(always)]
pub(crate) fn sub_packed_lower(coef: f64, t: &[f64; 21], m: &mut [[f64; 6]; 6]) {
    let mut at = 0;
    for (i, row) in m.iter_mut().enumerate() {
        for entry in &mut row[..=i] {
            *entry -= coef * t[at];
            at += 1;
        }
    }
}

/// `m` with its upper triangle copied from its lower one: the full symmetric matrix of a system
/// assembled by [`add_outer6_lower`].
#[cfg(test)]
pub(crate) fn mirror_lower(mut m: [[f64; 6]; 6]) -> [[f64; 6]; 6] {
    for i in 0..6 {
        for k in 0..i {
            m[k][i] = m[i][k];
        }
    }
    m
}

/// A plane rotation `(c, s)` with `[c s; -s c] [a; b] = [r; 0]`.
pub(crate) fn givens(a: f64, b: f64) -> (f64, f64) {
    if b == 0.0 {
        return (1.0, 0.0);
    }
    // The solvers' values are bounded by the input limit (1e100): squares cannot overflow.
    let r = (a * a + b * b).sqrt();
    (a / r, b / r)
}

/// Applies the rotation to the pair `(x, y)` element-wise: `x' = c x + s y`, `y' = -s x + c y`.
pub(crate) fn rotate(c: f64, s: f64, x: &mut [f64], y: &mut [f64]) {
    for (xi, yi) in x.iter_mut().zip(y.iter_mut()) {
        let (a, b) = (*xi, *yi);
        *xi = c * a + s * b;
        *yi = -s * a + c * b;
    }
}

/// Two distinct columns of a column-major matrix, mutably.
pub(crate) fn two_columns(m: &mut [f64], rows: usize, i: usize, j: usize) -> (&mut [f64], &mut [f64]) {
    debug_assert!(i < j);
    let (left, right) = m.split_at_mut(j * rows);
    (&mut left[i * rows..(i + 1) * rows], &mut right[..rows])
}

/// One-sided Jacobi SVD: rotates the columns of `a` (`rows x cols`) until they are mutually
/// orthogonal, accumulating the rotations in `v` (`cols x cols`, overwritten). Afterwards
/// `a_in * v = a_out`, the column norms of `a_out` are the singular values and its normalised
/// columns the left singular vectors. Accurate to round-off relative to each singular value.
pub(crate) fn jacobi_svd(a: &mut [f64], rows: usize, cols: usize, v: &mut [f64]) {
    v.fill(0.0);
    for k in 0..cols {
        v[k * cols + k] = 1.0;
    }
    for _sweep in 0..60 {
        let mut rotated = false;
        for i in 0..cols {
            for j in i + 1..cols {
                let (ci, cj) = two_columns(a, rows, i, j);
                let (alpha, beta, gamma) = (dot(ci, ci), dot(cj, cj), dot(ci, cj));
                if gamma == 0.0 || gamma.abs() <= f64::EPSILON * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                rotate(c, -s, ci, cj);
                let (vi, vj) = two_columns(v, cols, i, j);
                rotate(c, -s, vi, vj);
            }
        }
        if !rotated {
            break;
        }
    }
}

/// Householder QR of the first `r <= min(6, rows)` columns of the `rows x 6` matrix `a` (one
/// 6-wide row per array: a reflector updates every row with two 6-wide products), in place.
/// Afterwards `R`'s strict upper triangle is above `a`'s diagonal, its diagonal in `diag`, and
/// reflector `k` (`H_k = I - tau[k] v_k v_k^T`, `v_k` zero above row `k`) in rows `k..` of
/// column `k`, so that `a_in = H_0 ... H_{r-1} [R; 0]` on those columns. A zero column gives
/// `tau[k] = 0` and `R_kk = 0`.
pub(crate) fn householder_qr6(a: &mut [[f64; 6]], r: usize, tau: &mut [f64; 6], diag: &mut [f64; 6]) {
    // `||x||^2` of the column being reduced, gathered while the previous reflector is applied.
    let mut squares: f64 = a.iter().map(|row| row[0] * row[0]).sum();
    for k in 0..r {
        let len = squares.sqrt();
        let x0 = a[k][k];
        let alpha = if x0 > 0.0 { -len } else { len };
        a[k][k] = x0 - alpha;
        // ||x - alpha e_0||^2, with -alpha x0 = len |x0|.
        let vv = 2.0 * len * (len + x0.abs());
        tau[k] = if vv > 0.0 { 2.0 / vv } else { 0.0 };
        diag[k] = alpha;
        let mut w = [0.0; 6];
        for row in &a[k..] {
            axpy6(row[k], row, &mut w);
        }
        // Columns up to `k` stay: the reflector's own column holds it.
        w[..=k].fill(0.0);
        let next = (k + 1).min(5);
        let (head, rest) = a[k..].split_at_mut(1);
        axpy6(-tau[k] * head[0][k], &w, &mut head[0]);
        // Row `k` is `R`'s from here on, outside the next column's reflector.
        squares = 0.0;
        for row in rest {
            let s = -tau[k] * row[k];
            axpy6(s, &w, row);
            squares += row[next] * row[next];
        }
    }
}

/// Modified Gram–Schmidt on the six columns of the `rows x 6` matrix `a` (one 6-wide row per
/// array), in place: afterwards `a` holds `Q_1` (orthonormal to `eps` times the condition
/// number) and `r` the upper triangle of `R` with `a_in = Q_1 R`. Each column costs two passes
/// over the rows, each a 6-wide product per row. `false` if a column is (numerically) zero.
pub(crate) fn gram_schmidt6(a: &mut [[f64; 6]], r: &mut [[f64; 6]; 6]) -> bool {
    // `||a_k||^2` of the next column, gathered while the previous one is taken out.
    let mut squares: f64 = a.iter().map(|row| row[0] * row[0]).sum();
    for k in 0..6 {
        let len = squares.sqrt();
        if !(len > 0.0 && len.is_finite()) {
            return false;
        }
        let inv = 1.0 / len;
        let mut w = [0.0; 6];
        for row in a.iter_mut() {
            row[k] *= inv;
            axpy6(row[k], row, &mut w);
        }
        // `w[j] = q_k . a_j` for `j > k`; the columns up to `k` stay.
        w[..=k].fill(0.0);
        r[k] = w;
        r[k][k] = len;
        let next = (k + 1).min(5);
        squares = 0.0;
        for row in a.iter_mut() {
            let s = -row[k];
            axpy6(s, &w, row);
            squares += row[next] * row[next];
        }
    }
    true
}

/// Orthonormal basis of the orthogonal complement of the span of the first `r` columns that
/// [`householder_qr6`] factored into `a`: columns `r..rows` of `Q`, written as the columns of
/// `out` (`rows x (rows - r)`, column-major).
pub(crate) fn complement6(a: &[[f64; 6]], r: usize, tau: &[f64; 6], out: &mut [f64]) {
    let rows = a.len();
    let d = rows - r;
    out[..d * rows].fill(0.0);
    for c in 0..d {
        let x = &mut out[c * rows..(c + 1) * rows];
        x[r + c] = 1.0;
        for k in (0..r).rev() {
            let w = tau[k] * a[k..].iter().zip(&x[k..]).map(|(v, xi)| v[k] * xi).sum::<f64>();
            for (v, xi) in a[k..].iter().zip(&mut x[k..]) {
                *xi -= w * v[k];
            }
        }
    }
}

/// Largest eigenvalue of the symmetric `n x n` matrix `a` (destroyed), by cyclic Jacobi
/// rotations: accurate to round-off, no allocation.
pub(crate) fn max_symmetric_eigenvalue(a: &mut [f64], n: usize) -> f64 {
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|j| (0..n).filter(move |&i| i != j).map(move |i| (i, j)))
            .map(|(i, j)| a[i + n * j] * a[i + n * j])
            .sum();
        let diag: f64 = (0..n).map(|i| a[i + n * i] * a[i + n * i]).sum();
        if off <= f64::EPSILON * f64::EPSILON * diag {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[p + n * q];
                if apq == 0.0 {
                    continue;
                }
                let theta = (a[q + n * q] - a[p + n * p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (1.0 + theta * theta).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k + n * p], a[k + n * q]);
                    a[k + n * p] = c * akp - s * akq;
                    a[k + n * q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p + n * k], a[q + n * k]);
                    a[p + n * k] = c * apk - s * aqk;
                    a[q + n * k] = s * apk + c * aqk;
                }
            }
        }
    }
    (0..n).map(|i| a[i + n * i]).fold(f64::NEG_INFINITY, f64::max)
}

/// In-place factorisation `A = L D L^T` of a symmetric `N x N` matrix (`a[row][col]`, lower
/// triangle used): `L` unit lower triangular below the diagonal, the diagonal holding `1 / D`.
/// `false` if `A` is not numerically positive definite. Fixed sizes: the loops unroll; no
/// square roots and one division per column, because these small solves sit on the critical
/// path of every Newton step, where each long-latency operation counts.
pub(crate) fn ldl<const N: usize>(a: &mut [[f64; N]; N]) -> bool {
    // Right-looking: each pivot's column updates the trailing lower triangle at once, which the
    // compiler unrolls for the fixed size.
    for j in 0..N {
        let pivot = a[j][j];
        if pivot.is_nan() || pivot <= 0.0 {
            return false;
        }
        let inv = 1.0 / pivot;
        a[j][j] = inv;
        let column: [f64; N] = std::array::from_fn(|i| a[i][j]);
        for i in j + 1..N {
            let l = column[i] * inv;
            a[i][j] = l;
            for k in j + 1..=i {
                a[i][k] -= l * column[k];
            }
        }
    }
    true
}

/// Solves `L x = b` in place (`L` unit lower triangular from [`ldl`]).
pub(crate) fn ldl_forward<const N: usize>(l: &[[f64; N]; N], b: &mut [f64; N]) {
    for i in 0..N {
        b[i] -= (0..i).map(|k| l[i][k] * b[k]).sum::<f64>();
    }
}

/// Solves `L D L^T x = b` in place with the factor from [`ldl`].
pub(crate) fn ldl_solve<const N: usize>(l: &[[f64; N]; N], b: &mut [f64; N]) {
    ldl_forward(l, b);
    for i in 0..N {
        b[i] *= l[i][i];
    }
    for i in (0..N).rev() {
        b[i] -= (i + 1..N).map(|k| l[k][i] * b[k]).sum::<f64>();
    }
}

/// Writes `1 / U_jj` for the first `inv.len()` diagonal entries of `u` (column-major, leading
/// dimension `ld`). The divisions are independent of each other, so they overlap in the
/// pipeline; the triangular solves below then multiply, keeping long-latency divisions off their
/// chain of dependent steps.
pub(crate) fn reciprocal_diagonal(u: &[f64], ld: usize, inv: &mut [f64]) {
    for (j, inv) in inv.iter_mut().enumerate() {
        *inv = 1.0 / u[ld * j + j];
    }
}

/// Solves `U x = b` in place (`x` holds `b`, `q = x.len()` unknowns) for the upper triangle `U`
/// of `u` (column-major, leading dimension `ld`), a contiguous column at a time; `inv` holds
/// [`reciprocal_diagonal`].
pub(crate) fn solve_upper(u: &[f64], ld: usize, inv: &[f64], x: &mut [f64]) {
    for j in (0..x.len()).rev() {
        let col = &u[ld * j..ld * j + j];
        let (head, tail) = x.split_at_mut(j);
        tail[0] *= inv[j];
        axpy(-tail[0], col, head);
    }
}

/// Solves `U^T x = b` in place, as [`solve_upper`]: one dot product with each column of `U`.
pub(crate) fn solve_upper_transposed(u: &[f64], ld: usize, inv: &[f64], x: &mut [f64]) {
    for i in 0..x.len() {
        let col = &u[ld * i..ld * i + i];
        let (head, tail) = x.split_at_mut(i);
        tail[0] = (tail[0] - dot(col, head)) * inv[i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The per-solve maximum agrees with `f64::max` wherever its running maximum is a number: a
    /// NaN candidate is skipped, not propagated and not taken.
    #[test]
    fn running_maximum_skips_nan_candidates_as_f64_max_does() {
        let values = [0.5, f64::NAN, 3.0, -1.0, f64::NAN, 2.0];
        let ours = values.iter().fold(0.0, |m, &x| max(m, x));
        let std = values.iter().fold(0.0, |m: f64, &x| m.max(x));
        assert_eq!(ours, 3.0);
        assert_eq!(ours, std);
        assert_eq!(max(1.0, f64::NAN), 1.0);
        assert_eq!(max(-0.5, -0.25), -0.25);
        assert_eq!(max(f64::NEG_INFINITY, -1e300), -1e300);
    }

    #[test]
    fn jacobi_svd_orthogonalises_and_v_is_orthogonal() {
        let rows = 5;
        let mut a: Vec<f64> = (0..15).map(|i| ((i * 7 % 11) as f64) - 4.0).collect();
        let a0 = a.clone();
        let mut v = vec![0.0; 9];
        jacobi_svd(&mut a, rows, 3, &mut v);
        for i in 0..3 {
            for j in i + 1..3 {
                assert!(dot(&a[i * rows..(i + 1) * rows], &a[j * rows..(j + 1) * rows]).abs() < 1e-12);
            }
        }
        // a0 * v == a
        for j in 0..3 {
            for r in 0..rows {
                let s: f64 = (0..3).map(|k| a0[r + rows * k] * v[k + 3 * j]).sum();
                assert!((s - a[r + rows * j]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn complement_is_orthonormal_and_orthogonal_to_u() {
        let s = 0.5f64.sqrt();
        let u0 = [[s, 0.0], [s, 0.0], [0.0, 1.0], [0.0, 0.0]];
        let mut u: Vec<[f64; 6]> = u0.iter().map(|r| [r[0], r[1], 0.0, 0.0, 0.0, 0.0]).collect();
        let (mut tau, mut diag) = ([0.0; 6], [0.0; 6]);
        let mut out = vec![0.0; 8];
        householder_qr6(&mut u, 2, &mut tau, &mut diag);
        complement6(&u, 2, &tau, &mut out);
        let col = |c: usize| &out[c * 4..(c + 1) * 4];
        for c in 0..2 {
            assert!((norm(col(c)) - 1.0).abs() < 1e-15);
            for k in 0..2 {
                let along: f64 = (0..4).map(|i| col(c)[i] * u0[i][k]).sum();
                assert!(along.abs() < 1e-15);
            }
        }
        assert!(dot(col(0), col(1)).abs() < 1e-15);
    }

    /// A `rows x 6` matrix of full column rank, one row per array.
    fn full_rank_rows(rows: usize) -> Vec<[f64; 6]> {
        (0..rows)
            .map(|i| std::array::from_fn(|j| (((i * 6 + j) * 37 % 11) as f64 - 5.0) / 3.0))
            .collect()
    }

    /// `R^T R` is the factored matrix's Gram matrix, and the complement's columns are
    /// orthonormal and orthogonal to the factored columns.
    #[test]
    fn householder_factors_multiply_back() {
        let rows = 9;
        let a0 = full_rank_rows(rows);
        let mut a = a0.clone();
        let (mut tau, mut diag) = ([0.0; 6], [0.0; 6]);
        householder_qr6(&mut a, 6, &mut tau, &mut diag);
        let r = |k: usize, j: usize| match j {
            _ if j == k => diag[k],
            _ if j > k => a[k][j],
            _ => 0.0,
        };
        for j in 0..6 {
            for k in 0..6 {
                let gram: f64 = a0.iter().map(|row| row[j] * row[k]).sum();
                let rtr: f64 = (0..6).map(|i| r(i, j) * r(i, k)).sum();
                assert!((gram - rtr).abs() < 1e-13 * (1.0 + gram.abs()), "({j},{k})");
            }
        }
        let d = rows - 6;
        let mut n = vec![0.0; rows * d];
        complement6(&a, 6, &tau, &mut n);
        for c in 0..d {
            for e in 0..d {
                let want = if c == e { 1.0 } else { 0.0 };
                assert!((dot(&n[c * rows..(c + 1) * rows], &n[e * rows..(e + 1) * rows]) - want).abs() < 1e-14);
            }
            for j in 0..6 {
                let along: f64 = (0..rows).map(|i| a0[i][j] * n[c * rows + i]).sum();
                assert!(along.abs() < 1e-13);
            }
        }
    }

    /// Gram–Schmidt's `Q_1 R` gives back the matrix, with `Q_1` orthonormal; a zero column is
    /// refused.
    #[test]
    fn gram_schmidt_factors_multiply_back() {
        let rows = 9;
        let a0 = full_rank_rows(rows);
        let (mut q, mut r) = (a0.clone(), [[0.0; 6]; 6]);
        assert!(gram_schmidt6(&mut q, &mut r));
        for j in 0..6 {
            for k in 0..6 {
                let want = if j == k { 1.0 } else { 0.0 };
                assert!((q.iter().map(|row| row[j] * row[k]).sum::<f64>() - want).abs() < 1e-14);
                assert!(k >= j || r[j][k] == 0.0);
            }
            for i in 0..rows {
                let back: f64 = (0..=j).map(|k| q[i][k] * r[k][j]).sum();
                assert!((back - a0[i][j]).abs() < 1e-13, "({i},{j})");
            }
        }
        let mut zero = a0.clone();
        zero.iter_mut().for_each(|row| row[3] = 0.0);
        assert!(!gram_schmidt6(&mut zero, &mut r));
    }

    #[test]
    fn max_eigenvalue_of_known_matrix() {
        // [[2,1],[1,2]] has eigenvalues 1 and 3.
        let mut a = vec![2.0, 1.0, 1.0, 2.0];
        assert!((max_symmetric_eigenvalue(&mut a, 2) - 3.0).abs() < 1e-14);
        let mut d = vec![5.0, 0.0, 0.0, -1.0];
        assert_eq!(max_symmetric_eigenvalue(&mut d, 2), 5.0);
    }

    #[test]
    fn ldl_solves_and_refuses_indefinite() {
        let mut a = [[4.0, 2.0, 0.0], [2.0, 3.0, 1.0], [0.0, 1.0, 5.0]];
        assert!(ldl(&mut a));
        let mut b = [2.0, 2.0, 5.0];
        ldl_solve(&a, &mut b);
        // [[4,2,0],[2,3,1],[0,1,5]] x = [2,2,5] -> x = [0.5, 0, 1]
        assert!(
            (b[0] - 0.5).abs() < 1e-15 && b[1].abs() < 1e-15 && (b[2] - 1.0).abs() < 1e-15,
            "{b:?}"
        );
        let mut bad = [[1.0, 2.0], [2.0, 1.0]];
        assert!(!ldl(&mut bad));
    }

    #[test]
    fn givens_zeroes_second_component() {
        let (c, s) = givens(3.0, 4.0);
        let (mut x, mut y) = ([3.0], [4.0]);
        rotate(c, s, &mut x, &mut y);
        assert!((x[0] - 5.0).abs() < 1e-15 && y[0].abs() < 1e-15);
    }
}
