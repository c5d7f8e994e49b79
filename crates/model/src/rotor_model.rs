//! The rotor and AMB-system schema (spec chapter 8): `[rotor]` with materials, shaft
//! segments, disks, point masses and supports; `[system]` with the analysis speed, the
//! modal truncation, modal damping and the feedback sign; `[[sensor]]`, `[[actuator]]`
//! and `[[controller]]` tables for the AMB loop.
//!
//! See `docs/model-format.md` ("Rotor and AMB-system models") for the format.

use std::collections::HashMap;
use std::path::Path;

use ambkit_rotor::{
    Actuator, AxisController, ClosedLoop, Constraint, DiskElement, Dynamics, Material,
    ModalReductionOptions, NodeId, PointMass, Rotor, RotorError, Sensor, ShaftElement,
    StructuralModel, Support, Unbalance, assemble, modal_reduction,
};

use crate::document::{
    Context, Node, Table, missing, out_of_range, parse_document, read_table_items, required,
    required_table, table_items,
};
use crate::error::{Issue, IssueKind, ModelError};
use crate::lti_model::{ModelInfo, read_info, read_model_file};
use crate::units::Dimension;

mod control;

use control::read_controllers;

/// Keys valid at the top level of a rotor model file.
pub const ROTOR_TOP_LEVEL_KEYS: &[&str] = &[
    "model",
    "rotor",
    "system",
    "sensor",
    "actuator",
    "controller",
    "unbalance",
];
/// Keys valid in `[rotor]`.
pub const ROTOR_KEYS: &[&str] = &["material", "shaft", "disk", "point_mass", "support"];
/// Keys valid in each `[[rotor.material]]`.
pub const ROTOR_MATERIAL_KEYS: &[&str] = &["name", "density", "young", "shear", "poisson"];
/// Keys valid in each `[[rotor.shaft]]` segment.
pub const ROTOR_SHAFT_KEYS: &[&str] = &[
    "length",
    "elements",
    "nodes",
    "outer_diameter",
    "inner_diameter",
    "material",
    "theory",
];
/// Keys valid in each `[[rotor.disk]]`.
pub const ROTOR_DISK_KEYS: &[&str] = &[
    "name",
    "position",
    "mass",
    "polar_inertia",
    "diametral_inertia",
    "width",
    "outer_diameter",
    "inner_diameter",
    "material",
];
/// Keys valid in each `[[rotor.point_mass]]`.
pub const ROTOR_POINT_MASS_KEYS: &[&str] = &["name", "position", "mass"];
/// Keys valid in each `[[rotor.support]]`.
pub const ROTOR_SUPPORT_KEYS: &[&str] = &[
    "name",
    "position",
    "kind",
    "stiffness",
    "damping",
    "kxx",
    "kxy",
    "kyx",
    "kyy",
    "cxx",
    "cxy",
    "cyx",
    "cyy",
];
/// Keys valid in each `[[unbalance]]`.
pub const UNBALANCE_KEYS: &[&str] = &["name", "position", "magnitude", "phase"];
/// Keys valid in `[system]`.
pub const SYSTEM_KEYS: &[&str] = &[
    "speed",
    "modes",
    "modal_damping",
    "supported_modes",
    "feedback",
];
/// Keys valid in each `[[sensor]]`.
pub const SENSOR_KEYS: &[&str] = &["name", "position", "gain", "bandwidth", "order", "damping"];
/// Keys valid in each `[[actuator]]`.
pub const AMB_ACTUATOR_KEYS: &[&str] = &[
    "name",
    "position",
    "k_i",
    "k_x",
    "amplifier_gain",
    "bandwidth",
    "order",
    "damping",
];
/// Keys valid in each `[[controller]]`.
pub const CONTROLLER_KEYS: &[&str] = &["name", "input", "output", "factor", "digital"];
/// Keys valid in `[controller.digital]`.
pub const DIGITAL_KEYS: &[&str] = &[
    "sample_time",
    "method",
    "delay_samples",
    "hold_delay",
    "pade_order",
];
/// The factor kinds of `[[controller.factor]]` and the keys each takes (besides
/// `kind`; `pd` and `pid` have alternative key sets, see the format documentation).
pub const CONTROLLER_FACTOR_KINDS: &[(&str, &[&str])] = &[
    ("pd", &["k", "tz", "tp", "stiffness", "damping", "alpha"]),
    (
        "pid",
        &[
            "form", "t", "k", "tz", "tp", "a2", "a1", "a0", "b2", "c_over_k", "z", "ratio", "kp",
            "ki", "kd", "tau",
        ],
    ),
    ("rolloff", &["frequency"]),
    ("lead_lag", &["zero", "pole"]),
    ("notch", &["frequency", "zeta_zero", "zeta_pole"]),
    (
        "pole_zero_pair",
        &[
            "zero_frequency",
            "zero_damping",
            "pole_frequency",
            "pole_damping",
        ],
    ),
    ("transfer_function", &["numerator", "denominator"]),
];

/// Sensor gain `K_s`, V/m.
const VOLT_PER_METRE: Dimension = Dimension::new(1, 1, -3, -1, 0, 0);
/// Unbalance `m e`, kg m.
const MASS_LENGTH: Dimension = Dimension::new(1, 1, 0, 0, 0, 0);
/// Amplifier transconductance `K_a`, A/V.
const AMPERE_PER_VOLT: Dimension = Dimension::new(-2, -1, 3, 2, 0, 0);

/// The feedback sign of the controllers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FeedbackSign {
    /// `c = -H v` (spec 8.15.1: with an ideal force actuator `f = -H y`); the default.
    Negative,
    /// `c = +H v`: the factors already contain the sign.
    Positive,
}

