//! Rendering tests: the SVG is well-formed XML, names its series, and copes
//! with degenerate data.

use super::*;
use crate::error::ReportError;

/// A small well-formedness check: balanced, properly nested tags, quoted
/// attributes, known entities, no stray `<` or `&`, and a single root.
fn assert_well_formed(xml: &str) {
    let mut stack: Vec<String> = Vec::new();
    let mut roots = 0;
    let mut rest = xml;
    while let Some(open) = rest.find('<') {
        check_text(&rest[..open]);
        let after = &rest[open..];
        if let Some(body) = after.strip_prefix("<?") {
            let end = body
                .find("?>")
                .expect("unterminated processing instruction");
            rest = &body[end + 2..];
            continue;
        }
        if let Some(body) = after.strip_prefix("<!--") {
            let end = body.find("-->").expect("unterminated comment");
            rest = &body[end + 3..];
            continue;
        }
        let end = tag_end(after)
            .unwrap_or_else(|| panic!("unterminated tag: {}", &after[..after.len().min(80)]));
        let tag = &after[1..end];
        rest = &after[end + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            let top = stack
                .pop()
                .unwrap_or_else(|| panic!("closing </{name}> without opening"));
            assert_eq!(top, name.trim(), "mismatched closing tag");
            continue;
        }
        let self_closing = tag.ends_with('/');
        let tag = tag.trim_end_matches('/');
        let name: String = tag.chars().take_while(|c| !c.is_whitespace()).collect();
        assert!(
            !name.is_empty()
                && name
                    .chars()
                    .all(|c| c.is_alphanumeric() || "-_:.".contains(c)),
            "bad tag name {name:?}"
        );
        check_attributes(&tag[name.len()..]);
        if stack.is_empty() {
            roots += 1;
        }
        if !self_closing {
            stack.push(name);
        }
    }
    check_text(rest);
    assert!(stack.is_empty(), "unclosed tags: {stack:?}");
    assert_eq!(roots, 1, "expected one root element");
}

/// Index of the `>` closing the tag that starts at `text[0]`, outside quotes.
fn tag_end(text: &str) -> Option<usize> {
    let mut quote = None;
    for (i, c) in text.char_indices().skip(1) {
        match (quote, c) {
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            (None, '>') => return Some(i),
            (None, '<') => panic!("'<' inside a tag"),
            _ => {}
        }
    }
    None
}

fn check_attributes(mut text: &str) {
    loop {
        text = text.trim_start();
        if text.is_empty() {
            return;
        }
        let eq = text
            .find('=')
            .unwrap_or_else(|| panic!("attribute without value: {text}"));
        let name = text[..eq].trim();
        assert!(
            !name.is_empty() && !name.contains(char::is_whitespace),
            "bad attribute {name:?}"
        );
        let value = text[eq + 1..].trim_start();
        let quote = value.chars().next().expect("missing attribute value");
        assert!(quote == '"' || quote == '\'', "unquoted attribute {name}");
        let close = value[1..]
            .find(quote)
            .expect("unterminated attribute value");
        check_text(&value[1..1 + close]);
        text = &value[close + 2..];
    }
}

fn check_text(text: &str) {
    assert!(!text.contains('<'), "stray '<'");
    for (i, _) in text.match_indices('&') {
        let entity = &text[i..];
        let ok = ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;", "&#"]
            .iter()
            .any(|e| entity.starts_with(e));
        assert!(ok, "bad entity near {}", &entity[..entity.len().min(12)]);
    }
    assert!(
        !text
            .chars()
            .any(|c| c.is_control() && !matches!(c, '\n' | '\t' | '\r')),
        "control character in XML text"
    );
}

/// The text content of every `<text>` element.
fn texts(svg: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find("<text") {
        let after = &rest[start..];
        let open_end = after.find('>').unwrap();
        let close = after.find("</text>").unwrap();
        out.push(after[open_end + 1..close].trim().to_string());
        rest = &after[close..];
    }
    out
}

fn log_spaced(from: f64, to: f64, n: usize) -> Vec<f64> {
    let (a, b) = (from.log10(), to.log10());
    (0..n)
        .map(|i| 10f64.powf(a + (b - a) * i as f64 / (n - 1) as f64))
        .collect()
}

