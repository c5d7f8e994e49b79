//! Banded LU with partial pivoting and sparse row products, for the shift-invert
//! eigensolver and its Newton polish. Rotor matrices from chained beam elements have
//! half-bandwidth 7, so a solve costs O(n b) and a factorization O(n b^2) instead of
//! O(n^3). The LU is generic over real and complex scalars ([`Scalar`]).

use std::ops::{Add, Div, Mul, Neg, Sub};

use faer::Mat;
use num_complex::Complex64;

use crate::error::{Result, RotorError};

/// A field the band LU works in: `f64` or `Complex64`.
pub(crate) trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + From<f64>
{
    /// Modulus.
    fn mag(self) -> f64;
    /// Squared modulus (no square root: for pivot search).
    fn mag2(self) -> f64;
    /// `self * s` for a real `s`.
    fn scale(self, s: f64) -> Self;
}

impl Scalar for f64 {
    #[inline]
    fn mag(self) -> f64 {
        self.abs()
    }
    #[inline]
    fn mag2(self) -> f64 {
        self * self
    }
    #[inline]
    fn scale(self, s: f64) -> Self {
        self * s
    }
}

impl Scalar for Complex64 {
    #[inline]
    fn mag(self) -> f64 {
        self.norm()
    }
    #[inline]
    fn mag2(self) -> f64 {
        self.norm_sqr()
    }
    #[inline]
    fn scale(self, s: f64) -> Self {
        self * s
    }
}

/// LU factors of a band matrix in LAPACK `gbtrf` layout (column-major band storage,
/// row interchanges applied as they occur).
pub(crate) struct BandLu<T> {
    n: usize,
    kl: usize,
    ku: usize,
    ld: usize,
    ab: Vec<T>,
    piv: Vec<usize>,
}

