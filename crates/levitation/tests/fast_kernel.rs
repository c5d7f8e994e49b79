//! The f64 loop kernel behind [`CircularLoop::field`] and
//! [`CircularLoop::field_at_points`] (arithmetic-geometric mean, one
//! division) against the generic kernel (Bulirsch's `cel`), which serves the
//! automatic-differentiation jets and [`Coil`]: random points near the axis,
//! next to the wire (down to 1e-11 radii), at the series/elliptic switch, in
//! the bulk and far away, for radii from 1 mm to 10 m. Tolerance: 1e-13
//! relative to |B| at the point (both are exact to a few units of rounding).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests: failures should panic"
)]

use ambkit_levitation::{CircularLoop, Coil, LevitationError, Pose, Winding};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

const TOL: f64 = 1e-13;

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The generic kernel evaluated in f64: a one-turn filament coil at the
/// identity pose (its frame change is exact).
fn generic(a: f64, p: [f64; 3], current: f64) -> [f64; 3] {
    let c = Coil::new(
        "ref",
        Winding::Filament { radius: a },
        1,
        1e3,
        Pose::identity(),
    )
    .unwrap();
    c.field(p, current).unwrap()
}

/// Fast kernel versus the generic f64 kernel and versus the value part of the
/// generic kernel on jets ([`CircularLoop::expansion`]).
fn check(a: f64, p: [f64; 3]) -> Result<(), TestCaseError> {
    let l = CircularLoop::new(a).unwrap();
    let current = 100.0;
    let fast = l.field(p, current).unwrap();
    let jets = l.expansion(p, current).unwrap().b;
    for (name, want) in [("generic f64", generic(a, p, current)), ("jets", jets)] {
        let d = [0, 1, 2].map(|i| fast[i] - want[i]);
        let rel = norm(d) / norm(want);
        prop_assert!(
            rel <= TOL,
            "a {a}, p {p:?}: fast {fast:?} vs {name} {want:?} (rel {rel:e})"
        );
    }
    Ok(())
}

/// Cylindrical coordinates to a point.
fn point(rho: f64, phi: f64, z: f64) -> [f64; 3] {
    [rho * phi.cos(), rho * phi.sin(), z]
}

fn cfg() -> Config {
    Config {
        cases: 2000,
        rng_seed: RngSeed::Fixed(13),
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(cfg())]

    /// Uniform in a cube of three radii around the loop.
    #[test]
    fn bulk_points_agree_to_1e13(
        la in -3.0f64..1.0,
        q in prop::array::uniform3(-3.0f64..3.0),
    ) {
        let a = 10f64.powf(la);
        let p = q.map(|c| c * a);
        prop_assume!(((p[0].hypot(p[1]) - a).hypot(p[2])) > 1e-6 * a);
        check(a, p)?;
    }

    /// Next to the wire: distance `a 10^-e`, e in [1, 11], any direction in
    /// the meridian plane.
    #[test]
    fn near_wire_points_agree_to_1e13(
        la in -3.0f64..1.0,
        e in 1.0f64..11.0,
        theta in 0.0f64..core::f64::consts::TAU,
        phi in 0.0f64..core::f64::consts::TAU,
    ) {
        let a = 10f64.powf(la);
        let d = a * 10f64.powf(-e);
        check(a, point(a + d * theta.cos(), phi, d * theta.sin()))?;
    }

    /// Near the axis (rho down to 1e-9 radii, both branches) at any height.
    #[test]
    fn near_axis_points_agree_to_1e13(
        la in -3.0f64..1.0,
        e in 0.3f64..9.0,
        z in -3.0f64..3.0,
        phi in 0.0f64..core::f64::consts::TAU,
    ) {
        let a = 10f64.powf(la);
        check(a, point(a * 10f64.powf(-e), phi, z * a))?;
    }

    /// Far away: distance 3 to 1e5 radii, any direction.
    #[test]
    fn far_field_points_agree_to_1e13(
        la in -3.0f64..1.0,
        e in 0.5f64..5.0,
        dir in prop::array::uniform3(-1.0f64..1.0),
    ) {
        let n = norm(dir);
        prop_assume!(n > 1e-3);
        let a = 10f64.powf(la);
        let r = a * 10f64.powf(e);
        check(a, dir.map(|c| c * r / n))?;
    }

    /// Either side of the series/elliptic switch `(2 a rho / u)^2 = 0.04`:
    /// on the sphere of radius r the switch is at rho = 0.1 u / a.
    #[test]
    fn points_at_the_branch_switch_agree_to_1e13(
        la in -3.0f64..1.0,
        r in 0.0f64..4.0,
        f in 0.9f64..1.1,
        phi in 0.0f64..core::f64::consts::TAU,
        upper in any::<bool>(),
    ) {
        let a = 10f64.powf(la);
        let r = r * a;
        let rho = (0.1 * (a * a + r * r) / a * f).min(r);
        let z = (r * r - rho * rho).max(0.0).sqrt();
        check(a, point(rho, phi, if upper { z } else { -z }))?;
    }
}

