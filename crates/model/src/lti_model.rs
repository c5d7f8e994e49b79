//! The LTI model schema: `[transfer_function]` or `[state_space]`, plus `[model]`.
//!
//! See `docs/model-format.md` for the file format with examples.

use std::ops::Range;
use std::path::Path;

use ambkit_lti::{LtiError, SignalNames, StateSpace, Timebase, TransferFunction};
use faer::Mat;

use crate::document::{Context, Node, Table, parse_document, required, type_name};
use crate::error::{Issue, IssueKind, ModelError};
use crate::matrix_file::read_matrix_file;
use crate::units::Dimension;

/// Keys valid at the top level of an LTI model file.
pub const TOP_LEVEL_KEYS: &[&str] = &["model", "transfer_function", "state_space"];
/// Keys valid in `[model]`.
pub const MODEL_KEYS: &[&str] = &["name", "description"];
/// Keys valid in `[model]` of an LTI model file: [`MODEL_KEYS`] and `role`.
pub const LTI_MODEL_KEYS: &[&str] = &["name", "description", "role"];

/// What an LTI model file's system is, from `[model] role`: it decides which
/// analyses apply (gain and phase margins only to a loop).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum ModelRole {
    /// A plant, controller or any other system (`role = "system"`, the default).
    #[default]
    System,
    /// An open-loop transfer `L = plant x controller` closed by unity negative
    /// feedback (`role = "loop"`): the input of gain and phase margins.
    Loop,
}
/// Keys valid in `[transfer_function]`.
pub const TRANSFER_FUNCTION_KEYS: &[&str] = &["numerator", "denominator", "sample_time"];
/// Keys valid in `[state_space]`.
pub const STATE_SPACE_KEYS: &[&str] = &[
    "a",
    "b",
    "c",
    "d",
    "inputs",
    "outputs",
    "states",
    "sample_time",
];

/// Descriptive metadata from the optional `[model]` table.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModelInfo {
    /// `model.name`, a short title for reports.
    pub name: Option<String>,
    /// `model.description`, free text.
    pub description: Option<String>,
}

impl ModelInfo {
    /// `name` if given, otherwise the stem of `file` (the file name without directory
    /// and extension).
    pub fn display_name(&self, file: &str) -> String {
        match &self.name {
            Some(n) => n.clone(),
            None => Path::new(file)
                .file_stem()
                .map_or_else(|| file.to_string(), |s| s.to_string_lossy().into_owned()),
        }
    }
}

/// The system a model file defines, in the representation it was written in.
#[derive(Debug, Clone, PartialEq)]
#[expect(
    clippy::large_enum_variant,
    reason = "one per loaded model file; boxing would only complicate matching"
)]
pub enum LtiSystem {
    /// From `[state_space]`.
    StateSpace(StateSpace),
    /// From `[transfer_function]`.
    TransferFunction(TransferFunction),
}

/// A validated LTI model file.
#[derive(Debug, Clone, PartialEq)]
pub struct LtiModel {
    /// The file name the model was read from (as given to the loader).
    pub file: String,
    /// Metadata from `[model]`.
    pub info: ModelInfo,
    /// `[model] role`: a loop transfer (margins apply) or any other system.
    pub role: ModelRole,
    /// The system.
    pub system: LtiSystem,
}

impl LtiModel {
    /// The system as a state-space model: a clone for `[state_space]`, the
    /// controllable canonical realization for `[transfer_function]`.
    ///
    /// Errors only if the realization fails (for example an improper transfer function).
    pub fn to_state_space(&self) -> Result<StateSpace, LtiError> {
        match &self.system {
            LtiSystem::StateSpace(ss) => Ok(ss.clone()),
            LtiSystem::TransferFunction(tf) => tf.to_state_space(),
        }
    }

    /// Continuous, or discrete with the `sample_time` of the file.
    pub fn timebase(&self) -> Timebase {
        match &self.system {
            LtiSystem::StateSpace(ss) => ss.timebase(),
            LtiSystem::TransferFunction(tf) => tf.timebase(),
        }
    }

    /// `model.name` if given, otherwise the file name without directory and extension.
    pub fn display_name(&self) -> String {
        self.info.display_name(&self.file)
    }
}

/// Reads and validates the LTI model file at `path`.
///
/// Matrix files named in the model are resolved relative to the directory of `path`.
/// All problems found are returned together in one [`ModelError`].
pub fn load_lti_model(path: &Path) -> Result<LtiModel, ModelError> {
    let (name, source) = read_model_file(
        path,
        "give the path of a TOML model file, e.g. examples/lti/second_order.toml",
    )?;
    let base_dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    parse_lti_model(&source, &name, base_dir)
}

