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
//! # Methods ([`CapacityMethod`])
//!
//! - **Exhaustive enumeration** ([`CapacityMethod::Enumeration`], the reference). Under a
//!   constraint qualification the optimum is a KKT point: on some face of the box (a set
//!   `S` of rows at `±1`), `z` is stationary for `f_u − λ f_⊥` on the face and
//!   `f_⊥ + w_⊥ = 0`. On each face the stationary point is a rational function of the
//!   scalar `λ`; the roots of `f_⊥` along it are found by a scan of 73 samples in
//!   `atan λ` (plus samples just either side of every singular `λ`, the poles of the
//!   curve), false position on every sign change, and a golden-section search of every
//!   dip of `|f_⊥|` between samples (two close roots); singular pencils are searched along
//!   their null directions, edges are solved in closed form. The best feasible candidate
//!   is the capacity. All `Σ_{k<=r} C(n,k) 2^k` faces are visited (`3^n − 2^n` for
//!   `r = n − 1`), `O(S r³)` each; [`CapacityOptions::max_faces`] bounds it.
//! - **Pruned enumeration** (`r <= 2`, the fast method for current laws with one or two
//!   free flux directions). The same enumeration over only the faces that hold a feasible
//!   point: the vertices of the feasible polygon, the box lines that cross it, and the
//!   interior. Every candidate on a dropped face is infeasible, so the result is that of
//!   the exhaustive enumeration, at `O(n)` faces per direction instead of `O(n²)`.
//! - **Separable dual** (`r > 2`, the fast method for limiting capacity). Branches whose
//!   rows of `U` are parallel form one block with a scalar coordinate; the reachable block
//!   values satisfy `k` linear equalities (one for free coils on one stator node, none for
//!   horseshoe pairs). Relaxing the perpendicular force (`λ`) and the equalities (`μ`)
//!   separates the Lagrangian per block, each term a closed-form maximum of a 1-D quadratic
//!   over an interval, so the dual `D(λ, μ)` costs `O(n)`. It is convex and is minimized
//!   by nested golden sections (`k <= 2`; about `60^{k+1}` evaluations, `O(60^{k+1} n)`
//!   per direction). The primal is recovered from the maximizers at the minimum (tied
//!   convex blocks enumerated, up to `2^14` patterns; flat blocks solved from the
//!   constraints) and polished by a Newton solve of the KKT system on its face, which
//!   also sharpens the multipliers and so the bound.
//!
//! [`CapacityMethod::Auto`] (the default) uses the fast method and, for a direction whose
//! separable dual is not closed, the exhaustive enumeration when it fits in `max_faces`
//! (keeping the better of the two patterns and the lower of the two bounds); problems
//! with `r > 2` and at most 1000 box faces are enumerated directly.
//! [`CapacityMethod::Fast`] never falls back.
//!
//! # Certificates ([`Certificate`])
//!
//! - [`Certificate::DualTight`]: a Lagrangian dual bound equals the capacity within
//!   `1e-7` of `max(n · max_i |w_i|, capacity)`, so the pattern is globally optimal. The
//!   enumerations bound by `t <= h(u − λ u_⊥)`, `h(v) = max_box v·(f + w)` the exact
//!   support function over their faces (closed form on vertices and edges), minimized over
//!   `λ`; the separable dual by `D(λ, μ)`, which is never smaller than that bound.
//! - [`Certificate::Enumeration`]: no dual bound is tight (the attainable force set is not
//!   convex in that direction); the capacity is the best KKT point of an exhaustive
//!   enumeration and the gap is reported.
//! - [`Certificate::Unproven`]: the separable dual is not tight, the exhaustive
//!   enumeration is unavailable, and the capacity is the best feasible pattern found; the
//!   true capacity lies in `[capacity, bound]`. The separable relaxation loses the parity
//!   of the saturated poles: symmetric stators of `4m` poles are tight in every direction
//!   (and so is a horseshoe pairing without bias flux, a linear programme in `β²`);
//!   stators of `4m + 2` poles (6, 10, 14) and irregular stators generally are not, and
//!   rely on the enumeration (free coils up to 10 poles within the default `max_faces`).
//!
//! Every returned pattern is checked: `|b_i| <= 1 + 1e-9`, `|f_⊥ + w_⊥| <= 1e-6 n max|w|`,
//! and it is reachable exactly (`b = b_0 + U z`).

mod dual;
mod enumeration;
mod linalg;

use std::sync::OnceLock;

use faer::Mat;

