//! # auvdive-plot
//!
//! PNG and SVG plots of auvdive results. Plain data in, bytes out: every plot renders to an SVG
//! `String` or an encoded PNG `Vec<u8>` in memory, so callers decide where (and how atomically)
//! to write files.
//!
//! - [`Figure`]: time-series panels stacked vertically with a shared x range, e.g. depth and
//!   reference over time above fin angle with its limits ([`Panel::hlines`]).
//! - [`HeatMap`]: a value over an (x, y) grid with a colour bar; non-finite cells are drawn in a
//!   "failed" colour with a legend entry (sweep results).
//! - [`Histogram`]: counts of a sample in equal bins.
//! - `html` (feature `html`): one self-contained interactive HTML page (plotly.js and the
//!   data embedded) with zoomable charts and a summary table.
//!
//! Text in PNGs is rendered with DejaVu Sans embedded in the binary (the `dejavu` crate through
//! plotters' `ab_glyph` font table): no system font is needed. SVGs name the `sans-serif`
//! family and leave glyphs to the viewer; the layout is measured with DejaVu's metrics. Labels may use any character DejaVu Sans has ([`missing_glyphs`] checks).
//!
//! With the `pdf` feature every plot also renders to a PDF (`render_pdf`): its SVG converted
//! by svg2pdf with the embedded DejaVu Sans as the only font.
//!
//! Bad data never panics: non-finite samples are gaps, empty or all-NaN series are listed in the
//! legend as "(no data)", constant series get a non-degenerate range, and structural problems
//! (mismatched lengths, zero size, invalid ranges) are [`PlotError`]s. Series longer than
//! [`DECIMATE_THRESHOLD`] points are reduced to min/max per pixel column before drawing, so
//! peaks survive.
// Every public item says what it is, with its unit (clippy -D warnings makes this an error).
#![warn(missing_docs)]

mod bars;
mod data;
mod encode;
mod figure;
mod frame;
mod heatmap;
mod histogram;
#[cfg(feature = "html")]
pub mod html;
mod ink;
mod legend;
#[cfg(feature = "pdf")]
mod pdf;
#[cfg(feature = "html")]
pub mod trajectory3d;
#[cfg(feature = "pdf")]
pub use pdf::svg_to_pdf;
mod style;
mod svg_text;

pub use data::DECIMATE_THRESHOLD;
pub use histogram::{bin_index, four_digits, single_value_text};
pub use style::{PALETTE, missing_glyphs};
pub use svg_text::{SvgText, svg_texts};

/// Largest accepted width or height in pixels.
pub const MAX_SIDE: u32 = 16_384;

/// Why a plot could not be rendered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// `x` and `y` (or grid and values) lengths disagree.
    #[error("{what}: lengths differ ({left} vs {right})")]
    LengthMismatch {
        /// What was being drawn.
        what: String,
        /// Length of the first (x, or the grid).
        left: usize,
        /// Length of the second (y, or the values).
        right: usize,
    },
    /// Width or height is zero, too small for the layout, or larger than [`MAX_SIDE`].
    #[error("invalid image size {width}x{height}: {reason}")]
    InvalidSize {
        /// Requested width \[px\].
        width: u32,
        /// Requested height \[px\].
        height: u32,
        /// Why it cannot be drawn.
        reason: String,
    },
    /// Other invalid input (empty figure, zero bins, non-increasing grid, bad range, ...).
    #[error("invalid input: {0}")]
    InvalidInput(String),
    /// The embedded font could not be registered.
    #[error("font registration failed: {0}")]
    Font(String),
    /// The drawing backend failed.
    #[error("drawing failed: {0}")]
    Backend(String),
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Encode(String),
}

/// How a [`Series`] is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeriesStyle {
    /// Solid line; non-finite samples leave gaps.
    #[default]
    Line,
    /// Dashed line, e.g. a reference signal.
    Dashed,
    /// Markers only.
    Points,
}

/// One curve of a [`Panel`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend text; an empty label keeps the series out of the legend.
    pub label: String,
    /// Abscissae (time, or any x), in the panel's x unit.
    pub x: Vec<f64>,
    /// Ordinates, as many as `x`; non-finite samples are gaps.
    pub y: Vec<f64>,
    /// How the curve is drawn.
    pub style: SeriesStyle,
    /// Index into [`PALETTE`] (wraps); `None` takes the series' position in its panel.
    pub color: Option<usize>,
}

