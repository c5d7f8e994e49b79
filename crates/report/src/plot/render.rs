//! Drawing plots and figures into an SVG string with `plotters`.

use std::borrow::Cow;

use plotters::chart::SeriesAnno;
use plotters::coord::Shift;
use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters::style::Color as _;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendCoord, DrawingErrorKind};

use super::ticks::{AxisCoord, Ticks, ticks, to_axis};
use super::{Axis, Color, LegendPosition, Marker, Placement, Plot, Scale, Series};
use crate::error::{ReportError, Result};
use crate::text::single_line;

/// Font sizes as given to `plotters`, which writes `size / 1.24` into the SVG.
const TITLE_FONT: f64 = 24.0;
const CAPTION_FONT: f64 = 19.0;
const LABEL_FONT: f64 = 15.0;
const DESCRIPTION_FONT: f64 = 16.0;
const NOTE_FONT: f64 = 14.0;
/// Average width of a tick-label character, in pixels.
const CHAR_WIDTH: u32 = 7;
/// Fraction of the data span added above and below on y axes.
const Y_PADDING: f64 = 0.05;

const MARGIN_TOP: u32 = 12;
const MARGIN_BOTTOM: u32 = 6;
const MARGIN_LEFT: u32 = 8;
const MARGIN_RIGHT: u32 = 24;

const MIN_WIDTH: u32 = 320;
const MIN_PANEL_HEIGHT: u32 = 160;
const MAX_SIDE: u32 = 20_000;

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<AxisCoord, AxisCoord>>;
type Points = Vec<Option<(f64, f64)>>;

/// One plot's data, transformed to axis space.
struct Panel<'a> {
    plot: &'a Plot,
    x_axis: &'a Axis,
    /// Per series, each point in axis space or `None` where it cannot be shown.
    points: Vec<Points>,
    x_data: Option<(f64, f64)>,
    y_data: Option<(f64, f64)>,
}

/// A panel's final ranges, ticks and label-area sizes.
struct Layout {
    x: (f64, f64),
    y: (f64, f64),
    x_ticks: Ticks,
    y_ticks: Ticks,
    x_labels: bool,
    x_area: u32,
    caption: Option<String>,
}

