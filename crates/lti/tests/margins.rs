//! Gain, phase and delay margins and the sensitivity peak against hand-derived values.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use ambkit_lti::freqresp::{evaluate, point};
use ambkit_lti::margins::{margins, sensitivity};
use ambkit_lti::{StateSpace, Timebase, mat_from_rows};
use faer::Mat;
use num_complex::Complex64;

fn m(rows: &[&[f64]]) -> Mat<f64> {
    mat_from_rows(&rows.iter().map(|r| r.to_vec()).collect::<Vec<_>>()).unwrap()
}

fn rel(got: f64, want: f64) -> f64 {
    (got - want).abs() / want.abs()
}

/// `L(s) = K / (s (s + a))` as `x1' = x2`, `x2' = -a x2 + K u`, `y = x1`.
fn second_order_loop(k: f64, a: f64) -> StateSpace {
    StateSpace::new(
        m(&[&[0.0, 1.0], &[0.0, -a]]),
        m(&[&[0.0], &[k]]),
        m(&[&[1.0, 0.0]]),
        m(&[&[0.0]]),
    )
    .unwrap()
}

#[test]
fn margins_second_order_loop_hand_derived() {
    // Tolerance 1e-9 relative on every quantity.
    let (k, a) = (100.0_f64, 10.0_f64);
    let res = margins(&second_order_loop(k, a)).unwrap();

    // |L(jw)| = 1  <=>  w^4 + a^2 w^2 - K^2 = 0.
    let wc = ((-a * a + (a.powi(4) + 4.0 * k * k).sqrt()) / 2.0).sqrt();
    let pm = 180.0 - 90.0 - (wc / a).atan().to_degrees();
    assert_eq!(res.gain_crossings.len(), 1, "{:?}", res.gain_crossings);
    let gc = res.phase_margin.unwrap();
    assert!(rel(gc.frequency, wc) < 1e-9, "{} vs {wc}", gc.frequency);
    assert!(rel(gc.frequency_hz, wc / (2.0 * std::f64::consts::PI)) < 1e-9);
    assert!(
        rel(gc.phase_margin, pm) < 1e-9,
        "{} vs {pm}",
        gc.phase_margin
    );
    assert!(rel(res.delay_margin.unwrap(), pm.to_radians() / wc) < 1e-9);

    // The phase stays in (-180, -90): no phase crossover, infinite gain margin.
    assert!(res.phase_crossings.is_empty());
    assert!(res.gain_margin.is_none());

    // |1 + L(jw)|^2 = ((K - u)^2 + a^2 u) / (u (u + a^2)) with u = w^2; setting the
    // derivative to zero leaves 2 u^2 - 2 K u - a^2 K = 0.
    let u = (k + (k * k + 2.0 * a * a * k).sqrt()) / 2.0;
    let f = ((k - u).powi(2) + a * a * u) / (u * (u + a * a));
    let ms = 1.0 / f.sqrt();
    let s = res.sensitivity.unwrap();
    assert!(rel(s.peak, ms) < 1e-9, "{} vs {ms}", s.peak);
    assert!(
        rel(s.frequency, u.sqrt()) < 1e-9,
        "{} vs {}",
        s.frequency,
        u.sqrt()
    );
    assert!(rel(s.distance_to_critical_point, f.sqrt()) < 1e-9);
    assert!(rel(s.peak_db, 20.0 * ms.log10()) < 1e-9);
}

