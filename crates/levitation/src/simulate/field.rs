//! The coil fields near the nominal core position as fitted polynomials, so
//! that the simulation can evaluate B, `[dB]` and `B_(ij)k` at the moving core
//! in a few microseconds instead of running the winding quadrature of every
//! coil at every step.
//!
//! For each coil `n` and each component `i`, `B_i,n(p)` per ampere is a
//! polynomial of total degree `D` in `u = p / r` (`r`: the fit radius). The
//! coefficients are the least-squares fit (QR) to the exact values, gradients
//! and second-order gradients (forward-mode automatic differentiation, see
//! [`crate::Coil::expansion_per_ampere`]) at sample points filling the ball
//! `|p| <= r`; every derivative equation is scaled by `r^order`, so all
//! equations are dimensionally alike. The fit is then checked against the
//! exact expansion at other points of the ball and the largest relative
//! deviation is kept ([`FitError`]). Because the field is linear in the
//! currents, one evaluation first combines the coefficient vectors with the
//! currents (O(m N_D)) and then evaluates a single polynomial.
#![allow(
    clippy::needless_range_loop,
    reason = "index loops mirror the tensor and Runge-Kutta notation"
)]

use faer::Mat;
use faer::linalg::solvers::SolveLstsq;
use serde::{Deserialize, Serialize};

use crate::array::CoilArray;
use crate::error::LevitationError;
use crate::field::FieldExpansion;

/// Highest polynomial degree accepted for a fitted field.
pub const MAX_FIT_DEGREE: usize = 10;

/// Largest deviation of a fitted field from the exact one over the check
/// points, relative to the largest magnitude of that quantity over all coils
/// and check points.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct FitError {
    /// B (relative).
    pub b: f64,
    /// `[dB]` (relative).
    pub gradient: f64,
    /// `B_(ij)k` (relative).
    pub second_gradient: f64,
}

/// Polynomial models of every coil's field per ampere in a ball about the
/// origin (the nominal core centroid).
#[derive(Debug, Clone, PartialEq)]
pub struct FittedField {
    degree: usize,
    radius: f64,
    exponents: Vec<[usize; 3]>,
    /// `coefficients[n][i * N + k]`: coil n, component i, monomial k (T/A).
    coefficients: Vec<Vec<f64>>,
    error: FitError,
}

/// Monomial values and derivatives at one point (normalized coordinates).
#[derive(Debug, Clone)]
pub(crate) struct MonomialTable {
    /// `[value, d/du_x, d/du_y, d/du_z, d2 xx, xy, xz, yy, yz, zz, then the
    /// ten third derivatives xxx, xxy, xxz, xyy, xyz, xzz, yyy, yyz, yzz, zzz]`
    /// per monomial.
    pub rows: Vec<[f64; 20]>,
}

fn exponents(degree: usize) -> Vec<[usize; 3]> {
    let mut out = Vec::new();
    for total in 0..=degree {
        for a in (0..=total).rev() {
            for b in (0..=total - a).rev() {
                out.push([a, b, total - a - b]);
            }
        }
    }
    out
}

/// Powers `u^k` and their first three derivatives for `k = 0..=degree`.
#[inline]
fn powers(u: f64, degree: usize, p: &mut [f64], d1: &mut [f64], d2: &mut [f64], d3: &mut [f64]) {
    p[0] = 1.0;
    for k in 1..=degree {
        p[k] = p[k - 1] * u;
    }
    d1[0] = 0.0;
    d2[0] = 0.0;
    d3[0] = 0.0;
    for k in 1..=degree {
        d1[k] = k as f64 * p[k - 1];
        d2[k] = if k >= 2 {
            (k * (k - 1)) as f64 * p[k - 2]
        } else {
            0.0
        };
        d3[k] = if k >= 3 {
            (k * (k - 1) * (k - 2)) as f64 * p[k - 3]
        } else {
            0.0
        };
    }
}

impl MonomialTable {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            rows: vec![[0.0; 20]; n],
        }
    }

    /// Fills the table at normalized point `u` up to derivative order `order`
    /// (1, 2 or 3).
    #[inline]
    pub(crate) fn fill(&mut self, exps: &[[usize; 3]], degree: usize, u: [f64; 3], order: usize) {
        let mut p = [[0.0; MAX_FIT_DEGREE + 1]; 3];
        let mut d1 = [[0.0; MAX_FIT_DEGREE + 1]; 3];
        let mut d2 = [[0.0; MAX_FIT_DEGREE + 1]; 3];
        let mut d3 = [[0.0; MAX_FIT_DEGREE + 1]; 3];
        for c in 0..3 {
            powers(u[c], degree, &mut p[c], &mut d1[c], &mut d2[c], &mut d3[c]);
        }
        for (row, e) in self.rows.iter_mut().zip(exps) {
            let (x, y, z) = (p[0][e[0]], p[1][e[1]], p[2][e[2]]);
            let (dx, dy, dz) = (d1[0][e[0]], d1[1][e[1]], d1[2][e[2]]);
            row[0] = x * y * z;
            row[1] = dx * y * z;
            row[2] = x * dy * z;
            row[3] = x * y * dz;
            if order >= 2 {
                let (xx, yy, zz) = (d2[0][e[0]], d2[1][e[1]], d2[2][e[2]]);
                row[4] = xx * y * z;
                row[5] = dx * dy * z;
                row[6] = dx * y * dz;
                row[7] = x * yy * z;
                row[8] = x * dy * dz;
                row[9] = x * y * zz;
                if order >= 3 {
                    // xxx, xxy, xxz, xyy, xyz, xzz, yyy, yyz, yzz, zzz
                    row[10] = d3[0][e[0]] * y * z;
                    row[11] = xx * dy * z;
                    row[12] = xx * y * dz;
                    row[13] = dx * yy * z;
                    row[14] = dx * dy * dz;
                    row[15] = dx * y * zz;
                    row[16] = x * d3[1][e[1]] * z;
                    row[17] = x * yy * dz;
                    row[18] = x * dy * zz;
                    row[19] = x * y * d3[2][e[2]];
                }
            }
        }
    }
}