/// Renders panels stacked top to bottom into one SVG document.
pub(super) fn render(
    title: &str,
    panels: &[&Plot],
    (width, height): (u32, u32),
    shared_x: bool,
    captions: bool,
) -> Result<String> {
    let invalid = |reason: String| ReportError::InvalidFigure {
        figure: title.to_string(),
        reason,
    };
    let Some(bottom) = panels.last() else {
        return Err(invalid("it has no panels; add at least one plot".into()));
    };
    let count = panels.len() as u32;
    if !(MIN_WIDTH..=MAX_SIDE).contains(&width)
        || height > MAX_SIDE
        || height < MIN_PANEL_HEIGHT.saturating_mul(count)
    {
        return Err(invalid(format!(
            "size {width} x {height} px for {count} panel(s) is out of bounds; the width must be \
             {MIN_WIDTH}..={MAX_SIDE} px and the height at least {MIN_PANEL_HEIGHT} px per panel \
             (at most {MAX_SIDE} px)"
        )));
    }

    let prepared: Vec<Panel<'_>> = panels
        .iter()
        .map(|plot| prepare(plot, if shared_x { &bottom.x } else { &plot.x }))
        .collect::<Result<_>>()?;

    // Ranges first: they do not depend on the layout.
    let shared_range = if shared_x {
        let union = prepared
            .iter()
            .filter_map(|p| p.x_data)
            .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)));
        Some(axis_range(&bottom.x, "x", union, 0.0, bottom.title())?)
    } else {
        None
    };
    let mut ranges = Vec::with_capacity(prepared.len());
    for panel in &prepared {
        let x = match shared_range {
            Some(range) => range,
            None => axis_range(panel.x_axis, "x", panel.x_data, 0.0, panel.plot.title())?,
        };
        let y = axis_range(
            &panel.plot.y,
            "y",
            panel.y_data,
            Y_PADDING,
            panel.plot.title(),
        )?;
        ranges.push((x, y));
    }

    let title_height = if title.is_empty() { 8 } else { 44 };
    let panel_height = (height - title_height.min(height)) / count;
    let mut layouts = Vec::with_capacity(prepared.len());
    for (index, (panel, (x, y))) in prepared.iter().zip(&ranges).enumerate() {
        let caption =
            (captions && !panel.plot.title.is_empty()).then(|| svg_text(&panel.plot.title));
        let x_labels = !shared_x || index + 1 == prepared.len();
        let x_area = if x_labels { 48 } else { 6 };
        let caption_height = if caption.is_some() { 28 } else { 0 };
        let plot_height = panel_height
            .saturating_sub(caption_height + x_area + MARGIN_TOP + MARGIN_BOTTOM)
            .max(40);
        let y_ticks = ticks(
            panel.plot.y.scale,
            y.0,
            y.1,
            (plot_height / 36) as usize,
            panel.plot.y.tick_step,
        );
        layouts.push(Layout {
            x: *x,
            y: *y,
            x_ticks: Ticks {
                major: Vec::new(),
                labels: Vec::new(),
                minor: Vec::new(),
            },
            y_ticks,
            x_labels,
            x_area,
            caption,
        });
    }
    // One y label area for all panels, so stacked plots line up.
    let widest = layouts
        .iter()
        .flat_map(|l| &l.y_ticks.labels)
        .map(|label| label.chars().count() as u32)
        .max()
        .unwrap_or(1);
    let y_area = widest * CHAR_WIDTH + 16 + 24;
    let plot_width = width
        .saturating_sub(y_area + MARGIN_LEFT + MARGIN_RIGHT)
        .max(60);
    for (layout, panel) in layouts.iter_mut().zip(&prepared) {
        layout.x_ticks = ticks(
            panel.x_axis.scale,
            layout.x.0,
            layout.x.1,
            (plot_width / 90) as usize,
            panel.x_axis.tick_step,
        );
    }

    let draw_error = |error: &dyn std::fmt::Display| ReportError::Draw {
        figure: title.to_string(),
        message: error.to_string(),
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| draw_error(&e))?;
        let body = if title.is_empty() {
            root.margin(title_height, 0, 0, 0)
        } else {
            root.titled(
                &svg_text(title),
                ("sans-serif", TITLE_FONT).into_font().color(&BLACK),
            )
            .map_err(|e| draw_error(&e))?
        };
        let areas = body.split_evenly((prepared.len(), 1));
        for ((area, panel), layout) in areas.iter().zip(&prepared).zip(layouts) {
            draw_panel(area, panel, layout, y_area).map_err(|e| draw_error(&e))?;
        }
        root.present().map_err(|e| draw_error(&e))?;
    }
    Ok(svg)
}

/// Checks a plot's input and transforms its data to axis space.
fn prepare<'a>(plot: &'a Plot, x_axis: &'a Axis) -> Result<Panel<'a>> {
    for series in &plot.series {
        if series.x.len() != series.y.len() {
            return Err(ReportError::SeriesLength {
                plot: plot.title.clone(),
                series: series.name.clone(),
                x_len: series.x.len(),
                y_len: series.y.len(),
            });
        }
    }
    check_axis(x_axis, "x", &plot.title)?;
    check_axis(&plot.y, "y", &plot.title)?;

    let (x_scale, y_scale) = (x_axis.scale, plot.y.scale);
    let points: Vec<Points> = plot
        .series
        .iter()
        .map(|s| {
            s.x.iter()
                .zip(&s.y)
                .map(|(&x, &y)| Some((to_axis(x_scale, x)?, to_axis(y_scale, y)?)))
                .collect()
        })
        .collect();
    let mut x_data = extent(points.iter().flatten().flatten().map(|p| p.0));
    let mut y_data = extent(points.iter().flatten().flatten().map(|p| p.1));
    for line in plot.references.iter().filter(|r| r.keep_visible) {
        match line.placement {
            Placement::Vertical(x) => {
                x_data = widen(x_data, to_axis(x_scale, x));
            }
            Placement::Horizontal(y) => {
                y_data = widen(y_data, to_axis(y_scale, y));
            }
        }
    }
    Ok(Panel {
        plot,
        x_axis,
        points,
        x_data,
        y_data,
    })
}

