//! Values over an (x, y) grid with a colour bar; non-finite cells in a "failed" colour.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::data::{MAX_AXIS, MIN_SPAN, finite_range, pad_range, tick_label, usable};
use crate::encode::{Draw, Target, backend};
use crate::figure::tick_width;
use crate::frame::{text_height, titled_body};
use crate::legend::{LegendEntry, LegendGrid, LegendStyle, Sample, draw_legend};
use crate::style::{DESC_FONT, FAILED, Sizes, TICK_FONT, viridis};
use crate::{HeatMap, PlotError};

/// Colour-bar resolution (bands drawn).
const BANDS: usize = 128;

impl Draw for HeatMap {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        _target: Target,
    ) -> Result<(), PlotError> {
        draw(self, root)
    }
}

fn check_axis(name: &str, c: &[f64]) -> Result<(), PlotError> {
    if c.is_empty() {
        return Err(PlotError::InvalidInput(format!(
            "heat map: {name} is empty"
        )));
    }
    if c.iter().any(|v| !v.is_finite()) {
        return Err(PlotError::InvalidInput(format!(
            "heat map: {name} has non-finite values"
        )));
    }
    if c.windows(2).any(|w| w[1] <= w[0]) {
        return Err(PlotError::InvalidInput(format!(
            "heat map: {name} must be strictly increasing"
        )));
    }
    Ok(())
}

/// Cell edges around centres `c` (strictly increasing, non-empty).
fn edges(c: &[f64]) -> Vec<f64> {
    if c.len() == 1 {
        let (a, b) = pad_range(Some((c[0], c[0])), 0.0);
        return vec![a, b];
    }
    let n = c.len();
    let mut e = Vec::with_capacity(n + 1);
    e.push(c[0] - 0.5 * (c[1] - c[0]));
    e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
    e
}

/// A tick label: the number, or on a category axis the name of the cell whose centre `v` is
/// (none between cells).
fn axis_tick(v: f64, (lo, hi): (f64, f64), c: &[f64], ticks: &[String]) -> String {
    if ticks.is_empty() {
        return tick_label(v, lo, hi);
    }
    c.iter()
        .position(|x| (x - v).abs() < 1e-9 * (hi - lo).max(1.0))
        .map(|i| ticks[i].clone())
        .unwrap_or_default()
}

/// The heat map's shape: ticks and values against the axes.
fn validate(hm: &HeatMap) -> Result<(), PlotError> {
    check_axis("x", &hm.x)?;
    check_axis("y", &hm.y)?;
    for (name, ticks, c) in [("x", &hm.x_ticks, &hm.x), ("y", &hm.y_ticks, &hm.y)] {
        if !ticks.is_empty() && ticks.len() != c.len() {
            return Err(PlotError::LengthMismatch {
                what: format!("heat map: {name}_ticks vs {name}"),
                left: ticks.len(),
                right: c.len(),
            });
        }
    }
    let cells = hm.x.len().saturating_mul(hm.y.len());
    if hm.values.len() != cells {
        return Err(PlotError::LengthMismatch {
            what: "heat map: values vs x.len() * y.len()".into(),
            left: hm.values.len(),
            right: cells,
        });
    }
    Ok(())
}

/// A range lo..hi.
type Span = (f64, f64);

/// The x and y ranges the cells cover, checked drawable.
fn spans(ex: &[f64], ey: &[f64]) -> Result<(Span, Span), PlotError> {
    let (x0, x1) = (ex[0], ex[ex.len() - 1]);
    let (y0, y1) = (ey[0], ey[ey.len() - 1]);
    for (name, a, b) in [("x", x0, x1), ("y", y0, y1)] {
        if !(b - a >= MIN_SPAN && a.abs().max(b.abs()) <= MAX_AXIS) {
            return Err(PlotError::InvalidInput(format!(
                "heat map: {name} cells span {a}..{b}, outside ±1e300 or too narrow"
            )));
        }
    }
    Ok(((x0, x1), (y0, y1)))
}

