//! The filament loop against independent closed forms: the on-axis field, the
//! far-field dipole limit and the Biot-Savart line integral evaluated by
//! adaptive quadrature (relative 1e-10 at random points).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    clippy::manual_range_contains,
    reason = "tests: failures should panic; index loops mirror the tensor notation"
)]

use ambkit_levitation::{CircularLoop, MU_0};
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// On the axis `B_z = mu0 I a^2 / (2 (a^2 + z^2)^{3/2})`, `B_x = B_y = 0`;
/// relative 1e-14, also 1e-9 radii off the axis (series branch) and far away.
#[test]
fn on_axis_field_equals_closed_form_to_1e14() {
    let (a, i) = (0.05, 7.0);
    let l = CircularLoop::new(a).unwrap();
    for &z in &[0.0, 1e-6, 0.01, -0.03, 0.05, 0.2, -1.0, 50.0, 1e4] {
        let want = MU_0 * i * a * a / (2.0 * (a * a + z * z).powf(1.5));
        for off in [0.0, 1e-9 * a] {
            let b = l.field([off, 0.0, z], i).unwrap();
            assert!(
                (b[2] - want).abs() <= 1e-14 * want,
                "z {z}: {} vs {want}",
                b[2]
            );
            assert!(b[0].abs() <= 1e-8 * want && b[1] == 0.0, "{b:?}");
        }
    }
}

/// Far away the loop is a dipole `m = I pi a^2 e_z`:
/// `B = mu0/(4 pi r^3) (3 (m.r) r / r^2 - m)`. The next multipole term is
/// O((a/r)^2), so the relative deviation at r = 1e4 a must be below 1e-7 and
/// shrink 100-fold when r grows 10-fold.
#[test]
fn far_field_tends_to_dipole_limit() {
    let (a, i) = (0.05, 3.0);
    let l = CircularLoop::new(a).unwrap();
    let m = i * core::f64::consts::PI * a * a;
    for dir in [
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.0],
        [0.3, -0.5, 0.7],
        [-0.6, 0.2, -0.1],
    ] {
        let n = norm(dir);
        let u = dir.map(|c| c / n);
        let mut errs = Vec::new();
        for &r in &[1e3 * a, 1e4 * a] {
            let p = u.map(|c| c * r);
            let k = MU_0 / (4.0 * core::f64::consts::PI * r * r * r);
            let want =
                [0, 1, 2].map(|j| k * (3.0 * m * u[2] * u[j] - if j == 2 { m } else { 0.0 }));
            let b = l.field(p, i).unwrap();
            let d = [0, 1, 2].map(|j| b[j] - want[j]);
            errs.push(norm(d) / norm(want));
        }
        assert!(errs[1] < 1e-7, "{dir:?}: {errs:?}");
        let ratio = errs[0] / errs[1];
        assert!(
            (60.0..160.0).contains(&ratio),
            "{dir:?}: {errs:?} ratio {ratio}"
        );
    }
}