#[test]
fn margins_third_order_loop_finite_gain_margin() {
    // L = K / (s (s + 1) (s + 2)); the phase reaches -180 deg at w = sqrt(2) where
    // |L| = K / 6, so GM = 6 / K. Tolerance 1e-9 relative.
    for k in [1.0_f64, 3.0, 5.0] {
        let sys = StateSpace::new(
            m(&[&[0.0, 1.0, 0.0], &[0.0, 0.0, 1.0], &[0.0, -2.0, -3.0]]),
            m(&[&[0.0], &[0.0], &[1.0]]),
            m(&[&[k, 0.0, 0.0]]),
            m(&[&[0.0]]),
        )
        .unwrap();
        let res = margins(&sys).unwrap();
        assert_eq!(res.phase_crossings.len(), 1, "{:?}", res.phase_crossings);
        let pc = res.gain_margin.unwrap();
        assert!(rel(pc.frequency, 2f64.sqrt()) < 1e-9, "{}", pc.frequency);
        assert!(rel(pc.gain_margin, 6.0 / k) < 1e-9, "{}", pc.gain_margin);
        assert!(rel(pc.gain_margin_db, 20.0 * (6.0 / k).log10()) < 1e-9);

        // Gain crossover: u (u + 1) (u + 4) = K^2 with u = w^2, solved by Newton.
        let mut u = 1.0_f64;
        for _ in 0..100 {
            let g = u * (u + 1.0) * (u + 4.0) - k * k;
            let dg = 3.0 * u * u + 10.0 * u + 4.0;
            u -= g / dg;
        }
        let wc = u.sqrt();
        let pm = 90.0 - wc.atan().to_degrees() - (wc / 2.0).atan().to_degrees();
        let gc = res.phase_margin.unwrap();
        assert!(rel(gc.frequency, wc) < 1e-9);
        assert!(
            (gc.phase_margin - pm).abs() < 1e-9 * pm.abs().max(1.0),
            "{} {pm}",
            gc.phase_margin
        );
    }
}

#[test]
fn discrete_integrator_loop_crosses_phase_at_nyquist() {
    // L(z) = k / (z - 1): |L(e^{jt})| = k / (2 sin(t/2)), arg L = -(t/2 + 90 deg),
    // so t_c = 2 asin(k/2), PM = 90 deg - t_c/2, and L(-1) = -k/2 gives GM = 2/k at
    // Nyquist. |1 + L|^2 is smallest at z = -1: M_s = 2 / (2 - k).
    let (k, ts) = (0.5_f64, 1e-3_f64);
    let sys = StateSpace::new(m(&[&[1.0]]), m(&[&[k]]), m(&[&[1.0]]), m(&[&[0.0]]))
        .unwrap()
        .with_timebase(Timebase::Discrete { sample_time: ts });
    let res = margins(&sys).unwrap();
    let tc = 2.0 * (k / 2.0).asin();
    let gc = res.phase_margin.unwrap();
    assert!(rel(gc.frequency, tc / ts) < 1e-9);
    assert!(rel(gc.phase_margin, 90.0 - tc.to_degrees() / 2.0) < 1e-9);
    let pc = res.gain_margin.unwrap();
    assert_eq!(res.phase_crossings.len(), 1, "{:?}", res.phase_crossings);
    assert!(rel(pc.frequency, std::f64::consts::PI / ts) < 1e-12);
    assert!(rel(pc.gain_margin, 2.0 / k) < 1e-12);
    assert!(rel(res.sensitivity.unwrap().peak, 2.0 / (2.0 - k)) < 1e-12);
    assert!(
        rel(
            res.sensitivity.unwrap().frequency,
            std::f64::consts::PI / ts
        ) < 1e-12
    );
}

#[test]
fn small_lag_loop_has_infinite_margins() {
    let sys = StateSpace::new(m(&[&[-1.0]]), m(&[&[1.0]]), m(&[&[0.5]]), m(&[&[0.0]])).unwrap();
    let res = margins(&sys).unwrap();
    assert!(res.gain_crossings.is_empty() && res.phase_crossings.is_empty());
    assert!(res.gain_margin.is_none() && res.phase_margin.is_none() && res.delay_margin.is_none());
    // |S| = |1 + jw| / |1.5 + jw| rises to 1 at high frequency.
    assert!(res.sensitivity.unwrap().peak <= 1.0 && res.sensitivity.unwrap().peak > 0.999);
}

