//! Real polynomials with coefficients stored highest power first (as in the model files).
//!
//! Arithmetic (`+`, `-`, `*` on values and references, [`Polynomial::scale`],
//! [`Polynomial::div_rem`], [`Polynomial::derivative`]), roots by companion-matrix
//! eigenvalues ([`Polynomial::roots`]), expansion of a conjugate-closed root set
//! ([`Polynomial::from_roots`]) and the characteristic polynomial of a matrix by a
//! Hessenberg recurrence ([`characteristic_polynomial`]).

use std::ops::{Add, Mul, Neg, Sub};

use faer::Mat;
use num_complex::Complex64;

use crate::error::{LtiError, Result};

/// A real polynomial `c[0] s^n + c[1] s^(n-1) + ... + c[n]`.
///
/// Coefficients are stored highest power first, matching the model-file
/// convention and the book's printed transfer functions.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Polynomial {
    coeffs: Vec<f64>,
}

impl Polynomial {
    /// A polynomial from coefficients, highest power first. Leading zeros are kept
    /// as given; [`Polynomial::trimmed`] removes them.
    pub fn new(coeffs: Vec<f64>) -> Self {
        Self { coeffs }
    }

    /// A polynomial from coefficients, lowest power first (`c[0] + c[1] s + ...`),
    /// the order of the book's `alpha_i`, `beta_i` sums.
    pub fn from_ascending(mut coeffs: Vec<f64>) -> Self {
        coeffs.reverse();
        Self { coeffs }
    }

    /// The constant polynomial `c`.
    pub fn constant(c: f64) -> Self {
        Self { coeffs: vec![c] }
    }

    /// The zero polynomial.
    pub fn zero() -> Self {
        Self::constant(0.0)
    }

    /// The polynomial `1`.
    pub fn one() -> Self {
        Self::constant(1.0)
    }

    /// Coefficients, highest power first.
    pub fn coeffs(&self) -> &[f64] {
        &self.coeffs
    }

    /// Coefficients, lowest power first (`alpha_0, alpha_1, ...` in the book's notation),
    /// leading zeros removed.
    pub fn ascending(&self) -> Vec<f64> {
        let mut c = self.trimmed().coeffs;
        c.reverse();
        c
    }

    /// The same polynomial without leading zero coefficients (the zero polynomial keeps one `0`).
    pub fn trimmed(&self) -> Self {
        let first = self.coeffs.iter().position(|&c| c != 0.0);
        match first {
            Some(i) => Self {
                coeffs: self.coeffs[i..].to_vec(),
            },
            None => Self { coeffs: vec![0.0] },
        }
    }

    /// Degree after trimming leading zeros (0 for constants and for the zero polynomial).
    pub fn degree(&self) -> usize {
        self.trimmed().coeffs.len().saturating_sub(1)
    }

    /// True when every coefficient is zero (or there are none).
    pub fn is_zero(&self) -> bool {
        self.coeffs.iter().all(|&c| c == 0.0)
    }

    /// The coefficient of the highest power after trimming (0 for the zero polynomial).
    pub fn leading_coefficient(&self) -> f64 {
        self.coeffs
            .iter()
            .copied()
            .find(|&c| c != 0.0)
            .unwrap_or(0.0)
    }

    /// Coefficient of `s^power` (0 beyond the degree).
    pub fn coefficient(&self, power: usize) -> f64 {
        let len = self.coeffs.len();
        if power < len {
            self.coeffs[len - 1 - power]
        } else {
            0.0
        }
    }

    /// Horner evaluation at a complex point.
    pub fn eval(&self, s: Complex64) -> Complex64 {
        self.coeffs
            .iter()
            .fold(Complex64::new(0.0, 0.0), |acc, &c| acc * s + c)
    }

    /// Horner evaluation at a real point.
    pub fn eval_real(&self, s: f64) -> f64 {
        self.coeffs.iter().fold(0.0, |acc, &c| acc * s + c)
    }

    /// Every coefficient multiplied by `k`.
    pub fn scale(&self, k: f64) -> Self {
        Self {
            coeffs: self.coeffs.iter().map(|&c| c * k).collect(),
        }
        .trimmed()
    }

    /// The same polynomial divided by its leading coefficient.
    ///
    /// Errors on the zero polynomial.
    pub fn monic(&self) -> Result<Self> {
        let lead = self.leading_coefficient();
        if lead == 0.0 {
            return Err(LtiError::EmptyPolynomial {
                name: "polynomial to normalize",
            });
        }
        Ok(self.trimmed().scale(1.0 / lead))
    }

