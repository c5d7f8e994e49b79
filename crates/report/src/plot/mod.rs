//! SVG line plots: descriptions of what to draw, rendered with `plotters`.
//!
//! A [`Plot`] is one pair of axes: a title, an x and a y [`Axis`] (linear or
//! log10, with label and unit), any number of named [`Series`] with automatic
//! colours and a legend (placed where it covers no data, see
//! [`LegendPosition`]), optional [`Marker`]s and [`ReferenceLine`]s. A
//! [`Figure`] stacks several plots over one shared x axis; [`BodePlot`] builds
//! the magnitude/phase figure of frequency responses. Everything renders to a
//! self-contained SVG `String` (text is drawn with the generic `sans-serif`
//! family; no font files are read or embedded).
//!
//! Degenerate data is drawn, not refused: NaN and infinite points (and
//! non-positive values on a log axis) are skipped and break the line; a
//! single point is drawn as a marker; constant data gets a small range around
//! its value; an empty plot shows "no data". Inconsistent input (x and y of
//! different lengths, an empty or non-positive explicit log range) is an
//! error.
//!
//! ```
//! use ambkit_report::plot::{Axis, Plot, ReferenceLine, Series};
//!
//! let frequency: Vec<f64> = (0..=60).map(|k| 10f64.powf(k as f64 / 10.0)).collect();
//! let gain: Vec<f64> = frequency.iter().map(|f| -10.0 * (1.0 + (f / 100.0).powi(2)).log10()).collect();
//! let svg = Plot::new(
//!     "Low-pass response",
//!     Axis::log10("frequency").unit("Hz"),
//!     Axis::linear("magnitude").unit("dB"),
//! )
//! .series(Series::new("first order", frequency, gain))
//! .reference(ReferenceLine::horizontal(-3.0).label("-3 dB"))
//! .render_svg()?;
//! assert!(svg.starts_with("<svg"));
//! assert!(svg.contains("first order"));
//! # Ok::<(), ambkit_report::ReportError>(())
//! ```

mod bode;
mod labels;
mod legend;
mod render;
mod ticks;

pub use bode::{BodeChannel, BodePlot};

use crate::error::Result;

/// How an axis maps values to positions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Equal distances for equal differences.
    Linear,
    /// Equal distances for equal ratios; only positive values can be shown.
    Log10,
}

/// One axis: label, unit, scale, and optionally a fixed range or tick step.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    label: String,
    unit: Option<String>,
    scale: Scale,
    range: Option<(f64, f64)>,
    tick_step: Option<f64>,
    non_negative: bool,
}

impl Axis {
    /// A linear axis with automatic range and ticks.
    pub fn linear(label: impl Into<String>) -> Self {
        Axis::new(label, Scale::Linear)
    }

    /// A log10 axis with automatic range and decade ticks.
    pub fn log10(label: impl Into<String>) -> Self {
        Axis::new(label, Scale::Log10)
    }

    /// An axis with the given scale.
    pub fn new(label: impl Into<String>, scale: Scale) -> Self {
        Axis {
            label: label.into(),
            unit: None,
            scale,
            range: None,
            tick_step: None,
            non_negative: false,
        }
    }

    /// Sets the unit, shown in brackets after the label (`frequency [Hz]`).
    pub fn unit(mut self, unit: impl Into<String>) -> Self {
        self.unit = Some(unit.into());
        self
    }

    /// Fixes the range instead of fitting the data. Rendering fails unless
    /// `min < max`, both are finite, and `min > 0` on a log axis.
    pub fn range(mut self, min: f64, max: f64) -> Self {
        self.range = Some((min, max));
        self
    }

    /// Puts labelled ticks of a linear axis at multiples of `step` (e.g. 45
    /// for a phase in degrees), doubling the step as often as needed to keep
    /// the labels apart. Falls back to automatic ticks when fewer than two
    /// multiples fit in the range; ignored on log axes. Rendering fails unless
    /// the step is positive and finite.
    pub fn tick_step(mut self, step: f64) -> Self {
        self.tick_step = Some(step);
        self
    }

    /// Marks a quantity that cannot be negative (a weight, a power, a count):
    /// the padding of an automatic range then stops at zero instead of showing
    /// negative values no data can have.
    pub fn non_negative(mut self) -> Self {
        self.non_negative = true;
        self
    }

    /// The scale.
    pub fn scale(&self) -> Scale {
        self.scale
    }

