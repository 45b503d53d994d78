//! Legends: what a row shows, where a figure's legends go (a column right of the plots or a
//! grid under each panel) and how a framed legend is drawn; shared by every figure type.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::PlotError;
use crate::encode::backend;
use crate::style::{GRID_BOLD, LEGEND_FONT, Sizes};

/// What one legend row shows.
#[derive(Debug, Clone)]
pub(crate) enum Sample {
    Line(RGBColor),
    Dashed(RGBColor),
    Points(RGBColor),
    Box(RGBColor),
    /// Text only.
    None,
}

#[derive(Debug, Clone)]
pub(crate) struct LegendEntry {
    pub sample: Sample,
    pub label: String,
}

/// Largest share of the width a legend column to the right of the plots may take; wider
/// legends go below their panel.
const RIGHT_SHARE: f64 = 0.3;

/// Legend geometry in pixels at a figure's scale (a smaller `font_scale` only when one entry
/// is wider than the whole figure).
#[derive(Clone)]
pub(crate) struct LegendStyle {
    pub font: TextStyle<'static>,
    pub row: i32,
    pub pad: i32,
    /// Gap between a legend column and the plot to its left.
    pub inset: i32,
    pub sample_w: i32,
    pub gap: i32,
    pub col_gap: i32,
}

impl LegendStyle {
    pub fn new(sz: &Sizes, font_scale: f64) -> Self {
        let px = |v: f64| sz.px(v) as i32;
        Self {
            font: sz.font(LEGEND_FONT * font_scale),
            row: px(22.0 * font_scale),
            pad: px(6.0),
            inset: px(12.0),
            sample_w: px(28.0),
            gap: px(6.0),
            col_gap: px(16.0),
        }
    }

    /// Width of the widest entry (sample, gap and text) of `labels`, measured with the font.
    pub fn entry_width<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        labels: &[&str],
    ) -> Result<i32, PlotError> {
        let mut w = 0;
        for l in labels {
            w = w.max(area.estimate_text_size(l, &self.font).map_err(backend)?.0 as i32);
        }
        Ok(self.sample_w + self.gap + w)
    }
}

/// Entries in `columns` columns of `entry_w` pixels, filled row by row.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LegendGrid {
    pub columns: usize,
    pub rows: usize,
    pub entry_w: i32,
}

impl LegendGrid {
    /// One column.
    pub fn column(n: usize, entry_w: i32) -> Self {
        Self {
            columns: 1,
            rows: n,
            entry_w,
        }
    }

    /// As many columns as fit in `width` pixels (at least one).
    pub fn within(n: usize, entry_w: i32, width: i32, st: &LegendStyle) -> Self {
        let fit = (width - 2 * st.pad + st.col_gap) / (entry_w + st.col_gap).max(1);
        let columns = (fit.max(1) as usize).min(n.max(1));
        Self {
            columns,
            rows: n.div_ceil(columns),
            entry_w,
        }
    }

    /// Frame width and height.
    pub fn size(&self, st: &LegendStyle) -> (i32, i32) {
        let c = self.columns as i32;
        (
            2 * st.pad + c * self.entry_w + (c - 1) * st.col_gap,
            2 * st.pad + self.rows as i32 * st.row,
        )
    }
}

/// Where the legends of a figure's panels go.
#[derive(Debug, Clone)]
pub(crate) enum Placement {
    /// No panel has a legend entry.
    None,
    /// A column of this width right of every panel.
    Right { width: u32, entry_w: i32 },
    /// Under every panel (below its x axis), in a grid of this height.
    Below {
        /// Font scale of [`LegendStyle::new`].
        font_scale: f64,
        columns: usize,
        entry_w: i32,
        height: u32,
    },
}

/// Chooses the legend placement for panels with `entries`: a right column when it takes at
/// most [`RIGHT_SHARE`] of `width` and each panel's entries fit in `avail_h` pixels of height;
/// otherwise below the panels in as many columns as fit in `below_w`, the font shrunk only if
/// a single entry is wider than that.
pub(crate) fn placement<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Vec<LegendEntry>],
    width: u32,
    avail_h: i32,
    below_w: i32,
    sz: &Sizes,
) -> Result<Placement, PlotError> {
    let labels: Vec<&str> = entries.iter().flatten().map(|e| e.label.as_str()).collect();
    if labels.is_empty() {
        return Ok(Placement::None);
    }
    let st = LegendStyle::new(sz, 1.0);
    let entry_w = st.entry_width(area, &labels)?;
    let most = entries.iter().map(Vec::len).max().unwrap_or(0);
    let (fw, fh) = LegendGrid::column(most, entry_w).size(&st);
    let col_w = st.inset + fw + sz.px(4.0) as i32;
    if f64::from(col_w) <= RIGHT_SHARE * f64::from(width) && fh <= avail_h {
        return Ok(Placement::Right {
            width: col_w as u32,
            entry_w,
        });
    }
    let mut scale = 1.0;
    let mut st = st;
    let mut entry_w = entry_w;
    while entry_w + 2 * st.pad > below_w && scale > 0.2 {
        scale *= 0.9;
        st = LegendStyle::new(sz, scale);
        entry_w = st.entry_width(area, &labels)?;
    }
    let grid = LegendGrid::within(most, entry_w, below_w, &st);
    let height = (grid.size(&st).1 + sz.px(8.0) as i32) as u32;
    Ok(Placement::Below {
        columns: grid.columns,
        entry_w,
        height,
        font_scale: scale,
    })
}