#[test]
fn well_formedness_checker_rejects_broken_xml() {
    for broken in [
        "<a><b></a></b>",
        "<a>",
        "<a x=1></a>",
        "<a>&nope;</a>",
        "<a></a><b></b>",
    ] {
        let result = std::panic::catch_unwind(|| assert_well_formed(broken));
        assert!(result.is_err(), "accepted {broken}");
    }
    assert_well_formed("<a x=\"1 &amp; 2\"><b/>t &lt; u</a>");
}

#[test]
fn svg_is_well_formed_and_names_series() {
    let x: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
    let svg = Plot::new(
        "Two <series> & more",
        Axis::linear("time").unit("s"),
        Axis::linear("displacement").unit("µm"),
    )
    .series(Series::new(
        "rotor \"x\"",
        x.clone(),
        x.iter().map(|t| t.sin()).collect::<Vec<_>>(),
    ))
    .series(
        Series::new(
            "rotor y",
            x.clone(),
            x.iter().map(|t| t.cos()).collect::<Vec<_>>(),
        )
        .marker(Marker::Square),
    )
    .series(Series::new("samples", vec![1.0, 2.0], vec![0.5, -0.5]).without_line())
    .series(Series::new("crosses", vec![3.0], vec![0.0]).marker(Marker::Cross))
    .series(Series::new("triangles", vec![4.0, 4.5], vec![0.2, 0.1]).marker(Marker::Triangle))
    .reference(ReferenceLine::horizontal(0.0).label("zero"))
    .reference(ReferenceLine::vertical(2.5).label("t₁"))
    .render_svg()
    .unwrap();
    assert_well_formed(&svg);
    assert!(svg.starts_with("<svg"));
    let texts = texts(&svg);
    for name in [
        "rotor &quot;x&quot;",
        "rotor y",
        "samples",
        "crosses",
        "triangles",
        "zero",
        "t₁",
        "Two &lt;series&gt; &amp; more",
        "time [s]",
        "displacement [µm]",
    ] {
        assert!(
            texts.iter().any(|t| t == name),
            "missing {name:?} in {texts:?}"
        );
    }
    assert!(!svg.contains("font-face") && !svg.contains("@import") && !svg.contains("href"));
}

#[test]
fn log_axis_spanning_six_decades_has_decade_labels() {
    let f = log_spaced(1e-2, 1e4, 121);
    let y = log_spaced(1e-3, 1e3, 121);
    let svg = Plot::new(
        "log-log",
        Axis::log10("frequency").unit("Hz"),
        Axis::log10("gain"),
    )
    .series(Series::new("response", f, y))
    .render_svg()
    .unwrap();
    assert_well_formed(&svg);
    let texts = texts(&svg);
    for label in ["0.01", "0.1", "1", "10", "100", "1000", "10000"] {
        assert!(
            texts.iter().any(|t| t == label),
            "missing tick {label} in {texts:?}"
        );
    }
    assert!(
        !texts
            .iter()
            .any(|t| t.contains("e-") || t.contains("0.0100")),
        "{texts:?}"
    );
}

