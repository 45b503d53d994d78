//! Self-contained interactive HTML reports (feature `html`): one file with the plotly.js
//! library and the data inside it, so it opens without network access. The charts' JSON comes
//! from the `plotly` crate; the library is plotly.js's cartesian bundle (v3.0.1, the version
//! the crate targets; `assets/`, MIT licence beside it), which draws every trace type used
//! here (scatter, bar, heat map) in 1.3 MB instead of the full bundle's 4.7 MB. Values are
//! drawn with 6 significant digits ([`display`]; the CSV files keep full precision). The page
//! around it (layout, the metrics table, linked x-zoom and a `data-ok` marker for tests) is
//! ours.
//!
//! After drawing, the page sets `data-ok="1"` and `data-plots="N"` on `<body>` (or
//! `data-error="..."` when a script failed), so a headless browser's `--dump-dom` shows
//! whether it rendered.

use plotly::common::Anchor;
use plotly::common::{ColorBar, ColorScale, ColorScalePalette, Line, Mode, Title};
use plotly::layout::{Annotation, Axis, AxisType, Layout, Margin, Shape, ShapeLine, ShapeType};
use plotly::{Bar, Configuration, HeatMap, Plot, Scatter};

use crate::PALETTE;

/// Most points drawn per trace; longer series are decimated (every k-th point and the last).
pub const MAX_POINTS: usize = 20_000;

/// One line of a chart.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HtmlSeries {
    /// Legend entry.
    pub name: String,
    /// x values.
    pub x: Vec<f64>,
    /// y values (non-finite values are gaps).
    pub y: Vec<f64>,
    /// Dashed line.
    pub dashed: bool,
    /// Index into [`PALETTE`] (wraps), as [`crate::Series::color`]; `None` takes the series'
    /// position in its chart, as the PNG and SVG figures do.
    pub color: Option<usize>,
}

/// A grid of values drawn as coloured cells (a sweep's outcome map).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HtmlHeatmap {
    /// Column labels, left to right (categories: cells are equally wide whatever the values).
    pub x: Vec<String>,
    /// Row labels, bottom to top.
    pub y: Vec<String>,
    /// `z[row][column]`; non-finite values are blank cells.
    pub z: Vec<Vec<f64>>,
    /// Colour bar title.
    pub value_label: String,
    /// Fixed colour range (e.g. 0 to 1 for fractions); `None` spans the data.
    pub range: Option<(f64, f64)>,
}

/// How a chart draws its data.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum ChartKind {
    /// `series` as lines.
    #[default]
    Lines,
    /// `series` as markers only (scatter plots).
    Markers,
    /// `series` as bars at their x values (histograms binned by the caller, counts).
    Bars,
    /// A heat map; `series` is ignored.
    Heatmap(HtmlHeatmap),
    /// Grouped bars over named categories (e.g. a sweep's parameters): each series' `y`
    /// holds one value per category (non-finite: no bar), its `x` is ignored.
    CategoryBars(Vec<String>),
}

/// A table with a header row (plain text cells).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HtmlTable {
    /// Heading above the table.
    pub caption: String,
    /// Column names.
    pub header: Vec<String>,
    /// Rows (as many cells as the header).
    pub rows: Vec<Vec<String>>,
}

/// One zoomable chart.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HtmlChart {
    /// Title above the chart.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// Lines.
    pub series: Vec<HtmlSeries>,
    /// Lines, markers, bars or a heat map.
    pub kind: ChartKind,
    /// Link the x zoom of this chart with the other linked charts (time series).
    pub link_x: bool,
    /// The y axis points down (plotly's `autorange: "reversed"`): for depths, z positive down.
    pub y_down: bool,
    /// Vertical event markers `(x, label)`, e.g. the time a run stopped early: a dashed line
    /// across the chart, its label at the top.
    pub markers: Vec<(f64, String)>,
}

/// A report: a title, key/value rows (metrics, outcome) and charts.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HtmlReport {
    /// Page title.
    pub title: String,
    /// One paragraph under the title (plain text).
    pub subtitle: String,
    /// Rows of the summary table (plain text).
    pub table: Vec<(String, String)>,
    /// Tables with a header row, after the summary table (a comparison's metrics).
    pub tables: Vec<HtmlTable>,
    /// The 3-D trajectory view, drawn before the charts (runs of a vehicle in space).
    pub trajectory: Option<crate::trajectory3d::HtmlTrajectory>,
    /// Charts, top to bottom.
    pub charts: Vec<HtmlChart>,
    /// Draw the charts first, then the tables (a sweep's long summary would otherwise push
    /// its plots off the first screen).
    pub charts_first: bool,
}

