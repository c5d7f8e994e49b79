//! Branch and bound over the block intervals, with the separable dual as the bound.
//!
//! A node is a box of block intervals. Its bound is the exact dual `D(λ, μ)` at the
//! multipliers of its convex relaxation ([`super::relaxation`]), sharpened by the exact
//! multipliers of any KKT point polished inside it; its incumbents come from the primal
//! heuristics of [`super::recovery`]. A node whose bound does not exceed the incumbent by
//! more than the tolerance is closed. Otherwise the block that contributes most to the
//! relaxation gap, `a_j(λ) (s_j − ζ_j²)` (a convex block whose lifted square lies on the
//! chord, not the parabola), is split: at 0 while its interval straddles 0 (this fixes
//! the sign of a saturated pole, which is exactly what the separable dual cannot see:
//! the parity of the saturated poles that must balance the flux), else at the
//! relaxation's value. The relaxation gap of a block shrinks with the square of its
//! interval's width, so the search terminates; nodes are taken best-first, so the
//! largest open bound is always known and the gap is reported if the node budget runs
//! out. When the problem is invariant under `ζ → −ζ` (no offset flux), one block's
//! sign is fixed at the root.
//!
//! Two economies keep the tree cheap where the bound is blind for many levels (the
//! signs of the saturated poles of an odd stator, which only flux conservation
//! couples): a child is first tried against the dual at multipliers already known (its
//! parent's, the incumbent's, and a ring of recent closers, which close most sibling
//! sign patterns without a solve), and a child whose parent's relaxation names further
//! blocks to split defers its own relaxation until that evidence is used up.
//!
//! The capacity is certified when the largest bound of the open nodes is within the
//! tolerance of a feasible pattern: [`Certificate::DualTight`] when the root closes,
//! [`Certificate::BranchAndBound`] when the tree does.

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::rc::Rc;

use super::blocks::{Blocks, Direction};
use super::recovery::Candidate;
use super::relaxation::{Relaxed, Workspace, relax};
use super::work::{WorkMeter, node_cost};
use super::{CapacityProblem, Certificate, DirectionCapacity, invalid};
use crate::error::Result;

/// Relative tolerance of the certificate: the bound may exceed the capacity by this much
/// of the force scale (largest branch weight times the number of branches).
pub(super) const CERTIFICATE_TOL: f64 = 1e-9;

/// Smallest interval the search splits (in block units).
const MIN_SPLIT: f64 = 1e-9;

/// An open node.
#[derive(Debug)]
struct Node {
    bound: f64,
    region: Region,
    /// The node's relaxation, or an ancestor's while `pending` is set.
    relaxed: Rc<Relaxed>,
    /// Set for a node whose relaxation is deferred.
    pending: Option<Pending>,
}

/// What a deferred node inherits besides the relaxation.
#[derive(Debug, Clone)]
struct Pending {
    /// The blocks split since the relaxation was solved (not split again on its
    /// evidence).
    split: Vec<bool>,
    /// Smallest split score worth a split without a new solve: a fraction of the
    /// largest in the relaxation (an interior-point iterate leaves every block slightly
    /// off its parabola; only the blocks that carry the relaxation gap count).
    floor: f64,
}

/// Fraction of the largest split score a block needs to be split on inherited evidence.
const DEFER_FLOOR: f64 = 0.1;

/// A node's box: block intervals, and in control branching the box of controls they
/// come from.
#[derive(Debug, Clone)]
struct Region {
    lo: Vec<f64>,
    hi: Vec<f64>,
    controls: Option<(Vec<f64>, Vec<f64>)>,
}

impl PartialEq for Node {
    fn eq(&self, other: &Self) -> bool {
        self.bound.total_cmp(&other.bound) == Ordering::Equal
    }
}
impl Eq for Node {}
impl PartialOrd for Node {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Node {
    fn cmp(&self, other: &Self) -> Ordering {
        self.bound.total_cmp(&other.bound)
    }
}

/// The outcome of a search (scaled units).
#[derive(Debug)]
pub(super) struct Search {
    pub(super) best: Option<Candidate>,
    /// Largest bound of any node left open (or the incumbent when all closed).
    pub(super) bound: f64,
    pub(super) nodes: usize,
    /// The bound of the whole box.
    pub(super) root_bound: f64,
    pub(super) closed: bool,
}

/// State of one search.
struct Tree<'a> {
    blocks: &'a Blocks,
    d: &'a Direction,
    tol: f64,
    perp_tol: f64,
    ws: Workspace,
    best: Option<Candidate>,
    nodes: usize,
    /// Split boxes of the controls instead of block intervals (few controls, many
    /// blocks: a current law).
    by_controls: bool,
    /// Multipliers that recently closed a node by their dual bound (a ring): nodes of
    /// one search that differ only in signs the bound cannot see share them, so trying
    /// them first closes most such nodes without an interior-point solve.
    closers: Vec<(f64, Vec<f64>)>,
    next_closer: usize,
    /// The problem's work budget, charged per relaxation.
    work: &'a WorkMeter,
    /// The cost of one relaxation.
    node_cost: f64,
}

