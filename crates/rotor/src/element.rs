//! The element contract, typed ids and the DOF layout.
//!
//! # DOFs and sign conventions
//!
//! The shaft axis is `z`; the model is lateral only, with 4 DOFs per node in the order
//! `[x, y, alpha, beta]` (global index `4 node + local`):
//!
//! - `x`, `y`: translations of the shaft centre, m;
//! - `alpha`: small rotation about `+x` (right hand), rad. For a slender shaft
//!   `alpha = -dy/dz`;
//! - `beta`: small rotation about `+y` (right hand), rad. For a slender shaft
//!   `beta = +dx/dz`.
//!
//! So the x-z plane holds `(x, beta)` and the y-z plane `(y, alpha)`, and the spin
//! `Omega` is about `+z`. The gyroscopic moments of a spinning disk with polar inertia
//! `I_p` are `M_alpha = +Omega I_p beta'` and `M_beta = -Omega I_p alpha'` on the
//! left-hand side of `M q'' + (C + Omega G) q' + K q = f`, so `G[alpha, beta] = +I_p`
//! and `G[beta, alpha] = -I_p`. This is the ROSS convention: ROSS's 6-DOF node
//! `[x, y, z, alpha, beta, theta]` maps to ours by dropping `z` and `theta` (ROSS local
//! indices 0, 1, 3, 4 are ours 0, 1, 2, 3), with no sign changes.

use faer::Mat;

/// DOFs per node: `[x, y, alpha, beta]`.
pub const DOFS_PER_NODE: usize = 4;
/// Local index of `x` in a node.
pub const X: usize = 0;
/// Local index of `y` in a node.
pub const Y: usize = 1;
/// Local index of `alpha` (rotation about x) in a node.
pub const ALPHA: usize = 2;
/// Local index of `beta` (rotation about y) in a node.
pub const BETA: usize = 3;

/// A node of the shaft, numbered from the left end (node 0) to the right.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize,
)]
pub struct NodeId(pub usize);

impl NodeId {
    /// The global index of local DOF `local` (one of [`X`], [`Y`], [`ALPHA`], [`BETA`]).
    pub fn dof(self, local: usize) -> usize {
        DOFS_PER_NODE * self.0 + local
    }
}

impl std::fmt::Display for NodeId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "node {}", self.0)
    }
}

/// Which kind of element an [`ElementId`] refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum ElementKind {
    /// A shaft (beam) element.
    Shaft,
    /// A lumped disk.
    Disk,
    /// A point mass.
    PointMass,
    /// A support (bearing spring and damper).
    Support,
    /// A user element given through [`RotorElement`].
    Custom,
}

/// An element of a [`crate::Rotor`]: its kind and its index among elements of that kind,
/// in the order they were given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct ElementId {
    /// The kind of element.
    pub kind: ElementKind,
    /// Index among the elements of that kind.
    pub index: usize,
}

impl std::fmt::Display for ElementId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kind = match self.kind {
            ElementKind::Shaft => "shaft element",
            ElementKind::Disk => "disk",
            ElementKind::PointMass => "point mass",
            ElementKind::Support => "support",
            ElementKind::Custom => "element",
        };
        write!(f, "{kind} {}", self.index)
    }
}

/// The contract every rotor element fulfils (as ROSS's `Element`): mass, stiffness and
/// damping at a spin speed, gyroscopic matrix, and the DOF mapping.
///
/// The element matrices are square of size `4 * nodes().len()`; local DOF `4 k + j`
/// is DOF `j` (`[x, y, alpha, beta]`) of node `nodes()[k]`. The equations of motion are
/// `M q'' + (C(Omega) + Omega G) q' + K(Omega) q = f`.
///
/// Later stages (AMBs as supports, seals) implement this trait and are added to a rotor
/// with [`crate::RotorBuilder::element`].
pub trait RotorElement: std::fmt::Debug + Send + Sync {
    /// The nodes this element connects, in the order of its local DOFs.
    fn nodes(&self) -> Vec<NodeId>;
    /// Mass matrix, kg and kg m^2.
    fn mass(&self) -> Mat<f64>;
    /// Stiffness matrix at the spin speed `speed` (rad/s), N/m, N and N m/rad.
    fn stiffness(&self, speed: f64) -> Mat<f64>;
    /// Damping matrix at the spin speed `speed` (rad/s), without the gyroscopic part.
    fn damping(&self, speed: f64) -> Mat<f64>;
    /// Gyroscopic matrix per unit spin speed (skew-symmetric), kg m^2.
    fn gyroscopic(&self) -> Mat<f64>;
    /// Global DOF indices of the local DOFs (`4 node + j`).
    fn dof_mapping(&self) -> Vec<usize> {
        self.nodes()
            .iter()
            .flat_map(|n| (0..DOFS_PER_NODE).map(move |j| n.dof(j)))
            .collect()
    }
}

/// Speed-dependent coefficient: a constant or a table interpolated linearly in speed.
///
/// Outside the table the end values are held (no extrapolation).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum SpeedTable {
    /// The same value at every speed.
    Constant(f64),
    /// Values at strictly increasing speeds (rad/s).
    Table {
        /// Speeds, rad/s, strictly increasing.
        speeds: Vec<f64>,
        /// Values at those speeds.
        values: Vec<f64>,
    },
}

impl Default for SpeedTable {
    fn default() -> Self {
        SpeedTable::Constant(0.0)
    }
}

impl From<f64> for SpeedTable {
    fn from(v: f64) -> Self {
        SpeedTable::Constant(v)
    }
}

impl SpeedTable {
    /// The value at `speed`, linearly interpolated; end values held outside the table.
    ///
    /// Cost: O(log n) for a table of n points.
    pub fn at(&self, speed: f64) -> f64 {
        match self {
            SpeedTable::Constant(v) => *v,
            SpeedTable::Table { speeds, values } => {
                let n = speeds.len().min(values.len());
                if n == 0 {
                    return 0.0;
                }
                if n == 1 || speed <= speeds[0] {
                    return values[0];
                }
                if speed >= speeds[n - 1] {
                    return values[n - 1];
                }
                let i = speeds[..n].partition_point(|&s| s <= speed).clamp(1, n - 1);
                let (s0, s1) = (speeds[i - 1], speeds[i]);
                let t = (speed - s0) / (s1 - s0);
                values[i - 1] + t * (values[i] - values[i - 1])
            }
        }
    }

    /// Checks the table: finite values, equal lengths, speeds strictly increasing.
    pub(crate) fn validate(&self, element: &str, coefficient: &'static str) -> crate::Result<()> {
        let bad = |problem: String| crate::RotorError::BadTable {
            element: element.to_string(),
            coefficient,
            problem,
        };
        match self {
            SpeedTable::Constant(v) if v.is_finite() => Ok(()),
            SpeedTable::Constant(v) => Err(bad(format!("value {v} must be finite"))),
            SpeedTable::Table { speeds, values } => {
                if speeds.is_empty() || speeds.len() != values.len() {
                    return Err(bad(format!(
                        "{} speeds and {} values; give the same number, at least one",
                        speeds.len(),
                        values.len()
                    )));
                }
                if speeds.iter().chain(values).any(|v| !v.is_finite()) {
                    return Err(bad("speeds and values must be finite".into()));
                }
                if speeds.windows(2).any(|w| w[1] <= w[0]) {
                    return Err(bad("speeds must increase strictly".into()));
                }
                Ok(())
            }
        }
    }
}
