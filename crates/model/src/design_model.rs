//! The bearing-design schema: `[requirements]` (spec 5.1.1), `[choices]` (the free
//! parameters of Table 3.3 and 5.1.5), an optional amplifier `[catalog]` (Table 5.1 by
//! default) and an optional `[search]` listing the values each free parameter may take.
//!
//! See `docs/model-format.md` ("Bearing design specs") for the format.

use std::path::Path;

use ambkit_design::{
    Amplifier, AmplifierCatalog, AmplifierChoice, CoilArrangement, CoilLimits, CoilPacking,
    DesignChoices, IronRatioChoice, Objective, Requirements, SearchConstraints, SearchOptions,
    SearchSpace, StatorMaterial, StatorRequirements, TurnsRounding,
};
use ambkit_magnetics::MaterialPreset;
use toml::de::DeValue;

use crate::document::{
    Context, Node, Table, missing, out_of_range, parse_document, required_table, table_items,
};
use crate::error::{Issue, IssueKind, ModelError};
use crate::lti_model::{ModelInfo, read_info, read_model_file};
use crate::units::Dimension;

/// Keys valid at the top level of a design spec.
pub const DESIGN_TOP_LEVEL_KEYS: &[&str] =
    &["model", "requirements", "choices", "catalog", "search"];
/// Keys valid in `[requirements]`.
pub const REQUIREMENT_KEYS: &[&str] = &[
    "peak_force",
    "rms_force",
    "slew_rate",
    "gap",
    "shaft_radius",
    "max_speed",
];
/// Keys valid in `[choices]`.
pub const CHOICE_KEYS: &[&str] = &[
    "poles",
    "coils",
    "material",
    "saturation",
    "flux_splitting",
    "iron_ratio",
    "journal_radius",
    "coil_area",
    "linear_fraction",
    "max_bias_ratio",
    "amplifier",
    "turns",
    "copper_factor",
    "current_density",
    "coil_packing",
    "stator_density",
    "journal_density",
    "copper_density",
    "max_surface_speed",
    "max_dn",
    "copper_resistivity",
];
/// Keys valid in `[catalog]`.
pub const CATALOG_KEYS: &[&str] = &["file", "amplifier"];
/// Keys valid in each `[[catalog.amplifier]]`.
pub const AMPLIFIER_KEYS: &[&str] = &["model", "max_current", "max_voltage", "cost"];
/// Keys valid in `[search]`.
pub const SEARCH_KEYS: &[&str] = &[
    "poles",
    "coils",
    "iron_ratio",
    "flux_splitting",
    "max_bias_ratio",
    "materials",
    "coil_packing",
    "amplifiers",
    "objective",
    "pareto",
    "max_outer_diameter",
    "max_axial_length",
    "max_weight",
    "max_kva",
    "journal_speed",
    "leakage",
];
/// Keys valid in a range table `{ from, to, count }` of `[search]`.
pub const RANGE_KEYS: &[&str] = &["from", "to", "count"];

/// A validated design spec.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignSpec {
    /// The file name the spec was read from.
    pub file: String,
    /// Metadata from `[model]`.
    pub info: ModelInfo,
    /// What to size: the full chapter-5 design or the chapter-3 stator.
    pub sizing: Sizing,
    /// The design choices (defaults: those of spec 5.3).
    pub choices: DesignChoices,
    /// Name of the stator material of the choices.
    pub material: String,
    /// Copper resistivity, Ω·m (for the copper loss).
    pub copper_resistivity: f64,
    /// The amplifier catalog.
    pub catalog: AmplifierCatalog,
    /// The search, when `[search]` is present.
    pub search: Option<DesignSearch>,
}

/// What a spec asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sizing {
    /// The chapter-5 sequence with amplifier matching (`rms_force` and `slew_rate`
    /// given).
    Full(Requirements),
    /// The chapter-3 stator sizing for a given coil area (no amplifier data), spec 3.6.
    Stator(StatorRequirements),
}

/// The `[search]` table: the space and options.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignSearch {
    /// Values of every free parameter (a single value where `[search]` lists none: the
    /// one of `[choices]`).
    pub space: SearchSpace,
    /// Objective, Pareto pair and constraints.
    pub options: SearchOptions,
}

impl DesignSpec {
    /// `model.name` if given, otherwise the file name without directory and extension.
    pub fn display_name(&self) -> String {
        self.info.display_name(&self.file)
    }
}

/// Reads and validates the design spec at `path` (a catalog file is resolved relative
/// to the spec's directory).
pub fn load_design_spec(path: &Path) -> Result<DesignSpec, ModelError> {
    let (name, source) = read_model_file(
        path,
        "give the path of a TOML design spec, e.g. examples/design/sec_5_3.toml",
    )?;
    let base = path.parent().unwrap_or(Path::new("."));
    parse_design_spec(&source, &name, base)
}

