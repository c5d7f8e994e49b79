//! Renderers for load capacity and design results: the polar capacity plot (spec fig
//! 2.13) and a two-objective scatter (Pareto front). SVG text only; no physics.

use std::fmt::Write as _;

use crate::error::{ReportError, Result};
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
    for k in 1..=4 {
        let rr = rad * k as f64 / 4.0;
        let _ = write!(
            s,
            r##"<circle cx="{cx}" cy="{cy}" r="{rr:.2}" fill="none" stroke="#ccc"/>"##
        );
        let _ = write!(
            s,
            r##"<text x="{:.2}" y="{:.2}" fill="#666">{} {}</text>"##,
            cx + 3.0,
            cy - rr - 2.0,
            crate::NumberFormat::significant(3).format(outer * k as f64 / 4.0),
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
    s.push_str("</svg>\n");
    Ok(s)
}

/// A scatter of candidates in two objectives with the Pareto front highlighted.
/// `points` are `(x, y)`; `front` indexes into `points`.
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
    let (x0, x1) = span(&xs);
    let (y0, y1) = span(&ys);
    let (w, h, l, r, t, b) = (640.0, 460.0, 70.0, 20.0, 40.0, 50.0);
    let px = |x: f64| l + (x - x0) / (x1 - x0) * (w - l - r);
    let py = |y: f64| h - b - (y - y0) / (y1 - y0) * (h - t - b);
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12"><rect width="{w}" height="{h}" fill="white"/>"#
    );
    let _ = write!(
        s,
        r#"<text x="{:.0}" y="24" text-anchor="middle" font-size="15">{}</text>"#,
        w / 2.0,
        escape_html(title)
    );
    let _ = write!(
        s,
        r##"<rect x="{l}" y="{t}" width="{}" height="{}" fill="none" stroke="#888"/>"##,
        w - l - r,
        h - t - b
    );
    let f = crate::NumberFormat::significant(3);
    for k in 0..=4 {
        let xv = x0 + (x1 - x0) * k as f64 / 4.0;
        let yv = y0 + (y1 - y0) * k as f64 / 4.0;
        let _ = write!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#444">{}</text>"##,
            px(xv),
            h - b + 16.0,
            f.format(xv)
        );
        let _ = write!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="end" fill="#444">{}</text>"##,
            l - 4.0,
            py(yv) + 4.0,
            f.format(yv)
        );
    }
    let _ = write!(
        s,
        r#"<text x="{:.0}" y="{:.0}" text-anchor="middle">{}</text>"#,
        (l + w - r) / 2.0,
        h - 12.0,
        escape_html(x_label)
    );
    let _ = write!(
        s,
        r#"<text x="16" y="{:.0}" text-anchor="middle" transform="rotate(-90 16 {:.0})">{}</text>"#,
        (t + h - b) / 2.0,
        (t + h - b) / 2.0,
        escape_html(y_label)
    );
    for p in points {
        let _ = write!(
            s,
            r##"<circle cx="{:.1}" cy="{:.1}" r="2" fill="#9ab"/>"##,
            px(p.0),
            py(p.1)
        );
    }
    let mut fr: Vec<(f64, f64)> = front
        .iter()
        .filter_map(|&i| points.get(i).copied())
        .collect();
    fr.sort_by(|a, b| a.0.total_cmp(&b.0));
    let line: String = fr
        .iter()
        .map(|p| format!("{:.1},{:.1}", px(p.0), py(p.1)))
        .collect::<Vec<_>>()
        .join(" ");
    let _ = write!(
        s,
        r##"<polyline points="{line}" fill="none" stroke="#d62728" stroke-width="2"/>"##
    );
    for p in &fr {
        let _ = write!(
            s,
            r##"<circle cx="{:.1}" cy="{:.1}" r="3.5" fill="#d62728"/>"##,
            px(p.0),
            py(p.1)
        );
    }
    s.push_str("</svg>\n");
    Ok(s)
}

fn span(v: &[f64]) -> (f64, f64) {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if hi > lo {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    } else {
        (lo - 0.5 * lo.abs().max(1.0), hi + 0.5 * hi.abs().max(1.0))
    }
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
        assert!(svg.contains("<polyline"));
        assert!(polar_svg("bad", "N", &[("a".into(), vec![0.0], vec![f64::NAN])]).is_err());
    }
}
