//! Small dense kernels (row-major) for the capacity solvers.

/// Solves the dense square system `a x = b` (row-major, n × n) by Gaussian elimination
/// with partial pivoting; `None` if (numerically) singular.
pub(super) fn solve_dense(a: &[f64], b: &[f64], n: usize) -> Option<Vec<f64>> {
    solve_dense_columns(a, b, n, 1)
}

/// Solves `a X = B` for the `cols` right-hand sides of `b` (row-major, n × cols) in one
/// elimination, the same arithmetic column by column as [`solve_dense`]: `O(n^3 + n^2
/// cols)` instead of a factorization per column.
pub(super) fn solve_dense_columns(a: &[f64], b: &[f64], n: usize, cols: usize) -> Option<Vec<f64>> {
    if n >= BLOCKED_FROM {
        return solve_blocked(a, b, n, cols);
    }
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
            for j in 0..cols {
                x.swap(c * cols + j, p * cols + j);
            }
        }
        let piv = m[c * n + c];
        for i in c + 1..n {
            let f = m[i * n + c] / piv;
            if f != 0.0 {
                for j in c..n {
                    m[i * n + j] -= f * m[c * n + j];
                }
                for j in 0..cols {
                    x[i * cols + j] -= f * x[c * cols + j];
                }
            }
        }
    }
    for c in (0..n).rev() {
        for j in 0..cols {
            let mut s = x[c * cols + j];
            for k in c + 1..n {
                s -= m[c * n + k] * x[k * cols + j];
            }
            x[c * cols + j] = s / m[c * n + c];
        }
    }
    Some(x)
}

/// The order from which [`solve_dense_columns`] uses faer's blocked LU (the same
/// partial pivoting and singularity test; the plain loops are faster for the small
/// systems of the solvers' inner loops, the blocked one for a large network's setup).
const BLOCKED_FROM: usize = 128;

/// [`solve_dense_columns`] by faer's partially pivoted LU.
fn solve_blocked(a: &[f64], b: &[f64], n: usize, cols: usize) -> Option<Vec<f64>> {
    use faer::linalg::solvers::{PartialPivLu, Solve};
    let scale = a.iter().fold(0.0_f64, |s, v| s.max(v.abs())).max(1e-300);
    let m = faer::Mat::from_fn(n, n, |i, j| a[i * n + j]);
    let lu = PartialPivLu::new(m.as_ref());
    if (0..n).any(|i| lu.U()[(i, i)].abs() <= 1e-12 * scale || !lu.U()[(i, i)].is_finite()) {
        return None;
    }
    let rhs = faer::Mat::from_fn(n, cols, |i, j| b[i * cols + j]);
    let x = lu.solve(&rhs);
    Some((0..n * cols).map(|k| x[(k / cols, k % cols)]).collect())
}

/// Determinant of the dense square `a` (row-major, n × n), by elimination.
pub(super) fn det_dense(a: &[f64], n: usize) -> f64 {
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
pub(super) fn negative_definite(a: &[f64], n: usize) -> bool {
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

/// Minimizes the convex `f` from `x0` with initial step `h`: bracketing by doubling, then
/// golden section to a relative width of `1e-11`. Returns the minimizer and value.
pub(super) fn golden_min(f: &dyn Fn(f64) -> f64, x0: f64, h: f64) -> (f64, f64) {
    let f0 = f(x0);
    let (fp, fm) = (f(x0 + h), f(x0 - h));
    let (a, c);
    if fp >= f0 && fm >= f0 {
        a = x0 - h;
        c = x0 + h;
    } else {
        let dir = if fp < fm { 1.0 } else { -1.0 };
        let (mut prev, mut cur, mut fcur) = (x0, x0 + dir * h, fp.min(fm));
        let mut step = h;
        let mut next = cur;
        for _ in 0..80 {
            step *= 2.0;
            next = cur + dir * step;
            let fnext = f(next);
            if fnext >= fcur {
                break;
            }
            prev = cur;
            cur = next;
            fcur = fnext;
        }
        a = prev.min(next);
        c = prev.max(next);
    }
    golden_section(f, a, c, &|x| 1e-11 * (x.abs() + h))
}

/// Minimizes `f` on `[a, c]` by golden section (unimodal there), to a relative width of
/// `1e-13`. Returns the minimizer and value.
pub(super) fn golden_on(f: &dyn Fn(f64) -> f64, a: f64, c: f64) -> (f64, f64) {
    golden_section(f, a.min(c), a.max(c), &|x| 1e-13 * (1.0 + x.abs()))
}

/// Golden-section minimization of `f` on `[a, c]` (`a <= c`, unimodal there) until the
/// bracket is at most `width(x)` wide at the current point `x`; the minimizer and value.
fn golden_section(
    f: &dyn Fn(f64) -> f64,
    mut a: f64,
    mut c: f64,
    width: &dyn Fn(f64) -> f64,
) -> (f64, f64) {
    let g = (5.0_f64.sqrt() - 1.0) / 2.0;
    let mut x1 = c - g * (c - a);
    let mut x2 = a + g * (c - a);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..200 {
        if (c - a) <= width(x1) {
            break;
        }
        if f1 <= f2 {
            c = x2;
            x2 = x1;
            f2 = f1;
            x1 = c - g * (c - a);
            f1 = f(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (c - a);
            f2 = f(x2);
        }
    }
    if f1 <= f2 { (x1, f1) } else { (x2, f2) }
}