    /// The label and unit as printed: `frequency [Hz]`.
    pub fn description(&self) -> String {
        match &self.unit {
            Some(unit) if !unit.is_empty() => format!("{} [{unit}]", self.label),
            _ => self.label.clone(),
        }
    }
}

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Color {
    /// Red, 0..=255.
    pub r: u8,
    /// Green, 0..=255.
    pub g: u8,
    /// Blue, 0..=255.
    pub b: u8,
}

impl Color {
    /// A colour from its components.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Color { r, g, b }
    }

    /// The automatic colour of the `index`-th series: the Okabe–Ito
    /// colour-blind-safe palette (blue, vermillion, bluish green, reddish
    /// purple, orange, sky blue, black, dark yellow), repeating.
    pub fn series(index: usize) -> Self {
        PALETTE[index % PALETTE.len()]
    }
}

const PALETTE: [Color; 8] = [
    Color::rgb(0x00, 0x72, 0xB2),
    Color::rgb(0xD5, 0x5E, 0x00),
    Color::rgb(0x00, 0x9E, 0x73),
    Color::rgb(0xCC, 0x79, 0xA7),
    Color::rgb(0xE6, 0x9F, 0x00),
    Color::rgb(0x56, 0xB4, 0xE9),
    Color::rgb(0x00, 0x00, 0x00),
    Color::rgb(0xB8, 0xA4, 0x00),
];

/// A symbol drawn at each data point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// A filled circle.
    Circle,
    /// A filled square.
    Square,
    /// A filled triangle.
    Triangle,
    /// A diagonal cross.
    Cross,
}

/// A named set of (x, y) points, drawn as a line, markers, or both.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    name: String,
    x: Vec<f64>,
    y: Vec<f64>,
    color: Option<Color>,
    marker: Option<Marker>,
    line: bool,
}

impl Series {
    /// A line through the points `(x[i], y[i])`, in the automatic colour.
    /// An empty name keeps the series out of the legend.
    pub fn new(name: impl Into<String>, x: impl Into<Vec<f64>>, y: impl Into<Vec<f64>>) -> Self {
        Series {
            name: name.into(),
            x: x.into(),
            y: y.into(),
            color: None,
            marker: None,
            line: true,
        }
    }

    /// A line through the given points.
    pub fn from_points(
        name: impl Into<String>,
        points: impl IntoIterator<Item = (f64, f64)>,
    ) -> Self {
        let (x, y): (Vec<f64>, Vec<f64>) = points.into_iter().unzip();
        Series::new(name, x, y)
    }

    /// Sets the colour instead of the automatic one.
    pub fn color(mut self, color: Color) -> Self {
        self.color = Some(color);
        self
    }

    /// Draws a marker at every point.
    pub fn marker(mut self, marker: Marker) -> Self {
        self.marker = Some(marker);
        self
    }

    /// Draws markers only, no line (circles unless a marker was chosen).
    pub fn without_line(mut self) -> Self {
        self.line = false;
        self.marker.get_or_insert(Marker::Circle);
        self
    }

    /// The name shown in the legend.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of points given (including any that cannot be drawn).
    pub fn len(&self) -> usize {
        self.x.len().min(self.y.len())
    }

    /// Whether no points were given.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Where a reference line lies.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Placement {
    Horizontal(f64),
    Vertical(f64),
}

/// A dashed grey line across the plot at a fixed value, e.g. 0 dB, -180°,
/// or a running speed.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceLine {
    placement: Placement,
    label: Option<String>,
    keep_visible: bool,
}

impl ReferenceLine {
    /// A horizontal line at `y`.
    pub fn horizontal(y: f64) -> Self {
        ReferenceLine {
            placement: Placement::Horizontal(y),
            label: None,
            keep_visible: false,
        }
    }

    /// A vertical line at `x`.
    pub fn vertical(x: f64) -> Self {
        ReferenceLine {
            placement: Placement::Vertical(x),
            label: None,
            keep_visible: false,
        }
    }

    /// Writes a short label beside the line.
    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }

    /// Widens an automatic axis range so the line is always inside it
    /// (by default a line outside the data range is not drawn).
    pub fn keep_visible(mut self) -> Self {
        self.keep_visible = true;
        self
    }
}

