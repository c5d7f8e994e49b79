//! Exhaustive KKT enumeration over the faces of the box (the reference method), also
//! used on the pruned face list of problems with at most two free flux directions.

use faer::Mat;

use super::linalg::{det_dense, golden_min, golden_on, negative_definite, solve_dense};
use super::{CapacityProblem, Certificate, DirectionCapacity, FEAS_TOL, invalid};
use crate::error::Result;

/// One face of the box: rows pinned at ±1, particular point and null basis.
#[derive(Debug, Clone)]
pub(super) struct Face {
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
    /// Force components at `z0`, N (external load excluded).
    base: [f64; 2],
    /// Feasible range of the face coordinate for an edge (`d = 1`); `(0, 0)` for a
    /// feasible vertex; empty (`lo > hi`) when the face holds no feasible point.
    span: (f64, f64),
}

impl CapacityProblem {
    /// Quadratic form of component `c` in z: (Q r×r, q r, c).
    pub(super) fn quad(&self, c: usize) -> (Vec<f64>, Vec<f64>, f64) {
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

    /// Every face of the box with linearly independent pinned rows.
    pub(super) fn build_faces(&self) -> Vec<Face> {
        let quads = [self.quad(0), self.quad(1)];
        let mut faces = Vec::new();
        let mut active: Vec<(usize, f64)> = Vec::new();
        self.visit(0, &mut active, &quads, &mut faces);
        faces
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
        let (b, inside) = self.densities(&z0);
        let base = self.force(&b);
        let span = match dim {
            0 if inside => (0.0, 0.0),
            0 => (1.0, -1.0),
            1 => {
                let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
                for (i, &bi) in b.iter().enumerate() {
                    let g: f64 = (0..r).map(|j| self.u[i * r + j] * kmat[j]).sum();
                    if g.abs() <= 1e-14 {
                        if bi.abs() > 1.0 + FEAS_TOL {
                            (lo, hi) = (1.0, -1.0);
                            break;
                        }
                        continue;
                    }
                    let (t1, t2) = ((-1.0 - FEAS_TOL - bi) / g, (1.0 + FEAS_TOL - bi) / g);
                    lo = lo.max(t1.min(t2));
                    hi = hi.min(t1.max(t2));
                }
                (lo, hi)
            }
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        };
        Some(Face {
            z0,
            k: kmat,
            dim,
            kqk,
            lin,
            base,
            span,
        })
    }

    pub(super) fn point(&self, face: &Face, y: &[f64]) -> Vec<f64> {
        let (r, d) = (self.r, face.dim);
        (0..r)
            .map(|i| face.z0[i] + (0..d).map(|j| face.k[i * d + j] * y[j]).sum::<f64>())
            .collect()
    }

    /// Normalized flux densities at `z`, and whether they are inside the box.
    pub(super) fn densities(&self, z: &[f64]) -> (Vec<f64>, bool) {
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
    pub(super) fn force(&self, b: &[f64]) -> [f64; 2] {
        std::array::from_fn(|c| {
            self.weight[c]
                .iter()
                .zip(b)
                .map(|(w, v)| w * v * v)
                .sum::<f64>()
        })
    }

    /// Reduced stationary point for the combination `v` of the components.
    pub(super) fn stationary(&self, face: &Face, v: [f64; 2]) -> Option<Vec<f64>> {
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
                if let Some(disc) = discriminant(a, b, g0) {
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

    /// Support function `h(v) = max_box v·(f + w)` over the stationary points of
    /// `faces` where `v·f` is strictly concave (vertices and edges in closed form).
    fn support(&self, faces: &[Face], v: [f64; 2]) -> f64 {
        let wv = v[0] * self.external[0] + v[1] * self.external[1];
        let mut best = f64::NEG_INFINITY;
        for face in faces {
            let base = v[0] * face.base[0] + v[1] * face.base[1];
            let val = match face.dim {
                0 => {
                    if face.span.0 > face.span.1 {
                        continue;
                    }
                    base
                }
                1 => {
                    let m = v[0] * face.kqk[0][0] + v[1] * face.kqk[1][0];
                    let l = v[0] * face.lin[0][0] + v[1] * face.lin[1][0];
                    if m >= 0.0 {
                        continue;
                    }
                    let y = -l / m;
                    if !(y >= face.span.0 && y <= face.span.1) {
                        continue;
                    }
                    base + 2.0 * l * y + m * y * y
                }
                d => {
                    let m: Vec<f64> = (0..d * d)
                        .map(|k| v[0] * face.kqk[0][k] + v[1] * face.kqk[1][k])
                        .collect();
                    if !negative_definite(&m, d) {
                        continue;
                    }
                    let Some(y) = self.stationary(face, v) else {
                        continue;
                    };
                    let z = self.point(face, &y);
                    let (b, ok) = self.densities(&z);
                    if !ok {
                        continue;
                    }
                    let f = self.force(&b);
                    v[0] * f[0] + v[1] * f[1]
                }
            };
            best = best.max(val + wv);
        }
        best
    }

    /// Capacity in direction `theta` (rad) by KKT enumeration of `faces`, with the dual
    /// bound of the support function over the same faces.
    pub(super) fn enumerate_direction(
        &self,
        faces: &[Face],
        theta: f64,
    ) -> Result<DirectionCapacity> {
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
        for face in faces {
            if face.dim == 0 {
                if face.span.0 <= face.span.1 {
                    consider(&face.z0, 0.0, &mut best);
                }
                continue;
            }
            if face.dim == 1 {
                // On an edge the perpendicular constraint alone leaves at most two
                // points: the roots of a quadratic in the edge coordinate.
                if face.span.0 > face.span.1 {
                    continue;
                }
                // p·f along the edge: p·base + 2 (p·lin) y + (p·kqk) y².
                let a = p[0] * face.kqk[0][0] + p[1] * face.kqk[1][0];
                let bq = 2.0 * (p[0] * face.lin[0][0] + p[1] * face.lin[1][0]);
                let g0 = p[0] * face.base[0] + p[1] * face.base[1] + w_p;
                let (g1, gm) = (g0 + bq + a, g0 - bq + a);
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
                    if let Some(disc) = discriminant(a, bq, g0) {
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
            // The pencil's eigenvalues: real ones are poles of the stationary curve;
            // complex ones close to the real axis make it swing sharply over a width
            // of their imaginary part. Both get dense samples.
            let eigen = pencil_eigenvalues(face, u, p);
            let mut near_singular: Vec<f64> = Vec::new();
            for &(re, im) in &eigen {
                if im.abs() <= 1e-6 * (1.0 + re.abs()) {
                    singular.push(re);
                } else {
                    near_singular.extend(
                        [-4.0, -2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0, 4.0]
                            .map(|t| re + t * im.abs()),
                    );
                }
            }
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
            // Illinois false position for a root of the perpendicular force on [a, b]
            // (a sign change across a pole of the rational function ends with a large
            // residual and is rejected by `consider`).
            let refine = |a: f64, b: f64, ga: f64, gb: f64| -> Option<(f64, Vec<f64>)> {
                let (mut a, mut b, mut ga, mut gb) = (a, b, ga, gb);
                let mut side = 0i8;
                let mut root = None;
                for _ in 0..80 {
                    let mid = if gb != ga {
                        (a * gb - b * ga) / (gb - ga)
                    } else {
                        0.5 * (a + b)
                    };
                    let (gm, zm) = perp_at(mid)?;
                    if gm.abs() <= 1e-3 * root_tol || (b - a).abs() <= 1e-15 * (1.0 + mid.abs()) {
                        return Some((mid, zm));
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
                root
            };
            // Samples of the perpendicular force along the stationary curve; `None` where
            // the pencil is singular (handled on the spot).
            // The grid also brackets every singular λ (a pole of the stationary curve)
            // closely on both sides, so that no sample interval hides a pole next to a
            // root.
            let mut grid: Vec<f64> = (0..=SAMPLES)
                .map(|s| {
                    let phi = -std::f64::consts::FRAC_PI_2
                        + std::f64::consts::PI * (s as f64 + 0.5) / (SAMPLES as f64 + 1.0);
                    if s == SAMPLES / 2 { 0.0 } else { phi.tan() }
                })
                .collect();
            grid.extend(near_singular.iter().filter(|l| l.is_finite()));
            for &l in &singular {
                for h in [1e-7, 1e-5, 1e-3, 1e-2] {
                    let h = h * (1.0 + l.abs());
                    grid.push(l - h);
                    grid.push(l + h);
                }
            }
            grid.sort_by(f64::total_cmp);
            let mut samples: Vec<Option<(f64, f64)>> = Vec::with_capacity(grid.len());
            for &lam in &grid {
                let Some((g, z)) = perp_at(lam) else {
                    // Singular pencil at this λ: the Lagrangian is flat along its null
                    // directions; search each for the perpendicular constraint.
                    let v = [u[0] - lam * p[0], u[1] - lam * p[1]];
                    for z in self.singular_candidates(face, v, p, w_p) {
                        consider(&z, lam, &mut best);
                    }
                    samples.push(None);
                    continue;
                };
                if g.abs() <= root_tol {
                    consider(&z, lam, &mut best);
                }
                samples.push(Some((lam, g)));
            }
            for s in 1..samples.len() {
                let (Some((lp, gp)), Some((lam, g))) = (samples[s - 1], samples[s]) else {
                    continue;
                };
                if gp.signum() != g.signum() {
                    if let Some((lm, zm)) = refine(lp, lam, gp, g) {
                        consider(&zm, lm, &mut best);
                    }
                    continue;
                }
                // A dip of |g| toward zero between samples may hide two close roots:
                // minimize sign·g on the neighbouring interval and split at the minimum.
                let Some(Some((ln, gn))) = samples.get(s + 1).copied() else {
                    continue;
                };
                if gn.signum() != g.signum() || g.abs() >= gp.abs() || g.abs() >= gn.abs() {
                    continue;
                }
                let sgn = g.signum();
                let along = |x: f64| perp_at(x).map_or(f64::INFINITY, |(v, _)| sgn * v);
                let (lm, vm) = golden_on(&along, lp, ln);
                if vm <= 0.0 {
                    let gm = sgn * vm;
                    for (a, b, ga, gb) in [(lp, lm, gp, gm), (lm, ln, gm, gn)] {
                        if let Some((lr, zr)) = refine(a, b, ga, gb) {
                            consider(&zr, lr, &mut best);
                        }
                    }
                } else if vm <= root_tol
                    && let Some((_, zm)) = perp_at(lm)
                {
                    consider(&zm, lm, &mut best);
                }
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
        let dual = |lam: f64| self.support(faces, [u[0] - lam * p[0], u[1] - lam * p[1]]);
        let tight_tol = 1e-7 * scale.max(capacity.abs());
        let mut bound = dual(lambda);
        if bound - capacity > tight_tol {
            // The dual is convex in λ: golden section from the primal multiplier.
            let (_, v) = golden_min(&dual, lambda, 1.0);
            bound = bound.min(v).min(dual(0.0));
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
            nodes: 0,
            flux_density: b.iter().map(|v| v * self.saturation).collect(),
            force: [f[0] + self.external[0], f[1] + self.external[1]],
        })
    }
}

/// The eigenvalues `(re, im)` of the face's pencil `(u − λ p)·Q`: the roots of
/// `det(A − λ B)`, `A = u·Q`, `B = p·Q`. The real ones are the poles of the stationary
/// curve; two of them may lie closer together than any sampling of `λ` resolves (the
/// determinant then keeps its sign between samples), so they are computed, not searched
/// for: with a shift `σ` where `A − σ B` is well conditioned, `λ = σ + 1/ν` for the
/// eigenvalues `ν ≠ 0` of `(A − σ B)⁻¹ B`.
fn pencil_eigenvalues(face: &Face, u: [f64; 2], p: [f64; 2]) -> Vec<(f64, f64)> {
    let d = face.dim;
    let pencil = |v: [f64; 2]| -> Vec<f64> {
        (0..d * d)
            .map(|k| v[0] * face.kqk[0][k] + v[1] * face.kqk[1][k])
            .collect()
    };
    let (a, b) = (pencil(u), pencil(p));
    let norm = a.iter().chain(&b).fold(0.0_f64, |m, x| m.max(x.abs()));
    if norm == 0.0 || !norm.is_finite() {
        return Vec::new();
    }
    // The best conditioned of a few shifts (largest |det| relative to the norm).
    let shifted =
        |sigma: f64| -> Vec<f64> { a.iter().zip(&b).map(|(x, y)| x - sigma * y).collect() };
    let Some((sigma, _)) = [0.0, 0.37, -0.61, 1.7, -2.3, 4.1]
        .into_iter()
        .map(|sigma| {
            let m = shifted(sigma);
            let scale = m.iter().fold(0.0_f64, |s, x| s.max(x.abs())).max(1e-300);
            (sigma, det_dense(&m, d).abs() / scale.powi(d as i32))
        })
        .max_by(|x, y| x.1.total_cmp(&y.1))
    else {
        return Vec::new();
    };
    let m = shifted(sigma);
    let mut k = Mat::<f64>::zeros(d, d);
    for col in 0..d {
        let rhs: Vec<f64> = (0..d).map(|row| b[row * d + col]).collect();
        let Some(x) = solve_dense(&m, &rhs, d) else {
            return Vec::new();
        };
        for row in 0..d {
            k[(row, col)] = x[row];
        }
    }
    let Ok(nu) = k.eigenvalues() else {
        return Vec::new();
    };
    let largest = nu.iter().fold(0.0_f64, |s, z| s.max(z.re.hypot(z.im)));
    nu.iter()
        .filter(|z| z.re.hypot(z.im) > 1e-12 * largest)
        .map(|z| {
            // 1/ν = conj(ν)/|ν|².
            let n2 = z.re * z.re + z.im * z.im;
            (sigma + z.re / n2, -z.im / n2)
        })
        .filter(|(re, im)| re.is_finite() && im.is_finite())
        .collect()
}

/// The discriminant `b² − 4ac` of `a x² + b x + c`, or `None` when there is no real
/// root. A tangent (double root) computes as a tiny negative number about as often as a
/// tiny positive one: within round-off of its terms it counts as zero (every root is
/// checked against the constraint afterwards).
fn discriminant(a: f64, b: f64, c: f64) -> Option<f64> {
    let disc = b * b - 4.0 * a * c;
    let size = b * b + (4.0 * a * c).abs();
    if disc >= 0.0 {
        Some(disc)
    } else if disc >= -1e-12 * size {
        Some(0.0)
    } else {
        None
    }
}