/// Parses and validates design-spec text; `name` labels errors, `base_dir` resolves a
/// catalog file.
///
/// ```
/// let text = r#"
/// [requirements]
/// peak_force = "6500 N"
/// rms_force = "3500 N"
/// slew_rate = "5e6 N/s"
/// gap = "0.6 mm"
/// shaft_radius = "5 cm"
/// max_speed = "8000 rpm"
/// [choices]
/// poles = 8
/// coils = "horseshoe"
/// "#;
/// let spec = ambkit_model::parse_design_spec(text, "spec.toml", std::path::Path::new("."))?;
/// assert_eq!(spec.choices.n_poles, 8);
/// # Ok::<(), ambkit_model::ModelError>(())
/// ```
pub fn parse_design_spec(
    source: &str,
    name: &str,
    base_dir: &Path,
) -> Result<DesignSpec, ModelError> {
    let root = parse_document(source, name)?;
    let mut cx = Context::new(source);
    let top = Table::root(&mut cx, &root, DESIGN_TOP_LEVEL_KEYS);
    let info = read_info(&mut cx, &top);
    let req_table = required_table(
        &mut cx,
        &top,
        "requirements",
        REQUIREMENT_KEYS,
        "the spec has no performance requirements: add a [requirements] table",
        "see examples/design/sec_5_3.toml",
    );
    let requirements = req_table
        .as_ref()
        .and_then(|t| read_requirements(&mut cx, t));
    let catalog = match top.get("catalog") {
        Some(n) => Table::open(&mut cx, &top, "catalog", n, CATALOG_KEYS)
            .and_then(|t| read_catalog(&mut cx, &t, base_dir)),
        None => Some(AmplifierCatalog::advanced_motion_controls()),
    };
    let choice_table = top
        .get("choices")
        .and_then(|n| Table::open(&mut cx, &top, "choices", n, CHOICE_KEYS));
    let choices = match (top.get("choices"), &choice_table) {
        (Some(_), Some(t)) => read_choices(&mut cx, t, catalog.as_ref()),
        (Some(_), None) => None,
        (None, _) => Some(default_choices()),
    };
    let sizing = match (&req_table, requirements, &choices) {
        (Some(t), Some(r), Some(c)) => sizing(&mut cx, t, choice_table.as_ref(), r, c.coil_area),
        _ => None,
    };
    let search = match (top.get("search"), &choices, &catalog, sizing) {
        (Some(n), Some(c), Some(cat), Some(sz)) => {
            let t = Table::open(&mut cx, &top, "search", n, SEARCH_KEYS);
            if let (Some(t), Sizing::Stator(_)) = (&t, sz) {
                cx.push(
                    Issue::new(
                        IssueKind::Conflict,
                        "a design search runs the chapter-5 sequence, which needs rms_force and slew_rate in [requirements]",
                    )
                    .at(t.span(), "search without amplifier requirements")
                    .key(t.path().to_string())
                    .help("add rms_force and slew_rate to [requirements] (and remove choices.coil_area)"),
                );
                None
            } else {
                t.and_then(|t| read_search(&mut cx, &t, c, cat)).map(Some)
            }
        }
        (None, _, _, _) => Some(None),
        _ => None,
    };
    let spec = match (info, sizing, choices, catalog, search) {
        (Some(info), Some(sizing), Some(c), Some(catalog), Some(search)) => Some(DesignSpec {
            file: name.to_string(),
            info,
            sizing,
            choices: c.choices,
            material: c.material.name,
            copper_resistivity: c.copper_resistivity,
            catalog,
            search,
        }),
        _ => None,
    };
    cx.finish(name, spec)
}

/// The choices of `[choices]` with the material that set their saturation and density.
#[derive(Clone)]
struct Choices {
    choices: DesignChoices,
    material: StatorMaterial,
    copper_resistivity: f64,
    coil_area: Option<f64>,
}

fn default_choices() -> Choices {
    let material = StatorMaterial::vanadium_permendur();
    let mut choices = DesignChoices::section_5_3();
    choices.saturation = material.saturation;
    choices.densities.stator_iron = material.density;
    choices.densities.journal = material.density;
    Choices {
        choices,
        material,
        copper_resistivity: ambkit_design::COPPER_RESISTIVITY_20C,
        coil_area: None,
    }
}

/// An optional quantity checked against `lo < v < hi` (`closed_hi`: `v <= hi`; `lo`
/// inclusive when `closed_lo`), `default` when absent.
struct Bounds {
    lo: f64,
    hi: f64,
    closed_lo: bool,
    closed_hi: bool,
    valid: &'static str,
}

const POSITIVE: Bounds = Bounds {
    lo: 0.0,
    hi: f64::INFINITY,
    closed_lo: false,
    closed_hi: false,
    valid: "a value > 0",
};
const NON_NEGATIVE: Bounds = Bounds {
    lo: 0.0,
    hi: f64::INFINITY,
    closed_lo: true,
    closed_hi: false,
    valid: "a value >= 0",
};
const IRON_RATIO: Bounds = Bounds {
    lo: 0.0,
    hi: 1.0,
    closed_lo: false,
    closed_hi: false,
    valid: "0 < f_i < 1, or \"square\"",
};
const UNIT_FRACTION: Bounds = Bounds {
    lo: 0.0,
    hi: 1.0,
    closed_lo: false,
    closed_hi: true,
    valid: "0 < value <= 1",
};
const BIAS_RATIO: Bounds = Bounds {
    lo: 0.0,
    hi: 0.5,
    closed_lo: false,
    closed_hi: true,
    valid: "0 < I_b/I_sat <= 0.5",
};

