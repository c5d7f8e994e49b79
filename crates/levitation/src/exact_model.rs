//! The exact linear model of the LGMSS (issue 6, item 9): force and torque
//! integrated over the core volume in the exact coil field, the equilibrium
//! currents that balance them, and their Jacobians, beside the paper's model
//! of [`LinearModel`] (which keeps only the expansion terms of eqs. 11-23, the
//! small-core limit).
//!
//! # The wrench in body coordinates
//!
//! With `T` the inertial-to-body rotation, `c` the centroid, `b` a point of the
//! core in body coordinates and `M = (0, 0, M)` the body magnetization, let
//! `B(b) = T B_in(c + T^T b)`, `G(b) = T [dB]_in T^T` and `H` the second
//! gradient, all in body axes. The body wrench is (as in
//! [`crate::volume_wrench`])
//!
//! `F = int G M dV`, `T = int (M x B + b x G M) dV`.
//!
//! # Exact derivatives
//!
//! The pose coordinates are small rotations `theta` of the body
//! (`T -> (I - [theta]x) T`, the first order of the 3-2-1 angles of
//! [`crate::euler_321`] about the pose) and translations `d` along the body
//! axes (`c -> c + T^T d`). At the nominal pose of the model at yaw `theta_0`
//! the body axes are the model's reference axes, so these are the states
//! `theta_x, theta_y, theta_z, x, y, z` of eq. 30. Differentiating under the
//! integral, with `u = theta x b`:
//!
//! * translation: `dB = G d`, `dG M = M H_(.z)j d_j`,
//! * rotation: `dB = -theta x B + G u`,
//!   `dG M = -theta x (G M) + G (theta x M) + M H_(.z)j u_j`,
//!
//! and `dF = int dG M dV`, `dT = int (M x dB + b x dG M) dV`. The second
//! gradients `H` come from the exact field by forward-mode automatic
//! differentiation ([`crate::FieldExpansion`]); nothing is differenced. The
//! wrench and its pose Jacobian are linear in the currents, so both are kept
//! per ampere of each coil ([`VolumeSensitivity`]): the current Jacobian is the
//! per-ampere wrench itself.
//!
//! # Equilibrium and model
//!
//! [`ExactModel::new`] starts from the paper's equilibrium currents and
//! applies Newton (least weighted-norm) updates `I += W^+ (w_target - W I)`
//! with `W` the 6 x m per-ampere wrench matrix at the nominal pose and
//! `w_target = (0, 0, 0, 0, 0, m_c g)`; the wrench being linear in the
//! currents, one step solves it to rounding and a second only polishes. `A`
//! and `B` are then assembled exactly as in [`LinearModel`] (the gravity
//! terms of eqs. 26-27 included) from the exact Jacobians.
#![allow(
    clippy::needless_range_loop,
    reason = "index loops mirror the tensor notation"
)]

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::array::CoilArray;
use crate::error::LevitationError;
use crate::field::FieldExpansion;
use crate::linear_model::{
    CurrentWeighting, LinearModel, Rotation, Suspension, Wrench, euler_321, solve_equilibrium,
    weights_for,
};
use crate::magnet::MagnetCore;
use crate::quadrature::gauss_legendre;
use crate::volume::{CorePose, VolumeQuadrature};

/// Largest number of quadrature nodes accepted by [`VolumeSensitivity::new`].
pub const MAX_VOLUME_NODES: usize = 1_000_000;

/// Newton updates of the exact equilibrium at most.
const MAX_NEWTON_STEPS: usize = 4;

/// Relative wrench residual at which the Newton iteration stops.
const NEWTON_TOLERANCE: f64 = 1e-13;

/// Points per parallel chunk (fixed, so that sums are reproducible).
const CHUNK: usize = 32;

/// Rows of the wrench, for rank errors.
const WRENCH_ROWS: [&str; 6] = [
    "the roll torque T_x",
    "the pitch torque T_y",
    "the yaw torque T_z",
    "the force F_x",
    "the force F_y",
    "the lift F_z",
];

/// What each wrench row would leave unbalanced.
const WRENCH_EFFECTS: [&str; 6] = [
    "so the core cannot be held in roll",
    "so the core cannot be held in pitch",
    "so the core cannot be held in yaw",
    "so the core cannot be held in x",
    "so the core cannot be held in y",
    "so the core cannot be levitated",
];

