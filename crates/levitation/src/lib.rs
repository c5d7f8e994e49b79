//! `ambkit-levitation`: the physics of large-gap magnetic suspension (the LGMSS of
//! Groom, NASA TM-112868): magnetic fields of air-core coils and coil arrays, and the
//! levitated permanent-magnet core. The 6-DOF linear model, yaw, control and
//! simulation are built on this API.
//!
//! Main types:
//! * [`CircularLoop`]: the exact, numerically stable field of a filament loop
//!   (elliptic integrals by Bulirsch's `cel`, in the vectorized f64 field
//!   path by the arithmetic-geometric mean; a series near the axis and far away),
//! * [`Coil`] = [`Winding`] (filament or rectangular winding section by
//!   Gauss-Legendre quadrature) + turns + current limit + [`Pose`],
//! * [`CoilArray`]: ordered coils, fields and gradients per ampere (the K
//!   matrices of eq. 54), planar ring builders ([`CoilArray::planar_rings`],
//!   [`CoilArray::lgmss_eight_coil`]),
//! * [`FieldExpansion`]: B, `[dB]` and the second-order gradients `B_(ij)k`,
//!   exact (forward-mode automatic differentiation, never finite differences),
//! * [`MagnetCore`]: the cylinder magnetized across its axis, with `v`, `m_c`,
//!   inertias and `c_z`,
//! * [`Suspension`] (array + core + gravity, checked) and [`LinearModel`]: the
//!   K matrices, equilibrium currents `I_o` (generalized inverse, or weighted),
//!   `A` (eq. 39 with `W2`) and `B` (eq. 48) in the state order of eq. 30, at any
//!   yaw angle; rank deficiency names the field that cannot be produced,
//! * [`volume_wrench`], [`charge_wrench`]: force and torque by volume integration over the core
//!   (directly, or as the magnetization's surface charges)
//!   in the exact field (the independent check of eqs. 11-23),
//! * [`ExactModel`] (issue 6, item 9): equilibrium currents, `A` and `B` from
//!   the volume-integrated wrench and its exact Jacobians
//!   ([`VolumeSensitivity`], automatic differentiation, no finite
//!   differences), with the difference from the paper's model,
//! * [`yaw_sweep`]: equilibrium currents versus yaw (eq. 60), limits, the
//!   exact yaw torque the paper ignores,
//! * [`open_loop_analysis`], [`design_lqr`]: unstable axes, controllability,
//!   LQR and the closed loop,
//! * [`simulate()`]/[`Simulator`]: the nonlinear 6-DOF simulation of the core
//!   (quaternion attitude, the wrench at the actual pose by the second-order
//!   expansion or volume integration, LQR with feed-forward and gain
//!   scheduling, Dormand-Prince, RK4 or Rosenbrock-W; scenarios `release`,
//!   `step`, `yaw360`),
//! * [`LevitationError`]: every failure, naming the coil and point.
//!
//! All quantities are SI; `mu0` is [`MU_0`] = `4 pi 1e-7` H/m.
//!
//! Must not depend on: file formats, the CLI, printing or I/O, or ambkit crates
//! other than `ambkit-lti` (and `ambkit-magnetics` if ever needed).
#![deny(missing_docs)]

mod array;
mod coil;
mod control;
mod exact_model;
mod linear_model;
mod volume;
mod yaw;

mod error;
mod field;
mod filament;
mod jet;
mod magnet;
mod par;
mod quadrature;
pub mod simulate;

pub use array::{CoilArray, CoilDesign, Ring};
pub use coil::{
    Coil, DEFAULT_QUADRATURE_TOLERANCE, MAX_COORDINATE, MAX_QUADRATURE_NODES, Pose, Winding,
};
pub use control::{
    LqrDesign, LqrWeights, OpenLoopAnalysis, OpenLoopMode, design_lqr, open_loop_analysis,
};
pub use error::LevitationError;
pub use exact_model::{ExactModel, MAX_VOLUME_NODES, ModelDifference, VolumeSensitivity};
pub use field::{FieldExpansion, MU_0};
pub use filament::CircularLoop;
pub use linear_model::{
    CONTROLLED_EFFECTS, CONTROLLED_FIELDS, CurrentWeighting, EquilibriumSolution, KMatrices,
    LinearModel, Rotation, STATE_NAMES, Suspension, Wrench, controlled_components, euler_321,
    paper_wrench, rotate_expansion,
};
pub use magnet::MagnetCore;
pub use par::PARALLEL_MIN_POINTS;
pub use quadrature::gauss_legendre;
pub use simulate::field::{FitError, FittedField};
pub use simulate::integrator::{IntegrationStats, Integrator};
pub use simulate::scenario::{CommandedPath, Disturbance, Scenario, ScenarioKind};
pub use simulate::{
    ControlMode, FieldEvaluation, ForceModel, SimulationMetrics, SimulationOptions,
    SimulationResult, SimulationSample, Simulator, simulate,
};
pub use volume::{ChargeQuadrature, CorePose, VolumeQuadrature, charge_wrench, volume_wrench};
pub use yaw::{YawOptions, YawPoint, YawSweep, eq60_rows, equilibrium_at_yaw, yaw_sweep};
