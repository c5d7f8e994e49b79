//! The large-gap magnetic suspension schema: `[lgmss]` with a coil array (rings of
//! identical coils and/or an explicit coil list), the levitated core and LQR weights.
//!
//! See `docs/model-format.md` ("Large-gap suspension models") for the format.

use std::ops::Range;
use std::path::Path;

use ambkit_levitation::{
    Coil, CoilArray, CurrentWeighting, LevitationError, LinearModel, LqrWeights, MagnetCore, Pose,
    Suspension, Winding,
};

use crate::document::{
    Context, Node, Table, missing, out_of_range, parse_document, required_table, table_items,
};
use crate::error::{Issue, IssueKind, ModelError};
use crate::lti_model::{ModelInfo, read_info, read_model_file};
use crate::units::Dimension;

/// Keys valid at the top level of an LGMSS model file.
pub const LGMSS_TOP_LEVEL_KEYS: &[&str] = &["model", "lgmss"];
/// Keys valid in `[lgmss]`.
pub const LGMSS_KEYS: &[&str] = &["height", "gravity", "coil", "ring", "coils", "core", "lqr"];
/// Keys valid in `[lgmss.coil]` (the design shared by every ring coil).
pub const LGMSS_COIL_DESIGN_KEYS: &[&str] = &[
    "inner_radius",
    "outer_radius",
    "winding_height",
    "radius",
    "turns",
    "current_limit",
];
/// Keys valid in each `[[lgmss.ring]]`.
pub const LGMSS_RING_KEYS: &[&str] = &["name", "radius", "angles_deg"];
/// Keys valid in each `[[lgmss.coils]]` (one explicit coil).
pub const LGMSS_COIL_KEYS: &[&str] = &[
    "name",
    "centre",
    "normal",
    "inner_radius",
    "outer_radius",
    "winding_height",
    "radius",
    "turns",
    "current_limit",
];
/// Keys valid in `[lgmss.core]`.
pub const LGMSS_CORE_KEYS: &[&str] = &["radius", "length", "remanence", "magnetization", "density"];
/// Keys valid in `[lgmss.lqr]` (Bryson's rule: `Q_ii = 1 / x_max^2`, `R = 1 / I_max^2`).
pub const LGMSS_LQR_KEYS: &[&str] = &[
    "max_rate",
    "max_angle",
    "max_velocity",
    "max_position",
    "max_current",
];

/// Standard gravity used when `[lgmss] gravity` is omitted (m/s^2).
pub const DEFAULT_GRAVITY: f64 = 9.81;

/// A validated LGMSS model file: the suspension (coil array + core + gravity) and
/// the LQR weights. Reading it also checks that the array can hold the core at
/// yaw 0 (full-rank K of eq. 54, equilibrium currents within their limits).
#[derive(Debug, Clone, PartialEq)]
pub struct LgmssModel {
    /// The file name the model was read from (as given to the loader).
    pub file: String,
    /// Metadata from `[model]`.
    pub info: ModelInfo,
    /// The suspended system (array in the inertial frame, core centroid at the origin).
    pub suspension: Suspension,
    /// LQR weights from `[lgmss.lqr]` (Bryson's rule; defaults where keys are absent).
    pub lqr: LqrWeights,
}

impl LgmssModel {
    /// `model.name` if given, otherwise the file name without directory and extension.
    pub fn display_name(&self) -> String {
        self.info.display_name(&self.file)
    }

    /// The linear model (minimum-norm equilibrium currents) at yaw `yaw` (rad).
    pub fn linear_model(&self, yaw: f64) -> Result<LinearModel, LevitationError> {
        LinearModel::new(&self.suspension, yaw, &CurrentWeighting::MinimumNorm)
    }
}

/// Reads and validates the LGMSS model file at `path`.
pub fn load_lgmss_model(path: &Path) -> Result<LgmssModel, ModelError> {
    let (name, source) = read_model_file(
        path,
        "give the path of a TOML LGMSS model, e.g. examples/lgmss/eight_coil.toml",
    )?;
    parse_lgmss_model(&source, &name)
}

