//! Controllers per axis (spec 8.7, 8.15): transfer-function builders (PD, PID with
//! roll-off, lead/lag, notch, the interlacing-repair pole/zero pairs of 8.15.1, the PID
//! of 8.15 in its sum, expanded and series forms), digital controllers (Tustin/ZOH
//! discretization, computation delay as a Pade approximation for continuous analysis)
//! and the named [`StateSpace`] block of an axis controller.
//!
//! Sign convention (spec 8.15.1): the controller law `H(s)` is the one printed in the
//! text, and the block implements `c = -H(s) v`, so that with an ideal force actuator
//! the bearing force is `f = -H y`.

use std::f64::consts::PI;

use ambkit_lti::discretize::{Discretization, DiscretizationMethod, discretize};
use ambkit_lti::interconnect::series;
use ambkit_lti::{SignalNames, StateSpace, Timebase, TransferFunction};

use crate::error::{Result, RotorError};

fn rad(hz: f64) -> f64 {
    2.0 * PI * hz
}

fn check(element: &str, property: &'static str, value: f64, positive: bool) -> Result<()> {
    let ok = value.is_finite() && (!positive || value > 0.0);
    if ok {
        Ok(())
    } else {
        Err(RotorError::InvalidProperty {
            element: element.to_string(),
            property,
            value,
            valid: if positive { "finite and > 0" } else { "finite" },
        })
    }
}

/// The PD law `K (tz s + 1) / (tp s + 1)` from its time constants (s), as printed in
/// 8.15.1: `9e6 (0.00186 s + 1) / (0.000124 s + 1)`.
pub fn pd(k: f64, tz: f64, tp: f64) -> Result<TransferFunction> {
    check("PD controller", "gain K", k, false)?;
    check("PD controller", "zero time constant", tz, true)?;
    check("PD controller", "roll-off time constant", tp, true)?;
    Ok(TransferFunction::new(vec![k * tz, k], vec![tp, 1.0])?)
}

/// The PD law of 8.15 from stiffness `K` (N/m), damping `C` (N s/m) and pole-zero ratio
/// `alpha`: `K (C/K s + 1) / (C/(alpha K) s + 1)`; its peak phase lead is at
/// `sqrt(alpha) K / C` rad/s.
pub fn pd_stiffness_damping(k: f64, c: f64, alpha: f64) -> Result<TransferFunction> {
    check("PD controller", "stiffness K", k, true)?;
    check("PD controller", "damping C", c, true)?;
    check("PD controller", "pole-zero ratio alpha", alpha, true)?;
    pd(k, c / k, c / (k * alpha))
}

/// The PID of 8.15 in its sum form `T/s + K (tz s + 1) / (tp s + 1)` (time constants in
/// s; the text has `tz = C/K`, `tp = 0.067 C/K`), combined over the common denominator
/// `s (tp s + 1)` exactly.
pub fn pid_sum(t: f64, k: f64, tz: f64, tp: f64) -> Result<TransferFunction> {
    check("PID controller", "integral gain T", t, false)?;
    check("PID controller", "gain K", k, false)?;
    check("PID controller", "zero time constant", tz, true)?;
    check("PID controller", "roll-off time constant", tp, true)?;
    Ok(TransferFunction::new(
        vec![k * tz, k + t * tp, t],
        vec![tp, 1.0, 0.0],
    )?)
}

/// The PID of 8.15 in its printed expanded form
/// `K (a2 s^2 + a1 s + a0) / (b2 s^2 + s)` (the text: `K = 9e6`, `a = [0.00186, 1.0041,
/// 33.3]`, `b2 = 0.000124`). Its coefficients are the rounded ones of [`pid_sum`].
pub fn pid_expanded(k: f64, a2: f64, a1: f64, a0: f64, b2: f64) -> Result<TransferFunction> {
    for (p, v) in [("K", k), ("a2", a2), ("a1", a1), ("a0", a0)] {
        check("PID controller (expanded)", p, v, false)?;
    }
    check("PID controller (expanded)", "b2", b2, true)?;
    Ok(TransferFunction::new(
        vec![k * a2, k * a1, k * a0],
        vec![b2, 1.0, 0.0],
    )?)
}

