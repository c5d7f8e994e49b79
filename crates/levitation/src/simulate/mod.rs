//! Nonlinear 6-DOF simulation of the levitated core (no small-angle
//! assumptions): rigid-body dynamics with a unit quaternion, the magnetic
//! wrench at the actual pose from the coil currents (second-order expansion or
//! volume integration), the LQR loop with equilibrium-current feed-forward and
//! gain scheduling over the commanded yaw, current saturation, and adaptive or
//! fixed-step Runge-Kutta or linearly implicit Rosenbrock integration; or a
//! digital controller (discrete LQR of the zero-order-hold model, currents
//! held between samples, RK4 between the sampling instants).
//!
//! * [`dynamics`]: the 13-element state and the equations of motion,
//! * [`wrench`]: the force and torque models and their derivation,
//! * [`field`]: the fitted coil fields that make an evaluation cheap,
//! * [`integrator`]: Dormand-Prince 5(4), RK4 and the Rosenbrock-W ROS2,
//! * [`scenario`]: `release`, `step`, `yaw360` and custom cases.
//!
//! Build a [`Simulator`] once per system and options (it fits the fields),
//! then [`Simulator::run`] scenarios; [`simulate`] does both.
#![allow(
    clippy::needless_range_loop,
    reason = "index loops mirror the tensor and Runge-Kutta notation"
)]

pub mod controller;
pub mod dynamics;
pub mod field;
pub mod integrator;
pub mod scenario;
pub mod wrench;

use serde::{Deserialize, Serialize};

use crate::control::LqrWeights;
use crate::error::LevitationError;
use crate::field::FieldExpansion;
use crate::linear_model::{CurrentWeighting, Rotation, Suspension, Wrench, euler_321, mat3_mul};
use crate::volume::{
    ChargeQuadrature, CorePose, VolumeQuadrature, charge_nodes, charge_sum, charge_wrench,
    volume_wrench,
};

use controller::GainTable;
use dynamics::{
    STATE_LEN, euler_321_angles, normalized, quaternion_to_rotation, rotation_angle,
    rotation_to_quaternion, state_derivative, transpose,
};
use field::{FittedField, LocalJet, MonomialTable};
use integrator::{
    IntegrationStats, Integrator, OdeSystem, SampledSystem, integrate, integrate_sampled,
};
use scenario::Scenario;
use wrench::{VolumeNodes, exact_expansion, expansion_wrench, jet_wrench, volume_wrench_with};

/// Largest accepted relative fit error of B for [`FieldEvaluation::Fitted`].
pub const MAX_FIT_ERROR_B: f64 = 1e-3;
/// Largest accepted relative fit error of `[dB]` for [`FieldEvaluation::Fitted`].
pub const MAX_FIT_ERROR_GRADIENT: f64 = 1e-2;

/// Default controller sample time of [`SimulationOptions::digital`] (s):
/// 1 kHz, about 30 times the fastest open-loop pole of the example
/// configuration (190 1/s, 30 Hz), inside the spec's rule of at least five
/// times the highest significant frequency (notes, chapter 7).
pub const DEFAULT_SAMPLE_TIME: f64 = 1e-3;

/// How the magnetic force and torque are computed (see [`wrench`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ForceModel {
    /// The second-order field expansion about the centroid, at any pose.
    Expansion,
    /// Volume integration of the magnetization with the given quadrature.
    Volume(VolumeQuadrature),
    /// The same volume integral as the magnetization's surface charges (see
    /// [`crate::charge_wrench`]): B only, on the curved face; the exact model
    /// of [`SimulationOptions::volume`].
    Charge(ChargeQuadrature),
}

impl ForceModel {
    /// The volume model with a quadrature sized for simulation: 4 x 3 x 8
    /// nodes, exact for the polynomial fields of degree up to 7 along the axis.
    pub fn volume() -> Self {
        Self::Volume(VolumeQuadrature {
            axial: 4,
            radial: 3,
            azimuthal: 8,
        })
    }

    /// The exact model for simulation: the volume integral as surface
    /// charges on 6 x 10 nodes (3e-10 of the converged integral for the
    /// example core, far below the fitted field's own error).
    pub fn charge() -> Self {
        Self::Charge(ChargeQuadrature {
            axial: 6,
            azimuthal: 10,
        })
    }
}

/// How the coil fields are evaluated at the moving core.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum FieldEvaluation {
    /// The exact field of every coil (winding quadrature and automatic
    /// differentiation) at every evaluation: the reference, slow.
    Exact,
    /// Polynomials of this total degree fitted to the exact fields in a ball
    /// that covers every point the force model needs (see [`field`]).
    Fitted {
        /// Total degree (2..=10).
        degree: usize,
    },
}

/// What sets the coil currents.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ControlMode {
    /// LQR with feed-forward and gain scheduling (see [`controller`]),
    /// evaluated continuously (at every right-hand-side evaluation).
    Lqr,
    /// A digital controller: the same law sampled every `sample_time` with
    /// the discrete LQR gains of the zero-order-hold model, the currents held
    /// constant (and saturated) between samples. The plant is integrated by
    /// RK4 with `substeps` steps per sample; [`SimulationOptions::integrator`]
    /// is not used in this mode.
    DigitalLqr {
        /// Controller sample time `T_s` (s, > 0).
        sample_time: f64,
        /// RK4 steps per sample interval (>= 1).
        substeps: usize,
    },
    /// All currents zero (free motion under gravity and disturbances).
    Off,
}