/// Parses and validates LGMSS model text; `name` labels errors (usually the path).
///
/// ```
/// let text = r#"
/// [lgmss]
/// height = "0.10 m"
/// [lgmss.coil]
/// inner_radius = "20 mm"
/// outer_radius = "65 mm"
/// winding_height = "70 mm"
/// turns = 2000
/// current_limit = "30 A"
/// [[lgmss.ring]]
/// radius = "0.10 m"
/// angles_deg = [0.0, 90.0, 180.0, 270.0]
/// [[lgmss.ring]]
/// radius = "0.25 m"
/// angles_deg = [45.0, 135.0, 225.0, 315.0]
/// [lgmss.core]
/// radius = "10 mm"
/// length = "50 mm"
/// remanence = "1.2 T"
/// density = "7500 kg/m^3"
/// "#;
/// let model = ambkit_model::parse_lgmss_model(text, "lgmss.toml")?;
/// assert_eq!(model.suspension.array().len(), 8);
/// # Ok::<(), ambkit_model::ModelError>(())
/// ```
pub fn parse_lgmss_model(source: &str, name: &str) -> Result<LgmssModel, ModelError> {
    let root = parse_document(source, name)?;
    let mut cx = Context::new(source);
    let top = Table::root(&mut cx, &root, LGMSS_TOP_LEVEL_KEYS);
    let info = read_info(&mut cx, &top);
    let built = required_table(
        &mut cx,
        &top,
        "lgmss",
        LGMSS_KEYS,
        "the model defines no suspension: add an [lgmss] table",
        "see examples/lgmss/eight_coil.toml",
    )
    .and_then(|t| read_lgmss(&mut cx, &t));
    let model = match (info, built) {
        (Some(info), Some((suspension, lqr))) => Some(LgmssModel {
            file: name.to_string(),
            info,
            suspension,
            lqr,
        }),
        _ => None,
    };
    cx.finish(name, model)
}

/// Where each coil came from: its table's path and span.
struct CoilOrigin {
    path: String,
    span: Range<usize>,
}

fn read_lgmss(cx: &mut Context<'_>, t: &Table<'_, '_>) -> Option<(Suspension, LqrWeights)> {
    let mut ok = true;
    let gravity = match t.get("gravity") {
        Some(n) => cx.quantity(n, &t.key_path("gravity"), Dimension::ACCELERATION),
        None => Some(DEFAULT_GRAVITY),
    };
    let mut coils = Vec::new();
    let mut origins = Vec::new();
    let rings = table_items(cx, t, "ring");
    if !rings.is_empty() {
        ok &= read_rings(cx, t, &rings, &mut coils, &mut origins);
    } else {
        for key in ["height", "coil"] {
            if let Some(span) = t.key_span(key) {
                cx.push(
                    Issue::new(
                        IssueKind::Conflict,
                        format!("`{}` is only used with [[lgmss.ring]] tables, and there are none", t.key_path(key)),
                    )
                    .at(span, "unused")
                    .key(t.key_path(key))
                    .help("add [[lgmss.ring]] tables, or remove the key (explicit [[lgmss.coils]] give their own centres and windings)"),
                );
                ok = false;
            }
        }
    }
    for (key, node) in table_items(cx, t, "coils") {
        match Table::open(cx, t, &key, node, LGMSS_COIL_KEYS) {
            Some(item) => match read_explicit_coil(cx, &item, coils.len()) {
                Some(c) => {
                    coils.push(c);
                    origins.push(CoilOrigin {
                        path: item.path().to_string(),
                        span: item.span(),
                    });
                }
                None => ok = false,
            },
            None => ok = false,
        }
    }
    if coils.is_empty() && ok {
        cx.push(
            Issue::new(IssueKind::MissingKey, "[lgmss] defines no coils")
                .at(t.span(), "no coils")
                .key(t.path().to_string())
                .help("add a [lgmss.coil] design with [[lgmss.ring]] tables, or [[lgmss.coils]] tables"),
        );
        ok = false;
    }
    let core = read_core(cx, t);
    let lqr = read_lqr(cx, t, &coils);
    let (Some(gravity), Some(core), Some(lqr), true) = (gravity, core, lqr, ok) else {
        return None;
    };
    let array = match CoilArray::new(coils) {
        Ok(a) => a,
        Err(e) => {
            cx.push(levitation_issue(t, &origins, &e));
            return None;
        }
    };
    let suspension = match Suspension::new(array, core, gravity) {
        Ok(s) => s,
        Err(e) => {
            cx.push(levitation_issue(t, &origins, &e));
            return None;
        }
    };
    // The array must be able to hold the core at the nominal pose.
    if let Err(e) = LinearModel::new(&suspension, 0.0, &CurrentWeighting::MinimumNorm) {
        cx.push(levitation_issue(t, &origins, &e));
        return None;
    }
    Some((suspension, lqr))
}

