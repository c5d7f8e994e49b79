//! Critical speed map (spec 8, fig. 8.15): the undamped natural frequencies of the
//! rotor versus an isotropic support stiffness `k` applied at the bearing nodes.
//!
//! For each `k` of a logarithmic range the planar eigenproblem
//! `(K_shaft + k sum_b e_b e_b^T) phi = omega^2 M phi` is solved on the free DOFs of
//! one plane (the [`crate::planar_modes`] machinery: Cholesky of `M` and the symmetric
//! eigenproblem), without damping and gyroscopics. `K_shaft` is the shaft alone; the
//! rotor's own supports and user elements are replaced by the swept stiffness. At low
//! stiffness the lowest frequencies tend to the rigid-body bounce and tilt modes on
//! the springs (proportional to `sqrt(k)`); at high stiffness to the modes of the
//! shaft pinned at the bearing nodes.

use std::f64::consts::PI;

use faer::Mat;
use rayon::prelude::*;

use crate::element::{DOFS_PER_NODE, NodeId, X, Y};
use crate::error::{Result, RotorError};
use crate::modal::{Plane, generalized_symmetric};
use crate::rotor::Rotor;

/// The most points of a logarithmic sweep (critical speed map, bandwidth
/// sweep): each is an eigenvalue problem, and the results are kept per point.
pub const MAX_SWEEP_POINTS: usize = 1_000_000;

/// Options of [`critical_speed_map`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CriticalSpeedMapOptions {
    /// Lowest support stiffness, N/m (finite, > 0).
    pub stiffness_min: f64,
    /// Highest support stiffness, N/m (> `stiffness_min`).
    pub stiffness_max: f64,
    /// Number of log-spaced stiffness values (>= 2).
    pub points: usize,
    /// Number of lowest modes to track (>= 1).
    pub modes: usize,
    /// Nodes where the stiffness acts; empty: the nodes of the rotor's supports.
    pub bearing_nodes: Vec<NodeId>,
    /// The bending plane (the map of an isotropic rotor is the same in both).
    pub plane: Plane,
}

impl Default for CriticalSpeedMapOptions {
    fn default() -> Self {
        Self {
            stiffness_min: 1e5,
            stiffness_max: 1e9,
            points: 41,
            modes: 4,
            bearing_nodes: Vec::new(),
            plane: Plane::Xz,
        }
    }
}

/// A critical speed map: frequencies of the lowest modes per support stiffness.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CriticalSpeedMap {
    /// Support stiffness values, N/m, ascending.
    pub stiffness: Vec<f64>,
    /// The bearing nodes the stiffness acts at.
    pub bearing_nodes: Vec<NodeId>,
    /// The plane.
    pub plane: Plane,
    /// `frequencies_hz[mode][point]`: undamped natural frequency of mode `mode`
    /// (ascending, 0 = lowest) at `stiffness[point]`, Hz.
    pub frequencies_hz: Vec<Vec<f64>>,
}

/// `points` values from `min` to `max`, equally spaced in `log10`.
pub(crate) fn log_spaced(min: f64, max: f64, points: usize) -> Vec<f64> {
    if points <= 1 {
        return vec![min];
    }
    let (a, b) = (min.log10(), max.log10());
    (0..points)
        .map(|k| {
            if k == points - 1 {
                max
            } else {
                10f64.powf(a + (b - a) * k as f64 / (points - 1) as f64)
            }
        })
        .collect()
}

