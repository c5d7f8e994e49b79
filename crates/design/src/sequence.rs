//! The bearing/amplifier design sequence of spec chapter 5.
//!
//! 1. requirements: `f_max`, `f_RMS`, `|df/dt|_max`, `g0` (5.1.1);
//! 2. biasing ratio from linearity: `f_lin/f_max = (2 I_b/I_sat)²` (5.3.3);
//! 3. iron: `A_g = μ0 f_max / (α B_sat²)`, journal, poles (3.4);
//!    normalized `K_i/(N² I_b)`, `K_x/(N² I_b²)`, `L/N²`, `N I_sat` (5.1.3);
//! 4. kVA: `0.001 I_max V_max = 0.001 (N I_sat / N I_b)(I_b L / K_i)|df/dt|` (5.2.2);
//! 5. amplifier, turns `N = N I_sat / I_max`, bias current, coil area, coil space, outer
//!    radius, weights (5.3.4-5.3.6).
//!
//! The normalized gains of a symmetric stator with `α` from [`crate::capacity_factor`]:
//! the linear law reaches the capacity `α A_g B_sat²/μ0` at full linearity
//! (`I_b = I_p = I_sat/2`), so `K_i/(N² I_b) = 4 α μ0 A_g / g0²` (5.2.1: `4 cos 22.5°`
//! for the eight-pole horseshoe; 5.4.1: `2(1 + 2cos30° + 2cos60°)` for twelve
//! independent poles). The negative stiffness along the worst direction `ψ` is
//! `K_x/(N² I_b²) = μ0 A_g c_x / g0³` with `c_x = Σ_k cos²(θ_k − ψ)` (independent) or
//! `Σ_pairs (cos(θ_a − ψ) + cos(θ_b − ψ))²/2` (horseshoe pairs in series). The inductance
//! is `L/N² = c_L μ0 A_g / g0` with `c_L = 2` for a horseshoe pair in series, 1 for a
//! separately wound coil (leakage and iron reluctance neglected, as in the text).

use serde::{Deserialize, Serialize};

use crate::amplifier::{AmplifierCatalog, AmplifierChoice, AmplifierMatch, select_amplifier};
use crate::capacity::{CapacityFactor, CoilArrangement, capacity_factor};
use crate::coil::CoilLimits;
use crate::error::{DesignError, Result, check_non_negative, check_open, check_positive};
use crate::stator::{
    BearingMass, CoilPacking, Densities, JournalSpeed, PoleGeometry, StatorParams, bearing_mass,
    coil_space_radius, journal_speed, leakage_iron_ratio_limit, outer_radius, pole_geometry,
    square_journal_iron_ratio,
};

/// Performance requirements of a radial bearing (spec 5.1.1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Requirements {
    /// Peak force `f_max`, N (worst direction).
    pub peak_force: f64,
    /// RMS force `f_RMS`, N.
    pub rms_force: f64,
    /// Peak force slew rate `|df/dt|_max`, N/s.
    pub slew_rate: f64,
    /// Nominal gap `g0`, m.
    pub gap: f64,
    /// Rotor shaft radius `r_r`, m.
    pub shaft_radius: f64,
    /// Maximum shaft speed, rad/s.
    pub max_speed: f64,
}

impl Requirements {
    /// Slew rate that keeps full capacity at the maximum speed: `f_max Ω_max` (spec 5.3).
    pub fn full_capacity_slew_rate(&self) -> f64 {
        self.peak_force * self.max_speed
    }

    fn validate(&self) -> Result<()> {
        check_positive("peak_force", self.peak_force)?;
        check_positive("rms_force", self.rms_force)?;
        check_positive("slew_rate", self.slew_rate)?;
        check_positive("gap", self.gap)?;
        check_non_negative("shaft_radius", self.shaft_radius)?;
        check_non_negative("max_speed", self.max_speed)
    }
}

/// How the iron ratio is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum IronRatioChoice {
    /// A given `f_i` in (0, 1).
    Fixed(f64),
    /// The `f_i` that makes the journal square (axial length = diameter), spec 5.2-5.4.
    SquareJournal,
}