/// Options of a simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulationOptions {
    /// Force model.
    pub force_model: ForceModel,
    /// Field evaluation.
    pub field: FieldEvaluation,
    /// Integrator of the continuous modes ([`ControlMode::Lqr`],
    /// [`ControlMode::Off`]); the digital mode integrates by RK4 between its
    /// sampling instants.
    pub integrator: Integrator,
    /// Output sample interval (s).
    pub sample_interval: f64,
    /// Current law.
    pub control: ControlMode,
    /// LQR weights (eq. 30 state order).
    pub weights: LqrWeights,
    /// Choice of the equilibrium currents.
    pub weighting: CurrentWeighting,
    /// Yaw grid of the gain table (rad).
    pub gain_step: f64,
    /// Feed-forward of the yaw torque `I_z psi''` of the commanded path.
    pub yaw_feedforward: bool,
    /// Include the finite-size (third-derivative) term of the force in the
    /// expansion model (see [`wrench`]); only the fitted fields provide it.
    pub force_second_moment: bool,
    /// Digital mode: a one-sample computation delay. The currents computed
    /// at a sampling instant are applied from the next one (until then the
    /// previous ones are held; at the start, the feed-forward currents), and
    /// the discrete LQR is designed for the delayed plant (see
    /// [`controller`]). Default off.
    #[serde(default)]
    pub computation_delay: bool,
    /// Largest allowed distance of the centroid from the origin (m); the run
    /// stops with an error beyond it.
    pub max_excursion: f64,
    /// Settling band, as a fraction of the peak deviation from the final
    /// value: the run has settled once the position stays within
    /// `settle_fraction` of its largest distance from its final value, and the
    /// attitude error likewise (default 0.02, the 2 % band). See
    /// [`SimulationMetrics::settling_time`].
    #[serde(default = "default_settle_fraction")]
    pub settle_fraction: f64,
    /// Floor of the position settling band (m): the band is never narrower
    /// than this, so a run with no motion to speak of is not judged on
    /// rounding noise (default 1e-8 m, ten times the integrator's absolute
    /// tolerance).
    pub settle_position: f64,
    /// Floor of the attitude settling band (rad), as `settle_position`
    /// (default 1e-7 rad).
    pub settle_angle: f64,
}

fn default_settle_fraction() -> f64 {
    DEFAULT_SETTLE_FRACTION
}

/// The most output samples one run records (each about 300 bytes, so some
/// 300 MB): a duration and `sample_interval` implying more are refused
/// ([`LevitationError::TooManySteps`]).
pub const MAX_SAMPLES: u64 = 1_000_000;

/// The most integration steps one run takes (fixed-step RK4 or Rosenbrock,
/// the digital controller's RK4 substeps, and the adaptive Dormand-Prince,
/// whose `duration / max_step` is checked before the run and whose accepted
/// plus rejected steps are counted during it): some minutes of computing.
pub const MAX_STEPS: u64 = 100_000_000;

/// The coarsest gain-table grid (rad): 10 degrees. The gains are interpolated
/// linearly over the yaw grid, and those of the example array change by a
/// large fraction over 45 degrees (a quarter of its 90-degree period); the
/// default grid is 2 degrees.
pub const MAX_GAIN_STEP: f64 = 10.0 * core::f64::consts::PI / 180.0;

/// The most gain-table entries one run designs (one LQR each, about 0.1 ms):
/// a commanded yaw range over `gain_step` implying more is refused.
pub const MAX_GAIN_ENTRIES: u64 = 100_000;

/// A run has settled when its settling time is at most this fraction of the
/// duration (it then stayed within the bands over the last twentieth of the
/// run, longer than a steady drift could stay within the 2 % band).
pub const SETTLED_BEFORE: f64 = 0.95;

/// The default settling band: 2 % of the peak deviation from the final value.
pub const DEFAULT_SETTLE_FRACTION: f64 = 0.02;

impl SimulationOptions {
    /// Defaults with the given LQR weights: expansion model with the
    /// finite-size force term, fitted fields of degree 6, Dormand-Prince
    /// (`rtol 1e-6`, `atol 1e-9`), 1 ms samples, minimum-norm currents, a
    /// 2-degree gain table, yaw feed-forward on, 20 mm allowed excursion,
    /// settling within 2 % of the peak deviation (floors 1e-8 m and 1e-7 rad).
    pub fn new(weights: LqrWeights) -> Self {
        Self {
            force_model: ForceModel::Expansion,
            field: FieldEvaluation::Fitted { degree: 6 },
            integrator: Integrator::default(),
            sample_interval: 1e-3,
            control: ControlMode::Lqr,
            weights,
            weighting: CurrentWeighting::MinimumNorm,
            gain_step: 2f64.to_radians(),
            yaw_feedforward: true,
            force_second_moment: true,
            computation_delay: false,
            max_excursion: 0.02,
            settle_fraction: DEFAULT_SETTLE_FRACTION,
            settle_position: 1e-8,
            settle_angle: 1e-7,
        }
    }

    /// As [`Self::new`] with the exact force model, the volume integral as
    /// surface charges ([`ForceModel::charge`]), and the field fitted with
    /// degree 10 over the core's reach plus a 10 mm allowed excursion (the
    /// fit must cover every point of the core).
    pub fn volume(weights: LqrWeights) -> Self {
        Self {
            force_model: ForceModel::charge(),
            field: FieldEvaluation::Fitted { degree: 10 },
            max_excursion: 0.01,
            ..Self::new(weights)
        }
    }

    /// As [`Self::new`] with a digital controller
    /// ([`ControlMode::DigitalLqr`]): sample time [`DEFAULT_SAMPLE_TIME`]
    /// (1 ms), one RK4 step per sample. With the expansion model the held
    /// field is evaluated from a local Taylor jet of the coils' scalar
    /// potential (see [`field::JET_ORDER`]).
    pub fn digital(weights: LqrWeights) -> Self {
        Self {
            control: ControlMode::DigitalLqr {
                sample_time: DEFAULT_SAMPLE_TIME,
                substeps: 1,
            },
            ..Self::new(weights)
        }
    }

