//! Coil sizing from the current selection law (spec 3.1, 3.2).
//!
//! The coil currents are `I = C_b I_b + C_f K_i⁻¹ f` (spec 3.2), with `C = [C_f | C_b]` a
//! coils × (force directions + 1) matrix. Multiplying by the turns gives the ampere-turn
//! factors `𝓘_b = N C_b I_b` and `[𝓘_x 𝓘_y] = N C_f K_i⁻¹`. For loads
//! `f_x = f_x0 + f_xs cos ωt`, `f_y = f_y0 + f_ys sin ωt` the RMS ampere-turns of coil `j`
//! are `sqrt((𝓘_bj + 𝓘_xj f_x0 + 𝓘_yj f_y0)² + ½(𝓘_xj f_xs)² + ½(𝓘_yj f_ys)²)` and the
//! coil area must satisfy `|N_j I_j| <= k_cu J_max A_c`.

use serde::{Deserialize, Serialize};

use crate::error::{DesignError, Result, check_finite, check_non_negative, check_positive};

/// A linear coil current selection law `C = [C_x C_y | C_b]` for a radial actuator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SelectionLaw {
    /// Rows `[C_x, C_y, C_b]`, one per coil: currents per unit `K_i⁻¹ f_x`, per unit
    /// `K_i⁻¹ f_y` and per unit bias current.
    pub rows: Vec<[f64; 3]>,
}

impl SelectionLaw {
    /// Builds the law from a coils × 3 matrix given as rows `[x, y, bias]`.
    pub fn from_rows(rows: Vec<[f64; 3]>) -> Result<Self> {
        if rows.is_empty() {
            return Err(DesignError::DimensionMismatch {
                what: "selection law rows (coils)",
                expected: 1,
                found: 0,
            });
        }
        for r in &rows {
            for &v in r {
                check_finite("selection_law entry", v)?;
            }
        }
        Ok(Self { rows })
    }

    /// The six-pole independent law of spec 3.2.
    pub fn six_pole_example() -> Self {
        let s = 0.866;
        Self {
            rows: vec![
                [0.0, 1.0, 1.0],
                [s, -0.5, -1.0],
                [-s, -0.5, 1.0],
                [0.0, 1.0, -1.0],
                [s, -0.5, 1.0],
                [-s, -0.5, -1.0],
            ],
        }
    }

    /// Number of coils.
    pub fn n_coils(&self) -> usize {
        self.rows.len()
    }
}

/// The two scalings that turn a selection law into ampere-turn factors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BiasScaling {
    /// `N I_b`, ampere-turns: turns times bias current.
    pub bias_ampere_turns: f64,
    /// `N / K_i`, ampere-turns per newton: turns over actuator gain.
    pub turns_per_gain: f64,
}

impl BiasScaling {
    /// Scaling for an actuator with `K_i = k μ0 N² A_g I_b / g0²` biased to density
    /// `b_bias` (T) through `N I_b = B_b g0 / μ0` (spec 3.2): then
    /// `N/K_i = g0 / (k A_g B_b)`.
    ///
    /// `gain_coefficient` is `k` (3 for the six-pole example), `gap_area` m², `gap` m.
    pub fn from_bias_density(
        b_bias: f64,
        gap: f64,
        gap_area: f64,
        gain_coefficient: f64,
    ) -> Result<Self> {
        check_positive("b_bias", b_bias)?;
        check_positive("gap", gap)?;
        check_positive("gap_area", gap_area)?;
        check_positive("gain_coefficient", gain_coefficient)?;
        Ok(Self {
            bias_ampere_turns: b_bias * gap / crate::MU0,
            turns_per_gain: gap / (gain_coefficient * gap_area * b_bias),
        })
    }
}

/// Ampere-turn factors `𝓘_b`, `𝓘_x`, `𝓘_y` per coil.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoilFactors {
    /// `𝓘_b`, ampere-turns.
    pub bias: Vec<f64>,
    /// `𝓘_x`, ampere-turns per newton of `f_x`.
    pub x: Vec<f64>,
    /// `𝓘_y`, ampere-turns per newton of `f_y`.
    pub y: Vec<f64>,
}

/// `𝓘_b = N C_b I_b`, `[𝓘_x 𝓘_y] = N C_f K_i⁻¹` for equal turns on every coil.
pub fn coil_factors(law: &SelectionLaw, scaling: &BiasScaling) -> Result<CoilFactors> {
    check_finite("bias_ampere_turns", scaling.bias_ampere_turns)?;
    check_finite("turns_per_gain", scaling.turns_per_gain)?;
    Ok(CoilFactors {
        bias: law
            .rows
            .iter()
            .map(|r| r[2] * scaling.bias_ampere_turns)
            .collect(),
        x: law
            .rows
            .iter()
            .map(|r| r[0] * scaling.turns_per_gain)
            .collect(),
        y: law
            .rows
            .iter()
            .map(|r| r[1] * scaling.turns_per_gain)
            .collect(),
    })
}