/// Reads a model file's text, returning `(name for messages, text)`; an unreadable
/// file is a [`ModelError`] whose help names an example of the kind expected.
pub(crate) fn read_model_file(path: &Path, hint: &str) -> Result<(String, String), ModelError> {
    let name = path.display().to_string();
    let source = crate::input::read_text(path).map_err(|e| {
        let help = e.help().unwrap_or_else(|| hint.to_string());
        ModelError::new(
            &name,
            None,
            vec![
                Issue::new(IssueKind::Io, format!("cannot read model file {name}: {e}")).help(help),
            ],
        )
    })?;
    Ok((name, source))
}

/// Parses and validates LTI model text. `name` labels errors (usually the file path);
/// matrix files are resolved relative to `base_dir`.
///
/// ```
/// use ambkit_model::{parse_lti_model, LtiSystem};
/// let text = "[transfer_function]\nnumerator = [1.0, 200.0]\ndenominator = [1.0, 30.0, 200.0]\n";
/// let model = parse_lti_model(text, "g.toml", std::path::Path::new("."))?;
/// assert!(matches!(model.system, LtiSystem::TransferFunction(_)));
/// # Ok::<(), ambkit_model::ModelError>(())
/// ```
pub fn parse_lti_model(source: &str, name: &str, base_dir: &Path) -> Result<LtiModel, ModelError> {
    let root = parse_document(source, name)?;
    let mut cx = Context::new(source);
    let top = Table::root(&mut cx, &root, TOP_LEVEL_KEYS);
    let (info, role) = match read_lti_info(&mut cx, &top) {
        Some((info, role)) => (Some(info), role),
        None => (None, ModelRole::default()),
    };
    let system = match (top.get("transfer_function"), top.get("state_space")) {
        (Some(tf), Some(_)) => {
            // Still read the transfer function so its own problems are reported.
            let _ = read_transfer_function(&mut cx, &top, tf);
            let span = top.key_span("state_space").unwrap_or(0..0);
            cx.push(
                Issue::new(
                    IssueKind::Conflict,
                    "the model defines both [transfer_function] and [state_space]; a model file holds exactly one system",
                )
                .at(span, "second system")
                .key("state_space")
                .help("keep one of the two tables; split the systems into two model files"),
            );
            None
        }
        (Some(tf), None) => {
            read_transfer_function(&mut cx, &top, tf).map(LtiSystem::TransferFunction)
        }
        (None, Some(ss)) => {
            read_state_space(&mut cx, &top, ss, base_dir).map(LtiSystem::StateSpace)
        }
        (None, None) => {
            cx.push(Issue::new(IssueKind::MissingKey, "the model defines no system: add a [transfer_function] or a [state_space] table").help(
                "e.g.\n[transfer_function]\nnumerator = [1.0, 200.0]\ndenominator = [1.0, 30.0, 200.0]",
            ));
            None
        }
    };
    let model = match (info, system) {
        (Some(info), Some(system)) => Some(LtiModel {
            file: name.to_string(),
            info,
            role,
            system,
        }),
        _ => None,
    };
    cx.finish(name, model)
}

/// The result of reading one optional key.
enum Read<T> {
    /// The key is not there (or is an empty inline matrix `[]`).
    Absent,
    /// The key is there but its value was rejected (an issue was recorded).
    Invalid,
    /// The value, with the span of the TOML value.
    Value(T, Range<usize>),
}

impl<T> Read<T> {
    fn is_invalid(&self) -> bool {
        matches!(self, Read::Invalid)
    }
}

/// Reads the optional `[model]` table (name, description), shared by every model kind.
pub(crate) fn read_info(cx: &mut Context<'_>, top: &Table<'_, '_>) -> Option<ModelInfo> {
    read_info_keys(cx, top, MODEL_KEYS).map(|(info, _)| info)
}

/// `[model]` of an LTI model file: the metadata and `role` ("system" or "loop").
fn read_lti_info(cx: &mut Context<'_>, top: &Table<'_, '_>) -> Option<(ModelInfo, ModelRole)> {
    let (info, role) = read_info_keys(cx, top, LTI_MODEL_KEYS)?;
    let Some((text, span)) = role else {
        return Some((info, ModelRole::System));
    };
    match text.as_str() {
        "system" => Some((info, ModelRole::System)),
        "loop" => Some((info, ModelRole::Loop)),
        other => {
            cx.push(
                Issue::new(
                    IssueKind::OutOfRange,
                    format!("`model.role` is {other:?}, but it must be \"system\" or \"loop\""),
                )
                .at(span, "unknown role")
                .key("model.role")
                .help("role = \"loop\" declares an open loop L = plant x controller (gain and phase margins apply); \"system\" (the default) anything else"),
            );
            None
        }
    }
}

