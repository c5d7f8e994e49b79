//! The magnetic force and torque on the core at any pose: the second-order
//! field expansion generalized from the paper's eqs. 11-23, and the volume
//! integration of the magnetization.
//!
//! # Second-order expansion at any pose
//!
//! Write the field about the centroid `c` as
//! `B_i(c + r) = B_i + G_ij r_j + H_ijk r_j r_k / 2` (`G = [dB]`,
//! `H_ijk = B_(ij)k`, all at `c`, inertial axes). The core carries the uniform
//! magnetization `M = M R e_z` (body `z̄` turned into the inertial frame by
//! `R`), with moment `m = v M`. Over the cylinder the odd moments of `r`
//! vanish and the second moments are `<r_a r_b> = S_ab` with
//! `S = R diag(l^2/12, a^2/4, a^2/4) R^T` (the core's second-moment tensor
//! turned with the body). Integrating the force density `(M . grad) B` and the
//! torque density `M x B + r x (M . grad) B` term by term:
//!
//! * `F_i = G_ij m_j + (1/2) m_j T_ijkl S_kl` with the third derivatives
//!   `T_ijkl = d^3 B_i / dx_j dx_k dx_l` (expanding `dB/dx_j` one order
//!   further than B). The first part is the paper's eq. 18; the second is
//!   the finite-size correction of the force, of relative size `(l/h)^2`
//!   (about 6 % for the example core at h = 0.1 m). It needs third
//!   derivatives, which the fitted fields provide; with the exact evaluator
//!   (derivatives to second order only) it is left out,
//! * `T = m x B + (1/2) m x (H : S) + eps_abi S_bk H_ijk m_j`, where
//!   `(H : S)_i = H_ikl S_kl`.
//!
//! At the paper's pose (`R = I`, `M` along `z`) the last term is
//! `T_z = v M (l^2/12 - a^2/4) B_(xy)z = v M c_z B_(xy)z` (eq. 13) and zero
//! for `T_x`, `T_y`; the middle term adds `-(1/2) v M c_z B_(yx)x` to `T_x`
//! and `(1/2) v M c_z B_(xx)x` to `T_y`, the second-order-gradient terms the
//! paper drops from eqs. 11-12 (its eqs. 15-17 and 21-23 are the first-order
//! expansions of these in the angles). Nothing here assumes small angles: the
//! field is taken at the actual centroid and `R` is the actual attitude.
//!
//! # Volume integration
//!
//! The same densities integrated over the cylinder with the quadrature of
//! [`crate::volume_wrench`] (Gauss-Legendre along the axis and in the radius,
//! trapezoidal in the azimuth): exact for any core size up to the
//! quadrature error. With the exact field this calls
//! [`crate::volume_wrench`] itself; with a fitted field the nodes are
//! precomputed once and every node costs one polynomial evaluation.
#![allow(
    clippy::needless_range_loop,
    reason = "index loops mirror the tensor and Runge-Kutta notation"
)]

use crate::array::CoilArray;
use crate::error::LevitationError;
use crate::field::FieldExpansion;
use crate::linear_model::{Rotation, Wrench, mat3_t_vec, mat3_vec};
use crate::magnet::MagnetCore;
use crate::quadrature::gauss_legendre;
use crate::volume::VolumeQuadrature;

use super::dynamics::cross;

/// Third derivatives `t[i][j][k][l] = d^3 B_i / dx_j dx_k dx_l` (T/m^3).
pub type ThirdDerivatives = [[[[f64; 3]; 3]; 3]; 3];

