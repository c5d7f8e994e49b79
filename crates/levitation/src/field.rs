//! Field values with their first and second spatial derivatives.

use serde::{Deserialize, Serialize};

/// Vacuum permeability used throughout ambkit: `4 pi 1e-7` H/m, the same value
/// as `ambkit-magnetics`. (CODATA 2022, used by magpylib, is
/// 1.25663706127e-6 H/m, smaller by a relative 1.4e-10.)
pub const MU_0: f64 = 4.0e-7 * core::f64::consts::PI;

/// The flux density at a point and its first two spatial derivatives:
/// the second-order Taylor expansion of B that the LGMSS model is built on.
///
/// * `b[i]` = `B_i` (T),
/// * `gradient[i][j]` = `dB_i/dx_j` (T/m), the paper's `[dB]` (eq. 19),
///   symmetric and traceless in free space,
/// * `second_gradient[i][j][k]` = `d^2 B_i / dx_j dx_k` (T/m^2), the paper's
///   `B_(ij)k`; fully symmetric and traceless over any index pair in free space.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FieldExpansion {
    /// B (T).
    pub b: [f64; 3],
    /// `dB_i/dx_j` (T/m).
    pub gradient: [[f64; 3]; 3],
    /// `d^2 B_i / dx_j dx_k` (T/m^2).
    pub second_gradient: [[[f64; 3]; 3]; 3],
}

impl FieldExpansion {
    /// All zeros.
    pub fn zero() -> Self {
        Self {
            b: [0.0; 3],
            gradient: [[0.0; 3]; 3],
            second_gradient: [[[0.0; 3]; 3]; 3],
        }
    }

    /// `self + k * other`, component by component (superposition of coils).
    pub fn add_scaled(&mut self, other: &Self, k: f64) {
        for i in 0..3 {
            self.b[i] += k * other.b[i];
            for j in 0..3 {
                self.gradient[i][j] += k * other.gradient[i][j];
                for l in 0..3 {
                    self.second_gradient[i][j][l] += k * other.second_gradient[i][j][l];
                }
            }
        }
    }

    /// Every component multiplied by `k`.
    pub fn scaled(&self, k: f64) -> Self {
        let mut out = Self::zero();
        out.add_scaled(self, k);
        out
    }

    /// `div B = trace [dB]` (T/m); zero in free space up to rounding.
    pub fn divergence(&self) -> f64 {
        self.gradient[0][0] + self.gradient[1][1] + self.gradient[2][2]
    }

    /// `curl B` (T/m); zero in current-free space up to rounding.
    pub fn curl(&self) -> [f64; 3] {
        let g = &self.gradient;
        [g[2][1] - g[1][2], g[0][2] - g[2][0], g[1][0] - g[0][1]]
    }

    /// B predicted at `point + d` by the second-order Taylor expansion (T).
    pub fn extrapolate(&self, d: [f64; 3]) -> [f64; 3] {
        let mut out = self.b;
        for (i, o) in out.iter_mut().enumerate() {
            for j in 0..3 {
                *o += self.gradient[i][j] * d[j];
                for k in 0..3 {
                    *o += 0.5 * self.second_gradient[i][j][k] * d[j] * d[k];
                }
            }
        }
        out
    }
}