/// Checks a logarithmic sweep from `lo` to `hi` (`names` are the options' names,
/// `unit` their unit) with `points >= 2` values and `modes >= 1` tracked modes.
pub(crate) fn check_log_sweep(
    names: [&'static str; 2],
    (lo, hi): (f64, f64),
    unit: &str,
    points: usize,
    modes: usize,
) -> Result<()> {
    if !(lo.is_finite() && lo > 0.0) {
        return Err(RotorError::InvalidOption {
            option: names[0],
            value: lo,
            valid: format!("finite and > 0 {unit}"),
        });
    }
    if !(hi.is_finite() && hi > lo) {
        return Err(RotorError::InvalidOption {
            option: names[1],
            value: hi,
            valid: format!("finite and > {} = {lo} {unit}", names[0]),
        });
    }
    if !(2..=MAX_SWEEP_POINTS).contains(&points) {
        return Err(RotorError::InvalidOption {
            option: "points",
            value: points as f64,
            valid: format!(">= 2 and <= {MAX_SWEEP_POINTS}"),
        });
    }
    if modes == 0 {
        return Err(RotorError::InvalidOption {
            option: "modes",
            value: 0.0,
            valid: ">= 1".into(),
        });
    }
    Ok(())
}

/// The critical speed map of `rotor` (spec 8, fig. 8.15).
///
/// Cost: one dense symmetric eigenproblem of the plane, O(n^3) for n = 2 x nodes, per
/// stiffness value, in parallel (rayon).
///
/// Errors: a non-positive or non-finite stiffness bound, `stiffness_max <=
/// stiffness_min`, fewer than 2 points, 0 modes, a bearing node the rotor lacks, no
/// bearing node (none given and the rotor has no supports), a mass matrix that is not
/// positive definite.
pub fn critical_speed_map(
    rotor: &Rotor,
    options: &CriticalSpeedMapOptions,
) -> Result<CriticalSpeedMap> {
    let (lo, hi) = (options.stiffness_min, options.stiffness_max);
    check_log_sweep(
        ["stiffness_min", "stiffness_max"],
        (lo, hi),
        "N/m",
        options.points,
        options.modes,
    )?;
    let mut bearings: Vec<NodeId> = if options.bearing_nodes.is_empty() {
        rotor.supports().iter().map(|s| s.node).collect()
    } else {
        options.bearing_nodes.clone()
    };
    bearings.sort_unstable();
    bearings.dedup();
    if bearings.is_empty() {
        return Err(RotorError::InvalidOption {
            option: "bearing_nodes",
            value: 0.0,
            valid: "at least one node (the rotor has no supports to take them from)".into(),
        });
    }
    let last = rotor.node_count() - 1;
    for (i, b) in bearings.iter().enumerate() {
        if b.0 > last {
            return Err(RotorError::NodeOutOfRange {
                element: format!("bearing node {i}"),
                node: b.0,
                last,
            });
        }
    }
    let [t, r] = options.plane.local_dofs();
    let dofs: Vec<usize> = rotor
        .free_dofs()
        .into_iter()
        .filter(|&d| d % DOFS_PER_NODE == t || d % DOFS_PER_NODE == r)
        .collect();
    let n = dofs.len();
    // Two global matrices; M, K0 and, per rayon thread, K and the eigenproblem's five.
    let threads = rayon::current_num_threads() as u64;
    rotor.check_dense(
        "the critical speed map",
        rotor.ndof(),
        2,
        ambkit_lti::memory::dense_bytes(n, n).saturating_mul(2 + 6 * threads),
    )?;
    let m_full = rotor.mass()?;
    let k_full = rotor.shaft_stiffness()?;
    let m = Mat::from_fn(n, n, |i, j| m_full[(dofs[i], dofs[j])]);
    let k0 = Mat::from_fn(n, n, |i, j| {
        0.5 * (k_full[(dofs[i], dofs[j])] + k_full[(dofs[j], dofs[i])])
    });
    let trans = if options.plane == Plane::Xz { X } else { Y };
    let spring_rows: Vec<usize> = bearings
        .iter()
        .filter_map(|b| dofs.iter().position(|&d| d == b.dof(trans)))
        .collect();
    let stiffness = log_spaced(lo, hi, options.points);
    let count = options.modes.min(n);
    let columns: Vec<Result<Vec<f64>>> = stiffness
        .par_iter()
        .map(|&s| {
            let mut k = k0.clone();
            for &i in &spring_rows {
                k[(i, i)] += s;
            }
            let (vals, _) = generalized_symmetric(&m, &k, count, "critical speed map plane")?;
            Ok(vals
                .iter()
                .map(|&l| l.max(0.0).sqrt() / (2.0 * PI))
                .collect())
        })
        .collect();
    let mut frequencies_hz = vec![vec![0.0; stiffness.len()]; count];
    for (p, col) in columns.into_iter().enumerate() {
        for (mode, f) in col?.into_iter().enumerate() {
            frequencies_hz[mode][p] = f;
        }
    }
    Ok(CriticalSpeedMap {
        stiffness,
        bearing_nodes: bearings,
        plane: options.plane,
        frequencies_hz,
    })
}
