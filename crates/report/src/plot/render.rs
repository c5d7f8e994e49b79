//! Drawing plots and figures into an SVG string with `plotters`.

use plotters::coord::Shift;
use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters::style::Color as _;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendCoord, DrawingErrorKind};

use super::ticks::{AxisCoord, Ticks, ticks, to_axis};
use super::{Axis, Color, LegendPosition, Marker, Placement, Plot, Scale};
use super::{labels, legend};
use crate::error::{ReportError, Result};
use crate::text::single_line;

/// Font sizes as given to `plotters`, which writes `size / 1.24` into the SVG.
const TITLE_FONT: f64 = 24.0;
const CAPTION_FONT: f64 = 19.0;
pub(super) const LABEL_FONT: f64 = 15.0;
const DESCRIPTION_FONT: f64 = 16.0;
pub(super) const NOTE_FONT: f64 = 14.0;
/// Average width of a tick-label character, in pixels.
const CHAR_WIDTH: u32 = 7;
/// Fraction of the data span added above and below on y axes.
const Y_PADDING: f64 = 0.05;

const MARGIN_TOP: u32 = 12;
/// Space above a panel's caption, px.
const CAPTION_GAP: u32 = 6;
const MARGIN_BOTTOM: u32 = 6;
const MARGIN_LEFT: u32 = 8;
const MARGIN_RIGHT: u32 = 24;

const MIN_WIDTH: u32 = 320;
const MIN_PANEL_HEIGHT: u32 = 160;
const MAX_SIDE: u32 = 20_000;

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<AxisCoord, AxisCoord>>;
type Points = Vec<Option<(f64, f64)>>;

/// One plot's data, transformed to axis space.
pub(super) struct Panel<'a> {
    pub(super) plot: &'a Plot,
    pub(super) x_axis: &'a Axis,
    /// Per series, each point in axis space or `None` where it cannot be shown.
    pub(super) points: Vec<Points>,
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
    legend: Option<LegendPlan>,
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
            legend: None,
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
        let mut areas = Vec::with_capacity(prepared.len());
        for (area, layout) in body.split_evenly((prepared.len(), 1)).iter().zip(&layouts) {
            areas.push(match &layout.caption {
                Some(caption) => area
                    .margin(CAPTION_GAP, 0, 0, 0)
                    .titled(
                        caption,
                        ("sans-serif", CAPTION_FONT).into_font().color(&BLACK),
                    )
                    .map_err(|e| draw_error(&e))?,
                None => area.clone(),
            });
        }
        let sizes: Vec<(u32, u32)> = areas.iter().map(DrawingArea::dim_in_pixel).collect();
        plan_legends(&prepared, &mut layouts, &sizes, y_area);
        for ((area, panel), mut layout) in areas.iter().zip(&prepared).zip(layouts) {
            let (area_width, area_height) = area.dim_in_pixel();
            let frame = frame(&layout, (area_width, area_height), y_area);
            layout.x_ticks = ticks(
                panel.x_axis.scale,
                layout.x.0,
                layout.x.1,
                ((frame.right - frame.left).max(60) / 90) as usize,
                panel.x_axis.tick_step,
            );
            draw_panel(area, panel, layout, y_area).map_err(|e| draw_error(&e))?;
        }
        root.present().map_err(|e| draw_error(&e))?;
    }
    Ok(svg)
}

/// A panel's legend: its entries and where they go.
struct LegendPlan {
    entries: Vec<legend::Entry>,
    rect: legend::Rect,
    columns: usize,
    /// Pixels taken from the right of the plotting area (shared by all panels
    /// of a figure, so their x axes line up).
    extra_right: i32,
    /// Pixels taken from the bottom of the panel for a legend below.
    extra_bottom: i32,
}

/// The plotting area of a panel with the space its legend takes.
fn frame(layout: &Layout, (width, height): (u32, u32), y_area: u32) -> legend::Frame {
    let (right, bottom) = layout
        .legend
        .as_ref()
        .map_or((0, 0), |l| (l.extra_right, l.extra_bottom));
    frame_with(layout, (width, height), y_area, right, bottom)
}