    /// The derivative `d/ds`.
    pub fn derivative(&self) -> Self {
        let p = self.trimmed();
        let n = p.coeffs.len() - 1;
        if n == 0 {
            return Self::zero();
        }
        let coeffs = p.coeffs[..n]
            .iter()
            .enumerate()
            .map(|(i, &c)| c * (n - i) as f64)
            .collect();
        Self { coeffs }
    }

    /// Polynomial long division: `(q, r)` with `self = q * divisor + r` and
    /// `deg r < deg divisor` (for a constant divisor, `r = 0`).
    ///
    /// Errors when the divisor is the zero polynomial. Cost: O(deg self * deg divisor).
    pub fn div_rem(&self, divisor: &Polynomial) -> Result<(Polynomial, Polynomial)> {
        let d = divisor.trimmed();
        let lead = d.coeffs[0];
        if lead == 0.0 {
            return Err(LtiError::EmptyPolynomial { name: "divisor" });
        }
        let mut r = self.trimmed().coeffs;
        let dn = d.coeffs.len() - 1;
        if r.len() <= dn {
            return Ok((Self::zero(), Self { coeffs: r }.trimmed()));
        }
        let qlen = r.len() - dn;
        let mut q = vec![0.0; qlen];
        for i in 0..qlen {
            let factor = r[i] / lead;
            q[i] = factor;
            for (j, &dc) in d.coeffs.iter().enumerate() {
                r[i + j] -= factor * dc;
            }
            // The leading term cancels by construction; set it exactly.
            r[i] = 0.0;
        }
        let rem = if dn == 0 {
            Self::zero()
        } else {
            Self {
                coeffs: r[qlen..].to_vec(),
            }
            .trimmed()
        };
        Ok((Self { coeffs: q }.trimmed(), rem))
    }

    /// All complex roots, as eigenvalues of the (balanced) companion matrix.
    ///
    /// Trailing zero coefficients are deflated exactly as roots at `s = 0`; a constant
    /// polynomial has no roots. Complex roots come in exact conjugate pairs. Errors on
    /// the zero polynomial or when the eigenvalue iteration fails.
    /// Cost: O(n^3) for degree n.
    pub fn roots(&self) -> Result<Vec<Complex64>> {
        let p = self.trimmed();
        if p.is_zero() {
            return Err(LtiError::EmptyPolynomial {
                name: "polynomial whose roots are requested",
            });
        }
        let mut c = p.coeffs;
        let mut roots = Vec::new();
        while c.len() > 1 && c[c.len() - 1] == 0.0 {
            c.pop();
            roots.push(Complex64::new(0.0, 0.0));
        }
        let n = c.len() - 1;
        if n == 0 {
            return Ok(roots);
        }
        // The companion matrix, its balanced copy and the eigensolver's own.
        crate::memory::check_memory(
            format!("the roots of a polynomial of degree {n} (its {n} x {n} companion matrix)"),
            crate::memory::dense_bytes(n, n).saturating_mul(3),
        )?;
        let lead = c[0];
        // Companion matrix in the form of spec 8.2.1: ones on the superdiagonal,
        // the normalized coefficients in the last row.
        let companion = Mat::from_fn(n, n, |i, j| {
            if i + 1 == n {
                -c[n - j] / lead
            } else if j == i + 1 {
                1.0
            } else {
                0.0
            }
        });
        let balanced = crate::balance::balance(&companion).balanced;
        let eig = balanced
            .eigenvalues()
            .map_err(|_| LtiError::NoConvergence {
                algorithm: "companion-matrix eigenvalues",
                iterations: 0,
            })?;
        roots.extend(eig);
        Ok(roots)
    }