impl Bounds {
    fn holds(&self, v: f64) -> bool {
        let above = if self.closed_lo {
            v >= self.lo
        } else {
            v > self.lo
        };
        let below = if self.closed_hi {
            v <= self.hi
        } else {
            v < self.hi
        };
        above && below
    }
}

/// A quantity of dimension `dim` within `bounds`, or an issue.
fn bounded(
    cx: &mut Context<'_>,
    node: &Node<'_>,
    path: &str,
    dim: Dimension,
    bounds: &Bounds,
) -> Option<f64> {
    let v = cx.quantity(node, path, dim)?;
    if bounds.holds(v) {
        Some(v)
    } else {
        cx.push(out_of_range(node, path, bounds.valid));
        None
    }
}

/// `t.key` as a bounded quantity, `default` when absent; `Err(())` after an issue.
fn optional(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    key: &str,
    dim: Dimension,
    bounds: &Bounds,
    default: f64,
) -> Option<f64> {
    match t.get(key) {
        Some(n) => bounded(cx, n, &t.key_path(key), dim, bounds),
        None => Some(default),
    }
}

fn required(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    key: &str,
    dim: Dimension,
    bounds: &Bounds,
    example: &str,
) -> Option<f64> {
    match t.get(key) {
        Some(n) => bounded(cx, n, &t.key_path(key), dim, bounds),
        None => {
            cx.push(missing(t, key, example));
            None
        }
    }
}

/// `[requirements]` as read: the amplifier pair is optional (chapter-3 sizing).
#[derive(Clone, Copy)]
struct RequirementParts {
    peak_force: f64,
    gap: f64,
    shaft_radius: f64,
    max_speed: f64,
    /// `(rms_force, slew_rate)` when both are given.
    amplifier: Option<(f64, f64)>,
}

fn read_requirements(cx: &mut Context<'_>, t: &Table<'_, '_>) -> Option<RequirementParts> {
    let slew = Dimension::FORCE.checked_div(Dimension::TIME)?;
    let peak = required(
        cx,
        t,
        "peak_force",
        Dimension::FORCE,
        &POSITIVE,
        "\"6500 N\"",
    );
    let gap = required(cx, t, "gap", Dimension::LENGTH, &POSITIVE, "\"0.6 mm\"");
    let shaft = optional(cx, t, "shaft_radius", Dimension::LENGTH, &NON_NEGATIVE, 0.0);
    let speed = optional(
        cx,
        t,
        "max_speed",
        Dimension::ANGULAR_VELOCITY,
        &NON_NEGATIVE,
        0.0,
    );
    let amplifier = match (t.get("rms_force"), t.get("slew_rate")) {
        (None, None) => Some(None),
        (Some(_), None) | (None, Some(_)) => {
            let (have, lack, example) = if t.get("rms_force").is_some() {
                ("rms_force", "slew_rate", "\"5e6 N/s\"")
            } else {
                ("slew_rate", "rms_force", "\"3500 N\"")
            };
            cx.push(missing(t, lack, example).help(format!(
                "the chapter-5 sequence (amplifier matching) needs both rms_force and slew_rate; \
                     `{have}` is given, so add e.g. {lack} = {example}"
            )));
            None
        }
        (Some(_), Some(_)) => {
            let rms = required(
                cx,
                t,
                "rms_force",
                Dimension::FORCE,
                &POSITIVE,
                "\"3500 N\"",
            );
            let rate = required(cx, t, "slew_rate", slew, &POSITIVE, "\"5e6 N/s\"");
            match (rms, rate, peak) {
                (Some(r), Some(_), Some(p)) if r > p => {
                    if let Some(n) = t.get("rms_force") {
                        cx.push(out_of_range(
                            n,
                            &t.key_path("rms_force"),
                            "an RMS force no larger than peak_force",
                        ));
                    }
                    None
                }
                (Some(r), Some(d), _) => Some(Some((r, d))),
                _ => None,
            }
        }
    };
    Some(RequirementParts {
        peak_force: peak?,
        gap: gap?,
        shaft_radius: shaft?,
        max_speed: speed?,
        amplifier: amplifier?,
    })
}

