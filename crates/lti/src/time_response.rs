//! Time responses: step, impulse and arbitrary sampled input.
//!
//! Continuous systems are stepped through their exact zero-order-hold
//! discretization ([`crate::discretize`]), so step responses are exact at the
//! sample instants and sampled inputs are treated as held constant over each
//! sample. Discrete systems are stepped as `x[k+1] = A x[k] + B u[k]`,
//! `y[k] = C x[k] + D u[k]`.
//!
//! The stepping loop allocates nothing: all result vectors are sized up front and
//! the state lives in two reused buffers, so a run costs
//! `N (n^2 + n m + p n + p m)` multiply-adds for N samples.

use faer::Mat;

use crate::discretize::{DiscretizationMethod, discretize};
use crate::eigen::eigenvalues;
use crate::error::{LtiError, Result};
use crate::state_space::{StateSpace, Timebase};

/// Number of slowest time constants the default step horizon covers.
pub const DEFAULT_TIME_CONSTANTS: f64 = 7.0;
/// Default number of samples when the dynamics are not faster than the horizon needs.
pub const DEFAULT_SAMPLES: usize = 1001;
/// Upper limit on the automatically chosen number of samples.
pub const MAX_AUTO_SAMPLES: usize = 100_001;

/// A simulated response on a uniform time grid.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TimeResponse {
    /// Sample instants `t_k = k ts`, s.
    pub time: Vec<f64>,
    /// `outputs[i][k]` is output `i` at `time[k]`.
    pub outputs: Vec<Vec<f64>>,
    /// `states[j][k]` is state `j` at `time[k]`, when requested.
    pub states: Option<Vec<Vec<f64>>>,
}

/// Horizon and grid of a step or impulse response.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ResponseOptions {
    /// Length of the response, s; `None` for [`default_duration`].
    pub duration: Option<f64>,
    /// Number of samples including `t = 0` (at least 2); `None` to choose from the
    /// fastest pole (continuous) or the sample time (discrete).
    pub samples: Option<usize>,
    /// Also record the state trajectory.
    pub keep_states: bool,
}

/// Initial state and recording options of [`lsim`] and [`simulate`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimulationOptions {
    /// Initial state (n entries); `None` for zero.
    pub initial_state: Option<Vec<f64>>,
    /// Also record the state trajectory.
    pub keep_states: bool,
}

/// The response to a unit step on input `input`, applied at `t = 0` from rest.
///
/// Exact at the sample instants for continuous systems (zero-order hold of a
/// constant is the constant). Errors on an input index out of range or an
/// invalid duration or sample count.
pub fn step(sys: &StateSpace, input: usize, options: &ResponseOptions) -> Result<TimeResponse> {
    check_input(sys, input)?;
    let grid = Grid::new(sys, options)?;
    let stepper = Stepper::new(sys, grid.ts)?;
    let x0 = vec![0.0; sys.states()];
    finite(stepper.run(grid.samples, &x0, options.keep_states, |_, u| {
        u.fill(0.0);
        u[input] = 1.0;
    }))
}

/// The impulse response on input `input`.
///
/// Continuous: the response to a Dirac impulse, `y(t) = C e^(A t) B` for `t >= 0`
/// (the Dirac part `D delta(t)` is left out). Discrete: the response to a unit
/// pulse `u[0] = 1`, so `y[0] = D` and `y[k] = C A^(k-1) B`.
pub fn impulse(sys: &StateSpace, input: usize, options: &ResponseOptions) -> Result<TimeResponse> {
    check_input(sys, input)?;
    let grid = Grid::new(sys, options)?;
    let stepper = Stepper::new(sys, grid.ts)?;
    match sys.timebase() {
        Timebase::Continuous => {
            // A Dirac impulse through B sets x(0+) = B e_input; afterwards u = 0.
            let x0: Vec<f64> = (0..sys.states()).map(|i| sys.b()[(i, input)]).collect();
            finite(stepper.run(grid.samples, &x0, options.keep_states, |_, u| u.fill(0.0)))
        }
        Timebase::Discrete { .. } => {
            let x0 = vec![0.0; sys.states()];
            finite(stepper.run(grid.samples, &x0, options.keep_states, |k, u| {
                u.fill(0.0);
                if k == 0 {
                    u[input] = 1.0;
                }
            }))
        }
    }
}

