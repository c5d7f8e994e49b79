//! Polar load capacity of an actuator network (spec 2.12, 2.12.1).
//!
//! The capacity in a direction `u` (a unit vector in the plane of two force components)
//! is the largest `t` with `f(B) + w = t u` while `|B_b| <= B_sat` in every
//! flux-carrying branch (air gaps, iron paths, magnets; leakage permeances carry no flux
//! density). `w` is an external load attributed to the actuator (spec 2.12).
//!
//! The flux densities are the linear-circuit solution `B = R^{-1} (N C x + s)` of the
//! network's book matrices ([`crate::book_matrices`]) at the centred pose, with `x` free:
//!
//! - [`CapacityMode::CurrentLaw`]: `C` is the actuator's [`CurrentSelection`] and `x` its
//!   controls (some may be held fixed, e.g. the bias);
//! - [`CapacityMode::Limiting`]: every coil current is free (`C = I`), or the coils are
//!   tied by a coupling matrix (reverse-series horseshoe pairs, [`horseshoe_pairs`]); for
//!   a stator whose every pole carries a coil this leaves the gap flux densities free
//!   except for conservation of flux and the pairing constraints (spec 2.12.1).
//!
//! # The problem
//!
//! Both modes are a nonconvex quadratically constrained problem: maximize the quadratic
//! `f_u(z)` subject to the quadratic equality `f_⊥(z) + w_⊥ = 0` and a box on
//! `b = b_0 + U z` (`b = B / B_sat`, `U` an orthonormal basis of the reachable flux
//! densities, `r` columns, `n` flux-carrying branches). The Maxwell-stress force is
//! diagonal in the branch densities, `f_c = Σ_i w_{i,c} b_i²`.
//!
//! # Method ([`CapacityMethod`])
//!
//! The default ([`CapacityMethod::Auto`]) is a best-first **branch and bound** over the
//! intervals of the flux blocks: branches whose rows of `U` are parallel form one block
//! with a scalar coordinate `ζ_j`, and the blocks are tied by the linear flux equalities.
//! A box of block intervals is bounded by the separable Lagrangian dual `D(λ, μ)`, exact
//! in closed form for any multipliers; the multipliers come from the box's convex
//! relaxation (each `ζ_j²` lifted into the convex hull of its parabola over the
//! interval), solved by a primal-dual interior point method in `O(q k² + k³)` per step,
//! and from the exact KKT points the primal heuristics polish. A box whose bound does
//! not exceed the best feasible pattern by more than the tolerance (`1e-9` of `n` times
//! the largest branch weight) is closed; otherwise the block that contributes most to
//! the relaxation gap is split, at 0 while its interval straddles it (this fixes the
//! sign of a saturated pole: the parity of the saturated poles that must balance the
//! flux is exactly what the separable dual cannot see), at the relaxation's value after
//! that. A block's relaxation gap shrinks with the square of its interval's width, so
//! the search ends; a node budget ([`CapacityOptions::max_nodes`]) bounds it, and a
//! direction whose bound has not closed by then is reported with its gap, never as
//! optimal. The work per direction is one relaxation where the dual of the whole box is
//! tight (symmetric stators of `4m` poles, horseshoe pairs) and typically tens to a few
//! hundred where it is not (odd and `4m + 2` poles, irregular stators).
//!
//! [`CapacityMethod::Enumeration`] is the reference: every KKT point on every face of the
//! box (`Σ_{k<=r} C(n,k) 2^k` faces, exponential in the free flux directions `r`), the
//! best feasible one being the capacity. [`CapacityMethod::Fast`] is the root relaxation
//! and its heuristics alone.
//!
//! The worst direction of a polar capacity is refined between grid points by a
//! continuous (golden-section) minimization of the certified capacity
//! ([`CapacityProblem::refine_worst`]).
//!
//! # Certificates ([`Certificate`])
//!
//! - [`Certificate::DualTight`]: the dual bound of the whole box equals the capacity: the
//!   pattern is globally optimal by duality.
//! - [`Certificate::BranchAndBound`]: the dual of the whole box is not tight (the
//!   attainable force set is not convex in that direction), but every box of the search
//!   was closed: the largest bound left equals the capacity.
//! - [`Certificate::Enumeration`]: the exhaustive enumeration's global optimum.
//! - [`Certificate::Unproven`]: the budget ran out; the capacity is the best pattern found
//!   and the true capacity lies in `[capacity, bound]`.
//!
//! Every returned pattern is checked: `|b_i| <= 1 + 1e-12`, the flux equalities to
//! `1e-10`, the perpendicular force to `1e-10 n` of the largest branch weight, and it is
//! exactly reachable (`b = b_0 + U z`).

