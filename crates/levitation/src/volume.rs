//! Force and torque on the core by volume integration of the magnetization in
//! the exact field of the coil array: the independent check of the paper's
//! expansion (eqs. 11-23), exact for any pose and any core size.
//!
//! For uniform magnetization `M` the force density is `(M . grad) B` and the
//! torque density about the centroid `c` is `M x B + (p - c) x (M . grad) B`.
//! The cylinder is integrated in body coordinates: Gauss-Legendre along the
//! axis, Gauss-Legendre in `rho` (weight `rho`) and the trapezoidal rule in
//! the azimuth (exact for trigonometric polynomials).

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

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
