//! Equilibrium currents versus yaw angle (eq. 60) and the yaw torque the coil
//! array exerts beyond the paper's model.
//!
//! At yaw `theta` the core needs, in body axes, `T = 0` and `F = (0, 0, m_c g)`.
//! Eq. 60 writes these six conditions with the inertial K matrices and
//! `c = cos theta`, `s = sin theta`; the minimum-norm solution is continuous in
//! `theta` while the 6 x m matrix keeps full rank.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::LevitationError;
use crate::linear_model::{
    CurrentWeighting, KMatrices, Suspension, euler_321, solve_equilibrium, weights_for,
};
use crate::volume::{ChargeQuadrature, VolumeQuadrature, charge_nodes, charge_sum};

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
    /// Quadrature for the exact yaw torque; `None` skips it. The volume
    /// integral over the core is evaluated as the magnetization's surface
    /// charges ([`crate::charge_wrench`], the same integral by the divergence
    /// theorem), with the `axial` and `azimuthal` nodes given (the radial rule
    /// is not needed: the charges sit on the curved face): for the default
    /// 8 x 12 nodes within 1e-12 of the 8 x 5 x 12 volume rule.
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
    /// Exact yaw torque (N m) at the eq.-60 currents (the volume integral over
    /// the core, see [`YawOptions::volume`]): what the paper's model ignores
    /// (zero in the model by construction).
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

    /// The largest `|T_z|` (N m) of the array with the currents frozen at
    /// their 0-degree values over the sweep; `None` when the torque was not
    /// computed ([`YawOptions::volume`] `None`).
    pub fn largest_frozen_torque(&self) -> Option<f64> {
        self.points
            .iter()
            .map(|p| p.frozen_torque_z.map(f64::abs))
            .try_fold(0.0_f64, |m, t| t.map(|t| m.max(t)))
            .filter(|_| !self.points.is_empty())
    }

    /// The largest `|T_z|` (N m) at the eq.-60 currents over the sweep; `None`
    /// when the torque was not computed.
    pub fn largest_exact_torque(&self) -> Option<f64> {
        self.points
            .iter()
            .map(|p| p.exact_torque_z.map(f64::abs))
            .try_fold(0.0_f64, |m, t| t.map(|t| m.max(t)))
            .filter(|_| !self.points.is_empty())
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

/// The most angles a yaw sweep takes (a step of at least `2 pi / 1e6` rad).
pub const MAX_YAW_ANGLES: usize = 1_000_000;

/// The yaw torque `T_z` (N m, body axes) of every coil per ampere on the core
/// at the centroid, turned by `angle` (rad) about `z`: the surface charges of
/// `body` (body coordinates) with weights `weights` in each coil's exact field.
fn coil_yaw_torques(
    system: &Suspension,
    body: &[[f64; 3]],
    weights: &[f64],
    angle: f64,
) -> Result<Vec<f64>, LevitationError> {
    let t = euler_321([0.0, 0.0, angle]);
    let mut r = [[0.0; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = t[j][i];
        }
    }
    let global: Vec<[f64; 3]> = body
        .iter()
        .map(|pb| crate::linear_model::mat3_vec(&r, *pb))
        .collect();
    let mut b = vec![[0.0; 3]; global.len()];
    system
        .array()
        .coils()
        .iter()
        .map(|coil| {
            coil.field_per_ampere_at_points(&global, &mut b)?;
            Ok(charge_sum(&r, body, weights, |n, _| b[n]).torque[2])
        })
        .collect()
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
/// angle, and optionally the exact yaw torque (the volume integral over the
/// core as surface charges, [`YawOptions::volume`]) at the eq.-60 currents and
/// with the currents frozen at their 0-degree values.
///
/// The field is linear in the currents, so the torque at any currents is
/// `T_z = sum_n I_n tau_n(theta)` with `tau_n` the torque of coil `n` per
/// ampere: one field evaluation per coil and charge node per angle serves
/// both columns. The angles run in parallel (rayon); the result does not
/// depend on the thread count.
///
/// Cost: O(N m^3) for N angles (eq. 60), plus N m Q field values (B only) for
/// Q charge nodes: for the example (361 angles, 8 coils, 96 nodes) about 0.3
/// s on one core (the benchmark `yaw`).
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
    let turns = core::f64::consts::TAU / options.step;
    if turns > MAX_YAW_ANGLES as f64 {
        return Err(LevitationError::InvalidParameter {
            owner: "yaw sweep".into(),
            parameter: "step",
            value: options.step,
            valid: "the angle step must give at most 1e6 angles over 360 deg (step >= 6.3e-6 rad)",
        });
    }
    let count = turns.round().max(1.0) as usize;
    let angles: Vec<f64> = (0..=count)
        .map(|i| core::f64::consts::TAU * i as f64 / count as f64)
        .collect();
    let currents: Vec<Vec<f64>> = angles
        .iter()
        .map(|&angle| solve_eq60(system, &k, &w, angle))
        .collect::<Result<_, _>>()?;
    let torques: Option<Vec<Vec<f64>>> = match &options.volume {
        Some(q) => {
            let nodes = ChargeQuadrature {
                axial: q.axial,
                azimuthal: q.azimuthal,
            };
            let (body, weights) = charge_nodes(system.core(), &nodes)?;
            Some(
                angles
                    .par_iter()
                    .map(|&angle| coil_yaw_torques(system, &body, &weights, angle))
                    .collect::<Result<_, _>>()?,
            )
        }
        None => None,
    };
    let frozen = currents.first().cloned().unwrap_or_default();
    let dot = |i: &[f64], t: &[f64]| i.iter().zip(t).map(|(a, b)| a * b).sum::<f64>();
    let mut points = Vec::with_capacity(angles.len());
    for (n, (angle, currents)) in angles.into_iter().zip(currents).enumerate() {
        let utilization = currents
            .iter()
            .zip(&limits)
            .map(|(c, l)| c.abs() / l)
            .fold(0.0, f64::max);
        let tau = torques.as_ref().and_then(|t| t.get(n));
        points.push(YawPoint {
            angle,
            exact_torque_z: tau.map(|t| dot(&currents, t)),
            frozen_torque_z: tau.map(|t| dot(&frozen, t)),
            currents,
            utilization,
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
