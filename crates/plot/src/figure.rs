//! Stacked time-series panels with a shared x range and legends measured to fit (a column on
//! the right, or a grid under each panel).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::data::{Bounds, MAX_AXIS, MIN_SPAN, finite_range, pad_range, tick_label, union, usable};
use crate::encode::{Draw, Target, backend};
use crate::ink::{Ink, Pen, dashes, stroke};
use crate::legend::{LegendEntry, Placement, Sample, draw_placed, placement};
use crate::style::{
    CAPTION_FONT, DESC_FONT, GRID_BOLD, GRID_LIGHT, HLINE, MARKER_FONT, Sizes, TICK_FONT,
    TITLE_FONT, palette,
};
use crate::{Figure, Panel, PlotError, SeriesStyle};
use std::borrow::Cow;

/// Fraction of the data span added on each side of an automatic range.
const X_MARGIN: f64 = 0.01;
const Y_MARGIN: f64 = 0.06;
/// Smallest panel height that still leaves room for data.
const MIN_PANEL_HEIGHT: u32 = 90;

impl Draw for Figure {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> Result<(), PlotError> {
        draw(self, root, target)
    }
}

fn validate(fig: &Figure) -> Result<(), PlotError> {
    if fig.panels.is_empty() {
        return Err(PlotError::InvalidInput("figure has no panels".into()));
    }
    for (k, p) in fig.panels.iter().enumerate() {
        for s in &p.series {
            if s.x.len() != s.y.len() {
                return Err(PlotError::LengthMismatch {
                    what: format!("panel {k} ({:?}), series {:?}: x vs y", p.title, s.label),
                    left: s.x.len(),
                    right: s.y.len(),
                });
            }
        }
        if let Some((lo, hi)) = p.y_range
            && !(lo.is_finite()
                && hi.is_finite()
                && hi - lo >= MIN_SPAN
                && lo.abs().max(hi.abs()) <= MAX_AXIS)
        {
            return Err(PlotError::InvalidInput(format!(
                "panel {k} ({:?}): y_range ({lo}, {hi}) must be finite, min < max, |y| <= 1e300",
                p.title
            )));
        }
    }
    Ok(())
}

/// `(min, max)`.
type Range = (f64, f64);

/// Finite x and y ranges of the drawable (both coordinates finite) samples of a panel.
fn data_ranges(p: &Panel) -> (Option<Range>, Option<Range>) {
    let mut xr = None;
    let mut yr = None;
    for s in &p.series {
        let pairs =
            s.x.iter()
                .zip(&s.y)
                .filter(|(x, y)| usable(**x) && usable(**y));
        xr = union(xr, finite_range(pairs.clone().map(|(x, _)| *x)));
        yr = union(yr, finite_range(pairs.map(|(_, y)| *y)));
    }
    (xr, yr)
}

fn legend_entries(p: &Panel, (y0, y1): (f64, f64)) -> Vec<LegendEntry> {
    let mut out = Vec::new();
    for (i, s) in p.series.iter().enumerate() {
        if s.label.is_empty() {
            continue;
        }
        let c = palette(s.color.unwrap_or(i));
        let sample = match s.style {
            SeriesStyle::Line => Sample::Line(c),
            SeriesStyle::Dashed => Sample::Dashed(c),
            SeriesStyle::Points => Sample::Points(c),
        };
        let has_data = s.x.iter().zip(&s.y).any(|(x, y)| usable(*x) && usable(*y));
        let label = if has_data {
            s.label.clone()
        } else {
            format!("{} (no data)", s.label)
        };
        out.push(LegendEntry { sample, label });
    }
    let mut seen: Vec<&str> = Vec::new();
    for (y, label) in &p.hlines {
        let visible = *y >= y0 && *y <= y1;
        if visible && !label.is_empty() && !seen.contains(&label.as_str()) {
            seen.push(label);
            out.push(LegendEntry {
                sample: Sample::Dashed(HLINE),
                label: label.clone(),
            });
        }
    }
    out
}

/// Widest tick label an axis over `lo..hi` may print, in pixels.
pub(crate) fn tick_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lo: f64,
    hi: f64,
    font: &TextStyle,
) -> Result<u32, PlotError> {
    let mut w = 0;
    for t in [0.0, 0.123_456_789, 0.5, 0.876_543_21, 1.0] {
        let s = tick_label(lo + t * (hi - lo), lo, hi);
        w = w.max(area.estimate_text_size(&s, font).map_err(backend)?.0);
    }
    Ok(w)
}

