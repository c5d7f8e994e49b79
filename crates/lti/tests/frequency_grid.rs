//! The adaptive frequency grid resolves resonant peaks: the sampled peak of a
//! second-order resonance `w_n^2 / (s^2 + 2 zeta w_n s + w_n^2)` is within 0.05 dB
//! of the true peak `1 / (2 zeta sqrt(1 - zeta^2))` for zeta = 1e-3 .. 0.1, on any
//! base grid, where the plain log grid misses it by up to tens of dB.

use ambkit_lti::bode::logspace;
use ambkit_lti::freqresp::{frequency_grid, refine_grid};
use num_complex::Complex64;
use proptest::prelude::*;

fn poles(wn: f64, zeta: f64) -> [Complex64; 2] {
    let p = Complex64::new(-zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
    [p, p.conj()]
}

/// `|H(j w)|` of the resonance, in closed form.
fn magnitude(wn: f64, zeta: f64, w: f64) -> f64 {
    wn * wn / Complex64::new(wn * wn - w * w, 2.0 * zeta * wn * w).norm()
}

/// The sampled peak's shortfall below the true peak, dB (>= 0).
fn shortfall_db(grid: &[f64], wn: f64, zeta: f64) -> f64 {
    let truth = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
    let sampled = grid
        .iter()
        .map(|&w| magnitude(wn, zeta, w))
        .fold(0.0, f64::max);
    20.0 * (truth / sampled).log10()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Tolerance 0.05 dB (the construction gives about 0.011 dB).
    #[test]
    fn sampled_peak_is_within_0_05_db_of_the_true_peak(
        log_zeta in -3.0f64..-1.0,
        log_wn in 0.5f64..3.5,
        points in 10usize..800,
    ) {
        let (zeta, wn) = (10f64.powf(log_zeta), 10f64.powf(log_wn));
        let grid = frequency_grid(1.0, 1e4, points, &poles(wn, zeta)).unwrap();
        let error = shortfall_db(&grid, wn, zeta);
        prop_assert!((0.0..0.05).contains(&(error + 1e-12)), "zeta {zeta}, wn {wn}: {error} dB");
        prop_assert!(grid.windows(2).all(|w| w[0] < w[1]));
    }

    /// The same on a linear base grid (speed sweeps).
    #[test]
    fn linear_base_grids_are_refined_too(
        log_zeta in -3.0f64..-1.0,
        wn in 50.0f64..950.0,
        points in 5usize..200,
    ) {
        let zeta = 10f64.powf(log_zeta);
        let base: Vec<f64> = (0..points).map(|k| 1000.0 * k as f64 / (points - 1) as f64).collect();
        let grid = refine_grid(&base, &poles(wn, zeta));
        let error = shortfall_db(&grid, wn, zeta);
        prop_assert!(error < 0.05, "zeta {zeta}, wn {wn}: {error} dB");
    }
}

/// Before and after on the plain 400-point grid over four decades: a 1 % damped
/// mode at 50 Hz (examples/lti/modes.toml) is about 2 dB low without refinement.
#[test]
fn the_plain_log_grid_under_resolves_light_damping() {
    let (wn, zeta) = (2.0 * std::f64::consts::PI * 50.0, 0.01);
    let plain = logspace(
        2.0 * std::f64::consts::PI,
        2.0 * std::f64::consts::PI * 1e4,
        400,
    )
    .unwrap();
    let before = shortfall_db(&plain, wn, zeta);
    let refined = refine_grid(&plain, &poles(wn, zeta));
    let after = shortfall_db(&refined, wn, zeta);
    println!("50 Hz, zeta 0.01: {before:.3} dB low on the log grid, {after:.4} dB refined");
    assert!(before > 0.5, "{before}");
    assert!(after < 0.02, "{after}");
    assert!(refined.len() - plain.len() <= 31);
}

/// The worst case over a dense scan of zeta = 1e-3 .. 0.1 and w_n over three decades
/// on the default 400-point grid: the plain grid misses by tens of dB, the refined
/// one stays below 0.02 dB.
#[test]
fn worst_case_over_a_scan_of_damping_and_frequency() {
    let plain = logspace(1.0, 1e4, 400).unwrap();
    let (mut before, mut after) = (0.0_f64, 0.0_f64);
    for i in 0..=20 {
        let zeta = 10f64.powf(-3.0 + 2.0 * f64::from(i) / 20.0);
        for j in 0..=60 {
            let wn = 10f64.powf(0.5 + 3.0 * f64::from(j) / 60.0);
            before = before.max(shortfall_db(&plain, wn, zeta));
            after = after.max(shortfall_db(
                &refine_grid(&plain, &poles(wn, zeta)),
                wn,
                zeta,
            ));
        }
    }
    println!("worst peak shortfall: {before:.2} dB plain, {after:.4} dB refined");
    assert!(before > 10.0 && after < 0.02, "{before} {after}");
}
