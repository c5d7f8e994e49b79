//! Structural and textual mutations of a TOML model file and of its side files.
//!
//! A mutation is data (it can be printed, dropped while shrinking, and replayed):
//! structural ones address a node of the parsed document by its path and are applied
//! leniently (a path that no longer exists is skipped), textual ones address the
//! serialized text by a fraction of its length.

use std::fmt;

use rand::Rng;
use rand_xoshiro::Xoshiro256PlusPlus;
use toml::{Table, Value};

use crate::document::{self, HUGE_MARK};
use crate::npy;
use crate::values::{BAD_UNITS, Profile, SPECIAL_NUMBERS};

/// One step of a path into a TOML document.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Seg {
    /// A table key.
    Key(String),
    /// An array index.
    Index(usize),
}

/// A path into a TOML document.
pub type NodePath = Vec<Seg>;

/// Renders a path as `a.b[2].c`.
pub fn path_text(path: &[Seg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Seg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// A value to put in the document: a TOML value, or an integer literal too large for
/// `i64` (written into the text after serialization).
#[derive(Debug, Clone, PartialEq)]
pub enum NewValue {
    /// A TOML value.
    Toml(Value),
    /// An integer literal beyond `i64`.
    HugeInt(String),
}

impl fmt::Display for NewValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NewValue::Toml(v) => {
                let s = v.to_string();
                if s.len() > 60 {
                    let head: String = s.chars().take(40).collect();
                    write!(f, "{head}... ({} chars)", s.len())
                } else {
                    f.write_str(&s)
                }
            }
            NewValue::HugeInt(s) => f.write_str(s),
        }
    }
}

/// Format of an externalized matrix file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MatrixFormat {
    /// Comma-separated text.
    Csv,
    /// NumPy `.npy`, float64.
    Npy,
}

/// A corruption of a side file.
#[derive(Debug, Clone, PartialEq)]
pub enum Corruption {
    /// Cut at this fraction of the length.
    Truncate(f64),
    /// XOR the byte at this fraction with a value.
    FlipByte(f64, u8),
    /// Replace the first `from` with `to` (e.g. an `.npy` shape or dtype, a CSV
    /// separator).
    Replace(String, String),
    /// Append bytes.
    Append(Vec<u8>),
    /// Put a line first.
    Prepend(String),
}

impl Corruption {
    fn apply(&self, bytes: &mut Vec<u8>) {
        match self {
            Corruption::Truncate(f) => {
                let at = frac_index(*f, bytes.len());
                bytes.truncate(at);
            }
            Corruption::FlipByte(f, x) => {
                if !bytes.is_empty() {
                    let at = frac_index(*f, bytes.len() - 1);
                    bytes[at] ^= x;
                }
            }
            Corruption::Replace(from, to) => {
                if let Some(pos) = find(bytes, from.as_bytes()) {
                    bytes.splice(pos..pos + from.len(), to.bytes());
                }
            }
            Corruption::Append(extra) => bytes.extend_from_slice(extra),
            Corruption::Prepend(line) => {
                let mut v = line.clone().into_bytes();
                v.extend_from_slice(bytes);
                *bytes = v;
            }
        }
    }
}

impl fmt::Display for Corruption {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Corruption::Truncate(x) => write!(f, "truncate at {x:.3}"),
            Corruption::FlipByte(x, b) => write!(f, "xor byte at {x:.3} with {b:#04x}"),
            Corruption::Replace(a, b) => write!(f, "replace {a:?} with {b:?}"),
            Corruption::Append(b) => write!(f, "append {} bytes", b.len()),
            Corruption::Prepend(l) => write!(f, "prepend {l:?}"),
        }
    }
}

/// A textual mutation of the serialized model.
#[derive(Debug, Clone, PartialEq)]
pub enum TextOp {
    /// Cut the file at a fraction of its length.
    Truncate(f64),
    /// Delete the line at a fraction of the line count.
    DeleteLine(f64),
    /// Duplicate the line at a fraction (a `key = value` line: a duplicate key).
    DuplicateLine(f64),
    /// Duplicate the n-th `key = value` line (at a fraction of their count).
    DuplicateKey(f64),
    /// Insert a line.
    InsertLine(f64, String),
    /// XOR one byte.
    FlipByte(f64, u8),
    /// Insert raw bytes.
    InsertBytes(f64, Vec<u8>),
    /// Replace the whole file by these bytes (random bytes, or empty).
    ReplaceAll(Vec<u8>),
    /// Append a deeply nested array or inline table.
    DeepNest(usize, bool),
}