#[test]
fn degenerate_data_is_drawn_without_panicking() {
    let nan = f64::NAN;
    let cases = vec![
        (
            "no series",
            Plot::new("empty", Axis::linear("x"), Axis::linear("y")),
        ),
        (
            "empty series",
            Plot::new("e", Axis::linear("x"), Axis::log10("y")).series(Series::new(
                "nothing",
                Vec::new(),
                Vec::new(),
            )),
        ),
        (
            "single point",
            Plot::new("p", Axis::log10("x"), Axis::log10("y")).series(Series::new(
                "one",
                vec![5.0],
                vec![3.0],
            )),
        ),
        (
            "constant",
            Plot::new("c", Axis::linear("x"), Axis::linear("y")).series(Series::new(
                "flat",
                vec![1.0, 2.0, 3.0],
                vec![0.0; 3],
            )),
        ),
        (
            "constant x",
            Plot::new("cx", Axis::linear("x"), Axis::linear("y")).series(Series::new(
                "vertical",
                vec![2.0; 3],
                vec![1.0, 2.0, 3.0],
            )),
        ),
        (
            "nan and negative on log",
            Plot::new("n", Axis::log10("x"), Axis::linear("y")).series(Series::new(
                "gappy",
                vec![-1.0, 0.0, 1.0, nan, 10.0, 100.0, f64::INFINITY],
                vec![1.0, 2.0, 3.0, 4.0, nan, 6.0, 7.0],
            )),
        ),
        (
            "all nan",
            Plot::new("a", Axis::linear("x"), Axis::linear("y")).series(Series::new(
                "bad",
                vec![nan, nan],
                vec![nan, 1.0],
            )),
        ),
        (
            "huge and tiny",
            Plot::new("h", Axis::linear("x"), Axis::linear("y")).series(Series::new(
                "wide",
                vec![-1e308, 1e308],
                vec![1e-300, 2e-300],
            )),
        ),
        (
            "explicit range clips",
            Plot::new(
                "r",
                Axis::linear("x").range(0.0, 1.0),
                Axis::log10("y").range(1.0, 10.0),
            )
            .series(
                Series::new("out", vec![-1.0, 0.5, 2.0], vec![0.1, 5.0, 100.0])
                    .marker(Marker::Circle),
            ),
        ),
        (
            "hidden legend, unnamed",
            Plot::new("", Axis::linear("x"), Axis::linear("y"))
                .legend(LegendPosition::Hidden)
                .series(Series::new("", vec![0.0, 1.0], vec![1.0, 0.0])),
        ),
    ];
    for (what, plot) in cases {
        let svg = plot.render_svg().unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_well_formed(&svg);
    }
    let empty = Plot::new("e", Axis::linear("x"), Axis::linear("y"))
        .series(Series::new("nothing", Vec::new(), Vec::new()))
        .render_svg()
        .unwrap();
    let texts = texts(&empty);
    assert!(texts.iter().any(|t| t == "no data"), "{texts:?}");
    assert!(texts.iter().any(|t| t == "nothing (no data)"), "{texts:?}");
}

#[test]
fn inconsistent_input_is_a_clear_error() {
    let mismatched = Plot::new("m", Axis::linear("x"), Axis::linear("y"))
        .series(Series::new("s", vec![1.0, 2.0], vec![1.0]))
        .render_svg()
        .unwrap_err();
    assert!(matches!(
        mismatched,
        ReportError::SeriesLength {
            x_len: 2,
            y_len: 1,
            ..
        }
    ));
    assert!(
        mismatched
            .to_string()
            .contains("series \"s\" of plot \"m\"")
    );

    let log_range = Plot::new("l", Axis::log10("x").range(0.0, 10.0), Axis::linear("y"))
        .render_svg()
        .unwrap_err();
    assert!(
        matches!(log_range, ReportError::InvalidAxis { axis: "x", .. }),
        "{log_range}"
    );
    assert!(log_range.to_string().contains("log10"));

    let reversed = Plot::new("r", Axis::linear("x"), Axis::linear("y").range(2.0, 1.0))
        .render_svg()
        .unwrap_err();
    assert!(matches!(
        reversed,
        ReportError::InvalidAxis { axis: "y", .. }
    ));

    let step = Plot::new("s", Axis::linear("x").tick_step(0.0), Axis::linear("y"))
        .render_svg()
        .unwrap_err();
    assert!(step.to_string().contains("tick step"));

    let tiny = Plot::new("t", Axis::linear("x"), Axis::linear("y"))
        .size(10, 10)
        .render_svg()
        .unwrap_err();
    assert!(matches!(tiny, ReportError::InvalidFigure { .. }));

    let no_panels = Figure::new("f").render_svg().unwrap_err();
    assert!(no_panels.to_string().contains("no panels"));
}

