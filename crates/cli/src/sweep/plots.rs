//! The sweep's figures: heat maps of a 2-D grid, RMS against the value of a 1-D grid, and
//! the histogram and depth-error envelope of a dispersion.

use auvdive_plot::{Figure, HeatMap, Histogram, Panel, Series, SeriesStyle};
use auvdive_sim::output::write_atomic;
use auvdive_sim::sweep::aggregate::{Aggregate, GridCells};
use auvdive_sim::sweep::label::axis_title;
use auvdive_sim::sweep::plan::{Axis, Plan};
use std::path::Path;

/// Numeric, strictly increasing axis values, else their indices (and whether they are).
fn axis_coords(axis: &Axis) -> (Vec<f64>, bool) {
    let nums: Option<Vec<f64>> = (0..axis.len())
        .map(|j| match axis.value(j) {
            toml::Value::Float(f) => Some(f),
            toml::Value::Integer(i) => Some(i as f64),
            _ => None,
        })
        .collect();
    match nums {
        Some(n) if n.windows(2).all(|w| w[1] > w[0]) => (n, true),
        _ => ((0..axis.len()).map(|i| i as f64).collect(), false),
    }
}

/// Heat-map coordinates of an axis: its values on a continuous axis when they are evenly
/// spaced numbers (a `linspace`, or a list that is one), else categories: equal cells at
/// 0, 1, 2, ... labelled with the runs.csv cells of the values.
fn heatmap_coords(axis: &Axis) -> (Vec<f64>, Vec<String>) {
    let (x, numeric) = axis_coords(axis);
    let span = x.last().copied().unwrap_or(0.0) - x.first().copied().unwrap_or(0.0);
    let step = span / (x.len().max(2) - 1) as f64;
    let even = matches!(
        axis.values,
        auvdive_sim::sweep::plan::AxisValues::Linspace { .. }
    ) || x
        .windows(2)
        .all(|w| ((w[1] - w[0]) - step).abs() <= 1e-9 * span.abs());
    if numeric && even {
        return (x, Vec::new());
    }
    let mut buf = ryu::Buffer::new();
    let ticks = (0..axis.len())
        .map(|j| auvdive_sim::sweep::plan::cell(&axis.value(j), &mut buf))
        .collect();
    ((0..axis.len()).map(|i| i as f64).collect(), ticks)
}

pub(crate) fn save(
    dir: &Path,
    stem: &str,
    png: Result<Vec<u8>, auvdive_plot::PlotError>,
    svg: Result<String, auvdive_plot::PlotError>,
) -> Result<(), auvdive_sim::Error> {
    #[cfg(feature = "pdf")]
    let svg = svg.and_then(|s| Ok((Some(auvdive_plot::svg_to_pdf(&s)?), s)));
    #[cfg(not(feature = "pdf"))]
    let svg = svg.map(|s| (None::<Vec<u8>>, s));
    match (png, svg) {
        (Ok(p), Ok((pdf, s))) => {
            write_atomic(&dir.join(format!("{stem}.png")), &p)?;
            write_atomic(&dir.join(format!("{stem}.svg")), s.as_bytes())?;
            match pdf {
                Some(pdf) => write_atomic(&dir.join(format!("{stem}.pdf")), &pdf),
                None => Ok(()),
            }
        }
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("warning: {stem} not plotted: {e}");
            Ok(())
        }
    }
}

/// The sweep figures: heat maps for 2-D grids, RMS-vs-value for 1-D grids, histogram and
/// depth-error envelope for dispersions.
pub(super) fn write_plots(
    dir: &Path,
    plan: &Plan,
    agg: &Aggregate,
) -> Result<(), auvdive_sim::Error> {
    // Single-value axes do not change the cells' row-major order: plot over the others.
    let varied: Vec<_> = plan.axes.iter().filter(|a| a.len() > 1).collect();
    if let Some(g) = &agg.grid {
        match varied[..] {
            [y_axis, x_axis] => write_heatmaps(dir, plan, g, (x_axis, y_axis))?,
            [axis] => write_grid_line(dir, plan, g, axis)?,
            _ => {}
        }
    }
    if !plan.draws.is_empty() {
        write_dispersion_plots(dir, plan, agg)?;
    }
    Ok(())
}

