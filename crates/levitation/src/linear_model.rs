//! The 6-DOF linear model of the LGMSS (Groom, NASA TM-112868, eqs. 11-54):
//! K matrices, equilibrium currents by the generalized inverse, and the state
//! matrices `A` (eq. 39 with `W2`, eq. 40) and `B` (eq. 48).
//!
//! Frames: the inertial frame has its origin at the nominal core centroid, `z`
//! up, the coil top faces below at `z = -h`. At a yaw angle `theta_0` the model
//! is written in the *reference frame* turned by `theta_0` about `z` (the
//! nominal core axes): `x` along the core axis, `y` across it. At `theta_0 = 0`
//! this is the paper's frame.
//!
//! Derivation (checked against volume integration in `tests/volume_check.rs`):
//! with `T_m = I - [theta]x` to first order, `M = T_m^T M_bar`,
//! `T_bar = v M_z (-B_bar_y, B_bar_x, c_z B_bar_(xy)z)` and
//! `F_bar = v T_m [dB] T_m^T M_bar`, all fields taken at the displaced centroid.
//! The rotation terms of `T_z` are `c_z (theta_x (B_(xz)z - B_(xy)y) + theta_y
//! (B_(xx)y - B_(yz)z) + theta_z (B_(yy)z - B_(xx)z))`, as in row 3 of eq. 39 and
//! eq. 57 (eq. 17 misprints the last two). The position columns of row 3 are
//! third-order gradients and are zero within the paper's second-order expansion.

use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::array::CoilArray;
use crate::coil::Coil;
use crate::error::LevitationError;
use crate::field::FieldExpansion;
use crate::magnet::MagnetCore;

/// The state order of eq. 30.
pub const STATE_NAMES: [&str; 12] = [
    "Omega_x", "Omega_y", "Omega_z", "theta_x", "theta_y", "theta_z", "V_x", "V_y", "V_z", "x",
    "y", "z",
];

/// The controlled fields of eq. 54, in its row order.
pub const CONTROLLED_FIELDS: [&str; 6] = ["B_x", "B_y", "B_xz", "B_yz", "B_zz", "B_(xy)z"];

/// What each controlled field of [`CONTROLLED_FIELDS`] produces (eqs. 11-23).
pub const CONTROLLED_EFFECTS: [&str; 6] = [
    "the pitch torque T_y (eq. 12), so pitch cannot be controlled",
    "the roll torque T_x (eq. 11), so roll cannot be controlled",
    "the force F_x (eq. 21), so x cannot be controlled",
    "the force F_y (eq. 22), so y cannot be controlled",
    "the lift F_z (eq. 23), so the core cannot be levitated",
    "the yaw torque T_z = v M c_z B_(xy)z (eq. 13), so yaw is uncontrollable",
];

/// A 3x3 rotation as rows.
pub type Rotation = [[f64; 3]; 3];

/// The inertial-to-body transformation `[T_m]` of a 3-2-1 (z, y, x) Euler
/// sequence with angles `[theta_x, theta_y, theta_z]` (rad): `T_m = R_x R_y R_z`
/// with `R_z = [[c, s, 0], [-s, c, 0], [0, 0, 1]]` (eq. 55) and likewise for x,
/// y. To first order `T_m = I - [theta]x`.
pub fn euler_321(angles: [f64; 3]) -> Rotation {
    let (sx, cx) = angles[0].sin_cos();
    let (sy, cy) = angles[1].sin_cos();
    let (sz, cz) = angles[2].sin_cos();
    let rx = [[1.0, 0.0, 0.0], [0.0, cx, sx], [0.0, -sx, cx]];
    let ry = [[cy, 0.0, -sy], [0.0, 1.0, 0.0], [sy, 0.0, cy]];
    let rz = [[cz, sz, 0.0], [-sz, cz, 0.0], [0.0, 0.0, 1.0]];
    mat3_mul(&mat3_mul(&rx, &ry), &rz)
}

pub(crate) fn mat3_mul(a: &Rotation, b: &Rotation) -> Rotation {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

#[inline]
pub(crate) fn mat3_vec(a: &Rotation, v: [f64; 3]) -> [f64; 3] {
    let row = |i: usize| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2];
    [row(0), row(1), row(2)]
}