/// The second-order expansion wrench (see the module docs) for the total
/// field expansion `e` at the centroid (inertial axes), the third
/// derivatives `third` if available (the force's finite-size term) and the
/// attitude `r` (body to inertial). Returns body-axis torque and force.
pub fn expansion_wrench(
    core: &MagnetCore,
    e: &FieldExpansion,
    third: Option<&ThirdDerivatives>,
    r: &Rotation,
) -> Wrench {
    let vm = core.moment();
    let m = [vm * r[0][2], vm * r[1][2], vm * r[2][2]];
    let sb = core.second_moments();
    // S = R diag(sb) R^T
    let mut s = [[0.0; 3]; 3];
    for a in 0..3 {
        for b in 0..3 {
            s[a][b] = (0..3).map(|k| r[a][k] * sb[k] * r[b][k]).sum();
        }
    }
    let g = &e.gradient;
    let h = &e.second_gradient;
    let mut force = [0, 1, 2].map(|i| g[i][0] * m[0] + g[i][1] * m[1] + g[i][2] * m[2]);
    if let Some(t) = third {
        for (i, f) in force.iter_mut().enumerate() {
            let mut acc = 0.0;
            for j in 0..3 {
                for k in 0..3 {
                    for l in 0..3 {
                        acc += m[j] * t[i][j][k][l] * s[k][l];
                    }
                }
            }
            *f += 0.5 * acc;
        }
    }
    let mut hs = [0.0; 3];
    for (i, o) in hs.iter_mut().enumerate() {
        for k in 0..3 {
            for l in 0..3 {
                *o += h[i][k][l] * s[k][l];
            }
        }
    }
    // w_ib = sum_jk H_ijk m_j S_bk; third term T_a = eps_abi w_ib.
    let mut w = [[0.0; 3]; 3];
    for i in 0..3 {
        for b in 0..3 {
            let mut acc = 0.0;
            for j in 0..3 {
                for k in 0..3 {
                    acc += h[i][j][k] * m[j] * s[b][k];
                }
            }
            w[i][b] = acc;
        }
    }
    let third = [w[2][1] - w[1][2], w[0][2] - w[2][0], w[1][0] - w[0][1]];
    let mxb = cross(m, e.b);
    let mxhs = cross(m, hs);
    let torque = [0, 1, 2].map(|a| mxb[a] + 0.5 * mxhs[a] + third[a]);
    Wrench {
        torque: mat3_t_vec(r, torque),
        force: mat3_t_vec(r, force),
    }
}