/// How the coil turns are rounded after `N = N I_sat / I_max`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum TurnsRounding {
    /// Keep the real number.
    Exact,
    /// Nearest integer (the text: 42.02 -> 42, 87.5 -> 88).
    Nearest,
    /// Next integer up (the amplifier then always reaches saturation).
    Up,
}

/// The free design choices (spec Table 3.3 and 5.1.5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignChoices {
    /// Number of poles `n_p`.
    pub n_poles: usize,
    /// Coil arrangement (independent or horseshoe/quadrant pairs).
    pub arrangement: CoilArrangement,
    /// Saturation density `B_sat`, T.
    pub saturation: f64,
    /// Flux splitting `γ` in (0, 1].
    pub flux_splitting: f64,
    /// Iron ratio rule.
    pub iron_ratio: IronRatioChoice,
    /// Journal radius `r_j`, m; `None`: the back-iron minimum (spec 3.4), as in 5.2-5.4.
    /// A chosen radius must not be below that minimum (3.6 rounds 2.9 cm up to 3.0 cm).
    pub journal_radius: Option<f64>,
    /// Required linear range `f_lin/f_max` in (0, 1]; `None`: `f_RMS/f_max`.
    pub linear_fraction: Option<f64>,
    /// Largest allowed biasing ratio `I_b/I_sat` (0.5 = full linearity).
    pub max_bias_ratio: f64,
    /// Amplifier selection rule.
    pub amplifier: AmplifierChoice,
    /// Turns rounding.
    pub turns_rounding: TurnsRounding,
    /// Copper factor and current density.
    pub coil_limits: CoilLimits,
    /// Coil packing.
    pub coil_packing: CoilPacking,
    /// Densities for the weight estimate.
    pub densities: Densities,
    /// Surface-speed limit of the journal, m/s.
    pub max_surface_speed: f64,
    /// DN limit of the journal, mm·rpm.
    pub max_dn: f64,
}

impl DesignChoices {
    /// Choices of spec 5.3: eight poles, horseshoe quadrants, 2.2 T, no flux splitting,
    /// square journal, removable coils, cheapest feasible amplifier.
    pub fn section_5_3() -> Self {
        Self {
            n_poles: 8,
            arrangement: CoilArrangement::HorseshoePaired,
            saturation: 2.2,
            flux_splitting: 1.0,
            iron_ratio: IronRatioChoice::SquareJournal,
            journal_radius: None,
            linear_fraction: None,
            max_bias_ratio: 0.5,
            amplifier: AmplifierChoice::Cheapest,
            turns_rounding: TurnsRounding::Nearest,
            coil_limits: CoilLimits::default(),
            coil_packing: CoilPacking::Removable,
            densities: Densities::default(),
            max_surface_speed: 200.0,
            max_dn: 2.0e6,
        }
    }
}

/// Normalized electrical properties of a symmetric stator (spec 5.2.1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NormalizedStator {
    /// Gap area `A_g`, m².
    pub gap_area: f64,
    /// `K_i/(N² I_b)`, N/(A² turn²).
    pub gain: f64,
    /// `K_x/(N² I_b²)`, N/(m A² turn²).
    pub stiffness: f64,
    /// `L/N²`, H/turn².
    pub inductance: f64,
    /// `N I_sat = B_sat g0 / μ0`, ampere-turns.
    pub saturation_ampere_turns: f64,
}

/// Required gap area `A_g = μ0 f / (α B_sat²)`, m².
pub fn required_gap_area(capacity: f64, alpha: f64, saturation: f64) -> Result<f64> {
    check_positive("capacity", capacity)?;
    check_positive("alpha", alpha)?;
    check_positive("saturation", saturation)?;
    Ok(crate::MU0 * capacity / (alpha * saturation * saturation))
}