mod blocks;
mod branch;
mod enumeration;
mod linalg;
mod recovery;
mod relaxation;
mod symmetry;
mod work;
mod worst;

use std::sync::OnceLock;

use faer::Mat;

use crate::current_selection::{CurrentSelection, column_space};
use crate::equations::book_matrices;
use crate::error::{MagneticsError, Result};
use crate::force::ForceComponent;
use crate::network::{BranchKind, MagneticNetwork};
use crate::pose::Pose;
use enumeration::Face;
use linalg::solve_dense_columns;

/// Which flux patterns the capacity may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum CapacityMode {
    /// Currents from the actuator's current selection law (spec 2.12).
    CurrentLaw,
    /// Limiting performance: coil currents free (or tied by a coupling), spec 2.12.1.
    Limiting,
}

/// Options of a capacity computation.
#[derive(Debug, Clone)]
pub struct CapacityOptions {
    /// The mode.
    pub mode: CapacityMode,
    /// Saturation flux density `B_sat`, T (> 0).
    pub saturation: f64,
    /// The two force components spanning the plane of directions (default Fx, Fy).
    pub components: [ForceComponent; 2],
    /// External load `w` attributed to the actuator, N, in those components.
    pub external_load: [f64; 2],
    /// Current-law mode: controls held at a fixed value `(index, value)`, A.
    pub fixed_controls: Vec<(usize, f64)>,
    /// Limiting mode: coils × groups matrix tying coil currents (`None`: all free).
    pub coil_coupling: Option<Mat<f64>>,
    /// Largest number of box faces the exhaustive enumeration
    /// ([`CapacityMethod::Enumeration`]) may visit (default 200 000); a larger problem is
    /// an error for that method.
    pub max_faces: usize,
    /// Largest number of boxes the branch and bound relaxes per direction (default
    /// 20 000); a direction whose bound has not closed by then is
    /// [`Certificate::Unproven`] with its gap.
    pub max_nodes: usize,
    /// Which algorithm computes each direction (default [`CapacityMethod::Auto`]).
    pub method: CapacityMethod,
    /// Largest estimated number of floating-point operations the whole computation
    /// (setup, every direction's nodes) may spend, `None` for no limit (the default).
    /// A step that would pass it is refused, and a search that passes it stops, with
    /// [`MagneticsError::WorkLimit`].
    pub max_work: Option<f64>,
}

/// The algorithm of a capacity computation (see the module docs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum CapacityMethod {
    /// Branch and bound with the separable dual as the bound: every direction certified
    /// ([`Certificate::DualTight`] or [`Certificate::BranchAndBound`]) unless the node
    /// budget [`CapacityOptions::max_nodes`] runs out.
    #[default]
    Auto,
    /// Exhaustive KKT enumeration of every box face (the reference method; exponential
    /// in the number of free flux directions).
    Enumeration,
    /// The root relaxation only: [`Certificate::DualTight`] where the dual of the whole
    /// box is tight, else the best pattern its heuristics find, [`Certificate::Unproven`]
    /// with the gap.
    Fast,
}

