//! Renders every kind of output this crate makes into one directory, for a
//! person to look at: `cargo run -p ambkit-report --example gallery [DIR]`
//! (default `target/report-gallery`).

use std::path::PathBuf;

use ambkit_report::plot::{LegendPosition, Marker};
use ambkit_report::{
    Axis, BodeChannel, BodePlot, Cell, Column, CsvWriter, HtmlReport, NumberFormat, Plot,
    ReferenceLine, ReportError, Section, Series, Table, write_atomic,
};

fn log_spaced(from: f64, to: f64, n: usize) -> Vec<f64> {
    let (a, b) = (from.log10(), to.log10());
    (0..n)
        .map(|i| 10f64.powf(a + (b - a) * i as f64 / (n - 1) as f64))
        .collect()
}

fn main() -> Result<(), ReportError> {
    let dir = std::env::args_os()
        .nth(1)
        .map_or_else(|| PathBuf::from("target/report-gallery"), PathBuf::from);

    let mut table = Table::new([
        Column::new("pole"),
        Column::new("flux density").unit("T"),
        Column::new("force").unit("N"),
        Column::new("state"),
    ])
    .title("Pole forces at the bias point")
    .number_format(NumberFormat::significant(4));
    let rows = [
        (1, 0.812, 152.25, "linear"),
        (2, 1.604, 591.0, "saturated"),
        (3, 0.0, 5.042e-5, "off"),
    ];
    for (pole, b, f, state) in rows {
        table.push_row([Cell::from(pole), b.into(), f.into(), state.into()])?;
    }

    // A second-order plant and a lead-lag loop, magnitude in dB, phase unwrapped.
    let f = log_spaced(1.0, 1e4, 300);
    let channel = |name: &str, corner: f64, order: f64| {
        let magnitude: Vec<f64> = f
            .iter()
            .map(|f| 40.0 - 10.0 * order * (1.0 + (f / corner).powi(2)).log10())
            .collect();
        let phase: Vec<f64> = f
            .iter()
            .map(|f| -order * (f / corner).atan().to_degrees())
            .collect();
        BodeChannel::new(name, f.clone(), magnitude, phase)
    };
    let bode = BodePlot::new("Open-loop gain")
        .channel(channel("bearing A, x", 80.0, 2.0))
        .channel(channel("bearing B, x", 300.0, 3.0))
        .magnitude_reference(ReferenceLine::horizontal(0.0).label("0 dB"))
        .phase_reference(
            ReferenceLine::horizontal(-180.0)
                .label("-180 deg")
                .keep_visible(),
        )
        .frequency_reference(133.3, "8000 rpm")
        .render_svg()?;

    let t: Vec<f64> = (0..400).map(|i| f64::from(i) * 0.5e-3).collect();
    let step = Plot::new(
        "Step response",
        Axis::linear("time").unit("s"),
        Axis::linear("displacement").unit("µm"),
    )
    .series(Series::new(
        "rotor x",
        t.clone(),
        t.iter()
            .map(|t| 50.0 * (1.0 - (-t / 0.02).exp() * (t * 300.0).cos()))
            .collect::<Vec<_>>(),
    ))
    .series(
        Series::new(
            "measured",
            t.iter().step_by(25).copied().collect::<Vec<_>>(),
            t.iter()
                .step_by(25)
                .map(|t| 50.0 * (1.0 - (-t / 0.02).exp()))
                .collect::<Vec<_>>(),
        )
        .without_line()
        .marker(Marker::Square),
    )
    .reference(ReferenceLine::horizontal(50.0).label("set point"))
    .legend(LegendPosition::LowerRight)
    .render_svg()?;

    let loglog = Plot::new(
        "Compliance",
        Axis::log10("frequency").unit("Hz"),
        Axis::log10("compliance").unit("m/N"),
    )
    .series(Series::new(
        "x",
        log_spaced(1e-2, 1e4, 200),
        log_spaced(1e-2, 1e4, 200)
            .iter()
            .map(|f| 1e-6 / (1.0 + f * f))
            .collect::<Vec<_>>(),
    ))
    .render_svg()?;

    let empty = Plot::new("Nothing yet", Axis::linear("x"), Axis::linear("y"))
        .series(Series::new("pending", Vec::new(), Vec::new()))
        .render_svg()?;

    let mut csv = CsvWriter::new();
    csv.numbers("frequency [Hz]", f.iter().copied().take(5));

    write_atomic(dir.join("bode.svg"), &bode)?;
    write_atomic(dir.join("step.svg"), &step)?;
    write_atomic(dir.join("loglog.svg"), &loglog)?;
    write_atomic(dir.join("empty.svg"), &empty)?;
    write_atomic(dir.join("table.txt"), table.to_text())?;
    write_atomic(dir.join("table.md"), table.to_markdown())?;
    write_atomic(dir.join("table.csv"), table.to_csv())?;
    write_atomic(dir.join("frequencies.csv"), csv.render()?)?;

    let html = HtmlReport::new("ambkit gallery")
        .subtitle("Every renderer of ambkit-report on made-up data")
        .meta("crate", "ambkit-report")
        .meta("data", "synthetic")
        .section(
            Section::new("Tables")
                .paragraph("A table as HTML, and the same table as terminal text:")
                .table(table.clone())
                .preformatted(table.to_text()),
        )
        .section(
            Section::new("Figures")
                .figure(bode, "Bode plot of two channels with reference lines.")
                .subsection(Section::new("Time domain").figure(step, "Step response with samples."))
                .subsection(Section::new("Log-log").figure(loglog, "Six decades on both axes."))
                .subsection(Section::new("Degenerate").figure(empty, "An empty plot.")),
        )
        .render();
    write_atomic(dir.join("gallery.html"), html)?;
    Ok(())
}