/// Normalized gain, stiffness, inductance and saturation ampere-turns (module docs).
pub fn normalized_stator(
    cap: &CapacityFactor,
    gap_area: f64,
    gap: f64,
    saturation: f64,
) -> Result<NormalizedStator> {
    check_positive("gap_area", gap_area)?;
    check_positive("gap", gap)?;
    check_positive("saturation", saturation)?;
    let n = cap.n_poles;
    let psi = cap.worst_direction;
    let th = |k: usize| 2.0 * std::f64::consts::PI * k as f64 / n as f64 - psi;
    let (c_x, c_l) = match cap.arrangement {
        CoilArrangement::Independent => ((0..n).map(|k| th(k).cos().powi(2)).sum::<f64>(), 1.0),
        CoilArrangement::HorseshoePaired => (
            (0..n / 2)
                .map(|m| (th(2 * m).cos() + th(2 * m + 1).cos()).powi(2) / 2.0)
                .sum::<f64>(),
            2.0,
        ),
    };
    let mu0 = crate::MU0;
    Ok(NormalizedStator {
        gap_area,
        gain: 4.0 * cap.alpha * mu0 * gap_area / (gap * gap),
        stiffness: mu0 * gap_area * c_x / gap.powi(3),
        inductance: c_l * mu0 * gap_area / gap,
        saturation_ampere_turns: saturation * gap / mu0,
    })
}

/// Biasing ratio `I_b/I_sat = sqrt(f_lin/f_max)/2` from the linearity requirement.
pub fn linear_bias_ratio(linear_fraction: f64) -> Result<f64> {
    check_open(
        "linear_fraction",
        linear_fraction,
        0.0,
        1.0 + 1e-12,
        "0 < f_lin/f_max <= 1",
    )?;
    Ok(linear_fraction.sqrt() / 2.0)
}

/// kVA needed at biasing ratio 1: `0.001 (I_b L/K_i) |df/dt|`, with
/// `I_b L / K_i = (L/N²)/(K_i/(N² I_b))` in V·s/N; the need at ratio `β` is this over `β`.
pub fn unit_kva(stator: &NormalizedStator, slew_rate: f64) -> Result<f64> {
    check_positive("slew_rate", slew_rate)?;
    Ok(0.001 * stator.inductance / stator.gain * slew_rate)
}

/// A completed design (spec 5.3.6, 5.4.5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// Capacity factor of the stator.
    pub capacity: CapacityFactor,
    /// Iron ratio used.
    pub iron_ratio: f64,
    /// Pole geometry (journal radius, pole width, axial length).
    pub pole: PoleGeometry,
    /// Normalized stator properties.
    pub stator: NormalizedStator,
    /// kVA needed at biasing ratio 1.
    pub unit_kva: f64,
    /// Biasing ratio the linearity requirement asks for.
    pub linear_bias_ratio: f64,
    /// kVA needed at the linearity biasing ratio.
    pub required_kva: f64,
    /// Chosen amplifier and final biasing ratio.
    pub amplifier: AmplifierMatch,
    /// Turns before rounding, `N I_sat / I_max`.
    pub turns_exact: f64,
    /// Turns used.
    pub turns: f64,
    /// Bias ampere-turns `N I_b = β N I_sat`.
    pub bias_ampere_turns: f64,
    /// Bias current `I_b`, A.
    pub bias_current: f64,
    /// RMS perturbation current `f_RMS / K_i`, A.
    pub rms_perturbation_current: f64,
    /// Coil RMS ampere-turns `N sqrt(I_b² + I_p²)`.
    pub rms_ampere_turns: f64,
    /// Required coil area `A_c`, m².
    pub coil_area: f64,
    /// Coil-space radius `r_c`, m.
    pub coil_radius: f64,
    /// Stator outer radius `r_s`, m.
    pub outer_radius: f64,
    /// Leakage upper limit of the iron ratio.
    pub leakage_iron_ratio_limit: f64,
    /// Journal speed check.
    pub journal_speed: JournalSpeed,
    /// Weights and package.
    pub mass: BearingMass,
}

/// Runs the chapter-5 design sequence.
pub fn design(
    req: &Requirements,
    choices: &DesignChoices,
    catalog: &AmplifierCatalog,
) -> Result<Design> {
    let capacity = capacity_factor(choices.n_poles, choices.arrangement)?;
    design_with_capacity(req, choices, catalog, &capacity)
}