/// Size of the ring of closing multipliers.
const CLOSERS: usize = 8;

/// Largest number of free flux directions for which the search splits the controls.
const CONTROL_BRANCHING: usize = 3;

impl Tree<'_> {
    fn incumbent(&self) -> f64 {
        self.best.as_ref().map_or(f64::NEG_INFINITY, |c| c.t)
    }

    /// Relaxes `[lo, hi]`, updates the incumbent and returns the node if it stays open
    /// (tightened); writes the node's bound into `bound_out`.
    fn evaluate(
        &mut self,
        region: Region,
        parent: Option<&Relaxed>,
        bound_out: &mut f64,
    ) -> Option<Node> {
        let (lo, hi) = (&region.lo, &region.hi);
        let cutoff = self.incumbent() + self.tol;
        let cheap = self.cheap_bound(lo, hi, parent);
        if cheap <= cutoff {
            *bound_out = cheap;
            return None;
        }
        self.nodes += 1;
        self.work.charge(self.node_cost);
        let relaxed = relax(
            self.blocks,
            self.d,
            lo,
            hi,
            cutoff,
            0.1 * self.tol,
            &mut self.ws,
        );
        *bound_out = relaxed.bound;
        // Only the bound closes a node: a relaxation the interior point method did not
        // bring to feasibility is not thereby proven infeasible (its multipliers' rays,
        // followed by `relax`, bring the bound of an infeasible node below any cutoff).
        if relaxed.bound <= cutoff {
            self.remember_closer(&relaxed);
            return None;
        }
        let mut bound = relaxed.bound;
        // The Newton polish is the costly heuristic: at the root, and on every new
        // incumbent (to make it an exact KKT point); elsewhere only the cheap ones.
        if let Some(mut c) = self
            .blocks
            .recover(self.d, &relaxed, self.perp_tol, parent.is_none())
        {
            if c.t > self.incumbent()
                && let Some(p) =
                    self.blocks
                        .polished(self.d, c.zeta.clone(), c.lam, &c.mu, self.perp_tol)
                && p.t >= c.t - self.tol
            {
                c = p;
            }
            // The KKT multipliers of a pattern inside the node bound it too.
            if (0..lo.len()).all(|j| c.zeta[j] >= lo[j] - 1e-12 && c.zeta[j] <= hi[j] + 1e-12) {
                bound = bound.min(self.blocks.dual_value(self.d, lo, hi, c.lam, &c.mu));
            }
            if c.t > self.incumbent() {
                self.best = Some(c);
            }
        }
        *bound_out = bound;
        let cutoff = self.incumbent() + self.tol;
        if bound <= cutoff {
            return None;
        }
        Some(Node {
            bound,
            region,
            relaxed: Rc::new(relaxed),
            pending: None,
        })
    }

    /// The dual over `[lo, hi]` at multipliers already known: the parent's, the
    /// incumbent's and the recent closers' (a valid bound whatever they are).
    fn cheap_bound(&self, lo: &[f64], hi: &[f64], parent: Option<&Relaxed>) -> f64 {
        let cutoff = self.incumbent() + self.tol;
        let mut cheap = f64::INFINITY;
        if let Some(p) = parent {
            cheap = cheap.min(self.blocks.dual_value(self.d, lo, hi, p.lam, &p.mu));
        }
        if let Some(c) = &self.best {
            cheap = cheap.min(self.blocks.dual_value(self.d, lo, hi, c.lam, &c.mu));
        }
        for (lam, mu) in &self.closers {
            if cheap <= cutoff {
                break;
            }
            cheap = cheap.min(self.blocks.dual_value(self.d, lo, hi, *lam, mu));
        }
        cheap
    }

    /// A child of `node` (split at block `j`) whose relaxation is deferred: it keeps
    /// the parent's evidence while that names another block to split, so a chain of
    /// splits the bound cannot see (the signs of saturated poles) costs one solve at
    /// its end instead of one per level. `None` when a cheap bound closes it.
    fn defer(&mut self, region: Region, node: &Node, j: usize) -> Option<Node> {
        let cheap = self.cheap_bound(&region.lo, &region.hi, Some(&node.relaxed));
        if cheap <= self.incumbent() + self.tol {
            return None;
        }
        self.nodes += 1;
        let mut pending = node.pending.clone().unwrap_or_else(|| Pending {
            split: vec![false; region.lo.len()],
            floor: self.defer_floor(node),
        });
        pending.split[j] = true;
        Some(Node {
            bound: cheap.min(node.bound),
            region,
            relaxed: Rc::clone(&node.relaxed),
            pending: Some(pending),
        })
    }

    /// Adds the multipliers of a relaxation that closed its node to the ring.
    fn remember_closer(&mut self, relaxed: &Relaxed) {
        let entry = (relaxed.lam, relaxed.mu.clone());
        if self.closers.len() < CLOSERS {
            self.closers.push(entry);
        } else {
            self.closers[self.next_closer] = entry;
        }
        self.next_closer = (self.next_closer + 1) % CLOSERS;
    }

    /// The two children of `node`, or `None` when every interval is too narrow: the
    /// block (or the control that moves it most) chosen by [`Tree::split`].
    fn children(&self, node: &Node) -> Option<(usize, [Region; 2])> {
        let (j, at) = self.split(node)?;
        let reg = &node.region;
        match &reg.controls {
            None => {
                let (mut left_hi, mut right_lo) = (reg.hi.clone(), reg.lo.clone());
                left_hi[j] = at;
                right_lo[j] = at;
                Some((
                    j,
                    [
                        Region {
                            lo: reg.lo.clone(),
                            hi: left_hi,
                            controls: None,
                        },
                        Region {
                            lo: right_lo,
                            hi: reg.hi.clone(),
                            controls: None,
                        },
                    ],
                ))
            }
            Some((zlo, zhi)) => {
                // The control that moves block j most over its own range.
                let a = (0..zlo.len()).max_by(|&a, &b| {
                    let wa = self.blocks.sensitivity(j, a) * (zhi[a] - zlo[a]);
                    let wb = self.blocks.sensitivity(j, b) * (zhi[b] - zlo[b]);
                    wa.total_cmp(&wb)
                })?;
                let w = zhi[a] - zlo[a];
                if !(w > MIN_SPLIT && w.is_finite()) {
                    return None;
                }
                let z = self.blocks.controls(&node.relaxed.zeta)[a];
                let at = if zlo[a] + 0.05 * w < 0.0 && 0.0 < zhi[a] - 0.05 * w {
                    0.0
                } else if z.is_finite() {
                    z.clamp(zlo[a] + 0.1 * w, zhi[a] - 0.1 * w)
                } else {
                    zlo[a] + 0.5 * w
                };
                let (mut left_hi, mut right_lo) = (zhi.clone(), zlo.clone());
                left_hi[a] = at;
                right_lo[a] = at;
                let child = |zl: Vec<f64>, zh: Vec<f64>| {
                    // An empty block interval is an infeasible child: an empty region.
                    let (lo, hi) = self
                        .blocks
                        .intervals_of(&zl, &zh, &reg.lo, &reg.hi)
                        .unwrap_or_else(|| (vec![1.0; reg.lo.len()], vec![0.0; reg.lo.len()]));
                    Region {
                        lo,
                        hi,
                        controls: Some((zl, zh)),
                    }
                };
                Some((
                    j,
                    [child(zlo.clone(), left_hi), child(right_lo, zhi.clone())],
                ))
            }
        }
    }

    /// How much block `j` of `node` gains from a split: the lift's violation in the
    /// node's relaxation, weighted by the block's forces in both directions (a block
    /// flat in the Lagrangian can still carry the perpendicular force). Zero for a block
    /// already split on the same evidence or an interval too narrow to split.
    fn split_score(&self, node: &Node, j: usize) -> f64 {
        let (lo, hi) = (&node.region.lo, &node.region.hi);
        let w = hi[j] - lo[j];
        // An unbounded (or NaN) interval cannot be split at a point inside it: the
        // node is left open, so the result is reported unproven rather than wrong.
        if !(w > MIN_SPLIT && w.is_finite()) || node.pending.as_ref().is_some_and(|p| p.split[j]) {
            return 0.0;
        }
        let r = &node.relaxed;
        let weight = self.d.cu[j][0].abs() + self.d.cp[j][0].abs();
        let z = r.zeta[j].clamp(lo[j], hi[j]);
        weight * (r.s[j] - z * z).max(0.0)
    }

    /// The split score a block of `node` needs to be split on inherited evidence.
    fn defer_floor(&self, node: &Node) -> f64 {
        match &node.pending {
            Some(p) => p.floor,
            None => {
                let top = (0..node.region.lo.len())
                    .map(|i| self.split_score(node, i))
                    .fold(0.0, f64::max);
                DEFER_FLOOR * top
            }
        }
    }

    /// Whether `node`'s relaxation names a block other than `j` worth a split.
    fn splits_beyond(&self, node: &Node, j: usize) -> bool {
        let floor = self.defer_floor(node);
        (0..node.region.lo.len()).any(|i| i != j && self.split_score(node, i) > floor)
    }

    /// The block to split and where, or `None` when every interval is too narrow (or,
    /// for a deferred node, when its inherited relaxation names no block).
    fn split(&self, node: &Node) -> Option<(usize, f64)> {
        let r = &node.relaxed;
        let (lo, hi) = (&node.region.lo, &node.region.hi);
        let mut best: Option<(f64, usize)> = None;
        let mut widest: Option<(f64, usize)> = None;
        for j in 0..lo.len() {
            let w = hi[j] - lo[j];
            if !(w > MIN_SPLIT && w.is_finite()) {
                continue;
            }
            let score = self.split_score(node, j);
            if best.is_none_or(|(s, _)| score > s) {
                best = Some((score, j));
            }
            let weight = self.d.cu[j][0].abs() + self.d.cp[j][0].abs();
            let size = w * w * weight;
            if widest.is_none_or(|(s, _)| size > s) {
                widest = Some((size, j));
            }
        }
        let j = match (best, &node.pending) {
            (Some((s, j)), Some(p)) if s > p.floor => j,
            (_, Some(_)) => return None,
            (Some((s, j)), None) if s > 0.0 => j,
            (_, None) => widest?.1,
        };
        let (l, h) = (lo[j], hi[j]);
        let w = h - l;
        let at = if l + 0.05 * w < 0.0 && 0.0 < h - 0.05 * w {
            0.0
        } else if r.zeta[j].is_finite() {
            r.zeta[j].clamp(l + 0.1 * w, h - 0.1 * w)
        } else {
            l + 0.5 * w
        };
        Some((j, at))
    }
}

