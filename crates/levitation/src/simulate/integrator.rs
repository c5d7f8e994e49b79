//! Time integration: the adaptive Dormand-Prince 5(4) pair with error control,
//! the classical fixed-step fourth-order Runge-Kutta method, a fixed-step
//! linearly implicit Rosenbrock-W method for stiff closed loops, and RK4
//! between the instants of a sampled (digital) controller whose inputs are
//! held constant in between (`integrate_sampled`).
//!
//! Output is produced at a fixed sample interval. The fixed-step methods land
//! on every sample time; the adaptive method keeps its own steps and fills the
//! samples inside each accepted step with the pair's fourth-order continuous
//! extension (Hairer, Norsett and Wanner's dense output of the
//! Dormand-Prince method, built from the step's seven stages). After every accepted step the state is projected back onto
//! the constraint manifold (the attitude quaternion renormalized).
#![allow(
    clippy::needless_range_loop,
    reason = "index loops mirror the tensor and Runge-Kutta notation"
)]

use serde::{Deserialize, Serialize};

use crate::error::LevitationError;

use super::dynamics::STATE_LEN;

type State = [f64; STATE_LEN];

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Integrator {
    /// Adaptive Dormand-Prince 5(4): a step is accepted when the RMS over the
    /// state of `err_i / (atol + rtol max(|y_i|, |y_new_i|))` is at most 1.
    DormandPrince {
        /// Relative tolerance (> 0).
        rtol: f64,
        /// Absolute tolerance in SI state units (> 0).
        atol: f64,
        /// Largest step (s, > 0).
        max_step: f64,
    },
    /// Classical fourth-order Runge-Kutta with a fixed step (s, > 0).
    Rk4 {
        /// The step (s).
        step: f64,
    },
    /// The two-stage linearly implicit Rosenbrock-W method ROS2 of Verwer,
    /// Spee, Blom and Hundsdorfer (`gamma = 1 + 1/sqrt 2`) with a fixed step
    /// (s, positive). Second order for any Jacobian approximation; the
    /// simulation uses the linear closed loop `A - B K` at the commanded yaw
    /// mapped onto the 13-element state, so the step is not bounded by the
    /// fast closed-loop poles (for stiff designs; see the benchmark). Fast
    /// transients are damped rather than resolved.
    Rosenbrock {
        /// The step (s).
        step: f64,
    },
}

impl Default for Integrator {
    /// Dormand-Prince with `rtol = 1e-6`, `atol = 1e-9`, `max_step = 0.01 s`.
    fn default() -> Self {
        Self::DormandPrince {
            rtol: 1e-6,
            atol: 1e-9,
            max_step: 0.01,
        }
    }
}

/// Counters of one integration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct IntegrationStats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (adaptive method only).
    pub rejected: usize,
    /// Right-hand-side evaluations (excluding the ones for the output samples).
    pub evaluations: usize,
    /// Smallest accepted step (s).
    pub min_step: f64,
    /// Largest accepted step (s).
    pub max_step: f64,
}

impl IntegrationStats {
    /// Counts an accepted step of size `h` that took `evaluations`
    /// right-hand sides.
    fn accept(&mut self, h: f64, evaluations: usize) {
        self.evaluations += evaluations;
        self.steps += 1;
        self.min_step = self.min_step.min(h);
        self.max_step = self.max_step.max(h);
    }
}

/// The stage buffers of [`rk4_step`].
#[derive(Default)]
struct Rk4Work {
    k: [State; 4],
    tmp: State,
}

impl Rk4Work {
    /// One RK4 step of `sys` from `(t, y)` over `h`, counted in `stats`.
    fn step<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &mut State,
        h: f64,
        stats: &mut IntegrationStats,
    ) -> Result<(), LevitationError> {
        let [k1, k2, k3, k4] = &mut self.k;
        rk4_step(sys, t, y, h, [k1, k2, k3, k4], &mut self.tmp)?;
        stats.accept(h, 4);
        Ok(())
    }
}