/// Biot-Savart line integral `B = mu0 I/(4 pi) int dl x (r - r') / |r - r'|^3`
/// by adaptive Gauss-Legendre (10-point panels, bisection until two levels
/// agree to 1e-15 of the running scale).
fn biot_savart(a: f64, i: f64, p: [f64; 3]) -> [f64; 3] {
    const X: [f64; 5] = [
        0.148_874_338_981_631_2,
        0.433_395_394_129_247_2,
        0.679_409_568_299_024_4,
        0.865_063_366_688_984_5,
        0.973_906_528_517_171_7,
    ];
    const W: [f64; 5] = [
        0.295_524_224_714_752_9,
        0.269_266_719_309_996_4,
        0.219_086_362_515_982,
        0.149_451_349_150_580_6,
        0.066_671_344_308_688_1,
    ];
    let f = |t: f64| {
        let (s, c) = t.sin_cos();
        let dl = [-a * s, a * c, 0.0];
        let r = [p[0] - a * c, p[1] - a * s, p[2]];
        let d = norm(r);
        let k = 1.0 / (d * d * d);
        [
            (dl[1] * r[2] - dl[2] * r[1]) * k,
            (dl[2] * r[0] - dl[0] * r[2]) * k,
            (dl[0] * r[1] - dl[1] * r[0]) * k,
        ]
    };
    let panel = |lo: f64, hi: f64| {
        let (m, h) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        let mut acc = [0.0; 3];
        for (x, w) in X.iter().zip(W) {
            for t in [m - h * x, m + h * x] {
                let v = f(t);
                for j in 0..3 {
                    acc[j] += w * h * v[j];
                }
            }
        }
        acc
    };
    fn rec(
        panel: &dyn Fn(f64, f64) -> [f64; 3],
        lo: f64,
        hi: f64,
        whole: [f64; 3],
        scale: f64,
        depth: u32,
    ) -> [f64; 3] {
        let mid = 0.5 * (lo + hi);
        let (l, r) = (panel(lo, mid), panel(mid, hi));
        let sum = [l[0] + r[0], l[1] + r[1], l[2] + r[2]];
        let diff = norm([sum[0] - whole[0], sum[1] - whole[1], sum[2] - whole[2]]);
        if diff <= 1e-15 * scale || depth > 40 {
            return sum;
        }
        let a = rec(panel, lo, mid, l, scale, depth + 1);
        let b = rec(panel, mid, hi, r, scale, depth + 1);
        [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
    }
    let tau = core::f64::consts::TAU;
    // scale from a coarse uniform estimate
    let mut coarse = [0.0; 3];
    for k in 0..64 {
        let v = panel(tau * k as f64 / 64.0, tau * (k + 1) as f64 / 64.0);
        for j in 0..3 {
            coarse[j] += v[j];
        }
    }
    let scale = norm(coarse).max(1e-300);
    let mut acc = [0.0; 3];
    for k in 0..8 {
        let (lo, hi) = (tau * k as f64 / 8.0, tau * (k + 1) as f64 / 8.0);
        let v = rec(&panel, lo, hi, panel(lo, hi), scale, 0);
        for j in 0..3 {
            acc[j] += v[j];
        }
    }
    acc.map(|c| c * MU_0 * i / (4.0 * core::f64::consts::PI))
}

/// 400 random points in |x|, |y|, |z| < 3a (seed 6), at least 0.01 a from the
/// wire: relative 1e-10 in |B|.
#[test]
fn field_equals_biot_savart_adaptive_quadrature_at_random_points_to_1e10() {
    let (a, i) = (0.05, 100.0);
    let l = CircularLoop::new(a).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(6);
    let mut worst = 0.0f64;
    let mut n = 0;
    while n < 400 {
        // mix of scales: the cube, near the axis, near the wire
        let p = match n % 4 {
            0 | 1 => [0, 1, 2].map(|_| rng.random_range(-3.0 * a..3.0 * a)),
            2 => [
                rng.random_range(-1e-3 * a..1e-3 * a),
                rng.random_range(-1e-3 * a..1e-3 * a),
                rng.random_range(-2.0 * a..2.0 * a),
            ],
            _ => {
                let t: f64 = rng.random_range(0.0..core::f64::consts::TAU);
                let d: f64 = rng.random_range(0.01 * a..0.2 * a);
                let s: f64 = rng.random_range(0.0..core::f64::consts::TAU);
                let rho = a + d * s.cos();
                [rho * t.cos(), rho * t.sin(), d * s.sin()]
            }
        };
        let rho = p[0].hypot(p[1]);
        if (rho - a).hypot(p[2]) < 0.01 * a {
            continue;
        }
        let b = l.field(p, i).unwrap();
        let want = biot_savart(a, i, p);
        let e = norm([b[0] - want[0], b[1] - want[1], b[2] - want[2]]) / norm(want);
        worst = worst.max(e);
        assert!(e < 1e-10, "point {p:?}: {b:?} vs {want:?} rel {e:e}");
        n += 1;
    }
    assert!(worst < 1e-10, "{worst:e}");
}

/// Right at the wire (1e-9 radii away) the field is finite, huge and still
/// matches the 2D limit `mu0 I / (2 pi d)` to 1e-6; at the wire it is an error.
#[test]
fn near_the_wire_finite_and_on_the_wire_an_error() {
    let (a, i) = (0.05, 1.0);
    let l = CircularLoop::new(a).unwrap();
    let d = 1e-9 * a;
    let b = l.field([a + d, 0.0, 0.0], i).unwrap();
    let want = MU_0 * i / (2.0 * core::f64::consts::PI * d);
    assert!((norm(b) - want).abs() < 1e-6 * want, "{b:?} vs {want}");
    assert!(l.field([a, 0.0, 0.0], i).is_err());
    assert!(l.expansion([0.0, a, 0.0], i).is_err());
}