/// A string value with its source span.
type Spanned = (String, Range<usize>);

/// `[model]` with the valid keys `keys`: the metadata, and the `role` string with
/// its span when given (and allowed).
fn read_info_keys(
    cx: &mut Context<'_>,
    top: &Table<'_, '_>,
    keys: &[&str],
) -> Option<(ModelInfo, Option<Spanned>)> {
    let Some(node) = top.get("model") else {
        return Some((ModelInfo::default(), None));
    };
    let table = Table::open(cx, top, "model", node, keys)?;
    let mut ok = true;
    let mut text = |key: &str| match table.get(key) {
        None => None,
        Some(n) => {
            let s = cx.string(n, &table.key_path(key));
            ok &= s.is_some();
            s
        }
    };
    let info = ModelInfo {
        name: text("name"),
        description: text("description"),
    };
    let role = if keys.contains(&"role") {
        text("role").zip(table.get("role").map(|n| n.span()))
    } else {
        None
    };
    ok.then_some((info, role))
}

/// `sample_time`: absent means continuous time; otherwise a positive time.
fn read_timebase(cx: &mut Context<'_>, table: &Table<'_, '_>) -> Option<Timebase> {
    let Some(node) = table.get("sample_time") else {
        return Some(Timebase::Continuous);
    };
    let key = table.key_path("sample_time");
    let ts = cx.quantity(node, &key, Dimension::TIME)?;
    if ts > 0.0 {
        Some(Timebase::Discrete { sample_time: ts })
    } else {
        cx.push(
            Issue::new(IssueKind::OutOfRange, format!("`{key}` is {ts} s, but a sample time must be positive"))
                .at(node.span(), "not positive")
                .key(key)
                .help("give the sample interval of the discrete model, e.g. sample_time = \"100 us\", or remove it for continuous time"),
        );
        None
    }
}

fn read_transfer_function(
    cx: &mut Context<'_>,
    top: &Table<'_, '_>,
    node: &Node<'_>,
) -> Option<TransferFunction> {
    let table = Table::open(cx, top, "transfer_function", node, TRANSFER_FUNCTION_KEYS)?;
    let polynomial = |cx: &mut Context<'_>, key: &str, example: &str| -> Option<Vec<f64>> {
        let node = required(cx, &table, key, example)?;
        let path = table.key_path(key);
        let coeffs = cx.number_list(node, &path)?;
        let problem = if coeffs.is_empty() {
            Some("is empty")
        } else if key == "denominator" && coeffs.iter().all(|&c| c == 0.0) {
            Some("is identically zero")
        } else {
            None
        };
        if let Some(problem) = problem {
            cx.push(
                Issue::new(IssueKind::System, format!("polynomial `{path}` {problem}"))
                    .at(node.span(), "needs a nonzero coefficient")
                    .key(path)
                    .help(format!(
                        "give the coefficients highest power first, e.g. {key} = {example}"
                    )),
            );
            return None;
        }
        Some(coeffs)
    };
    let numerator = polynomial(cx, "numerator", "[1.0, 200.0]");
    let denominator = polynomial(cx, "denominator", "[1.0, 30.0, 200.0]");
    let timebase = read_timebase(cx, &table);
    let (numerator, denominator, timebase) = (numerator?, denominator?, timebase?);
    match TransferFunction::with_timebase(numerator, denominator, timebase) {
        Ok(tf) => Some(tf),
        Err(e) => {
            cx.push(lti_issue(&table, &e));
            None
        }
    }
}

