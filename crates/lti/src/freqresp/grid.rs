//! Frequency grids that resolve resonant peaks: a base grid (log-spaced, or any
//! ascending grid) with extra points around every lightly damped pole in its band.
//!
//! A pole `p = -sigma + j omega_d` makes `|H(j omega)|^2` behave like
//! `1 / ((omega - omega_d)^2 + sigma^2)` near `omega_d`: a peak of half-width
//! `sigma = zeta omega_n` at half power (the half-power bandwidth is
//! `2 zeta omega_n`). A grid whose spacing there is `h` can miss the top by
//! `10 log10(1 + (h / 2 sigma)^2)` dB; a 400-point log grid over four decades
//! (`h` about 2.3 % of `omega`) misses a `zeta = 0.01` peak by 2 dB.
//!
//! [`refine_grid`] adds, for each such pole, points at
//! `omega_d + sigma tan(theta_k)` with `theta_k` evenly spaced (step
//! [`ANGLE_STEP`]) out to `atan(`[`REFINED_HALF_WIDTHS`]`)`: uniform steps of the
//! pole factor's phase, so the points are densest (spacing `0.1 sigma`) at the
//! peak and thin out along its flanks. The sampled peak is then within about
//! 0.01 dB of the true one. Points are only added where they are denser than the
//! base grid, so well-damped poles and fine base grids cost nothing.

use std::f64::consts::FRAC_1_SQRT_2;

use num_complex::Complex64;

use crate::bode::logspace;
use crate::error::Result;
use crate::state_space::{StateSpace, Timebase};

/// Poles with a damping ratio below this get extra points. `1/sqrt 2` is where a
/// second-order factor stops having a resonant peak at all.
pub const RESONANCE_DAMPING_LIMIT: f64 = FRAC_1_SQRT_2;

/// The phase step `d theta` (rad) between refinement points: the spacing at the
/// peak is `sigma d theta`, so the nearest sample is at most `0.05 sigma` from
/// the top, a loss of `10 log10(1 + 0.05^2)`, about 0.011 dB.
pub const ANGLE_STEP: f64 = 0.1;

/// Refinement points reach `omega_d +- REFINED_HALF_WIDTHS sigma` (five half-power
/// bandwidths either side); beyond that the peak is 20 dB down and the base grid
/// takes over.
pub const REFINED_HALF_WIDTHS: f64 = 10.0;

/// Two points closer than this (relative) are one point.
const DUPLICATE: f64 = 1e-9;

/// `points` log-spaced angular frequencies from `from` to `to` (rad/s, both
/// included; `points` is the base count), plus points around each lightly damped
/// pole in the band as [`refine_grid`] places them. `poles` are continuous-time
/// poles (rad/s), e.g. from [`continuous_poles`].
///
/// Errors unless `0 < from < to` are finite and `points >= 2`.
///
/// Cost: O(N + P M) points for N base points, P poles and M <= 2 atan(10) /
/// [`ANGLE_STEP`] + 1 = 30 points per pole; O(P log N + (N + P M) log(N + P M))
/// time.
///
/// ```
/// use ambkit_lti::freqresp::frequency_grid;
/// use num_complex::Complex64;
///
/// // A 1 % damped mode at 100 rad/s.
/// let (wn, zeta) = (100.0_f64, 0.01);
/// let pole = Complex64::new(-zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
/// let grid = frequency_grid(1.0, 1e4, 400, &[pole, pole.conj()])?;
/// assert!(grid.len() > 400);
/// assert_eq!((grid[0], grid[grid.len() - 1]), (1.0, 1e4));
/// # Ok::<(), ambkit_lti::LtiError>(())
/// ```
pub fn frequency_grid(from: f64, to: f64, points: usize, poles: &[Complex64]) -> Result<Vec<f64>> {
    Ok(refine_grid(&logspace(from, to, points)?, poles))
}