/// A point of one of the kinds above, chosen by `kind`, from three uniform
/// numbers in [0, 1): near the wire, near the axis, in the bulk, far away.
fn mixed_point(a: f64, kind: u8, q: [f64; 3]) -> [f64; 3] {
    let tau = core::f64::consts::TAU;
    match kind % 4 {
        0 => {
            let d = a * 10f64.powf(-1.0 - 10.0 * q[0]);
            point(
                a + d * (tau * q[1]).cos(),
                tau * q[2],
                d * (tau * q[1]).sin(),
            )
        }
        1 => point(
            a * 10f64.powf(-9.0 * q[0]),
            tau * q[1],
            a * (6.0 * q[2] - 3.0),
        ),
        2 => q.map(|c| a * (6.0 * c - 3.0)),
        _ => {
            let r = a * 10f64.powf(0.5 + 4.5 * q[0]);
            let ct = 2.0 * q[1] - 1.0;
            point(r * (1.0 - ct * ct).sqrt(), tau * q[2], r * ct)
        }
    }
}

proptest! {
    #![proptest_config(Config { cases: 500, ..cfg() })]

    /// The batch path (blocks of sixteen lanes that mix the series and the
    /// elliptic branch and need different numbers of AGM steps, plus a
    /// remainder) against the generic kernel point by point, 1e-13 relative
    /// to |B|.
    #[test]
    fn mixed_batches_agree_with_the_generic_kernel_to_1e13(
        la in -3.0f64..1.0,
        pts in prop::collection::vec(
            (any::<u8>(), prop::array::uniform3(0.0f64..1.0)), 19..40),
    ) {
        let a = 10f64.powf(la);
        let p: Vec<[f64; 3]> = pts.iter().map(|&(k, q)| mixed_point(a, k, q)).collect();
        let l = CircularLoop::new(a).unwrap();
        let mut out = vec![[0.0; 3]; p.len()];
        l.field_at_points(&p, 100.0, &mut out).unwrap();
        for (pi, o) in p.iter().zip(&out) {
            let want = generic(a, *pi, 100.0);
            let d = [0, 1, 2].map(|i| o[i] - want[i]);
            prop_assert!(
                norm(d) <= TOL * norm(want),
                "a {a}, p {pi:?}: batch {o:?} vs generic {want:?}"
            );
        }
    }
}

/// The batch path returns the single-point values (serial and parallel
/// sizes; to 1e-15 relative, as the sixteen lanes of a block share the number
/// of AGM steps and a lane may take one more than it needs alone) and
/// reports the first point on the wire.
#[test]
fn batch_equals_single_points_and_reports_first_wire_point() {
    let l = CircularLoop::new(0.05).unwrap();
    for n in [7, 21, 4096 + 13] {
        let pts: Vec<[f64; 3]> = (0..n)
            .map(|k| {
                let t = k as f64 * 0.618_033_988_749_895;
                let f = t.fract();
                point(0.12 * f, 7.0 * t, 0.1 * (2.0 * (3.0 * t).fract() - 1.0))
            })
            .collect();
        let mut out = vec![[0.0; 3]; n];
        l.field_at_points(&pts, 100.0, &mut out).unwrap();
        for (p, o) in pts.iter().zip(&out) {
            let one = l.field(*p, 100.0).unwrap();
            let d = [0, 1, 2].map(|i| o[i] - one[i]);
            assert!(norm(d) <= 1e-15 * norm(one), "{p:?}: {o:?} vs {one:?}");
        }
        let mut bad = pts.clone();
        bad[n - 3] = [0.05, 0.0, 0.0];
        bad[n - 1] = [0.0, 0.05, 0.0];
        match l.field_at_points(&bad, 100.0, &mut out) {
            Err(LevitationError::OnWire { point, .. }) => assert_eq!(point, [0.05, 0.0, 0.0]),
            other => panic!("{other:?}"),
        }
    }
}