impl Series {
    /// A solid line with an automatic colour.
    pub fn line(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            style: SeriesStyle::Line,
            color: None,
        }
    }

    /// Same series, another style.
    pub fn with_style(mut self, style: SeriesStyle) -> Self {
        self.style = style;
        self
    }

    /// Same series, a fixed palette colour.
    pub fn with_color(mut self, color: usize) -> Self {
        self.color = Some(color);
        self
    }
}

/// One chart of a [`Figure`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Panel title, above it.
    pub title: String,
    /// Axis descriptions with units, e.g. `"time t [s]"`, `"depth z [m]"`. When every panel has
    /// the same `x_label` it is printed once, under the bottom panel.
    pub x_label: String,
    /// Y-axis title, with its unit.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Fixed y range `(min, max)`; `None` fits the data (and the `hlines`) with a small margin.
    /// Data outside a fixed range is clipped at the frame.
    pub y_range: Option<(f64, f64)>,
    /// Horizontal reference lines `(y, label)`, e.g. fin limits; equal labels share one legend
    /// entry.
    pub hlines: Vec<(f64, String)>,
    /// The y axis points down: larger values are drawn lower. For depths (z positive down).
    pub y_down: bool,
    /// Vertical event markers, e.g. the time a run stopped early; each is labelled on the plot.
    pub markers: Vec<Marker>,
    /// One metre is as long on both axes (a track in the horizontal plane): the shorter data
    /// range is widened about its centre. Only in a figure of one panel, whose x range is its
    /// own.
    pub equal_axes: bool,
}

/// A vertical line at `x` across a panel, its label written beside it at the top.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Marker {
    /// Where, in the panel's x unit (time \[s\] on a time panel).
    pub x: f64,
    /// Text beside the line, e.g. `"surfaced at 21.8 s"`.
    pub label: String,
    /// Index into [`PALETTE`]; `None` draws it in the reference-line grey.
    pub color: Option<usize>,
}

/// Panels stacked vertically over one shared x range, a title on top and a legend beside each
/// panel, outside the data: to the right when the labels fit in a column there, else below the
/// panel in as many columns as fit. Labels are measured with the embedded font and never cut.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Figure {
    /// Figure title, above the panels.
    pub title: String,
    /// Panels, top to bottom, sharing the x range.
    pub panels: Vec<Panel>,
    /// Width \[px\].
    pub width: u32,
    /// Height \[px\].
    pub height: u32,
}

/// A value over a rectangular grid: `values[j * x.len() + i]` belongs to `(x[i], y[j])`
/// (row-major, one row per y). `x` and `y` are cell centres, strictly increasing. Non-finite
/// values are drawn in a "failed" colour with a legend entry.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HeatMap {
    /// Title, above the map.
    pub title: String,
    /// X-axis title, with its unit.
    pub x_label: String,
    /// Y-axis title, with its unit.
    pub y_label: String,
    /// Grid values along x, increasing.
    pub x: Vec<f64>,
    /// Grid values along y, increasing.
    pub y: Vec<f64>,
    /// One value per cell: `values[j * x.len() + i]` at `(x[i], y[j])`; non-finite is failed.
    pub values: Vec<f64>,
    /// Colour-bar description with units.
    pub value_label: String,
    /// Width \[px\].
    pub width: u32,
    /// Height \[px\].
    pub height: u32,
    /// Category names of the columns: when not empty (one per `x`), the columns are
    /// categories (pass `x` = 0, 1, 2, ...: equal cells) labelled with these instead of
    /// numbers, for grid values that are not evenly spaced.
    pub x_ticks: Vec<String>,
    /// Category names of the rows, as [`Self::x_ticks`].
    pub y_ticks: Vec<String>,
}