fn frame_with(
    layout: &Layout,
    (width, height): (u32, u32),
    y_area: u32,
    extra_right: i32,
    extra_bottom: i32,
) -> legend::Frame {
    let signed = |v: u32| i32::try_from(v).unwrap_or(i32::MAX);
    let left = signed(MARGIN_LEFT + y_area);
    let top = signed(MARGIN_TOP);
    let right = (signed(width) - signed(MARGIN_RIGHT) - extra_right).max(left + 60);
    let bottom =
        (signed(height) - signed(MARGIN_BOTTOM + layout.x_area) - extra_bottom).max(top + 40);
    legend::Frame {
        left,
        top,
        right,
        bottom,
        x: layout.x,
        y: layout.y,
    }
}

/// Places every panel's legend (see [`legend`]): inner corners where one is
/// free, else to the right (the same room taken from every panel, so shared x
/// axes stay aligned), else below.
fn plan_legends(panels: &[Panel<'_>], layouts: &mut [Layout], sizes: &[(u32, u32)], y_area: u32) {
    let entries: Vec<Vec<legend::Entry>> = panels
        .iter()
        .map(|p| match p.plot.legend {
            LegendPosition::Hidden => Vec::new(),
            _ => legend::entries(p),
        })
        .collect();
    let shapes: Vec<legend::Shape> = entries.iter().map(|e| legend::shape(e, 1)).collect();
    let side_room = |index: usize| {
        let width = f64::from(sizes[index].0);
        let need = shapes[index].width + legend::OUTSIDE_GAP;
        (f64::from(need) <= legend::MAX_SIDE_FRACTION * width).then_some(need)
    };
    // Grow the room on the right until every panel that needs it has it.
    let mut extra_right = 0;
    let mut inside: Vec<Option<legend::Rect>> = vec![None; panels.len()];
    for _ in 0..4 {
        let mut needed = extra_right;
        for (index, panel) in panels.iter().enumerate() {
            if entries[index].is_empty() {
                continue;
            }
            let frame = frame_with(&layouts[index], sizes[index], y_area, extra_right, 0);
            let size = (shapes[index].width, shapes[index].height);
            inside[index] = legend::inner_spot(panel, &frame, size, panel.plot.legend);
            if inside[index].is_none() {
                if let Some(need) = side_room(index) {
                    needed = needed.max(need);
                }
            }
        }
        if needed == extra_right {
            break;
        }
        extra_right = needed;
    }
    for (index, panel) in panels.iter().enumerate() {
        if entries[index].is_empty() {
            continue;
        }
        let layout = &layouts[index];
        let frame = frame_with(layout, sizes[index], y_area, extra_right, 0);
        let shape = shapes[index];
        let size = (shape.width, shape.height);
        let inner = legend::inner_spot(panel, &frame, size, panel.plot.legend);
        let (rect, columns, extra_bottom) = if let Some(rect) = inner {
            (rect, 1, 0)
        } else if side_room(index).is_some_and(|need| need <= extra_right) {
            let rect = legend::Rect {
                x0: frame.right + legend::OUTSIDE_GAP,
                y0: frame.top,
                x1: frame.right + legend::OUTSIDE_GAP + shape.width,
                y1: frame.top + shape.height,
            };
            (rect, 1, 0)
        } else {
            let columns = legend::columns_within(&entries[index], frame.right - frame.left);
            let below = legend::shape(&entries[index], columns);
            let room = below.height + 4;
            let panel_height = i32::try_from(sizes[index].1).unwrap_or(i32::MAX);
            if f64::from(room) <= 0.4 * f64::from(panel_height) {
                let bottom = panel_height - i32::try_from(MARGIN_BOTTOM).unwrap_or(0) - room;
                let x0 = frame.left + ((frame.right - frame.left - below.width) / 2).max(0);
                let rect = legend::Rect {
                    x0,
                    y0: bottom + 2,
                    x1: x0 + below.width,
                    y1: bottom + 2 + below.height,
                };
                (rect, columns, room)
            } else {
                // No room anywhere: the corner that covers the least.
                let candidates = [
                    LegendPosition::UpperRight,
                    LegendPosition::UpperLeft,
                    LegendPosition::LowerRight,
                    LegendPosition::LowerLeft,
                ];
                let best = candidates
                    .iter()
                    .filter_map(|&p| legend::inner_spot(panel, &frame, size, p))
                    .min_by_key(|rect| legend::covered(panel, &frame, rect));
                match best {
                    Some(rect) => (rect, 1, 0),
                    None => continue,
                }
            }
        };
        layouts[index].legend = Some(LegendPlan {
            entries: entries[index].clone(),
            rect,
            columns,
            extra_right,
            extra_bottom,
        });
    }
    // Panels without a legend still give up the room on the right.
    for layout in layouts.iter_mut() {
        if layout.legend.is_none() && extra_right > 0 {
            layout.legend = Some(LegendPlan {
                entries: Vec::new(),
                rect: legend::Rect {
                    x0: 0,
                    y0: 0,
                    x1: 0,
                    y1: 0,
                },
                columns: 1,
                extra_right,
                extra_bottom: 0,
            });
        }
    }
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
    let (mut padded_lo, padded_hi) = (lo - span * padding, hi + span * padding);
    // Padding never makes a non-negative quantity look as if it could be negative.
    if axis.non_negative && axis.scale == Scale::Linear && lo >= 0.0 && padded_lo < 0.0 {
        padded_lo = 0.0;
    }
    if padded_lo.is_finite() && padded_hi.is_finite() {
        Ok((padded_lo, padded_hi))
    } else {
        Ok((lo, hi))
    }
}

/// Text for an SVG `<text>`: one line, no characters XML forbids.
pub(super) fn svg_text(text: &str) -> String {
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
    let pixels = frame(&layout, area.dim_in_pixel(), y_area);
    let x_major = layout.x_ticks.major.len();
    let y_major = layout.y_ticks.major.len();
    let (extra_right, extra_bottom) = layout.legend.as_ref().map_or((0, 0), |l| {
        (
            u32::try_from(l.extra_right).unwrap_or(0),
            u32::try_from(l.extra_bottom).unwrap_or(0),
        )
    });

    let mut builder = ChartBuilder::on(area);
    builder
        .margin_top(MARGIN_TOP)
        .margin_bottom(MARGIN_BOTTOM + extra_bottom)
        .margin_left(MARGIN_LEFT)
        .margin_right(MARGIN_RIGHT + extra_right)
        .x_label_area_size(layout.x_area)
        .y_label_area_size(y_area);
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
    draw_reference_labels(area, panel, &pixels)?;

    let bounds = Bounds {
        x_lo: x.0,
        x_hi: x.1,
        y_lo: y.0,
        y_hi: y.1,
    };
    for (index, (series, points)) in plot.series.iter().zip(&panel.points).enumerate() {
        let color = rgb(series.color.unwrap_or_else(|| Color::series(index)));
        if series.line {
            let (width, _) = chart.plotting_area().dim_in_pixel();
            for line in clip_polyline(points, &bounds) {
                let line = decimate(line, &bounds, width);
                chart.draw_series(LineSeries::new(line, color.stroke_width(2)))?;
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
        if !marked.is_empty() {
            let fill = color.filled();
            let points = marked.iter().copied();
            match series.marker.unwrap_or(Marker::Circle) {
                Marker::Circle => {
                    chart.draw_series(points.map(|p| Circle::new(p, 3, fill)))?;
                }
                Marker::Square => {
                    chart.draw_series(
                        points.map(|p| {
                            EmptyElement::at(p) + Rectangle::new([(-3, -3), (3, 3)], fill)
                        }),
                    )?;
                }
                Marker::Triangle => {
                    chart.draw_series(points.map(|p| TriangleMarker::new(p, 4, fill)))?;
                }
                Marker::Cross => {
                    chart.draw_series(points.map(|p| Cross::new(p, 3, color.stroke_width(2))))?;
                }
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

    if let Some(plan) = layout.legend.as_ref().filter(|l| !l.entries.is_empty()) {
        legend::draw(area, plan.rect, &plan.entries, plan.columns)?;
    }
    Ok(())
}

fn has_points(panel: &Panel<'_>) -> bool {
    panel.points.iter().flatten().any(Option::is_some)
}

/// A legend entry's symbol: a short line and/or a marker, drawn in pixels.
///
/// (A composed `plotters` element would carry the backend type, whose
/// borrowed lifetime the legend API cannot accept.)
pub(super) struct LegendGlyph {
    pub(super) at: (i32, i32),
    pub(super) line: Option<ShapeStyle>,
    pub(super) marker: Option<(Marker, RGBColor)>,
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

/// The dashed reference lines (labels are drawn by [`draw_reference_labels`]).
fn draw_references(
    chart: &mut Chart<'_, '_>,
    panel: &Panel<'_>,
    (x, y): ((f64, f64), (f64, f64)),
) -> std::result::Result<(), DrawingAreaErrorKind<std::io::Error>> {
    let style = RGBColor(0x55, 0x55, 0x55).stroke_width(1);
    for line in &panel.plot.references {
        let ends = match line.placement {
            Placement::Horizontal(value) => {
                let Some(v) = to_axis(panel.plot.y.scale, value).filter(|v| *v >= y.0 && *v <= y.1)
                else {
                    continue;
                };
                [(x.0, v), (x.1, v)]
            }
            Placement::Vertical(value) => {
                let Some(u) = to_axis(panel.x_axis.scale, value).filter(|u| *u >= x.0 && *u <= x.1)
                else {
                    continue;
                };
                [(u, y.0), (u, y.1)]
            }
        };
        chart.draw_series(DashedLineSeries::new(ends, 6, 4, style))?;
    }
    Ok(())
}

/// The reference-line labels, where [`labels::place`] puts them (clear of the
/// other reference lines and of one another).
fn draw_reference_labels<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel<'_>,
    frame: &legend::Frame,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let font = ("sans-serif", NOTE_FONT)
        .into_font()
        .color(&RGBColor(0x44, 0x44, 0x44))
        .pos(Pos::new(HPos::Left, VPos::Top));
    for label in labels::place(panel, frame) {
        if label.on_line {
            let r = label.rect;
            area.draw(&Rectangle::new(
                [(r.x0 - 2, r.y0), (r.x1 + 2, r.y1)],
                WHITE.filled(),
            ))?;
        }
        area.draw(&Text::new(
            label.text,
            (label.rect.x0, label.rect.y0 + 1),
            font.clone(),
        ))?;
    }
    Ok(())
}

/// The drawable box, in axis space.
pub(super) struct Bounds {
    pub(super) x_lo: f64,
    pub(super) x_hi: f64,
    pub(super) y_lo: f64,
    pub(super) y_hi: f64,
}

impl Bounds {
    pub(super) fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x_lo && x <= self.x_hi && y >= self.y_lo && y <= self.y_hi
    }

    /// Liang–Barsky: the part of segment `a`–`b` inside the box.
    pub(super) fn clip(&self, a: (f64, f64), b: (f64, f64)) -> Option<Clipped> {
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
pub(super) struct Clipped {
    start: (f64, f64),
    end: (f64, f64),
    cut_start: bool,
    cut_end: bool,
}

/// Splits a series into polylines inside `bounds`, breaking at missing
/// points and where the line leaves the box.
pub(super) fn clip_polyline(
    points: &[Option<(f64, f64)>],
    bounds: &Bounds,
) -> Vec<Vec<(f64, f64)>> {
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

/// Columns per pixel of the plotting area in [`decimate`].
const COLUMNS_PER_PIXEL: f64 = 2.0;

/// A polyline with more points than its plot has half-pixel columns, thinned without
/// a visible change: of each run of consecutive points in one column, the first, the
/// lowest, the highest and the last are kept, in their order (a peak or a notch
/// between samples stays drawn). A million-point response otherwise became a 160 MB
/// SVG that no viewer opens.
fn decimate(line: Vec<(f64, f64)>, bounds: &Bounds, width_px: u32) -> Vec<(f64, f64)> {
    let columns = (f64::from(width_px.max(1)) * COLUMNS_PER_PIXEL).max(1.0);
    if (line.len() as f64) <= 4.0 * columns || bounds.x_hi <= bounds.x_lo {
        return line;
    }
    let scale = columns / (bounds.x_hi - bounds.x_lo);
    let column = |x: f64| ((x - bounds.x_lo) * scale).floor();
    let mut out: Vec<(f64, f64)> = Vec::with_capacity((4.0 * columns) as usize + 4);
    let mut run: Vec<(f64, f64)> = Vec::new();
    let flush = |run: &mut Vec<(f64, f64)>, out: &mut Vec<(f64, f64)>| {
        if run.len() <= 4 {
            out.append(run);
            return;
        }
        let by_y = |a: &&(f64, f64), b: &&(f64, f64)| a.1.total_cmp(&b.1);
        let (first, last) = (run[0], run[run.len() - 1]);
        let lo = run.iter().enumerate().min_by(|a, b| by_y(&a.1, &b.1));
        let hi = run.iter().enumerate().max_by(|a, b| by_y(&a.1, &b.1));
        let mut keep = vec![(0, first), (run.len() - 1, last)];
        keep.extend(lo.map(|(i, p)| (i, *p)));
        keep.extend(hi.map(|(i, p)| (i, *p)));
        keep.sort_by_key(|(i, _)| *i);
        keep.dedup_by_key(|(i, _)| *i);
        out.extend(keep.into_iter().map(|(_, p)| p));
        run.clear();
    };
    let mut current = f64::NAN;
    for p in line {
        let c = column(p.0);
        if c != current {
            flush(&mut run, &mut out);
            current = c;
        }
        run.push(p);
    }
    flush(&mut run, &mut out);
    out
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
    fn padding_keeps_non_negative_axes_non_negative() {
        let range = |axis: Axis| axis_range(&axis, "y", Some((0.0, 10.0)), 0.05, "p").unwrap();
        assert_eq!(range(Axis::linear("weight").non_negative()), (0.0, 10.5));
        // A signed quantity that happens to be non-negative keeps its padding.
        assert_eq!(range(Axis::linear("output")), (-0.5, 10.5));
        let negative = axis_range(
            &Axis::linear("w").non_negative(),
            "y",
            Some((-1.0, 1.0)),
            0.05,
            "p",
        )
        .unwrap();
        assert_eq!(negative, (-1.1, 1.1));
    }

    #[test]
    fn decimation_keeps_the_ends_and_extremes_of_every_column() {
        let bounds = Bounds {
            x_lo: 0.0,
            x_hi: 1.0,
            y_lo: -2.0,
            y_hi: 2.0,
        };
        // 100 000 samples of a sine with one sharp spike, on a 100-pixel-wide plot.
        let mut line: Vec<(f64, f64)> = (0..100_000)
            .map(|i| {
                let x = i as f64 / 99_999.0;
                (x, (20.0 * x).sin())
            })
            .collect();
        line[54_321].1 = 1.9;
        let thin = decimate(line.clone(), &bounds, 100);
        assert!(thin.len() <= 4 * 200, "{} points kept", thin.len());
        assert_eq!(thin.first(), line.first());
        assert_eq!(thin.last(), line.last());
        assert!(thin.contains(&line[54_321]), "the spike is kept");
        assert!(thin.windows(2).all(|w| w[0].0 <= w[1].0), "order is kept");
        // A short line is untouched.
        let short: Vec<(f64, f64)> = line.iter().step_by(1000).copied().collect();
        assert_eq!(decimate(short.clone(), &bounds, 100), short);
    }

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