/// Sample points filling the ball of radius 1: a cubic grid of `n` points per
/// side clipped to the ball, plus 26 points on its surface.
fn ball_points(n: usize, shrink: f64, rotate: bool) -> Vec<[f64; 3]> {
    let mut pts = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let f = |q: usize| -1.0 + 2.0 * q as f64 / (n - 1) as f64;
                let p = [f(i), f(j), f(k)].map(|c| c * shrink);
                if p.iter().map(|c| c * c).sum::<f64>() <= 1.0 + 1e-12 {
                    pts.push(p);
                }
            }
        }
    }
    for i in -1i32..=1 {
        for j in -1i32..=1 {
            for k in -1i32..=1 {
                if i == 0 && j == 0 && k == 0 {
                    continue;
                }
                let mut d = [i as f64, j as f64, k as f64];
                if rotate {
                    // Off-grid directions for the check.
                    d = [
                        d[0] + 0.31 * d[1],
                        d[1] - 0.17 * d[2] + 0.05,
                        d[2] + 0.23 * d[0],
                    ];
                }
                let norm = d.iter().map(|c| c * c).sum::<f64>().sqrt();
                pts.push(d.map(|c| c / norm * shrink.min(1.0)));
            }
        }
    }
    pts
}

impl FittedField {
    /// Fits every coil of `array` in the ball `|p| <= radius` (m) with
    /// polynomials of total degree `degree` (2..=[`MAX_FIT_DEGREE`]). Costs
    /// O(m P) exact expansions for P sample points (about 150), plus a QR
    /// factorization.
    pub fn new(array: &CoilArray, degree: usize, radius: f64) -> Result<Self, LevitationError> {
        if !(2..=MAX_FIT_DEGREE).contains(&degree) {
            return Err(LevitationError::InvalidParameter {
                owner: "fitted field".into(),
                parameter: "degree",
                value: degree as f64,
                valid: "the polynomial degree must be an integer in 2..=10",
            });
        }
        if !(radius.is_finite() && radius > 0.0) {
            return Err(LevitationError::InvalidParameter {
                owner: "fitted field".into(),
                parameter: "radius",
                value: radius,
                valid: "the fit radius must be finite and > 0 m",
            });
        }
        let exps = exponents(degree);
        let nm = exps.len();
        let side = if degree <= 6 { 7 } else { 9 };
        let samples = ball_points(side, 1.0, false);
        let m = array.len();
        // 10 equations per sample point and component.
        let rows = 10 * samples.len();
        let mut table = MonomialTable::new(nm);
        let mut design = Mat::<f64>::zeros(rows, nm);
        let mut rhs = Mat::<f64>::zeros(rows, 3 * m);
        for (s, u) in samples.iter().enumerate() {
            table.fill(&exps, degree, *u, 2);
            for (k, r) in table.rows.iter().enumerate() {
                for q in 0..10 {
                    design[(10 * s + q, k)] = r[q];
                }
            }
            let p = u.map(|c| c * radius);
            for (n, coil) in array.coils().iter().enumerate() {
                let e = coil.expansion_per_ampere(p)?;
                for i in 0..3 {
                    let col = 3 * n + i;
                    rhs[(10 * s, col)] = e.b[i];
                    for j in 0..3 {
                        rhs[(10 * s + 1 + j, col)] = radius * e.gradient[i][j];
                    }
                    for (q, (j, k)) in [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)]
                        .into_iter()
                        .enumerate()
                    {
                        rhs[(10 * s + 4 + q, col)] = radius * radius * e.second_gradient[i][j][k];
                    }
                }
            }
        }
        let sol = design.col_piv_qr().solve_lstsq(&rhs);
        let coefficients: Vec<Vec<f64>> = (0..m)
            .map(|n| {
                let mut c = vec![0.0; 3 * nm];
                for i in 0..3 {
                    for k in 0..nm {
                        c[i * nm + k] = sol[(k, 3 * n + i)];
                    }
                }
                c
            })
            .collect();
        if coefficients.iter().flatten().any(|c| !c.is_finite()) {
            return Err(LevitationError::Numerical {
                context: "fitted coil field".into(),
                reason: "the least-squares fit produced a non-finite coefficient".into(),
            });
        }
        let mut out = Self {
            degree,
            radius,
            exponents: exps,
            coefficients,
            error: FitError::default(),
        };
        out.error = out.check(array)?;
        Ok(out)
    }

    /// Largest relative deviation from the exact expansion at check points
    /// that are not fit samples (inside the ball and on its surface).
    fn check(&self, array: &CoilArray) -> Result<FitError, LevitationError> {
        let pts = ball_points(4, 0.97, true);
        let mut table = MonomialTable::new(self.exponents.len());
        let mut dev = [0.0_f64; 3];
        let mut mag = [0.0_f64; 3];
        for u in pts {
            let p = u.map(|c| c * self.radius);
            for (n, coil) in array.coils().iter().enumerate() {
                let exact = coil.expansion_per_ampere(p)?;
                let fit = self.coil_expansion_at(n, p, &mut table);
                for i in 0..3 {
                    dev[0] = dev[0].max((fit.b[i] - exact.b[i]).abs());
                    mag[0] = mag[0].max(exact.b[i].abs());
                    for j in 0..3 {
                        dev[1] = dev[1].max((fit.gradient[i][j] - exact.gradient[i][j]).abs());
                        mag[1] = mag[1].max(exact.gradient[i][j].abs());
                        for k in 0..3 {
                            let (f, e) =
                                (fit.second_gradient[i][j][k], exact.second_gradient[i][j][k]);
                            dev[2] = dev[2].max((f - e).abs());
                            mag[2] = mag[2].max(e.abs());
                        }
                    }
                }
            }
        }
        let rel = |d: f64, m: f64| if m > 0.0 { d / m } else { d };
        Ok(FitError {
            b: rel(dev[0], mag[0]),
            gradient: rel(dev[1], mag[1]),
            second_gradient: rel(dev[2], mag[2]),
        })
    }

    fn coil_expansion_at(
        &self,
        n: usize,
        p: [f64; 3],
        table: &mut MonomialTable,
    ) -> FieldExpansion {
        table.fill(&self.exponents, self.degree, p.map(|c| c / self.radius), 2);
        expansion_from(&self.coefficients[n], table, self.radius, 2, None)
    }

    /// Polynomial degree.
    pub fn degree(&self) -> usize {
        self.degree
    }
    /// Radius of the ball (m) in which the fit is valid.
    pub fn radius(&self) -> f64 {
        self.radius
    }
    /// Number of coils.
    pub fn coils(&self) -> usize {
        self.coefficients.len()
    }
    /// Number of monomials per component.
    pub fn monomials(&self) -> usize {
        self.exponents.len()
    }
    /// The measured fit error.
    pub fn error(&self) -> FitError {
        self.error
    }

    /// The fitted total expansion at `p` (m) for `currents` (A), with the
    /// third derivatives `d^3 B_i / dx_j dx_k dx_l` (T/m^3). Errors: a wrong
    /// current count or a non-finite current or point.
    pub fn expansion(
        &self,
        p: [f64; 3],
        currents: &[f64],
    ) -> Result<(FieldExpansion, ThirdDerivatives), LevitationError> {
        if currents.len() != self.coils() {
            return Err(LevitationError::CurrentCountMismatch {
                expected: self.coils(),
                got: currents.len(),
            });
        }
        if let Some(&bad) = currents.iter().find(|c| !c.is_finite()) {
            return Err(LevitationError::NonFiniteCurrent {
                owner: "fitted field".into(),
                value: bad,
            });
        }
        if !p.iter().all(|c| c.is_finite()) {
            return Err(LevitationError::NonFinitePoint {
                owner: "fitted field".into(),
                point: p,
            });
        }
        let mut combined = vec![0.0; 3 * self.monomials()];
        self.combine(currents, &mut combined);
        let mut table = MonomialTable::new(self.monomials());
        let mut third = [[[[0.0; 3]; 3]; 3]; 3];
        let e = self.expansion_at(&combined, p, &mut table, 3, Some(&mut third));
        Ok((e, third))
    }

    /// `sum_n I_n c_n` into `out` (length `3 N`): the coefficients of the
    /// total field for `currents`.
    #[inline]
    pub(crate) fn combine(&self, currents: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|x| *x = 0.0);
        for (c, &i) in self.coefficients.iter().zip(currents) {
            for (o, &v) in out.iter_mut().zip(c) {
                *o += i * v;
            }
        }
    }

    /// The total expansion at `p` (m) from combined coefficients, with
    /// derivatives up to `order` (1: B and `[dB]` only; 2: also `B_(ij)k`; 3:
    /// also the third derivatives, written to `third` as
    /// `third[i][j][k][l] = d^3 B_i / dx_j dx_k dx_l`).
    #[inline]
    pub(crate) fn expansion_at(
        &self,
        combined: &[f64],
        p: [f64; 3],
        table: &mut MonomialTable,
        order: usize,
        third: Option<&mut ThirdDerivatives>,
    ) -> FieldExpansion {
        table.fill(
            &self.exponents,
            self.degree,
            p.map(|c| c / self.radius),
            order,
        );
        expansion_from(combined, table, self.radius, order, third)
    }

    /// The total B (T) at many points `points` (m) from combined coefficients,
    /// into `out`: the monomial values only (no derivatives), eight points at
    /// a time with the processor's vector instructions.
    pub(crate) fn fields_at(&self, combined: &[f64], points: &[[f64; 3]], out: &mut [[f64; 3]]) {
        pulp::Arch::new().dispatch(FittedFields {
            fit: self,
            combined,
            points,
            out,
        });
    }
}

