//! Stacked time-series panels with a shared x range and a legend column on the right.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::data::{
    Bounds, DECIMATE_THRESHOLD, MAX_AXIS, MIN_SPAN, clip_polyline, decimate_line, decimate_points,
    finite_range, finite_segments, pad_range, tick_label, union, usable,
};
use crate::encode::{Draw, Target, backend};
use crate::style::{GRID_BOLD, GRID_LIGHT, HLINE, Sizes, palette};
use crate::{Figure, Panel, PlotError, SeriesStyle};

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

/// Shortens `text` with an ellipsis until it measures at most `max_w` pixels.
pub(crate) fn fit_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    font: &TextStyle,
    max_w: u32,
) -> Result<String, PlotError> {
    let width = |t: &str| area.estimate_text_size(t, font).map(|(w, _)| w);
    if width(text).map_err(backend)? <= max_w {
        return Ok(text.to_string());
    }
    let mut chars: Vec<char> = text.chars().collect();
    while !chars.is_empty() {
        chars.pop();
        let t: String = chars.iter().collect::<String>() + "…";
        if width(&t).map_err(backend)? <= max_w {
            return Ok(t);
        }
    }
    Ok(String::new())
}

/// Width of the legend column needed for `labels` (0 when there are none).
pub(crate) fn legend_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    labels: &[&str],
    sz: &Sizes,
    max_w: u32,
) -> Result<u32, PlotError> {
    if labels.is_empty() {
        return Ok(0);
    }
    let font = sz.font(13.0);
    let mut text_w = 0;
    for l in labels {
        text_w = text_w.max(area.estimate_text_size(l, &font).map_err(backend)?.0);
    }
    let w = sz.px(12.0) + sz.px(28.0) + sz.px(6.0) + text_w + sz.px(12.0);
    Ok(w.min(max_w))
}