impl fmt::Display for TextOp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TextOp::Truncate(x) => write!(f, "text: truncate at {x:.3}"),
            TextOp::DeleteLine(x) => write!(f, "text: delete line at {x:.3}"),
            TextOp::DuplicateLine(x) => write!(f, "text: duplicate line at {x:.3}"),
            TextOp::DuplicateKey(x) => write!(f, "text: duplicate key line at {x:.3}"),
            TextOp::InsertLine(x, l) => write!(f, "text: insert line {l:?} at {x:.3}"),
            TextOp::FlipByte(x, b) => write!(f, "text: xor byte at {x:.3} with {b:#04x}"),
            TextOp::InsertBytes(x, b) => write!(f, "text: insert {} bytes at {x:.3}", b.len()),
            TextOp::ReplaceAll(b) => write!(f, "text: replace file by {} random bytes", b.len()),
            TextOp::DeepNest(d, t) => write!(
                f,
                "text: append {} nested {d} deep",
                if *t { "inline tables" } else { "arrays" }
            ),
        }
    }
}

/// One mutation of a model (and its side files).
#[derive(Debug, Clone, PartialEq)]
pub enum Mutation {
    /// Replace the node at a path.
    Set(NodePath, NewValue),
    /// Delete the node at a path.
    Delete(NodePath),
    /// Insert a copy of an array element after it.
    DuplicateElement(NodePath),
    /// Repeat the elements of an array until it has this many.
    Repeat(NodePath, usize),
    /// Empty a table or an array.
    Empty(NodePath),
    /// Add a key to a table.
    AddKey(NodePath, String, Value),
    /// Rename a table key.
    RenameKey(NodePath, String),
    /// Move a numeric array into a side file and reference it by name.
    Externalize {
        /// The array.
        path: NodePath,
        /// The side file's name.
        file: String,
        /// Its format.
        format: MatrixFormat,
        /// A corruption of the file.
        corrupt: Option<Corruption>,
    },
    /// Corrupt an existing side file (e.g. `A.npy`).
    CorruptSide(String, Corruption),
    /// Give a design spec an amplifier catalog file with these contents.
    CatalogFile(String),
    /// A textual mutation (applied after every structural one).
    Text(TextOp),
}

impl fmt::Display for Mutation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Mutation::Set(p, v) => write!(f, "set {} = {v}", path_text(p)),
            Mutation::Delete(p) => write!(f, "delete {}", path_text(p)),
            Mutation::DuplicateElement(p) => write!(f, "duplicate {}", path_text(p)),
            Mutation::Repeat(p, n) => write!(f, "repeat {} to {n} elements", path_text(p)),
            Mutation::Empty(p) => write!(f, "empty {}", path_text(p)),
            Mutation::AddKey(p, k, v) => write!(f, "add {}.{k} = {v}", path_text(p)),
            Mutation::RenameKey(p, k) => write!(f, "rename {} to {k}", path_text(p)),
            Mutation::Externalize {
                path,
                file,
                corrupt,
                ..
            } => {
                write!(f, "move {} to {file}", path_text(path))?;
                if let Some(c) = corrupt {
                    write!(f, " ({c})")?;
                }
                Ok(())
            }
            Mutation::CorruptSide(file, c) => write!(f, "corrupt {file}: {c}"),
            Mutation::CatalogFile(rows) => {
                write!(f, "catalog file amps.csv ({} lines)", rows.lines().count())
            }
            Mutation::Text(t) => t.fmt(f),
        }
    }
}

impl Mutation {
    /// The value this mutation writes, if it sets one (for the exclusion list).
    pub fn new_value(&self) -> Option<&NewValue> {
        match self {
            Mutation::Set(_, v) => Some(v),
            _ => None,
        }
    }