/// [`FittedField::fields_at`], for the dispatch.
struct FittedFields<'a> {
    fit: &'a FittedField,
    combined: &'a [f64],
    points: &'a [[f64; 3]],
    out: &'a mut [[f64; 3]],
}

impl pulp::WithSimd for FittedFields<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        let fit = self.fit;
        let nm = fit.exponents.len();
        let (c0, rest) = self.combined.split_at(nm);
        let (c1, c2) = rest.split_at(nm);
        let inverse_radius = 1.0 / fit.radius;
        let degree = fit.degree.min(15);
        // Eight points at a time, lane by lane, so that the monomials and the
        // three sums vectorize across the points.
        const L: usize = 8;
        for (ps, os) in self.points.chunks(L).zip(self.out.chunks_mut(L)) {
            let point = |l: usize| ps[l.min(ps.len() - 1)];
            // 16 powers: a 4-bit exponent needs no bounds check.
            let mut pw = [[[1.0; L]; 16]; 3];
            for c in 0..3 {
                let u: [f64; L] = core::array::from_fn(|l| point(l)[c] * inverse_radius);
                for k in 1..=degree {
                    for l in 0..L {
                        pw[c][k][l] = pw[c][k - 1][l] * u[l];
                    }
                }
            }
            let mut acc = [[0.0; L]; 3];
            for (k, e) in fit.exponents.iter().enumerate() {
                let (x, y, z) = (&pw[0][e[0] & 15], &pw[1][e[1] & 15], &pw[2][e[2] & 15]);
                let v: [f64; L] = core::array::from_fn(|l| x[l] * y[l] * z[l]);
                let c = [c0[k], c1[k], c2[k]];
                for i in 0..3 {
                    for l in 0..L {
                        acc[i][l] += c[i] * v[l];
                    }
                }
            }
            for (l, o) in os.iter_mut().enumerate() {
                *o = [acc[0][l], acc[1][l], acc[2][l]];
            }
        }
    }
}

use super::wrench::ThirdDerivatives;

/// Index of the sorted triple in the third-derivative columns (10..20).
const TRIPLE: [[[usize; 3]; 3]; 3] = {
    let mut t = [[[0usize; 3]; 3]; 3];
    let list = [
        [0, 0, 0],
        [0, 0, 1],
        [0, 0, 2],
        [0, 1, 1],
        [0, 1, 2],
        [0, 2, 2],
        [1, 1, 1],
        [1, 1, 2],
        [1, 2, 2],
        [2, 2, 2],
    ];
    let mut j = 0;
    while j < 3 {
        let mut k = 0;
        while k < 3 {
            let mut l = 0;
            while l < 3 {
                let mut s = [j, k, l];
                // sort three
                if s[0] > s[1] {
                    s = [s[1], s[0], s[2]];
                }
                if s[1] > s[2] {
                    s = [s[0], s[2], s[1]];
                }
                if s[0] > s[1] {
                    s = [s[1], s[0], s[2]];
                }
                let mut q = 0;
                while q < 10 {
                    if list[q][0] == s[0] && list[q][1] == s[1] && list[q][2] == s[2] {
                        t[j][k][l] = 10 + q;
                    }
                    q += 1;
                }
                l += 1;
            }
            k += 1;
        }
        j += 1;
    }
    t
};