    fn validate(&self) -> Result<(), LevitationError> {
        let check = |parameter, value: f64, valid| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(LevitationError::InvalidParameter {
                    owner: "simulation options".into(),
                    parameter,
                    value,
                    valid,
                })
            }
        };
        check(
            "sample_interval",
            self.sample_interval,
            "the sample interval must be finite and > 0 s",
        )?;
        check(
            "gain_step",
            self.gain_step,
            "the gain-table step must be finite and > 0 rad",
        )?;
        if self.gain_step > MAX_GAIN_STEP {
            return Err(LevitationError::InvalidParameter {
                owner: "simulation options".into(),
                parameter: "gain_step",
                value: self.gain_step,
                valid: "the gain-table step must be at most 10 deg (0.1745 rad): the LQR gains are interpolated linearly between its grid points",
            });
        }
        check(
            "max_excursion",
            self.max_excursion,
            "the allowed excursion must be finite and > 0 m",
        )?;
        check(
            "settle_position",
            self.settle_position,
            "the floor of the settling band must be finite and > 0 m",
        )?;
        check(
            "settle_angle",
            self.settle_angle,
            "the floor of the settling band must be finite and > 0 rad",
        )?;
        if !(self.settle_fraction > 0.0 && self.settle_fraction < 1.0) {
            return Err(LevitationError::InvalidParameter {
                owner: "simulation options".into(),
                parameter: "settle_fraction",
                value: self.settle_fraction,
                valid: "the settling band is a fraction of the peak deviation in (0, 1), e.g. 0.02",
            });
        }
        if self.computation_delay && !matches!(self.control, ControlMode::DigitalLqr { .. }) {
            return Err(LevitationError::InvalidParameter {
                owner: "simulation options".into(),
                parameter: "computation_delay",
                value: 1.0,
                valid: "the computation delay applies to the digital controller only",
            });
        }
        if let ControlMode::DigitalLqr {
            sample_time,
            substeps,
        } = self.control
        {
            check(
                "sample_time",
                sample_time,
                "the controller sample time must be finite and > 0 s",
            )?;
            if substeps == 0 {
                return Err(LevitationError::InvalidParameter {
                    owner: "simulation options".into(),
                    parameter: "substeps",
                    value: 0.0,
                    valid: "the digital mode needs at least one RK4 step per sample",
                });
            }
        }
        self.integrator.validate()
    }
}

/// One output sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulationSample {
    /// Time (s).
    pub time: f64,
    /// The state (see [`dynamics`]): position, velocity, quaternion, body rate.
    pub state: [f64; STATE_LEN],
    /// 3-2-1 Euler angles of `[T_m]` (rad).
    pub angles: [f64; 3],
    /// Commanded yaw (rad).
    pub commanded_yaw: f64,
    /// Attitude error: 3-2-1 angles of `[T_m] Tz(psi)^T` (rad).
    pub attitude_error: [f64; 3],
    /// Coil currents (A), after saturation.
    pub currents: Vec<f64>,
    /// The magnetic wrench (body axes).
    pub wrench: Wrench,
}

/// Summary of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulationMetrics {
    /// Largest distance of the centroid from the commanded position (m).
    pub max_position_error: f64,
    /// Largest rotation angle between the attitude and the commanded one (rad).
    pub max_attitude_error: f64,
    /// Largest `|I_n| / I_max,n` over the samples.
    pub max_current_ratio: f64,
    /// True when some current sat at its limit.
    pub saturated: bool,
    /// Position error at the end (m).
    pub final_position_error: f64,
    /// Attitude error at the end (rad).
    pub final_attitude_error: f64,
    /// From this time on (s) the position stays within
    /// [`Self::settle_band_position`] of its final value and the attitude
    /// error within [`Self::settle_band_angle`] of its final value (the first
    /// sample after the last one outside either band).
    pub settling_time: Option<f64>,
    /// True when the settling time is at most [`SETTLED_BEFORE`] (95 %) of the
    /// duration: the errors stayed within their bands over at least the last
    /// twentieth of the run. A run still moving at its end has not settled: a
    /// steady drift over the run leaves the 2 % band within its last 2 %.
    pub settled: bool,
    /// The position band (m): the settling fraction (2 %) of the largest
    /// distance of the centroid from its final position, at least the floor.
    #[serde(default)]
    pub settle_band_position: f64,
    /// The attitude band (rad): the settling fraction of the largest rotation
    /// of the attitude error away from its final value, at least the floor.
    #[serde(default)]
    pub settle_band_angle: f64,
    /// The settling fraction the bands used.
    #[serde(default)]
    pub settle_fraction: f64,
}

/// The result of [`Simulator::run`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulationResult {
    /// Scenario name.
    pub scenario: String,
    /// Coil names, in current order.
    pub coil_names: Vec<String>,
    /// Current limits (A).
    pub current_limits: Vec<f64>,
    /// The samples, at the sample interval.
    pub samples: Vec<SimulationSample>,
    /// Summary metrics.
    pub metrics: SimulationMetrics,
    /// Integration counters.
    pub stats: IntegrationStats,
    /// Measured fit error of the fitted fields, if used.
    pub fit_error: Option<field::FitError>,
}

/// A system prepared for simulation: fitted fields and quadrature nodes,
/// and the gain tables designed by earlier runs (reused by later runs whose
/// commanded yaw stays within a cached table).
#[derive(Debug, Clone)]
pub struct Simulator {
    system: Suspension,
    options: SimulationOptions,
    fitted: Option<FittedField>,
    nodes: Option<VolumeNodes>,
    reach: f64,
    /// Template of the local field jet (digital mode, expansion model).
    jet: Option<LocalJet>,
    tables: TableCache,
}

/// Gain tables of earlier runs (same options, so the same grid and design).
#[derive(Debug, Default)]
struct TableCache(std::sync::Mutex<Vec<std::sync::Arc<GainTable>>>);

impl Clone for TableCache {
    fn clone(&self) -> Self {
        let tables = self.0.lock().map(|v| v.clone()).unwrap_or_default();
        Self(std::sync::Mutex::new(tables))
    }
}

impl TableCache {
    fn find(&self, yaw_min: f64, yaw_max: f64, step: f64) -> Option<std::sync::Arc<GainTable>> {
        let tables = self.0.lock().ok()?;
        tables
            .iter()
            .find(|t| t.unstable_at.is_none() && t.covers(yaw_min, yaw_max, step))
            .cloned()
    }