impl CapacityOptions {
    /// Options for `mode` at saturation `saturation` T, Fx-Fy plane, no external load.
    pub fn new(mode: CapacityMode, saturation: f64) -> Self {
        CapacityOptions {
            mode,
            saturation,
            components: [ForceComponent::Fx, ForceComponent::Fy],
            external_load: [0.0, 0.0],
            fixed_controls: Vec::new(),
            coil_coupling: None,
            max_faces: 200_000,
            max_nodes: 20_000,
            method: CapacityMethod::Auto,
            max_work: None,
        }
    }
}

/// Coupling matrix (coils × groups) for reverse-series horseshoe pairs: coils `2m` and
/// `2m+1` carry `+I_m` and `-I_m`. `coils` must be even and at least 2.
pub fn horseshoe_pairs(coils: usize) -> Result<Mat<f64>> {
    if coils < 2 || coils % 2 != 0 {
        return Err(MagneticsError::InvalidParameter {
            element: "horseshoe coupling".into(),
            quantity: "number of coils",
            value: coils as f64,
            valid: "an even number of coils, at least 2".into(),
        });
    }
    Ok(Mat::from_fn(coils, coils / 2, |i, j| {
        if i / 2 == j {
            if i % 2 == 0 { 1.0 } else { -1.0 }
        } else {
            0.0
        }
    }))
}

/// How a direction's capacity was established.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Certificate {
    /// The Lagrangian dual bound of the whole box equals the capacity: optimal by
    /// duality.
    DualTight,
    /// The dual bound of the whole box is not tight, but branch and bound closed it:
    /// the largest dual bound over the boxes left open equals the capacity, so the
    /// pattern is the global optimum ([`DirectionCapacity::nodes`] boxes were relaxed).
    BranchAndBound,
    /// The capacity is the best of an exhaustive KKT enumeration of every box face that
    /// holds a feasible point (the reference method), so it is the global optimum.
    Enumeration,
    /// Not proven optimal: the node budget ran out before the bound closed. The capacity
    /// is the best feasible flux pattern found and the true capacity lies between it and
    /// [`DirectionCapacity::bound`] ([`DirectionCapacity::gap`] is the unresolved gap).
    Unproven,
}

/// The capacity in one direction.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DirectionCapacity {
    /// Direction, rad, from the first component axis toward the second.
    pub direction: f64,
    /// Capacity `t`, N (force `t u` net of the external load).
    pub capacity: f64,
    /// Upper bound from the Lagrangian dual, N.
    pub bound: f64,
    /// `bound - capacity`, N (>= 0 up to rounding).
    pub gap: f64,
    /// Multiplier `λ` of the perpendicular-force constraint at the optimum.
    pub multiplier: f64,
    /// How optimality is established.
    pub certificate: Certificate,
    /// Number of boxes the branch and bound relaxed (0 for the enumeration).
    pub nodes: usize,
    /// Optimal flux densities of the flux-carrying branches, T (order of
    /// [`PolarCapacity::branch_names`]).
    pub flux_density: Vec<f64>,
    /// Force of the pattern plus external load, N, in the two components.
    pub force: [f64; 2],
}

