//! Renderings of `ambkit-lti` result types, built from the generic
//! renderers of this crate (no arithmetic beyond display).

use ambkit_lti::bode::Bode;
use ambkit_lti::difference_equation::{DifferenceEquation, TustinPolynomials};
use ambkit_lti::discretize::Discretization;
use ambkit_lti::eigen::EigenTable;
use ambkit_lti::margins::StabilityMargins;
use ambkit_lti::stability::Stability;
use ambkit_lti::time_response::TimeResponse;
use faer::Mat;

use crate::error::Result;
use crate::number::NumberFormat;
use crate::plot::{Axis, BodeChannel, BodePlot, Plot, ReferenceLine, Series};
use crate::table::{Align, Cell, Column, Table};

/// The EIGS table (spec Table 8.3) as two [`Table`]s: real eigenvalues, then
/// complex pairs. Either may have no rows. The last column is each entry's
/// verdict, `stable`, `marginal` or `unstable` (the tolerance of
/// [`ambkit_lti::stability`]). A marginal real exponent has no time constant: its
/// cell is `-` (never a printed `inf`).
///
/// # Errors
/// None in practice; a [`ReportError`](crate::ReportError) would mean a
/// row/column mismatch inside this function.
pub fn eigen_tables(table: &EigenTable) -> Result<[Table; 2]> {
    let verdict = |s: Stability| Cell::from(s.label());
    let mut real = Table::new([
        Column::new("exponent").unit("1/s").align(Align::Right),
        Column::new("time constant").unit("s").align(Align::Right),
        Column::new("stability"),
    ])
    .title("Real eigenvalues");
    // Parts below EIGEN_ROUND_OFF of the largest eigenvalue magnitude are the eigen
    // solver's round-off: shown as 0 (the JSON keeps them).
    let scale = crate::number::scale_of(
        table
            .real
            .iter()
            .map(|m| m.exponent)
            .chain(table.complex.iter().map(|m| m.real.hypot(m.imaginary))),
    );
    let tidy = |v: f64| crate::number::round_off(v, scale, crate::number::EIGEN_ROUND_OFF);
    for mode in &table.real {
        let exponent = tidy(mode.exponent);
        real.push_row([
            Cell::from(exponent),
            // A marginal (zero) exponent has no time constant: `-`, never `inf`
            // (the JSON has null).
            mode.time_constant
                .filter(|t| exponent != 0.0 && t.is_finite())
                .map_or(Cell::from("-"), Cell::from),
            verdict(mode.stability),
        ])?;
    }
    let mut complex = Table::new([
        Column::new("real").unit("1/s"),
        Column::new("imaginary").unit("rad/s"),
        Column::new("log dec"),
        Column::new("frequency").unit("Hz"),
        Column::new("frequency").unit("cpm"),
        Column::new("stability"),
    ])
    .title("Complex eigenvalues (one per conjugate pair)");
    for mode in &table.complex {
        let (re, im) = (tidy(mode.real), tidy(mode.imaginary));
        // A pair whose parts are round-off has no meaningful frequency or decrement.
        let (log_dec, hz, cpm) = match (re == 0.0, im == 0.0) {
            (_, true) => (Cell::from("-"), Cell::from(0.0), Cell::from(0.0)),
            (true, false) => (
                Cell::from(0.0),
                Cell::from(mode.frequency),
                Cell::from(mode.cpm),
            ),
            _ => (
                Cell::from(mode.log_dec),
                Cell::from(mode.frequency),
                Cell::from(mode.cpm),
            ),
        };
        complex.push_row([
            Cell::from(re),
            Cell::from(im),
            log_dec,
            hz,
            cpm,
            verdict(mode.stability),
        ])?;
    }
    Ok([real, complex])
}