/// Counts of `values` in `bins` equal bins over their finite range; non-finite values are
/// counted and reported in the legend, not binned. When every finite value is the same, no
/// bar is drawn on an invented spread: the figure states the value ("all 36 values: 0.01234
/// m", the unit from the `[unit]` at the end of `x_label`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Histogram {
    /// Title, above the histogram.
    pub title: String,
    /// X-axis title, with its unit (the values' quantity).
    pub x_label: String,
    /// The sample; non-finite values are counted in the legend, not binned.
    pub values: Vec<f64>,
    /// Number of equal bins over the finite range.
    pub bins: usize,
    /// Width \[px\].
    pub width: u32,
    /// Height \[px\].
    pub height: u32,
}

impl Figure {
    /// Renders the figure as an SVG document.
    pub fn render_svg(&self) -> Result<String, PlotError> {
        encode::svg(self, self.width, self.height)
    }

    /// Renders the figure as an encoded PNG file (8-bit RGB).
    pub fn render_png(&self) -> Result<Vec<u8>, PlotError> {
        encode::png(self, self.width, self.height)
    }

    /// Renders the figure as a one-page PDF (feature `pdf`): its SVG, text in the
    /// embedded DejaVu Sans.
    #[cfg(feature = "pdf")]
    pub fn render_pdf(&self) -> Result<Vec<u8>, PlotError> {
        pdf::svg_to_pdf(&self.render_svg()?)
    }
}

impl HeatMap {
    /// Renders the heat map as an SVG document.
    pub fn render_svg(&self) -> Result<String, PlotError> {
        encode::svg(self, self.width, self.height)
    }

    /// Renders the heat map as an encoded PNG file (8-bit RGB).
    pub fn render_png(&self) -> Result<Vec<u8>, PlotError> {
        encode::png(self, self.width, self.height)
    }

    /// Renders the heat map as a one-page PDF (feature `pdf`): its SVG, text in the
    /// embedded DejaVu Sans.
    #[cfg(feature = "pdf")]
    pub fn render_pdf(&self) -> Result<Vec<u8>, PlotError> {
        pdf::svg_to_pdf(&self.render_svg()?)
    }
}

/// Grouped bars over named categories: one group per category, one bar per series (e.g. the
/// Spearman ρ of each swept parameter with two metrics), a zero line, the names under the
/// groups (staggered in two rows when one would not hold them).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Bars {
    /// Title, above the chart.
    pub title: String,
    /// X-axis title (what the categories are).
    pub x_label: String,
    /// Y-axis title, with its unit.
    pub y_label: String,
    /// The category names, left to right.
    pub categories: Vec<String>,
    /// (legend label, one value per category; non-finite: no bar).
    pub series: Vec<(String, Vec<f64>)>,
    /// Fixed y range (e.g. −1 to 1 for a correlation); `None` spans the values and 0.
    pub y_range: Option<(f64, f64)>,
    /// Width \[px\].
    pub width: u32,
    /// Height \[px\].
    pub height: u32,
}

impl Bars {
    /// Renders the chart as an SVG document.
    pub fn render_svg(&self) -> Result<String, PlotError> {
        encode::svg(self, self.width, self.height)
    }

    /// Renders the chart as an encoded PNG file (8-bit RGB).
    pub fn render_png(&self) -> Result<Vec<u8>, PlotError> {
        encode::png(self, self.width, self.height)
    }

    /// Renders the chart as a one-page PDF (feature `pdf`): its SVG, text in the embedded
    /// DejaVu Sans.
    #[cfg(feature = "pdf")]
    pub fn render_pdf(&self) -> Result<Vec<u8>, PlotError> {
        pdf::svg_to_pdf(&self.render_svg()?)
    }
}

impl Histogram {
    /// Renders the histogram as an SVG document.
    pub fn render_svg(&self) -> Result<String, PlotError> {
        encode::svg(self, self.width, self.height)
    }

    /// Renders the histogram as an encoded PNG file (8-bit RGB).
    pub fn render_png(&self) -> Result<Vec<u8>, PlotError> {
        encode::png(self, self.width, self.height)
    }

    /// Renders the histogram as a one-page PDF (feature `pdf`): its SVG, text in the
    /// embedded DejaVu Sans.
    #[cfg(feature = "pdf")]
    pub fn render_pdf(&self) -> Result<Vec<u8>, PlotError> {
        pdf::svg_to_pdf(&self.render_svg()?)
    }
}
