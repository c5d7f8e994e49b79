//! Stator iron geometry of symmetric radial actuators (spec 3.3-3.4, 5.2-5.4).
//!
//! Symbols (spec 3.3): `r_r` shaft radius, `r_j` journal radius, `g` gap, `r_p = r_j + g`
//! pole-face radius, `w` pole width, `ℓ` axial length, `r_c` coil-space radius, `r_s`
//! stator outer radius, `n_p` poles, `f_i` iron ratio, `γ` flux splitting (0.5 with
//! splitting, 1 without).
//!
//! Rules (spec 3.4): back iron `r_j − r_r >= γ w` with `w = 2 r_p sin(π f_i/n_p)`, hence
//! `r_j >= (r_r + 2γ g s)/(1 − 2γ s)`, `s = sin(π f_i/n_p)`; `ℓ = A_g / w`; coil space
//! from the available area; `r_s = r_c + γ w`.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::error::{DesignError, Result, check_open, check_positive};

/// Inputs of the stator iron construction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StatorParams {
    /// Number of poles `n_p` (>= 3).
    pub n_poles: usize,
    /// Iron ratio `f_i`, in (0, 1).
    pub iron_ratio: f64,
    /// Nominal air gap `g`, m.
    pub gap: f64,
    /// Rotor shaft radius `r_r`, m (>= 0).
    pub shaft_radius: f64,
    /// Flux splitting `γ`, in (0, 1]: 0.5 with flux splitting, 1 without.
    pub flux_splitting: f64,
    /// Required gap (pole-face) area `A_g`, m².
    pub gap_area: f64,
}

impl StatorParams {
    fn validate(&self) -> Result<()> {
        if self.n_poles < 3 {
            return Err(DesignError::InvalidParameter {
                field: "n_poles",
                value: self.n_poles as f64,
                valid: "at least 3",
            });
        }
        check_open("iron_ratio", self.iron_ratio, 0.0, 1.0, "0 < f_i < 1")?;
        check_positive("gap", self.gap)?;
        crate::error::check_non_negative("shaft_radius", self.shaft_radius)?;
        if !(self.flux_splitting > 0.0 && self.flux_splitting <= 1.0) {
            return Err(DesignError::InvalidParameter {
                field: "flux_splitting",
                value: self.flux_splitting,
                valid: "0 < γ <= 1 (0.5 with flux splitting, 1 without)",
            });
        }
        check_positive("gap_area", self.gap_area)
    }

    fn s(&self) -> f64 {
        (PI * self.iron_ratio / self.n_poles as f64).sin()
    }
}

/// Smallest journal radius `r_j`, m, that keeps the journal iron below saturation before the
/// poles (spec 3.4 rule 1): `(r_r + 2γ g s) / (1 − 2γ s)`.
pub fn min_journal_radius(params: &StatorParams) -> Result<f64> {
    params.validate()?;
    let s = params.s();
    let denom = 1.0 - 2.0 * params.flux_splitting * s;
    if denom <= 0.0 {
        return Err(DesignError::Infeasible {
            what: format!(
                "back-iron rule r_j - r_r >= γ w has no solution: 2 γ sin(π f_i/n_p) = {:.4} >= 1; \
                 lower iron_ratio or flux_splitting",
                2.0 * params.flux_splitting * s
            ),
        });
    }
    Ok((params.shaft_radius + 2.0 * params.flux_splitting * params.gap * s) / denom)
}

/// Pole iron of a stator: journal radius, pole width, axial length.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PoleGeometry {
    /// Journal radius `r_j`, m.
    pub journal_radius: f64,
    /// Pole-face radius `r_p = r_j + g`, m.
    pub pole_radius: f64,
    /// Pole width `w = 2 r_p sin(π f_i/n_p)`, m.
    pub pole_width: f64,
    /// Axial length `ℓ = A_g / w`, m.
    pub axial_length: f64,
}