/// The volume-integrated wrench on the core at one pose and its exact
/// derivatives, per ampere of each coil (both are linear in the currents).
///
/// Rows are `[T_x, T_y, T_z, F_x, F_y, F_z]` in body coordinates (N m, N);
/// Jacobian columns are `[theta_x, theta_y, theta_z, x, y, z]`: small
/// rotations about the body axes (`T -> (I - [theta]x) T`) and translations
/// along the body axes, the column order of
/// [`LinearModel::magnetic_jacobian`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VolumeSensitivity {
    /// The pose.
    pub pose: CorePose,
    /// The quadrature used.
    pub quadrature: VolumeQuadrature,
    /// Per coil, the wrench per ampere (N m/A, N/A).
    pub wrench_per_ampere: Vec<[f64; 6]>,
    /// Per coil, the pose Jacobian of the wrench per ampere.
    pub jacobian_per_ampere: Vec<[[f64; 6]; 6]>,
}

/// Partial sums over quadrature points, per coil.
struct Sums {
    wrench: Vec<[f64; 6]>,
    jacobian: Vec<[[f64; 6]; 6]>,
}

impl Sums {
    fn zero(m: usize) -> Self {
        Self {
            wrench: vec![[0.0; 6]; m],
            jacobian: vec![[[0.0; 6]; 6]; m],
        }
    }

