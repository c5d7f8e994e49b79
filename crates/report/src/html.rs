//! Self-contained HTML reports: one file with inline CSS and inline SVG, no
//! scripts, no external assets, and no timestamps, so the same input gives
//! the same bytes on every run.
//!
//! ```
//! use ambkit_report::html::{HtmlReport, Section};
//!
//! let html = HtmlReport::new("Eight-pole actuator")
//!     .subtitle("Linearized at the bias point")
//!     .meta("model", "examples/actuators/eight_pole.toml")
//!     .section(Section::new("Summary").paragraph("K_i = 120 N/A & K_x = 3.1e5 N/m."))
//!     .render();
//! assert!(html.starts_with("<!DOCTYPE html>"));
//! assert!(html.contains("K_i = 120 N/A &amp; K_x"));
//! ```

use crate::table::Table;
use crate::text::escape_html;

/// One piece of content inside a [`Section`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Block {
    /// A paragraph of text (escaped; line breaks are kept as spaces).
    Paragraph(String),
    /// Preformatted text in a monospace box, e.g. a terminal table.
    Preformatted(String),
    /// A table, rendered with [`Table::to_html`].
    Table(Table),
    /// An SVG document inserted inline, with a numbered caption.
    Figure {
        /// The SVG markup (e.g. from [`Plot::render_svg`](crate::Plot::render_svg));
        /// inserted verbatim, so it must come from a trusted renderer.
        svg: String,
        /// The caption text (escaped).
        caption: String,
    },
    /// A nested section, one heading level down.
    Section(Section),
}

/// A headed part of a report: blocks in order, possibly with subsections.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    heading: String,
    blocks: Vec<Block>,
}

impl Section {
    /// An empty section with a heading.
    pub fn new(heading: impl Into<String>) -> Self {
        Section {
            heading: heading.into(),
            blocks: Vec::new(),
        }
    }

    /// Adds a paragraph.
    pub fn paragraph(self, text: impl Into<String>) -> Self {
        self.block(Block::Paragraph(text.into()))
    }

    /// Adds preformatted text.
    pub fn preformatted(self, text: impl Into<String>) -> Self {
        self.block(Block::Preformatted(text.into()))
    }

    /// Adds a table.
    pub fn table(self, table: Table) -> Self {
        self.block(Block::Table(table))
    }

    /// Adds an inline SVG figure with a caption.
    pub fn figure(self, svg: impl Into<String>, caption: impl Into<String>) -> Self {
        self.block(Block::Figure {
            svg: svg.into(),
            caption: caption.into(),
        })
    }

    /// Adds a subsection.
    pub fn subsection(self, section: Section) -> Self {
        self.block(Block::Section(section))
    }

    /// Adds any block (builder style).
    pub fn block(mut self, block: Block) -> Self {
        self.blocks.push(block);
        self
    }

    /// Adds any block.
    pub fn push(&mut self, block: Block) {
        self.blocks.push(block);
    }

    /// The heading.
    pub fn heading(&self) -> &str {
        &self.heading
    }

    /// The blocks, in order.
    pub fn blocks(&self) -> &[Block] {
        &self.blocks
    }
}

/// A report: a header (title, subtitle, key–value facts), an automatic table
/// of contents when there are two or more sections, and the sections.
#[derive(Debug, Clone, PartialEq)]
pub struct HtmlReport {
    title: String,
    subtitle: Option<String>,
    meta: Vec<(String, String)>,
    sections: Vec<Section>,
}

impl HtmlReport {
    /// An empty report with a title.
    pub fn new(title: impl Into<String>) -> Self {
        HtmlReport {
            title: title.into(),
            subtitle: None,
            meta: Vec::new(),
            sections: Vec::new(),
        }
    }

    /// Sets a line under the title.
    pub fn subtitle(mut self, text: impl Into<String>) -> Self {
        self.subtitle = Some(text.into());
        self
    }

    /// Adds a fact to the header, e.g. `("model", "rotor.toml")`. Facts
    /// appear in the order given; there is deliberately no timestamp.
    pub fn meta(mut self, key: impl Into<String>, value: impl Into<String>) -> Self {
        self.meta.push((key.into(), value.into()));
        self
    }

    /// Adds a section (builder style).
    pub fn section(mut self, section: Section) -> Self {
        self.sections.push(section);
        self
    }

    /// Adds a section.
    pub fn push_section(&mut self, section: Section) {
        self.sections.push(section);
    }

