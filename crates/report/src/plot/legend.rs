//! Legend layout: the box's size, where it goes, and drawing it.
//!
//! [`LegendPosition::Auto`] tries the four inner corners of the plotting area
//! and takes the first (upper right, upper left, lower right, lower left) whose
//! box covers no drawn point, line segment or reference-line label, in pixel
//! space. When every corner covers something the legend goes outside: to the
//! right of the plotting area (which narrows to make room) or, when that would
//! take more than [`MAX_SIDE_FRACTION`] of the width, below it in columns.
//!
//! Everything here is in pixels of the panel's drawing area (the area below
//! its caption), with y growing downwards.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::Color as _;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::labels;
use super::render::{Bounds, LABEL_FONT, LegendGlyph, Panel, clip_polyline, svg_text};
use super::{Color, LegendPosition, Marker};

/// Padding inside the box, px.
const PAD: i32 = 6;
/// Height of one entry, px.
const ROW: i32 = 18;
/// Width of an entry's symbol plus the gap before its text, px.
const GLYPH: i32 = 28;
/// Gap between columns of a legend below the plot, px.
const COLUMN_GAP: i32 = 16;
/// Distance of an inner legend from the frame, px.
const INSET: i32 = 8;
/// Gap between the frame and an outside legend, px.
pub(super) const OUTSIDE_GAP: i32 = 14;
/// An obstacle this close to the box (px) counts as covered: half a line width
/// plus a marker's radius.
const CLEARANCE: f64 = 4.0;
/// The largest fraction of the width a legend to the right may take.
pub(super) const MAX_SIDE_FRACTION: f64 = 0.34;
/// The legend background's opacity (also how tests find the box in the SVG).
pub(super) const FILL_OPACITY: f64 = 0.92;
/// Font size of the legend text as given to `plotters`, px.
const FONT: f64 = LABEL_FONT;

/// A rectangle in pixels: `x0 <= x1`, `y0 <= y1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Rect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl Rect {
    pub(super) fn at(x0: i32, y0: i32, (w, h): (i32, i32)) -> Self {
        Rect {
            x0,
            y0,
            x1: x0 + w,
            y1: y0 + h,
        }
    }

    pub(super) fn overlaps(&self, other: &Rect) -> bool {
        self.x0 < other.x1 && other.x0 < self.x1 && self.y0 < other.y1 && other.y0 < self.y1
    }
}

/// The plotting area of a panel, in pixels, and the axis-space box it shows.
#[derive(Debug, Clone, Copy)]
pub(super) struct Frame {
    pub left: i32,
    pub top: i32,
    pub right: i32,
    pub bottom: i32,
    pub x: (f64, f64),
    pub y: (f64, f64),
}

impl Frame {
    /// Axis-space coordinates of pixel `(px, py)`.
    fn axis_at(&self, px: f64, py: f64) -> (f64, f64) {
        let fx = (px - f64::from(self.left)) / f64::from((self.right - self.left).max(1));
        let fy = (f64::from(self.bottom) - py) / f64::from((self.bottom - self.top).max(1));
        (
            self.x.0 + fx * (self.x.1 - self.x.0),
            self.y.0 + fy * (self.y.1 - self.y.0),
        )
    }

    /// Pixel coordinates of axis-space point `(u, v)`.
    pub(super) fn pixel_at(&self, (u, v): (f64, f64)) -> (f64, f64) {
        let fx = (u - self.x.0) / (self.x.1 - self.x.0);
        let fy = (v - self.y.0) / (self.y.1 - self.y.0);
        (
            f64::from(self.left) + fx * f64::from(self.right - self.left),
            f64::from(self.bottom) - fy * f64::from(self.bottom - self.top),
        )
    }

    /// The axis-space box of pixel rectangle `rect` grown by `margin` px.
    fn bounds_of(&self, rect: &Rect, margin: f64) -> Bounds {
        let (x_lo, y_hi) = self.axis_at(f64::from(rect.x0) - margin, f64::from(rect.y0) - margin);
        let (x_hi, y_lo) = self.axis_at(f64::from(rect.x1) + margin, f64::from(rect.y1) + margin);
        Bounds {
            x_lo,
            x_hi,
            y_lo,
            y_hi,
        }
    }
}

