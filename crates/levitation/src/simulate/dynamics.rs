//! Rigid-body kinematics of the core: the 13-element state, unit quaternions,
//! rotations and Euler's equations, without small-angle assumptions.
//!
//! State layout (`[f64; 13]`): centroid position `p` (m, inertial), velocity
//! `v` (m/s, inertial), attitude quaternion `q = [q0, q1, q2, q3]` (scalar
//! first) rotating body vectors into the inertial frame, and the body angular
//! velocity `w` (rad/s, body axes). The paper's inertial-to-body matrix
//! `[T_m]` is `R(q)^T`.
//!
//! Equations of motion (body frame for rotation, inertial for translation):
//! `p' = v`, `m v' = R F_body + F_d - m g e_z`, `q' = q (x) (0, w) / 2`,
//! `I w' = T_body - w x (I w)` with the principal inertia `I` of
//! [`crate::MagnetCore::inertia`].
#![allow(
    clippy::needless_range_loop,
    reason = "index loops mirror the tensor and Runge-Kutta notation"
)]

use crate::linear_model::Rotation;

/// Number of state entries.
pub const STATE_LEN: usize = 13;

/// Names of the 13 state entries, in order.
pub const SIMULATION_STATE_NAMES: [&str; STATE_LEN] = [
    "x", "y", "z", "v_x", "v_y", "v_z", "q0", "q1", "q2", "q3", "Omega_x", "Omega_y", "Omega_z",
];

/// `R(q)`: body to inertial, for a unit quaternion (scalar first).
#[inline]
pub fn quaternion_to_rotation(q: [f64; 4]) -> Rotation {
    let [w, x, y, z] = q;
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// The unit quaternion (scalar first, `q0 >= 0`) of a proper rotation matrix
/// `r` (body to inertial), by Shepperd's method.
pub fn rotation_to_quaternion(r: &Rotation) -> [f64; 4] {
    let t = r[0][0] + r[1][1] + r[2][2];
    let q = if t > r[0][0].max(r[1][1]).max(r[2][2]) {
        let s = (1.0 + t).sqrt() * 2.0;
        [
            0.25 * s,
            (r[2][1] - r[1][2]) / s,
            (r[0][2] - r[2][0]) / s,
            (r[1][0] - r[0][1]) / s,
        ]
    } else if r[0][0] >= r[1][1] && r[0][0] >= r[2][2] {
        let s = (1.0 + r[0][0] - r[1][1] - r[2][2]).sqrt() * 2.0;
        [
            (r[2][1] - r[1][2]) / s,
            0.25 * s,
            (r[0][1] + r[1][0]) / s,
            (r[0][2] + r[2][0]) / s,
        ]
    } else if r[1][1] >= r[2][2] {
        let s = (1.0 + r[1][1] - r[0][0] - r[2][2]).sqrt() * 2.0;
        [
            (r[0][2] - r[2][0]) / s,
            (r[0][1] + r[1][0]) / s,
            0.25 * s,
            (r[1][2] + r[2][1]) / s,
        ]
    } else {
        let s = (1.0 + r[2][2] - r[0][0] - r[1][1]).sqrt() * 2.0;
        [
            (r[1][0] - r[0][1]) / s,
            (r[0][2] + r[2][0]) / s,
            (r[1][2] + r[2][1]) / s,
            0.25 * s,
        ]
    };
    let q = normalized(q);
    if q[0] < 0.0 { q.map(|c| -c) } else { q }
}

/// `q / |q|`.
#[inline]
pub fn normalized(q: [f64; 4]) -> [f64; 4] {
    let n = q.iter().map(|c| c * c).sum::<f64>().sqrt();
    [q[0] / n, q[1] / n, q[2] / n, q[3] / n]
}

/// The 3-2-1 Euler angles `[theta_x, theta_y, theta_z]` of an inertial-to-body
/// matrix `t = [T_m]` (the inverse of [`crate::euler_321`]); `theta_y` in
/// `[-pi/2, pi/2]`, the others in `(-pi, pi]`.
pub fn euler_321_angles(t: &Rotation) -> [f64; 3] {
    [
        t[1][2].atan2(t[2][2]),
        (-t[0][2]).clamp(-1.0, 1.0).asin(),
        t[0][1].atan2(t[0][0]),
    ]
}

/// The rotation angle (rad, in `[0, pi]`) of a rotation matrix.
pub fn rotation_angle(r: &Rotation) -> f64 {
    let c = 0.5 * (r[0][0] + r[1][1] + r[2][2] - 1.0);
    // Robust near 0: use the skew part as well.
    let s = 0.5
        * ((r[2][1] - r[1][2]).powi(2) + (r[0][2] - r[2][0]).powi(2) + (r[1][0] - r[0][1]).powi(2))
            .sqrt();
    s.atan2(c.clamp(-1.0, 1.0))
}

#[inline]
pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline]
pub(crate) fn transpose(r: &Rotation) -> Rotation {
    let mut t = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            t[i][j] = r[j][i];
        }
    }
    t
}

/// Time derivative of the state for the magnetic wrench `(t_body, f_body)`,
/// the disturbance (`f_dist` inertial, `t_dist` body), mass `m`, principal
/// inertia `inertia` and gravity `g` (along `-z`).
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn state_derivative(
    y: &[f64; STATE_LEN],
    r: &Rotation,
    t_body: [f64; 3],
    f_body: [f64; 3],
    f_dist: [f64; 3],
    t_dist: [f64; 3],
    mass: f64,
    inertia: [f64; 3],
    gravity: f64,
    dy: &mut [f64; STATE_LEN],
) {
    let f_in = crate::linear_model::mat3_vec(r, f_body);
    let inverse_mass = 1.0 / mass;
    for i in 0..3 {
        dy[i] = y[3 + i];
        dy[3 + i] = (f_in[i] + f_dist[i]) * inverse_mass;
    }
    dy[5] -= gravity;
    let (q0, q1, q2, q3) = (y[6], y[7], y[8], y[9]);
    let w = [y[10], y[11], y[12]];
    dy[6] = 0.5 * (-q1 * w[0] - q2 * w[1] - q3 * w[2]);
    dy[7] = 0.5 * (q0 * w[0] + q2 * w[2] - q3 * w[1]);
    dy[8] = 0.5 * (q0 * w[1] + q3 * w[0] - q1 * w[2]);
    dy[9] = 0.5 * (q0 * w[2] + q1 * w[1] - q2 * w[0]);
    let iw = [inertia[0] * w[0], inertia[1] * w[1], inertia[2] * w[2]];
    let gyro = cross(w, iw);
    for i in 0..3 {
        dy[10 + i] = (t_body[i] + t_dist[i] - gyro[i]) / inertia[i];
    }
}
