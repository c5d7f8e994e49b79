//! Equilibrium currents versus yaw angle (eq. 60) and the yaw torque the coil
//! array exerts beyond the paper's model.
//!
//! At yaw `theta` the core needs, in body axes, `T = 0` and `F = (0, 0, m_c g)`.
//! Eq. 60 writes these six conditions with the inertial K matrices and
//! `c = cos theta`, `s = sin theta`; the minimum-norm solution is continuous in
//! `theta` while the 6 x m matrix keeps full rank.

use serde::{Deserialize, Serialize};

use crate::error::LevitationError;
use crate::linear_model::{
    CurrentWeighting, KMatrices, Suspension, Wrench, solve_equilibrium, weights_for,
};
use crate::volume::{CorePose, VolumeQuadrature, volume_wrench};

/// The rows of eq. 60 (divided by `v M`), in the order
/// `[T_x, T_y, T_z, F_x, F_y, F_z]`, for the inertial K matrices.
pub fn eq60_rows(k: &KMatrices, c_z: f64, theta: f64) -> [Vec<f64>; 6] {
    let (s, c) = theta.sin_cos();
    let (s2, c2) = (2.0 * theta).sin_cos();
    let m = k.bx.len();
    let row = |f: &dyn Fn(usize) -> f64| (0..m).map(f).collect::<Vec<_>>();
    [
        row(&|n| s * k.bx[n] - c * k.by[n]),
        row(&|n| c * k.bx[n] + s * k.by[n]),
        row(&|n| c_z * (c2 * k.bxyz[n] + 0.5 * s2 * (k.byyz[n] - k.bxxz[n]))),
        row(&|n| c * k.bxz[n] + s * k.byz[n]),
        row(&|n| c * k.byz[n] - s * k.bxz[n]),
        k.bzz.clone(),
    ]
}

const EQ60_NAMES: [&str; 6] = [
    "the roll torque T_x",
    "the pitch torque T_y",
    "the yaw torque T_z",
    "the force F_x",
    "the force F_y",
    "the lift F_z",
];
const EQ60_EFFECTS: [&str; 6] = [
    "roll cannot be held",
    "pitch cannot be held",
    "yaw is uncontrollable",
    "x cannot be held",
    "y cannot be held",
    "the core cannot be levitated",
];

/// Options of [`yaw_sweep`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct YawOptions {
    /// Angle step (rad); the sweep covers `0..=2 pi`.
    pub step: f64,
    /// Choice of the equilibrium currents.
    pub weighting: CurrentWeighting,
    /// Volume quadrature for the exact yaw torque; `None` skips it.
    pub volume: Option<VolumeQuadrature>,
}

impl Default for YawOptions {
    /// 1 degree, minimum norm, exact torque with the default quadrature.
    fn default() -> Self {
        Self {
            step: 1f64.to_radians(),
            weighting: CurrentWeighting::MinimumNorm,
            volume: Some(VolumeQuadrature::default()),
        }
    }
}

/// One angle of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct YawPoint {
    /// Yaw angle (rad).
    pub angle: f64,
    /// Equilibrium currents from eq. 60 (A).
    pub currents: Vec<f64>,
    /// Largest `|I_n| / I_max,n`.
    pub utilization: f64,
    /// Exact yaw torque (N m) by volume integration at the eq.-60 currents:
    /// what the paper's model ignores (zero in the model by construction).
    pub exact_torque_z: Option<f64>,
    /// Exact yaw torque (N m) with the currents frozen at their 0-degree
    /// values: the torque the array exerts by itself as the core turns
    /// (periodic in `4 theta` for a four-fold array).
    pub frozen_torque_z: Option<f64>,
}

/// The result of [`yaw_sweep`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct YawSweep {
    /// Coil names.
    pub coil_names: Vec<String>,
    /// Current limits (A).
    pub current_limits: Vec<f64>,
    /// The angles, ascending.
    pub points: Vec<YawPoint>,
    /// Index of the angle with the largest utilization.
    pub worst: usize,
    /// Coil (index) reaching that utilization.
    pub worst_coil: usize,
    /// True when every current stays within its limit at every angle.
    pub within_limits: bool,
    /// Largest jump of any current between neighbouring angles (A).
    pub max_step_change: f64,
}

impl YawSweep {
    /// The worst point.
    pub fn worst_point(&self) -> Option<&YawPoint> {
        self.points.get(self.worst)
    }

    /// An error if some current exceeds its limit, naming the worst angle and
    /// coil.
    pub fn check_limits(&self) -> Result<(), LevitationError> {
        if self.within_limits {
            return Ok(());
        }
        let p = self.worst_point().ok_or(LevitationError::Numerical {
            context: "yaw sweep".into(),
            reason: "no points".into(),
        })?;
        let n = self.worst_coil;
        Err(LevitationError::CurrentLimitExceeded {
            owner: format!(
                "equilibrium current (eq. 60) at yaw {:.1} deg (the worst angle) of coil #{} '{}'",
                p.angle.to_degrees(),
                n + 1,
                self.coil_names.get(n).map(String::as_str).unwrap_or("?")
            ),
            current: p.currents.get(n).copied().unwrap_or(f64::NAN),
            limit: self.current_limits.get(n).copied().unwrap_or(f64::NAN),
        })
    }
}