/// A polar capacity curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PolarCapacity {
    /// The mode used.
    pub mode: CapacityMode,
    /// `B_sat`, T.
    pub saturation: f64,
    /// Names of the flux-carrying branches, in flux-pattern order.
    pub branch_names: Vec<String>,
    /// Which of those branches are air gaps.
    pub is_gap: Vec<bool>,
    /// One entry per direction.
    pub directions: Vec<DirectionCapacity>,
    /// Minimum capacity over all directions, N: [`CapacityProblem::polar`] refines the
    /// grid's minimum by continuous minimization over the direction
    /// ([`CapacityProblem::refine_worst`]); [`CapacityProblem::summarize`] reports the
    /// grid's.
    pub min_capacity: f64,
    /// Direction of the minimum, rad, in `[0, 2π)`.
    pub worst_direction: f64,
    /// The certified result in the worst direction.
    pub worst: Option<DirectionCapacity>,
    /// `A_g B_sat² / μ0`, N, when every gap has the same area `A_g` (else `None`).
    pub unit_force: Option<f64>,
    /// `min_capacity / unit_force` (spec α), when defined.
    pub alpha: Option<f64>,
    /// Largest duality gap over the directions, N.
    pub max_gap: f64,
    /// Number of box faces an enumerated direction visits (0 unless the method is
    /// [`CapacityMethod::Enumeration`]).
    pub faces: usize,
    /// Largest number of boxes the branch and bound relaxed in one direction.
    pub max_nodes: usize,
    /// Number of directions whose certificate is [`Certificate::Unproven`].
    pub unproven: usize,
    /// Order of the symmetry group found in the problem (1: none): branch permutations
    /// that map the reachable flux patterns onto themselves and turn the force plane.
    pub symmetry_order: usize,
    /// Number of directions solved; the others are images of solved ones under a
    /// symmetry (same capacity and certificate, permuted pattern).
    pub solved: usize,
}

/// A capacity problem prepared for many directions (faces cached).
#[derive(Debug, Clone)]
pub struct CapacityProblem {
    mode: CapacityMode,
    saturation: f64,
    names: Vec<String>,
    is_gap: Vec<bool>,
    gap_areas: Vec<f64>,
    /// Normalized offset `b0` (n).
    b0: Vec<f64>,
    /// Basis `U` (n × r), row-major.
    u: Vec<f64>,
    r: usize,
    /// Force weight per row and component, N per unit `b²`.
    weight: [Vec<f64>; 2],
    external: [f64; 2],
    method: CapacityMethod,
    max_nodes: usize,
    /// Every box face, built on first use by the exhaustive enumeration.
    faces: OnceLock<Vec<Face>>,
    /// The flux blocks of the branch and bound (`None` for the enumeration).
    blocks: Option<blocks::Blocks>,
    /// The verified symmetries of the problem (identity excluded).
    symmetries: Vec<symmetry::Symmetry>,
    /// The work spent so far against [`CapacityOptions::max_work`].
    work: std::sync::Arc<work::WorkMeter>,
}

const FEAS_TOL: f64 = 1e-9;

/// Tolerance of the final worst-direction search, relative to the certificate's.
const PRECISE_TOL: f64 = 1e-3;

fn invalid(quantity: &'static str, value: f64, valid: &str) -> MagneticsError {
    MagneticsError::InvalidParameter {
        element: "load capacity".into(),
        quantity,
        value,
        valid: valid.into(),
    }
}