/// Static plus sinusoidal load (spec 3.1): `f_x = f_x0 + f_xs cos ωt`, `f_y = f_y0 + f_ys sin ωt`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LoadCase {
    /// `f_x0`, N.
    pub static_x: f64,
    /// `f_y0`, N.
    pub static_y: f64,
    /// `f_xs`, N (amplitude).
    pub sinusoidal_x: f64,
    /// `f_ys`, N (amplitude).
    pub sinusoidal_y: f64,
}

/// Thermal limits on the coil: copper factor and RMS current density.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CoilLimits {
    /// Copper factor `k_cu`: copper area over coil area, in (0, 1]. Typically 0.5.
    pub copper_factor: f64,
    /// RMS current density limit `J_max`, A/m². Typically 600 A/cm² = 6e6 A/m².
    pub current_density: f64,
}

impl Default for CoilLimits {
    fn default() -> Self {
        Self {
            copper_factor: 0.5,
            current_density: 6.0e6,
        }
    }
}

impl CoilLimits {
    fn validate(&self) -> Result<()> {
        if !(self.copper_factor > 0.0 && self.copper_factor <= 1.0) {
            return Err(DesignError::InvalidParameter {
                field: "copper_factor",
                value: self.copper_factor,
                valid: "0 < k_cu <= 1",
            });
        }
        check_positive("current_density", self.current_density)
    }

    /// Coil area, m², that carries `rms_ampere_turns` at the limits: `NI / (k_cu J_max)`.
    pub fn area_for(&self, rms_ampere_turns: f64) -> Result<f64> {
        self.validate()?;
        check_non_negative("rms_ampere_turns", rms_ampere_turns)?;
        Ok(rms_ampere_turns / (self.copper_factor * self.current_density))
    }
}

/// Per-coil RMS ampere-turns and required coil areas.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoilSizing {
    /// `|N_j I_j|` RMS, ampere-turns.
    pub rms_ampere_turns: Vec<f64>,
    /// Required cross-section `A_c,j`, m².
    pub areas: Vec<f64>,
    /// Index of the coil needing the largest area.
    pub worst_coil: usize,
    /// The largest required area, m².
    pub worst_area: f64,
}

impl CoilSizing {
    /// RMS currents, A, for `turns` turns per coil.
    pub fn rms_currents(&self, turns: f64) -> Result<Vec<f64>> {
        check_positive("turns", turns)?;
        Ok(self.rms_ampere_turns.iter().map(|a| a / turns).collect())
    }
}

/// RMS ampere-turns of every coil for a load case (spec 3.1).
pub fn rms_ampere_turns(factors: &CoilFactors, load: &LoadCase) -> Result<Vec<f64>> {
    for (name, v) in [
        ("static_x", load.static_x),
        ("static_y", load.static_y),
        ("sinusoidal_x", load.sinusoidal_x),
        ("sinusoidal_y", load.sinusoidal_y),
    ] {
        check_finite(name, v)?;
    }
    let n = factors.bias.len();
    if factors.x.len() != n || factors.y.len() != n {
        return Err(DesignError::DimensionMismatch {
            what: "coil factors",
            expected: n,
            found: factors.x.len().min(factors.y.len()),
        });
    }
    Ok((0..n)
        .map(|j| {
            let mean =
                factors.bias[j] + factors.x[j] * load.static_x + factors.y[j] * load.static_y;
            let ax = factors.x[j] * load.sinusoidal_x;
            let ay = factors.y[j] * load.sinusoidal_y;
            (mean * mean + 0.5 * ax * ax + 0.5 * ay * ay).sqrt()
        })
        .collect())
}

/// RMS ampere-turns and required areas of every coil (spec 3.1, 3.2).
pub fn size_coils(
    factors: &CoilFactors,
    load: &LoadCase,
    limits: &CoilLimits,
) -> Result<CoilSizing> {
    let rms = rms_ampere_turns(factors, load)?;
    let areas = rms
        .iter()
        .map(|&a| limits.area_for(a))
        .collect::<Result<Vec<f64>>>()?;
    let (worst_coil, worst_area) =
        areas
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |acc, (i, a)| if a > acc.1 { (i, a) } else { acc },
            );
    Ok(CoilSizing {
        rms_ampere_turns: rms,
        areas,
        worst_coil,
        worst_area,
    })
}

