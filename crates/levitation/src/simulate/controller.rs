//! The closed-loop current law of the simulation: LQR feedback on the 12-state
//! error in the state order of eq. 30, equilibrium-current feed-forward
//! `I_o(yaw)` (eq. 54 in the frame turned by the commanded yaw, i.e. eq. 60),
//! a yaw-acceleration torque feed-forward, and gain scheduling over the
//! commanded yaw from a cached table.
//!
//! The table holds, at yaw angles `k * step`, the LQR gain of the linear
//! model at that yaw ([`crate::design_lqr`] with the given weights), `I_o`
//! and the minimum-norm current per newton-metre of yaw torque (the eq. 54
//! system with the right-hand side `B_(xy)z = 1 / (v M c_z)`). Between grid
//! angles every entry is interpolated linearly, so no Riccati equation is
//! solved during the run.
//!
//! Error state: with `Tz` the rotation by the commanded yaw `psi` and `[T_m]`
//! the core's attitude, the attitude error is the 3-2-1 Euler angles of
//! `[T_m] Tz^T` (equal to the linear model's small angles to first order),
//! the rate error is the body rate minus the commanded yaw rate in body axes,
//! and velocity and position are expressed in the commanded frame (`Tz v`,
//! `Tz p`), as in [`crate::LinearModel`].
//!
//! Digital mode ([`super::ControlMode::DigitalLqr`]): the same law evaluated
//! only at the sampling instants `k T_s`, with the gains of the discrete LQR
//! of the zero-order-hold model (spec notes chapter 7: sampled controllers),
//! the currents held between instants. With a one-sample computation delay
//! ([`super::SimulationOptions::computation_delay`]) the currents computed
//! at `k T_s` are applied from `(k + 1) T_s`, and the discrete LQR is that of
//! the delayed plant: the state augmented with the current deviations being
//! applied, `z_k = [x_k; u_(k-1)]`, `z_(k+1) = [[Phi, Gamma], [0, 0]] z_k +
//! [0; I] u_k`, with `Q` on `x` only; the law is
//! `u_k = -K_x x_k - K_u u_(k-1)`.
#![allow(
    clippy::needless_range_loop,
    reason = "index loops mirror the tensor and Runge-Kutta notation"
)]

use crate::error::LevitationError;
use crate::linear_model::{
    CONTROLLED_EFFECTS, CONTROLLED_FIELDS, CurrentWeighting, LinearModel, Suspension,
    solve_equilibrium, weights_for,
};
use crate::{LqrWeights, design_lqr};
use faer::Mat;

/// One grid angle of the table.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct GainEntry {
    pub equilibrium: Vec<f64>,
    pub torque_z: Vec<f64>,
    /// Row-major `m x width` ([`GainTable::width`]: 12, or `12 + m` with
    /// the computation delay, the last `m` columns acting on the deviations
    /// of the currents being applied).
    pub gain: Vec<f64>,
    /// The linear closed loop `A - B K` (row-major 12 x 12), the Jacobian
    /// approximation of the Rosenbrock integrator.
    pub closed_loop: Vec<f64>,
}

/// Gains and feed-forward currents on a yaw grid.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct GainTable {
    pub step: f64,
    /// Grid index of `entries[0]`.
    pub first: i64,
    pub entries: Vec<GainEntry>,
    pub unstable_at: Option<f64>,
    /// Columns of a gain row: 12, or `12 + m` with the computation delay.
    pub width: usize,
}

/// The largest `lambda ts` (fastest unstable open-loop pole times the sample
/// time) a digital design is attempted for: `e^(lambda ts)` then reaches
/// `1/sqrt(eps)` (about 6.7e7), beyond which the zero-order-hold model and
/// the discrete Riccati equation lose all accuracy.
pub const MAX_POLE_SAMPLE_PRODUCT: f64 = 18.0;

