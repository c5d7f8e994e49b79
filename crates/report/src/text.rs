//! Small text helpers shared by the renderers: display width, single-line
//! sanitizing, and HTML/XML escaping.

use std::borrow::Cow;

/// A count with its noun in the right number: `"1 input"`, `"2 inputs"`, `"0 axes"`.
/// `noun` is the singular; its plural adds "s" ("es" after s, x, ch, sh; "axis"
/// becomes "axes").
///
/// ```
/// assert_eq!(ambkit_report::count(1, "constraint"), "1 constraint");
/// assert_eq!(ambkit_report::count(3, "unstable axis"), "3 unstable axes");
/// assert_eq!(ambkit_report::count(0, "shaft element"), "0 shaft elements");
/// ```
pub fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        return format!("1 {noun}");
    }
    let plural = if let Some(stem) = noun.strip_suffix("axis") {
        format!("{stem}axes")
    } else if noun.ends_with(['s', 'x']) || noun.ends_with("ch") || noun.ends_with("sh") {
        format!("{noun}es")
    } else {
        format!("{noun}s")
    };
    format!("{n} {plural}")
}

/// Columns a string occupies in a monospace terminal (wide CJK characters
/// count two, combining marks zero).
pub(crate) fn display_width(text: &str) -> usize {
    unicode_width::UnicodeWidthStr::width(text)
}

/// Replaces line breaks, tabs and other control characters with spaces so a
/// value stays on one line of a table, a plot label or a CSV-free context.
pub(crate) fn single_line(text: &str) -> Cow<'_, str> {
    if text.chars().any(char::is_control) {
        Cow::Owned(
            text.chars()
                .map(|c| if c.is_control() { ' ' } else { c })
                .collect(),
        )
    } else {
        Cow::Borrowed(text)
    }
}

/// Escapes text for HTML and XML element content and quoted attribute values.
///
/// `&`, `<`, `>`, `"` and `'` become character references. Control
/// characters other than tab, line feed and carriage return are not allowed
/// in XML 1.0 and are replaced by U+FFFD.
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + text.len() / 8);
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            '\t' | '\n' | '\r' => out.push(c),
            c if c.is_control() => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

/// Pads `text` to `width` display columns, on the right (left-aligned) or on
/// the left (right-aligned).
pub(crate) fn pad(text: &str, width: usize, right_align: bool) -> String {
    let fill = width.saturating_sub(display_width(text));
    if right_align {
        format!("{}{text}", " ".repeat(fill))
    } else {
        format!("{text}{}", " ".repeat(fill))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn width_counts_columns_not_bytes() {
        assert_eq!(display_width("µm"), 2);
        assert_eq!(display_width("Ω·m"), 3);
        assert_eq!(display_width("磁"), 2);
        assert_eq!(display_width("e\u{301}"), 1);
    }

    #[test]
    fn html_escaping_covers_markup_and_controls() {
        assert_eq!(
            escape_html(r#"<b>"K_i" & 'K_x'</b>"#),
            "&lt;b&gt;&quot;K_i&quot; &amp; &#39;K_x&#39;&lt;/b&gt;"
        );
        assert_eq!(escape_html("a\u{0}b\nc"), "a\u{FFFD}b\nc");
    }

    #[test]
    fn single_line_replaces_breaks() {
        assert_eq!(single_line("a\nb\tc"), "a b c");
        assert!(matches!(single_line("plain"), Cow::Borrowed(_)));
    }
}
