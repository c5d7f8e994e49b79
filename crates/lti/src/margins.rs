//! Stability margins of a SISO loop transfer function `L` (negative feedback) and
//! its sensitivity function `S = 1 / (1 + L)`.
//!
//! Every crossing is found the same way: a dense logarithmic grid whose range
//! comes from the pole and zero magnitudes (widened by the low- and high-frequency
//! asymptotes of `|L|`, and refined around lightly damped poles and zeros) brackets
//! sign changes, and Brent's method refines each bracket on exact evaluations
//! ([`crate::freqresp::evaluate`]) to a relative frequency tolerance of a few
//! machine epsilons:
//!
//! - gain crossover: root of `ln |L(jw)|`;
//! - phase crossover: root of `Im L / |L|` with `Re L < 0` (phase `-180 deg` modulo 360),
//!   plus the end points `w = 0` and, in discrete time, the Nyquist frequency, where
//!   `L` is real;
//! - sensitivity peak: the grid minimum of `|1 + L|^2` is refined by Brent's method
//!   on its analytic derivative `2 Re(conj(1 + L) dL/dw)`, with
//!   `dL/dw = -j C (jwI - A)^-2 B` (golden-section search as fallback).
//!
//! Two crossings closer than one grid step can be missed; the grid spacing is
//! `1/points_per_decade` decades, refined to `0.25 zeta w_n` within four
//! half-bandwidths of each pole or zero with damping `zeta < 0.2` and to geometric
//! steps (ratio 1.15) out to 5 % around it. A curve that lies flat on the crossing
//! level (an all-pass `|L| = 1`, the constant -180 deg of `K / s^2`) to within 1e-10
//! reports no crossing there.
//!
//! Frequencies are angular (rad/s) with a Hz copy; discrete-time loops are evaluated
//! on `z = e^{jw Ts}` for `0 <= w <= pi / Ts`.
//!
//! Cost: O(g n^3) for g grid points and n states (one complex LU each).

use std::f64::consts::PI;

use faer::Mat;
use num_complex::Complex64;

use crate::error::{LtiError, Result};
use crate::freqresp::{FrequencyOptions, evaluate, frequency_response, point};
use crate::linalg::{solve_complex, to_complex};
use crate::state_space::{StateSpace, Timebase};

/// The widest margin search range, in decades of frequency (with the default 100
/// points per decade, a grid of 6000 points); the range of a loop whose poles and
/// zeros span more is refused ([`LtiError::Invalid`]).
pub const MAX_SEARCH_DECADES: f64 = 60.0;

/// The densest margin search grid, points per decade.
pub const MAX_POINTS_PER_DECADE: usize = 10_000;

/// Options of [`margins_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarginOptions {
    /// Density of the logarithmic search grid (default 100 points per decade, at
    /// most [`MAX_POINTS_PER_DECADE`]).
    pub points_per_decade: usize,
    /// Search range `(low, high)` in rad/s; `None` (default) chooses it from the
    /// poles, zeros and asymptotes of `L`. Discrete loops are clipped at `pi / Ts`.
    pub range: Option<(f64, f64)>,
}

impl Default for MarginOptions {
    fn default() -> Self {
        Self {
            points_per_decade: 100,
            range: None,
        }
    }
}

/// A gain crossover `|L(jw)| = 1` and the phase margin there.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GainCrossing {
    /// Crossover frequency, rad/s.
    pub frequency: f64,
    /// Crossover frequency, Hz.
    pub frequency_hz: f64,
    /// Phase margin `180 deg + arg L(jw)`, wrapped to (-180, 180], degrees.
    pub phase_margin: f64,
    /// The smallest added loop delay, in s, that moves this crossing onto the
    /// critical point: `(phase margin mod 360 deg) / w`, with the margin in radians.
    pub delay_margin: f64,
}

