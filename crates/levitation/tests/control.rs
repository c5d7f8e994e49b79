//! Open-loop analysis and LQR for the example configuration.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "tests: failures should panic; index loops mirror the tensor notation"
)]

use ambkit_levitation::{
    CurrentWeighting, LinearModel, LqrWeights, Suspension, design_lqr, open_loop_analysis,
};

/// Open loop unstable (the paper's model), fully controllable (rank 12); the
/// LQR closed loop is stable (every eigenvalue with Re < 0).
#[test]
fn lqr_closed_loop_stable() {
    let s = Suspension::lgmss_example(0.10).unwrap();
    for yaw in [0.0, 0.5] {
        let m = LinearModel::new(&s, yaw, &CurrentWeighting::MinimumNorm).unwrap();
        let ol = open_loop_analysis(&m, s.core().length()).unwrap();
        println!(
            "open loop: {:?}\nunstable axes {:?}",
            ol.modes, ol.unstable_axes
        );
        assert_eq!(ol.modes.len(), 12);
        assert!(!ol.unstable_axes.is_empty());
        assert_eq!(ol.controllability_rank, 12);
        let d = design_lqr(&m, &LqrWeights::bryson(30.0)).unwrap();
        println!("closed loop: {:?}", d.closed_loop);
        assert!(d.stable);
        assert!(d.closed_loop.iter().all(|c| c.0 < 0.0));
        assert_eq!(d.gain.len(), 8);
    }
}

/// Bad LQR weights are clear errors.
#[test]
fn lqr_bad_weights() {
    let s = Suspension::lgmss_example(0.10).unwrap();
    let m = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap();
    let mut w = LqrWeights::bryson(30.0);
    w.q.pop();
    assert!(design_lqr(&m, &w).unwrap_err().to_string().contains("12"));
    let mut w = LqrWeights::bryson(30.0);
    w.r = vec![-1.0];
    assert!(design_lqr(&m, &w).is_err());
}

/// Issue 11, item 2: the paper's open loop has undamped x and y oscillations
/// and a yaw double integrator: "marginal" (tolerance 1000 eps |A|), not
/// "stable" at yaw 0 nor "unstable" at yaw 30 deg (where rounding splits the
/// double zero into +-4.6e-7); roll, pitch and z are unstable, the LQR loop
/// stable.
#[test]
fn issue_11_marginal_axes_are_marginal_at_every_yaw() {
    use ambkit_lti::stability::Stability;
    let s = Suspension::lgmss_example(0.10).unwrap();
    for yaw in [0.0, 30f64.to_radians()] {
        let m = LinearModel::new(&s, yaw, &CurrentWeighting::MinimumNorm).unwrap();
        let ol = open_loop_analysis(&m, s.core().length()).unwrap();
        assert_eq!(ol.stability, Stability::Unstable);
        for mode in &ol.modes {
            let expected = if mode.re.abs() < 1.0 {
                Stability::Marginal
            } else if mode.re > 0.0 {
                Stability::Unstable
            } else {
                Stability::Stable
            };
            assert_eq!(mode.stability, expected, "yaw {yaw}: {mode:?}");
            assert_eq!(mode.unstable, expected == Stability::Unstable);
        }
        let marginal = ol
            .modes
            .iter()
            .filter(|m| m.stability == Stability::Marginal)
            .count();
        assert_eq!(marginal, 6, "x, y and yaw pairs: {:?}", ol.modes);
        assert_eq!(ol.unstable_axes.len(), 3, "{:?}", ol.unstable_axes);
        let d = design_lqr(&m, &LqrWeights::bryson(30.0)).unwrap();
        assert_eq!(d.stability, Stability::Stable);
    }
}