/// A validated rotor model file: the rotor, the analysis options of `[system]` and the
/// AMB components (possibly none, for a rotor-only file).
#[derive(Debug)]
pub struct RotorModel {
    /// The file name the model was read from (as given to the loader).
    pub file: String,
    /// Metadata from `[model]`.
    pub info: ModelInfo,
    /// The finite-element rotor.
    pub rotor: Rotor,
    /// The analysis speed `[system] speed`, rad/s (0 by default).
    pub speed: f64,
    /// Retained modes per plane of the modal truncation (spec 8.12); `None` for the
    /// full finite-element plant.
    pub modes: Option<usize>,
    /// Modal damping ratio of every retained mode (0 by default).
    pub modal_damping: f64,
    /// Truncation basis on the supports' stiffness (`true`) or of the free-free shaft
    /// (`false`, the default and spec 8.12's choice).
    pub supported_modes: bool,
    /// The feedback sign of every controller.
    pub feedback: FeedbackSign,
    /// The displacement sensors.
    pub sensors: Vec<Sensor>,
    /// The amplifier/magnetic actuators.
    pub actuators: Vec<Actuator>,
    /// The axis controllers (a controller given for both planes appears twice, as
    /// `<name>.x` and `<name>.y`).
    pub controllers: Vec<AxisController>,
    /// The mass unbalances of `[[unbalance]]` (for unbalance responses).
    pub unbalances: Vec<Unbalance>,
}

impl RotorModel {
    /// `model.name` if given, otherwise the file name without directory and extension.
    pub fn display_name(&self) -> String {
        self.info.display_name(&self.file)
    }

    /// True when the file defines an AMB loop: at least one sensor, one actuator and
    /// one controller.
    pub fn has_control(&self) -> bool {
        !(self.sensors.is_empty() || self.actuators.is_empty() || self.controllers.is_empty())
    }

    /// The structural plant at `speed` (rad/s): the modal truncation with modal damping
    /// when `[system] modes` is given, the full finite-element model otherwise.
    /// Cost: O(n^3) for the planar eigenproblems of the truncation.
    pub fn structural_model(&self, speed: f64) -> Result<StructuralModel, RotorError> {
        match self.modes {
            Some(modes) => {
                let red = modal_reduction(
                    &self.rotor,
                    speed,
                    &ModalReductionOptions {
                        modes,
                        supported_modes: self.supported_modes,
                    },
                )?;
                StructuralModel::reduced(&self.rotor, &red).with_modal_damping(self.modal_damping)
            }
            None => StructuralModel::full(&self.rotor, speed),
        }
    }

    /// The assembled closed loop (spec 8.8) at `speed` (rad/s). Errors: no AMB loop in
    /// the file, and those of [`assemble`].
    pub fn closed_loop(&self, speed: f64) -> Result<ClosedLoop, RotorError> {
        if !self.has_control() {
            return Err(RotorError::Component {
                element: format!("model {:?}", self.display_name()),
                problem:
                    "it defines no AMB loop; add [[sensor]], [[actuator]] and [[controller]] tables"
                        .into(),
            });
        }
        assemble(
            &self.structural_model(speed)?,
            &self.sensors,
            &self.actuators,
            &self.controllers,
        )
    }

    /// The sensor named `name`.
    pub fn sensor(&self, name: &str) -> Option<&Sensor> {
        self.sensors.iter().find(|s| s.name == name)
    }

    /// The actuator named `name`.
    pub fn actuator(&self, name: &str) -> Option<&Actuator> {
        self.actuators.iter().find(|a| a.name == name)
    }
}

/// Reads and validates the rotor model file at `path`.
pub fn load_rotor_model(path: &Path) -> Result<RotorModel, ModelError> {
    let (name, source) = read_model_file(
        path,
        "give the path of a TOML rotor model, e.g. examples/rotor/pinned_beam.toml",
    )?;
    parse_rotor_model(&source, &name)
}

/// Parses and validates rotor model text; `name` labels errors (usually the path).
///
/// ```
/// let text = r#"
/// [[rotor.shaft]]
/// length = "0.6 m"
/// elements = 12
/// outer_diameter = "25.4 mm"
/// [[rotor.support]]
/// position = "0.1 m"
/// kind = "pinned"
/// "#;
/// let model = ambkit_model::parse_rotor_model(text, "beam.toml")?;
/// assert_eq!(model.rotor.node_count(), 13);
/// assert!(!model.has_control());
/// # Ok::<(), ambkit_model::ModelError>(())
/// ```
pub fn parse_rotor_model(source: &str, name: &str) -> Result<RotorModel, ModelError> {
    let root = parse_document(source, name)?;
    let mut cx = Context::new(source);
    let top = Table::root(&mut cx, &root, ROTOR_TOP_LEVEL_KEYS);
    let info = read_info(&mut cx, &top);
    let system = read_system(&mut cx, &top);
    let rotor = required_table(
        &mut cx,
        &top,
        "rotor",
        ROTOR_KEYS,
        "the model defines no rotor: add [[rotor.shaft]] tables",
        "see examples/rotor/pinned_beam.toml",
    )
    .and_then(|t| read_rotor(&mut cx, &t));
    let span = rotor.as_ref().map(|r| {
        let p = r.node_positions();
        (
            p.first().copied().unwrap_or(0.0),
            p.last().copied().unwrap_or(0.0),
        )
    });
    let unbalances = read_unbalances(&mut cx, &top, rotor.as_ref().map(|r| r.node_positions()));
    let sensors = read_sensors(&mut cx, &top, span);
    let actuators = read_actuators(&mut cx, &top, span);
    let feedback = system
        .as_ref()
        .map_or(FeedbackSign::Negative, |s| s.feedback);
    let controllers = match (&sensors, &actuators) {
        (Some(s), Some(a)) => read_controllers(&mut cx, &top, s, a, feedback),
        _ => None,
    };
    let model = match (
        info,
        system,
        rotor,
        sensors,
        actuators,
        controllers,
        unbalances,
    ) {
        (
            Some(info),
            Some(system),
            Some(rotor),
            Some(sensors),
            Some(actuators),
            Some(controllers),
            Some(unbalances),
        ) => Some(RotorModel {
            file: name.to_string(),
            info,
            rotor,
            speed: system.speed,
            modes: system.modes,
            modal_damping: system.modal_damping,
            supported_modes: system.supported_modes,
            feedback: system.feedback,
            sensors,
            actuators,
            controllers,
            unbalances,
        }),
        _ => None,
    };
    cx.finish(name, model)
}