/// A phase crossover `arg L(jw) = -180 deg` and the gain margin there.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PhaseCrossing {
    /// Crossover frequency, rad/s (0 and the Nyquist frequency are possible).
    pub frequency: f64,
    /// Crossover frequency, Hz.
    pub frequency_hz: f64,
    /// Gain margin `1 / |L(jw)|` (absolute, dimensionless); below 1 means the loop
    /// gain must be reduced by that factor to reach the critical point.
    pub gain_margin: f64,
    /// Gain margin in dB, `20 log10(gain margin)`.
    pub gain_margin_db: f64,
}

/// The peak of the sensitivity function `|S(jw)| = 1 / |1 + L(jw)|`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SensitivityPeak {
    /// `M_s = max |S(jw)|` (absolute, dimensionless).
    pub peak: f64,
    /// `20 log10(M_s)`, dB.
    pub peak_db: f64,
    /// Frequency of the peak, rad/s.
    pub frequency: f64,
    /// Frequency of the peak, Hz.
    pub frequency_hz: f64,
    /// Shortest distance from the Nyquist curve to the critical point -1, `1 / M_s`.
    pub distance_to_critical_point: f64,
}

/// All stability margins of a loop transfer function.
///
/// `None` in `gain_margin`, `phase_margin` or `delay_margin` means infinite: there
/// is no crossing of that kind in the searched range.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StabilityMargins {
    /// Every gain crossover, by increasing frequency.
    pub gain_crossings: Vec<GainCrossing>,
    /// Every phase crossover, by increasing frequency.
    pub phase_crossings: Vec<PhaseCrossing>,
    /// The phase crossing closest to instability (smallest `|gain_margin_db|`).
    pub gain_margin: Option<PhaseCrossing>,
    /// The gain crossing closest to instability (smallest `|phase_margin|`).
    pub phase_margin: Option<GainCrossing>,
    /// The smallest delay margin over all gain crossings, s.
    pub delay_margin: Option<f64>,
    /// Peak of the sensitivity function; `None` when `|S|` is unbounded (the Nyquist
    /// curve passes exactly through -1: a closed-loop pole on the stability boundary).
    pub sensitivity: Option<SensitivityPeak>,
    /// Searched frequency range `(low, high)`, rad/s.
    pub searched_range: (f64, f64),
    /// Timebase of the loop.
    pub timebase: Timebase,
}

/// Margins of the SISO loop `l` with the default [`MarginOptions`].
pub fn margins(l: &StateSpace) -> Result<StabilityMargins> {
    margins_with(l, &MarginOptions::default())
}