#[inline]
fn expansion_from(
    coef: &[f64],
    table: &MonomialTable,
    radius: f64,
    order: usize,
    third: Option<&mut ThirdDerivatives>,
) -> FieldExpansion {
    let nm = table.rows.len();
    let width = match order {
        1 => 4,
        2 => 10,
        _ => 20,
    };
    let mut acc = [[0.0; 20]; 3];
    for (i, a) in acc.iter_mut().enumerate() {
        let c = &coef[i * nm..(i + 1) * nm];
        for (&ck, row) in c.iter().zip(&table.rows) {
            for q in 0..width {
                a[q] += ck * row[q];
            }
        }
    }
    expansion_from_columns(&acc, radius, order, third)
}

/// Order of the local Taylor jet of the scalar potential (`LocalJet`):
/// the field B = -grad Phi to order 4 and its third derivatives to order 1.
pub const JET_ORDER: usize = 5;
/// Order of the field jet taken from the fit (one less than the potential's).
const FIELD_ORDER: usize = JET_ORDER - 1;
/// Monomials of total degree <= [`FIELD_ORDER`] in three variables.
const JET_TERMS: usize = 35;
/// Monomials of total degree <= [`JET_ORDER`] (the potential's derivatives
/// at the centre, the constant term unused).
const POTENTIAL_TERMS: usize = 56;
/// The jet is re-centred when the point moves farther than this fraction of
/// the fit radius from its centre (bounds the truncation error for fits of
/// degree above the field jet's order 4; see `LocalJet`).
pub const JET_RECENTER: f64 = 0.05;

/// Position of the exponent `e` in the degree-ordered monomial list of
/// [`exponents`] (total degree, then the x power falling, then the y power).
pub(crate) const fn monomial_index(e: [usize; 3]) -> usize {
    let t = e[0] + e[1] + e[2];
    let r = t - e[0];
    t * (t + 1) * (t + 2) / 6 + r * (r + 1) / 2 + (r - e[1])
}

/// The degree-ordered monomials of total degree <= `D` as a constant table.
const fn exponent_table<const N: usize>() -> [[usize; 3]; N] {
    let mut out = [[0usize; 3]; N];
    let mut n = 0;
    let mut total = 0;
    while n < N {
        let mut a = total as isize;
        while a >= 0 && n < N {
            let mut b = (total - a as usize) as isize;
            while b >= 0 && n < N {
                out[n] = [a as usize, b as usize, total - a as usize - b as usize];
                n += 1;
                b -= 1;
            }
            a -= 1;
        }
        total += 1;
    }
    out
}

/// The field jet's monomials (degree <= 4), degree-ordered.
const JET_EXPS: [[usize; 3]; JET_TERMS] = exponent_table::<JET_TERMS>();
/// The potential jet's monomials (degree <= 5), degree-ordered.
const POTENTIAL_EXPS: [[usize; 3]; POTENTIAL_TERMS] = exponent_table::<POTENTIAL_TERMS>();

/// Rows of the four evaluation blocks (the potential's derivatives of order
/// 1, 2, 3, 4) and their padded widths (for whole vector operations).
const BLOCK_ROWS: [usize; 4] = [3, 6, 10, 15];
const BLOCK_WIDTH: [usize; 4] = [4, 6, 10, 16];
/// Monomials `w^gamma` a derivative of order `k` needs (`|gamma| <= 5 - k`).
const BLOCK_LEN: [usize; 4] = [35, 20, 10, 4];
/// Start of each block in the packed array, stored monomial-major
/// (`[gamma][row]`), so one evaluation is a sequence of independent
/// row-vector updates.
const BLOCK_START: [usize; 4] = [0, 4 * 35, 4 * 35 + 6 * 20, 4 * 35 + 6 * 20 + 10 * 10];
/// Length of the packed array.
pub(crate) const JET_PACKED: usize = 4 * 35 + 6 * 20 + 10 * 10 + 16 * 4;

/// For every packed entry, the potential derivative it holds: entry
/// `(gamma, row)` of block `k` is `d^(beta + gamma) Phi` for the `row`-th
/// derivative `beta` of order `k + 1`; padding points at the constant term
/// (kept zero).
const GATHER: [u8; JET_PACKED] = {
    let mut g = [0u8; JET_PACKED];
    let mut k = 0;
    while k < 4 {
        let first = monomial_index([k + 1, 0, 0]);
        let mut gamma = 0;
        while gamma < BLOCK_LEN[k] {
            let mut row = 0;
            while row < BLOCK_ROWS[k] {
                let b = POTENTIAL_EXPS[first + row];
                let c = JET_EXPS[gamma];
                g[BLOCK_START[k] + gamma * BLOCK_WIDTH[k] + row] =
                    monomial_index([b[0] + c[0], b[1] + c[1], b[2] + c[2]]) as u8;
                row += 1;
            }
            gamma += 1;
        }
        k += 1;
    }
    g
};

/// Derivative multi-indices of the 20 columns of [`MonomialTable`] rows
/// (value, first, second and third derivatives: the degree-ordered
/// monomials of degree <= 3).
#[cfg(test)]
const COLUMNS: [[usize; 3]; 20] = exponent_table::<20>();

/// `FIELD_COLUMN[i][q]`: the potential derivative whose negative is column
/// `q` of field component `i` (`d^q B_i = -d^(q + e_i) Phi`).
#[cfg(test)]
pub(crate) const FIELD_COLUMN: [[u8; 20]; 3] = {
    let mut t = [[0u8; 20]; 3];
    let mut i = 0;
    while i < 3 {
        let mut q = 0;
        while q < 20 {
            let mut e = COLUMNS[q];
            e[i] += 1;
            t[i][q] = monomial_index(e) as u8;
            q += 1;
        }
        i += 1;
    }
    t
};

