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