/// Margins of the SISO loop `l` (negative feedback `u = -y`).
///
/// Errors: [`LtiError::NotSiso`]; [`LtiError::Invalid`] when `1 + D = 0` (the
/// closed loop is not proper) or the options are unusable; [`LtiError::Singular`]
/// when a refinement lands on a pole of `L` on the imaginary axis (unit circle).
/// Cost: O(g n^3) for g grid points (about `points_per_decade` times the decades
/// searched, plus 40 to 70 per lightly damped pole or zero).
pub fn margins_with(l: &StateSpace, options: &MarginOptions) -> Result<StabilityMargins> {
    if !l.is_siso() {
        return Err(LtiError::NotSiso {
            operation: "stability margins",
            inputs: l.inputs(),
            outputs: l.outputs(),
        });
    }
    if !(2..=MAX_POINTS_PER_DECADE).contains(&options.points_per_decade) {
        return Err(LtiError::OutOfRange {
            name: "points per decade",
            value: options.points_per_decade as f64,
            valid: format!("from 2 to {MAX_POINTS_PER_DECADE}"),
        });
    }
    if (1.0 + l.d()[(0, 0)]).abs() <= f64::EPSILON {
        return Err(LtiError::Invalid(
            "1 + D = 0: the feedback loop has no proper closed loop and |S| is unbounded".into(),
        ));
    }
    let eval = Evaluator { sys: l };
    let (singular, resonances) = characteristic_frequencies(l);
    let nyquist = match l.timebase() {
        Timebase::Continuous => None,
        Timebase::Discrete { sample_time } => Some(PI / sample_time),
    };
    let (lo, hi) = match options.range {
        Some((lo, hi)) => {
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
                return Err(LtiError::Invalid(format!(
                    "margin search range ({lo}, {hi}) rad/s must satisfy 0 < low < high < inf"
                )));
            }
            (lo, nyquist.map_or(hi, |ny| hi.min(ny)))
        }
        None => automatic_range(&eval, &singular, nyquist),
    };
    if hi <= lo {
        return Err(LtiError::Invalid(format!(
            "margin search range ({lo}, {hi}) rad/s is empty"
        )));
    }
    // The grid has `points_per_decade` points per decade of the range: a loop whose
    // poles and zeros span hundreds of decades (a coefficient near 1e308) would ask
    // for an unbounded grid.
    let decades = (hi / lo).log10();
    if !(lo.is_finite() && lo > 0.0 && hi.is_finite() && decades <= MAX_SEARCH_DECADES) {
        let span = |w: f64| {
            if w.is_finite() {
                format!("{w:.3e} rad/s")
            } else {
                "beyond the floating-point range".to_string()
            }
        };
        return Err(LtiError::Invalid(format!(
            "the poles, zeros and asymptotic crossovers of L span from {} to {}, more than \
             the {MAX_SEARCH_DECADES} decades a margin search covers: the loop's coefficients \
             span too many orders of magnitude (rescale the model)",
            span(lo),
            span(hi)
        )));
    }
    let grid = search_grid(lo, hi, options.points_per_decade, &resonances, nyquist);
    let values = eval.grid(&grid);

    let gain_crossings = find_gain_crossings(&eval, &grid, &values)?;
    let phase_crossings = find_phase_crossings(&eval, &grid, &values, nyquist)?;
    let sensitivity = sensitivity_peak(&eval, &grid, &values, nyquist)?;

    let gain_margin = phase_crossings
        .iter()
        .copied()
        .min_by(|a, b| a.gain_margin_db.abs().total_cmp(&b.gain_margin_db.abs()));
    let phase_margin = gain_crossings
        .iter()
        .copied()
        .min_by(|a, b| a.phase_margin.abs().total_cmp(&b.phase_margin.abs()));
    let delay_margin = gain_crossings
        .iter()
        .map(|g| g.delay_margin)
        .min_by(f64::total_cmp);
    Ok(StabilityMargins {
        gain_crossings,
        phase_crossings,
        gain_margin,
        phase_margin,
        delay_margin,
        sensitivity,
        searched_range: (lo, hi),
        timebase: l.timebase(),
    })
}

/// The sensitivity function `S = 1 / (1 + L)` of the SISO loop `l` as a state-space
/// system: `A - B C / (1 + D)`, `B / (1 + D)`, `-C / (1 + D)`, `1 / (1 + D)`.
///
/// Errors when `l` is not SISO or `1 + D = 0`.
pub fn sensitivity(l: &StateSpace) -> Result<StateSpace> {
    if !l.is_siso() {
        return Err(LtiError::NotSiso {
            operation: "sensitivity",
            inputs: l.inputs(),
            outputs: l.outputs(),
        });
    }
    let f = 1.0 + l.d()[(0, 0)];
    if f.abs() <= f64::EPSILON {
        return Err(LtiError::Invalid(
            "1 + D = 0: the sensitivity 1 / (1 + L) is not proper".into(),
        ));
    }
    let (a, b, c) = (l.a(), l.b(), l.c());
    let n = l.states();
    let a_s = Mat::from_fn(n, n, |i, j| a[(i, j)] - b[(i, 0)] * c[(0, j)] / f);
    let b_s = Mat::from_fn(n, 1, |i, _| b[(i, 0)] / f);
    let c_s = Mat::from_fn(1, n, |_, j| -c[(0, j)] / f);
    let d_s = Mat::from_fn(1, 1, |_, _| 1.0 / f);
    StateSpace::with_names(a_s, b_s, c_s, d_s, l.names().clone(), l.timebase())
}

/// Evaluations of `L` and `dL/dw` on the imaginary axis or unit circle.
struct Evaluator<'a> {
    sys: &'a StateSpace,
}

