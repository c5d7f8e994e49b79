//! The actuator model schema: `[actuator]` (a general magnetic network or a builder
//! form), `[selection]`, `[operating_point]`, `[amplifier]`, plus `[model]`.
//!
//! See `docs/model-format.md`, section "Actuator models", for the file format with
//! examples. The reader follows the LTI reader: every table rejects unknown keys,
//! every quantity carries its unit, and every problem is collected with its span.

use std::collections::{HashMap, HashSet};
use std::ops::Range;
use std::path::Path;

use ambkit_magnetics::builders::{
    self, HeteropolarParams, HomopolarParams, IronSegment, PlanarParams, ThreePoleParams,
    ThrustParams, TwoHorseshoesParams,
};
use ambkit_magnetics::solve::PreparedNetwork;
use ambkit_magnetics::{
    AirGap, BranchId, IronPath, MagneticNetwork, MagneticsError, Material, NodeId, PermanentMagnet,
    Pose,
};
use ambkit_magnetics::{BhCurve, MaterialPreset};
use ambkit_magnetics::{CurrentSelection, book_matrices};
use faer::Mat;
use toml::de::DeValue;

use crate::document::{Context, Node, Table, parse_document, required, table_items, type_name};
use crate::error::{Issue, IssueKind, ModelError};
use crate::lti_model::{ModelInfo, read_info, read_model_file};
use crate::units::{Dimension, parse_quantity};

/// Keys valid at the top level of an actuator model file.
pub const ACTUATOR_TOP_LEVEL_KEYS: &[&str] = &[
    "model",
    "actuator",
    "selection",
    "operating_point",
    "amplifier",
];
/// Keys valid in `[actuator]` for every `type`.
pub const ACTUATOR_COMMON_KEYS: &[&str] = &["type", "components"];
/// Keys of `[actuator]` with `type = "network"` (the general form).
pub const NETWORK_KEYS: &[&str] = &["node", "gap", "iron", "leakage", "magnet", "coil"];
/// Keys valid in one `[[actuator.node]]`.
pub const NODE_KEYS: &[&str] = &["name"];
/// Keys valid in one `[[actuator.gap]]`.
pub const GAP_KEYS: &[&str] = &[
    "name", "from", "to", "area", "length", "normal", "angle", "lever",
];
/// Keys valid in one `[[actuator.iron]]`.
pub const IRON_KEYS: &[&str] = &["name", "from", "to", "length", "area", "material"];
/// Keys valid in an inline `material = { ... }` table.
pub const MATERIAL_KEYS: &[&str] = &["preset", "mu_r", "saturation", "h", "b"];
/// Keys valid in one `[[actuator.leakage]]`.
pub const LEAKAGE_KEYS: &[&str] = &["name", "from", "to", "permeance"];
/// Keys valid in one `[[actuator.magnet]]`.
pub const MAGNET_KEYS: &[&str] = &[
    "name",
    "from",
    "to",
    "length",
    "area",
    "coercivity",
    "recoil_permeability",
];
/// Keys valid in one `[[actuator.coil]]`.
pub const COIL_KEYS: &[&str] = &["name", "turns", "links"];
/// Keys valid in `[selection]`.
pub const SELECTION_KEYS: &[&str] = &["rule", "matrix", "controls", "bias", "project"];
/// Values of `[selection] rule`.
pub const SELECTION_RULES: &[&str] = &["builder", "identity", "heteropolar", "horseshoe"];
/// Keys valid in `[operating_point]`.
pub const OPERATING_POINT_KEYS: &[&str] = &[
    "pose",
    "x",
    "y",
    "z",
    "rx",
    "ry",
    "rz",
    "currents",
    "bias_flux_density",
];
/// Keys valid in `[amplifier]`.
pub const AMPLIFIER_KEYS: &[&str] = &["supply_voltage"];
/// The force components an actuator can report, in output order: forces on the
/// rotor along x, y, z (N) and moments about x, y, z at the reference point (N m).
pub const FORCE_COMPONENTS: &[&str] = &["fx", "fy", "fz", "mx", "my", "mz"];
/// Actuator types of `[actuator] type`: the general network form and the builders.
pub const ACTUATOR_TYPES: &[&str] = &[
    "network",
    "two_horseshoes",
    "heteropolar",
    "three_pole",
    "thrust",
    "homopolar",
    "planar_five_leg",
    "planar_six_leg",
];
/// Pose coordinates accepted by `pose = "..."` and [`parse_pose`]: translations
/// (length) then small rotations (angle).
pub const POSE_KEYS: &[&str] = &["x", "y", "z", "rx", "ry", "rz"];

/// Builder-form keys of `type = "two_horseshoes"` (spec 2.11.1, fig 2.6).
pub const TWO_HORSESHOES_KEYS: &[&str] =
    &["pole_area", "gap", "turns", "stator_iron", "rotor_iron"];
/// Builder-form keys of `type = "heteropolar"` (spec 2.11.2-2.11.5).
pub const HETEROPOLAR_KEYS: &[&str] = &[
    "poles",
    "first_angle",
    "angles",
    "pole_area",
    "gap",
    "turns",
    "pole_leg",
    "back_iron",
    "rotor_iron",
    "pole_leakage",
    "rotor_radius",
    "axial_position",
];
/// Builder-form keys of `type = "three_pole"` (spec 2.11.3).
pub const THREE_POLE_KEYS: &[&str] = &[
    "gap",
    "area",
    "turns",
    "leg_length",
    "rotor_length",
    "back_length",
    "material",
];
/// Builder-form keys of `type = "thrust"` (fig 2.4).
pub const THRUST_KEYS: &[&str] = &[
    "inner_pole_area",
    "outer_pole_area",
    "gap",
    "turns",
    "stator_iron",
    "disk_iron",
];
/// Builder-form keys of `type = "homopolar"` (fig 2.5).
pub const HOMOPOLAR_KEYS: &[&str] = &[
    "poles",
    "first_angle",
    "angles",
    "pole_area",
    "gap",
    "turns",
    "magnet",
    "plane_separation",
    "rotor_iron",
    "stator_iron",
    "magnet_leakage",
    "rotor_radius",
];
/// Keys of the homopolar builder's `magnet = { ... }` table.
pub const HOMOPOLAR_MAGNET_KEYS: &[&str] = &["length", "area", "coercivity", "recoil_permeability"];
/// Builder-form keys of `type = "planar_five_leg"` and `"planar_six_leg"` (spec 2.11.6).
pub const PLANAR_KEYS: &[&str] = &["gap", "leg_area", "turns", "offset", "reach"];
/// Keys of an iron segment table of a builder (`stator_iron = { ... }`, `pole_leg`, ...).
pub const SEGMENT_KEYS: &[&str] = &["length", "area", "material"];

/// The rotor position and control currents at which an actuator is analysed.
#[derive(Debug, Clone, PartialEq)]
pub struct OperatingPoint {
    /// Rotor pose.
    pub pose: Pose,
    /// Control currents Î (A), one per column of the selection matrix.
    pub control: Vec<f64>,
}

/// A validated actuator model file.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorModel {
    /// The file name the model was read from (as given to the loader).
    pub file: String,
    /// Metadata from `[model]`.
    pub info: ModelInfo,
    /// The magnetic network (from the general form or a builder).
    pub network: MagneticNetwork,
    /// Indices into [`FORCE_COMPONENTS`] of the reported force components, in order.
    pub components: Vec<usize>,
    /// Current selection matrix C (coils x controls): coil currents `I = C Î`.
    pub selection: Mat<f64>,
    /// Names of the control terms Î (columns of `selection`).
    pub controls: Vec<String>,
    /// Index into `controls` of the bias term, if `[selection] bias` names one.
    pub bias: Option<usize>,
    /// The nominal operating point.
    pub operating_point: OperatingPoint,
    /// Amplifier supply voltage V_sup (V) for the slew-rate limit, if given.
    pub supply_voltage: Option<f64>,
}

impl ActuatorModel {
    /// `model.name` if given, otherwise the file name without directory and extension.
    pub fn display_name(&self) -> String {
        self.info.display_name(&self.file)
    }

    /// Names of the reported force components (`"fx"`, `"fy"`, ...).
    pub fn component_names(&self) -> Vec<&'static str> {
        self.components
            .iter()
            .filter_map(|&k| FORCE_COMPONENTS.get(k).copied())
            .collect()
    }

    /// Coil currents `I = C Î` (A) for control currents `control`.
    ///
    /// Errors when `control` does not have one entry per selection column.
    pub fn coil_currents(&self, control: &[f64]) -> Result<Vec<f64>, MagneticsError> {
        coil_currents(&self.selection, control)
    }

    /// Control currents from a command-line text (see [`parse_controls`]), starting
    /// from the operating point's values.
    pub fn parse_controls(&self, text: &str) -> Result<Vec<f64>, String> {
        parse_controls(text, &self.controls, &self.operating_point.control)
    }
}

fn coil_currents(selection: &Mat<f64>, control: &[f64]) -> Result<Vec<f64>, MagneticsError> {
    if control.len() != selection.ncols() {
        return Err(MagneticsError::Size {
            what: "control currents".into(),
            found: control.len(),
            expected: selection.ncols(),
        });
    }
    Ok((0..selection.nrows())
        .map(|i| {
            (0..selection.ncols())
                .map(|j| selection[(i, j)] * control[j])
                .sum()
        })
        .collect())
}