/// `[[unbalance]]`: `m e` at a node with a phase.
fn read_unbalances(
    cx: &mut Context<'_>,
    top: &Table<'_, '_>,
    positions: Option<&[f64]>,
) -> Option<Vec<Unbalance>> {
    let mut out = Vec::new();
    let mut ok = true;
    for (key, node) in table_items(cx, top, "unbalance") {
        let Some(t) = Table::open(cx, top, &key, node, UNBALANCE_KEYS) else {
            ok = false;
            continue;
        };
        if let Some(n) = t.get("name") {
            ok &= cx.string(n, &t.key_path("name")).is_some();
        }
        let at = position_node(cx, &t, "unbalance", positions);
        let magnitude = non_negative(cx, &t, "magnitude", MASS_LENGTH, "\"100 g mm\"");
        let phase = match t.get("phase") {
            Some(n) => cx.quantity(n, &t.key_path("phase"), Dimension::ANGLE),
            None => Some(0.0),
        };
        match (at, magnitude, phase) {
            (Some(Some(node)), Some(m), Some(p)) => out.push(Unbalance::new(node, m, p)),
            (Some(None), Some(_), Some(_)) => {}
            _ => ok = false,
        }
    }
    ok.then_some(out)
}

struct SystemOptions {
    speed: f64,
    modes: Option<usize>,
    modal_damping: f64,
    supported_modes: bool,
    feedback: FeedbackSign,
}

fn read_system(cx: &mut Context<'_>, top: &Table<'_, '_>) -> Option<SystemOptions> {
    let mut out = SystemOptions {
        speed: 0.0,
        modes: None,
        modal_damping: 0.0,
        supported_modes: false,
        feedback: FeedbackSign::Negative,
    };
    let Some(node) = top.get("system") else {
        return Some(out);
    };
    let t = Table::open(cx, top, "system", node, SYSTEM_KEYS)?;
    let mut ok = true;
    if let Some(n) = t.get("speed") {
        match cx.quantity(n, &t.key_path("speed"), Dimension::ANGULAR_VELOCITY) {
            Some(v) if (0.0..=ambkit_rotor::MAX_SPEED).contains(&v) => out.speed = v,
            Some(_) => {
                cx.push(out_of_range(
                    n,
                    &t.key_path("speed"),
                    "the speed must be from 0 to 1e7 rad/s (about 95 million rpm)",
                ));
                ok = false;
            }
            None => ok = false,
        }
    }
    if let Some(n) = t.get("modes") {
        match whole(
            cx,
            n,
            &t.key_path("modes"),
            1,
            "the number of retained modes per plane must be a whole number >= 1",
        ) {
            Some(m) => out.modes = Some(m),
            None => ok = false,
        }
    }
    if let Some(n) = t.get("modal_damping") {
        match cx.quantity(n, &t.key_path("modal_damping"), Dimension::DIMENSIONLESS) {
            Some(z) if (0.0..1.0).contains(&z) => out.modal_damping = z,
            Some(_) => {
                cx.push(out_of_range(
                    n,
                    &t.key_path("modal_damping"),
                    "the modal damping ratio must be in [0, 1), e.g. 0.005 or \"0.5 %\"",
                ));
                ok = false;
            }
            None => ok = false,
        }
        // Only when `modes` is absent: a bad `modes` has its own error already.
        if t.get("modes").is_none()
            && let Some(span) = t.key_span("modal_damping")
        {
            cx.push(
                Issue::new(
                    IssueKind::Conflict,
                    "`system.modal_damping` needs a modal truncation: `system.modes` is not given",
                )
                .at(span, "modal damping without modes")
                .key(t.key_path("modal_damping"))
                .help("add e.g. modes = 6 (retained modes per plane), or remove modal_damping"),
            );
            ok = false;
        }
    }
    if let Some(n) = t.get("supported_modes") {
        match boolean(cx, n, &t.key_path("supported_modes")) {
            Some(b) => out.supported_modes = b,
            None => ok = false,
        }
    }
    if let Some(n) = t.get("feedback") {
        match choice(cx, n, &t.key_path("feedback"), &["negative", "positive"]) {
            Some(0) => out.feedback = FeedbackSign::Negative,
            Some(_) => out.feedback = FeedbackSign::Positive,
            None => ok = false,
        }
    }
    ok.then_some(out)
}

/// The named materials: the `steel` preset plus `[[rotor.material]]`.
fn read_materials(cx: &mut Context<'_>, t: &Table<'_, '_>) -> Option<HashMap<String, Material>> {
    let mut out = HashMap::new();
    out.insert("steel".to_string(), Material::steel());
    let mut ok = true;
    for (key, node) in table_items(cx, t, "material") {
        let Some(m) = Table::open(cx, t, &key, node, ROTOR_MATERIAL_KEYS) else {
            ok = false;
            continue;
        };
        let name = required(cx, &m, "name", "\"aluminium\"")
            .and_then(|n| cx.string(n, &m.key_path("name")));
        let density = positive(cx, &m, "density", Dimension::DENSITY, "\"2700 kg/m^3\"");
        let young = positive(cx, &m, "young", Dimension::PRESSURE, "\"70 GPa\"");
        let shear = match (m.get("shear"), m.get("poisson")) {
            (Some(_), Some(_)) => {
                cx.push(
                    Issue::new(
                        IssueKind::Conflict,
                        format!(
                            "give either `{}` or `{}`, not both",
                            m.key_path("shear"),
                            m.key_path("poisson")
                        ),
                    )
                    .at(
                        m.key_span("poisson").unwrap_or(m.span()),
                        "second elastic constant",
                    )
                    .key(m.key_path("poisson"))
                    .help("G = E / (2 (1 + nu)) follows from Poisson's ratio"),
                );
                None
            }
            (Some(_), None) => positive(cx, &m, "shear", Dimension::PRESSURE, "\"26 GPa\""),
            (None, Some(n)) => match (
                cx.quantity(n, &m.key_path("poisson"), Dimension::DIMENSIONLESS),
                young,
            ) {
                (Some(nu), Some(e)) if nu > -1.0 && nu < 0.5 => Some(e / (2.0 * (1.0 + nu))),
                (Some(_), _) => {
                    cx.push(out_of_range(
                        n,
                        &m.key_path("poisson"),
                        "Poisson's ratio must be in (-1, 0.5)",
                    ));
                    None
                }
                _ => None,
            },
            (None, None) => {
                cx.push(missing(&m, "poisson", "0.3"));
                None
            }
        };
        let (Some(name), Some(density), Some(young), Some(shear)) = (name, density, young, shear)
        else {
            ok = false;
            continue;
        };
        if out.contains_key(&name) {
            let span = m.get("name").map_or(m.span(), |n| n.span());
            cx.push(
                Issue::new(
                    IssueKind::Conflict,
                    format!("material {name:?} is defined twice (\"steel\" is a preset)"),
                )
                .at(span, "duplicate name")
                .key(m.key_path("name"))
                .help("give every [[rotor.material]] its own name"),
            );
            ok = false;
            continue;
        }
        out.insert(name, Material::new(density, young, shear));
    }
    ok.then_some(out)
}

