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
//!
//! # Surface charges
//!
//! The exact model of the simulation ([`super::ForceModel::Charge`]) turns
//! the volume integral into the magnetization's surface charges
//! (`F = sum sigma B dS`, `T = sum sigma r x B dS`, `sigma = M . n` on the
//! curved face; see [`crate::charge_wrench`]): B only, at 60 points.
//!
//! # The held field of the digital mode
//!
//! With the currents held over a sample, the expansion model reads the
//! field from a Taylor jet of the coils' scalar potential about the core
//! (`jet_wrench`); the contraction uses the cylinder's second moments
//! `S = sigma I + kappa u u^T` (`u` the axis), keeping the traces so that
//! it equals the general form for any jet.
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
use super::field::{JET_PACKED, monomial_index, potential_blocks};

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
    body_wrench(r, m, e.b, hs, &w, force)
}

/// Column index of the symmetric second derivative `(j, k)` in the 20
/// derivative columns (`4..10`: xx, xy, xz, yy, yz, zz).
#[cfg(test)]
const SECOND: [[usize; 3]; 3] = [[4, 5, 6], [5, 7, 8], [6, 8, 9]];
/// Column index of the sorted third-derivative triple `(j, k, l)` (`10..20`).
#[cfg(test)]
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
/// includes the finite-size force term. The simulation evaluates the same
/// formulas from the potential jet instead ([`jet_wrench`]); this form
/// checks both against the tensor one.
#[cfg(test)]
pub(crate) fn expansion_wrench_columns(
    core: &MagnetCore,
    acc: &[[f64; 20]; 3],
    third: bool,
    r: &Rotation,
) -> Wrench {
    column_wrench(core, |i, q| acc[i][q], third, r)
}

/// [`expansion_wrench_columns`] evaluated straight from the packed
/// potential jet at the offset `w` (see
/// [`super::field::LocalJet::packed_at`]): the field's columns are read
/// from the potential's derivatives (`d^q B_i = -d^(q + e_i) Phi`), and the
/// jet evaluation and the contraction run with the processor's vector
/// instructions.
#[inline]
pub(crate) fn jet_wrench(
    arch: pulp::Arch,
    core: &MagnetCore,
    packed: &[f64; JET_PACKED],
    w: [f64; 3],
    third: bool,
    r: &Rotation,
) -> Wrench {
    let d = arch.dispatch(JetPotential { packed, w });
    arch.dispatch(PotentialWrench {
        core,
        d: &d,
        third,
        r,
    })
}

/// The potential's derivatives from the packed jet (`d[k]` for the
/// degree-ordered multi-index `k`, zero outside 1..35), for the dispatch.
struct JetPotential<'a> {
    packed: &'a [f64; JET_PACKED],
    w: [f64; 3],
}

impl pulp::WithSimd for JetPotential<'_> {
    type Output = [f64; 64];

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> [f64; 64] {
        let blocks = potential_blocks(self.packed, self.w);
        let mut d = [0.0; 64];
        d[1..4].copy_from_slice(&blocks.0[..3]);
        d[4..10].copy_from_slice(&blocks.1);
        d[10..20].copy_from_slice(&blocks.2);
        d[20..35].copy_from_slice(&blocks.3[..15]);
        d
    }
}

/// The contraction of [`jet_wrench`] on the potential's derivatives, for
/// the dispatch.
struct PotentialWrench<'a> {
    core: &'a MagnetCore,
    d: &'a [f64; 64],
    third: bool,
    r: &'a Rotation,
}

impl pulp::WithSimd for PotentialWrench<'_> {
    type Output = Wrench;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Wrench {
        potential_wrench(self.core, self.d, self.third, self.r)
    }
}

/// Degree-ordered index of the derivative `d^(e_i + e_j) Phi`.
const D2: [[usize; 3]; 3] = {
    let mut t = [[0; 3]; 3];
    let mut i = 0;
    while i < 9 {
        let mut e = [0; 3];
        e[i / 3] += 1;
        e[i % 3] += 1;
        t[i / 3][i % 3] = monomial_index(e);
        i += 1;
    }
    t
};

