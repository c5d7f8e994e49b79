//! The rotor pose: small translations and rotations about the reference point.

/// Rotor displacement from the centred position: translation `t = (x, y, z)` in m and
/// small rotation vector `theta = (rx, ry, rz)` in rad about the reference point.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pose {
    /// Translation x, y, z, m.
    pub translation: [f64; 3],
    /// Rotation about x, y, z, rad (small-angle).
    pub rotation: [f64; 3],
}

/// The six pose coordinates in the order used by stiffness matrices.
pub const POSE_COORDINATES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

impl Pose {
    /// The centred pose.
    pub const CENTRED: Pose = Pose {
        translation: [0.0; 3],
        rotation: [0.0; 3],
    };

    /// A pure translation in the x-y plane.
    pub fn xy(x: f64, y: f64) -> Self {
        Pose {
            translation: [x, y, 0.0],
            rotation: [0.0; 3],
        }
    }

    /// Coordinate `k` of [`POSE_COORDINATES`].
    pub fn coordinate(&self, k: usize) -> f64 {
        if k < 3 {
            self.translation[k]
        } else {
            self.rotation[k - 3]
        }
    }

    /// The same pose with coordinate `k` replaced.
    pub fn with_coordinate(mut self, k: usize, value: f64) -> Self {
        if k < 3 {
            self.translation[k] = value;
        } else {
            self.rotation[k - 3] = value;
        }
        self
    }

    /// Displacement of a rotor-fixed point at `lever` (m): `t + theta x r`.
    pub fn displacement(&self, lever: [f64; 3]) -> [f64; 3] {
        let [tx, ty, tz] = self.translation;
        let [a, b, c] = self.rotation;
        let [rx, ry, rz] = lever;
        [
            tx + b * rz - c * ry,
            ty + c * rx - a * rz,
            tz + a * ry - b * rx,
        ]
    }
}