/// Two varied grid axes: the completed fraction and the RMS error of each cell as heat maps.
fn write_heatmaps(
    dir: &Path,
    plan: &Plan,
    g: &GridCells,
    (x_axis, y_axis): (&Axis, &Axis),
) -> Result<(), auvdive_sim::Error> {
    let (x, x_ticks) = heatmap_coords(x_axis);
    let (y, y_ticks) = heatmap_coords(y_axis);
    let x_label = axis_title(&x_axis.key.full);
    let y_label = axis_title(&y_axis.key.full);
    for (stem, title, values, vlabel) in [
        (
            "heatmap_outcome",
            "Fraction of runs completed",
            &g.fraction_bounded,
            "completed fraction",
        ),
        (
            "heatmap_rms",
            "RMS depth error (failed runs blank)",
            &g.mean_rms,
            "RMS z − z_d [m]",
        ),
    ] {
        let hm = HeatMap {
            title: format!("{}: {title}", plan.name),
            x_label: x_label.clone(),
            y_label: y_label.clone(),
            x: x.clone(),
            y: y.clone(),
            values: values.clone(),
            value_label: vlabel.into(),
            width: 900,
            height: 650,
            x_ticks: x_ticks.clone(),
            y_ticks: y_ticks.clone(),
        };
        save(dir, stem, hm.render_png(), hm.render_svg())?;
    }
    Ok(())
}

/// One varied grid axis: the RMS error and the completed fraction over it.
fn write_grid_line(
    dir: &Path,
    plan: &Plan,
    g: &GridCells,
    axis: &Axis,
) -> Result<(), auvdive_sim::Error> {
    let (x, xn) = axis_coords(axis);
    let k = &axis_title(&axis.key.full);
    let fig = Figure {
        title: format!("{}: RMS depth error over {k}", plan.name),
        panels: vec![
            Panel {
                title: "mean RMS depth error of completed runs".into(),
                x_label: if xn {
                    k.clone()
                } else {
                    format!("index of {k}")
                },
                y_label: "RMS z − z_d [m]".into(),
                series: vec![
                    Series::line("RMS", x.clone(), g.mean_rms.clone())
                        .with_style(SeriesStyle::Points),
                ],
                ..Panel::default()
            },
            Panel {
                title: "fraction of runs completed".into(),
                x_label: if xn {
                    k.clone()
                } else {
                    format!("index of {k}")
                },
                y_label: "fraction".into(),
                series: vec![
                    Series::line("completed", x, g.fraction_bounded.clone())
                        .with_style(SeriesStyle::Points),
                ],
                y_range: Some((0.0, 1.05)),
                ..Panel::default()
            },
        ],
        width: 900,
        height: 700,
    };
    save(dir, "grid_rms", fig.render_png(), fig.render_svg())
}

/// With dispersions: the histogram of the RMS errors and the depth-error band over time.
fn write_dispersion_plots(
    dir: &Path,
    plan: &Plan,
    agg: &Aggregate,
) -> Result<(), auvdive_sim::Error> {
    let h = Histogram {
        title: format!("{}: RMS depth error of completed runs", plan.name),
        x_label: "RMS z − z_d [m]".into(),
        values: agg.rms_sample.clone(),
        bins: 40,
        width: 900,
        height: 550,
    };
    save(dir, "rms_histogram", h.render_png(), h.render_svg())?;
    let e = &agg.envelope;
    let s = |label: &str, y: &Vec<f64>, c: usize, st: SeriesStyle| {
        Series::line(label, e.t.clone(), y.clone())
            .with_color(c)
            .with_style(st)
    };
    let fig = Figure {
        title: format!("{}: depth error across runs", plan.name),
        panels: vec![Panel {
            title: format!("z − z_d over {} runs", agg.runs),
            x_label: "time t [s]".into(),
            y_label: "z − z_d [m]".into(),
            series: vec![
                s("min / max", &e.min, 2, SeriesStyle::Dashed),
                s("", &e.max, 2, SeriesStyle::Dashed),
                s("5 % / 95 %", &e.p5, 1, SeriesStyle::Line),
                s("", &e.p95, 1, SeriesStyle::Line),
                s("median", &e.p50, 0, SeriesStyle::Line),
            ],
            ..Panel::default()
        }],
        width: 1000,
        height: 550,
    };
    save(
        dir,
        "depth_error_envelope",
        fig.render_png(),
        fig.render_svg(),
    )
}
