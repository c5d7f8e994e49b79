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
//! # Method and certificate
//!
//! Both modes are a nonconvex quadratically constrained problem: maximize the quadratic
//! `f_u(z)` subject to the quadratic equality `f_⊥(z) + w_⊥ = 0` and a box on `b = b_0 + U z`
//! (`U` an orthonormal basis of the reachable flux densities, `r` columns).
//!
//! - **Primal, global by enumeration.** Under a constraint qualification the optimum is a
//!   KKT point: on some face of the box (a set `S` of rows at `±1`), `z` is stationary for
//!   `f_u − λ f_⊥` on the face and `f_⊥ + w_⊥ = 0`. For each face the stationary point is
//!   a rational function of the scalar `λ`; its roots in `f_⊥` are found by a scan in
//!   `atan λ` with bisection. Every feasible root is a candidate; the best one is the
//!   capacity. All `Σ_{k<=r} C(n,k) 2^k` faces are visited (`3^n` for `r = n - 1`), so the
//!   method is for small stators; [`CapacityOptions::max_faces`] bounds it.
//! - **Dual bound.** For any `λ`, `t <= h(u − λ u_⊥)` where `h(v) = max_box v·(f + w)` is
//!   the support function of the attainable forces, computed exactly by enumerating the
//!   strictly concave stationary points of each face and the vertices. The bound is taken
//!   at the primal multiplier and, if that is not tight, minimized over `λ` (convex in
//!   `λ`). The result reports both numbers and the gap: a zero gap proves optimality by
//!   duality; a positive gap means the attainable force set is not convex in that
//!   direction and the capacity rests on the exhaustive enumeration, which the result says.
//!
//! Complexity per direction: `O(F · (S r³))`, `F` faces, `S` = 72 λ samples.

use faer::Mat;

use crate::current_selection::{CurrentSelection, column_space};
use crate::equations::book_matrices;
use crate::error::{MagneticsError, Result};
use crate::force::ForceComponent;
use crate::network::{BranchKind, MagneticNetwork};
use crate::pose::Pose;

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
    /// Largest number of box faces the enumeration may visit (default 200 000).
    pub max_faces: usize,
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
    /// The dual bound is not tight; the capacity is the best of the exhaustive KKT
    /// enumeration of every box face.
    Enumeration,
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
    /// Number of box faces enumerated per direction.
    pub faces: usize,
}

/// One face of the box: rows pinned at ±1, particular point and null basis.
#[derive(Debug, Clone)]
struct Face {
    /// Particular point `z0` (r).
    z0: Vec<f64>,
    /// Null basis `K` (r × d), row-major.
    k: Vec<f64>,
    /// Face dimension `d`.
    dim: usize,
    /// Reduced `K^T Q_c K` (d × d) for the two components.
    kqk: [Vec<f64>; 2],
    /// Reduced linear terms `K^T (Q_c z0 + q_c)` (d).
    lin: [Vec<f64>; 2],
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
    faces: Vec<Face>,
}

const FEAS_TOL: f64 = 1e-9;

fn invalid(quantity: &'static str, value: f64, valid: &str) -> MagneticsError {
    MagneticsError::InvalidParameter {
        element: "load capacity".into(),
        quantity,
        value,
        valid: valid.into(),
    }
}

/// Solves the dense square system `a x = b` (row-major, n × n) by Gaussian elimination
/// with partial pivoting; `None` if (numerically) singular.
fn solve_dense(a: &[f64], b: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut m = a.to_vec();
    let mut x = b.to_vec();
    let scale = m.iter().fold(0.0_f64, |s, v| s.max(v.abs())).max(1e-300);
    for c in 0..n {
        let mut p = c;
        for i in c + 1..n {
            if m[i * n + c].abs() > m[p * n + c].abs() {
                p = i;
            }
        }
        if m[p * n + c].abs() <= 1e-12 * scale {
            return None;
        }
        if p != c {
            for j in 0..n {
                m.swap(c * n + j, p * n + j);
            }
            x.swap(c, p);
        }
        let piv = m[c * n + c];
        for i in c + 1..n {
            let f = m[i * n + c] / piv;
            if f != 0.0 {
                for j in c..n {
                    m[i * n + j] -= f * m[c * n + j];
                }
                x[i] -= f * x[c];
            }
        }
    }
    for c in (0..n).rev() {
        let mut s = x[c];
        for j in c + 1..n {
            s -= m[c * n + j] * x[j];
        }
        x[c] = s / m[c * n + c];
    }
    Some(x)
}