/// Draws a framed legend in `area` (its own coordinates), rows starting at `top`.
pub(crate) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    top: i32,
    max_h: i32,
    sz: &Sizes,
) -> Result<(), PlotError> {
    if entries.is_empty() {
        return Ok(());
    }
    let (aw, _) = area.dim_in_pixel();
    let font = sz.font(13.0);
    let row = sz.px(20.0) as i32;
    let pad = sz.px(6.0) as i32;
    let x0 = sz.px(12.0) as i32;
    let sample_w = sz.px(28.0) as i32;
    let text_x = x0 + pad + sample_w + sz.px(6.0) as i32;
    let max_text = (aw as i32 - text_x - pad).max(0) as u32;
    let fits = ((max_h - 2 * pad) / row).max(1) as usize;
    let (shown, more) = if entries.len() > fits {
        (&entries[..fits - 1], entries.len() - (fits - 1))
    } else {
        (entries, 0)
    };
    let rows = shown.len() as i32 + i32::from(more > 0);
    let frame = [
        (x0, top),
        (aw as i32 - sz.px(2.0) as i32, top + rows * row + 2 * pad),
    ];
    area.draw(&Rectangle::new(frame, WHITE.filled()))
        .map_err(backend)?;
    area.draw(&Rectangle::new(frame, GRID_BOLD.stroke_width(1)))
        .map_err(backend)?;
    let lw = sz.px(2.0);
    for (k, e) in shown.iter().enumerate() {
        let yc = top + pad + row * k as i32 + row / 2;
        let (sx0, sx1) = (x0 + pad, x0 + pad + sample_w);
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
                    sz.px(3.5) as i32,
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
        let label = fit_text(area, &e.label, &font, max_text)?;
        area.draw(&Text::new(
            label,
            (text_x, yc),
            font.pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(backend)?;
    }
    if more > 0 {
        let yc = top + pad + row * shown.len() as i32 + row / 2;
        area.draw(&Text::new(
            format!("… {more} more"),
            (x0 + pad, yc),
            font.pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(backend)?;
    }
    Ok(())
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

/// A line pen in pixels.
#[derive(Debug, Clone, Copy)]
struct Pen {
    color: RGBColor,
    width: u32,
    target: Target,
}

/// Strokes a pixel polyline on `root` (absolute backend coordinates).
///
/// SVG gets one `<polyline>` with a stroke width. The bitmap backend fills wide paths as one
/// polygon, which smears across the plot when a path folds back on itself (noisy or decimated
/// data), so there the line is drawn as `width × width` one-pixel passes (a square brush).
fn stroke<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    pts: &[(i32, i32)],
    pen: Pen,
) -> Result<(), PlotError> {
    if pts.len() < 2 {
        return Ok(());
    }
    match pen.target {
        Target::Svg => root
            .draw(&PathElement::new(
                pts.to_vec(),
                pen.color.stroke_width(pen.width),
            ))
            .map_err(backend),
        Target::Bitmap => {
            let w = pen.width.max(1) as i32;
            let o = -(w - 1) / 2;
            for dx in 0..w {
                for dy in 0..w {
                    let shifted = pts.iter().map(|&(x, y)| (x + dx + o, y + dy + o));
                    root.draw(&PathElement::new(
                        shifted.collect::<Vec<_>>(),
                        pen.color.stroke_width(1),
                    ))
                    .map_err(backend)?;
                }
            }
            Ok(())
        }
    }
}

/// Cuts a pixel polyline into dashes of `on` pixels separated by `off` pixels.
fn dashes(pts: &[(i32, i32)], on: f64, off: f64) -> Vec<Vec<(i32, i32)>> {
    let round = |x: f64, y: f64| (x.round() as i32, y.round() as i32);
    let mut out = Vec::new();
    let Some(&first) = pts.first() else {
        return out;
    };
    let mut cur = vec![first];
    let mut drawing = true;
    let mut left = on;
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
        let len = dx.hypot(dy);
        let mut t = 0.0;
        while len - t > 1e-9 {
            let step = left.min(len - t);
            t += step;
            left -= step;
            let p = round(f64::from(a.0) + dx * t / len, f64::from(a.1) + dy * t / len);
            if drawing {
                cur.push(p);
            }
            if left <= 1e-9 {
                if drawing {
                    out.push(std::mem::take(&mut cur));
                } else {
                    cur = vec![p];
                }
                drawing = !drawing;
                left = if drawing { on } else { off };
            }
        }
    }
    if drawing && cur.len() > 1 {
        out.push(cur);
    }
    out
}

/// Maps data points to pixels, dropping consecutive duplicates.
fn to_pixels(pts: &[(f64, f64)], map: impl Fn(&(f64, f64)) -> (i32, i32)) -> Vec<(i32, i32)> {
    let mut out: Vec<(i32, i32)> = Vec::with_capacity(pts.len());
    for p in pts {
        let q = map(p);
        if out.last() != Some(&q) {
            out.push(q);
        }
    }
    out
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
        root.titled(&fig.title, sz.bold(22.0)).map_err(backend)?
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

    // Shared x range; per-panel y ranges.
    let x_data = fig
        .panels
        .iter()
        .fold(None, |acc, p| union(acc, data_ranges(p).0));
    let (x0, x1) = pad_range(x_data, X_MARGIN);
    let y_ranges: Vec<(f64, f64)> = fig
        .panels
        .iter()
        .map(|p| match p.y_range {
            Some(r) => r,
            None => {
                let h = finite_range(p.hlines.iter().map(|(y, _)| *y));
                pad_range(union(data_ranges(p).1, h), Y_MARGIN)
            }
        })
        .collect();

    // Layout shared by all panels, so the x axes line up.
    let entries: Vec<Vec<LegendEntry>> = fig
        .panels
        .iter()
        .zip(&y_ranges)
        .map(|(p, r)| legend_entries(p, *r))
        .collect();
    let labels: Vec<&str> = entries.iter().flatten().map(|e| e.label.as_str()).collect();
    let legend_w = legend_width(root, &labels, &sz, bw * 2 / 5)?;
    let tick_font = sz.font(13.0);
    let desc_font = sz.font(15.0);
    let text_h = root
        .estimate_text_size("Ag[0-9]", &desc_font)
        .map_err(backend)?
        .1;
    let mut y_tick_w = 0;
    for &(lo, hi) in &y_ranges {
        y_tick_w = y_tick_w.max(tick_width(root, lo, hi, &tick_font)?);
    }
    let any_y_desc = fig.panels.iter().any(|p| !p.y_label.is_empty());
    let y_area = y_tick_w + sz.px(14.0) + if any_y_desc { text_h + sz.px(8.0) } else { 0 };
    let same_x = fig.panels.windows(2).all(|w| w[0].x_label == w[1].x_label);

    let areas = body.split_evenly((n, 1));
    for (k, (panel, area)) in fig.panels.iter().zip(&areas).enumerate() {
        let (aw, _) = area.dim_in_pixel();
        let (plot_area, legend_area) = area.split_horizontally(aw.saturating_sub(legend_w));
        let show_x_desc = !panel.x_label.is_empty() && (!same_x || k + 1 == n);
        let x_area = text_h + sz.px(12.0) + if show_x_desc { text_h + sz.px(6.0) } else { 0 };
        let (y0, y1) = y_ranges[k];

        let mut builder = ChartBuilder::on(&plot_area);
        builder
            .margin_top(sz.px(6.0))
            .margin_bottom(sz.px(4.0))
            .margin_left(sz.px(6.0))
            .margin_right(sz.px(14.0))
            .x_label_area_size(x_area)
            .y_label_area_size(y_area);
        if !panel.title.is_empty() {
            builder.caption(&panel.title, sz.bold(15.0));
        }
        let mut chart = builder
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(backend)?;
        let (pw, ph) = chart.plotting_area().dim_in_pixel();

        let fx = move |v: &f64| tick_label(*v, x0, x1);
        let fy = move |v: &f64| tick_label(*v, y0, y1);
        let mut mesh = chart.configure_mesh();
        mesh.x_labels((pw / sz.px(90.0)).clamp(3, 12) as usize)
            .y_labels((ph / sz.px(45.0)).clamp(3, 10) as usize)
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .label_style(tick_font.clone())
            .axis_desc_style(desc_font.clone())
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
        let lw = sz.px(2.0);
        let (dash_on, dash_off) = (f64::from(sz.px(9.0)), f64::from(sz.px(5.0)));
        let map = |p: &(f64, f64)| chart.backend_coord(p);

        for (y, _) in &panel.hlines {
            if *y >= y0 && *y <= y1 {
                let px = to_pixels(&[(x0, *y), (x1, *y)], map);
                let pen = Pen {
                    color: HLINE,
                    width: sz.px(1.5),
                    target,
                };
                for d in dashes(&px, f64::from(sz.px(7.0)), f64::from(sz.px(4.0))) {
                    stroke(root, &d, pen)?;
                }
            }
        }

        for (i, s) in panel.series.iter().enumerate() {
            let color = palette(s.color.unwrap_or(i));
            let pen = Pen {
                color,
                width: lw,
                target,
            };
            let segs = finite_segments(&s.x, &s.y);
            let total: usize = segs.iter().map(Vec::len).sum();
            let decimate = total > DECIMATE_THRESHOLD;
            match s.style {
                SeriesStyle::Line | SeriesStyle::Dashed => {
                    for seg in segs {
                        let seg = if decimate {
                            decimate_line(&seg, x0, x1, pw as usize)
                        } else {
                            seg
                        };
                        for poly in clip_polyline(&seg, bounds) {
                            let px = to_pixels(&poly, map);
                            if px.len() == 1 {
                                root.draw(&Circle::new(px[0], sz.px(1.5), color.filled()))
                                    .map_err(backend)?;
                            } else if s.style == SeriesStyle::Line {
                                stroke(root, &px, pen)?;
                            } else {
                                for d in dashes(&px, dash_on, dash_off) {
                                    stroke(root, &d, pen)?;
                                }
                            }
                        }
                    }
                }
                SeriesStyle::Points => {
                    let pts: Vec<(f64, f64)> = segs
                        .into_iter()
                        .flatten()
                        .filter(|&(x, y)| x >= x0 && x <= x1 && y >= y0 && y <= y1)
                        .collect();
                    let pts = if decimate {
                        decimate_points(&pts, bounds, pw as usize, ph as usize)
                    } else {
                        pts
                    };
                    for p in to_pixels(&pts, map) {
                        root.draw(&Circle::new(p, sz.px(3.0), color.filled()))
                            .map_err(backend)?;
                    }
                }
            }
        }

        // Legend column, aligned with the top of the plotting area.
        let (_, py) = chart.plotting_area().get_pixel_range();
        let base = legend_area.get_base_pixel();
        draw_legend(
            &legend_area,
            &entries[k],
            py.start - base.1,
            py.end - py.start,
            &sz,
        )?;
    }
    Ok(())
}