/// The discrete LQR of the linear model at one yaw: `A`, `B` discretized by
/// the zero-order hold at `ts`, then [`ambkit_lti::lqr::dlqr`] with the same
/// `Q` and `R` as the continuous design (the sampled cost
/// `sum (x^T Q x + u^T R u) ts`; the common factor `ts` does not change the
/// gain). Returns the gain rows per coil.
fn discrete_gain(
    lin: &LinearModel,
    weights: &LqrWeights,
    ts: f64,
    delay: bool,
) -> Result<Vec<Vec<f64>>, LevitationError> {
    let m = lin.inputs();
    let context = |what: &str| format!("digital LQR design ({what}) at sample time {ts} s");
    let lti = |what: &'static str| {
        move |source| LevitationError::Linear {
            context: context(what),
            source,
        }
    };
    // The fastest unstable open-loop pole against the sample time: beyond
    // e^(lambda ts) = 1/sqrt(eps) the zero-order hold itself cannot represent
    // the plant, and a Riccati failure with lambda ts > 1 is the sample time's
    // fault (the state grows e-fold within a sample), both bad input.
    let a = lin.a_matrix();
    let fastest = ambkit_lti::eigen::eigenvalues(&a)
        .map_err(lti("open-loop poles"))?
        .iter()
        .map(|l| l.re)
        .fold(0.0, f64::max);
    let too_slow = || LevitationError::SampleTimeTooSlow {
        sample_time: ts,
        pole: fastest,
        growth: (fastest * ts).exp(),
        limit: 1.0 / fastest,
    };
    if fastest * ts > MAX_POLE_SAMPLE_PRODUCT {
        return Err(too_slow());
    }
    let sys = ambkit_lti::StateSpace::new(a, lin.b_matrix(), Mat::zeros(1, 12), Mat::zeros(1, m))
        .map_err(lti("plant"))?;
    let d = ambkit_lti::discretize::discretize(
        &sys,
        ts,
        ambkit_lti::discretize::DiscretizationMethod::ZeroOrderHold,
    )
    .map_err(lti("zero-order hold"))?;
    let q = Mat::from_fn(12, 12, |i, j| if i == j { weights.q[i] } else { 0.0 });
    let r = Mat::from_fn(m, m, |i, j| {
        if i != j {
            0.0
        } else if weights.r.len() == 1 {
            weights.r[0]
        } else {
            weights.r[i]
        }
    });
    let (phi, gamma, q) = if delay {
        // z = [x; u_prev]: the currents computed now act one sample later.
        let n = 12 + m;
        let phi = Mat::from_fn(n, n, |i, j| match (i < 12, j < 12) {
            (true, true) => d.phi[(i, j)],
            (true, false) => d.gamma[(i, j - 12)],
            _ => 0.0,
        });
        let gamma = Mat::from_fn(n, m, |i, j| if i == 12 + j { 1.0 } else { 0.0 });
        let qa = Mat::from_fn(n, n, |i, j| if i < 12 && j < 12 { q[(i, j)] } else { 0.0 });
        (phi, gamma, qa)
    } else {
        (d.phi.clone(), d.gamma.clone(), q)
    };
    let width = phi.nrows();
    let design = ambkit_lti::lqr::dlqr(&phi, &gamma, &q, &r, None).map_err(|source| {
        if fastest * ts > 1.0 {
            too_slow()
        } else {
            LevitationError::Linear {
                context: context("Riccati equation"),
                source,
            }
        }
    })?;
    Ok((0..m)
        .map(|n| (0..width).map(|j| design.gain[(n, j)]).collect())
        .collect())
}

fn entry(
    system: &Suspension,
    yaw: f64,
    weights: &LqrWeights,
    weighting: &CurrentWeighting,
    sample_time: Option<f64>,
    delay: bool,
) -> Result<(GainEntry, bool), LevitationError> {
    let lin = LinearModel::new(system, yaw, weighting)?;
    let mut design = design_lqr(&lin, weights)?;
    if let Some(ts) = sample_time {
        // The continuous design above validated the weights; the discrete
        // gain replaces its gain (the discrete closed loop is stable, or
        // `dlqr` fails).
        design.gain = discrete_gain(&lin, weights, ts, delay)?;
        design.stable = true;
        design.stability = ambkit_lti::stability::Stability::Stable;
    }
    let core = system.core();
    let vmc = core.moment() * core.c_z();
    let torque_z = if vmc.abs() > 0.0 {
        let w = weights_for(system.array(), weighting)?;
        solve_equilibrium(
            &lin.k.eq54_rows(),
            [0.0, 0.0, 0.0, 0.0, 0.0, 1.0 / vmc],
            [0, 0, 1, 1, 1, 2],
            system.height(),
            &w,
            &CONTROLLED_FIELDS,
            &CONTROLLED_EFFECTS,
            &format!(" at yaw {} deg", yaw.to_degrees()),
        )?
        .currents
    } else {
        vec![0.0; lin.inputs()]
    };
    let m = lin.inputs();
    let mut closed_loop = vec![0.0; 144];
    for i in 0..12 {
        for j in 0..12 {
            closed_loop[12 * i + j] =
                lin.a[i][j] - (0..m).map(|n| lin.b[i][n] * design.gain[n][j]).sum::<f64>();
        }
    }
    Ok((
        GainEntry {
            equilibrium: lin.equilibrium_currents.clone(),
            torque_z,
            gain: design.gain.iter().flatten().copied().collect(),
            closed_loop,
        },
        design.stable,
    ))
}