    /// Renders the complete HTML document.
    pub fn render(&self) -> String {
        let mut out = String::new();
        out.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
        out.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
        out.push_str(&format!(
            "<meta name=\"generator\" content=\"ambkit-report {}\">\n",
            env!("CARGO_PKG_VERSION")
        ));
        out.push_str(&format!("<title>{}</title>\n", escape_html(&self.title)));
        out.push_str("<style>\n");
        out.push_str(STYLE);
        out.push_str("</style>\n</head>\n<body>\n<main>\n<header>\n");
        out.push_str(&format!("<h1>{}</h1>\n", escape_html(&self.title)));
        if let Some(subtitle) = &self.subtitle {
            out.push_str(&format!(
                "<p class=\"subtitle\">{}</p>\n",
                escape_html(subtitle)
            ));
        }
        if !self.meta.is_empty() {
            out.push_str("<dl class=\"meta\">\n");
            for (key, value) in &self.meta {
                out.push_str(&format!(
                    "<dt>{}</dt><dd>{}</dd>\n",
                    escape_html(key),
                    escape_html(value)
                ));
            }
            out.push_str("</dl>\n");
        }
        out.push_str("</header>\n");

        if self.sections.len() >= 2 {
            out.push_str("<nav>\n<h2>Contents</h2>\n");
            contents(&mut out, &self.sections, "section");
            out.push_str("</nav>\n");
        }

        let mut figures = 0;
        for (index, section) in self.sections.iter().enumerate() {
            let id = format!("section-{}", index + 1);
            render_section(&mut out, section, &id, 2, &mut figures);
        }
        out.push_str(&format!(
            "<footer>Generated by ambkit-report {}</footer>\n",
            env!("CARGO_PKG_VERSION")
        ));
        out.push_str("</main>\n</body>\n</html>\n");
        out
    }
}

/// A nested list of links to the sections and their subsections.
fn contents(out: &mut String, sections: &[Section], prefix: &str) {
    out.push_str("<ol>\n");
    for (index, section) in sections.iter().enumerate() {
        let id = format!("{prefix}-{}", index + 1);
        out.push_str(&format!(
            "<li><a href=\"#{id}\">{}</a>",
            escape_html(&section.heading)
        ));
        let children: Vec<Section> = section
            .blocks
            .iter()
            .filter_map(|b| match b {
                Block::Section(s) => Some(s.clone()),
                _ => None,
            })
            .collect();
        if !children.is_empty() {
            out.push('\n');
            contents(out, &children, &id);
        }
        out.push_str("</li>\n");
    }
    out.push_str("</ol>\n");
}

fn render_section(
    out: &mut String,
    section: &Section,
    id: &str,
    level: usize,
    figures: &mut usize,
) {
    let level = level.min(6);
    out.push_str(&format!("<section id=\"{id}\">\n"));
    out.push_str(&format!(
        "<h{level}>{}</h{level}>\n",
        escape_html(&section.heading)
    ));
    let mut subsections = 0;
    for block in &section.blocks {
        match block {
            Block::Paragraph(text) => {
                let text = text.replace(['\n', '\r'], " ");
                out.push_str(&format!("<p>{}</p>\n", escape_html(&text)));
            }
            Block::Preformatted(text) => {
                out.push_str(&format!(
                    "<pre>{}</pre>\n",
                    escape_html(text.trim_end_matches('\n'))
                ));
            }
            Block::Table(table) => {
                out.push_str("<div class=\"table\">\n");
                out.push_str(&table.to_html());
                out.push_str("</div>\n");
            }
            Block::Figure { svg, caption } => {
                *figures += 1;
                out.push_str("<figure>\n");
                out.push_str(strip_xml_declaration(svg).trim_end());
                out.push('\n');
                out.push_str(&format!(
                    "<figcaption><span class=\"label\">Figure {}.</span> {}</figcaption>\n",
                    figures,
                    escape_html(caption)
                ));
                out.push_str("</figure>\n");
            }
            Block::Section(child) => {
                subsections += 1;
                let child_id = format!("{id}-{subsections}");
                render_section(out, child, &child_id, level + 1, figures);
            }
        }
    }
    out.push_str("</section>\n");
}

/// An `<?xml …?>` prolog is not allowed inside HTML.
fn strip_xml_declaration(svg: &str) -> &str {
    let trimmed = svg.trim_start();
    if trimmed.starts_with("<?xml") {
        if let Some(end) = trimmed.find("?>") {
            return trimmed[end + 2..].trim_start();
        }
    }
    trimmed
}