impl Evaluator<'_> {
    /// The evaluation point for `w`; exactly -1 at the Nyquist frequency so that
    /// `L` is real there.
    fn point(&self, w: f64) -> Complex64 {
        match self.sys.timebase() {
            Timebase::Discrete { sample_time }
                if (w * sample_time - PI).abs() <= 8.0 * f64::EPSILON =>
            {
                Complex64::new(-1.0, 0.0)
            }
            tb => point(tb, w),
        }
    }

    fn at(&self, w: f64) -> Result<Complex64> {
        Ok(evaluate(self.sys, self.point(w))?[(0, 0)])
    }

    /// `(L, dL/dw)` at `w`; two solves with `sI - A`.
    fn with_derivative(&self, w: f64) -> Result<(Complex64, Complex64)> {
        let s = self.point(w);
        let n = self.sys.states();
        let a = self.sys.a();
        let shifted = Mat::from_fn(n, n, |i, j| {
            let diag = if i == j { s } else { Complex64::new(0.0, 0.0) };
            diag - a[(i, j)]
        });
        let what = format!("sI - A at s = {s}");
        let x = solve_complex(&shifted, &to_complex(self.sys.b()), &what)?;
        let y = solve_complex(&shifted, &x, &what)?;
        let c = to_complex(self.sys.c());
        let value = (&c * &x)[(0, 0)] + self.sys.d()[(0, 0)];
        let dl_ds = -(&c * &y)[(0, 0)];
        // ds/dw = j (continuous) or j Ts z (discrete).
        let ds_dw = match self.sys.timebase() {
            Timebase::Continuous => Complex64::new(0.0, 1.0),
            Timebase::Discrete { sample_time } => Complex64::new(0.0, sample_time) * s,
        };
        Ok((value, dl_ds * ds_dw))
    }

    /// `L` on a grid; points where `L` cannot be evaluated (a pole on the axis)
    /// become `None` and break brackets.
    fn grid(&self, omega: &[f64]) -> Vec<Option<Complex64>> {
        // The batch path is fast but fails as a whole on a pole on the axis; then
        // fall back to point-by-point evaluation.
        let mut values: Vec<Option<Complex64>> =
            match frequency_response(self.sys, omega, &FrequencyOptions::default()) {
                Ok(r) => r.channel(0, 0).into_iter().map(Some).collect(),
                Err(_) => omega.iter().map(|&w| self.at(w).ok()).collect(),
            };
        // Re-evaluate the Nyquist point exactly at z = -1, where L is real.
        if let (Timebase::Discrete { .. }, Some(&last)) = (self.sys.timebase(), omega.last()) {
            if self.point(last) == Complex64::new(-1.0, 0.0) {
                if let Some(v) = values.last_mut() {
                    *v = self.at(last).ok();
                }
            }
        }
        values
    }
}

/// Nonzero natural frequencies (rad/s) of poles and zeros, and the
/// `(w_n, zeta)` pairs of the lightly damped ones.
fn characteristic_frequencies(l: &StateSpace) -> (Vec<f64>, Vec<(f64, f64)>) {
    let mut roots = crate::zeros::poles(l).unwrap_or_default();
    // An identically zero loop has no zeros; the poles still set the range.
    roots.extend(crate::zeros::zeros(l).unwrap_or_default());
    let to_s = |r: Complex64| -> Option<Complex64> {
        match l.timebase() {
            Timebase::Continuous => Some(r),
            Timebase::Discrete { sample_time } => (r.norm() > 0.0).then(|| r.ln() / sample_time),
        }
    };
    let s: Vec<Complex64> = roots.into_iter().filter_map(to_s).collect();
    let biggest = s.iter().map(|x| x.norm()).fold(0.0_f64, f64::max);
    let floor = 1e-9 * biggest;
    let mut mags = Vec::new();
    let mut resonances = Vec::new();
    for x in s {
        let w = x.norm();
        if w > floor && w.is_finite() && w > 0.0 {
            mags.push(w);
            let zeta = -x.re / w;
            if zeta.abs() < 0.2 {
                resonances.push((w, zeta.abs().max(1e-9)));
            }
        }
    }
    (mags, resonances)
}