/// [`frequency_grid`] for a system: its poles from [`continuous_poles`].
///
/// Errors as [`frequency_grid`], or when the eigenvalues cannot be computed.
/// Cost: an O(n^3) eigenvalue solve for n states, then as [`frequency_grid`].
pub fn system_frequency_grid(
    sys: &StateSpace,
    from: f64,
    to: f64,
    points: usize,
) -> Result<Vec<f64>> {
    frequency_grid(from, to, points, &continuous_poles(sys)?)
}

/// The poles of `sys` in the s-plane (rad/s): the eigenvalues of `A`, mapped by
/// `s = ln(z) / Ts` for a discrete-time system (poles at `z = 0` are left out).
///
/// Errors when the eigenvalues cannot be computed. Cost: O(n^3).
pub fn continuous_poles(sys: &StateSpace) -> Result<Vec<Complex64>> {
    let eigenvalues = crate::eigen::eigenvalues(sys.a())?;
    Ok(match sys.timebase() {
        Timebase::Continuous => eigenvalues,
        Timebase::Discrete { sample_time } => eigenvalues
            .into_iter()
            .filter(|z| z.norm() > 0.0)
            .map(|z| z.ln() / sample_time)
            .collect(),
    })
}

/// `base` (ascending, finite, e.g. log- or linearly spaced frequencies in rad/s)
/// with points added around every lightly damped pole whose peak lies in
/// `base[0] ..= base[last]`; sorted, without duplicates, every base point kept
/// exactly.
///
/// A pole `p` (rad/s; either member of a conjugate pair, or both) counts when it
/// oscillates (`Im p != 0`), its damping ratio `|Re p| / |p|` is below
/// [`RESONANCE_DAMPING_LIMIT`] and it is not undamped (`|Re p| > 1e-12 |p|`: the
/// peak of an undamped pole is unbounded and no grid resolves it). Unstable poles
/// count like stable ones: `|H|` peaks the same way. The added points are
/// `omega_d + sigma tan(k ANGLE_STEP)` for `|k ANGLE_STEP| <= atan(10)`
/// (`omega_d = |Im p|`, `sigma = |Re p|`), kept while their spacing is finer than
/// the base grid's spacing at `omega_d`, and only inside the band. A base that is
/// not ascending and finite, or has fewer than two points, is returned unchanged.
///
/// Cost: as [`frequency_grid`].
pub fn refine_grid(base: &[f64], poles: &[Complex64]) -> Vec<f64> {
    let ordered = base
        .windows(2)
        .all(|w| w[0].is_finite() && w[1].is_finite() && w[0] < w[1]);
    let (Some(&lo), Some(&hi)) = (base.first(), base.last()) else {
        return base.to_vec();
    };
    if base.len() < 2 || !ordered {
        return base.to_vec();
    }
    let mut points: Vec<(f64, bool)> = base.iter().map(|&w| (w, true)).collect();
    let steps = (REFINED_HALF_WIDTHS.atan() / ANGLE_STEP).floor() as i32;
    for p in poles {
        let (omega_d, sigma) = (p.im.abs(), p.re.abs());
        let omega_n = p.norm();
        if !(omega_n.is_finite() && omega_d > 0.0)
            || sigma <= 1e-12 * omega_n
            || sigma >= RESONANCE_DAMPING_LIMIT * omega_n
            || omega_d + REFINED_HALF_WIDTHS * sigma < lo
            || omega_d - REFINED_HALF_WIDTHS * sigma > hi
        {
            continue;
        }
        let spacing = local_spacing(base, omega_d);
        let at = |k: i32| omega_d + sigma * (f64::from(k) * ANGLE_STEP).tan();
        for k in 0..=steps {
            // Stop once the refinement is no finer than the base grid (at once,
            // centre included, when the base grid resolves the peak by itself).
            if at(k + 1) - at(k) >= spacing {
                break;
            }
            for w in [at(k), at(-k)] {
                if w >= lo && w <= hi {
                    points.push((w, false));
                }
            }
        }
    }
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(f64, bool)> = Vec::with_capacity(points.len());
    for (w, is_base) in points {
        match out.last_mut() {
            Some(last) if w - last.0 <= DUPLICATE * w.abs().max(last.0.abs()) => {
                // One point: a base point wins over an added one.
                if is_base && !last.1 {
                    *last = (w, true);
                }
            }
            _ => out.push((w, is_base)),
        }
    }
    out.into_iter().map(|(w, _)| w).collect()
}