/// One legend entry: name and symbol.
#[derive(Debug, Clone)]
pub(super) struct Entry {
    pub name: String,
    pub color: Color,
    pub line: bool,
    pub marker: Option<Marker>,
}

/// The legend entries of a plot: its named series, in drawing order.
pub(super) fn entries(panel: &Panel<'_>) -> Vec<Entry> {
    panel
        .plot
        .series
        .iter()
        .zip(&panel.points)
        .enumerate()
        .filter(|(_, (series, _))| !series.name.is_empty())
        .map(|(index, (series, points))| {
            let name = svg_text(&series.name);
            let name = if points.iter().any(Option::is_some) {
                name
            } else {
                format!("{name} (no data)")
            };
            Entry {
                name,
                color: series.color.unwrap_or_else(|| Color::series(index)),
                line: series.line,
                marker: series.marker.or((!series.line).then_some(Marker::Circle)),
            }
        })
        .collect()
}

/// Estimated width of `text` in pixels at font size `size` (as given to
/// `plotters`, which writes `size / 1.24`): per-character widths of a typical
/// sans-serif face, rounded up, so the box is never too narrow.
pub(super) fn text_width(text: &str, size: f64) -> i32 {
    let em = size / 1.24;
    let ems: f64 = text
        .chars()
        .map(|c| match c {
            ' ' => 0.32,
            '.' | ',' | ':' | ';' | '|' | 'i' | 'j' | 'l' | '!' | '\'' | 'I' => 0.3,
            'f' | 't' | 'r' | '(' | ')' | '[' | ']' | '-' | '/' => 0.42,
            'm' | 'w' | 'M' | 'W' => 0.92,
            c if c.is_ascii_uppercase() => 0.72,
            c if c.is_ascii_digit() => 0.64,
            c if c.is_ascii() => 0.6,
            _ => 0.75,
        })
        .sum();
    (ems * em).ceil() as i32 + 2
}

/// A legend's box size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Shape {
    pub width: i32,
    pub height: i32,
}

/// The box of `entries` in `columns` columns.
pub(super) fn shape(entries: &[Entry], columns: usize) -> Shape {
    let columns = columns.clamp(1, entries.len().max(1));
    let widest = entries
        .iter()
        .map(|e| text_width(&e.name, FONT))
        .max()
        .unwrap_or(0);
    let column = GLYPH + widest;
    let rows = entries.len().div_ceil(columns) as i32;
    Shape {
        width: 2 * PAD + column * columns as i32 + COLUMN_GAP * (columns as i32 - 1),
        height: 2 * PAD + rows * ROW,
    }
}

/// The most columns of `entries` that fit in `width` px.
pub(super) fn columns_within(entries: &[Entry], width: i32) -> usize {
    (1..=entries.len().max(1))
        .rev()
        .find(|&c| shape(entries, c).width <= width)
        .unwrap_or(1)
}

/// How many obstacles (drawn points, line segments, reference labels) the
/// pixel rectangle `rect` covers.
pub(super) fn covered(panel: &Panel<'_>, frame: &Frame, rect: &Rect) -> usize {
    let legend = frame.bounds_of(rect, CLEARANCE);
    let visible = Bounds {
        x_lo: frame.x.0,
        x_hi: frame.x.1,
        y_lo: frame.y.0,
        y_hi: frame.y.1,
    };
    let mut count = 0;
    for (series, points) in panel.plot.series.iter().zip(&panel.points) {
        count += points
            .iter()
            .flatten()
            .filter(|p| visible.contains(**p) && legend.contains(**p))
            .count();
        if series.line {
            for line in clip_polyline(points, &visible) {
                count += line
                    .windows(2)
                    .filter(|s| legend.clip(s[0], s[1]).is_some())
                    .count();
            }
        }
    }
    count
        + labels::place(panel, frame)
            .iter()
            .filter(|label| label.rect.overlaps(rect))
            .count()
}