/// The one-line verdict of an EIGS table with its tolerance: `stable: ...`,
/// `marginal: ...` (entries on the imaginary axis within the tolerance, none
/// unstable) or `unstable: ...`.
pub fn stability_verdict(table: &EigenTable) -> String {
    let count = |s: Stability| {
        table.real.iter().filter(|m| m.stability == s).count()
            + table.complex.iter().filter(|m| m.stability == s).count()
    };
    let entries = |n: usize| format!("{n} table entr{}", if n == 1 { "y" } else { "ies" });
    let tol = NumberFormat::significant(3).format(table.tolerance.boundary);
    if table.discrete {
        return match table.stability {
            Stability::Stable => {
                format!("stable: every eigenvalue is inside the unit circle (|z| < 1 - {tol})")
            }
            Stability::Marginal => format!(
                "marginal: {} on the unit circle within the tolerance ||z| - 1| <= {tol}, none unstable",
                entries(count(Stability::Marginal))
            ),
            Stability::Unstable => format!(
                "unstable: {} outside the unit circle (|z| > 1 + {tol})",
                entries(count(Stability::Unstable))
            ),
        };
    }
    match table.stability {
        Stability::Stable => format!(
            "stable: every eigenvalue has a negative real part (beyond the tolerance {tol} 1/s)"
        ),
        Stability::Marginal => format!(
            "marginal: {} on the imaginary axis within the tolerance |Re| <= {tol} 1/s (undamped or integrating), none unstable",
            entries(count(Stability::Marginal))
        ),
        Stability::Unstable => format!(
            "unstable: {} with a positive real part beyond the tolerance {tol} 1/s",
            entries(count(Stability::Unstable))
        ),
    }
}

/// The EIGS table as terminal text: the non-empty tables of
/// [`eigen_tables`] separated by a blank line, then the verdict of
/// [`stability_verdict`].
///
/// # Errors
/// As [`eigen_tables`].
pub fn eigen_table_text(table: &EigenTable) -> Result<String> {
    let mut out = String::new();
    for part in eigen_tables(table)? {
        if !part.rows().is_empty() {
            out.push_str(&part.to_text());
            out.push('\n');
        }
    }
    if table.real.is_empty() && table.complex.is_empty() {
        out.push_str("no eigenvalues (the system has no states)\n");
    } else {
        out.push_str(&stability_verdict(table));
        out.push('\n');
    }
    Ok(out)
}

/// A matrix as a table with numbered rows and columns.
///
/// # Errors
/// None in practice (row lengths are consistent by construction).
pub fn matrix_table(title: &str, m: &Mat<f64>, digits: usize) -> Result<Table> {
    let mut columns = vec![Column::new("row")];
    columns.extend((0..m.ncols()).map(|j| Column::new(format!("{j}"))));
    let mut table = Table::new(columns)
        .title(title)
        .number_format(NumberFormat::significant(digits));
    for i in 0..m.nrows() {
        let mut row = vec![Cell::from(i)];
        row.extend((0..m.ncols()).map(|j| Cell::from(m[(i, j)])));
        table.push_row(row)?;
    }
    Ok(table)
}

/// The matrices `Phi`, `Gamma`, `C`, `D` of a discretization as terminal text
/// (8 significant digits).
///
/// # Errors
/// As [`matrix_table`].
pub fn discretization_text(disc: &Discretization) -> Result<String> {
    let mut out = String::new();
    for (title, m) in [
        ("Phi", &disc.phi),
        ("Gamma", &disc.gamma),
        ("C", &disc.c),
        ("D", &disc.d),
    ] {
        if m.nrows() > 0 && m.ncols() > 0 {
            out.push_str(&matrix_table(title, m, 8)?.to_text());
            out.push('\n');
        }
    }
    Ok(out)
}

