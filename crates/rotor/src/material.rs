//! Isotropic elastic materials.

/// An isotropic elastic material.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Material {
    /// Density, kg/m^3.
    pub density: f64,
    /// Young's modulus E, Pa.
    pub young: f64,
    /// Shear modulus G, Pa.
    pub shear: f64,
}

impl Material {
    /// A material from density, Young's modulus and shear modulus.
    pub fn new(density: f64, young: f64, shear: f64) -> Self {
        Self {
            density,
            young,
            shear,
        }
    }

    /// A material from density, Young's modulus and Poisson's ratio: `G = E / (2 (1 + nu))`.
    pub fn from_poisson(density: f64, young: f64, poisson: f64) -> Self {
        Self::new(density, young, young / (2.0 * (1.0 + poisson)))
    }

    /// Poisson's ratio `nu = E / (2 G) - 1`.
    pub fn poisson(&self) -> f64 {
        self.young / (2.0 * self.shear) - 1.0
    }

    /// ROSS's default steel: density 7810 kg/m^3, E = 211 GPa, G = 81.2 GPa.
    pub fn steel() -> Self {
        Self::new(7810.0, 211e9, 81.2e9)
    }
}
