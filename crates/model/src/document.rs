//! The first stage of loading: a spanned TOML tree and readers that check keys,
//! types, units and finiteness, collecting every problem instead of stopping at the
//! first.
//!
//! Schemas are written as plain functions over [`Table`]: open a table with its list
//! of valid keys (unknown keys become errors with a "did you mean" hint), then read
//! each key with [`Context`] helpers that record a located issue and return `None`
//! on failure. Validation across keys (matrix shapes, exclusive tables) happens after
//! reading, still with spans.

use std::ops::Range;

use serde_spanned::Spanned;
use toml::de::{DeTable, DeValue};

use crate::error::{Issue, IssueKind, ModelError, line_starts};
use crate::suggest;
use crate::units::{Dimension, UnitError, parse_quantity};

/// A TOML value with its byte span.
pub(crate) type Node<'i> = Spanned<DeValue<'i>>;

/// Parses `source` into a spanned TOML tree, or every syntax error found.
pub(crate) fn parse_document<'i>(
    source: &'i str,
    name: &str,
) -> Result<Spanned<DeTable<'i>>, ModelError> {
    let (root, errors) = DeTable::parse_recoverable(source);
    if errors.is_empty() {
        return Ok(root);
    }
    let starts = line_starts(source);
    let issues = errors
        .iter()
        .map(|e| {
            let issue = Issue::new(IssueKind::Syntax, format!("invalid TOML: {}", e.message()))
                .help("see https://toml.io for the syntax; quantities with units are quoted strings, e.g. gap = \"0.5 mm\"");
            match e.span() {
                Some(span) => issue.at(span, "here").locate_in(source, &starts),
                None => issue,
            }
        })
        .collect();
    Err(ModelError::new(name, Some(source), issues))
}

/// Collects issues while a schema reads a document.
pub(crate) struct Context<'s> {
    source: &'s str,
    issues: Vec<Issue>,
    /// Line starts of `source`, built at the first issue.
    starts: Option<Vec<usize>>,
}

impl<'s> Context<'s> {
    /// A context for the model file text `source`.
    pub(crate) fn new(source: &'s str) -> Self {
        Self {
            source,
            issues: Vec::new(),
            starts: None,
        }
    }

    /// Records an issue (its line and column are computed here).
    pub(crate) fn push(&mut self, issue: Issue) {
        let source = self.source;
        let starts = self.starts.get_or_insert_with(|| line_starts(source));
        self.issues.push(issue.locate_in(source, starts));
    }

    /// `Ok(value)` if no issue was recorded, else all issues sorted by position.
    pub(crate) fn finish<T>(mut self, name: &str, value: Option<T>) -> Result<T, ModelError> {
        match value {
            Some(v) if self.issues.is_empty() => Ok(v),
            _ => {
                self.issues.sort_by_key(|i| i.span().map_or(0, |s| s.start));
                Err(ModelError::new(name, Some(self.source), self.issues))
            }
        }
    }