    fn insert(&self, table: std::sync::Arc<GainTable>) {
        if let Ok(mut tables) = self.0.lock() {
            tables.push(table);
        }
    }
}

impl Simulator {
    /// Validates the options and fits the fields (O(m P) exact expansions).
    /// Errors: invalid options, and a fit less accurate than
    /// [`MAX_FIT_ERROR_B`] / [`MAX_FIT_ERROR_GRADIENT`] (the ball reaches too
    /// close to a winding for the degree).
    pub fn new(system: &Suspension, options: &SimulationOptions) -> Result<Self, LevitationError> {
        options.validate()?;
        let core = system.core();
        let reach = (0.25 * core.length() * core.length() + core.radius() * core.radius()).sqrt();
        let nodes = match &options.force_model {
            ForceModel::Volume(q) => Some(VolumeNodes::new(core, q)?),
            ForceModel::Charge(q) => {
                let (points, weights) = charge_nodes(core, q)?;
                Some(VolumeNodes { points, weights })
            }
            ForceModel::Expansion => None,
        };
        let fitted = match options.field {
            FieldEvaluation::Exact => None,
            FieldEvaluation::Fitted { degree } => {
                let extent = match options.force_model {
                    ForceModel::Expansion => options.max_excursion,
                    ForceModel::Volume(_) | ForceModel::Charge(_) => options.max_excursion + reach,
                };
                let fit = FittedField::new(system.array(), degree, 1.02 * extent)?;
                let err = fit.error();
                if !(err.b <= MAX_FIT_ERROR_B && err.gradient <= MAX_FIT_ERROR_GRADIENT) {
                    return Err(LevitationError::Numerical {
                        context: "fitted coil fields of the simulation".into(),
                        reason: format!(
                            "a degree-{degree} fit over a ball of radius {} m misses the exact field by {:e} (B) and {:e} (gradients) relative, more than the accepted {MAX_FIT_ERROR_B:e} and {MAX_FIT_ERROR_GRADIENT:e}; lower max_excursion, raise the degree or use the exact field",
                            fit.radius(),
                            err.b,
                            err.gradient
                        ),
                    });
                }
                Some(fit)
            }
        };
        let jet = match (&options.force_model, &fitted, options.control) {
            (ForceModel::Expansion, Some(f), ControlMode::DigitalLqr { .. }) => {
                Some(LocalJet::new(f))
            }
            _ => None,
        };
        Ok(Self {
            system: system.clone(),
            options: options.clone(),
            fitted,
            nodes,
            reach,
            jet,
            tables: TableCache::default(),
        })
    }

    /// The fitted fields, if used.
    pub fn fitted_field(&self) -> Option<&FittedField> {
        self.fitted.as_ref()
    }

    /// The options.
    pub fn options(&self) -> &SimulationOptions {
        &self.options
    }

    /// Runs `scenario`; `progress` receives the completed fraction (0..=1)
    /// after every step. Errors: bad scenario, a gain-table design failure,
    /// the core leaving the allowed region (naming time and position), or a
    /// field evaluation failure.
    pub fn run(
        &self,
        scenario: &Scenario,
        progress: &mut dyn FnMut(f64),
    ) -> Result<SimulationResult, LevitationError> {
        scenario.validate()?;
        self.check_counts(scenario)?;
        let system = &self.system;
        let m = system.array().len();
        let sample_time = match self.options.control {
            ControlMode::DigitalLqr { sample_time, .. } => Some(sample_time),
            _ => None,
        };
        let table = match self.options.control {
            ControlMode::Lqr | ControlMode::DigitalLqr { .. } => {
                let (lo, hi) = scenario.command.yaw_range();
                let step = self.options.gain_step;
                let t = match self.tables.find(lo, hi, step) {
                    Some(t) => t,
                    None => {
                        let t = std::sync::Arc::new(GainTable::new(
                            system,
                            &self.options.weights,
                            &self.options.weighting,
                            step,
                            lo,
                            hi,
                            sample_time,
                            self.options.computation_delay,
                        )?);
                        self.tables.insert(t.clone());
                        t
                    }
                };
                if let Some(yaw) = t.unstable_at {
                    return Err(LevitationError::Numerical {
                        context: "gain table of the simulation".into(),
                        reason: format!(
                            "the LQR closed loop at yaw {} deg is not stable",
                            yaw.to_degrees()
                        ),
                    });
                }
                Some(t)
            }
            ControlMode::Off => None,
        };
        let (psi0, _, _) = scenario.command.at(0.0);
        let mut a0 = scenario.initial_angles;
        a0[2] += psi0;
        let r0 = transpose(&euler_321(a0));
        let q0 = rotation_to_quaternion(&r0);
        let mut y0 = [0.0; STATE_LEN];
        y0[..3].copy_from_slice(&scenario.initial_position);
        y0[3..6].copy_from_slice(&scenario.initial_velocity);
        y0[6..10].copy_from_slice(&q0);
        y0[10..13].copy_from_slice(&scenario.initial_rate);
        let nm = self.fitted.as_ref().map_or(0, FittedField::monomials);
        let mut model = Model {
            sim: self,
            scenario,
            table: table.as_deref(),
            currents: vec![0.0; m],
            limits: system.array().current_limits(),
            equilibrium: vec![0.0; m],
            torque_z: vec![0.0; m],
            gain: vec![0.0; table.as_ref().map_or(12, |t| t.width) * m],
            delayed: Delayed::new(m),
            scheduled_at: None,
            node_points: Vec::new(),
            node_fields: Vec::new(),
            combined: vec![0.0; 3 * nm],
            monomials: MonomialTable::new(nm),
            third: [[[[0.0; 3]; 3]; 3]; 3],
            last_wrench: Wrench::default(),
            jacobian_at: None,
            held: sample_time.is_some(),
            jet: self.jet.clone(),
        };
        let mut samples: Vec<SimulationSample> = Vec::new();
        let duration = scenario.duration;
        let mut record = |t: f64, y: &[f64; STATE_LEN], model: &mut Model| {
            let (r, psi, err) = model.evaluate(t, y)?;
            let tm = transpose(&r);
            samples.push(SimulationSample {
                time: t,
                state: *y,
                angles: euler_321_angles(&tm),
                commanded_yaw: psi,
                attitude_error: err,
                currents: model.currents.clone(),
                wrench: model.last_wrench,
            });
            Ok(())
        };
        let stats = match self.options.control {
            ControlMode::DigitalLqr {
                sample_time,
                substeps,
            } => integrate_sampled(
                &mut model,
                0.0,
                y0,
                duration,
                sample_time,
                substeps,
                self.options.sample_interval,
                &mut record,
                &mut |t| progress((t / duration).clamp(0.0, 1.0)),
            )?,
            _ => integrate(
                &self.options.integrator,
                &mut model,
                0.0,
                y0,
                duration,
                self.options.sample_interval,
                &mut record,
                &mut |t| progress((t / duration).clamp(0.0, 1.0)),
            )?,
        };
        let metrics = metrics(&samples, &model.limits, &self.options, duration);
        Ok(SimulationResult {
            scenario: scenario.name.clone(),
            coil_names: system
                .array()
                .coils()
                .iter()
                .map(|c| c.name().to_string())
                .collect(),
            current_limits: model.limits.clone(),
            samples,
            metrics,
            stats,
            fit_error: self.fitted.as_ref().map(FittedField::error),
        })
    }
}

