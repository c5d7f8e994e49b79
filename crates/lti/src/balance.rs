//! Parlett-Reinsch diagonal balancing (spec 7.22, 8.9 step 1; EISPACK BALANC).
//!
//! A diagonal similarity `D^-1 A D` with `D` a power of two on every diagonal
//! entry, chosen so that each row and the matching column have about the same
//! 1-norm. Powers of two make the transform exact in floating point, so
//! eigenvalues are untouched while their computed accuracy often improves a lot.

use faer::Mat;

use crate::error::Result;
use crate::state_space::StateSpace;

/// The outcome of balancing: `balanced = D^-1 A D` with `D = diag(scale)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Balancing {
    /// The diagonal of `D` (all powers of two).
    pub scale: Vec<f64>,
    /// The balanced matrix `D^-1 A D`.
    pub balanced: Mat<f64>,
}

impl Balancing {
    /// The transform `T = D^-1` of the spec's `w = T x` and its inverse `D`.
    pub fn transform(&self) -> (Mat<f64>, Mat<f64>) {
        let n = self.scale.len();
        let t = Mat::from_fn(n, n, |i, j| if i == j { 1.0 / self.scale[i] } else { 0.0 });
        let t_inv = Mat::from_fn(n, n, |i, j| if i == j { self.scale[i] } else { 0.0 });
        (t, t_inv)
    }
}

/// Balances a square matrix (no permutations, radix 2, 1-norms as in Parlett and Reinsch).
/// Rows and columns with a non-finite norm are left as they are.
///
/// Cost: O(n^2) per sweep; a handful of sweeps in practice.
pub fn balance(a: &Mat<f64>) -> Balancing {
    const RADIX: f64 = 2.0;
    let n = a.nrows();
    let mut m = a.clone();
    let mut scale = vec![1.0; n];
    // Each sweep either shrinks some row+column norm by 5 % or stops; the sweep cap
    // only guards against pathological input (it is never reached on finite data).
    for _sweep in 0..200 {
        let mut changed = false;
        for i in 0..n {
            let (mut c, mut r) = (0.0_f64, 0.0_f64);
            for j in 0..n {
                if j != i {
                    c += m[(j, i)].abs();
                    r += m[(i, j)].abs();
                }
            }
            // A zero row or column needs no scaling; an infinite or NaN norm has no
            // power of two that balances it (the scaling loops below would never end),
            // and the eigensolver refuses the matrix anyway.
            if c == 0.0 || r == 0.0 || !c.is_finite() || !r.is_finite() {
                continue;
            }
            let sum = c + r;
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / RADIX {
                cc *= RADIX;
                rr /= RADIX;
                f *= RADIX;
            }
            while cc >= rr * RADIX {
                cc /= RADIX;
                rr *= RADIX;
                f /= RADIX;
            }
            if cc + rr < 0.95 * sum {
                changed = true;
                scale[i] *= f;
                for j in 0..n {
                    m[(i, j)] /= f;
                }
                for j in 0..n {
                    m[(j, i)] *= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    Balancing { scale, balanced: m }
}

/// Balances the `A` matrix of a system and applies the same similarity to `B` and `C`.
pub fn balance_state_space(sys: &StateSpace) -> Result<(StateSpace, Balancing)> {
    let bal = balance(sys.a());
    let (t, t_inv) = bal.transform();
    Ok((sys.transformed(&t, &t_inv)?, bal))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A matrix with an infinite entry (a rotor spun at 1e308 rad/s) used to loop for
    /// ever in the power-of-two search; it is returned unscaled where its norms are not
    /// finite, and the eigensolver then refuses it.
    #[test]
    fn non_finite_entries_end_the_balancing_and_the_eigensolver_refuses_them() {
        for bad in [f64::INFINITY, f64::NAN] {
            let a = Mat::from_fn(3, 3, |i, j| {
                [[1.0, bad, 0.0], [1.0, 2.0, 1e4], [0.0, 1e-4, 3.0]][i][j]
            });
            let bal = balance(&a);
            assert_eq!(bal.scale.len(), 3);
            assert!(crate::eigen::eigenvalues(&a).is_err());
        }
    }

    #[test]
    fn balancing_is_an_exact_similarity_and_evens_norms() {
        let a = Mat::from_fn(3, 3, |i, j| {
            [[1.0, 1e6, 0.0], [1e-6, 2.0, 1e4], [0.0, 1e-4, 3.0]][i][j]
        });
        let bal = balance(&a);
        for s in &bal.scale {
            assert_eq!(s.log2().fract(), 0.0, "scale {s} is not a power of two");
        }
        let (t, t_inv) = bal.transform();
        let rebuilt = &t_inv * &bal.balanced * &t;
        for i in 0..3 {
            for j in 0..3 {
                assert!((rebuilt[(i, j)] - a[(i, j)]).abs() <= 1e-12 * a[(i, j)].abs().max(1.0));
            }
        }
        let off = |m: &Mat<f64>| -> f64 {
            (0..3)
                .flat_map(|i| (0..3).map(move |j| (i, j)))
                .filter(|(i, j)| i != j)
                .map(|(i, j)| m[(i, j)].abs())
                .fold(0.0, f64::max)
        };
        assert!(off(&bal.balanced) < 1e-3 * off(&a));
    }
}
