//! Open-loop analysis and LQR design for the linear LGMSS model.

use ambkit_lti::stability::{Stability, StabilityTolerance, classify, overall};
use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::error::LevitationError;
use crate::linear_model::LinearModel;

/// Pose coordinates (state indices 3..6 and 9..12) and their names.
const POSE_STATES: [(usize, &str); 6] = [
    (3, "roll theta_x"),
    (4, "pitch theta_y"),
    (5, "yaw theta_z"),
    (9, "x"),
    (10, "y"),
    (11, "z"),
];

/// One open-loop eigenvalue and the pose coordinate its mode moves most.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OpenLoopMode {
    /// Real part (1/s).
    pub re: f64,
    /// Imaginary part (rad/s).
    pub im: f64,
    /// The dominant pose coordinate (angles weighted by half the core length).
    pub axis: String,
    /// True when the mode is [`Stability::Unstable`].
    pub unstable: bool,
    /// The verdict with the tolerance of [`ambkit_lti::stability`] (scaled to
    /// the balanced `A`): the undamped x, y oscillations and the yaw double
    /// integrator of the paper's model are marginal.
    pub stability: Stability,
}

/// Open-loop characteristics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OpenLoopAnalysis {
    /// All 12 eigenvalues with their axes, sorted by descending real part.
    pub modes: Vec<OpenLoopMode>,
    /// The axes of the unstable modes, without repetition.
    pub unstable_axes: Vec<String>,
    /// Rank of the controllability matrix `[B, AB, ..., A^11 B]` (12 = fully
    /// controllable).
    pub controllability_rank: usize,
    /// The overall open-loop verdict ([`ambkit_lti::stability::overall`]).
    pub stability: Stability,
    /// The tolerances of the verdicts.
    pub tolerance: StabilityTolerance,
}

fn lti_err(context: &str) -> impl FnOnce(ambkit_lti::LtiError) -> LevitationError + '_ {
    move |source| LevitationError::Linear {
        context: context.to_string(),
        source,
    }
}

/// Diagonal state scaling making the model dimensionless: angles by 1 rad,
/// positions by the core half length, rates by `w0` (rad/s).
fn scaling(model: &LinearModel, half_length: f64) -> (Vec<f64>, f64) {
    let w0 = {
        let mut s = 0.0_f64;
        for r in model.a.iter() {
            for x in r {
                s = s.max(x.abs());
            }
        }
        s.sqrt().max(1.0)
    };
    let mut d = vec![1.0; 12];
    for i in 0..3 {
        d[i] = 1.0 / w0;
        d[6 + i] = half_length / w0;
        d[9 + i] = half_length;
    }
    (d, w0)
}

/// Eigenvalues of A with their dominant axes, the controllability rank (on the
/// scaled model, SVD rank with relative tolerance `1e-9`).
/// O(n^3 m).
pub fn open_loop_analysis(
    model: &LinearModel,
    core_length: f64,
) -> Result<OpenLoopAnalysis, LevitationError> {
    let a = model.a_matrix();
    let b = model.b_matrix();
    let half = 0.5 * core_length;
    let eig = ambkit_lti::eigen::eigen(&a).map_err(lti_err("open-loop eigenvalues"))?;
    let tolerance = StabilityTolerance::for_matrix(&a, &eig.values);
    let verdicts = classify(&eig.values, &tolerance);
    let mut modes = Vec::with_capacity(12);
    for (k, v) in eig.values.iter().enumerate() {
        let mut best = (0usize, -1.0);
        for (n, &(i, _)) in POSE_STATES.iter().enumerate() {
            let w = if i < 6 { half } else { 1.0 };
            let mag = eig.vectors[(i, k)].norm() * w;
            if mag > best.1 {
                best = (n, mag);
            }
        }
        modes.push(OpenLoopMode {
            re: v.re,
            im: v.im,
            axis: POSE_STATES[best.0].1.to_string(),
            unstable: verdicts[k] == Stability::Unstable,
            stability: verdicts[k],
        });
    }
    modes.sort_by(|x, y| y.re.total_cmp(&x.re));
    let mut unstable_axes: Vec<String> = Vec::new();
    for m in modes.iter().filter(|m| m.unstable) {
        if !unstable_axes.contains(&m.axis) {
            unstable_axes.push(m.axis.clone());
        }
    }
    // Scaled system for the rank tests: x_s = D^-1 x, t_s = w0 t.
    let (d, w0) = scaling(model, half);
    let as_ = Mat::from_fn(12, 12, |i, j| a[(i, j)] * d[j] / d[i] / w0);
    let bs = {
        let raw = Mat::from_fn(12, b.ncols(), |i, j| b[(i, j)] / d[i] / w0);
        let mut out = raw.clone();
        for j in 0..raw.ncols() {
            let n = (0..12).map(|i| raw[(i, j)].powi(2)).sum::<f64>().sqrt();
            if n > 0.0 {
                for i in 0..12 {
                    out[(i, j)] = raw[(i, j)] / n;
                }
            }
        }
        out
    };
    let m = bs.ncols();
    let mut ctrb = Mat::<f64>::zeros(12, 12 * m);
    let mut block = bs.clone();
    for p in 0..12 {
        let n = (0..12)
            .flat_map(|i| (0..m).map(move |j| (i, j)))
            .map(|(i, j)| block[(i, j)].powi(2))
            .sum::<f64>()
            .sqrt();
        let inv = if n > 0.0 { 1.0 / n } else { 1.0 };
        for i in 0..12 {
            for j in 0..m {
                ctrb[(i, p * m + j)] = block[(i, j)] * inv;
            }
        }
        block = &as_ * &block;
    }
    let sv = ctrb
        .singular_values()
        .map_err(|e| LevitationError::Numerical {
            context: "controllability matrix SVD".into(),
            reason: format!("{e:?}"),
        })?;
    let smax = sv.iter().copied().fold(0.0, f64::max);
    let controllability_rank = sv.iter().filter(|&&s| s > 1e-9 * smax).count();
    Ok(OpenLoopAnalysis {
        modes,
        unstable_axes,
        controllability_rank,
        stability: overall(&verdicts),
        tolerance,
    })
}