/// One term of the Taylor shift of [`LocalJet::recenter`]: field-jet
/// coefficient `beta` gets fitted coefficient `alpha` times
/// `factor * u0^gamma`.
#[derive(Debug, Clone, Copy)]
struct ShiftTerm {
    beta: usize,
    alpha: usize,
    gamma: usize,
    factor: f64,
}

/// One term of the potential from the field jet: `d^alpha Phi` gets
/// `factor` times the field-jet coefficient `source` (`i * JET_TERMS + beta`
/// with `alpha = beta + e_i`).
#[derive(Debug, Clone, Copy)]
struct PotentialTerm {
    alpha: usize,
    source: usize,
    factor: f64,
}

/// `acc[r] += sum_g block[g][r] mono[g]` over one block, with two
/// accumulators (even and odd monomials) so that consecutive updates do not
/// wait for each other.
#[inline(always)]
fn block_update<const L: usize, const S: usize>(
    packed: &[f64; JET_PACKED],
    start: usize,
    mono: &[f64; JET_TERMS],
) -> [f64; S] {
    let mut even = [0.0; S];
    let mut odd = [0.0; S];
    let Some(block) = packed.get(start..start + L * S) else {
        return even;
    };
    let mut pairs = block.chunks_exact(2 * S);
    for (pair, m) in (&mut pairs).zip(mono.chunks_exact(2)) {
        let (r0, r1) = pair.split_at(S);
        for r in 0..S {
            even[r] += r0[r] * m[0];
            odd[r] += r1[r] * m[1];
        }
    }
    if let Some(&m) = mono.get(L - 1).filter(|_| L % 2 == 1) {
        for (a, &v) in even.iter_mut().zip(pairs.remainder()) {
            *a += v * m;
        }
    }
    for (a, b) in even.iter_mut().zip(&odd) {
        *a += b;
    }
    even
}

/// The combined field about a centre `c` as the Taylor polynomial of its
/// scalar potential (`B = -grad Phi`) of order [`JET_ORDER`] in `w = p - c`
/// (physical units), for the currents held over a controller sample.
///
/// Every coil's fitted polynomial is re-expanded about the centre by an
/// exact Taylor shift (`e_beta = sum_alpha c_alpha C(alpha, beta)
/// u0^(alpha - beta)`) to order 4 when the core has moved more than
/// [`JET_RECENTER`] fit radii; the field jet is then turned into the
/// potential's derivatives `d^alpha Phi(c)` (`|alpha| <= 5`), each the mean
/// of the field-jet coefficients it appears in (`d^alpha Phi = -d^(alpha -
/// e_i) B_i` for every `i` with `alpha_i > 0`): the curl-free part of the
/// fit. A field that is a gradient is carried exactly; the fit's curl, at the
/// level of its error, is dropped. Storing the potential rather than three
/// field components halves the work: at every sample the 55 derivatives are
/// combined with the new currents, and at every point of the sample interval
/// the 34 distinct derivatives of orders 1 to 4 (B, `[dB]`, `B_(ij)k` and
/// the third derivatives, all symmetric) are evaluated as short dot
/// products, about 420 multiply-adds.
///
/// For fits of degree <= [`FIELD_ORDER`] the jet is the (curl-free part of
/// the) fitted polynomial itself. For higher degrees it drops the shifted
/// terms of degree 5 and more; with the point kept within [`JET_RECENTER`]
/// times the fit radius of the centre (re-centred otherwise) the dropped
/// part of a derivative of order `j` is of relative size about
/// `(|w| / rho)^(5 - j)` (`rho`: the distance over which the field varies,
/// at least the fit radius): for the example array's degree-6 fit about
/// 1e-10 (B), 1e-7 (`[dB]`), 2e-5 (`B_(ij)k`) and 1e-3 (third derivatives,
/// which only enter the finite-size force term), all below the accepted fit
/// errors (unit tests).
#[derive(Debug, Clone)]
pub(crate) struct LocalJet {
    center: [f64; 3],
    /// Per coil, the potential's derivatives per ampere at `center`
    /// (`[alpha]`, degree-ordered, the constant term zero).
    coil_potential: Vec<[f64; POTENTIAL_TERMS]>,
    /// The held currents (A).
    currents: Vec<f64>,
    /// The packed evaluation layout (see [`BLOCK_START`] and [`GATHER`]).
    packed: Box<[f64; JET_PACKED]>,
    shift: Vec<ShiftTerm>,
    potential: Vec<PotentialTerm>,
    /// The fit's coefficients coil-minor (`[(i * N + alpha) * m + n]`), so
    /// that one Taylor-shift term updates all coils at once.
    fit_by_coil: Vec<f64>,
    /// The shifted field jets, coil-minor (`[(i * JET_TERMS + beta) * m + n]`;
    /// `m` rounded up to whole [`COIL_BLOCK`]s, like `fit_by_coil`).
    field_by_coil: Vec<f64>,
    /// `u0^gamma` over the fit's monomials.
    mono: Vec<f64>,
    valid: bool,
    /// The processor's vector instructions, detected once.
    arch: pulp::Arch,
}

/// `a! / (a - b)!`.
fn falling(a: usize, b: usize) -> f64 {
    (a - b + 1..=a).map(|k| k as f64).product()
}