/// The equilibrium currents from eq. 60 at yaw `theta` (rad).
pub fn equilibrium_at_yaw(
    system: &Suspension,
    theta: f64,
    weighting: &CurrentWeighting,
) -> Result<Vec<f64>, LevitationError> {
    let k = KMatrices::from_expansions(&system.expansions_per_ampere(0.0)?);
    let w = weights_for(system.array(), weighting)?;
    solve_eq60(system, &k, &w, theta)
}

fn solve_eq60(
    system: &Suspension,
    k: &KMatrices,
    w: &[f64],
    theta: f64,
) -> Result<Vec<f64>, LevitationError> {
    let rows = eq60_rows(k, system.core().c_z(), theta);
    let at = format!(" at yaw {:.3} deg", theta.to_degrees());
    // Rows: B (order 0) x2, c_z * second gradient (order 0 after c_z ~ h^2),
    // gradients (order 1) x3.
    let h = system.height();
    let mut scaled = rows.clone();
    for v in scaled[2].iter_mut() {
        *v *= h * h / system.core().c_z().abs().max(f64::MIN_POSITIVE);
    }
    Ok(solve_equilibrium(
        &scaled,
        [0.0, 0.0, 0.0, 0.0, 0.0, system.required_bzz()],
        [0, 0, 0, 1, 1, 1],
        h,
        w,
        &EQ60_NAMES,
        &EQ60_EFFECTS,
        &at,
    )?
    .currents)
}

/// Equilibrium currents from `0` to `360` degrees (eq. 60), with limits
/// checked (reported, not an error: see [`YawSweep::check_limits`]), the worst
/// angle, and optionally the exact yaw torque by volume integration. O(N m^3)
/// for N angles, plus O(N m Q) field expansions for Q volume nodes.
pub fn yaw_sweep(system: &Suspension, options: &YawOptions) -> Result<YawSweep, LevitationError> {
    if !(options.step.is_finite() && options.step > 0.0) {
        return Err(LevitationError::InvalidParameter {
            owner: "yaw sweep".into(),
            parameter: "step",
            value: options.step,
            valid: "the angle step must be finite and > 0 rad",
        });
    }
    let k = KMatrices::from_expansions(&system.expansions_per_ampere(0.0)?);
    let w = weights_for(system.array(), &options.weighting)?;
    let limits = system.array().current_limits();
    let count = (core::f64::consts::TAU / options.step).round().max(1.0) as usize;
    let mut points = Vec::with_capacity(count + 1);
    let mut frozen: Option<Vec<f64>> = None;
    for i in 0..=count {
        let angle = core::f64::consts::TAU * i as f64 / count as f64;
        let currents = solve_eq60(system, &k, &w, angle)?;
        if frozen.is_none() {
            frozen = Some(currents.clone());
        }
        let utilization = currents
            .iter()
            .zip(&limits)
            .map(|(c, l)| c.abs() / l)
            .fold(0.0, f64::max);
        let (exact_torque_z, frozen_torque_z) = match (&options.volume, &frozen) {
            (Some(q), Some(i0)) => {
                let pose = CorePose {
                    position: [0.0; 3],
                    angles: [0.0, 0.0, angle],
                };
                let ex: Wrench = volume_wrench(system.array(), system.core(), &pose, &currents, q)?;
                let fr = volume_wrench(system.array(), system.core(), &pose, i0, q)?;
                (Some(ex.torque[2]), Some(fr.torque[2]))
            }
            _ => (None, None),
        };
        points.push(YawPoint {
            angle,
            currents,
            utilization,
            exact_torque_z,
            frozen_torque_z,
        });
    }
    let mut worst = 0;
    let mut worst_u = -1.0;
    for (i, p) in points.iter().enumerate() {
        if p.utilization > worst_u {
            worst_u = p.utilization;
            worst = i;
        }
    }
    let worst_coil = points
        .get(worst)
        .map(|p| {
            p.currents
                .iter()
                .zip(&limits)
                .enumerate()
                .fold((0, -1.0), |acc, (n, (c, l))| {
                    let u = c.abs() / l;
                    if u > acc.1 { (n, u) } else { acc }
                })
                .0
        })
        .unwrap_or(0);
    let max_step_change = points
        .windows(2)
        .flat_map(|w| {
            w[0].currents
                .iter()
                .zip(&w[1].currents)
                .map(|(a, b)| (a - b).abs())
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max);
    Ok(YawSweep {
        coil_names: system
            .array()
            .coils()
            .iter()
            .map(|c| c.name().to_string())
            .collect(),
        current_limits: limits,
        within_limits: worst_u <= 1.0,
        points,
        worst,
        worst_coil,
        max_step_change,
    })
}