#[inline]
pub(crate) fn mat3_t_vec(a: &Rotation, v: [f64; 3]) -> [f64; 3] {
    let column = |i: usize| a[0][i] * v[0] + a[1][i] * v[1] + a[2][i] * v[2];
    [column(0), column(1), column(2)]
}

/// The expansion expressed in a frame whose axes are the rows of `r`
/// (`B' = R B`, `[dB]' = R [dB] R^T`, `B'_(ij)k = R_ia R_jb R_kc B_(ab)c`).
pub fn rotate_expansion(e: &FieldExpansion, r: &Rotation) -> FieldExpansion {
    let mut out = FieldExpansion::zero();
    out.b = mat3_vec(r, e.b);
    for i in 0..3 {
        for j in 0..3 {
            let mut s = 0.0;
            for a in 0..3 {
                for b in 0..3 {
                    s += r[i][a] * r[j][b] * e.gradient[a][b];
                }
            }
            out.gradient[i][j] = s;
            for k in 0..3 {
                let mut t = 0.0;
                for a in 0..3 {
                    for b in 0..3 {
                        for c in 0..3 {
                            t += r[i][a] * r[j][b] * r[k][c] * e.second_gradient[a][b][c];
                        }
                    }
                }
                out.second_gradient[i][j][k] = t;
            }
        }
    }
    out
}

/// The six controlled components of eq. 54 from an expansion, in
/// [`CONTROLLED_FIELDS`] order.
pub fn controlled_components(e: &FieldExpansion) -> [f64; 6] {
    [
        e.b[0],
        e.b[1],
        e.gradient[0][2],
        e.gradient[1][2],
        e.gradient[2][2],
        e.second_gradient[0][1][2],
    ]
}

/// A core levitated above a coil array: the physical system of the paper.
///
/// The array is given in the inertial frame with the core centroid at the
/// origin (coil top faces below it, at `z = -h`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Suspension {
    array: CoilArray,
    core: MagnetCore,
    gravity: f64,
    height: f64,
}

/// Highest z (m) reached by a coil's winding.
fn coil_top(c: &Coil) -> f64 {
    let n = c.pose().axis();
    let (_, ro) = c.winding().radial_extent();
    let nz = n[2].abs().min(1.0);
    c.pose().centre()[2] + 0.5 * c.winding().height() * nz + ro * (1.0 - nz * nz).sqrt()
}

/// Points on the core surface and inside it (body frame), for the overlap test.
fn core_probe_points(core: &MagnetCore) -> Vec<[f64; 3]> {
    let (a, l) = (core.radius(), core.length());
    let mut pts = vec![[0.0; 3]];
    for ia in 0..=8 {
        let x = -0.5 * l + l * ia as f64 / 8.0;
        for k in 0..24 {
            let phi = core::f64::consts::TAU * k as f64 / 24.0;
            for rho in [0.5 * a, a] {
                pts.push([x, rho * phi.cos(), rho * phi.sin()]);
            }
        }
        pts.push([x, 0.0, 0.0]);
    }
    pts
}

impl Suspension {
    /// The system, checked: `gravity` (m/s^2) finite and >= 0, the centroid
    /// strictly above every coil (suspension height `h > 0`), and no part of the
    /// core inside any coil (bore or winding) at any yaw angle.
    pub fn new(array: CoilArray, core: MagnetCore, gravity: f64) -> Result<Self, LevitationError> {
        if !(gravity.is_finite() && gravity >= 0.0) {
            return Err(LevitationError::InvalidParameter {
                owner: "suspension".into(),
                parameter: "gravity",
                value: gravity,
                valid: "gravity must be finite and >= 0 m/s^2",
            });
        }
        let top = array
            .coils()
            .iter()
            .map(coil_top)
            .fold(f64::NEG_INFINITY, f64::max);
        let height = 0.0 - top;
        for (n, c) in array.coils().iter().enumerate() {
            let (_, ro) = c.winding().radial_extent();
            let half = 0.5 * c.winding().height();
            for yaw in [0.0, 0.25, 0.5, 0.75].map(|q| q * core::f64::consts::PI) {
                let t = euler_321([0.0, 0.0, yaw]);
                for p in core_probe_points(&core) {
                    let g = mat3_t_vec(&t, p);
                    let local = c.pose().to_local(g);
                    let rho = local[0].hypot(local[1]);
                    if rho < ro && local[2].abs() < half {
                        return Err(LevitationError::CoreInsideCoil {
                            coil: format!("#{} '{}'", n + 1, c.name()),
                            centroid: [0.0; 3],
                            reason: format!(
                                "core point {g:?} m is {rho} m from the coil axis (outer winding radius {ro} m) and {} m along it (half height {half} m)",
                                local[2]
                            ),
                        });
                    }
                }
            }
        }
        if height.is_nan() || height <= 0.0 {
            return Err(LevitationError::InvalidParameter {
                owner: "suspension".into(),
                parameter: "suspension height",
                value: height,
                valid: "the core centroid must be above the coil top faces: h > 0 m (the paper's h is the centroid-to-top-plane distance)",
            });
        }
        Ok(Self {
            array,
            core,
            gravity,
            height,
        })
    }