/// Combines the requirements with the choices' coil area into what to size.
fn sizing(
    cx: &mut Context<'_>,
    req_table: &Table<'_, '_>,
    choice_table: Option<&Table<'_, '_>>,
    r: RequirementParts,
    coil_area: Option<f64>,
) -> Option<Sizing> {
    match (r.amplifier, coil_area) {
        (Some((rms_force, slew_rate)), None) => Some(Sizing::Full(Requirements {
            peak_force: r.peak_force,
            rms_force,
            slew_rate,
            gap: r.gap,
            shaft_radius: r.shaft_radius,
            max_speed: r.max_speed,
        })),
        (None, Some(coil_area)) => Some(Sizing::Stator(StatorRequirements {
            peak_force: r.peak_force,
            gap: r.gap,
            shaft_radius: r.shaft_radius,
            max_speed: r.max_speed,
            coil_area,
        })),
        (Some(_), Some(_)) => {
            if let Some(t) = choice_table
                && let Some(n) = t.get("coil_area")
            {
                cx.push(
                    Issue::new(
                        IssueKind::Conflict,
                        "`choices.coil_area` is given, but with rms_force and slew_rate the coil area comes from the amplifier (chapter 5)",
                    )
                    .at(n.span(), "conflicts with the amplifier sequence")
                    .key(t.key_path("coil_area"))
                    .help("remove coil_area for the chapter-5 design, or remove rms_force and slew_rate for the chapter-3 stator sizing"),
                );
            }
            None
        }
        (None, None) => {
            cx.push(
                Issue::new(
                    IssueKind::MissingKey,
                    "nothing sizes the coils: [requirements] has no rms_force and slew_rate, and [choices] no coil_area",
                )
                .at(req_table.span(), "no amplifier requirements")
                .key(req_table.key_path("slew_rate"))
                .help("add rms_force and slew_rate for the chapter-5 design with amplifier matching, or [choices] coil_area = \"0.4 cm^2\" for the chapter-3 stator sizing (spec 3.6)"),
            );
            None
        }
    }
}

/// One word of a fixed set, e.g. `coils = "horseshoe"`.
fn keyword<T: Copy>(
    cx: &mut Context<'_>,
    node: &Node<'_>,
    path: &str,
    words: &[(&str, T)],
) -> Option<T> {
    let text = cx.string(node, path)?;
    let key = text.trim().to_ascii_lowercase().replace('_', "-");
    if let Some((_, v)) = words.iter().find(|(w, _)| *w == key) {
        return Some(*v);
    }
    let valid: Vec<String> = words.iter().map(|(w, _)| format!("\"{w}\"")).collect();
    cx.push(
        Issue::new(
            IssueKind::OutOfRange,
            format!("`{path}` = \"{text}\" is not one of {}", valid.join(", ")),
        )
        .at(node.span(), "unknown value")
        .key(path.to_string())
        .help(format!("write one of {}", valid.join(", "))),
    );
    None
}

const ARRANGEMENTS: &[(&str, CoilArrangement)] = &[
    ("independent", CoilArrangement::Independent),
    ("horseshoe", CoilArrangement::HorseshoePaired),
];
const PACKINGS: &[(&str, CoilPacking)] = &[
    ("removable", CoilPacking::Removable),
    ("fully-packed", CoilPacking::FullyPacked),
];
const ROUNDINGS: &[(&str, TurnsRounding)] = &[
    ("nearest", TurnsRounding::Nearest),
    ("exact", TurnsRounding::Exact),
    ("up", TurnsRounding::Up),
];

/// A whole number of poles, at least 3.
fn poles(cx: &mut Context<'_>, node: &Node<'_>, path: &str) -> Option<usize> {
    let v = cx.number(node, path)?;
    if v.fract() == 0.0 && (3.0..=ambkit_design::MAX_POLES as f64).contains(&v) {
        Some(v as usize)
    } else {
        cx.push(out_of_range(
            node,
            path,
            &format!(
                "a whole number of poles from 3 to {}",
                ambkit_design::MAX_POLES
            ),
        ));
        None
    }
}

/// A material preset name.
fn material(cx: &mut Context<'_>, node: &Node<'_>, path: &str) -> Option<StatorMaterial> {
    let text = cx.string(node, path)?;
    match MaterialPreset::from_name(&text) {
        Ok(p) => Some(StatorMaterial::from_preset(p)),
        Err(_) => {
            cx.push(
                Issue::new(
                    IssueKind::OutOfRange,
                    format!("`{path}` = \"{text}\" is not a known material"),
                )
                .at(node.span(), "unknown material")
                .key(path.to_string())
                .help("write \"silicon-iron\" (B_sat 1.2 T, 7650 kg/m^3) or \"vanadium-permendur\" (2.2 T, 8120 kg/m^3), or give saturation and stator_density"),
            );
            None
        }
    }
}

/// A fixed iron ratio or `"square"`.
fn iron_ratio(cx: &mut Context<'_>, node: &Node<'_>, path: &str) -> Option<IronRatioChoice> {
    match node.get_ref() {
        DeValue::String(s) if s.trim().eq_ignore_ascii_case("square") => {
            Some(IronRatioChoice::SquareJournal)
        }
        DeValue::String(_) => {
            cx.push(out_of_range(node, path, IRON_RATIO.valid));
            None
        }
        _ => bounded(cx, node, path, Dimension::DIMENSIONLESS, &IRON_RATIO)
            .map(IronRatioChoice::Fixed),
    }
}