impl CapacityProblem {
    /// Prepares the capacity problem of `net` (centred pose). `selection` is required in
    /// current-law mode. Errors name the option and its valid range, or the network
    /// problem: singular equations; more box faces than `max_faces` for
    /// [`CapacityMethod::Enumeration`]; for the other methods, a network with more than
    /// two free flux directions whose flux blocks are tied by more than two equalities
    /// (outside the separable dual) and too many faces for the enumeration.
    pub fn new(
        net: &MagneticNetwork,
        selection: Option<&CurrentSelection>,
        options: &CapacityOptions,
    ) -> Result<Self> {
        if !(options.saturation.is_finite() && options.saturation > 0.0) {
            return Err(invalid(
                "saturation",
                options.saturation,
                "B_sat must be finite and > 0 T",
            ));
        }
        if options.external_load.iter().any(|w| !w.is_finite()) {
            return Err(invalid(
                "external load",
                f64::NAN,
                "finite force components in N",
            ));
        }
        if options.components[0] == options.components[1] {
            return Err(invalid(
                "components",
                options.components[0].index() as f64,
                "two different force components",
            ));
        }
        let n_b = net.branches().len();
        let meter = work::WorkMeter::new(options.max_work);
        // The elimination of R for every coil column.
        let setup = (n_b as f64).powi(3) * (2.0 / 3.0)
            + 2.0 * (n_b as f64).powi(2) * (net.coils().len() + 1) as f64;
        let what = || format!("the load capacity of this {n_b}-branch network");
        meter.afford(setup, &what())?;
        meter.charge(setup);
        let bm = book_matrices(net, &Pose::default())?;
        let n_coils = net.coils().len();
        // Coupling C (coils × controls) and fixed part.
        let (coupling, fixed): (Mat<f64>, Vec<f64>) = match options.mode {
            CapacityMode::CurrentLaw => {
                let sel = selection.ok_or_else(|| {
                    invalid(
                        "selection",
                        0.0,
                        "current-law mode needs the actuator's current selection law",
                    )
                })?;
                sel.check_coils(n_coils)?;
                let m = sel.controls();
                let mut fixed = vec![0.0; n_coils];
                let mut is_fixed = vec![false; m];
                for &(j, v) in &options.fixed_controls {
                    if j >= m {
                        return Err(invalid(
                            "fixed control index",
                            j as f64,
                            &format!("a control index below {m}"),
                        ));
                    }
                    if !v.is_finite() {
                        return Err(invalid("fixed control value", v, "a finite current in A"));
                    }
                    is_fixed[j] = true;
                    for (i, f) in fixed.iter_mut().enumerate() {
                        *f += sel.matrix[(i, j)] * v;
                    }
                }
                let free: Vec<usize> = (0..m).filter(|&j| !is_fixed[j]).collect();
                (
                    Mat::from_fn(n_coils, free.len(), |i, j| sel.matrix[(i, free[j])]),
                    fixed,
                )
            }
            CapacityMode::Limiting => {
                let c = match &options.coil_coupling {
                    Some(c) => {
                        if c.nrows() != n_coils {
                            return Err(MagneticsError::Size {
                                what: "coil coupling rows".into(),
                                found: c.nrows(),
                                expected: n_coils,
                            });
                        }
                        c.clone()
                    }
                    None => Mat::identity(n_coils, n_coils),
                };
                (c, vec![0.0; n_coils])
            }
        };
        // R^{-1} (N C) and R^{-1} (s + N C_fixed).
        let r_rows: Vec<f64> = (0..n_b * n_b).map(|k| bm.r[(k / n_b, k % n_b)]).collect();
        // One elimination for every right-hand side: the coupled coil columns and the
        // constant term (a factorization per column made a 1000-pole network O(n^4)).
        let m = coupling.ncols();
        let n_times_c = &bm.n * &coupling;
        let mut rhs = vec![0.0; n_b * (m + 1)];
        for i in 0..n_b {
            for j in 0..m {
                rhs[i * (m + 1) + j] = n_times_c[(i, j)];
            }
            rhs[i * (m + 1) + m] =
                bm.source[i] + (0..n_coils).map(|k| bm.n[(i, k)] * fixed[k]).sum::<f64>();
        }
        let x = solve_dense_columns(&r_rows, &rhs, n_b, m + 1)
            .ok_or_else(|| MagneticsError::Singular("the book matrix R is singular".into()))?;
        let t_full = Mat::<f64>::from_fn(n_b, m, |i, j| x[i * (m + 1) + j]);
        let b0_full: Vec<f64> = (0..n_b).map(|i| x[i * (m + 1) + m]).collect();
        // Flux-carrying rows.
        let rows: Vec<usize> = net
            .branches()
            .iter()
            .enumerate()
            .filter(|(_, b)| !matches!(b.kind, BranchKind::Leakage { .. }))
            .map(|(i, _)| i)
            .collect();
        let n = rows.len();
        let bs = options.saturation;
        let t_c = Mat::from_fn(n, m, |i, j| t_full[(rows[i], j)]);
        let svd = |rows: usize, cols: usize| {
            let (a, b) = (rows.max(cols) as f64, rows.min(cols) as f64);
            4.0 * a * b * b + 22.0 * b.powi(3)
        };
        meter.afford(svd(n, m), &what())?;
        meter.charge(svd(n, m));
        let basis = column_space(&t_c)?;
        let r = basis.ncols();
        let u: Vec<f64> = (0..n * r).map(|k| basis[(k / r, k % r)]).collect();
        let b0: Vec<f64> = rows.iter().map(|&i| b0_full[i] / bs).collect();
        let weight: [Vec<f64>; 2] = std::array::from_fn(|c| {
            let a = &bm.force_summation[options.components[c].index()];
            rows.iter().map(|&i| a[(i, i)] * bs * bs).collect()
        });
        let names = rows
            .iter()
            .map(|&i| net.branches()[i].name.clone())
            .collect();
        let is_gap: Vec<bool> = rows
            .iter()
            .map(|&i| matches!(net.branches()[i].kind, BranchKind::AirGap(_)))
            .collect();
        let gap_areas = rows
            .iter()
            .zip(&is_gap)
            .filter(|(_, g)| **g)
            .map(|(&i, _)| bm.area[i])
            .collect();
        let mut problem = CapacityProblem {
            mode: options.mode,
            saturation: bs,
            names,
            is_gap,
            gap_areas,
            b0,
            u,
            r,
            weight,
            external: options.external_load,
            method: options.method,
            max_nodes: options.max_nodes.max(1),
            faces: OnceLock::new(),
            blocks: None,
            symmetries: Vec::new(),
            work: std::sync::Arc::new(meter),
        };
        if problem.force_scale() == 0.0 {
            return Err(MagneticsError::Topology(format!(
                "load capacity: the actuator produces no force in {:?} or {:?} (no \
                 flux-carrying air gap of this network pulls in them; e.g. a thrust \
                 actuator has no radial force): the polar capacity is that of a radial \
                 actuator, or of force components it produces",
                options.components[0], options.components[1]
            )));
        }
        if !problem.force_scale().is_finite() {
            return Err(invalid(
                "saturation",
                bs,
                "a saturation density whose pole forces A B_sat^2 / (2 mu0) are finite \
                 (below about 1e150 T)",
            ));
        }
        if options.method == CapacityMethod::Enumeration {
            let count = face_count(n, r);
            if count > options.max_faces as f64 {
                return Err(invalid(
                    "max_faces",
                    options.max_faces as f64,
                    &format!(
                        "the exhaustive enumeration of this network visits {count:.0} box \
                         faces ({n} flux-carrying branches, {r} free flux directions); raise \
                         max_faces or use the default method"
                    ),
                ));
            }
        } else {
            // Grouping the rows, the null space of the block directions (an SVD of r × q
            // at most) and the elimination of their Gram matrix.
            let grouping = svd(n, r) + (r as f64).powi(3) + 2.0 * (n * r * r) as f64;
            problem.work.afford(grouping, &what())?;
            problem.work.charge(grouping);
            problem.blocks = Some(blocks::Blocks::new(&problem)?);
        }
        let detection = symmetry::cost(n, r);
        problem.work.afford(detection, &what())?;
        problem.work.charge(detection);
        problem.symmetries = symmetry::symmetries(&problem);
        Ok(problem)
    }

