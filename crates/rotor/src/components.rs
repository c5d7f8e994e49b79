//! Sensor and amplifier/magnetics models (spec 8.3 and 8.5) as named
//! [`StateSpace`] blocks, one block per axis (x or y plane) of a device.
//!
//! Signal names of the block of axis `<name>.<x|y>` (written `AX` below):
//!
//! | block    | inputs                                   | outputs      |
//! |----------|------------------------------------------|--------------|
//! | sensor   | `AX.in` (displacement, m), `AX.noise` (m) | `AX` (V)     |
//! | actuator | `AX.cmd` (V), `AX.noise` (V), `AX.disp` (m) | `AX.force` (N) |
//!
//! A sensor outputs `v = K_s F_s(s) (w + eta)`; an actuator outputs
//! `f = F_a(s) (K_a K_i (c + eta) + K_x w)`, with `K_x > 0` the open-loop (negative)
//! stiffness of the magnets and `F(s)` the unit-DC-gain bandwidth filter of
//! [`Dynamics`]. As the spec says (8.5), the filter limiting the current term also
//! limits the open-loop stiffness term. Noise enters at the device input, which is
//! the spec's `eta` up to a state transformation.

use faer::Mat;

use ambkit_lti::{SignalNames, StateSpace, Timebase};

use crate::error::{Result, RotorError};
use crate::modal::Plane;

/// The unit-DC-gain dynamics of a sensor or amplifier (spec 8.3, 8.5).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Dynamics {
    /// No dynamics: a static gain.
    Static,
    /// `a / (s + a)`; `a` in rad/s.
    FirstOrder {
        /// Corner frequency `a`, rad/s.
        a: f64,
    },
    /// `omega^2 / (s^2 + 2 zeta omega s + omega^2)`.
    SecondOrder {
        /// Natural frequency, rad/s.
        omega: f64,
        /// Damping ratio.
        zeta: f64,
    },
}

impl Dynamics {
    /// A first-order filter with its corner at `hz` Hz.
    pub fn first_order_hz(hz: f64) -> Self {
        Self::FirstOrder {
            a: 2.0 * std::f64::consts::PI * hz,
        }
    }

    /// A second-order filter at `hz` Hz with damping ratio `zeta`.
    pub fn second_order_hz(hz: f64, zeta: f64) -> Self {
        Self::SecondOrder {
            omega: 2.0 * std::f64::consts::PI * hz,
            zeta,
        }
    }

    fn check(&self, element: &str) -> Result<()> {
        let bad = |property: &'static str, value: f64, valid: &'static str| {
            Err(RotorError::InvalidProperty {
                element: element.to_string(),
                property,
                value,
                valid,
            })
        };
        match *self {
            Self::Static => Ok(()),
            Self::FirstOrder { a } if !(a.is_finite() && a > 0.0) => {
                bad("bandwidth a", a, "finite and > 0 rad/s")
            }
            Self::SecondOrder { omega, .. } if !(omega.is_finite() && omega > 0.0) => {
                bad("bandwidth omega", omega, "finite and > 0 rad/s")
            }
            Self::SecondOrder { zeta, .. } if !(zeta.is_finite() && zeta > 0.0) => {
                bad("damping ratio zeta", zeta, "finite and > 0")
            }
            _ => Ok(()),
        }
    }

    /// `(A, b, c)` of the spec's form, with `F(s) = c (sI - A)^-1 b`; `None` for static.
    fn realization(&self) -> Option<(Mat<f64>, Vec<f64>, Vec<f64>)> {
        match *self {
            Self::Static => None,
            Self::FirstOrder { a } => Some((Mat::from_fn(1, 1, |_, _| -a), vec![1.0], vec![a])),
            Self::SecondOrder { omega, zeta } => {
                let w2 = omega * omega;
                let a = Mat::from_fn(2, 2, |i, j| match (i, j) {
                    (0, 1) => 1.0,
                    (1, 0) => -w2,
                    (1, 1) => -2.0 * zeta * omega,
                    _ => 0.0,
                });
                Some((a, vec![0.0, 1.0], vec![w2, 0.0]))
            }
        }
    }
}

/// The suffix of an axis name for a plane: `x` for x-z, `y` for y-z.
pub fn axis_suffix(plane: Plane) -> &'static str {
    match plane {
        Plane::Xz => "x",
        Plane::Yz => "y",
    }
}

/// A filter block with the given input gains: `y = F(s) sum_k gains[k] u_k`.
fn filter_block(
    dynamics: &Dynamics,
    gains: &[f64],
    inputs: Vec<String>,
    output: String,
) -> Result<StateSpace> {
    let m = gains.len();
    let (a, b, c, d, states) = match dynamics.realization() {
        None => (
            Mat::zeros(0, 0),
            Mat::zeros(0, m),
            Mat::zeros(1, 0),
            Mat::from_fn(1, m, |_, j| gains[j]),
            Vec::new(),
        ),
        Some((a, b, c)) => {
            let n = b.len();
            (
                a,
                Mat::from_fn(n, m, |i, j| b[i] * gains[j]),
                Mat::from_fn(1, n, |_, j| c[j]),
                Mat::zeros(1, m),
                (0..n).map(|k| format!("{output}.state{k}")).collect(),
            )
        }
    };
    let names = SignalNames {
        inputs,
        outputs: vec![output],
        states,
    };
    Ok(StateSpace::with_names(
        a,
        b,
        c,
        d,
        names,
        Timebase::Continuous,
    )?)
}