    /// The documented eight-coil configuration of issue 6, item 8, at
    /// suspension height `h` (m), with the example core and `g = 9.81`.
    pub fn lgmss_example(height: f64) -> Result<Self, LevitationError> {
        Self::new(
            CoilArray::lgmss_eight_coil(height)?,
            MagnetCore::lgmss_example(),
            9.81,
        )
    }

    /// The coil array (inertial frame, core centroid at the origin).
    pub fn array(&self) -> &CoilArray {
        &self.array
    }
    /// The core.
    pub fn core(&self) -> &MagnetCore {
        &self.core
    }
    /// Gravity `g` (m/s^2).
    pub fn gravity(&self) -> f64 {
        self.gravity
    }
    /// Suspension height `h` (m): centroid to the highest coil top face.
    pub fn height(&self) -> f64 {
        self.height
    }
    /// The same system with another core (same array and gravity).
    pub fn with_core(&self, core: MagnetCore) -> Result<Self, LevitationError> {
        Self::new(self.array.clone(), core, self.gravity)
    }
    /// Required `B_zz = m_c g / (v M)` (T/m) of eq. 51.
    pub fn required_bzz(&self) -> f64 {
        self.core.mass() * self.gravity / self.core.moment()
    }

    /// Fields and gradients per ampere of every coil at the centroid, in the
    /// reference frame turned by `yaw` (rad) about `z`. O(m).
    pub fn expansions_per_ampere(&self, yaw: f64) -> Result<Vec<FieldExpansion>, LevitationError> {
        let r = euler_321([0.0, 0.0, yaw]);
        Ok(self
            .array
            .expansion_per_ampere([0.0; 3])?
            .iter()
            .map(|e| rotate_expansion(e, &r))
            .collect())
    }
}

/// How the equilibrium currents are chosen among all that satisfy eq. 54.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub enum CurrentWeighting {
    /// Minimum `sum I_n^2`: the generalized (Moore-Penrose) inverse of the paper.
    #[default]
    MinimumNorm,
    /// Minimum `sum w_n I_n^2` with one weight `w_n > 0` per coil.
    Weighted(Vec<f64>),
    /// Minimum `sum (I_n / I_max,n)^2`: currents relative to each coil's limit.
    RelativeToLimits,
}

/// The solution of `K I = target` of least (weighted) norm, with rank checks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EquilibriumSolution {
    /// Currents (A), one per coil.
    pub currents: Vec<f64>,
    /// Singular values of the row-scaled, weighted K (T/A), descending.
    pub singular_values: Vec<f64>,
}