fn check_axis(axis: &Axis, name: &'static str, plot: &str) -> Result<()> {
    let invalid = |reason: String| ReportError::InvalidAxis {
        plot: plot.to_string(),
        axis: name,
        reason,
    };
    if let Some((min, max)) = axis.range {
        if !(min.is_finite() && max.is_finite() && min < max) {
            return Err(invalid(format!(
                "range {min}..{max} is empty or not finite; give finite min < max"
            )));
        }
        if axis.scale == Scale::Log10 && min <= 0.0 {
            return Err(invalid(format!(
                "range {min}..{max} reaches zero or below, which a log10 axis cannot show; give \
                 min > 0 or use a linear axis"
            )));
        }
    }
    if let Some(step) = axis.tick_step {
        if !(step.is_finite() && step > 0.0) {
            return Err(invalid(format!(
                "tick step {step} must be positive and finite"
            )));
        }
    }
    Ok(())
}

fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |range, v| match range {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

fn widen(range: Option<(f64, f64)>, value: Option<f64>) -> Option<(f64, f64)> {
    match (range, value) {
        (Some((lo, hi)), Some(v)) => Some((lo.min(v), hi.max(v))),
        (None, Some(v)) => Some((v, v)),
        (range, None) => range,
    }
}

/// The axis-space range: the explicit one, or the data's with padding, or a
/// default when there is no data. Never empty.
fn axis_range(
    axis: &Axis,
    name: &'static str,
    data: Option<(f64, f64)>,
    padding: f64,
    plot: &str,
) -> Result<(f64, f64)> {
    if let Some((min, max)) = axis.range {
        return match (to_axis(axis.scale, min), to_axis(axis.scale, max)) {
            (Some(lo), Some(hi)) if lo < hi => Ok((lo, hi)),
            _ => Err(ReportError::InvalidAxis {
                plot: plot.to_string(),
                axis: name,
                reason: format!("range {min}..{max} cannot be shown on this axis"),
            }),
        };
    }
    let Some((lo, hi)) = data else {
        return Ok((0.0, 1.0));
    };
    let span = hi - lo;
    let magnitude = lo.abs().max(hi.abs());
    let resolvable = span > magnitude * 1e-12;
    if !resolvable {
        // Constant data (or differences below what a label could show).
        let middle = lo / 2.0 + hi / 2.0;
        let half = match axis.scale {
            Scale::Log10 => 0.5,
            Scale::Linear if middle == 0.0 => 1.0,
            Scale::Linear => middle.abs() * 0.1,
        };
        return Ok(((middle - half).max(f64::MIN), (middle + half).min(f64::MAX)));
    }
    let (padded_lo, padded_hi) = (lo - span * padding, hi + span * padding);
    if padded_lo.is_finite() && padded_hi.is_finite() {
        Ok((padded_lo, padded_hi))
    } else {
        Ok((lo, hi))
    }
}

/// Text for an SVG `<text>`: one line, no characters XML forbids.
fn svg_text(text: &str) -> String {
    single_line(text)
        .chars()
        .map(|c| match c {
            '\u{FFFE}' | '\u{FFFF}' => '\u{FFFD}',
            c => c,
        })
        .collect()
}

fn rgb(color: Color) -> RGBColor {
    RGBColor(color.r, color.g, color.b)
}

fn draw_panel<'b>(
    area: &DrawingArea<SVGBackend<'b>, Shift>,
    panel: &Panel<'_>,
    layout: Layout,
    y_area: u32,
) -> std::result::Result<(), DrawingAreaErrorKind<std::io::Error>> {
    let plot = panel.plot;
    let (x, y) = (layout.x, layout.y);
    let x_major = layout.x_ticks.major.len();
    let y_major = layout.y_ticks.major.len();

    let mut builder = ChartBuilder::on(area);
    builder
        .margin_top(MARGIN_TOP)
        .margin_bottom(MARGIN_BOTTOM)
        .margin_left(MARGIN_LEFT)
        .margin_right(MARGIN_RIGHT)
        .x_label_area_size(layout.x_area)
        .y_label_area_size(y_area);
    if let Some(caption) = &layout.caption {
        builder.caption(caption, ("sans-serif", CAPTION_FONT));
    }
    let mut chart = builder.build_cartesian_2d(
        AxisCoord::new(x.0, x.1, layout.x_ticks, layout.x_labels),
        AxisCoord::new(y.0, y.1, layout.y_ticks, true),
    )?;

    let label_font = ("sans-serif", LABEL_FONT)
        .into_font()
        .color(&BLACK.mix(0.85));
    let x_description = svg_text(&panel.x_axis.description());
    let y_description = svg_text(&plot.y.description());
    let mut mesh = chart.configure_mesh();
    mesh.x_labels(x_major.max(1))
        .y_labels(y_major.max(1))
        .bold_line_style(BLACK.mix(0.16))
        .light_line_style(BLACK.mix(0.06))
        .axis_style(BLACK.mix(0.75))
        .label_style(label_font)
        .axis_desc_style(("sans-serif", DESCRIPTION_FONT).into_font().color(&BLACK))
        .y_desc(y_description);
    if layout.x_labels {
        mesh.x_desc(x_description);
    } else {
        mesh.disable_x_axis();
    }
    mesh.draw()?;

    // Frame.
    chart.plotting_area().draw(&Rectangle::new(
        [(x.0, y.0), (x.1, y.1)],
        BLACK.mix(0.75).stroke_width(1),
    ))?;

    draw_references(&mut chart, panel, (x, y))?;

    let bounds = Bounds {
        x_lo: x.0,
        x_hi: x.1,
        y_lo: y.0,
        y_hi: y.1,
    };
    let mut named = 0;
    for (index, (series, points)) in plot.series.iter().zip(&panel.points).enumerate() {
        let color = rgb(series.color.unwrap_or_else(|| Color::series(index)));
        let has_data = points.iter().any(Option::is_some);
        let name = if series.name.is_empty() {
            None
        } else if has_data {
            Some(svg_text(&series.name))
        } else {
            Some(format!("{} (no data)", svg_text(&series.name)))
        };
        let mut legend_pending = name.is_some();
        named += usize::from(legend_pending);

        if series.line {
            for line in clip_polyline(points, &bounds) {
                let annotation = chart.draw_series(LineSeries::new(line, color.stroke_width(2)))?;
                if legend_pending {
                    legend_pending = false;
                    label(annotation, name.clone(), series, color);
                }
            }
        }
        let inside = |p: &&(f64, f64)| bounds.contains(**p);
        let marked: Vec<(f64, f64)> = match series.marker {
            Some(_) => points.iter().flatten().filter(inside).copied().collect(),
            // Points without a neighbour would be invisible on a line.
            None => isolated(points)
                .into_iter()
                .filter(|p| bounds.contains(*p))
                .collect(),
        };
        if !marked.is_empty() || legend_pending {
            let fill = color.filled();
            let points = marked.iter().copied();
            let annotation = match series.marker.unwrap_or(Marker::Circle) {
                Marker::Circle => chart.draw_series(points.map(|p| Circle::new(p, 3, fill)))?,
                Marker::Square => chart.draw_series(
                    points.map(|p| EmptyElement::at(p) + Rectangle::new([(-3, -3), (3, 3)], fill)),
                )?,
                Marker::Triangle => {
                    chart.draw_series(points.map(|p| TriangleMarker::new(p, 4, fill)))?
                }
                Marker::Cross => {
                    chart.draw_series(points.map(|p| Cross::new(p, 3, color.stroke_width(2))))?
                }
            };
            if legend_pending {
                label(annotation, name, series, color);
            }
        }
    }

    if !has_points(panel) {
        chart.plotting_area().draw(&Text::new(
            "no data",
            (x.0 / 2.0 + x.1 / 2.0, y.0 / 2.0 + y.1 / 2.0),
            ("sans-serif", DESCRIPTION_FONT)
                .into_font()
                .color(&BLACK.mix(0.5))
                .pos(Pos::new(HPos::Center, VPos::Center)),
        ))?;
    }

    let position = match plot.legend {
        LegendPosition::UpperLeft => Some(SeriesLabelPosition::UpperLeft),
        LegendPosition::UpperRight => Some(SeriesLabelPosition::UpperRight),
        LegendPosition::LowerLeft => Some(SeriesLabelPosition::LowerLeft),
        LegendPosition::LowerRight => Some(SeriesLabelPosition::LowerRight),
        LegendPosition::Hidden => None,
    };
    if let Some(position) = position.filter(|_| named > 0) {
        chart
            .configure_series_labels()
            .position(position)
            .margin(10)
            .legend_area_size(28)
            .label_font(("sans-serif", LABEL_FONT).into_font().color(&BLACK))
            .background_style(WHITE.mix(0.88))
            .border_style(BLACK.mix(0.35))
            .draw()?;
    }
    Ok(())
}