/// The PID of issue 5 item 6 in series form
/// `K (C/K s + 1)(s + z) / (s (ratio C/K s + 1))`, `z` in rad/s (the zero of the
/// integrator, `T/K` in the sum form only approximately: the sum form's numerator
/// is `K (C/K) s^2 + (K + T ratio C/K) s + T`, which factors exactly only when
/// `T ratio C/K` is neglected beside `K`).
pub fn pid_series(k: f64, c_over_k: f64, z: f64, ratio: f64) -> Result<TransferFunction> {
    check("PID controller (series)", "K", k, false)?;
    check("PID controller (series)", "C/K", c_over_k, true)?;
    check("PID controller (series)", "integrator zero z", z, true)?;
    check("PID controller (series)", "pole ratio", ratio, true)?;
    Ok(TransferFunction::new(
        vec![k * c_over_k, k * (1.0 + c_over_k * z), k * z],
        vec![ratio * c_over_k, 1.0, 0.0],
    )?)
}

/// The parallel PID with filtered derivative `kp + ki/s + kd s / (tau s + 1)`.
pub fn pid(kp: f64, ki: f64, kd: f64, tau: f64) -> Result<TransferFunction> {
    for (p, v) in [("kp", kp), ("ki", ki), ("kd", kd)] {
        check("PID controller", p, v, false)?;
    }
    check("PID controller", "derivative filter tau", tau, true)?;
    // (kp s (tau s + 1) + ki (tau s + 1) + kd s^2) / (s (tau s + 1))
    Ok(TransferFunction::new(
        vec![kp * tau + kd, kp + ki * tau, ki],
        vec![tau, 1.0, 0.0],
    )?)
}

/// A first-order roll-off (low-pass) `1 / (s / (2 pi hz) + 1)`, unit DC gain.
pub fn rolloff(hz: f64) -> Result<TransferFunction> {
    check("roll-off filter", "frequency", hz, true)?;
    Ok(TransferFunction::new(vec![1.0], vec![1.0 / rad(hz), 1.0])?)
}

/// A lead (zero below pole) or lag (zero above pole) network
/// `(s / wz + 1) / (s / wp + 1)`, unit DC gain, frequencies in Hz.
pub fn lead_lag(zero_hz: f64, pole_hz: f64) -> Result<TransferFunction> {
    check("lead/lag filter", "zero frequency", zero_hz, true)?;
    check("lead/lag filter", "pole frequency", pole_hz, true)?;
    Ok(TransferFunction::new(
        vec![1.0 / rad(zero_hz), 1.0],
        vec![1.0 / rad(pole_hz), 1.0],
    )?)
}

/// A notch `(s^2 + 2 zeta_z w s + w^2) / (s^2 + 2 zeta_p w s + w^2)` at `hz` Hz
/// (`zeta_z < zeta_p`; `zeta_z = 0` is a perfect notch).
pub fn notch(hz: f64, zeta_zero: f64, zeta_pole: f64) -> Result<TransferFunction> {
    pole_zero_pair(hz, zeta_zero, hz, zeta_pole)
}

