//! Discretization of continuous systems: the Tustin forms of spec 7.22, the exact
//! bilinear transform, and the zero-order hold.
//!
//! Every method returns a [`Discretization`]: the difference equation
//! `x(t + tau) = Phi x(t) + V (...)`, `y = C x + D u`, in the spec's own symbols,
//! plus [`Discretization::to_state_space`] for a discrete [`StateSpace`] that
//! realizes it exactly. With `M = I - 0.5 h A` and `h = tau` (or `h = 2 / k`,
//! `k = w / tan(w tau / 2)` when prewarped at `w`):
//!
//! | method | `Phi` | `V` | output |
//! |---|---|---|---|
//! | [`Tustin`](DiscretizationMethod::Tustin) (spec 7.22, common form) | `M^-1 (I + 0.5 h A)` | `h M^-1 B` | `C x + D u` |
//! | [`TustinDelayedInput`](DiscretizationMethod::TustinDelayedInput) | same | `0.5 h M^-1 B`, applied to `u(t) + u(t - tau)` | `C x + D u` |
//! | [`Bilinear`](DiscretizationMethod::Bilinear) | same | `h M^-1 B` | `C M^-1 x + (D + 0.5 C V) u` |
//! | [`ZeroOrderHold`](DiscretizationMethod::ZeroOrderHold) | `e^(A tau)` | `int_0^tau e^(A s) ds B` | `C x + D u` |
//!
//! Only `Bilinear` satisfies `H_d(z) = H_c((2/h)(z-1)/(z+1))` exactly; the
//! delayed-input form equals `z^-1` times it, and the common form is the spec's
//! cheap causal approximation. All share the pole map `z = (1 + s h/2) / (1 - s h/2)`.

use faer::Mat;

use crate::balance::{Balancing, balance};
use crate::error::{LtiError, Result};
use crate::expm::expm;
use crate::linalg::{identity, solve};
use crate::names::SignalNames;
use crate::state_space::{StateSpace, Timebase, check_finite};

/// How a continuous system is turned into a difference equation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum DiscretizationMethod {
    /// The "most commonly used" form of spec 7.22: `x(t+tau) = Phi x(t) + V u(t)`,
    /// `Phi = (I - 0.5 tau A)^-1 (I + 0.5 tau A)`, `V = tau (I - 0.5 tau A)^-1 B`.
    Tustin {
        /// Frequency (rad/s) at which the map is made exact, replacing `2/tau` by
        /// `w / tan(w tau / 2)`; `None` for the plain transform.
        prewarp: Option<f64>,
    },
    /// The first form of spec 7.22, with the input delayed by one sample:
    /// `x(t+tau) = Phi x(t) + V (u(t) + u(t - tau))`, `V = 0.5 tau (I - 0.5 tau A)^-1 B`.
    TustinDelayedInput {
        /// Prewarping frequency (rad/s), as for [`DiscretizationMethod::Tustin`].
        prewarp: Option<f64>,
    },
    /// The exact bilinear transform `H_d(z) = H_c((2/tau)(z-1)/(z+1))`
    /// (the generalized bilinear transform with alpha = 1/2).
    Bilinear {
        /// Prewarping frequency (rad/s), as for [`DiscretizationMethod::Tustin`].
        prewarp: Option<f64>,
    },
    /// Exact discretization for inputs held constant over each sample.
    ZeroOrderHold,
}

impl DiscretizationMethod {
    /// The common Tustin form of spec 7.22 without prewarping.
    pub const TUSTIN: Self = Self::Tustin { prewarp: None };
    /// The delayed-input Tustin form of spec 7.22 without prewarping.
    pub const TUSTIN_DELAYED_INPUT: Self = Self::TustinDelayedInput { prewarp: None };
    /// The exact bilinear transform without prewarping.
    pub const BILINEAR: Self = Self::Bilinear { prewarp: None };

    fn prewarp(&self) -> Option<f64> {
        match *self {
            Self::Tustin { prewarp }
            | Self::TustinDelayedInput { prewarp }
            | Self::Bilinear { prewarp } => prewarp,
            Self::ZeroOrderHold => None,
        }
    }
}

