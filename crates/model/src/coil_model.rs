//! The coil-sizing schema of spec 3.1-3.2 (Table 3.1): `[coil_sizing]` names a current
//! selection law, the stator's gap, gap area and gain coefficient, the bias flux
//! densities, the static and sinusoidal loads and the thermal limits.
//!
//! See `docs/model-format.md` ("Coil sizing specs") for the format.

use std::path::Path;

use ambkit_design::{CoilLimits, CoilSizingCase, LoadCase, SelectionLaw};
use toml::de::DeValue;

use crate::document::{
    Context, Node, Table, missing, out_of_range, parse_document, required_table,
};
use crate::error::{Issue, IssueKind, ModelError};
use crate::lti_model::{ModelInfo, read_info, read_model_file};
use crate::units::Dimension;

/// Keys valid at the top level of a coil-sizing spec.
pub const COIL_SIZING_TOP_LEVEL_KEYS: &[&str] = &["model", "coil_sizing"];
/// Keys valid in `[coil_sizing]`.
pub const COIL_SIZING_KEYS: &[&str] = &[
    "selection_law",
    "gap",
    "gap_area",
    "gain_coefficient",
    "bias_density",
    "static_force",
    "sinusoidal_force",
    "copper_factor",
    "current_density",
    "turns",
];
/// The named selection laws `selection_law` may give instead of a matrix.
pub const SELECTION_LAW_PRESETS: &[&str] = &["six-pole"];

/// A validated coil-sizing spec: the case and the bias densities to size it at.
#[derive(Debug, Clone, PartialEq)]
pub struct CoilSizingSpec {
    /// The file name the spec was read from.
    pub file: String,
    /// Metadata from `[model]`.
    pub info: ModelInfo,
    /// The selection law, stator, loads and limits.
    pub case: CoilSizingCase,
    /// Bias flux densities `B_b`, T, one column group of Table 3.1 each.
    pub bias_densities: Vec<f64>,
}

impl CoilSizingSpec {
    /// `model.name` if given, otherwise the file name without directory and extension.
    pub fn display_name(&self) -> String {
        self.info.display_name(&self.file)
    }
}

/// Reads and validates the coil-sizing spec at `path`.
pub fn load_coil_sizing_spec(path: &Path) -> Result<CoilSizingSpec, ModelError> {
    let (name, source) = read_model_file(
        path,
        "give the path of a TOML coil-sizing spec, e.g. examples/design/sec_3_2.toml",
    )?;
    parse_coil_sizing_spec(&source, &name)
}

/// Parses and validates coil-sizing text; `name` labels errors.
///
/// ```
/// let text = r#"
/// [coil_sizing]
/// selection_law = "six-pole"
/// gap = "0.2 mm"
/// gap_area = "10 cm^2"
/// gain_coefficient = 3
/// bias_density = ["0.6 T", "0.3 T"]
/// static_force = ["0 N", "200 N"]
/// sinusoidal_force = ["75 N", "75 N"]
/// "#;
/// let spec = ambkit_model::parse_coil_sizing_spec(text, "coils.toml")?;
/// assert_eq!(spec.case.law.n_coils(), 6);
/// assert_eq!(spec.bias_densities, vec![0.6, 0.3]);
/// # Ok::<(), ambkit_model::ModelError>(())
/// ```
pub fn parse_coil_sizing_spec(source: &str, name: &str) -> Result<CoilSizingSpec, ModelError> {
    let root = parse_document(source, name)?;
    let mut cx = Context::new(source);
    let top = Table::root(&mut cx, &root, COIL_SIZING_TOP_LEVEL_KEYS);
    let info = read_info(&mut cx, &top);
    let table = required_table(
        &mut cx,
        &top,
        "coil_sizing",
        COIL_SIZING_KEYS,
        "the spec has no coil sizing: add a [coil_sizing] table",
        "see examples/design/sec_3_2.toml",
    );
    let read = table.as_ref().and_then(|t| read_coil_sizing(&mut cx, t));
    let spec = match (info, read) {
        (Some(info), Some((case, bias_densities))) => Some(CoilSizingSpec {
            file: name.to_string(),
            info,
            case,
            bias_densities,
        }),
        _ => None,
    };
    cx.finish(name, spec)
}

