//! Specific load capacity of symmetric single-plane radial stators (spec 2.12.2).
//!
//! A stator of `n` equal poles at angles `θ_k = 2πk/n` carries, per pole, the force
//! `A_g B_k² / (2 μ0)` along the pole axis, where `A_g` is the pole-face area that the
//! force sees (the face projected on the plane normal to the pole axis). With the gap
//! flux densities `b_k = B_k/B_sat` free except for `|b_k| <= 1` and flux conservation
//! `Σ b_k = 0` (independent coils), or `b_{2m+1} = -b_{2m}` (horseshoe-paired coils,
//! which conserve flux pairwise), the limiting-performance capacity is
//! `min_u f̄(u) = α(n) A_g B_sat² / μ0` (spec 2.12.1).
//!
//! # How α(n) is computed
//!
//! For a direction `v` the support value
//! `h(v) = max_b ½ Σ b_k² cos(θ_k − ψ_v)` is an exactly solvable problem: poles with
//! `cos > 0` sit at `±1` except the weakest one (a convex function on a box slice peaks at
//! a vertex), poles with `cos < 0` absorb the flux imbalance by water-filling (least
//! `Σ |cos| b²`), poles with `cos = 0` absorb it for free. `h` is sampled and refined by
//! golden-section search over `ψ` in one symmetry sector. Because `f̄(u) <= h(u)`, the
//! minimum of `h` bounds `α` from above, and it equals `α` when the maximising flux
//! pattern at the minimising direction produces a force along that direction; the
//! result reports that alignment residual so a caller can see the certificate.
//! For the stators of the text (6 and 8 poles, the 8-pole horseshoe, 12 poles) the
//! residual is zero and the values match 2.12.1 (0.866, 1.207, 0.9239, 1.866).
//!
//! # Pole-face area
//!
//! The text prints `A_g = d_j ℓ_j cos(π f_i/n)`. The pole arc `θ_p = 2π f_i/n` spans, at
//! the journal radius, the chord `2 r_j sin(θ_p/2)`, and the radial pressure `B²/2μ0`
//! over the curved face integrates to a force along the pole axis equal to that pressure
//! times `2 r_j ℓ_j sin(θ_p/2)`. So `A_g = d_j ℓ_j sin(π f_i/n)` (the same `w = 2 r sin(π
//! f_i/n)` pole width chapter 3 uses), and `f_c = α(n) sin(π f_i/n)`. With `cos` the
//! specific capacity would grow without bound with `n` (each pole face as large as the
//! whole projected journal); with `sin` it tends to `f_i/2`, and the worked example's
//! `f_c = 0.364` (12 legs, `f_i = 0.75`) is reproduced.
//!
//! Complexity: `O(n² log n)` per support value, a few hundred support values per `α`.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::error::{DesignError, Result, check_open};

/// How the coils of a symmetric radial stator are connected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CoilArrangement {
    /// Every gap flux is independently controllable (only flux conservation binds).
    Independent,
    /// Adjacent poles `(2m, 2m+1)` form horseshoes: their gap fluxes are equal and
    /// opposite (a quadrant-cut stator or reverse-series wired pole pairs).
    HorseshoePaired,
}

/// The capacity factor `α(n)` of a symmetric stator and its certificate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CapacityFactor {
    /// Number of poles.
    pub n_poles: usize,
    /// Coil arrangement.
    pub arrangement: CoilArrangement,
    /// `α`: worst-direction capacity in units of `A_g B_sat² / μ0`.
    pub alpha: f64,
    /// Worst load direction, rad, measured from pole 0 (pole `k` at `2πk/n`).
    pub worst_direction: f64,
    /// Normalized gap flux densities `B_k/B_sat` of the optimal pattern at the worst direction.
    pub flux_pattern: Vec<f64>,
    /// `|f × u| / |f|` of that pattern: 0 proves that `alpha` is attained (not only bounded).
    pub alignment_residual: f64,
}

/// Support value and maximising flux pattern for `(n, ψ)`.
type SupportFn = fn(usize, f64) -> (f64, Vec<f64>);

fn pole_angle(n: usize, k: usize) -> f64 {
    2.0 * PI * k as f64 / n as f64
}