/// An amplifier rule: `"cheapest"`, `"smallest-at-linearity"` or a catalog model.
fn amplifier(
    cx: &mut Context<'_>,
    node: &Node<'_>,
    path: &str,
    catalog: Option<&AmplifierCatalog>,
) -> Option<AmplifierChoice> {
    let text = cx.string(node, path)?;
    match text.trim().to_ascii_lowercase().replace('_', "-").as_str() {
        "cheapest" => return Some(AmplifierChoice::Cheapest),
        "smallest-at-linearity" => return Some(AmplifierChoice::SmallestAtLinearity),
        _ => {}
    }
    if let Some(cat) = catalog
        && cat.get(text.trim()).is_err()
    {
        let models: Vec<&str> = cat.amplifiers.iter().map(|a| a.model.as_str()).collect();
        cx.push(
            Issue::new(
                IssueKind::OutOfRange,
                format!("`{path}`: amplifier \"{text}\" is not in the catalog"),
            )
            .at(node.span(), "unknown amplifier")
            .key(path.to_string())
            .help(format!(
                "write \"cheapest\", \"smallest-at-linearity\" or one of the catalog's models: {}",
                models.join(", ")
            )),
        );
        return None;
    }
    Some(AmplifierChoice::Named(text.trim().to_string()))
}

fn read_choices(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    catalog: Option<&AmplifierCatalog>,
) -> Option<Choices> {
    let mut c = default_choices();
    let mut ok = true;
    let mut flag = |v: Option<()>| ok &= v.is_some();
    let d = Dimension::DIMENSIONLESS;
    if let Some(n) = t.get("poles") {
        flag(poles(cx, n, &t.key_path("poles")).map(|v| c.choices.n_poles = v));
    }
    if let Some(n) = t.get("coils") {
        flag(keyword(cx, n, &t.key_path("coils"), ARRANGEMENTS).map(|v| c.choices.arrangement = v));
    }
    if let Some(n) = t.get("material") {
        flag(material(cx, n, &t.key_path("material")).map(|m| c.material = m));
    }
    if let Some(n) = t.get("saturation") {
        flag(
            bounded(
                cx,
                n,
                &t.key_path("saturation"),
                Dimension::MAGNETIC_FLUX_DENSITY,
                &POSITIVE,
            )
            .map(|v| {
                c.material.saturation = v;
                c.material.name = format!("{} (B_sat {v} T)", c.material.name);
            }),
        );
    }
    if let Some(n) = t.get("stator_density") {
        flag(
            bounded(
                cx,
                n,
                &t.key_path("stator_density"),
                Dimension::DENSITY,
                &POSITIVE,
            )
            .map(|v| c.material.density = v),
        );
    }
    c.choices.saturation = c.material.saturation;
    c.choices.densities.stator_iron = c.material.density;
    c.choices.densities.journal = c.material.density;
    if let Some(n) = t.get("journal_density") {
        flag(
            bounded(
                cx,
                n,
                &t.key_path("journal_density"),
                Dimension::DENSITY,
                &POSITIVE,
            )
            .map(|v| c.choices.densities.journal = v),
        );
    }
    if let Some(n) = t.get("copper_density") {
        flag(
            bounded(
                cx,
                n,
                &t.key_path("copper_density"),
                Dimension::DENSITY,
                &POSITIVE,
            )
            .map(|v| c.choices.densities.copper = v),
        );
    }
    if let Some(n) = t.get("flux_splitting") {
        flag(
            bounded(cx, n, &t.key_path("flux_splitting"), d, &UNIT_FRACTION)
                .map(|v| c.choices.flux_splitting = v),
        );
    }
    if let Some(n) = t.get("iron_ratio") {
        flag(iron_ratio(cx, n, &t.key_path("iron_ratio")).map(|v| c.choices.iron_ratio = v));
    }
    if let Some(n) = t.get("journal_radius") {
        flag(
            bounded(
                cx,
                n,
                &t.key_path("journal_radius"),
                Dimension::LENGTH,
                &POSITIVE,
            )
            .map(|v| c.choices.journal_radius = Some(v)),
        );
    }
    if let Some(n) = t.get("coil_area") {
        flag(
            bounded(cx, n, &t.key_path("coil_area"), Dimension::AREA, &POSITIVE)
                .map(|v| c.coil_area = Some(v)),
        );
    }
    if let Some(n) = t.get("linear_fraction") {
        flag(
            bounded(cx, n, &t.key_path("linear_fraction"), d, &UNIT_FRACTION)
                .map(|v| c.choices.linear_fraction = Some(v)),
        );
    }
    if let Some(n) = t.get("max_bias_ratio") {
        flag(
            bounded(cx, n, &t.key_path("max_bias_ratio"), d, &BIAS_RATIO)
                .map(|v| c.choices.max_bias_ratio = v),
        );
    }
    if let Some(n) = t.get("amplifier") {
        flag(amplifier(cx, n, &t.key_path("amplifier"), catalog).map(|v| c.choices.amplifier = v));
    }
    if let Some(n) = t.get("turns") {
        flag(keyword(cx, n, &t.key_path("turns"), ROUNDINGS).map(|v| c.choices.turns_rounding = v));
    }
    let limits = CoilLimits::default();
    let k_cu = optional(
        cx,
        t,
        "copper_factor",
        d,
        &UNIT_FRACTION,
        limits.copper_factor,
    );
    let j = optional(
        cx,
        t,
        "current_density",
        Dimension::CURRENT_DENSITY,
        &POSITIVE,
        limits.current_density,
    );
    if let (Some(k_cu), Some(j)) = (k_cu, j) {
        c.choices.coil_limits = CoilLimits {
            copper_factor: k_cu,
            current_density: j,
        };
    } else {
        ok = false;
    }
    if let Some(n) = t.get("coil_packing") {
        let v = keyword(cx, n, &t.key_path("coil_packing"), PACKINGS);
        ok &= v.is_some();
        if let Some(v) = v {
            c.choices.coil_packing = v;
        }
    }
    let speed = optional(
        cx,
        t,
        "max_surface_speed",
        Dimension::VELOCITY,
        &POSITIVE,
        c.choices.max_surface_speed,
    );
    let dn = optional(cx, t, "max_dn", d, &POSITIVE, c.choices.max_dn);
    let rho = optional(
        cx,
        t,
        "copper_resistivity",
        Dimension::RESISTIVITY,
        &POSITIVE,
        c.copper_resistivity,
    );
    match (speed, dn, rho) {
        (Some(s), Some(dn), Some(rho)) => {
            c.choices.max_surface_speed = s;
            c.choices.max_dn = dn;
            c.copper_resistivity = rho;
        }
        _ => ok = false,
    }
    if c.choices.arrangement == CoilArrangement::HorseshoePaired && c.choices.n_poles % 2 != 0 {
        if let Some(n) = t.get("poles").or(t.get("coils")) {
            cx.push(
                Issue::new(
                    IssueKind::Conflict,
                    format!(
                        "horseshoe pairs need an even number of poles, but poles = {}",
                        c.choices.n_poles
                    ),
                )
                .at(n.span(), "odd number of poles")
                .key(t.key_path("poles"))
                .help("use an even number of poles, or coils = \"independent\""),
            );
        }
        ok = false;
    }
    ok.then_some(c)
}