/// A `material = "name"` reference (default `steel`).
fn material_ref(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    materials: &HashMap<String, Material>,
) -> Option<Material> {
    let Some(n) = t.get("material") else {
        return Some(Material::steel());
    };
    let name = cx.string(n, &t.key_path("material"))?;
    match materials.get(&name) {
        Some(m) => Some(*m),
        None => {
            let mut known: Vec<&str> = materials.keys().map(String::as_str).collect();
            known.sort_unstable();
            cx.push(
                Issue::new(
                    IssueKind::System,
                    format!("`{}` = {name:?} names no material", t.key_path("material")),
                )
                .at(n.span(), "unknown material")
                .key(t.key_path("material"))
                .help(format!(
                    "the materials are: {} (define others in [[rotor.material]])",
                    known.join(", ")
                )),
            );
            None
        }
    }
}

fn read_rotor(cx: &mut Context<'_>, t: &Table<'_, '_>) -> Option<Rotor> {
    let materials = read_materials(cx, t);
    let segments = table_items(cx, t, "shaft");
    if segments.is_empty() {
        cx.push(
            Issue::new(IssueKind::MissingKey, "[rotor] has no shaft: add [[rotor.shaft]] segments")
                .at(t.span(), "no shaft")
                .key(t.key_path("shaft"))
                .help("e.g.\n[[rotor.shaft]]\nlength = \"0.6 m\"\nelements = 60\nouter_diameter = \"25.4 mm\""),
        );
        return None;
    }
    let materials = materials?;
    let mut elements: Vec<ShaftElement> = Vec::new();
    let mut end = 0.0_f64;
    let mut ok = true;
    for (key, node) in &segments {
        let Some(seg) = Table::open(cx, t, key, node, ROTOR_SHAFT_KEYS) else {
            ok = false;
            continue;
        };
        match read_segment(cx, &seg, &materials, end) {
            Some(list) => {
                end += list.iter().map(|e| e.length).sum::<f64>();
                elements.extend(list);
            }
            None => ok = false,
        }
    }
    if !ok {
        // Lumped elements are still read for their own errors, against no positions.
        read_lumped(cx, t, &materials, None);
        return None;
    }
    let mut positions = vec![0.0];
    let mut z = 0.0;
    for e in &elements {
        z += e.length;
        positions.push(z);
    }
    let (builder, ok) = read_lumped(cx, t, &materials, Some(&positions));
    let builder = builder?;
    if !ok {
        return None;
    }
    match builder.shaft(elements).build() {
        Ok(r) => Some(r),
        Err(e) => {
            cx.push(
                Issue::new(IssueKind::System, format!("the rotor is invalid: {e}"))
                    .at(t.span(), "this rotor")
                    .key(t.path().to_string())
                    .help("check the shaft, disk and support values"),
            );
            None
        }
    }
}

/// One `[[rotor.shaft]]` segment starting at `start` (m): its elements.
fn read_segment(
    cx: &mut Context<'_>,
    seg: &Table<'_, '_>,
    materials: &HashMap<String, Material>,
    start: f64,
) -> Option<Vec<ShaftElement>> {
    let od = positive(cx, seg, "outer_diameter", Dimension::LENGTH, "\"25.4 mm\"");
    let id = match seg.get("inner_diameter") {
        Some(n) => match cx.quantity(n, &seg.key_path("inner_diameter"), Dimension::LENGTH) {
            Some(v) if v >= 0.0 && od.is_none_or(|o| v < o) => Some(v),
            Some(_) => {
                cx.push(out_of_range(
                    n,
                    &seg.key_path("inner_diameter"),
                    "the inner diameter must be >= 0 m and below the outer diameter",
                ));
                None
            }
            None => None,
        },
        None => Some(0.0),
    };
    let material = material_ref(cx, seg, materials);
    let theory = match seg.get("theory") {
        Some(n) => choice(
            cx,
            n,
            &seg.key_path("theory"),
            &["timoshenko", "euler_bernoulli"],
        ),
        None => Some(0),
    };
    let lengths = match (seg.get("length"), seg.get("nodes")) {
        (Some(_), Some(_)) => {
            cx.push(
                Issue::new(IssueKind::Conflict, format!("`{}` and `{}` exclude each other", seg.key_path("length"), seg.key_path("nodes")))
                    .at(seg.key_span("nodes").unwrap_or(seg.span()), "second shaft form")
                    .key(seg.key_path("nodes"))
                    .help("give `length` with `elements` (equal elements), or `nodes` (the axial node positions)"),
            );
            None
        }
        (Some(n), None) => {
            let count = match seg.get("elements") {
                // Bounded before the elements are allocated (`elements = 1e9` would
                // ask for gigabytes).
                Some(e) => {
                    let valid = format!(
                        "the element count must be a whole number from 1 to {} (the most shaft elements a rotor may have)",
                        ambkit_rotor::MAX_SHAFT_ELEMENTS
                    );
                    match whole(cx, e, &seg.key_path("elements"), 1, &valid) {
                        Some(c) if c > ambkit_rotor::MAX_SHAFT_ELEMENTS => {
                            cx.push(out_of_range(e, &seg.key_path("elements"), &valid));
                            None
                        }
                        c => c,
                    }
                }
                None => Some(1),
            };
            let length = cx.quantity(n, &seg.key_path("length"), Dimension::LENGTH);
            match (length, count) {
                (Some(l), Some(c)) if l > 0.0 => Some(vec![l / c as f64; c]),
                // A bad element count is its own (root) error: no length error after it.
                (Some(l), _) if l <= 0.0 || l.is_nan() => {
                    cx.push(zero_length(
                        n,
                        &seg.key_path("length"),
                        "the segment length must be > 0 m",
                    ));
                    None
                }
                _ => None,
            }
        }
        (None, Some(n)) => {
            if let Some(span) = seg.key_span("elements") {
                cx.push(
                    Issue::new(
                        IssueKind::Conflict,
                        format!("`{}` is only used with `length`", seg.key_path("elements")),
                    )
                    .at(span, "unused")
                    .key(seg.key_path("elements"))
                    .help("with `nodes`, every interval between two nodes is one element"),
                );
                return None;
            }
            node_lengths(cx, seg, n, start)
        }
        (None, None) => {
            cx.push(missing(seg, "length", "\"0.6 m\""));
            None
        }
    };
    let (od, id, material, theory, lengths) = (od?, id?, material?, theory?, lengths?);
    Some(
        lengths
            .into_iter()
            .map(|l| {
                if theory == 0 {
                    ShaftElement::new(l, id, od, material)
                } else {
                    ShaftElement::euler_bernoulli(l, id, od, material)
                }
            })
            .collect(),
    )
}

