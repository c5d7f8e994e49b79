//! Undamped planar modes (spec 8.12): the symmetric pair (M, K) of one plane.

use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, Par, Side};

use crate::element::{ALPHA, BETA, X, Y};
use crate::error::{Result, RotorError};
use crate::rotor::Rotor;

/// A bending plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Plane {
    /// The x-z plane, DOFs `(x, beta)` per node.
    Xz,
    /// The y-z plane, DOFs `(y, alpha)` per node.
    Yz,
}

impl Plane {
    /// The local DOFs (translation, rotation) of this plane in a node.
    pub fn local_dofs(self) -> [usize; 2] {
        match self {
            Plane::Xz => [X, BETA],
            Plane::Yz => [Y, ALPHA],
        }
    }
}

/// Options of [`planar_modes`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlanarModeOptions {
    /// The plane.
    pub plane: Plane,
    /// How many of the lowest modes to return (fewer if the plane has fewer DOFs).
    pub count: usize,
    /// Include the direct support stiffness of the plane (`kxx` or `kyy`, at `speed`) and
    /// user elements; if false, the shaft alone (free-free unless constrained).
    pub supports: bool,
    /// Speed at which support coefficients are evaluated, rad/s.
    pub speed: f64,
}

impl Default for PlanarModeOptions {
    fn default() -> Self {
        Self {
            plane: Plane::Xz,
            count: 8,
            supports: true,
            speed: 0.0,
        }
    }
}

/// Rigid-body modes: an eigenvalue `omega^2` with `|omega^2|` at most this times
/// the largest eigenvalue of the plane is rounding noise of a zero (the symmetric
/// eigensolver errs by about `eps` times the largest; measured 0.1-0.2 `eps` on
/// the bundled rotors) and is reported as exactly 0. For the 60-element pinned
/// beam (largest `omega^2` 2.7e12 rad^2/s^2) that is `omega` below 0.25 rad/s.
pub const RIGID_TOLERANCE: f64 = 100.0 * f64::EPSILON;

/// Mass-normalized undamped planar modes: `Phi^T M Phi = I`, `Phi^T K Phi = Lambda^2`.
#[derive(Debug, Clone)]
pub struct PlanarModes {
    /// The plane.
    pub plane: Plane,
    /// Eigenvalues `omega^2`, ascending, rad^2/s^2; rigid-body modes (within
    /// [`RIGID_TOLERANCE`] of the largest eigenvalue) exactly 0.
    pub eigenvalues: Vec<f64>,
    /// The largest eigenvalue `omega^2` of the plane (all its DOFs, not only the
    /// `count` returned), rad^2/s^2: the scale of [`RIGID_TOLERANCE`].
    pub largest_eigenvalue: f64,
    /// Natural frequencies `sqrt(max(omega^2, 0))`, rad/s (0 for rigid-body modes).
    pub frequencies: Vec<f64>,
    /// Mode shapes as columns, rows ordered as `dofs`.
    pub shapes: Mat<f64>,
    /// Global DOF index (`4 node + local`) of each row of `shapes`.
    pub dofs: Vec<usize>,
}

/// The free DOFs of `plane` (translation and rotation of every node not fixed by a
/// constraint): the number of planar modes the plane has.
pub fn planar_dofs(rotor: &Rotor, plane: Plane) -> usize {
    let [a, b] = plane.local_dofs();
    rotor
        .free_dofs()
        .into_iter()
        .filter(|&d| d % 4 == a || d % 4 == b)
        .count()
}

/// The number of planar modes [`planar_modes`] returns for `requested`: all of
/// them when the plane has fewer ([`planar_dofs`]).
pub fn retained_modes(rotor: &Rotor, plane: Plane, requested: usize) -> usize {
    requested.min(planar_dofs(rotor, plane))
}