/// The panel as drawn: a `y_down` panel has its y values negated (ticks print them back), so
/// larger values land lower on the page.
fn displayed(p: &Panel) -> Cow<'_, Panel> {
    if !p.y_down {
        return Cow::Borrowed(p);
    }
    let mut q = p.clone();
    for s in &mut q.series {
        s.y.iter_mut().for_each(|v| *v = -*v);
    }
    q.hlines.iter_mut().for_each(|(y, _)| *y = -*y);
    q.y_range = p.y_range.map(|(lo, hi)| (-hi, -lo));
    Cow::Owned(q)
}

/// Dashed vertical markers and their labels, stacked from the top of the plotting area.
fn draw_markers<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panel: &Panel,
    (x0, x1): (f64, f64),
    plot: (std::ops::Range<i32>, std::ops::Range<i32>),
    map: impl Fn(f64) -> i32,
    sz: &Sizes,
    target: Target,
) -> Result<(), PlotError> {
    let (px, py) = plot;
    let font = sz.font(MARKER_FONT);
    let row = sz.px(MARKER_FONT * 1.5) as i32;
    let pad = sz.px(4.0) as i32;
    let mut k = 0;
    for m in &panel.markers {
        if !(m.x.is_finite() && m.x >= x0 && m.x <= x1) {
            continue;
        }
        let color = m.color.map_or(HLINE, palette);
        let x = map(m.x);
        let pen = Pen {
            color,
            width: sz.px(1.5),
            target,
        };
        let line = [(x, py.start), (x, py.end)];
        for d in dashes(&line, f64::from(sz.px(5.0)), f64::from(sz.px(3.0))) {
            stroke(root, &d, pen)?;
        }
        if m.label.is_empty() {
            continue;
        }
        let (tw, th) = root.estimate_text_size(&m.label, &font).map_err(backend)?;
        let (tw, th) = (tw as i32, th as i32);
        // Right of the line when it fits in the plot, else left of it.
        let left = if x + pad + tw <= px.end {
            x + pad
        } else {
            (x - pad - tw).max(px.start)
        };
        let top = py.start + pad + k * row;
        root.draw(&Rectangle::new(
            [(left - 2, top - 1), (left + tw + 2, top + th + 2)],
            WHITE.mix(0.85).filled(),
        ))
        .map_err(backend)?;
        root.draw(&Text::new(
            m.label.clone(),
            (left, top),
            font.clone()
                .color(&color)
                .pos(Pos::new(HPos::Left, VPos::Top)),
        ))
        .map_err(backend)?;
        k += 1;
    }
    Ok(())
}

/// The ranges `x` and `y` widened about their centres so that one data unit spans as many
/// pixels on both axes in a plotting area of `pw` × `ph` pixels (unchanged if either is not
/// positive).
pub(crate) fn equal_scale(
    x: (f64, f64),
    y: (f64, f64),
    pw: i32,
    ph: i32,
) -> ((f64, f64), (f64, f64)) {
    if pw <= 0 || ph <= 0 {
        return (x, y);
    }
    let per_px = ((x.1 - x.0) / f64::from(pw)).max((y.1 - y.0) / f64::from(ph));
    let widen = |(lo, hi): (f64, f64), px: i32| {
        let (mid, half) = (0.5 * (lo + hi), 0.5 * per_px * f64::from(px));
        (mid - half, mid + half)
    };
    (widen(x, pw), widen(y, ph))
}