    /// The monic polynomial `prod (s - r_i)` of a conjugate-closed root set.
    ///
    /// Real roots (zero imaginary part) give linear factors; each root with positive
    /// imaginary part is paired with its nearest conjugate among the roots with negative
    /// imaginary part, which must agree to `1e-10` relative, and the pair gives the real
    /// quadratic `s^2 - 2 Re(r) s + |r|^2`, so the result is real by construction.
    /// Errors on non-finite roots or an unpaired complex root. Cost: O(n^2).
    pub fn from_roots(roots: &[Complex64]) -> Result<Self> {
        const PAIR_TOL: f64 = 1e-10;
        let mut upper = Vec::new();
        let mut lower = Vec::new();
        let mut p = Self::one();
        for (i, r) in roots.iter().enumerate() {
            if !(r.re.is_finite() && r.im.is_finite()) {
                return Err(LtiError::NonFinite {
                    name: "root",
                    row: 0,
                    col: i,
                    value: if r.re.is_finite() { r.im } else { r.re },
                });
            }
            if r.im == 0.0 {
                p = &p * &Self::new(vec![1.0, -r.re]);
            } else if r.im > 0.0 {
                upper.push(*r);
            } else {
                lower.push(Some(*r));
            }
        }
        if upper.len() != lower.len() {
            return Err(LtiError::Invalid(format!(
                "roots are not closed under conjugation: {} with positive and {} with negative imaginary part",
                upper.len(),
                lower.len()
            )));
        }
        for r in upper {
            let best = lower
                .iter()
                .enumerate()
                .filter_map(|(k, l)| l.map(|l| (k, (l - r.conj()).norm())))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            let Some((k, dist)) = best else {
                return Err(LtiError::Invalid(format!(
                    "root {r} has no conjugate partner"
                )));
            };
            if dist > PAIR_TOL * r.norm() {
                return Err(LtiError::Invalid(format!(
                    "root {r} has no conjugate partner (nearest candidate is {dist:.3e} away)"
                )));
            }
            let partner = lower[k].take().unwrap_or(r.conj());
            // Average the pair so small asymmetries from a solver do not bias the result.
            let re = 0.5 * (r.re + partner.re);
            let im = 0.5 * (r.im - partner.im);
            p = &p * &Self::new(vec![1.0, -2.0 * re, re * re + im * im]);
        }
        Ok(p)
    }

    fn zip_with(&self, other: &Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let n = self.coeffs.len().max(other.coeffs.len());
        let coeffs = (0..n)
            .rev()
            .map(|power| f(self.coefficient(power), other.coefficient(power)))
            .collect();
        Self { coeffs }.trimmed()
    }

    fn product(&self, other: &Self) -> Self {
        let (a, b) = (self.trimmed().coeffs, other.trimmed().coeffs);
        let mut c = vec![0.0; a.len() + b.len() - 1];
        for (i, &x) in a.iter().enumerate() {
            for (j, &y) in b.iter().enumerate() {
                c[i + j] += x * y;
            }
        }
        Self { coeffs: c }.trimmed()
    }
}

impl Add for &Polynomial {
    type Output = Polynomial;
    fn add(self, other: &Polynomial) -> Polynomial {
        self.zip_with(other, |a, b| a + b)
    }
}

impl Sub for &Polynomial {
    type Output = Polynomial;
    fn sub(self, other: &Polynomial) -> Polynomial {
        self.zip_with(other, |a, b| a - b)
    }
}

/// Schoolbook product, O(deg a * deg b).
impl Mul for &Polynomial {
    type Output = Polynomial;
    fn mul(self, other: &Polynomial) -> Polynomial {
        self.product(other)
    }
}

impl Neg for &Polynomial {
    type Output = Polynomial;
    fn neg(self) -> Polynomial {
        self.scale(-1.0)
    }
}

impl Add for Polynomial {
    type Output = Polynomial;
    fn add(self, other: Polynomial) -> Polynomial {
        &self + &other
    }
}

impl Sub for Polynomial {
    type Output = Polynomial;
    fn sub(self, other: Polynomial) -> Polynomial {
        &self - &other
    }
}

impl Mul for Polynomial {
    type Output = Polynomial;
    fn mul(self, other: Polynomial) -> Polynomial {
        &self * &other
    }
}

impl Neg for Polynomial {
    type Output = Polynomial;
    fn neg(self) -> Polynomial {
        -&self
    }
}

