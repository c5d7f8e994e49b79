//! `ambkit-levitation`: the physics of large-gap magnetic suspension (the LGMSS of
//! Groom, NASA TM-112868): magnetic fields of air-core coils and coil arrays, and the
//! levitated permanent-magnet core. The 6-DOF linear model, yaw, control and
//! simulation are built on this API.
//!
//! Main types:
//! * [`CircularLoop`]: the exact, numerically stable field of a filament loop
//!   (elliptic integrals by Bulirsch's `cel`, a series near the axis and far away),
//! * [`Coil`] = [`Winding`] (filament or rectangular winding section by
//!   Gauss-Legendre quadrature) + turns + current limit + [`Pose`],
//! * [`CoilArray`]: ordered coils, fields and gradients per ampere (the K
//!   matrices of eq. 54), planar ring builders ([`CoilArray::planar_rings`],
//!   [`CoilArray::lgmss_eight_coil`]),
//! * [`FieldExpansion`]: B, `[dB]` and the second-order gradients `B_(ij)k`,
//!   exact (forward-mode automatic differentiation, never finite differences),
//! * [`MagnetCore`]: the cylinder magnetized across its axis, with `v`, `m_c`,
//!   inertias and `c_z`,
//! * [`LevitationError`]: every failure, naming the coil and point.
//!
//! All quantities are SI; `mu0` is [`MU_0`] = `4 pi 1e-7` H/m.
//!
//! Must not depend on: file formats, the CLI, printing or I/O, or ambkit crates
//! other than `ambkit-lti` (and `ambkit-magnetics` if ever needed).
#![deny(missing_docs)]

mod array;
mod coil;

mod error;
mod field;
mod filament;
mod jet;
mod magnet;
mod par;
mod quadrature;

pub use array::{CoilArray, CoilDesign, Ring};
pub use coil::{Coil, DEFAULT_QUADRATURE_TOLERANCE, MAX_QUADRATURE_NODES, Pose, Winding};
pub use error::LevitationError;
pub use field::{FieldExpansion, MU_0};
pub use filament::CircularLoop;
pub use magnet::MagnetCore;
pub use par::PARALLEL_MIN_POINTS;
pub use quadrature::gauss_legendre;
