//! Linearization of an actuator at an operating point (spec 2.6, 2.10.3, eq. 2.5):
//! current gain `K_i = df/dÎ` and open-loop stiffness `K_x = -df/dq`.
//!
//! **Sign convention:** ambkit's `K_x` is always `-df/dq` (spec 2.6), so the usual
//! destabilizing actuator has a *negative* stiffness. (Spec 2.10.3 writes `df/dx`
//! and chapter 5 prints magnitudes.)
//!
//! The derivatives are analytic. With loop fluxes `phi` solving
//! `M h(M^T phi, q) = M T I` and the tangent `J = M diag(dh/dPhi) M^T`:
//!
//! - `dPhi/dI = M^T J^-1 M T` (the book's `R^-1 N`),
//! - `dPhi/dq = -M^T J^-1 M dh/dq` (the book's `d R^-1 = -R^-1 dR R^-1`),
//! - `df_c = sum_gaps w_c Phi/(mu0 A) dPhi`, `f_c = sum_gaps w_c Phi^2/(2 mu0 A)`.
//!
//! For saturating iron `J` uses the differential reluctivity `dH/dB` at the operating
//! point (tangent linearization). One factorization of `J` (n_l x n_l) serves all
//! `n_coils + 6` right-hand sides: O(n_l^3 + n_l^2 (n_coils + 6) + n_b k (n_coils + 6)).

use faer::Mat;
use faer::linalg::solvers::SolveCore;

use crate::error::{MagneticsError, Result};
use crate::force::{ForceComponent, Wrench};
use crate::material::MU0;
use crate::network::{BranchId, MagneticNetwork};
use crate::pose::Pose;
use crate::solve::{Element, FluxSolution, PreparedNetwork};

/// All first derivatives at an operating point (coil level, all six components and
/// coordinates).
#[derive(Debug, Clone)]
pub struct Sensitivities {
    /// The operating-point solution.
    pub solution: FluxSolution,
    /// The operating-point wrench.
    pub wrench: Wrench,
    /// `df/dI` (6 x n_coils), N/A and N m/A; rows fx..mz.
    pub force_per_current: Mat<f64>,
    /// `df/dq` (6 x 6); rows fx..mz, columns x, y, z, rx, ry, rz (N/m, N/rad, ...).
    pub force_per_pose: Mat<f64>,
    /// Incremental inductance `L = dlambda/dI` (n_coils x n_coils), H; symmetric.
    pub inductance: Mat<f64>,
    /// Motional term `dlambda/dq` (n_coils x 6), Wb/m and Wb/rad: the back-EMF is
    /// `dlambda/dq * dq/dt`.
    pub linkage_per_pose: Mat<f64>,
    /// `dPhi/dI` (n_b x n_coils), Wb/A.
    pub flux_per_current: Mat<f64>,
    /// `dPhi/dq` (n_b x 6), Wb/m and Wb/rad.
    pub flux_per_pose: Mat<f64>,
}

/// An actuator linearized at an operating point (rotor pose and control currents).
#[derive(Debug, Clone)]
pub struct LinearizedActuator {
    /// Rows of `current_gain`, `stiffness` and `force`.
    pub components: Vec<ForceComponent>,
    /// Columns of `stiffness`: pose coordinates (Fx stands for x, Mx for rx, ...).
    pub coordinates: Vec<ForceComponent>,
    /// The current selection `C` (n_coils x n_controls): `I = C Î`.
    pub selection: Mat<f64>,
    /// The control vector `Î_0` at the operating point.
    pub control: Vec<f64>,
    /// The coil currents `I_0 = C Î_0`, A.
    pub currents: Vec<f64>,
    /// Operating-point force components, N or N m (rows as `components`).
    pub force: Vec<f64>,
    /// Current gain `K_i = df/dÎ` (components x controls), N/A.
    pub current_gain: Mat<f64>,
    /// Open-loop stiffness `K_x = -df/dq` (components x coordinates), N/m (negative for
    /// the usual destabilizing actuator).
    pub stiffness: Mat<f64>,
    /// Coil-level gain `df/dI` (components x coils), N/A.
    pub coil_gain: Mat<f64>,
    /// Flux density of every branch at the operating point, T.
    pub flux_density: Vec<f64>,
    /// Flux density of every air gap, T, in branch order.
    pub gap_flux_density: Vec<(BranchId, f64)>,
    /// All derivatives (coil level, six components and coordinates).
    pub sensitivities: Sensitivities,
}

