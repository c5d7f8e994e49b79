//! The independent node and loop equations of a magnetic network (spec 2.10, steps 1-7),
//! and the book's matrix form of them at a rotor pose (spec 2.10.1).
//!
//! ambkit derives the equations from the graph:
//!
//! - node equations (conservation of flux): one per node, except one reference node per
//!   connected component, so `n_n = n_nodes - n_components`;
//! - loop equations (Ampère): the fundamental cycles of a breadth-first spanning forest,
//!   one per branch outside the forest, so `n_l = n_b - n_nodes + n_components`;
//! - `n_n + n_l = n_b` (spec 2.10 step 5) then holds by construction and is checked.
//!
//! The book picks its loops by hand (e.g. adjacent pole pairs in 2.11.2); ambkit's
//! fundamental cycles and signs may differ from the book's rows by row operations
//! (adding, subtracting, negating loop equations). The solution for the fluxes, and
//! everything computed from it, is the same.

use faer::Mat;

use crate::error::{MagneticsError, Result};
use crate::material::MU0;
use crate::network::{BranchId, BranchKind, MagneticNetwork, NodeId};
use crate::pose::Pose;

/// A conservation-of-flux equation at one node: `sum sign * Phi_b = 0`, with sign
/// `+1` for a branch whose positive flux leaves the node and `-1` for one entering it.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeEquation {
    /// The node.
    pub node: NodeId,
    /// The branches meeting at the node with their signs.
    pub branches: Vec<(BranchId, f64)>,
}

/// An independent flux loop: the branches it traverses, `+1` along the branch's
/// positive direction, `-1` against it. Its Ampère equation is
/// `sum sign * (H l)_b = sum sign * (MMF sources)_b`.
#[derive(Debug, Clone, PartialEq)]
pub struct FluxLoop {
    /// Traversed branches with signs, in traversal order.
    pub branches: Vec<(BranchId, f64)>,
}

/// The independent equations of a network (spec 2.10 steps 1-5).
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkEquations {
    /// Number of nodes.
    pub n_nodes: usize,
    /// Number of branches `n_b` (unknown fluxes).
    pub n_branches: usize,
    /// Number of connected components of the graph.
    pub n_components: usize,
    /// The `n_n` independent node equations.
    pub nodes: Vec<NodeEquation>,
    /// The `n_l` independent loops.
    pub loops: Vec<FluxLoop>,
}