#[test]
fn colours_are_automatic_and_distinct() {
    let plot = (0..3).fold(
        Plot::new("c", Axis::linear("x"), Axis::linear("y")),
        |plot, i| {
            plot.series(Series::new(
                format!("s{i}"),
                vec![0.0, 1.0],
                vec![i as f64, i as f64 + 1.0],
            ))
        },
    );
    let svg = plot.render_svg().unwrap();
    for i in 0..3 {
        let c = Color::series(i);
        let hex = format!("#{:02X}{:02X}{:02X}", c.r, c.g, c.b);
        assert!(svg.to_uppercase().contains(&hex), "missing colour {hex}");
    }
    assert_ne!(Color::series(0), Color::series(1));
    assert_eq!(Color::series(0), Color::series(8));
}

#[test]
fn bode_figure_stacks_magnitude_and_phase() {
    let f = log_spaced(0.1, 1e4, 200);
    let channel = |name: &str, corner: f64| {
        let magnitude: Vec<f64> = f
            .iter()
            .map(|f| -10.0 * (1.0 + (f / corner).powi(2)).log10())
            .collect();
        let phase: Vec<f64> = f
            .iter()
            .map(|f| -2.0 * (f / corner).atan().to_degrees())
            .collect();
        BodeChannel::new(name, f.clone(), magnitude, phase)
    };
    let svg = BodePlot::new("Loop gain")
        .channel(channel("bearing A", 50.0))
        .channel(channel("bearing B", 500.0))
        .magnitude_reference(ReferenceLine::horizontal(0.0).label("0 dB").keep_visible())
        .phase_reference(
            ReferenceLine::horizontal(-180.0)
                .label("-180 deg")
                .keep_visible(),
        )
        .frequency_reference(120.0, "running speed")
        .render_svg()
        .unwrap();
    assert_well_formed(&svg);
    let texts = texts(&svg);
    for text in [
        "Loop gain",
        "bearing A",
        "bearing B",
        "magnitude [dB]",
        "phase [deg]",
        "frequency [Hz]",
        "0 dB",
        "-180 deg",
        "running speed",
        "-180",
        "0.1",
        "10000",
    ] {
        assert!(
            texts.iter().any(|t| t == text),
            "missing {text:?} in {texts:?}"
        );
    }
    // The frequency axis is labelled once (bottom panel only).
    assert_eq!(texts.iter().filter(|t| *t == "frequency [Hz]").count(), 1);
    // Legend only on the magnitude panel.
    assert_eq!(texts.iter().filter(|t| *t == "bearing A").count(), 1);

    let error = BodePlot::new("bad")
        .channel(BodeChannel::new(
            "c",
            vec![1.0, 2.0],
            vec![0.0, 0.0],
            vec![0.0],
        ))
        .render_svg()
        .unwrap_err();
    assert!(matches!(error, ReportError::SeriesLength { y_len: 1, .. }));
}

#[test]
fn rendering_is_deterministic() {
    let plot = || {
        Plot::new("d", Axis::log10("f"), Axis::linear("y")).series(Series::new(
            "a",
            log_spaced(1.0, 1e3, 30),
            (0..30).map(f64::from).collect::<Vec<_>>(),
        ))
    };
    assert_eq!(plot().render_svg().unwrap(), plot().render_svg().unwrap());
}

/// A tiny deterministic generator, so the test needs no extra dependency.
struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// A value from a mix of ordinary, extreme and non-finite numbers.
    fn value(&mut self) -> f64 {
        match self.next() % 12 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => -1e308,
            3 => 1e-310,
            4 => 0.0,
            5 => -((self.next() % 1000) as f64),
            _ => (self.next() % 1_000_000) as f64 / 1000.0,
        }
    }
}

#[test]
fn random_degenerate_input_never_panics() {
    let mut rng = XorShift(0x9E37_79B9_7F4A_7C15);
    for case in 0..200 {
        let scale = |r: u64| {
            if r % 2 == 0 {
                Axis::linear("a")
            } else {
                Axis::log10("a")
            }
        };
        let mut plot = Plot::new(format!("case {case}"), scale(rng.next()), scale(rng.next()))
            .size(
                320 + (rng.next() % 600) as u32,
                160 + (rng.next() % 400) as u32,
            );
        for s in 0..(rng.next() % 4) {
            let n = (rng.next() % 6) as usize;
            let x: Vec<f64> = (0..n).map(|_| rng.value()).collect();
            let y: Vec<f64> = (0..n).map(|_| rng.value()).collect();
            let mut series = Series::new(format!("s{s}"), x, y);
            if rng.next() % 3 == 0 {
                series = series.marker(Marker::Triangle);
            }
            plot.push_series(series);
        }
        if rng.next() % 3 == 0 {
            plot = plot.reference(ReferenceLine::horizontal(rng.value()).keep_visible());
        }
        let svg = plot
            .render_svg()
            .unwrap_or_else(|e| panic!("case {case}: {e}"));
        assert_well_formed(&svg);
    }
}