/// Solves `rows I = target` (6 rows) for the least weighted-norm current.
/// Rows are scaled by `h^order` so that B, gradient and second-gradient rows are
/// comparable; rank is full when every singular value exceeds `1e-9` of the
/// largest. `names`/`effects` name the rows for the error. O(m^3) (SVD).
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve_equilibrium(
    rows: &[Vec<f64>; 6],
    target: [f64; 6],
    orders: [i32; 6],
    length: f64,
    weights: &[f64],
    names: &[&str; 6],
    effects: &[&str; 6],
    at: &str,
) -> Result<EquilibriumSolution, LevitationError> {
    let m = weights.len();
    let scale: Vec<f64> = orders.iter().map(|&o| length.powi(o)).collect();
    let inv_sqrt_w: Vec<f64> = weights.iter().map(|w| 1.0 / w.sqrt()).collect();
    let k = Mat::<f64>::from_fn(6, m, |i, j| rows[i][j] * scale[i] * inv_sqrt_w[j]);
    let svd = k.svd().map_err(|e| LevitationError::Numerical {
        context: "SVD of the K matrix (eq. 54)".into(),
        reason: format!("{e:?}"),
    })?;
    let s: Vec<f64> = svd.S().column_vector().iter().copied().collect();
    let smax = s.first().copied().unwrap_or(0.0);
    let tol = 1e-9 * smax;
    let rank = s.iter().filter(|&&x| x > tol && x > 0.0).count();
    if rank < 6 {
        // Left null direction: column `rank` of U (6x6).
        let u = svd.U();
        let col: Vec<f64> = (0..6).map(|i| u[(i, rank.min(5))]).collect();
        let (imax, vmax) = col.iter().enumerate().fold((0, 0.0_f64), |acc, (i, &v)| {
            if v.abs() > acc.1 { (i, v.abs()) } else { acc }
        });
        let (missing, consequence) = if vmax > 0.99 {
            (names[imax].to_string(), effects[imax].to_string())
        } else {
            let terms: Vec<String> = col
                .iter()
                .enumerate()
                .filter(|(_, v)| v.abs() > 1e-3)
                .map(|(i, v)| format!("{v:+.3} {}", names[i]))
                .collect();
            (
                format!(
                    "the combination {} (rows scaled by h^order)",
                    terms.join(" ")
                ),
                format!("mostly {}", effects[imax]),
            )
        };
        return Err(LevitationError::RankDeficient {
            rank,
            required: 6,
            missing,
            consequence,
            at: at.to_string(),
            sigma_min: s
                .get(rank.min(s.len().saturating_sub(1)))
                .copied()
                .unwrap_or(0.0),
            sigma_max: smax,
        });
    }
    // J = V S^-1 U^T b_scaled ; I = W^-1/2 J.
    let u = svd.U();
    let v = svd.V();
    let bs: Vec<f64> = (0..6).map(|i| target[i] * scale[i]).collect();
    let mut coef = [0.0; 6];
    for (r, c) in coef.iter_mut().enumerate() {
        let dot: f64 = (0..6).map(|i| u[(i, r)] * bs[i]).sum();
        *c = dot / s[r];
    }
    let currents: Vec<f64> = (0..m)
        .map(|j| inv_sqrt_w[j] * (0..6).map(|r| v[(j, r)] * coef[r]).sum::<f64>())
        .collect();
    if currents.iter().any(|c| !c.is_finite()) {
        return Err(LevitationError::Numerical {
            context: "equilibrium currents (eq. 54)".into(),
            reason: "the generalized inverse produced a non-finite current".into(),
        });
    }
    Ok(EquilibriumSolution {
        currents,
        singular_values: s,
    })
}

/// Weights per coil for a weighting rule.
pub(crate) fn weights_for(
    array: &CoilArray,
    weighting: &CurrentWeighting,
) -> Result<Vec<f64>, LevitationError> {
    match weighting {
        CurrentWeighting::MinimumNorm => Ok(vec![1.0; array.len()]),
        CurrentWeighting::RelativeToLimits => Ok(array
            .current_limits()
            .iter()
            .map(|l| 1.0 / (l * l))
            .collect()),
        CurrentWeighting::Weighted(w) => {
            if w.len() != array.len() {
                return Err(LevitationError::CurrentCountMismatch {
                    expected: array.len(),
                    got: w.len(),
                });
            }
            if let Some(&bad) = w.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
                return Err(LevitationError::InvalidParameter {
                    owner: "current weighting".into(),
                    parameter: "weight",
                    value: bad,
                    valid: "every current weight must be finite and > 0",
                });
            }
            Ok(w.clone())
        }
    }
}