/// Radii far outside the f64 kernel's range (1e-25 m to 1e25 m) are served by
/// the generic kernel: the field equals the value part of the jets (1e-14
/// relative; the f64 kernel would overflow or underflow there), the batch
/// path returns the same values, and B scales as `1/a` (1e-13 relative).
#[test]
fn extreme_radii_use_the_generic_kernel() {
    let q = [0.3, -0.2, 0.25];
    let unit = CircularLoop::new(1.0).unwrap().field(q, 1.0).unwrap();
    for a in [1e-30, 1e30] {
        let l = CircularLoop::new(a).unwrap();
        let p = q.map(|c| c * a);
        let b = l.field(p, 1.0).unwrap();
        let jets = l.expansion(p, 1.0).unwrap().b;
        let d = [0, 1, 2].map(|i| b[i] - jets[i]);
        assert!(norm(d) <= 1e-14 * norm(jets), "{a}: {b:?} vs {jets:?}");
        let mut out = vec![[0.0; 3]; 9];
        l.field_at_points(&[p; 9], 1.0, &mut out).unwrap();
        assert!(out.iter().all(|o| *o == b));
        let d = [0, 1, 2].map(|i| b[i] * a - unit[i]);
        assert!(norm(d) <= 1e-13 * norm(unit), "{a}: {b:?} vs {unit:?}");
    }
}

/// [`CoilArray::field_at_points`] evaluates blocks of sixteen points per coil
/// with the vectorized kernel for filaments and point by point for thick
/// windings: it equals the sum of the coils' single-point fields (1e-15
/// relative to the largest coil contribution at the point, the rounding of
/// the sum), on both sides of the parallel threshold and with a remainder,
/// and reports the first point on a wire.
#[test]
fn array_batch_equals_single_points_and_reports_first_wire_point() {
    use ambkit_levitation::CoilArray;
    let filament = |name: &str, a: f64, centre: [f64; 3], axis: [f64; 3]| {
        let pose = Pose::from_axis(centre, axis).unwrap();
        Coil::new(name, Winding::Filament { radius: a }, 3, 1e3, pose).unwrap()
    };
    let thick = Coil::new(
        "thick",
        Winding::Rectangular {
            inner_radius: 0.02,
            outer_radius: 0.03,
            height: 0.01,
        },
        100,
        1e3,
        Pose::from_axis([0.0, 0.0, -0.08], [0.0, 0.0, 1.0]).unwrap(),
    )
    .unwrap();
    let array = CoilArray::new(vec![
        filament("a", 0.05, [0.0; 3], [0.0, 0.0, 1.0]),
        thick,
        filament("b", 0.02, [0.06, 0.01, 0.0], [0.6, 0.0, 0.8]),
    ])
    .unwrap();
    let currents = [2.0, -1.5, 0.7];
    for n in [7, 21, 4096 + 13] {
        let pts: Vec<[f64; 3]> = (0..n)
            .map(|k| {
                let t = k as f64 * 0.618_033_988_749_895;
                let f = t.fract();
                point(0.12 * f, 7.0 * t, 0.04 * (2.0 * (3.0 * t).fract() - 1.0))
            })
            .collect();
        let mut out = vec![[0.0; 3]; n];
        array.field_at_points(&pts, &currents, &mut out).unwrap();
        for (p, o) in pts.iter().zip(&out) {
            let mut want = [0.0; 3];
            let mut scale = 0.0_f64;
            for (c, &i) in array.coils().iter().zip(&currents) {
                let b = c.field(*p, i).unwrap();
                scale = scale.max(norm(b));
                for k in 0..3 {
                    want[k] += b[k];
                }
            }
            let d = [0, 1, 2].map(|i| o[i] - want[i]);
            assert!(norm(d) <= 1e-15 * scale, "{p:?}: {o:?} vs {want:?}");
        }
        let mut bad = pts.clone();
        bad[n - 5] = [0.05, 0.0, 0.0];
        bad[n - 1] = [0.0, 0.05, 0.0];
        match array.field_at_points(&bad, &currents, &mut out) {
            Err(LevitationError::OnWire { point, .. }) => assert_eq!(point, [0.05, 0.0, 0.0]),
            other => panic!("{other:?}"),
        }
    }
}
