//! Renderers for load capacity and design results: the polar capacity plot (spec fig
//! 2.13) and a two-objective scatter (Pareto front). SVG only; no physics.

use std::fmt::Write as _;

use crate::error::{ReportError, Result};
use crate::plot::{Axis, Color, Marker, Plot, Series};
use crate::text::escape_html;

fn bad(title: &str, reason: String) -> ReportError {
    ReportError::InvalidFigure {
        figure: title.to_string(),
        reason,
    }
}

fn check(title: &str, values: &[f64], what: &str) -> Result<()> {
    if values.iter().any(|v| !v.is_finite()) {
        return Err(bad(
            title,
            format!("{what} has a non-finite value; every value must be finite"),
        ));
    }
    Ok(())
}

/// A polar plot of capacity against direction, like spec fig 2.13: one closed curve per
/// series `(name, directions in rad, radii)`, concentric grid circles labelled in
/// `unit`. All series share one radial scale.
pub fn polar_svg(
    title: &str,
    unit: &str,
    series: &[(String, Vec<f64>, Vec<f64>)],
) -> Result<String> {
    let mut rmax: f64 = 0.0;
    for (name, th, r) in series {
        if th.len() != r.len() || th.is_empty() {
            return Err(bad(
                title,
                format!(
                    "polar series {name}: {} directions for {} radii (need equal, non-empty)",
                    th.len(),
                    r.len()
                ),
            ));
        }
        check(title, th, name)?;
        check(title, r, name)?;
        rmax = r.iter().fold(rmax, |m, v| m.max(v.abs()));
    }
    if rmax <= 0.0 {
        rmax = 1.0;
    }
    // Round the outer circle up to 1, 2 or 5 times a power of ten.
    let p = 10f64.powf(rmax.log10().floor());
    let outer = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|v| *v >= rmax)
        .unwrap_or(10.0 * p);
    let (w, h, cx, cy, rad) = (520.0, 560.0, 260.0, 290.0, 200.0);
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = write!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = write!(
        s,
        r#"<text x="{cx}" y="24" text-anchor="middle" font-size="15">{}</text>"#,
        escape_html(title)
    );
    // Ring labels go on top of everything, so they are collected apart.
    let mut ring_labels = String::new();
    for k in 1..=4 {
        let rr = rad * k as f64 / 4.0;
        let _ = write!(
            s,
            r##"<circle cx="{cx}" cy="{cy}" r="{rr:.2}" fill="none" stroke="#ccc"/>"##
        );
        // Just inside the ring, right of the 90° spoke: clear of the "90°" angle
        // label outside the outer ring, with a white halo over the curves.
        let _ = write!(
            ring_labels,
            r##"<text x="{:.2}" y="{:.2}" fill="#555" stroke="white" stroke-width="3" paint-order="stroke">{} {}</text>"##,
            cx + 4.0,
            cy - rr + 14.0,
            crate::NumberFormat::significant(3)
                .fixed_exponents(-3, 5)
                .format(outer * k as f64 / 4.0),
            escape_html(unit)
        );
    }
    for k in 0..12 {
        let a = (k as f64 * 30.0).to_radians();
        let _ = write!(
            s,
            r##"<line x1="{cx}" y1="{cy}" x2="{:.2}" y2="{:.2}" stroke="#eee"/>"##,
            cx + rad * a.cos(),
            cy - rad * a.sin()
        );
        let _ = write!(
            s,
            r##"<text x="{:.2}" y="{:.2}" text-anchor="middle" fill="#666">{}°</text>"##,
            cx + (rad + 16.0) * a.cos(),
            cy - (rad + 16.0) * a.sin() + 4.0,
            k * 30
        );
    }
    let colors = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"];
    for (i, (name, th, r)) in series.iter().enumerate() {
        let color = colors[i % colors.len()];
        let mut pts = String::new();
        for (t, v) in th.iter().zip(r) {
            let q = rad * v / outer;
            let _ = write!(pts, "{:.2},{:.2} ", cx + q * t.cos(), cy - q * t.sin());
        }
        let _ = write!(
            s,
            r#"<polygon points="{}" fill="none" stroke="{color}" stroke-width="2"/>"#,
            pts.trim_end()
        );
        let _ = write!(
            s,
            r#"<text x="20" y="{:.0}" fill="{color}">{}</text>"#,
            h - 20.0 - 16.0 * (series.len() - 1 - i) as f64,
            escape_html(name)
        );
    }
    s.push_str(&ring_labels);
    s.push_str("</svg>\n");
    Ok(s)
}