/// `4 / (s (s + 1))` in series with `100 / (s^2 + 0.2 s + 100)`: the resonance
/// lifts |L| above 1 again, so there are several gain and phase crossovers.
fn resonant_loop() -> StateSpace {
    StateSpace::new(
        m(&[
            &[0.0, 1.0, 0.0, 0.0],
            &[0.0, -1.0, 0.0, 0.0],
            &[0.0, 0.0, 0.0, 1.0],
            &[100.0, 0.0, -100.0, -0.2],
        ]),
        m(&[&[0.0], &[4.0], &[0.0], &[0.0]]),
        m(&[&[0.0, 0.0, 1.0, 0.0]]),
        m(&[&[0.0]]),
    )
    .unwrap()
}

#[test]
fn every_crossing_of_a_resonant_loop_is_found_and_exact() {
    let sys = resonant_loop();
    let res = margins(&sys).unwrap();
    let l = |w: f64| evaluate(&sys, point(Timebase::Continuous, w)).unwrap()[(0, 0)];
    // Brute force: sign changes on 200 000 log-spaced points over 0.01..1000 rad/s.
    let count = 200_000;
    let ws: Vec<f64> = (0..=count)
        .map(|i| 0.01 * 1e5_f64.powf(i as f64 / count as f64))
        .collect();
    let vals: Vec<Complex64> = ws.iter().map(|&w| l(w)).collect();
    let gain_changes = vals
        .windows(2)
        .filter(|v| (v[0].norm().ln() * v[1].norm().ln()) < 0.0)
        .count();
    let phase_changes = vals
        .windows(2)
        .filter(|v| v[0].im * v[1].im < 0.0 && (v[0].re + v[1].re) < 0.0)
        .count();
    assert!(gain_changes >= 3, "{gain_changes}");
    assert_eq!(
        res.gain_crossings.len(),
        gain_changes,
        "{:?}",
        res.gain_crossings
    );
    assert_eq!(
        res.phase_crossings.len(),
        phase_changes,
        "{:?}",
        res.phase_crossings
    );
    for g in &res.gain_crossings {
        assert!((l(g.frequency).norm() - 1.0).abs() < 1e-12, "{g:?}");
    }
    for p in &res.phase_crossings {
        let v = l(p.frequency);
        assert!(v.re < 0.0 && (v.im / v.norm()).abs() < 1e-12, "{p:?}");
        assert!(rel(p.gain_margin, 1.0 / v.norm()) < 1e-12);
    }
    // The summary picks the crossing closest to instability.
    let worst = res.gain_margin.unwrap();
    assert!(
        res.phase_crossings
            .iter()
            .all(|p| p.gain_margin_db.abs() >= worst.gain_margin_db.abs())
    );
    // The reported sensitivity peak beats the brute-force grid maximum.
    let brute = vals
        .iter()
        .map(|v| 1.0 / (1.0 + v).norm())
        .fold(0.0, f64::max);
    assert!(
        res.sensitivity.unwrap().peak >= brute * (1.0 - 1e-12),
        "{} < {brute}",
        res.sensitivity.unwrap().peak
    );
    assert!(res.sensitivity.unwrap().peak <= brute * (1.0 + 1e-3));
}

#[test]
fn sensitivity_realization_matches_one_over_one_plus_l() {
    let l = resonant_loop();
    let with_d = {
        let (a, b, c, _, _, _) = l.into_parts();
        StateSpace::new(a, b, c, m(&[&[0.3]])).unwrap()
    };
    let s = sensitivity(&with_d).unwrap();
    for w in [0.1, 1.0, 9.9, 10.0, 57.0] {
        let p = point(Timebase::Continuous, w);
        let lv = evaluate(&with_d, p).unwrap()[(0, 0)];
        let sv = evaluate(&s, p).unwrap()[(0, 0)];
        let want = Complex64::new(1.0, 0.0) / (1.0 + lv);
        assert!(
            (sv - want).norm() <= 1e-12 * want.norm(),
            "w = {w}: {sv} vs {want}"
        );
    }
}

