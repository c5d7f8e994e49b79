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
//! By the general capacity solver of `ambkit-magnetics` (a certified branch and bound,
//! see `ambkit_magnetics::capacity`) on the stator's magnetic network, at limiting
//! performance with free or horseshoe-coupled coils: one problem, the same numbers as
//! `ambkit actuator capacity` on that stator. The worst direction is searched over the
//! fundamental domain of the stator's symmetry group: the dihedral group of the `n`
//! poles, domain `[0, π/n]` from pole 0 to the bisector, for independent coils; the
//! dihedral group of the `n/2` pairs, domain `[π/n, 3π/n]` from the bisector of pair 0
//! to the line between pairs 0 and 1, for horseshoe pairs (a domain that misses the
//! between-pairs line misses the worst direction of 12- and 20-pole horseshoe stators).
//! A grid of that domain is refined by continuous minimization of the certified
//! capacity; the result carries the certificate, so a value that is only a bound is
//! never reported as the capacity.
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
//! Complexity: about seventy certified directions per `α`, each one relaxation for the
//! stators whose dual is tight and tens to hundreds of branch-and-bound boxes otherwise.

use ambkit_magnetics::MU0;
use ambkit_magnetics::builders::{HeteropolarParams, heteropolar};
use ambkit_magnetics::capacity::{
    CapacityMode, CapacityOptions, CapacityProblem, Certificate, horseshoe_pairs,
};
use rayon::prelude::*;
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
    /// Upper bound on `α` that certifies it (equal to `alpha` within the solver's
    /// tolerance when `proven`).
    pub bound: f64,
    /// Whether `alpha` is proven optimal (by duality or branch and bound); when false it
    /// is the best pattern found and the true value lies in `[alpha, bound]`.
    pub proven: bool,
    /// Worst load direction, rad, measured from pole 0 (pole `k` at `2πk/n`).
    pub worst_direction: f64,
    /// Normalized gap flux densities `B_k/B_sat` of the optimal pattern at the worst direction.
    pub flux_pattern: Vec<f64>,
    /// `|f × u| / |f|` of that pattern: 0 proves that `alpha` is attained (not only bounded).
    pub alignment_residual: f64,
}

/// Grid points of the symmetry domain before the continuous refinement.
const DOMAIN_SAMPLES: usize = 9;

/// The most poles of a stator that sizing and the capacity factor accept. Radial
/// bearings have 3 to a few dozen poles; 200 (0.3 s to size) is far beyond any built,
/// while a mistyped 1000 ran the certified capacity search for minutes.
pub const MAX_POLES: usize = 200;

/// The capacity factor `α(n)` (worst-direction limiting capacity over `A_g B_sat²/μ0`).
///
/// `n_poles` must be from 3 (independent) or an even number from 4 (horseshoe) to
/// [`MAX_POLES`].
pub fn capacity_factor(n_poles: usize, arrangement: CoilArrangement) -> Result<CapacityFactor> {
    let n = n_poles as f64;
    if n_poles > MAX_POLES {
        return Err(DesignError::InvalidParameter {
            field: "n_poles",
            value: n,
            valid: "at most 200 poles",
        });
    }
    let (from, to) = match arrangement {
        CoilArrangement::Independent => {
            if n_poles < 3 {
                return Err(DesignError::InvalidParameter {
                    field: "n_poles",
                    value: n,
                    valid: "at least 3 poles for independent coils",
                });
            }
            (0.0, PI / n)
        }
        CoilArrangement::HorseshoePaired => {
            if n_poles < 4 || n_poles % 2 != 0 {
                return Err(DesignError::InvalidParameter {
                    field: "n_poles",
                    value: n,
                    valid: "an even number of poles, at least 4, for horseshoe pairs",
                });
            }
            (PI / n, 3.0 * PI / n)
        }
    };
    // Any gap, area and turns: α is the capacity in units of A_g B_sat² / μ0.
    let stator = heteropolar(&HeteropolarParams::symmetric(n_poles, 0.0, 1e-3, 1e-4, 1.0))?;
    let mut options = CapacityOptions::new(CapacityMode::Limiting, 1.0);
    if arrangement == CoilArrangement::HorseshoePaired {
        options.coil_coupling = Some(horseshoe_pairs(n_poles)?);
    }
    let problem = CapacityProblem::new(&stator.network, None, &options)?;
    let worst = problem.worst_between(from, to, DOMAIN_SAMPLES)?;
    let unit = 1e-4 / MU0;
    let (fx, fy) = (worst.force[0], worst.force[1]);
    let norm = fx.hypot(fy);
    let psi = worst.direction;
    let alignment_residual = if norm > 0.0 {
        (fx * psi.sin() - fy * psi.cos()).abs() / norm
    } else {
        0.0
    };
    Ok(CapacityFactor {
        n_poles,
        arrangement,
        alpha: worst.capacity / unit,
        bound: worst.bound / unit,
        proven: worst.certificate != Certificate::Unproven,
        worst_direction: psi,
        flux_pattern: worst.flux_density,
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
    /// Per column, whether the value is proven optimal ([`CapacityFactor::proven`]);
    /// false marks a best pattern found whose bound did not close.
    pub proven: Vec<bool>,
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
    // One certified α per (legs, arrangement), in parallel over the rows.
    let factors = legs
        .par_iter()
        .map(|&n| {
            arrangements
                .iter()
                .map(|&arr| {
                    let applicable = match arr {
                        CoilArrangement::Independent => n >= 3,
                        CoilArrangement::HorseshoePaired => n >= 6 && n % 2 == 0,
                    };
                    applicable.then(|| capacity_factor(n, arr)).transpose()
                })
                .collect::<Result<Vec<_>>>()
        })
        .collect::<Result<Vec<_>>>()?;
    let mut rows = Vec::with_capacity(legs.len() + 1);
    for (&n, row) in legs.iter().zip(&factors) {
        let mut values = Vec::with_capacity(columns.len());
        let mut proven = Vec::with_capacity(columns.len());
        for &(arr, f) in &columns {
            let factor = arrangements
                .iter()
                .position(|&a| a == arr)
                .and_then(|i| row[i].as_ref());
            match factor {
                Some(c) => {
                    values.push(Some(c.alpha * pole_area_ratio(n, f)?));
                    proven.push(c.proven);
                }
                None => {
                    values.push(None);
                    proven.push(true);
                }
            }
        }
        rows.push(SpecificCapacityRow {
            n_poles: Some(n),
            values,
            proven,
        });
    }
    let mut values = Vec::with_capacity(columns.len());
    for &(_, f) in &columns {
        values.push(Some(specific_capacity_limit(f)?));
    }
    rows.push(SpecificCapacityRow {
        n_poles: None,
        proven: vec![true; values.len()],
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
