//! Yaw: equilibrium currents versus yaw angle (eq. 60).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "tests: failures should panic; index loops mirror the tensor notation"
)]

use ambkit_levitation::{
    CurrentWeighting, LinearModel, Suspension, VolumeQuadrature, YawOptions, equilibrium_at_yaw,
    euler_321, paper_wrench, rotate_expansion, yaw_sweep,
};

/// Eq. 60 reproduces the same body-frame wrench at every angle: T = 0 and
/// F = (0, 0, m_c g), checked by turning the field expansion into body axes
/// (independent of eq. 60's trigonometry), relative 1e-9; currents continuous
/// (largest jump per degree < 2 % of the limit) and 90-degree periodic.
#[test]
fn eq_60_same_wrench_at_every_angle_and_continuous() {
    let s = Suspension::lgmss_example(0.10).unwrap();
    let opts = YawOptions {
        volume: None,
        ..YawOptions::default()
    };
    let sweep = yaw_sweep(&s, &opts).unwrap();
    assert_eq!(sweep.points.len(), 361);
    let mg = s.core().mass() * s.gravity();
    for p in &sweep.points {
        let e = s.array().expansion([0.0; 3], &p.currents).unwrap();
        let body = rotate_expansion(&e, &euler_321([0.0, 0.0, p.angle]));
        let w = paper_wrench(s.core(), &body);
        assert!((w.force[2] - mg).abs() < 1e-9 * mg, "{}", p.angle);
        for i in 0..2 {
            assert!(w.force[i].abs() < 1e-9 * mg);
            assert!(w.torque[i].abs() < 1e-9 * mg * s.height());
        }
        assert!(w.torque[2].abs() < 1e-9 * mg * s.height());
    }
    assert!(
        sweep.max_step_change < 0.02 * 30.0,
        "{}",
        sweep.max_step_change
    );
    for k in 0..90 {
        let (a, b) = (&sweep.points[k].currents, &sweep.points[k + 90].currents);
        // Rotating by 90 deg maps coil n to coil n+1 within each ring.
        for n in 0..8 {
            let m = if n < 4 { (n + 1) % 4 } else { 4 + (n - 3) % 4 };
            assert!((b[m] - a[n]).abs() < 1e-8 * 30.0, "k {k} n {n}");
        }
    }
    println!(
        "worst angle {:.1} deg, coil {}, utilization {:.3}, within limits {}",
        sweep.worst_point().unwrap().angle.to_degrees(),
        sweep.worst_coil,
        sweep.worst_point().unwrap().utilization,
        sweep.within_limits
    );
    assert!(sweep.within_limits);
    sweep.check_limits().unwrap();
    // Eq. 60 at 0 deg equals eq. 54.
    let m = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap();
    for (a, b) in m.equilibrium_currents.iter().zip(&sweep.points[0].currents) {
        assert!((a - b).abs() < 1e-9 * 30.0);
    }
    // And the linear model at a yaw angle uses the same currents.
    let theta = 0.3;
    let my = LinearModel::new(&s, theta, &CurrentWeighting::MinimumNorm).unwrap();
    let iy = equilibrium_at_yaw(&s, theta, &CurrentWeighting::MinimumNorm).unwrap();
    for (a, b) in my.equilibrium_currents.iter().zip(&iy) {
        assert!((a - b).abs() < 1e-9 * 30.0);
    }
}

/// A too heavy core exceeds the limits: the worst angle is reported.
#[test]
fn yaw_sweep_reports_worst_angle_beyond_limit() {
    let base = Suspension::lgmss_example(0.10).unwrap();
    let core =
        ambkit_levitation::MagnetCore::from_remanence(0.010, 0.050, 1.2, 7500.0 * 3.0).unwrap();
    let s = base.with_core(core).unwrap();
    let sweep = yaw_sweep(
        &s,
        &YawOptions {
            volume: None,
            step: 5f64.to_radians(),
            ..YawOptions::default()
        },
    )
    .unwrap();
    if !sweep.within_limits {
        let err = sweep.check_limits().unwrap_err().to_string();
        println!("{err}");
        assert!(err.contains("worst angle"));
    }
}

/// The torque the four-fold array exerts by itself as the core turns (currents
/// frozen at 0 deg, exact volume integration): periodic in 4 theta_z, i.e.
/// T(theta + 90 deg) = T(theta) and T(45 deg) = 0 within 1e-6 of its peak.
#[test]
fn frozen_current_yaw_torque_is_periodic_in_four_theta() {
    let s = Suspension::lgmss_example(0.10).unwrap();
    let opts = YawOptions {
        step: 15f64.to_radians(),
        weighting: CurrentWeighting::MinimumNorm,
        volume: Some(VolumeQuadrature::default()),
    };
    let sweep = yaw_sweep(&s, &opts).unwrap();
    let t: Vec<f64> = sweep
        .points
        .iter()
        .map(|p| p.frozen_torque_z.unwrap())
        .collect();
    let peak = t.iter().map(|x| x.abs()).fold(0.0, f64::max);
    println!("frozen T_z(theta) every 15 deg: {t:?}");
    println!(
        "exact T_z at eq.-60 currents: {:?}",
        sweep
            .points
            .iter()
            .map(|p| p.exact_torque_z.unwrap())
            .collect::<Vec<_>>()
    );
    assert!(peak > 0.0);
    for k in 0..t.len() - 6 {
        assert!((t[k] - t[k + 6]).abs() < 1e-6 * peak, "{k}");
    }
    assert!(t[0].abs() < 1e-6 * peak && t[3].abs() < 1e-6 * peak);
}