fn read_catalog(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    base_dir: &Path,
) -> Option<AmplifierCatalog> {
    let items = table_items(cx, t, "amplifier");
    match (t.get("file"), items.is_empty()) {
        (Some(n), true) => {
            let path = t.key_path("file");
            let file = cx.string(n, &path)?;
            let full = base_dir.join(&file);
            let text = match crate::input::read_text(&full) {
                Ok(s) => s,
                Err(e) => {
                    cx.push(
                        Issue::new(
                            IssueKind::Io,
                            format!("cannot read the amplifier catalog {}: {e}", full.display()),
                        )
                        .at(n.span(), "unreadable file")
                        .key(path)
                        .help("the path is relative to the spec's directory; lines are model,max_current,max_voltage,cost"),
                    );
                    return None;
                }
            };
            match AmplifierCatalog::from_csv(&text) {
                Ok(c) => Some(c),
                Err(e) => {
                    cx.push(
                        Issue::new(IssueKind::System, format!("amplifier catalog {file}: {e}"))
                            .at(n.span(), "bad catalog")
                            .key(path)
                            .help("lines are model,max_current,max_voltage,cost (A, V, any currency) and at least one amplifier"),
                    );
                    None
                }
            }
        }
        (Some(n), false) => {
            cx.push(
                Issue::new(
                    IssueKind::Conflict,
                    "[catalog] has both `file` and [[catalog.amplifier]] tables",
                )
                .at(n.span(), "file given here")
                .key(t.key_path("file"))
                .help("give the catalog either as a CSV file or as [[catalog.amplifier]] tables"),
            );
            None
        }
        (None, true) => {
            cx.push(
                Issue::new(IssueKind::MissingKey, "the amplifier catalog is empty")
                    .at(t.span(), "no amplifiers")
                    .key(t.path().to_string())
                    .help("add [[catalog.amplifier]] tables (model, max_current, max_voltage, cost) or file = \"amplifiers.csv\"; omit [catalog] for spec Table 5.1"),
            );
            None
        }
        (None, false) => {
            let mut amps = Vec::new();
            let mut ok = true;
            for (key, node) in &items {
                let Some(a) = Table::open(cx, t, key, node, AMPLIFIER_KEYS) else {
                    ok = false;
                    continue;
                };
                let model = match a.get("model") {
                    Some(n) => cx.string(n, &a.key_path("model")),
                    None => {
                        cx.push(missing(&a, "model", "\"25A20\""));
                        None
                    }
                };
                let i = required(
                    cx,
                    &a,
                    "max_current",
                    Dimension::CURRENT,
                    &POSITIVE,
                    "\"25 A\"",
                );
                let v = required(
                    cx,
                    &a,
                    "max_voltage",
                    Dimension::VOLTAGE,
                    &POSITIVE,
                    "\"200 V\"",
                );
                let cost = optional(cx, &a, "cost", Dimension::DIMENSIONLESS, &NON_NEGATIVE, 0.0);
                match (model, i, v, cost) {
                    (Some(model), Some(max_current), Some(max_voltage), Some(cost)) => {
                        amps.push(Amplifier {
                            model,
                            max_current,
                            max_voltage,
                            cost,
                        })
                    }
                    _ => ok = false,
                }
            }
            if !ok {
                return None;
            }
            match AmplifierCatalog::new(amps) {
                Ok(c) => Some(c),
                Err(e) => {
                    cx.push(
                        Issue::new(IssueKind::System, format!("amplifier catalog: {e}"))
                            .at(t.span(), "bad catalog")
                            .key(t.path().to_string()),
                    );
                    None
                }
            }
        }
    }
}