    fn add(&mut self, other: &Self) {
        for (a, b) in self.wrench.iter_mut().zip(&other.wrench) {
            for i in 0..6 {
                a[i] += b[i];
            }
        }
        for (a, b) in self.jacobian.iter_mut().zip(&other.jacobian) {
            for i in 0..6 {
                for j in 0..6 {
                    a[i][j] += b[i][j];
                }
            }
        }
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(i: usize) -> [f64; 3] {
    let mut e = [0.0; 3];
    e[i] = 1.0;
    e
}

/// The body-frame pieces of one coil's per-ampere expansion at one point:
/// `B`, `[dB]` and `H_(i z) j = d^2 B_i / dz dx_j`.
fn to_body(e: &FieldExpansion, t: &Rotation) -> ([f64; 3], [[f64; 3]; 3], [[f64; 3]; 3]) {
    let mut b = [0.0; 3];
    let mut g = [[0.0; 3]; 3];
    let mut hz = [[0.0; 3]; 3];
    // k[a][c] = sum_b T_zb H_abc (contraction with the body z axis first).
    let mut k = [[0.0; 3]; 3];
    for a in 0..3 {
        for c in 0..3 {
            k[a][c] = (0..3)
                .map(|bb| t[2][bb] * e.second_gradient[a][bb][c])
                .sum();
        }
    }
    for i in 0..3 {
        b[i] = (0..3).map(|a| t[i][a] * e.b[a]).sum();
        for j in 0..3 {
            let mut s = 0.0;
            let mut h = 0.0;
            for a in 0..3 {
                for c in 0..3 {
                    s += t[i][a] * t[j][c] * e.gradient[a][c];
                    h += t[i][a] * t[j][c] * k[a][c];
                }
            }
            g[i][j] = s;
            hz[i][j] = h;
        }
    }
    (b, g, hz)
}

/// Adds one point's contribution (weight `w`, body point `p`, magnetization
/// `m` along body z) of one coil's body-frame field to `wrench`, `jac`.
fn accumulate(
    w: f64,
    p: [f64; 3],
    m: f64,
    (b, g, hz): &([f64; 3], [[f64; 3]; 3], [[f64; 3]; 3]),
    wrench: &mut [f64; 6],
    jac: &mut [[f64; 6]; 6],
) {
    let mv = [0.0, 0.0, m];
    let f = [m * g[0][2], m * g[1][2], m * g[2][2]];
    let mxb = cross(mv, *b);
    let pxf = cross(p, f);
    for i in 0..3 {
        wrench[i] += w * (mxb[i] + pxf[i]);
        wrench[3 + i] += w * f[i];
    }
    // Translations along body axis j.
    for j in 0..3 {
        let db = [g[0][j], g[1][j], g[2][j]];
        let df = [m * hz[0][j], m * hz[1][j], m * hz[2][j]];
        let mxdb = cross(mv, db);
        let pxdf = cross(p, df);
        for i in 0..3 {
            jac[i][3 + j] += w * (mxdb[i] + pxdf[i]);
            jac[3 + i][3 + j] += w * df[i];
        }
    }
    // Rotations about body axis a.
    for a in 0..3 {
        let e = unit(a);
        let u = cross(e, p);
        let exb = cross(e, *b);
        let exf = cross(e, f);
        let exm = cross(e, mv);
        let mut db = [0.0; 3];
        let mut df = [0.0; 3];
        for i in 0..3 {
            let gu: f64 = (0..3).map(|j| g[i][j] * u[j]).sum();
            let gexm: f64 = (0..3).map(|j| g[i][j] * exm[j]).sum();
            let hu: f64 = (0..3).map(|j| hz[i][j] * u[j]).sum();
            db[i] = -exb[i] + gu;
            df[i] = -exf[i] + gexm + m * hu;
        }
        let mxdb = cross(mv, db);
        let pxdf = cross(p, df);
        for i in 0..3 {
            jac[i][a] += w * (mxdb[i] + pxdf[i]);
            jac[3 + i][a] += w * df[i];
        }
    }
}

/// The quadrature nodes of [`crate::volume_wrench`]: body points and weights.
fn volume_nodes(core: &MagnetCore, nodes: &VolumeQuadrature) -> Vec<([f64; 3], f64)> {
    let (a, l) = (core.radius(), core.length());
    let (xa, wa) = gauss_legendre(nodes.axial);
    let (xr, wr) = gauss_legendre(nodes.radial);
    let dphi = core::f64::consts::TAU / nodes.azimuthal as f64;
    let mut out = Vec::with_capacity(nodes.axial * nodes.radial * nodes.azimuthal);
    for (&u, &wu) in xa.iter().zip(&wa) {
        let xb = 0.5 * l * u;
        for (&s, &ws) in xr.iter().zip(&wr) {
            let rho = 0.5 * a * (s + 1.0);
            for k in 0..nodes.azimuthal {
                let phi = (k as f64 + 0.5) * dphi;
                let w = (0.5 * l * wu) * (0.5 * a * ws * rho) * dphi;
                out.push(([xb, rho * phi.cos(), rho * phi.sin()], w));
            }
        }
    }
    out
}

fn check_quadrature(nodes: &VolumeQuadrature) -> Result<(), LevitationError> {
    let total = nodes
        .axial
        .checked_mul(nodes.radial)
        .and_then(|x| x.checked_mul(nodes.azimuthal));
    match total {
        Some(0) => Err(LevitationError::InvalidParameter {
            owner: "volume quadrature".into(),
            parameter: "nodes",
            value: 0.0,
            valid: "every direction needs at least one node",
        }),
        Some(n) if n <= MAX_VOLUME_NODES => Ok(()),
        _ => Err(LevitationError::InvalidParameter {
            owner: "volume quadrature".into(),
            parameter: "nodes (axial x radial x azimuthal)",
            value: nodes.axial as f64 * nodes.radial as f64 * nodes.azimuthal as f64,
            valid: "at most 1e6 nodes in all (the default 8 x 5 x 12 is accurate to about 1e-10)",
        }),
    }
}

impl VolumeSensitivity {
    /// The per-ampere wrench and pose Jacobian at `pose` by the quadrature
    /// `nodes` (the nodes of [`crate::volume_wrench`], so the wrench agrees with
    /// it to rounding). Errors: a zero or excessive node count (at most
    /// [`MAX_VOLUME_NODES`]), a quadrature point where a coil field cannot be
    /// evaluated. O(m N) exact field expansions, `N = axial * radial *
    /// azimuthal`, in parallel over fixed chunks of points (reproducible sums).
    pub fn new(
        array: &CoilArray,
        core: &MagnetCore,
        pose: &CorePose,
        nodes: &VolumeQuadrature,
    ) -> Result<Self, LevitationError> {
        check_quadrature(nodes)?;
        if let Some(&bad) = pose
            .position
            .iter()
            .chain(&pose.angles)
            .find(|x| !x.is_finite())
        {
            return Err(LevitationError::InvalidParameter {
                owner: "core pose of the exact model".into(),
                parameter: "position or angle",
                value: bad,
                valid: "the centroid (m) and the Euler angles (rad) must be finite",
            });
        }
        let t = euler_321(pose.angles);
        let m = core.magnetization();
        let ncoil = array.len();
        let points = volume_nodes(core, nodes);
        let chunk_sums: Vec<Result<Sums, LevitationError>> = points
            .par_chunks(CHUNK)
            .map(|chunk| {
                let mut sums = Sums::zero(ncoil);
                for &(p, w) in chunk {
                    let r = [0, 1, 2].map(|i| (0..3).map(|k| t[k][i] * p[k]).sum::<f64>());
                    let q = [0, 1, 2].map(|i| pose.position[i] + r[i]);
                    let per_amp = array.expansion_per_ampere(q)?;
                    for (n, e) in per_amp.iter().enumerate() {
                        let body = to_body(e, &t);
                        accumulate(w, p, m, &body, &mut sums.wrench[n], &mut sums.jacobian[n]);
                    }
                }
                Ok(sums)
            })
            .collect();
        let mut total = Sums::zero(ncoil);
        for s in chunk_sums {
            total.add(&s?);
        }
        if total
            .wrench
            .iter()
            .flatten()
            .chain(total.jacobian.iter().flatten().flatten())
            .any(|x| !x.is_finite())
        {
            return Err(LevitationError::Numerical {
                context: "volume-integrated wrench of the exact model".into(),
                reason: "a wrench or Jacobian entry is not finite".into(),
            });
        }
        Ok(Self {
            pose: *pose,
            quadrature: *nodes,
            wrench_per_ampere: total.wrench,
            jacobian_per_ampere: total.jacobian,
        })
    }

    /// Number of coils.
    pub fn coils(&self) -> usize {
        self.wrench_per_ampere.len()
    }

    fn check(&self, currents: &[f64]) -> Result<(), LevitationError> {
        if currents.len() != self.coils() {
            return Err(LevitationError::CurrentCountMismatch {
                expected: self.coils(),
                got: currents.len(),
            });
        }
        if let Some((n, &c)) = currents.iter().enumerate().find(|(_, c)| !c.is_finite()) {
            return Err(LevitationError::NonFiniteCurrent {
                owner: format!("coil #{}", n + 1),
                value: c,
            });
        }
        Ok(())
    }

    /// The wrench (body, N m and N) for `currents` (A, one per coil).
    pub fn wrench(&self, currents: &[f64]) -> Result<Wrench, LevitationError> {
        self.check(currents)?;
        let mut w = [0.0; 6];
        for (col, &i) in self.wrench_per_ampere.iter().zip(currents) {
            for r in 0..6 {
                w[r] += i * col[r];
            }
        }
        Ok(Wrench {
            torque: [w[0], w[1], w[2]],
            force: [w[3], w[4], w[5]],
        })
    }

    /// The pose Jacobian of the wrench for `currents` (A): rows
    /// `[T_x, T_y, T_z, F_x, F_y, F_z]`, columns `[theta_x, theta_y, theta_z,
    /// x, y, z]` (N m/rad, N m/m, N/rad, N/m).
    pub fn pose_jacobian(&self, currents: &[f64]) -> Result<[[f64; 6]; 6], LevitationError> {
        self.check(currents)?;
        let mut jac = [[0.0; 6]; 6];
        for (j, &i) in self.jacobian_per_ampere.iter().zip(currents) {
            for r in 0..6 {
                for c in 0..6 {
                    jac[r][c] += i * j[r][c];
                }
            }
        }
        Ok(jac)
    }
}

/// How the exact model differs from the paper's for the same system and yaw.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelDifference {
    /// `|I_exact - I_paper| / |I_paper|` (Euclidean norms; 0 when both are 0).
    pub currents_relative: f64,
    /// The volume-integrated wrench at the paper's `I_o` less the target
    /// `(0, 0, 0, 0, 0, m_c g)`: what the paper's currents leave unbalanced
    /// (N m, N).
    pub paper_currents_residual: [f64; 6],
    /// `(exact - paper) / |paper|` per entry of the magnetic Jacobian; `None`
    /// where the paper's entry is below `1e-6` of the largest of its 3 x 3
    /// block (a zero of the paper's model).
    pub stiffness_relative: [[Option<f64>; 6]; 6],
    /// `|exact - paper|` per entry of the magnetic Jacobian divided by the
    /// largest `|paper|` of its 3 x 3 block (torque/force by angle/position).
    pub stiffness_block_relative: [[f64; 6]; 6],
    /// The largest entry of [`Self::stiffness_block_relative`].
    pub stiffness_max_relative: f64,
    /// `(exact - paper) / |paper|` per entry of B; `None` where the paper's
    /// entry is below `1e-6` of the largest of its row.
    pub b_relative: Vec<Vec<Option<f64>>>,
    /// Per coil (column of B), the largest `|exact - paper|` over the rows
    /// divided by the largest `|paper|` of the row.
    pub b_column_relative: Vec<f64>,
    /// The largest entry of [`Self::b_column_relative`].
    pub b_max_relative: f64,
    /// Eigenvalues `[re, im]` of the exact A, by descending real part.
    pub eigenvalues_exact: Vec<[f64; 2]>,
    /// Eigenvalues `[re, im]` of the paper's A, by descending real part.
    pub eigenvalues_paper: Vec<[f64; 2]>,
}

/// The exact linear model (issue 6, item 9) and the paper's beside it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExactModel {
    /// The exact model in the paper's layout: equilibrium currents that
    /// balance the volume-integrated wrench, `magnetic_jacobian`, `A` and `B`
    /// from the exact derivatives (state order of eq. 30).
    /// `equilibrium_field` is the field at the centroid for the exact
    /// currents; `k` and `k_singular_values` are the paper's (they describe
    /// the coils, not the model).
    pub model: LinearModel,
    /// The paper's model at the same yaw and weighting.
    pub paper: LinearModel,
    /// The volume quadrature.
    pub quadrature: VolumeQuadrature,
    /// The volume-integrated wrench at the exact currents (body, N m and N).
    pub equilibrium_wrench: Wrench,
    /// `equilibrium_wrench` less the target `(0, 0, 0, 0, 0, m_c g)`.
    pub residual: [f64; 6],
    /// The residual relative to `m_c g` (forces) and `m_c g l` (torques), the
    /// largest of the six.
    pub relative_residual: f64,
    /// Newton updates applied to the paper's currents.
    pub newton_steps: usize,
    /// Singular values of the row-normalized 6 x m wrench matrix (the
    /// current Jacobian of the exact equilibrium), descending.
    pub wrench_singular_values: Vec<f64>,
    /// The comparison with [`Self::paper`].
    pub difference: ModelDifference,
}

