//! Simulation scenarios: the commanded path, the initial state and the
//! disturbances, with the three standard cases `release`, `step` and `yaw360`.
#![allow(
    clippy::needless_range_loop,
    reason = "index loops mirror the tensor and Runge-Kutta notation"
)]

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::error::LevitationError;

/// A time function giving the disturbance force (N, inertial axes) and torque
/// (N m, body axes) at time `t` (s).
pub type DisturbanceFn = Arc<dyn Fn(f64) -> ([f64; 3], [f64; 3]) + Send + Sync>;

/// External disturbances on the core (besides gravity).
#[derive(Clone, Default)]
pub enum Disturbance {
    /// None.
    #[default]
    None,
    /// A step: zero before `time`, constant after it.
    Step {
        /// Start time (s).
        time: f64,
        /// Force (N, inertial axes).
        force: [f64; 3],
        /// Torque (N m, body axes).
        torque: [f64; 3],
    },
    /// Any time function.
    Function(DisturbanceFn),
}

impl fmt::Debug for Disturbance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::None => write!(f, "None"),
            Self::Step {
                time,
                force,
                torque,
            } => write!(
                f,
                "Step {{ time: {time}, force: {force:?}, torque: {torque:?} }}"
            ),
            Self::Function(_) => write!(f, "Function(..)"),
        }
    }
}

impl Disturbance {
    /// `(force inertial, torque body)` at `t`.
    #[inline]
    pub fn at(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        match self {
            Self::None => ([0.0; 3], [0.0; 3]),
            Self::Step {
                time,
                force,
                torque,
            } => {
                if t >= *time {
                    (*force, *torque)
                } else {
                    ([0.0; 3], [0.0; 3])
                }
            }
            Self::Function(f) => f(t),
        }
    }
}

/// The commanded yaw angle versus time; the commanded position is always the
/// nominal centroid (the origin) and roll and pitch are commanded zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum CommandedPath {
    /// A constant yaw (rad).
    Hold {
        /// Yaw (rad).
        yaw: f64,
    },
    /// A smooth turn from `from` to `to` (rad) between `start` and `end` (s):
    /// `psi = from + (to - from) (s - sin(2 pi s) / (2 pi))`, `s` the
    /// normalized time; rate and acceleration are zero at both ends.
    Turn {
        /// Start yaw (rad).
        from: f64,
        /// End yaw (rad).
        to: f64,
        /// Start time (s).
        start: f64,
        /// End time (s).
        end: f64,
    },
}

impl CommandedPath {
    /// `(yaw, yaw rate, yaw acceleration)` at `t` (rad, rad/s, rad/s^2).
    #[inline]
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        match *self {
            Self::Hold { yaw } => (yaw, 0.0, 0.0),
            Self::Turn {
                from,
                to,
                start,
                end,
            } => {
                let d = end - start;
                if t <= start {
                    return (from, 0.0, 0.0);
                }
                if t >= end {
                    return (to, 0.0, 0.0);
                }
                let s = (t - start) / d;
                let w = core::f64::consts::TAU;
                let span = to - from;
                (
                    from + span * (s - (w * s).sin() / w),
                    span * (1.0 - (w * s).cos()) / d,
                    span * w * (w * s).sin() / (d * d),
                )
            }
        }
    }

    /// Smallest and largest commanded yaw (rad).
    pub fn yaw_range(&self) -> (f64, f64) {
        match *self {
            Self::Hold { yaw } => (yaw, yaw),
            Self::Turn { from, to, .. } => (from.min(to), from.max(to)),
        }
    }
}

/// The standard scenarios, by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ScenarioKind {
    /// Release from an offset; the loop must settle.
    Release,
    /// A step disturbance force and torque.
    Step,
    /// A slow turn of the commanded yaw through 360 degrees.
    Yaw360,
}

impl ScenarioKind {
    /// All kinds, in the order of their names.
    pub const ALL: [Self; 3] = [Self::Release, Self::Step, Self::Yaw360];