/// The interlacing-repair pair of 8.15.1: complex zeros at `zero_hz` with damping ratio
/// `zero_zeta` and complex poles at `pole_hz` with `pole_zeta`, normalized to unit DC
/// gain: `(wp/wz)^2 (s^2 + 2 zeta_z wz s + wz^2) / (s^2 + 2 zeta_p wp s + wp^2)`.
///
/// The text's printed `H_ir` has the same leading and constant coefficients but middle
/// coefficients `zeta w` instead of `2 zeta w` (the damping ratios actually realized
/// are half the stated ones); see the pinned-beam fixture for the printed version.
pub fn pole_zero_pair(
    zero_hz: f64,
    zero_zeta: f64,
    pole_hz: f64,
    pole_zeta: f64,
) -> Result<TransferFunction> {
    let element = "pole/zero pair";
    check(element, "zero frequency", zero_hz, true)?;
    check(element, "pole frequency", pole_hz, true)?;
    check(element, "zero damping ratio", zero_zeta, false)?;
    check(element, "pole damping ratio", pole_zeta, true)?;
    let (wz, wp) = (rad(zero_hz), rad(pole_hz));
    let g = (wp / wz).powi(2);
    Ok(TransferFunction::new(
        vec![g, g * 2.0 * zero_zeta * wz, g * wz * wz],
        vec![1.0, 2.0 * pole_zeta * wp, wp * wp],
    )?)
}

/// The `order`-th order Pade approximation of the delay `exp(-tau s)` (order 1..=10;
/// tau >= 0, tau = 0 gives 1). Coefficients
/// `c_k = (2n - k)! n! / ((2n)! k! (n - k)!)`, numerator `sum c_k (-tau s)^k`, denominator
/// `sum c_k (tau s)^k`.
pub fn pade_delay(tau: f64, order: usize) -> Result<TransferFunction> {
    check("Pade delay", "delay tau", tau, false)?;
    if tau < 0.0 {
        return Err(RotorError::InvalidProperty {
            element: "Pade delay".into(),
            property: "delay tau",
            value: tau,
            valid: ">= 0 s",
        });
    }
    if !(1..=10).contains(&order) {
        return Err(RotorError::InvalidOption {
            option: "Pade order",
            value: order as f64,
            valid: "1..=10".into(),
        });
    }
    if tau == 0.0 {
        return Ok(TransferFunction::new(vec![1.0], vec![1.0])?);
    }
    let n = order;
    // c_0 = 1, c_{k+1} = c_k (n - k) / ((2n - k)(k + 1))
    let mut c = vec![1.0_f64];
    for k in 0..n {
        let next = c[k] * (n - k) as f64 / (((2 * n - k) * (k + 1)) as f64);
        c.push(next);
    }
    // descending powers: index n - k holds s^k
    let mut num = vec![0.0; n + 1];
    let mut den = vec![0.0; n + 1];
    for k in 0..=n {
        let tk = tau.powi(k as i32) * c[k];
        den[n - k] = tk;
        num[n - k] = if k % 2 == 0 { tk } else { -tk };
    }
    Ok(TransferFunction::new(num, den)?)
}

/// A digital controller: a continuous design `H(s)` (as series factors), its sampling,
/// the discretization method and the computation delay.
#[derive(Debug, Clone, PartialEq)]
pub struct DigitalController {
    /// The continuous design, as factors multiplied in series.
    pub design: Vec<TransferFunction>,
    /// Sample interval, s.
    pub ts: f64,
    /// Discretization method (Tustin or ZOH of `ambkit_lti::discretize`).
    pub method: DiscretizationMethod,
    /// Computation delay in samples (`z^-k`).
    pub delay_samples: usize,
    /// Add the half-sample delay of the output zero-order hold in continuous analyses.
    pub hold_delay: bool,
    /// Order of the Pade approximation of the delay in continuous analyses.
    pub pade_order: usize,
}

impl DigitalController {
    /// The total delay used in continuous analyses: `k ts (+ ts / 2 with the hold)`.
    pub fn delay(&self) -> f64 {
        self.delay_samples as f64 * self.ts + if self.hold_delay { 0.5 * self.ts } else { 0.0 }
    }

    /// The sampled controller (without the `z^-k` computation delay, which is a pure
    /// shift of `delay_samples` samples of the output). Errors on a bad sample time.
    pub fn discretize(&self) -> Result<Discretization> {
        let ss = factors_state_space(&self.design)?;
        Ok(discretize(&ss, self.ts, self.method)?)
    }

