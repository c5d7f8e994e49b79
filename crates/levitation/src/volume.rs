//! Force and torque on the core by volume integration of the magnetization in
//! the exact field of the coil array: the independent check of the paper's
//! expansion (eqs. 11-23), exact for any pose and any core size.
//!
//! For uniform magnetization `M` the force density is `(M . grad) B` and the
//! torque density about the centroid `c` is `M x B + (p - c) x (M . grad) B`.
//! The cylinder is integrated in body coordinates: Gauss-Legendre along the
//! axis, Gauss-Legendre in `rho` (weight `rho`) and the trapezoidal rule in
//! the azimuth (exact for trigonometric polynomials).
//!
//! # The same integral as surface charges
//!
//! For uniform `M` in a source-free external field the volume integrals
//! become surface integrals (divergence theorem on `M_j B_i` and
//! `M_j (r x B)_i`, with `div M = 0`):
//!
//! ```text
//! F = closed-integral sigma B dS,   T = closed-integral sigma (r x B) dS,   sigma = M . n.
//! ```
//!
//! The magnetization is perpendicular to the axis, so the end faces carry no
//! charge and only the curved face counts: `sigma = M sin(phi)` at azimuth
//! `phi` from the body `y` axis. [`charge_wrench`] integrates it with
//! Gauss-Legendre along the axis and the trapezoidal rule in the azimuth.
//! It needs B only, not its gradient, and on a surface instead of a volume:
//! for the example core 8 x 12 nodes reach 1e-12 of the 8 x 5 x 12 volume
//! rule (test), at about a twentieth of the cost.

use serde::{Deserialize, Serialize};

use crate::array::CoilArray;
use crate::error::LevitationError;
use crate::linear_model::{Wrench, euler_321, mat3_t_vec, mat3_vec};
use crate::magnet::MagnetCore;
use crate::quadrature::gauss_legendre;

/// A pose of the core: centroid position (m, inertial) and 3-2-1 Euler angles
/// `[theta_x, theta_y, theta_z]` (rad); see [`euler_321`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct CorePose {
    /// Centroid (m).
    pub position: [f64; 3],
    /// Euler angles (rad).
    pub angles: [f64; 3],
}

/// Nodes of the volume quadrature.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VolumeQuadrature {
    /// Gauss-Legendre nodes along the axis.
    pub axial: usize,
    /// Gauss-Legendre nodes in the radius.
    pub radial: usize,
    /// Trapezoidal nodes in the azimuth.
    pub azimuthal: usize,
}

impl Default for VolumeQuadrature {
    /// 8 x 5 x 12 nodes: relative accuracy about 1e-10 for the example core
    /// (a = 10 mm, l = 50 mm) 0.1 m above the coils.
    fn default() -> Self {
        Self {
            axial: 8,
            radial: 5,
            azimuthal: 12,
        }
    }
}

/// The magnetic wrench on the core at `pose` for `currents` (A), in body
/// coordinates, by volume integration over the cylinder with the exact field
/// and gradient of every coil. O(m N) field expansions with
/// `N = axial * radial * azimuthal`.
pub fn volume_wrench(
    array: &CoilArray,
    core: &MagnetCore,
    pose: &CorePose,
    currents: &[f64],
    nodes: &VolumeQuadrature,
) -> Result<Wrench, LevitationError> {
    array.check_currents(currents)?;
    if nodes.axial == 0 || nodes.radial == 0 || nodes.azimuthal == 0 {
        return Err(LevitationError::InvalidParameter {
            owner: "volume quadrature".into(),
            parameter: "nodes",
            value: 0.0,
            valid: "every direction needs at least one node",
        });
    }
    let t = euler_321(pose.angles);
    let (a, l) = (core.radius(), core.length());
    let m_inertial = mat3_t_vec(&t, [0.0, 0.0, core.magnetization()]);
    let (xa, wa) = gauss_legendre(nodes.axial);
    let (xr, wr) = gauss_legendre(nodes.radial);
    let dphi = core::f64::consts::TAU / nodes.azimuthal as f64;
    let mut torque = [0.0; 3];
    let mut force = [0.0; 3];
    for (&u, &wu) in xa.iter().zip(&wa) {
        let xb = 0.5 * l * u;
        for (&s, &ws) in xr.iter().zip(&wr) {
            let rho = 0.5 * a * (s + 1.0);
            for k in 0..nodes.azimuthal {
                let phi = (k as f64 + 0.5) * dphi;
                let w = (0.5 * l * wu) * (0.5 * a * ws * rho) * dphi;
                let body = [xb, rho * phi.cos(), rho * phi.sin()];
                let r = mat3_t_vec(&t, body);
                let p = [
                    pose.position[0] + r[0],
                    pose.position[1] + r[1],
                    pose.position[2] + r[2],
                ];
                let e = array.expansion(p, currents)?;
                let f: [f64; 3] =
                    [0, 1, 2].map(|i| (0..3).map(|j| m_inertial[j] * e.gradient[i][j]).sum());
                let mxb = cross(m_inertial, e.b);
                let rxf = cross(r, f);
                for i in 0..3 {
                    force[i] += w * f[i];
                    torque[i] += w * (mxb[i] + rxf[i]);
                }
            }
        }
    }
    Ok(Wrench {
        torque: mat3_vec(&t, torque),
        force: mat3_vec(&t, force),
    })
}

