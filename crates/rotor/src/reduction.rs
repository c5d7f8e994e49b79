//! Modal truncation (spec 8.12): the rotor in the coordinates of its lowest undamped
//! planar modes.
//!
//! With `Phi` the mass-normalized planar modes of the pair (M, K) (`Phi^T M Phi = I`,
//! `Phi^T K Phi = Lambda^2`), physical displacements are `w = Phi_m q_m` on the retained
//! (master) modes; the truncated (slave) modes are dropped under the assumptions of
//! 8.12.1 (`B_s`, `C_sm`, `G_sm` ~ 0). The reduced model is
//! `q'' + (C_mm + Omega G_mm) q' + Lambda_mm^2 q = B_m f` with `C_mm = Phi_m^T C Phi_m`,
//! `G_mm = Phi_m^T G Phi_m`, `B_m = Phi_m^T`. The matrix `Phi_m` (`Phi T_m` in the
//! notation of 8.12, printed there as `Phi^-1 T_m`) is what the text calls the *modal
//! interpolation matrix*: it interpolates all physical DOFs from the few modal ones.

use faer::Mat;
use faer::linalg::solvers::Solve;
use num_complex::Complex64;

use crate::banded::BandLu;
use crate::damped::state_matrix;
use crate::error::{Result, RotorError};
use crate::modal::{PlanarModeOptions, Plane, RIGID_TOLERANCE, planar_modes};
use crate::rotor::{Rotor, RotorMatrices};

/// Options of [`modal_reduction`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ModalReductionOptions {
    /// Retained (master) modes per plane, lowest first.
    pub modes: usize,
    /// Compute the planar modes with the supports' direct stiffness (`true`), or of the
    /// free-free shaft (`false`, spec 8.12's choice). Either way the reduced stiffness is
    /// `Phi_m^T K Phi_m` of the full `K`, supports included.
    pub supported_modes: bool,
}

impl Default for ModalReductionOptions {
    fn default() -> Self {
        Self {
            modes: 8,
            supported_modes: false,
        }
    }
}

/// A modally reduced rotor at one spin speed. Reduced coordinates are
/// `[q_x (modes of the x-z plane); q_y (modes of the y-z plane)]`.
#[derive(Debug, Clone)]
pub struct ReducedRotor {
    /// Spin speed, rad/s.
    pub speed: f64,
    /// Natural frequencies of the retained x-z and then y-z planar modes, rad/s.
    pub frequencies: Vec<f64>,
    /// The modal interpolation matrix `Phi_m` (free DOFs x reduced coordinates):
    /// physical displacements `w = Phi_m q`.
    pub interpolation: Mat<f64>,
    /// Reduced mass `Phi_m^T M Phi_m` (the identity up to rounding).
    pub m: Mat<f64>,
    /// Reduced stiffness `Phi_m^T K(speed) Phi_m`.
    pub k: Mat<f64>,
    /// Reduced damping `Phi_m^T C(speed) Phi_m`.
    pub c: Mat<f64>,
    /// Reduced gyroscopic matrix per unit speed `Phi_m^T G Phi_m`.
    pub g: Mat<f64>,
    /// Global DOF of each row of `interpolation`.
    pub free: Vec<usize>,
}

/// Reduces `rotor` at `speed` (rad/s) onto its lowest `options.modes` planar modes per
/// plane (spec 8.12.2).
///
/// Errors: `modes` 0; a mass matrix that is not positive definite; the eigensolver
/// failing. Cost: O(n^3) for the planar eigenproblems (dense), O(n m^2) to project.
pub fn modal_reduction(
    rotor: &Rotor,
    speed: f64,
    options: &ModalReductionOptions,
) -> Result<ReducedRotor> {
    if options.modes == 0 {
        return Err(RotorError::InvalidOption {
            option: "modes",
            value: 0.0,
            valid: ">= 1".into(),
        });
    }
    let mat = rotor.matrices(speed)?;
    let nf = mat.free.len();
    let mut index = vec![usize::MAX; mat.ndof];
    for (i, &g) in mat.free.iter().enumerate() {
        index[g] = i;
    }
    let mut columns: Vec<Vec<f64>> = Vec::new();
    let mut frequencies = Vec::new();
    let mut scales = Vec::new();
    for plane in [Plane::Xz, Plane::Yz] {
        let pm = planar_modes(
            rotor,
            &PlanarModeOptions {
                plane,
                count: options.modes,
                supports: options.supported_modes,
                speed,
            },
        )?;
        for c in 0..pm.shapes.ncols() {
            let mut col = vec![0.0; nf];
            for (r, &g) in pm.dofs.iter().enumerate() {
                col[index[g]] = pm.shapes[(r, c)];
            }
            columns.push(col);
            frequencies.push(pm.frequencies[c]);
            scales.push(pm.largest_eigenvalue);
        }
    }
    let phi = Mat::from_fn(nf, columns.len(), |i, j| columns[j][i]);
    let project = |a: &Mat<f64>| phi.transpose() * (a * &phi);
    // A rigid-body mode of the full K (its projected stiffness is rounding noise,
    // within RIGID_TOLERANCE of the plane's largest eigenvalue) has K phi = 0: its
    // row and column of the reduced K are exactly 0, so the plant has exact poles at
    // the origin instead of noise (0.00017 Hz with 4 % "damping").
    let mut k = project(&mat.k);
    for i in 0..k.nrows() {
        if k[(i, i)].abs() <= RIGID_TOLERANCE * scales[i] {
            for j in 0..k.ncols() {
                k[(i, j)] = 0.0;
                k[(j, i)] = 0.0;
            }
        }
    }
    Ok(ReducedRotor {
        speed,
        frequencies,
        m: project(&mat.m),
        k,
        c: project(&mat.c),
        g: project(&mat.g),
        interpolation: phi,
        free: mat.free,
    })
}