use crate::current_selection::{CurrentSelection, column_space};
use crate::equations::book_matrices;
use crate::error::{MagneticsError, Result};
use crate::force::ForceComponent;
use crate::network::{BranchKind, MagneticNetwork};
use crate::pose::Pose;
use enumeration::Face;
use linalg::solve_dense;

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
    /// Largest number of box faces the exhaustive enumeration may visit (default
    /// 200 000). With [`CapacityMethod::Enumeration`] a larger problem is an error; with
    /// the other methods it only disables the enumeration fallback.
    pub max_faces: usize,
    /// Which algorithm computes each direction (default [`CapacityMethod::Auto`]).
    pub method: CapacityMethod,
}

/// The algorithm of a capacity computation (see the module docs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum CapacityMethod {
    /// The fast method of the problem's size; a direction whose dual bound it cannot close
    /// is recomputed by the exhaustive enumeration when the face count is within
    /// [`CapacityOptions::max_faces`], else reported as [`Certificate::Unproven`].
    #[default]
    Auto,
    /// Exhaustive KKT enumeration of every box face (the reference method).
    Enumeration,
    /// The fast method only: never the full enumeration. A direction whose dual bound is
    /// not closed is reported as [`Certificate::Unproven`] with its gap.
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
            method: CapacityMethod::Auto,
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
    /// The Lagrangian dual bound equals the capacity: optimal by duality.
    DualTight,
    /// The dual bound is not tight; the capacity is the best of an exhaustive KKT
    /// enumeration of every box face that holds a feasible point, so it is the global
    /// optimum all the same.
    Enumeration,
    /// Not proven optimal: the capacity is the best feasible flux pattern the fast method
    /// found, and the true capacity lies between it and the dual bound
    /// ([`DirectionCapacity::gap`] is the unresolved gap). Reported only when the
    /// exhaustive enumeration is unavailable ([`CapacityMethod::Fast`], or more faces
    /// than [`CapacityOptions::max_faces`]).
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
    /// Minimum capacity over the directions, N.
    pub min_capacity: f64,
    /// Direction of the minimum, rad.
    pub worst_direction: f64,
    /// `A_g B_sat² / μ0`, N, when every gap has the same area `A_g` (else `None`).
    pub unit_force: Option<f64>,
    /// `min_capacity / unit_force` (spec α), when defined.
    pub alpha: Option<f64>,
    /// Largest duality gap over the directions, N.
    pub max_gap: f64,
    /// Number of box faces an enumerated direction visits: the pruned list of a problem
    /// with at most two free flux directions, else every box face. 0 when no direction
    /// needed an enumeration.
    pub faces: usize,
    /// Number of directions whose certificate is [`Certificate::Unproven`].
    pub unproven: usize,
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
    max_faces: usize,
    /// Every box face, built on first use by the exhaustive enumeration.
    faces: OnceLock<Vec<Face>>,
    /// For `r <= 2`: the faces holding a feasible point (the fast enumeration).
    pruned: Vec<Face>,
    /// For `r > 2`: the flux blocks of the separable dual (`None` when more linear
    /// equalities than the dual minimizes tie the blocks).
    blocks: Option<dual::Blocks>,
}

const FEAS_TOL: f64 = 1e-9;