/// Degree-ordered index of `d^(e_i + e_j + e_k) Phi`.
const D3: [[[usize; 3]; 3]; 3] = {
    let mut t = [[[0; 3]; 3]; 3];
    let mut i = 0;
    while i < 27 {
        let mut e = [0; 3];
        e[i / 9] += 1;
        e[(i / 3) % 3] += 1;
        e[i % 3] += 1;
        t[i / 9][(i / 3) % 3][i % 3] = monomial_index(e);
        i += 1;
    }
    t
};

/// Degree-ordered index of `d^(e_i + e_j + e_k + e_l) Phi`.
const D4: [[[[usize; 3]; 3]; 3]; 3] = {
    let mut t = [[[[0; 3]; 3]; 3]; 3];
    let mut i = 0;
    while i < 81 {
        let mut e = [0; 3];
        e[i / 27] += 1;
        e[(i / 9) % 3] += 1;
        e[(i / 3) % 3] += 1;
        e[i % 3] += 1;
        t[i / 27][(i / 9) % 3][(i / 3) % 3][i % 3] = monomial_index(e);
        i += 1;
    }
    t
};

/// The expansion wrench (module docs) from the potential's derivatives `d`
/// (`B = -grad Phi`, degree-ordered, see [`jet_wrench`]), using the
/// cylinder's second moments `S = sigma I + kappa u u^T` (`u` the axis,
/// `sigma = a^2/4`, `kappa = c_z`): every contraction with `S` is a trace
/// plus contractions with `u`, about half the work of the general form. The
/// traces are kept, so the result equals [`expansion_wrench_columns`] for
/// any jet, harmonic or not (unit test).
#[inline(always)]
fn potential_wrench(core: &MagnetCore, d: &[f64; 64], third: bool, r: &Rotation) -> Wrench {
    let vm = core.moment();
    let m = [vm * r[0][2], vm * r[1][2], vm * r[2][2]];
    let u = [r[0][0], r[1][0], r[2][0]];
    let sb = core.second_moments();
    let (sigma, kappa) = (sb[1], sb[0] - sb[1]);
    let at = |k: usize| d[k & 63];
    // Third derivatives of the potential: v_ik = sum_l d_ikl u_l,
    // p_ib = sum_j d_ijb m_j and the traces sum_k d_ikk.
    let mut v = [[0.0; 3]; 3];
    let mut p = [[0.0; 3]; 3];
    let mut trace3 = [0.0; 3];
    for i in 0..3 {
        for k in 0..3 {
            let row = [at(D3[i][k][0]), at(D3[i][k][1]), at(D3[i][k][2])];
            v[i][k] = row[0] * u[0] + row[1] * u[1] + row[2] * u[2];
            p[i][k] = row[0] * m[0] + row[1] * m[1] + row[2] * m[2];
        }
        trace3[i] = at(D3[i][0][0]) + at(D3[i][1][1]) + at(D3[i][2][2]);
    }
    // In field terms (H = -d3): hs_i = sum_kl H_ikl S_kl and
    // w_ib = sum_jk H_ijk m_j S_bk.
    let mut hs = [0.0; 3];
    let mut w = [[0.0; 3]; 3];
    for i in 0..3 {
        let vu = v[i][0] * u[0] + v[i][1] * u[1] + v[i][2] * u[2];
        let vmi = v[i][0] * m[0] + v[i][1] * m[1] + v[i][2] * m[2];
        hs[i] = -(sigma * trace3[i] + kappa * vu);
        for b in 0..3 {
            w[i][b] = -(sigma * p[i][b] + kappa * u[b] * vmi);
        }
    }
    let mut force = [0.0; 3];
    for i in 0..3 {
        let g = [at(D2[i][0]), at(D2[i][1]), at(D2[i][2])];
        force[i] = -(g[0] * m[0] + g[1] * m[1] + g[2] * m[2]);
    }
    if third {
        // (1/2) sum_jkl T_ijkl m_j S_kl with T = -d4.
        for i in 0..3 {
            let mut acc = 0.0;
            for j in 0..3 {
                let t = &D4[i][j];
                let trace = at(t[0][0]) + at(t[1][1]) + at(t[2][2]);
                let mut uu = 0.0;
                for k in 0..3 {
                    uu += u[k] * (at(t[k][0]) * u[0] + at(t[k][1]) * u[1] + at(t[k][2]) * u[2]);
                }
                acc += m[j] * (sigma * trace + kappa * uu);
            }
            force[i] -= 0.5 * acc;
        }
    }
    let b_field = [-at(1), -at(2), -at(3)];
    body_wrench(r, m, b_field, hs, &w, force)
}