/// Best-first branch and bound of the direction `d`, visiting at most `max_nodes` nodes,
/// closing nodes to `tol_scale` times the certificate's tolerance.
pub(super) fn search(
    blocks: &Blocks,
    d: &Direction,
    branches: usize,
    max_nodes: usize,
    tol_scale: f64,
    work: &WorkMeter,
) -> Search {
    let size = branches.max(1) as f64;
    let mut tree = Tree {
        blocks,
        d,
        tol: CERTIFICATE_TOL * tol_scale * size,
        perp_tol: 1e-10 * size,
        ws: Workspace::default(),
        best: None,
        nodes: 0,
        by_controls: blocks.free() <= CONTROL_BRANCHING && blocks.free() < blocks.q(),
        closers: Vec::with_capacity(CLOSERS),
        next_closer: 0,
        work,
        node_cost: node_cost(blocks.q(), blocks.k),
    };
    let mut heap = BinaryHeap::new();
    let mut root_bound = f64::NEG_INFINITY;
    let mut ignored = f64::NEG_INFINITY;
    let root_region = Region {
        lo: blocks.lo.clone(),
        hi: blocks.hi.clone(),
        controls: tree.by_controls.then(|| blocks.control_box()),
    };
    if let Some(root) = tree.evaluate(root_region.clone(), None, &mut root_bound) {
        // Mirror symmetry: the sign of one block (or control) may be fixed at the root.
        let mirrored = match (blocks.symmetric, &root_region.controls) {
            (true, None) => tree
                .split(&root)
                .filter(|&(j, _)| blocks.lo[j] < 0.0 && blocks.hi[j] > 0.0)
                .map(|(j, _)| {
                    let mut region = root_region.clone();
                    region.lo[j] = 0.0;
                    region
                }),
            (true, Some((zlo, zhi))) => (0..zlo.len())
                .filter(|&a| zlo[a] < 0.0 && zhi[a] > 0.0)
                .max_by(|&a, &b| (zhi[a] - zlo[a]).total_cmp(&(zhi[b] - zlo[b])))
                .and_then(|a| {
                    let mut zl = zlo.clone();
                    zl[a] = 0.0;
                    let (lo, hi) = blocks.intervals_of(&zl, zhi, &blocks.lo, &blocks.hi)?;
                    Some(Region {
                        lo,
                        hi,
                        controls: Some((zl, zhi.clone())),
                    })
                }),
            _ => None,
        };
        match mirrored {
            Some(region) => {
                if let Some(node) = tree.evaluate(region, Some(&root.relaxed), &mut ignored) {
                    heap.push(node);
                }
            }
            None => heap.push(root),
        }
    }
    let mut final_bound = f64::NEG_INFINITY;
    let mut closed = true;
    while let Some(node) = heap.pop() {
        if node.bound <= tree.incumbent() + tree.tol {
            continue;
        }
        if tree.nodes >= max_nodes || work.exhausted() {
            final_bound = final_bound.max(node.bound);
            closed = false;
            break;
        }
        if node.pending.is_some() && tree.split(&node).is_none() {
            // The inherited relaxation names no block left to split: solve the node's.
            if let Some(fresh) = tree.evaluate(node.region, Some(&node.relaxed), &mut ignored) {
                heap.push(fresh);
            }
            continue;
        }
        let Some((j, children)) = tree.children(&node) else {
            final_bound = final_bound.max(node.bound);
            closed = false;
            continue;
        };
        let lazy = node.region.controls.is_none() && tree.splits_beyond(&node, j);
        for region in children {
            if region.lo.iter().zip(&region.hi).any(|(l, h)| l > h) {
                continue;
            }
            let child = if lazy {
                tree.defer(region, &node, j)
            } else {
                tree.evaluate(region, Some(&node.relaxed), &mut ignored)
            };
            if let Some(child) = child {
                heap.push(child);
            }
        }
        if heap.len() > 4 * max_nodes {
            break;
        }
    }
    let open = heap
        .iter()
        .map(|n| n.bound)
        .filter(|&b| b > tree.incumbent() + tree.tol)
        .fold(final_bound, f64::max);
    closed &= open <= tree.incumbent() + tree.tol;
    // The incumbent as an exact KKT point (the heuristics' patterns are only as exact
    // as the iterate they came from).
    if let Some(c) = &tree.best
        && let Some(p) = blocks.polished(d, c.zeta.clone(), c.lam, &c.mu, tree.perp_tol)
        && p.t >= c.t - tree.tol
    {
        tree.best = Some(p);
    }
    if let Some(c) = &tree.best {
        // The whole box's dual at the optimum's own multipliers: tight where the
        // separable dual alone proves the optimum.
        root_bound = root_bound.min(blocks.dual_value(d, &blocks.lo, &blocks.hi, c.lam, &c.mu));
    }
    Search {
        bound: open.max(tree.incumbent()),
        best: tree.best,
        nodes: tree.nodes,
        root_bound,
        closed,
    }
}