impl<T: Scalar> BandLu<T> {
    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        // row offset kl + ku + i - j, always in [0, 2 kl + ku]
        (self.kl + self.ku + i - j) + j * self.ld
    }

    fn empty(n: usize, kl: usize, ku: usize) -> Self {
        let ld = 2 * kl + ku + 1;
        Self {
            n,
            kl,
            ku,
            ld,
            ab: vec![T::from(0.0); ld * n],
            piv: vec![0; n],
        }
    }

    /// Factors the square matrix `a` with bandwidths `(kl, ku)`; `what` names it in errors.
    ///
    /// Cost: O(n^2) to read the dense matrix plus O(n kl (kl + ku)).
    #[cfg(test)]
    pub(crate) fn factor(a: &Mat<f64>, kl: usize, ku: usize, what: &str) -> Result<Self>
    where
        T: From<f64>,
    {
        let n = a.nrows();
        let mut lu = Self::empty(n, kl, ku);
        for j in 0..n {
            let lo = j.saturating_sub(ku);
            let hi = (j + kl).min(n - 1);
            for i in lo..=hi {
                let k = lu.idx(i, j);
                lu.ab[k] = T::from(a[(i, j)]);
            }
        }
        let scale = lu.ab.iter().map(|v| v.mag()).fold(0.0, f64::max);
        lu.factor_in_place(scale)
            .map_err(|(pivot, value)| RotorError::Singular {
                what: what.to_string(),
                pivot,
                size: n,
                value,
            })?;
        Ok(lu)
    }

    /// Factors `sum_k c_k A_k` for sparse `A_k` sharing the bandwidths `(kl, ku)`, filled
    /// straight into band storage. Cost O(nnz) to fill plus O(n kl (kl + ku)).
    ///
    /// With `strict`, a pivot below `n eps max|a_ij|` is an error (the matrix is singular
    /// to working precision); without, only an exactly zero or non-finite pivot is (for
    /// inverse iteration, which wants nearly singular matrices).
    pub(crate) fn factor_combination(
        n: usize,
        kl: usize,
        ku: usize,
        terms: &[(&Csr, T)],
        strict: bool,
        what: &dyn Fn() -> String,
    ) -> Result<Self> {
        let mut lu = Self::empty(n, kl, ku);
        for (a, c) in terms {
            for i in 0..n {
                for k in a.start[i]..a.start[i + 1] {
                    let p = lu.idx(i, a.col[k]);
                    lu.ab[p] = lu.ab[p] + c.scale(a.val[k]);
                }
            }
        }
        let scale = if strict {
            lu.ab.iter().map(|v| v.mag()).fold(0.0, f64::max)
        } else {
            0.0
        };
        lu.factor_in_place(scale)
            .map_err(|(pivot, value)| RotorError::Singular {
                what: what(),
                pivot,
                size: n,
                value,
            })?;
        Ok(lu)
    }

    /// LU in place; a pivot at or below `n eps scale` fails with its `(index, value)`.
    fn factor_in_place(&mut self, scale: f64) -> std::result::Result<(), (usize, f64)> {
        let n = self.n;
        let (kl, ku) = (self.kl, self.ku);
        for j in 0..n {
            let last = (j + kl).min(n - 1);
            let mut p = j;
            let mut best = self.ab[self.idx(j, j)].mag2();
            for i in j + 1..=last {
                let v = self.ab[self.idx(i, j)].mag2();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            self.piv[j] = p;
            let best = best.sqrt();
            if best <= f64::EPSILON * scale * (n as f64) || best == 0.0 || !best.is_finite() {
                return Err((j, best));
            }
            let cmax = (j + kl + ku).min(n - 1);
            if p != j {
                for c in j..=cmax {
                    let (x, y) = (self.idx(j, c), self.idx(p, c));
                    self.ab.swap(x, y);
                }
            }
            let pivot = self.ab[self.idx(j, j)];
            let inv = T::from(1.0) / pivot;
            // column j below the diagonal: contiguous at d + 1 ..= d + (last - j)
            let d = self.idx(j, j);
            let len = last - j;
            for k in 1..=len {
                self.ab[d + k] = self.ab[d + k] * inv;
            }
            // rank-1 update of columns j+1..=cmax, each a contiguous run of `len` rows
            for c in j + 1..=cmax {
                let top = self.idx(j, c);
                // the L column [d+1, d+len] lies before the target run [top+1, top+len]
                let (head, tail) = self.ab.split_at_mut(top + 1);
                let ajc = head[top];
                let lcol = &head[d + 1..d + 1 + len];
                for (a, &l) in tail[..len].iter_mut().zip(lcol) {
                    *a = *a - l * ajc;
                }
            }
        }
        Ok(())
    }

    /// Solves `A x = b` in place. Cost: O(n (2 kl + ku)).
    #[allow(clippy::needless_range_loop, reason = "band indices")]
    pub(crate) fn solve_in_place(&self, b: &mut [T]) {
        let n = self.n;
        for j in 0..n {
            let p = self.piv[j];
            if p != j {
                b.swap(j, p);
            }
            let bj = b[j];
            if bj.mag2() != 0.0 {
                for i in j + 1..=(j + self.kl).min(n - 1) {
                    b[i] = b[i] - self.ab[self.idx(i, j)] * bj;
                }
            }
        }
        for j in (0..n).rev() {
            b[j] = b[j] / self.ab[self.idx(j, j)];
            let bj = b[j];
            let lo = j.saturating_sub(self.kl + self.ku);
            for i in lo..j {
                b[i] = b[i] - self.ab[self.idx(i, j)] * bj;
            }
        }
    }
}

/// A sparse square matrix in compressed rows, for products with banded rotor matrices.
#[derive(Debug, Clone)]
pub(crate) struct Csr {
    n: usize,
    start: Vec<usize>,
    col: Vec<usize>,
    val: Vec<f64>,
}