/// The response of a continuous system to sampled inputs held over each sample
/// interval `ts`: `u[j][k]` is input `j` on `[k ts, (k+1) ts)`.
///
/// Errors if `sys` is discrete (use [`simulate`]), if `u` does not have one
/// equally long, non-empty row per input, or if the initial state has the wrong length.
pub fn lsim(
    sys: &StateSpace,
    ts: f64,
    u: &[Vec<f64>],
    options: &SimulationOptions,
) -> Result<TimeResponse> {
    if sys.timebase() != Timebase::Continuous {
        return Err(LtiError::Invalid(format!(
            "lsim simulates continuous systems; this one is {} (use simulate)",
            sys.timebase()
        )));
    }
    run_sampled(sys, ts, u, options)
}

/// Simulates a discrete system `x[k+1] = A x[k] + B u[k]`, `y[k] = C x[k] + D u[k]`
/// for the inputs `u[j][k]`.
///
/// Errors if `sys` is continuous (use [`lsim`]) or the inputs or initial state do not fit.
pub fn simulate(
    sys: &StateSpace,
    u: &[Vec<f64>],
    options: &SimulationOptions,
) -> Result<TimeResponse> {
    let Timebase::Discrete { sample_time } = sys.timebase() else {
        return Err(LtiError::Invalid(
            "simulate steps discrete systems; this one is continuous (use lsim)".into(),
        ));
    };
    run_sampled(sys, sample_time, u, options)
}

/// The default response length: [`DEFAULT_TIME_CONSTANTS`] times the slowest
/// stable time constant `1 / |Re s|` (discrete poles map through `s = ln(z) / ts`).
///
/// Without stable poles it uses the slowest nonzero pole magnitude `1 / |s|`, and
/// 1 s (continuous) or 100 samples (discrete) when every pole is at the origin.
pub fn default_duration(sys: &StateSpace) -> Result<f64> {
    let poles = continuous_poles(sys)?;
    let slowest_stable = poles
        .iter()
        .filter(|s| s.re < 0.0)
        .map(|s| -s.re)
        .fold(f64::INFINITY, f64::min);
    let slowest_any = poles
        .iter()
        .map(|s| s.norm())
        .filter(|r| *r > 0.0)
        .fold(f64::INFINITY, f64::min);
    let rate = if slowest_stable.is_finite() {
        slowest_stable
    } else {
        slowest_any
    };
    let duration = if rate.is_finite() {
        DEFAULT_TIME_CONSTANTS / rate
    } else {
        match sys.timebase() {
            Timebase::Continuous => 1.0,
            Timebase::Discrete { sample_time } => 100.0 * sample_time,
        }
    };
    if !(duration.is_finite() && duration > 0.0) {
        return Err(LtiError::Invalid(format!(
            "no usable default horizon (slowest pole rate {rate:e} 1/s); give a duration"
        )));
    }
    Ok(duration)
}

/// Poles as continuous rates; discrete poles `z` map to `ln(z) / ts`.
fn continuous_poles(sys: &StateSpace) -> Result<Vec<num_complex::Complex64>> {
    let eig = eigenvalues(sys.a())?;
    Ok(match sys.timebase() {
        Timebase::Continuous => eig,
        Timebase::Discrete { sample_time } => eig
            .into_iter()
            .filter(|z| z.norm() > 0.0)
            .map(|z| z.ln() / sample_time)
            .collect(),
    })
}

fn check_input(sys: &StateSpace, input: usize) -> Result<()> {
    if input >= sys.inputs() {
        return Err(LtiError::Invalid(format!(
            "input {input} does not exist; the system has {} inputs (0..{})",
            sys.inputs(),
            sys.inputs()
        )));
    }
    Ok(())
}

/// The uniform grid of a step or impulse response.
struct Grid {
    ts: f64,
    samples: usize,
}

