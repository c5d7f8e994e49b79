//! Banded LU with partial pivoting and sparse row products, for the shift-invert
//! eigensolver. Rotor matrices from chained beam elements have half-bandwidth 7, so a
//! solve costs O(n b) and a factorization O(n b^2) instead of O(n^3).

use faer::Mat;

use crate::error::{Result, RotorError};

/// Lower and upper bandwidth of a dense square matrix (exact zeros outside the band).
pub(crate) fn bandwidth(a: &Mat<f64>) -> (usize, usize) {
    let (mut kl, mut ku) = (0, 0);
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            if a[(i, j)] != 0.0 {
                if i > j {
                    kl = kl.max(i - j);
                } else {
                    ku = ku.max(j - i);
                }
            }
        }
    }
    (kl, ku)
}

/// LU factors of a band matrix in LAPACK `gbtrf` layout (column-major band storage,
/// row interchanges applied as they occur).
pub(crate) struct BandLu {
    n: usize,
    kl: usize,
    ku: usize,
    ld: usize,
    ab: Vec<f64>,
    piv: Vec<usize>,
}

impl BandLu {
    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        // row offset kl + ku + i - j, always in [0, 2 kl + ku]
        (self.kl + self.ku + i - j) + j * self.ld
    }

    /// Factors the square matrix `a` with bandwidths `(kl, ku)`; `what` names it in errors.
    ///
    /// Cost: O(n kl (kl + ku)).
    pub(crate) fn factor(a: &Mat<f64>, kl: usize, ku: usize, what: &str) -> Result<Self> {
        let n = a.nrows();
        let ld = 2 * kl + ku + 1;
        let mut lu = Self {
            n,
            kl,
            ku,
            ld,
            ab: vec![0.0; ld * n],
            piv: vec![0; n],
        };
        let scale = (0..n)
            .map(|j| (0..n).map(|i| a[(i, j)].abs()).fold(0.0, f64::max))
            .fold(0.0, f64::max);
        for j in 0..n {
            let lo = j.saturating_sub(ku);
            let hi = (j + kl).min(n - 1);
            for i in lo..=hi {
                let k = lu.idx(i, j);
                lu.ab[k] = a[(i, j)];
            }
        }
        for j in 0..n {
            let last = (j + kl).min(n - 1);
            let mut p = j;
            let mut best = lu.ab[lu.idx(j, j)].abs();
            for i in j + 1..=last {
                let v = lu.ab[lu.idx(i, j)].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            lu.piv[j] = p;
            if best <= f64::EPSILON * scale * (n as f64) || !best.is_finite() {
                return Err(RotorError::Singular {
                    what: what.to_string(),
                    pivot: j,
                    size: n,
                    value: best,
                });
            }
            let cmax = (j + kl + ku).min(n - 1);
            if p != j {
                for c in j..=cmax {
                    let (x, y) = (lu.idx(j, c), lu.idx(p, c));
                    lu.ab.swap(x, y);
                }
            }
            let pivot = lu.ab[lu.idx(j, j)];
            for i in j + 1..=last {
                let kij = lu.idx(i, j);
                let l = lu.ab[kij] / pivot;
                lu.ab[kij] = l;
                if l != 0.0 {
                    for c in j + 1..=cmax {
                        let (a_jc, a_ic) = (lu.idx(j, c), lu.idx(i, c));
                        lu.ab[a_ic] -= l * lu.ab[a_jc];
                    }
                }
            }
        }
        Ok(lu)
    }

    /// Solves `A x = b` in place. Cost: O(n (2 kl + ku)).
    #[allow(clippy::needless_range_loop, reason = "band indices")]
    pub(crate) fn solve_in_place(&self, b: &mut [f64]) {
        let n = self.n;
        for j in 0..n {
            let p = self.piv[j];
            if p != j {
                b.swap(j, p);
            }
            let bj = b[j];
            if bj != 0.0 {
                for i in j + 1..=(j + self.kl).min(n - 1) {
                    b[i] -= self.ab[self.idx(i, j)] * bj;
                }
            }
        }
        for j in (0..n).rev() {
            b[j] /= self.ab[self.idx(j, j)];
            let bj = b[j];
            let lo = j.saturating_sub(self.kl + self.ku);
            for i in lo..j {
                b[i] -= self.ab[self.idx(i, j)] * bj;
            }
        }
    }
}

/// A sparse matrix in compressed rows, for products with banded rotor matrices.
pub(crate) struct Csr {
    start: Vec<usize>,
    col: Vec<usize>,
    val: Vec<f64>,
}

impl Csr {
    pub(crate) fn from_dense(a: &Mat<f64>) -> Self {
        let mut start = vec![0];
        let (mut col, mut val) = (Vec::new(), Vec::new());
        for i in 0..a.nrows() {
            for j in 0..a.ncols() {
                let v = a[(i, j)];
                if v != 0.0 {
                    col.push(j);
                    val.push(v);
                }
            }
            start.push(col.len());
        }
        Self { start, col, val }
    }

    /// `y += s A x`.
    pub(crate) fn mul_add(&self, x: &[f64], s: f64, y: &mut [f64]) {
        for (i, yi) in y.iter_mut().enumerate() {
            let mut acc = 0.0;
            for k in self.start[i]..self.start[i + 1] {
                acc += self.val[k] * x[self.col[k]];
            }
            *yi += s * acc;
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, reason = "tests")]
    use super::*;

    #[test]
    fn band_lu_matches_dense_solution() {
        let n = 12;
        let a = Mat::from_fn(n, n, |i, j| {
            let d = i as isize - j as isize;
            if d.abs() > 2 {
                0.0
            } else if d == 0 {
                0.1 * (i as f64 + 1.0)
            } else {
                1.0 + 0.3 * (i * 7 + j * 3) as f64 % 1.7
            }
        });
        let (kl, ku) = bandwidth(&a);
        assert_eq!((kl, ku), (2, 2));
        let lu = BandLu::factor(&a, kl, ku, "test").unwrap();
        let x: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 2.0).collect();
        let mut b = vec![0.0; n];
        Csr::from_dense(&a).mul_add(&x, 1.0, &mut b);
        lu.solve_in_place(&mut b);
        for i in 0..n {
            assert!(
                (b[i] - x[i]).abs() < 1e-12 * 3.0,
                "{i}: {} vs {}",
                b[i],
                x[i]
            );
        }
    }
}