/// At most this many cells across (and [`THIN_CELLS_Y`] down) hold a dominated
/// design each in [`pareto_svg`]: about one per marker diameter of the plotting
/// area.
const THIN_CELLS_X: usize = 160;
/// See [`THIN_CELLS_X`].
const THIN_CELLS_Y: usize = 100;
/// At most this many dominated designs are drawn: a denser cloud is thinned on
/// coarser cells (halved until it fits), so the SVG stays under about 350 KB.
const MAX_CLOUD: usize = 4000;

/// A scatter of candidates in two objectives with the Pareto front highlighted.
/// `points` are `(x, y)`; `front` indexes into `points`. The labels are printed
/// as given (with their units, e.g. `weight [kg]`).
///
/// The dominated designs are thinned to one per cell of a 160 x 100 grid over the
/// data (about a marker's diameter), on coarser cells if more than 4000 would
/// remain: the picture is the same, the file stays small however many
/// candidates there are. The front is always drawn in full,
/// as a line through its designs in x order. Axes have round ticks and, for
/// non-negative data, start no lower than zero; the legend goes where it covers
/// no data.
///
/// # Errors
/// No points, a non-finite value, or as [`Plot::render_svg`].
///
/// # Performance
/// O(n) in the number of points (plus O(f log f) to sort the front).
pub fn pareto_svg(
    title: &str,
    x_label: &str,
    y_label: &str,
    points: &[(f64, f64)],
    front: &[usize],
) -> Result<String> {
    if points.is_empty() {
        return Err(bad(title, "no points to plot; give at least one".into()));
    }
    let xs: Vec<f64> = points.iter().map(|p| p.0).collect();
    let ys: Vec<f64> = points.iter().map(|p| p.1).collect();
    check(title, &xs, x_label)?;
    check(title, &ys, y_label)?;
    let mut on_front = vec![false; points.len()];
    for &i in front {
        if let Some(flag) = on_front.get_mut(i) {
            *flag = true;
        }
    }
    let mut front_points: Vec<(f64, f64)> = front
        .iter()
        .filter_map(|&i| points.get(i).copied())
        .collect();
    front_points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    front_points.dedup();
    let extents = (extent(&xs), extent(&ys));
    let cloud = || {
        points
            .iter()
            .zip(&on_front)
            .filter(|(_, f)| !**f)
            .map(|(p, _)| *p)
    };
    let mut cells = (THIN_CELLS_X, THIN_CELLS_Y);
    let mut dominated = thin(cloud(), extents, cells);
    while dominated.len() > MAX_CLOUD && cells.0 > 1 {
        cells = ((cells.0 / 2).max(1), (cells.1 / 2).max(1));
        dominated = thin(cloud(), extents, cells);
    }
    let (dx, dy): (Vec<f64>, Vec<f64>) = dominated.into_iter().unzip();
    let (fx, fy): (Vec<f64>, Vec<f64>) = front_points.into_iter().unzip();
    // A little room left and right, so the designs at the ends clear the frame;
    // neither axis goes below zero for non-negative data (weights, kVA).
    let (x_lo, x_hi) = extents.0;
    let pad = if x_hi > x_lo {
        0.03 * (x_hi - x_lo)
    } else {
        0.5 * x_lo.abs().max(1.0)
    };
    let floor = if x_lo >= 0.0 { 0.0 } else { f64::NEG_INFINITY };
    let x_axis = Axis::linear(x_label).range((x_lo - pad).max(floor), x_hi + pad);
    Plot::new(title, x_axis, Axis::linear(y_label).non_negative())
        .series(
            Series::new("dominated designs", dx, dy)
                .without_line()
                .color(Color::rgb(0x9A, 0xAA, 0xBB)),
        )
        .series(
            Series::new("Pareto front", fx, fy)
                .marker(Marker::Circle)
                .color(Color::rgb(0xD5, 0x5E, 0x00)),
        )
        .size(720, 480)
        .render_svg()
}