fn has_points(panel: &Panel<'_>) -> bool {
    panel.points.iter().flatten().any(Option::is_some)
}

/// Attaches the legend entry (line and/or marker) to a drawn series.
fn label(
    annotation: &mut SeriesAnno<'_, SVGBackend<'_>>,
    name: Option<String>,
    series: &Series,
    color: RGBColor,
) {
    let Some(name) = name else {
        return;
    };
    let line = series.line;
    let marker = series.marker;
    annotation.label(name).legend(move |at| LegendGlyph {
        at,
        line: line.then(|| color.stroke_width(2)),
        marker: marker.map(|m| (m, color)),
    });
}

/// A legend entry's symbol: a short line and/or a marker, drawn in pixels.
///
/// (A composed `plotters` element would carry the backend type, whose
/// borrowed lifetime the legend API cannot accept.)
struct LegendGlyph {
    at: (i32, i32),
    line: Option<ShapeStyle>,
    marker: Option<(Marker, RGBColor)>,
}

impl<'a> PointCollection<'a, (i32, i32)> for &'a LegendGlyph {
    type Point = &'a (i32, i32);
    type IntoIter = std::iter::Once<&'a (i32, i32)>;

    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<DB: DrawingBackend> Drawable<DB> for LegendGlyph {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut points: I,
        backend: &mut DB,
        _parent_dim: (u32, u32),
    ) -> std::result::Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = points.next() else {
            return Ok(());
        };
        if let Some(style) = &self.line {
            backend.draw_line((x, y), (x + 20, y), style)?;
        }
        if let Some((marker, color)) = self.marker {
            let fill = color.filled();
            let (cx, cy) = (x + 10, y);
            match marker {
                Marker::Circle => backend.draw_circle((cx, cy), 3, &fill, true)?,
                Marker::Square => {
                    backend.draw_rect((cx - 3, cy - 3), (cx + 3, cy + 3), &fill, true)?
                }
                Marker::Triangle => {
                    backend.fill_polygon(
                        vec![(cx, cy - 4), (cx + 4, cy + 3), (cx - 4, cy + 3)],
                        &fill,
                    )?;
                }
                Marker::Cross => {
                    let stroke = color.stroke_width(2);
                    backend.draw_line((cx - 3, cy - 3), (cx + 3, cy + 3), &stroke)?;
                    backend.draw_line((cx - 3, cy + 3), (cx + 3, cy - 3), &stroke)?;
                }
            }
        }
        Ok(())
    }
}