/// Element lengths from `nodes = [...]`: positions from the rotor's left end, the first
/// at the end of the previous segment (0 for the first).
fn node_lengths(
    cx: &mut Context<'_>,
    seg: &Table<'_, '_>,
    node: &Node<'_>,
    start: f64,
) -> Option<Vec<f64>> {
    let path = seg.key_path("nodes");
    let items = cx.array(node, &path, "[\"0 m\", \"0.1 m\", \"0.25 m\"]")?;
    let mut z = Vec::with_capacity(items.len());
    let mut ok = true;
    for (i, item) in items.iter().enumerate() {
        match cx.quantity(item, &format!("{path}[{i}]"), Dimension::LENGTH) {
            Some(v) => z.push((v, item.span())),
            None => ok = false,
        }
    }
    if !ok {
        return None;
    }
    if z.len() < 2 {
        cx.push(
            Issue::new(
                IssueKind::Shape,
                format!(
                    "`{path}` needs at least two node positions, found {}",
                    z.len()
                ),
            )
            .at(node.span(), "too few nodes")
            .key(path.clone())
            .help(
                "list the segment's first and last node and any between, e.g. [\"0 m\", \"0.1 m\"]",
            ),
        );
        return None;
    }
    let tol = 1e-9 * z.iter().map(|(v, _)| v.abs()).fold(1e-3, f64::max);
    if (z[0].0 - start).abs() > tol {
        cx.push(
            Issue::new(
                IssueKind::System,
                format!("`{path}[0]` = {} m, but the segment must start where the shaft ends, at {start} m", z[0].0),
            )
            .at(z[0].1.clone(), "not the end of the shaft")
            .key(format!("{path}[0]"))
            .help(format!("start the list with {start} m (positions are measured from the rotor's left end)")),
        );
        return None;
    }
    let mut out = Vec::with_capacity(z.len() - 1);
    for (i, w) in z.windows(2).enumerate() {
        let l = w[1].0 - w[0].0;
        if l <= 0.0 {
            cx.push(zero_length(
                &items[i + 1],
                &format!("{path}[{}]", i + 1),
                &format!(
                    "element {} of this segment has length {l} m; node positions must increase strictly",
                    i + 1
                ),
            ));
            return None;
        }
        out.push(l);
    }
    Some(out)
}

/// The node at axial position `z` (m), within a tolerance of 1e-9 of the rotor length.
fn node_index(positions: &[f64], z: f64) -> Result<usize, String> {
    let (first, last) = (positions[0], positions[positions.len() - 1]);
    let tol = 1e-9 * (last - first).abs().max(1e-9);
    if let Some(i) = positions.iter().position(|p| (p - z).abs() <= tol) {
        return Ok(i);
    }
    if z < first - tol || z > last + tol {
        return Err(format!(
            "the rotor spans {} m to {} m",
            metres(first),
            metres(last)
        ));
    }
    let k = positions
        .iter()
        .position(|p| *p > z)
        .unwrap_or(positions.len() - 1);
    Err(format!(
        "the nearest nodes are at {} m and {} m; add a node there (split the shaft segment) or move the element",
        metres(positions[k.saturating_sub(1)]),
        metres(positions[k])
    ))
}

/// A position for messages, rounded to the nanometre (sums of element lengths carry
/// rounding noise such as 0.19999999999999998).
fn metres(z: f64) -> f64 {
    (z * 1e9).round() / 1e9
}

/// Reads a required `position` key and finds its node; `None` positions (a broken
/// shaft) skip the node lookup.
fn position_node(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    what: &str,
    positions: Option<&[f64]>,
) -> Option<Option<usize>> {
    let n = required(cx, t, "position", "\"0.3 m\"")?;
    let z = cx.quantity(n, &t.key_path("position"), Dimension::LENGTH)?;
    let Some(p) = positions else {
        return Some(None);
    };
    match node_index(p, z) {
        Ok(i) => Some(Some(i)),
        Err(why) => {
            cx.push(
                Issue::new(
                    IssueKind::System,
                    format!(
                        "the {what} at `{}` = {z} m is at no node of the shaft",
                        t.key_path("position")
                    ),
                )
                .at(n.span(), "at no node")
                .key(t.key_path("position"))
                .help(why),
            );
            None
        }
    }
}