/// The search range from the singular frequencies, widened so that the asymptotic
/// gain crossovers `|L| ~ k w^slope = 1` beyond them are inside.
fn automatic_range(eval: &Evaluator<'_>, singular: &[f64], nyquist: Option<f64>) -> (f64, f64) {
    let min = singular.iter().copied().fold(f64::INFINITY, f64::min);
    let max = singular.iter().copied().fold(0.0_f64, f64::max);
    let (mut lo, mut hi) = if singular.is_empty() {
        let center = nyquist.map_or(1.0, |ny| ny / 100.0);
        (center / 100.0, center * 100.0)
    } else {
        (min / 100.0, max * 100.0)
    };
    if let Some(ny) = nyquist {
        hi = ny;
        lo = lo.min(ny / 1000.0);
    }
    if let Some(w) = asymptotic_crossing(eval, lo, 1.0 / 1.1) {
        if w < lo {
            lo = w / 10.0;
        }
    }
    if nyquist.is_none() {
        if let Some(w) = asymptotic_crossing(eval, hi, 1.1) {
            if w > hi {
                hi = w * 10.0;
            }
        }
    }
    (lo, hi)
}

/// Where the power law through `|L(w)|` and `|L(step w)|` reaches 1, if it slopes.
fn asymptotic_crossing(eval: &Evaluator<'_>, w: f64, step: f64) -> Option<f64> {
    let m0 = eval.at(w).ok()?.norm();
    let m1 = eval.at(w * step).ok()?.norm();
    if !(m0 > 0.0 && m1 > 0.0) {
        return None;
    }
    let slope = (m1 / m0).ln() / step.ln();
    if slope.abs() < 0.5 {
        return None;
    }
    let cross = w * m0.powf(-1.0 / slope);
    (cross.is_finite() && cross > 0.0).then_some(cross)
}

fn search_grid(
    lo: f64,
    hi: f64,
    per_decade: usize,
    resonances: &[(f64, f64)],
    nyquist: Option<f64>,
) -> Vec<f64> {
    let decades = (hi / lo).log10();
    let count = ((decades * per_decade as f64).ceil() as usize).max(2);
    let mut grid: Vec<f64> = (0..=count)
        .map(|k| lo * 10f64.powf(decades * k as f64 / count as f64))
        .collect();
    for &(wn, zeta) in resonances {
        // Points every 0.25 zeta w_n across +-4 half-bandwidths of the resonance, then
        // geometrically wider offsets (ratio 1.15) out to 5 % where the base grid takes over.
        let mut offsets: Vec<f64> = (1..=16).map(|k| 0.25 * zeta * f64::from(k)).collect();
        let mut d = 4.0 * zeta;
        while d < 0.05 {
            d *= 1.15;
            offsets.push(d);
        }
        grid.push(wn);
        for d in offsets {
            grid.extend([wn * d.exp(), wn * (-d).exp()]);
        }
    }
    grid.push(lo);
    grid.push(hi);
    grid.retain(|&w| w.is_finite() && w >= lo && w <= hi);
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    if let (Some(ny), Some(last)) = (nyquist, grid.last_mut()) {
        // End exactly at Nyquist, where L is real (handled as an end point).
        if *last >= ny * (1.0 - 1e-12) {
            *last = ny;
        }
    }
    grid
}

/// Brackets where `ln |L|` (or the sine of the phase error) stays within this of
/// zero at both ends are rounding noise of a flat curve (an all-pass `|L| = 1`, a
/// double integrator's constant -180 deg), not crossings.
const FLAT: f64 = 1e-10;

fn hz(w: f64) -> f64 {
    w / (2.0 * PI)
}