/// The items of a list key, or the single `node` as a one-item list.
fn items<'a, 'i>(node: &'a Node<'i>) -> Vec<(usize, &'a Node<'i>)> {
    match node.get_ref() {
        DeValue::Array(items) => items.iter().enumerate().collect(),
        _ => vec![(0, node)],
    }
}

/// A list of numbers, or a range table `{ from, to, count }` (evenly spaced, ends
/// included), each value within `bounds`.
fn number_grid(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    key: &str,
    node: &Node<'_>,
    bounds: &Bounds,
) -> Option<Vec<f64>> {
    let path = t.key_path(key);
    if let DeValue::Table(_) = node.get_ref() {
        let r = Table::open(cx, t, key, node, RANGE_KEYS)?;
        let d = Dimension::DIMENSIONLESS;
        let from = required(cx, &r, "from", d, bounds, "0.2");
        let to = required(cx, &r, "to", d, bounds, "0.6");
        let count = required(cx, &r, "count", d, &POSITIVE, "9");
        let (from, to, count) = (from?, to?, count?);
        if count.fract() != 0.0 || count > 1e6 {
            if let Some(n) = r.get("count") {
                cx.push(out_of_range(
                    n,
                    &r.key_path("count"),
                    "a whole number from 1 to 10^6",
                ));
            }
            return None;
        }
        let k = count as usize;
        return Some(
            (0..k)
                .map(|i| {
                    if k == 1 {
                        from
                    } else {
                        from + (to - from) * i as f64 / (k - 1) as f64
                    }
                })
                .collect(),
        );
    }
    let mut out = Vec::new();
    let mut ok = true;
    for (i, item) in items(node) {
        match bounded(
            cx,
            item,
            &format!("{path}[{i}]"),
            Dimension::DIMENSIONLESS,
            bounds,
        ) {
            Some(v) => out.push(v),
            None => ok = false,
        }
    }
    ok.then_some(out)
}

/// The list read from a present key, or `default` when the key is absent; a present key
/// that failed (an empty list from [`list`]) clears `ok`.
fn take<T>(ok: &mut bool, value: Option<Vec<T>>, default: Vec<T>) -> Vec<T> {
    match value {
        Some(list) if list.is_empty() => {
            *ok = false;
            default
        }
        Some(list) => list,
        None => default,
    }
}

/// Reads each item of a list key with `read`.
fn list<T>(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    key: &str,
    mut read: impl FnMut(&mut Context<'_>, &Node<'_>, &str) -> Option<T>,
) -> Option<Vec<T>> {
    let node = t.get(key)?;
    let path = t.key_path(key);
    let mut out = Vec::new();
    let mut ok = true;
    for (i, item) in items(node) {
        match read(cx, item, &format!("{path}[{i}]")) {
            Some(v) => out.push(v),
            None => ok = false,
        }
    }
    if out.is_empty() && ok {
        cx.push(out_of_range(node, &path, "at least one value"));
        ok = false;
    }
    // `None` from a present key means "failed": use an empty list to signal it.
    Some(if ok { out } else { Vec::new() })
}

fn objective(cx: &mut Context<'_>, node: &Node<'_>, path: &str) -> Option<Objective> {
    let text = cx.string(node, path)?;
    match Objective::parse(&text) {
        Some(o) => Some(o),
        None => {
            let names: Vec<&str> = Objective::ALL.iter().map(|o| o.name()).collect();
            cx.push(
                Issue::new(
                    IssueKind::OutOfRange,
                    format!("`{path}` = \"{text}\" is not an objective"),
                )
                .at(node.span(), "unknown objective")
                .key(path.to_string())
                .help(format!("write one of {}", names.join(", "))),
            );
            None
        }
    }
}