/// Reads a pose such as `"x = 10 um, y = 0"` (also `"x=10um y=-5um"`, separated by
/// commas or spaces between assignments; rotations `rx`, `ry`, `rz` as angles,
/// `"rx = 1 mrad"`). A bare number is SI (m or rad); missing coordinates are zero.
///
/// ```
/// let pose = ambkit_model::parse_pose("x = 10 um, y = -0.1 mm")?;
/// assert!((pose.translation[0] - 1e-5).abs() < 1e-18);
/// assert!((pose.translation[1] + 1e-4).abs() < 1e-18);
/// # Ok::<(), String>(())
/// ```
pub fn parse_pose(text: &str) -> Result<Pose, String> {
    let mut pose = Pose::CENTRED;
    for (key, value) in assignments(text)? {
        let Some(k) = POSE_KEYS.iter().position(|c| *c == key) else {
            return Err(format!(
                "unknown pose coordinate `{key}`; valid: {}",
                POSE_KEYS.join(", ")
            ));
        };
        let dim = if k < 3 {
            Dimension::LENGTH
        } else {
            Dimension::ANGLE
        };
        let v = scalar(&value, dim).map_err(|e| format!("`{key} = {value}`: {e}"))?;
        pose = pose.with_coordinate(k, v);
    }
    Ok(pose)
}

/// Reads control currents: either assignments by control name (`"i_x = 1 A, I_b =
/// 6.32 A"`, unnamed controls keep their value in `base`) or a list of values in
/// selection-column order (`"0, 6.32"` or `"0 A, 6.32 A"`). Bare numbers are amperes.
pub fn parse_controls(text: &str, names: &[String], base: &[f64]) -> Result<Vec<f64>, String> {
    let mut out: Vec<f64> = if base.len() == names.len() {
        base.to_vec()
    } else {
        vec![0.0; names.len()]
    };
    if text.contains('=') {
        for (key, value) in assignments(text)? {
            let Some(k) = names.iter().position(|c| *c == key) else {
                return Err(format!(
                    "unknown control `{key}`; the controls are: {}",
                    names.join(", ")
                ));
            };
            out[k] = scalar(&value, Dimension::CURRENT).map_err(|e| format!("`{key}`: {e}"))?;
        }
        return Ok(out);
    }
    let items: Vec<&str> = text
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    if items.len() != names.len() {
        return Err(format!(
            "{} values given, but the actuator has {} controls ({})",
            items.len(),
            names.len(),
            names.join(", ")
        ));
    }
    for (k, item) in items.iter().enumerate() {
        out[k] = scalar(item, Dimension::CURRENT).map_err(|e| format!("`{item}`: {e}"))?;
    }
    Ok(out)
}

/// Reads a range `"-0.3 mm..0.3 mm"` (or `"-3e-4..3e-4"` in SI) of dimension `dim`.
pub fn parse_range(text: &str, dim: Dimension) -> Result<(f64, f64), String> {
    let Some((lo, hi)) = text.split_once("..") else {
        return Err(format!(
            "range {text:?} needs two ends separated by `..`, e.g. \"-0.3 mm..0.3 mm\""
        ));
    };
    let lo = scalar(lo, dim).map_err(|e| format!("range start: {e}"))?;
    let hi = scalar(hi, dim).map_err(|e| format!("range end: {e}"))?;
    Ok((lo, hi))
}

/// A bare number (SI) or a quantity string of dimension `dim`.
fn scalar(text: &str, dim: Dimension) -> Result<f64, String> {
    let t = text.trim();
    let v = match t.parse::<f64>() {
        Ok(v) => v,
        Err(_) => parse_quantity(t, dim).map_err(|e| e.to_string())?,
    };
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{t:?} is not a finite number"))
    }
}

/// Splits `"a = 1 um, b=2"` (also separated by spaces) into (key, value) pairs.
fn assignments(text: &str) -> Result<Vec<(String, String)>, String> {
    let mut out: Vec<(String, String)> = Vec::new();
    // Tokenize on '=': "x = 10 um, y = 0" -> ["x ", " 10 um, y ", " 0"].
    let parts: Vec<&str> = text.split('=').collect();
    if text.trim().is_empty() {
        return Ok(out);
    }
    if parts.len() < 2 {
        return Err(format!(
            "{text:?} is not a list of assignments; write e.g. \"x = 10 um, y = 0\""
        ));
    }
    let mut key = parts[0].trim().to_string();
    for (i, part) in parts.iter().enumerate().skip(1) {
        let last = i + 1 == parts.len();
        let (value, next) = if last {
            (part.trim().trim_end_matches(',').trim(), "")
        } else {
            // The next key is the last word of this part.
            let p = part.trim_end();
            let split = p
                .rfind(|c: char| c == ',' || c.is_whitespace())
                .ok_or_else(|| format!("cannot read {text:?}: missing separator before a key"))?;
            (
                p[..split].trim().trim_end_matches(',').trim(),
                p[split + 1..].trim(),
            )
        };
        if key.is_empty() || key.contains(char::is_whitespace) {
            return Err(format!("cannot read {text:?}: bad key {key:?}"));
        }
        if value.is_empty() {
            return Err(format!("`{key}` has no value in {text:?}"));
        }
        if out.iter().any(|(k, _)| *k == key) {
            return Err(format!("`{key}` is given twice in {text:?}"));
        }
        out.push((key, value.to_string()));
        key = next.to_string();
    }
    Ok(out)
}

/// Reads and validates the actuator model file at `path`. All problems found are
/// returned together in one [`ModelError`].
pub fn load_actuator_model(path: &Path) -> Result<ActuatorModel, ModelError> {
    let (name, source) = read_model_file(
        path,
        "give the path of a TOML actuator model, e.g. examples/actuators/two_horseshoes.toml",
    )?;
    parse_actuator_model(&source, &name)
}

/// Parses and validates actuator model text; `name` labels errors (usually the path).
///
/// ```
/// let text = r#"
/// [actuator]
/// type = "two_horseshoes"
/// pole_area = "17.5 cm^2"
/// gap = "0.75 mm"
/// turns = 85
/// "#;
/// let model = ambkit_model::parse_actuator_model(text, "inline.toml")?;
/// assert_eq!(model.network.coils().len(), 2);
/// # Ok::<(), ambkit_model::ModelError>(())
/// ```
pub fn parse_actuator_model(source: &str, name: &str) -> Result<ActuatorModel, ModelError> {
    let root = parse_document(source, name)?;
    let mut cx = Context::new(source);
    let top = Table::root(&mut cx, &root, ACTUATOR_TOP_LEVEL_KEYS);
    let info = read_info(&mut cx, &top);
    let actuator = match top.get("actuator") {
        Some(node) => read_actuator(&mut cx, &top, node),
        None => {
            cx.push(
                Issue::new(
                    IssueKind::MissingKey,
                    "the model defines no actuator: add an [actuator] table",
                )
                .help("e.g.\n[actuator]\ntype = \"two_horseshoes\"\npole_area = \"17.5 cm^2\"\ngap = \"0.75 mm\"\nturns = 85"),
            );
            None
        }
    };
    let supply_voltage = read_amplifier(&mut cx, &top);
    let model = actuator.and_then(|built| {
        let selection = read_selection(&mut cx, &top, &built);
        let selection = selection?;
        let operating_point = read_operating_point(&mut cx, &top, &built, &selection)?;
        Some(ActuatorModel {
            file: name.to_string(),
            info: info.clone()?,
            network: built.network,
            components: built.components,
            selection: selection.matrix,
            controls: selection.controls,
            bias: selection.bias,
            operating_point,
            supply_voltage: supply_voltage?,
        })
    });
    cx.finish(name, model)
}

/// A default current selection: matrix C, control names, bias column.
type DefaultSelection = (Mat<f64>, Vec<String>, Option<usize>);

/// What reading `[actuator]` produced.
struct Built {
    network: MagneticNetwork,
    components: Vec<usize>,
    /// Default selection of a builder (matrix, control names, bias column).
    default_selection: Option<DefaultSelection>,
    /// Pole angles of a heteropolar builder (for the selection rules), rad.
    pole_angles: Option<Vec<f64>>,
}

fn read_amplifier(cx: &mut Context<'_>, top: &Table<'_, '_>) -> Option<Option<f64>> {
    let Some(node) = top.get("amplifier") else {
        return Some(None);
    };
    let table = Table::open(cx, top, "amplifier", node, AMPLIFIER_KEYS)?;
    match table.get("supply_voltage") {
        None => Some(None),
        Some(n) => positive(cx, &table, "supply_voltage", n, Dimension::VOLTAGE).map(Some),
    }
}

/// The pole area, gap and turns every pole-based builder needs, each reported when
/// missing or invalid; `examples` are the hints for the three keys.
fn pole_gap_turns(
    cx: &mut Context<'_>,
    table: &Table<'_, '_>,
    examples: [&str; 3],
) -> (Option<f64>, Option<f64>, Option<f64>) {
    let area = required_positive(cx, table, "pole_area", Dimension::AREA, examples[0]);
    let gap = required_positive(cx, table, "gap", Dimension::LENGTH, examples[1]);
    let turns = required_positive(cx, table, "turns", Dimension::DIMENSIONLESS, examples[2]);
    (area, gap, turns)
}