/// The K matrices of eq. 54 (and the two extra rows eq. 60 needs), one entry
/// per coil, in the model's reference frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KMatrices {
    /// `K_x` (T/A).
    pub bx: Vec<f64>,
    /// `K_y` (T/A).
    pub by: Vec<f64>,
    /// `K_xz` (T/m/A).
    pub bxz: Vec<f64>,
    /// `K_yz` (T/m/A).
    pub byz: Vec<f64>,
    /// `K_zz` (T/m/A).
    pub bzz: Vec<f64>,
    /// `K_(xy)z` (T/m^2/A).
    pub bxyz: Vec<f64>,
    /// `K_(xx)z` (T/m^2/A), used by eq. 60.
    pub bxxz: Vec<f64>,
    /// `K_(yy)z` (T/m^2/A), used by eq. 60.
    pub byyz: Vec<f64>,
}

impl KMatrices {
    /// From the per-ampere expansions.
    pub fn from_expansions(e: &[FieldExpansion]) -> Self {
        let col = |f: &dyn Fn(&FieldExpansion) -> f64| e.iter().map(f).collect::<Vec<_>>();
        Self {
            bx: col(&|x| x.b[0]),
            by: col(&|x| x.b[1]),
            bxz: col(&|x| x.gradient[0][2]),
            byz: col(&|x| x.gradient[1][2]),
            bzz: col(&|x| x.gradient[2][2]),
            bxyz: col(&|x| x.second_gradient[0][1][2]),
            bxxz: col(&|x| x.second_gradient[0][0][2]),
            byyz: col(&|x| x.second_gradient[1][1][2]),
        }
    }
    /// The 6 x m matrix of eq. 54, rows in [`CONTROLLED_FIELDS`] order.
    pub fn eq54_rows(&self) -> [Vec<f64>; 6] {
        [
            self.bx.clone(),
            self.by.clone(),
            self.bxz.clone(),
            self.byz.clone(),
            self.bzz.clone(),
            self.bxyz.clone(),
        ]
    }
}

/// The magnetic torque (about the centroid) and force on the core, in body
/// coordinates (N m, N).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Wrench {
    /// `[T_x, T_y, T_z]` (N m).
    pub torque: [f64; 3],
    /// `[F_x, F_y, F_z]` (N).
    pub force: [f64; 3],
}

impl Wrench {
    /// `[T_x, T_y, T_z, F_x, F_y, F_z]`.
    pub fn to_array(&self) -> [f64; 6] {
        let (t, f) = (self.torque, self.force);
        [t[0], t[1], t[2], f[0], f[1], f[2]]
    }
}

/// The paper's wrench on the core (eqs. 11-13, 18) for the field expansion `e`
/// at the centroid, in body coordinates (the expansion must already be in body
/// axes). `T = v M (-B_y, B_x, c_z B_(xy)z)`, `F = v M (B_xz, B_yz, B_zz)`.
pub fn paper_wrench(core: &MagnetCore, e: &FieldExpansion) -> Wrench {
    let vm = core.moment();
    Wrench {
        torque: [
            -vm * e.b[1],
            vm * e.b[0],
            vm * core.c_z() * e.second_gradient[0][1][2],
        ],
        force: [
            vm * e.gradient[0][2],
            vm * e.gradient[1][2],
            vm * e.gradient[2][2],
        ],
    }
}

/// The linearized open-loop model `dX' = A dX + B dI` at one equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearModel {
    /// Yaw angle `theta_0` of the linearization (rad).
    pub yaw: f64,
    /// Coil names, in current order.
    pub coil_names: Vec<String>,
    /// Current limits (A).
    pub current_limits: Vec<f64>,
    /// The K matrices (reference frame).
    pub k: KMatrices,
    /// Equilibrium currents `I_o` (A).
    pub equilibrium_currents: Vec<f64>,
    /// Singular values of the row-scaled K used for `I_o`.
    pub k_singular_values: Vec<f64>,
    /// All fields and gradients at `I_o` (the uncontrolled ones complete A).
    pub equilibrium_field: FieldExpansion,
    /// Magnetic Jacobian: rows `[T_x, T_y, T_z, F_x, F_y, F_z]` (body),
    /// columns `[theta_x, theta_y, theta_z, x, y, z]` (N m/rad, N m/m, N/rad, N/m).
    pub magnetic_jacobian: [[f64; 6]; 6],
    /// A (12 x 12), state order of eq. 30.
    pub a: Vec<Vec<f64>>,
    /// B (12 x m).
    pub b: Vec<Vec<f64>>,
    /// `v M` (A m^2).
    pub moment: f64,
    /// `m_c` (kg).
    pub mass: f64,
    /// `[I_x, I_y, I_z]` (kg m^2).
    pub inertia: [f64; 3],
    /// `c_z` (m^2).
    pub c_z: f64,
    /// `g` (m/s^2).
    pub gravity: f64,
}

