//! The report of a comparison directory (`auvdive compare`): depth, depth error, pitch and
//! fin angle of every controller overlaid, and the metrics table of `compare.csv`.

use super::{
    Columns, bad, chart, deg, depth_chart, metric_label, read_text, read_timeseries, series,
};
use auvdive_plot::four_digits;
use auvdive_plot::html::{HtmlReport, HtmlSeries, HtmlTable};
use auvdive_sim::error::Error;
use std::path::Path;

/// The metrics table `auvdive compare` writes.
pub const COMPARE_CSV: &str = "compare.csv";

/// `compare.csv`: its header and rows (the first cell of each names the controller).
fn read_table(path: &Path) -> Result<(Vec<String>, Vec<Vec<String>>), Error> {
    let csv_err = |e: csv::Error| {
        let line = e.position().map(|p| (p.line() as usize, 1));
        bad(path, line, e.to_string())
    };
    let text = read_text(path, "`auvdive compare`")?;
    let mut r = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(false)
        .from_reader(text.as_bytes());
    let header: Vec<String> = r
        .headers()
        .map_err(csv_err)?
        .iter()
        .map(str::to_owned)
        .collect();
    if header.first().map(String::as_str) != Some("controller") {
        return Err(bad(
            path,
            Some((1, 1)),
            "the header does not start with `controller`".into(),
        ));
    }
    let mut rows = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(csv_err)?;
        let line = rec.position().map_or(0, |p| p.line() as usize);
        let cells: Vec<String> = rec.iter().map(str::to_owned).collect();
        // The controller names a subdirectory: refuse anything that would leave DIR.
        let kind = &cells[0];
        if kind.is_empty() || kind.contains(['/', '\\']) || kind == "." || kind == ".." {
            return Err(bad(
                path,
                Some((line, 1)),
                format!("controller {kind:?} is not a controller name"),
            ));
        }
        rows.push(cells);
    }
    if rows.is_empty() {
        return Err(bad(path, None, "no controller rows".into()));
    }
    Ok((header, rows))
}

/// How the page shows compare.csv's `feasible` cell: an infeasible run is marked in words.
fn feasible_cell(cell: &str) -> String {
    match cell {
        "false" => "NO: a fin was commanded beyond ±90°".into(),
        "true" => "yes".into(),
        other => other.into(),
    }
}

fn metrics_table(header: &[String], rows: &[Vec<String>]) -> HtmlTable {
    // compare.csv is SI; the page shows each metric in its display unit (degrees, per cent),
    // as the run page does.
    let label = |h: &str| metric_label(h);
    HtmlTable {
        caption: "Metrics".into(),
        header: header
            .iter()
            .map(|h| label(h).map_or_else(|| h.clone(), |l| l.0.to_owned()))
            .collect(),
        rows: rows
            .iter()
            .map(|r| {
                r.iter()
                    .zip(header)
                    .map(|(cell, h)| match (label(h), cell.parse::<f64>()) {
                        _ if h == "feasible" => feasible_cell(cell),
                        (Some(l), Ok(v)) => four_digits(v * l.1),
                        (Some(_), Err(_)) if cell.is_empty() => "n/a".into(),
                        _ => cell.clone(),
                    })
                    .collect()
            })
            .collect(),
    }
}

/// The comparison report of `dir`.
pub fn build(dir: &Path) -> Result<HtmlReport, Error> {
    let (header, rows) = read_table(&dir.join(COMPARE_CSV))?;
    let mut runs: Vec<(String, Columns)> = Vec::new();
    for r in &rows {
        let kind = r[0].clone();
        let ts = read_timeseries(&dir.join(&kind).join("timeseries.csv"))?;
        runs.push((kind, ts));
    }
    let overlay = |f: &dyn Fn(&Columns) -> Option<Vec<f64>>| -> Vec<HtmlSeries> {
        runs.iter()
            .filter_map(|(k, ts)| Some(series(k, ts.get("t")?, f(ts)?, false)))
            .collect()
    };
    let depth_error = |ts: &Columns| {
        let (z, z_d) = (ts.get("z")?, ts.get("z_d")?);
        Some(z.iter().zip(z_d).map(|(a, b)| a - b).collect())
    };
    let mut depth = overlay(&|ts| ts.get("z").map(<[f64]>::to_vec));
    // Every controller follows the same reference: draw it once.
    if let Some((_, ts)) = runs.first()
        && let (Some(t), Some(z_d)) = (ts.get("t"), ts.get("z_d"))
    {
        depth.push(series("z_d", t, z_d.to_vec(), true));
    }
    let charts = vec![
        depth_chart("Depth", "z [m] (positive down)", depth),
        chart("Depth error", "z − z_d [m]", overlay(&depth_error)),
        chart(
            "Pitch angle",
            "θ [deg]",
            overlay(&|ts| ts.get("theta").map(deg)),
        ),
        chart(
            "Stern plane (actual)",
            "δₛ [deg]",
            overlay(&|ts| ts.get("delta_s").map(deg)),
        ),
    ];
    // compare.md's first line is "# <scenario> — controller comparison", its third the
    // transient and settling definitions the metrics use.
    let md = std::fs::read_to_string(dir.join("compare.md")).unwrap_or_default();
    let mut md_lines = md.lines();
    let title = md_lines
        .next()
        .and_then(|l| l.strip_prefix("# "))
        .map_or_else(
            || format!("auvdive compare: {}", dir.display()),
            |t| format!("auvdive compare: {t}"),
        );
    let note = md_lines.find(|l| !l.trim().is_empty()).unwrap_or_default();
    Ok(HtmlReport {
        trajectory: None,
        title,
        subtitle: format!(
            "{} controllers: {}. {note}",
            runs.len(),
            runs.iter()
                .map(|r| r.0.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        table: Vec::new(),
        tables: vec![metrics_table(&header, &rows)],
        charts,
        charts_first: false,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metrics_are_shown_in_the_units_of_compare_md() {
        let header: Vec<String> = ["controller", "outcome", "settling_time", "max_abs_theta"]
            .map(String::from)
            .into();
        let rows = vec![
            ["pid", "completed", "", "0.1"].map(String::from).into(),
            ["nn", "diverged", "12.5", "1.5707963267948966"]
                .map(String::from)
                .into(),
        ];
        let t = metrics_table(&header, &rows);
        assert_eq!(t.header[2], "settling time, |z − z_d| ≤ 0.1 m [s]");
        assert_eq!(t.header[3], "max |θ| [deg]");
        assert_eq!(t.rows[0], ["pid", "completed", "n/a", "5.730"]);
        assert_eq!(t.rows[1], ["nn", "diverged", "12.50", "90.00"]);
        assert_eq!(four_digits(0.001234567), "0.001235");
        assert_eq!(four_digits(1234.4), "1234");
    }
}