pub fn draw<DB: DrawingBackend>(
    fig: &Figure,
    root: &DrawingArea<DB, Shift>,
    target: Target,
) -> Result<(), PlotError> {
    validate(fig)?;
    let sz = Sizes::new(fig.width, fig.height);
    let body = if fig.title.is_empty() {
        root.clone()
    } else {
        root.titled(&fig.title, sz.bold(TITLE_FONT))
            .map_err(backend)?
    };
    let n = fig.panels.len();
    let (bw, bh) = body.dim_in_pixel();
    if bh / (n as u32) < MIN_PANEL_HEIGHT || bw < 200 {
        return Err(PlotError::InvalidSize {
            width: fig.width,
            height: fig.height,
            reason: format!("too small for {n} panel(s)"),
        });
    }
    let panels: Vec<Cow<'_, Panel>> = fig.panels.iter().map(displayed).collect();
    let (mut x_range, mut y_ranges) = ranges(&panels);
    let entries: Vec<Vec<LegendEntry>> = panels
        .iter()
        .zip(&y_ranges)
        .map(|(p, r)| legend_entries(p, *r))
        .collect();
    let layout = Layout::new(root, &panels, &y_ranges, &entries, (bw, bh), &sz)?;
    let panel_h = (bh / n as u32) as i32;
    if panel_h - (layout.below_h as i32) < MIN_PANEL_HEIGHT as i32 {
        return Err(PlotError::InvalidSize {
            width: fig.width,
            height: fig.height,
            reason: format!("too small for {n} panel(s) and their legends"),
        });
    }
    if n == 1 && panels[0].equal_axes && panels[0].y_range.is_none() {
        let pw = layout.below_w - layout.legend_w as i32;
        let ph = layout.avail_h - layout.below_h as i32;
        (x_range, y_ranges[0]) = equal_scale(x_range, y_ranges[0], pw, ph);
    }
    let areas = body.split_evenly((n, 1));
    for (k, (panel, area)) in panels.iter().zip(&areas).enumerate() {
        let ranges = (x_range, y_ranges[k]);
        let x_area = layout.x_area(&panels, k);
        draw_panel(
            root,
            area,
            panel,
            x_area,
            ranges,
            &entries[k],
            &layout,
            &sz,
            target,
        )?;
    }
    Ok(())
}