impl ReducedRotor {
    /// Number of reduced coordinates (retained modes of both planes).
    pub fn order(&self) -> usize {
        self.m.nrows()
    }

    /// The reduced matrices in the form of [`RotorMatrices`] (rows are modal coordinates,
    /// `free` lists 0..order), for [`state_matrix`] and closed-loop assembly.
    pub fn matrices(&self) -> RotorMatrices {
        RotorMatrices {
            speed: self.speed,
            m: self.m.clone(),
            k: self.k.clone(),
            c: self.c.clone(),
            g: self.g.clone(),
            free: (0..self.order()).collect(),
            ndof: self.order(),
        }
    }

    /// The input matrix `B_m = Phi_m^T` restricted to forces at the given global DOFs
    /// (order x dofs). Errors: a DOF that is constrained or out of range.
    pub fn input_matrix(&self, dofs: &[usize]) -> Result<Mat<f64>> {
        let rows = self.rows(dofs)?;
        Ok(Mat::from_fn(self.order(), rows.len(), |i, j| {
            self.interpolation[(rows[j], i)]
        }))
    }

    fn rows(&self, dofs: &[usize]) -> Result<Vec<usize>> {
        dofs.iter()
            .map(|&d| {
                self.free
                    .iter()
                    .position(|&g| g == d)
                    .ok_or_else(|| RotorError::InvalidOption {
                        option: "dof",
                        value: d as f64,
                        valid: "a free global DOF of the rotor (4 node + [x, y, alpha, beta])"
                            .into(),
                    })
            })
            .collect()
    }

    /// All eigenvalues of the reduced first-order model, sorted by `|Im|` then `Re`.
    /// Cost O(order^3).
    pub fn eigenvalues(&self) -> Result<Vec<Complex64>> {
        let a = state_matrix(&self.matrices())?;
        let mut v = ambkit_lti::eigen::eigenvalues(&a)?;
        v.sort_by(|a, b| {
            (a.im.abs(), a.re)
                .partial_cmp(&(b.im.abs(), b.re))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        Ok(v)
    }

    /// Receptance `w_output / f_input` at the excitation frequency `omega` (rad/s) of the
    /// reduced model: `Phi_out (K - omega^2 M + j omega (C + Omega G))^-1 Phi_in^T`.
    /// Cost O(order^3). Errors: bad DOFs; a singular dynamic stiffness.
    pub fn receptance(&self, omega: f64, input: usize, output: usize) -> Result<Complex64> {
        let rows = self.rows(&[input, output])?;
        let r = self.order();
        let jw = Complex64::new(0.0, omega);
        let z = Mat::from_fn(r, r, |i, j| {
            Complex64::new(self.k[(i, j)] - omega * omega * self.m[(i, j)], 0.0)
                + jw * (self.c[(i, j)] + self.speed * self.g[(i, j)])
        });
        let b = Mat::from_fn(r, 1, |i, _| {
            Complex64::new(self.interpolation[(rows[0], i)], 0.0)
        });
        let x = z.partial_piv_lu().solve(&b);
        let mut out = Complex64::new(0.0, 0.0);
        for i in 0..r {
            out += self.interpolation[(rows[1], i)] * x[(i, 0)];
        }
        if !out.is_finite() {
            return Err(RotorError::Singular {
                what: format!("reduced dynamic stiffness at {omega} rad/s"),
                pivot: 0,
                size: r,
                value: 0.0,
            });
        }
        Ok(out)
    }
}

/// Receptance `w_output / f_input` of the full model at excitation frequency `omega`
/// (rad/s), by a banded complex solve of `(K - omega^2 M + j omega D) w = e_input`:
/// the direct reference for the modal methods. Cost O(n b^2).
///
/// Errors: a DOF that is constrained or out of range; a singular dynamic stiffness.
pub fn receptance(
    matrices: &RotorMatrices,
    omega: f64,
    input: usize,
    output: usize,
) -> Result<Complex64> {
    let pos = |d: usize| {
        matrices
            .free
            .iter()
            .position(|&g| g == d)
            .ok_or_else(|| RotorError::InvalidOption {
                option: "dof",
                value: d as f64,
                valid: "a free global DOF of the rotor".into(),
            })
    };
    let (i, o) = (pos(input)?, pos(output)?);
    let sp = matrices.to_sparse();
    let (kl, ku) = [sp.m.bandwidth(), sp.k.bandwidth(), sp.d.bandwidth()]
        .into_iter()
        .fold((0, 0), |(a, b), (c, d)| (a.max(c), b.max(d)));
    let one = Complex64::new(1.0, 0.0);
    let lu = BandLu::<Complex64>::factor_combination(
        sp.m.n(),
        kl,
        ku,
        &[
            (&sp.k, one),
            (&sp.m, Complex64::new(-omega * omega, 0.0)),
            (&sp.d, Complex64::new(0.0, omega)),
        ],
        true,
        &|| format!("dynamic stiffness K - w^2 M + j w D at w = {omega} rad/s"),
    )?;
    let mut b = vec![Complex64::new(0.0, 0.0); sp.m.n()];
    b[i] = one;
    lu.solve_in_place(&mut b);
    Ok(b[o])
}