/// Derives the independent node and loop equations of `net`.
///
/// Errors (naming the element): a network without branches; a floating node (no
/// branch touches it); a branch on no closed flux path (a dangling branch, whose flux
/// is forced to zero: almost always a modelling mistake). Allowed: several connected
/// components (e.g. the two horseshoes of 2.11.1 when their rotor parts are modelled
/// apart), components without coils (they carry no flux) and components without gaps
/// (they produce no force).
///
/// Complexity: O(n_nodes + n_b * d) with d the longest tree path (a breadth-first
/// spanning forest keeps d short).
pub fn derive_equations(net: &MagneticNetwork) -> Result<NetworkEquations> {
    let n_nodes = net.nodes().len();
    let branches = net.branches();
    let n_b = branches.len();
    if n_b == 0 {
        return Err(MagneticsError::Topology(
            "the network has no branches: add air gaps, iron paths, leakage permeances or magnets"
                .into(),
        ));
    }
    // Adjacency: node -> (branch, other node).
    let mut adjacency: Vec<Vec<(usize, usize)>> = vec![Vec::new(); n_nodes];
    for (b, br) in branches.iter().enumerate() {
        adjacency[br.from.0].push((b, br.to.0));
        adjacency[br.to.0].push((b, br.from.0));
    }
    if let Some(node) = adjacency.iter().position(Vec::is_empty) {
        return Err(MagneticsError::Topology(format!(
            "node {} is floating: no branch touches it; connect it or remove it",
            net.nodes()[node]
        )));
    }

    // Breadth-first spanning forest: parent[v] = (parent node, branch), depth for LCA walks.
    let mut parent: Vec<Option<(usize, usize)>> = vec![None; n_nodes];
    let mut depth = vec![usize::MAX; n_nodes];
    let mut in_tree = vec![false; n_b];
    let mut roots = Vec::new();
    let mut queue = std::collections::VecDeque::new();
    for start in 0..n_nodes {
        if depth[start] != usize::MAX {
            continue;
        }
        roots.push(start);
        depth[start] = 0;
        queue.push_back(start);
        while let Some(u) = queue.pop_front() {
            for &(b, v) in &adjacency[u] {
                if depth[v] == usize::MAX {
                    depth[v] = depth[u] + 1;
                    parent[v] = Some((u, b));
                    in_tree[b] = true;
                    queue.push_back(v);
                }
            }
        }
    }
    let n_components = roots.len();

    // Sign of tree branch `b` when traversed from node `a` to node `c`.
    let sign = |b: usize, a: usize| -> f64 { if branches[b].from.0 == a { 1.0 } else { -1.0 } };

    let mut loops = Vec::with_capacity(n_b + n_components - n_nodes);
    let mut covered = vec![false; n_b];
    for (b, br) in branches.iter().enumerate() {
        if in_tree[b] {
            continue;
        }
        // Loop: along b from `from` to `to`, then back through the tree to `from`.
        let (mut u, mut v) = (br.to.0, br.from.0);
        let mut up = vec![(BranchId(b), 1.0)]; // path from `to` up towards the LCA
        let mut down = Vec::new(); // path from `from` up to the LCA, reversed later
        while u != v {
            if depth[u] >= depth[v] {
                let (p, t) = tree_step(&parent, u)?;
                up.push((BranchId(t), sign(t, u)));
                u = p;
            } else {
                let (p, t) = tree_step(&parent, v)?;
                // Traversed from p down to v.
                down.push((BranchId(t), sign(t, p)));
                v = p;
            }
        }
        down.reverse();
        up.extend(down);
        for &(id, _) in &up {
            covered[id.0] = true;
        }
        loops.push(FluxLoop { branches: up });
    }
    if let Some(b) = covered.iter().position(|c| !c) {
        return Err(MagneticsError::Topology(format!(
            "branch {} lies on no closed flux path (a dangling branch carries no flux); \
             connect both of its nodes into a loop or remove it",
            branches[b].name
        )));
    }

    let mut nodes = Vec::with_capacity(n_nodes - n_components);
    for (node, adj) in adjacency.iter().enumerate() {
        if parent[node].is_none() {
            continue; // a component's reference node
        }
        let eq = adj
            .iter()
            .map(|&(b, _)| {
                let s = if branches[b].from.0 == node {
                    1.0
                } else {
                    -1.0
                };
                (BranchId(b), s)
            })
            .collect();
        nodes.push(NodeEquation {
            node: NodeId(node),
            branches: eq,
        });
    }
    if nodes.len() + loops.len() != n_b {
        return Err(MagneticsError::Topology(format!(
            "internal check n_n + n_l = n_b failed: {} + {} != {}",
            nodes.len(),
            loops.len(),
            n_b
        )));
    }
    Ok(NetworkEquations {
        n_nodes,
        n_branches: n_b,
        n_components,
        nodes,
        loops,
    })
}

fn tree_step(parent: &[Option<(usize, usize)>], node: usize) -> Result<(usize, usize)> {
    parent[node].ok_or_else(|| {
        MagneticsError::Topology(format!(
            "internal error: node {node} has no parent in the spanning tree"
        ))
    })
}

/// The book's matrix form of the network at a pose (spec 2.10.1, 2.11.2), for inspection:
/// `R(q) B = N I + s` and `f_c = B^T A_c B`.
///
/// Unknowns are branch flux densities `B_b = Phi_b / A_b` (for a leakage permeance,
/// which has no area, `A_b = 1 m^2`, i.e. its column is the flux in Wb). Rows are the
/// `n_l` loop equations first (entries `sign * H_b l_b / B_b`: `g/mu0` for gaps,
/// `l/(mu0 mu_r)` for linear iron, the initial reluctivity for saturating iron,
/// `A_b/P_b` for leakage, `l/(mu0 mu_rec)` for magnets), then the `n_n` node equations
/// (entries `sign * A_b`; the book writes `mu0 A_b` inside a `1/mu0` prefactor).
/// ambkit's loops may differ from the book's by row operations (see the module docs).
#[derive(Debug, Clone)]
pub struct BookMatrices {
    /// `R` (n_b x n_b), the book's impedance matrix.
    pub r: Mat<f64>,
    /// `N` (n_b x n_coils), the linkage matrix (node rows are zero).
    pub n: Mat<f64>,
    /// Constant MMF sources of permanent magnets per row, A (zero without magnets).
    pub source: Vec<f64>,
    /// Force summation matrices `A_c` (n_b x n_b, diagonal) in the order of
    /// [`crate::ForceComponent::ALL`] (Fx, Fy, Fz, Mx, My, Mz):
    /// `A_b w_cb / (2 mu0)` on gap columns, `w` the gap normal (or `lever x normal`).
    pub force_summation: [Mat<f64>; 6],
    /// `dR/dq_j` for the pose coordinates x, y, z, rx, ry, rz.
    pub d_r: [Mat<f64>; 6],
    /// The area `A_b` used to turn each column's flux into flux density, m^2.
    pub area: Vec<f64>,
    /// The equations the rows come from.
    pub equations: NetworkEquations,
}