/// The width of the base interval holding `w` (the first or last interval
/// outside the grid). `base` is ascending with at least two points.
fn local_spacing(base: &[f64], w: f64) -> f64 {
    let i = base.partition_point(|&b| b <= w).clamp(1, base.len() - 1);
    base[i] - base[i - 1]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mode(wn: f64, zeta: f64) -> [Complex64; 2] {
        let p = Complex64::new(-zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
        [p, p.conj()]
    }

    #[test]
    fn refinement_is_sorted_unique_and_keeps_the_base() {
        let base = logspace(1.0, 1e4, 50).unwrap();
        let grid = refine_grid(&base, &mode(300.0, 0.002));
        assert!(grid.len() > base.len() + 20, "{}", grid.len());
        assert!(grid.windows(2).all(|w| w[0] < w[1]));
        assert!(base.iter().all(|b| grid.contains(b)));
        assert_eq!((grid[0], grid[grid.len() - 1]), (1.0, 1e4));
        // Densest at the peak: a point within 0.06 sigma of omega_d.
        let (wd, sigma) = (300.0 * (1.0 - 4e-6_f64).sqrt(), 0.6);
        assert!(grid.iter().any(|w| (w - wd).abs() < 0.06 * sigma));
    }

    #[test]
    fn only_lightly_damped_poles_in_the_band_add_points() {
        let base = logspace(1.0, 1e3, 100).unwrap();
        let real = [Complex64::new(-10.0, 0.0)];
        let well_damped = mode(100.0, 0.8);
        let outside = mode(1e5, 0.001);
        let undamped = [Complex64::new(0.0, 50.0)];
        for poles in [&real[..], &well_damped, &outside, &undamped] {
            assert_eq!(refine_grid(&base, poles), base, "{poles:?}");
        }
        // A fine base grid needs nothing for a moderately damped mode.
        let fine = logspace(50.0, 200.0, 20_000).unwrap();
        assert_eq!(refine_grid(&fine, &mode(100.0, 0.3)), fine);
    }

    #[test]
    fn linear_grids_and_bad_bases() {
        let base: Vec<f64> = (0..=10).map(|k| f64::from(k) * 100.0).collect();
        let grid = refine_grid(&base, &mode(250.0, 0.01));
        assert!(grid.len() > base.len() && grid[0] == 0.0 && grid[grid.len() - 1] == 1000.0);
        let unsorted = [3.0, 1.0, 2.0];
        assert_eq!(refine_grid(&unsorted, &mode(2.0, 0.01)), unsorted);
        assert!(refine_grid(&[], &mode(2.0, 0.01)).is_empty());
        assert!(frequency_grid(1.0, 1.0, 10, &[]).is_err());
    }

    #[test]
    fn discrete_poles_map_to_the_s_plane() {
        let ts = 1e-3;
        let s = Complex64::new(-5.0, 300.0);
        let z = (s * ts).exp();
        let a = faer::Mat::from_fn(2, 2, |i, j| match (i, j) {
            (0, 0) | (1, 1) => z.re,
            (0, 1) => -z.im,
            _ => z.im,
        });
        let sys = StateSpace::with_names(
            a,
            faer::Mat::zeros(2, 1),
            faer::Mat::zeros(1, 2),
            faer::Mat::zeros(1, 1),
            crate::SignalNames::numbered(1, 1, 2),
            Timebase::Discrete { sample_time: ts },
        )
        .unwrap();
        let poles = continuous_poles(&sys).unwrap();
        assert!(poles.iter().any(|p| (p - s).norm() < 1e-9), "{poles:?}");
    }
}