impl PreparedNetwork {
    /// All first derivatives at `pose` and coil `currents` (see the module docs).
    /// Errors as [`PreparedNetwork::solve`].
    pub fn sensitivities(&self, pose: &Pose, currents: &[f64]) -> Result<Sensitivities> {
        let (solution, tangent) = self.solve_with_tangent(pose, currents)?;
        let n_b = self.n_branches();
        let n_c = self.n_coils();
        let n_l = self.loops.len();
        let cols = n_c + 6;
        // Right-hand sides M T (coil columns) and M dh/dq (pose columns).
        let mut rhs = Mat::<f64>::zeros(n_l, cols);
        for (k, links) in self.coil_links.iter().enumerate() {
            for &(b, t) in links {
                for &(l, s) in &self.branch_loops[b] {
                    rhs[(l, k)] += s * t;
                }
            }
        }
        for &b in &self.gaps {
            if let Element::Gap { area, weights, .. } = &self.elements[b] {
                // dh_b/dq_j = Phi_b dg_b/dq_j /(mu0 A), dg/dq_j = -w_j.
                let c = -solution.flux[b] / (MU0 * area);
                for &(l, s) in &self.branch_loops[b] {
                    for j in 0..6 {
                        rhs[(l, n_c + j)] += s * c * weights[j];
                    }
                }
            }
        }
        tangent
            .lu
            .solve_in_place_with_conj(faer::Conj::No, rhs.as_mut());
        let mut dflux = Mat::<f64>::zeros(n_b, cols);
        for b in 0..n_b {
            for &(l, s) in &self.branch_loops[b] {
                for c in 0..cols {
                    dflux[(b, c)] += s * rhs[(l, c)];
                }
            }
        }
        // dPhi/dq = -M^T J^-1 M dh/dq.
        for b in 0..n_b {
            for j in 0..6 {
                dflux[(b, n_c + j)] = -dflux[(b, n_c + j)];
            }
        }
        for b in 0..n_b {
            for c in 0..cols {
                if !dflux[(b, c)].is_finite() {
                    return Err(MagneticsError::Singular(
                        "the tangent loop equations have no finite solution".into(),
                    ));
                }
            }
        }
        let mut dforce = Mat::<f64>::zeros(6, cols);
        for &b in &self.gaps {
            if let Element::Gap { area, weights, .. } = &self.elements[b] {
                let u = solution.flux[b] / (MU0 * area);
                for (i, w) in weights.iter().enumerate() {
                    if *w == 0.0 {
                        continue;
                    }
                    for c in 0..cols {
                        dforce[(i, c)] += w * u * dflux[(b, c)];
                    }
                }
            }
        }
        let mut dlink = Mat::<f64>::zeros(n_c, cols);
        for (k, links) in self.coil_links.iter().enumerate() {
            for &(b, t) in links {
                for c in 0..cols {
                    dlink[(k, c)] += t * dflux[(b, c)];
                }
            }
        }
        // Reciprocity holds exactly in exact arithmetic; symmetrize the rounding.
        let mut inductance = Mat::<f64>::zeros(n_c, n_c);
        for i in 0..n_c {
            for j in 0..n_c {
                inductance[(i, j)] = 0.5 * (dlink[(i, j)] + dlink[(j, i)]);
            }
        }
        let wrench = self.wrench_of(&solution)?;
        Ok(Sensitivities {
            force_per_current: dforce.subcols(0, n_c).to_owned(),
            force_per_pose: dforce.subcols(n_c, 6).to_owned(),
            inductance,
            linkage_per_pose: dlink.subcols(n_c, 6).to_owned(),
            flux_per_current: dflux.subcols(0, n_c).to_owned(),
            flux_per_pose: dflux.subcols(n_c, 6).to_owned(),
            solution,
            wrench,
        })
    }

    /// Linearizes at `pose` and controls `control` (`I = C Î`, `selection` = C is
    /// n_coils x n_controls): `K_i` for `components` (rows) and `K_x = -df/dq` for the
    /// `coordinates` (columns). Errors `Size` on mismatched dimensions, otherwise as
    /// [`PreparedNetwork::solve`].
    pub fn linearize(
        &self,
        pose: &Pose,
        selection: &Mat<f64>,
        control: &[f64],
        components: &[ForceComponent],
        coordinates: &[ForceComponent],
    ) -> Result<LinearizedActuator> {
        if selection.nrows() != self.n_coils() {
            return Err(MagneticsError::Size {
                what: "current selection C (rows = coils)".into(),
                found: selection.nrows(),
                expected: self.n_coils(),
            });
        }
        if control.len() != selection.ncols() {
            return Err(MagneticsError::Size {
                what: "control vector Î (one per column of C)".into(),
                found: control.len(),
                expected: selection.ncols(),
            });
        }
        let currents: Vec<f64> = (0..selection.nrows())
            .map(|i| {
                (0..selection.ncols())
                    .map(|j| selection[(i, j)] * control[j])
                    .sum()
            })
            .collect();
        let sens = self.sensitivities(pose, &currents)?;
        let n_c = self.n_coils();
        let m = selection.ncols();
        let wrench = sens.wrench.to_array();
        let mut coil_gain = Mat::<f64>::zeros(components.len(), n_c);
        let mut current_gain = Mat::<f64>::zeros(components.len(), m);
        let mut stiffness = Mat::<f64>::zeros(components.len(), coordinates.len());
        for (r, comp) in components.iter().enumerate() {
            let i = comp.index();
            for k in 0..n_c {
                coil_gain[(r, k)] = sens.force_per_current[(i, k)];
            }
            for j in 0..m {
                current_gain[(r, j)] = (0..n_c)
                    .map(|k| sens.force_per_current[(i, k)] * selection[(k, j)])
                    .sum();
            }
            for (c, coord) in coordinates.iter().enumerate() {
                stiffness[(r, c)] = -sens.force_per_pose[(i, coord.index())];
            }
        }
        Ok(LinearizedActuator {
            components: components.to_vec(),
            coordinates: coordinates.to_vec(),
            selection: selection.clone(),
            control: control.to_vec(),
            force: components.iter().map(|c| wrench[c.index()]).collect(),
            current_gain,
            stiffness,
            coil_gain,
            flux_density: sens.solution.flux_density.clone(),
            gap_flux_density: sens.solution.gap_flux_density(),
            currents,
            sensitivities: sens,
        })
    }
}

/// Linearizes `net` at `pose` with current selection `selection` (C, coils x controls),
/// controls `control` (Î_0), force `components` as rows; `K_x` columns are the pose
/// coordinates of the same axes (Fx -> x, Mx -> rx). See [`PreparedNetwork::linearize`].
pub fn linearize(
    net: &MagneticNetwork,
    pose: &Pose,
    selection: &Mat<f64>,
    control: &[f64],
    components: &[ForceComponent],
) -> Result<LinearizedActuator> {
    PreparedNetwork::new(net)?.linearize(pose, selection, control, components, components)
}