/// A discretized system: `x(t + tau) = Phi x(t) + V (input term)`, `y = C x + D u`.
///
/// The input term is `u(t)` for every method except
/// [`DiscretizationMethod::TustinDelayedInput`], where it is `u(t) + u(t - tau)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Discretization {
    /// State transition matrix `Phi` (n x n).
    pub phi: Mat<f64>,
    /// Input matrix `V` of the spec (`Gamma` in ZOH texts), n x m.
    pub gamma: Mat<f64>,
    /// Output matrix (p x n); `C M^-1` for the exact bilinear transform, else `C`.
    pub c: Mat<f64>,
    /// Feedthrough (p x m); `D + 0.5 C V` for the exact bilinear transform, else `D`.
    pub d: Mat<f64>,
    /// Sample interval `tau`, s.
    pub ts: f64,
    /// The method that produced it.
    pub method: DiscretizationMethod,
    /// Signal names, carried over from the continuous system.
    pub names: SignalNames,
}

/// Discretizes a continuous-time system with sample interval `ts` (seconds).
///
/// Errors if `ts` is not finite and positive, if `sys` is already discrete, if a
/// prewarping frequency is not in `(0, pi / ts)`, or (Tustin forms) if
/// `I - 0.5 h A` is singular, i.e. `A` has an eigenvalue at `2 / h`.
///
/// Cost: one n x n LU solve (Tustin forms), or one exponential of an
/// (n+m) x (n+m) matrix (zero-order hold).
pub fn discretize(
    sys: &StateSpace,
    ts: f64,
    method: DiscretizationMethod,
) -> Result<Discretization> {
    if !(ts.is_finite() && ts > 0.0) {
        return Err(LtiError::OutOfRange {
            name: "sample time",
            value: ts,
            valid: "a finite positive number of seconds".into(),
        });
    }
    if sys.timebase() != Timebase::Continuous {
        return Err(LtiError::Invalid(format!(
            "discretize needs a continuous-time system, got one on timebase {}",
            sys.timebase()
        )));
    }
    let (phi, gamma, c, d) = match method {
        DiscretizationMethod::ZeroOrderHold => {
            let (phi, gamma) = zoh_matrices(sys.a(), sys.b(), ts)?;
            (phi, gamma, sys.c().clone(), sys.d().clone())
        }
        _ => {
            let h = bilinear_step(ts, method.prewarp())?;
            let (phi, m_inv_b) = tustin_core(sys, h)?;
            match method {
                DiscretizationMethod::TustinDelayedInput { .. } => (
                    phi,
                    scaled(&m_inv_b, 0.5 * h),
                    sys.c().clone(),
                    sys.d().clone(),
                ),
                DiscretizationMethod::Bilinear { .. } => {
                    let gamma = scaled(&m_inv_b, h);
                    let d = sys.d() + scaled(&(sys.c() * &gamma), 0.5);
                    // Phi = M^-1 (2I - M) = 2 M^-1 - I, so C M^-1 = C (Phi + I) / 2 without a second solve.
                    let c = scaled(&(sys.c() * (&phi + identity(phi.nrows()))), 0.5);
                    (phi, gamma, c, d)
                }
                _ => (phi, scaled(&m_inv_b, h), sys.c().clone(), sys.d().clone()),
            }
        }
    };
    // Finite inputs can still overflow (entries near 1e308, an extreme sample time):
    // an error naming the matrix, never an infinite or NaN entry in the result.
    check_finite("Phi (overflowed)", &phi)?;
    check_finite("Gamma (overflowed)", &gamma)?;
    check_finite("the discrete C (overflowed)", &c)?;
    check_finite("the discrete D (overflowed)", &d)?;
    Ok(Discretization {
        phi,
        gamma,
        c,
        d,
        ts,
        method,
        names: sys.names().clone(),
    })
}

/// Errors unless the prewarp frequency `w` (rad/s) lies strictly between 0 and
/// the Nyquist frequency `pi / ts`, where `tan(w ts / 2)` is finite and positive.
pub(crate) fn check_prewarp(w: f64, ts: f64) -> Result<()> {
    let nyquist = std::f64::consts::PI / ts;
    if !(w.is_finite() && w > 0.0 && w < nyquist) {
        return Err(LtiError::OutOfRange {
            name: "prewarp frequency",
            value: w,
            valid: format!("0 < w < pi / tau = {nyquist:.6e} rad/s (below Nyquist)"),
        });
    }
    Ok(())
}

/// The step `h` that replaces `tau` in the bilinear formulas: `tau` itself, or
/// `2 tan(w tau / 2) / w` so that `s = j w` maps exactly onto `z = e^(j w tau)`.
fn bilinear_step(ts: f64, prewarp: Option<f64>) -> Result<f64> {
    let Some(w) = prewarp else { return Ok(ts) };
    check_prewarp(w, ts)?;
    Ok(2.0 * (0.5 * w * ts).tan() / w)
}