pub fn draw<DB: DrawingBackend>(
    hm: &HeatMap,
    root: &DrawingArea<DB, Shift>,
) -> Result<(), PlotError> {
    validate(hm)?;
    let sz = Sizes::new(hm.width, hm.height);
    let body = titled_body(
        root,
        &hm.title,
        (hm.width, hm.height),
        (260, 120),
        "a heat map",
    )?;
    let bw = body.dim_in_pixel().0;

    let (ex, ey) = (edges(&hm.x), edges(&hm.y));
    let (x, (y0, y1)) = spans(&ex, &ey)?;
    let (v0, v1) = pad_range(finite_range(hm.values.iter().copied()), 0.0);
    let cells = Cells {
        ex,
        ey,
        x,
        y: (y0, y1),
        v: (v0, v1),
    };
    let failed = hm.values.iter().filter(|v| !usable(**v)).count();

    let tick_font = sz.font(TICK_FONT);
    let desc_font = sz.font(DESC_FONT);
    let text_h = text_height(root, &sz)?;
    let x_area = 2 * text_h + sz.px(18.0);
    let y_area = tick_width(root, y0, y1, &tick_font)? + text_h + sz.px(22.0);
    let cb_labels = tick_width(root, v0, v1, &tick_font)? + text_h + sz.px(22.0);
    let legend = FailedLegend::new(root, failed, &sz)?;
    let cb_w = (sz.px(30.0) + cb_labels).max(legend.width);
    let (main, column) = body.split_horizontally(bw.saturating_sub(cb_w + sz.px(10.0)));

    let py = draw_map(
        &main,
        hm,
        &cells,
        (x_area, y_area),
        (&tick_font, &desc_font),
        &sz,
    )?;

    // Colour bar, its top aligned with the map; the failed legend underneath.
    let base = column.get_base_pixel();
    let top = py.start - base.1;
    let legend_h = if failed > 0 {
        legend.grid.size(&legend.style).1 + sz.px(12.0) as i32
    } else {
        0
    };
    let cb_bottom = (py.end - base.1 - legend_h).max(top + 20);
    let (cb_area, legend_area) = column.split_vertically(cb_bottom);
    let fonts = (&tick_font, &desc_font);
    draw_colorbar(
        &cb_area,
        (top, cb_bottom),
        cb_labels,
        (v0, v1),
        &hm.value_label,
        fonts,
        &sz,
    )?;
    if failed > 0 {
        draw_legend(
            &legend_area,
            &[legend.entry],
            (legend.style.inset, sz.px(6.0) as i32),
            legend.grid,
            &legend.style,
        )?;
    }
    Ok(())
}

/// The legend entry for failed cells, and its layout (no width when no cell failed).
struct FailedLegend {
    entry: LegendEntry,
    style: LegendStyle,
    grid: LegendGrid,
    width: u32,
}

impl FailedLegend {
    fn new<DB: DrawingBackend>(
        root: &DrawingArea<DB, Shift>,
        failed: usize,
        sz: &Sizes,
    ) -> Result<Self, PlotError> {
        let entry = LegendEntry {
            sample: Sample::Box(FAILED),
            label: format!("failed ({failed})"),
        };
        let style = LegendStyle::new(sz, 1.0);
        let grid = LegendGrid::column(1, style.entry_width(root, &[entry.label.as_str()])?);
        let width = if failed > 0 {
            (style.inset + grid.size(&style).0) as u32 + sz.px(4.0)
        } else {
            0
        };
        Ok(Self {
            entry,
            style,
            grid,
            width,
        })
    }
}

/// Where the cells go: their edges, and the ranges the cells and the values span.
struct Cells {
    ex: Vec<f64>,
    ey: Vec<f64>,
    x: Span,
    y: Span,
    v: Span,
}