/// The difference equation of spec 7.18: the raw z-polynomials (step 4) and the
/// one-sample-delayed recursion (step 7), 8 significant digits.
///
/// # Errors
/// As [`Table::push_row`].
pub fn difference_equation_text(
    raw: &TustinPolynomials,
    recursion: &DifferenceEquation,
) -> Result<String> {
    let fmt = NumberFormat::significant(8);
    let n = raw.alpha.len().saturating_sub(1);
    let mut poly = Table::new([
        Column::new("power of z"),
        Column::new("alpha (output)"),
        Column::new("beta (input)"),
    ])
    .title("Tustin polynomials, y alpha(z) = x beta(z) (spec 7.18 step 4)")
    .number_format(fmt);
    for (k, (a, b)) in raw.alpha.iter().zip(&raw.beta).enumerate() {
        poly.push_row([Cell::from(n - k), Cell::from(*a), Cell::from(*b)])?;
    }
    let mut rec = Table::new([
        Column::new("delay k"),
        Column::new("y(t - k ts)"),
        Column::new("x(t - k ts)"),
    ])
    .title("Causal recursion y(t) = sum a_k y(t - k ts) + sum b_k x(t - k ts) (spec 7.18 step 7)")
    .number_format(fmt);
    for k in 0..recursion
        .input_coeffs
        .len()
        .max(recursion.output_coeffs.len())
    {
        rec.push_row([
            Cell::from(k + 1),
            Cell::from(recursion.output_coeffs.get(k).copied()),
            Cell::from(recursion.input_coeffs.get(k).copied()),
        ])?;
    }
    Ok(format!("{}\n{}", poly.to_text(), rec.to_text()))
}

/// A Bode diagram (SVG) of every channel of `bode`.
///
/// # Errors
/// As [`BodePlot::render_svg`].
pub fn bode_svg(title: &str, bode: &Bode) -> Result<String> {
    let mut plot = BodePlot::new(title);
    for (c, (output, input)) in bode.channels.iter().enumerate() {
        let mag: Vec<f64> = bode.magnitude_db[c]
            .iter()
            .map(|m| m.unwrap_or(f64::NAN))
            .collect();
        plot.push_channel(BodeChannel::new(
            format!("{input} -> {output}"),
            bode.frequency.clone(),
            mag,
            bode.phase_deg[c].clone(),
        ));
    }
    plot.render_svg()
}

/// Bode data as a table: one row per frequency, magnitude and phase per channel.
///
/// # Errors
/// As [`Table::push_row`].
pub fn bode_table(bode: &Bode) -> Result<Table> {
    let mut columns = vec![Column::new("frequency").unit("Hz")];
    for (output, input) in &bode.channels {
        columns.push(Column::new(format!("|{output}/{input}|")).unit("dB"));
        columns.push(Column::new(format!("phase {output}/{input}")).unit("deg"));
    }
    let mut table = Table::new(columns).number_format(NumberFormat::significant(6));
    for (k, f) in bode.frequency.iter().enumerate() {
        let mut row = vec![Cell::from(*f)];
        for c in 0..bode.channels.len() {
            row.push(Cell::from(bode.magnitude_db[c][k]));
            row.push(Cell::from(bode.phase_deg[c][k]));
        }
        table.push_row(row)?;
    }
    Ok(table)
}

/// Step (or any time) response of every output as one SVG plot.
///
/// # Errors
/// As [`Plot::render_svg`].
pub fn time_response_svg(
    title: &str,
    response: &TimeResponse,
    outputs: &[String],
) -> Result<String> {
    let mut plot = Plot::new(
        title,
        Axis::linear("time").unit("s"),
        Axis::linear("output"),
    )
    .reference(ReferenceLine::horizontal(0.0));
    for (i, y) in response.outputs.iter().enumerate() {
        let name = outputs.get(i).cloned().unwrap_or_else(|| format!("y{i}"));
        plot.push_series(Series::new(name, response.time.clone(), y.clone()));
    }
    plot.render_svg()
}