impl GainTable {
    /// The table covering `[yaw_min, yaw_max]` (rad) with grid `step` (rad);
    /// with `sample_time` the gains are the discrete LQR gains of the
    /// zero-order-hold model at that sample time (s), and the closed-loop
    /// matrices are the continuous ones with the discrete gain (unused: the
    /// sampled loop is integrated explicitly); `delay` designs for the
    /// one-sample computation delay (module docs; digital only).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        system: &Suspension,
        weights: &LqrWeights,
        weighting: &CurrentWeighting,
        step: f64,
        yaw_min: f64,
        yaw_max: f64,
        sample_time: Option<f64>,
        delay: bool,
    ) -> Result<Self, LevitationError> {
        let delay = delay && sample_time.is_some();
        let first = (yaw_min / step).floor() as i64;
        let last = ((yaw_max / step).ceil() as i64).max(first + 1);
        let mut entries = Vec::with_capacity((last - first + 1) as usize);
        let mut unstable_at = None;
        for k in first..=last {
            let yaw = k as f64 * step;
            let (e, stable) = entry(system, yaw, weights, weighting, sample_time, delay)?;
            if !stable && unstable_at.is_none() {
                unstable_at = Some(yaw);
            }
            entries.push(e);
        }
        let m = system.array().len();
        Ok(Self {
            step,
            first,
            entries,
            unstable_at,
            width: if delay { 12 + m } else { 12 },
        })
    }

    /// True when the table's grid is `step` and it covers
    /// `[yaw_min, yaw_max]` (the grid indices [`Self::new`] would use).
    pub(crate) fn covers(&self, yaw_min: f64, yaw_max: f64, step: f64) -> bool {
        let first = (yaw_min / step).floor() as i64;
        let last = ((yaw_max / step).ceil() as i64).max(first + 1);
        self.step == step && self.first <= first && self.first + self.entries.len() as i64 > last
    }

    /// Interpolated entry at `yaw` into the buffers (no allocation).
    #[inline]
    pub(crate) fn interpolate(
        &self,
        yaw: f64,
        equilibrium: &mut [f64],
        torque_z: &mut [f64],
        gain: &mut [f64],
    ) {
        let x = yaw / self.step - self.first as f64;
        let last = self.entries.len() - 1;
        let k = (x.floor().max(0.0) as usize).min(last.saturating_sub(1));
        let f = (x - k as f64).clamp(0.0, 1.0);
        let (a, b) = (&self.entries[k], &self.entries[(k + 1).min(last)]);
        let lerp = |o: &mut [f64], p: &[f64], q: &[f64]| {
            for ((o, &p), &q) in o.iter_mut().zip(p).zip(q) {
                *o = p + f * (q - p);
            }
        };
        lerp(equilibrium, &a.equilibrium, &b.equilibrium);
        lerp(torque_z, &a.torque_z, &b.torque_z);
        lerp(gain, &a.gain, &b.gain);
    }

    /// Interpolated closed-loop matrix `A - B K` at `yaw` (row-major 12 x 12).
    #[inline]
    pub(crate) fn closed_loop(&self, yaw: f64, out: &mut [f64; 144]) {
        let x = yaw / self.step - self.first as f64;
        let last = self.entries.len() - 1;
        let k = (x.floor().max(0.0) as usize).min(last.saturating_sub(1));
        let f = (x - k as f64).clamp(0.0, 1.0);
        let (a, b) = (&self.entries[k], &self.entries[(k + 1).min(last)]);
        for ((o, &p), &q) in out.iter_mut().zip(&a.closed_loop).zip(&b.closed_loop) {
            *o = p + f * (q - p);
        }
    }
}