/// Nodes of the surface-charge quadrature ([`charge_wrench`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChargeQuadrature {
    /// Gauss-Legendre nodes along the axis.
    pub axial: usize,
    /// Trapezoidal nodes in the azimuth.
    pub azimuthal: usize,
}

impl Default for ChargeQuadrature {
    /// 8 x 12 nodes: relative accuracy about 1e-12 for the example core
    /// 0.1 m above the coils (the azimuthal error falls like
    /// `(a / d)^(n - 1)` with the distance `d` to the nearest winding).
    fn default() -> Self {
        Self {
            axial: 8,
            azimuthal: 12,
        }
    }
}

/// The surface-charge nodes of `core` in body coordinates and their weights
/// `sigma dS` (A m, the charge per node for the core's magnetization).
pub(crate) fn charge_nodes(
    core: &MagnetCore,
    nodes: &ChargeQuadrature,
) -> Result<(Vec<[f64; 3]>, Vec<f64>), LevitationError> {
    if nodes.axial == 0 || nodes.azimuthal == 0 {
        return Err(LevitationError::InvalidParameter {
            owner: "surface-charge quadrature".into(),
            parameter: "nodes",
            value: 0.0,
            valid: "the axis and the azimuth need at least one node each",
        });
    }
    let total = nodes.axial.saturating_mul(nodes.azimuthal);
    if total > crate::exact_model::MAX_VOLUME_NODES {
        return Err(LevitationError::InvalidParameter {
            owner: "surface-charge quadrature".into(),
            parameter: "nodes",
            value: total as f64,
            valid: "axial x azimuthal nodes must not exceed MAX_VOLUME_NODES",
        });
    }
    let (a, l, mag) = (core.radius(), core.length(), core.magnetization());
    let (xa, wa) = gauss_legendre(nodes.axial);
    let dphi = core::f64::consts::TAU / nodes.azimuthal as f64;
    let mut points = Vec::with_capacity(nodes.axial * nodes.azimuthal);
    let mut weights = Vec::with_capacity(points.capacity());
    for (&u, &wu) in xa.iter().zip(&wa) {
        for k in 0..nodes.azimuthal {
            let phi = (k as f64 + 0.5) * dphi;
            let (sin, cos) = phi.sin_cos();
            points.push([0.5 * l * u, a * cos, a * sin]);
            // sigma = M n . e_z with the outward normal (0, cos, sin)
            weights.push(mag * sin * (0.5 * l * wu) * (a * dphi));
        }
    }
    Ok((points, weights))
}

/// The wrench (body axes) from the surface charges at body points `points`
/// with weights `weights`, for the inertial field `b` at the turned points
/// `d = R p` (relative to the centroid): `F = sum w B`, `T = sum w d x B`.
pub(crate) fn charge_sum(
    r: &crate::linear_model::Rotation,
    points: &[[f64; 3]],
    weights: &[f64],
    b: impl Fn(usize, [f64; 3]) -> [f64; 3],
) -> Wrench {
    let mut torque = [0.0; 3];
    let mut force = [0.0; 3];
    for (n, (pb, &w)) in points.iter().zip(weights).enumerate() {
        let d = mat3_vec(r, *pb);
        let bn = b(n, d);
        let dxb = cross(d, bn);
        for i in 0..3 {
            force[i] += w * bn[i];
            torque[i] += w * dxb[i];
        }
    }
    Wrench {
        torque: mat3_t_vec(r, torque),
        force: mat3_t_vec(r, force),
    }
}

/// The magnetic wrench on the core at `pose` for `currents` (A), in body
/// coordinates, from the magnetization's surface charges in the exact field
/// of every coil (module docs): the same integral as [`volume_wrench`], with
/// B only, at `axial * azimuthal` points of the curved face. O(m N).
pub fn charge_wrench(
    array: &CoilArray,
    core: &MagnetCore,
    pose: &CorePose,
    currents: &[f64],
    nodes: &ChargeQuadrature,
) -> Result<Wrench, LevitationError> {
    array.check_currents(currents)?;
    let (points, weights) = charge_nodes(core, nodes)?;
    let t = euler_321(pose.angles);
    let r = transpose(&t);
    let global: Vec<[f64; 3]> = points
        .iter()
        .map(|pb| {
            let d = mat3_vec(&r, *pb);
            [
                pose.position[0] + d[0],
                pose.position[1] + d[1],
                pose.position[2] + d[2],
            ]
        })
        .collect();
    let mut b = vec![[0.0; 3]; global.len()];
    array.field_at_points(&global, currents, &mut b)?;
    Ok(charge_sum(&r, &points, &weights, |n, _| b[n]))
}

fn transpose(t: &crate::linear_model::Rotation) -> crate::linear_model::Rotation {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = t[j][i];
        }
    }
    r
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