/// Determinant of the dense square `a` (row-major, n × n), by elimination.
fn det_dense(a: &[f64], n: usize) -> f64 {
    let mut m = a.to_vec();
    let mut det = 1.0;
    for c in 0..n {
        let mut p = c;
        for i in c + 1..n {
            if m[i * n + c].abs() > m[p * n + c].abs() {
                p = i;
            }
        }
        if m[p * n + c] == 0.0 {
            return 0.0;
        }
        if p != c {
            for j in 0..n {
                m.swap(c * n + j, p * n + j);
            }
            det = -det;
        }
        let piv = m[c * n + c];
        det *= piv;
        for i in c + 1..n {
            let f = m[i * n + c] / piv;
            for j in c..n {
                m[i * n + j] -= f * m[c * n + j];
            }
        }
    }
    det
}

/// True when the symmetric `a` (n × n) is negative definite (Cholesky of `-a`).
fn negative_definite(a: &[f64], n: usize) -> bool {
    let mut l = vec![0.0; n * n];
    let scale = a.iter().fold(0.0_f64, |s, v| s.max(v.abs())).max(1e-300);
    for i in 0..n {
        for j in 0..=i {
            let mut s = -a[i * n + j];
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            if i == j {
                if s <= 1e-12 * scale {
                    return false;
                }
                l[i * n + i] = s.sqrt();
            } else {
                l[i * n + j] = s / l[j * n + j];
            }
        }
    }
    true
}