/// A required quantity that must be finite and > 0.
fn required_positive(
    cx: &mut Context<'_>,
    table: &Table<'_, '_>,
    key: &str,
    dim: Dimension,
    example: &str,
) -> Option<f64> {
    let node = required(cx, table, key, example)?;
    positive_with(cx, table, key, node, dim, example)
}

/// A quantity that must be finite and > 0, with an example fitting its key.
fn positive(
    cx: &mut Context<'_>,
    table: &Table<'_, '_>,
    key: &str,
    node: &Node<'_>,
    dim: Dimension,
) -> Option<f64> {
    let example = match key {
        "mu_r" => "1000",
        "recoil_permeability" => "1.05",
        _ => dim.examples().first().copied().unwrap_or("1"),
    };
    positive_with(cx, table, key, node, dim, example)
}

fn positive_with(
    cx: &mut Context<'_>,
    table: &Table<'_, '_>,
    key: &str,
    node: &Node<'_>,
    dim: Dimension,
    example: &str,
) -> Option<f64> {
    let path = table.key_path(key);
    let v = cx.quantity(node, &path, dim)?;
    if key == "turns" && v > ambkit_magnetics::MAX_TURNS {
        cx.push(
            Issue::new(
                IssueKind::OutOfRange,
                format!(
                    "`{path}` is {v:e} turns, more than the {:e} of any coil",
                    ambkit_magnetics::MAX_TURNS
                ),
            )
            .at(node.span(), "too many turns")
            .key(path)
            .help(format!(
                "give the turns of one coil, e.g. {key} = {example}"
            )),
        );
        None
    } else if v > 0.0 {
        Some(v)
    } else {
        cx.push(
            Issue::new(
                IssueKind::OutOfRange,
                format!(
                    "`{path}` is {}, but it must be positive",
                    crate::units::with_unit(v, dim)
                ),
            )
            .at(node.span(), "not positive")
            .key(path)
            .help(format!("give a positive value, e.g. {key} = {example}")),
        );
        None
    }
}

fn out_of_range(node: &Node<'_>, path: String, message: String, help: &str) -> Issue {
    Issue::new(IssueKind::OutOfRange, message)
        .at(node.span(), "invalid value")
        .key(path)
        .help(help.to_string())
}

/// The type named by `[actuator] type`, read before the keys are checked.
fn actuator_type<'i>(cx: &mut Context<'_>, node: &Node<'i>) -> Option<String> {
    let DeValue::Table(raw) = node.get_ref() else {
        return Some("network".into());
    };
    let Some(t) = raw.get("type") else {
        // No type: the general network form, unless the keys are a builder's. Then
        // the one mistake is the missing `type`; reading the keys as a network would
        // report each of them (and the missing nodes) instead.
        let keys: Vec<String> = raw.iter().map(|(k, _)| k.get_ref().to_string()).collect();
        let foreign = keys.iter().any(|k| {
            !NETWORK_KEYS.contains(&k.as_str()) && !ACTUATOR_COMMON_KEYS.contains(&k.as_str())
        });
        if !foreign {
            return Some("network".into());
        }
        let fits: Vec<&str> = ACTUATOR_TYPES
            .iter()
            .copied()
            .filter(|&ty| {
                ty != "network"
                    && keys.iter().all(|k| {
                        builder_keys(ty).contains(&k.as_str())
                            || ACTUATOR_COMMON_KEYS.contains(&k.as_str())
                    })
            })
            .collect();
        let suggestion = match fits.as_slice() {
            [one] => format!("add type = {one:?} (the keys given are its keys); "),
            [] => String::new(),
            many => format!(
                "the keys given fit type = {}; ",
                many.iter()
                    .map(|t| format!("{t:?}"))
                    .collect::<Vec<_>>()
                    .join(" or ")
            ),
        };
        cx.push(
            Issue::new(
                IssueKind::MissingKey,
                "[actuator] has no `type`, but its keys are not those of a magnetic network (type = \"network\")",
            )
            .at(node.span(), "no type")
            .key("actuator.type")
            .help(format!(
                "{suggestion}valid types: {}",
                ACTUATOR_TYPES.join(", ")
            )),
        );
        return None;
    };
    let kind = cx.string(t, "actuator.type")?;
    if ACTUATOR_TYPES.contains(&kind.as_str()) {
        Some(kind)
    } else {
        cx.push(
            Issue::new(
                IssueKind::OutOfRange,
                format!("unknown actuator type {kind:?}"),
            )
            .at(t.span(), "unknown type")
            .key("actuator.type")
            .help(format!("valid types: {}", ACTUATOR_TYPES.join(", "))),
        );
        None
    }
}

fn read_actuator(cx: &mut Context<'_>, top: &Table<'_, '_>, node: &Node<'_>) -> Option<Built> {
    // Without a known type the keys cannot be checked: stop at the type's error.
    let kind = Some(actuator_type(cx, node)?);
    let allowed: Vec<&str> = ACTUATOR_COMMON_KEYS
        .iter()
        .chain(builder_keys(kind.as_deref().unwrap_or("")).iter())
        .copied()
        .collect();
    let table = Table::open(cx, top, "actuator", node, &allowed)?;
    let components = read_components(cx, &table);
    let built = match kind.as_deref() {
        Some("network") => read_network(cx, &table),
        Some(other) => read_builder(cx, &table, other),
        None => None,
    };
    let mut built = built?;
    if let Some(c) = components? {
        built.components = c;
    }
    Some(built)
}

fn read_components(cx: &mut Context<'_>, table: &Table<'_, '_>) -> Option<Option<Vec<usize>>> {
    let Some(node) = table.get("components") else {
        return Some(None);
    };
    let path = table.key_path("components");
    let names = cx.string_list(node, &path)?;
    let mut out = Vec::new();
    for name in &names {
        match FORCE_COMPONENTS.iter().position(|c| c == name) {
            Some(k) if !out.contains(&k) => out.push(k),
            Some(_) => {
                cx.push(out_of_range(
                    node,
                    path.clone(),
                    format!("`{path}` names {name:?} twice"),
                    "list each force component once",
                ));
                return None;
            }
            None => {
                cx.push(out_of_range(
                    node,
                    path.clone(),
                    format!("`{path}`: unknown force component {name:?}"),
                    &format!("valid components: {}", FORCE_COMPONENTS.join(", ")),
                ));
                return None;
            }
        }
    }
    if out.is_empty() {
        cx.push(out_of_range(
            node,
            path.clone(),
            format!("`{path}` is empty"),
            "give at least one component, e.g. components = [\"fx\", \"fy\"]",
        ));
        return None;
    }
    out.sort_unstable();
    Some(Some(out))
}

/// Turns a network-building error into an issue at `span`.
fn magnetics_issue(path: &str, span: Range<usize>, e: &MagneticsError) -> Issue {
    Issue::new(IssueKind::System, format!("[{path}]: {e}"))
        .at(span, "rejected here")
        .key(path.to_string())
}

/// An element name (`name = "..."`), unique within the network.
fn element_name(
    cx: &mut Context<'_>,
    item: &Table<'_, '_>,
    names: &mut HashMap<String, Range<usize>>,
) -> Option<String> {
    let node = required(cx, item, "name", "\"gap1\"")?;
    let name = cx.string(node, &item.key_path("name"))?;
    if name.trim().is_empty() {
        cx.push(out_of_range(
            node,
            item.key_path("name"),
            format!("`{}` is empty", item.key_path("name")),
            "give every element a short unique name",
        ));
        return None;
    }
    if names.contains_key(&name) {
        cx.push(
            Issue::new(
                IssueKind::Conflict,
                format!("element name {name:?} is used twice"),
            )
            .at(node.span(), "second use")
            .key(item.key_path("name"))
            .help("node, branch and coil names must be unique within the actuator"),
        );
        return None;
    }
    names.insert(name.clone(), node.span());
    Some(name)
}

/// A node reference `from = "stator"`.
fn node_ref(
    cx: &mut Context<'_>,
    item: &Table<'_, '_>,
    key: &str,
    nodes: &HashMap<String, NodeId>,
) -> Option<NodeId> {
    let node = required(cx, item, key, "\"stator\"")?;
    let path = item.key_path(key);
    let name = cx.string(node, &path)?;
    match nodes.get(&name) {
        Some(id) => Some(*id),
        None => {
            let mut known: Vec<&str> = nodes.keys().map(String::as_str).collect();
            known.sort_unstable();
            let help = match crate::suggest::closest(&name, &known) {
                Some(s) => format!("did you mean {s:?}? nodes: {}", known.join(", ")),
                None => format!(
                    "declare it as [[actuator.node]] name = {name:?}; nodes: {}",
                    known.join(", ")
                ),
            };
            cx.push(
                Issue::new(
                    IssueKind::System,
                    format!("`{path}`: unknown node {name:?}"),
                )
                .at(node.span(), "unknown node")
                .key(path)
                .help(help),
            );
            None
        }
    }
}