/// The target wrench and the scale of each row.
fn target_and_scales(system: &Suspension) -> ([f64; 6], [f64; 6]) {
    let mg = system.core().mass() * system.gravity();
    let fs = mg.max(f64::MIN_POSITIVE);
    let ts = (mg * system.core().length()).max(f64::MIN_POSITIVE);
    ([0.0, 0.0, 0.0, 0.0, 0.0, mg], [ts, ts, ts, fs, fs, fs])
}

fn sorted_eigenvalues(model: &LinearModel) -> Result<Vec<[f64; 2]>, LevitationError> {
    let mut v: Vec<[f64; 2]> = ambkit_lti::eigen::eigenvalues(&model.a_matrix())
        .map_err(|source| LevitationError::Linear {
            context: "eigenvalues of A".into(),
            source,
        })?
        .iter()
        .map(|z| [z.re, z.im])
        .collect();
    v.sort_by(|a, b| b[0].total_cmp(&a[0]).then(b[1].total_cmp(&a[1])));
    Ok(v)
}

impl ExactModel {
    /// The exact model of `system` at yaw `yaw` (rad), the paper's
    /// equilibrium currents chosen by `weighting` as the starting point (the
    /// Newton updates minimize the same weighted norm), the volume integrals
    /// by `nodes`. Errors: those of [`LinearModel::new`] and
    /// [`VolumeSensitivity::new`], a rank-deficient wrench matrix (naming the
    /// wrench component that cannot be balanced), an exact equilibrium
    /// current beyond its coil's limit. O(m N) exact field expansions
    /// (N quadrature nodes) plus O(m^3).
    pub fn new(
        system: &Suspension,
        yaw: f64,
        weighting: &CurrentWeighting,
        nodes: &VolumeQuadrature,
    ) -> Result<Self, LevitationError> {
        let paper = LinearModel::new(system, yaw, weighting)?;
        let pose = CorePose {
            position: [0.0; 3],
            angles: [0.0, 0.0, yaw],
        };
        let sens = VolumeSensitivity::new(system.array(), system.core(), &pose, nodes)?;
        let weights = weights_for(system.array(), weighting)?;
        let (target, scales) = target_and_scales(system);
        let ncoil = sens.coils();
        // Rows of W normalized by their largest entry (a zero row stays zero
        // and is reported as rank deficient).
        let row_scale: [f64; 6] = [0, 1, 2, 3, 4, 5].map(|r| {
            let s = sens
                .wrench_per_ampere
                .iter()
                .map(|c| c[r].abs())
                .fold(0.0, f64::max);
            if s > 0.0 { 1.0 / s } else { 1.0 }
        });
        let rows: [Vec<f64>; 6] = [0, 1, 2, 3, 4, 5].map(|r| {
            sens.wrench_per_ampere
                .iter()
                .map(|c| c[r] * row_scale[r])
                .collect()
        });
        let at = format!(
            " (the volume-integrated wrench matrix of the exact model{})",
            if yaw == 0.0 {
                String::new()
            } else {
                format!(" at yaw {} deg", yaw.to_degrees())
            }
        );
        let mut currents = paper.equilibrium_currents.clone();
        let mut steps = 0;
        let mut singular_values = Vec::new();
        let residual_of = |i: &[f64]| -> Result<([f64; 6], f64), LevitationError> {
            let w = sens.wrench(i)?.to_array();
            let r = [0, 1, 2, 3, 4, 5].map(|k| w[k] - target[k]);
            let rel = (0..6).map(|k| (r[k] / scales[k]).abs()).fold(0.0, f64::max);
            Ok((r, rel))
        };
        let (paper_residual, _) = residual_of(&currents)?;
        loop {
            let (r, rel) = residual_of(&currents)?;
            if (rel <= NEWTON_TOLERANCE && steps > 0) || steps >= MAX_NEWTON_STEPS {
                break;
            }
            let rhs = [0, 1, 2, 3, 4, 5].map(|k| -r[k] * row_scale[k]);
            let sol = solve_equilibrium(
                &rows,
                rhs,
                [0; 6],
                1.0,
                &weights,
                &WRENCH_ROWS,
                &WRENCH_EFFECTS,
                &at,
            )?;
            for (c, d) in currents.iter_mut().zip(&sol.currents) {
                *c += d;
            }
            singular_values = sol.singular_values;
            steps += 1;
            if rel <= NEWTON_TOLERANCE {
                break;
            }
        }
        let (residual, relative_residual) = residual_of(&currents)?;
        for (n, (c, &i)) in system.array().coils().iter().zip(&currents).enumerate() {
            if i.abs() > c.current_limit() {
                return Err(LevitationError::CurrentLimitExceeded {
                    owner: format!(
                        "exact equilibrium current{} of coil #{} '{}'",
                        at,
                        n + 1,
                        c.name()
                    ),
                    current: i,
                    limit: c.current_limit(),
                });
            }
        }
        let jac = sens.pose_jacobian(&currents)?;
        let model = assemble(system, &paper, &sens, currents, jac)?;
        let equilibrium_wrench = sens.wrench(&model.equilibrium_currents)?;
        let difference = compare(&model, &paper, paper_residual, ncoil)?;
        Ok(Self {
            model,
            paper,
            quadrature: *nodes,
            equilibrium_wrench,
            residual,
            relative_residual,
            newton_steps: steps,
            wrench_singular_values: singular_values,
            difference,
        })
    }
}