impl CapacityProblem {
    /// Capacity in direction `theta` by branch and bound (at most `max_nodes` nodes; one
    /// node is the root relaxation alone), nodes closed to `tol_scale` times the
    /// certificate's tolerance.
    pub(super) fn branch_direction(
        &self,
        blocks: &Blocks,
        theta: f64,
        max_nodes: usize,
        tol_scale: f64,
    ) -> Result<DirectionCapacity> {
        let none = || {
            invalid(
                "direction",
                theta,
                "a direction in which the actuator (with the external load) can produce a \
                 force: no admissible flux pattern is aligned with it",
            )
        };
        if !blocks.feasible {
            return Err(none());
        }
        let scale = self.force_scale();
        let d = blocks.direction(theta, self.external, scale);
        let s = search(blocks, &d, self.n(), max_nodes, tol_scale, &self.work);
        if self.work.exhausted() {
            return Err(self.work.stopped(&self.work_subject(None)));
        }
        let Some(best) = s.best else {
            return Err(none());
        };
        let (b, ok) = blocks.densities(self, &best.zeta);
        if !ok {
            return Err(none());
        }
        let f = self.force(&b);
        let force = [f[0] + self.external[0], f[1] + self.external[1]];
        let capacity = theta.cos() * force[0] + theta.sin() * force[1];
        let bound = (s.bound * scale).max(capacity);
        let tol = CERTIFICATE_TOL * self.n().max(1) as f64 * scale;
        let certificate = if s.closed && s.root_bound * scale <= capacity + tol {
            Certificate::DualTight
        } else if s.closed {
            Certificate::BranchAndBound
        } else {
            Certificate::Unproven
        };
        Ok(DirectionCapacity {
            direction: theta,
            capacity,
            bound,
            gap: (bound - capacity).max(0.0),
            multiplier: best.lam,
            certificate,
            nodes: s.nodes,
            flux_density: b.iter().map(|v| v * self.saturation).collect(),
            force,
        })
    }
}