/// The paper's magnetic Jacobian (see the module docs) for the total field `e`
/// at the operating currents, per `v M`.
fn jacobian_per_vm(e: &FieldExpansion, c_z: f64) -> [[f64; 6]; 6] {
    let b = e.b;
    let g = e.gradient;
    let h = e.second_gradient;
    [
        [-b[2], 0.0, b[0], -g[0][1], -g[1][1], -g[1][2]],
        [0.0, -b[2], b[1], g[0][0], g[0][1], g[0][2]],
        [
            c_z * (h[0][2][2] - h[0][1][1]),
            c_z * (h[0][0][1] - h[1][2][2]),
            c_z * (h[1][1][2] - h[0][0][2]),
            0.0,
            0.0,
            0.0,
        ],
        [
            -g[0][1],
            g[0][0] - g[2][2],
            g[1][2],
            h[0][0][2],
            h[0][1][2],
            h[0][2][2],
        ],
        [
            g[2][2] - g[1][1],
            g[0][1],
            -g[0][2],
            h[0][1][2],
            h[1][1][2],
            h[1][2][2],
        ],
        [
            -2.0 * g[1][2],
            2.0 * g[0][2],
            0.0,
            h[0][2][2],
            h[1][2][2],
            h[2][2][2],
        ],
    ]
}

impl LinearModel {
    /// The model at yaw `yaw` (rad) with equilibrium currents chosen by
    /// `weighting` (eq. 54 turned to the yaw angle, i.e. eq. 60). Errors: a
    /// rank-deficient K (naming the field that cannot be produced), an
    /// equilibrium current beyond its coil's limit. O(m) field evaluations plus
    /// an O(m^3) SVD.
    pub fn new(
        system: &Suspension,
        yaw: f64,
        weighting: &CurrentWeighting,
    ) -> Result<Self, LevitationError> {
        let per_amp = system.expansions_per_ampere(yaw)?;
        let k = KMatrices::from_expansions(&per_amp);
        let weights = weights_for(system.array(), weighting)?;
        let at = if yaw == 0.0 {
            String::new()
        } else {
            format!(" at yaw {} deg", yaw.to_degrees())
        };
        let sol = solve_equilibrium(
            &k.eq54_rows(),
            [0.0, 0.0, 0.0, 0.0, system.required_bzz(), 0.0],
            [0, 0, 1, 1, 1, 2],
            system.height(),
            &weights,
            &CONTROLLED_FIELDS,
            &CONTROLLED_EFFECTS,
            &at,
        )?;
        for (n, (c, &i)) in system.array().coils().iter().zip(&sol.currents).enumerate() {
            if i.abs() > c.current_limit() {
                return Err(LevitationError::CurrentLimitExceeded {
                    owner: format!(
                        "equilibrium current (eq. 54{}) of coil #{} '{}'",
                        at,
                        n + 1,
                        c.name()
                    ),
                    current: i,
                    limit: c.current_limit(),
                });
            }
        }
        Self::at_currents(system, yaw, per_amp, sol.currents, sol.singular_values)
    }

    /// The model linearized about given currents (not necessarily an
    /// equilibrium) at yaw `yaw` (rad).
    pub fn with_currents(
        system: &Suspension,
        yaw: f64,
        currents: &[f64],
    ) -> Result<Self, LevitationError> {
        system.array().check_currents(currents)?;
        let per_amp = system.expansions_per_ampere(yaw)?;
        Self::at_currents(system, yaw, per_amp, currents.to_vec(), Vec::new())
    }