/// The lowest undamped modes of one plane, without damping and gyroscopics (spec 8.12).
///
/// Solves `K phi = omega^2 M phi` on the free DOFs of the plane by Cholesky `M = L L^T`
/// and the symmetric eigenproblem of `L^-1 K L^-T` (faer self-adjoint eigen). Cost:
/// O(n^3) for n = 2 x nodes planar DOFs; a banded Lanczos for the lowest modes would
/// replace this for very fine meshes.
///
/// Errors: `count` of 0; a mass matrix that is not positive definite; no convergence.
pub fn planar_modes(rotor: &Rotor, options: &PlanarModeOptions) -> Result<PlanarModes> {
    if options.count == 0 {
        return Err(RotorError::InvalidOption {
            option: "count",
            value: 0.0,
            valid: ">= 1".into(),
        });
    }
    let free = rotor.free_dofs();
    let [a, b] = options.plane.local_dofs();
    let dofs: Vec<usize> = free
        .into_iter()
        .filter(|&d| d % 4 == a || d % 4 == b)
        .collect();
    let n = dofs.len();
    // The two global matrices, then M, K, L^-1 K, A, its symmetric part and
    // the eigenvectors of the plane: all dense.
    rotor.check_dense(
        "the planar eigenproblem (spec 8.12)",
        rotor.ndof(),
        2,
        ambkit_lti::memory::dense_bytes(n, n).saturating_mul(6),
    )?;
    let m_full = rotor.mass()?;
    let k_full = if options.supports {
        rotor.stiffness(options.speed)?
    } else {
        rotor.shaft_stiffness()?
    };
    let m = Mat::from_fn(n, n, |i, j| m_full[(dofs[i], dofs[j])]);
    let k = Mat::from_fn(n, n, |i, j| {
        0.5 * (k_full[(dofs[i], dofs[j])] + k_full[(dofs[j], dofs[i])])
    });
    let (eigenvalues, shapes, largest_eigenvalue) =
        generalized_symmetric_with_largest(&m, &k, options.count, "x-z or y-z plane")?;
    let frequencies = eigenvalues.iter().map(|&l| l.max(0.0).sqrt()).collect();
    Ok(PlanarModes {
        plane: options.plane,
        eigenvalues,
        largest_eigenvalue,
        frequencies,
        shapes,
        dofs,
    })
}

/// Lowest `count` eigenpairs of `K phi = lambda M phi` (M symmetric positive definite,
/// K symmetric), mass-normalized, rigid-body eigenvalues snapped to 0
/// ([`RIGID_TOLERANCE`]). Cost O(n^3).
pub(crate) fn generalized_symmetric(
    m: &Mat<f64>,
    k: &Mat<f64>,
    count: usize,
    what: &'static str,
) -> Result<(Vec<f64>, Mat<f64>)> {
    let (values, phi, _) = generalized_symmetric_with_largest(m, k, count, what)?;
    Ok((values, phi))
}

/// [`generalized_symmetric`] with the largest eigenvalue of the pencil.
pub(crate) fn generalized_symmetric_with_largest(
    m: &Mat<f64>,
    k: &Mat<f64>,
    count: usize,
    what: &'static str,
) -> Result<(Vec<f64>, Mat<f64>, f64)> {
    let n = m.nrows();
    let llt = m
        .llt(Side::Lower)
        .map_err(|_| RotorError::MassNotPositiveDefinite { what })?;
    let l = llt.L();
    // A = L^-1 K L^-T: Y = L^-1 K, then A = L^-1 Y^T (K symmetric).
    let mut y = k.clone();
    solve_lower_triangular_in_place(l, y.as_mut(), Par::Seq);
    let mut a = y.transpose().to_owned();
    solve_lower_triangular_in_place(l, a.as_mut(), Par::Seq);
    let a = Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let evd = a
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| RotorError::NoConvergence {
            algorithm: "symmetric eigensolver",
            iterations: 0,
            detail: format!("{n} planar DOFs"),
        })?;
    let count = count.min(n);
    let s = evd.S();
    let largest = (0..n)
        .map(|i| s.column_vector()[i].abs())
        .fold(0.0, f64::max);
    let values: Vec<f64> = (0..count)
        .map(|i| {
            let v = s.column_vector()[i];
            if v.abs() <= RIGID_TOLERANCE * largest {
                0.0
            } else {
                v
            }
        })
        .collect();
    let mut phi = evd.U().subcols(0, count).to_owned();
    solve_upper_triangular_in_place(l.transpose(), phi.as_mut(), Par::Seq);
    Ok((values, phi, largest))
}