    /// Number of box faces the exhaustive enumeration visits per direction
    /// (`Σ_{k<=r} C(n,k) 2^k`, saturating).
    pub fn face_count(&self) -> usize {
        face_count(self.n(), self.r).min(usize::MAX as f64) as usize
    }

    /// The force scale, N per unit `(B/B_sat)²`: the largest branch weight.
    fn force_scale(&self) -> f64 {
        self.weight
            .iter()
            .flat_map(|w| w.iter())
            .fold(0.0_f64, |s, v| s.max(v.abs()))
    }

    /// Number of free flux directions `r` (columns of the reachable basis `U`).
    pub fn free_directions(&self) -> usize {
        self.r
    }

    /// Number of flux-carrying branches `n`.
    pub fn branches(&self) -> usize {
        self.n()
    }

    /// Every box face, built on first use.
    fn all_faces(&self) -> &[Face] {
        self.faces.get_or_init(|| self.build_faces())
    }

    fn n(&self) -> usize {
        self.b0.len()
    }

    /// Capacity in direction `theta` (rad), by the problem's [`CapacityMethod`].
    pub fn direction(&self, theta: f64) -> Result<DirectionCapacity> {
        if !theta.is_finite() {
            return Err(invalid("direction", theta, "a finite angle in rad"));
        }
        match (&self.blocks, self.method) {
            (Some(blocks), CapacityMethod::Fast) => self.branch_direction(blocks, theta, 1, 1.0),
            (Some(blocks), _) => self.branch_direction(blocks, theta, self.max_nodes, 1.0),
            (None, _) => self.enumerate_direction(self.all_faces(), theta),
        }
    }

