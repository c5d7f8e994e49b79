//! Small dense linear-algebra helpers on top of faer, shared by the modules of this crate.

use faer::Mat;
use faer::linalg::solvers::{PartialPivLu, Solve};
use num_complex::Complex64;

use crate::error::{LtiError, Result};

/// Pivot ratio below which a factorization is reported as singular.
///
/// `min |u_ii| / max |u_ii|` of the LU factor is a cheap lower estimate of the
/// reciprocal condition number; below `n * eps` the solution carries no digits.
fn singular_threshold(n: usize) -> f64 {
    (n.max(1) as f64) * f64::EPSILON
}

/// Solves `a x = b` for real matrices by LU with partial pivoting.
///
/// `what` names the matrix in the error ("I - 0.5 tau A").
/// Cost: `2/3 n^3 + 2 n^2 m` flops.
pub fn solve(a: &Mat<f64>, b: &Mat<f64>, what: &str) -> Result<Mat<f64>> {
    // Row equilibration first: a badly scaled but regular matrix (states of very
    // different speed) must not look singular to the pivot-ratio test.
    let scale = row_scales(a.nrows(), |i| {
        (0..a.ncols()).map(|j| a[(i, j)].abs()).fold(0.0, f64::max)
    });
    let a_eq = Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * scale[i]);
    let b_eq = Mat::from_fn(b.nrows(), b.ncols(), |i, j| b[(i, j)] * scale[i]);
    let lu = PartialPivLu::new(a_eq.as_ref());
    let rcond = pivot_ratio((0..a.nrows()).map(|i| lu.U()[(i, i)].abs()));
    if a.nrows() > 0 && rcond <= singular_threshold(a.nrows()) {
        return Err(LtiError::Singular {
            what: what.to_string(),
            rcond,
        });
    }
    Ok(lu.solve(&b_eq))
}

/// `1 / max_j |a_ij|` per row (1 for a zero row, which the pivot test then catches).
fn row_scales(rows: usize, row_max: impl Fn(usize) -> f64) -> Vec<f64> {
    (0..rows)
        .map(|i| {
            let m = row_max(i);
            if m > 0.0 && m.is_finite() {
                1.0 / m
            } else {
                1.0
            }
        })
        .collect()
}

/// Solves `a x = b` for complex matrices by LU with partial pivoting.
pub fn solve_complex(a: &Mat<Complex64>, b: &Mat<Complex64>, what: &str) -> Result<Mat<Complex64>> {
    let scale = row_scales(a.nrows(), |i| {
        (0..a.ncols()).map(|j| a[(i, j)].norm()).fold(0.0, f64::max)
    });
    let a_eq = Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * scale[i]);
    let b_eq = Mat::from_fn(b.nrows(), b.ncols(), |i, j| b[(i, j)] * scale[i]);
    let lu = PartialPivLu::new(a_eq.as_ref());
    let rcond = pivot_ratio((0..a.nrows()).map(|i| lu.U()[(i, i)].norm()));
    if a.nrows() > 0 && rcond <= singular_threshold(a.nrows()) {
        return Err(LtiError::Singular {
            what: what.to_string(),
            rcond,
        });
    }
    Ok(lu.solve(&b_eq))
}

fn pivot_ratio(pivots: impl Iterator<Item = f64>) -> f64 {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for p in pivots {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    if hi == 0.0 || !lo.is_finite() {
        0.0
    } else {
        lo / hi
    }
}

/// The real matrix `m` as a complex one.
pub fn to_complex(m: &Mat<f64>) -> Mat<Complex64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| Complex64::new(m[(i, j)], 0.0))
}

/// Errors unless `a` is square; returns its size. `purpose` completes the message
/// ("square (the exponential needs n x n)").
pub fn check_square(name: &'static str, a: &Mat<f64>, purpose: &str) -> Result<usize> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(LtiError::Dimension {
            name,
            rows: n,
            cols: a.ncols(),
            expected: purpose.into(),
        });
    }
    Ok(n)
}

/// Identity matrix of size n.
pub fn identity(n: usize) -> Mat<f64> {
    Mat::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.0 })
}

/// Largest absolute entry (0 for an empty matrix).
pub fn max_abs(m: &Mat<f64>) -> f64 {
    let mut best = 0.0_f64;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            best = best.max(m[(i, j)].abs());
        }
    }
    best
}