#[test]
fn smallest_figure_with_long_labels_renders() {
    let svg = Plot::new(
        "a rather long title for such a small figure",
        Axis::linear("a long x axis description").unit("unit"),
        Axis::linear("a long y axis description").unit("unit"),
    )
    .series(Series::new(
        "s",
        vec![1.234567e6, 1.234568e6],
        vec![-9.87654e-7, 1e-9],
    ))
    .size(320, 160)
    .render_svg()
    .unwrap();
    assert_well_formed(&svg);
}

/// The value of attribute `name` in the tag text `tag`.
fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    let end = tag[start..].find('"')? + start;
    Some(&tag[start..end])
}

/// Every start tag `<name ...>` in the SVG, as text.
fn tags<'a>(svg: &'a str, name: &str) -> Vec<&'a str> {
    let open = format!("<{name} ");
    svg.match_indices(&open)
        .filter_map(|(i, _)| svg[i..].find('>').map(|end| &svg[i..i + end]))
        .collect()
}

/// `(x0, y0, x1, y1)` of every legend box (its background rectangle).
fn legend_boxes(svg: &str) -> Vec<(f64, f64, f64, f64)> {
    let opacity = super::legend::FILL_OPACITY.to_string();
    tags(svg, "rect")
        .into_iter()
        .filter(|t| {
            attribute(t, "opacity") == Some(opacity.as_str())
                && attribute(t, "fill") == Some("#FFFFFF")
        })
        .map(|t| {
            let v = |n| attribute(t, n).unwrap().parse::<f64>().unwrap();
            (v("x"), v("y"), v("x") + v("width"), v("y") + v("height"))
        })
        .collect()
}

