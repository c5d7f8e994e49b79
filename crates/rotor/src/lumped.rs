//! Lumped elements: disks, point masses, supports (springs and dampers) and constraints.

use faer::Mat;

use crate::element::{ALPHA, BETA, NodeId, RotorElement, SpeedTable, X, Y};
use crate::error::{Result, finite, non_negative};
use crate::material::Material;

/// A rigid disk at a node: mass `m` on `x` and `y`, diametral inertia `I_d` on `alpha`
/// and `beta`, polar inertia `I_p` in the gyroscopic matrix
/// (`G[alpha, beta] = I_p`, `G[beta, alpha] = -I_p`).
///
/// Disks add: two disks at one node are one disk with the summed properties.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DiskElement {
    /// The node the disk sits at.
    pub node: NodeId,
    /// Mass, kg, >= 0.
    pub mass: f64,
    /// Polar moment of inertia about the spin axis, kg m^2, >= 0.
    pub polar_inertia: f64,
    /// Diametral (transverse) moment of inertia, kg m^2, >= 0.
    pub diametral_inertia: f64,
}

impl DiskElement {
    /// A disk from its mass properties.
    pub fn new(node: NodeId, mass: f64, polar_inertia: f64, diametral_inertia: f64) -> Self {
        Self {
            node,
            mass,
            polar_inertia,
            diametral_inertia,
        }
    }

    /// A disk from geometry: an annulus of `width` (axial), inner and outer diameters:
    /// `m = rho pi w (d_o^2 - d_i^2) / 4`, `I_p = m (d_o^2 + d_i^2) / 8`,
    /// `I_d = I_p / 2 + m w^2 / 12`.
    pub fn from_geometry(
        node: NodeId,
        material: &Material,
        width: f64,
        inner_diameter: f64,
        outer_diameter: f64,
    ) -> Self {
        let m = material.density
            * std::f64::consts::PI
            * width
            * (outer_diameter.powi(2) - inner_diameter.powi(2))
            / 4.0;
        let ip = m * (outer_diameter.powi(2) + inner_diameter.powi(2)) / 8.0;
        let id = ip / 2.0 + m * width.powi(2) / 12.0;
        Self::new(node, m, ip, id)
    }

    pub(crate) fn validate(&self, name: &str) -> Result<()> {
        let el = || name.to_string();
        non_negative(&el, "mass", self.mass)?;
        non_negative(&el, "polar inertia", self.polar_inertia)?;
        non_negative(&el, "diametral inertia", self.diametral_inertia)
    }
}

impl RotorElement for DiskElement {
    fn nodes(&self) -> Vec<NodeId> {
        vec![self.node]
    }
    fn mass(&self) -> Mat<f64> {
        let mut m = Mat::zeros(4, 4);
        m[(X, X)] = self.mass;
        m[(Y, Y)] = self.mass;
        m[(ALPHA, ALPHA)] = self.diametral_inertia;
        m[(BETA, BETA)] = self.diametral_inertia;
        m
    }
    fn stiffness(&self, _speed: f64) -> Mat<f64> {
        Mat::zeros(4, 4)
    }
    fn damping(&self, _speed: f64) -> Mat<f64> {
        Mat::zeros(4, 4)
    }
    fn gyroscopic(&self) -> Mat<f64> {
        let mut g = Mat::zeros(4, 4);
        g[(ALPHA, BETA)] = self.polar_inertia;
        g[(BETA, ALPHA)] = -self.polar_inertia;
        g
    }
}

/// A point mass at a node, possibly different in `x` and `y`, kg.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PointMass {
    /// The node.
    pub node: NodeId,
    /// Mass acting in `x`, kg, >= 0.
    pub mx: f64,
    /// Mass acting in `y`, kg, >= 0.
    pub my: f64,
}

impl PointMass {
    /// The same mass in `x` and `y`.
    pub fn new(node: NodeId, mass: f64) -> Self {
        Self {
            node,
            mx: mass,
            my: mass,
        }
    }

    pub(crate) fn validate(&self, name: &str) -> Result<()> {
        let el = || name.to_string();
        non_negative(&el, "mx", self.mx)?;
        non_negative(&el, "my", self.my)
    }
}

impl RotorElement for PointMass {
    fn nodes(&self) -> Vec<NodeId> {
        vec![self.node]
    }
    fn mass(&self) -> Mat<f64> {
        let mut m = Mat::zeros(4, 4);
        m[(X, X)] = self.mx;
        m[(Y, Y)] = self.my;
        m
    }
    fn stiffness(&self, _speed: f64) -> Mat<f64> {
        Mat::zeros(4, 4)
    }
    fn damping(&self, _speed: f64) -> Mat<f64> {
        Mat::zeros(4, 4)
    }
    fn gyroscopic(&self) -> Mat<f64> {
        Mat::zeros(4, 4)
    }
}