/// Builds [`BookMatrices`] of `net` at `pose`. Errors as [`derive_equations`], or
/// `GapClosed` if the pose closes a gap. Complexity: O(n_b^2) (dense output).
pub fn book_matrices(net: &MagneticNetwork, pose: &Pose) -> Result<BookMatrices> {
    let equations = derive_equations(net)?;
    let branches = net.branches();
    let n_b = branches.len();
    let n_c = net.coils().len();
    let n_l = equations.loops.len();
    let mut area = vec![1.0; n_b];
    // Reluctivity-times-length per unit flux density, and its pose derivatives.
    let mut drop = vec![0.0; n_b];
    let mut d_drop = vec![[0.0; 6]; n_b];
    let mut mmf = vec![0.0; n_b];
    let mut weights = vec![[0.0; 6]; n_b];
    for (b, br) in branches.iter().enumerate() {
        match &br.kind {
            BranchKind::AirGap(g) => {
                area[b] = g.area;
                let len = crate::solve::gap_length(g, pose);
                if len <= 0.0 {
                    return Err(MagneticsError::GapClosed {
                        gap: br.name.clone(),
                        length: len,
                        nominal: g.length,
                    });
                }
                drop[b] = len / MU0;
                let w = crate::solve::gap_weights(g);
                weights[b] = w;
                for j in 0..6 {
                    d_drop[b][j] = -w[j] / MU0;
                }
            }
            BranchKind::Iron(i) => {
                area[b] = i.area;
                drop[b] = i.length * i.material.dh_db(0.0);
            }
            BranchKind::Leakage { permeance } => drop[b] = 1.0 / permeance,
            BranchKind::Magnet(m) => {
                area[b] = m.area;
                drop[b] = m.length / (MU0 * m.recoil_permeability);
                mmf[b] = m.coercivity * m.length;
            }
        }
    }
    let mut r = Mat::<f64>::zeros(n_b, n_b);
    let mut n = Mat::<f64>::zeros(n_b, n_c);
    let mut source = vec![0.0; n_b];
    let mut d_r: [Mat<f64>; 6] = std::array::from_fn(|_| Mat::<f64>::zeros(n_b, n_b));
    let mut link = vec![vec![0.0; n_c]; n_b];
    for (k, coil) in net.coils().iter().enumerate() {
        for &(b, s) in &coil.links {
            link[b.0][k] += s * coil.turns;
        }
    }
    for (row, lp) in equations.loops.iter().enumerate() {
        for &(b, s) in &lp.branches {
            r[(row, b.0)] += s * drop[b.0];
            source[row] += s * mmf[b.0];
            for k in 0..n_c {
                n[(row, k)] += s * link[b.0][k];
            }
            for j in 0..6 {
                d_r[j][(row, b.0)] += s * d_drop[b.0][j];
            }
        }
    }
    for (i, eq) in equations.nodes.iter().enumerate() {
        for &(b, s) in &eq.branches {
            r[(n_l + i, b.0)] += s * area[b.0];
        }
    }
    let force_summation = std::array::from_fn(|c| {
        let mut a = Mat::<f64>::zeros(n_b, n_b);
        for b in 0..n_b {
            a[(b, b)] = area[b] * weights[b][c] / (2.0 * MU0);
        }
        a
    });
    Ok(BookMatrices {
        r,
        n,
        source,
        force_summation,
        d_r,
        area,
        equations,
    })
}
