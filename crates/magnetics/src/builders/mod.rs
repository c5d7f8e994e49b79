//! Actuator builders: networks for the common actuator families of spec chapter 2,
//! each with its natural current selection law and force components.
//!
//! | builder | spec | controls | components |
//! |---|---|---|---|
//! | [`two_horseshoes`] | 2.11.1, fig 2.6 | `i_p, I_b` | fx |
//! | [`heteropolar`] | 2.11.2-2.11.5 | `i_x, i_y, I_b` (even n) | fx, fy |
//! | [`three_pole`] | 2.11.3, fig 2.8 | `I_1, I_2, I_3` | fx, fy |
//! | [`thrust`] | fig 2.4 | `i_z, I_b` | fz |
//! | [`homopolar`] | fig 2.5 | `i_x, i_y` (magnet bias) | fx, fy |
//! | [`planar_five_leg`], [`planar_six_leg`] | 2.11.6, figs 2.10, 2.11 | `i_x, i_y, i_theta, I_b` | fx, fy, mz |
//!
//! Geometry conventions are those of [`crate::network::AirGap`]: a gap's `normal` is the
//! unit vector from the rotor towards the pole face, its length at a pose is
//! `g = g0 - n . (t + theta x r)` (`r` the lever), and it pulls the rotor with
//! `B^2 A / (2 mu0)` along `n`. All parameters are SI (m, m^2, A/m, turns).
//!
//! Every builder validates its parameters and names the offending field.

mod horseshoe;
mod planar;
mod radial;
mod thrust;

pub use horseshoe::{TwoHorseshoesParams, two_horseshoes};
pub use planar::{PlanarParams, planar_five_leg, planar_six_leg};
pub use radial::{
    HeteropolarParams, HomopolarParams, ThreePoleParams, heteropolar, homopolar, three_pole,
    three_pole_reduced_selection,
};
pub use thrust::{ThrustParams, thrust};

use crate::current_selection::CurrentSelection;
use crate::error::{MagneticsError, Result};
use crate::force::ForceComponent;
use crate::material::Material;
use crate::network::{IronPath, MagneticNetwork};

/// A built actuator: the network, its natural current selection `I = C Î`, and the force
/// components it is meant to produce (rows of `K_i` and `K_x`).
#[derive(Debug, Clone)]
pub struct Actuator {
    /// The magnetic network.
    pub network: MagneticNetwork,
    /// The natural current selection law (coils x controls).
    pub selection: CurrentSelection,
    /// The force components the actuator controls, in output order.
    pub components: Vec<ForceComponent>,
}

/// An iron path's geometry and material, used for every segment of one kind
/// (every pole leg, every back-iron segment, ...).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IronSegment {
    /// Mean path length of one segment, m (> 0).
    pub length: f64,
    /// Cross-section area, m^2 (> 0).
    pub area: f64,
    /// The material.
    pub material: Material,
}

impl IronSegment {
    pub(crate) fn path(&self) -> IronPath {
        IronPath {
            length: self.length,
            area: self.area,
            material: self.material.clone(),
        }
    }

    pub(crate) fn validate(&self, element: &str) -> Result<()> {
        positive(element, "length", self.length)?;
        positive(element, "area", self.area)
    }
}

/// Errors unless `value` is finite and > 0.
pub(crate) fn positive(element: &str, quantity: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(MagneticsError::InvalidParameter {
            element: element.to_string(),
            quantity,
            value,
            valid: format!("{quantity} must be finite and > 0"),
        })
    }
}

/// Errors unless `value` is finite (any sign).
pub(crate) fn finite(element: &str, quantity: &'static str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(MagneticsError::InvalidParameter {
            element: element.to_string(),
            quantity,
            value,
            valid: format!("{quantity} must be finite"),
        })
    }
}

/// Unit vector at angle `theta` in the x-y plane.
pub(crate) fn radial(theta: f64) -> [f64; 3] {
    [theta.cos(), theta.sin(), 0.0]
}