/// Face count up to which [`CapacityMethod::Auto`] enumerates directly (cheaper than the
/// separable dual and its fallback).
const SMALL_ENUMERATION: f64 = 1000.0;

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
        let bm = book_matrices(net, &Pose::default())?;
        let n_b = net.branches().len();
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
        let m = coupling.ncols();
        let mut t_full = Mat::<f64>::zeros(n_b, m);
        for j in 0..m {
            let rhs: Vec<f64> = (0..n_b)
                .map(|i| (0..n_coils).map(|k| bm.n[(i, k)] * coupling[(k, j)]).sum())
                .collect();
            let col = solve_dense(&r_rows, &rhs, n_b)
                .ok_or_else(|| MagneticsError::Singular("the book matrix R is singular".into()))?;
            for i in 0..n_b {
                t_full[(i, j)] = col[i];
            }
        }
        let rhs0: Vec<f64> = (0..n_b)
            .map(|i| bm.source[i] + (0..n_coils).map(|k| bm.n[(i, k)] * fixed[k]).sum::<f64>())
            .collect();
        let b0_full = solve_dense(&r_rows, &rhs0, n_b)
            .ok_or_else(|| MagneticsError::Singular("the book matrix R is singular".into()))?;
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
            max_faces: options.max_faces,
            faces: OnceLock::new(),
            pruned: Vec::new(),
            blocks: None,
        };
        let count = face_count(n, r);
        let enumerable = count <= options.max_faces as f64;
        if options.method != CapacityMethod::Enumeration {
            if r <= 2 {
                problem.pruned = problem.build_pruned_faces();
                return Ok(problem);
            }
            problem.blocks = dual::Blocks::new(&problem)?;
            if problem.blocks.is_some() || (enumerable && options.method == CapacityMethod::Auto) {
                return Ok(problem);
            }
            let advice = if options.method == CapacityMethod::Fast {
                "use CapacityMethod::Auto or CapacityMethod::Enumeration"
            } else {
                "raise max_faces or reduce the free controls"
            };
            return Err(invalid(
                "method",
                options.max_faces as f64,
                &format!(
                    "the fast method handles at most {} linear equalities among the flux \
                     blocks of this network ({n} flux-carrying branches, {r} free flux \
                     directions), and the exhaustive enumeration visits {count:.0} box faces \
                     (max_faces {}); {advice}",
                    dual::MAX_EQUALITIES,
                    options.max_faces
                ),
            ));
        }
        if !enumerable {
            return Err(invalid(
                "max_faces",
                options.max_faces as f64,
                &format!(
                    "the exhaustive enumeration of this network visits {count:.0} box faces \
                     ({n} flux-carrying branches, {r} free flux directions); raise max_faces \
                     or reduce the free controls"
                ),
            ));
        }
        Ok(problem)
    }

    /// Number of box faces an enumerated direction visits: the pruned list for `r <= 2`
    /// with the fast methods, else every box face (`Σ_{k<=r} C(n,k) 2^k`, saturating).
    pub fn face_count(&self) -> usize {
        if self.method != CapacityMethod::Enumeration && self.r <= 2 {
            self.pruned.len()
        } else {
            face_count(self.n(), self.r).min(usize::MAX as f64) as usize
        }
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
        match self.method {
            CapacityMethod::Enumeration => self.enumerate_direction(self.all_faces(), theta),
            _ if self.r <= 2 => self.enumerate_direction(&self.pruned, theta),
            CapacityMethod::Auto if face_count(self.n(), self.r) <= SMALL_ENUMERATION => {
                self.enumerate_direction(self.all_faces(), theta)
            }
            method => {
                let enumerable = face_count(self.n(), self.r) <= self.max_faces as f64
                    && method == CapacityMethod::Auto;
                let fast = match &self.blocks {
                    Some(blocks) => self.dual_direction(blocks, theta),
                    None => Err(invalid(
                        "method",
                        0.0,
                        "a network whose flux blocks the separable dual can handle",
                    )),
                };
                match fast {
                    Ok(d) if d.certificate == Certificate::DualTight => Ok(d),
                    Ok(_) | Err(_) if enumerable => {
                        let mut e = self.enumerate_direction(self.all_faces(), theta)?;
                        // Keep the better feasible pattern and the sharper bound.
                        if let Ok(d) = fast {
                            if d.capacity > e.capacity {
                                let bound = e.bound;
                                e = DirectionCapacity { bound, ..d };
                            }
                            e.bound = e.bound.min(d.bound).max(e.capacity);
                            e.gap = (e.bound - e.capacity).max(0.0);
                            let wmax = self
                                .weight
                                .iter()
                                .flat_map(|w| w.iter())
                                .fold(0.0_f64, |s, v| s.max(v.abs()));
                            let tol = 1e-7 * (wmax * self.n() as f64).max(e.capacity.abs());
                            e.certificate = if e.gap <= tol {
                                Certificate::DualTight
                            } else {
                                Certificate::Enumeration
                            };
                        }
                        Ok(e)
                    }
                    other => other,
                }
            }
        }
    }

    /// Number of faces an enumerated direction of this problem visits.
    fn enumerated_faces(&self) -> usize {
        if self.r <= 2 && self.method != CapacityMethod::Enumeration {
            self.pruned.len()
        } else {
            self.faces.get().map_or(0, Vec::len)
        }
    }

    /// Polar capacity over `directions` equally spaced directions starting at 0.
    pub fn polar(&self, directions: usize) -> Result<PolarCapacity> {
        if directions == 0 {
            return Err(invalid("directions", 0.0, "at least 1 direction"));
        }
        let mut list = Vec::with_capacity(directions);
        for k in 0..directions {
            let theta = 2.0 * std::f64::consts::PI * k as f64 / directions as f64;
            list.push(self.direction(theta)?);
        }
        Ok(self.summarize(list))
    }

    /// Summarizes direction results into a polar curve.
    pub fn summarize(&self, directions: Vec<DirectionCapacity>) -> PolarCapacity {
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
        PolarCapacity {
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