    /// The path it addresses, if structural.
    pub fn path(&self) -> Option<&NodePath> {
        match self {
            Mutation::Set(p, _)
            | Mutation::Delete(p)
            | Mutation::DuplicateElement(p)
            | Mutation::Repeat(p, _)
            | Mutation::Empty(p)
            | Mutation::AddKey(p, _, _)
            | Mutation::RenameKey(p, _) => Some(p),
            Mutation::Externalize { path, .. } => Some(path),
            _ => None,
        }
    }
}

fn frac_index(f: f64, len: usize) -> usize {
    ((f.clamp(0.0, 1.0) * len as f64) as usize).min(len)
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    if needle.is_empty() || needle.len() > hay.len() {
        return None;
    }
    hay.windows(needle.len()).position(|w| w == needle)
}

fn get_mut<'a>(root: &'a mut Value, path: &[Seg]) -> Option<&'a mut Value> {
    let mut node = root;
    for seg in path {
        node = match (seg, node) {
            (Seg::Key(k), Value::Table(t)) => t.get_mut(k)?,
            (Seg::Index(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(node)
}

/// Every node of a document with its path (tables, arrays and scalars; the root
/// excluded).
pub fn nodes(root: &Table) -> Vec<(NodePath, Value)> {
    fn walk(v: &Value, path: &mut NodePath, out: &mut Vec<(NodePath, Value)>) {
        match v {
            Value::Table(t) => {
                for (k, child) in t {
                    path.push(Seg::Key(k.clone()));
                    out.push((path.clone(), child.clone()));
                    walk(child, path, out);
                    path.pop();
                }
            }
            Value::Array(a) => {
                for (i, child) in a.iter().enumerate() {
                    path.push(Seg::Index(i));
                    out.push((path.clone(), child.clone()));
                    walk(child, path, out);
                    path.pop();
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(&Value::Table(root.clone()), &mut Vec::new(), &mut out);
    out
}

fn numeric_matrix(v: &Value) -> Option<Vec<Vec<f64>>> {
    let num = |x: &Value| match x {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    };
    let a = v.as_array()?;
    if a.is_empty() {
        return None;
    }
    if a.iter().all(|x| x.is_array()) {
        a.iter()
            .map(|r| r.as_array().and_then(|r| r.iter().map(num).collect()))
            .collect()
    } else {
        let row: Option<Vec<f64>> = a.iter().map(num).collect();
        row.map(|r| r.into_iter().map(|x| vec![x]).collect())
    }
}

fn csv_text(m: &[Vec<f64>]) -> String {
    let mut s = String::new();
    for row in m {
        let cells: Vec<String> = row.iter().map(|x| format!("{x:?}")).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// Applies `muts` to the example text and side files: the model bytes and every side
/// file (the example's own, possibly corrupted, and new ones).
pub fn apply(
    original: &[u8],
    side_files: &[(String, Vec<u8>)],
    muts: &[Mutation],
) -> (Vec<u8>, Vec<(String, Vec<u8>)>) {
    let mut sides: Vec<(String, Vec<u8>)> = side_files.to_vec();
    let structural = muts
        .iter()
        .any(|m| !matches!(m, Mutation::Text(_) | Mutation::CorruptSide(..)));
    let mut bytes = original.to_vec();
    if structural {
        if let Some(table) = std::str::from_utf8(original)
            .ok()
            .and_then(|t| t.parse::<Table>().ok())
        {
            let mut root = Value::Table(table);
            for m in muts {
                apply_structural(&mut root, m, &mut sides);
            }
            if let Value::Table(t) = root {
                bytes = document::render(&t).into_bytes();
            }
        }
    }
    for m in muts {
        match m {
            Mutation::Text(op) => apply_text(&mut bytes, op),
            Mutation::CorruptSide(name, c) => {
                if let Some((_, b)) = sides.iter_mut().find(|(n, _)| n == name) {
                    c.apply(b);
                }
            }
            _ => {}
        }
    }
    (bytes, sides)
}

fn apply_structural(root: &mut Value, m: &Mutation, sides: &mut Vec<(String, Vec<u8>)>) {
    match m {
        Mutation::Set(path, v) => {
            if let Some(node) = get_mut(root, path) {
                *node = match v {
                    NewValue::Toml(v) => v.clone(),
                    NewValue::HugeInt(s) => Value::String(format!("{HUGE_MARK}{s}@@")),
                };
            }
        }
        Mutation::Delete(path) => {
            let Some((last, parent)) = path.split_last() else {
                return;
            };
            match (get_mut(root, parent), last) {
                (Some(Value::Table(t)), Seg::Key(k)) => {
                    t.remove(k);
                }
                (Some(Value::Array(a)), Seg::Index(i)) if *i < a.len() => {
                    a.remove(*i);
                }
                _ => {}
            }
        }
        Mutation::DuplicateElement(path) => {
            let Some((Seg::Index(i), parent)) = path.split_last() else {
                return;
            };
            if let Some(Value::Array(a)) = get_mut(root, parent) {
                if let Some(e) = a.get(*i).cloned() {
                    a.insert(*i + 1, e);
                }
            }
        }
        Mutation::Repeat(path, n) => {
            if let Some(Value::Array(a)) = get_mut(root, path) {
                let len = a.len();
                if len > 0 {
                    for k in len..*n {
                        let e = a[k % len].clone();
                        a.push(e);
                    }
                }
            }
        }
        Mutation::Empty(path) => match get_mut(root, path) {
            Some(Value::Table(t)) => t.clear(),
            Some(Value::Array(a)) => a.clear(),
            _ => {}
        },
        Mutation::AddKey(path, key, v) => {
            if let Some(Value::Table(t)) = get_mut(root, path) {
                t.insert(key.clone(), v.clone());
            }
        }
        Mutation::RenameKey(path, to) => {
            let Some((Seg::Key(k), parent)) = path.split_last() else {
                return;
            };
            if let Some(Value::Table(t)) = get_mut(root, parent) {
                if let Some(v) = t.remove(k) {
                    t.insert(to.clone(), v);
                }
            }
        }
        Mutation::Externalize {
            path,
            file,
            format,
            corrupt,
        } => {
            if let Some(node) = get_mut(root, path) {
                let Some(m) = numeric_matrix(node) else {
                    return;
                };
                let mut b = match format {
                    MatrixFormat::Csv => csv_text(&m).into_bytes(),
                    MatrixFormat::Npy => npy::encode(&m),
                };
                if let Some(c) = corrupt {
                    c.apply(&mut b);
                }
                *node = Value::String(file.clone());
                sides.retain(|(n, _)| n != file);
                sides.push((file.clone(), b));
            }
        }
        Mutation::CatalogFile(rows) => {
            if let Value::Table(t) = root {
                let mut cat = Table::new();
                cat.insert("file".into(), Value::String("amps.csv".into()));
                t.insert("catalog".into(), Value::Table(cat));
                sides.retain(|(n, _)| n != "amps.csv");
                sides.push(("amps.csv".into(), rows.clone().into_bytes()));
            }
        }
        Mutation::CorruptSide(..) | Mutation::Text(_) => {}
    }
}

fn apply_text(bytes: &mut Vec<u8>, op: &TextOp) {
    let line_starts = |b: &[u8]| -> Vec<usize> {
        let mut v = vec![0];
        v.extend(
            b.iter()
                .enumerate()
                .filter(|(_, c)| **c == b'\n')
                .map(|(i, _)| i + 1)
                .filter(|&i| i < b.len()),
        );
        v
    };
    let line_at = |b: &[u8], start: usize| -> usize {
        b[start..]
            .iter()
            .position(|c| *c == b'\n')
            .map_or(b.len(), |p| start + p + 1)
    };
    match op {
        TextOp::Truncate(f) => {
            let at = frac_index(*f, bytes.len());
            bytes.truncate(at);
        }
        TextOp::DeleteLine(f) | TextOp::DuplicateLine(f) => {
            let starts = line_starts(bytes);
            let k = frac_index(*f, starts.len().saturating_sub(1));
            let Some(&s) = starts.get(k) else { return };
            let e = line_at(bytes, s);
            if matches!(op, TextOp::DeleteLine(_)) {
                bytes.drain(s..e);
            } else {
                let mut line = bytes[s..e].to_vec();
                if line.last() != Some(&b'\n') {
                    line.insert(0, b'\n');
                }
                bytes.splice(e..e, line);
            }
        }
        TextOp::DuplicateKey(f) => {
            let starts: Vec<usize> = line_starts(bytes)
                .into_iter()
                .filter(|&s| {
                    let line = &bytes[s..line_at(bytes, s)];
                    let t = String::from_utf8_lossy(line);
                    let t = t.trim_start();
                    t.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) && t.contains('=')
                })
                .collect();
            if starts.is_empty() {
                return;
            }
            let k = frac_index(*f, starts.len() - 1);
            let s = starts[k];
            let e = line_at(bytes, s);
            let mut line = bytes[s..e].to_vec();
            if line.last() != Some(&b'\n') {
                line.insert(0, b'\n');
            }
            bytes.splice(e..e, line);
        }
        TextOp::InsertLine(f, l) => {
            let starts = line_starts(bytes);
            let k = frac_index(*f, starts.len().saturating_sub(1));
            let s = starts.get(k).copied().unwrap_or(0);
            let mut line = l.clone().into_bytes();
            line.push(b'\n');
            bytes.splice(s..s, line);
        }
        TextOp::FlipByte(f, x) => {
            if !bytes.is_empty() {
                let at = frac_index(*f, bytes.len() - 1);
                bytes[at] ^= x;
            }
        }
        TextOp::InsertBytes(f, b) => {
            let at = frac_index(*f, bytes.len());
            bytes.splice(at..at, b.iter().copied());
        }
        TextOp::ReplaceAll(b) => *bytes = b.clone(),
        TextOp::DeepNest(depth, tables) => {
            let mut s = String::from("\nfuzz_deep = ");
            if *tables {
                for _ in 0..*depth {
                    s.push_str("{a = ");
                }
                s.push('1');
                for _ in 0..*depth {
                    s.push('}');
                }
            } else {
                s.push_str(&"[".repeat(*depth));
                s.push_str(&"]".repeat(*depth));
            }
            s.push('\n');
            bytes.extend_from_slice(s.as_bytes());
        }
    }
}

fn pick<'a, T>(rng: &mut Xoshiro256PlusPlus, items: &'a [T]) -> &'a T {
    &items[rng.random_range(0..items.len())]
}

/// Splits a quantity string "0.5 mm" into its number and unit.
fn split_quantity(s: &str) -> Option<(&str, &str)> {
    let t = s.trim();
    let end = (1..=t.len())
        .rev()
        .filter(|&i| t.is_char_boundary(i))
        .find(|&i| t[..i].trim().parse::<f64>().is_ok())?;
    Some((t[..end].trim(), t[end..].trim()))
}

fn special_float(rng: &mut Xoshiro256PlusPlus, orig: f64) -> f64 {
    *pick(
        rng,
        &[
            0.0,
            -0.0,
            -1.0,
            -orig,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e308,
            -1e308,
            5e-324,
            1e-300,
            orig * 1e6,
            orig * 1e-6,
            orig * (1.0 + 1e-15),
            f64::MAX,
        ],
    )
}

fn special_int(rng: &mut Xoshiro256PlusPlus, profile: Profile) -> NewValue {
    let mut pool: Vec<NewValue> = [0, -1, 1, 2, i64::MAX, i64::MIN, 1 << 31, 1 << 32, 1 << 53]
        .into_iter()
        .map(|i| NewValue::Toml(Value::Integer(i)))
        .collect();
    pool.push(NewValue::HugeInt("99999999999999999999".into()));
    pool.push(NewValue::HugeInt("-18446744073709551616".into()));
    if profile == Profile::Full {
        pool.extend(
            [1000, 100_000, 1_000_000, 1_000_000_000]
                .into_iter()
                .map(|i| NewValue::Toml(Value::Integer(i))),
        );
    }
    pick(rng, &pool).clone()
}

fn swapped(rng: &mut Xoshiro256PlusPlus) -> Value {
    let dt = "1979-05-27T07:32:00Z"
        .parse::<toml::value::Datetime>()
        .map(Value::Datetime)
        .unwrap_or(Value::Boolean(false));
    pick(
        rng,
        &[
            Value::String("abc".into()),
            Value::String(String::new()),
            Value::Integer(1),
            Value::Float(1.5),
            Value::Boolean(true),
            Value::Array(Vec::new()),
            Value::Array(vec![Value::Integer(1), Value::String("a".into())]),
            Value::Table(Table::new()),
            dt,
        ],
    )
    .clone()
}

fn string_value(rng: &mut Xoshiro256PlusPlus, orig: &str) -> Value {
    if let Some((num, unit)) = split_quantity(orig) {
        if rng.random_bool(0.75) {
            let s = match rng.random_range(0..6) {
                0..=2 => format!("{} {unit}", pick(rng, SPECIAL_NUMBERS)),
                3 => format!("{num} {}", pick(rng, BAD_UNITS)),
                4 => format!(
                    "{num} {}",
                    pick(rng, &["s", "Hz", "mm", "T", "kg", "A", "N/m"])
                ),
                _ => format!("-{num} {unit}"),
            };
            return Value::String(s);
        }
    }
    let mut chars: Vec<char> = orig.chars().collect();
    let s = match rng.random_range(0..10) {
        0 => String::new(),
        1 => " ".into(),
        2 => pick(rng, &["nan", "inf", "-inf", "1e308"]).to_string(),
        3 => "x".repeat(rng.random_range(1000..20000)),
        4 => "ünïcødé \u{202e}\u{0}".into(),
        5 => {
            if !chars.is_empty() {
                let i = rng.random_range(0..chars.len());
                chars.remove(i);
            }
            chars.into_iter().collect()
        }
        6 => orig.to_uppercase(),
        7 => pick(
            rng,
            &[
                "/dev/zero",
                "/dev/null",
                ".",
                "..",
                "missing.npy",
                "missing.csv",
                "A.npy",
            ],
        )
        .to_string(),
        8 => format!("{orig}{orig}"),
        _ => format!("{orig} "),
    };
    Value::String(s)
}

fn catalog_rows(rng: &mut Xoshiro256PlusPlus) -> String {
    let mut s = String::new();
    if rng.random_bool(0.4) {
        s.push_str("model,max_current,max_voltage,cost\n");
    }
    let n = rng.random_range(0..6);
    for k in 0..n {
        let cell = |rng: &mut Xoshiro256PlusPlus, typical: f64| -> String {
            if rng.random_bool(0.15) {
                pick(rng, SPECIAL_NUMBERS).to_string()
            } else {
                format!("{}", (typical * (0.2 + 2.0 * rng.random::<f64>())).round())
            }
        };
        let cols = [
            format!("amp{k}"),
            cell(rng, 20.0),
            cell(rng, 200.0),
            cell(rng, 500.0),
        ];
        let take = if rng.random_bool(0.9) {
            4
        } else {
            rng.random_range(0..6).min(4)
        };
        s.push_str(&cols[..take].join(","));
        s.push('\n');
    }
    s
}

fn npy_corruption(rng: &mut Xoshiro256PlusPlus) -> Corruption {
    match rng.random_range(0..9) {
        0 => Corruption::Truncate(rng.random::<f64>()),
        1 => Corruption::FlipByte(rng.random::<f64>() * 0.15, 1 << rng.random_range(0..8)),
        2 => Corruption::Replace(
            "'<f8'".into(),
            pick(
                rng,
                &["'<f4'", "'>f8'", "'|O'", "'<i8'", "'<c16'", "'<U3'", "''"],
            )
            .to_string(),
        ),
        3 => Corruption::Replace(
            "'shape': (".into(),
            pick(
                rng,
                &[
                    "'shape': (100000000, 100000000, ",
                    "'shape': (0, ",
                    "'shape': (-1, ",
                    "'shape': (99999999999999999999, ",
                    "'shape': (2, 2, 2, ",
                    "'shape': (",
                ],
            )
            .to_string(),
        ),
        4 => Corruption::Replace(
            "False".into(),
            pick(rng, &["True", "None", "1", ""]).to_string(),
        ),
        5 => Corruption::Replace(
            "NUMPY\u{1}".into(),
            pick(rng, &["NUMPY\u{9}", "NUMPX\u{1}", "NUMPY\u{3}"]).to_string(),
        ),
        6 => Corruption::Append(vec![0u8; rng.random_range(1..24)]),
        7 => Corruption::FlipByte(0.999, 0xff),
        _ => Corruption::Replace("{".into(), "[".into()),
    }
}

fn csv_corruption(rng: &mut Xoshiro256PlusPlus) -> Corruption {
    match rng.random_range(0..8) {
        0 => Corruption::Truncate(rng.random::<f64>()),
        1 => Corruption::Prepend(pick(rng, &["a,b,c\n", "# c\n", "\n", "\u{feff}"]).to_string()),
        2 => Corruption::Replace(",".into(), pick(rng, &[";", ",,", " ", "\t"]).to_string()),
        3 => Corruption::Replace(
            "\n".into(),
            pick(rng, &[",1\n", "\n1\n", "\r\n", ",nan\n", ",inf\n"]).to_string(),
        ),
        4 => Corruption::Append(pick(rng, &[&b"1,2,3,4,5\n"[..], b"x\n", b"\xff\xfe"]).to_vec()),
        5 => Corruption::Replace(
            "0".into(),
            pick(rng, &["nan", "1e400", "-inf", ""]).to_string(),
        ),
        6 => Corruption::FlipByte(rng.random::<f64>(), 0x80),
        _ => Corruption::Replace("\n".into(), "\n\n#\n".into()),
    }
}

/// Draws one structural or textual mutation for the document `table` (the parsed
/// example); `side_files` are the example's own side files.
pub fn random_mutation(
    rng: &mut Xoshiro256PlusPlus,
    table: &Table,
    side_files: &[(String, Vec<u8>)],
    design: bool,
    profile: Profile,
    serial: usize,
) -> Mutation {
    let roll = rng.random_range(0..100);
    if roll < 12 {
        return Mutation::Text(random_text_op(rng, profile));
    }
    if roll < 15 && !side_files.is_empty() {
        let (name, _) = pick(rng, side_files);
        let c = if name.ends_with(".npy") {
            npy_corruption(rng)
        } else {
            csv_corruption(rng)
        };
        return Mutation::CorruptSide(name.clone(), c);
    }
    if roll < 17 && design {
        return Mutation::CatalogFile(catalog_rows(rng));
    }
    let all = nodes(table);
    if all.is_empty() {
        return Mutation::Text(random_text_op(rng, profile));
    }
    let matrices: Vec<&(NodePath, Value)> = all
        .iter()
        .filter(|(_, v)| numeric_matrix(v).is_some())
        .collect();
    if roll < 22 && !matrices.is_empty() {
        let (path, _) = pick(rng, &matrices);
        let format = if rng.random_bool(0.5) {
            MatrixFormat::Csv
        } else {
            MatrixFormat::Npy
        };
        let file = format!(
            "m{serial}.{}",
            if format == MatrixFormat::Csv {
                "csv"
            } else {
                "npy"
            }
        );
        let corrupt = if rng.random_bool(0.5) {
            Some(if format == MatrixFormat::Npy {
                npy_corruption(rng)
            } else {
                csv_corruption(rng)
            })
        } else {
            None
        };
        return Mutation::Externalize {
            path: path.clone(),
            file,
            format,
            corrupt,
        };
    }
    // Prefer scalars (where most validation lives).
    let scalars: Vec<&(NodePath, Value)> = all
        .iter()
        .filter(|(_, v)| !v.is_table() && !v.is_array())
        .collect();
    let (path, node) = if !scalars.is_empty() && rng.random_bool(0.7) {
        (*pick(rng, &scalars)).clone()
    } else {
        pick(rng, &all).clone()
    };
    let in_array = matches!(path.last(), Some(Seg::Index(_)));
    let r = rng.random_range(0..100);
    match &node {
        Value::Integer(_) | Value::Float(_) if r < 65 => {
            let v = match &node {
                Value::Integer(_) if rng.random_bool(0.7) => special_int(rng, profile),
                Value::Integer(i) => NewValue::Toml(Value::Float(special_float(rng, *i as f64))),
                Value::Float(f) if rng.random_bool(0.85) => {
                    NewValue::Toml(Value::Float(special_float(rng, *f)))
                }
                _ => special_int(rng, profile),
            };
            Mutation::Set(path, v)
        }
        Value::Integer(_) | Value::Float(_) if r < 75 => Mutation::Set(
            path,
            NewValue::Toml(Value::String(format!(
                "{} {}",
                node,
                pick(rng, &["mm", "s", "Hz", "T", "furlong", ""])
            ))),
        ),
        Value::String(s) if r < 70 => Mutation::Set(path, NewValue::Toml(string_value(rng, s))),
        Value::Array(a) if r < 30 => {
            let n = if profile == Profile::Full && rng.random_bool(0.3) {
                *pick(rng, &[1000, 10_000, 100_000])
            } else {
                a.len() + rng.random_range(1..20)
            };
            Mutation::Repeat(path, n)
        }
        Value::Array(_) | Value::Table(_) if r < 50 => Mutation::Empty(path),
        Value::Table(_) if r < 65 => {
            let key = pick(rng, &["fuzz", "name", "kind", "", "a b", "ünï"]).to_string();
            Mutation::AddKey(path, key, swapped(rng))
        }
        _ if r < 80 && in_array => Mutation::DuplicateElement(path),
        _ if r < 85 && !in_array => {
            let Some(Seg::Key(k)) = path.last() else {
                return Mutation::Delete(path);
            };
            let to = match rng.random_range(0..4) {
                0 => k.to_uppercase(),
                1 => format!("{k}_"),
                2 => k.replace('_', "-"),
                _ => k.chars().skip(1).collect(),
            };
            Mutation::RenameKey(path, to)
        }
        _ if r < 92 => Mutation::Set(path, NewValue::Toml(swapped(rng))),
        _ => Mutation::Delete(path),
    }
}

fn random_text_op(rng: &mut Xoshiro256PlusPlus, profile: Profile) -> TextOp {
    match rng.random_range(0..20) {
        0..=3 => TextOp::Truncate(rng.random::<f64>()),
        4 | 5 => TextOp::DeleteLine(rng.random::<f64>()),
        6 => TextOp::DuplicateLine(rng.random::<f64>()),
        7..=9 => TextOp::DuplicateKey(rng.random::<f64>()),
        10 | 11 => TextOp::InsertLine(
            rng.random::<f64>(),
            pick(
                rng,
                &[
                    "[model]",
                    "[[sensor]]",
                    "x = ",
                    "= 1",
                    "[a]]",
                    "key = \"unterminated",
                    "a.b.c.d = 1",
                    "fuzz = 1",
                    "\"\" = 1",
                    "[rotor]",
                    "[lgmss]",
                    "[actuator]",
                    "[requirements]",
                ],
            )
            .to_string(),
        ),
        12 | 13 => TextOp::FlipByte(rng.random::<f64>(), 1 << rng.random_range(0..8)),
        14 => {
            let n = rng.random_range(1..16);
            TextOp::InsertBytes(rng.random::<f64>(), (0..n).map(|_| rng.random()).collect())
        }
        15 | 16 => {
            let n = match rng.random_range(0..4) {
                0 => 0,
                1 => rng.random_range(1..16),
                2 => rng.random_range(16..1024),
                _ => rng.random_range(1024..8192),
            };
            TextOp::ReplaceAll((0..n).map(|_| rng.random()).collect())
        }
        17 => {
            // Random printable ASCII: more likely to get past UTF-8 and the lexer.
            let n = rng.random_range(1..512);
            TextOp::ReplaceAll(
                (0..n)
                    .map(|_| *pick(rng, b"[]{}=.,\"'#\n abcxyz0123456789-+e_"))
                    .collect(),
            )
        }
        _ => {
            let depth = if profile == Profile::Full {
                *pick(rng, &[10, 100, 1000, 10_000, 100_000])
            } else {
                *pick(rng, &[10, 100, 1000, 100_000])
            };
            TextOp::DeepNest(depth, rng.random_bool(0.5))
        }
    }
}
