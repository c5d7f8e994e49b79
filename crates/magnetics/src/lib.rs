//! `ambkit-magnetics`: magnetic actuator analysis by magnetic circuits (spec chapters 1.4 and 2).
//!
//! - data: [`MagneticNetwork`] (nodes, [`Branch`]es that are [`AirGap`]s, [`IronPath`]s,
//!   leakage permeances and [`PermanentMagnet`]s, and [`Coil`]s linking branches),
//!   [`Material`] (B-H laws), [`Pose`] (rotor displacement);
//! - verbs: deriving the loop and node equations, solving for fluxes, forces by the
//!   lumped Maxwell stress, linearization (current gain K_i, open-loop stiffness
//!   K_x = -df/dx), inductance and slew rate, current selection laws, actuator builders.
//!
//! Depends on no other ambkit crate except `ambkit-lti`; never does I/O or printing.
#![deny(missing_docs)]

mod error;
pub mod material;
pub mod network;
pub mod pose;

pub use error::{MagneticsError, Result};
pub use material::{MU0, Material};
pub use network::{
    AirGap, Branch, BranchId, BranchKind, Coil, CoilId, IronPath, MagneticNetwork, NodeId,
    PermanentMagnet,
};
pub use pose::Pose;