/// Pole width, m, at journal radius `journal_radius` (spec 3.4).
pub fn pole_width(params: &StatorParams, journal_radius: f64) -> Result<f64> {
    params.validate()?;
    check_positive("journal_radius", journal_radius)?;
    Ok(2.0 * (journal_radius + params.gap) * params.s())
}

/// Pole geometry at a chosen journal radius (`None`: the minimum of the back-iron rule).
/// A chosen radius below the minimum is an error.
pub fn pole_geometry(params: &StatorParams, journal_radius: Option<f64>) -> Result<PoleGeometry> {
    let r_min = min_journal_radius(params)?;
    let r_j = match journal_radius {
        None => r_min,
        Some(r) => {
            check_positive("journal_radius", r)?;
            if r < r_min * (1.0 - 1e-12) {
                return Err(DesignError::Infeasible {
                    what: format!(
                        "journal_radius {r} m is below the back-iron minimum {r_min} m (r_j - r_r >= γ w)"
                    ),
                });
            }
            r
        }
    };
    let w = pole_width(params, r_j)?;
    Ok(PoleGeometry {
        journal_radius: r_j,
        pole_radius: r_j + params.gap,
        pole_width: w,
        axial_length: params.gap_area / w,
    })
}

/// Iron ratio, in (0, 1), that makes the journal square (`ℓ = 2 r_j`) at the back-iron
/// minimum radius, found by bisection (the length falls and the diameter grows with `f_i`).
pub fn square_journal_iron_ratio(params: &StatorParams) -> Result<f64> {
    let mismatch = |f: f64| -> Result<f64> {
        let p = StatorParams {
            iron_ratio: f,
            ..*params
        };
        let g = pole_geometry(&p, None)?;
        Ok(g.axial_length - 2.0 * g.journal_radius)
    };
    let mut lo = 1e-6;
    // largest f_i for which the back-iron rule is solvable
    let mut hi = (params.n_poles as f64 / PI * (0.5 / params.flux_splitting).min(1.0).asin())
        .min(1.0)
        * (1.0 - 1e-9);
    if mismatch(lo)? < 0.0 || mismatch(hi)? > 0.0 {
        return Err(DesignError::Infeasible {
            what: "no iron ratio in (0, 1) gives a square journal (length = diameter)".to_string(),
        });
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mismatch(mid)? > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// How the coils fill the slot between poles (spec fig. 3.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum CoilPacking {
    /// Wound in place, filling half of each slot out to the coil-space radius:
    /// `A_v = (r_c² π/n − r_p² tan(π/n) − (r_c − r_p) w) / 2`.
    FullyPacked,
    /// Pre-wound, slid over the pole: a rectangle of width `r_p tan(π/n) − w/2`:
    /// `A_v = (r_p tan(π/n) − w/2)(r_c − r_p)`.
    Removable,
}

/// Available coil area `A_v`, m², per coil side at coil-space radius `coil_radius`.
pub fn available_coil_area(
    packing: CoilPacking,
    n_poles: usize,
    pole: &PoleGeometry,
    coil_radius: f64,
) -> Result<f64> {
    check_positive("coil_radius", coil_radius)?;
    let n = n_poles as f64;
    let rp = pole.pole_radius;
    let w = pole.pole_width;
    Ok(match packing {
        CoilPacking::FullyPacked => {
            (coil_radius * coil_radius * PI / n - rp * rp * (PI / n).tan() - (coil_radius - rp) * w)
                / 2.0
        }
        CoilPacking::Removable => (rp * (PI / n).tan() - w / 2.0) * (coil_radius - rp),
    })
}

/// Coil-space radius `r_c`, m, whose available area equals `coil_area` (spec 3.4 rule 3,
/// with `A_v = η A_c` folded into `coil_area`).
pub fn coil_space_radius(
    packing: CoilPacking,
    n_poles: usize,
    pole: &PoleGeometry,
    coil_area: f64,
) -> Result<f64> {
    check_positive("coil_area", coil_area)?;
    if n_poles < 3 {
        return Err(DesignError::InvalidParameter {
            field: "n_poles",
            value: n_poles as f64,
            valid: "at least 3",
        });
    }
    let n = n_poles as f64;
    let rp = pole.pole_radius;
    let w = pole.pole_width;
    match packing {
        CoilPacking::FullyPacked => {
            // (π/n) r² − w r + (w r_p − r_p² tan(π/n) − 2 A) = 0, larger root
            let a = PI / n;
            let c = w * rp - rp * rp * (PI / n).tan() - 2.0 * coil_area;
            let disc = w * w - 4.0 * a * c;
            if disc < 0.0 {
                return Err(DesignError::Infeasible {
                    what: "fully packed coil area equation has no real root".into(),
                });
            }
            Ok((w + disc.sqrt()) / (2.0 * a))
        }
        CoilPacking::Removable => {
            let width = rp * (PI / n).tan() - w / 2.0;
            if width <= 0.0 {
                return Err(DesignError::Infeasible {
                    what: format!(
                        "removable coils do not fit: slot half-width r_p tan(π/n) - w/2 = {width} m <= 0; lower iron_ratio"
                    ),
                });
            }
            Ok(rp + coil_area / width)
        }
    }
}

/// Stator outer radius `r_s = r_c + γ w`, m (spec 3.4 rule 4).
pub fn outer_radius(coil_radius: f64, flux_splitting: f64, pole_width: f64) -> Result<f64> {
    check_positive("coil_radius", coil_radius)?;
    check_positive("flux_splitting", flux_splitting)?;
    check_positive("pole_width", pole_width)?;
    Ok(coil_radius + flux_splitting * pole_width)
}

/// Upper limit of the iron ratio from the leakage rule `2π(r_j + g)(1 − f_i) > 3 g`
/// (Table 3.3): `1 − 3 g / (2π (r_j + g))`.
pub fn leakage_iron_ratio_limit(journal_radius: f64, gap: f64) -> Result<f64> {
    check_positive("journal_radius", journal_radius)?;
    check_positive("gap", gap)?;
    Ok(1.0 - 3.0 * gap / (2.0 * PI * (journal_radius + gap)))
}

/// Journal speed measures: surface speed and DN number.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JournalSpeed {
    /// Surface speed `Ω r_j`, m/s.
    pub surface_speed: f64,
    /// DN number: journal diameter in mm times speed in rpm.
    pub dn: f64,
    /// Whether both are within the given limits.
    pub within_limits: bool,
}

