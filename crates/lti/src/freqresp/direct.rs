//! The reference method: a complex LU factorization of `sI - A` per point.

use faer::Mat;
use num_complex::Complex64;

use crate::error::Result;
use crate::linalg::{solve_complex, to_complex};
use crate::state_space::StateSpace;

/// `C (sI - A)^-1 B + D` at one complex point `s`, as a p x m matrix.
///
/// Cost: O(n^3). For many points use [`super::frequency_response`].
pub fn evaluate(sys: &StateSpace, s: Complex64) -> Result<Mat<Complex64>> {
    let n = sys.states();
    let a = sys.a();
    let shifted = Mat::from_fn(n, n, |i, j| {
        let diag = if i == j { s } else { Complex64::new(0.0, 0.0) };
        diag - a[(i, j)]
    });
    let x = solve_complex(
        &shifted,
        &to_complex(sys.b()),
        &format!("sI - A at s = {s}"),
    )?;
    let cx = to_complex(sys.c()) * x;
    let d = sys.d();
    Ok(Mat::from_fn(sys.outputs(), sys.inputs(), |i, j| {
        cx[(i, j)] + d[(i, j)]
    }))
}

/// Flat `[k][output][input]` values at every point.
pub(super) fn response(sys: &StateSpace, points: &[Complex64]) -> Result<Vec<Complex64>> {
    let (p, m) = (sys.outputs(), sys.inputs());
    let mut values = Vec::with_capacity(points.len() * p * m);
    for &s in points {
        let h = evaluate(sys, s)?;
        for i in 0..p {
            for j in 0..m {
                values.push(h[(i, j)]);
            }
        }
    }
    Ok(values)
}
