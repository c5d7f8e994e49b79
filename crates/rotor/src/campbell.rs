//! Campbell diagram (spec 8.1.2, issue 5 item 4): damped modes versus spin speed, each
//! mode tracked from speed to speed by the modal assurance criterion (MAC) and labelled
//! forward or backward whirl at every speed.

use num_complex::Complex64;
use rayon::prelude::*;

use crate::damped::{
    DampedMode, DampedModeOptions, EigenMethod, Whirl, continue_modes, damped_modes,
};
use crate::error::{Result, RotorError};
use crate::rotor::Rotor;

/// Largest relative eigenvalue change accepted from one speed to the next when a mode
/// is continued by Newton's method.
const CONTINUATION_JUMP: f64 = 0.05;

/// Options of [`campbell`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CampbellOptions {
    /// Number of tracked modes (lowest whirl frequency first at the first speed).
    pub count: usize,
    /// Extra modes computed at each speed so that a tracked mode whose frequency
    /// rises past a neighbour is still found; 2 by default.
    pub margin: usize,
    /// A mode at the next speed continues a track when their MAC is at least this
    /// (default 0.9). Pairs are assigned greedily by descending MAC; a track with no
    /// candidate above the threshold takes the unassigned mode nearest in `wd` and is
    /// flagged in [`Campbell::mac`] by its (low) MAC.
    pub mac_threshold: f64,
    /// The eigensolver used at each speed.
    pub method: EigenMethod,
    /// Eigenvalues with `|lambda|` at or below this are dropped (rigid-body modes).
    pub min_magnitude: f64,
    /// A full eigensolve at every `resync_every`-th speed (the first always); between
    /// them the `count + margin` modes of the previous speed are continued by Newton's
    /// method from their eigenpairs (falling back to a full solve when a mode fails to
    /// converge, jumps more than 5 % or changes shape, MAC below `mac_threshold`). A mode
    /// that enters the lowest `count + margin` from above between two full solves is
    /// picked up at the next one. 1 = a full solve at every speed, as ROSS. Default 20.
    pub resync_every: usize,
}

impl Default for CampbellOptions {
    fn default() -> Self {
        Self {
            count: 8,
            margin: 2,
            mac_threshold: 0.9,
            method: EigenMethod::Auto,
            min_magnitude: 0.1,
            resync_every: 20,
        }
    }
}

/// A Campbell diagram: `tracks[k][i]` is tracked mode `k` at `speeds[i]`.
#[derive(Debug, Clone)]
pub struct Campbell {
    /// Spin speeds, rad/s, as given.
    pub speeds: Vec<f64>,
    /// Per track, per speed: the eigenvalue.
    pub eigenvalues: Vec<Vec<Complex64>>,
    /// Per track, per speed: whirl frequency `Im lambda`, rad/s.
    pub wd: Vec<Vec<f64>>,
    /// Per track, per speed: natural frequency `|lambda|`, rad/s.
    pub wn: Vec<Vec<f64>>,
    /// Per track, per speed: logarithmic decrement.
    pub log_dec: Vec<Vec<f64>>,
    /// Per track, per speed: whirl direction.
    pub whirl: Vec<Vec<Whirl>>,
    /// Per track, per speed: MAC with the same track at the previous speed (1 at the
    /// first speed). Values below the threshold mark an assignment by frequency.
    pub mac: Vec<Vec<f64>>,
}

/// The modal assurance criterion `|a^H b|^2 / (|a|^2 |b|^2)` of two complex shapes:
/// 1 for parallel shapes, 0 for orthogonal ones. Cost O(n).
pub fn mac(a: &[Complex64], b: &[Complex64]) -> f64 {
    let (mut ab, mut aa, mut bb) = (Complex64::new(0.0, 0.0), 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        ab += x.conj() * y;
        aa += x.norm_sqr();
        bb += y.norm_sqr();
    }
    if aa == 0.0 || bb == 0.0 {
        0.0
    } else {
        ab.norm_sqr() / (aa * bb)
    }
}