    /// The continuous model for closed-loop analysis: `H(s)` in series with the Pade
    /// approximation of [`DigitalController::delay`].
    pub fn continuous_model(&self) -> Result<StateSpace> {
        check("digital controller", "sample interval", self.ts, true)?;
        let mut factors = self.design.clone();
        if self.delay() > 0.0 {
            factors.push(pade_delay(self.delay(), self.pade_order)?);
        }
        factors_state_space(&factors)
    }
}

/// The series connection of transfer-function factors as one SISO state space (each
/// factor realized separately, which keeps the realization well conditioned).
pub fn factors_state_space(factors: &[TransferFunction]) -> Result<StateSpace> {
    let mut iter = factors.iter();
    let first = iter.next().ok_or_else(|| RotorError::InvalidOption {
        option: "controller factors",
        value: 0.0,
        valid: "at least one transfer function".into(),
    })?;
    let mut ss = first.to_state_space()?;
    for f in iter {
        ss = series(&ss, &f.to_state_space()?)?;
    }
    Ok(ss)
}

/// The control law of an axis controller.
#[derive(Debug, Clone, PartialEq)]
pub enum ControlLaw {
    /// Transfer-function factors in series, `H = prod H_k`.
    Factors(Vec<TransferFunction>),
    /// A SISO continuous state space `H`.
    StateSpace(Box<StateSpace>),
    /// A digital controller, analysed through its continuous model with Pade delay.
    Digital(DigitalController),
}

impl ControlLaw {
    /// The law `H` as a SISO continuous state space.
    pub fn state_space(&self) -> Result<StateSpace> {
        match self {
            Self::Factors(f) => factors_state_space(f),
            Self::StateSpace(ss) => Ok((**ss).clone()),
            Self::Digital(d) => d.continuous_model(),
        }
    }
}

/// A local (SISO) controller of one AMB axis: from the sensor axis named `input`
/// (e.g. `S1.x`) to the actuator axis named `output` (e.g. `A1.x`).
#[derive(Debug, Clone, PartialEq)]
pub struct AxisController {
    /// The controller name; its block has input `<name>.in` and output `<name>.out`.
    pub name: String,
    /// The sensor axis signal it reads.
    pub input: String,
    /// The actuator axis it drives.
    pub output: String,
    /// The law `H(s)`; the block computes `c = -H v`.
    pub law: ControlLaw,
}

impl AxisController {
    /// A controller from transfer-function factors.
    pub fn new(name: &str, input: &str, output: &str, factors: Vec<TransferFunction>) -> Self {
        Self {
            name: name.to_string(),
            input: input.to_string(),
            output: output.to_string(),
            law: ControlLaw::Factors(factors),
        }
    }

    /// The named block `c = -H v`: input `<name>.in`, output `<name>.out`.
    /// Errors: a law that is not SISO, continuous and proper.
    pub fn block(&self) -> Result<StateSpace> {
        let element = format!("controller {:?}", self.name);
        let h = self.law.state_space().map_err(|e| match e {
            // Too large to build is a size, not a defect of the law: kept typed.
            RotorError::Lti(ambkit_lti::LtiError::TooLarge { .. }) => e,
            e => RotorError::Component {
                element: element.clone(),
                problem: e.to_string(),
            },
        })?;
        if !h.is_siso() || h.timebase() != Timebase::Continuous {
            return Err(RotorError::Component {
                element,
                problem: format!(
                    "the law must be a continuous SISO system, got {} inputs, {} outputs, timebase {}",
                    h.inputs(),
                    h.outputs(),
                    h.timebase()
                ),
            });
        }
        let n = h.states();
        let (a, b, c, d, _, _) = h.into_parts();
        let names = SignalNames {
            inputs: vec![format!("{}.in", self.name)],
            outputs: vec![format!("{}.out", self.name)],
            states: (0..n).map(|k| format!("{}.state{k}", self.name)).collect(),
        };
        Ok(StateSpace::with_names(
            a,
            b,
            -c,
            -d,
            names,
            Timebase::Continuous,
        )?)
    }
}