impl LocalJet {
    pub(crate) fn new(fit: &FittedField) -> Self {
        let fit_index = |e: [usize; 3]| fit.exponents.iter().position(|x| *x == e);
        let binom = |a: usize, b: usize| falling(a, b) / falling(b, b);
        let mut shift = Vec::new();
        // Beta-major order: the terms of one jet coefficient are consecutive,
        // so each is summed in registers over a block of coils.
        for (beta, b) in JET_EXPS.iter().enumerate() {
            for (gamma, g) in fit.exponents.iter().enumerate() {
                let a = [b[0] + g[0], b[1] + g[1], b[2] + g[2]];
                if let Some(alpha) = fit_index(a) {
                    shift.push(ShiftTerm {
                        beta,
                        alpha,
                        gamma,
                        factor: binom(a[0], b[0]) * binom(a[1], b[1]) * binom(a[2], b[2]),
                    });
                }
            }
        }
        let mut potential = Vec::new();
        for (alpha, a) in POTENTIAL_EXPS.iter().enumerate().skip(1) {
            let sources: Vec<usize> = (0..3).filter(|&i| a[i] > 0).collect();
            for &i in &sources {
                let mut b = *a;
                b[i] -= 1;
                let beta_factorial =
                    falling(b[0], b[0]) * falling(b[1], b[1]) * falling(b[2], b[2]);
                potential.push(PotentialTerm {
                    alpha,
                    source: i * JET_TERMS + monomial_index(b),
                    factor: -beta_factorial / sources.len() as f64,
                });
            }
        }
        let (m, nm) = (padded_coils(fit.coils()), fit.exponents.len());
        let mut fit_by_coil = vec![0.0; 3 * nm * m];
        for (n, c) in fit.coefficients.iter().enumerate() {
            for (k, &v) in c.iter().enumerate().take(3 * nm) {
                fit_by_coil[k * m + n] = v;
            }
        }
        Self {
            center: [0.0; 3],
            coil_potential: vec![[0.0; POTENTIAL_TERMS]; fit.coils()],
            fit_by_coil,
            field_by_coil: vec![0.0; 3 * JET_TERMS * m],
            currents: vec![0.0; fit.coils()],
            packed: Box::new([0.0; JET_PACKED]),
            shift,
            potential,
            mono: vec![0.0; fit.exponents.len()],
            valid: false,
            arch: pulp::Arch::new(),
        }
    }

    /// Re-centres the jet at `center` (m): the exact Taylor coefficients of
    /// every coil's fitted polynomial about `center` up to [`FIELD_ORDER`]
    /// (normalized coordinates, binomials per axis), scaled to physical
    /// units and turned into the potential's derivatives. Then combines them
    /// with the held currents.
    pub(crate) fn recenter(&mut self, fit: &FittedField, center: [f64; 3]) {
        let nm = fit.exponents.len();
        let u0 = center.map(|c| c / fit.radius);
        let mut pw = [[1.0; MAX_FIT_DEGREE + 1]; 3];
        for c in 0..3 {
            for k in 1..=fit.degree {
                pw[c][k] = pw[c][k - 1] * u0[c];
            }
        }
        for (m, e) in self.mono.iter_mut().zip(&fit.exponents) {
            *m = pw[0][e[0]] * pw[1][e[1]] * pw[2][e[2]];
        }
        let mut scale = [1.0; FIELD_ORDER + 1];
        for k in 1..=FIELD_ORDER {
            scale[k] = scale[k - 1] / fit.radius;
        }
        let m = padded_coils(self.coil_potential.len());
        self.arch.dispatch(ShiftJet {
            shift: &self.shift,
            mono: &self.mono,
            fit_by_coil: &self.fit_by_coil,
            field: &mut self.field_by_coil,
            coils: m,
            monomials: nm,
        });
        let field = &self.field_by_coil;
        for (n, out) in self.coil_potential.iter_mut().enumerate() {
            *out = [0.0; POTENTIAL_TERMS];
            for t in &self.potential {
                let e = JET_EXPS[t.source % JET_TERMS];
                let s = scale[e[0] + e[1] + e[2]];
                out[t.alpha] += t.factor * s * field[t.source * m + n];
            }
        }
        self.center = center;
        self.valid = true;
        self.combine();
    }

    /// Holds `currents` (A) from now on: re-centres at `center` (m) if the
    /// jet is stale or `center` is beyond [`JET_RECENTER`] fit radii, and
    /// combines the coil potentials with the currents (about 860 flops for
    /// eight coils).
    pub(crate) fn set_currents(&mut self, fit: &FittedField, currents: &[f64], center: [f64; 3]) {
        self.currents.copy_from_slice(currents);
        if self.needs_recenter(fit, center) {
            self.recenter(fit, center);
        } else {
            self.combine();
        }
    }

    fn needs_recenter(&self, fit: &FittedField, p: [f64; 3]) -> bool {
        let lim = JET_RECENTER * fit.radius;
        let d2: f64 = (0..3).map(|c| (p[c] - self.center[c]).powi(2)).sum();
        !self.valid || d2 > lim * lim
    }

    /// The combined potential gathered into the dot-product layout.
    fn combine(&mut self) {
        self.arch.dispatch(CombineJet {
            coil_potential: &self.coil_potential,
            currents: &self.currents,
            packed: &mut self.packed,
        });
    }

    /// The packed jet, the offset `w = p - centre` for an evaluation at `p`
    /// (m) and the vector instructions to evaluate it with
    /// ([`potential_blocks`]), re-centring first when `p` is farther than
    /// [`JET_RECENTER`] fit radii from the centre (or the jet is stale).
    pub(crate) fn packed_at(
        &mut self,
        fit: &FittedField,
        p: [f64; 3],
    ) -> (&[f64; JET_PACKED], [f64; 3], pulp::Arch) {
        if self.needs_recenter(fit, p) {
            self.recenter(fit, p);
        }
        let w = [
            p[0] - self.center[0],
            p[1] - self.center[1],
            p[2] - self.center[2],
        ];
        (&self.packed, w, self.arch)
    }

    /// The 20 derivative columns per field component (the layout of
    /// [`MonomialTable`] rows, physical units) at `p` (m).
    #[cfg(test)]
    pub(crate) fn columns_at(&mut self, fit: &FittedField, p: [f64; 3]) -> [[f64; 20]; 3] {
        let (packed, w, _) = self.packed_at(fit, p);
        let blocks = potential_blocks(packed, w);
        let mut acc = [[0.0; 20]; 3];
        for (a, cols) in acc.iter_mut().zip(&FIELD_COLUMN) {
            for (v, &c) in a.iter_mut().zip(cols) {
                *v = -block_entry(&blocks, usize::from(c));
            }
        }
        acc
    }

    /// [`Self::columns_at`] as an expansion with the third derivatives.
    #[cfg(test)]
    pub(crate) fn expansion_at(
        &mut self,
        fit: &FittedField,
        p: [f64; 3],
        third: Option<&mut ThirdDerivatives>,
    ) -> FieldExpansion {
        let acc = self.columns_at(fit, p);
        expansion_from_columns(&acc, 1.0, 3, third)
    }
}

/// [`LocalJet::combine`]: the coil potentials weighted by the currents,
/// gathered into the packed layout, with the processor's vector instructions.
struct CombineJet<'a> {
    coil_potential: &'a [[f64; POTENTIAL_TERMS]],
    currents: &'a [f64],
    packed: &'a mut [f64; JET_PACKED],
}