/// The Campbell diagram of `rotor` over `speeds` (rad/s, any order; tracked in the order
/// given).
///
/// At each speed the lowest `count + margin` damped modes are computed with
/// [`damped_modes`]; the first speed's lowest `count` start the tracks, and each later
/// speed continues every track with the mode of highest MAC (see
/// [`CampbellOptions::mac_threshold`]). Whirl labels are those of [`Whirl`] at each speed.
///
/// Errors: no speeds, a non-finite speed, `count` 0, a MAC threshold outside [0, 1],
/// fewer modes than `count` at some speed, and the errors of [`damped_modes`].
///
/// Cost: one [`damped_modes`] per `resync_every` speeds, O((count + margin) n b^2)
/// Newton continuation at the others, plus O((count + margin)^2 n) for the MACs. The
/// stretches between full solves are independent and run in parallel (rayon), as do
/// the modes of one continuation step; the result is that of a sequential sweep.
pub fn campbell(rotor: &Rotor, speeds: &[f64], options: &CampbellOptions) -> Result<Campbell> {
    if speeds.is_empty() {
        return Err(RotorError::InvalidOption {
            option: "speeds",
            value: 0.0,
            valid: "at least one speed".into(),
        });
    }
    if let Some(&bad) = speeds.iter().find(|s| !s.is_finite()) {
        return Err(RotorError::InvalidOption {
            option: "speeds",
            value: bad,
            valid: "finite".into(),
        });
    }
    if !(0.0..=1.0).contains(&options.mac_threshold) {
        return Err(RotorError::InvalidOption {
            option: "mac_threshold",
            value: options.mac_threshold,
            valid: "in [0, 1]".into(),
        });
    }
    let per_speed = DampedModeOptions {
        count: options.count + options.margin,
        method: options.method,
        min_magnitude: options.min_magnitude,
    };
    if options.count == 0 {
        return Err(RotorError::InvalidOption {
            option: "count",
            value: 0.0,
            valid: ">= 1".into(),
        });
    }
    // A rotor with n free DOFs has n conjugate pairs at most.
    let n = rotor.free_dofs().len();
    if options.count > n {
        return Err(RotorError::InvalidOption {
            option: "count",
            value: options.count as f64,
            valid: format!(
                "at most {n}: the rotor has {n} free DOFs, so at most {n} whirl modes (conjugate pairs)"
            ),
        });
    }
    // Every speed keeps the shapes of count + margin modes until tracked.
    let shape_bytes = (rotor.ndof() as u64)
        .saturating_mul(std::mem::size_of::<Complex64>() as u64 + 8)
        .saturating_add(std::mem::size_of::<DampedMode>() as u64);
    crate::error::check_memory(
        &format!(
            "the Campbell diagram over {} speeds with {} modes each",
            speeds.len(),
            per_speed.count
        ),
        rotor.ndof(),
        rotor.shaft().len(),
        shape_bytes
            .saturating_mul(per_speed.count as u64)
            .saturating_mul(speeds.len() as u64),
    )?;
    let k = options.count;
    let mut out = Campbell {
        speeds: speeds.to_vec(),
        eigenvalues: vec![Vec::with_capacity(speeds.len()); k],
        wd: vec![Vec::with_capacity(speeds.len()); k],
        wn: vec![Vec::with_capacity(speeds.len()); k],
        log_dec: vec![Vec::with_capacity(speeds.len()); k],
        whirl: vec![Vec::with_capacity(speeds.len()); k],
        mac: vec![Vec::with_capacity(speeds.len()); k],
    };
    let resync = options.resync_every.max(1);
    // Every `resync`-th speed starts afresh with a full solve and nothing carries over
    // from the speeds before it, so the segments between full solves are independent:
    // they run in parallel (rayon), and the tracking below is sequential. The modes
    // are therefore the same as in a sequential sweep.
    let segments: Vec<Result<Vec<Vec<DampedMode>>>> = speeds
        .par_chunks(resync)
        .map(|segment| segment_modes(rotor, segment, &per_speed, options.mac_threshold))
        .collect();
    let mut previous: Vec<DampedMode> = Vec::new();
    let mut at = speeds.iter();
    for segment in segments {
        for (modes, &speed) in segment?.into_iter().zip(&mut at) {
            if modes.len() < k {
                return Err(RotorError::InvalidOption {
                    option: "count",
                    value: k as f64,
                    valid: format!(
                        "at most {}: the rotor has {} whirl modes with |lambda| above {} rad/s at {speed} rad/s (rigid-body modes below it are dropped)",
                        modes.len(),
                        modes.len(),
                        options.min_magnitude
                    ),
                });
            }
            track(&mut out, &mut previous, modes, k, options.mac_threshold);
        }
    }
    Ok(out)
}

