//! Counts of a sample in equal bins.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::data::{finite_range, pad_range, tick_label, usable};
use crate::encode::{Draw, Target, backend};
use crate::figure::tick_width;
use crate::frame::{Chart, text_height, titled_body, with_legend};
use crate::legend::{LegendEntry, Sample};
use crate::style::{DESC_FONT, GRID_BOLD, Sizes, TICK_FONT, TITLE_FONT, palette};
use crate::{Histogram, PlotError};

/// Most bins accepted.
pub const MAX_BINS: usize = 10_000;

impl Draw for Histogram {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        _target: Target,
    ) -> Result<(), PlotError> {
        draw(self, root)
    }
}

/// The bin of `v` among `bins` equal bins from `lo` to `hi` (`hi > lo`); values outside the
/// range fall into the first or last bin.
pub fn bin_index(v: f64, (lo, hi): (f64, f64), bins: usize) -> usize {
    let t = (v - lo) / (hi - lo) * bins as f64;
    (t.floor().max(0.0) as usize).min(bins - 1)
}

/// Bin edges and counts of the finite values; `None` when there is none.
fn bin(values: &[f64], bins: usize) -> Option<((f64, f64), Vec<u64>)> {
    let range = pad_range(Some(finite_range(values.iter().copied())?), 0.0);
    let mut counts = vec![0u64; bins];
    for v in values.iter().filter(|v| usable(**v)) {
        counts[bin_index(*v, range, bins)] += 1;
    }
    Some((range, counts))
}

/// `v` to 4 significant digits (an exponent outside 10⁻³..10⁶).
pub fn four_digits(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().floor() as i32;
    if !(-3..6).contains(&e) {
        return format!("{v:.3e}");
    }
    let digits = (3 - e).max(0) as usize;
    format!("{v:.digits$}")
}

/// The unit of an axis label that ends in `[unit]` (none for `[-]`), with a leading space.
fn unit_of(label: &str) -> String {
    let l = label.trim_end();
    match l.strip_suffix(']').and_then(|r| r.rsplit_once('[')) {
        Some((_, u)) if !u.is_empty() && u != "-" => format!(" {u}"),
        _ => String::new(),
    }
}

/// The statement of a sample whose finite values are all `v`: `all N values: v unit`.
pub fn single_value_text(n: usize, v: f64, x_label: &str) -> String {
    format!("all {n} values: {}{}", four_digits(v), unit_of(x_label))
}

/// A sample of one value: no bars on an invented spread, the value stated under the label.
fn draw_single<DB: DrawingBackend>(
    h: &Histogram,
    body: &DrawingArea<DB, Shift>,
    sz: &Sizes,
    (n, v, skipped): (usize, f64, usize),
) -> Result<(), PlotError> {
    let (w, ht) = body.dim_in_pixel();
    let (cx, cy) = (w as i32 / 2, ht as i32 / 2);
    let centre = Pos::new(HPos::Center, VPos::Center);
    let mut lines = vec![
        (h.x_label.clone(), sz.font(DESC_FONT)),
        (single_value_text(n, v, &h.x_label), sz.bold(TITLE_FONT)),
    ];
    if skipped > 0 {
        lines.push((format!("{skipped} non-finite skipped"), sz.font(DESC_FONT)));
    }
    let step = sz.px(34.0) as i32;
    let top = cy - step * (lines.len() as i32 - 1) / 2;
    for (k, (text, font)) in lines.into_iter().enumerate() {
        body.draw(&Text::new(
            text,
            (cx, top + step * k as i32),
            font.pos(centre),
        ))
        .map_err(backend)?;
    }
    Ok(())
}

/// The legend: count and bins, and what was left out.
fn legend(
    h: &Histogram,
    color: RGBColor,
    finite: usize,
    skipped: usize,
    no_finite: bool,
) -> Vec<LegendEntry> {
    let mut entries = vec![LegendEntry {
        sample: Sample::Box(color),
        label: format!("n = {finite}, {} bins", h.bins),
    }];
    if skipped > 0 {
        entries.push(LegendEntry {
            sample: Sample::None,
            label: format!("{skipped} non-finite skipped"),
        });
    }
    if no_finite {
        entries.push(LegendEntry {
            sample: Sample::None,
            label: "no finite values".into(),
        });
    }
    entries
}

