//! The magnetic network: nodes, branches (air gaps, iron paths, leakage permeances,
//! permanent magnets) and coils linking branches (spec 2.10 steps 1-6).
//!
//! A network is a graph the user describes; the loop and node equations are derived
//! from it (module `equations`), never typed in.

use crate::error::{MagneticsError, Result};
use crate::material::Material;

/// The most turns a coil may have. Real AMB coils have tens to a few thousand; a
/// million-fold margin keeps `N²` inductances and `N I` forces far from overflow (a
/// coil of 1e300 turns made the current gain and the inductance infinite).
pub const MAX_TURNS: f64 = 1e7;

/// The shortest air gap, m (1 nm, below the roughness of any machined surface): a
/// nominal gap below it is refused and a pose that leaves less is a closed gap. A gap of
/// 1e-311 m made the reluctance subnormal and the current gain infinite.
pub const MIN_GAP: f64 = 1e-9;

/// Index of a node.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct NodeId(pub usize);

/// Index of a branch.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct BranchId(pub usize);

/// Index of a coil.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct CoilId(pub usize);

/// An air gap between a stator pole face and the rotor.
///
/// Its length at a rotor pose is `g = g0 - n . (t + theta x r)` with `t` the rotor
/// translation, `theta` its (small) rotation vector, `n` the unit `normal` and `r`
/// the `lever`; the Maxwell-stress force on the rotor is `B^2 A / (2 mu0) n`
/// (spec 1.4.3, 2.4), its moment about the reference point `r x f`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AirGap {
    /// Pole-face area A, m^2 (> 0).
    pub area: f64,
    /// Nominal length g0 at the centred pose, m (> 0).
    pub length: f64,
    /// Unit vector from the rotor surface towards the pole face, in the rotor frame
    /// (a radial pole at angle theta: `[cos theta, sin theta, 0]`).
    pub normal: [f64; 3],
    /// Centre of the pole face relative to the rotor reference point, m (for
    /// moments and tilts; zeros for a purely translational actuator).
    pub lever: [f64; 3],
}

/// A path through stator or rotor iron.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IronPath {
    /// Mean path length, m (> 0).
    pub length: f64,
    /// Cross-section area, m^2 (> 0).
    pub area: f64,
    /// The material.
    pub material: Material,
}

/// A permanent magnet: an MMF source `H_c l` in series with its internal reluctance
/// `l / (mu0 mu_rec A)`, magnetized from the branch's `from` node towards its `to` node.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PermanentMagnet {
    /// Magnet length along the magnetization, m (> 0).
    pub length: f64,
    /// Pole area, m^2 (> 0).
    pub area: f64,
    /// Coercivity H_c, A/m (>= 0).
    pub coercivity: f64,
    /// Recoil relative permeability mu_rec (> 0, typically 1.05).
    pub recoil_permeability: f64,
}

/// What a branch is made of.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum BranchKind {
    /// An air gap to the rotor (pose dependent; produces force).
    AirGap(AirGap),
    /// An iron path (linear or saturating).
    Iron(IronPath),
    /// A fixed leakage or fringing permeance, Wb/A (H) (> 0).
    Leakage {
        /// Permeance P, so the reluctance is 1/P.
        permeance: f64,
    },
    /// A permanent magnet.
    Magnet(PermanentMagnet),
}

/// A branch of the network, carrying flux from `from` to `to`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Branch {
    /// A name for messages and output ("gap 3", "pole 3 iron").
    pub name: String,
    /// Tail node: positive flux leaves it.
    pub from: NodeId,
    /// Head node: positive flux enters it.
    pub to: NodeId,
    /// The element.
    pub kind: BranchKind,
}

/// A coil of `turns` turns wound around one or more branches.
///
/// `links[k] = (branch, sense)`: a current `I > 0` drives an MMF `sense * turns * I`
/// along the branch's positive direction (`sense` is +1 or -1).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Coil {
    /// A name for messages and output.
    pub name: String,
    /// Number of turns N (> 0).
    pub turns: f64,
    /// Linked branches with winding sense.
    pub links: Vec<(BranchId, f64)>,
}

/// A magnetic network as the user (or a builder) describes it.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MagneticNetwork {
    nodes: Vec<String>,
    branches: Vec<Branch>,
    coils: Vec<Coil>,
}

impl MagneticNetwork {
    /// An empty network.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a node with a name (for messages) and returns its id.
    pub fn add_node(&mut self, name: impl Into<String>) -> NodeId {
        self.nodes.push(name.into());
        NodeId(self.nodes.len() - 1)
    }

    /// Adds an air gap from `from` to `to`. Errors on non-positive area or length,
    /// a non-unit normal, or unknown nodes.
    pub fn add_air_gap(
        &mut self,
        name: impl Into<String>,
        from: NodeId,
        to: NodeId,
        gap: AirGap,
    ) -> Result<BranchId> {
        let name = name.into();
        positive(&name, "area", gap.area)?;
        positive(&name, "length", gap.length)?;
        if gap.length < MIN_GAP {
            return Err(MagneticsError::InvalidParameter {
                element: name,
                quantity: "length",
                value: gap.length,
                valid: format!("an air gap of at least {MIN_GAP:e} m (1 nm)"),
            });
        }
        let norm = gap.normal.iter().map(|c| c * c).sum::<f64>().sqrt();
        if (norm - 1.0).abs().is_nan() || (norm - 1.0).abs() > 1e-9 {
            return Err(MagneticsError::InvalidParameter {
                element: name,
                quantity: "normal length",
                value: norm,
                valid: "the normal must be a unit vector".into(),
            });
        }
        if gap.lever.iter().any(|c| !c.is_finite()) {
            return Err(MagneticsError::InvalidParameter {
                element: name,
                quantity: "lever",
                value: f64::NAN,
                valid: "finite coordinates in m".into(),
            });
        }
        self.push_branch(name, from, to, BranchKind::AirGap(gap))
    }

