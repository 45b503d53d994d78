//! Grouped bars over named categories (a sweep's sensitivity: one group per parameter, one bar
//! per series), with a zero line and category names under the groups (in two staggered rows
//! when one row would not hold them).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::data::{finite_range, pad_range, tick_label};
use crate::encode::{Draw, Target, backend};
use crate::figure::tick_width;
use crate::frame::{Chart, text_height, titled_body, with_legend};
use crate::legend::{LegendEntry, Sample};
use crate::style::{DESC_FONT, GRID_BOLD, Sizes, TICK_FONT, palette};
use crate::{Bars, PlotError};

impl Draw for Bars {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        _target: Target,
    ) -> Result<(), PlotError> {
        draw(self, root)
    }
}

/// The y range: `y_range`, else the values' with 0 included, padded.
fn y_range(b: &Bars) -> (f64, f64) {
    b.y_range.unwrap_or_else(|| {
        let r = finite_range(b.series.iter().flat_map(|(_, v)| v.iter().copied()));
        let (lo, hi) = r.map_or((0.0, 1.0), |(lo, hi)| (lo.min(0.0), hi.max(0.0)));
        pad_range(Some((lo, hi)), 0.08)
    })
}

pub fn draw<DB: DrawingBackend>(b: &Bars, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
    let n = b.categories.len();
    if n == 0 || b.series.is_empty() || b.series.iter().any(|(_, v)| v.len() != n) {
        return Err(PlotError::InvalidInput(format!(
            "bars: {} categories and series of lengths {:?}",
            n,
            b.series.iter().map(|(_, v)| v.len()).collect::<Vec<_>>()
        )));
    }
    let sz = Sizes::new(b.width, b.height);
    let body = titled_body(
        root,
        &b.title,
        (b.width, b.height),
        (200, 100),
        "a bar chart",
    )?;
    let (y0, y1) = y_range(b);
    let entries = vec![
        b.series
            .iter()
            .enumerate()
            .map(|(k, (label, _))| LegendEntry {
                sample: Sample::Box(palette(k)),
                label: label.clone(),
            })
            .collect::<Vec<_>>(),
    ];
    let tick_font = sz.font(TICK_FONT);
    let desc_font = sz.font(DESC_FONT);
    let text_h = text_height(root, &sz)?;
    let y_area = tick_width(root, y0, y1, &tick_font)? + text_h + sz.px(22.0);
    // Two rows of category names, then the axis title.
    let x_area = 3 * text_h + sz.px(22.0);
    let margin = sz.px(10.0);
    let framed = with_legend(root, &body, &entries, (x_area, y_area, margin), &sz)?;
    let plot_area = &framed.plot;

    let mut chart = ChartBuilder::on(plot_area)
        .margin(margin)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(0.0..n as f64, y0..y1)
        .map_err(backend)?;
    let (_, ph) = chart.plotting_area().dim_in_pixel();
    let fy = move |v: &f64| tick_label(*v, y0, y1);
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_labels((ph / sz.px(45.0)).clamp(2, 10) as usize)
        .y_label_formatter(&fy)
        .label_style(tick_font.clone())
        .axis_desc_style(desc_font.clone())
        .x_desc(&b.x_label)
        .y_desc(&b.y_label)
        .bold_line_style(GRID_BOLD.stroke_width(1))
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK.stroke_width(1))
        .draw()
        .map_err(backend)?;
    draw_bars(&mut chart, b, (y0, y1))?;
    draw_categories(root, plot_area, &chart, b, y0, (&tick_font, text_h), &sz)?;
    framed.draw_legend(&entries[0], &chart, &sz)
}

/// Each series' bars side by side in their category's slot, from 0 (clamped to the range), and
/// the zero line when the range spans it.
fn draw_bars<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    b: &Bars,
    (y0, y1): (f64, f64),
) -> Result<(), PlotError> {
    let n = b.categories.len();
    let m = b.series.len() as f64;
    for (k, (_, values)) in b.series.iter().enumerate() {
        let color = palette(k);
        chart
            .draw_series(
                values
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| v.is_finite())
                    .map(|(i, &v)| {
                        let a = i as f64 + 0.1 + 0.8 * k as f64 / m;
                        let lo = v.clamp(y0, y1).min(0.0_f64.clamp(y0, y1));
                        let hi = v.clamp(y0, y1).max(0.0_f64.clamp(y0, y1));
                        Rectangle::new([(a, lo), (a + 0.8 / m, hi)], color.filled())
                    }),
            )
            .map_err(backend)?;
    }
    if y0 < 0.0 && y1 > 0.0 {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.0, 0.0), (n as f64, 0.0)],
                BLACK.stroke_width(1),
            )))
            .map_err(backend)?;
    }
    Ok(())
}

/// Category names under their groups; staggered when one row would not hold them.
fn draw_categories<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot_area: &DrawingArea<DB, Shift>,
    chart: &Chart<'_, DB>,
    b: &Bars,
    y0: f64,
    (tick_font, text_h): (&TextStyle<'static>, u32),
    sz: &Sizes,
) -> Result<(), PlotError> {
    let n = b.categories.len();
    let slot = chart.plotting_area().dim_in_pixel().0 as f64 / n as f64;
    let widest = b
        .categories
        .iter()
        .map(|c| root.estimate_text_size(c, tick_font).map(|s| s.0))
        .collect::<Result<Vec<_>, _>>()
        .map_err(backend)?
        .into_iter()
        .max()
        .unwrap_or(0);
    let staggered = widest as f64 > 0.95 * slot;
    let font = tick_font.clone().pos(Pos::new(HPos::Center, VPos::Top));
    for (i, c) in b.categories.iter().enumerate() {
        let (x, y) = chart.backend_coord(&(i as f64 + 0.5, y0));
        let row = if staggered && i % 2 == 1 { text_h } else { 0 };
        plot_area
            .draw(&Text::new(
                c.clone(),
                (
                    x - plot_area.get_base_pixel().0,
                    y + sz.px(6.0) as i32 + row as i32 - plot_area.get_base_pixel().1,
                ),
                font.clone(),
            ))
            .map_err(backend)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::Bars;

    fn bars() -> Bars {
        Bars {
            title: "Sensitivity".into(),
            x_label: "parameter".into(),
            y_label: "Spearman ρ [-]".into(),
            categories: vec!["kp_z".into(), "z".into(), "θ₀".into()],
            series: vec![
                (
                    "ρ with rms_depth_error".into(),
                    vec![-0.84, -0.48, f64::NAN],
                ),
                ("ρ with max_depth_error".into(), vec![-0.87, -0.42, 0.02]),
            ],
            y_range: Some((-1.0, 1.0)),
            width: 900,
            height: 500,
        }
    }

    #[test]
    fn every_category_and_legend_label_is_drawn_whole() {
        let svg = bars().render_svg().unwrap();
        let texts: Vec<String> = crate::svg_texts(&svg).into_iter().map(|t| t.text).collect();
        for want in [
            "kp_z",
            "z",
            "θ₀",
            "ρ with rms_depth_error",
            "ρ with max_depth_error",
            "Sensitivity",
        ] {
            assert!(texts.iter().any(|t| t == want), "{want:?} not in {texts:?}");
        }
        assert!(bars().render_png().unwrap().starts_with(b"\x89PNG"));
    }

    #[test]
    fn mismatched_series_are_refused() {
        let mut b = bars();
        b.series[0].1.pop();
        assert!(b.render_svg().is_err());
        b.series.clear();
        assert!(b.render_svg().is_err());
    }
}