/// A and B from the exact Jacobians, in the layout of [`LinearModel`].
fn assemble(
    system: &Suspension,
    paper: &LinearModel,
    sens: &VolumeSensitivity,
    currents: Vec<f64>,
    jac: [[f64; 6]; 6],
) -> Result<LinearModel, LevitationError> {
    let (m, inertia, g) = (paper.mass, paper.inertia, paper.gravity);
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
    // Gravity in body axes (eqs. 26-27), as in the paper's model.
    a[6][4] += g;
    a[7][3] -= g;
    let ncoil = currents.len();
    let mut b = vec![vec![0.0; ncoil]; 12];
    for (n, w) in sens.wrench_per_ampere.iter().enumerate() {
        for r in 0..3 {
            b[r][n] = w[r] / inertia[r];
            b[6 + r][n] = w[3 + r] / m;
        }
    }
    if a.iter().chain(b.iter()).flatten().any(|x| !x.is_finite()) {
        return Err(LevitationError::Numerical {
            context: "exact linear model".into(),
            reason: "A or B has a non-finite entry".into(),
        });
    }
    let per_amp = system.expansions_per_ampere(paper.yaw)?;
    let mut field = FieldExpansion::zero();
    for (x, &i) in per_amp.iter().zip(&currents) {
        field.add_scaled(x, i);
    }
    Ok(LinearModel {
        equilibrium_currents: currents,
        equilibrium_field: field,
        magnetic_jacobian: jac,
        a,
        b,
        ..paper.clone()
    })
}

