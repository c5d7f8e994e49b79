//! Current selection laws `I = C Î` (spec 2.10 step 8, 2.11): coil currents `I` as
//! linear combinations of control terms `Î` (control currents and the bias `I_b`).
//!
//! Conventions shared by every generated law: columns are `[i_x, i_y, (more controls),
//! I_b]` (the bias last, as in the text), rows follow the network's coils.

use faer::Mat;

use crate::error::{MagneticsError, Result};

/// Relative singular-value threshold below which a direction counts as null.
const RANK_TOLERANCE: f64 = 1e-10;

/// A current selection matrix `C` (coils x controls) with a name per control column.
#[derive(Debug, Clone, PartialEq)]
pub struct CurrentSelection {
    /// `C`, coils x controls: `I = C Î`.
    pub matrix: Mat<f64>,
    /// One name per column of `matrix` (`"i_x"`, `"i_y"`, `"I_b"`).
    pub control_names: Vec<String>,
}

impl CurrentSelection {
    /// A user-given law. Errors unless `matrix` has at least one row and column, every
    /// entry is finite, and there is one name per column.
    pub fn new(matrix: Mat<f64>, control_names: Vec<String>) -> Result<Self> {
        if matrix.nrows() == 0 || matrix.ncols() == 0 {
            return Err(MagneticsError::Size {
                what: format!(
                    "current selection matrix ({} x {})",
                    matrix.nrows(),
                    matrix.ncols()
                ),
                found: matrix.nrows().min(matrix.ncols()),
                expected: 1,
            });
        }
        if control_names.len() != matrix.ncols() {
            return Err(MagneticsError::Size {
                what: "control names of the current selection".into(),
                found: control_names.len(),
                expected: matrix.ncols(),
            });
        }
        for i in 0..matrix.nrows() {
            for j in 0..matrix.ncols() {
                let v = matrix[(i, j)];
                if !v.is_finite() {
                    return Err(MagneticsError::InvalidParameter {
                        element: "current selection".into(),
                        quantity: "matrix entry",
                        value: v,
                        valid: format!(
                            "entry (coil {}, control {}) must be finite",
                            i + 1,
                            control_names[j]
                        ),
                    });
                }
            }
        }
        Ok(CurrentSelection {
            matrix,
            control_names,
        })
    }

    /// A law from rows (one per coil) and column names. Errors on ragged rows.
    pub fn from_rows(rows: &[Vec<f64>], control_names: &[&str]) -> Result<Self> {
        let ncols = control_names.len();
        for (i, row) in rows.iter().enumerate() {
            if row.len() != ncols {
                return Err(MagneticsError::Size {
                    what: format!("row {} of the current selection", i + 1),
                    found: row.len(),
                    expected: ncols,
                });
            }
        }
        let matrix = Mat::from_fn(rows.len(), ncols, |i, j| rows[i][j]);
        Self::new(
            matrix,
            control_names.iter().map(|s| (*s).to_string()).collect(),
        )
    }

    /// The identity law: each coil is its own control term, named `"I_1"`, `"I_2"`, ...
    /// (spec 2.11.3 step 6).
    pub fn identity(coils: usize) -> Result<Self> {
        Self::new(
            Mat::identity(coils, coils),
            (1..=coils).map(|k| format!("I_{k}")).collect(),
        )
    }

    /// The rule of spec 2.11.5 for a heteropolar stator with one coil per pole at
    /// `pole_angles` (rad, from the x axis):
    /// `I_k = (-1)^k (cos theta_k i_x + sin theta_k i_y + I_b)`, `k = 0, 1, ...`.
    ///
    /// Columns `[i_x, i_y, I_b]`. The bias alternates N/S from pole to pole, so the
    /// number of poles must be even. (The text counts poles from 1 and writes
    /// `(-1)^i`; starting at 0 only flips every sign, which changes no force.) For a
    /// symmetric stator of `n` poles this gives `K_i = n mu0 N^2 I_b A / (2 g^2)`.
    pub fn heteropolar(pole_angles: &[f64]) -> Result<Self> {
        check_even_poles(pole_angles)?;
        let matrix = Mat::from_fn(pole_angles.len(), 3, |k, j| {
            let s = alternating(k);
            let th = pole_angles[k];
            s * [th.cos(), th.sin(), 1.0][j]
        });
        Self::new(matrix, names(&["i_x", "i_y", "I_b"]))
    }