/// Least `Σ |a_k| b_k² / 2` with `Σ b_k = r`, `|b_k| <= 1`, over poles with `a_k <= 0`.
/// Returns the cost and the `b` values (same order as `weights`), `None` if infeasible.
fn absorb(r: f64, weights: &[f64], n_free: usize) -> Option<(f64, Vec<f64>, f64)> {
    let sign = if r < 0.0 { -1.0 } else { 1.0 };
    let mut rest = r.abs();
    let free_share = rest.min(n_free as f64);
    rest -= free_share;
    let free_each = if n_free > 0 {
        sign * free_share / n_free as f64
    } else {
        0.0
    };
    if rest <= 1e-15 {
        return Some((0.0, vec![0.0; weights.len()], free_each));
    }
    if rest > weights.len() as f64 + 1e-12 {
        return None;
    }
    let mut order: Vec<usize> = (0..weights.len()).collect();
    order.sort_by(|&i, &j| weights[i].total_cmp(&weights[j]));
    for clamped in 0..=order.len() {
        let remaining = rest - clamped as f64;
        let tail = &order[clamped..];
        if tail.is_empty() {
            if remaining.abs() > 1e-12 {
                return None;
            }
            let mut b = vec![0.0; weights.len()];
            let mut cost = 0.0;
            for &i in &order {
                b[i] = sign;
                cost += weights[i] / 2.0;
            }
            return Some((cost, b, free_each));
        }
        let inv: f64 = tail.iter().map(|&i| 1.0 / weights[i]).sum();
        let lambda = remaining / inv;
        if lambda / weights[tail[0]] <= 1.0 + 1e-12 {
            let mut b = vec![0.0; weights.len()];
            let mut cost = 0.0;
            for &i in &order[..clamped] {
                b[i] = sign;
                cost += weights[i] / 2.0;
            }
            for &i in tail {
                let v = lambda / weights[i];
                b[i] = sign * v;
                cost += weights[i] * v * v / 2.0;
            }
            return Some((cost, b, free_each));
        }
    }
    None
}