impl Simulator {
    /// Refuses a run whose output samples or integration steps would exceed
    /// [`MAX_SAMPLES`] or [`MAX_STEPS`], naming the interval option, the
    /// implied count and the limit.
    fn check_counts(&self, scenario: &Scenario) -> Result<(), LevitationError> {
        let duration = scenario.duration;
        let over = |option: &'static str, interval: f64, per: f64, what, limit: u64| {
            let count = duration / interval * per;
            if count.is_finite() && count <= limit as f64 {
                Ok(())
            } else {
                Err(LevitationError::TooManySteps {
                    owner: format!("scenario '{}'", scenario.name),
                    option,
                    interval,
                    duration,
                    count,
                    what,
                    limit,
                })
            }
        };
        let o = &self.options;
        let (lo, hi) = scenario.command.yaw_range();
        let entries = ((hi - lo) / o.gain_step).abs() + 2.0;
        if !(entries.is_finite() && entries <= MAX_GAIN_ENTRIES as f64) {
            return Err(LevitationError::InvalidParameter {
                owner: format!("scenario '{}'", scenario.name),
                parameter: "gain_step",
                value: o.gain_step,
                valid: "the gain-table step must give at most 100000 grid points over the commanded yaw range (for a 360-degree turn a step of at least 6.3e-5 rad, 0.0036 deg)",
            });
        }
        over(
            "sample_interval",
            o.sample_interval,
            1.0,
            "output samples",
            MAX_SAMPLES,
        )?;
        match o.control {
            ControlMode::DigitalLqr {
                sample_time,
                substeps,
            } => over(
                "sample_time",
                sample_time,
                substeps as f64,
                "integration steps (RK4 substeps of the controller samples)",
                MAX_STEPS,
            ),
            _ => match o.integrator {
                Integrator::Rk4 { step } | Integrator::Rosenbrock { step } => {
                    over("step", step, 1.0, "integration steps", MAX_STEPS)
                }
                Integrator::DormandPrince { max_step, .. } => over(
                    "max_step",
                    max_step,
                    1.0,
                    "integration steps (at least, at the largest step)",
                    MAX_STEPS,
                ),
            },
        }
    }
}

/// [`Simulator::new`] then [`Simulator::run`] without progress reports.
pub fn simulate(
    system: &Suspension,
    scenario: &Scenario,
    options: &SimulationOptions,
) -> Result<SimulationResult, LevitationError> {
    Simulator::new(system, options)?.run(scenario, &mut |_| {})
}

/// The right-hand side with its work buffers.
struct Model<'a> {
    sim: &'a Simulator,
    scenario: &'a Scenario,
    table: Option<&'a GainTable>,
    currents: Vec<f64>,
    limits: Vec<f64>,
    equilibrium: Vec<f64>,
    torque_z: Vec<f64>,
    gain: Vec<f64>,
    /// The computation delay's state (digital mode with
    /// [`SimulationOptions::computation_delay`]).
    delayed: Delayed,
    /// Commanded yaw of the interpolated `equilibrium`, `torque_z`, `gain`.
    scheduled_at: Option<f64>,
    combined: Vec<f64>,
    /// Surface-charge model: the nodes' inertial positions and the fitted
    /// field there.
    node_points: Vec<[f64; 3]>,
    node_fields: Vec<[f64; 3]>,
    monomials: MonomialTable,
    third: wrench::ThirdDerivatives,
    last_wrench: Wrench,
    /// Commanded yaw and quaternion of the last Rosenbrock Jacobian.
    jacobian_at: Option<(f64, [f64; 4])>,
    /// Digital mode: the currents (and the fitted field's coefficients
    /// combined with them) are set only by [`SampledSystem::sample`] and held
    /// by every other evaluation.
    held: bool,
    /// Digital mode with the expansion model: the held field about the
    /// sample's centroid (see [`field::LocalJet`]).
    jet: Option<LocalJet>,
}

/// The digital controller's one-sample computation delay: the currents
/// computed at the last sampling instant (applied from the next) and their
/// deviations from the feed-forward, which the delayed design feeds back.
#[derive(Debug, Clone)]
struct Delayed {
    started: bool,
    pending: Vec<f64>,
    pending_delta: Vec<f64>,
    applied_delta: Vec<f64>,
}

impl Delayed {
    fn new(m: usize) -> Self {
        Self {
            started: false,
            pending: vec![0.0; m],
            pending_delta: vec![0.0; m],
            applied_delta: vec![0.0; m],
        }
    }
}

