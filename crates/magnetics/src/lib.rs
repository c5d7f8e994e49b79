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

pub mod builders;
pub mod capacity;
pub mod current_selection;
pub mod equations;
mod error;
pub mod force;
pub mod inductance;
pub mod linearize;
pub mod material;
pub mod network;
pub mod pose;
pub mod solve;

pub use current_selection::CurrentSelection;
pub use equations::{
    BookMatrices, FluxLoop, NetworkEquations, NodeEquation, book_matrices, derive_equations,
};
pub use error::{MagneticsError, Result, readable};
pub use force::{ForceComponent, Wrench, coenergy, wrench, wrench_of};
pub use inductance::{
    SlewRateLimit, exact_slew_rate, inductance, motional_linkage, slew_rate_limit,
};
pub use linearize::{LinearizedActuator, Sensitivities, linearize};
pub use material::{BhCurve, MU0, Material, MaterialPreset};
pub use network::{
    AirGap, Branch, BranchId, BranchKind, Coil, CoilId, IronPath, MAX_TURNS, MIN_GAP,
    MagneticNetwork, NodeId, PermanentMagnet,
};
pub use pose::Pose;
pub use solve::{FluxSolution, NewtonOptions, PreparedNetwork, solve_fluxes};