fn rel_or_none(exact: f64, paper: f64, scale: f64) -> Option<f64> {
    (scale > 0.0 && paper.abs() >= 1e-6 * scale).then(|| (exact - paper) / paper.abs())
}

/// The difference of the exact model from the paper's.
fn compare(
    exact: &LinearModel,
    paper: &LinearModel,
    paper_currents_residual: [f64; 6],
    ncoil: usize,
) -> Result<ModelDifference, LevitationError> {
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let di: Vec<f64> = exact
        .equilibrium_currents
        .iter()
        .zip(&paper.equilibrium_currents)
        .map(|(a, b)| a - b)
        .collect();
    let ip = norm(&paper.equilibrium_currents);
    let currents_relative = if ip > 0.0 { norm(&di) / ip } else { norm(&di) };
    let (je, jp) = (&exact.magnetic_jacobian, &paper.magnetic_jacobian);
    let mut stiffness_relative = [[None; 6]; 6];
    let mut stiffness_block_relative = [[0.0; 6]; 6];
    for br in 0..2 {
        for bc in 0..2 {
            let block = |j: &[[f64; 6]; 6]| {
                (0..3)
                    .flat_map(|i| (0..3).map(move |k| (i, k)))
                    .map(|(i, k)| j[3 * br + i][3 * bc + k].abs())
                    .fold(0.0, f64::max)
            };
            let sp = block(jp);
            let scale = if sp > 0.0 { sp } else { block(je) };
            for i in 3 * br..3 * br + 3 {
                for k in 3 * bc..3 * bc + 3 {
                    let d = (je[i][k] - jp[i][k]).abs();
                    stiffness_block_relative[i][k] = if scale > 0.0 { d / scale } else { 0.0 };
                    stiffness_relative[i][k] = rel_or_none(je[i][k], jp[i][k], sp);
                }
            }
        }
    }
    let stiffness_max_relative = stiffness_block_relative
        .iter()
        .flatten()
        .fold(0.0, |a: f64, &b| a.max(b));
    let row_max: Vec<f64> = paper
        .b
        .iter()
        .map(|row| row.iter().map(|x| x.abs()).fold(0.0, f64::max))
        .collect();
    let b_relative: Vec<Vec<Option<f64>>> = (0..12)
        .map(|r| {
            (0..ncoil)
                .map(|n| rel_or_none(exact.b[r][n], paper.b[r][n], row_max[r]))
                .collect()
        })
        .collect();
    let b_column_relative: Vec<f64> = (0..ncoil)
        .map(|n| {
            (0..12)
                .map(|r| {
                    let d = (exact.b[r][n] - paper.b[r][n]).abs();
                    if row_max[r] > 0.0 {
                        d / row_max[r]
                    } else {
                        0.0
                    }
                })
                .fold(0.0, f64::max)
        })
        .collect();
    let b_max_relative = b_column_relative.iter().fold(0.0, |a: f64, &b| a.max(b));
    Ok(ModelDifference {
        currents_relative,
        paper_currents_residual,
        stiffness_relative,
        stiffness_block_relative,
        stiffness_max_relative,
        b_relative,
        b_column_relative,
        b_max_relative,
        eigenvalues_exact: sorted_eigenvalues(exact)?,
        eigenvalues_paper: sorted_eigenvalues(paper)?,
    })
}