/// Surface speed and DN of a journal of radius `journal_radius` m at `speed` rad/s, checked
/// against `max_surface_speed` m/s and `max_dn` (mm·rpm). The text suggests about 200 m/s
/// and 2e6 to 3.8e6 DN for silicon iron (spec 5.2, Table 3.2).
pub fn journal_speed(
    journal_radius: f64,
    speed: f64,
    max_surface_speed: f64,
    max_dn: f64,
) -> Result<JournalSpeed> {
    check_positive("journal_radius", journal_radius)?;
    crate::error::check_non_negative("speed", speed)?;
    check_positive("max_surface_speed", max_surface_speed)?;
    check_positive("max_dn", max_dn)?;
    let surface_speed = speed * journal_radius;
    let rpm = speed * 60.0 / (2.0 * PI);
    let dn = 2.0 * journal_radius * 1000.0 * rpm;
    // A finite but absurd speed (1e308 rpm) overflows the DN: refused, not reported
    // as an infinite DN.
    if !(surface_speed.is_finite() && dn.is_finite()) {
        return Err(DesignError::InvalidParameter {
            field: "speed",
            value: speed,
            valid: "a speed whose journal DN (diameter in mm times rpm) is finite",
        });
    }
    Ok(JournalSpeed {
        surface_speed,
        dn,
        within_limits: surface_speed <= max_surface_speed && dn <= max_dn,
    })
}

/// Material densities for the weight estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Densities {
    /// Stator iron, kg/m³ (vanadium permendur ≈ 8120; silicon iron ≈ 7650).
    pub stator_iron: f64,
    /// Journal iron, kg/m³.
    pub journal: f64,
    /// Copper, kg/m³ (≈ 8960). Only the copper fraction of the coil is weighed.
    pub copper: f64,
}