fn find_gain_crossings(
    eval: &Evaluator<'_>,
    grid: &[f64],
    values: &[Option<Complex64>],
) -> Result<Vec<GainCrossing>> {
    let g = |v: Complex64| v.norm().ln();
    let f = |w: f64| eval.at(w).map(g);
    let mut out = Vec::new();
    for k in 0..grid.len() - 1 {
        let (Some(v0), Some(v1)) = (values[k], values[k + 1]) else {
            continue;
        };
        let (g0, g1) = (g(v0), g(v1));
        // An exact zero on the grid counts once, and only where the sign changes.
        let before = if k > 0 {
            values[k - 1].map_or(0.0, g)
        } else {
            0.0
        };
        if g0.abs().max(g1.abs()) < FLAT {
            continue;
        }
        let w = if g0 == 0.0 && before * g1 < 0.0 {
            grid[k]
        } else if g0 * g1 < 0.0 {
            brent_root(&f, grid[k], grid[k + 1], g0, g1)?
        } else {
            continue;
        };
        let phase = eval.at(w)?.arg().to_degrees();
        let phase_margin = wrap_degrees(180.0 + phase);
        let pm_positive = phase_margin.rem_euclid(360.0);
        out.push(GainCrossing {
            frequency: w,
            frequency_hz: hz(w),
            phase_margin,
            delay_margin: pm_positive.to_radians() / w,
        });
    }
    Ok(out)
}

fn find_phase_crossings(
    eval: &Evaluator<'_>,
    grid: &[f64],
    values: &[Option<Complex64>],
    nyquist: Option<f64>,
) -> Result<Vec<PhaseCrossing>> {
    let sine = |v: Complex64| {
        if v.norm() == 0.0 {
            0.0
        } else {
            v.im / v.norm()
        }
    };
    let f = |w: f64| eval.at(w).map(sine);
    let mut out = Vec::new();
    let mut push = |w: f64, v: Complex64| {
        if v.re < 0.0 {
            let gm = 1.0 / v.norm();
            out.push(PhaseCrossing {
                frequency: w,
                frequency_hz: hz(w),
                gain_margin: gm,
                gain_margin_db: 20.0 * gm.log10(),
            });
        }
    };
    // w = 0: L(0) is real when finite.
    if let Ok(v0) = eval.at(0.0) {
        push(0.0, Complex64::new(v0.re, 0.0));
    }
    let last = grid.len() - 1;
    for k in 0..last {
        let (Some(v0), Some(v1)) = (values[k], values[k + 1]) else {
            continue;
        };
        let (s0, s1) = (sine(v0), sine(v1));
        let at_nyquist = |i: usize| nyquist.is_some() && i == last;
        let before = if k > 0 {
            values[k - 1].map_or(0.0, sine)
        } else {
            0.0
        };
        if s0.abs().max(s1.abs()) < FLAT {
            continue;
        }
        let w = if s0 == 0.0 && before * s1 < 0.0 {
            grid[k]
        } else if s0 * s1 < 0.0 && !at_nyquist(k + 1) {
            brent_root(&f, grid[k], grid[k + 1], s0, s1)?
        } else {
            continue;
        };
        push(w, eval.at(w)?);
    }
    if let Some(ny) = nyquist {
        if let Ok(v) = eval.at(ny) {
            push(ny, Complex64::new(v.re, 0.0));
        }
    }
    Ok(out)
}

fn sensitivity_peak(
    eval: &Evaluator<'_>,
    grid: &[f64],
    values: &[Option<Complex64>],
    nyquist: Option<f64>,
) -> Result<Option<SensitivityPeak>> {
    let h = |v: Complex64| (1.0 + v).norm_sqr();
    let hv: Vec<f64> = values.iter().map(|v| v.map_or(f64::INFINITY, h)).collect();
    // Refine the few deepest interior local minima; keep the deepest result.
    let mut minima: Vec<usize> = (1..grid.len() - 1)
        .filter(|&k| hv[k] <= hv[k - 1] && hv[k] <= hv[k + 1])
        .collect();
    minima.sort_by(|&a, &b| hv[a].total_cmp(&hv[b]));
    minima.truncate(5);
    let mut best = (f64::INFINITY, grid[0]);
    for &k in [0, grid.len() - 1].iter() {
        if hv[k] < best.0 {
            best = (hv[k], grid[k]);
        }
    }
    for k in minima {
        let (w, value) = refine_minimum(eval, grid[k - 1], grid[k + 1])?;
        if value < best.0 {
            best = (value, w);
        }
    }
    // L(0) is often finite: the peak may sit at w = 0 (e.g. a lag loop).
    if let Ok(v0) = eval.at(0.0) {
        if h(v0) < best.0 {
            best = (h(v0), 0.0);
        }
    }
    if let Some(ny) = nyquist {
        if let Ok(v) = eval.at(ny) {
            if h(v) < best.0 {
                best = (h(v), ny);
            }
        }
    }
    if !best.0.is_finite() || best.0 == 0.0 {
        return Ok(None);
    }
    let distance = best.0.sqrt();
    let peak = 1.0 / distance;
    Ok(Some(SensitivityPeak {
        peak,
        peak_db: 20.0 * peak.log10(),
        frequency: best.1,
        frequency_hz: hz(best.1),
        distance_to_critical_point: distance,
    }))
}