/// The coil design `[lgmss.coil]` and the rings; pushes one coil per ring angle.
fn read_rings(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    rings: &[(String, &Node<'_>)],
    coils: &mut Vec<Coil>,
    origins: &mut Vec<CoilOrigin>,
) -> bool {
    let height = match t.get("height") {
        Some(n) => cx.quantity(n, &t.key_path("height"), Dimension::LENGTH),
        None => {
            cx.push(
                Issue::new(
                    IssueKind::MissingKey,
                    "[lgmss] has rings but no suspension `height` (core centroid above the coil top faces)",
                )
                .at(t.span(), "no height")
                .key(t.key_path("height"))
                .help("write e.g. height = \"0.10 m\""),
            );
            None
        }
    };
    let design = match t.get("coil") {
        Some(n) => Table::open(cx, t, "coil", n, LGMSS_COIL_DESIGN_KEYS).and_then(|d| {
            let w = read_winding(cx, &d);
            let turns = read_turns(cx, &d);
            let limit = required(cx, &d, "current_limit", Dimension::CURRENT, "\"30 A\"");
            Some((w?, turns?, limit?))
        }),
        None => {
            cx.push(
                Issue::new(
                    IssueKind::MissingKey,
                    "[[lgmss.ring]] tables need the coil design [lgmss.coil]",
                )
                .at(t.span(), "no [lgmss.coil]")
                .key(t.key_path("coil"))
                .help("e.g.\n[lgmss.coil]\ninner_radius = \"20 mm\"\nouter_radius = \"65 mm\"\nwinding_height = \"70 mm\"\nturns = 2000\ncurrent_limit = \"30 A\""),
            );
            None
        }
    };
    let mut ok = height.is_some() && design.is_some();
    for (r, (key, node)) in rings.iter().enumerate() {
        let Some(ring) = Table::open(cx, t, key, node, LGMSS_RING_KEYS) else {
            ok = false;
            continue;
        };
        let label = match ring.get("name") {
            Some(n) => cx.string(n, &ring.key_path("name")),
            None => Some(format!("ring {}", r + 1)),
        };
        let radius = required(cx, &ring, "radius", Dimension::LENGTH, "\"0.10 m\"");
        if let (Some(rad), Some(n)) = (radius, ring.get("radius"))
            && rad < 0.0
        {
            cx.push(out_of_range(
                n,
                &ring.key_path("radius"),
                "the ring radius must be >= 0 m",
            ));
            ok = false;
        }
        let angles = match ring.get("angles_deg") {
            Some(n) => cx.number_list(n, &ring.key_path("angles_deg")),
            None => {
                cx.push(missing(&ring, "angles_deg", "[0.0, 90.0, 180.0, 270.0]"));
                None
            }
        };
        if let Some(a) = &angles
            && a.is_empty()
        {
            if let Some(n) = ring.get("angles_deg") {
                cx.push(out_of_range(
                    n,
                    &ring.key_path("angles_deg"),
                    "a ring needs at least one coil angle",
                ));
            }
            ok = false;
        }
        let (Some(label), Some(radius), Some(angles), Some(h), Some((winding, turns, limit))) =
            (label, radius, angles, height, design)
        else {
            ok = false;
            continue;
        };
        let zc = -h - 0.5 * winding.height();
        for deg in angles {
            let a = deg.to_radians();
            let name = format!("{label} {deg} deg");
            let built = Pose::at([radius * a.cos(), radius * a.sin(), zc])
                .and_then(|p| Coil::new(name, winding, turns, limit, p));
            match built {
                Ok(c) => {
                    coils.push(c);
                    origins.push(CoilOrigin {
                        path: ring.path().to_string(),
                        span: ring.span(),
                    });
                }
                Err(e) => {
                    cx.push(levitation_issue(&ring, &[], &e));
                    ok = false;
                }
            }
        }
    }
    ok
}

/// One `[[lgmss.coils]]` table.
fn read_explicit_coil(cx: &mut Context<'_>, item: &Table<'_, '_>, index: usize) -> Option<Coil> {
    let name = match item.get("name") {
        Some(n) => cx.string(n, &item.key_path("name")),
        None => Some(format!("coil {}", index + 1)),
    };
    let centre = match item.get("centre") {
        Some(n) => vector(cx, n, &item.key_path("centre"), Dimension::LENGTH),
        None => {
            cx.push(missing(item, "centre", "[\"0.1 m\", 0.0, \"-0.135 m\"]"));
            None
        }
    };
    let normal = match item.get("normal") {
        Some(n) => vector(cx, n, &item.key_path("normal"), Dimension::DIMENSIONLESS),
        None => Some([0.0, 0.0, 1.0]),
    };
    let winding = read_winding(cx, item);
    let turns = read_turns(cx, item);
    let limit = required(cx, item, "current_limit", Dimension::CURRENT, "\"30 A\"");
    let (name, centre, normal, winding, turns, limit) =
        (name?, centre?, normal?, winding?, turns?, limit?);
    let coil =
        Pose::from_axis(centre, normal).and_then(|p| Coil::new(name, winding, turns, limit, p));
    match coil {
        Ok(c) => Some(c),
        Err(e) => {
            cx.push(levitation_issue(item, &[], &e));
            None
        }
    }
}

/// A rectangular winding (`inner_radius`, `outer_radius`, `winding_height`) or a
/// filament (`radius`).
fn read_winding(cx: &mut Context<'_>, t: &Table<'_, '_>) -> Option<Winding> {
    if let Some(n) = t.get("radius") {
        for key in ["inner_radius", "outer_radius", "winding_height"] {
            if let Some(span) = t.key_span(key) {
                cx.push(
                    Issue::new(
                        IssueKind::Conflict,
                        format!("`{}` and `{}` exclude each other", t.key_path("radius"), t.key_path(key)),
                    )
                    .at(span, "second winding form")
                    .key(t.key_path(key))
                    .help("`radius` alone makes a filament coil; inner_radius, outer_radius and winding_height make a thick winding"),
                );
                return None;
            }
        }
        let radius = cx.quantity(n, &t.key_path("radius"), Dimension::LENGTH)?;
        if radius <= 0.0 {
            cx.push(out_of_range(
                n,
                &t.key_path("radius"),
                "the loop radius must be > 0 m",
            ));
            return None;
        }
        return Some(Winding::Filament { radius });
    }
    let ri = required(cx, t, "inner_radius", Dimension::LENGTH, "\"20 mm\"");
    let ro = required(cx, t, "outer_radius", Dimension::LENGTH, "\"65 mm\"");
    let h = required(cx, t, "winding_height", Dimension::LENGTH, "\"70 mm\"");
    let (ri, ro, h) = (ri?, ro?, h?);
    let mut ok = true;
    if ri < 0.0 {
        if let Some(n) = t.get("inner_radius") {
            cx.push(out_of_range(
                n,
                &t.key_path("inner_radius"),
                "the inner radius must be >= 0 m",
            ));
        }
        ok = false;
    }
    if ro <= ri {
        if let Some(n) = t.get("outer_radius") {
            cx.push(out_of_range(
                n,
                &t.key_path("outer_radius"),
                "the outer radius must exceed the inner radius",
            ));
        }
        ok = false;
    }
    if h <= 0.0 {
        if let Some(n) = t.get("winding_height") {
            cx.push(out_of_range(
                n,
                &t.key_path("winding_height"),
                "the winding height must be > 0 m",
            ));
        }
        ok = false;
    }
    ok.then_some(Winding::Rectangular {
        inner_radius: ri,
        outer_radius: ro,
        height: h,
    })
}

/// `turns`: a whole number >= 1.
fn read_turns(cx: &mut Context<'_>, t: &Table<'_, '_>) -> Option<u32> {
    let Some(n) = t.get("turns") else {
        cx.push(missing(t, "turns", "2000"));
        return None;
    };
    let v = cx.number(n, &t.key_path("turns"))?;
    if v < 1.0 || v.fract() != 0.0 || v > f64::from(u32::MAX) {
        cx.push(out_of_range(
            n,
            &t.key_path("turns"),
            "turns must be a whole number >= 1",
        ));
        return None;
    }
    Some(v as u32)
}

fn read_core(cx: &mut Context<'_>, t: &Table<'_, '_>) -> Option<MagnetCore> {
    let Some(node) = t.get("core") else {
        cx.push(
            Issue::new(IssueKind::MissingKey, "[lgmss] has no levitated core [lgmss.core]")
                .at(t.span(), "no core")
                .key(t.key_path("core"))
                .help("e.g.\n[lgmss.core]\nradius = \"10 mm\"\nlength = \"50 mm\"\nremanence = \"1.2 T\"\ndensity = \"7500 kg/m^3\""),
        );
        return None;
    };
    let c = Table::open(cx, t, "core", node, LGMSS_CORE_KEYS)?;
    let radius = required_positive(cx, &c, "radius", Dimension::LENGTH, "\"10 mm\"");
    let length = required_positive(cx, &c, "length", Dimension::LENGTH, "\"50 mm\"");
    let density = required_positive(cx, &c, "density", Dimension::DENSITY, "\"7500 kg/m^3\"");
    let magnetization = match (c.get("remanence"), c.get("magnetization")) {
        (Some(_), Some(_)) => {
            cx.push(
                Issue::new(
                    IssueKind::Conflict,
                    "give either `remanence` or `magnetization` of the core, not both",
                )
                .at(
                    c.key_span("magnetization").unwrap_or(c.span()),
                    "second magnetization",
                )
                .key(c.key_path("magnetization"))
                .help("remanence B_r (T) sets M = B_r / mu0"),
            );
            None
        }
        (Some(_), None) => required_positive(
            cx,
            &c,
            "remanence",
            Dimension::MAGNETIC_FLUX_DENSITY,
            "\"1.2 T\"",
        )
        .map(|br| br / ambkit_levitation::MU_0),
        (None, Some(_)) => required_positive(
            cx,
            &c,
            "magnetization",
            Dimension::MAGNETIC_FIELD_STRENGTH,
            "\"955 kA/m\"",
        ),
        (None, None) => {
            cx.push(missing(&c, "remanence", "\"1.2 T\""));
            None
        }
    };
    let (radius, length, density, magnetization) = (radius?, length?, density?, magnetization?);
    match MagnetCore::new(radius, length, magnetization, density) {
        Ok(core) => Some(core),
        Err(e) => {
            cx.push(levitation_issue(&c, &[], &e));
            None
        }
    }
}

/// `[lgmss.lqr]`: Bryson's rule with the given maxima (defaults 10 deg/s, 1 deg,
/// 10 mm/s, 1 mm; `max_current` defaults to each coil's limit).
fn read_lqr(cx: &mut Context<'_>, t: &Table<'_, '_>, coils: &[Coil]) -> Option<LqrWeights> {
    let table = match t.get("lqr") {
        Some(n) => Some(Table::open(cx, t, "lqr", n, LGMSS_LQR_KEYS)?),
        None => None,
    };
    let mut get = |key: &str, dim: Dimension, default: Option<f64>| -> Option<Option<f64>> {
        match table.as_ref().and_then(|tb| tb.get(key).map(|n| (tb, n))) {
            Some((tb, n)) => {
                let v = cx.quantity(n, &tb.key_path(key), dim)?;
                if v <= 0.0 {
                    cx.push(out_of_range(
                        n,
                        &tb.key_path(key),
                        "Bryson maxima must be > 0",
                    ));
                    return None;
                }
                Some(Some(v))
            }
            None => Some(default),
        }
    };
    let deg = 1f64.to_radians();
    let rate = get("max_rate", Dimension::ANGULAR_VELOCITY, Some(10.0 * deg));
    let angle = get("max_angle", Dimension::ANGLE, Some(deg));
    let velocity = get("max_velocity", Dimension::VELOCITY, Some(0.010));
    let position = get("max_position", Dimension::LENGTH, Some(0.001));
    let current = get("max_current", Dimension::CURRENT, None);
    let (rate, angle, velocity, position, current) =
        (rate??, angle??, velocity??, position??, current?);
    let mut q = vec![0.0; 12];
    for i in 0..3 {
        q[i] = 1.0 / (rate * rate);
        q[3 + i] = 1.0 / (angle * angle);
        q[6 + i] = 1.0 / (velocity * velocity);
        q[9 + i] = 1.0 / (position * position);
    }
    let r = match current {
        Some(i) => vec![1.0 / (i * i)],
        None if coils.is_empty() => vec![1.0],
        None => coils
            .iter()
            .map(|c| 1.0 / (c.current_limit() * c.current_limit()))
            .collect(),
    };
    Some(LqrWeights { q, r })
}

/// A 3-vector of quantities.
fn vector(cx: &mut Context<'_>, node: &Node<'_>, path: &str, dim: Dimension) -> Option<[f64; 3]> {
    let items = cx.array(node, path, "[0.0, 0.0, 1.0]")?;
    if items.len() != 3 {
        cx.push(
            Issue::new(
                IssueKind::Shape,
                format!(
                    "`{path}` must have 3 entries (x, y, z), found {}",
                    items.len()
                ),
            )
            .at(node.span(), "not a 3-vector")
            .key(path.to_string())
            .help("write e.g. [0.0, 0.0, 1.0]"),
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

fn required(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    key: &str,
    dim: Dimension,
    example: &str,
) -> Option<f64> {
    match t.get(key) {
        Some(n) => cx.quantity(n, &t.key_path(key), dim),
        None => {
            cx.push(missing(t, key, example));
            None
        }
    }
}

fn required_positive(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    key: &str,
    dim: Dimension,
    example: &str,
) -> Option<f64> {
    let v = required(cx, t, key, dim, example)?;
    if v <= 0.0 {
        if let Some(n) = t.get(key) {
            cx.push(out_of_range(n, &t.key_path(key), "the value must be > 0"));
        }
        return None;
    }
    Some(v)
}

/// The 1-based coil number after the first `#` in a crate message (`"#3 'name'"`).
fn coil_number(text: &str) -> Option<usize> {
    let rest = &text[text.find('#')? + 1..];
    let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
    digits.parse().ok()
}

/// A crate error as an issue at the table it concerns: the coil's table when the
/// error names a coil, the `height` key for the suspension height, else `t`.
fn levitation_issue(t: &Table<'_, '_>, origins: &[CoilOrigin], e: &LevitationError) -> Issue {
    let at_coil = |text: &str| coil_number(text).and_then(|n| origins.get(n.checked_sub(1)?));
    let (span, key, label, help) = match e {
        LevitationError::CoincidentCoils { second, .. } => match at_coil(second) {
            Some(o) => (
                o.span.clone(),
                o.path.clone(),
                "overlapping coil",
                "move the coils apart so that their windings do not share volume",
            ),
            None => (
                t.span(),
                t.path().to_string(),
                "overlapping coils",
                "move the coils apart so that their windings do not share volume",
            ),
        },
        LevitationError::CoreInsideCoil { coil, .. } => match at_coil(coil) {
            Some(o) => (
                o.span.clone(),
                o.path.clone(),
                "the core reaches into this coil",
                "raise the core (a larger height) or move the coil outwards",
            ),
            None => (
                t.span(),
                t.path().to_string(),
                "core inside a coil",
                "raise the core or move the coils outwards",
            ),
        },
        LevitationError::InvalidParameter {
            parameter: "suspension height",
            ..
        } => match t.key_span("height") {
            Some(s) => (
                s,
                t.key_path("height"),
                "suspension height",
                "the core centroid must sit above the coil top faces: height > 0 m",
            ),
            None => (
                t.span(),
                t.path().to_string(),
                "coils above the core",
                "place every coil below the core centroid (z < 0)",
            ),
        },
        LevitationError::InvalidParameter {
            parameter: "gravity",
            ..
        } => (
            t.key_span("gravity").unwrap_or(t.span()),
            t.key_path("gravity"),
            "gravity",
            "gravity must be >= 0 m/s^2",
        ),
        LevitationError::CurrentLimitExceeded { owner, .. } => match at_coil(owner) {
            Some(o) => (
                o.span.clone(),
                o.path.clone(),
                "current beyond the limit",
                "raise the coil's current_limit, add turns, or lower the height",
            ),
            None => (
                t.span(),
                t.path().to_string(),
                "current beyond the limit",
                "raise the current limits, add turns, or lower the height",
            ),
        },
        LevitationError::RankDeficient { .. } => (
            t.span(),
            t.path().to_string(),
            "this array",
            "rearrange the coils (e.g. offset the outer ring by 45 deg from the inner one)",
        ),
        _ => (
            t.span(),
            t.path().to_string(),
            "invalid",
            "check the values of this table",
        ),
    };
    Issue::new(IssueKind::System, e.to_string())
        .at(span, label)
        .key(key)
        .help(help)
}
