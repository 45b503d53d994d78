//! The frame of a one-chart figure (histogram, heat map, bars): the area under its title, the
//! text height its axis label areas are measured in, and the legend placed beside or below
//! the chart.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::PlotError;
use crate::encode::backend;
use crate::legend::{LegendEntry, Placement, placement};
use crate::style::{DESC_FONT, Sizes, TITLE_FONT};

/// The area under `title` (all of `root` when it is empty), refused when it is smaller than
/// `min` pixels; `size` is the figure's, for the error, `what` names the chart.
pub(crate) fn titled_body<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    size: (u32, u32),
    min: (u32, u32),
    what: &str,
) -> Result<DrawingArea<DB, Shift>, PlotError> {
    let sz = Sizes::new(size.0, size.1);
    let body = if title.is_empty() {
        root.clone()
    } else {
        root.titled(title, sz.bold(TITLE_FONT)).map_err(backend)?
    };
    let (bw, bh) = body.dim_in_pixel();
    if bw < min.0 || bh < min.1 {
        return Err(PlotError::InvalidSize {
            width: size.0,
            height: size.1,
            reason: format!("too small for {what}"),
        });
    }
    Ok(body)
}

/// The height of an axis title's text \[px\]: the unit the label areas are measured in.
pub(crate) fn text_height<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    sz: &Sizes,
) -> Result<u32, PlotError> {
    Ok(root
        .estimate_text_size("Ag[0-9]", &sz.font(DESC_FONT))
        .map_err(backend)?
        .1)
}

/// A chart's areas once its legend is placed.
pub(crate) struct Framed<DB: DrawingBackend> {
    /// Where the legend goes.
    pub place: Placement,
    /// The chart itself (with its label areas).
    pub plot: DrawingArea<DB, Shift>,
    /// Right of the chart (a legend placed there).
    pub right: DrawingArea<DB, Shift>,
    /// Below the chart (a legend placed there).
    pub below: DrawingArea<DB, Shift>,
}

/// The chart of a one-chart figure: numbers along both axes.
pub(crate) type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

impl<DB: DrawingBackend> Framed<DB> {
    /// The legend `entries` where [`with_legend`] placed them, against `chart`'s plotting area.
    pub fn draw_legend(
        &self,
        entries: &[LegendEntry],
        chart: &Chart<'_, DB>,
        sz: &Sizes,
    ) -> Result<(), PlotError> {
        let (px, py) = chart.plotting_area().get_pixel_range();
        crate::legend::draw_placed(
            &self.place,
            &self.right,
            &self.below,
            entries,
            (px.start, py.start),
            sz,
        )
    }
}

/// Place `entries` beside or below a chart in `body` whose label areas take `x_area` and
/// `y_area` pixels and whose margin is `margin`, and split `body` accordingly.
pub(crate) fn with_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    body: &DrawingArea<DB, Shift>,
    entries: &[Vec<LegendEntry>],
    (x_area, y_area, margin): (u32, u32, u32),
    sz: &Sizes,
) -> Result<Framed<DB>, PlotError> {
    let (bw, bh) = body.dim_in_pixel();
    let place = placement(
        root,
        entries,
        bw,
        bh as i32 - (x_area + 2 * margin) as i32,
        bw as i32 - (y_area + 2 * margin) as i32,
        sz,
    )?;
    let (legend_w, below_h) = match &place {
        Placement::Right { width, .. } => (*width, 0),
        Placement::Below { height, .. } => (0, *height),
        Placement::None => (0, 0),
    };
    let (upper, below) = body.split_vertically(bh.saturating_sub(below_h));
    let (plot, right) = upper.split_horizontally(bw.saturating_sub(legend_w));
    Ok(Framed {
        place,
        plot,
        right,
        below,
    })
}