/// A required positive quantity.
fn positive(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    key: &str,
    dim: Dimension,
    example: &str,
) -> Option<f64> {
    let Some(n) = t.get(key) else {
        cx.push(missing(t, key, example));
        return None;
    };
    positive_node(cx, n, &t.key_path(key), dim)
}

fn positive_node(cx: &mut Context<'_>, n: &Node<'_>, path: &str, dim: Dimension) -> Option<f64> {
    let v = cx.quantity(n, path, dim)?;
    if v > 0.0 {
        Some(v)
    } else {
        cx.push(out_of_range(n, path, "a value > 0"));
        None
    }
}

/// A list of exactly `len` quantities (`len = None`: one or more), every item
/// checked; a single quantity is a list of one when `len` is `None`.
fn quantity_list(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    key: &str,
    dim: Dimension,
    len: Option<usize>,
    example: &str,
) -> Option<Vec<f64>> {
    let path = t.key_path(key);
    let Some(node) = t.get(key) else {
        cx.push(missing(t, key, example));
        return None;
    };
    let items: Vec<&Node<'_>> = match node.get_ref() {
        DeValue::Array(items) => items.iter().collect(),
        _ if len.is_none() => vec![node],
        _ => {
            cx.array(node, &path, example)?;
            return None;
        }
    };
    let count_ok = match len {
        Some(n) => items.len() == n,
        None => !items.is_empty(),
    };
    if !count_ok {
        let want = len.map_or("at least one value".to_string(), |n| format!("{n} values"));
        cx.push(
            Issue::new(
                IssueKind::OutOfRange,
                format!("`{path}` has {} values, it needs {want}", items.len()),
            )
            .at(node.span(), "wrong number of values")
            .key(path.clone())
            .help(format!("write e.g. {key} = {example}")),
        );
        return None;
    }
    let mut out = Vec::with_capacity(items.len());
    let mut ok = true;
    for (i, item) in items.iter().enumerate() {
        let p = if matches!(node.get_ref(), DeValue::Array(_)) {
            format!("{path}[{i}]")
        } else {
            path.clone()
        };
        match cx.quantity(item, &p, dim) {
            Some(v) => out.push(v),
            None => ok = false,
        }
    }
    ok.then_some(out)
}

/// `selection_law`: a preset name or rows `[x, y, bias]`, one per coil.
fn read_law(cx: &mut Context<'_>, t: &Table<'_, '_>) -> Option<SelectionLaw> {
    let path = t.key_path("selection_law");
    let example = "\"six-pole\" or [[0, 1, 1], [0.866, -0.5, -1], ...]";
    let Some(node) = t.get("selection_law") else {
        cx.push(missing(t, "selection_law", example));
        return None;
    };
    if let DeValue::String(s) = node.get_ref() {
        return match s.as_ref() {
            "six-pole" => Some(SelectionLaw::six_pole_example()),
            other => {
                cx.push(
                    Issue::new(
                        IssueKind::OutOfRange,
                        format!("`{path}` = {other:?} names no selection law"),
                    )
                    .at(node.span(), "unknown selection law")
                    .key(path.clone())
                    .help(format!(
                        "the named laws are: {}; or give the rows [x, y, bias] of C",
                        SELECTION_LAW_PRESETS.join(", ")
                    )),
                );
                None
            }
        };
    }
    let rows = cx.array(node, &path, example)?;
    let mut out = Vec::with_capacity(rows.len());
    let mut ok = true;
    for (i, row) in rows.iter().enumerate() {
        let p = format!("{path}[{i}]");
        match cx.number_list(row, &p) {
            Some(v) if v.len() == 3 => out.push([v[0], v[1], v[2]]),
            Some(v) => {
                cx.push(
                    Issue::new(
                        IssueKind::OutOfRange,
                        format!(
                            "`{p}` has {} entries, a row of C needs 3: [x, y, bias]",
                            v.len()
                        ),
                    )
                    .at(row.span(), "row of the wrong length")
                    .key(p.clone())
                    .help("each coil's row is [C_x, C_y, C_b]"),
                );
                ok = false;
            }
            None => ok = false,
        }
    }
    if !ok {
        return None;
    }
    match SelectionLaw::from_rows(out) {
        Ok(law) => Some(law),
        Err(e) => {
            cx.push(
                Issue::new(IssueKind::OutOfRange, format!("`{path}`: {e}"))
                    .at(node.span(), "invalid selection law")
                    .key(path.clone())
                    .help("give one row [x, y, bias] per coil"),
            );
            None
        }
    }
}