impl Default for Densities {
    fn default() -> Self {
        Self {
            stator_iron: 8120.0,
            journal: 8120.0,
            copper: 8960.0,
        }
    }
}

/// Weights and package of a completed radial bearing (spec 3.2 Table 3.2, 5.3.6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BearingMass {
    /// Stator iron: back-iron ring `π(r_s² − r_c²) ℓ` plus poles `n w (r_c − r_p) ℓ`, kg.
    pub stator_iron: f64,
    /// All coils: `n k_cu ρ_cu A_c l_turn`, kg: each coil is a bundle of cross-section
    /// `A_c` (one coil side) swept along its mean turn. The coil wraps the pole (width
    /// `w`, axial length `ℓ`) with a side of thickness `t = A_c/(r_c − r_p)` on each
    /// flank of the pole (the half slot of spec 3.4/5.3.5, `r_p tan(π/n) − w/2` wide
    /// for removable coils) and end turns of the same thickness beyond each end of the
    /// iron, so the turn through the coil-side centres is the rectangle
    /// `(w + t) × (ℓ + t)`: `l_turn = 2(ℓ + w + 2t)`.
    pub coils: f64,
    /// Journal `π ρ ℓ (r_j² − r_r²)`, kg.
    pub journal: f64,
    /// Sum, kg.
    pub total: f64,
    /// Axial length with the coil end turns `ℓ + 2t`, m.
    pub axial_length: f64,
    /// Envelope volume `π r_s² (ℓ + 2t)`, m³.
    pub volume: f64,
    /// Capacity over total weight at 1 g (9.80665 m/s²), dimensionless.
    pub capacity_per_weight: f64,
}

/// Weights, package length and volume of a stator (see [`BearingMass`] for the model).
#[allow(clippy::too_many_arguments)]
pub fn bearing_mass(
    n_poles: usize,
    pole: &PoleGeometry,
    shaft_radius: f64,
    coil_radius: f64,
    outer_radius: f64,
    coil_area: f64,
    copper_factor: f64,
    densities: &Densities,
    capacity: f64,
) -> Result<BearingMass> {
    check_positive("coil_radius", coil_radius)?;
    check_positive("outer_radius", outer_radius)?;
    check_positive("coil_area", coil_area)?;
    check_positive("copper_factor", copper_factor)?;
    check_positive("capacity", capacity)?;
    check_positive("stator_iron density", densities.stator_iron)?;
    check_positive("journal density", densities.journal)?;
    check_positive("copper density", densities.copper)?;
    if !(outer_radius > coil_radius && coil_radius > pole.pole_radius) {
        return Err(DesignError::Infeasible {
            what: format!(
                "radii must increase: pole face {} m < coil space {} m < outer {} m",
                pole.pole_radius, coil_radius, outer_radius
            ),
        });
    }
    let n = n_poles as f64;
    let l = pole.axial_length;
    let w = pole.pole_width;
    let iron_area = PI * (outer_radius.powi(2) - coil_radius.powi(2))
        + n * w * (coil_radius - pole.pole_radius);
    let stator_iron = densities.stator_iron * iron_area * l;
    let t = coil_area / (coil_radius - pole.pole_radius);
    // the turn through the coil-side centres: t/2 outside the pole on every side
    let turn = 2.0 * ((w + t) + (l + t));
    let coils = n * copper_factor * densities.copper * coil_area * turn;
    let journal = PI * densities.journal * l * (pole.journal_radius.powi(2) - shaft_radius.powi(2));
    let total = stator_iron + coils + journal;
    let axial_length = l + 2.0 * t;
    Ok(BearingMass {
        stator_iron,
        coils,
        journal,
        total,
        axial_length,
        volume: PI * outer_radius.powi(2) * axial_length,
        capacity_per_weight: capacity / (total * 9.80665),
    })
}