/// The smallest and largest value (finite, checked by the caller).
fn extent(v: &[f64]) -> (f64, f64) {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo, hi)
}

/// The first point in each cell of a `cells.0 x cells.1` grid over `extent`
/// (`((x_lo, x_hi), (y_lo, y_hi))`), in input order. O(n + cells).
fn thin(
    points: impl Iterator<Item = (f64, f64)>,
    ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
    (nx, ny): (usize, usize),
) -> Vec<(f64, f64)> {
    let cell = |v: f64, lo: f64, hi: f64, n: usize| -> usize {
        let f = ((v - lo) / (hi - lo) * n as f64).floor();
        if f.is_finite() && f > 0.0 {
            (f as usize).min(n - 1)
        } else {
            0
        }
    };
    let (nx, ny) = (nx.max(1), ny.max(1));
    let mut taken = vec![false; nx * ny];
    let mut kept = Vec::new();
    for p in points {
        let index = cell(p.1, y0, y1, ny) * nx + cell(p.0, x0, x1, nx);
        if !taken[index] {
            taken[index] = true;
            kept.push(p);
        }
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polar_and_pareto_render() {
        let th: Vec<f64> = (0..8).map(|k| k as f64 * 0.785).collect();
        let r = vec![1.0; 8];
        let svg = polar_svg("cap", "N", &[("a".into(), th, r)]).unwrap_or_default();
        assert!(svg.contains("<polygon"));
        let svg = pareto_svg("p", "x", "y", &[(1.0, 2.0), (2.0, 1.0)], &[0, 1]).unwrap_or_default();
        assert!(svg.contains("<polyline") && svg.contains("Pareto front"));
        assert!(polar_svg("bad", "N", &[("a".into(), vec![0.0], vec![f64::NAN])]).is_err());
    }

    /// 100 000 dominated designs and a 20-point front: the front is drawn in full,
    /// the cloud thinned to at most one marker per cell, the file small.
    #[test]
    fn pareto_thins_the_cloud_and_keeps_the_front() {
        let mut points = Vec::new();
        let mut state = 0x2545_F491_4F6C_DD1D_u64;
        for _ in 0..100_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let a = (state % 10_000) as f64 / 100.0;
            let b = ((state >> 20) % 10_000) as f64 / 100.0;
            points.push((2.0 + a, 1.0 + b));
        }
        let first = points.len();
        points.extend((0..20).map(|k| (1.0 + k as f64 * 0.1, 10.0 / (1.0 + k as f64 * 0.1))));
        let front: Vec<usize> = (first..points.len()).collect();
        let svg = pareto_svg("p", "weight [kg]", "kva [kVA]", &points, &front).unwrap();
        let markers = svg.matches("<circle").count();
        assert!(markers <= MAX_CLOUD + 20 + 2, "{markers}");
        assert!(svg.len() < 400_000, "{} bytes", svg.len());
        for name in [
            "dominated designs",
            "Pareto front",
            "weight [kg]",
            "kva [kVA]",
        ] {
            assert!(svg.contains(name), "{name}");
        }
        // The front is the only orange line, through all 20 designs.
        let line = svg
            .split("<polyline")
            .find(|t| t.contains("stroke=\"#D55E00\""))
            .unwrap();
        let vertices = line
            .split("points=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        assert_eq!(vertices.split_whitespace().count(), 20);
        // Non-negative data: no negative tick labels.
        for text in svg.split("</text>") {
            let content = text.rsplit('>').next().unwrap_or("").trim();
            assert!(!content.starts_with('-'), "negative tick {content}");
        }
        let cells = (THIN_CELLS_X, THIN_CELLS_Y);
        let kept = thin(points.iter().copied(), ((0.0, 110.0), (0.0, 110.0)), cells);
        assert!(kept.len() <= THIN_CELLS_X * THIN_CELLS_Y && kept.len() > MAX_CLOUD);
    }
}