/// The expansion wrench in body axes from its inertial parts: the moment
/// `m`, the field `b`, `hs = H : S`, `w_ib = sum_jk H_ijk m_j S_bk` and the
/// force; `T = m x B + (1/2) m x hs + (w_21 - w_12, w_02 - w_20, w_10 - w_01)`.
#[inline(always)]
fn body_wrench(
    r: &Rotation,
    m: [f64; 3],
    b: [f64; 3],
    hs: [f64; 3],
    w: &[[f64; 3]; 3],
    force: [f64; 3],
) -> Wrench {
    let third_term = [w[2][1] - w[1][2], w[0][2] - w[2][0], w[1][0] - w[0][1]];
    let mxb = cross(m, b);
    let mxhs = cross(m, hs);
    let torque_at = |a: usize| mxb[a] + 0.5 * mxhs[a] + third_term[a];
    let torque = [torque_at(0), torque_at(1), torque_at(2)];
    Wrench {
        torque: mat3_t_vec(r, torque),
        force: mat3_t_vec(r, force),
    }
}

#[cfg(test)]
fn column_wrench<C: Fn(usize, usize) -> f64>(
    core: &MagnetCore,
    column: C,
    third: bool,
    r: &Rotation,
) -> Wrench {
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
        let a = |q: usize| column(i, q);
        b_field[i] = a(0);
        let mut f = a(1) * m[0] + a(2) * m[1] + a(3) * m[2];
        if third {
            let mut t = 0.0;
            for q in 10..20 {
                t += a(q) * v[q];
            }
            f += 0.5 * t;
        }
        force[i] = f;
        let (mut h, mut w0, mut w1, mut w2) = (0.0, 0.0, 0.0, 0.0);
        for q in 4..10 {
            h += a(q) * sv[q];
            w0 += a(q) * u[0][q];
            w1 += a(q) * u[1][q];
            w2 += a(q) * u[2][q];
        }
        hs[i] = h;
        w[i] = [w0, w1, w2];
    }
    body_wrench(r, m, b_field, hs, &w, force)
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

    /// The wrench read from the packed potential jet equals the column form
    /// on the jet's field columns (to rounding), at a tilted attitude.
    #[test]
    fn jet_wrench_equals_column_wrench() {
        use super::super::field::{FittedField, LocalJet};
        let core = MagnetCore::lgmss_example();
        let array = CoilArray::lgmss_eight_coil(0.10).unwrap();
        let fit = FittedField::new(&array, 6, 0.02).unwrap();
        let mut jet = LocalJet::new(&fit);
        let currents: Vec<f64> = (0..8).map(|n| 5.0 * (1.3 * n as f64).cos()).collect();
        jet.set_currents(&fit, &currents, [0.001, 0.0, -0.0005]);
        let p = [0.0012, -0.0003, -0.0002];
        let acc = jet.columns_at(&fit, p);
        let (packed, w, arch) = jet.packed_at(&fit, p);
        let packed = *packed;
        let tm = crate::linear_model::euler_321([0.2, -0.4, 2.1]);
        let r = super::super::dynamics::transpose(&tm);
        for third in [false, true] {
            let want = expansion_wrench_columns(&core, &acc, third, &r).to_array();
            let got = jet_wrench(arch, &core, &packed, w, third, &r).to_array();
            let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            for k in 0..6 {
                assert!(
                    (got[k] - want[k]).abs() <= 1e-14 * scale,
                    "{k}: {got:?} vs {want:?}"
                );
            }
        }
    }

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
