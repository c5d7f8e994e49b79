//! The eight-coil LGMSS array (issue 6, item 8), superposition through the
//! array API, and the core's geometry including c_z (eq. 14).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    clippy::manual_range_contains,
    reason = "tests: failures should panic; index loops mirror the tensor notation"
)]

use ambkit_levitation::{CoilArray, MU_0, MagnetCore, Ring};

#[test]
fn eight_coil_builder_matches_the_documented_configuration() {
    let h = 0.10;
    let a = CoilArray::lgmss_eight_coil(h).unwrap();
    assert_eq!(a.len(), 8);
    let names: Vec<&str> = a.coils().iter().map(|c| c.name()).collect();
    assert_eq!(
        names,
        [
            "inner 0 deg",
            "inner 90 deg",
            "inner 180 deg",
            "inner 270 deg",
            "outer 45 deg",
            "outer 135 deg",
            "outer 225 deg",
            "outer 315 deg"
        ]
    );
    for (n, c) in a.coils().iter().enumerate() {
        let (r, deg) = if n < 4 {
            (0.10, 90.0 * n as f64)
        } else {
            (0.25, 45.0 + 90.0 * (n - 4) as f64)
        };
        let t = f64::to_radians(deg);
        let p = c.pose().centre();
        assert!((p[0] - r * t.cos()).abs() < 1e-15 && (p[1] - r * t.sin()).abs() < 1e-15);
        // top face at z = -h: centre half a height lower
        assert!((p[2] + h + 0.035).abs() < 1e-15);
        assert_eq!(c.pose().axis(), [0.0, 0.0, 1.0]);
        assert_eq!(c.turns(), 2000);
        assert_eq!(c.current_limit(), 30.0);
    }
    assert_eq!(a.current_limits(), vec![30.0; 8]);
}

/// Total expansion for a current vector = sum of per-ampere expansions; and
/// symmetry of the array: inner coil 0 deg gives B_y = 0 on the x-z plane,
/// and B_z at the core centroid is the same for all four inner coils.
#[test]
fn array_superposition_and_symmetry() {
    let a = CoilArray::lgmss_eight_coil(0.1).unwrap();
    let p = [0.003, -0.002, 0.001];
    let i = [1.0, -2.0, 3.0, 0.5, 4.0, -1.0, 2.5, 0.0];
    let per = a.expansion_per_ampere(p).unwrap();
    let tot = a.expansion(p, &i).unwrap();
    let b = a.field(p, &i).unwrap();
    for c in 0..3 {
        let s: f64 = per.iter().zip(i).map(|(e, k)| e.b[c] * k).sum();
        assert!((s - tot.b[c]).abs() <= 1e-14 * s.abs().max(1e-12));
        assert!((b[c] - tot.b[c]).abs() <= 1e-14 * b[c].abs().max(1e-12));
        for j in 0..3 {
            let s: f64 = per.iter().zip(i).map(|(e, k)| e.gradient[c][j] * k).sum();
            assert!((s - tot.gradient[c][j]).abs() <= 1e-13 * s.abs().max(1e-12));
        }
    }
    let k0 = a.expansion_per_ampere([0.0; 3]).unwrap();
    for n in 1..4 {
        assert!((k0[n].b[2] - k0[0].b[2]).abs() < 1e-14 * k0[0].b[2].abs());
        assert!(
            (k0[n].gradient[2][2] - k0[0].gradient[2][2]).abs()
                < 1e-13 * k0[0].gradient[2][2].abs()
        );
    }
    assert!(k0[0].b[1].abs() < 1e-20 && k0[0].b[2] > 0.0 && k0[0].b[0] < 0.0);
    // one ring of four coils gives the planar builder with ring naming
    let d = CoilArray::lgmss_coil_design();
    let single = CoilArray::planar_rings(&d, &[Ring::equally_spaced(0.1, 4, 0.0)], -0.1).unwrap();
    assert_eq!(single.coils()[1].name(), "ring 1 at 90 deg");
    let f = single.field_at_points(&[[0.0; 3], p], &[1.0; 4], &mut [[0.0; 3]; 2]);
    assert!(f.is_ok());
}

/// Core of item 8: v = pi a^2 l, m = rho v, inertias of a solid cylinder with
/// its axis along x̄, M = B_r / mu0, and c_z = l^2/12 - a^2/4 checked against
/// a midpoint quadrature of <x^2> - <y^2> over the cylinder (400 x 400, relative 1e-5).
#[test]
fn core_geometry_and_c_z_definition() {
    let c = MagnetCore::lgmss_example();
    let (a, l) = (0.010, 0.050);
    let v = core::f64::consts::PI * a * a * l;
    assert!((c.volume() - v).abs() < 1e-18);
    assert!((c.mass() - 7500.0 * v).abs() < 1e-14);
    assert!((c.magnetization() - 1.2 / MU_0).abs() < 1e-6);
    let m = c.mass();
    let [ix, iy, iz] = c.inertia();
    assert!((ix - m * a * a / 2.0).abs() < 1e-18);
    assert!((iy - m * (3.0 * a * a + l * l) / 12.0).abs() < 1e-18 && iy == iz);
    assert!((c.c_z() - (l * l / 12.0 - a * a / 4.0)).abs() < 1e-18);
    // <x^2> - <y^2> by midpoint quadrature in (x, r, phi): x along the axis.
    let n = 400;
    let mut acc = 0.0;
    let mut vol = 0.0;
    for ix in 0..n {
        let x = -l / 2.0 + l * (ix as f64 + 0.5) / n as f64;
        for ir in 0..n {
            // Gauss-free: exact in phi (<y^2> over phi = r^2 / 2), midpoint in r
            let r = a * (ir as f64 + 0.5) / n as f64;
            let w = r; // area element r dr dphi, phi integrated
            acc += w * (x * x - r * r / 2.0);
            vol += w;
        }
    }
    let cz = acc / vol;
    assert!(
        (cz - c.c_z()).abs() < 1e-5 * c.c_z().abs(),
        "{cz} vs {}",
        c.c_z()
    );
}