    fn at_currents(
        system: &Suspension,
        yaw: f64,
        per_amp: Vec<FieldExpansion>,
        currents: Vec<f64>,
        k_singular_values: Vec<f64>,
    ) -> Result<Self, LevitationError> {
        let core = system.core();
        let mut e = FieldExpansion::zero();
        for (x, &i) in per_amp.iter().zip(&currents) {
            e.add_scaled(x, i);
        }
        let vm = core.moment();
        let m = core.mass();
        let inertia = core.inertia();
        let c_z = core.c_z();
        let g = system.gravity();
        let jpv = jacobian_per_vm(&e, c_z);
        let mut jac = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                jac[i][j] = vm * jpv[i][j];
            }
        }
        let mut a = vec![vec![0.0; 12]; 12];
        for r in 0..3 {
            for c in 0..3 {
                a[r][3 + c] = jac[r][c] / inertia[r];
                a[r][9 + c] = jac[r][3 + c] / inertia[r];
                a[6 + r][3 + c] = jac[3 + r][c] / m;
                a[6 + r][9 + c] = jac[3 + r][3 + c] / m;
            }
            a[3 + r][r] = 1.0;
            a[9 + r][6 + r] = 1.0;
        }
        // Gravity in body axes (eqs. 26-27): F_x += theta_y m g, F_y -= theta_x m g.
        a[6][4] += g;
        a[7][3] -= g;
        let k = KMatrices::from_expansions(&per_amp);
        let ncoil = currents.len();
        let mut b = vec![vec![0.0; ncoil]; 12];
        #[allow(clippy::needless_range_loop)]
        for n in 0..ncoil {
            b[0][n] = -vm * k.by[n] / inertia[0];
            b[1][n] = vm * k.bx[n] / inertia[1];
            b[2][n] = vm * c_z * k.bxyz[n] / inertia[2];
            b[6][n] = vm * k.bxz[n] / m;
            b[7][n] = vm * k.byz[n] / m;
            b[8][n] = vm * k.bzz[n] / m;
        }
        if a.iter().chain(b.iter()).flatten().any(|x| !x.is_finite()) {
            return Err(LevitationError::Numerical {
                context: "linear model".into(),
                reason: "A or B has a non-finite entry".into(),
            });
        }
        Ok(Self {
            yaw,
            coil_names: system
                .array()
                .coils()
                .iter()
                .map(|c| c.name().to_string())
                .collect(),
            current_limits: system.array().current_limits(),
            k,
            equilibrium_currents: currents,
            k_singular_values,
            equilibrium_field: e,
            magnetic_jacobian: jac,
            a,
            b,
            moment: vm,
            mass: m,
            inertia,
            c_z,
            gravity: g,
        })
    }

    /// Number of coils `m`.
    pub fn inputs(&self) -> usize {
        self.equilibrium_currents.len()
    }

    /// A as a dense matrix.
    pub fn a_matrix(&self) -> Mat<f64> {
        Mat::from_fn(12, 12, |i, j| self.a[i][j])
    }

    /// B as a dense matrix.
    pub fn b_matrix(&self) -> Mat<f64> {
        Mat::from_fn(12, self.inputs(), |i, j| self.b[i][j])
    }

    /// `(A, B, C = I, D = 0)` with named states and inputs.
    pub fn state_space(&self) -> Result<ambkit_lti::StateSpace, LevitationError> {
        let n = self.inputs();
        let names = ambkit_lti::SignalNames {
            inputs: self.coil_names.iter().map(|s| format!("I[{s}]")).collect(),
            outputs: STATE_NAMES.iter().map(|s| s.to_string()).collect(),
            states: STATE_NAMES.iter().map(|s| s.to_string()).collect(),
        };
        ambkit_lti::StateSpace::with_names(
            self.a_matrix(),
            self.b_matrix(),
            Mat::from_fn(12, 12, |i, j| if i == j { 1.0 } else { 0.0 }),
            Mat::zeros(12, n),
            names,
            ambkit_lti::Timebase::Continuous,
        )
        .map_err(|source| LevitationError::Linear {
            context: "state space of the LGMSS".into(),
            source,
        })
    }

    /// The paper's wrench at the equilibrium (body axes), from eqs. 11-13, 18.
    pub fn equilibrium_wrench(&self) -> Wrench {
        let e = &self.equilibrium_field;
        let vm = self.moment;
        Wrench {
            torque: [
                -vm * e.b[1],
                vm * e.b[0],
                vm * self.c_z * e.second_gradient[0][1][2],
            ],
            force: [
                vm * e.gradient[0][2],
                vm * e.gradient[1][2],
                vm * e.gradient[2][2],
            ],
        }
    }
}