/// A fixed-length vector of quantities.
fn vector3(cx: &mut Context<'_>, node: &Node<'_>, path: &str, dim: Dimension) -> Option<[f64; 3]> {
    let items = cx.array(node, path, "[1.0, 0.0, 0.0]")?;
    if items.len() != 3 {
        cx.push(
            Issue::new(
                IssueKind::Shape,
                format!("`{path}` has {} entries, expected 3 (x, y, z)", items.len()),
            )
            .at(node.span(), "wrong size")
            .key(path.to_string())
            .help("write three components, e.g. [1.0, 0.0, 0.0]"),
        );
        return None;
    }
    let mut out = [0.0; 3];
    let mut ok = true;
    for (i, item) in items.iter().enumerate() {
        match cx.quantity(item, &format!("{path}[{i}]"), dim) {
            Some(v) => out[i] = v,
            None => ok = false,
        }
    }
    ok.then_some(out)
}

fn quantity_list(
    cx: &mut Context<'_>,
    node: &Node<'_>,
    path: &str,
    dim: Dimension,
) -> Option<Vec<f64>> {
    let items = cx.array(node, path, "[0.0, 1.0]")?;
    let mut out = Vec::with_capacity(items.len());
    let mut ok = true;
    for (i, item) in items.iter().enumerate() {
        match cx.quantity(item, &format!("{path}[{i}]"), dim) {
            Some(v) => out.push(v),
            None => ok = false,
        }
    }
    ok.then_some(out)
}

/// The pole-face normal from `normal = [..]` or `angle = "45 deg"`.
fn gap_normal(cx: &mut Context<'_>, item: &Table<'_, '_>) -> Option<[f64; 3]> {
    match (item.get("normal"), item.get("angle")) {
        (Some(_), Some(a)) => {
            cx.push(
                Issue::new(
                    IssueKind::Conflict,
                    format!("[{}] gives both `normal` and `angle`", item.path()),
                )
                .at(a.span(), "second direction")
                .key(item.key_path("angle"))
                .help("give the pole direction once: angle = \"45 deg\" (in the x-y plane) or normal = [x, y, z]"),
            );
            None
        }
        (Some(n), None) => {
            let path = item.key_path("normal");
            let v = vector3(cx, n, &path, Dimension::DIMENSIONLESS)?;
            let norm = v.iter().map(|c| c * c).sum::<f64>().sqrt();
            if norm > 0.0 {
                Some([v[0] / norm, v[1] / norm, v[2] / norm])
            } else {
                cx.push(out_of_range(
                    n,
                    path.clone(),
                    format!("`{path}` is the zero vector"),
                    "the normal points from the rotor surface towards the pole face, e.g. [1, 0, 0]",
                ));
                None
            }
        }
        (None, Some(a)) => {
            let angle = cx.quantity(a, &item.key_path("angle"), Dimension::ANGLE)?;
            Some([angle.cos(), angle.sin(), 0.0])
        }
        (None, None) => {
            cx.push(
                Issue::new(
                    IssueKind::MissingKey,
                    format!("[{}] needs `angle` or `normal`", item.path()),
                )
                .at(item.span(), "no pole direction")
                .key(item.path().to_string())
                .help("add e.g. angle = \"0 deg\" (pole on the +x axis) or normal = [1, 0, 0]"),
            );
            None
        }
    }
}

fn read_material(cx: &mut Context<'_>, item: &Table<'_, '_>, node: &Node<'_>) -> Option<Material> {
    let path = item.key_path("material");
    let example = "material = { mu_r = 3000 }, { preset = \"silicon-iron\", mu_r = 5000 }, { mu_r = 5000, saturation = \"1.6 T\" } or { h = [\"100 A/m\", \"1 kA/m\"], b = [\"1.0 T\", \"1.5 T\"] }";
    if !matches!(node.get_ref(), DeValue::Table(_)) {
        cx.push(
            Issue::new(
                IssueKind::WrongType,
                format!(
                    "`{path}` must be a table, found {}",
                    type_name(node.get_ref())
                ),
            )
            .at(node.span(), "expected a material table")
            .key(path)
            .help(format!(
                "a preset needs its permeability below saturation: write {example}"
            )),
        );
        return None;
    }
    let table = Table::open(cx, item, "material", node, MATERIAL_KEYS)?;
    let mu_r = match table.get("mu_r") {
        Some(n) => Some(positive(cx, &table, "mu_r", n, Dimension::DIMENSIONLESS)?),
        None => None,
    };
    let saturation = match table.get("saturation") {
        Some(n) => Some(positive(
            cx,
            &table,
            "saturation",
            n,
            Dimension::MAGNETIC_FLUX_DENSITY,
        )?),
        None => None,
    };
    let preset = match table.get("preset") {
        None => None,
        Some(n) => {
            let name = cx.string(n, &table.key_path("preset"))?;
            match MaterialPreset::from_name(&name) {
                Ok(p) => Some((p, n)),
                Err(e) => {
                    cx.push(
                        Issue::new(
                            IssueKind::OutOfRange,
                            format!("`{}`: {e}", table.key_path("preset")),
                        )
                        .at(n.span(), "unknown preset")
                        .key(table.key_path("preset"))
                        .help(format!(
                            "presets (spec Table 2.2): {}",
                            MATERIAL_PRESETS.join(", ")
                        )),
                    );
                    return None;
                }
            }
        }
    };
    let (h, b) = (table.get("h"), table.get("b"));
    let name = item.path().to_string();
    let material = match (mu_r, preset, h, b) {
        (Some(mu_r), None, None, None) => match saturation {
            None => Material::linear(mu_r),
            Some(s) => Material::ideal_saturation(name, mu_r, s),
        },
        (Some(mu_r), Some((p, n)), None, None) => {
            if saturation.is_some() {
                cx.push(
                    Issue::new(
                        IssueKind::Conflict,
                        format!("`{path}` gives both `preset` and `saturation`"),
                    )
                    .at(n.span(), "the preset sets the saturation")
                    .key(path)
                    .help("leave out `saturation` (the preset's B_sat is the low end of spec Table 2.2), or leave out `preset`"),
                );
                return None;
            }
            Material::from_preset(p, mu_r)
        }
        (None, None, Some(h), Some(b)) => {
            let hv = quantity_list(
                cx,
                h,
                &table.key_path("h"),
                Dimension::MAGNETIC_FIELD_STRENGTH,
            );
            let bv = quantity_list(
                cx,
                b,
                &table.key_path("b"),
                Dimension::MAGNETIC_FLUX_DENSITY,
            );
            let (hv, bv) = (hv?, bv?);
            if hv.len() != bv.len() {
                cx.push(
                    Issue::new(
                        IssueKind::Shape,
                        format!(
                            "`{path}`: `h` has {} values but `b` has {}",
                            hv.len(),
                            bv.len()
                        ),
                    )
                    .at(b.span(), "wrong size")
                    .key(table.key_path("b"))
                    .help("give one flux density per field strength"),
                );
                return None;
            }
            let points: Vec<(f64, f64)> = hv.into_iter().zip(bv).collect();
            BhCurve::new(name, &points).and_then(|c| match saturation {
                Some(s) => c.with_saturation(s).map(Material::Curve),
                None => Ok(Material::Curve(c)),
            })
        }
        _ => {
            cx.push(
                Issue::new(
                    IssueKind::Conflict,
                    format!("`{path}` must give `mu_r` (with an optional `preset` or `saturation`) or a B-H table `h` and `b`"),
                )
                .at(node.span(), "incomplete material")
                .key(path)
                .help(format!("write {example}")),
            );
            return None;
        }
    };
    match material {
        Ok(m) => Some(m),
        Err(e) => {
            cx.push(magnetics_issue(&path, node.span(), &e));
            None
        }
    }
}

/// Preset names accepted by `material = { preset = ... }` (spec Table 2.2).
pub const MATERIAL_PRESETS: &[&str] = &["silicon-iron", "vanadium-permendur"];

