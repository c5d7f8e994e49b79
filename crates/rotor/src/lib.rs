//! `ambkit-rotor`: rotor finite elements and modal analysis for magnetic-bearing rotors
//! (spec chapter 8.1 and 8.12).
//!
//! - elements, all behind the [`RotorElement`] contract (mass, stiffness(speed),
//!   damping(speed), gyroscopic, DOF mapping): [`ShaftElement`] (Timoshenko or
//!   Euler-Bernoulli beams, circular or annular, per-element [`Material`], optional
//!   [`RayleighDamping`]), [`DiskElement`], [`PointMass`], [`Support`] (springs and
//!   dampers with [`SpeedTable`] coefficients) and [`Constraint`]s;
//! - [`Rotor`], built from element lists with [`RotorBuilder`], with typed [`NodeId`] and
//!   [`ElementId`], assembling the global `M`, `K(Omega)`, `C(Omega)`, `G`
//!   ([`RotorMatrices`]) with 4 lateral DOFs per node `[x, y, alpha, beta]` (sign
//!   conventions in [`element`]);
//! - analyses, one module and one result type each: [`planar_modes`] (undamped,
//!   mass-normalized planar modes, the modal truncation basis of spec 8.12) and
//!   [`damped_modes`] (damped gyroscopic modes at a spin speed: whirl and natural
//!   frequencies, damping ratios, log decrements, forward/backward whirl, as ROSS),
//!   [`modal_reduction`] (spec 8.12.2: the [`ReducedRotor`] on the lowest planar modes,
//!   with the modal interpolation matrix) and [`campbell()`] (damped modes versus speed,
//!   tracked by MAC, whirl labelled);
//! - closed loops (spec 8.3-8.8, 8.13-8.15): [`components`] (sensors, amplifier/magnetics),
//!   [`controller`] (PD/PID, lead/lag, notch, interlacing repair, digital with delay),
//!   [`closed_loop`] ([`assemble`], the EIGS table, poles/zeros with the interlacing
//!   check, sensitivity with the ISO 14839-3 zone) and the [`pinned_beam`] fixture;
//!   [`equivalent`] reduces an AMB to ROSS's speed-dependent stiffness and damping,
//!   as a comparison mode only.
//! - system analyses (spec 8): [`unbalance`] (unbalance response versus speed of a bare
//!   rotor, banded, and of a closed loop), [`csmap`] (critical speed map versus support
//!   stiffness), [`bandwidth`] (closed-loop modes versus a controller roll-off pole,
//!   with the stability boundary) and [`compliance`] (API 617 plant and closed-loop
//!   compliance, MIMO sensitivity `sigma_max(S)` with the ISO 14839-3 zone).
//!
//! It depends on `ambkit-lti` only (no other ambkit crate), and never does I/O,
//! printing or plotting.
#![deny(missing_docs)]

mod banded;
pub mod bandwidth;
pub mod campbell;
pub mod closed_loop;
pub mod compliance;
pub mod components;
pub mod controller;
pub mod csmap;
pub mod damped;
pub mod element;
pub mod equivalent;
mod error;
pub mod lumped;
pub mod material;
pub mod modal;
pub mod pinned_beam;
pub mod reduction;
pub mod rotor;
pub mod shaft;
pub mod unbalance;

pub use bandwidth::{
    BandwidthPoint, BandwidthSweep, BandwidthSweepOptions, ClosedLoopRoot, StabilityBoundary,
    bandwidth_sweep, with_rolloff,
};
pub use campbell::{Campbell, CampbellOptions, campbell, mac};
pub use closed_loop::{
    AxisSensitivity, ClosedLoop, InterlacingViolation, IsoZone, PoleZeroKind, PoleZeroRow,
    PoleZeroTable, StructuralModel, assemble, iso_14839_zone, pole_zero_table,
};
pub use compliance::{
    AxisCompliance, Compliance, MimoSensitivity, closed_loop_compliance, mimo_sensitivity,
    mimo_sensitivity_with, plant_compliance,
};
pub use components::{Actuator, Dynamics, Sensor};
pub use controller::{AxisController, ControlLaw, DigitalController};
pub use csmap::{CriticalSpeedMap, CriticalSpeedMapOptions, MAX_SWEEP_POINTS, critical_speed_map};
pub use damped::{
    DampedMode, DampedModeOptions, DampedModes, EigenMethod, Whirl, damped_modes, damped_modes_of,
    state_matrix,
};
pub use element::{ElementId, ElementKind, NodeId, RotorElement, SpeedTable};
pub use equivalent::{
    EquivalentBearing, EquivalentCoefficients, bearing_transfer, equivalent_coefficients,
    equivalent_rotor, ross_actuator_gains,
};
pub use error::{Result, RotorError};
pub use lumped::{Constraint, DiskElement, PointMass, Support};
pub use material::Material;
pub use modal::{
    PlanarModeOptions, PlanarModes, Plane, RIGID_TOLERANCE, planar_dofs, planar_modes,
    retained_modes,
};
pub use num_complex::Complex64;
pub use reduction::{ModalReductionOptions, ReducedRotor, modal_reduction, receptance};
pub use rotor::{MAX_SHAFT_ELEMENTS, MAX_SPEED, Rotor, RotorBuilder, RotorMatrices};
pub use shaft::{RayleighDamping, ShaftElement, ShearCoefficient};
pub use unbalance::{
    ClosedLoopUnbalanceOptions, Direction, Gyroscopics, Probe, ProbeResponse, Unbalance,
    UnbalanceResponse, closed_loop_unbalance_response, orbit_axes, unbalance_response,
};