/// LQR weights: diagonal `Q` over the 12 states (eq. 30 order) and `R` over
/// the coils (one value for all, or one per coil).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LqrWeights {
    /// Diagonal of `Q` (12 entries, SI units of 1/state^2).
    pub q: Vec<f64>,
    /// Diagonal of `R` (1/A^2): one entry per coil, or a single entry for all.
    pub r: Vec<f64>,
}

impl LqrWeights {
    /// Bryson's rule: `Q_ii = 1 / x_max^2` with 1 mm and 1 degree, rates 10
    /// mm/s and 10 deg/s; `R = 1 / I_max^2`.
    pub fn bryson(current_limit: f64) -> Self {
        let deg = 1f64.to_radians();
        let mut q = vec![0.0; 12];
        for i in 0..3 {
            q[i] = 1.0 / (10.0 * deg).powi(2);
            q[3 + i] = 1.0 / deg.powi(2);
            q[6 + i] = 1.0 / 0.010f64.powi(2);
            q[9 + i] = 1.0 / 0.001f64.powi(2);
        }
        Self {
            q,
            r: vec![1.0 / (current_limit * current_limit)],
        }
    }
}

/// An LQR design for the LGMSS.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LqrDesign {
    /// Gain `K` (m x 12) of `dI = -K dX`, rows per coil.
    pub gain: Vec<Vec<f64>>,
    /// Closed-loop eigenvalues `(re, im)`, sorted by descending real part.
    pub closed_loop: Vec<(f64, f64)>,
    /// True when the closed loop is [`Stability::Stable`]: every eigenvalue's
    /// real part is negative beyond the tolerance of [`ambkit_lti::stability`].
    pub stable: bool,
    /// The closed-loop verdict (scaled to the balanced `A - B K`).
    pub stability: Stability,
    /// Relative Riccati residual.
    pub residual: f64,
    /// The weights used.
    pub weights: LqrWeights,
}

/// LQR (ambkit_lti::lqr::lqr) for the model and weights. Errors on bad
/// weights (wrong count, negative) and when `(A, B)` is not stabilizable.
pub fn design_lqr(model: &LinearModel, weights: &LqrWeights) -> Result<LqrDesign, LevitationError> {
    let m = model.inputs();
    if weights.q.len() != 12 {
        return Err(LevitationError::InvalidParameter {
            owner: "LQR weights".into(),
            parameter: "q",
            value: weights.q.len() as f64,
            valid: "q needs 12 diagonal entries, one per state of eq. 30",
        });
    }
    if weights.r.len() != 1 && weights.r.len() != m {
        return Err(LevitationError::InvalidParameter {
            owner: "LQR weights".into(),
            parameter: "r",
            value: weights.r.len() as f64,
            valid: "r needs one entry for all coils or one per coil",
        });
    }
    if let Some(&bad) = weights.q.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
        return Err(LevitationError::InvalidParameter {
            owner: "LQR weights".into(),
            parameter: "q",
            value: bad,
            valid: "every q entry must be finite and >= 0",
        });
    }
    if let Some(&bad) = weights.r.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
        return Err(LevitationError::InvalidParameter {
            owner: "LQR weights".into(),
            parameter: "r",
            value: bad,
            valid: "every r entry must be finite and > 0",
        });
    }
    let q = Mat::from_fn(12, 12, |i, j| if i == j { weights.q[i] } else { 0.0 });
    let r = Mat::from_fn(m, m, |i, j| {
        if i == j {
            if weights.r.len() == 1 {
                weights.r[0]
            } else {
                weights.r[i]
            }
        } else {
            0.0
        }
    });
    let (a, b) = (model.a_matrix(), model.b_matrix());
    let lqr =
        ambkit_lti::lqr::lqr(&a, &b, &q, &r, None).map_err(lti_err("LQR design for the LGMSS"))?;
    let mut closed_loop: Vec<(f64, f64)> = lqr
        .closed_loop_eigenvalues
        .iter()
        .map(|c| (c.re, c.im))
        .collect();
    closed_loop.sort_by(|x, y| y.0.total_cmp(&x.0));
    let a_cl = &a - &b * &lqr.gain;
    let stability = overall(&classify(
        &lqr.closed_loop_eigenvalues,
        &StabilityTolerance::for_matrix(&a_cl, &lqr.closed_loop_eigenvalues),
    ));
    let stable = stability.is_stable();
    Ok(LqrDesign {
        gain: (0..m)
            .map(|i| (0..12).map(|j| lqr.gain[(i, j)]).collect())
            .collect(),
        closed_loop,
        stable,
        stability,
        residual: lqr.residual,
        weights: weights.clone(),
    })
}