/// Minimum of `|1 + L|^2` on `[a, b]`: Brent on the derivative when it brackets a
/// sign change, golden-section search otherwise. Returns `(w, |1 + L(w)|^2)`.
fn refine_minimum(eval: &Evaluator<'_>, a: f64, b: f64) -> Result<(f64, f64)> {
    let dh = |w: f64| -> Result<f64> {
        let (v, dv) = eval.with_derivative(w)?;
        Ok(2.0 * ((1.0 + v).conj() * dv).re)
    };
    let h = |w: f64| -> Result<f64> { Ok((1.0 + eval.at(w)?).norm_sqr()) };
    let (da, db) = (dh(a)?, dh(b)?);
    let w = if da < 0.0 && db > 0.0 {
        brent_root(&dh, a, b, da, db)?
    } else {
        golden_section(&h, a, b)?
    };
    Ok((w, h(w)?))
}

/// Golden-section search for a minimum of `f` on `[a, b]` (to about sqrt(eps)).
fn golden_section(f: &dyn Fn(f64) -> Result<f64>, mut a: f64, mut b: f64) -> Result<f64> {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c)?, f(d)?);
    for _ in 0..200 {
        if (b - a).abs() <= 1e-15 * b.abs() {
            break;
        }
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d)?;
        }
    }
    Ok(if fc < fd { c } else { d })
}

/// Brent's method (inverse quadratic interpolation with bisection safeguard) for a
/// root of `f` in `[a, b]` with `f(a) = fa`, `f(b) = fb` of opposite signs.
/// Converges to `4 eps |x|`; at most 200 evaluations.
fn brent_root(f: &dyn Fn(f64) -> Result<f64>, a: f64, b: f64, fa: f64, fb: f64) -> Result<f64> {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if fb.signum() == fc.signum() && fb != 0.0 {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + f64::MIN_POSITIVE;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * m * s, 1.0 - s)
            } else {
                let q = fa / fc;
                let r = fb / fc;
                (
                    s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b)?;
    }
    Err(LtiError::NoConvergence {
        algorithm: "Brent root refinement (margins)",
        iterations: 200,
    })
}

/// Angle in degrees wrapped to (-180, 180].
fn wrap_degrees(x: f64) -> f64 {
    let y = x.rem_euclid(360.0);
    if y > 180.0 { y - 360.0 } else { y }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_cube_root_of_two() {
        let f = |x: f64| -> Result<f64> { Ok(x * x * x - 2.0) };
        let r = brent_root(&f, 0.0, 3.0, -2.0, 25.0).unwrap();
        assert!((r - 2f64.cbrt()).abs() <= 4.0 * f64::EPSILON * r);
    }

    #[test]
    fn golden_section_finds_parabola_vertex() {
        let f = |x: f64| -> Result<f64> { Ok((x - 0.3).powi(2)) };
        let x = golden_section(&f, -1.0, 2.0).unwrap();
        assert!((x - 0.3).abs() < 1e-7);
    }

    #[test]
    fn wrap_degrees_half_open() {
        assert_eq!(wrap_degrees(180.0), 180.0);
        assert_eq!(wrap_degrees(-180.0), 180.0);
        assert_eq!(wrap_degrees(190.0), -170.0);
    }
}
