//! The electrical side of an actuator (spec 2.8, 2.11.2): incremental inductance
//! `L = dlambda/dI`, the motional (back-EMF) term `dlambda/dq`, and the force slew-rate
//! limit for amplifier voltages `|V_i| <= V_sup`.
//!
//! Coil `k` links `lambda_k = N_k sum_b sense_b Phi_b`, so `L = T^T dPhi/dI` (the book's
//! `W R^-1 N`) and `V = L dI/dt + (dlambda/dq) dq/dt` (coil resistance ignored).

use faer::Mat;
use faer::linalg::solvers::Solve;

use crate::error::{MagneticsError, Result};
use crate::linearize::LinearizedActuator;
use crate::network::MagneticNetwork;
use crate::pose::Pose;
use crate::solve::PreparedNetwork;

/// Incremental inductance matrix `L = dlambda/dI` (n_coils x n_coils, H, symmetric) of
/// `net` at `pose` and `currents` (the tangent inductance for saturating iron).
pub fn inductance(net: &MagneticNetwork, pose: &Pose, currents: &[f64]) -> Result<Mat<f64>> {
    Ok(PreparedNetwork::new(net)?
        .sensitivities(pose, currents)?
        .inductance)
}

/// Motional term `dlambda/dq` (n_coils x 6, Wb/m for x, y, z and Wb/rad for rx, ry, rz):
/// the back-EMF of coil `k` is `sum_j (dlambda_k/dq_j) dq_j/dt` (the book's `dL/dt I`).
pub fn motional_linkage(net: &MagneticNetwork, pose: &Pose, currents: &[f64]) -> Result<Mat<f64>> {
    Ok(PreparedNetwork::new(net)?
        .sensitivities(pose, currents)?
        .linkage_per_pose)
}

/// Force slew-rate limits for `|V_i| <= V_sup`, per volt of `V_sup`.
#[derive(Debug, Clone)]
pub struct SlewRateLimit {
    /// The book's least-squares mapping `M = K_i (C^T L^T L C)^-1 C^T L^T`
    /// (components x coils): `df/dt = M V` (spec 2.11.2).
    pub mapping: Mat<f64>,
    /// The book's bound per component, `sum_i |M_ci|`, N/s per V (4.828 I_b/g for the
    /// eight-pole of 2.11.2). It assumes every voltage vector is usable, but voltages
    /// outside the range of `L C` drive currents the selection law does not allow, so
    /// this can exceed what the law achieves.
    pub least_squares: Vec<f64>,
    /// The exact bound along each component axis under the selection law, N/s per V:
    /// the largest `t` with `K_i u = t e_c` and `|L C u|_inf <= 1`, i.e.
    /// `1 / |L C K_i^-1 e_c|_inf` (4 I_b/g for the eight-pole).
    pub exact: Vec<f64>,
}

/// Slew-rate limits from an inductance matrix `inductance` (n_coils square), the control
/// columns `selection` of C (n_coils x m, the bias column removed) and the matching
/// current gain `current_gain` (components x m). The exact bound needs a square,
/// invertible `K_i` (as many controls as components); `Size`/`Singular` errors otherwise.
/// Complexity O(n_coils^2 m + m^3).
pub fn slew_rate_limit(
    inductance: &Mat<f64>,
    selection: &Mat<f64>,
    current_gain: &Mat<f64>,
) -> Result<SlewRateLimit> {
    let n = inductance.nrows();
    if inductance.ncols() != n || selection.nrows() != n {
        return Err(MagneticsError::Size {
            what: "current selection C rows (or inductance columns)".into(),
            found: selection.nrows(),
            expected: n,
        });
    }
    if current_gain.ncols() != selection.ncols() {
        return Err(MagneticsError::Size {
            what: "current gain K_i columns".into(),
            found: current_gain.ncols(),
            expected: selection.ncols(),
        });
    }
    let g = inductance * selection;
    let normal = g.transpose() * &g;
    let x = solve_checked(&normal, &g.transpose().to_owned(), "C^T L^T L C")?;
    let mapping = current_gain * &x;
    let least_squares = (0..mapping.nrows())
        .map(|r| (0..mapping.ncols()).map(|c| mapping[(r, c)].abs()).sum())
        .collect();
    let mut exact = Vec::with_capacity(current_gain.nrows());
    for c in 0..current_gain.nrows() {
        let mut d = vec![0.0; current_gain.nrows()];
        d[c] = 1.0;
        exact.push(exact_slew_rate(inductance, selection, current_gain, &d)?);
    }
    Ok(SlewRateLimit {
        mapping,
        least_squares,
        exact,
    })
}

