//! Renders a mutated TOML document back to text in one linear pass.
//!
//! The `toml` crate's document serializer is quadratic in the length of an array of
//! tables (a controller table repeated 20 000 times took 1.8 s, 100 000 times about
//! three minutes), and the fuzzer repeats arrays to that length on purpose. This
//! renderer writes the same layout (a table's plain keys, then its tables and arrays
//! of tables in key order under dotted headers) and expands the fuzzer's huge-integer
//! marks as bare digits in the same pass.

use std::fmt::Write;

use toml::{Table, Value};

/// The prefix of a string that stands for a bare integer literal too large for TOML's
/// `i64` (the mutator cannot hold one in a [`Value`]); the digits follow and `@@` ends it.
pub const HUGE_MARK: &str = "@@AMBKIT_FUZZ_HUGE_";

/// The whole document as TOML text.
pub fn render(root: &Table) -> String {
    let mut out = String::new();
    let mut header = Vec::new();
    table_body(&mut out, root, &mut header);
    out
}

/// Writes a table's plain entries, then its sections under their dotted headers.
fn table_body(out: &mut String, table: &Table, header: &mut Vec<String>) {
    for (key, value) in table {
        if !is_section(value) {
            push_key(out, key);
            out.push_str(" = ");
            inline(out, value);
            out.push('\n');
        }
    }
    for (key, value) in table {
        header.push(key_text(key));
        match value {
            Value::Table(t) => {
                // A table holding only sections is defined implicitly by their headers.
                if t.is_empty() || t.values().any(|v| !is_section(v)) {
                    section_header(out, header, false);
                }
                table_body(out, t, header);
            }
            Value::Array(items) if is_section(value) => {
                for item in items {
                    if let Value::Table(t) = item {
                        section_header(out, header, true);
                        table_body(out, t, header);
                    }
                }
            }
            _ => {}
        }
        header.pop();
    }
}

/// A table, or a non-empty array of tables: written under its own header.
fn is_section(value: &Value) -> bool {
    match value {
        Value::Table(_) => true,
        Value::Array(items) => !items.is_empty() && items.iter().all(Value::is_table),
        _ => false,
    }
}

fn section_header(out: &mut String, header: &[String], array: bool) {
    if !out.is_empty() {
        out.push('\n');
    }
    out.push_str(if array { "[[" } else { "[" });
    out.push_str(&header.join("."));
    out.push_str(if array { "]]\n" } else { "]\n" });
}

fn push_key(out: &mut String, key: &str) {
    out.push_str(&key_text(key));
}

/// A key bare when TOML allows it, otherwise as a quoted basic string.
fn key_text(key: &str) -> String {
    let bare = !key.is_empty()
        && key
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-');
    if bare {
        key.to_string()
    } else {
        Value::String(key.to_string()).to_string()
    }
}

/// A value in inline form (arrays and tables nested inside a value stay inline).
fn inline(out: &mut String, value: &Value) {
    match value {
        Value::String(s) => match huge_digits(s) {
            Some(digits) => out.push_str(digits),
            None => {
                let _ = write!(out, "{value}");
            }
        },
        Value::Array(items) => {
            out.push('[');
            for (k, item) in items.iter().enumerate() {
                if k > 0 {
                    out.push_str(", ");
                }
                inline(out, item);
            }
            out.push(']');
        }
        Value::Table(t) => {
            out.push('{');
            for (k, (key, item)) in t.iter().enumerate() {
                out.push_str(if k > 0 { ", " } else { " " });
                push_key(out, key);
                out.push_str(" = ");
                inline(out, item);
            }
            out.push_str(if t.is_empty() { "}" } else { " }" });
        }
        _ => {
            let _ = write!(out, "{value}");
        }
    }
}

/// The digits of a huge-integer mark, if the string is one.
fn huge_digits(s: &str) -> Option<&str> {
    s.strip_prefix(HUGE_MARK)?.strip_suffix("@@")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round_trip(text: &str) {
        let table: Table = text.parse().unwrap();
        let rendered = render(&table);
        let back: Table = rendered
            .parse()
            .unwrap_or_else(|e| panic!("{rendered}\n{e}"));
        assert_eq!(render(&back), rendered);
        // NaN is unequal to itself, so documents holding one are compared as text only.
        if !text.contains("nan") {
            assert_eq!(back, table, "{rendered}");
        }
    }

    #[test]
    fn documents_survive_a_round_trip() {
        round_trip("a = 1\nb = \"x\\\"y\"\n[t]\nc = [1.0, nan, -inf]\n[t.u]\nd = true\n");
        round_trip("[[c]]\nn = 1\n[[c.f]]\nk = 2\n[[c.f]]\nk = 3\n[c.m]\nz = 0\n[[c]]\nn = 2\n");
        round_trip("\"odd key\" = 1\n\"\" = 2\n[\"a.b\"]\n\"c d\" = { e = [{ f = 1 }], g = {} }\n");
        round_trip("[only]\n[only.sub]\nx = 1\n[empty]\nlist = []\n");
        round_trip("when = 1979-05-27T07:32:00Z\nmixed = [1, \"a\", [2]]\n");
    }

    #[test]
    fn huge_marks_become_bare_digits() {
        let mut table = Table::new();
        table.insert(
            "n".into(),
            Value::String(format!("{HUGE_MARK}123456789012345678901234567890@@")),
        );
        assert_eq!(render(&table), "n = 123456789012345678901234567890\n");
    }

    #[test]
    fn a_long_array_of_tables_renders_in_linear_time() {
        let mut element = Table::new();
        element.insert("name".into(), Value::String("C".into()));
        let items = vec![Value::Table(element); 200_000];
        let mut table = Table::new();
        table.insert("controller".into(), Value::Array(items));
        let text = render(&table);
        assert_eq!(text.matches("[[controller]]").count(), 200_000);
    }
}