/// Checks the requirements (every field positive or non-negative as documented).
pub(crate) fn validate_requirements(req: &Requirements) -> Result<()> {
    req.validate()
}

/// [`design`] with the stator's capacity factor already computed (it must be the one of
/// `choices.n_poles` and `choices.arrangement`); used by searches that reuse it.
pub fn design_with_capacity(
    req: &Requirements,
    choices: &DesignChoices,
    catalog: &AmplifierCatalog,
    capacity: &CapacityFactor,
) -> Result<Design> {
    req.validate()?;
    if catalog.amplifiers.is_empty() {
        return Err(DesignError::EmptyCatalog);
    }
    check_positive("saturation", choices.saturation)?;
    if capacity.n_poles != choices.n_poles || capacity.arrangement != choices.arrangement {
        return Err(DesignError::InvalidParameter {
            field: "capacity factor",
            value: capacity.n_poles as f64,
            valid: "the capacity factor of the chosen number of poles and arrangement",
        });
    }
    let capacity = capacity.clone();
    let (gap_area, iron_ratio, pole) = iron_geometry(
        req.peak_force,
        req.gap,
        req.shaft_radius,
        choices,
        &capacity,
    )?;
    let stator = normalized_stator(&capacity, gap_area, req.gap, choices.saturation)?;
    let kva1 = unit_kva(&stator, req.slew_rate)?;
    let linear_fraction = choices
        .linear_fraction
        .unwrap_or(req.rms_force / req.peak_force);
    let beta_lin = linear_bias_ratio(linear_fraction)?;
    let amplifier = select_amplifier(
        catalog,
        &choices.amplifier,
        kva1,
        beta_lin,
        choices.max_bias_ratio,
    )?;
    let turns_exact = stator.saturation_ampere_turns / amplifier.amplifier.max_current;
    let turns = match choices.turns_rounding {
        TurnsRounding::Exact => turns_exact,
        TurnsRounding::Nearest => turns_exact.round().max(1.0),
        TurnsRounding::Up => turns_exact.ceil().max(1.0),
    };
    let bias_ampere_turns = amplifier.bias_ratio * stator.saturation_ampere_turns;
    let bias_current = bias_ampere_turns / turns;
    let rms_perturbation_current = req.rms_force / (stator.gain * turns * turns * bias_current);
    let rms_ampere_turns = turns * bias_current.hypot(rms_perturbation_current);
    let coil_area = choices.coil_limits.area_for(rms_ampere_turns)?;
    let package = package(req.peak_force, req.shaft_radius, choices, &pole, coil_area)?;
    Ok(Design {
        capacity,
        iron_ratio,
        pole,
        stator,
        unit_kva: kva1,
        linear_bias_ratio: beta_lin,
        required_kva: kva1 / beta_lin,
        amplifier,
        turns_exact,
        turns,
        bias_ampere_turns,
        bias_current,
        rms_perturbation_current,
        rms_ampere_turns,
        coil_area,
        coil_radius: package.coil_radius,
        outer_radius: package.outer_radius,
        leakage_iron_ratio_limit: leakage_iron_ratio_limit(pole.journal_radius, req.gap)?,
        journal_speed: journal_speed(
            pole.journal_radius,
            req.max_speed,
            choices.max_surface_speed,
            choices.max_dn,
        )?,
        mass: package.mass,
    })
}

/// Gap area, iron ratio and pole geometry for the capacity `peak_force` (spec 3.4).
fn iron_geometry(
    peak_force: f64,
    gap: f64,
    shaft_radius: f64,
    choices: &DesignChoices,
    capacity: &CapacityFactor,
) -> Result<(f64, f64, PoleGeometry)> {
    let gap_area = required_gap_area(peak_force, capacity.alpha, choices.saturation)?;
    let mut params = StatorParams {
        n_poles: choices.n_poles,
        iron_ratio: 0.5,
        gap,
        shaft_radius,
        flux_splitting: choices.flux_splitting,
        gap_area,
    };
    params.iron_ratio = match choices.iron_ratio {
        IronRatioChoice::Fixed(f) => f,
        IronRatioChoice::SquareJournal => square_journal_iron_ratio(&params)?,
    };
    let pole = pole_geometry(&params, choices.journal_radius)?;
    Ok((gap_area, params.iron_ratio, pole))
}