/// What the integrator needs from the model.
pub(crate) trait OdeSystem {
    /// `dy = f(t, y)`.
    fn rhs(&mut self, t: f64, y: &State, dy: &mut State) -> Result<(), LevitationError>;
    /// Projection after an accepted step (e.g. renormalizing a quaternion).
    fn project(&self, y: &mut State);
    /// Checks an accepted state (region, finiteness).
    fn check(&self, t: f64, y: &State) -> Result<(), LevitationError>;
    /// An approximation of `df/dy` at `(t, y)` (for the Rosenbrock method),
    /// written to `jac` when it returns true; false means the previous one
    /// is still good enough (a W-method keeps its order for any Jacobian).
    fn jacobian(&mut self, t: f64, y: &State, jac: &mut [State; STATE_LEN]) -> bool;
}

/// LU factorization with partial pivoting of a 13 x 13 matrix, in place.
fn lu_factor(a: &mut [State; STATE_LEN], piv: &mut [usize; STATE_LEN]) -> bool {
    for c in 0..STATE_LEN {
        let mut p = c;
        for r in c + 1..STATE_LEN {
            if a[r][c].abs() > a[p][c].abs() {
                p = r;
            }
        }
        piv[c] = p;
        if a[p][c] == 0.0 || !a[p][c].is_finite() {
            return false;
        }
        a.swap(c, p);
        for r in c + 1..STATE_LEN {
            let f = a[r][c] / a[c][c];
            a[r][c] = f;
            for k in c + 1..STATE_LEN {
                a[r][k] -= f * a[c][k];
            }
        }
    }
    true
}

/// Solves with the factors of [`lu_factor`], in place.
fn lu_solve(a: &[State; STATE_LEN], piv: &[usize; STATE_LEN], b: &mut State) {
    for c in 0..STATE_LEN {
        b.swap(c, piv[c]);
    }
    for r in 0..STATE_LEN {
        for k in 0..r {
            b[r] -= a[r][k] * b[k];
        }
    }
    for r in (0..STATE_LEN).rev() {
        for k in r + 1..STATE_LEN {
            b[r] -= a[r][k] * b[k];
        }
        b[r] /= a[r][r];
    }
}

impl Integrator {
    pub(crate) fn validate(&self) -> Result<(), LevitationError> {
        let bad = |parameter, value, valid| {
            Err(LevitationError::InvalidParameter {
                owner: "integrator".into(),
                parameter,
                value,
                valid,
            })
        };
        match *self {
            Self::DormandPrince {
                rtol,
                atol,
                max_step,
            } => {
                if !(rtol.is_finite() && rtol > 0.0 && rtol < 1.0) {
                    return bad("rtol", rtol, "rtol must be finite and in (0, 1)");
                }
                if !(atol.is_finite() && atol > 0.0) {
                    return bad("atol", atol, "atol must be finite and > 0");
                }
                if !(max_step.is_finite() && max_step > 0.0) {
                    return bad("max_step", max_step, "max_step must be finite and > 0 s");
                }
            }
            Self::Rk4 { step } => {
                if !(step.is_finite() && step > 0.0) {
                    return bad("step", step, "the RK4 step must be finite and > 0 s");
                }
            }
            Self::Rosenbrock { step } => {
                if !(step.is_finite() && step > 0.0) {
                    return bad("step", step, "the Rosenbrock step must be finite and > 0 s");
                }
            }
        }
        Ok(())
    }
}