impl pulp::WithSimd for CombineJet<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        // 64 entries: a 6-bit index needs no bounds check.
        let mut phi = [0.0; 64];
        for (c, &i) in self.coil_potential.iter().zip(self.currents) {
            for (o, &v) in phi.iter_mut().zip(c) {
                *o += i * v;
            }
        }
        for (o, &g) in self.packed.iter_mut().zip(&GATHER) {
            *o = phi[usize::from(g) & 63];
        }
    }
}

/// Coils per register block of the re-centring shift.
const COIL_BLOCK: usize = 8;

/// The coil count rounded up to whole [`COIL_BLOCK`]s (the coil-minor
/// layouts are padded with zero coils).
fn padded_coils(m: usize) -> usize {
    m.div_ceil(COIL_BLOCK) * COIL_BLOCK
}

/// The Taylor shift of [`LocalJet::recenter`] for all coils at once
/// (coil-minor layouts), with the processor's vector instructions.
struct ShiftJet<'a> {
    shift: &'a [ShiftTerm],
    mono: &'a [f64],
    fit_by_coil: &'a [f64],
    field: &'a mut [f64],
    coils: usize,
    monomials: usize,
}

impl pulp::WithSimd for ShiftJet<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        let (m, nm) = (self.coils, self.monomials);
        let shift = self.shift;
        let mut start = 0;
        while start < shift.len() {
            let beta = shift[start].beta;
            let end = start + shift[start..].iter().take_while(|t| t.beta == beta).count();
            for block in 0..m / COIL_BLOCK {
                let mut acc = [[0.0; COIL_BLOCK]; 3];
                for t in &shift[start..end] {
                    let f = t.factor * self.mono[t.gamma];
                    for (i, a) in acc.iter_mut().enumerate() {
                        let at = (i * nm + t.alpha) * m + block * COIL_BLOCK;
                        if let Some(src) = self.fit_by_coil.get(at..at + COIL_BLOCK) {
                            for (x, &v) in a.iter_mut().zip(src) {
                                *x += f * v;
                            }
                        }
                    }
                }
                for (i, a) in acc.iter().enumerate() {
                    let at = (i * JET_TERMS + beta) * m + block * COIL_BLOCK;
                    if let Some(dst) = self.field.get_mut(at..at + COIL_BLOCK) {
                        dst.copy_from_slice(a);
                    }
                }
            }
            start = end;
        }
    }
}

/// The potential jet's derivatives at `w` by order: `d1` the three first
/// derivatives (padded to 4), `d2` the six second, `d3` the ten third and
/// `d4` the fifteen fourth (padded to 16), each degree-ordered (see
/// [`monomial_index`]). Inlined into a vector-dispatched caller.
#[inline(always)]
#[allow(clippy::type_complexity, reason = "the four blocks by order")]
pub(crate) fn potential_blocks(
    packed: &[f64; JET_PACKED],
    w: [f64; 3],
) -> ([f64; 4], [f64; 6], [f64; 10], [f64; 16]) {
    // w^k / k!, so that the jet's entries need no factorials.
    const INVERSE: [f64; FIELD_ORDER + 1] = [1.0, 1.0, 0.5, 1.0 / 3.0, 0.25];
    let mut pw = [[1.0; FIELD_ORDER + 1]; 3];
    for c in 0..3 {
        for k in 1..=FIELD_ORDER {
            pw[c][k] = pw[c][k - 1] * w[c] * INVERSE[k];
        }
    }
    let mut mono = [0.0; JET_TERMS];
    for (m, e) in mono.iter_mut().zip(&JET_EXPS) {
        *m = pw[0][e[0]] * pw[1][e[1]] * pw[2][e[2]];
    }
    (
        block_update::<35, 4>(packed, BLOCK_START[0], &mono),
        block_update::<20, 6>(packed, BLOCK_START[1], &mono),
        block_update::<10, 10>(packed, BLOCK_START[2], &mono),
        block_update::<4, 16>(packed, BLOCK_START[3], &mono),
    )
}

/// The derivative of degree-ordered index `k` (1..35) from the blocks of
/// [`potential_blocks`] (0 otherwise).
#[cfg(test)]
fn block_entry(blocks: &([f64; 4], [f64; 6], [f64; 10], [f64; 16]), k: usize) -> f64 {
    match k {
        1..=3 => blocks.0[k - 1],
        4..=9 => blocks.1[k - 4],
        10..=19 => blocks.2[k - 10],
        20..=34 => blocks.3[k - 20],
        _ => 0.0,
    }
}