    /// The name (`release`, `step`, `yaw360`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Release => "release",
            Self::Step => "step",
            Self::Yaw360 => "yaw360",
        }
    }

    /// The default duration (s): 1 s, 1 s and 10 s.
    pub fn default_duration(self) -> f64 {
        match self {
            Self::Release | Self::Step => 1.0,
            Self::Yaw360 => 10.0,
        }
    }

    /// The scenario with its defaults for `duration` (s):
    /// * `release`: from 5 mm offset in x, y and z (and at rest), held at yaw 0,
    /// * `step`: from equilibrium, at `t = 0.1 duration` a force of 0.01 m_c g
    ///   along x and y and a torque of 1e-5 N m about every body axis,
    /// * `yaw360`: from equilibrium, a smooth turn from 0 to 360 degrees over
    ///   the first 80 % of the duration, then a hold.
    pub fn scenario(self, duration: f64, mass: f64, gravity: f64) -> Scenario {
        match self {
            Self::Release => Scenario::release([0.005; 3], duration),
            Self::Step => {
                let f = 0.01 * mass * gravity;
                Scenario::step(0.1 * duration, [f, f, 0.0], [1e-5; 3], duration)
            }
            Self::Yaw360 => Scenario::yaw360(0.8 * duration, duration),
        }
    }
}

impl fmt::Display for ScenarioKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ScenarioKind {
    type Err = LevitationError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL.into_iter().find(|k| k.name() == s.trim()).ok_or(
            LevitationError::InvalidParameter {
                owner: format!("scenario '{s}'"),
                parameter: "scenario",
                value: f64::NAN,
                valid: "the scenario must be one of release, step, yaw360",
            },
        )
    }
}

/// A simulation case.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Name, for reports.
    pub name: String,
    /// Duration (s).
    pub duration: f64,
    /// Initial centroid offset from the origin (m, inertial).
    pub initial_position: [f64; 3],
    /// Initial velocity (m/s, inertial).
    pub initial_velocity: [f64; 3],
    /// Initial 3-2-1 Euler angles of `[T_m]` (rad); yaw is measured from the
    /// commanded yaw at `t = 0`.
    pub initial_angles: [f64; 3],
    /// Initial body angular velocity (rad/s).
    pub initial_rate: [f64; 3],
    /// The commanded path.
    pub command: CommandedPath,
    /// Disturbances.
    pub disturbance: Disturbance,
}

impl Scenario {
    /// At rest at the origin, yaw held at 0, no disturbance.
    pub fn hold(duration: f64) -> Self {
        Self {
            name: "hold".into(),
            duration,
            initial_position: [0.0; 3],
            initial_velocity: [0.0; 3],
            initial_angles: [0.0; 3],
            initial_rate: [0.0; 3],
            command: CommandedPath::Hold { yaw: 0.0 },
            disturbance: Disturbance::None,
        }
    }

    /// Release at rest from `offset` (m).
    pub fn release(offset: [f64; 3], duration: f64) -> Self {
        Self {
            name: "release".into(),
            initial_position: offset,
            ..Self::hold(duration)
        }
    }

    /// A step disturbance at `time` (s): `force` (N, inertial), `torque`
    /// (N m, body).
    pub fn step(time: f64, force: [f64; 3], torque: [f64; 3], duration: f64) -> Self {
        Self {
            name: "step".into(),
            disturbance: Disturbance::Step {
                time,
                force,
                torque,
            },
            ..Self::hold(duration)
        }
    }

    /// A smooth turn of the commanded yaw from 0 to 360 degrees in
    /// `turn_time` (s), then a hold until `duration`.
    pub fn yaw360(turn_time: f64, duration: f64) -> Self {
        Self {
            name: "yaw360".into(),
            command: CommandedPath::Turn {
                from: 0.0,
                to: core::f64::consts::TAU,
                start: 0.0,
                end: turn_time,
            },
            ..Self::hold(duration)
        }
    }

    pub(crate) fn validate(&self) -> Result<(), LevitationError> {
        let bad = |parameter, value, valid| {
            Err(LevitationError::InvalidParameter {
                owner: format!("scenario '{}'", self.name),
                parameter,
                value,
                valid,
            })
        };
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return bad(
                "duration",
                self.duration,
                "the duration must be finite and > 0 s",
            );
        }
        for v in self
            .initial_position
            .iter()
            .chain(&self.initial_velocity)
            .chain(&self.initial_angles)
            .chain(&self.initial_rate)
        {
            if !v.is_finite() {
                return bad(
                    "initial state",
                    *v,
                    "every initial position, velocity, angle and rate must be finite",
                );
            }
        }
        if let CommandedPath::Turn {
            from,
            to,
            start,
            end,
        } = self.command
        {
            if !(from.is_finite() && to.is_finite() && start.is_finite() && end.is_finite()) {
                return bad(
                    "commanded path",
                    f64::NAN,
                    "the turn's angles and times must be finite",
                );
            }
            if end <= start {
                return bad(
                    "turn end",
                    end,
                    "the turn must end after it starts (end > start)",
                );
            }
        }
        Ok(())
    }
}