/// Disks, point masses and supports, placed at the nodes of `positions`. Returns the
/// builder (`None` if nothing could be placed) and whether every item was valid.
fn read_lumped(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    materials: &HashMap<String, Material>,
    positions: Option<&[f64]>,
) -> (Option<ambkit_rotor::RotorBuilder>, bool) {
    let mut b = Rotor::builder();
    let mut ok = true;
    for (key, node) in table_items(cx, t, "disk") {
        let Some(d) = Table::open(cx, t, &key, node, ROTOR_DISK_KEYS) else {
            ok = false;
            continue;
        };
        let at = position_node(cx, &d, "disk", positions);
        let geometry = ["width", "outer_diameter", "inner_diameter", "material"];
        let inertial = ["mass", "polar_inertia", "diametral_inertia"];
        let has = |keys: &[&str]| keys.iter().any(|k| d.get(k).is_some());
        let disk = if has(&geometry) && has(&inertial) {
            cx.push(
                Issue::new(IssueKind::Conflict, format!("[{}] mixes geometry (width, diameters, material) with mass properties", d.path()))
                    .at(d.span(), "two disk forms")
                    .key(d.path().to_string())
                    .help("give either width, outer_diameter (inner_diameter, material) or mass, polar_inertia, diametral_inertia"),
            );
            None
        } else if has(&inertial) {
            let m = non_negative(cx, &d, "mass", Dimension::MASS, "\"12 kg\"");
            let ip = non_negative(
                cx,
                &d,
                "polar_inertia",
                Dimension::MOMENT_OF_INERTIA,
                "\"0.1 kg m^2\"",
            );
            let idia = non_negative(
                cx,
                &d,
                "diametral_inertia",
                Dimension::MOMENT_OF_INERTIA,
                "\"0.05 kg m^2\"",
            );
            match (m, ip, idia) {
                (Some(m), Some(ip), Some(id)) => Some((m, ip, id, None)),
                _ => None,
            }
        } else {
            let w = positive(cx, &d, "width", Dimension::LENGTH, "\"50 mm\"");
            let od = positive(cx, &d, "outer_diameter", Dimension::LENGTH, "\"300 mm\"");
            let idia = match d.get("inner_diameter") {
                Some(n) => match cx.quantity(n, &d.key_path("inner_diameter"), Dimension::LENGTH) {
                    Some(v) if v >= 0.0 && od.is_none_or(|o| v < o) => Some(v),
                    Some(_) => {
                        cx.push(out_of_range(
                            n,
                            &d.key_path("inner_diameter"),
                            "the inner diameter must be >= 0 m and below the outer diameter",
                        ));
                        None
                    }
                    None => None,
                },
                None => Some(0.0),
            };
            let mat = material_ref(cx, &d, materials);
            match (w, od, idia, mat) {
                (Some(w), Some(od), Some(id), Some(mat)) => {
                    Some((0.0, 0.0, 0.0, Some((mat, w, id, od))))
                }
                _ => None,
            }
        };
        match (at, disk) {
            (Some(Some(node)), Some((m, ip, id, geometry))) => {
                let disk = match geometry {
                    Some((mat, w, i, o)) => DiskElement::from_geometry(NodeId(node), &mat, w, i, o),
                    None => DiskElement::new(NodeId(node), m, ip, id),
                };
                b = b.disk(disk);
            }
            (Some(None), Some(_)) => {}
            _ => ok = false,
        }
    }
    for (key, node) in table_items(cx, t, "point_mass") {
        let Some(p) = Table::open(cx, t, &key, node, ROTOR_POINT_MASS_KEYS) else {
            ok = false;
            continue;
        };
        if let Some(n) = p.get("name") {
            ok &= cx.string(n, &p.key_path("name")).is_some();
        }
        let at = position_node(cx, &p, "point mass", positions);
        let m = non_negative(cx, &p, "mass", Dimension::MASS, "\"2 kg\"");
        match (at, m) {
            (Some(Some(node)), Some(m)) => b = b.point_mass(PointMass::new(NodeId(node), m)),
            (Some(None), Some(_)) => {}
            _ => ok = false,
        }
    }
    for (key, node) in table_items(cx, t, "support") {
        let Some(s) = Table::open(cx, t, &key, node, ROTOR_SUPPORT_KEYS) else {
            ok = false;
            continue;
        };
        if let Some(n) = s.get("name") {
            ok &= cx.string(n, &s.key_path("name")).is_some();
        }
        let at = position_node(cx, &s, "support", positions);
        let kind = match s.get("kind") {
            Some(n) => choice(cx, n, &s.key_path("kind"), &["spring", "pinned", "clamped"]),
            None => Some(0),
        };
        let coefficients = [
            "stiffness",
            "damping",
            "kxx",
            "kxy",
            "kyx",
            "kyy",
            "cxx",
            "cxy",
            "cyx",
            "cyy",
        ];
        let item = match kind {
            Some(k @ (1 | 2)) => {
                let mut clean = true;
                for c in coefficients {
                    if let Some(span) = s.key_span(c) {
                        cx.push(
                            Issue::new(IssueKind::Conflict, format!("`{}` does not apply to a {} support", s.key_path(c), if k == 1 { "pinned" } else { "clamped" }))
                                .at(span, "not a spring")
                                .key(s.key_path(c))
                                .help("a pinned or clamped support is a constraint; remove the coefficient, or use kind = \"spring\""),
                        );
                        clean = false;
                    }
                }
                clean.then_some(SupportItem::Constraint(k == 1))
            }
            Some(_) => read_spring(cx, &s).map(SupportItem::Spring),
            None => None,
        };
        match (at, item) {
            (Some(Some(node)), Some(SupportItem::Constraint(pinned))) => {
                b = b.constraint(if pinned {
                    Constraint::pinned(NodeId(node))
                } else {
                    Constraint::clamped(NodeId(node))
                });
            }
            (Some(Some(node)), Some(SupportItem::Spring(c))) => {
                let mut sup = Support::orthotropic(NodeId(node), c[0], c[3], c[4], c[7]);
                sup.kxy = c[1].into();
                sup.kyx = c[2].into();
                sup.cxy = c[5].into();
                sup.cyx = c[6].into();
                b = b.support(sup);
            }
            (Some(None), Some(_)) => {}
            _ => ok = false,
        }
    }
    (Some(b), ok)
}