impl CapacityProblem {
    /// Prepares the capacity problem of `net` (centred pose). `selection` is required in
    /// current-law mode. Errors name the option and its valid range, or the network
    /// problem (singular equations, too many faces for the enumeration).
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
            faces: Vec::new(),
        };
        let count = face_count(n, r);
        if count > options.max_faces as f64 {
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
        problem.build_faces();
        Ok(problem)
    }

    /// Number of cached box faces.
    pub fn face_count(&self) -> usize {
        self.faces.len()
    }

    fn n(&self) -> usize {
        self.b0.len()
    }

    /// Quadratic form of component `c` in z: (Q r×r, q r, c).
    fn quad(&self, c: usize) -> (Vec<f64>, Vec<f64>, f64) {
        let r = self.r;
        let mut q = vec![0.0; r * r];
        let mut l = vec![0.0; r];
        let mut k = 0.0;
        for (i, (&wi, &b0)) in self.weight[c].iter().zip(&self.b0).enumerate() {
            if wi == 0.0 {
                continue;
            }
            let row = &self.u[i * r..(i + 1) * r];
            for a in 0..r {
                l[a] += wi * row[a] * b0;
                for b in 0..r {
                    q[a * r + b] += wi * row[a] * row[b];
                }
            }
            k += wi * b0 * b0;
        }
        (q, l, k)
    }

    fn build_faces(&mut self) {
        let (n, r) = (self.n(), self.r);
        let quads = [self.quad(0), self.quad(1)];
        let mut faces = Vec::new();
        let mut active: Vec<(usize, f64)> = Vec::new();
        self.visit(0, &mut active, &quads, &mut faces);
        let _ = (n, r);
        self.faces = faces;
    }

    fn visit(
        &self,
        start: usize,
        active: &mut Vec<(usize, f64)>,
        quads: &[(Vec<f64>, Vec<f64>, f64); 2],
        out: &mut Vec<Face>,
    ) {
        if let Some(face) = self.make_face(active, quads) {
            out.push(face);
        } else {
            // Dependent constraints: no larger set can be independent either.
            return;
        }
        if active.len() == self.r {
            return;
        }
        for i in start..self.n() {
            for s in [1.0, -1.0] {
                active.push((i, s));
                self.visit(i + 1, active, quads, out);
                active.pop();
            }
        }
    }

    /// Face with `active` rows pinned: particular point (least norm) and null basis.
    fn make_face(
        &self,
        active: &[(usize, f64)],
        quads: &[(Vec<f64>, Vec<f64>, f64); 2],
    ) -> Option<Face> {
        let r = self.r;
        let k = active.len();
        // Orthonormalize the constraint rows (Gram-Schmidt), tracking the right-hand side.
        let mut basis: Vec<Vec<f64>> = Vec::with_capacity(k);
        let mut rhs: Vec<f64> = Vec::with_capacity(k);
        for &(i, s) in active {
            let mut v = self.u[i * r..(i + 1) * r].to_vec();
            let mut c = s - self.b0[i];
            for (bv, &bc) in basis.iter().zip(&rhs) {
                let d: f64 = v.iter().zip(bv).map(|(a, b)| a * b).sum();
                for (x, y) in v.iter_mut().zip(bv) {
                    *x -= d * y;
                }
                c -= d * bc;
            }
            let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm < 1e-9 {
                return None;
            }
            for x in &mut v {
                *x /= norm;
            }
            basis.push(v);
            rhs.push(c / norm);
        }
        let mut z0 = vec![0.0; r];
        for (bv, &c) in basis.iter().zip(&rhs) {
            for (z, b) in z0.iter_mut().zip(bv) {
                *z += c * b;
            }
        }
        // Complete to an orthonormal basis of R^r: the null basis.
        let mut null: Vec<Vec<f64>> = Vec::new();
        for e in 0..r {
            let mut v = vec![0.0; r];
            v[e] = 1.0;
            for bv in basis.iter().chain(null.iter()) {
                let d: f64 = v.iter().zip(bv).map(|(a, b)| a * b).sum();
                for (x, y) in v.iter_mut().zip(bv) {
                    *x -= d * y;
                }
            }
            let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm > 1e-6 {
                for x in &mut v {
                    *x /= norm;
                }
                null.push(v);
            }
        }
        let dim = null.len();
        let mut kmat = vec![0.0; r * dim];
        for (j, v) in null.iter().enumerate() {
            for i in 0..r {
                kmat[i * dim + j] = v[i];
            }
        }
        let mut kqk: [Vec<f64>; 2] = [vec![0.0; dim * dim], vec![0.0; dim * dim]];
        let mut lin: [Vec<f64>; 2] = [vec![0.0; dim], vec![0.0; dim]];
        for c in 0..2 {
            let (q, l, _) = &quads[c];
            let qz: Vec<f64> = (0..r)
                .map(|a| (0..r).map(|b| q[a * r + b] * z0[b]).sum::<f64>())
                .collect();
            for a in 0..dim {
                lin[c][a] = (0..r).map(|i| null[a][i] * (qz[i] + l[i])).sum();
                for b in 0..dim {
                    let mut s = 0.0;
                    for i in 0..r {
                        let mut t = 0.0;
                        for j in 0..r {
                            t += q[i * r + j] * null[b][j];
                        }
                        s += null[a][i] * t;
                    }
                    kqk[c][a * dim + b] = s;
                }
            }
        }
        Some(Face {
            z0,
            k: kmat,
            dim,
            kqk,
            lin,
        })
    }

    fn point(&self, face: &Face, y: &[f64]) -> Vec<f64> {
        let (r, d) = (self.r, face.dim);
        (0..r)
            .map(|i| face.z0[i] + (0..d).map(|j| face.k[i * d + j] * y[j]).sum::<f64>())
            .collect()
    }

    /// Normalized flux densities at `z`, and whether they are inside the box.
    fn densities(&self, z: &[f64]) -> (Vec<f64>, bool) {
        let r = self.r;
        let b: Vec<f64> = (0..self.n())
            .map(|i| {
                self.b0[i]
                    + self.u[i * r..(i + 1) * r]
                        .iter()
                        .zip(z)
                        .map(|(a, b)| a * b)
                        .sum::<f64>()
            })
            .collect();
        let ok = b.iter().all(|v| v.abs() <= 1.0 + FEAS_TOL);
        (b, ok)
    }

    /// Actuator force components (N) of normalized densities `b`.
    fn force(&self, b: &[f64]) -> [f64; 2] {
        std::array::from_fn(|c| {
            self.weight[c]
                .iter()
                .zip(b)
                .map(|(w, v)| w * v * v)
                .sum::<f64>()
        })
    }

    /// Reduced stationary point for the combination `v` of the components.
    fn stationary(&self, face: &Face, v: [f64; 2]) -> Option<Vec<f64>> {
        let d = face.dim;
        let m: Vec<f64> = (0..d * d)
            .map(|k| v[0] * face.kqk[0][k] + v[1] * face.kqk[1][k])
            .collect();
        let rhs: Vec<f64> = (0..d)
            .map(|k| -(v[0] * face.lin[0][k] + v[1] * face.lin[1][k]))
            .collect();
        solve_dense(&m, &rhs, d)
    }

    /// Candidates on a face where `M = v·Q` is singular: `y = y_p + c n` for each null
    /// vector `n` of `M` (eigenvalue ≈ 0), `y_p` the least-squares stationary point, and
    /// `c` a root of the perpendicular force (a quadratic in `c`).
    fn singular_candidates(
        &self,
        face: &Face,
        v: [f64; 2],
        p: [f64; 2],
        w_p: f64,
    ) -> Vec<Vec<f64>> {
        let d = face.dim;
        let m = Mat::from_fn(d, d, |i, j| {
            v[0] * face.kqk[0][i * d + j] + v[1] * face.kqk[1][i * d + j]
        });
        let rhs: Vec<f64> = (0..d)
            .map(|k| -(v[0] * face.lin[0][k] + v[1] * face.lin[1][k]))
            .collect();
        let Ok(evd) = m.self_adjoint_eigen(faer::Side::Lower) else {
            return Vec::new();
        };
        let s = evd.S().column_vector();
        let vecs = evd.U();
        let smax = (0..d)
            .map(|i| s[i].abs())
            .fold(0.0_f64, f64::max)
            .max(1e-300);
        let mut yp = vec![0.0; d];
        let mut null = Vec::new();
        for i in 0..d {
            let col: Vec<f64> = (0..d).map(|r| vecs[(r, i)]).collect();
            let proj: f64 = col.iter().zip(&rhs).map(|(a, b)| a * b).sum();
            if s[i].abs() <= 1e-8 * smax {
                if proj.abs() > 1e-7 * (smax + rhs.iter().map(|x| x.abs()).sum::<f64>()) {
                    return Vec::new(); // inconsistent: no stationary point
                }
                null.push(col);
            } else {
                for (y, c) in yp.iter_mut().zip(&col) {
                    *y += proj / s[i] * c;
                }
            }
        }
        // Perpendicular force along y = yp + c n: quadratic in c.
        let perp = |y: &[f64]| -> f64 {
            let z = self.point(face, y);
            let (b, _) = self.densities(&z);
            let f = self.force(&b);
            p[0] * f[0] + p[1] * f[1] + w_p
        };
        let mut out = Vec::new();
        for n in &null {
            let at = |c: f64| -> Vec<f64> { yp.iter().zip(n).map(|(a, b)| a + c * b).collect() };
            let (g0, g1, gm) = (perp(&at(0.0)), perp(&at(1.0)), perp(&at(-1.0)));
            let a = 0.5 * (g1 + gm) - g0;
            let b = 0.5 * (g1 - gm);
            let mut roots = Vec::new();
            if a.abs() <= 1e-14 * (g0.abs() + g1.abs() + gm.abs() + 1e-300) {
                if b != 0.0 {
                    roots.push(-g0 / b);
                } else if g0 == 0.0 {
                    roots.push(0.0);
                }
            } else {
                let disc = b * b - 4.0 * a * g0;
                if disc >= 0.0 {
                    roots.push((-b + disc.sqrt()) / (2.0 * a));
                    roots.push((-b - disc.sqrt()) / (2.0 * a));
                }
            }
            for c in roots {
                out.push(self.point(face, &at(c)));
            }
        }
        out
    }

    /// Support function `h(v) = max_box v·(f + w)` and a maximizer (normalized densities).
    fn support(&self, v: [f64; 2]) -> (f64, Vec<f64>) {
        let mut best = (f64::NEG_INFINITY, Vec::new());
        for face in &self.faces {
            let d = face.dim;
            let y = if d == 0 {
                Vec::new()
            } else {
                let m: Vec<f64> = (0..d * d)
                    .map(|k| v[0] * face.kqk[0][k] + v[1] * face.kqk[1][k])
                    .collect();
                if !negative_definite(&m, d) {
                    continue;
                }
                match self.stationary(face, v) {
                    Some(y) => y,
                    None => continue,
                }
            };
            let z = self.point(face, &y);
            let (b, ok) = self.densities(&z);
            if !ok {
                continue;
            }
            let f = self.force(&b);
            let val = v[0] * (f[0] + self.external[0]) + v[1] * (f[1] + self.external[1]);
            if val > best.0 {
                best = (val, b);
            }
        }
        best
    }

    /// Capacity in direction `theta` (rad).
    pub fn direction(&self, theta: f64) -> Result<DirectionCapacity> {
        if !theta.is_finite() {
            return Err(invalid("direction", theta, "a finite angle in rad"));
        }
        let u = [theta.cos(), theta.sin()];
        let p = [-theta.sin(), theta.cos()];
        let w_u = u[0] * self.external[0] + u[1] * self.external[1];
        let w_p = p[0] * self.external[0] + p[1] * self.external[1];
        let scale = self
            .weight
            .iter()
            .flat_map(|w| w.iter())
            .fold(0.0_f64, |s, v| s.max(v.abs()))
            .max(1e-300)
            * self.n() as f64;
        let root_tol = 1e-9 * scale;
        let mut best: Option<(f64, f64, Vec<f64>)> = None;
        let consider = |z: &[f64], lam: f64, best: &mut Option<(f64, f64, Vec<f64>)>| {
            let (b, ok) = self.densities(z);
            if !ok {
                return;
            }
            let f = self.force(&b);
            let fp = p[0] * f[0] + p[1] * f[1] + w_p;
            if fp.abs() > 1e3 * root_tol {
                return;
            }
            let t = u[0] * f[0] + u[1] * f[1] + w_u;
            if best.as_ref().is_none_or(|(bt, _, _)| t > *bt) {
                *best = Some((t, lam, b));
            }
        };
        const SAMPLES: usize = 72;
        // λ at which a branch's weight in f_u - λ f_⊥ vanishes: the pencil is singular
        // there on faces where such branches pair up (opposite poles).
        let mut special: Vec<f64> = vec![0.0];
        for i in 0..self.n() {
            let a = u[0] * self.weight[0][i] + u[1] * self.weight[1][i];
            let c = p[0] * self.weight[0][i] + p[1] * self.weight[1][i];
            if c.abs() > 1e-12 * scale {
                let l = a / c;
                if special
                    .iter()
                    .all(|s| (s - l).abs() > 1e-12 * (1.0 + l.abs()))
                {
                    special.push(l);
                }
            }
        }
        for face in &self.faces {
            if face.dim == 0 {
                consider(&face.z0, 0.0, &mut best);
                continue;
            }
            if face.dim == 1 {
                // On an edge the perpendicular constraint alone leaves at most two
                // points: the roots of a quadratic in the edge coordinate.
                let g = |y: f64| -> f64 {
                    let (b, _) = self.densities(&self.point(face, &[y]));
                    let f = self.force(&b);
                    p[0] * f[0] + p[1] * f[1] + w_p
                };
                let (g0, g1, gm) = (g(0.0), g(1.0), g(-1.0));
                let a = 0.5 * (g1 + gm) - g0;
                let bq = 0.5 * (g1 - gm);
                let mut roots = Vec::new();
                if g0.abs().max(g1.abs()).max(gm.abs()) <= root_tol {
                    // f_⊥ vanishes on the whole edge: its ends are vertices (their own
                    // faces); the stationary point of f_u is the other candidate.
                    if let Some(y) = self.stationary(face, [u[0], u[1]]) {
                        roots.push(y[0]);
                    }
                } else if a.abs() <= 1e-12 * (g0.abs() + g1.abs() + gm.abs()) {
                    if bq != 0.0 {
                        roots.push(-g0 / bq);
                    }
                } else {
                    let disc = bq * bq - 4.0 * a * g0;
                    if disc >= 0.0 {
                        roots.push((-bq + disc.sqrt()) / (2.0 * a));
                        roots.push((-bq - disc.sqrt()) / (2.0 * a));
                    }
                }
                for y in roots {
                    consider(&self.point(face, &[y]), 0.0, &mut best);
                }
                continue;
            }
            let d = face.dim;
            let det_at = |lam: f64| -> f64 {
                let m: Vec<f64> = (0..d * d)
                    .map(|k| {
                        (u[0] - lam * p[0]) * face.kqk[0][k] + (u[1] - lam * p[1]) * face.kqk[1][k]
                    })
                    .collect();
                det_dense(&m, d)
            };
            let mut singular: Vec<f64> = special.clone();
            let mut prev_det: Option<(f64, f64)> = None;
            for s in 0..=SAMPLES {
                let phi = -std::f64::consts::FRAC_PI_2
                    + std::f64::consts::PI * (s as f64 + 0.5) / (SAMPLES as f64 + 1.0);
                let lam = phi.tan();
                let dv = det_at(lam);
                if let Some((lp, dp)) = prev_det
                    && dp.signum() != dv.signum()
                {
                    let (mut a, mut b, mut da) = (lp, lam, dp);
                    for _ in 0..60 {
                        let mid = 0.5 * (a + b);
                        let dm = det_at(mid);
                        if dm.signum() == da.signum() {
                            a = mid;
                            da = dm;
                        } else {
                            b = mid;
                        }
                    }
                    singular.push(0.5 * (a + b));
                }
                prev_det = Some((lam, dv));
            }
            for &lam in &singular {
                let v = [u[0] - lam * p[0], u[1] - lam * p[1]];
                // Only (numerically) singular pencils need the eigen-decomposition.
                let m: Vec<f64> = (0..d * d)
                    .map(|k| v[0] * face.kqk[0][k] + v[1] * face.kqk[1][k])
                    .collect();
                let norm = m.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
                if det_dense(&m, d).abs() > 1e-8 * norm.powi(d as i32) {
                    continue;
                }
                for z in self.singular_candidates(face, v, p, w_p) {
                    consider(&z, lam, &mut best);
                }
            }
            let perp_at = |lam: f64| -> Option<(f64, Vec<f64>)> {
                let v = [u[0] - lam * p[0], u[1] - lam * p[1]];
                let y = self.stationary(face, v)?;
                let z = self.point(face, &y);
                let (b, _) = self.densities(&z);
                let f = self.force(&b);
                Some((p[0] * f[0] + p[1] * f[1] + w_p, z))
            };
            let mut prev: Option<(f64, f64)> = None;
            for s in 0..=SAMPLES {
                let phi = -std::f64::consts::FRAC_PI_2
                    + std::f64::consts::PI * (s as f64 + 0.5) / (SAMPLES as f64 + 1.0);
                let lam = if s == SAMPLES / 2 { 0.0 } else { phi.tan() };
                let Some((g, z)) = perp_at(lam) else {
                    // Singular pencil at this λ: the Lagrangian is flat along its null
                    // directions; search each for the perpendicular constraint.
                    let v = [u[0] - lam * p[0], u[1] - lam * p[1]];
                    for z in self.singular_candidates(face, v, p, w_p) {
                        consider(&z, lam, &mut best);
                    }
                    prev = None;
                    continue;
                };
                if g.abs() <= root_tol {
                    consider(&z, lam, &mut best);
                }
                if let Some((lp, gp)) = prev
                    && gp.signum() != g.signum()
                {
                    // Illinois false position on [lp, lam] (a sign change across a
                    // pole of the rational function ends with a large residual and is
                    // rejected by `consider`).
                    let (mut a, mut b, mut ga, mut gb) = (lp, lam, gp, g);
                    let mut side = 0i8;
                    let mut root = None;
                    for _ in 0..80 {
                        let mid = if gb != ga {
                            (a * gb - b * ga) / (gb - ga)
                        } else {
                            0.5 * (a + b)
                        };
                        let Some((gm, zm)) = perp_at(mid) else {
                            break;
                        };
                        if gm.abs() <= 1e-3 * root_tol || (b - a).abs() <= 1e-15 * (1.0 + mid.abs())
                        {
                            root = Some((mid, zm));
                            break;
                        }
                        if gm.signum() == ga.signum() {
                            a = mid;
                            ga = gm;
                            if side == -1 {
                                gb *= 0.5;
                            }
                            side = -1;
                        } else {
                            b = mid;
                            gb = gm;
                            if side == 1 {
                                ga *= 0.5;
                            }
                            side = 1;
                        }
                        root = Some((mid, zm));
                    }
                    if let Some((lm, zm)) = root {
                        consider(&zm, lm, &mut best);
                    }
                }
                prev = Some((lam, g));
            }
        }
        let Some((capacity, lambda, b)) = best else {
            return Err(invalid(
                "direction",
                theta,
                "a direction in which the actuator (with the external load) can produce a \
                 force: no admissible flux pattern aligns the force with it",
            ));
        };
        // Dual bound at the primal multiplier, then minimized over λ if not tight.
        let dual = |lam: f64| self.support([u[0] - lam * p[0], u[1] - lam * p[1]]).0;
        let tight_tol = 1e-7 * scale.max(capacity.abs());
        let mut bound = dual(lambda);
        if bound - capacity > tight_tol {
            let (mut lo, mut hi) = (lambda - 1.0, lambda + 1.0);
            for _ in 0..40 {
                if dual(lo) >= dual(lo + 1e-6 * (1.0 + lo.abs())) {
                    break;
                }
                lo -= 2.0 * (hi - lo);
            }
            for _ in 0..40 {
                if dual(hi) >= dual(hi - 1e-6 * (1.0 + hi.abs())) {
                    break;
                }
                hi += 2.0 * (hi - lo);
            }
            for _ in 0..80 {
                let m1 = lo + (hi - lo) / 3.0;
                let m2 = hi - (hi - lo) / 3.0;
                if dual(m1) < dual(m2) {
                    hi = m2;
                } else {
                    lo = m1;
                }
            }
            bound = bound.min(dual(0.5 * (lo + hi))).min(dual(0.0));
        }
        let gap = (bound - capacity).max(0.0);
        let certificate = if gap <= tight_tol {
            Certificate::DualTight
        } else {
            Certificate::Enumeration
        };
        let f = self.force(&b);
        Ok(DirectionCapacity {
            direction: theta,
            capacity,
            bound,
            gap,
            multiplier: lambda,
            certificate,
            flux_density: b.iter().map(|v| v * self.saturation).collect(),
            force: [f[0] + self.external[0], f[1] + self.external[1]],
        })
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
            faces: self.faces.len(),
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