/// The shared x range (the data and the markers) and each panel's y range.
fn ranges(panels: &[Cow<'_, Panel>]) -> ((f64, f64), Vec<(f64, f64)>) {
    let x_data = panels.iter().fold(None, |acc, p| {
        let marks = finite_range(p.markers.iter().map(|m| m.x));
        union(union(acc, data_ranges(p).0), marks)
    });
    let y_ranges = panels
        .iter()
        .map(|p| match p.y_range {
            Some(r) => r,
            None => {
                let h = finite_range(p.hlines.iter().map(|(y, _)| *y));
                pad_range(union(data_ranges(p).1, h), Y_MARGIN)
            }
        })
        .collect();
    (pad_range(x_data, X_MARGIN), y_ranges)
}

/// The layout every panel shares, so the x axes line up: label areas, margins, fonts and
/// where the legends go.
struct Layout {
    tick_font: TextStyle<'static>,
    desc_font: TextStyle<'static>,
    text_h: u32,
    y_area: u32,
    /// True when every panel has the same x label (then only the last one prints it).
    same_x: bool,
    /// Gaps of the x label area: under the tick labels, and above the axis label [px].
    x_gaps: (u32, u32),
    /// Left, right, top and bottom margins [px].
    margins: (u32, u32, u32, u32),
    /// Height a panel's plot may take at least, legends aside [px].
    avail_h: i32,
    /// Width of the band below a panel [px].
    below_w: i32,
    place: Placement,
    legend_w: u32,
    below_h: u32,
}

impl Layout {
    fn new<DB: DrawingBackend>(
        root: &DrawingArea<DB, Shift>,
        panels: &[Cow<'_, Panel>],
        y_ranges: &[(f64, f64)],
        entries: &[Vec<LegendEntry>],
        (bw, bh): (u32, u32),
        sz: &Sizes,
    ) -> Result<Self, PlotError> {
        let n = panels.len();
        let tick_font = sz.font(TICK_FONT);
        let desc_font = sz.font(DESC_FONT);
        let text_h = root
            .estimate_text_size("Ag[0-9]", &desc_font)
            .map_err(backend)?
            .1;
        let caption_h = root
            .estimate_text_size("Ag[0-9]", &sz.bold(CAPTION_FONT))
            .map_err(backend)?
            .1;
        let mut y_tick_w = 0;
        for &(lo, hi) in y_ranges {
            y_tick_w = y_tick_w.max(tick_width(root, lo, hi, &tick_font)?);
        }
        let any_y_desc = panels.iter().any(|p| !p.y_label.is_empty());
        let y_area = y_tick_w + sz.px(14.0) + if any_y_desc { text_h + sz.px(8.0) } else { 0 };
        let same_x = panels.windows(2).all(|w| w[0].x_label == w[1].x_label);
        let margins = (sz.px(6.0), sz.px(14.0), sz.px(6.0), sz.px(4.0));
        let mut layout = Self {
            tick_font,
            desc_font,
            text_h,
            y_area,
            same_x,
            x_gaps: (sz.px(12.0), sz.px(6.0)),
            margins,
            avail_h: 0,
            below_w: bw as i32 - (y_area + margins.0 + margins.1) as i32,
            place: Placement::None,
            legend_w: 0,
            below_h: 0,
        };
        let panel_h = (bh / n as u32) as i32;
        layout.avail_h = (0..n)
            .map(|k| {
                let cap = if panels[k].title.is_empty() {
                    0
                } else {
                    caption_h as i32 + sz.px(10.0) as i32
                };
                panel_h - cap - layout.x_area(panels, k).1 as i32 - (margins.2 + margins.3) as i32
            })
            .min()
            .unwrap_or(0);
        layout.place = placement(root, entries, bw, layout.avail_h, layout.below_w, sz)?;
        (layout.legend_w, layout.below_h) = match &layout.place {
            Placement::Right { width, .. } => (*width, 0),
            Placement::Below { height, .. } => (0, *height),
            Placement::None => (0, 0),
        };
        Ok(layout)
    }

    /// Whether panel `k` prints its x label, and the height of its x label area [px].
    fn x_area(&self, panels: &[Cow<'_, Panel>], k: usize) -> (bool, u32) {
        let show = !panels[k].x_label.is_empty() && (!self.same_x || k + 1 == panels.len());
        let (gap, desc_gap) = self.x_gaps;
        (
            show,
            self.text_h + gap + if show { self.text_h + desc_gap } else { 0 },
        )
    }
}

/// Panel `k` in its `area`: axes, grid, lines, series, markers and legend.
#[allow(clippy::too_many_arguments)]
fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    (show_x_desc, x_area): (bool, u32),
    ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
    legend: &[LegendEntry],
    layout: &Layout,
    sz: &Sizes,
    target: Target,
) -> Result<(), PlotError> {
    let (aw, ah) = area.dim_in_pixel();
    let (upper, lower) = area.split_vertically(ah.saturating_sub(layout.below_h));
    let (plot_area, legend_area) = upper.split_horizontally(aw.saturating_sub(layout.legend_w));

    let mut builder = ChartBuilder::on(&plot_area);
    builder
        .margin_top(layout.margins.2)
        .margin_bottom(layout.margins.3)
        .margin_left(layout.margins.0)
        .margin_right(layout.margins.1)
        .x_label_area_size(x_area)
        .y_label_area_size(layout.y_area);
    if !panel.title.is_empty() {
        builder.caption(&panel.title, sz.bold(CAPTION_FONT));
    }
    let mut chart = builder
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(backend)?;
    let (pw, ph) = chart.plotting_area().dim_in_pixel();

    let sign = if panel.y_down { -1.0 } else { 1.0 };
    let fx = move |v: &f64| tick_label(*v, x0, x1);
    let fy = move |v: &f64| tick_label(sign * *v, y0, y1);
    let mut mesh = chart.configure_mesh();
    mesh.x_labels((pw / sz.px(90.0)).clamp(3, 12) as usize)
        .y_labels((ph / sz.px(45.0)).clamp(3, 10) as usize)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style(layout.tick_font.clone())
        .axis_desc_style(layout.desc_font.clone())
        .bold_line_style(GRID_BOLD.stroke_width(1))
        .light_line_style(GRID_LIGHT.stroke_width(1))
        .max_light_lines(4)
        .axis_style(BLACK.stroke_width(1));
    if show_x_desc {
        mesh.x_desc(&panel.x_label);
    }
    if !panel.y_label.is_empty() {
        mesh.y_desc(&panel.y_label);
    }
    mesh.draw().map_err(backend)?;

    let bounds = Bounds { x0, x1, y0, y1 };
    let map = |p: &(f64, f64)| chart.backend_coord(p);
    let ink = Ink { root, sz, target };
    ink.hlines(panel, bounds, &map)?;
    ink.series(panel, bounds, (pw, ph), &map)?;

    let (px, py) = chart.plotting_area().get_pixel_range();
    draw_markers(
        root,
        panel,
        (x0, x1),
        (px.clone(), py.clone()),
        |x| chart.backend_coord(&(x, y0)).0,
        sz,
        target,
    )?;

    draw_placed(
        &layout.place,
        &legend_area,
        &lower,
        legend,
        (px.start, py.start),
        sz,
    )?;
    Ok(())
}
