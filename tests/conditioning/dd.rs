//! Double-double arithmetic (an unevaluated sum `hi + lo` of two `f64`, about 106 bits), from
//! the error-free transformations: Knuth's two-sum and the FMA product. Enough for the
//! reference solutions of `tests/conditioning.rs`: `+ - * /`, `sqrt`, and a dense linear solve.

use std::ops::{Add, Div, Mul, Neg, Sub};

#[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd)]
pub struct Dd {
    pub hi: f64,
    pub lo: f64,
}

/// `a + b` exactly as `s + e`.
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `s + e` with `|e| <= ulp(s) / 2`, for `|a| >= |b|`.
fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

impl Dd {
    pub const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };

    pub fn from(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }

    /// The nearest `f64`.
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    pub fn abs(self) -> Dd {
        if self.hi < 0.0 { -self } else { self }
    }

    pub fn sqrt(self) -> Dd {
        if self.hi <= 0.0 {
            return Dd::ZERO;
        }
        // One Newton step on the f64 root doubles its digits.
        let x = self.hi.sqrt();
        let (p, e) = (x * x, x.mul_add(x, -(x * x)));
        let r = (self - Dd { hi: p, lo: e }).hi / (2.0 * x);
        let (hi, lo) = quick_two_sum(x, r);
        Dd { hi, lo }
    }
}

impl Add for Dd {
    type Output = Dd;
    fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        let (t, f) = two_sum(self.lo, o.lo);
        let (s, e) = quick_two_sum(s, e + t);
        let (hi, lo) = quick_two_sum(s, e + f);
        Dd { hi, lo }
    }
}

impl Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Sub for Dd {
    type Output = Dd;
    fn sub(self, o: Dd) -> Dd {
        self + (-o)
    }
}

impl Mul for Dd {
    type Output = Dd;
    fn mul(self, o: Dd) -> Dd {
        let p = self.hi * o.hi;
        let e = self.hi.mul_add(o.hi, -p);
        let e = e + (self.hi * o.lo + self.lo * o.hi);
        let (hi, lo) = quick_two_sum(p, e);
        Dd { hi, lo }
    }
}

impl Div for Dd {
    type Output = Dd;
    fn div(self, o: Dd) -> Dd {
        // Long division: two f64 quotient digits and a correction.
        let q1 = self.hi / o.hi;
        let r = self - o * Dd::from(q1);
        let q2 = r.hi / o.hi;
        let r = r - o * Dd::from(q2);
        let q3 = r.hi / o.hi;
        let (hi, lo) = quick_two_sum(q1, q2);
        Dd { hi, lo } + Dd::from(q3)
    }
}

/// `sum a_k b_k` in double-double.
pub fn dot(a: &[Dd], b: &[Dd]) -> Dd {
    a.iter().zip(b).fold(Dd::ZERO, |s, (&x, &y)| s + x * y)
}

pub fn norm(a: &[Dd]) -> Dd {
    dot(a, a).sqrt()
}

/// Solves the dense `n x n` system `a x = b` (`a[row][col]`) by Gaussian elimination with
/// partial pivoting; `None` if a pivot is zero.
pub fn solve(mut a: Vec<Vec<Dd>>, mut b: Vec<Dd>) -> Option<Vec<Dd>> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i][k].abs().partial_cmp(&a[j][k].abs()).unwrap())?;
        if a[p][k].hi == 0.0 {
            return None;
        }
        a.swap(k, p);
        b.swap(k, p);
        let (pivot_rows, rest) = a.split_at_mut(k + 1);
        let pivot = &pivot_rows[k];
        for (i, row) in rest.iter_mut().enumerate() {
            let l = row[k] / pivot[k];
            if l.hi == 0.0 {
                continue;
            }
            for (x, &p) in row[k..].iter_mut().zip(&pivot[k..]) {
                *x = *x - l * p;
            }
            b[k + 1 + i] = b[k + 1 + i] - l * b[k];
        }
    }
    for k in (0..n).rev() {
        let s = (k + 1..n).fold(b[k], |s, j| s - a[k][j] * b[j]);
        b[k] = s / a[k][k];
    }
    Some(b)
}