fn read_state_space(
    cx: &mut Context<'_>,
    top: &Table<'_, '_>,
    node: &Node<'_>,
    base_dir: &Path,
) -> Option<StateSpace> {
    let table = Table::open(cx, top, "state_space", node, STATE_SPACE_KEYS)?;
    let a = match required(
        cx,
        &table,
        "a",
        "[[0.0, 1.0], [-200.0, -30.0]] or \"A.npy\"",
    ) {
        Some(node) => read_matrix(cx, &table, "a", node, base_dir),
        None => Read::Invalid,
    };
    let optional_matrix = |cx: &mut Context<'_>, key: &str| match table.get(key) {
        Some(node) => read_matrix(cx, &table, key, node, base_dir),
        None => Read::Absent,
    };
    let b = optional_matrix(cx, "b");
    let c = optional_matrix(cx, "c");
    let d = optional_matrix(cx, "d");
    let names = |cx: &mut Context<'_>, key: &str| match table.get(key) {
        Some(node) => match cx.string_list(node, &table.key_path(key)) {
            Some(list) => Read::Value(list, node.span()),
            None => Read::Invalid,
        },
        None => Read::Absent,
    };
    let inputs = names(cx, "inputs");
    let outputs = names(cx, "outputs");
    let states = names(cx, "states");
    let timebase = read_timebase(cx, &table);

    let (a, a_span) = match a {
        Read::Value(a, span) => (a, span),
        Read::Invalid => return None,
        Read::Absent => {
            let span = table.get("a").map_or_else(|| table.span(), |n| n.span());
            cx.push(
                Issue::new(
                    IssueKind::Shape,
                    format!("`{}` is empty", table.key_path("a")),
                )
                .at(span, "no states")
                .key(table.key_path("a"))
                .help("A needs at least one state, e.g. a = [[-1.0]]"),
            );
            return None;
        }
    };
    if [&b, &c, &d].iter().any(|m| m.is_invalid()) {
        return None;
    }
    let timebase = timebase?;

    let n = a.nrows();
    if a.ncols() != n {
        cx.push(shape_issue(
            &table,
            "a",
            a_span,
            format!(
                "`{}` is {}x{}, but A must be square",
                table.key_path("a"),
                a.nrows(),
                a.ncols()
            ),
            "A is n x n, one row and one column per state",
        ));
        return None;
    }
    let mut shapes_ok = true;
    let b = match b {
        Read::Value(b, span) => {
            if b.nrows() != n {
                cx.push(shape_issue(
                    &table,
                    "b",
                    span,
                    format!(
                        "`{}` has {} rows, expected {n} (one per state; A is {n}x{n})",
                        table.key_path("b"),
                        b.nrows()
                    ),
                    "B is n x m: one row per state, one column per input",
                ));
                shapes_ok = false;
            }
            b
        }
        _ => Mat::zeros(n, 0),
    };
    let c = match c {
        Read::Value(c, span) => {
            if c.ncols() != n {
                cx.push(shape_issue(
                    &table,
                    "c",
                    span,
                    format!(
                        "`{}` has {} columns, expected {n} (one per state; A is {n}x{n})",
                        table.key_path("c"),
                        c.ncols()
                    ),
                    "C is p x n: one row per output, one column per state",
                ));
                shapes_ok = false;
            }
            c
        }
        _ => Mat::zeros(0, n),
    };
    let (m, p) = (b.ncols(), c.nrows());
    let d = match d {
        Read::Value(d, span) => {
            if d.nrows() != p || d.ncols() != m {
                cx.push(shape_issue(
                    &table,
                    "d",
                    span,
                    format!(
                        "`{}` is {}x{}, expected {p}x{m} (outputs of C x inputs of B)",
                        table.key_path("d"),
                        d.nrows(),
                        d.ncols()
                    ),
                    "D is p x m; leave it out for zeros. Without b there are no inputs, without c no outputs",
                ));
                shapes_ok = false;
            }
            d
        }
        _ => Mat::zeros(p, m),
    };
    let mut check_names = |cx: &mut Context<'_>,
                           key: &str,
                           list: Read<Vec<String>>,
                           want: usize,
                           what: &str,
                           from: &str| match list {
        Read::Value(list, span) => {
            if list.len() != want {
                cx.push(shape_issue(
                    &table,
                    key,
                    span,
                    format!(
                        "`{}` has {} names, but the system has {want} {what}s",
                        table.key_path(key),
                        list.len()
                    ),
                    &format!("give one name per {what} ({from})"),
                ));
                shapes_ok = false;
            }
            Some(list)
        }
        _ => None,
    };
    let default = SignalNames::numbered(m, p, n);
    let inputs =
        check_names(cx, "inputs", inputs, m, "input", "columns of b").unwrap_or(default.inputs);
    let outputs =
        check_names(cx, "outputs", outputs, p, "output", "rows of c").unwrap_or(default.outputs);
    let states =
        check_names(cx, "states", states, n, "state", "rows of a").unwrap_or(default.states);
    if !shapes_ok {
        return None;
    }
    match StateSpace::with_names(
        a,
        b,
        c,
        d,
        SignalNames {
            inputs,
            outputs,
            states,
        },
        timebase,
    ) {
        Ok(ss) => Some(ss),
        Err(e) => {
            cx.push(lti_issue(&table, &e));
            None
        }
    }
}