/// The general network form.
fn read_network(cx: &mut Context<'_>, table: &Table<'_, '_>) -> Option<Built> {
    let mut net = MagneticNetwork::new();
    let mut names: HashMap<String, Range<usize>> = HashMap::new();
    let mut nodes: HashMap<String, NodeId> = HashMap::new();
    let mut branches: HashMap<String, BranchId> = HashMap::new();
    // Branches that were rejected: links to them report nothing more.
    let mut broken: HashSet<String> = HashSet::new();
    let mut ok = true;
    for (key, node) in table_items(cx, table, "node") {
        let Some(item) = Table::open(cx, table, &key, node, NODE_KEYS) else {
            ok = false;
            continue;
        };
        match element_name(cx, &item, &mut names) {
            Some(name) => {
                let id = net.add_node(name.clone());
                nodes.insert(name, id);
            }
            None => ok = false,
        }
    }
    if nodes.is_empty() && ok {
        cx.push(
            Issue::new(
                IssueKind::MissingKey,
                "the network has no nodes: add [[actuator.node]] tables",
            )
            .at(table.span(), "no nodes")
            .key(table.key_path("node"))
            .help(
                "e.g.\n[[actuator.node]]\nname = \"stator\"\n[[actuator.node]]\nname = \"rotor\"",
            ),
        );
        ok = false;
    }
    // Branches: gaps, iron, leakage, magnets, in this order.
    type Adder = fn(
        &mut Context<'_>,
        &Table<'_, '_>,
        &mut MagneticNetwork,
        String,
        NodeId,
        NodeId,
    ) -> Option<Result<BranchId, MagneticsError>>;
    let kinds: [(&str, &[&str], Adder); 4] = [
        ("gap", GAP_KEYS, add_gap),
        ("iron", IRON_KEYS, add_iron),
        ("leakage", LEAKAGE_KEYS, add_leakage),
        ("magnet", MAGNET_KEYS, add_magnet),
    ];
    for (kind, keys, adder) in kinds {
        for (key, node) in table_items(cx, table, kind) {
            let Some(item) = Table::open(cx, table, &key, node, keys) else {
                ok = false;
                continue;
            };
            let name = element_name(cx, &item, &mut names);
            let from = node_ref(cx, &item, "from", &nodes);
            let to = node_ref(cx, &item, "to", &nodes);
            let (Some(name), Some(from), Some(to)) = (name, from, to) else {
                ok = false;
                if let Some(n) = item.get("name").and_then(|n| match n.get_ref() {
                    DeValue::String(s) => Some(s.to_string()),
                    _ => None,
                }) {
                    broken.insert(n);
                }
                // Still read the element's own keys so their problems are reported.
                let mut scratch = MagneticNetwork::new();
                let (a, b) = (scratch.add_node("a"), scratch.add_node("b"));
                let _ = adder(cx, &item, &mut scratch, String::new(), a, b);
                continue;
            };
            match adder(cx, &item, &mut net, name.clone(), from, to) {
                Some(Ok(id)) => {
                    branches.insert(name, id);
                }
                Some(Err(e)) => {
                    cx.push(magnetics_issue(item.path(), item.span(), &e));
                    broken.insert(name);
                    ok = false;
                }
                None => {
                    broken.insert(name);
                    ok = false;
                }
            }
        }
    }
    if net.air_gaps().next().is_none() && ok {
        cx.push(
            Issue::new(IssueKind::MissingKey, "the network has no air gap, so it produces no force: add [[actuator.gap]] tables")
                .at(table.span(), "no air gaps")
                .key(table.key_path("gap"))
                .help("e.g.\n[[actuator.gap]]\nname = \"gap1\"\nfrom = \"pole1\"\nto = \"rotor\"\narea = \"17.5 cm^2\"\nlength = \"0.75 mm\"\nangle = \"0 deg\""),
        );
        ok = false;
    }
    for (key, node) in table_items(cx, table, "coil") {
        let Some(item) = Table::open(cx, table, &key, node, COIL_KEYS) else {
            ok = false;
            continue;
        };
        let name = element_name(cx, &item, &mut names);
        let turns = required_positive(cx, &item, "turns", Dimension::DIMENSIONLESS, "85");
        let links = read_links(cx, &item, &branches, &broken);
        let (Some(name), Some(turns), Some(links)) = (name, turns, links) else {
            ok = false;
            continue;
        };
        match net.add_coil(name, turns, &links) {
            Ok(_) => {}
            Err(e) => {
                cx.push(magnetics_issue(item.path(), item.span(), &e));
                ok = false;
            }
        }
    }
    if net.coils().is_empty() && ok {
        cx.push(
            Issue::new(
                IssueKind::MissingKey,
                "the network has no coils: add [[actuator.coil]] tables",
            )
            .at(table.span(), "no coils")
            .key(table.key_path("coil"))
            .help("e.g.\n[[actuator.coil]]\nname = \"coil1\"\nturns = 85\nlinks = [[\"gap1\", 1]]"),
        );
        ok = false;
    }
    ok.then(|| Built {
        network: net,
        components: vec![0, 1],
        default_selection: None,
        pole_angles: None,
    })
}

fn add_gap(
    cx: &mut Context<'_>,
    item: &Table<'_, '_>,
    net: &mut MagneticNetwork,
    name: String,
    from: NodeId,
    to: NodeId,
) -> Option<Result<BranchId, MagneticsError>> {
    let area = required_positive(cx, item, "area", Dimension::AREA, "\"17.5 cm^2\"");
    let length = required_positive(cx, item, "length", Dimension::LENGTH, "\"0.75 mm\"");
    let normal = gap_normal(cx, item);
    let lever = match item.get("lever") {
        Some(n) => vector3(cx, n, &item.key_path("lever"), Dimension::LENGTH),
        None => Some([0.0; 3]),
    };
    let gap = AirGap {
        area: area?,
        length: length?,
        normal: normal?,
        lever: lever?,
    };
    Some(net.add_air_gap(name, from, to, gap))
}

fn add_iron(
    cx: &mut Context<'_>,
    item: &Table<'_, '_>,
    net: &mut MagneticNetwork,
    name: String,
    from: NodeId,
    to: NodeId,
) -> Option<Result<BranchId, MagneticsError>> {
    let length = required_positive(cx, item, "length", Dimension::LENGTH, "\"40 mm\"");
    let area = required_positive(cx, item, "area", Dimension::AREA, "\"17.5 cm^2\"");
    let material =
        required(cx, item, "material", "{ mu_r = 3000 }").and_then(|n| read_material(cx, item, n));
    let iron = IronPath {
        length: length?,
        area: area?,
        material: material?,
    };
    Some(net.add_iron(name, from, to, iron))
}

fn add_leakage(
    cx: &mut Context<'_>,
    item: &Table<'_, '_>,
    net: &mut MagneticNetwork,
    name: String,
    from: NodeId,
    to: NodeId,
) -> Option<Result<BranchId, MagneticsError>> {
    let p = required_positive(cx, item, "permeance", Dimension::INDUCTANCE, "\"1e-8 H\"")?;
    Some(net.add_leakage(name, from, to, p))
}

fn add_magnet(
    cx: &mut Context<'_>,
    item: &Table<'_, '_>,
    net: &mut MagneticNetwork,
    name: String,
    from: NodeId,
    to: NodeId,
) -> Option<Result<BranchId, MagneticsError>> {
    let length = required_positive(cx, item, "length", Dimension::LENGTH, "\"5 mm\"");
    let area = required_positive(cx, item, "area", Dimension::AREA, "\"4 cm^2\"");
    let coercivity = required_positive(
        cx,
        item,
        "coercivity",
        Dimension::MAGNETIC_FIELD_STRENGTH,
        "\"900 kA/m\"",
    );
    let recoil = match item.get("recoil_permeability") {
        Some(n) => positive(cx, item, "recoil_permeability", n, Dimension::DIMENSIONLESS),
        None => Some(1.05),
    };
    let magnet = PermanentMagnet {
        length: length?,
        area: area?,
        coercivity: coercivity?,
        recoil_permeability: recoil?,
    };
    Some(net.add_magnet(name, from, to, magnet))
}

/// `links = [["gap1", 1], ["gap2", -1]]` (or `"gap1"` alone for sense +1).
fn read_links(
    cx: &mut Context<'_>,
    item: &Table<'_, '_>,
    branches: &HashMap<String, BranchId>,
    broken: &HashSet<String>,
) -> Option<Vec<(BranchId, f64)>> {
    let node = required(cx, item, "links", "[[\"gap1\", 1], [\"gap2\", -1]]")?;
    let path = item.key_path("links");
    let entries = cx.array(node, &path, "[[\"gap1\", 1], [\"gap2\", -1]]")?;
    let mut out = Vec::with_capacity(entries.len());
    let mut ok = true;
    for (i, entry) in entries.iter().enumerate() {
        let epath = format!("{path}[{i}]");
        let (name_node, sense) = match entry.get_ref() {
            DeValue::String(_) => (entry, Some(1.0)),
            DeValue::Array(pair) if pair.len() == 2 => {
                let sense = cx.number(&pair[1], &format!("{epath}[1]"));
                let sense = match sense {
                    Some(s) if s == 1.0 || s == -1.0 => Some(s),
                    Some(s) => {
                        cx.push(out_of_range(
                            &pair[1],
                            epath.clone(),
                            format!("`{epath}`: winding sense {s} is neither 1 nor -1"),
                            "1 drives flux along the branch's from -> to direction, -1 against it",
                        ));
                        None
                    }
                    None => None,
                };
                (&pair[0], sense)
            }
            _ => {
                cx.push(
                    Issue::new(
                        IssueKind::WrongType,
                        format!("`{epath}` must be [\"branch\", 1 or -1] or a branch name"),
                    )
                    .at(entry.span(), "expected [\"branch\", sense]")
                    .key(epath.clone())
                    .help("write links = [[\"gap1\", 1], [\"gap2\", -1]]"),
                );
                ok = false;
                continue;
            }
        };
        let name = cx.string(name_node, &epath);
        let (Some(name), Some(sense)) = (name, sense) else {
            ok = false;
            continue;
        };
        match branches.get(&name) {
            Some(id) => out.push((*id, sense)),
            None if broken.contains(&name) => ok = false,
            None => {
                let mut known: Vec<&str> = branches.keys().map(String::as_str).collect();
                known.sort_unstable();
                let help = match crate::suggest::closest(&name, &known) {
                    Some(s) => format!("did you mean {s:?}? branches: {}", known.join(", ")),
                    None => format!(
                        "a coil links gaps, iron paths, leakage or magnets by name; branches: {}",
                        known.join(", ")
                    ),
                };
                cx.push(
                    Issue::new(
                        IssueKind::System,
                        format!("`{epath}`: unknown branch {name:?}"),
                    )
                    .at(name_node.span(), "unknown branch")
                    .key(epath)
                    .help(help),
                );
                ok = false;
            }
        }
    }
    if out.is_empty() && ok {
        cx.push(out_of_range(
            node,
            path.clone(),
            format!("`{path}` is empty: the coil links nothing"),
            "list the branches the coil is wound around, e.g. links = [[\"gap1\", 1]]",
        ));
        return None;
    }
    ok.then_some(out)
}

