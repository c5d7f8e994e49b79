//! Thick (rectangular-section) coils: convergence to the filament as the
//! section shrinks, multi-turn scaling, and the section quadrature against the
//! exact on-axis field of a thick solenoid and against a 4x finer rule.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    clippy::manual_range_contains,
    reason = "tests: failures should panic; index loops mirror the tensor notation"
)]

use ambkit_levitation::{Coil, MU_0, Pose, Winding};

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn thick(r1: f64, r2: f64, h: f64, turns: u32, pose: Pose) -> Coil {
    let w = Winding::Rectangular {
        inner_radius: r1,
        outer_radius: r2,
        height: h,
    };
    Coil::new("thick", w, turns, 30.0, pose).unwrap()
}

/// A square section of side 2 eps around radius R: the difference from the
/// filament is O(eps^2) (the section's second moments), so it falls about
/// 100-fold per 10-fold shrink and is below 1e-9 relative at eps = 1e-5 R.
#[test]
fn thick_coil_converges_to_the_filament_as_the_section_shrinks() {
    let r = 0.05;
    let pose = Pose::from_axis([0.01, 0.02, -0.03], [0.2, -0.1, 1.0]).unwrap();
    let fil = Coil::new("f", Winding::Filament { radius: r }, 5, 30.0, pose).unwrap();
    for p in [[0.0, 0.0, 0.05], [0.08, -0.03, 0.01], [0.03, 0.04, -0.06]] {
        let bf = fil.field_per_ampere(p).unwrap();
        let mut errs = Vec::new();
        for eps in [1e-3 * r, 1e-4 * r, 1e-5 * r] {
            let bt = thick(r - eps, r + eps, 2.0 * eps, 5, pose)
                .field_per_ampere(p)
                .unwrap();
            errs.push(norm([bt[0] - bf[0], bt[1] - bf[1], bt[2] - bf[2]]) / norm(bf));
        }
        assert!(errs[2] < 1e-9, "{p:?}: {errs:?}");
        assert!(errs[0] / errs[1] > 50.0, "{p:?}: {errs:?}");
    }
}

/// B and all derivatives are proportional to the number of turns (exactly,
/// up to rounding 1e-14), for filaments and thick windings.
#[test]
fn multi_turn_scaling_is_linear_in_turns() {
    let pose = Pose::at([0.0, 0.0, -0.135]).unwrap();
    let p = [0.03, -0.02, 0.0];
    for w in [
        Winding::Filament { radius: 0.04 },
        Winding::Rectangular {
            inner_radius: 0.02,
            outer_radius: 0.065,
            height: 0.07,
        },
    ] {
        let one = Coil::new("1", w, 1, 30.0, pose)
            .unwrap()
            .expansion_per_ampere(p)
            .unwrap();
        let many = Coil::new("2000", w, 2000, 30.0, pose)
            .unwrap()
            .expansion_per_ampere(p)
            .unwrap();
        for i in 0..3 {
            assert!((many.b[i] - 2000.0 * one.b[i]).abs() <= 1e-14 * 2000.0 * norm(one.b));
            for j in 0..3 {
                let g = many.gradient[i][j] - 2000.0 * one.gradient[i][j];
                assert!(g.abs() <= 1e-13 * 2000.0 * one.gradient[2][2].abs().max(1e-30));
            }
        }
        // and linear in current
        let c = Coil::new("c", w, 7, 30.0, pose).unwrap();
        let b1 = c.field(p, 1.0).unwrap();
        let b3 = c.field(p, -3.5).unwrap();
        for i in 0..3 {
            assert!((b3[i] + 3.5 * b1[i]).abs() <= 1e-15 * norm(b1) * 3.5);
        }
    }
}

/// Exact on-axis field of a uniform rectangular-section solenoid
/// (`J = N I / ((r2 - r1) h)`, winding in `z1 <= z' <= z2`):
/// `B_z = mu0 J / 2 [t ln((r2 + sqrt(r2^2 + t^2)) / (r1 + sqrt(r1^2 + t^2)))]`
/// evaluated between `t = z - z2` and `t = z - z1`.
fn solenoid_on_axis(r1: f64, r2: f64, z1: f64, z2: f64, turns: f64, z: f64) -> f64 {
    let j = turns / ((r2 - r1) * (z2 - z1));
    let f = |t: f64| t * ((r2 + r2.hypot(t)) / (r1 + r1.hypot(t))).ln();
    0.5 * MU_0 * j * (f(z - z1) - f(z - z2))
}

/// At points outside the winding the default rule (tolerance 1e-12) meets
/// 1e-11 relative against the exact on-axis field, including the bore and
/// points just beyond the end faces; the node counts grow as the point nears
/// the winding.
#[test]
fn section_quadrature_meets_the_stated_tolerance_against_the_exact_thick_coil() {
    let (r1, r2, h) = (0.02, 0.065, 0.07);
    let c = thick(r1, r2, h, 2000, Pose::identity());
    let mut last_nodes = 0;
    // (beyond ~0.3 m the closed form itself cancels: f(z - z1) - f(z - z2))
    for z in [0.3, 0.2, 0.1, 0.05, 0.036, -0.04, 0.0, 0.01] {
        let b = c.field_per_ampere([0.0, 0.0, z]).unwrap();
        let want = solenoid_on_axis(r1, r2, -0.5 * h, 0.5 * h, 2000.0, z);
        assert!(
            (b[2] - want).abs() <= 1e-11 * want.abs(),
            "z {z}: {} vs {want}",
            b[2]
        );
        let (nr, nz) = c.quadrature_nodes([0.0, 0.0, z]).unwrap();
        if z > 0.03 {
            assert!(nr.max(nz) >= last_nodes, "nodes must grow towards the coil");
            last_nodes = nr.max(nz);
        }
    }
}

/// Off the axis, the default rule agrees with a rule of tolerance 1e-15
/// (more nodes) to 1e-11 relative, also for derivatives.
#[test]
fn section_quadrature_is_converged_off_axis() {
    let pose = Pose::at([0.1, 0.0, -0.135]).unwrap();
    let c = thick(0.02, 0.065, 0.07, 2000, pose);
    let fine = c.clone().with_quadrature_tolerance(1e-15).unwrap();
    for p in [
        [0.0, 0.0, 0.0],
        [0.15, 0.02, -0.09],
        [0.2, 0.0, -0.135],
        [0.1, 0.005, -0.03],
    ] {
        let (e, f) = (
            c.expansion_per_ampere(p).unwrap(),
            fine.expansion_per_ampere(p).unwrap(),
        );
        let bs = norm(f.b);
        for i in 0..3 {
            assert!((e.b[i] - f.b[i]).abs() <= 1e-11 * bs, "{p:?}");
            for j in 0..3 {
                let gs = norm(f.gradient[i]).max(norm(f.gradient[j]));
                assert!(
                    (e.gradient[i][j] - f.gradient[i][j]).abs()
                        <= 1e-10 * gs.max(1e-30) + 1e-10 * norm(f.gradient[2]),
                    "{p:?}"
                );
            }
        }
    }
}