/// Golden-section maximisation of `f` on `[lo, hi]`.
fn golden_max(f: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> (f64, f64) {
    let g = (5.0_f64.sqrt() - 1.0) / 2.0;
    let mut x1 = hi - g * (hi - lo);
    let mut x2 = lo + g * (hi - lo);
    let mut f1 = f(x1);
    let mut f2 = f(x2);
    for _ in 0..120 {
        if f1 < f2 {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = f(x2);
        } else {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = f(x1);
        }
        if hi - lo < 1e-14 {
            break;
        }
    }
    let x = 0.5 * (lo + hi);
    (x, f(x))
}

/// Samples `f` on `[lo, hi]` and refines the best sample by golden section.
fn maximize_1d(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, samples: usize) -> (f64, f64) {
    let step = (hi - lo) / samples as f64;
    let mut best = (lo, f(lo));
    for i in 1..=samples {
        let x = lo + step * i as f64;
        let v = f(x);
        if v > best.1 {
            best = (x, v);
        }
    }
    let a = (best.0 - step).max(lo);
    let b = (best.0 + step).min(hi);
    let refined = golden_max(f, a, b);
    if refined.1 > best.1 { refined } else { best }
}

/// Support value and maximising pattern, independent coils.
fn support_independent(n: usize, psi: f64) -> (f64, Vec<f64>) {
    let a: Vec<f64> = (0..n).map(|k| (pole_angle(n, k) - psi).cos()).collect();
    let tol = 1e-12;
    let mut pos: Vec<usize> = (0..n).filter(|&k| a[k] > tol).collect();
    pos.sort_by(|&i, &j| a[i].total_cmp(&a[j]));
    let neg: Vec<usize> = (0..n).filter(|&k| a[k] < -tol).collect();
    let zero: Vec<usize> = (0..n).filter(|&k| a[k].abs() <= tol).collect();
    let w: Vec<f64> = neg.iter().map(|&k| -a[k]).collect();
    let mut b = vec![0.0; n];
    if pos.is_empty() {
        return (0.0, b);
    }
    let a_sum: f64 = pos.iter().map(|&k| a[k]).sum();
    let aj = a[pos[0]];
    let p = pos.len();
    let mut best: Option<(f64, usize, f64)> = None;
    for m in 0..p {
        let d = m as f64 - (p - 1 - m) as f64;
        let obj = |t: f64| -> f64 {
            match absorb(-(d + t), &w, zero.len()) {
                Some((cost, _, _)) => (a_sum - aj) / 2.0 + aj * t * t / 2.0 - cost,
                None => f64::NEG_INFINITY,
            }
        };
        let (t, v) = maximize_1d(&obj, -1.0, 1.0, 200);
        if best.is_none_or(|(bv, _, _)| v > bv) {
            best = Some((v, m, t));
        }
    }
    let Some((value, m, t)) = best else {
        return (0.0, b);
    };
    b[pos[0]] = t;
    for (idx, &k) in pos[1..].iter().enumerate() {
        b[k] = if idx < m { 1.0 } else { -1.0 };
    }
    let d = m as f64 - (p - 1 - m) as f64;
    if let Some((_, bn, free_each)) = absorb(-(d + t), &w, zero.len()) {
        for (i, &k) in neg.iter().enumerate() {
            b[k] = bn[i];
        }
        for &k in &zero {
            b[k] = free_each;
        }
    }
    (value, b)
}

/// Support value and maximising pattern, horseshoe-paired coils.
fn support_horseshoe(n: usize, psi: f64) -> (f64, Vec<f64>) {
    let mut b = vec![0.0; n];
    let mut value = 0.0;
    for m in 0..n / 2 {
        let c = (pole_angle(n, 2 * m) - psi).cos() + (pole_angle(n, 2 * m + 1) - psi).cos();
        if c > 1e-12 {
            value += c / 2.0;
            b[2 * m] = 1.0;
            b[2 * m + 1] = -1.0;
        }
    }
    (value, b)
}

fn force_of(n: usize, b: &[f64]) -> (f64, f64) {
    let mut fx = 0.0;
    let mut fy = 0.0;
    for (k, bk) in b.iter().enumerate() {
        let th = pole_angle(n, k);
        fx += 0.5 * bk * bk * th.cos();
        fy += 0.5 * bk * bk * th.sin();
    }
    (fx, fy)
}

/// The capacity factor `α(n)` (worst-direction limiting capacity over `A_g B_sat²/μ0`).
///
/// `n_poles` must be at least 3 (independent) or an even number at least 4 (horseshoe).
pub fn capacity_factor(n_poles: usize, arrangement: CoilArrangement) -> Result<CapacityFactor> {
    let (sector, support): (f64, SupportFn) = match arrangement {
        CoilArrangement::Independent => {
            if n_poles < 3 {
                return Err(DesignError::InvalidParameter {
                    field: "n_poles",
                    value: n_poles as f64,
                    valid: "at least 3 poles for independent coils",
                });
            }
            (PI / n_poles as f64, support_independent)
        }
        CoilArrangement::HorseshoePaired => {
            if n_poles < 4 || n_poles % 2 != 0 {
                return Err(DesignError::InvalidParameter {
                    field: "n_poles",
                    value: n_poles as f64,
                    valid: "an even number of poles, at least 4, for horseshoe pairs",
                });
            }
            (2.0 * PI / n_poles as f64, support_horseshoe)
        }
    };
    let neg = |psi: f64| -support(n_poles, psi).0;
    let (psi, _) = maximize_1d(&neg, 0.0, sector, 240);
    let (alpha, flux_pattern) = support(n_poles, psi);
    let (fx, fy) = force_of(n_poles, &flux_pattern);
    let norm = fx.hypot(fy);
    let alignment_residual = if norm > 0.0 {
        (fx * psi.sin() - fy * psi.cos()).abs() / norm
    } else {
        0.0
    };
    Ok(CapacityFactor {
        n_poles,
        arrangement,
        alpha,
        worst_direction: psi,
        flux_pattern,
        alignment_residual,
    })
}

/// Ratio `A_g / (d_j ℓ_j) = sin(π f_i / n)` of one pole's force-effective face area to the
/// projected journal area (see the module docs for why `sin`, not the printed `cos`).
///
/// `iron_ratio` must lie in (0, 1).
pub fn pole_area_ratio(n_poles: usize, iron_ratio: f64) -> Result<f64> {
    check_open("iron_ratio", iron_ratio, 0.0, 1.0, "0 < f_i < 1")?;
    if n_poles == 0 {
        return Err(DesignError::InvalidParameter {
            field: "n_poles",
            value: 0.0,
            valid: "at least 1",
        });
    }
    Ok((PI * iron_ratio / n_poles as f64).sin())
}

/// Specific load capacity `f_c = α(n) sin(π f_i/n)` (spec eq. 2.6), dimensionless:
/// worst-direction capacity over `B_sat² d_j ℓ_j / μ0`.
pub fn specific_capacity(
    n_poles: usize,
    iron_ratio: f64,
    arrangement: CoilArrangement,
) -> Result<f64> {
    let ratio = pole_area_ratio(n_poles, iron_ratio)?;
    Ok(capacity_factor(n_poles, arrangement)?.alpha * ratio)
}

/// Limit of `f_c` as the number of poles grows without bound: `f_i / 2` (both arrangements).
pub fn specific_capacity_limit(iron_ratio: f64) -> Result<f64> {
    check_open("iron_ratio", iron_ratio, 0.0, 1.0, "0 < f_i < 1")?;
    Ok(iron_ratio / 2.0)
}

/// Projected journal area `d_j ℓ_j`, m², that carries `capacity` N with specific capacity
/// `f_c` and saturation density `b_sat` T: `μ0 F / (B_sat² f_c)`.
pub fn required_journal_area(capacity: f64, specific_capacity: f64, b_sat: f64) -> Result<f64> {
    crate::error::check_positive("capacity", capacity)?;
    crate::error::check_positive("specific_capacity", specific_capacity)?;
    crate::error::check_positive("b_sat", b_sat)?;
    Ok(crate::MU0 * capacity / (b_sat * b_sat * specific_capacity))
}

/// One row of a specific-capacity table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpecificCapacityRow {
    /// Number of legs; `None` is the limit of infinitely many legs.
    pub n_poles: Option<usize>,
    /// `f_c` per (arrangement, iron ratio) column; `None` where the arrangement does not
    /// exist for this number of legs (odd `n` cannot be horseshoe-paired).
    pub values: Vec<Option<f64>>,
}

