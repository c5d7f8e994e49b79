//! `ambkit-report` renders ambkit results: tables for terminals, Markdown,
//! CSV and HTML; pretty JSON; SVG line plots and Bode figures; and
//! self-contained HTML reports. It formats and lays out numbers it is given;
//! it never computes physics (unit conversion for display is the most it does).
//!
//! # Brief overview
//!
//! * [`Table`] (module [`table`]): titled columns with units, right-aligned
//!   numbers, rendered by [`Table::to_text`], [`Table::to_markdown`],
//!   [`Table::to_csv`] and [`Table::to_html`]. Numbers go through
//!   [`NumberFormat`] (significant digits, `%g`-style exponent switch).
//! * [`json::to_json_string`]: pretty JSON with a trailing newline; non-finite
//!   floats become `null`.
//! * [`CsvWriter`] (module [`csv`]): columns of numbers or text, RFC 4180 quoting.
//! * [`Plot`], [`Figure`] and [`BodePlot`] (module [`plot`]): SVG line plots
//!   with linear or log10 axes, legends, markers and reference lines.
//! * [`HtmlReport`] (module [`html`]): sections, paragraphs, tables and inline
//!   figures in one reproducible HTML file (no timestamps, no external assets).
//! * [`lti`]: renderings of `ambkit-lti` results (the EIGS eigenvalue table).
//! * [`magnetics`]: renderings of `ambkit-magnetics` results (K_i, K_x, L and
//!   gap tables, slew-rate limits, force-map figures).
//! * [`levitation`]: renderings of `ambkit-levitation` results (K matrices, `I_o`,
//!   A, B, open-loop and closed-loop tables, LQR gain, currents versus yaw).
//! * [`rotor`]: renderings of `ambkit-rotor` results (natural frequencies and mode
//!   shapes, the poles and zeros table of spec Tables 8.1/8.2 with interlacing
//!   violations, Campbell diagrams, sensitivity peaks with the ISO 14839-3 zone).
//! * [`simulation`]: renderings of the nonlinear LGMSS simulation (summary
//!   table, time-series CSV, position/attitude/current figure).
//! * [`write_atomic`]: write a file via a temporary file and a rename;
//!   [`write_output`]: the same for regular files, straight through for devices
//!   and pipes.
//! * [`ReportError`]: everything above can fail with it.
//!
//! This crate must not depend on the model reader (`ambkit-model`), the CLI,
//! or any crate that computes physics beyond result types. It never prints
//! and never reads files; its only file-system access is [`write_output`] (and [`write_atomic`]).
//! `plotters` is used without its font (`ttf`/`font-kit`) and bitmap
//! features, so SVG text uses the viewer's `sans-serif` font and output is
//! identical on every machine.
//!
//! # Example
//!
//! ```
//! use ambkit_report::{Axis, Cell, Column, HtmlReport, Plot, Section, Series, Table};
//!
//! let mut table = Table::new([Column::new("mode"), Column::new("frequency").unit("Hz")])
//!     .title("Natural frequencies");
//! table.push_row([Cell::from(1_i64), Cell::from(312.5)])?;
//! assert!(table.to_text().ends_with("   1           312.5\n"));
//!
//! let plot = Plot::new("Response", Axis::log10("frequency").unit("Hz"), Axis::linear("gain").unit("dB"))
//!     .series(Series::new("plant", vec![1.0, 10.0, 100.0], vec![0.0, -3.0, -20.0]));
//! let html = HtmlReport::new("Rotor report")
//!     .section(
//!         Section::new("Modes")
//!             .table(table)
//!             .figure(plot.render_svg()?, "Plant magnitude"),
//!     )
//!     .render();
//! assert!(html.contains("<svg"));
//! # Ok::<(), ambkit_report::ReportError>(())
//! ```
#![deny(missing_docs)]

mod atomic;
pub mod csv;
pub mod design;
mod error;
pub mod html;
pub mod json;
pub mod levitation;
pub mod lti;
pub mod magnetics;
pub mod number;
pub mod plot;
pub mod rotor;
pub mod simulation;
pub mod table;
mod text;

pub use atomic::{is_special, write_atomic, write_output};
pub use csv::CsvWriter;
pub use error::{ReportError, Result};
pub use html::{HtmlReport, Section};
pub use number::NumberFormat;
pub use plot::{Axis, BodeChannel, BodePlot, Figure, Plot, ReferenceLine, Scale, Series};
pub use table::{Cell, Column, Table};
pub use text::{count, escape_html};