/// `(Phi, M^-1 B)` with `M = I - 0.5 h A`.
fn tustin_core(sys: &StateSpace, h: f64) -> Result<(Mat<f64>, Mat<f64>)> {
    let a = sys.a();
    let n = a.nrows();
    let eye = identity(n);
    let m = &eye - scaled(a, 0.5 * h);
    let p = &eye + scaled(a, 0.5 * h);
    let what = "I - 0.5 tau A (A has an eigenvalue at 2 / tau)";
    let phi = solve(&m, &p, what)?;
    let m_inv_b = solve(&m, sys.b(), what)?;
    Ok((phi, m_inv_b))
}

/// `(e^(A tau), int_0^tau e^(A s) ds B)` from one exponential of `[[A, B], [0, 0]] tau`.
fn zoh_matrices(a: &Mat<f64>, b: &Mat<f64>, ts: f64) -> Result<(Mat<f64>, Mat<f64>)> {
    let (n, m) = (a.nrows(), b.ncols());
    let big = Mat::from_fn(n + m, n + m, |i, j| {
        if i >= n {
            0.0
        } else if j < n {
            a[(i, j)] * ts
        } else {
            b[(i, j - n)] * ts
        }
    });
    let e = expm(&big)?;
    let phi = e.as_ref().submatrix(0, 0, n, n).to_owned();
    let gamma = e.as_ref().submatrix(0, n, n, m).to_owned();
    Ok((phi, gamma))
}

fn scaled(m: &Mat<f64>, k: f64) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| k * m[(i, j)])
}

impl Discretization {
    /// Number of states n of the difference equation (without the delayed input).
    pub fn states(&self) -> usize {
        self.phi.nrows()
    }

    /// A discrete-time [`StateSpace`] `x[k+1] = A x[k] + B u[k]`, `y = C x + D u`
    /// with the same input-output behaviour.
    ///
    /// For [`DiscretizationMethod::TustinDelayedInput`] the state is augmented with
    /// the previous input `u(t - tau)` (m extra states named `<input>_delayed`):
    /// `A = [[Phi, V], [0, 0]]`, `B = [V; I]`, `C = [C, 0]`.
    pub fn to_state_space(&self) -> Result<StateSpace> {
        let timebase = Timebase::Discrete {
            sample_time: self.ts,
        };
        if !matches!(self.method, DiscretizationMethod::TustinDelayedInput { .. }) {
            return StateSpace::with_names(
                self.phi.clone(),
                self.gamma.clone(),
                self.c.clone(),
                self.d.clone(),
                self.names.clone(),
                timebase,
            );
        }
        let (n, m, p) = (self.phi.nrows(), self.gamma.ncols(), self.c.nrows());
        let a = Mat::from_fn(n + m, n + m, |i, j| match (i < n, j < n) {
            (true, true) => self.phi[(i, j)],
            (true, false) => self.gamma[(i, j - n)],
            _ => 0.0,
        });
        let b = Mat::from_fn(n + m, m, |i, j| {
            if i < n {
                self.gamma[(i, j)]
            } else if i - n == j {
                1.0
            } else {
                0.0
            }
        });
        let c = Mat::from_fn(p, n + m, |i, j| if j < n { self.c[(i, j)] } else { 0.0 });
        let mut names = self.names.clone();
        names
            .states
            .extend(self.names.inputs.iter().map(|u| format!("{u}_delayed")));
        StateSpace::with_names(a, b, c, self.d.clone(), names, timebase)
    }

    /// The same difference equation in the coordinates `w = T x` of spec 7.22:
    /// `(T Phi T^-1, T V, C T^-1)`, given `T` and its inverse (D is unchanged).
    ///
    /// Errors if either matrix is not n x n.
    pub fn transformed(&self, t: &Mat<f64>, t_inv: &Mat<f64>) -> Result<Self> {
        let n = self.states();
        for (name, m) in [("T", t), ("T^-1", t_inv)] {
            if m.nrows() != n || m.ncols() != n {
                return Err(LtiError::Dimension {
                    name,
                    rows: m.nrows(),
                    cols: m.ncols(),
                    expected: format!("{n}x{n} (one row and column per state)"),
                });
            }
        }
        Ok(Self {
            phi: t * &self.phi * t_inv,
            gamma: t * &self.gamma,
            c: &self.c * t_inv,
            ..self.clone()
        })
    }

    /// The Parlett-Reinsch balanced form of spec 7.22: `T = D^-1` from
    /// [`crate::balance::balance`] of `Phi`, returned with the balancing used.
    pub fn balanced(&self) -> Result<(Self, Balancing)> {
        let bal = balance(&self.phi);
        let (t, t_inv) = bal.transform();
        Ok((self.transformed(&t, &t_inv)?, bal))
    }
}