enum SupportItem {
    /// Pinned (`true`) or clamped.
    Constraint(bool),
    /// `[kxx, kxy, kyx, kyy, cxx, cxy, cyx, cyy]`.
    Spring([f64; 8]),
}

/// Spring and damper coefficients: `stiffness`/`damping` (isotropic) or the direct and
/// cross terms.
fn read_spring(cx: &mut Context<'_>, s: &Table<'_, '_>) -> Option<[f64; 8]> {
    let mut c = [0.0; 8];
    let mut ok = true;
    for (pair, iso, keys, dim, offset) in [
        (
            "stiffness",
            "stiffness",
            ["kxx", "kxy", "kyx", "kyy"],
            Dimension::STIFFNESS,
            0,
        ),
        (
            "damping",
            "damping",
            ["cxx", "cxy", "cyx", "cyy"],
            Dimension::DAMPING,
            4,
        ),
    ] {
        let explicit = keys.iter().any(|k| s.get(k).is_some());
        if let Some(n) = s.get(iso) {
            if explicit {
                cx.push(
                    Issue::new(
                        IssueKind::Conflict,
                        format!(
                            "`{}` (isotropic) and the {pair} terms {} exclude each other",
                            s.key_path(iso),
                            keys.join(", ")
                        ),
                    )
                    .at(n.span(), "second form")
                    .key(s.key_path(iso))
                    .help("give the isotropic value, or the direct (and cross) terms"),
                );
                ok = false;
                continue;
            }
            match cx.quantity(n, &s.key_path(iso), dim) {
                Some(v) if v >= 0.0 => {
                    c[offset] = v;
                    c[offset + 3] = v;
                }
                Some(_) => {
                    cx.push(out_of_range(
                        n,
                        &s.key_path(iso),
                        "an isotropic coefficient must be >= 0",
                    ));
                    ok = false;
                }
                None => ok = false,
            }
        } else {
            for (j, k) in keys.iter().enumerate() {
                if let Some(n) = s.get(k) {
                    match cx.quantity(n, &s.key_path(k), dim) {
                        Some(v) => c[offset + j] = v,
                        None => ok = false,
                    }
                }
            }
        }
    }
    if ok && c.iter().all(|v| *v == 0.0) {
        cx.push(
            Issue::new(IssueKind::MissingKey, format!("[{}] is a spring support without coefficients", s.path()))
                .at(s.span(), "no stiffness or damping")
                .key(s.key_path("stiffness"))
                .help("add e.g. stiffness = \"1e7 N/m\" (and damping = \"500 N s/m\"), or kind = \"pinned\""),
        );
        ok = false;
    }
    ok.then_some(c)
}

/// `bandwidth` with `order` (1 or 2) and `damping` (order 2): the unit-DC-gain dynamics.
fn read_dynamics(cx: &mut Context<'_>, t: &Table<'_, '_>) -> Option<Dynamics> {
    let Some(n) = t.get("bandwidth") else {
        for key in ["order", "damping"] {
            if let Some(span) = t.key_span(key) {
                cx.push(
                    Issue::new(IssueKind::Conflict, format!("`{}` is only used with `bandwidth`", t.key_path(key)))
                        .at(span, "unused")
                        .key(t.key_path(key))
                        .help("add bandwidth = \"5 kHz\", or remove the key (no bandwidth means a static gain)"),
                );
                return None;
            }
        }
        return Some(Dynamics::Static);
    };
    let hz = cx.quantity(n, &t.key_path("bandwidth"), Dimension::FREQUENCY)?;
    if hz <= 0.0 {
        cx.push(out_of_range(
            n,
            &t.key_path("bandwidth"),
            "the bandwidth must be > 0 Hz",
        ));
        return None;
    }
    let order = match t.get("order") {
        Some(o) => {
            let v = whole(cx, o, &t.key_path("order"), 1, "the order must be 1 or 2")?;
            if v > 2 {
                cx.push(out_of_range(
                    o,
                    &t.key_path("order"),
                    "the order must be 1 or 2",
                ));
                return None;
            }
            v
        }
        None => 1,
    };
    if order == 1 {
        if let Some(span) = t.key_span("damping") {
            cx.push(
                Issue::new(
                    IssueKind::Conflict,
                    format!("`{}` is only used with order = 2", t.key_path("damping")),
                )
                .at(span, "unused")
                .key(t.key_path("damping"))
                .help("set order = 2, or remove damping"),
            );
            return None;
        }
        return Some(Dynamics::first_order_hz(hz));
    }
    let zeta = match t.get("damping") {
        Some(d) => {
            let z = cx.quantity(d, &t.key_path("damping"), Dimension::DIMENSIONLESS)?;
            if z <= 0.0 {
                cx.push(out_of_range(
                    d,
                    &t.key_path("damping"),
                    "the damping ratio must be > 0",
                ));
                return None;
            }
            z
        }
        None => std::f64::consts::FRAC_1_SQRT_2,
    };
    Some(Dynamics::second_order_hz(hz, zeta))
}

/// A device name: required, unique among `seen`.
fn device_name(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    what: &str,
    seen: &mut Vec<String>,
) -> Option<String> {
    let n = required(cx, t, "name", "\"A1\"")?;
    let name = cx.string(n, &t.key_path("name"))?;
    if name.is_empty() || name.contains(char::is_whitespace) {
        cx.push(out_of_range(n, &t.key_path("name"), "a name must be non-empty and without spaces (it names the signals <name>.x and <name>.y)"));
        return None;
    }
    if seen.contains(&name) {
        cx.push(
            Issue::new(
                IssueKind::Conflict,
                format!("two {what}s are named {name:?}"),
            )
            .at(n.span(), "duplicate name")
            .key(t.key_path("name"))
            .help(format!("give every {what} its own name")),
        );
        return None;
    }
    seen.push(name.clone());
    Some(name)
}