/// The Rosenbrock Jacobian is rebuilt when the commanded yaw has moved more
/// than this (rad) since the last one ...
const JACOBIAN_YAW_CHANGE: f64 = 1e-3;
/// ... or a quaternion component more than this.
const JACOBIAN_QUATERNION_CHANGE: f64 = 1e-3;

impl<'a> Model<'a> {
    /// Currents and wrench at `(t, y)`; returns the attitude `R`, the
    /// commanded yaw and the attitude error angles.
    fn evaluate(
        &mut self,
        t: f64,
        y: &[f64; STATE_LEN],
    ) -> Result<(Rotation, f64, [f64; 3]), LevitationError> {
        let q = [y[6], y[7], y[8], y[9]];
        let r = quaternion_to_rotation(q);
        let tm = transpose(&r);
        let (psi, rate, acc) = self.scenario.command.at(t);
        let tz = euler_321([0.0, 0.0, psi]);
        let e = mat3_mul(&tm, &transpose(&tz));
        let theta = euler_321_angles(&e);
        if !self.held {
            self.current_law(y, &tm, &tz, &theta, [psi, rate, acc]);
        }
        self.last_wrench = self.wrench([y[0], y[1], y[2]], &r, !self.held)?;
        Ok((r, psi, theta))
    }

    /// The current law (feedback, feed-forward, saturation) at the state `y`
    /// with attitude `tm = [T_m]`, commanded-yaw rotation `tz`, attitude error
    /// `theta` and the commanded yaw, rate and acceleration `path`, into
    /// `self.currents`.
    fn current_law(
        &mut self,
        y: &[f64; STATE_LEN],
        tm: &Rotation,
        tz: &Rotation,
        theta: &[f64; 3],
        path: [f64; 3],
    ) {
        let [psi, rate, acc] = path;
        match self.table {
            Some(table) => {
                // The scheduled gains change only with the commanded yaw.
                if self.scheduled_at != Some(psi) {
                    table.interpolate(
                        psi,
                        &mut self.equilibrium,
                        &mut self.torque_z,
                        &mut self.gain,
                    );
                    self.scheduled_at = Some(psi);
                }
                let p = [y[0], y[1], y[2]];
                let v = [y[3], y[4], y[5]];
                let pr = crate::linear_model::mat3_vec(tz, p);
                let vr = crate::linear_model::mat3_vec(tz, v);
                let x = [
                    y[10] - tm[0][2] * rate,
                    y[11] - tm[1][2] * rate,
                    y[12] - tm[2][2] * rate,
                    theta[0],
                    theta[1],
                    theta[2],
                    vr[0],
                    vr[1],
                    vr[2],
                    pr[0],
                    pr[1],
                    pr[2],
                ];
                let tz_ff = if self.sim.options.yaw_feedforward {
                    self.sim.system.core().inertia()[2] * acc
                } else {
                    0.0
                };
                let width = table.width;
                let m = self.currents.len();
                let d = &mut self.delayed;
                let delayed = width > 12;
                if delayed {
                    if !d.started {
                        // Nothing computed yet: the feed-forward is applied first.
                        for n in 0..m {
                            let l = self.limits[n];
                            let nominal = self.equilibrium[n] + self.torque_z[n] * tz_ff;
                            d.pending[n] = nominal.clamp(-l, l);
                            d.pending_delta[n] = d.pending[n] - nominal;
                        }
                        d.started = true;
                    }
                    // The currents computed at the last instant are applied now.
                    self.currents.copy_from_slice(&d.pending);
                    d.applied_delta.copy_from_slice(&d.pending_delta);
                }
                for n in 0..m {
                    let row = &self.gain[width * n..width * (n + 1)];
                    let (kx, ku) = row.split_at(12);
                    let Ok(kx) = <&[f64; 12]>::try_from(kx) else {
                        continue;
                    };
                    let mut fb: f64 = kx.iter().zip(&x).map(|(a, b)| a * b).sum();
                    if delayed {
                        fb += ku
                            .iter()
                            .zip(&d.applied_delta)
                            .map(|(a, b)| a * b)
                            .sum::<f64>();
                    }
                    let nominal = self.equilibrium[n] + self.torque_z[n] * tz_ff;
                    let l = self.limits[n];
                    let i = (nominal - fb).clamp(-l, l);
                    if delayed {
                        d.pending[n] = i;
                        d.pending_delta[n] = i - nominal;
                    } else {
                        self.currents[n] = i;
                    }
                }
            }
            None => self.currents.iter_mut().for_each(|c| *c = 0.0),
        }
    }