fn shape_issue(
    table: &Table<'_, '_>,
    key: &str,
    span: Range<usize>,
    message: String,
    help: &str,
) -> Issue {
    Issue::new(IssueKind::Shape, message)
        .at(span, "wrong size")
        .key(table.key_path(key))
        .help(help.to_string())
}

/// Reads a matrix: inline rows, or a path to a `.npy` / `.csv` file.
fn read_matrix(
    cx: &mut Context<'_>,
    table: &Table<'_, '_>,
    key: &str,
    node: &Node<'_>,
    base_dir: &Path,
) -> Read<Mat<f64>> {
    let path = table.key_path(key);
    let span = node.span();
    let row_help = "write rows of numbers, e.g. a row [[1.0, 2.0]] or a column [[1.0], [2.0]], or a path to a .npy or .csv file";
    match node.get_ref() {
        toml::de::DeValue::String(file) => {
            let full = base_dir.join(file.as_ref());
            match read_matrix_file(&full) {
                Ok(data) => {
                    let m = data.matrix;
                    let m = if data.one_dimensional && key == "c" {
                        m.transpose().to_owned()
                    } else {
                        m
                    };
                    Read::Value(m, span)
                }
                Err(e) => {
                    cx.push(
                        Issue::new(IssueKind::MatrixFile, format!("`{path}`: matrix file {file:?}: {e}"))
                            .at(span, "cannot use this matrix file")
                            .key(path)
                            .help(format!(
                                "matrix files are .npy (float64) or .csv, with paths relative to the model file's directory ({})",
                                base_dir.display()
                            )),
                    );
                    Read::Invalid
                }
            }
        }
        toml::de::DeValue::Array(rows) => {
            if rows.is_empty() {
                return Read::Absent;
            }
            let mut values: Vec<Vec<f64>> = Vec::with_capacity(rows.len());
            let mut ok = true;
            for (i, row) in rows.iter().enumerate() {
                let toml::de::DeValue::Array(_) = row.get_ref() else {
                    cx.push(
                        Issue::new(
                            IssueKind::WrongType,
                            format!(
                                "`{path}` must be an array of rows, but entry {i} is {}",
                                type_name(row.get_ref())
                            ),
                        )
                        .at(row.span(), "expected a row like [1.0, 2.0]")
                        .key(path.clone())
                        .help(row_help),
                    );
                    return Read::Invalid;
                };
                match cx.number_list(row, &format!("{path}[{i}]")) {
                    Some(r) => values.push(r),
                    None => {
                        ok = false;
                        values.push(Vec::new());
                    }
                }
            }
            if !ok {
                return Read::Invalid;
            }
            let ncols = values[0].len();
            for (i, r) in values.iter().enumerate().skip(1) {
                if r.len() != ncols {
                    cx.push(
                        Issue::new(
                            IssueKind::Shape,
                            format!(
                                "row {i} of `{path}` has {} entries, but row 0 has {ncols}",
                                r.len()
                            ),
                        )
                        .at(rows[i].span(), "ragged row")
                        .key(path.clone())
                        .help("every row of a matrix has the same number of entries"),
                    );
                    return Read::Invalid;
                }
            }
            Read::Value(Mat::from_fn(values.len(), ncols, |i, j| values[i][j]), span)
        }
        other => {
            cx.push(
                Issue::new(
                    IssueKind::WrongType,
                    format!("`{path}` must be a matrix, found {}", type_name(other)),
                )
                .at(span, "expected a matrix")
                .key(path)
                .help(row_help),
            );
            Read::Invalid
        }
    }
}

/// Turns an `ambkit_lti` error into an issue at the key it is about.
fn lti_issue(table: &Table<'_, '_>, e: &LtiError) -> Issue {
    let key = match e {
        LtiError::Dimension { name, .. } | LtiError::NonFinite { name, .. } => {
            Some(name.to_ascii_lowercase())
        }
        LtiError::EmptyPolynomial { name } => Some((*name).to_string()),
        LtiError::OutOfRange {
            name: "sample time",
            ..
        } => Some("sample_time".to_string()),
        _ => None,
    };
    let span = key
        .as_deref()
        .and_then(|k| table.get(k))
        .map_or_else(|| table.span(), |n| n.span());
    let issue =
        Issue::new(IssueKind::System, format!("[{}]: {e}", table.path())).at(span, "rejected here");
    match key {
        Some(k) => issue.key(table.key_path(&k)),
        None => issue.key(table.path().to_string()),
    }
}