fn read_coil_sizing(cx: &mut Context<'_>, t: &Table<'_, '_>) -> Option<(CoilSizingCase, Vec<f64>)> {
    let law = read_law(cx, t);
    let gap = positive(cx, t, "gap", Dimension::LENGTH, "\"0.2 mm\"");
    let gap_area = positive(cx, t, "gap_area", Dimension::AREA, "\"10 cm^2\"");
    let gain = positive(cx, t, "gain_coefficient", Dimension::DIMENSIONLESS, "3");
    let bias = quantity_list(
        cx,
        t,
        "bias_density",
        Dimension::MAGNETIC_FLUX_DENSITY,
        None,
        "[\"0.6 T\", \"0.3 T\"]",
    )
    .and_then(|v| {
        let node = t.get("bias_density")?;
        if v.iter().all(|b| *b > 0.0) {
            Some(v)
        } else {
            cx.push(out_of_range(
                node,
                &t.key_path("bias_density"),
                "every bias flux density > 0",
            ));
            None
        }
    });
    let fs = Dimension::FORCE;
    let stat = quantity_list(cx, t, "static_force", fs, Some(2), "[\"0 N\", \"200 N\"]");
    let sine = quantity_list(
        cx,
        t,
        "sinusoidal_force",
        fs,
        Some(2),
        "[\"75 N\", \"75 N\"]",
    );
    let limits = CoilLimits::default();
    let copper_factor = match t.get("copper_factor") {
        None => Some(limits.copper_factor),
        Some(n) => {
            let path = t.key_path("copper_factor");
            cx.quantity(n, &path, Dimension::DIMENSIONLESS)
                .and_then(|v| {
                    if v > 0.0 && v <= 1.0 {
                        Some(v)
                    } else {
                        cx.push(out_of_range(n, &path, "0 < k_cu <= 1"));
                        None
                    }
                })
        }
    };
    let current_density = match t.get("current_density") {
        None => Some(limits.current_density),
        Some(n) => positive_node(
            cx,
            n,
            &t.key_path("current_density"),
            Dimension::CURRENT_DENSITY,
        ),
    };
    let turns = match t.get("turns") {
        None => Some(None),
        Some(n) => positive_node(cx, n, &t.key_path("turns"), Dimension::DIMENSIONLESS).map(Some),
    };
    let (law, gap, gap_area, gain, bias, stat, sine, copper_factor, current_density, turns) = (
        law?,
        gap?,
        gap_area?,
        gain?,
        bias?,
        stat?,
        sine?,
        copper_factor?,
        current_density?,
        turns?,
    );
    Some((
        CoilSizingCase {
            law,
            gap,
            gap_area,
            gain_coefficient: gain,
            load: LoadCase {
                static_x: stat[0],
                static_y: stat[1],
                sinusoidal_x: sine[0],
                sinusoidal_y: sine[1],
            },
            limits: CoilLimits {
                copper_factor,
                current_density,
            },
            turns,
        },
        bias,
    ))
}