    /// Horseshoe (quadrant) wiring: poles `2m` and `2m+1` form horseshoe `m`, their coils
    /// in series with opposite sense, driven by one current
    /// `I_m = cos phi_m i_x + sin phi_m i_y + I_b` with `phi_m` the mean angle of the two
    /// poles; coil currents `I_2m = I_m`, `I_2m+1 = -I_m`.
    ///
    /// Columns `[i_x, i_y, I_b]`. List the poles so that each horseshoe's poles are
    /// consecutive. For an eight-pole stator with poles at `+-22.5 deg` about the axes
    /// this is the usual four-quadrant (x, -x, y, -y horseshoe) wiring.
    pub fn horseshoe(pole_angles: &[f64]) -> Result<Self> {
        check_even_poles(pole_angles)?;
        let matrix = Mat::from_fn(pole_angles.len(), 3, |k, j| {
            let m = k / 2;
            let (a, b) = (pole_angles[2 * m], pole_angles[2 * m + 1]);
            // Mean direction, robust to the pair straddling the +-pi cut.
            let phi = (a.sin() + b.sin()).atan2(a.cos() + b.cos());
            alternating(k) * [phi.cos(), phi.sin(), 1.0][j]
        });
        Self::new(matrix, names(&["i_x", "i_y", "I_b"]))
    }

    /// Number of coils (rows).
    pub fn coils(&self) -> usize {
        self.matrix.nrows()
    }

    /// Number of control terms (columns).
    pub fn controls(&self) -> usize {
        self.matrix.ncols()
    }

    /// Coil currents `I = C Î` for control terms `control` (A).
    pub fn currents(&self, control: &[f64]) -> Result<Vec<f64>> {
        if control.len() != self.controls() {
            return Err(MagneticsError::Size {
                what: "control vector".into(),
                found: control.len(),
                expected: self.controls(),
            });
        }
        Ok((0..self.coils())
            .map(|i| {
                (0..self.controls())
                    .map(|j| self.matrix[(i, j)] * control[j])
                    .sum()
            })
            .collect())
    }

    /// Errors unless the law has one row per coil of a network with `coils` coils.
    pub fn check_coils(&self, coils: usize) -> Result<()> {
        if self.coils() == coils {
            Ok(())
        } else {
            Err(MagneticsError::Size {
                what: "rows of the current selection (one per coil)".into(),
                found: self.coils(),
                expected: coils,
            })
        }
    }

    /// The projection of spec 2.11.6: `C' = c (c^T c)^-1 c^T C`, with the columns of `c`
    /// (coils x r, full column rank) a basis of the coil-current directions that
    /// produce flux, i.e. of the orthogonal complement of `null(N)`. Column by column,
    /// the part of each control's currents that lies in `null(N)` (current that makes
    /// no flux, only heat) is removed; the fluxes, hence the forces, are unchanged.
    pub fn project_onto(&self, basis: &Mat<f64>) -> Result<Self> {
        if basis.nrows() != self.coils() {
            return Err(MagneticsError::Size {
                what: "rows of the projection basis c (one per coil)".into(),
                found: basis.nrows(),
                expected: self.coils(),
            });
        }
        let u = column_space(basis)?;
        if u.ncols() < basis.ncols() {
            return Err(MagneticsError::Singular(format!(
                "the projection basis c ({} x {}) has rank {} < {}: its columns must be \
                 independent for c^T c to be invertible",
                basis.nrows(),
                basis.ncols(),
                u.ncols(),
                basis.ncols()
            )));
        }
        // c (c^T c)^-1 c^T = U U^T for an orthonormal basis U of range(c).
        let projected = &u * (u.transpose() * &self.matrix);
        Self::new(projected, self.control_names.clone())
    }

