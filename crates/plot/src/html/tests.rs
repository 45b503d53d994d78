use super::*;

fn report() -> HtmlReport {
    let x: Vec<f64> = (0..50_001).map(|i| i as f64 * 0.01).collect();
    let y: Vec<f64> = x.iter().map(|t| t.sin()).collect();
    HtmlReport {
        title: "run <a&b>".into(),
        subtitle: "s".into(),
        table: vec![("outcome".into(), "completed".into())],
        charts: vec![HtmlChart {
            title: "depth".into(),
            x_label: "t [s]".into(),
            y_label: "z [m]".into(),
            series: vec![HtmlSeries {
                name: "z".into(),
                x,
                y,
                dashed: false,
                color: None,
            }],
            kind: ChartKind::Lines,
            link_x: true,
            y_down: true,
            markers: vec![(21.8, "surfaced at 21.8 s".into())],
        }],
        tables: Vec::new(),
        charts_first: false,
        trajectory: None,
    }
}

#[test]
fn page_is_self_contained_and_escaped() {
    let html = render(&report());
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("<title>run &lt;a&amp;b&gt;</title>"));
    // The library itself is inside, and nothing is loaded from elsewhere.
    assert!(
        html.contains("plotly.js (cartesian - minified) v3.0.1"),
        "plotly.js is not embedded"
    );
    // (plotly.js itself mentions CDN URLs of features the charts do not use.)
    assert!(!html.contains("<script src="));
    assert!(!html.contains("<link"));
    // Error hook, plotly.js (without MathJax), one per chart, the final marker script.
    assert_eq!(html.matches("<script").count(), 1 + 1 + 1 + 1);
    assert!(html.contains("Plotly.newPlot(\"chart-0\""));
    assert!(html.contains("linked=[\"chart-0\"]"));
    // A depth chart points down, and the colours are the figures' palette.
    assert!(html.contains("\"yaxis\":{\"autorange\":\"reversed\","));
    assert!(html.contains("\"colorway\":[\"#0072B2\",\"#D55E00\","));
    assert!(html.contains("\"color\":\"#0072B2\""));
    // The end of the run: a dashed line and its label.
    assert!(html.contains("\"x0\":21.8"), "no marker line");
    assert!(
        html.contains("\"text\":\"surfaced at 21.8 s\""),
        "no marker label"
    );
}

#[test]
fn values_are_drawn_with_six_significant_digits() {
    assert_eq!(display(1.234_567_89), 1.234_57);
    assert_eq!(display(-0.000_123_456_789), -0.000_123_457);
    assert_eq!(display(123_456_789.0), 123_457_000.0);
    assert_eq!(display(0.1 + 0.2), 0.3);
    assert_eq!(display(0.0), 0.0);
    assert!(display(f64::NAN).is_nan());
    assert_eq!(
        gaps(vec![2.0 / 3.0, f64::INFINITY]),
        vec![Some(0.666_667), None]
    );
}

#[test]
fn long_series_are_decimated_keeping_the_last_point() {
    let (x, y) = decimate(&[0.0, 1.0, 2.0, 3.0, 4.0], &[0.0, 1.0, 2.0, 3.0, 4.0], 2);
    assert_eq!(x, vec![0.0, 3.0, 4.0]);
    assert_eq!(y, x);
    let (x, _) = decimate(&[0.0, 1.0, 2.0], &[0.0, 1.0, 2.0], 10);
    assert_eq!(x, vec![0.0, 1.0, 2.0]);
    let r = report();
    let html = render(&r);
    // 50,001 points -> every 3rd point (16,667 of them) plus the last.
    assert!(html.contains("500.0]") || html.contains("500]"));
    assert!(gaps(vec![1.0, f64::NAN]) == vec![Some(1.0), None]);
}

#[test]
fn heat_maps_bars_and_tables_render() {
    let r = HtmlReport {
        title: "sweep".into(),
        tables: vec![HtmlTable {
            caption: "metrics <m>".into(),
            header: vec!["controller".into(), "rms [m]".into()],
            rows: vec![vec!["pid".into(), "0.5 & more".into()]],
        }],
        charts: vec![
            HtmlChart {
                title: "map".into(),
                kind: ChartKind::Heatmap(HtmlHeatmap {
                    x: vec!["0.25".into(), "0.5".into()],
                    y: vec!["1".into()],
                    z: vec![vec![1.0, f64::NAN]],
                    value_label: "completed fraction".into(),
                    range: Some((0.0, 1.0)),
                }),
                ..HtmlChart::default()
            },
            HtmlChart {
                title: "hist".into(),
                kind: ChartKind::Bars,
                series: vec![HtmlSeries {
                    name: "runs".into(),
                    x: vec![0.5, 1.5],
                    y: vec![3.0, 4.0],
                    dashed: false,
                    color: Some(2),
                }],
                ..HtmlChart::default()
            },
        ],
        ..HtmlReport::default()
    };
    let html = render(&r);
    assert!(html.contains("<h2>metrics &lt;m&gt;</h2>"));
    assert!(html.contains("<th>rms [m]</th>"));
    assert!(html.contains("<td>0.5 &amp; more</td>"));
    // A failed cell is blank (null), not NaN, which JSON cannot hold.
    assert!(html.contains("\"z\":[[1.0,null]]"), "heat map z not found");
    assert!(html.contains("\"type\":\"heatmap\""));
    assert!(html.contains("\"type\":\"category\""));
    assert!(html.contains("\"zmax\":1.0"));
    assert!(html.contains("\"type\":\"bar\""));
    assert!(
        html.contains("\"color\":\"#009E73\""),
        "bar colour not the palette's"
    );
    assert!(!html.contains("\"autorange\":\"reversed\""));
    assert_eq!(html.matches("Plotly.newPlot(\"chart-").count(), 2);
    assert!(html.contains("linked=[]"));
    // Tables first by default.
    let (table, chart) = (
        html.find("<h2>metrics").unwrap(),
        html.find("chart-0").unwrap(),
    );
    assert!(table < chart);
}

#[test]
fn category_bars_and_charts_before_tables() {
    let r = HtmlReport {
        title: "sweep".into(),
        table: vec![("dispersion k".into(), "uniform".into())],
        charts: vec![HtmlChart {
            title: "sensitivity".into(),
            kind: ChartKind::CategoryBars(vec!["kp_z".into(), "m_uw".into()]),
            series: vec![HtmlSeries {
                name: "rho".into(),
                y: vec![0.5, f64::NAN],
                ..HtmlSeries::default()
            }],
            ..HtmlChart::default()
        }],
        charts_first: true,
        ..HtmlReport::default()
    };
    let html = render(&r);
    assert!(
        html.contains("\"x\":[\"kp_z\",\"m_uw\"]"),
        "categories not on x"
    );
    assert!(html.contains("\"y\":[0.5,null]"));
    assert!(html.contains("\"type\":\"category\""));
    let (table, chart) = (
        html.find("dispersion k").unwrap(),
        html.find("chart-0").unwrap(),
    );
    assert!(chart < table, "the charts come first");
}