/// The box of a `size` legend in each inner corner of `frame`, in the order of
/// preference, or only the requested corner.
fn corners(frame: &Frame, size: (i32, i32), position: LegendPosition) -> Vec<Rect> {
    let (w, h) = size;
    let left = frame.left + INSET;
    let right = frame.right - INSET - w;
    let top = frame.top + INSET;
    let bottom = frame.bottom - INSET - h;
    let upper_right = Rect::at(right, top, size);
    let upper_left = Rect::at(left, top, size);
    let lower_right = Rect::at(right, bottom, size);
    let lower_left = Rect::at(left, bottom, size);
    match position {
        LegendPosition::UpperRight => vec![upper_right],
        LegendPosition::UpperLeft => vec![upper_left],
        LegendPosition::LowerRight => vec![lower_right],
        LegendPosition::LowerLeft => vec![lower_left],
        LegendPosition::Auto | LegendPosition::Outside | LegendPosition::Hidden => {
            vec![upper_right, upper_left, lower_right, lower_left]
        }
    }
}

/// Whether a box fits inside the frame with its inset.
fn fits(frame: &Frame, size: (i32, i32)) -> bool {
    size.0 + 2 * INSET <= frame.right - frame.left && size.1 + 2 * INSET <= frame.bottom - frame.top
}

/// The spot for a one-column legend of `size` in `frame`: an explicit corner as
/// asked; otherwise the first free corner, or outside (`None`) when each corner
/// covers something (or [`LegendPosition::Outside`] was asked for).
pub(super) fn inner_spot(
    panel: &Panel<'_>,
    frame: &Frame,
    size: (i32, i32),
    position: LegendPosition,
) -> Option<Rect> {
    let candidates = corners(frame, size, position);
    match position {
        LegendPosition::Outside | LegendPosition::Hidden => None,
        LegendPosition::Auto => {
            if !fits(frame, size) {
                return None;
            }
            candidates
                .into_iter()
                .find(|rect| covered(panel, frame, rect) == 0)
        }
        _ => candidates.into_iter().next(),
    }
}

/// Draws the legend box with its entries at `rect`, `columns` wide.
pub(super) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    rect: Rect,
    entries: &[Entry],
    columns: usize,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    area.draw(&Rectangle::new(
        [(rect.x0, rect.y0), (rect.x1, rect.y1)],
        WHITE.mix(FILL_OPACITY).filled(),
    ))?;
    area.draw(&Rectangle::new(
        [(rect.x0, rect.y0), (rect.x1, rect.y1)],
        BLACK.mix(0.35).stroke_width(1),
    ))?;
    let columns = columns.max(1);
    let widest = entries
        .iter()
        .map(|e| text_width(&e.name, FONT))
        .max()
        .unwrap_or(0);
    let column = GLYPH + widest + COLUMN_GAP;
    let font = ("sans-serif", FONT)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (i, entry) in entries.iter().enumerate() {
        let (row, col) = ((i / columns) as i32, (i % columns) as i32);
        let x = rect.x0 + PAD + col * column;
        let y = rect.y0 + PAD + row * ROW + ROW / 2;
        let color = RGBColor(entry.color.r, entry.color.g, entry.color.b);
        area.draw(&LegendGlyph {
            at: (x + 2, y),
            line: entry.line.then(|| color.stroke_width(2)),
            marker: entry.marker.map(|m| (m, color)),
        })?;
        area.draw(&Text::new(entry.name.clone(), (x + GLYPH, y), font.clone()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_width_grows_with_the_text_and_the_font() {
        assert!(text_width("mode 10", LABEL_FONT) > text_width("mode 1", LABEL_FONT));
        assert!(text_width("x", 24.0) > text_width("x", 12.0));
        // About 6.5 px per character of ordinary text at the label font.
        let w = text_width("inner 180 deg", LABEL_FONT);
        assert!((70..=100).contains(&w), "{w}");
    }

    #[test]
    fn columns_fit_the_width() {
        let entry = |n: &str| Entry {
            name: n.into(),
            color: Color::series(0),
            line: true,
            marker: None,
        };
        let entries: Vec<Entry> = (0..8).map(|i| entry(&format!("coil {i}"))).collect();
        let one = shape(&entries, 1);
        assert_eq!(one.height, 2 * PAD + 8 * ROW);
        let c = columns_within(&entries, 3 * one.width);
        assert!(c >= 2 && shape(&entries, c).width <= 3 * one.width);
        assert_eq!(columns_within(&entries, 10), 1);
    }
}