/// Assembles the expansion from the 20 derivative columns per component
/// (in units of `1/radius^order`).
#[inline]
fn expansion_from_columns(
    acc: &[[f64; 20]; 3],
    radius: f64,
    order: usize,
    mut third: Option<&mut ThirdDerivatives>,
) -> FieldExpansion {
    let mut e = FieldExpansion::zero();
    for i in 0..3 {
        let acc = &acc[i];
        e.b[i] = acc[0];
        for j in 0..3 {
            e.gradient[i][j] = acc[1 + j] / radius;
        }
        if order >= 2 {
            let r2 = radius * radius;
            let h = [
                [acc[4], acc[5], acc[6]],
                [acc[5], acc[7], acc[8]],
                [acc[6], acc[8], acc[9]],
            ];
            for j in 0..3 {
                for k in 0..3 {
                    e.second_gradient[i][j][k] = h[j][k] / r2;
                }
            }
        }
        if order >= 3 {
            if let Some(t) = third.as_deref_mut() {
                let r3 = radius * radius * radius;
                for j in 0..3 {
                    for k in 0..3 {
                        for l in 0..3 {
                            t[i][j][k][l] = acc[TRIPLE[j][k][l]] / r3;
                        }
                    }
                }
            }
        }
    }
    e
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, reason = "test")]
    use super::*;

    /// Largest deviations of the jet and of the full fitted polynomial from
    /// `reference` (the fit itself when `None`, else the exact field of the
    /// array) over points at up to [`JET_RECENTER`] fit radii from the jet's
    /// centre, relative to the largest magnitude, for B, `[dB]`, `B_(ij)k`
    /// and (against the fit only) the third derivatives.
    fn jet_errors(fit: &FittedField, exact: Option<&CoilArray>) -> ([f64; 4], [f64; 4]) {
        let currents: Vec<f64> = (0..fit.coils())
            .map(|n| 3.0 + 10.0 * (0.7 * n as f64).sin())
            .collect();
        let mut combined = vec![0.0; 3 * fit.monomials()];
        fit.combine(&currents, &mut combined);
        let mut jet = LocalJet::new(fit);
        let center = [0.004, -0.003, 0.005];
        jet.set_currents(fit, &currents, center);
        let mut table = MonomialTable::new(fit.monomials());
        let (mut dev, mut dev_fit, mut mag) = ([0.0_f64; 4], [0.0_f64; 4], [0.0_f64; 4]);
        for k in 0..40 {
            let (a, b) = (0.9 * k as f64, 2.3 * k as f64);
            let rho = JET_RECENTER * fit.radius() * (0.25 + 0.75 * ((k % 4) as f64 / 3.0));
            let dir = [a.cos() * b.sin(), a.sin() * b.sin(), b.cos()];
            let p = [0, 1, 2].map(|c| center[c] + 0.999 * rho * dir[c]);
            let mut t_jet = [[[[0.0; 3]; 3]; 3]; 3];
            let mut t_fit = [[[[0.0; 3]; 3]; 3]; 3];
            let e_jet = jet.expansion_at(fit, p, Some(&mut t_jet));
            let e_fit = fit.expansion_at(&combined, p, &mut table, 3, Some(&mut t_fit));
            let (e_ref, t_ref) = match exact {
                None => (e_fit, Some(t_fit)),
                Some(array) => (
                    crate::simulate::wrench::exact_expansion(array, p, &currents).unwrap(),
                    None,
                ),
            };
            let mut note = |q: usize, x: f64, y: f64, r: f64| {
                dev[q] = dev[q].max((x - r).abs());
                dev_fit[q] = dev_fit[q].max((y - r).abs());
                mag[q] = mag[q].max(r.abs());
            };
            for i in 0..3 {
                note(0, e_jet.b[i], e_fit.b[i], e_ref.b[i]);
                for j in 0..3 {
                    note(
                        1,
                        e_jet.gradient[i][j],
                        e_fit.gradient[i][j],
                        e_ref.gradient[i][j],
                    );
                    for l in 0..3 {
                        note(
                            2,
                            e_jet.second_gradient[i][j][l],
                            e_fit.second_gradient[i][j][l],
                            e_ref.second_gradient[i][j][l],
                        );
                        if let Some(t) = &t_ref {
                            for n in 0..3 {
                                note(3, t_jet[i][j][l][n], t_fit[i][j][l][n], t[i][j][l][n]);
                            }
                        }
                    }
                }
            }
        }
        assert!(!jet.needs_recenter(fit, center));
        let rel =
            |d: [f64; 4]| [0, 1, 2, 3].map(|q| if mag[q] > 0.0 { d[q] / mag[q] } else { 0.0 });
        (rel(dev), rel(dev_fit))
    }

    /// A fit that is the gradient of a quintic potential is its own jet: the
    /// Taylor shift and the potential are exact (1e-12 relative, rounding).
    #[test]
    fn jet_of_a_gradient_quartic_is_exact() {
        let array = CoilArray::lgmss_eight_coil(0.10).unwrap();
        let mut fit = FittedField::new(&array, 4, 0.02).unwrap();
        let n = fit.monomials();
        let quintic = exponents(5);
        for (c, coef) in fit.coefficients.iter_mut().enumerate() {
            coef.iter_mut().for_each(|v| *v = 0.0);
            for (k, a) in quintic.iter().enumerate().skip(1) {
                let phi = 1e-3 * ((3 * c + 7 * k) as f64 * 0.61).sin();
                for i in 0..3 {
                    if a[i] > 0 {
                        let mut b = *a;
                        b[i] -= 1;
                        coef[i * n + monomial_index(b)] -= a[i] as f64 * phi;
                    }
                }
            }
        }
        let (e, _) = jet_errors(&fit, None);
        println!("{e:?}");
        assert!(e.iter().all(|&x| x < 1e-12), "{e:?}");
    }

    /// A degree-6 fit over 20 mm: the jet (the curl-free part of the fit,
    /// truncated at order 4 in B) is as close to the exact field as the fit
    /// itself, within 10 % of the fit's own deviation (measured: B 1.4e-6
    /// for both, `[dB]` 3.9e-5, `B_(ij)k` 3.3e-4); and it stays within 1e-6
    /// (B), 1e-4 (`[dB]`), 2e-3 (`B_(ij)k`) and 5e-3 (third derivatives,
    /// which enter only the finite-size force term) of the fit (measured
    /// 1.4e-7, 2.4e-5, 2.1e-4, 6.9e-4: the fit's curl, below its error).
    #[test]
    fn jet_of_a_sextic_fit_is_as_accurate_as_the_fit() {
        let array = CoilArray::lgmss_eight_coil(0.10).unwrap();
        let fit = FittedField::new(&array, 6, 0.02).unwrap();
        let (e, _) = jet_errors(&fit, None);
        println!("against the fit {e:?}");
        assert!(
            e[0] < 1e-6 && e[1] < 1e-4 && e[2] < 2e-3 && e[3] < 5e-3,
            "{e:?}"
        );
        let (jet, own) = jet_errors(&fit, Some(&array));
        println!("against the exact field: jet {jet:?}, fit {own:?}");
        for q in 0..3 {
            assert!(jet[q] <= 1.1 * own[q], "{q}: jet {jet:?} fit {own:?}");
        }
    }

    /// The constant monomial table is the generated one.
    #[test]
    fn jet_monomial_table_matches_the_generated_order() {
        assert_eq!(JET_EXPS.to_vec(), exponents(FIELD_ORDER));
        assert_eq!(POTENTIAL_EXPS.to_vec(), exponents(JET_ORDER));
        assert_eq!(COLUMNS.to_vec(), exponents(3));
        for (k, e) in POTENTIAL_EXPS.iter().enumerate() {
            assert_eq!(monomial_index(*e), k);
        }
    }
}