    /// Adds an iron path.
    pub fn add_iron(
        &mut self,
        name: impl Into<String>,
        from: NodeId,
        to: NodeId,
        iron: IronPath,
    ) -> Result<BranchId> {
        let name = name.into();
        positive(&name, "length", iron.length)?;
        positive(&name, "area", iron.area)?;
        self.push_branch(name, from, to, BranchKind::Iron(iron))
    }

    /// Adds a leakage or fringing permeance (H).
    pub fn add_leakage(
        &mut self,
        name: impl Into<String>,
        from: NodeId,
        to: NodeId,
        permeance: f64,
    ) -> Result<BranchId> {
        let name = name.into();
        positive(&name, "permeance", permeance)?;
        self.push_branch(name, from, to, BranchKind::Leakage { permeance })
    }

    /// Adds a permanent magnet magnetized from `from` towards `to`.
    pub fn add_magnet(
        &mut self,
        name: impl Into<String>,
        from: NodeId,
        to: NodeId,
        magnet: PermanentMagnet,
    ) -> Result<BranchId> {
        let name = name.into();
        positive(&name, "length", magnet.length)?;
        positive(&name, "area", magnet.area)?;
        positive(&name, "recoil permeability", magnet.recoil_permeability)?;
        if !(magnet.coercivity.is_finite() && magnet.coercivity >= 0.0) {
            return Err(MagneticsError::InvalidParameter {
                element: name,
                quantity: "coercivity",
                value: magnet.coercivity,
                valid: "finite and >= 0 A/m".into(),
            });
        }
        self.push_branch(name, from, to, BranchKind::Magnet(magnet))
    }

    /// Adds a coil of `turns` turns linking `links` (branch, sense = +1 or -1).
    /// Errors if it links nothing, links an unknown branch, or has non-positive turns.
    pub fn add_coil(
        &mut self,
        name: impl Into<String>,
        turns: f64,
        links: &[(BranchId, f64)],
    ) -> Result<CoilId> {
        let name = name.into();
        positive(&name, "turns", turns)?;
        if turns > MAX_TURNS {
            return Err(MagneticsError::InvalidParameter {
                element: format!("coil {name}"),
                quantity: "turns",
                value: turns,
                valid: format!("at most {MAX_TURNS:e} turns"),
            });
        }
        if links.is_empty() {
            return Err(MagneticsError::Topology(format!(
                "coil {name} links no branch"
            )));
        }
        for &(b, sense) in links {
            if b.0 >= self.branches.len() {
                return Err(MagneticsError::UnknownReference {
                    element: format!("coil {name}"),
                    what: "branch",
                    index: b.0,
                    count: self.branches.len(),
                });
            }
            if sense != 1.0 && sense != -1.0 {
                return Err(MagneticsError::InvalidParameter {
                    element: format!("coil {name}"),
                    quantity: "winding sense",
                    value: sense,
                    valid: "+1 or -1".into(),
                });
            }
        }
        self.coils.push(Coil {
            name,
            turns,
            links: links.to_vec(),
        });
        Ok(CoilId(self.coils.len() - 1))
    }

    /// Node names.
    pub fn nodes(&self) -> &[String] {
        &self.nodes
    }
    /// Branches in insertion order.
    pub fn branches(&self) -> &[Branch] {
        &self.branches
    }
    /// Coils in insertion order.
    pub fn coils(&self) -> &[Coil] {
        &self.coils
    }
    /// The air-gap branches, in branch order, with their ids.
    pub fn air_gaps(&self) -> impl Iterator<Item = (BranchId, &Branch, &AirGap)> {
        self.branches
            .iter()
            .enumerate()
            .filter_map(|(i, b)| match &b.kind {
                BranchKind::AirGap(g) => Some((BranchId(i), b, g)),
                _ => None,
            })
    }

    fn push_branch(
        &mut self,
        name: String,
        from: NodeId,
        to: NodeId,
        kind: BranchKind,
    ) -> Result<BranchId> {
        for node in [from, to] {
            if node.0 >= self.nodes.len() {
                return Err(MagneticsError::UnknownReference {
                    element: format!("branch {name}"),
                    what: "node",
                    index: node.0,
                    count: self.nodes.len(),
                });
            }
        }
        if from == to {
            return Err(MagneticsError::Topology(format!(
                "branch {name} starts and ends at node {}: a branch must join two different nodes",
                self.nodes[from.0]
            )));
        }
        self.branches.push(Branch {
            name,
            from,
            to,
            kind,
        });
        Ok(BranchId(self.branches.len() - 1))
    }
}

fn positive(element: &str, quantity: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(MagneticsError::InvalidParameter {
            element: element.to_string(),
            quantity,
            value,
            valid: format!("{quantity} must be finite and > 0"),
        })
    }
}