/// Rescales the states, `w_i = scale_i x_i` (spec 7.22.1 uses `x0_hat = 14.142 x0`):
/// the diagonal case of [`Discretization::transformed`].
///
/// Errors if the number of scales differs from the number of states or a scale
/// is zero or not finite.
pub fn rescale_states(disc: &Discretization, scale: &[f64]) -> Result<Discretization> {
    let n = disc.states();
    if scale.len() != n {
        return Err(LtiError::Invalid(format!(
            "{} state scales given for {n} states",
            scale.len()
        )));
    }
    if let Some(&bad) = scale.iter().find(|s| !(s.is_finite() && **s != 0.0)) {
        return Err(LtiError::OutOfRange {
            name: "state scale",
            value: bad,
            valid: "a finite nonzero factor".into(),
        });
    }
    let t = Mat::from_fn(n, n, |i, j| if i == j { scale[i] } else { 0.0 });
    let t_inv = Mat::from_fn(n, n, |i, j| if i == j { 1.0 / scale[i] } else { 0.0 });
    disc.transformed(&t, &t_inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec_system() -> StateSpace {
        let a = Mat::from_fn(2, 2, |i, j| [[0.0, 1.0], [-200.0, -30.0]][i][j]);
        let b = Mat::from_fn(2, 1, |i, _| [0.0, 1.0][i]);
        let c = Mat::from_fn(1, 2, |_, j| [200.0, 1.0][j]);
        StateSpace::new(a, b, c, Mat::zeros(1, 1)).unwrap()
    }

    #[test]
    fn rejects_bad_sample_times_and_discrete_systems() {
        let sys = spec_system();
        for ts in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                discretize(&sys, ts, DiscretizationMethod::TUSTIN),
                Err(LtiError::OutOfRange { .. })
            ));
        }
        let d = discretize(&sys, 1e-3, DiscretizationMethod::ZeroOrderHold)
            .unwrap()
            .to_state_space()
            .unwrap();
        assert!(matches!(
            discretize(&d, 1e-3, DiscretizationMethod::TUSTIN),
            Err(LtiError::Invalid(_))
        ));
        let bad = DiscretizationMethod::Tustin {
            prewarp: Some(4000.0),
        };
        assert!(matches!(
            discretize(&sys, 1e-3, bad),
            Err(LtiError::OutOfRange { .. })
        ));
    }

    #[test]
    fn singular_tustin_matrix_is_an_error() {
        // A = 2/tau makes I - 0.5 tau A exactly zero.
        let sys = StateSpace::new(
            Mat::from_fn(1, 1, |_, _| 2000.0),
            Mat::ones(1, 1),
            Mat::ones(1, 1),
            Mat::zeros(1, 1),
        )
        .unwrap();
        assert!(matches!(
            discretize(&sys, 1e-3, DiscretizationMethod::TUSTIN),
            Err(LtiError::Singular { .. })
        ));
    }

    #[test]
    fn delayed_input_realization_has_the_extra_states() {
        let disc = discretize(
            &spec_system(),
            1e-4,
            DiscretizationMethod::TUSTIN_DELAYED_INPUT,
        )
        .unwrap();
        let ss = disc.to_state_space().unwrap();
        assert_eq!(ss.states(), 3);
        assert_eq!(ss.names().states[2], "u0_delayed");
        assert_eq!(ss.timebase(), Timebase::Discrete { sample_time: 1e-4 });
    }

    #[test]
    fn rescale_rejects_zero_and_wrong_length() {
        let disc = discretize(&spec_system(), 1e-4, DiscretizationMethod::TUSTIN).unwrap();
        assert!(rescale_states(&disc, &[1.0]).is_err());
        assert!(rescale_states(&disc, &[0.0, 1.0]).is_err());
    }

    #[test]
    fn balancing_keeps_phi_similar() {
        let disc = discretize(&spec_system(), 1e-4, DiscretizationMethod::TUSTIN).unwrap();
        let (bal, how) = disc.balanced().unwrap();
        let tr = |m: &Mat<f64>| m[(0, 0)] + m[(1, 1)];
        let det = |m: &Mat<f64>| m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
        assert!((tr(&bal.phi) - tr(&disc.phi)).abs() < 1e-15);
        assert!((det(&bal.phi) - det(&disc.phi)).abs() < 1e-15);
        assert_eq!(how.scale.len(), 2);
    }
}
