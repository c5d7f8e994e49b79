//! ambkit-design: sizing of active magnetic bearings.
//!
//! Purpose: the hand design of spec 2.12.2, chapter 3 and chapter 5 as general
//! functions: specific load capacity of symmetric radial stators ([`capacity_factor`],
//! [`specific_capacity`], [`table_2_3`]), coil sizing from a current selection law
//! ([`SelectionLaw`], [`coil_factors`], [`size_coils`]), stator iron geometry
//! ([`StatorParams`], [`pole_geometry`], [`coil_space_radius`], [`bearing_mass`]),
//! amplifier catalogs and matching ([`AmplifierCatalog`], [`select_amplifier`]) and the
//! chapter-5 design sequence ([`Requirements`], [`DesignChoices`], [`design`]), and the
//! design search over the free parameters of Table 3.3 ([`SearchSpace`], [`search`],
//! [`Objective`], Pareto fronts).
//! All quantities are SI; errors are [`DesignError`] values naming the field and range.
//!
//! Depends only on `ambkit-magnetics` (for `MU0` and the load-capacity solver); it must not depend on the model
//! files, report, CLI, or any I/O crate, and it never prints or reads files.

#![deny(missing_docs)]

mod amplifier;
mod capacity;
mod coil;
mod error;
mod search;
mod sequence;
mod stator;

pub use ambkit_magnetics::MU0;
pub use amplifier::{
    Amplifier, AmplifierCatalog, AmplifierChoice, AmplifierMatch, select_amplifier,
};
pub use capacity::{
    CapacityFactor, CoilArrangement, MAX_POLES, SpecificCapacityRow, SpecificCapacityTable,
    capacity_factor, pole_area_ratio, required_journal_area, specific_capacity,
    specific_capacity_limit, specific_capacity_table, table_2_3,
};
pub use coil::{
    BiasCoilSizing, BiasScaling, CoilFactors, CoilLimits, CoilSizing, CoilSizingCase, LoadCase,
    SelectionLaw, biased_coil_rms_ampere_turns, coil_factors, coil_sizing_table, rms_ampere_turns,
    size_coils, size_coils_at_bias,
};
pub use error::{DesignError, Result};
pub use search::{
    COPPER_RESISTIVITY_20C, DesignMetrics, Objective, ParetoFront, Rejection, RejectionCount,
    SearchConstraints, SearchOptions, SearchOutcome, SearchSpace, SearchedDesign, StatorMaterial,
    pareto_indices, search,
};
pub use sequence::{
    Design, DesignChoices, IronRatioChoice, NormalizedStator, Requirements, StatorRequirements,
    StatorSizing, TurnsRounding, design, design_with_capacity, linear_bias_ratio,
    normalized_stator, required_gap_area, size_stator, unit_kva,
};
pub use stator::{
    BearingMass, CoilPacking, Densities, JournalSpeed, PoleGeometry, StatorParams,
    available_coil_area, bearing_mass, coil_space_radius, journal_speed, leakage_iron_ratio_limit,
    min_journal_radius, outer_radius, pole_geometry, pole_width, square_journal_iron_ratio,
};
