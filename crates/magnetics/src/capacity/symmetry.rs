//! Symmetries of a capacity problem: branch permutations that map the reachable flux
//! patterns onto themselves and turn every branch's force weight by one orthogonal map.
//!
//! If a permutation `π` of the branches and an orthogonal `R` (a rotation or a
//! reflection of the plane of the two force components) satisfy `w_π(i) = R w_i` for
//! every branch weight, `P (b0 + range U) = b0 + range U` for the permutation matrix
//! `P`, and `R w_ext = w_ext`, then `b ↦ P b` maps the feasible patterns of direction
//! `u` one to one onto those of `R u` with `F(P b) = R F(b)`: the capacity in `R u`
//! equals the capacity in `u`, with the same certificate. A polar curve then solves only
//! one direction of each orbit. Every symmetry is verified, never assumed from the
//! geometry; one that the matching misses only costs time.

use super::CapacityProblem;

/// One symmetry: the map of the force plane and the branch permutation.
#[derive(Debug, Clone)]
pub(super) struct Symmetry {
    /// `R` (row-major 2 × 2).
    pub(super) map: [[f64; 2]; 2],
    /// `perm[i]`: the branch that branch `i` maps to.
    pub(super) perm: Vec<usize>,
}

impl Symmetry {
    /// `+1` for a rotation, `−1` for a reflection.
    pub(super) fn orientation(&self) -> f64 {
        let m = &self.map;
        (m[0][0] * m[1][1] - m[0][1] * m[1][0]).signum()
    }

    /// The direction that this symmetry maps onto `theta` (`Rᵀ = R⁻¹`).
    pub(super) fn preimage(&self, theta: f64) -> f64 {
        let (c, s) = (theta.cos(), theta.sin());
        let m = &self.map;
        (m[0][1] * c + m[1][1] * s).atan2(m[0][0] * c + m[1][0] * s)
    }

    /// `R v`.
    pub(super) fn apply(&self, v: [f64; 2]) -> [f64; 2] {
        let m = &self.map;
        [
            m[0][0] * v[0] + m[0][1] * v[1],
            m[1][0] * v[0] + m[1][1] * v[1],
        ]
    }
}

/// Relative tolerance of the weight matching and of the invariance checks.
const TOL: f64 = 1e-9;

/// Every verified non-trivial symmetry of `problem`.
pub(super) fn symmetries(problem: &CapacityProblem) -> Vec<Symmetry> {
    let n = problem.n();
    let w = |i: usize| [problem.weight[0][i], problem.weight[1][i]];
    let norm = |v: [f64; 2]| v[0].hypot(v[1]);
    let scale = (0..n).map(|i| norm(w(i))).fold(0.0_f64, f64::max);
    if n < 2 || scale == 0.0 || !scale.is_finite() {
        return Vec::new();
    }
    let Some(basis) = orthonormal_basis(&problem.u, n, problem.r) else {
        return Vec::new();
    };
    // The reference branch: the largest weight; each branch of the same weight length is
    // a candidate image, by a rotation and by a reflection.
    let a = (0..n)
        .max_by(|&i, &j| norm(w(i)).total_cmp(&norm(w(j))))
        .unwrap_or(0);
    let angle = |v: [f64; 2]| v[1].atan2(v[0]);
    let mut out: Vec<Symmetry> = Vec::new();
    for j in 0..n {
        if (norm(w(j)) - norm(w(a))).abs() > TOL * scale {
            continue;
        }
        let phi = angle(w(j)) - angle(w(a));
        let psi = angle(w(j)) + angle(w(a));
        let maps = [
            [[phi.cos(), -phi.sin()], [phi.sin(), phi.cos()]],
            [[psi.cos(), psi.sin()], [psi.sin(), -psi.cos()]],
        ];
        for map in maps {
            let identity = (map[0][0] - 1.0).abs() <= TOL
                && map[0][1].abs() <= TOL
                && map[1][0].abs() <= TOL
                && (map[1][1] - 1.0).abs() <= TOL;
            if identity {
                continue;
            }
            let candidate = Symmetry {
                map,
                perm: Vec::new(),
            };
            let Some(perm) = matching(problem, &candidate, scale) else {
                continue;
            };
            let s = Symmetry { map, perm };
            if invariant(problem, &s, &basis, scale) && !out.iter().any(|t| t.perm == s.perm) {
                out.push(s);
            }
        }
    }
    out
}

/// The permutation that sends each weight to its image under `s.map` (unused branches
/// of equal weight taken in order; zero weights to themselves when they can be).
fn matching(problem: &CapacityProblem, s: &Symmetry, scale: f64) -> Option<Vec<usize>> {
    let n = problem.n();
    let w = |i: usize| [problem.weight[0][i], problem.weight[1][i]];
    let mut used = vec![false; n];
    let mut perm = vec![usize::MAX; n];
    for (i, slot) in perm.iter_mut().enumerate() {
        let image = s.apply(w(i));
        let fits = |k: usize| {
            !used[k]
                && (image[0] - w(k)[0]).abs() <= TOL * scale
                && (image[1] - w(k)[1]).abs() <= TOL * scale
        };
        let k = if fits(i) && image[0].hypot(image[1]) <= TOL * scale {
            i
        } else {
            (0..n).find(|&k| fits(k))?
        };
        used[k] = true;
        *slot = k;
    }
    Some(perm)
}

/// Whether the permutation maps the affine set `b0 + range U` onto itself and the
/// external load is fixed by the map.
fn invariant(problem: &CapacityProblem, s: &Symmetry, basis: &[Vec<f64>], scale: f64) -> bool {
    let ext = problem.external;
    let image = s.apply(ext);
    if (image[0] - ext[0]).abs() > TOL * scale || (image[1] - ext[1]).abs() > TOL * scale {
        return false;
    }
    let n = problem.n();
    let r = problem.r;
    let permuted = |v: &dyn Fn(usize) -> f64| -> Vec<f64> {
        let mut out = vec![0.0; n];
        for i in 0..n {
            out[s.perm[i]] = v(i);
        }
        out
    };
    // Distance of a vector from range U, relative to its size.
    let outside = |mut v: Vec<f64>| -> bool {
        let size = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        for q in basis {
            let c: f64 = q.iter().zip(&v).map(|(a, b)| a * b).sum();
            for (x, qa) in v.iter_mut().zip(q) {
                *x -= c * qa;
            }
        }
        let rest = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        rest > TOL * size.max(1.0)
    };
    for c in 0..r {
        if outside(permuted(&|i| problem.u[i * r + c])) {
            return false;
        }
    }
    let moved = permuted(&|i| problem.b0[i]);
    let shift: Vec<f64> = moved.iter().zip(&problem.b0).map(|(a, b)| a - b).collect();
    !outside(shift)
}

/// An orthonormal basis of the columns of `u` (n × r, row-major) by modified
/// Gram-Schmidt with reorthogonalization; `None` if a column is degenerate.
fn orthonormal_basis(u: &[f64], n: usize, r: usize) -> Option<Vec<Vec<f64>>> {
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(r);
    for c in 0..r {
        let mut v: Vec<f64> = (0..n).map(|i| u[i * r + c]).collect();
        let size = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        for _ in 0..2 {
            for q in &basis {
                let d: f64 = q.iter().zip(&v).map(|(a, b)| a * b).sum();
                for (x, qa) in v.iter_mut().zip(q) {
                    *x -= d * qa;
                }
            }
        }
        let rest = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if rest.is_nan() || rest <= 1e-10 * size {
            return None;
        }
        basis.push(v.into_iter().map(|x| x / rest).collect());
    }
    Some(basis)
}