/// The modes at each speed of one segment: a full solve at its first speed, then
/// Newton continuation from speed to speed (with a full solve whenever it fails).
fn segment_modes(
    rotor: &Rotor,
    speeds: &[f64],
    per_speed: &DampedModeOptions,
    mac_threshold: f64,
) -> Result<Vec<Vec<DampedMode>>> {
    let mut all = Vec::with_capacity(speeds.len());
    // the modes of the last speed, and (when they were continued from the speed before)
    // their eigenvalues there, for a linear extrapolation of the Newton seeds
    let mut last_all: Vec<DampedMode> = Vec::new();
    let mut before: Option<(f64, Vec<Complex64>)> = None;
    let mut last_speed = 0.0;
    for (i, &speed) in speeds.iter().enumerate() {
        let continued = if i == 0 || last_all.len() < per_speed.count {
            None
        } else {
            let seeds: Vec<Complex64> = match &before {
                Some((s0, l0)) if *s0 != last_speed => last_all
                    .iter()
                    .zip(l0)
                    .map(|(m, &l)| {
                        m.eigenvalue
                            + (m.eigenvalue - l) * ((speed - last_speed) / (last_speed - s0))
                    })
                    .collect(),
                _ => last_all.iter().map(|m| m.eigenvalue).collect(),
            };
            continue_modes(
                rotor,
                speed,
                &last_all,
                &seeds,
                CONTINUATION_JUMP,
                mac_threshold,
            )
        };
        let was_continued = continued.is_some();
        let modes = match continued {
            Some(m) => m,
            None => damped_modes(rotor, speed, per_speed)?.modes,
        };
        // an extrapolation needs the same modes in the same order at both speeds
        before =
            was_continued.then(|| (last_speed, last_all.iter().map(|m| m.eigenvalue).collect()));
        last_all = modes.clone();
        last_speed = speed;
        all.push(modes);
    }
    Ok(all)
}

/// Appends one speed's `modes` to the tracks of `out`, continuing `previous`.
fn track(
    out: &mut Campbell,
    previous: &mut Vec<DampedMode>,
    modes: Vec<DampedMode>,
    k: usize,
    threshold: f64,
) {
    let (chosen, macs) = if previous.is_empty() {
        ((0..k).collect::<Vec<_>>(), vec![1.0; k])
    } else {
        assign(previous, &modes, threshold)
    };
    let mut next = Vec::with_capacity(k);
    for (t, (&j, &m)) in chosen.iter().zip(&macs).enumerate() {
        let mode = &modes[j];
        out.eigenvalues[t].push(mode.eigenvalue);
        out.wd[t].push(mode.wd);
        out.wn[t].push(mode.wn);
        out.log_dec[t].push(mode.log_dec);
        out.whirl[t].push(mode.whirl);
        out.mac[t].push(m);
        next.push(mode.clone());
    }
    *previous = next;
}

/// For each previous track, the index of its continuation among `modes` and the MAC.
fn assign(previous: &[DampedMode], modes: &[DampedMode], threshold: f64) -> (Vec<usize>, Vec<f64>) {
    let k = previous.len();
    let mut scores = Vec::with_capacity(k * modes.len());
    for (t, p) in previous.iter().enumerate() {
        for (j, m) in modes.iter().enumerate() {
            scores.push((mac(&p.shape, &m.shape), t, j));
        }
    }
    scores.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap_or(std::cmp::Ordering::Equal));
    let mut chosen = vec![usize::MAX; k];
    let mut macs = vec![0.0; k];
    let mut taken = vec![false; modes.len()];
    for &(s, t, j) in &scores {
        if s < threshold {
            break;
        }
        if chosen[t] == usize::MAX && !taken[j] {
            chosen[t] = j;
            macs[t] = s;
            taken[j] = true;
        }
    }
    for t in 0..k {
        if chosen[t] != usize::MAX {
            continue;
        }
        let wd = previous[t].wd;
        let best = (0..modes.len()).filter(|&j| !taken[j]).min_by(|&a, &b| {
            (modes[a].wd - wd)
                .abs()
                .partial_cmp(&(modes[b].wd - wd).abs())
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        if let Some(j) = best {
            chosen[t] = j;
            macs[t] = mac(&previous[t].shape, &modes[j].shape);
            taken[j] = true;
        }
    }
    (chosen, macs)
}