/// A table of specific capacities like spec Table 2.3.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpecificCapacityTable {
    /// Column headings: (arrangement, iron ratio), arrangement-major.
    pub columns: Vec<(CoilArrangement, f64)>,
    /// One row per requested leg count, then the infinite-leg limit.
    pub rows: Vec<SpecificCapacityRow>,
}

/// Builds a Table 2.3-style table for the given legs, iron ratios and arrangements.
/// Horseshoe entries are `None` for odd leg counts (no pairing) and for 4 legs (two
/// horseshoes carry no load along the line between them: α = 0).
pub fn specific_capacity_table(
    legs: &[usize],
    iron_ratios: &[f64],
    arrangements: &[CoilArrangement],
) -> Result<SpecificCapacityTable> {
    for &f in iron_ratios {
        check_open("iron_ratio", f, 0.0, 1.0, "0 < f_i < 1")?;
    }
    let columns: Vec<(CoilArrangement, f64)> = arrangements
        .iter()
        .flat_map(|&a| iron_ratios.iter().map(move |&f| (a, f)))
        .collect();
    let mut rows = Vec::with_capacity(legs.len() + 1);
    for &n in legs {
        let mut values = Vec::with_capacity(columns.len());
        for &(arr, f) in &columns {
            let applicable = match arr {
                CoilArrangement::Independent => n >= 3,
                CoilArrangement::HorseshoePaired => n >= 6 && n % 2 == 0,
            };
            values.push(if applicable {
                Some(specific_capacity(n, f, arr)?)
            } else {
                None
            });
        }
        rows.push(SpecificCapacityRow {
            n_poles: Some(n),
            values,
        });
    }
    let mut values = Vec::with_capacity(columns.len());
    for &(_, f) in &columns {
        values.push(Some(specific_capacity_limit(f)?));
    }
    rows.push(SpecificCapacityRow {
        n_poles: None,
        values,
    });
    Ok(SpecificCapacityTable { columns, rows })
}

/// The layout of spec Table 2.3: legs 3-10, 12, 16, 20, iron ratios 0.5 and 0.75,
/// independent and horseshoe coils.
pub fn table_2_3() -> Result<SpecificCapacityTable> {
    specific_capacity_table(
        &[3, 4, 5, 6, 7, 8, 9, 10, 12, 16, 20],
        &[0.5, 0.75],
        &[
            CoilArrangement::Independent,
            CoilArrangement::HorseshoePaired,
        ],
    )
}