/// One classical RK4 step of length `h` from `(t, y)`, in place, with caller
/// buffers (no allocation).
#[inline]
pub(crate) fn rk4_step<S: OdeSystem>(
    sys: &mut S,
    t: f64,
    y: &mut State,
    h: f64,
    k: [&mut State; 4],
    tmp: &mut State,
) -> Result<(), LevitationError> {
    let [k1, k2, k3, k4] = k;
    sys.rhs(t, y, k1)?;
    for i in 0..STATE_LEN {
        tmp[i] = y[i] + 0.5 * h * k1[i];
    }
    sys.rhs(t + 0.5 * h, tmp, k2)?;
    for i in 0..STATE_LEN {
        tmp[i] = y[i] + 0.5 * h * k2[i];
    }
    sys.rhs(t + 0.5 * h, tmp, k3)?;
    for i in 0..STATE_LEN {
        tmp[i] = y[i] + h * k3[i];
    }
    sys.rhs(t + h, tmp, k4)?;
    for i in 0..STATE_LEN {
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    Ok(())
}

/// A plant under a sampled controller: [`SampledSystem::sample`] sets the
/// inputs at a sampling instant and [`OdeSystem::rhs`] holds them (zero-order
/// hold) until the next one.
pub(crate) trait SampledSystem: OdeSystem {
    /// Samples the state `y` at `t` and sets the held inputs.
    fn sample(&mut self, t: f64, y: &State) -> Result<(), LevitationError>;
}

/// Integrates a sampled-data loop from `t0` to `t_end`: the controller samples
/// at `t0 + k ts`, and between two instants the plant is integrated by RK4
/// with `substeps` equal steps per sample interval (shortened to land on every
/// output time `t0 + j dt_out` and on `t_end`). At an instant that is both,
/// the controller samples first, so every output sample shows the inputs held
/// from its time on.
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate_sampled<S: SampledSystem>(
    sys: &mut S,
    t0: f64,
    y0: State,
    t_end: f64,
    ts: f64,
    substeps: usize,
    dt_out: f64,
    sample: &mut dyn FnMut(f64, &State, &mut S) -> Result<(), LevitationError>,
    progress: &mut dyn FnMut(f64),
) -> Result<IntegrationStats, LevitationError> {
    if !(ts.is_finite() && ts > 0.0) {
        return Err(LevitationError::InvalidParameter {
            owner: "digital controller".into(),
            parameter: "sample_time",
            value: ts,
            valid: "the controller sample time must be finite and > 0 s",
        });
    }
    if substeps == 0 {
        return Err(LevitationError::InvalidParameter {
            owner: "digital controller".into(),
            parameter: "substeps",
            value: 0.0,
            valid: "at least one RK4 step per controller sample",
        });
    }
    let mut stats = IntegrationStats {
        min_step: f64::INFINITY,
        ..IntegrationStats::default()
    };
    let n_out = ((t_end - t0) / dt_out * (1.0 + 1e-12)).floor() as usize;
    let t_out = |k: usize| t0 + k as f64 * dt_out;
    let t_ctrl = |k: usize| t0 + k as f64 * ts;
    let h_max = ts / substeps as f64;
    let eps = 1e-9 * h_max;
    sys.check(t0, &y0)?;
    sys.sample(t0, &y0)?;
    sample(t0, &y0, sys)?;
    let (mut next_out, mut next_ctrl) = (1usize, 1usize);
    let (mut t, mut y) = (t0, y0);
    let mut rk4 = Rk4Work::default();
    while next_out <= n_out {
        let (tc, to) = (t_ctrl(next_ctrl), t_out(next_out));
        let target = tc.min(to);
        let h = h_max.min(target - t);
        let land = h >= target - t - eps;
        rk4.step(sys, t, &mut y, h, &mut stats)?;
        t = if land { target } else { t + h };
        sys.project(&mut y);
        sys.check(t, &y)?;
        if land && (tc - t).abs() <= eps {
            t = tc;
            sys.sample(t, &y)?;
            next_ctrl += 1;
        }
        if land && (to - t).abs() <= eps {
            sample(to, &y, sys)?;
            next_out += 1;
        }
        progress(t);
    }
    if stats.steps == 0 {
        stats.min_step = 0.0;
    }
    Ok(stats)
}

/// Integrates from `t0` to `t_end`, calling `sample(t, y)` at `t0` and at
/// every multiple of `dt_out` after it up to `t_end`, and `progress(t)` after
/// every accepted step.
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate<S: OdeSystem>(
    method: &Integrator,
    sys: &mut S,
    t0: f64,
    y0: State,
    t_end: f64,
    dt_out: f64,
    sample: &mut dyn FnMut(f64, &State, &mut S) -> Result<(), LevitationError>,
    progress: &mut dyn FnMut(f64),
) -> Result<IntegrationStats, LevitationError> {
    method.validate()?;
    let mut stats = IntegrationStats {
        min_step: f64::INFINITY,
        ..IntegrationStats::default()
    };
    let n_out = ((t_end - t0) / dt_out * (1.0 + 1e-12)).floor() as usize;
    let t_out = |k: usize| t0 + k as f64 * dt_out;
    sys.check(t0, &y0)?;
    sample(t0, &y0, sys)?;
    let mut next = 1usize;
    let mut t = t0;
    let mut y = y0;
    match *method {
        Integrator::Rk4 { step } => {
            let mut rk4 = Rk4Work::default();
            while next <= n_out {
                let target = t_out(next);
                let h = step.min(target - t);
                let land = h >= target - t - 1e-12 * step;
                rk4.step(sys, t, &mut y, h, &mut stats)?;
                t = if land { target } else { t + h };
                sys.project(&mut y);
                sys.check(t, &y)?;
                if land {
                    sample(t, &y, sys)?;
                    next += 1;
                }
                progress(t);
            }
        }
        Integrator::Rosenbrock { step } => {
            let gamma = 1.0 + core::f64::consts::FRAC_1_SQRT_2;
            let mut raw = [[0.0; STATE_LEN]; STATE_LEN];
            let mut jac = [[0.0; STATE_LEN]; STATE_LEN];
            let mut piv = [0usize; STATE_LEN];
            let mut factored_h = f64::NAN;
            let mut k1 = [0.0; STATE_LEN];
            let mut k2 = [0.0; STATE_LEN];
            let mut tmp = [0.0; STATE_LEN];
            while next <= n_out {
                let target = t_out(next);
                let h = step.min(target - t);
                let land = h >= target - t - 1e-12 * step;
                let changed = sys.jacobian(t, &y, &mut raw);
                if changed || h != factored_h {
                    for (i, (row, r)) in jac.iter_mut().zip(&raw).enumerate() {
                        for (j, (v, &x)) in row.iter_mut().zip(r).enumerate() {
                            *v = if i == j { 1.0 } else { 0.0 } - gamma * h * x;
                        }
                    }
                    if !lu_factor(&mut jac, &mut piv) {
                        return Err(LevitationError::Numerical {
                            context: format!("Rosenbrock step at t = {t} s"),
                            reason: format!(
                                "the matrix I - gamma h J is singular for h = {h} s; take a smaller step"
                            ),
                        });
                    }
                    factored_h = h;
                }
                sys.rhs(t, &y, &mut k1)?;
                lu_solve(&jac, &piv, &mut k1);
                for i in 0..STATE_LEN {
                    tmp[i] = y[i] + h * k1[i];
                }
                sys.rhs(t + h, &tmp, &mut k2)?;
                for i in 0..STATE_LEN {
                    k2[i] -= 2.0 * k1[i];
                }
                lu_solve(&jac, &piv, &mut k2);
                for i in 0..STATE_LEN {
                    y[i] += h * (1.5 * k1[i] + 0.5 * k2[i]);
                }
                stats.accept(h, 2);
                t = if land { target } else { t + h };
                sys.project(&mut y);
                sys.check(t, &y)?;
                if land {
                    sample(t, &y, sys)?;
                    next += 1;
                }
                progress(t);
            }
        }
        Integrator::DormandPrince {
            rtol,
            atol,
            max_step,
        } => {
            const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
            const A: [[f64; 6]; 7] = [
                [0.0; 6],
                [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
                [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
                [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
                [
                    19372.0 / 6561.0,
                    -25360.0 / 2187.0,
                    64448.0 / 6561.0,
                    -212.0 / 729.0,
                    0.0,
                    0.0,
                ],
                [
                    9017.0 / 3168.0,
                    -355.0 / 33.0,
                    46732.0 / 5247.0,
                    49.0 / 176.0,
                    -5103.0 / 18656.0,
                    0.0,
                ],
                [
                    35.0 / 384.0,
                    0.0,
                    500.0 / 1113.0,
                    125.0 / 192.0,
                    -2187.0 / 6784.0,
                    11.0 / 84.0,
                ],
            ];
            const E: [f64; 7] = [
                71.0 / 57600.0,
                0.0,
                -71.0 / 16695.0,
                71.0 / 1920.0,
                -17253.0 / 339200.0,
                22.0 / 525.0,
                -1.0 / 40.0,
            ];
            const D: [f64; 7] = [
                -12715105075.0 / 11282082432.0,
                0.0,
                87487479700.0 / 32700410799.0,
                -10690763975.0 / 1880347072.0,
                701980252875.0 / 199316789632.0,
                -1453857185.0 / 822651844.0,
                69997945.0 / 29380423.0,
            ];
            let mut k = [[0.0; STATE_LEN]; 7];
            let mut tmp = [0.0; STATE_LEN];
            sys.rhs(t, &y, &mut k[0])?;
            stats.evaluations += 1;
            let span = t_end - t0;
            let mut h = max_step.min(1e-4).min(span.max(f64::MIN_POSITIVE));
            while t < t_end - 1e-12 * span.max(1.0) {
                if (stats.steps + stats.rejected) as u64 >= super::MAX_STEPS {
                    return Err(LevitationError::TooManySteps {
                        owner: format!("adaptive integration at t = {t} s"),
                        option: "rtol",
                        interval: h,
                        duration: span,
                        count: (stats.steps + stats.rejected) as f64,
                        what: "integration steps (accepted and rejected) so far",
                        limit: super::MAX_STEPS,
                    });
                }
                h = h.min(max_step).min(t_end - t);
                if h < 1e-14 * t.abs().max(1.0) {
                    return Err(LevitationError::Numerical {
                        context: format!("simulation at t = {t} s"),
                        reason: format!(
                            "the adaptive step fell to {h:e} s; the motion is too abrupt for the tolerances (rtol {rtol:e}, atol {atol:e})"
                        ),
                    });
                }
                for s in 1..7 {
                    for i in 0..STATE_LEN {
                        let mut acc = y[i];
                        for (j, kj) in k.iter().enumerate().take(s) {
                            acc += h * A[s][j] * kj[i];
                        }
                        tmp[i] = acc;
                    }
                    sys.rhs(t + C[s] * h, &tmp, &mut k[s])?;
                }
                stats.evaluations += 6;
                // tmp now holds the 5th-order solution (row 7 of A = b).
                let mut err = 0.0;
                for i in 0..STATE_LEN {
                    let mut e = 0.0;
                    for (j, kj) in k.iter().enumerate() {
                        e += E[j] * kj[i];
                    }
                    let sc = atol + rtol * y[i].abs().max(tmp[i].abs());
                    err += (h * e / sc).powi(2);
                }
                let err = (err / STATE_LEN as f64).sqrt();
                if !err.is_finite() {
                    h *= 0.2;
                    stats.rejected += 1;
                    continue;
                }
                if err <= 1.0 {
                    let t_new = t + h;
                    let mut y_new = tmp;
                    sys.project(&mut y_new);
                    sys.check(t_new, &y_new)?;
                    // Samples in (t, t_new] by the continuous extension.
                    if next <= n_out && t_out(next) <= t_new + 1e-12 * h {
                        let mut r = [[0.0; STATE_LEN]; 5];
                        for i in 0..STATE_LEN {
                            let dy = tmp[i] - y[i];
                            let bspl = h * k[0][i] - dy;
                            r[0][i] = y[i];
                            r[1][i] = dy;
                            r[2][i] = bspl;
                            r[3][i] = dy - h * k[6][i] - bspl;
                            r[4][i] = h * (0..7).map(|j| D[j] * k[j][i]).sum::<f64>();
                        }
                        while next <= n_out && t_out(next) <= t_new + 1e-12 * h {
                            let s = ((t_out(next) - t) / h).clamp(0.0, 1.0);
                            let s1 = 1.0 - s;
                            let mut ys = [0.0; STATE_LEN];
                            for i in 0..STATE_LEN {
                                ys[i] = r[0][i]
                                    + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * r[4][i])));
                            }
                            sys.project(&mut ys);
                            sample(t_out(next), &ys, sys)?;
                            next += 1;
                        }
                    }
                    stats.accept(h, 0);
                    t = t_new;
                    y = y_new;
                    k[0] = k[6];
                    progress(t);
                    let fac = if err > 0.0 {
                        (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
                    } else {
                        5.0
                    };
                    h *= fac;
                } else {
                    stats.rejected += 1;
                    h *= (0.9 * err.powf(-0.2)).clamp(0.2, 1.0);
                }
            }
            // Any sample left by rounding at the very end.
            while next <= n_out {
                sample(t_out(next), &y, sys)?;
                next += 1;
            }
        }
    }
    if stats.steps == 0 {
        stats.min_step = 0.0;
    }
    Ok(stats)
}