    /// The same projection with `c` derived from the linkage matrix `N` (rows: loop or
    /// node equations, columns: coils): `c` spans the row space of `N`, the orthogonal
    /// complement of `null(N)` (found by SVD; singular values below `1e-10` of the
    /// largest count as zero).
    pub fn project_out_null_currents(&self, linkage: &Mat<f64>) -> Result<Self> {
        if linkage.ncols() != self.coils() {
            return Err(MagneticsError::Size {
                what: "columns of the linkage matrix N (one per coil)".into(),
                found: linkage.ncols(),
                expected: self.coils(),
            });
        }
        let row_space = column_space(&linkage.transpose().to_owned())?;
        if row_space.ncols() == 0 {
            return Err(MagneticsError::Singular(
                "the linkage matrix N is zero: no coil current produces flux".into(),
            ));
        }
        self.project_onto(&row_space)
    }
}

/// An orthonormal basis (columns) of the range of `a`, by SVD.
///
/// # Performance
/// One SVD of an `m x r` matrix, `O(m r min(m, r))`.
pub fn column_space(a: &Mat<f64>) -> Result<Mat<f64>> {
    if a.nrows() == 0 || a.ncols() == 0 {
        return Ok(Mat::zeros(a.nrows(), 0));
    }
    let svd = a
        .thin_svd()
        .map_err(|e| MagneticsError::Singular(format!("SVD did not converge: {e:?}")))?;
    let s = svd.S().column_vector();
    let smax = (0..s.nrows()).map(|i| s[i]).fold(0.0_f64, f64::max);
    let keep: Vec<usize> = (0..s.nrows())
        .filter(|&i| smax > 0.0 && s[i] > RANK_TOLERANCE * smax)
        .collect();
    let u = svd.U();
    Ok(Mat::from_fn(a.nrows(), keep.len(), |i, j| u[(i, keep[j])]))
}

/// An orthonormal basis (columns) of `null(a)`, by SVD (relative tolerance `1e-10`).
pub fn null_space(a: &Mat<f64>) -> Result<Mat<f64>> {
    let n = a.ncols();
    if a.nrows() == 0 {
        return Ok(Mat::identity(n, n));
    }
    let svd = a
        .svd()
        .map_err(|e| MagneticsError::Singular(format!("SVD did not converge: {e:?}")))?;
    let s = svd.S().column_vector();
    let smax = (0..s.nrows()).map(|i| s[i]).fold(0.0_f64, f64::max);
    let rank = (0..s.nrows())
        .filter(|&i| smax > 0.0 && s[i] > RANK_TOLERANCE * smax)
        .count();
    let v = svd.V();
    Ok(Mat::from_fn(n, n - rank, |i, j| v[(i, rank + j)]))
}

fn alternating(k: usize) -> f64 {
    if k % 2 == 0 { 1.0 } else { -1.0 }
}

fn names(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| (*s).to_string()).collect()
}

fn check_even_poles(pole_angles: &[f64]) -> Result<()> {
    if pole_angles.is_empty() || pole_angles.len() % 2 != 0 {
        return Err(MagneticsError::InvalidParameter {
            element: "current selection".into(),
            quantity: "number of poles",
            value: pole_angles.len() as f64,
            valid: "an even number >= 2 (the bias alternates N/S from pole to pole)".into(),
        });
    }
    if let Some(k) = pole_angles.iter().position(|a| !a.is_finite()) {
        return Err(MagneticsError::InvalidParameter {
            element: format!("pole {}", k + 1),
            quantity: "angle",
            value: pole_angles[k],
            valid: "a finite angle in rad".into(),
        });
    }
    Ok(())
}