/// Column index of the symmetric second derivative `(j, k)` in the 20
/// derivative columns (`4..10`: xx, xy, xz, yy, yz, zz).
const SECOND: [[usize; 3]; 3] = [[4, 5, 6], [5, 7, 8], [6, 8, 9]];
/// Column index of the sorted third-derivative triple `(j, k, l)` (`10..20`).
const THIRD: [[[usize; 3]; 3]; 3] = {
    let mut t = [[[0usize; 3]; 3]; 3];
    let mut j = 0;
    while j < 3 {
        let mut k = 0;
        while k < 3 {
            let mut l = 0;
            while l < 3 {
                // Counts of x, y, z in the triple give its column.
                let mut n = [0usize; 3];
                n[j] += 1;
                n[k] += 1;
                n[l] += 1;
                let list = [
                    [3, 0, 0],
                    [2, 1, 0],
                    [2, 0, 1],
                    [1, 2, 0],
                    [1, 1, 1],
                    [1, 0, 2],
                    [0, 3, 0],
                    [0, 2, 1],
                    [0, 1, 2],
                    [0, 0, 3],
                ];
                let mut q = 0;
                while q < 10 {
                    if list[q][0] == n[0] && list[q][1] == n[1] && list[q][2] == n[2] {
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

/// [`expansion_wrench`] from the 20 derivative columns per field component
/// (value, `[dB]`, the six `B_(ij)k`, the ten third derivatives; physical
/// units), with the symmetric contractions formed once instead of over the
/// full tensors: the same formulas, about a third of the work. `third`
/// includes the finite-size force term. Runs with the processor's vector
/// instructions (see [`ColumnWrench`]).
#[inline]
pub(crate) fn expansion_wrench_columns(
    core: &MagnetCore,
    acc: &[[f64; 20]; 3],
    third: bool,
    r: &Rotation,
) -> Wrench {
    pulp::Arch::new().dispatch(ColumnWrench {
        core,
        acc,
        third,
        r,
    })
}

/// The arguments of [`expansion_wrench_columns`], for the dispatch to the
/// processor's vector instructions.
struct ColumnWrench<'a> {
    core: &'a MagnetCore,
    acc: &'a [[f64; 20]; 3],
    third: bool,
    r: &'a Rotation,
}

impl pulp::WithSimd for ColumnWrench<'_> {
    type Output = Wrench;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Wrench {
        column_wrench(self.core, self.acc, self.third, self.r)
    }
}

#[inline(always)]
fn column_wrench(core: &MagnetCore, acc: &[[f64; 20]; 3], third: bool, r: &Rotation) -> Wrench {
    let vm = core.moment();
    let m = [vm * r[0][2], vm * r[1][2], vm * r[2][2]];
    let sb = core.second_moments();
    let mut s = [[0.0; 3]; 3];
    for a in 0..3 {
        for b in 0..3 {
            s[a][b] =
                r[a][0] * sb[0] * r[b][0] + r[a][1] * sb[1] * r[b][1] + r[a][2] * sb[2] * r[b][2];
        }
    }
    // Contraction weights over the symmetric columns.
    let mut sv = [0.0; 20];
    let mut u = [[0.0; 20]; 3];
    let mut v = [0.0; 20];
    for j in 0..3 {
        for k in 0..3 {
            let c = SECOND[j][k];
            sv[c] += s[j][k];
            for b in 0..3 {
                u[b][c] += m[j] * s[b][k];
            }
            if third {
                for l in 0..3 {
                    v[THIRD[j][k][l]] += m[j] * s[k][l];
                }
            }
        }
    }
    let mut force = [0.0; 3];
    let mut b_field = [0.0; 3];
    let mut hs = [0.0; 3];
    let mut w = [[0.0; 3]; 3];
    for i in 0..3 {
        let a = &acc[i];
        b_field[i] = a[0];
        let mut f = a[1] * m[0] + a[2] * m[1] + a[3] * m[2];
        if third {
            let mut t = 0.0;
            for q in 10..20 {
                t += a[q] * v[q];
            }
            f += 0.5 * t;
        }
        force[i] = f;
        let (mut h, mut w0, mut w1, mut w2) = (0.0, 0.0, 0.0, 0.0);
        for q in 4..10 {
            h += a[q] * sv[q];
            w0 += a[q] * u[0][q];
            w1 += a[q] * u[1][q];
            w2 += a[q] * u[2][q];
        }
        hs[i] = h;
        w[i] = [w0, w1, w2];
    }
    let third_term = [w[2][1] - w[1][2], w[0][2] - w[2][0], w[1][0] - w[0][1]];
    let mxb = cross(m, b_field);
    let mxhs = cross(m, hs);
    let torque_at = |a: usize| mxb[a] + 0.5 * mxhs[a] + third_term[a];
    let torque = [torque_at(0), torque_at(1), torque_at(2)];
    Wrench {
        torque: mat3_t_vec(r, torque),
        force: mat3_t_vec(r, force),
    }
}

/// Volume quadrature nodes in body coordinates with their weights (m^3).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct VolumeNodes {
    pub points: Vec<[f64; 3]>,
    pub weights: Vec<f64>,
}

impl VolumeNodes {
    /// The nodes of [`crate::volume_wrench`] for `core`.
    pub(crate) fn new(core: &MagnetCore, q: &VolumeQuadrature) -> Result<Self, LevitationError> {
        if q.axial == 0 || q.radial == 0 || q.azimuthal == 0 {
            return Err(LevitationError::InvalidParameter {
                owner: "volume quadrature".into(),
                parameter: "nodes",
                value: 0.0,
                valid: "every direction needs at least one node",
            });
        }
        let (a, l) = (core.radius(), core.length());
        let (xa, wa) = gauss_legendre(q.axial);
        let (xr, wr) = gauss_legendre(q.radial);
        let dphi = core::f64::consts::TAU / q.azimuthal as f64;
        let mut points = Vec::new();
        let mut weights = Vec::new();
        for (&u, &wu) in xa.iter().zip(&wa) {
            for (&s, &ws) in xr.iter().zip(&wr) {
                let rho = 0.5 * a * (s + 1.0);
                for k in 0..q.azimuthal {
                    let phi = (k as f64 + 0.5) * dphi;
                    points.push([0.5 * l * u, rho * phi.cos(), rho * phi.sin()]);
                    weights.push((0.5 * l * wu) * (0.5 * a * ws * rho) * dphi);
                }
            }
        }
        Ok(Self { points, weights })
    }
}

/// Volume-integrated wrench (body axes) with a field evaluator returning the
/// total expansion (B and `[dB]` are used) at an inertial point.
pub(crate) fn volume_wrench_with<E>(
    core: &MagnetCore,
    nodes: &VolumeNodes,
    centroid: [f64; 3],
    r: &Rotation,
    mut field: E,
) -> Result<Wrench, LevitationError>
where
    E: FnMut([f64; 3]) -> Result<FieldExpansion, LevitationError>,
{
    let mag = core.magnetization();
    let mi = [mag * r[0][2], mag * r[1][2], mag * r[2][2]];
    let mut torque = [0.0; 3];
    let mut force = [0.0; 3];
    for (pb, &w) in nodes.points.iter().zip(&nodes.weights) {
        let d = mat3_vec(r, *pb);
        let p = [centroid[0] + d[0], centroid[1] + d[1], centroid[2] + d[2]];
        let e = field(p)?;
        let g = &e.gradient;
        let f = [0, 1, 2].map(|i| g[i][0] * mi[0] + g[i][1] * mi[1] + g[i][2] * mi[2]);
        let mxb = cross(mi, e.b);
        let rxf = cross(d, f);
        for i in 0..3 {
            force[i] += w * f[i];
            torque[i] += w * (mxb[i] + rxf[i]);
        }
    }
    Ok(Wrench {
        torque: mat3_t_vec(r, torque),
        force: mat3_t_vec(r, force),
    })
}

/// The exact total expansion of `array` at `p` for `currents`, accumulated
/// coil by coil without allocating.
pub(crate) fn exact_expansion(
    array: &CoilArray,
    p: [f64; 3],
    currents: &[f64],
) -> Result<FieldExpansion, LevitationError> {
    let mut e = FieldExpansion::zero();
    for (c, &i) in array.coils().iter().zip(currents) {
        e.add_scaled(&c.expansion_per_ampere(p)?, i);
    }
    Ok(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The column form equals [`expansion_wrench`] on the same (arbitrary)
    /// derivative data at a tilted attitude, to 1e-13 relative.
    #[test]
    fn column_wrench_equals_tensor_wrench() {
        let core = MagnetCore::lgmss_example();
        let mut acc = [[0.0; 20]; 3];
        for i in 0..3 {
            for q in 0..20 {
                acc[i][q] = ((7 * i + 3 * q) as f64 * 0.37).sin() * 10f64.powi(q as i32 % 4);
            }
        }
        let mut e = FieldExpansion::zero();
        let mut t = [[[[0.0; 3]; 3]; 3]; 3];
        for i in 0..3 {
            e.b[i] = acc[i][0];
            for j in 0..3 {
                e.gradient[i][j] = acc[i][1 + j];
                for k in 0..3 {
                    e.second_gradient[i][j][k] = acc[i][SECOND[j][k]];
                    for l in 0..3 {
                        t[i][j][k][l] = acc[i][THIRD[j][k][l]];
                    }
                }
            }
        }
        let (a, b, c) = (0.3f64, -0.7f64, 1.1f64);
        let tm = crate::linear_model::euler_321([a, b, c]);
        let mut r = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                r[i][j] = tm[j][i];
            }
        }
        for third in [false, true] {
            let want = expansion_wrench(&core, &e, third.then_some(&t), &r).to_array();
            let got = expansion_wrench_columns(&core, &acc, third, &r).to_array();
            let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            for k in 0..6 {
                assert!(
                    (got[k] - want[k]).abs() <= 1e-13 * scale,
                    "{k}: {got:?} vs {want:?}"
                );
            }
        }
    }
}