/// The exact largest force rate along `direction` (N/s per V, scaled so that the
/// result multiplies `V_sup`; `direction` need not be unit: the rate is of the
/// component `t` in `df/dt = t * direction`) for `|V_i| <= 1 V` under the selection law:
/// `1 / |L C K_i^-1 d|_inf`. Requires square invertible `K_i`.
pub fn exact_slew_rate(
    inductance: &Mat<f64>,
    selection: &Mat<f64>,
    current_gain: &Mat<f64>,
    direction: &[f64],
) -> Result<f64> {
    let m = current_gain.ncols();
    if current_gain.nrows() != m {
        return Err(MagneticsError::Size {
            what: "current gain K_i rows (the exact slew bound needs as many force components as controls)".into(),
            found: current_gain.nrows(),
            expected: m,
        });
    }
    if direction.len() != m {
        return Err(MagneticsError::Size {
            what: "slew direction".into(),
            found: direction.len(),
            expected: m,
        });
    }
    let d = Mat::<f64>::from_fn(m, 1, |i, _| direction[i]);
    let u = solve_checked(current_gain, &d, "K_i")?;
    let v = inductance * selection * &u;
    let worst = (0..v.nrows()).map(|i| v[(i, 0)].abs()).fold(0.0, f64::max);
    if worst.is_nan() || worst <= 0.0 {
        return Err(MagneticsError::Singular(
            "the direction needs no coil voltage (L C K_i^-1 d = 0): the slew rate is unbounded"
                .into(),
        ));
    }
    Ok(1.0 / worst)
}

/// Solves `a x = b` by LU, with an error when `a` is (numerically) singular.
fn solve_checked(a: &Mat<f64>, b: &Mat<f64>, what: &str) -> Result<Mat<f64>> {
    let lu = a.partial_piv_lu();
    let u = lu.U();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for i in 0..u.nrows().min(u.ncols()) {
        lo = lo.min(u[(i, i)].abs());
        hi = hi.max(u[(i, i)].abs());
    }
    if a.nrows() == 0 || lo.is_nan() || lo <= 1e-13 * hi {
        return Err(MagneticsError::Singular(format!("{what} is singular")));
    }
    let x = lu.solve(b);
    for i in 0..x.nrows() {
        for j in 0..x.ncols() {
            if !x[(i, j)].is_finite() {
                return Err(MagneticsError::Singular(format!("{what} is singular")));
            }
        }
    }
    Ok(x)
}

impl LinearizedActuator {
    /// Slew-rate limits using the columns `controls` of the selection and current gain
    /// (drop the bias column, as the book does) and the operating-point inductance.
    pub fn slew_rate_limit(&self, controls: &[usize]) -> Result<SlewRateLimit> {
        let m = self.selection.ncols();
        if let Some(&bad) = controls.iter().find(|&&c| c >= m) {
            return Err(MagneticsError::UnknownReference {
                element: "slew-rate controls".into(),
                what: "selection column",
                index: bad,
                count: m,
            });
        }
        let c = Mat::<f64>::from_fn(self.selection.nrows(), controls.len(), |i, j| {
            self.selection[(i, controls[j])]
        });
        let k = Mat::<f64>::from_fn(self.current_gain.nrows(), controls.len(), |i, j| {
            self.current_gain[(i, controls[j])]
        });
        slew_rate_limit(&self.sensitivities.inductance, &c, &k)
    }
}