/// Coil-space radius, outer radius and weights around the poles (spec 3.4, 5.3.6).
struct Package {
    coil_radius: f64,
    outer_radius: f64,
    mass: BearingMass,
}

fn package(
    peak_force: f64,
    shaft_radius: f64,
    choices: &DesignChoices,
    pole: &PoleGeometry,
    coil_area: f64,
) -> Result<Package> {
    let coil_radius = coil_space_radius(choices.coil_packing, choices.n_poles, pole, coil_area)?;
    let outer_radius = outer_radius(coil_radius, choices.flux_splitting, pole.pole_width)?;
    let mass = bearing_mass(
        choices.n_poles,
        pole,
        shaft_radius,
        coil_radius,
        outer_radius,
        coil_area,
        choices.coil_limits.copper_factor,
        &choices.densities,
        peak_force,
    )?;
    Ok(Package {
        coil_radius,
        outer_radius,
        mass,
    })
}

/// Requirements of a stator sized without an amplifier (the chapter-3 sequence, 3.6):
/// the coil area comes from the coil sizing of 3.1-3.2 rather than from the amplifier.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StatorRequirements {
    /// Peak force `f_max`, N (worst direction).
    pub peak_force: f64,
    /// Nominal gap `g0`, m.
    pub gap: f64,
    /// Rotor shaft radius `r_r`, m.
    pub shaft_radius: f64,
    /// Maximum shaft speed, rad/s (0: not checked).
    pub max_speed: f64,
    /// Coil cross-section `A_c`, m², per coil side.
    pub coil_area: f64,
}

/// A stator sized by the chapter-3 sequence (spec 3.6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StatorSizing {
    /// Capacity factor of the stator.
    pub capacity: CapacityFactor,
    /// Gap area `A_g`, m².
    pub gap_area: f64,
    /// Iron ratio used.
    pub iron_ratio: f64,
    /// Pole geometry.
    pub pole: PoleGeometry,
    /// Coil area `A_c`, m².
    pub coil_area: f64,
    /// Coil-space radius `r_c`, m.
    pub coil_radius: f64,
    /// Outer radius `r_s`, m.
    pub outer_radius: f64,
    /// Leakage upper limit of the iron ratio.
    pub leakage_iron_ratio_limit: f64,
    /// Journal speed check.
    pub journal_speed: JournalSpeed,
    /// Weights and package.
    pub mass: BearingMass,
}

/// Sizes the iron and coil space of a stator for a given coil area (spec 3.6: gap area,
/// journal radius, pole width, axial length, coil-space and outer radius, weights).
pub fn size_stator(req: &StatorRequirements, choices: &DesignChoices) -> Result<StatorSizing> {
    check_positive("peak_force", req.peak_force)?;
    check_positive("gap", req.gap)?;
    check_non_negative("shaft_radius", req.shaft_radius)?;
    check_non_negative("max_speed", req.max_speed)?;
    check_positive("coil_area", req.coil_area)?;
    check_positive("saturation", choices.saturation)?;
    let capacity = capacity_factor(choices.n_poles, choices.arrangement)?;
    let (gap_area, iron_ratio, pole) = iron_geometry(
        req.peak_force,
        req.gap,
        req.shaft_radius,
        choices,
        &capacity,
    )?;
    let package = package(
        req.peak_force,
        req.shaft_radius,
        choices,
        &pole,
        req.coil_area,
    )?;
    Ok(StatorSizing {
        capacity,
        gap_area,
        iron_ratio,
        pole,
        coil_area: req.coil_area,
        coil_radius: package.coil_radius,
        outer_radius: package.outer_radius,
        leakage_iron_ratio_limit: leakage_iron_ratio_limit(pole.journal_radius, req.gap)?,
        journal_speed: journal_speed(
            pole.journal_radius,
            req.max_speed,
            choices.max_surface_speed,
            choices.max_dn,
        )?,
        mass: package.mass,
    })
}