/// The map in `main`: axes (`label_areas` = x, y label room \[px\]) and one rectangle per
/// cell. Returns the plotting area's vertical pixel range (the colour bar aligns with it).
fn draw_map<DB: DrawingBackend>(
    main: &DrawingArea<DB, Shift>,
    hm: &HeatMap,
    cells: &Cells,
    (x_area, y_area): (u32, u32),
    (tick_font, desc_font): (&TextStyle<'static>, &TextStyle<'static>),
    sz: &Sizes,
) -> Result<std::ops::Range<i32>, PlotError> {
    let Cells {
        ex,
        ey,
        x: (x0, x1),
        y: (y0, y1),
        v: (v0, v1),
    } = cells;
    let ((x0, x1), (y0, y1), (v0, v1)) = ((*x0, *x1), (*y0, *y1), (*v0, *v1));
    let mut chart = ChartBuilder::on(main)
        .margin(sz.px(10.0))
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(backend)?;
    let (pw, ph) = chart.plotting_area().dim_in_pixel();
    let fx = |v: &f64| axis_tick(*v, (x0, x1), &hm.x, &hm.x_ticks);
    let fy = |v: &f64| axis_tick(*v, (y0, y1), &hm.y, &hm.y_ticks);
    // Categories: at most one label per cell (the key points are then whole numbers).
    let labels = |room: u32, hi: u32, c: &[f64], ticks: &[String]| {
        let n = room.clamp(2, hi) as usize;
        if ticks.is_empty() { n } else { n.min(c.len()) }
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(labels(pw / sz.px(90.0), 12, &hm.x, &hm.x_ticks))
        .y_labels(labels(ph / sz.px(45.0), 10, &hm.y, &hm.y_ticks))
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style(tick_font.clone())
        .axis_desc_style(desc_font.clone())
        .x_desc(&hm.x_label)
        .y_desc(&hm.y_label)
        .axis_style(BLACK.stroke_width(1))
        .draw()
        .map_err(backend)?;
    let nx = hm.x.len();
    chart
        .draw_series(hm.values.iter().enumerate().map(|(k, &v)| {
            let (i, j) = (k % nx, k / nx);
            let color = if usable(v) {
                viridis((v - v0) / (v1 - v0))
            } else {
                FAILED
            };
            Rectangle::new([(ex[i], ey[j]), (ex[i + 1], ey[j + 1])], color.filled())
        }))
        .map_err(backend)?;

    Ok(chart.plotting_area().get_pixel_range().1)
}

/// The colour bar of values `v0..v1` in `area`, from `top` to `bottom` [px], its labels in
/// `labels_w` pixels on the right.
fn draw_colorbar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (top, bottom): (i32, i32),
    labels_w: u32,
    (v0, v1): (f64, f64),
    value_label: &str,
    (tick_font, desc_font): (&TextStyle<'static>, &TextStyle<'static>),
    sz: &Sizes,
) -> Result<(), PlotError> {
    let mut cb = ChartBuilder::on(area)
        .margin_top(top.max(0) as u32)
        .margin_bottom(0)
        .margin_right(sz.px(4.0))
        .right_y_label_area_size(labels_w)
        .build_cartesian_2d(0.0..1.0, v0..v1)
        .map_err(backend)?;
    let fv = move |v: &f64| tick_label(*v, v0, v1);
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(((bottom - top).max(0) as u32 / sz.px(40.0)).clamp(2, 10) as usize)
        .y_label_formatter(&fv)
        .label_style(tick_font.clone())
        .axis_desc_style(desc_font.clone())
        .y_desc(value_label)
        .axis_style(BLACK.stroke_width(1))
        .draw()
        .map_err(backend)?;
    let step = (v1 - v0) / BANDS as f64;
    cb.draw_series((0..BANDS).map(|b| {
        let a = v0 + step * b as f64;
        let color = viridis((b as f64 + 0.5) / BANDS as f64);
        Rectangle::new([(0.0, a), (1.0, a + step)], color.filled())
    }))
    .map_err(backend)?;
    Ok(())
}