    /// Capacity in direction `theta` searched to `1e-3` of the certificate's tolerance:
    /// the value reported for a worst direction. A minimum over directions of values each
    /// certified only to the tolerance leans to the low side by up to the tolerance;
    /// the final one is settled closer. `None` when that search does not close (the
    /// caller keeps the ordinary result) or the method is not branch and bound.
    fn direction_precise(&self, theta: f64) -> Option<DirectionCapacity> {
        match (&self.blocks, self.method) {
            (Some(blocks), CapacityMethod::Auto) => self
                .branch_direction(blocks, theta, self.max_nodes, PRECISE_TOL)
                .ok()
                .filter(|d| d.certificate != Certificate::Unproven),
            _ => None,
        }
    }

    /// The result `d` of one direction carried by the symmetry `s` to its image `theta`.
    fn image(
        &self,
        s: &symmetry::Symmetry,
        d: &DirectionCapacity,
        theta: f64,
    ) -> DirectionCapacity {
        let mut flux_density = vec![0.0; d.flux_density.len()];
        for (i, b) in d.flux_density.iter().enumerate() {
            flux_density[s.perm[i]] = *b;
        }
        DirectionCapacity {
            direction: theta,
            multiplier: s.orientation() * d.multiplier,
            nodes: 0,
            flux_density,
            force: s.apply(d.force),
            ..d.clone()
        }
    }

    /// Number of faces an enumerated direction of this problem visits.
    fn enumerated_faces(&self) -> usize {
        self.faces.get().map_or(0, Vec::len)
    }

    /// Polar capacity over `directions` equally spaced directions starting at 0.
    pub fn polar(&self, directions: usize) -> Result<PolarCapacity> {
        if directions == 0 {
            return Err(invalid("directions", 0.0, "at least 1 direction"));
        }
        // One direction of each orbit of the problem's symmetries is solved; the others
        // are its images (same capacity and certificate, permuted pattern).
        if let Some(blocks) = &self.blocks {
            // At least one root relaxation per orbit of directions.
            let orbits = directions.div_ceil(self.symmetries.len() + 1);
            self.work.afford(
                orbits as f64 * work::node_cost(blocks.q(), blocks.k),
                &self.work_subject(Some(directions)),
            )?;
        }
        let tau = 2.0 * std::f64::consts::PI;
        let step = tau / directions as f64;
        let mut solved: Vec<Option<DirectionCapacity>> = vec![None; directions];
        let mut count = 0;
        for k in 0..directions {
            let theta = step * k as f64;
            let image = self.symmetries.iter().find_map(|s| {
                let pre = s.preimage(theta).rem_euclid(tau);
                let idx = (pre / step).round() as usize % directions;
                let off = (pre - step * idx as f64).abs();
                let off = off.min(tau - off);
                let found = solved[idx].as_ref().filter(|_| off <= 1e-11)?;
                Some(self.image(s, found, theta))
            });
            solved[k] = Some(match image {
                Some(d) => d,
                None => {
                    count += 1;
                    self.direction(theta)?
                }
            });
        }
        let list: Vec<DirectionCapacity> = solved.into_iter().flatten().collect();
        let worst = self.refine_worst(&list)?;
        let mut polar = self.summarize(list);
        polar.min_capacity = worst.capacity;
        // In [0, 2π): the refinement may step past the last grid direction.
        let tau = 2.0 * std::f64::consts::PI;
        let wrapped = worst.direction.rem_euclid(tau);
        polar.worst_direction = if tau - wrapped <= 1e-12 * tau {
            0.0
        } else {
            wrapped
        };
        polar.alpha = polar.unit_force.map(|f| worst.capacity / f);
        polar.worst = Some(worst);
        polar.solved = count;
        Ok(polar)
    }