/// Draws a framed legend in `area` (its own coordinates), its top left corner at `at`; every
/// label is written whole.
pub(crate) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    at: (i32, i32),
    grid: LegendGrid,
    st: &LegendStyle,
) -> Result<(), PlotError> {
    if entries.is_empty() {
        return Ok(());
    }
    let grid = LegendGrid {
        rows: entries.len().div_ceil(grid.columns.max(1)),
        ..grid
    };
    let (fw, fh) = grid.size(st);
    let frame = [at, (at.0 + fw, at.1 + fh)];
    area.draw(&Rectangle::new(frame, WHITE.filled()))
        .map_err(backend)?;
    area.draw(&Rectangle::new(frame, GRID_BOLD.stroke_width(1)))
        .map_err(backend)?;
    let row = st.row;
    let sample_w = st.sample_w;
    let lw = (f64::from(row) / 11.0).round().max(1.0) as u32;
    for (k, e) in entries.iter().enumerate() {
        let (c, r) = ((k % grid.columns) as i32, (k / grid.columns) as i32);
        let sx0 = at.0 + st.pad + c * (grid.entry_w + st.col_gap);
        let sx1 = sx0 + sample_w;
        let yc = at.1 + st.pad + row * r + row / 2;
        match e.sample {
            Sample::Line(c) => {
                area.draw(&PathElement::new(
                    vec![(sx0, yc), (sx1, yc)],
                    c.stroke_width(lw),
                ))
                .map_err(backend)?;
            }
            Sample::Dashed(c) => {
                let d = sample_w / 3;
                for (a, b) in [(sx0, sx0 + d), (sx1 - d, sx1)] {
                    area.draw(&PathElement::new(
                        vec![(a, yc), (b, yc)],
                        c.stroke_width(lw),
                    ))
                    .map_err(backend)?;
                }
            }
            Sample::Points(c) => {
                area.draw(&Circle::new(
                    ((sx0 + sx1) / 2, yc),
                    (row / 6).max(2),
                    c.filled(),
                ))
                .map_err(backend)?;
            }
            Sample::Box(c) => {
                let h = row / 3;
                let r = [(sx0 + sample_w / 4, yc - h), (sx1 - sample_w / 4, yc + h)];
                area.draw(&Rectangle::new(r, c.filled())).map_err(backend)?;
                area.draw(&Rectangle::new(r, BLACK.stroke_width(1)))
                    .map_err(backend)?;
            }
            Sample::None => {}
        }
        area.draw(&Text::new(
            e.label.clone(),
            (sx1 + st.gap, yc),
            st.font.pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(backend)?;
    }
    Ok(())
}

/// Draws `entries` where `place` says: in `right` (the column beside the plot), aligned with
/// the top of the plotting area, or in `below` (the band under the panel), aligned with its
/// left end. `plot` is the plotting area's pixel range (x, y).
pub(crate) fn draw_placed<DB: DrawingBackend>(
    place: &Placement,
    right: &DrawingArea<DB, Shift>,
    below: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    plot: (i32, i32),
    sz: &Sizes,
) -> Result<(), PlotError> {
    match place {
        Placement::Right { entry_w, .. } => {
            let base = right.get_base_pixel();
            let st = LegendStyle::new(sz, 1.0);
            let grid = LegendGrid::column(entries.len(), *entry_w);
            draw_legend(right, entries, (st.inset, plot.1 - base.1), grid, &st)
        }
        Placement::Below {
            font_scale,
            columns,
            entry_w,
            ..
        } => {
            let style = &LegendStyle::new(sz, *font_scale);
            let base = below.get_base_pixel();
            let grid = LegendGrid {
                columns: *columns,
                rows: 0,
                entry_w: *entry_w,
            };
            let at = (plot.0 - base.0, sz.px(2.0) as i32);
            draw_legend(below, entries, at, grid, style)
        }
        Placement::None => Ok(()),
    }
}
