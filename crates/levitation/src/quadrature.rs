//! Gauss-Legendre nodes and weights, and the node-count rule for thick coils.

/// Gauss-Legendre nodes and weights on `[-1, 1]` for `n >= 1` points, by Newton
/// iteration on the Legendre recurrence (error ~1e-16). O(n^2).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let n = n.max(1);
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    let nf = n as f64;
    for i in 0..n.div_ceil(2) {
        let mut t = (core::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (p, d) = legendre(n, t);
            dp = d;
            let dt = p / d;
            t -= dt;
            if dt.abs() <= 1e-16 {
                break;
            }
        }
        let (_, d) = legendre(n, t);
        if d != 0.0 {
            dp = d;
        }
        let wi = 2.0 / ((1.0 - t * t) * dp * dp);
        x[i] = -t;
        x[n - 1 - i] = t;
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    if n % 2 == 1 {
        x[n / 2] = 0.0;
    }
    (x, w)
}

/// Rules kept by [`cached_gauss_legendre`]: 1 to this many points.
const CACHED_RULES: usize = crate::coil::MAX_QUADRATURE_NODES;

/// The Gauss-Legendre rule of [`gauss_legendre`] for `n` points, computed once
/// per process and kept (`n` in `1..=64`, the thick-coil node counts); `None`
/// for other `n`. The winding quadrature asks for a rule at every field
/// evaluation, where recomputing it took as long as the field itself.
pub(crate) fn cached_gauss_legendre(n: usize) -> Option<&'static (Vec<f64>, Vec<f64>)> {
    static RULES: [std::sync::OnceLock<(Vec<f64>, Vec<f64>)>; CACHED_RULES] =
        [const { std::sync::OnceLock::new() }; CACHED_RULES];
    let slot = RULES.get(n.checked_sub(1)?)?;
    Some(slot.get_or_init(|| gauss_legendre(n)))
}

/// `(P_n(t), P_n'(t))`.
fn legendre(n: usize, t: f64) -> (f64, f64) {
    let mut p0 = 1.0;
    let mut p1 = t;
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * t * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    let d = n as f64 * (t * p1 - p0) / (t * t - 1.0);
    (p1, d)
}

/// The Bernstein-ellipse parameter of the point `xi = re + i im` relative to
/// `[-1, 1]`: `rho = A + sqrt(A^2 - 1)`, `A = (|xi - 1| + |xi + 1|) / 2`.
pub(crate) fn bernstein(re: f64, im: f64) -> f64 {
    let a = 0.5 * ((re - 1.0).hypot(im) + (re + 1.0).hypot(im));
    a + (a * a - 1.0).max(0.0).sqrt()
}

/// Node count for Gauss-Legendre on an integrand analytic inside the Bernstein
/// ellipse `rho`: `n = ceil(ln(1/tol) / (2 ln rho)) + 2` (the error of an
/// n-point rule decays like `rho^(-2n)`; the `+2` covers the `1/distance`
/// growth of the filament field towards its singularity).
pub(crate) fn nodes_for(rho: f64, tol: f64) -> usize {
    if rho <= 1.0 + 1e-12 {
        return usize::MAX;
    }
    let n = ((1.0 / tol).ln() / (2.0 * rho.ln())).ceil();
    if n.is_finite() && n < 1e6 {
        n.max(1.0) as usize + 2
    } else {
        usize::MAX
    }
}