/// The report's stylesheet: system fonts, a readable measure, quiet tables.
const STYLE: &str = r#":root {
  --text: #1f2328; --muted: #59636e; --rule: #d1d9e0; --accent: #0b5cad; --shade: #f6f8fa;
}
* { box-sizing: border-box; }
body {
  margin: 0; color: var(--text); background: #fff;
  font: 16px/1.55 system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, sans-serif;
}
main { max-width: 960px; margin: 0 auto; padding: 2rem 1.5rem 3rem; }
header { border-bottom: 2px solid var(--rule); margin-bottom: 1.5rem; padding-bottom: 0.75rem; }
h1 { font-size: 1.9rem; margin: 0 0 0.25rem; line-height: 1.2; }
h2 { font-size: 1.4rem; margin: 2.2rem 0 0.6rem; padding-bottom: 0.2rem; border-bottom: 1px solid var(--rule); }
h3 { font-size: 1.15rem; margin: 1.6rem 0 0.5rem; }
h4, h5, h6 { font-size: 1rem; margin: 1.2rem 0 0.4rem; }
.subtitle { color: var(--muted); margin: 0 0 0.5rem; font-size: 1.05rem; }
dl.meta { display: grid; grid-template-columns: max-content 1fr; gap: 0.1rem 1rem; margin: 0.5rem 0 0; font-size: 0.9rem; }
dl.meta dt { color: var(--muted); }
dl.meta dd { margin: 0; font-family: ui-monospace, SFMono-Regular, Menlo, Consolas, monospace; overflow-wrap: anywhere; }
nav { background: var(--shade); border: 1px solid var(--rule); border-radius: 6px; padding: 0.5rem 1.25rem; margin-bottom: 1.5rem; }
nav h2 { font-size: 1rem; margin: 0.4rem 0; border: 0; padding: 0; }
nav ol { margin: 0.2rem 0 0.4rem; padding-left: 1.4rem; }
a { color: var(--accent); text-decoration: none; }
a:hover { text-decoration: underline; }
pre {
  background: var(--shade); border: 1px solid var(--rule); border-radius: 6px;
  padding: 0.75rem 1rem; overflow-x: auto; font-size: 0.85rem; line-height: 1.4;
  font-family: ui-monospace, SFMono-Regular, Menlo, Consolas, monospace;
}
div.table { overflow-x: auto; margin: 1rem 0; }
table { border-collapse: collapse; font-size: 0.92rem; font-variant-numeric: tabular-nums; }
caption { caption-side: top; text-align: left; font-weight: 600; padding-bottom: 0.4rem; }
th, td { padding: 0.3rem 0.8rem; border-bottom: 1px solid var(--rule); text-align: left; vertical-align: top; }
th { border-bottom: 2px solid var(--rule); font-weight: 600; white-space: nowrap; }
th .unit { color: var(--muted); font-weight: 400; }
tbody tr:nth-child(even) { background: var(--shade); }
.num { text-align: right; white-space: nowrap; }
figure { margin: 1.5rem 0; }
figure svg { display: block; max-width: 100%; height: auto; margin: 0 auto; border: 1px solid var(--rule); border-radius: 4px; }
figcaption { color: var(--muted); font-size: 0.9rem; margin-top: 0.5rem; text-align: center; }
figcaption .label { font-weight: 600; color: var(--text); }
footer { margin-top: 3rem; padding-top: 0.75rem; border-top: 1px solid var(--rule); color: var(--muted); font-size: 0.8rem; }
@media print { main { max-width: none; padding: 0; } nav { display: none; } figure, table { break-inside: avoid; } }
"#;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::{Cell, Column};

    fn sample() -> HtmlReport {
        let mut table = Table::new([Column::new("gap").unit("mm")]).title("Gaps");
        table.push_row([Cell::from(0.5)]).unwrap();
        HtmlReport::new("Report <1> & co")
            .subtitle("\"quoted\" subtitle")
            .meta("model", "a<b>.toml")
            .section(
                Section::new("First & only")
                    .paragraph("x < y && y > z")
                    .preformatted("a  b\n1  2\n")
                    .table(table)
                    .figure(
                        "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"></svg>",
                        "A <caption>",
                    )
                    .subsection(Section::new("Detail").figure("<svg></svg>", "second")),
            )
            .section(Section::new("Second"))
    }

    #[test]
    fn text_is_escaped_everywhere() {
        let html = sample().render();
        assert!(html.contains("<title>Report &lt;1&gt; &amp; co</title>"));
        assert!(html.contains("<h1>Report &lt;1&gt; &amp; co</h1>"));
        assert!(html.contains("&quot;quoted&quot; subtitle"));
        assert!(html.contains("<dd>a&lt;b&gt;.toml</dd>"));
        assert!(html.contains("<h2>First &amp; only</h2>"));
        assert!(html.contains("<p>x &lt; y &amp;&amp; y &gt; z</p>"));
        assert!(html.contains("A &lt;caption&gt;"));
        assert!(!html.contains("<caption>A"));
    }

    #[test]
    fn structure_numbering_and_contents() {
        let html = sample().render();
        assert!(html.contains("<section id=\"section-1\">"));
        assert!(html.contains("<section id=\"section-1-1\">\n<h3>Detail</h3>"));
        assert!(html.contains("<a href=\"#section-1-1\">Detail</a>"));
        assert!(html.contains("Figure 1.</span> A &lt;caption&gt;"));
        assert!(html.contains("Figure 2.</span> second"));
        assert!(!html.contains("<?xml"));
        assert!(html.contains("<pre>a  b\n1  2</pre>"));
        assert!(html.contains("<td class=\"num\">0.5</td>"));
        assert!(html.ends_with("</html>\n"));
        // One section: no table of contents.
        assert!(
            !HtmlReport::new("t")
                .section(Section::new("s"))
                .render()
                .contains("<nav>")
        );
    }

    #[test]
    fn rendering_is_reproducible_and_self_contained() {
        let first = sample().render();
        assert_eq!(first, sample().render());
        for external in ["http://", "https://", "<script", "<link", "@import", "url("] {
            let outside_svg = first.replace("http://www.w3.org/2000/svg", "");
            assert!(!outside_svg.contains(external), "found {external}");
        }
    }
}