impl Grid {
    fn new(sys: &StateSpace, options: &ResponseOptions) -> Result<Self> {
        let duration = match options.duration {
            Some(d) if d.is_finite() && d > 0.0 => d,
            Some(d) => {
                return Err(LtiError::OutOfRange {
                    name: "duration",
                    value: d,
                    valid: "a finite positive number of seconds".into(),
                });
            }
            None => default_duration(sys)?,
        };
        if let Some(s) = options.samples {
            if s < 2 {
                return Err(LtiError::OutOfRange {
                    name: "samples",
                    value: s as f64,
                    valid: "at least 2 (t = 0 and t = duration)".into(),
                });
            }
        }
        // The stored outputs (and states) of every sample, checked before anything
        // is allocated: a duration of 1e308 s must not ask for 1e308 samples.
        let check = |samples: f64| -> Result<()> {
            let per =
                sys.outputs() + sys.inputs() + if options.keep_states { sys.states() } else { 0 };
            let bytes = samples * (per.max(1) * std::mem::size_of::<f64>()) as f64;
            crate::memory::check_memory(
                format!("a time response of {samples:e} samples"),
                if bytes.is_finite() && bytes < u64::MAX as f64 {
                    bytes as u64
                } else {
                    u64::MAX
                },
            )
        };
        match sys.timebase() {
            Timebase::Discrete { sample_time } => {
                // The grid is the system's own; the duration only sets how many samples.
                let wanted = match options.samples {
                    Some(s) => s as f64,
                    None => (duration / sample_time).floor() + 1.0,
                };
                check(wanted)?;
                Ok(Self {
                    ts: sample_time,
                    samples: (wanted as usize).max(2),
                })
            }
            Timebase::Continuous => {
                let samples = match options.samples {
                    Some(s) => s,
                    None => {
                        // About four samples per 1/|s| of the fastest pole.
                        let fastest = eigenvalues(sys.a())?
                            .iter()
                            .map(|s| s.norm())
                            .fold(0.0, f64::max);
                        let wanted = (4.0 * duration * fastest).ceil() + 1.0;
                        let wanted = if wanted.is_finite() {
                            wanted
                        } else {
                            MAX_AUTO_SAMPLES as f64
                        };
                        (wanted as usize).clamp(DEFAULT_SAMPLES, MAX_AUTO_SAMPLES)
                    }
                };
                check(samples as f64)?;
                Ok(Self {
                    ts: duration / (samples - 1) as f64,
                    samples,
                })
            }
        }
    }
}

/// The discrete matrices of a run, row-major so every row product is contiguous.
struct Stepper {
    n: usize,
    m: usize,
    p: usize,
    ts: f64,
    phi: Vec<f64>,
    gamma: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
}

impl Stepper {
    /// Continuous systems are discretized by exact zero-order hold at `ts`;
    /// discrete ones are used as they are.
    fn new(sys: &StateSpace, ts: f64) -> Result<Self> {
        let (phi, gamma) = match sys.timebase() {
            Timebase::Continuous => {
                let disc = discretize(sys, ts, DiscretizationMethod::ZeroOrderHold)?;
                (disc.phi, disc.gamma)
            }
            Timebase::Discrete { .. } => (sys.a().clone(), sys.b().clone()),
        };
        Ok(Self {
            n: sys.states(),
            m: sys.inputs(),
            p: sys.outputs(),
            ts,
            phi: row_major(&phi),
            gamma: row_major(&gamma),
            c: row_major(sys.c()),
            d: row_major(sys.d()),
        })
    }

    /// Runs `samples` steps from `x0`; `input(k, u)` writes the input at sample k.
    fn run(
        &self,
        samples: usize,
        x0: &[f64],
        keep_states: bool,
        mut input: impl FnMut(usize, &mut [f64]),
    ) -> TimeResponse {
        let (n, m, p) = (self.n, self.m, self.p);
        let time: Vec<f64> = (0..samples).map(|k| k as f64 * self.ts).collect();
        let mut outputs = vec![vec![0.0; samples]; p];
        let mut states = keep_states.then(|| vec![vec![0.0; samples]; n]);
        let mut x = x0.to_vec();
        let mut x_next = vec![0.0; n];
        let mut u = vec![0.0; m];
        for k in 0..samples {
            input(k, &mut u);
            for (i, out) in outputs.iter_mut().enumerate() {
                out[k] =
                    dot(&self.c[i * n..(i + 1) * n], &x) + dot(&self.d[i * m..(i + 1) * m], &u);
            }
            if let Some(st) = states.as_mut() {
                for (row, &xi) in st.iter_mut().zip(&x) {
                    row[k] = xi;
                }
            }
            if k + 1 < samples {
                for (i, xn) in x_next.iter_mut().enumerate() {
                    *xn = dot(&self.phi[i * n..(i + 1) * n], &x)
                        + dot(&self.gamma[i * m..(i + 1) * m], &u);
                }
                std::mem::swap(&mut x, &mut x_next);
            }
        }
        TimeResponse {
            time,
            outputs,
            states,
        }
    }
}