/// The keys of `[actuator]` specific to builder type `kind`.
fn builder_keys(kind: &str) -> &'static [&'static str] {
    match kind {
        "two_horseshoes" => TWO_HORSESHOES_KEYS,
        "heteropolar" => HETEROPOLAR_KEYS,
        "three_pole" => THREE_POLE_KEYS,
        "thrust" => THRUST_KEYS,
        "homopolar" => HOMOPOLAR_KEYS,
        "planar_five_leg" | "planar_six_leg" => PLANAR_KEYS,
        "network" => NETWORK_KEYS,
        _ => &[],
    }
}

/// An optional quantity with a default.
fn optional(
    cx: &mut Context<'_>,
    table: &Table<'_, '_>,
    key: &str,
    dim: Dimension,
    default: f64,
    positive_only: bool,
) -> Option<f64> {
    match table.get(key) {
        None => Some(default),
        Some(n) if positive_only => positive(cx, table, key, n, dim),
        Some(n) => cx.quantity(n, &table.key_path(key), dim),
    }
}

/// A non-negative quantity (radius, reach), default 0.
fn non_negative(cx: &mut Context<'_>, table: &Table<'_, '_>, key: &str) -> Option<f64> {
    let v = optional(cx, table, key, Dimension::LENGTH, 0.0, false)?;
    if v >= 0.0 {
        return Some(v);
    }
    let path = table.key_path(key);
    let node = table.get(key)?;
    cx.push(out_of_range(
        node,
        path.clone(),
        format!("`{path}` is {v} m, but it must be >= 0"),
        "give a distance, e.g. \"20 mm\"",
    ));
    None
}

/// An optional iron segment `{ length = .., area = .., material = { .. } }`.
fn segment(cx: &mut Context<'_>, table: &Table<'_, '_>, key: &str) -> Option<Option<IronSegment>> {
    let Some(node) = table.get(key) else {
        return Some(None);
    };
    let t = Table::open(cx, table, key, node, SEGMENT_KEYS)?;
    let length = required_positive(cx, &t, "length", Dimension::LENGTH, "\"40 mm\"");
    let area = required_positive(cx, &t, "area", Dimension::AREA, "\"6 cm^2\"");
    let material =
        required(cx, &t, "material", "{ mu_r = 3000 }").and_then(|n| read_material(cx, &t, n));
    Some(Some(IronSegment {
        length: length?,
        area: area?,
        material: material?,
    }))
}

/// Pole angles from `angles = [...]`, or `poles = n` (and `first_angle`), evenly spaced.
fn pole_angles(cx: &mut Context<'_>, table: &Table<'_, '_>, min: usize) -> Option<Vec<f64>> {
    match (table.get("poles"), table.get("angles")) {
        (_, Some(a)) => {
            if let Some(p) = table.get("poles") {
                cx.push(
                    Issue::new(IssueKind::Conflict, format!("[{}] gives both `poles` and `angles`", table.path()))
                        .at(p.span(), "second pole layout")
                        .key(table.key_path("poles"))
                        .help("give `poles = n` (evenly spaced, with optional `first_angle`) or the list `angles`"),
                );
                return None;
            }
            let path = table.key_path("angles");
            let v = quantity_list(cx, a, &path, Dimension::ANGLE)?;
            if v.len() < min {
                cx.push(out_of_range(a, path.clone(), format!("`{path}` lists {} poles, at least {min} are needed", v.len()), "list one angle per pole, e.g. angles = [\"0 deg\", \"90 deg\", \"180 deg\", \"270 deg\"]"));
                return None;
            }
            Some(v)
        }
        (Some(p), None) => {
            let path = table.key_path("poles");
            let v = cx.number(p, &path)?;
            let first = optional(cx, table, "first_angle", Dimension::ANGLE, 0.0, false)?;
            if v >= min as f64 && v.fract() == 0.0 && v <= 1000.0 {
                let n = v as usize;
                Some(
                    (0..n)
                        .map(|k| first + 2.0 * std::f64::consts::PI * k as f64 / n as f64)
                        .collect(),
                )
            } else {
                cx.push(out_of_range(
                    p,
                    path.clone(),
                    format!(
                        "`{path}` is {v}, but the stator needs a whole number of poles from {min} to 1000"
                    ),
                    "e.g. poles = 8",
                ));
                None
            }
        }
        (None, None) => {
            cx.push(
                Issue::new(IssueKind::MissingKey, format!("[{}] needs `poles` or `angles`", table.path()))
                    .at(table.span(), "no poles")
                    .key(table.key_path("poles"))
                    .help("add e.g. poles = 8 (evenly spaced from +x) or angles = [\"0 deg\", \"120 deg\", \"240 deg\"]"),
            );
            None
        }
    }
}

/// Reads the builder form `kind` and builds its actuator.
fn read_builder(cx: &mut Context<'_>, table: &Table<'_, '_>, kind: &str) -> Option<Built> {
    let d = Dimension::DIMENSIONLESS;
    let mut layout = None;
    let result = match kind {
        "two_horseshoes" => {
            let (pole_area, gap, turns) =
                pole_gap_turns(cx, table, ["\"17.5 cm^2\"", "\"0.75 mm\"", "85"]);
            let stator_iron = segment(cx, table, "stator_iron");
            let rotor_iron = segment(cx, table, "rotor_iron");
            builders::two_horseshoes(&TwoHorseshoesParams {
                pole_area: pole_area?,
                gap: gap?,
                turns: turns?,
                stator_iron: stator_iron?,
                rotor_iron: rotor_iron?,
            })
        }
        "heteropolar" => {
            let angles = pole_angles(cx, table, 2);
            let (pole_area, gap, turns) =
                pole_gap_turns(cx, table, ["\"6 cm^2\"", "\"0.5 mm\"", "100"]);
            let pole_leg = segment(cx, table, "pole_leg");
            let back_iron = segment(cx, table, "back_iron");
            let rotor_iron = segment(cx, table, "rotor_iron");
            let pole_leakage = match table.get("pole_leakage") {
                Some(n) => positive(cx, table, "pole_leakage", n, Dimension::INDUCTANCE).map(Some),
                None => Some(None),
            };
            let rotor_radius = non_negative(cx, table, "rotor_radius");
            let axial_position =
                optional(cx, table, "axial_position", Dimension::LENGTH, 0.0, false);
            let angles = angles?;
            layout = Some(angles.clone());
            builders::heteropolar(&HeteropolarParams {
                pole_angles: angles,
                gap: gap?,
                pole_area: pole_area?,
                turns: turns?,
                pole_leg: pole_leg?,
                back_iron: back_iron?,
                rotor_iron: rotor_iron?,
                pole_leakage: pole_leakage?,
                rotor_radius: rotor_radius?,
                axial_position: axial_position?,
            })
        }
        "three_pole" => {
            let gap = required_positive(cx, table, "gap", Dimension::LENGTH, "\"0.5 mm\"");
            let area = required_positive(cx, table, "area", Dimension::AREA, "\"6 cm^2\"");
            let turns = required_positive(cx, table, "turns", d, "100");
            let g = gap.unwrap_or(1.0);
            let leg = optional(cx, table, "leg_length", Dimension::LENGTH, 300.0 * g, true);
            let rotor = optional(
                cx,
                table,
                "rotor_length",
                Dimension::LENGTH,
                600.0 * g,
                true,
            );
            let back = optional(cx, table, "back_length", Dimension::LENGTH, 900.0 * g, true);
            let material = match table.get("material") {
                Some(n) => read_material(cx, table, n),
                None => Material::linear(3000.0).ok(),
            };
            builders::three_pole(&ThreePoleParams {
                gap: gap?,
                area: area?,
                turns: turns?,
                leg_length: leg?,
                rotor_length: rotor?,
                back_length: back?,
                material: material?,
            })
        }
        "thrust" => {
            let inner =
                required_positive(cx, table, "inner_pole_area", Dimension::AREA, "\"10 cm^2\"");
            let outer =
                required_positive(cx, table, "outer_pole_area", Dimension::AREA, "\"10 cm^2\"");
            let gap = required_positive(cx, table, "gap", Dimension::LENGTH, "\"0.5 mm\"");
            let turns = required_positive(cx, table, "turns", d, "100");
            let stator_iron = segment(cx, table, "stator_iron");
            let disk_iron = segment(cx, table, "disk_iron");
            builders::thrust(&ThrustParams {
                inner_pole_area: inner?,
                outer_pole_area: outer?,
                gap: gap?,
                turns: turns?,
                stator_iron: stator_iron?,
                disk_iron: disk_iron?,
            })
        }
        "homopolar" => {
            let angles = pole_angles(cx, table, 2);
            let (pole_area, gap, turns) =
                pole_gap_turns(cx, table, ["\"6 cm^2\"", "\"0.5 mm\"", "100"]);
            let separation = required_positive(
                cx,
                table,
                "plane_separation",
                Dimension::LENGTH,
                "\"40 mm\"",
            );
            let magnet = required(
                cx,
                table,
                "magnet",
                "{ length = \"5 mm\", area = \"10 cm^2\", coercivity = \"900 kA/m\" }",
            )
            .and_then(|n| Table::open(cx, table, "magnet", n, HOMOPOLAR_MAGNET_KEYS))
            .and_then(|t| {
                let length = required_positive(cx, &t, "length", Dimension::LENGTH, "\"5 mm\"");
                let area = required_positive(cx, &t, "area", Dimension::AREA, "\"10 cm^2\"");
                let hc = required_positive(
                    cx,
                    &t,
                    "coercivity",
                    Dimension::MAGNETIC_FIELD_STRENGTH,
                    "\"900 kA/m\"",
                );
                let mu = optional(cx, &t, "recoil_permeability", d, 1.05, true);
                Some(PermanentMagnet {
                    length: length?,
                    area: area?,
                    coercivity: hc?,
                    recoil_permeability: mu?,
                })
            });
            let rotor_iron = segment(cx, table, "rotor_iron");
            let stator_iron = segment(cx, table, "stator_iron");
            let leakage = match table.get("magnet_leakage") {
                Some(n) => {
                    positive(cx, table, "magnet_leakage", n, Dimension::INDUCTANCE).map(Some)
                }
                None => Some(None),
            };
            let rotor_radius = non_negative(cx, table, "rotor_radius");
            builders::homopolar(&HomopolarParams {
                pole_angles: angles?,
                gap: gap?,
                pole_area: pole_area?,
                turns: turns?,
                magnet: magnet?,
                plane_separation: separation?,
                rotor_iron: rotor_iron?,
                stator_iron: stator_iron?,
                magnet_leakage: leakage?,
                rotor_radius: rotor_radius?,
            })
        }
        "planar_five_leg" | "planar_six_leg" => {
            let gap = required_positive(cx, table, "gap", Dimension::LENGTH, "\"0.5 mm\"");
            let leg_area = required_positive(cx, table, "leg_area", Dimension::AREA, "\"4 cm^2\"");
            let turns = required_positive(cx, table, "turns", d, "100");
            let offset = required_positive(cx, table, "offset", Dimension::LENGTH, "\"30 mm\"");
            let reach = non_negative(cx, table, "reach");
            let params = PlanarParams {
                gap: gap?,
                leg_area: leg_area?,
                turns: turns?,
                offset: offset?,
                reach: reach?,
            };
            if kind == "planar_five_leg" {
                builders::planar_five_leg(&params)
            } else {
                builders::planar_six_leg(&params)
            }
        }
        _ => return None,
    };
    match result {
        Ok(actuator) => {
            let bias = actuator
                .selection
                .control_names
                .iter()
                .position(|n| n == "I_b");
            Some(Built {
                components: actuator.components.iter().map(|c| c.index()).collect(),
                default_selection: Some((
                    actuator.selection.matrix,
                    actuator.selection.control_names,
                    bias,
                )),
                pole_angles: layout,
                network: actuator.network,
            })
        }
        Err(e) => {
            cx.push(magnetics_issue(table.path(), table.span(), &e));
            None
        }
    }
}