    /// The quadrature nodes of the integrating force models (volume or
    /// surface charges), first combining the fitted coefficients with the
    /// currents when `combine`.
    fn integration_nodes(
        &mut self,
        fit: &FittedField,
        combine: bool,
    ) -> Result<&'a VolumeNodes, LevitationError> {
        if combine {
            fit.combine(&self.currents, &mut self.combined);
        }
        let sim: &'a Simulator = self.sim;
        sim.nodes
            .as_ref()
            .ok_or_else(|| LevitationError::Numerical {
                context: format!("{:?} force model", sim.options.force_model),
                reason: "quadrature nodes missing".into(),
            })
    }

    /// The wrench at centroid `p` and attitude `r` for `self.currents`;
    /// `combine` first combines the fitted coefficients with the currents
    /// (otherwise the held combination of the last sample is used).
    fn wrench(
        &mut self,
        p: [f64; 3],
        r: &Rotation,
        combine: bool,
    ) -> Result<Wrench, LevitationError> {
        let sim = self.sim;
        let system = &sim.system;
        let core = system.core();
        if self.currents.iter().all(|&c| c == 0.0) {
            return Ok(Wrench::default());
        }
        match (&sim.options.force_model, &sim.fitted) {
            (ForceModel::Expansion, Some(f)) if !combine && self.jet.is_some() => {
                let jet = self
                    .jet
                    .as_mut()
                    .ok_or_else(|| LevitationError::Numerical {
                        context: "expansion force model".into(),
                        reason: "local field jet missing".into(),
                    })?;
                let (packed, w, arch) = jet.packed_at(f, p);
                Ok(jet_wrench(
                    arch,
                    core,
                    packed,
                    w,
                    sim.options.force_second_moment,
                    r,
                ))
            }
            (ForceModel::Expansion, Some(f)) => {
                if combine {
                    f.combine(&self.currents, &mut self.combined);
                }
                if sim.options.force_second_moment {
                    let e = f.expansion_at(
                        &self.combined,
                        p,
                        &mut self.monomials,
                        3,
                        Some(&mut self.third),
                    );
                    Ok(expansion_wrench(core, &e, Some(&self.third), r))
                } else {
                    let e = f.expansion_at(&self.combined, p, &mut self.monomials, 2, None);
                    Ok(expansion_wrench(core, &e, None, r))
                }
            }
            (ForceModel::Expansion, None) => {
                let e = exact_expansion(system.array(), p, &self.currents)?;
                Ok(expansion_wrench(core, &e, None, r))
            }
            (ForceModel::Volume(_), Some(f)) => {
                let nodes = self.integration_nodes(f, combine)?;
                let combined = &self.combined;
                let table = &mut self.monomials;
                volume_wrench_with(core, nodes, p, r, |x| {
                    Ok::<FieldExpansion, LevitationError>(
                        f.expansion_at(combined, x, table, 1, None),
                    )
                })
            }
            (ForceModel::Volume(q), None) => {
                let pose = CorePose {
                    position: p,
                    angles: euler_321_angles(&transpose(r)),
                };
                volume_wrench(system.array(), core, &pose, &self.currents, q)
            }
            (ForceModel::Charge(_), Some(f)) => {
                let nodes = self.integration_nodes(f, combine)?;
                self.node_points.clear();
                self.node_points.extend(nodes.points.iter().map(|pb| {
                    let d = crate::linear_model::mat3_vec(r, *pb);
                    [p[0] + d[0], p[1] + d[1], p[2] + d[2]]
                }));
                self.node_fields.resize(nodes.points.len(), [0.0; 3]);
                f.fields_at(&self.combined, &self.node_points, &mut self.node_fields);
                let b = &self.node_fields;
                Ok(charge_sum(r, &nodes.points, &nodes.weights, |n, _| b[n]))
            }
            (ForceModel::Charge(q), None) => {
                let pose = CorePose {
                    position: p,
                    angles: euler_321_angles(&transpose(r)),
                };
                charge_wrench(system.array(), core, &pose, &self.currents, q)
            }
        }
    }
}

impl SampledSystem for Model<'_> {
    /// The current law at the sampling instant, then the fitted coefficients
    /// combined with the new currents once for the whole interval.
    fn sample(&mut self, t: f64, y: &[f64; STATE_LEN]) -> Result<(), LevitationError> {
        let q = [y[6], y[7], y[8], y[9]];
        let tm = transpose(&quaternion_to_rotation(q));
        let path = {
            let (psi, rate, acc) = self.scenario.command.at(t);
            [psi, rate, acc]
        };
        let tz = euler_321([0.0, 0.0, path[0]]);
        let theta = euler_321_angles(&mat3_mul(&tm, &transpose(&tz)));
        self.current_law(y, &tm, &tz, &theta, path);
        match (&self.sim.fitted, self.jet.as_mut()) {
            (Some(f), Some(jet)) => jet.set_currents(f, &self.currents, [y[0], y[1], y[2]]),
            (Some(f), None) => f.combine(&self.currents, &mut self.combined),
            _ => {}
        }
        Ok(())
    }
}