/// RMS ampere-turns of a biased coil carrying RMS perturbation current (spec 5.1.3, 5.3.5):
/// `N sqrt(I_b² + I_p,RMS²)`.
pub fn biased_coil_rms_ampere_turns(
    turns: f64,
    bias_current: f64,
    rms_perturbation: f64,
) -> Result<f64> {
    check_positive("turns", turns)?;
    check_non_negative("bias_current", bias_current)?;
    check_non_negative("rms_perturbation", rms_perturbation)?;
    Ok(turns * bias_current.hypot(rms_perturbation))
}

/// A coil-sizing problem of spec 3.1-3.2: a selection law on a stator whose gain is
/// `K_i = k μ0 N² A_g I_b / g0²`, a load case and the thermal limits; sized at one or
/// more bias flux densities ([`size_coils_at_bias`], [`coil_sizing_table`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoilSizingCase {
    /// The current selection law `C = [C_x C_y | C_b]`.
    pub law: SelectionLaw,
    /// Nominal gap `g0`, m.
    pub gap: f64,
    /// Pole-face (gap) area `A_g`, m².
    pub gap_area: f64,
    /// `k` of `K_i = k μ0 N² A_g I_b / g0²` (3 for the six-pole stator of spec 3.2).
    pub gain_coefficient: f64,
    /// The static and sinusoidal loads.
    pub load: LoadCase,
    /// Copper factor and current density.
    pub limits: CoilLimits,
    /// Turns per coil, when known: gives the RMS currents in amperes.
    pub turns: Option<f64>,
}

impl CoilSizingCase {
    /// The six-pole example of spec 3.2: the law of [`SelectionLaw::six_pole_example`],
    /// `g0 = 0.2 mm`, `A_g = 0.001 m²`, `k = 3`, `f_y0 = 200 N`, `f_xs = f_ys = 75 N`,
    /// `k_cu = 0.5`, `J_max = 600 A/cm²`. The text gives no number of turns.
    pub fn section_3_2() -> Self {
        Self {
            law: SelectionLaw::six_pole_example(),
            gap: 0.2e-3,
            gap_area: 0.001,
            gain_coefficient: 3.0,
            load: LoadCase {
                static_x: 0.0,
                static_y: 200.0,
                sinusoidal_x: 75.0,
                sinusoidal_y: 75.0,
            },
            limits: CoilLimits::default(),
            turns: None,
        }
    }
}

/// The coils of a [`CoilSizingCase`] at one bias flux density: one column group of
/// spec Table 3.1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BiasCoilSizing {
    /// Bias flux density `B_b`, T.
    pub bias_density: f64,
    /// `N I_b = B_b g0 / μ0` and `N/K_i`.
    pub scaling: BiasScaling,
    /// The ampere-turn factors `𝓘_b`, `𝓘_x`, `𝓘_y`.
    pub factors: CoilFactors,
    /// RMS ampere-turns and areas of every coil.
    pub sizing: CoilSizing,
    /// RMS currents, A, when the case gives the turns.
    pub rms_currents: Option<Vec<f64>>,
}

/// Sizes the coils of `case` at bias flux density `bias_density` (T), spec 3.2:
/// `𝓘_b = N C_b I_b`, `[𝓘_x 𝓘_y] = N C_f K_i⁻¹`, then [`size_coils`].
pub fn size_coils_at_bias(case: &CoilSizingCase, bias_density: f64) -> Result<BiasCoilSizing> {
    let scaling = BiasScaling::from_bias_density(
        bias_density,
        case.gap,
        case.gap_area,
        case.gain_coefficient,
    )?;
    let factors = coil_factors(&case.law, &scaling)?;
    let sizing = size_coils(&factors, &case.load, &case.limits)?;
    let rms_currents = match case.turns {
        Some(n) => Some(sizing.rms_currents(n)?),
        None => None,
    };
    Ok(BiasCoilSizing {
        bias_density,
        scaling,
        factors,
        sizing,
        rms_currents,
    })
}

/// Spec Table 3.1 for any case: the coils sized at each bias flux density of
/// `bias_densities` (T), in order. Errors on an empty list or a bad density.
pub fn coil_sizing_table(
    case: &CoilSizingCase,
    bias_densities: &[f64],
) -> Result<Vec<BiasCoilSizing>> {
    if bias_densities.is_empty() {
        return Err(DesignError::DimensionMismatch {
            what: "bias flux densities",
            expected: 1,
            found: 0,
        });
    }
    bias_densities
        .iter()
        .map(|&b| size_coils_at_bias(case, b))
        .collect()
}