/// Gain and phase margins, crossings and sensitivity peak as terminal text.
///
/// # Errors
/// As [`Table::push_row`].
pub fn margins_text(m: &StabilityMargins) -> Result<String> {
    let fmt = NumberFormat::significant(6);
    let mut summary = Table::new([
        Column::new("quantity"),
        Column::new("value"),
        Column::new("unit"),
        Column::new("at"),
        Column::new("unit "),
    ])
    .title("Stability margins")
    .number_format(fmt);
    let none = || Cell::from("none");
    match &m.gain_margin {
        Some(g) => summary.push_row([
            Cell::from("gain margin"),
            Cell::from(g.gain_margin_db),
            Cell::from("dB"),
            Cell::from(g.frequency_hz),
            Cell::from("Hz"),
        ])?,
        None => summary.push_row([
            Cell::from("gain margin"),
            Cell::from("infinite"),
            Cell::Empty,
            none(),
            Cell::Empty,
        ])?,
    }
    match &m.phase_margin {
        Some(p) => summary.push_row([
            Cell::from("phase margin"),
            Cell::from(p.phase_margin),
            Cell::from("deg"),
            Cell::from(p.frequency_hz),
            Cell::from("Hz"),
        ])?,
        None => summary.push_row([
            Cell::from("phase margin"),
            Cell::from("infinite"),
            Cell::Empty,
            none(),
            Cell::Empty,
        ])?,
    }
    summary.push_row([
        Cell::from("delay margin"),
        m.delay_margin.map_or(Cell::from("infinite"), Cell::from),
        Cell::from("s"),
        Cell::Empty,
        Cell::Empty,
    ])?;
    if let Some(s) = &m.sensitivity {
        summary.push_row([
            Cell::from("sensitivity peak |S|max"),
            Cell::from(s.peak),
            Cell::from(""),
            Cell::from(s.frequency_hz),
            Cell::from("Hz"),
        ])?;
        summary.push_row([
            Cell::from("sensitivity peak"),
            Cell::from(s.peak_db),
            Cell::from("dB"),
            Cell::from(s.frequency_hz),
            Cell::from("Hz"),
        ])?;
    }
    let mut out = summary.to_text();
    if m.gain_crossings.len() + m.phase_crossings.len() > 2 {
        let mut all = Table::new([
            Column::new("crossing"),
            Column::new("frequency").unit("Hz"),
            Column::new("margin"),
        ])
        .title("All crossings")
        .number_format(fmt);
        for g in &m.gain_crossings {
            all.push_row([
                Cell::from("|L| = 1 (phase margin, deg)"),
                Cell::from(g.frequency_hz),
                Cell::from(g.phase_margin),
            ])?;
        }
        for p in &m.phase_crossings {
            all.push_row([
                Cell::from("phase = -180 (gain margin, dB)"),
                Cell::from(p.frequency_hz),
                Cell::from(p.gain_margin_db),
            ])?;
        }
        out.push('\n');
        out.push_str(&all.to_text());
    }
    Ok(out)
}

/// A step (or any time) response as a table sampled at about 20 evenly spaced
/// instants of the computed grid (the full data is in the JSON output).
///
/// # Errors
/// As [`Table::push_row`].
pub fn step_summary_text(
    input: &str,
    outputs: &[String],
    response: &TimeResponse,
) -> Result<String> {
    let mut columns = vec![Column::new("time").unit("s")];
    columns.extend(
        (0..response.outputs.len())
            .map(|i| Column::new(outputs.get(i).cloned().unwrap_or_else(|| format!("y{i}")))),
    );
    let mut table = Table::new(columns)
        .title(format!("Response to a unit step on {input}"))
        .number_format(NumberFormat::significant(6));
    let len = response.time.len();
    let stride = len.div_ceil(20).max(1);
    let mut rows: Vec<usize> = (0..len).step_by(stride).collect();
    if len > 0 && rows.last() != Some(&(len - 1)) {
        rows.push(len - 1);
    }
    for k in rows {
        let mut row = vec![Cell::from(response.time[k])];
        row.extend(response.outputs.iter().map(|y| Cell::from(y[k])));
        table.push_row(row)?;
    }
    Ok(table.to_text())
}