/// What reading `[selection]` produced.
struct Selection {
    matrix: Mat<f64>,
    controls: Vec<String>,
    bias: Option<usize>,
}

fn read_selection(cx: &mut Context<'_>, top: &Table<'_, '_>, built: &Built) -> Option<Selection> {
    let coils = built.network.coils();
    let identity = || -> DefaultSelection {
        (
            Mat::from_fn(
                coils.len(),
                coils.len(),
                |i, j| if i == j { 1.0 } else { 0.0 },
            ),
            coils.iter().map(|c| c.name.clone()).collect(),
            None,
        )
    };
    let Some(node) = top.get("selection") else {
        let (matrix, controls, bias) = built.default_selection.clone().unwrap_or_else(identity);
        return Some(Selection {
            matrix,
            controls,
            bias,
        });
    };
    let table = Table::open(cx, top, "selection", node, SELECTION_KEYS)?;
    let rule = match table.get("rule") {
        None => None,
        Some(n) => Some((cx.string(n, &table.key_path("rule"))?, n)),
    };
    let (matrix, mut controls, matrix_node) = match (rule, table.get("matrix")) {
        (Some(_), Some(m)) => {
            cx.push(
                Issue::new(
                    IssueKind::Conflict,
                    "[selection] gives both `rule` and `matrix`",
                )
                .at(m.span(), "second selection law")
                .key(table.key_path("matrix"))
                .help("give the law once: a generated rule or an explicit matrix"),
            );
            return None;
        }
        (None, Some(m)) => (read_matrix(cx, &table.key_path("matrix"), m)?, None, m),
        (rule, None) => {
            let (name, n) = match rule {
                Some((name, n)) => (name, n),
                None => ("builder".to_string(), node),
            };
            let generated = match name.as_str() {
                "builder" => built.default_selection.clone().map(Ok),
                "identity" => Some(Ok(identity())),
                "heteropolar" | "horseshoe" => built.pole_angles.as_ref().map(|a| {
                    let law = if name == "heteropolar" {
                        CurrentSelection::heteropolar(a)
                    } else {
                        CurrentSelection::horseshoe(a)
                    };
                    law.map(|l| {
                        let bias = l.control_names.iter().position(|c| c == "I_b");
                        (l.matrix, l.control_names, bias)
                    })
                }),
                _ => {
                    cx.push(out_of_range(
                        n,
                        table.key_path("rule"),
                        format!("unknown selection rule {name:?}"),
                        &format!("valid rules: {}", SELECTION_RULES.join(", ")),
                    ));
                    return None;
                }
            };
            match generated {
                Some(Ok((m, names, _))) => (m, Some(names), n),
                Some(Err(e)) => {
                    cx.push(magnetics_issue(table.path(), n.span(), &e));
                    return None;
                }
                None => {
                    cx.push(
                        Issue::new(IssueKind::System, format!("selection rule {name:?} is not available for this actuator"))
                            .at(n.span(), "no such law here")
                            .key(table.key_path("rule"))
                            .help("\"builder\" needs a builder type; \"heteropolar\" and \"horseshoe\" need type = \"heteropolar\"; otherwise give matrix = [[...]]"),
                    );
                    return None;
                }
            }
        }
    };
    if matrix.nrows() != coils.len() {
        cx.push(
            Issue::new(
                IssueKind::Shape,
                format!(
                    "`{}` has {} rows, but the actuator has {} coils ({})",
                    table.key_path("matrix"),
                    matrix.nrows(),
                    coils.len(),
                    coils
                        .iter()
                        .map(|c| c.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
            .at(matrix_node.span(), "wrong size")
            .key(table.key_path("matrix"))
            .help("C is coils x controls: one row per coil, in the order the coils are defined"),
        );
        return None;
    }
    if let Some(n) = table.get("controls") {
        let list = cx.string_list(n, &table.key_path("controls"))?;
        if list.len() != matrix.ncols() {
            cx.push(
                Issue::new(
                    IssueKind::Shape,
                    format!(
                        "`{}` has {} names, but the selection has {} columns",
                        table.key_path("controls"),
                        list.len(),
                        matrix.ncols()
                    ),
                )
                .at(n.span(), "wrong size")
                .key(table.key_path("controls"))
                .help("name each control term (column of the selection) once"),
            );
            return None;
        }
        for (i, name) in list.iter().enumerate() {
            if list[..i].contains(name) || name.is_empty() || name.contains([',', '=', ' ']) {
                cx.push(out_of_range(
                    n,
                    table.key_path("controls"),
                    format!(
                        "control name {name:?} is empty, repeated or contains `,`, `=` or a space"
                    ),
                    "use short unique names such as \"i_x\", \"i_y\", \"I_b\"",
                ));
                return None;
            }
        }
        controls = Some(list);
    }
    let controls =
        controls.unwrap_or_else(|| (0..matrix.ncols()).map(|j| format!("c{}", j + 1)).collect());
    let bias = match table.get("bias") {
        None => controls.iter().position(|c| c == "I_b"),
        Some(n) => {
            let name = cx.string(n, &table.key_path("bias"))?;
            match controls.iter().position(|c| *c == name) {
                Some(k) => Some(k),
                None => {
                    cx.push(out_of_range(
                        n,
                        table.key_path("bias"),
                        format!(
                            "`{}`: {name:?} is not one of the controls",
                            table.key_path("bias")
                        ),
                        &format!("the controls are: {}", controls.join(", ")),
                    ));
                    return None;
                }
            }
        }
    };
    let matrix = match table.get("project") {
        None => matrix,
        Some(n) => {
            let path = table.key_path("project");
            let DeValue::Boolean(project) = n.get_ref() else {
                cx.push(
                    Issue::new(
                        IssueKind::WrongType,
                        format!(
                            "`{path}` must be true or false, found {}",
                            type_name(n.get_ref())
                        ),
                    )
                    .at(n.span(), "expected a boolean")
                    .key(path)
                    .help(
                        "project = true removes the coil currents that make no flux (spec 2.11.6)",
                    ),
                );
                return None;
            };
            if *project {
                let projected = book_matrices(&built.network, &Pose::CENTRED).and_then(|book| {
                    CurrentSelection::new(matrix, controls.clone())?
                        .project_out_null_currents(&book.n)
                });
                match projected {
                    Ok(p) => p.matrix,
                    Err(e) => {
                        cx.push(magnetics_issue(table.path(), n.span(), &e));
                        return None;
                    }
                }
            } else {
                matrix
            }
        }
    };
    Some(Selection {
        matrix,
        controls,
        bias,
    })
}

fn read_matrix(cx: &mut Context<'_>, path: &str, node: &Node<'_>) -> Option<Mat<f64>> {
    let rows = cx.array(node, path, "[[1, 1], [-1, 1]]")?;
    let mut values: Vec<Vec<f64>> = Vec::with_capacity(rows.len());
    let mut ok = true;
    for (i, row) in rows.iter().enumerate() {
        match cx.number_list(row, &format!("{path}[{i}]")) {
            Some(r) => values.push(r),
            None => ok = false,
        }
    }
    if !ok {
        return None;
    }
    let ncols = values.first().map_or(0, Vec::len);
    if ncols == 0 || values.iter().any(|r| r.len() != ncols) {
        cx.push(
            Issue::new(
                IssueKind::Shape,
                format!("`{path}` must be a non-empty matrix with rows of equal length"),
            )
            .at(node.span(), "ragged or empty")
            .key(path.to_string())
            .help("one row per coil, one column per control term, e.g. [[1, 1], [-1, 1]]"),
        );
        return None;
    }
    Some(Mat::from_fn(values.len(), ncols, |i, j| values[i][j]))
}

fn read_operating_point(
    cx: &mut Context<'_>,
    top: &Table<'_, '_>,
    built: &Built,
    selection: &Selection,
) -> Option<OperatingPoint> {
    let mut control = vec![0.0; selection.controls.len()];
    let Some(node) = top.get("operating_point") else {
        return Some(OperatingPoint {
            pose: Pose::CENTRED,
            control,
        });
    };
    let table = Table::open(cx, top, "operating_point", node, OPERATING_POINT_KEYS)?;
    // Pose: a string or coordinate keys, not both.
    let mut pose = Pose::CENTRED;
    let mut pose_span = table.span();
    if let Some(n) = table.get("pose") {
        pose_span = n.span();
        let text = cx.string(n, &table.key_path("pose"))?;
        match parse_pose(&text) {
            Ok(p) => pose = p,
            Err(e) => {
                cx.push(
                    Issue::new(IssueKind::Unit, format!("`{}`: {e}", table.key_path("pose")))
                        .at(n.span(), "cannot read this pose")
                        .key(table.key_path("pose"))
                        .help("write e.g. pose = \"x = 10 um, y = 0\"; coordinates x, y, z (length) and rx, ry, rz (angle)"),
                );
                return None;
            }
        }
    }
    for (k, key) in POSE_KEYS.iter().enumerate() {
        let Some(n) = table.get(key) else { continue };
        if table.get("pose").is_some() {
            cx.push(
                Issue::new(
                    IssueKind::Conflict,
                    format!("[operating_point] gives both `pose` and `{key}`"),
                )
                .at(n.span(), "second pose")
                .key(table.key_path(key))
                .help("give the pose once: pose = \"x = 10 um\" or the coordinate keys x, y, ..."),
            );
            return None;
        }
        let dim = if k < 3 {
            Dimension::LENGTH
        } else {
            Dimension::ANGLE
        };
        pose = pose.with_coordinate(k, cx.quantity(n, &table.key_path(key), dim)?);
        pose_span = n.span();
    }
    // Gap closure at the nominal pose is reported here, at the pose.
    for (_, branch, gap) in built.network.air_gaps() {
        let d = pose.displacement(gap.lever);
        let g = gap.length - (gap.normal[0] * d[0] + gap.normal[1] * d[1] + gap.normal[2] * d[2]);
        if g <= 0.0 {
            cx.push(
                Issue::new(
                    IssueKind::OutOfRange,
                    format!(
                        "the operating pose closes air gap {:?}: its length would be {:.4e} m (nominal {:.4e} m)",
                        branch.name, g, gap.length
                    ),
                )
                .at(pose_span.clone(), "gap closed at this pose")
                .key(table.path().to_string())
                .help("keep every displacement smaller than the gap it moves towards"),
            );
            return None;
        }
    }
    // Currents: by name (a table) or in column order (an array).
    if let Some(n) = table.get("currents") {
        let path = table.key_path("currents");
        match n.get_ref() {
            DeValue::Table(_) => {
                let names: Vec<&str> = selection.controls.iter().map(String::as_str).collect();
                let t = Table::open(cx, &table, "currents", n, &names)?;
                let mut ok = true;
                for (k, name) in names.iter().enumerate() {
                    if let Some(v) = t.get(name) {
                        match cx.quantity(v, &t.key_path(name), Dimension::CURRENT) {
                            Some(v) => control[k] = v,
                            None => ok = false,
                        }
                    }
                }
                if !ok {
                    return None;
                }
            }
            _ => {
                let values = quantity_list(cx, n, &path, Dimension::CURRENT)?;
                if values.len() != control.len() {
                    cx.push(
                        Issue::new(IssueKind::Shape, format!("`{path}` has {} values, but there are {} controls ({})", values.len(), control.len(), selection.controls.join(", ")))
                            .at(n.span(), "wrong size")
                            .key(path)
                            .help("give one current per control term, or a table by name: currents = { I_b = \"6.32 A\" }"),
                    );
                    return None;
                }
                control = values;
            }
        }
    }
    if let Some(n) = table.get("bias_flux_density") {
        let path = table.key_path("bias_flux_density");
        let target = positive(
            cx,
            &table,
            "bias_flux_density",
            n,
            Dimension::MAGNETIC_FLUX_DENSITY,
        )?;
        if target > MAX_BIAS_FLUX_DENSITY {
            cx.push(
                Issue::new(
                    IssueKind::OutOfRange,
                    format!(
                        "`{path}` is {} T, beyond the {MAX_BIAS_FLUX_DENSITY} T that any magnetic bearing can carry",
                        if target < 1e6 { format!("{target}") } else { format!("{target:e}") }
                    ),
                )
                .at(n.span(), "out of range")
                .key(path)
                .help("iron saturates near 1.2-2.4 T; give e.g. bias_flux_density = \"0.6 T\""),
            );
            return None;
        }
        let Some(k) = selection.bias else {
            cx.push(
                Issue::new(IssueKind::MissingKey, format!("`{path}` needs a bias control: name it in [selection] bias"))
                    .at(n.span(), "which control is the bias?")
                    .key(path)
                    .help("add bias = \"I_b\" to [selection], naming the column that carries the bias current"),
            );
            return None;
        };
        if let Some(t) = table.get("currents").and_then(|c| match c.get_ref() {
            DeValue::Table(t) => t.get(selection.controls[k].as_str()),
            _ => Some(c),
        }) {
            cx.push(
                Issue::new(
                    IssueKind::Conflict,
                    format!("the bias current is given twice: in `currents` and as `{path}`"),
                )
                .at(t.span(), "bias current given here")
                .key(table.key_path("currents"))
                .help("give the bias either as a current or as a flux density"),
            );
            return None;
        }
        match bias_for_flux_density(&built.network, &selection.matrix, k, target) {
            Ok(i_b) => control[k] = i_b,
            Err(e) => {
                cx.push(
                    Issue::new(IssueKind::System, format!("`{path}`: {e}"))
                        .at(n.span(), "cannot reach this flux density")
                        .key(path),
                );
                return None;
            }
        }
    }
    Some(OperatingPoint { pose, control })
}

/// The largest `bias_flux_density` accepted, T: far above the saturation of any iron
/// (about 2.4 T), so that only overflowing values (`"1e200 T"`) are refused.
const MAX_BIAS_FLUX_DENSITY: f64 = 100.0;

/// The bias current that makes the largest gap flux density at the centred pose,
/// with every other control at zero, equal to `target` (T).
///
/// One solve for a linear network without magnets (the flux density is proportional
/// to the bias current); otherwise a secant iteration on the nonlinear solve.
fn bias_for_flux_density(
    net: &MagneticNetwork,
    selection: &Mat<f64>,
    column: usize,
    target: f64,
) -> Result<f64, MagneticsError> {
    let prepared = PreparedNetwork::new(net)?;
    let mut control = vec![0.0; selection.ncols()];
    let mut peak = |i_b: f64| -> Result<f64, MagneticsError> {
        control[column] = i_b;
        let currents = coil_currents(selection, &control)?;
        let solution = prepared.solve(&Pose::CENTRED, &currents)?;
        Ok(solution
            .gap_flux_density()
            .iter()
            .fold(0.0_f64, |m, &(_, b)| m.max(b.abs())))
    };
    let at_zero = peak(0.0)?;
    let (mut i0, mut f0) = (0.0, at_zero - target);
    // The response to 1 A of bias, taken before `target` enters, so that a large
    // target cannot cancel it away.
    let unit = peak(1.0)? - at_zero;
    if !(unit.is_finite() && unit > 0.0) {
        return Err(MagneticsError::Topology(format!(
            "the bias control (column {}) drives no flux through any air gap",
            column + 1
        )));
    }
    let mut i1 = -f0 / unit;
    for _ in 0..100 {
        let f1 = peak(i1)? - target;
        if f1.abs() <= 1e-13 * target || (i1 - i0).abs() <= 1e-15 * i1.abs() {
            return Ok(i1);
        }
        let slope = (f1 - f0) / (i1 - i0);
        if !(slope.is_finite() && slope != 0.0) {
            break;
        }
        (i0, f0) = (i1, f1);
        i1 -= f1 / slope;
    }
    Err(MagneticsError::NoConvergence {
        iterations: 100,
        residual: target,
    })
}