impl OdeSystem for Model<'_> {
    fn rhs(
        &mut self,
        t: f64,
        y: &[f64; STATE_LEN],
        dy: &mut [f64; STATE_LEN],
    ) -> Result<(), LevitationError> {
        let r = if self.held {
            // Held currents: only the wrench at the actual pose is needed.
            let r = quaternion_to_rotation([y[6], y[7], y[8], y[9]]);
            self.last_wrench = self.wrench([y[0], y[1], y[2]], &r, false)?;
            r
        } else {
            self.evaluate(t, y)?.0
        };
        let (fd, td) = self.scenario.disturbance.at(t);
        let system = &self.sim.system;
        let core = system.core();
        let w = self.last_wrench;
        state_derivative(
            y,
            &r,
            w.torque,
            w.force,
            fd,
            td,
            core.mass(),
            core.inertia(),
            system.gravity(),
            dy,
        );
        Ok(())
    }

    fn project(&self, y: &mut [f64; STATE_LEN]) {
        let q = normalized([y[6], y[7], y[8], y[9]]);
        y[6..10].copy_from_slice(&q);
    }

    /// `T (A - B K) T+` at the commanded yaw: the linear closed loop of the
    /// gain table mapped onto the 13-element state. `T+` takes a state
    /// change to the eq. 30 error (`Omega = w`, `theta = 2 Xi(q)^T dq`,
    /// `V = Tz v`, `p_ref = Tz p`, with `dq = Xi(q) dphi / 2` for a small body
    /// rotation `dphi`), `T` the way back. Zero with the currents off.
    fn jacobian(
        &mut self,
        t: f64,
        y: &[f64; STATE_LEN],
        jac: &mut [[f64; STATE_LEN]; STATE_LEN],
    ) -> bool {
        let (psi, _, _) = self.scenario.command.at(t);
        let q = [y[6], y[7], y[8], y[9]];
        if let Some((p0, q0)) = self.jacobian_at {
            let dq = (0..4).map(|i| (q[i] - q0[i]).abs()).fold(0.0, f64::max);
            if (psi - p0).abs() <= JACOBIAN_YAW_CHANGE && dq <= JACOBIAN_QUATERNION_CHANGE {
                return false;
            }
        }
        self.jacobian_at = Some((psi, q));
        jac.iter_mut()
            .for_each(|r| r.iter_mut().for_each(|v| *v = 0.0));
        let Some(table) = self.table else {
            // Currents off: only the kinematic couplings (exact, linear).
            for i in 0..3 {
                jac[i][3 + i] = 1.0;
            }
            return true;
        };
        let mut acl = [0.0; 144];
        table.closed_loop(psi, &mut acl);
        let tz = euler_321([0.0, 0.0, psi]);
        let (q0, q1, q2, q3) = (y[6], y[7], y[8], y[9]);
        let xi = [[-q1, -q2, -q3], [q0, -q3, q2], [q3, q0, -q1], [-q2, q1, q0]];
        // T+ (12 x 13).
        let mut tp = [[0.0; STATE_LEN]; 12];
        for i in 0..3 {
            tp[i][10 + i] = 1.0;
            for k in 0..4 {
                tp[3 + i][6 + k] = 2.0 * xi[k][i];
            }
            for j in 0..3 {
                tp[6 + i][3 + j] = tz[i][j];
                tp[9 + i][j] = tz[i][j];
            }
        }
        // M = Acl T+ (12 x 13).
        let mut m = [[0.0; STATE_LEN]; 12];
        for i in 0..12 {
            for (k, tpk) in tp.iter().enumerate() {
                let a = acl[12 * i + k];
                if a != 0.0 {
                    for (mij, &t) in m[i].iter_mut().zip(tpk) {
                        *mij += a * t;
                    }
                }
            }
        }
        // J = T M with T (13 x 12): rows p, v from Tz^T, q from Xi / 2, w.
        for j in 0..STATE_LEN {
            for a in 0..3 {
                let (mut p, mut v) = (0.0, 0.0);
                for i in 0..3 {
                    p += tz[i][a] * m[9 + i][j];
                    v += tz[i][a] * m[6 + i][j];
                }
                jac[a][j] = p;
                jac[3 + a][j] = v;
                jac[10 + a][j] = m[a][j];
            }
            for k in 0..4 {
                jac[6 + k][j] = 0.5 * (0..3).map(|i| xi[k][i] * m[3 + i][j]).sum::<f64>();
            }
        }
        true
    }

    fn check(&self, t: f64, y: &[f64; STATE_LEN]) -> Result<(), LevitationError> {
        if y.iter().any(|v| !v.is_finite()) {
            return Err(LevitationError::Numerical {
                context: format!("simulation '{}' at t = {t} s", self.scenario.name),
                reason: "the state is no longer finite".into(),
            });
        }
        let p = [y[0], y[1], y[2]];
        let d = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        let max = self.sim.options.max_excursion;
        if d > max {
            return Err(LevitationError::Numerical {
                context: format!("simulation '{}' at t = {t} s", self.scenario.name),
                reason: format!(
                    "the core left the simulated region: its centroid {p:?} m is {d} m from the nominal position, more than the allowed {max} m (max_excursion)"
                ),
            });
        }
        let bottom = p[2] - self.sim.reach;
        let plane = -self.sim.system.height();
        if bottom <= plane {
            return Err(LevitationError::Numerical {
                context: format!("simulation '{}' at t = {t} s", self.scenario.name),
                reason: format!(
                    "the core reaches the coil plane z = {plane} m (centroid {p:?} m, core extent {} m)",
                    self.sim.reach
                ),
            });
        }
        Ok(())
    }
}

fn metrics(
    samples: &[SimulationSample],
    limits: &[f64],
    options: &SimulationOptions,
    duration: f64,
) -> SimulationMetrics {
    let pos_err = |s: &SimulationSample| {
        let p = [s.state[0], s.state[1], s.state[2]];
        (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt()
    };
    let att_err = |s: &SimulationSample| {
        let e = euler_321(s.attitude_error);
        rotation_angle(&e)
    };
    let mut max_p: f64 = 0.0;
    let mut max_a: f64 = 0.0;
    let mut max_i: f64 = 0.0;
    for s in samples {
        max_p = max_p.max(pos_err(s));
        max_a = max_a.max(att_err(s));
        for (c, l) in s.currents.iter().zip(limits) {
            max_i = max_i.max(c.abs() / l);
        }
    }
    // Deviations from the final values: the centroid's distance from its
    // final position, and the rotation between the attitude error and its
    // final value.
    let (mut band_p, mut band_a) = (options.settle_position, options.settle_angle);
    let settling_time = samples.last().and_then(|last| {
        let fp = [last.state[0], last.state[1], last.state[2]];
        let fa = euler_321(last.attitude_error);
        let dev_p = |s: &SimulationSample| {
            (0..3)
                .map(|i| (s.state[i] - fp[i]).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let dev_a = |s: &SimulationSample| {
            let e = euler_321(s.attitude_error);
            // R_e R_f^T: the rotation from the final attitude error to this one.
            let mut rel = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    rel[i][j] = (0..3).map(|k| e[i][k] * fa[j][k]).sum();
                }
            }
            rotation_angle(&rel)
        };
        let peak_p = samples.iter().map(dev_p).fold(0.0, f64::max);
        let peak_a = samples.iter().map(dev_a).fold(0.0, f64::max);
        band_p = (options.settle_fraction * peak_p).max(options.settle_position);
        band_a = (options.settle_fraction * peak_a).max(options.settle_angle);
        let mut t = None;
        for s in samples.iter().rev() {
            if dev_p(s) <= band_p && dev_a(s) <= band_a {
                t = Some(s.time);
            } else {
                break;
            }
        }
        t
    });
    SimulationMetrics {
        max_position_error: max_p,
        max_attitude_error: max_a,
        max_current_ratio: max_i,
        saturated: max_i >= 1.0 - 1e-12,
        final_position_error: samples.last().map_or(0.0, pos_err),
        final_attitude_error: samples.last().map_or(0.0, att_err),
        settled: settling_time.is_some_and(|t| t <= SETTLED_BEFORE * duration),
        settling_time,
        settle_band_position: band_p,
        settle_band_angle: band_a,
        settle_fraction: options.settle_fraction,
    }
}