fn draw_references(
    chart: &mut Chart<'_, '_>,
    panel: &Panel<'_>,
    (x, y): ((f64, f64), (f64, f64)),
) -> std::result::Result<(), DrawingAreaErrorKind<std::io::Error>> {
    let style = RGBColor(0x55, 0x55, 0x55).stroke_width(1);
    let font = ("sans-serif", NOTE_FONT)
        .into_font()
        .color(&RGBColor(0x44, 0x44, 0x44));
    for line in &panel.plot.references {
        let (ends, anchor, offset, pos) = match line.placement {
            Placement::Horizontal(value) => {
                let Some(v) = to_axis(panel.plot.y.scale, value).filter(|v| *v >= y.0 && *v <= y.1)
                else {
                    continue;
                };
                (
                    [(x.0, v), (x.1, v)],
                    (x.1, v),
                    (-6, -3),
                    Pos::new(HPos::Right, VPos::Bottom),
                )
            }
            Placement::Vertical(value) => {
                let Some(u) = to_axis(panel.x_axis.scale, value).filter(|u| *u >= x.0 && *u <= x.1)
                else {
                    continue;
                };
                (
                    [(u, y.0), (u, y.1)],
                    (u, y.1),
                    (4, 4),
                    Pos::new(HPos::Left, VPos::Top),
                )
            }
        };
        chart.draw_series(DashedLineSeries::new(ends, 6, 4, style))?;
        if let Some(text) = line.label.as_deref().filter(|t| !t.is_empty()) {
            let text: Cow<'_, str> = Cow::Owned(svg_text(text));
            chart.plotting_area().draw(
                &(EmptyElement::at(anchor) + Text::new(text, offset, font.clone().pos(pos))),
            )?;
        }
    }
    Ok(())
}