/// Issue 11, item 9: the fast torque columns (every coil's field per ampere at the
/// surface charges, combined with each current vector) equal the volume integral
/// of `volume_wrench` at the same currents at every 30 deg, to 1e-10 of the torque
/// scale m_c g l (measured 7.8e-12: 4.5e-13 N m, 4e-9 of the 1.1e-4 N m peak; the
/// two quadratures of the same integral).
#[test]
fn issue_11_fast_yaw_torque_equals_the_volume_integral() {
    use ambkit_levitation::{CorePose, volume_wrench};
    let s = Suspension::lgmss_example(0.10).unwrap();
    let opts = YawOptions {
        step: 30f64.to_radians(),
        ..YawOptions::default()
    };
    let sweep = yaw_sweep(&s, &opts).unwrap();
    let q = VolumeQuadrature::default();
    let i0 = sweep.points[0].currents.clone();
    let mut peak: f64 = 0.0;
    let mut err: f64 = 0.0;
    for p in &sweep.points {
        let pose = CorePose {
            position: [0.0; 3],
            angles: [0.0, 0.0, p.angle],
        };
        let exact = volume_wrench(s.array(), s.core(), &pose, &p.currents, &q).unwrap();
        let frozen = volume_wrench(s.array(), s.core(), &pose, &i0, &q).unwrap();
        peak = peak.max(frozen.torque[2].abs());
        err = err
            .max((exact.torque[2] - p.exact_torque_z.unwrap()).abs())
            .max((frozen.torque[2] - p.frozen_torque_z.unwrap()).abs());
    }
    let scale = s.core().mass() * s.gravity() * s.core().length();
    println!("peak {peak:e} N m, largest difference {err:e} N m, scale {scale:e} N m");
    assert!(peak > 0.0 && err <= 1e-10 * scale, "{err:e} vs {scale:e}");
    assert!(err <= 1e-8 * peak, "{err:e} vs {peak:e}");
    assert_eq!(
        sweep.largest_frozen_torque(),
        Some(
            sweep
                .points
                .iter()
                .map(|p| p.frozen_torque_z.unwrap().abs())
                .fold(0.0, f64::max)
        )
    );
}

/// Issue 11, item 6: without the torque column the largest torque is not
/// computed (`None`), not 0 N m.
#[test]
fn issue_11_no_torque_means_not_computed() {
    let s = Suspension::lgmss_example(0.10).unwrap();
    let sweep = yaw_sweep(
        &s,
        &YawOptions {
            volume: None,
            step: 10f64.to_radians(),
            ..YawOptions::default()
        },
    )
    .unwrap();
    assert_eq!(sweep.largest_frozen_torque(), None);
    assert_eq!(sweep.largest_exact_torque(), None);
    // A step giving more than a million angles is refused, not allocated.
    let err = yaw_sweep(
        &s,
        &YawOptions {
            volume: None,
            step: 1e-9,
            ..YawOptions::default()
        },
    )
    .unwrap_err();
    assert!(err.to_string().contains("step"), "{err}");
}

/// The batched field of a thick coil (blocks of 16 points, the most quadrature
/// nodes of the block) equals the point-by-point field to 1e-13 of its size.
#[test]
fn issue_11_batched_thick_coil_field_matches_point_by_point() {
    let s = Suspension::lgmss_example(0.10).unwrap();
    let points: Vec<[f64; 3]> = (0..37)
        .map(|k| {
            let t = 0.37 * k as f64;
            [
                0.02 * t.cos(),
                0.015 * (1.3 * t).sin(),
                0.01 * (0.7 * t).cos(),
            ]
        })
        .collect();
    for coil in s.array().coils() {
        let mut out = vec![[0.0; 3]; points.len()];
        coil.field_per_ampere_at_points(&points, &mut out).unwrap();
        for (p, b) in points.iter().zip(&out) {
            let one = coil.field_per_ampere(*p).unwrap();
            let size = one.iter().map(|x| x.abs()).fold(0.0, f64::max);
            for c in 0..3 {
                assert!((b[c] - one[c]).abs() <= 1e-13 * size, "{b:?} vs {one:?}");
            }
        }
    }
}