/// Escape text for HTML.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// The indices of every k-th of `n` samples and the last, so that at most `max` (plus the
/// last) remain: how a page thins a long series.
pub(crate) fn kept_indices(n: usize, max: usize) -> Vec<usize> {
    let k = n.div_ceil(max.max(1)).max(1);
    let mut idx: Vec<usize> = (0..n).step_by(k).collect();
    if n > 0 && !(n - 1).is_multiple_of(k) {
        idx.push(n - 1);
    }
    idx
}

/// Every k-th point (and the last) so that at most `max` remain.
fn decimate(x: &[f64], y: &[f64], max: usize) -> (Vec<f64>, Vec<f64>) {
    kept_indices(x.len().min(y.len()), max)
        .into_iter()
        .map(|i| (x[i], y[i]))
        .unzip()
}

/// Marker lines: the figures' reference-line grey.
const MARKER: &str = "#555555";

/// A palette colour as `#RRGGBB`.
fn hex(i: usize) -> String {
    let (r, g, b) = PALETTE[i % PALETTE.len()];
    format!("#{r:02X}{g:02X}{b:02X}")
}

/// Significant digits a page draws values with.
pub const DISPLAY_DIGITS: usize = 6;

/// `v` rounded to [`DISPLAY_DIGITS`] significant digits: the nearest double to that decimal,
/// which JSON then writes in at most that many digits (a page's size is mostly its numbers).
pub fn display(v: f64) -> f64 {
    if !v.is_finite() || v == 0.0 {
        return v;
    }
    format!("{v:.*e}", DISPLAY_DIGITS - 1).parse().unwrap_or(v)
}

/// Non-finite values as `None` (JSON `null`, a gap in the line), the others for display.
fn gaps(v: Vec<f64>) -> Vec<Option<f64>> {
    v.into_iter()
        .map(|y| y.is_finite().then(|| display(y)))
        .collect()
}

fn chart_plot(c: &HtmlChart) -> Plot {
    let mut plot = Plot::new();
    let mut x_axis = Axis::new().title(Title::with_text(&c.x_label));
    let mut y_axis = Axis::new().title(Title::with_text(&c.y_label));
    match &c.kind {
        ChartKind::Heatmap(h) => {
            let z: Vec<Vec<Option<f64>>> = h.z.iter().map(|row| gaps(row.clone())).collect();
            let mut trace = HeatMap::new(h.x.clone(), h.y.clone(), z)
                .color_scale(ColorScale::Palette(ColorScalePalette::Viridis))
                .color_bar(ColorBar::new().title(Title::with_text(&h.value_label)))
                .hover_on_gaps(false);
            if let Some((lo, hi)) = h.range {
                trace = trace.zmin(lo).zmax(hi);
            }
            plot.add_trace(trace);
            // Grid values such as 0.25, 0.5, 1, 3 are not evenly spaced: one cell per value.
            x_axis = x_axis.type_(AxisType::Category);
            y_axis = y_axis.type_(AxisType::Category);
        }
        ChartKind::Bars => {
            for (i, s) in c.series.iter().enumerate() {
                let marker = plotly::common::Marker::new().color(hex(s.color.unwrap_or(i)));
                plot.add_trace(
                    Bar::new(gaps(s.x.clone()), gaps(s.y.clone()))
                        .name(&s.name)
                        .marker(marker),
                );
            }
        }
        ChartKind::CategoryBars(categories) => {
            for (i, s) in c.series.iter().enumerate() {
                let marker = plotly::common::Marker::new().color(hex(s.color.unwrap_or(i)));
                plot.add_trace(
                    Bar::new(categories.clone(), gaps(s.y.clone()))
                        .name(&s.name)
                        .marker(marker),
                );
            }
            // Long category names take the room they need below the bars.
            x_axis = x_axis.type_(AxisType::Category).auto_margin(true);
        }
        ChartKind::Lines | ChartKind::Markers => {
            for (i, s) in c.series.iter().enumerate() {
                let (x, y) = decimate(&s.x, &s.y, MAX_POINTS);
                let color = hex(s.color.unwrap_or(i));
                let mut line = Line::new().width(1.5).color(color.clone());
                if s.dashed {
                    line = line.dash(plotly::common::DashType::Dash);
                }
                let mode = if c.kind == ChartKind::Markers {
                    Mode::Markers
                } else {
                    Mode::Lines
                };
                plot.add_trace(
                    Scatter::new(gaps(x), gaps(y))
                        .name(&s.name)
                        .mode(mode)
                        .line(line)
                        .marker(plotly::common::Marker::new().color(color)),
                );
            }
        }
    }
    let (shapes, notes) = marker_shapes(&c.markers);
    plot.set_layout(
        Layout::new()
            .title(Title::with_text(&c.title))
            .shapes(shapes)
            .annotations(notes)
            .height(CHART_HEIGHT)
            .margin(Margin::new().left(70).right(20).top(40).bottom(45))
            .x_axis(x_axis)
            .y_axis(y_axis)
            .colorway(PALETTE.iter().enumerate().map(|(i, _)| hex(i)).collect()),
    );
    plot.set_configuration(Configuration::new().responsive(true).display_logo(false));
    plot
}

