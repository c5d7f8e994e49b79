//! Where the labels of reference lines go, in pixels, so that they neither
//! overlap one another nor sit across another reference line.
//!
//! A horizontal line's label goes above the line at the right end of the
//! frame, or below it, or on the line itself (over a white box that interrupts
//! the line, for lines too close together for either), or the same further
//! left, in that order; a vertical line's label goes right of the line at the
//! top, or lower down. The first spot inside the frame that touches no label
//! placed before and no other horizontal reference line wins (the first
//! candidate when none does).

use super::Placement;
use super::legend::{Frame, Rect, text_width};
use super::render::{NOTE_FONT, Panel, svg_text};
use super::ticks::to_axis;

/// Gap between a label and its line, px.
const GAP: i32 = 3;
/// Distance of a label from the frame's right edge, px.
const EDGE: i32 = 6;
/// Gap between labels side by side, px.
const SPACING: i32 = 12;
/// How many positions further left (or down) are tried.
const SHIFTS: i32 = 8;

/// A placed label: its text and its box (text drawn from the top left corner),
/// and whether it sits on its line (drawn over a white box).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Label {
    pub text: String,
    pub rect: Rect,
    pub on_line: bool,
}

/// The label boxes of the panel's reference lines that are in view, in the
/// order of the lines.
pub(super) fn place(panel: &Panel<'_>, frame: &Frame) -> Vec<Label> {
    let height = (NOTE_FONT / 1.24).ceil() as i32 + 2;
    // Pixel rows of the horizontal lines in view, with the index of their line.
    let rows: Vec<(usize, i32)> = panel
        .plot
        .references
        .iter()
        .enumerate()
        .filter_map(|(i, line)| match line.placement {
            Placement::Horizontal(value) => to_axis(panel.plot.y.scale, value)
                .filter(|v| *v >= frame.y.0 && *v <= frame.y.1)
                .map(|v| (i, frame.pixel_at((frame.x.1, v)).1.round() as i32)),
            Placement::Vertical(_) => None,
        })
        .collect();
    let mut placed: Vec<Label> = Vec::new();
    for (index, line) in panel.plot.references.iter().enumerate() {
        let Some(text) = line.label.as_deref().filter(|t| !t.is_empty()) else {
            continue;
        };
        let text = svg_text(text);
        let width = text_width(&text, NOTE_FONT);
        let candidates: Vec<(Rect, bool)> = match line.placement {
            Placement::Horizontal(_) => {
                let Some(&(_, py)) = rows.iter().find(|(i, _)| *i == index) else {
                    continue;
                };
                (0..SHIFTS)
                    .flat_map(|k| {
                        let x1 = frame.right - EDGE - k * (width + SPACING);
                        [
                            (
                                Rect::at(x1 - width, py - GAP - height, (width, height)),
                                false,
                            ),
                            (Rect::at(x1 - width, py + GAP, (width, height)), false),
                            (Rect::at(x1 - width, py - height / 2, (width, height)), true),
                        ]
                    })
                    .collect()
            }
            Placement::Vertical(value) => {
                let Some(u) = to_axis(panel.x_axis.scale, value)
                    .filter(|u| *u >= frame.x.0 && *u <= frame.x.1)
                else {
                    continue;
                };
                let px = frame.pixel_at((u, frame.y.1)).0.round() as i32;
                (0..SHIFTS)
                    .map(|k| {
                        let y0 = frame.top + 4 + k * (height + 2);
                        (Rect::at(px + 4, y0, (width, height)), false)
                    })
                    .collect()
            }
        };
        let free = |(r, _): &(Rect, bool)| {
            r.x0 >= frame.left
                && r.x1 <= frame.right
                && r.y0 >= frame.top
                && r.y1 <= frame.bottom
                && !placed.iter().any(|p| p.rect.overlaps(r))
                && !rows
                    .iter()
                    .any(|(i, y)| *i != index && *y >= r.y0 - 1 && *y <= r.y1 + 1)
        };
        let chosen = candidates
            .iter()
            .find(|c| free(c))
            .or(candidates.first())
            .copied();
        if let Some((rect, on_line)) = chosen {
            placed.push(Label {
                text,
                rect,
                on_line,
            });
        }
    }
    placed
}
