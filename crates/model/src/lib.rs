//! `ambkit-model`: reads ambkit model files (TOML) into validated domain objects.
//!
//! A model file is checked in two stages, like ripgrep's low/high-level arguments:
//! the TOML is parsed into a spanned tree whose tables reject unknown keys, then each
//! schema reads its keys, converts quantities with units to SI and validates sizes
//! and ranges. Every problem found is collected, with its file, line and key, into
//! one [`ModelError`], which implements [`miette::Diagnostic`].
//!
//! Main items:
//! - [`load_lti_model`] / [`parse_lti_model`] read `[transfer_function]` or
//!   `[state_space]` files into an [`LtiModel`] holding an [`LtiSystem`];
//! - [`units`]: [`units::Dimension`], [`units::parse_quantity`] (`"0.5 mm"`, `"8000 rpm"`);
//! - [`matrix_file`]: `.npy` and CSV matrix readers;
//! - [`input`]: the bounded reader every input file goes through ([`input::MAX_INPUT_BYTES`]);
//! - [`load_actuator_model`] / [`parse_actuator_model`] read `[actuator]` files (a
//!   general magnetic network or a builder form, with selection and operating point)
//!   into an [`ActuatorModel`]; [`parse_pose`], [`parse_controls`], [`parse_range`]
//!   read the same notations from the command line;
//! - [`load_lgmss_model`] / [`parse_lgmss_model`] read `[lgmss]` large-gap suspension
//!   files (coil rings or an explicit coil list, the core, LQR weights) into an
//!   [`LgmssModel`] holding an `ambkit_levitation::Suspension`;
//! - [`load_rotor_model`] / [`parse_rotor_model`] read rotor and AMB-system files
//!   (`[rotor]` shaft segments, disks, supports; `[system]` truncation and damping;
//!   `[[sensor]]`, `[[actuator]]`, `[[controller]]`) into a [`RotorModel`];
//! - [`load_design_spec`] / [`parse_design_spec`] read bearing-design specs
//!   (`[requirements]`, `[choices]`, `[catalog]`, `[search]`) into a [`DesignSpec`];
//! - [`load_coil_sizing_spec`] / [`parse_coil_sizing_spec`] read coil-sizing specs
//!   (`[coil_sizing]`: selection law, stator, bias densities, loads; spec Table 3.1)
//!   into a [`CoilSizingSpec`];
//! - [`ModelError`] and its [`Issue`]s.
//!
//! It depends on the physics crates (`ambkit-lti`, `ambkit-magnetics`, `ambkit-design`,
//! `ambkit-levitation`, `ambkit-rotor`) and never on `ambkit-report`
//! or the CLI; it reads files but never prints.
//!
//! ```
//! use ambkit_model::{parse_lti_model, LtiSystem};
//! let text = r#"
//! [state_space]
//! a = [[0.0, 1.0], [-200.0, -30.0]]
//! b = [[0.0], [1.0]]
//! c = [[200.0, 1.0]]
//! sample_time = "100 us"
//! "#;
//! let model = parse_lti_model(text, "inline.toml", std::path::Path::new("."))?;
//! let LtiSystem::StateSpace(ss) = &model.system else { unreachable!() };
//! assert_eq!((ss.states(), ss.inputs(), ss.outputs()), (2, 1, 1));
//! # Ok::<(), ambkit_model::ModelError>(())
//! ```
#![deny(missing_docs)]

mod actuator_model;
mod coil_model;
mod design_model;
mod document;
mod error;
pub mod input;
mod lgmss_model;
mod lti_model;
pub mod matrix_file;
mod rotor_model;
mod suggest;
pub mod units;

pub use actuator_model::{
    ACTUATOR_COMMON_KEYS, ACTUATOR_TOP_LEVEL_KEYS, ACTUATOR_TYPES, ActuatorModel, FORCE_COMPONENTS,
    MATERIAL_PRESETS, OperatingPoint, POSE_KEYS, load_actuator_model, parse_actuator_model,
    parse_controls, parse_pose, parse_range,
};
pub use coil_model::{
    COIL_SIZING_KEYS, COIL_SIZING_TOP_LEVEL_KEYS, CoilSizingSpec, SELECTION_LAW_PRESETS,
    load_coil_sizing_spec, parse_coil_sizing_spec,
};
pub use design_model::{
    AMPLIFIER_KEYS, CATALOG_KEYS, CHOICE_KEYS, DESIGN_TOP_LEVEL_KEYS, DesignSearch, DesignSpec,
    RANGE_KEYS, REQUIREMENT_KEYS, SEARCH_KEYS, Sizing, load_design_spec, parse_design_spec,
};
pub use error::{Issue, IssueKind, ModelError};
pub use lgmss_model::{
    DEFAULT_GRAVITY, LGMSS_COIL_DESIGN_KEYS, LGMSS_COIL_KEYS, LGMSS_CORE_KEYS, LGMSS_KEYS,
    LGMSS_LQR_KEYS, LGMSS_RING_KEYS, LGMSS_TOP_LEVEL_KEYS, LgmssModel, load_lgmss_model,
    parse_lgmss_model,
};
pub use lti_model::{
    LTI_MODEL_KEYS, LtiModel, LtiSystem, MODEL_KEYS, ModelInfo, ModelRole, STATE_SPACE_KEYS,
    TOP_LEVEL_KEYS, TRANSFER_FUNCTION_KEYS, load_lti_model, parse_lti_model,
};
pub use rotor_model::{
    AMB_ACTUATOR_KEYS, CONTROLLER_FACTOR_KINDS, CONTROLLER_KEYS, DIGITAL_KEYS, FeedbackSign,
    ROTOR_DISK_KEYS, ROTOR_KEYS, ROTOR_MATERIAL_KEYS, ROTOR_POINT_MASS_KEYS, ROTOR_SHAFT_KEYS,
    ROTOR_SUPPORT_KEYS, ROTOR_TOP_LEVEL_KEYS, RotorModel, SENSOR_KEYS, SYSTEM_KEYS, UNBALANCE_KEYS,
    load_rotor_model, parse_rotor_model,
};