/// Each finite marker as a dashed vertical line over the whole chart with its label at the top.
fn marker_shapes(markers: &[(f64, String)]) -> (Vec<Shape>, Vec<Annotation>) {
    let markers = markers.iter().filter(|(x, _)| x.is_finite());
    let shapes: Vec<Shape> = markers
        .clone()
        .map(|(x, _)| {
            Shape::new()
                .shape_type(ShapeType::Line)
                .x0(*x)
                .x1(*x)
                .y_ref("paper")
                .y0(0.0)
                .y1(1.0)
                .line(
                    ShapeLine::new()
                        .color(MARKER)
                        .width(1.5)
                        .dash(plotly::common::DashType::Dash),
                )
        })
        .collect();
    let notes: Vec<Annotation> = markers
        .map(|(x, label)| {
            Annotation::new()
                .x(*x)
                .y(1.0)
                .y_ref("paper")
                .x_anchor(Anchor::Right)
                .y_anchor(Anchor::Top)
                .text(escape(label))
                .show_arrow(false)
        })
        .collect();
    (shapes, notes)
}

/// Height of every chart [px] (the page's CSS reserves it before plotly draws).
const CHART_HEIGHT: usize = 320;

/// plotly.js's cartesian bundle, as published on npm (`plotly.js-cartesian-dist-min`).
const PLOTLY_CARTESIAN: &str = include_str!("../assets/plotly-cartesian-3.0.1.min.js");

/// The plotly.js `<script>` block.
fn plotly_js() -> String {
    format!("<script type=\"text/javascript\">{PLOTLY_CARTESIAN}</script>")
}

const STYLE: &str = "body{font-family:system-ui,-apple-system,'DejaVu Sans',sans-serif;margin:1.5em auto;max-width:1200px;color:#222;padding:0 1em}\
h1{font-size:1.5em;margin-bottom:.2em}p.sub{color:#555;margin-top:0}\
table{border-collapse:collapse;margin:1em 0}td{padding:.2em .8em;border-bottom:1px solid #ddd;font-size:.92em}\
td:first-child{color:#555}h2{font-size:1.15em;margin:1.2em 0 .3em}\
th{text-align:left;padding:.2em .8em;border-bottom:2px solid #bbb;font-size:.92em}\
table.grid td:first-child{color:#222;font-weight:600}.chart{height:320px;margin:.5em 0 1.2em}p.note{color:#777;font-size:.85em}";

