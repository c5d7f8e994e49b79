//! The levitated permanent-magnet core of the LGMSS.

use serde::{Deserialize, Serialize};

use crate::error::LevitationError;
use crate::field::MU_0;

/// A solid cylindrical permanent magnet, uniformly magnetized perpendicular to
/// its axis of symmetry (Groom, NASA TM-112868).
///
/// Body frame (the paper's `x̄, ȳ, z̄`): origin at the centroid, symmetry axis
/// along `x̄`, magnetization along `+z̄`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MagnetCore {
    radius: f64,
    length: f64,
    magnetization: f64,
    density: f64,
}

impl MagnetCore {
    /// Radius `a` (m), length `l` (m), magnetization `M` (A/m) along `+z̄`,
    /// density (kg/m^3). All finite and > 0.
    pub fn new(
        radius: f64,
        length: f64,
        magnetization: f64,
        density: f64,
    ) -> Result<Self, LevitationError> {
        let check = |parameter, value: f64, valid| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(LevitationError::InvalidParameter {
                    owner: "magnet core".into(),
                    parameter,
                    value,
                    valid,
                })
            }
        };
        check("radius", radius, "the core radius must be finite and > 0 m")?;
        check("length", length, "the core length must be finite and > 0 m")?;
        check(
            "magnetization",
            magnetization,
            "the magnetization must be finite and > 0 A/m (it points along +z̄)",
        )?;
        check(
            "density",
            density,
            "the density must be finite and > 0 kg/m^3",
        )?;
        Ok(Self {
            radius,
            length,
            magnetization,
            density,
        })
    }

    /// As [`Self::new`] with `M = B_r / mu0` from the remanence `B_r` (T).
    pub fn from_remanence(
        radius: f64,
        length: f64,
        remanence: f64,
        density: f64,
    ) -> Result<Self, LevitationError> {
        Self::new(radius, length, remanence / MU_0, density)
    }

    /// The core of issue 6, item 8: NdFeB, a = 10 mm, l = 50 mm, B_r = 1.2 T,
    /// 7500 kg/m^3.
    pub fn lgmss_example() -> Self {
        Self {
            radius: 0.010,
            length: 0.050,
            magnetization: 1.2 / MU_0,
            density: 7500.0,
        }
    }

    /// Radius `a` (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }
    /// Length `l` (m).
    pub fn length(&self) -> f64 {
        self.length
    }
    /// Magnetization `M` (A/m), along `+z̄`.
    pub fn magnetization(&self) -> f64 {
        self.magnetization
    }
    /// Remanence `mu0 M` (T).
    pub fn remanence(&self) -> f64 {
        MU_0 * self.magnetization
    }
    /// Density (kg/m^3).
    pub fn density(&self) -> f64 {
        self.density
    }
    /// Volume `v = pi a^2 l` (m^3).
    pub fn volume(&self) -> f64 {
        core::f64::consts::PI * self.radius * self.radius * self.length
    }
    /// Mass `m_c` (kg).
    pub fn mass(&self) -> f64 {
        self.density * self.volume()
    }
    /// Dipole moment `v M` (A m^2), along `+z̄`.
    pub fn moment(&self) -> f64 {
        self.volume() * self.magnetization
    }
    /// Principal moments of inertia `[I_x, I_y, I_z]` (kg m^2) about the body
    /// axes: `m a^2 / 2` about the symmetry axis `x̄`, `m (3 a^2 + l^2) / 12`
    /// about `ȳ` and `z̄`.
    pub fn inertia(&self) -> [f64; 3] {
        let m = self.mass();
        let (a, l) = (self.radius, self.length);
        let t = m * (3.0 * a * a + l * l) / 12.0;
        [0.5 * m * a * a, t, t]
    }
    /// Volume-averaged second moments `[<x̄^2>, <ȳ^2>, <z̄^2>]` (m^2):
    /// `l^2/12` along the axis, `a^2/4` across it.
    pub fn second_moments(&self) -> [f64; 3] {
        let t = 0.25 * self.radius * self.radius;
        [self.length * self.length / 12.0, t, t]
    }
    /// `c_z = l^2/12 - a^2/4` (m^2) of eq. 14, so that `T_z = v M c_z B_(xy)z`
    /// (eq. 13).
    ///
    /// Derivation: for uniform `M = M e_z` the torque is
    /// `T = int (M x B + r x (M.grad) B) dV`; `(M x B)_z = 0`, so
    /// `T_z = M int (x dB_y/dz - y dB_x/dz) dV`. Expanding `dB_i/dz` to first
    /// order about the centroid, odd moments vanish by symmetry and
    /// `T_z = M (B_(yz)x <x^2> - B_(xz)y <y^2>) v`; in free space
    /// `B_(yz)x = B_(xz)y = B_(xy)z`, hence `c_z = <x^2> - <y^2> = l^2/12 - a^2/4`:
    /// the paper's expression is exact (for the symmetry axis along `x̄`).
    pub fn c_z(&self) -> f64 {
        let [xx, yy, _] = self.second_moments();
        xx - yy
    }
}