/// The data lines (stroke width 2) as pixel polylines.
fn data_lines(svg: &str) -> Vec<Vec<(f64, f64)>> {
    tags(svg, "polyline")
        .into_iter()
        .filter(|t| attribute(t, "stroke-width") == Some("2"))
        .map(|t| {
            attribute(t, "points")
                .unwrap()
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect()
}

/// Centres of the circle markers.
fn circles(svg: &str) -> Vec<(f64, f64)> {
    tags(svg, "circle")
        .into_iter()
        .map(|t| {
            let v = |n| attribute(t, n).unwrap().parse::<f64>().unwrap();
            (v("cx"), v("cy"))
        })
        .collect()
}

/// Whether segment `a`-`b` meets the box (sampled every quarter pixel).
fn segment_meets(a: (f64, f64), b: (f64, f64), r: (f64, f64, f64, f64)) -> bool {
    let steps = ((b.0 - a.0).hypot(b.1 - a.1) * 4.0).ceil().max(1.0) as usize;
    (0..=steps).any(|k| {
        let t = k as f64 / steps as f64;
        let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        x >= r.0 && x <= r.2 && y >= r.1 && y <= r.3
    })
}

/// The programmatic acceptance check: no data line or marker meets any legend
/// box (markers inside a box are allowed only where the legend draws its own
/// symbols, in the symbol column). Returns the boxes.
fn assert_legends_clear_of_data(what: &str, svg: &str) -> Vec<(f64, f64, f64, f64)> {
    let boxes = legend_boxes(svg);
    assert!(!boxes.is_empty(), "{what}: no legend drawn");
    for r in &boxes {
        for line in data_lines(svg) {
            for s in line.windows(2) {
                assert!(
                    !segment_meets(s[0], s[1], *r),
                    "{what}: legend {r:?} covers the segment {:?}-{:?}",
                    s[0],
                    s[1]
                );
            }
            if let [p] = line[..] {
                assert!(!segment_meets(p, p, *r), "{what}: legend covers {p:?}");
            }
        }
        for c in circles(svg) {
            let symbol = (c.0 - (r.0 + 18.0)).abs() < 1.0;
            let inside =
                c.0 >= r.0 - 3.0 && c.0 <= r.2 + 3.0 && c.1 >= r.1 - 3.0 && c.1 <= r.3 + 3.0;
            assert!(
                !inside || symbol,
                "{what}: legend {r:?} covers the marker {c:?}"
            );
        }
    }
    boxes
}

/// A line through the given corners of the unit square, densely sampled.
fn through(name: &str, corners: &[(f64, f64)]) -> Series {
    let mut x = Vec::new();
    let mut y = Vec::new();
    for pair in corners.windows(2) {
        for k in 0..50 {
            let t = f64::from(k) / 50.0;
            x.push(pair[0].0 + t * (pair[1].0 - pair[0].0));
            y.push(pair[0].1 + t * (pair[1].1 - pair[0].1));
        }
    }
    if let Some(last) = corners.last() {
        x.push(last.0);
        y.push(last.1);
    }
    Series::new(name, x, y)
}

#[test]
fn legends_never_cover_data() {
    let (ul, ur, ll, lr, mid) = ((0.0, 1.0), (1.0, 1.0), (0.0, 0.0), (1.0, 0.0), (0.5, 0.5));
    let cases: Vec<(&str, Vec<Series>, LegendPosition)> = vec![
        (
            "upper right taken",
            vec![through("a", &[mid, ur]), through("b", &[ll, mid])],
            LegendPosition::Auto,
        ),
        (
            "three corners taken",
            vec![through("a", &[ul, mid, ur]), through("b", &[mid, lr])],
            LegendPosition::Auto,
        ),
        (
            "only the lower left free",
            vec![through("a", &[ul, ur, lr]), through("b", &[ul, mid, lr])],
            LegendPosition::Auto,
        ),
        (
            "every corner taken",
            vec![through("a", &[ul, lr]), through("b", &[ll, ur])],
            LegendPosition::Auto,
        ),
        (
            "asked to go outside",
            vec![through("a", &[ll, mid])],
            LegendPosition::Outside,
        ),
        (
            "scatter everywhere",
            vec![
                Series::new(
                    "cloud",
                    (0..400)
                        .map(|k| f64::from(k % 20) / 19.0)
                        .collect::<Vec<_>>(),
                    (0..400)
                        .map(|k| f64::from(k / 20) / 19.0)
                        .collect::<Vec<_>>(),
                )
                .without_line(),
            ],
            LegendPosition::Auto,
        ),
        (
            "long names, data everywhere",
            (0..6)
                .map(|k| {
                    let v = f64::from(k) / 5.0;
                    through(
                        &format!("a rather long series name number {k} of six"),
                        &[(0.0, v), (1.0, 1.0 - v)],
                    )
                })
                .collect(),
            LegendPosition::Auto,
        ),
    ];
    for (what, series, position) in cases {
        let plot = series.into_iter().fold(
            Plot::new(what, Axis::linear("x"), Axis::linear("y")).legend(position),
            Plot::series,
        );
        let svg = plot.render_svg().unwrap();
        assert_well_formed(&svg);
        let boxes = assert_legends_clear_of_data(what, &svg);
        if what == "every corner taken" || what == "asked to go outside" {
            // Outside: to the right of the frame, which ends before the legend.
            assert!(boxes[0].0 > 560.0, "{what}: {boxes:?}");
        }
        if what == "long names, data everywhere" {
            // Too wide for the side: below the plot.
            assert!(boxes[0].1 > 400.0, "{what}: {boxes:?}");
        }
    }

    // Stacked panels with a shared x axis: each legend clear of its data, and
    // the frames still aligned (the same right edge in every panel).
    let t: Vec<f64> = (0..200).map(|k| f64::from(k) / 199.0).collect();
    let panel = |name: &str, f: fn(f64) -> f64| {
        Plot::new(name, Axis::linear("t"), Axis::linear(name)).series(Series::new(
            name,
            t.clone(),
            t.iter().map(|&v| f(v)).collect::<Vec<_>>(),
        ))
    };
    let figure = Figure::new("stacked")
        .panel(panel("flat", |_| 1.0).series(Series::new("low", vec![0.0, 1.0], vec![0.0, 0.0])))
        .panel(panel("wave", |v| (12.0 * v).sin()))
        .panel(panel("ramp", |v| v))
        .share_x();
    let svg = figure.render_svg().unwrap();
    assert_well_formed(&svg);
    let boxes = assert_legends_clear_of_data("figure", &svg);
    assert_eq!(boxes.len(), 3);
    let frames: Vec<f64> = tags(&svg, "rect")
        .into_iter()
        .filter(|t| attribute(t, "fill") == Some("none") && attribute(t, "opacity") == Some("0.75"))
        .map(|t| {
            attribute(t, "x").unwrap().parse::<f64>().unwrap()
                + attribute(t, "width").unwrap().parse::<f64>().unwrap()
        })
        .collect();
    assert_eq!(frames.len(), 3, "{frames:?}");
    assert!(frames.iter().all(|r| *r == frames[0]), "{frames:?}");
}

/// Labels of close reference lines (the ISO 14839-3 zone limits 9.5, 12 and 14 dB)
/// neither overlap one another nor sit across another reference line.
#[test]
fn reference_labels_avoid_each_other_and_other_lines() {
    let f: Vec<f64> = log_spaced(0.1, 3e4, 300);
    let db: Vec<f64> = f
        .iter()
        .map(|f| -40.0 + 46.0 * (f / 3e4).powf(0.2))
        .collect();
    let mut plot = Plot::new(
        "s",
        Axis::log10("frequency").unit("Hz"),
        Axis::linear("|S|").unit("dB"),
    )
    .series(Series::new("A.x", f, db));
    let names = [
        "zone A/B: |S| = 3 (9.5 dB)",
        "B/C: 4 (12 dB)",
        "C/D: 5 (14 dB)",
    ];
    for (value, name) in [9.54, 12.04, 13.98].into_iter().zip(names) {
        plot = plot.reference(ReferenceLine::horizontal(value).label(name).keep_visible());
    }
    let svg = plot.render_svg().unwrap();
    assert_well_formed(&svg);
    let note = format!("{}", super::render::NOTE_FONT / 1.24);
    let boxes: Vec<(f64, f64, f64, f64, String)> = tags(&svg, "text")
        .into_iter()
        .filter(|t| attribute(t, "font-size") == Some(note.as_str()))
        .map(|t| {
            let x: f64 = attribute(t, "x").unwrap().parse().unwrap();
            let y: f64 = attribute(t, "y").unwrap().parse().unwrap();
            let start = svg.find(t).unwrap() + t.len() + 1;
            let text = svg[start..]
                .split("</text>")
                .next()
                .unwrap()
                .trim()
                .to_string();
            let w = f64::from(super::legend::text_width(&text, super::render::NOTE_FONT));
            (x, y, x + w, y + 12.0, text)
        })
        .collect();
    assert_eq!(boxes.len(), 3, "{boxes:?}");
    let rows: Vec<f64> = tags(&svg, "polyline")
        .into_iter()
        .filter(|t| attribute(t, "stroke") == Some("#555555"))
        .filter_map(|t| {
            let points: Vec<(f64, f64)> = attribute(t, "points")
                .unwrap()
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect();
            (points.len() >= 2 && points.iter().all(|p| p.1 == points[0].1)).then(|| points[0].1)
        })
        .collect();
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            let apart = a.2 <= b.0 || b.2 <= a.0 || a.3 <= b.1 || b.3 <= a.1;
            assert!(apart, "labels overlap: {a:?} {b:?}");
        }
        // No line crosses a label, except its own through its middle (a label
        // drawn on its line, over a white box).
        let middle = (a.1 + a.3) / 2.0;
        let crossing: Vec<&f64> = rows
            .iter()
            .filter(|y| **y > a.1 && **y < a.3 && (**y - middle).abs() > 2.0)
            .collect();
        assert!(
            crossing.is_empty(),
            "{a:?} crossed by the lines at {crossing:?}"
        );
    }
}