/// The report as one self-contained HTML page.
pub fn render(report: &HtmlReport) -> String {
    let mut out = String::with_capacity(5_000_000);
    out.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    out.push_str(&format!("<title>{}</title>\n", escape(&report.title)));
    out.push_str(&format!("<style>{STYLE}</style>\n"));
    // Before anything else runs: record script errors where `--dump-dom` shows them.
    out.push_str(
        "<script>window.__errors=[];window.addEventListener('error',function(e){\
         window.__errors.push(String(e.message));\
         if(document.body){document.body.setAttribute('data-error',window.__errors.join(' | '));}});</script>\n",
    );
    out.push_str(&plotly_js());
    out.push_str("\n</head>\n<body>\n");
    out.push_str(&format!("<h1>{}</h1>\n", escape(&report.title)));
    if !report.subtitle.is_empty() {
        out.push_str(&format!(
            "<p class=\"sub\">{}</p>\n",
            escape(&report.subtitle)
        ));
    }
    let tables = tables_html(report);
    if !report.charts_first {
        out.push_str(&tables);
    }
    if let Some(tr) = &report.trajectory {
        out.push_str(&tr.render("trajectory-0"));
    }
    out.push_str(
        "<p class=\"note\">Drag to zoom (time series zoom together), double-click to reset; \
         click a legend entry to hide a line.</p>\n",
    );
    out.push_str(&charts_html(&report.charts));
    if report.charts_first {
        out.push_str(&tables);
    }
    out.push_str("</body>\n</html>\n");
    out
}

/// The key–value table and the captioned tables of a page.
fn tables_html(report: &HtmlReport) -> String {
    let mut tables = String::new();
    let out = &mut tables;
    if !report.table.is_empty() {
        out.push_str("<table>\n");
        for (k, v) in &report.table {
            out.push_str(&format!(
                "<tr><td>{}</td><td>{}</td></tr>\n",
                escape(k),
                escape(v)
            ));
        }
        out.push_str("</table>\n");
    }
    for t in &report.tables {
        if !t.caption.is_empty() {
            out.push_str(&format!("<h2>{}</h2>\n", escape(&t.caption)));
        }
        out.push_str("<table class=\"grid\">\n<tr>");
        for h in &t.header {
            out.push_str(&format!("<th>{}</th>", escape(h)));
        }
        out.push_str("</tr>\n");
        for row in &t.rows {
            out.push_str("<tr>");
            for cell in row {
                out.push_str(&format!("<td>{}</td>", escape(cell)));
            }
            out.push_str("</tr>\n");
        }
        out.push_str("</table>\n");
    }
    tables
}

/// Every chart in its box, and the script that zooms the linked time axes together and
/// marks the page drawn (`data-ok`) when every chart is.
fn charts_html(charts: &[HtmlChart]) -> String {
    let mut out = String::new();
    let mut linked = Vec::new();
    for (i, c) in charts.iter().enumerate() {
        let id = format!("chart-{i}");
        out.push_str(&format!("<div class=\"chart\" id=\"{id}-box\">\n"));
        let mut html = chart_plot(c).to_inline_html(Some(&id));
        if c.y_down {
            // plotly's Rust `Axis` takes only a boolean autorange; the layout's one y axis
            // object gets plotly.js's "reversed" here.
            html = html.replacen("\"yaxis\":{", "\"yaxis\":{\"autorange\":\"reversed\",", 1);
        }
        out.push_str(&html);
        out.push_str("</div>\n");
        if c.link_x {
            linked.push(format!("\"{id}\""));
        }
    }
    out.push_str(&format!(
        "<script>\n(function(){{\nvar linked=[{}];var busy=false;\n\
linked.forEach(function(id){{var g=document.getElementById(id);if(!g||!g.on)return;\n\
g.on('plotly_relayout',function(ev){{if(busy)return;var u={{}};\n\
if(ev['xaxis.range[0]']!==undefined){{u['xaxis.range']=[ev['xaxis.range[0]'],ev['xaxis.range[1]']];}}\n\
else if(ev['xaxis.autorange']){{u['xaxis.autorange']=true;}}else return;\n\
busy=true;Promise.all(linked.filter(function(o){{return o!==id;}}).map(function(o){{return Plotly.relayout(o,u);}}))\n\
.then(function(){{busy=false;}},function(){{busy=false;}});}});}});\n\
var plots=document.querySelectorAll('.js-plotly-plot .main-svg').length>0?document.querySelectorAll('.js-plotly-plot').length:0;\n\
document.body.setAttribute('data-plots',String(plots));\n\
if(window.__errors.length===0&&plots==={}){{document.body.setAttribute('data-ok','1');}}\n\
}})();\n</script>\n",
        linked.join(","),
        charts.len()
    ));
    out
}

#[cfg(test)]
mod tests;
