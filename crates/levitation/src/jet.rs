//! A scalar type carrying exact first and second derivatives with respect to
//! three variables (forward-mode automatic differentiation to second order).
//!
//! The field kernels are written once, generic over [`Real`], and evaluated
//! either with `f64` (fast field only) or with [`Jet2`] (field, gradient and
//! second-order gradients, exact to rounding). No finite differences.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// The arithmetic the field kernels need.
pub(crate) trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
    + Add<f64, Output = Self>
{
    /// The value part.
    fn re(self) -> f64;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Reciprocal.
    fn recip(self) -> Self;
    /// A constant.
    fn cst(v: f64) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn re(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn recip(self) -> Self {
        1.0 / self
    }
    #[inline(always)]
    fn cst(v: f64) -> Self {
        v
    }
}

/// Index of the symmetric pair `(j, k)` in [`Jet2::h`].
pub(crate) const SYM: [[usize; 3]; 3] = [[0, 1, 2], [1, 3, 4], [2, 4, 5]];
const PAIRS: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

/// Value, gradient and (symmetric) Hessian with respect to three variables.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Jet2 {
    /// Value.
    pub v: f64,
    /// First derivatives.
    pub g: [f64; 3],
    /// Second derivatives, upper triangle `xx, xy, xz, yy, yz, zz`.
    pub h: [f64; 6],
}

impl Jet2 {
    /// The independent variable number `i` with value `v`.
    pub fn var(v: f64, i: usize) -> Self {
        let mut g = [0.0; 3];
        g[i] = 1.0;
        Self { v, g, h: [0.0; 6] }
    }

    /// `f(self)` given `f`, `f'` and `f''` at the value.
    #[inline(always)]
    fn chain(self, f0: f64, f1: f64, f2: f64) -> Self {
        let mut out = Self {
            v: f0,
            g: [f1 * self.g[0], f1 * self.g[1], f1 * self.g[2]],
            h: [0.0; 6],
        };
        for (k, &(a, b)) in PAIRS.iter().enumerate() {
            out.h[k] = f1 * self.h[k] + f2 * self.g[a] * self.g[b];
        }
        out
    }
}

impl Add for Jet2 {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        let mut r = self;
        r.v += o.v;
        for i in 0..3 {
            r.g[i] += o.g[i];
        }
        for k in 0..6 {
            r.h[k] += o.h[k];
        }
        r
    }
}

impl Sub for Jet2 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self + (-o)
    }
}

impl Neg for Jet2 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self * -1.0
    }
}

impl Mul<f64> for Jet2 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, c: f64) -> Self {
        let mut r = self;
        r.v *= c;
        for i in 0..3 {
            r.g[i] *= c;
        }
        for k in 0..6 {
            r.h[k] *= c;
        }
        r
    }
}

impl Add<f64> for Jet2 {
    type Output = Self;
    #[inline(always)]
    fn add(self, c: f64) -> Self {
        let mut r = self;
        r.v += c;
        r
    }
}

impl Mul for Jet2 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let mut r = Self {
            v: self.v * o.v,
            g: [0.0; 3],
            h: [0.0; 6],
        };
        for i in 0..3 {
            r.g[i] = self.v * o.g[i] + o.v * self.g[i];
        }
        for (k, &(a, b)) in PAIRS.iter().enumerate() {
            r.h[k] = self.v * o.h[k] + o.v * self.h[k] + self.g[a] * o.g[b] + self.g[b] * o.g[a];
        }
        r
    }
}

#[allow(
    clippy::suspicious_arithmetic_impl,
    reason = "a / b = a * (1/b) for jets"
)]
impl Div for Jet2 {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        self * o.recip()
    }
}

impl Real for Jet2 {
    #[inline(always)]
    fn re(self) -> f64 {
        self.v
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.chain(s, 0.5 / s, -0.25 / (s * self.v))
    }
    #[inline(always)]
    fn recip(self) -> Self {
        let r = 1.0 / self.v;
        self.chain(r, -r * r, 2.0 * r * r * r)
    }
    #[inline(always)]
    fn cst(v: f64) -> Self {
        Self {
            v,
            g: [0.0; 3],
            h: [0.0; 6],
        }
    }
}
