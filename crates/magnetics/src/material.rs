//! Magnetic materials: the constitutive law H(B) of iron paths (spec 2.2).
//!
//! (Skeleton: `Linear` is complete; the other kinds are being written.)

use crate::error::{MagneticsError, Result};

/// Permeability of free space, H/m (the exact pre-2019 SI value used by the reference text).
pub const MU0: f64 = 4.0e-7 * std::f64::consts::PI;

/// A soft magnetic material of an iron path.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Material {
    /// `B = mu0 mu_r H` everywhere.
    Linear {
        /// Relative permeability mu_r (> 0).
        relative_permeability: f64,
    },
}

impl Material {
    /// A linear material; errors unless `mu_r` is finite and positive.
    pub fn linear(relative_permeability: f64) -> Result<Self> {
        if !(relative_permeability.is_finite() && relative_permeability > 0.0) {
            return Err(MagneticsError::Material {
                material: "linear".into(),
                message: format!(
                    "relative permeability {relative_permeability} must be finite and > 0"
                ),
            });
        }
        Ok(Material::Linear {
            relative_permeability,
        })
    }

    /// Field strength H (A/m) at flux density `b` (T).
    pub fn h_of_b(&self, b: f64) -> f64 {
        match self {
            Material::Linear {
                relative_permeability,
            } => b / (MU0 * relative_permeability),
        }
    }

    /// Differential reluctivity dH/dB (A/(m T)) at flux density `b` (T).
    pub fn dh_db(&self, _b: f64) -> f64 {
        match self {
            Material::Linear {
                relative_permeability,
            } => 1.0 / (MU0 * relative_permeability),
        }
    }

    /// True when H is proportional to B (the network is then solved by one factorization).
    pub fn is_linear(&self) -> bool {
        matches!(self, Material::Linear { .. })
    }

    /// The saturation flux density, T, where the material defines one.
    pub fn saturation(&self) -> Option<f64> {
        None
    }
}