    /// A finite number (TOML integer or float). Strings get a hint about units.
    pub(crate) fn number(&mut self, node: &Node<'_>, key: &str) -> Option<f64> {
        match node.get_ref() {
            DeValue::Integer(i) => match i64::from_str_radix(i.as_str(), i.radix()) {
                Ok(v) => Some(v as f64),
                Err(_) => match u64::from_str_radix(i.as_str(), i.radix()) {
                    Ok(v) => Some(v as f64),
                    Err(_) => {
                        self.push(
                            Issue::new(
                                IssueKind::OutOfRange,
                                format!("`{key}`: integer {i} does not fit in 64 bits"),
                            )
                            .at(node.span(), "too large")
                            .key(key)
                            .help("write it as a float, e.g. 1e30"),
                        );
                        None
                    }
                },
            },
            DeValue::Float(f) => {
                let text = f.as_str();
                let value = text
                    .replace('_', "")
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite());
                if value.is_none() {
                    self.push(
                        Issue::new(
                            IssueKind::NonFinite,
                            format!("`{key}` is {text}, but model files need finite numbers"),
                        )
                        .at(node.span(), "not a finite number")
                        .key(key)
                        .help("replace nan/inf with a finite value"),
                    );
                }
                value
            }
            other => {
                self.push(
                    Issue::new(
                        IssueKind::WrongType,
                        format!("`{key}` must be a number, found {}", type_name(other)),
                    )
                    .at(node.span(), "expected a number")
                    .key(key)
                    .help("write a plain number such as 1.0 or 200 (no quotes)"),
                );
                None
            }
        }
    }

    /// A quantity of dimension `dim`: a bare number (SI) or a string with a unit.
    pub(crate) fn quantity(&mut self, node: &Node<'_>, key: &str, dim: Dimension) -> Option<f64> {
        match node.get_ref() {
            DeValue::String(text) => match parse_quantity(text, dim) {
                Ok(v) => Some(v),
                Err(e) => {
                    let label = match &e {
                        UnitError::WrongDimension { found, .. } => {
                            format!("this is {}", found.describe())
                        }
                        UnitError::UnknownUnit { .. } => "unknown unit".to_string(),
                        _ => "not a quantity".to_string(),
                    };
                    let short = key.rsplit('.').next().unwrap_or(key);
                    let help = match dim.examples().first() {
                        Some(ex) if dim == Dimension::DIMENSIONLESS => {
                            format!("write e.g. {short} = {ex}: a plain number, or a percentage")
                        }
                        None => format!(
                            "`{short}` takes {}; a bare number is read in {}",
                            dim.describe(),
                            dim.si_unit()
                        ),
                        Some(ex) => format!(
                            "write e.g. {short} = {ex}; a bare number is read in {}",
                            dim.si_unit()
                        ),
                    };
                    self.push(
                        Issue::new(IssueKind::Unit, format!("`{key}`: {e}"))
                            .at(node.span(), label)
                            .key(key)
                            .help(help),
                    );
                    None
                }
            },
            DeValue::Integer(_) | DeValue::Float(_) => self.number(node, key),
            other => {
                self.push(
                    Issue::new(
                        IssueKind::WrongType,
                        format!(
                            "`{key}` must be {}, found {}",
                            dim.describe(),
                            type_name(other)
                        ),
                    )
                    .at(node.span(), "expected a quantity")
                    .key(key)
                    .help(format!(
                        "write an SI number or a quoted string with a unit, e.g. {}",
                        dim.examples().join(" or ")
                    )),
                );
                None
            }
        }
    }

    /// A string.
    pub(crate) fn string(&mut self, node: &Node<'_>, key: &str) -> Option<String> {
        match node.get_ref() {
            DeValue::String(s) => Some(s.to_string()),
            other => {
                self.push(
                    Issue::new(
                        IssueKind::WrongType,
                        format!("`{key}` must be a string, found {}", type_name(other)),
                    )
                    .at(node.span(), "expected a string")
                    .key(key)
                    .help("quote the text, e.g. \"rotor\""),
                );
                None
            }
        }
    }

    /// The items of an array, or an issue if `node` is not an array.
    pub(crate) fn array<'a, 'i>(
        &mut self,
        node: &'a Node<'i>,
        key: &str,
        example: &str,
    ) -> Option<&'a [Node<'i>]> {
        match node.get_ref() {
            DeValue::Array(items) => Some(items),
            other => {
                self.push(
                    Issue::new(
                        IssueKind::WrongType,
                        format!("`{key}` must be an array, found {}", type_name(other)),
                    )
                    .at(node.span(), "expected an array")
                    .key(key)
                    .help(format!("write e.g. {key} = {example}")),
                );
                None
            }
        }
    }

    /// A list of strings; every bad item is reported.
    pub(crate) fn string_list(&mut self, node: &Node<'_>, key: &str) -> Option<Vec<String>> {
        let items = self.array(node, key, "[\"u\", \"v\"]")?;
        let mut out = Vec::with_capacity(items.len());
        let mut ok = true;
        for (i, item) in items.iter().enumerate() {
            match self.string(item, &format!("{key}[{i}]")) {
                Some(s) => out.push(s),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// A list of finite numbers; every bad item is reported.
    pub(crate) fn number_list(&mut self, node: &Node<'_>, key: &str) -> Option<Vec<f64>> {
        let items = self.array(node, key, "[1.0, 30.0, 200.0]")?;
        let mut out = Vec::with_capacity(items.len());
        let mut ok = true;
        for (i, item) in items.iter().enumerate() {
            match self.number(item, &format!("{key}[{i}]")) {
                Some(v) => out.push(v),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }
}

/// What a TOML value is, for messages.
pub(crate) fn type_name(v: &DeValue<'_>) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date-time",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

/// A TOML table whose keys were checked against a schema.
pub(crate) struct Table<'a, 'i> {
    path: String,
    table: &'a DeTable<'i>,
    span: Range<usize>,
}

impl<'a, 'i> Table<'a, 'i> {
    /// The document root; `allowed` lists the valid top-level keys.
    pub(crate) fn root(
        cx: &mut Context<'_>,
        root: &'a Spanned<DeTable<'i>>,
        allowed: &[&str],
    ) -> Self {
        let table = Self {
            path: String::new(),
            table: root.get_ref(),
            span: root.span(),
        };
        table.check_keys(cx, allowed);
        table
    }

    /// The sub-table at `key` of `parent`; `None` (with an issue) if it is not a table.
    pub(crate) fn open(
        cx: &mut Context<'_>,
        parent: &Self,
        key: &str,
        node: &'a Node<'i>,
        allowed: &[&str],
    ) -> Option<Self> {
        let path = parent.key_path(key);
        match node.get_ref() {
            DeValue::Table(table) => {
                let table = Self {
                    path,
                    table,
                    span: node.span(),
                };
                table.check_keys(cx, allowed);
                Some(table)
            }
            other => {
                cx.push(
                    Issue::new(
                        IssueKind::WrongType,
                        format!("`{path}` must be a table, found {}", type_name(other)),
                    )
                    .at(node.span(), "expected a table")
                    .key(path.clone())
                    .help(format!(
                        "write it as a table header [{path}] followed by its keys"
                    )),
                );
                None
            }
        }
    }

    /// Dotted path of a key in this table.
    pub(crate) fn key_path(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    /// Dotted path of this table (empty for the root).
    pub(crate) fn path(&self) -> &str {
        &self.path
    }

    /// Span of the table (its header for `[table]`s).
    pub(crate) fn span(&self) -> Range<usize> {
        self.span.clone()
    }

    /// The value of `key`, if present.
    pub(crate) fn get(&self, key: &str) -> Option<&'a Node<'i>> {
        self.table.get(key)
    }

    /// The span of the key itself (not its value), if present.
    pub(crate) fn key_span(&self, key: &str) -> Option<Range<usize>> {
        self.table.get_key_value(key).map(|(k, _)| k.span())
    }

    /// Reports keys not in `allowed`, with a "did you mean" hint.
    fn check_keys(&self, cx: &mut Context<'_>, allowed: &[&str]) {
        for (key, _) in self.table.iter() {
            let name: &str = key.get_ref();
            if allowed.contains(&name) {
                continue;
            }
            let place = if self.path.is_empty() {
                "at the top level".to_string()
            } else {
                format!("in [{}]", self.path)
            };
            let valid = allowed.join(", ");
            let help = match suggest::closest(name, allowed) {
                Some(s) => format!("did you mean `{s}`? valid keys {place}: {valid}"),
                None => format!("valid keys {place}: {valid}"),
            };
            cx.push(
                Issue::new(
                    IssueKind::UnknownKey,
                    format!("unknown key `{name}` {place}"),
                )
                .at(key.span(), "unknown key")
                .key(self.key_path(name))
                .help(help),
            );
        }
    }
}

/// A `MissingKey` issue at `t`'s header for `key`, with an example value.
pub(crate) fn missing(t: &Table<'_, '_>, key: &str, example: &str) -> Issue {
    Issue::new(
        IssueKind::MissingKey,
        format!("`{}` is required", t.key_path(key)),
    )
    .at(t.span(), format!("no `{key}`"))
    .key(t.key_path(key))
    .help(format!("write e.g. {key} = {example}"))
}

/// An `OutOfRange` issue at `node` for the key `path`; `valid` states the range.
pub(crate) fn out_of_range(node: &Node<'_>, path: &str, valid: &str) -> Issue {
    Issue::new(
        IssueKind::OutOfRange,
        format!("`{path}` is out of range: {valid}"),
    )
    .at(node.span(), "out of range")
    .key(path.to_string())
    .help(valid.to_string())
}

/// The required top-level table `key` of `top`, checked against `allowed`; when it is
/// absent, a `MissingKey` issue with `message` and `help` (the model defines nothing).
pub(crate) fn required_table<'a, 'i>(
    cx: &mut Context<'_>,
    top: &Table<'a, 'i>,
    key: &str,
    allowed: &[&str],
    message: &str,
    help: &str,
) -> Option<Table<'a, 'i>> {
    match top.get(key) {
        Some(node) => Table::open(cx, top, key, node, allowed),
        None => {
            cx.push(Issue::new(IssueKind::MissingKey, message).help(help));
            None
        }
    }
}

/// A required key: its node, or a `MissingKey` issue at the table header.
pub(crate) fn required<'a, 'i>(
    cx: &mut Context<'_>,
    table: &Table<'a, 'i>,
    key: &str,
    example: &str,
) -> Option<&'a Node<'i>> {
    let node = table.get(key);
    if node.is_none() {
        cx.push(
            Issue::new(
                IssueKind::MissingKey,
                format!("missing key `{key}` in [{}]", table.path()),
            )
            .at(table.span(), format!("[{}] needs `{key}`", table.path()))
            .key(table.key_path(key))
            .help(format!("add e.g. {key} = {example}")),
        );
    }
    node
}

/// The items of an array of tables `[[actuator.<key>]]`.
pub(crate) fn table_items<'a, 'i>(
    cx: &mut Context<'_>,
    table: &Table<'a, 'i>,
    key: &str,
) -> Vec<(String, &'a Node<'i>)> {
    let Some(node) = table.get(key) else {
        return Vec::new();
    };
    let path = table.key_path(key);
    match node.get_ref() {
        DeValue::Array(items) => items
            .iter()
            .enumerate()
            .map(|(i, n)| (format!("{key}[{i}]"), n))
            .collect(),
        other => {
            cx.push(
                Issue::new(
                    IssueKind::WrongType,
                    format!(
                        "`{path}` must be an array of tables, found {}",
                        type_name(other)
                    ),
                )
                .at(node.span(), "expected [[...]] tables")
                .key(path.clone())
                .help(format!("write each element as a [[{path}]] table")),
            );
            Vec::new()
        }
    }
}

/// Reads every `[[<key>]]` table of `table` (checked against `allowed`) with `read`;
/// `None` if any item failed (each failure has recorded its issues).
pub(crate) fn read_table_items<T>(
    cx: &mut Context<'_>,
    table: &Table<'_, '_>,
    key: &str,
    allowed: &[&str],
    mut read: impl FnMut(&mut Context<'_>, &Table<'_, '_>) -> Option<T>,
) -> Option<Vec<T>> {
    let mut out = Vec::new();
    let mut ok = true;
    for (item_key, node) in table_items(cx, table, key) {
        match Table::open(cx, table, &item_key, node, allowed).and_then(|t| read(cx, &t)) {
            Some(v) => out.push(v),
            None => ok = false,
        }
    }
    ok.then_some(out)
}
