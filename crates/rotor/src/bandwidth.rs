//! Bandwidth sweep (spec 8.15-8.16, fig. 8.19): the leading closed-loop modes versus
//! the frequency of an added first-order roll-off pole in the controllers, and the
//! stability boundary where the least-stable mode crosses the imaginary axis.
//!
//! The closed loop is rebuilt per pole frequency by a caller-supplied closure
//! (`Fn(pole_hz) -> Result<ClosedLoop>`), which keeps the sweep independent of how the
//! system is put together; [`with_rolloff`] appends the roll-off pole to a set of axis
//! controllers, so a typical closure is
//! `|hz| assemble(&model, &sensors, &actuators, &with_rolloff(&controllers, hz)?)`.

use std::f64::consts::PI;

use num_complex::Complex64;
use rayon::prelude::*;

use ambkit_lti::interconnect::series;

use crate::closed_loop::ClosedLoop;
use crate::controller::{AxisController, ControlLaw, rolloff};
use crate::error::{Result, RotorError};

/// Options of [`bandwidth_sweep`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BandwidthSweepOptions {
    /// Lowest roll-off pole frequency, Hz (finite, > 0).
    pub pole_min_hz: f64,
    /// Highest roll-off pole frequency, Hz (> `pole_min_hz`).
    pub pole_max_hz: f64,
    /// Number of log-spaced sweep points (>= 2).
    pub points: usize,
    /// Number of leading (least-stable) modes reported per point (>= 1).
    pub modes: usize,
    /// Relative width in pole frequency at which the boundary bisection stops
    /// (finite, in (0, 0.1]).
    pub tolerance: f64,
}

impl Default for BandwidthSweepOptions {
    fn default() -> Self {
        Self {
            pole_min_hz: 100.0,
            pole_max_hz: 100e3,
            points: 61,
            modes: 6,
            tolerance: 1e-6,
        }
    }
}

/// One closed-loop root (a real root or the upper member of a complex pair).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ClosedLoopRoot {
    /// Real part, 1/s (positive: unstable).
    pub real: f64,
    /// Imaginary part >= 0, rad/s.
    pub imaginary: f64,
    /// Damped frequency `imaginary / 2 pi`, Hz.
    pub frequency_hz: f64,
    /// Damping ratio `-real / |root|` (0 for a root at the origin).
    pub damping_ratio: f64,
}

/// The closed loop at one roll-off pole frequency.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BandwidthPoint {
    /// The roll-off pole frequency, Hz.
    pub pole_hz: f64,
    /// The leading roots, largest real part first.
    pub leading: Vec<ClosedLoopRoot>,
    /// The largest real part of all closed-loop roots, 1/s.
    pub max_real: f64,
    /// True when every root has a negative real part beyond the tolerance of
    /// [`ambkit_lti::stability`] (a marginal loop is not stable).
    pub stable: bool,
}

/// A pole frequency where the stability changes, located by bisection.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StabilityBoundary {
    /// The boundary pole frequency, Hz (geometric midpoint of the final bracket).
    pub pole_hz: f64,
    /// Bracket of the boundary, Hz: `[low, high]`.
    pub bracket_hz: [f64; 2],
    /// True when the closed loop is stable just above the boundary (and unstable
    /// just below), false for the opposite crossing.
    pub stable_above: bool,
    /// The least-stable root at the stable end of the bracket.
    pub critical_root: ClosedLoopRoot,
}

/// The result of [`bandwidth_sweep`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BandwidthSweep {
    /// The sweep points, ascending pole frequency.
    pub points: Vec<BandwidthPoint>,
    /// Every stability change between neighbouring sweep points, ascending.
    pub boundaries: Vec<StabilityBoundary>,
}

/// The controllers with a unit-DC-gain first-order roll-off `1 / (s / (2 pi hz) + 1)`
/// appended to each law (a factor for transfer-function laws, a series connection for
/// state-space laws, a design factor for digital controllers).
///
/// Errors: a non-positive or non-finite `pole_hz`; a law that cannot be put in series.
pub fn with_rolloff(controllers: &[AxisController], pole_hz: f64) -> Result<Vec<AxisController>> {
    let filter = rolloff(pole_hz)?;
    controllers
        .iter()
        .map(|c| {
            let law = match &c.law {
                ControlLaw::Factors(f) => {
                    let mut f = f.clone();
                    f.push(filter.clone());
                    ControlLaw::Factors(f)
                }
                ControlLaw::StateSpace(ss) => {
                    ControlLaw::StateSpace(Box::new(series(ss, &filter.to_state_space()?)?))
                }
                ControlLaw::Digital(d) => {
                    let mut d = d.clone();
                    d.design.push(filter.clone());
                    ControlLaw::Digital(d)
                }
            };
            Ok(AxisController { law, ..c.clone() })
        })
        .collect()
}