impl Csr {
    /// The nonzeros of a dense square matrix. Cost O(n^2).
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
        Self {
            n: a.nrows(),
            start,
            col,
            val,
        }
    }

    /// From `(row, col, value)` triplets (duplicates summed in the order given, exact
    /// zeros kept out). A counting sort by row, then a sort of each (short) row by
    /// column. Cost O(t + sum_rows r log r) for t triplets.
    pub(crate) fn from_triplets(n: usize, t: Vec<(usize, usize, f64)>) -> Self {
        let mut first = vec![0usize; n + 1];
        for &(i, _, _) in &t {
            first[i + 1] += 1;
        }
        for i in 0..n {
            first[i + 1] += first[i];
        }
        let mut next = first.clone();
        // (column, position in the input, value)
        let mut bucket = vec![(0usize, 0usize, 0.0f64); t.len()];
        for (seq, (i, j, v)) in t.into_iter().enumerate() {
            bucket[next[i]] = (j, seq, v);
            next[i] += 1;
        }
        let mut start = Vec::with_capacity(n + 1);
        start.push(0);
        let (mut col, mut val) = (
            Vec::with_capacity(bucket.len()),
            Vec::with_capacity(bucket.len()),
        );
        for i in 0..n {
            let row = &mut bucket[first[i]..first[i + 1]];
            // duplicates are summed in the order they were given (no allocation)
            row.sort_unstable_by_key(|&(j, seq, _)| (j, seq));
            let mut k = 0;
            while k < row.len() {
                let j = row[k].0;
                let mut sum = 0.0;
                while k < row.len() && row[k].0 == j {
                    sum += row[k].2;
                    k += 1;
                }
                // drop exact zeros (e.g. cancelled or all-zero blocks)
                if sum != 0.0 {
                    col.push(j);
                    val.push(sum);
                }
            }
            start.push(col.len());
        }
        Self { n, start, col, val }
    }

    /// Dimension.
    pub(crate) fn n(&self) -> usize {
        self.n
    }

    /// Lower and upper bandwidth (exact zeros are not stored).
    pub(crate) fn bandwidth(&self) -> (usize, usize) {
        let (mut kl, mut ku) = (0, 0);
        for i in 0..self.n {
            for k in self.start[i]..self.start[i + 1] {
                let j = self.col[k];
                if i > j {
                    kl = kl.max(i - j);
                } else {
                    ku = ku.max(j - i);
                }
            }
        }
        (kl, ku)
    }

    /// Largest absolute row sum (the infinity norm).
    pub(crate) fn norm_inf(&self) -> f64 {
        (0..self.n)
            .map(|i| {
                self.val[self.start[i]..self.start[i + 1]]
                    .iter()
                    .map(|v| v.abs())
                    .sum()
            })
            .fold(0.0, f64::max)
    }

    /// `y += s A x`.
    pub(crate) fn mul_add<T: Scalar>(&self, x: &[T], s: T, y: &mut [T]) {
        for (i, yi) in y.iter_mut().enumerate() {
            let mut acc = T::from(0.0);
            for k in self.start[i]..self.start[i + 1] {
                acc = acc + x[self.col[k]].scale(self.val[k]);
            }
            *yi = *yi + s * acc;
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
        let csr = Csr::from_dense(&a);
        let (kl, ku) = csr.bandwidth();
        assert_eq!((kl, ku), (2, 2));
        let lu = BandLu::<f64>::factor(&a, kl, ku, "test").unwrap();
        let x: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 2.0).collect();
        let mut b = vec![0.0; n];
        csr.mul_add(&x, 1.0, &mut b);
        lu.solve_in_place(&mut b);
        for i in 0..n {
            assert!(
                (b[i] - x[i]).abs() < 1e-12 * 3.0,
                "{i}: {} vs {}",
                b[i],
                x[i]
            );
        }
        // complex combination a + i a = (1 + i) a
        let lc = BandLu::<Complex64>::factor_combination(
            n,
            kl,
            ku,
            &[(&csr, Complex64::new(1.0, 1.0))],
            true,
            &|| "test".into(),
        )
        .unwrap();
        let mut bc = vec![Complex64::new(0.0, 0.0); n];
        let xc: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, -v)).collect();
        csr.mul_add(&xc, Complex64::new(1.0, 1.0), &mut bc);
        lc.solve_in_place(&mut bc);
        for i in 0..n {
            assert!((bc[i] - xc[i]).norm() < 1e-11);
        }
        let t = Csr::from_triplets(3, vec![(0, 1, 2.0), (2, 0, 1.0), (0, 1, 1.0), (1, 1, 0.0)]);
        assert_eq!(t.bandwidth(), (2, 1));
        let mut y = vec![0.0; 3];
        t.mul_add(&[1.0, 1.0, 1.0], 1.0, &mut y);
        assert_eq!(y, vec![3.0, 0.0, 1.0]);
    }
}
