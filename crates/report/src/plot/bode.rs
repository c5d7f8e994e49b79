//! Bode figures: magnitude and phase of several channels over frequency.

use super::{Axis, Figure, LegendPosition, Plot, ReferenceLine, Series};
use crate::error::{ReportError, Result};

/// One frequency response to draw: frequencies in Hz, magnitude in dB and
/// phase in degrees, already unwrapped by the caller.
#[derive(Debug, Clone, PartialEq)]
pub struct BodeChannel {
    name: String,
    frequency: Vec<f64>,
    magnitude_db: Vec<f64>,
    phase_deg: Vec<f64>,
}

impl BodeChannel {
    /// A channel from three equally long vectors: frequency \[Hz\], magnitude
    /// \[dB\] and phase \[deg\]. Points with a non-finite value (or a
    /// non-positive frequency) are skipped when drawing.
    pub fn new(
        name: impl Into<String>,
        frequency: impl Into<Vec<f64>>,
        magnitude_db: impl Into<Vec<f64>>,
        phase_deg: impl Into<Vec<f64>>,
    ) -> Self {
        BodeChannel {
            name: name.into(),
            frequency: frequency.into(),
            magnitude_db: magnitude_db.into(),
            phase_deg: phase_deg.into(),
        }
    }

    /// The channel's name, shown in the legend.
    pub fn name(&self) -> &str {
        &self.name
    }
}

/// A Bode figure: magnitude (dB) above phase (deg), over one log10
/// frequency axis in Hz, one colour per channel, legend on the magnitude panel.
///
/// ```
/// use ambkit_report::plot::{BodeChannel, BodePlot, ReferenceLine};
///
/// let f = vec![1.0, 10.0, 100.0, 1000.0];
/// let svg = BodePlot::new("Open loop")
///     .channel(BodeChannel::new("x axis", f.clone(), vec![40.0, 20.0, 0.0, -20.0], vec![-90.0, -120.0, -150.0, -175.0]))
///     .magnitude_reference(ReferenceLine::horizontal(0.0).label("0 dB"))
///     .phase_reference(ReferenceLine::horizontal(-180.0).label("-180 deg").keep_visible())
///     .render_svg()?;
/// assert!(svg.contains("x axis"));
/// # Ok::<(), ambkit_report::ReportError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct BodePlot {
    title: String,
    channels: Vec<BodeChannel>,
    magnitude_references: Vec<ReferenceLine>,
    phase_references: Vec<ReferenceLine>,
    frequency_references: Vec<(f64, String)>,
    frequency_range: Option<(f64, f64)>,
    width: u32,
    panel_height: u32,
}

impl BodePlot {
    /// An empty Bode figure, 800 px wide, 280 px per panel.
    pub fn new(title: impl Into<String>) -> Self {
        BodePlot {
            title: title.into(),
            channels: Vec::new(),
            magnitude_references: Vec::new(),
            phase_references: Vec::new(),
            frequency_references: Vec::new(),
            frequency_range: None,
            width: 800,
            panel_height: 280,
        }
    }

    /// Adds a channel (builder style).
    pub fn channel(mut self, channel: BodeChannel) -> Self {
        self.channels.push(channel);
        self
    }

    /// Adds a channel.
    pub fn push_channel(&mut self, channel: BodeChannel) {
        self.channels.push(channel);
    }

    /// Adds a reference line to the magnitude panel (values in dB, or Hz
    /// for a vertical line), e.g. 0 dB.
    pub fn magnitude_reference(mut self, line: ReferenceLine) -> Self {
        self.magnitude_references.push(line);
        self
    }

    /// Adds a reference line to the phase panel (values in deg, or Hz for a
    /// vertical line), e.g. -180 deg.
    pub fn phase_reference(mut self, line: ReferenceLine) -> Self {
        self.phase_references.push(line);
        self
    }

    /// Marks a frequency \[Hz\] with a vertical line in both panels (e.g. a
    /// running speed or a crossover); the label is written in the magnitude
    /// panel.
    pub fn frequency_reference(mut self, frequency: f64, label: impl Into<String>) -> Self {
        self.frequency_references.push((frequency, label.into()));
        self
    }

    /// Fixes the frequency range \[Hz\] instead of fitting the data.
    pub fn frequency_range(mut self, min: f64, max: f64) -> Self {
        self.frequency_range = Some((min, max));
        self
    }

    /// Sets the width and the height of each of the two panels, in pixels.
    pub fn size(mut self, width: u32, panel_height: u32) -> Self {
        self.width = width;
        self.panel_height = panel_height;
        self
    }

    /// The two-panel [`Figure`] this draws, for callers that want to adjust it.
    ///
    /// # Errors
    /// [`ReportError::SeriesLength`] when a channel's vectors differ in length.
    pub fn figure(&self) -> Result<Figure> {
        let mut frequency_axis = Axis::log10("frequency").unit("Hz");
        if let Some((min, max)) = self.frequency_range {
            frequency_axis = frequency_axis.range(min, max);
        }
        let mut magnitude = Plot::new(
            "",
            frequency_axis.clone(),
            Axis::linear("magnitude").unit("dB").tick_step(10.0),
        );
        let mut phase = Plot::new(
            "",
            frequency_axis,
            Axis::linear("phase").unit("deg").tick_step(45.0),
        )
        .legend(LegendPosition::Hidden);
        for channel in &self.channels {
            for other in [&channel.magnitude_db, &channel.phase_deg] {
                if other.len() != channel.frequency.len() {
                    return Err(ReportError::SeriesLength {
                        plot: self.title.clone(),
                        series: channel.name.clone(),
                        x_len: channel.frequency.len(),
                        y_len: other.len(),
                    });
                }
            }
            magnitude.push_series(Series::new(
                channel.name.clone(),
                channel.frequency.clone(),
                channel.magnitude_db.clone(),
            ));
            phase.push_series(Series::new(
                channel.name.clone(),
                channel.frequency.clone(),
                channel.phase_deg.clone(),
            ));
        }
        for line in &self.magnitude_references {
            magnitude = magnitude.reference(line.clone());
        }
        for line in &self.phase_references {
            phase = phase.reference(line.clone());
        }
        for (frequency, label) in &self.frequency_references {
            magnitude =
                magnitude.reference(ReferenceLine::vertical(*frequency).label(label.clone()));
            phase = phase.reference(ReferenceLine::vertical(*frequency));
        }
        Ok(Figure::new(self.title.clone())
            .panel(magnitude)
            .panel(phase)
            .size(self.width, self.panel_height)
            .share_x())
    }

    /// Renders the figure as a standalone SVG document.
    ///
    /// # Errors
    /// As [`BodePlot::figure`] and [`Figure::render_svg`].
    pub fn render_svg(&self) -> Result<String> {
        self.figure()?.render_svg()
    }
}