/// A device `position`, checked to lie on the rotor (`span`, m).
fn device_position(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    what: &str,
    span: Option<(f64, f64)>,
) -> Option<f64> {
    let n = required(cx, t, "position", "\"0.45 m\"")?;
    let z = cx.quantity(n, &t.key_path("position"), Dimension::LENGTH)?;
    if let Some((first, last)) = span {
        let tol = 1e-9 * (last - first).abs().max(1e-9);
        if z < first - tol || z > last + tol {
            cx.push(
                Issue::new(
                    IssueKind::OutOfRange,
                    format!(
                        "the {what} at `{}` = {z} m is outside the rotor",
                        t.key_path("position")
                    ),
                )
                .at(n.span(), "outside the rotor")
                .key(t.key_path("position"))
                .help(format!("the rotor spans {first} m to {last} m")),
            );
            return None;
        }
    }
    Some(z)
}

fn read_sensors(
    cx: &mut Context<'_>,
    top: &Table<'_, '_>,
    span: Option<(f64, f64)>,
) -> Option<Vec<Sensor>> {
    let mut names = Vec::new();
    read_table_items(cx, top, "sensor", SENSOR_KEYS, |cx, t| {
        let name = device_name(cx, t, "sensor", &mut names);
        let position = device_position(cx, t, "sensor", span);
        let gain = match t.get("gain") {
            Some(n) => match cx.quantity(n, &t.key_path("gain"), VOLT_PER_METRE) {
                Some(g) if g != 0.0 => Some(g),
                Some(_) => {
                    cx.push(out_of_range(
                        n,
                        &t.key_path("gain"),
                        "the sensor gain must be nonzero, e.g. \"8 V/mm\"",
                    ));
                    None
                }
                None => None,
            },
            None => Some(1.0),
        };
        let dynamics = read_dynamics(cx, t);
        Some(Sensor::ideal(&name?, position?).with_dynamics(gain?, dynamics?))
    })
}

fn read_actuators(
    cx: &mut Context<'_>,
    top: &Table<'_, '_>,
    span: Option<(f64, f64)>,
) -> Option<Vec<Actuator>> {
    let mut names = Vec::new();
    read_table_items(cx, top, "actuator", AMB_ACTUATOR_KEYS, |cx, t| {
        let name = device_name(cx, t, "actuator", &mut names);
        let position = device_position(cx, t, "actuator", span);
        let mut gain = |key: &str, dim: Dimension, default: f64, nonzero: bool| match t.get(key) {
            Some(n) => match cx.quantity(n, &t.key_path(key), dim) {
                Some(v) if !nonzero || v != 0.0 => Some(v),
                Some(_) => {
                    cx.push(out_of_range(
                        n,
                        &t.key_path(key),
                        "the value must be nonzero",
                    ));
                    None
                }
                None => None,
            },
            None => Some(default),
        };
        let k_i = gain("k_i", Dimension::FORCE_PER_CURRENT, 1.0, true);
        let k_x = gain("k_x", Dimension::STIFFNESS, 0.0, false);
        let k_a = gain("amplifier_gain", AMPERE_PER_VOLT, 1.0, true);
        let dynamics = read_dynamics(cx, t);
        Some(Actuator::new(
            &name?, position?, k_a?, k_i?, k_x?, dynamics?,
        ))
    })
}

fn zero_length(node: &Node<'_>, path: &str, valid: &str) -> Issue {
    Issue::new(
        IssueKind::OutOfRange,
        format!("`{path}`: a shaft element of zero (or negative) length: {valid}"),
    )
    .at(node.span(), "zero-length element")
    .key(path.to_string())
    .help("every shaft element needs a length > 0 m")
}

/// A quantity that must be > 0.
fn positive(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    key: &str,
    dim: Dimension,
    example: &str,
) -> Option<f64> {
    let n = required(cx, t, key, example)?;
    let v = cx.quantity(n, &t.key_path(key), dim)?;
    if v <= 0.0 {
        cx.push(out_of_range(n, &t.key_path(key), "the value must be > 0"));
        return None;
    }
    Some(v)
}

/// A quantity that must be >= 0.
fn non_negative(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    key: &str,
    dim: Dimension,
    example: &str,
) -> Option<f64> {
    let n = required(cx, t, key, example)?;
    let v = cx.quantity(n, &t.key_path(key), dim)?;
    if v < 0.0 {
        cx.push(out_of_range(n, &t.key_path(key), "the value must be >= 0"));
        return None;
    }
    Some(v)
}

/// A whole number >= `min`.
fn whole(cx: &mut Context<'_>, n: &Node<'_>, path: &str, min: usize, valid: &str) -> Option<usize> {
    let v = cx.number(n, path)?;
    if v.fract() != 0.0 || v < min as f64 || v > 1e9 {
        cx.push(out_of_range(n, path, valid));
        return None;
    }
    Some(v as usize)
}

fn boolean(cx: &mut Context<'_>, n: &Node<'_>, path: &str) -> Option<bool> {
    match n.get_ref() {
        toml::de::DeValue::Boolean(b) => Some(*b),
        other => {
            cx.push(
                Issue::new(
                    IssueKind::WrongType,
                    format!(
                        "`{path}` must be true or false, found {}",
                        crate::document::type_name(other)
                    ),
                )
                .at(n.span(), "expected a boolean")
                .key(path.to_string())
                .help("write true or false (no quotes)"),
            );
            None
        }
    }
}

/// One of `options` (its index).
fn choice(cx: &mut Context<'_>, n: &Node<'_>, path: &str, options: &[&str]) -> Option<usize> {
    let s = cx.string(n, path)?;
    match options.iter().position(|o| *o == s) {
        Some(i) => Some(i),
        None => {
            let hint = crate::suggest::closest(&s, options)
                .map_or(String::new(), |c| format!("did you mean {c:?}? "));
            cx.push(
                Issue::new(
                    IssueKind::OutOfRange,
                    format!("`{path}` = {s:?} is not one of {}", options.join(", ")),
                )
                .at(n.span(), "unknown value")
                .key(path.to_string())
                .help(format!("{hint}valid values: {}", options.join(", "))),
            );
            None
        }
    }
}