fn root(l: Complex64) -> ClosedLoopRoot {
    let w = l.norm();
    ClosedLoopRoot {
        real: l.re,
        imaginary: l.im.abs(),
        frequency_hz: l.im.abs() / (2.0 * PI),
        damping_ratio: if w > 0.0 { -l.re / w } else { 0.0 },
    }
}

fn evaluate<F>(build: &F, pole_hz: f64, modes: usize) -> Result<BandwidthPoint>
where
    F: Fn(f64) -> Result<ClosedLoop>,
{
    let cl = build(pole_hz)?;
    let eig = ambkit_lti::eigen::eigenvalues(cl.system.a())?;
    let stability = ambkit_lti::stability::overall(&ambkit_lti::stability::classify(
        &eig,
        &ambkit_lti::stability::StabilityTolerance::for_matrix(cl.system.a(), &eig),
    ));
    let mut roots: Vec<Complex64> = eig.into_iter().filter(|l| l.im >= 0.0).collect();
    roots.sort_by(|a, b| b.re.total_cmp(&a.re));
    let max_real = roots.first().map_or(f64::NEG_INFINITY, |l| l.re);
    Ok(BandwidthPoint {
        pole_hz,
        leading: roots.iter().take(modes).map(|&l| root(l)).collect(),
        max_real,
        stable: stability.is_stable(),
    })
}

/// Sweeps the roll-off pole frequency (spec 8.15-8.16, fig. 8.19): at each of
/// `options.points` log-spaced frequencies the closed loop `build(pole_hz)` is built
/// and its eigenvalues computed (in parallel over points, rayon); between neighbouring
/// points of different stability the boundary is bisected in `log(pole_hz)` down to
/// `options.tolerance`.
///
/// Cost: one closure call and one eigenvalue problem (~10 n^3) per sweep point and per
/// bisection step (about `log2(ratio / tolerance)` steps per boundary).
///
/// Errors: invalid options (each named); any error of `build`.
pub fn bandwidth_sweep<F>(build: F, options: &BandwidthSweepOptions) -> Result<BandwidthSweep>
where
    F: Fn(f64) -> Result<ClosedLoop> + Sync,
{
    let (lo, hi) = (options.pole_min_hz, options.pole_max_hz);
    crate::csmap::check_log_sweep(
        ["pole_min_hz", "pole_max_hz"],
        (lo, hi),
        "Hz",
        options.points,
        options.modes,
    )?;
    let tol = options.tolerance;
    if !(tol.is_finite() && tol > 0.0 && tol <= 0.1) {
        return Err(RotorError::InvalidOption {
            option: "tolerance",
            value: tol,
            valid: "finite, > 0 and <= 0.1 (relative)".into(),
        });
    }
    let poles = crate::csmap::log_spaced(lo, hi, options.points);
    let points: Vec<BandwidthPoint> = poles
        .par_iter()
        .map(|&p| evaluate(&build, p, options.modes))
        .collect::<Result<_>>()?;
    let mut boundaries = Vec::new();
    for w in points.windows(2) {
        if w[0].stable == w[1].stable {
            continue;
        }
        let (mut a, mut b) = (w[0].pole_hz, w[1].pole_hz);
        let stable_above = w[1].stable;
        let mut at_stable = if stable_above {
            w[1].clone()
        } else {
            w[0].clone()
        };
        while b / a - 1.0 > tol {
            let mid = (a * b).sqrt();
            let pt = evaluate(&build, mid, 1)?;
            // keep the bracket [a, b] with the unstable/stable ends as at the start
            if pt.stable == stable_above {
                b = mid;
            } else {
                a = mid;
            }
            if pt.stable {
                at_stable = pt;
            }
        }
        let critical = at_stable
            .leading
            .first()
            .copied()
            .unwrap_or(ClosedLoopRoot {
                real: at_stable.max_real,
                imaginary: 0.0,
                frequency_hz: 0.0,
                damping_ratio: 0.0,
            });
        boundaries.push(StabilityBoundary {
            pole_hz: (a * b).sqrt(),
            bracket_hz: [a, b],
            stable_above,
            critical_root: critical,
        });
    }
    Ok(BandwidthSweep { points, boundaries })
}