/// The axes: numbers along x, whole counts up y, a grid of horizontal lines.
fn draw_axes<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    h: &Histogram,
    (x0, x1): (f64, f64),
    (tick_font, desc_font): (&TextStyle<'static>, &TextStyle<'static>),
    sz: &Sizes,
) -> Result<(), PlotError> {
    let (pw, ph) = chart.plotting_area().dim_in_pixel();
    let fx = move |v: &f64| tick_label(*v, x0, x1);
    // Counts are integers: no fractional tick labels.
    let fy = move |v: &f64| {
        if v.fract().abs() < 1e-9 {
            format!("{v:.0}")
        } else {
            String::new()
        }
    };
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels((pw / sz.px(90.0)).clamp(3, 12) as usize)
        .y_labels((ph / sz.px(45.0)).clamp(2, 10) as usize)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style(tick_font.clone())
        .axis_desc_style(desc_font.clone())
        .x_desc(&h.x_label)
        .y_desc("count")
        .bold_line_style(GRID_BOLD.stroke_width(1))
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK.stroke_width(1))
        .draw()
        .map_err(backend)?;
    Ok(())
}

/// The bars of `counts` over `lo..hi` (equal widths), white-outlined when `outlined`.
fn draw_bars<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    ((lo, hi), counts): &((f64, f64), Vec<u64>),
    color: RGBColor,
    outlined: bool,
) -> Result<(), PlotError> {
    let w = (hi - lo) / counts.len() as f64;
    let bars = counts.iter().enumerate().filter(|(_, c)| **c > 0);
    chart
        .draw_series(bars.clone().map(|(i, &c)| {
            let a = lo + w * i as f64;
            Rectangle::new([(a, 0.0), (a + w, c as f64)], color.filled())
        }))
        .map_err(backend)?;
    if outlined {
        chart
            .draw_series(bars.map(|(i, &c)| {
                let a = lo + w * i as f64;
                Rectangle::new([(a, 0.0), (a + w, c as f64)], WHITE.stroke_width(1))
            }))
            .map_err(backend)?;
    }
    Ok(())
}

pub fn draw<DB: DrawingBackend>(
    h: &Histogram,
    root: &DrawingArea<DB, Shift>,
) -> Result<(), PlotError> {
    if h.bins == 0 || h.bins > MAX_BINS {
        return Err(PlotError::InvalidInput(format!(
            "histogram: bins must be 1..={MAX_BINS}, got {}",
            h.bins
        )));
    }
    let sz = Sizes::new(h.width, h.height);
    let body = titled_body(
        root,
        &h.title,
        (h.width, h.height),
        (200, 100),
        "a histogram",
    )?;

    let binned = bin(&h.values, h.bins);
    let finite = h.values.iter().filter(|v| usable(**v)).count();
    let skipped = h.values.len() - finite;
    if let Some((lo, hi)) = finite_range(h.values.iter().copied())
        && lo == hi
    {
        return draw_single(h, &body, &sz, (finite, lo, skipped));
    }
    let (x0, x1) = match &binned {
        Some(((lo, hi), _)) => pad_range(Some((*lo, *hi)), 0.02),
        None => (0.0, 1.0),
    };
    let max_count = binned
        .as_ref()
        .and_then(|(_, c)| c.iter().max().copied())
        .unwrap_or(0);
    let (y0, y1) = (0.0, (max_count.max(1) as f64) * 1.08);

    let color = palette(0);
    let entries = legend(h, color, finite, skipped, binned.is_none());
    let tick_font = sz.font(TICK_FONT);
    let desc_font = sz.font(DESC_FONT);
    let text_h = text_height(root, &sz)?;
    let y_area = tick_width(root, y0, y1, &tick_font)? + text_h + sz.px(22.0);
    let x_area = 2 * text_h + sz.px(18.0);
    let margin = sz.px(10.0);
    let entries = vec![entries];
    let framed = with_legend(root, &body, &entries, (x_area, y_area, margin), &sz)?;
    let plot_area = &framed.plot;

    let mut chart = ChartBuilder::on(plot_area)
        .margin(margin)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(backend)?;
    let pw = chart.plotting_area().dim_in_pixel().0;
    draw_axes(&mut chart, h, (x0, x1), (&tick_font, &desc_font), &sz)?;

    if let Some(binned) = &binned {
        // Thin white outlines separate adjacent bars (skipped when bars are under ~3 px).
        draw_bars(&mut chart, binned, color, pw as usize >= 3 * h.bins)?;
    }

    framed.draw_legend(&entries[0], &chart, &sz)
}