/// A pole map (SVG): eigenvalues in the complex plane, real part against imaginary
/// part (both 1/s), with the stability boundary `Re = 0` dashed.
///
/// # Errors
/// As [`Plot::render_svg`].
pub fn pole_map_svg(title: &str, eigenvalues: &[num_complex::Complex64]) -> Result<String> {
    let re: Vec<f64> = eigenvalues.iter().map(|v| v.re).collect();
    let im: Vec<f64> = eigenvalues.iter().map(|v| v.im).collect();
    // Pad both axes so edge points and the Re = 0 boundary stay inside the frame.
    let padded = |values: &[f64]| {
        let lo = values.iter().copied().fold(0.0_f64, f64::min);
        let hi = values.iter().copied().fold(0.0_f64, f64::max);
        let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
        (lo - 0.08 * span, hi + 0.08 * span)
    };
    let (x0, x1) = padded(&re);
    let (y0, y1) = padded(&im);
    Plot::new(
        title,
        Axis::linear("real part").unit("1/s").range(x0, x1),
        Axis::linear("imaginary part").unit("rad/s").range(y0, y1),
    )
    .series(Series::new("eigenvalues", re, im).without_line())
    .reference(ReferenceLine::vertical(0.0))
    .render_svg()
}

#[cfg(test)]
mod tests {
    use ambkit_lti::eigen::{ComplexMode, RealMode};

    use super::*;

    #[test]
    fn eigen_table_text_lists_both_kinds_and_the_verdict() {
        use ambkit_lti::stability::StabilityTolerance;
        let mut table = EigenTable {
            real: vec![
                RealMode {
                    exponent: 0.0,
                    time_constant: None,
                    stable: false,
                    stability: Stability::Marginal,
                },
                RealMode {
                    exponent: -2.0,
                    time_constant: Some(0.5),
                    stable: true,
                    stability: Stability::Stable,
                },
            ],
            complex: vec![ComplexMode {
                real: -1.0,
                imaginary: 100.0,
                log_dec: 0.0628319,
                frequency: 15.9155,
                cpm: 954.93,
                stable: true,
                stability: Stability::Stable,
            }],
            discrete: false,
            stable: false,
            stability: Stability::Marginal,
            tolerance: StabilityTolerance::from_scale(100.0),
        };
        let text = eigen_table_text(&table).unwrap();
        let expected = "\
Real eigenvalues
exponent [1/s]  time constant [s]  stability
--------------  -----------------  ---------
             0                  -  marginal
            -2                0.5  stable

Complex eigenvalues (one per conjugate pair)
real [1/s]  imaginary [rad/s]    log dec  frequency [Hz]  frequency [cpm]  stability
----------  -----------------  ---------  --------------  ---------------  ---------
        -1                100  0.0628319         15.9155           954.93  stable

marginal: 1 table entry on the imaginary axis within the tolerance |Re| <= 2.22e-11 1/s (undamped or integrating), none unstable
";
        assert_eq!(text, expected);
        table.real[0] = RealMode {
            exponent: 0.5,
            time_constant: Some(-2.0),
            stable: false,
            stability: Stability::Unstable,
        };
        table.stability = Stability::Unstable;
        assert!(eigen_table_text(&table).unwrap().ends_with(
            "unstable: 1 table entry with a positive real part beyond the tolerance 2.22e-11 1/s\n"
        ));
        let empty = EigenTable {
            real: Vec::new(),
            complex: Vec::new(),
            discrete: false,
            stable: true,
            stability: Stability::Stable,
            tolerance: StabilityTolerance::from_scale(0.0),
        };
        assert_eq!(
            eigen_table_text(&empty).unwrap(),
            "no eigenvalues (the system has no states)\n"
        );
    }
}