/// A support (bearing) between a node and ground: translational springs and dampers,
/// each coefficient a [`SpeedTable`] in the spin speed.
///
/// The force on the shaft is `-[kxx kxy; kyx kyy] [x; y] - [cxx cxy; cyx cyy] [x'; y']`.
/// Coefficients may have any finite sign (an AMB has negative position stiffness).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Support {
    /// The node.
    pub node: NodeId,
    /// Direct stiffness in x, N/m.
    pub kxx: SpeedTable,
    /// Cross stiffness (force in x per y), N/m.
    pub kxy: SpeedTable,
    /// Cross stiffness (force in y per x), N/m.
    pub kyx: SpeedTable,
    /// Direct stiffness in y, N/m.
    pub kyy: SpeedTable,
    /// Direct damping in x, N s/m.
    pub cxx: SpeedTable,
    /// Cross damping, N s/m.
    pub cxy: SpeedTable,
    /// Cross damping, N s/m.
    pub cyx: SpeedTable,
    /// Direct damping in y, N s/m.
    pub cyy: SpeedTable,
}

impl Support {
    /// An isotropic support: `kxx = kyy = k`, `cxx = cyy = c`, no cross terms.
    pub fn isotropic(node: NodeId, stiffness: f64, damping: f64) -> Self {
        Self::orthotropic(node, stiffness, stiffness, damping, damping)
    }

    /// Different direct coefficients in x and y, no cross terms.
    pub fn orthotropic(node: NodeId, kxx: f64, kyy: f64, cxx: f64, cyy: f64) -> Self {
        Self {
            node,
            kxx: kxx.into(),
            kxy: 0.0.into(),
            kyx: 0.0.into(),
            kyy: kyy.into(),
            cxx: cxx.into(),
            cxy: 0.0.into(),
            cyx: 0.0.into(),
            cyy: cyy.into(),
        }
    }

    /// The 2x2 stiffness `[[kxx, kxy], [kyx, kyy]]` at `speed`.
    pub fn stiffness_at(&self, speed: f64) -> [[f64; 2]; 2] {
        [
            [self.kxx.at(speed), self.kxy.at(speed)],
            [self.kyx.at(speed), self.kyy.at(speed)],
        ]
    }

    /// The 2x2 damping `[[cxx, cxy], [cyx, cyy]]` at `speed`.
    pub fn damping_at(&self, speed: f64) -> [[f64; 2]; 2] {
        [
            [self.cxx.at(speed), self.cxy.at(speed)],
            [self.cyx.at(speed), self.cyy.at(speed)],
        ]
    }

    pub(crate) fn validate(&self, name: &str) -> Result<()> {
        for (c, t) in [
            ("kxx", &self.kxx),
            ("kxy", &self.kxy),
            ("kyx", &self.kyx),
            ("kyy", &self.kyy),
            ("cxx", &self.cxx),
            ("cxy", &self.cxy),
            ("cyx", &self.cyx),
            ("cyy", &self.cyy),
        ] {
            t.validate(name, c)?;
        }
        let el = || name.to_string();
        finite(&el, "kxx", self.kxx.at(0.0))
    }
}

fn two_by_two(c: [[f64; 2]; 2]) -> Mat<f64> {
    let mut m = Mat::zeros(4, 4);
    m[(X, X)] = c[0][0];
    m[(X, Y)] = c[0][1];
    m[(Y, X)] = c[1][0];
    m[(Y, Y)] = c[1][1];
    m
}

impl RotorElement for Support {
    fn nodes(&self) -> Vec<NodeId> {
        vec![self.node]
    }
    fn mass(&self) -> Mat<f64> {
        Mat::zeros(4, 4)
    }
    fn stiffness(&self, speed: f64) -> Mat<f64> {
        two_by_two(self.stiffness_at(speed))
    }
    fn damping(&self, speed: f64) -> Mat<f64> {
        two_by_two(self.damping_at(speed))
    }
    fn gyroscopic(&self) -> Mat<f64> {
        Mat::zeros(4, 4)
    }
}

/// A kinematic constraint: DOFs of a node held at zero (removed from the analysis).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Constraint {
    /// The node.
    pub node: NodeId,
    /// Which local DOFs `[x, y, alpha, beta]` are fixed.
    pub fixed: [bool; 4],
}

impl Constraint {
    /// A pin: `x` and `y` fixed, rotations free.
    pub fn pinned(node: NodeId) -> Self {
        Self {
            node,
            fixed: [true, true, false, false],
        }
    }

    /// A clamp: all four DOFs fixed.
    pub fn clamped(node: NodeId) -> Self {
        Self {
            node,
            fixed: [true; 4],
        }
    }
}