fn read_search(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    c: &Choices,
    catalog: &AmplifierCatalog,
) -> Option<DesignSearch> {
    let base = &c.choices;
    let mut ok = true;
    let n_poles = take(&mut ok, list(cx, t, "poles", poles), vec![base.n_poles]);
    let arrangements = take(
        &mut ok,
        list(cx, t, "coils", |cx, n, p| keyword(cx, n, p, ARRANGEMENTS)),
        vec![base.arrangement],
    );
    let iron_ratios = take(
        &mut ok,
        match t.get("iron_ratio") {
            Some(n) if matches!(n.get_ref(), DeValue::Table(_)) => {
                number_grid(cx, t, "iron_ratio", n, &IRON_RATIO)
                    .map(|v| v.into_iter().map(IronRatioChoice::Fixed).collect())
                    .or(Some(Vec::new()))
            }
            _ => list(cx, t, "iron_ratio", iron_ratio),
        },
        vec![base.iron_ratio],
    );
    let grid = |cx: &mut Context<'_>, key: &str, bounds: &Bounds| {
        t.get(key)
            .map(|n| number_grid(cx, t, key, n, bounds).unwrap_or_default())
    };
    let flux = grid(cx, "flux_splitting", &UNIT_FRACTION);
    let bias = grid(cx, "max_bias_ratio", &BIAS_RATIO);
    let flux_splittings = take(&mut ok, flux, vec![base.flux_splitting]);
    let max_bias_ratios = take(&mut ok, bias, vec![base.max_bias_ratio]);
    let materials = take(
        &mut ok,
        list(cx, t, "materials", material),
        vec![c.material.clone()],
    );
    let coil_packings = take(
        &mut ok,
        list(cx, t, "coil_packing", |cx, n, p| {
            keyword(cx, n, p, PACKINGS)
        }),
        vec![base.coil_packing],
    );
    let amplifiers = take(
        &mut ok,
        list(cx, t, "amplifiers", |cx, n, p| {
            if let DeValue::String(s) = n.get_ref()
                && s.trim().eq_ignore_ascii_case("all")
            {
                return Some(
                    catalog
                        .amplifiers
                        .iter()
                        .map(|a| AmplifierChoice::Named(a.model.clone()))
                        .collect::<Vec<_>>(),
                );
            }
            amplifier(cx, n, p, Some(catalog)).map(|a| vec![a])
        })
        .map(|v| v.into_iter().flatten().collect()),
        vec![base.amplifier.clone()],
    );
    let objective_value = match t.get("objective") {
        Some(n) => objective(cx, n, &t.key_path("objective")),
        None => Some(Objective::Weight),
    };
    let pareto = match t.get("pareto") {
        Some(n) => {
            let path = t.key_path("pareto");
            let pair = list(cx, t, "pareto", objective).unwrap_or_default();
            match pair.as_slice() {
                [a, b] if a != b => Some(Some([*a, *b])),
                _ => {
                    cx.push(out_of_range(
                        n,
                        &path,
                        "two different objectives, e.g. [\"weight\", \"kva\"]",
                    ));
                    None
                }
            }
        }
        None => Some(None),
    };
    let limit = |cx: &mut Context<'_>, key: &str, dim: Dimension| match t.get(key) {
        Some(n) => bounded(cx, n, &t.key_path(key), dim, &POSITIVE).map(Some),
        None => Some(None),
    };
    let max_outer_diameter = limit(cx, "max_outer_diameter", Dimension::LENGTH);
    let max_axial_length = limit(cx, "max_axial_length", Dimension::LENGTH);
    let max_weight = limit(cx, "max_weight", Dimension::MASS);
    let max_kva = limit(cx, "max_kva", Dimension::DIMENSIONLESS);
    let boolean = |cx: &mut Context<'_>, key: &str| match t.get(key) {
        None => Some(true),
        Some(n) => match n.get_ref() {
            DeValue::Boolean(b) => Some(*b),
            _ => {
                cx.push(
                    Issue::new(
                        IssueKind::WrongType,
                        format!("`{}` must be true or false", t.key_path(key)),
                    )
                    .at(n.span(), "expected a boolean")
                    .key(t.key_path(key))
                    .help(format!("write {key} = true (enforce the limit) or false")),
                );
                None
            }
        },
    };
    let journal_speed = boolean(cx, "journal_speed");
    let leakage = boolean(cx, "leakage");
    let (
        true,
        Some(objective),
        Some(pareto),
        Some(max_outer_diameter),
        Some(max_axial_length),
        Some(max_weight),
        Some(max_kva),
        Some(journal_speed),
        Some(leakage),
    ) = (
        ok,
        objective_value,
        pareto,
        max_outer_diameter,
        max_axial_length,
        max_weight,
        max_kva,
        journal_speed,
        leakage,
    )
    else {
        return None;
    };
    Some(DesignSearch {
        space: SearchSpace {
            n_poles,
            arrangements,
            iron_ratios,
            flux_splittings,
            max_bias_ratios,
            materials,
            coil_packings,
            amplifiers,
        },
        options: SearchOptions {
            objective,
            pareto,
            constraints: SearchConstraints {
                journal_speed,
                leakage,
                max_outer_diameter,
                max_axial_length,
                max_weight,
                max_kva,
            },
            copper_resistivity: c.copper_resistivity,
            keep_cloud: false,
        },
    })
}