#[test]
fn degenerate_flat_loops_do_not_invent_crossings() {
    // K / s^2 with K = 4: |L| = 1 at w = 2, where the phase is exactly -180 deg, so
    // PM = 0 and the Nyquist curve passes through -1.
    let dbl = StateSpace::new(
        m(&[&[0.0, 1.0], &[0.0, 0.0]]),
        m(&[&[0.0], &[4.0]]),
        m(&[&[1.0, 0.0]]),
        m(&[&[0.0]]),
    )
    .unwrap();
    let res = margins(&dbl).unwrap();
    assert_eq!(res.gain_crossings.len(), 1);
    let gc = res.phase_margin.unwrap();
    assert!(rel(gc.frequency, 2.0) < 1e-12);
    assert!(gc.phase_margin.abs() < 1e-9 || (gc.phase_margin.abs() - 180.0).abs() < 1e-9);
    assert!(res.phase_crossings.len() <= 1, "{:?}", res.phase_crossings);
    assert!(res.sensitivity.is_none_or(|s| s.peak > 1e6));

    // The all-pass (1 - s) / (1 + s) = -1 + 2 / (s + 1) has |L| = 1 everywhere.
    let allpass =
        StateSpace::new(m(&[&[-1.0]]), m(&[&[1.0]]), m(&[&[2.0]]), m(&[&[-1.0]])).unwrap();
    let res = margins(&allpass);
    // 1 + D = 0 here, so the closed loop is improper: an error, not a panic.
    assert!(res.is_err());
    let allpass_half =
        StateSpace::new(m(&[&[-1.0]]), m(&[&[1.0]]), m(&[&[2.0]]), m(&[&[-0.999]])).unwrap();
    assert!(margins(&allpass_half).is_ok());
}

/// 40 modes with damping 0.002 (a flexible-rotor-like loop) with alternating signs.
const MODES: usize = 40;

fn mode(k: usize) -> (f64, f64) {
    let w = 10.0 * 1.15f64.powi(k as i32);
    (w, w * w * 0.05 * if k % 2 == 0 { 1.0 } else { -0.7 })
}

#[test]
fn lightly_damped_modal_loop_matches_brute_force() {
    let zeta = 0.002;
    let n = 2 * MODES;
    let mut a = Mat::<f64>::zeros(n, n);
    let mut b = Mat::<f64>::zeros(n, 1);
    let mut c = Mat::<f64>::zeros(1, n);
    for k in 0..MODES {
        let (w, gain) = mode(k);
        a[(2 * k, 2 * k + 1)] = 1.0;
        a[(2 * k + 1, 2 * k)] = -w * w;
        a[(2 * k + 1, 2 * k + 1)] = -2.0 * zeta * w;
        b[(2 * k + 1, 0)] = 1.0;
        c[(0, 2 * k)] = gain;
    }
    let sys = StateSpace::new(a, b, c, m(&[&[0.0]])).unwrap();
    let res = margins(&sys).unwrap();
    // Brute force on the modal sum over the same range, 1e6 log-spaced points
    // (relative step 1.6e-5, far below the half-bandwidth 0.002).
    let l = |w: f64| -> Complex64 {
        (0..MODES)
            .map(|k| {
                let (wk, gain) = mode(k);
                Complex64::new(gain, 0.0) / Complex64::new(wk * wk - w * w, 2.0 * zeta * wk * w)
            })
            .sum()
    };
    let (lo, hi) = res.searched_range;
    let count = 1_000_000;
    let (mut gains, mut phases, mut peak) = (0, 0, 0.0_f64);
    let mut prev = l(lo);
    for i in 1..=count {
        let v = l(lo * (hi / lo).powf(i as f64 / count as f64));
        gains += usize::from(prev.norm().ln() * v.norm().ln() < 0.0);
        phases += usize::from(prev.im * v.im < 0.0 && prev.re + v.re < 0.0);
        peak = peak.max(1.0 / (1.0 + v).norm());
        prev = v;
    }
    assert_eq!(res.gain_crossings.len(), gains);
    assert_eq!(res.phase_crossings.len(), phases);
    let ms = res.sensitivity.unwrap().peak;
    assert!(
        ms >= peak * (1.0 - 1e-12) && ms <= peak * (1.0 + 1e-6),
        "{ms} vs {peak}"
    );
}