/// Shared body of [`lsim`] and [`simulate`]: checks the inputs and runs.
fn run_sampled(
    sys: &StateSpace,
    ts: f64,
    u: &[Vec<f64>],
    options: &SimulationOptions,
) -> Result<TimeResponse> {
    let m = sys.inputs();
    if u.len() != m {
        return Err(LtiError::Invalid(format!(
            "{} input rows given for a system with {m} inputs",
            u.len()
        )));
    }
    // A system without inputs still needs a length: take it from the initial-state run of 1 sample.
    let samples = u.first().map_or(1, Vec::len);
    if let Some((j, row)) = u.iter().enumerate().find(|(_, r)| r.len() != samples) {
        return Err(LtiError::Invalid(format!(
            "input row {j} has {} samples, row 0 has {samples}",
            row.len()
        )));
    }
    if samples == 0 {
        return Err(LtiError::Invalid("no input samples given".into()));
    }
    if let Some((j, k)) = u
        .iter()
        .enumerate()
        .find_map(|(j, r)| r.iter().position(|v| !v.is_finite()).map(|k| (j, k)))
    {
        return Err(LtiError::NonFinite {
            name: "input samples",
            row: j,
            col: k,
            value: u[j][k],
        });
    }
    let n = sys.states();
    let x0 = match &options.initial_state {
        Some(x0) if x0.len() == n => x0.clone(),
        Some(x0) => {
            return Err(LtiError::Invalid(format!(
                "initial state has {} entries, the system has {n} states",
                x0.len()
            )));
        }
        None => vec![0.0; n],
    };
    let stepper = Stepper::new(sys, ts)?;
    finite(stepper.run(samples, &x0, options.keep_states, |k, buf| {
        for (b, row) in buf.iter_mut().zip(u) {
            *b = row[k];
        }
    }))
}

/// `response`, or an error when an output overflowed the floating-point range (an
/// unstable model simulated long enough grows past 1e308): the instant is named so
/// that a shorter horizon can be chosen; never an inf or NaN sample.
fn finite(response: TimeResponse) -> Result<TimeResponse> {
    let first = response
        .outputs
        .iter()
        .filter_map(|row| row.iter().position(|v| !v.is_finite()))
        .min();
    match first {
        None => Ok(response),
        Some(k) => Err(LtiError::Invalid(format!(
            "the response overflows the floating-point range at t = {:.6e} s (an unstable \
             pole grows without bound): simulate for less than that",
            response.time[k]
        ))),
    }
}

fn row_major(m: &Mat<f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
        .collect()
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn first_order(a: f64, b: f64) -> StateSpace {
        // a / (s + b)
        StateSpace::new(
            Mat::from_fn(1, 1, |_, _| -b),
            Mat::from_fn(1, 1, |_, _| 1.0),
            Mat::from_fn(1, 1, |_, _| a),
            Mat::zeros(1, 1),
        )
        .unwrap()
    }

    #[test]
    fn default_horizon_is_seven_slowest_time_constants() {
        let sys = first_order(1.0, 4.0);
        assert!((default_duration(&sys).unwrap() - 7.0 / 4.0).abs() < 1e-15);
        let integrator = first_order(1.0, 0.0);
        assert_eq!(default_duration(&integrator).unwrap(), 1.0);
    }

    #[test]
    fn input_errors_are_reported() {
        let sys = first_order(1.0, 1.0);
        assert!(step(&sys, 1, &ResponseOptions::default()).is_err());
        let bad = ResponseOptions {
            duration: Some(-1.0),
            ..Default::default()
        };
        assert!(step(&sys, 0, &bad).is_err());
        let few = ResponseOptions {
            samples: Some(1),
            ..Default::default()
        };
        assert!(step(&sys, 0, &few).is_err());
        assert!(
            lsim(
                &sys,
                0.1,
                &[vec![1.0], vec![2.0]],
                &SimulationOptions::default()
            )
            .is_err()
        );
        assert!(lsim(&sys, 0.1, &[vec![f64::NAN]], &SimulationOptions::default()).is_err());
        assert!(simulate(&sys, &[vec![1.0]], &SimulationOptions::default()).is_err());
        let x0 = SimulationOptions {
            initial_state: Some(vec![1.0, 2.0]),
            keep_states: false,
        };
        assert!(lsim(&sys, 0.1, &[vec![1.0]], &x0).is_err());
    }
}