/// The drawable box, in axis space.
struct Bounds {
    x_lo: f64,
    x_hi: f64,
    y_lo: f64,
    y_hi: f64,
}

impl Bounds {
    fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x_lo && x <= self.x_hi && y >= self.y_lo && y <= self.y_hi
    }

    /// Liang–Barsky: the part of segment `a`–`b` inside the box.
    fn clip(&self, a: (f64, f64), b: (f64, f64)) -> Option<Clipped> {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let mut t0 = 0.0_f64;
        let mut t1 = 1.0_f64;
        for (p, q) in [
            (-dx, a.0 - self.x_lo),
            (dx, self.x_hi - a.0),
            (-dy, a.1 - self.y_lo),
            (dy, self.y_hi - a.1),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    if r > t1 {
                        return None;
                    }
                    t0 = t0.max(r);
                } else {
                    if r < t0 {
                        return None;
                    }
                    t1 = t1.min(r);
                }
            }
        }
        if t0 > t1 || t0.is_nan() || t1.is_nan() {
            return None;
        }
        let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
        Some(Clipped {
            start: at(t0),
            end: at(t1),
            cut_start: t0 > 0.0,
            cut_end: t1 < 1.0,
        })
    }
}

/// The visible part of a segment, and whether each end was cut.
struct Clipped {
    start: (f64, f64),
    end: (f64, f64),
    cut_start: bool,
    cut_end: bool,
}

/// Splits a series into polylines inside `bounds`, breaking at missing
/// points and where the line leaves the box.
fn clip_polyline(points: &[Option<(f64, f64)>], bounds: &Bounds) -> Vec<Vec<(f64, f64)>> {
    let mut lines = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let mut flush = |current: &mut Vec<(f64, f64)>| {
        if current.len() >= 2 {
            lines.push(std::mem::take(current));
        } else {
            current.clear();
        }
    };
    for pair in points.windows(2) {
        match (pair[0], pair[1]) {
            (Some(a), Some(b)) => match bounds.clip(a, b) {
                Some(clipped) => {
                    if clipped.cut_start || current.is_empty() {
                        flush(&mut current);
                        current.push(clipped.start);
                    }
                    current.push(clipped.end);
                    if clipped.cut_end {
                        flush(&mut current);
                    }
                }
                None => flush(&mut current),
            },
            _ => flush(&mut current),
        }
    }
    flush(&mut current);
    lines
}

/// Valid points whose neighbours are both missing.
fn isolated(points: &[Option<(f64, f64)>]) -> Vec<(f64, f64)> {
    (0..points.len())
        .filter_map(|i| {
            let before = i > 0 && points[i - 1].is_some();
            let after = i + 1 < points.len() && points[i + 1].is_some();
            points[i].filter(|_| !before && !after)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_breaks_lines_at_the_box_and_at_gaps() {
        let bounds = Bounds {
            x_lo: 0.0,
            x_hi: 10.0,
            y_lo: 0.0,
            y_hi: 1.0,
        };
        let points = vec![
            Some((0.0, 0.5)),
            Some((1.0, 0.5)),
            Some((2.0, 3.0)), // leaves the box upwards
            Some((3.0, 0.5)), // comes back
            None,
            Some((5.0, 0.5)),
            Some((6.0, 0.5)),
        ];
        let lines = clip_polyline(&points, &bounds);
        assert_eq!(lines.len(), 3, "{lines:?}");
        assert_eq!(lines[0][0], (0.0, 0.5));
        assert!((lines[0][2].1 - 1.0).abs() < 1e-12);
        assert_eq!(lines[2], vec![(5.0, 0.5), (6.0, 0.5)]);
        assert_eq!(isolated(&[None, Some((1.0, 1.0)), None]), vec![(1.0, 1.0)]);
    }
}