/// The characteristic polynomial `det(sI - A)` of a square matrix (monic, degree n).
///
/// Method: reduce `A` (or `A^T`, whichever has fewer entries below the
/// subdiagonal, so a companion matrix is taken as it is) to upper Hessenberg form
/// `H` by Householder similarity transforms, then run the Hessenberg determinant
/// recurrence (Hyman / La Budde)
/// `p_i = (s - h_ii) p_(i-1) - sum_(k<i) h_ki (h_(k+1,k) ... h_(i,i-1)) p_(k-1)`.
/// Orthogonal reduction is backward stable and the recurrence never forms powers
/// of `A`, unlike Faddeev-LeVerrier; unlike expanding computed eigenvalues it is exact
/// for matrices already in companion or Hessenberg form. Errors on a non-square matrix.
/// Cost: O(n^3).
pub fn characteristic_polynomial(a: &Mat<f64>) -> Result<Polynomial> {
    let n = crate::linalg::check_square("A", a, "a square matrix")?;
    let below = |m: &dyn Fn(usize, usize) -> f64| {
        (0..n)
            .flat_map(|j| (j + 2..n).map(move |i| (i, j)))
            .filter(|&(i, j)| m(i, j) != 0.0)
            .count()
    };
    let direct = below(&|i, j| a[(i, j)]);
    let transposed = below(&|i, j| a[(j, i)]);
    let mut h = if transposed < direct {
        a.transpose().to_owned()
    } else {
        a.clone()
    };
    hessenberg_in_place(&mut h);

    // p[i] holds det(sI - H[0..i, 0..i]) lowest power first.
    let mut p: Vec<Vec<f64>> = Vec::with_capacity(n + 1);
    p.push(vec![1.0]);
    for i in 0..n {
        // (s - h_ii) p_i
        let prev = &p[i];
        let mut next = vec![0.0; i + 2];
        for (k, &c) in prev.iter().enumerate() {
            next[k + 1] += c;
            next[k] -= h[(i, i)] * c;
        }
        // Subtract h_ki * (product of subdiagonals k+1..=i) * p_k for k < i.
        let mut sub_product = 1.0;
        for k in (0..i).rev() {
            sub_product *= h[(k + 1, k)];
            if sub_product == 0.0 {
                break;
            }
            let factor = h[(k, i)] * sub_product;
            for (q, &c) in p[k].iter().enumerate() {
                next[q] -= factor * c;
            }
        }
        p.push(next);
    }
    let last = p.pop().unwrap_or_else(|| vec![1.0]);
    Ok(Polynomial::from_ascending(last))
}

/// Householder reduction to upper Hessenberg form, skipping columns that are already reduced.
fn hessenberg_in_place(h: &mut Mat<f64>) {
    let n = h.nrows();
    for k in 0..n.saturating_sub(2) {
        let tail: f64 = (k + 2..n).map(|i| h[(i, k)] * h[(i, k)]).sum();
        if tail == 0.0 {
            continue;
        }
        let x0 = h[(k + 1, k)];
        let norm = (tail + x0 * x0).sqrt();
        let alpha = if x0 >= 0.0 { -norm } else { norm };
        // v = x - alpha e1, reflector P = I - 2 v v^T / (v^T v).
        let mut v: Vec<f64> = (k + 1..n).map(|i| h[(i, k)]).collect();
        v[0] -= alpha;
        let vtv: f64 = v.iter().map(|x| x * x).sum();
        let beta = 2.0 / vtv;
        // H <- P H
        for j in 0..n {
            let dot: f64 = v
                .iter()
                .enumerate()
                .map(|(r, vr)| vr * h[(k + 1 + r, j)])
                .sum();
            for (r, vr) in v.iter().enumerate() {
                h[(k + 1 + r, j)] -= beta * dot * vr;
            }
        }
        // H <- H P
        for i in 0..n {
            let dot: f64 = v
                .iter()
                .enumerate()
                .map(|(r, vr)| vr * h[(i, k + 1 + r)])
                .sum();
            for (r, vr) in v.iter().enumerate() {
                h[(i, k + 1 + r)] -= beta * dot * vr;
            }
        }
        // Entries below the subdiagonal are zero in exact arithmetic; store them so.
        h[(k + 1, k)] = alpha;
        for i in k + 2..n {
            h[(i, k)] = 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_small_cases() {
        let a = Polynomial::new(vec![1.0, 2.0]);
        let b = Polynomial::new(vec![1.0, -3.0, 1.0]);
        assert_eq!((&a * &b).coeffs(), &[1.0, -1.0, -5.0, 2.0]);
        assert_eq!((&a + &b).coeffs(), &[1.0, -2.0, 3.0]);
        assert_eq!((&b - &b).coeffs(), &[0.0]);
        assert_eq!(b.derivative().coeffs(), &[2.0, -3.0]);
        let (q, r) = (&a * &b + Polynomial::constant(4.0))
            .div_rem(&b)
            .unwrap_or_else(|_| unreachable!());
        assert_eq!(q.coeffs(), &[1.0, 2.0]);
        assert_eq!(r.coeffs(), &[4.0]);
    }

    #[test]
    fn characteristic_polynomial_of_dense_matrix() {
        // A = [[1,2,0],[3,4,5],[6,0,7]]: det(sI-A) = s^3 - 12 s^2 + 33 s - 46 (trace,
        // principal minors, determinant).
        let a = Mat::from_fn(3, 3, |i, j| {
            [[1.0, 2.0, 0.0], [3.0, 4.0, 5.0], [6.0, 0.0, 7.0]][i][j]
        });
        let p = characteristic_polynomial(&a).unwrap_or_else(|_| unreachable!());
        let want = [1.0, -12.0, 33.0, -46.0];
        for (got, want) in p.coeffs().iter().zip(want) {
            assert!((got - want).abs() < 1e-12 * 88.0, "{got} vs {want}");
        }
    }
}