    /// The computation named in a work-limit error.
    fn work_subject(&self, directions: Option<usize>) -> String {
        let size = match &self.blocks {
            Some(b) => format!("{} flux blocks tied by {} equalities", b.q(), b.k),
            None => format!("{} branches", self.n()),
        };
        match directions {
            Some(d) => format!("the load capacity of this network ({size}) in {d} directions"),
            None => format!("the load capacity of this network ({size})"),
        }
    }

    /// Summarizes direction results into a polar curve.
    pub fn summarize(&self, directions: Vec<DirectionCapacity>) -> PolarCapacity {
        let directions_len = directions.len();
        let (mut min_capacity, mut worst_direction) = (f64::INFINITY, 0.0);
        let mut max_gap: f64 = 0.0;
        for d in &directions {
            if d.capacity < min_capacity {
                min_capacity = d.capacity;
                worst_direction = d.direction;
            }
            max_gap = max_gap.max(d.gap);
        }
        let unproven = directions
            .iter()
            .filter(|d| d.certificate == Certificate::Unproven)
            .count();
        let max_nodes = directions.iter().map(|d| d.nodes).max().unwrap_or(0);
        let unit_force = match self.gap_areas.first() {
            Some(&a)
                if self
                    .gap_areas
                    .iter()
                    .all(|&b| (b - a).abs() <= 1e-12 * a.abs()) =>
            {
                Some(a * self.saturation * self.saturation / crate::material::MU0)
            }
            _ => None,
        };
        let worst = directions
            .iter()
            .find(|d| d.direction == worst_direction)
            .cloned();
        PolarCapacity {
            worst,
            mode: self.mode,
            saturation: self.saturation,
            branch_names: self.names.clone(),
            is_gap: self.is_gap.clone(),
            alpha: unit_force.map(|f| min_capacity / f),
            directions,
            min_capacity,
            worst_direction,
            unit_force,
            max_gap,
            unproven,
            faces: self.enumerated_faces(),
            max_nodes,
            symmetry_order: self.symmetries.len() + 1,
            solved: directions_len,
        }
    }
}

/// `Σ_{k<=r} C(n,k) 2^k`, as f64.
fn face_count(n: usize, r: usize) -> f64 {
    let mut total = 0.0;
    let mut c = 1.0;
    let mut p = 1.0;
    for k in 0..=r.min(n) {
        total += c * p;
        c = c * (n - k) as f64 / (k + 1) as f64;
        p *= 2.0;
    }
    total
}

/// Polar load capacity of `net` over `directions` equally spaced directions (spec 2.12).
/// See the module docs for the method; `selection` is needed in current-law mode.
pub fn load_capacity(
    net: &MagneticNetwork,
    selection: Option<&CurrentSelection>,
    options: &CapacityOptions,
    directions: usize,
) -> Result<PolarCapacity> {
    CapacityProblem::new(net, selection, options)?.polar(directions)
}