/// A displacement sensor (spec 8.3) at an axial position of the rotor, measuring both
/// planes (`<name>.x`, `<name>.y`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Sensor {
    /// The name; its axes are `<name>.x` and `<name>.y`.
    pub name: String,
    /// Axial position from the rotor's node 0 reference, m.
    pub position: f64,
    /// Gain `K_s`, V/m.
    pub gain: f64,
    /// Bandwidth dynamics.
    pub dynamics: Dynamics,
}

impl Sensor {
    /// An ideal sensor of unit gain (output in metres) at `position` (m).
    pub fn ideal(name: &str, position: f64) -> Self {
        Self {
            name: name.to_string(),
            position,
            gain: 1.0,
            dynamics: Dynamics::Static,
        }
    }

    /// The same sensor with gain `gain` (V/m) and the given dynamics.
    pub fn with_dynamics(mut self, gain: f64, dynamics: Dynamics) -> Self {
        self.gain = gain;
        self.dynamics = dynamics;
        self
    }

    /// Checks the gain and dynamics; errors name the sensor.
    pub fn check(&self) -> Result<()> {
        let element = format!("sensor {:?}", self.name);
        if !(self.gain.is_finite() && self.gain != 0.0) {
            return Err(RotorError::InvalidProperty {
                element,
                property: "gain K_s",
                value: self.gain,
                valid: "finite and nonzero",
            });
        }
        if !self.position.is_finite() {
            return Err(RotorError::InvalidProperty {
                element,
                property: "position",
                value: self.position,
                valid: "finite",
            });
        }
        self.dynamics.check(&element)
    }

    /// The axis signal name in `plane`, e.g. `S1.x`.
    pub fn axis(&self, plane: Plane) -> String {
        format!("{}.{}", self.name, axis_suffix(plane))
    }

    /// The block of one axis: inputs `AX.in`, `AX.noise`; output `AX`.
    pub fn block(&self, plane: Plane) -> Result<StateSpace> {
        self.check()?;
        let ax = self.axis(plane);
        filter_block(
            &self.dynamics,
            &[self.gain, self.gain],
            vec![format!("{ax}.in"), format!("{ax}.noise")],
            ax,
        )
    }
}

/// An amplifier plus magnetic actuator (spec 8.5) at an axial position, acting in both
/// planes (`<name>.x`, `<name>.y`), from given numbers.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Actuator {
    /// The name; its axes are `<name>.x` and `<name>.y`.
    pub name: String,
    /// Axial position, m.
    pub position: f64,
    /// Amplifier transconductance `K_a`, A/V.
    pub k_a: f64,
    /// Force/current factor `K_i`, N/A.
    pub k_i: f64,
    /// Open-loop (negative) stiffness `K_x`, N/m (>= 0 for a magnetic bearing).
    pub k_x: f64,
    /// Amplifier/magnetics bandwidth dynamics (unit DC gain).
    pub dynamics: Dynamics,
}

impl Actuator {
    /// An ideal force actuator: `f = c` (K_a K_i = 1, K_x = 0, no bandwidth limit), as
    /// in the pinned beam of spec 8.13.1, where the controller output is a force.
    pub fn ideal_force(name: &str, position: f64) -> Self {
        Self {
            name: name.to_string(),
            position,
            k_a: 1.0,
            k_i: 1.0,
            k_x: 0.0,
            dynamics: Dynamics::Static,
        }
    }

    /// An amplifier/magnetics unit from numbers.
    pub fn new(
        name: &str,
        position: f64,
        k_a: f64,
        k_i: f64,
        k_x: f64,
        dynamics: Dynamics,
    ) -> Self {
        Self {
            name: name.to_string(),
            position,
            k_a,
            k_i,
            k_x,
            dynamics,
        }
    }

    /// Checks the numbers; errors name the actuator.
    pub fn check(&self) -> Result<()> {
        let element = format!("actuator {:?}", self.name);
        for (property, value) in [("K_a", self.k_a), ("K_i", self.k_i)] {
            if !(value.is_finite() && value != 0.0) {
                return Err(RotorError::InvalidProperty {
                    element,
                    property,
                    value,
                    valid: "finite and nonzero",
                });
            }
        }
        for (property, value) in [("K_x", self.k_x), ("position", self.position)] {
            if !value.is_finite() {
                return Err(RotorError::InvalidProperty {
                    element,
                    property,
                    value,
                    valid: "finite",
                });
            }
        }
        self.dynamics.check(&element)
    }

    /// The axis signal name in `plane`, e.g. `A1.x`.
    pub fn axis(&self, plane: Plane) -> String {
        format!("{}.{}", self.name, axis_suffix(plane))
    }

    /// The block of one axis: inputs `AX.cmd`, `AX.noise`, `AX.disp`; output `AX.force`.
    pub fn block(&self, plane: Plane) -> Result<StateSpace> {
        self.check()?;
        let ax = self.axis(plane);
        let ki = self.k_a * self.k_i;
        filter_block(
            &self.dynamics,
            &[ki, ki, self.k_x],
            vec![
                format!("{ax}.cmd"),
                format!("{ax}.noise"),
                format!("{ax}.disp"),
            ],
            format!("{ax}.force"),
        )
    }
}