/// Where the legend box goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendPosition {
    /// The first inner corner (upper right, upper left, lower right, lower
    /// left) whose box covers no drawn point, line or reference label; outside
    /// the plotting area when every corner would cover something (the
    /// default).
    #[default]
    Auto,
    /// Outside the plotting area: to its right, or below it when the legend
    /// is too wide for the side.
    Outside,
    /// Top left corner, whatever it covers.
    UpperLeft,
    /// Top right corner, whatever it covers.
    UpperRight,
    /// Bottom left corner, whatever it covers.
    LowerLeft,
    /// Bottom right corner, whatever it covers.
    LowerRight,
    /// No legend.
    Hidden,
}

/// One pair of axes with its series, reference lines and legend.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    title: String,
    x: Axis,
    y: Axis,
    series: Vec<Series>,
    references: Vec<ReferenceLine>,
    legend: LegendPosition,
    size: (u32, u32),
}

impl Plot {
    /// An empty plot, 800 × 480 px, legend placed automatically
    /// ([`LegendPosition::Auto`]).
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Self {
        Plot {
            title: title.into(),
            x,
            y,
            series: Vec::new(),
            references: Vec::new(),
            legend: LegendPosition::default(),
            size: (800, 480),
        }
    }

    /// Adds a series (builder style).
    pub fn series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Adds a series.
    pub fn push_series(&mut self, series: Series) {
        self.series.push(series);
    }

    /// Adds a reference line.
    pub fn reference(mut self, line: ReferenceLine) -> Self {
        self.references.push(line);
        self
    }

    /// Moves or hides the legend.
    pub fn legend(mut self, position: LegendPosition) -> Self {
        self.legend = position;
        self
    }

    /// Sets the size in pixels when rendered on its own (ignored inside a
    /// [`Figure`], which has its own size). Rendering fails below 320 × 160 px
    /// or above 20000 px on a side.
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.size = (width, height);
        self
    }

    /// The title.
    pub fn title(&self) -> &str {
        &self.title
    }

    /// The series, in drawing order.
    pub fn series_list(&self) -> &[Series] {
        &self.series
    }

    /// Renders the plot as a standalone SVG document.
    ///
    /// # Errors
    /// [`ReportError::SeriesLength`](crate::ReportError::SeriesLength),
    /// [`ReportError::InvalidAxis`](crate::ReportError::InvalidAxis) and
    /// [`ReportError::InvalidFigure`](crate::ReportError::InvalidFigure) for
    /// inconsistent input (see the module docs), and
    /// [`ReportError::Draw`](crate::ReportError::Draw) if drawing fails.
    ///
    /// # Performance
    /// O(total number of points); clipping is per segment.
    pub fn render_svg(&self) -> Result<String> {
        render::render(&self.title, &[self], self.size, false, false)
    }
}

/// Several plots stacked vertically, optionally over one shared x axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    title: String,
    panels: Vec<Plot>,
    width: u32,
    panel_height: u32,
    shared_x: bool,
}

impl Figure {
    /// An empty figure, 800 px wide with 300 px per panel.
    pub fn new(title: impl Into<String>) -> Self {
        Figure {
            title: title.into(),
            panels: Vec::new(),
            width: 800,
            panel_height: 300,
            shared_x: false,
        }
    }

    /// Adds a panel below the existing ones. Its title, if not empty, is
    /// drawn as the panel's caption.
    pub fn panel(mut self, plot: Plot) -> Self {
        self.panels.push(plot);
        self
    }

    /// Sets the width and the height of each panel, in pixels (at least
    /// 320 × 160 px per panel).
    pub fn size(mut self, width: u32, panel_height: u32) -> Self {
        self.width = width;
        self.panel_height = panel_height;
        self
    }

    /// Shares the x axis: every panel gets the bottom panel's x axis, fitted
    /// to the data of all panels, and only the bottom panel labels it.
    pub fn share_x(mut self) -> Self {
        self.shared_x = true;
        self
    }

    /// The panels, top to bottom.
    pub fn panels(&self) -> &[Plot] {
        &self.panels
    }

    /// Renders the figure as a standalone SVG document.
    ///
    /// # Errors
    /// As [`Plot::render_svg`], and
    /// [`ReportError::InvalidFigure`](crate::ReportError::InvalidFigure) when
    /// the figure has no panels.
    pub fn render_svg(&self) -> Result<String> {
        let panels: Vec<&Plot> = self.panels.iter().collect();
        let height = self.panel_height.saturating_mul(panels.len().max(1) as u32);
        render::render(
            &self.title,
            &panels,
            (self.width, height),
            self.shared_x,
            true,
        )
    }
}

#[cfg(test)]
mod tests;
