//! Figures: the standard depth, pitch and fin plots of a run, and the helpers every figure
//! of the CLI uses to turn recorded columns into PNG + SVG files (written atomically).

use auvdive_plot::{Figure, Marker, Panel, Series, SeriesStyle};
use auvdive_sim::executor::{Outcome, Violation};
use auvdive_sim::output::write_atomic;
use auvdive_sim::recorder::TimeSeries;
use auvdive_sim::scenario::Scenario;
use std::path::Path;

/// Default figure size [px].
pub const WIDTH: u32 = 1100;
/// Height of one panel [px].
pub const PANEL_HEIGHT: u32 = 330;

/// A recorded column (zeros if absent, which cannot happen for the fixed columns).
pub fn col(series: &TimeSeries, name: &str) -> Vec<f64> {
    series
        .column(name)
        .unwrap_or_else(|| vec![0.0; series.rows()])
}

/// A column in degrees (for display only).
pub fn col_deg(series: &TimeSeries, name: &str) -> Vec<f64> {
    col(series, name).into_iter().map(f64::to_degrees).collect()
}

/// A panel over time.
pub fn panel(title: &str, y_label: &str, series: Vec<Series>) -> Panel {
    Panel {
        title: title.to_owned(),
        x_label: "time t [s]".to_owned(),
        y_label: y_label.to_owned(),
        series,
        ..Panel::default()
    }
}

/// A panel over time whose y quantity is a depth (z positive down): drawn deeper lower.
pub fn depth_panel(title: &str, y_label: &str, series: Vec<Series>) -> Panel {
    Panel {
        y_down: true,
        ..panel(title, y_label, series)
    }
}

/// Where and why a run stopped before t_final (`None` when it ran to the end), for a marker
/// on its plots: "diverged at 21.8 s (theta)", "surfaced at 21.8 s", ...
pub fn outcome_marker(outcome: &Outcome) -> Option<(f64, String)> {
    match outcome {
        Outcome::Completed | Outcome::Held { .. } => None,
        Outcome::Diverged { t, variable, .. } => {
            Some((*t, format!("diverged at {t:.1} s ({variable})")))
        }
        Outcome::EnvelopeViolated { t, what } => {
            let why = match what {
                Violation::NonFinite { variable } => format!("{variable} non-finite"),
                Violation::Surfaced { .. } => "surfaced".into(),
                Violation::PitchLimit { .. } => "pitch limit".into(),
                Violation::DepthLimit { .. } => "depth limit".into(),
            };
            Some((*t, format!("{why} at {t:.1} s")))
        }
    }
}

/// Figures for one directory, each as `name.png`, `name.svg` and, in a build with the `pdf`
/// feature, `name.pdf`. No figure's bytes depend on another's, so they are rendered in
/// parallel; they are written in the order added once every one is rendered, so a figure
/// that cannot be drawn leaves none of them written.
#[derive(Debug, Default)]
pub struct Figures(Vec<(&'static str, Figure)>);

impl Figures {
    /// `panels` stacked under `title`, as `name`.
    pub fn add(&mut self, name: &'static str, title: &str, panels: Vec<Panel>) {
        let height = PANEL_HEIGHT * panels.len() as u32 + 60;
        let figure = Figure {
            title: title.to_owned(),
            panels,
            width: WIDTH,
            height,
        };
        self.0.push((name, figure));
    }

    /// Render every figure and write its files into `dir`.
    pub fn write(self, dir: &Path) -> Result<(), auvdive_sim::Error> {
        use rayon::prelude::*;
        let rendered: Vec<_> = self
            .0
            .par_iter()
            .map(|(name, figure)| render(dir, name, figure))
            .collect();
        // The first failure in the order added, whichever thread met it first.
        for files in rendered.into_iter().collect::<Result<Vec<_>, _>>()? {
            for (file, bytes) in files {
                write_atomic(&dir.join(file), &bytes)?;
            }
        }
        Ok(())
    }
}

/// The files of one figure, named: PNG and SVG drawn side by side, then the PDF of the SVG.
fn render(
    dir: &Path,
    name: &str,
    figure: &Figure,
) -> Result<Vec<(String, Vec<u8>)>, auvdive_sim::Error> {
    let to_io = |e: auvdive_plot::PlotError| {
        auvdive_sim::Error::io(dir.join(name), std::io::Error::other(e.to_string()))
    };
    let (png, svg) = rayon::join(|| figure.render_png(), || figure.render_svg());
    let (png, svg) = (png.map_err(to_io)?, svg.map_err(to_io)?);
    #[cfg(feature = "pdf")]
    let pdf = Some((
        format!("{name}.pdf"),
        auvdive_plot::svg_to_pdf(&svg).map_err(to_io)?,
    ));
    #[cfg(not(feature = "pdf"))]
    let pdf = None;
    let files = [
        (format!("{name}.png"), png),
        (format!("{name}.svg"), svg.into_bytes()),
    ];
    Ok(files.into_iter().chain(pdf).collect())
}

/// The fin limit of the stern plane in degrees, if finite (for limit lines).
pub fn stern_limit_deg(scenario: &Scenario) -> Option<f64> {
    use auvdive_core::vehicles::Plant;
    let l = scenario.plant.actuators().stern_plane.limit;
    l.is_finite().then(|| l.to_degrees())
}

/// Fin-limit lines at ±`limit_deg`, labelled with the limit.
pub fn fin_limit_lines(limit_deg: f64) -> Vec<(f64, String)> {
    // 20°, 13.6°: a tenth of a degree at most, no trailing zeros.
    let label = format!("fin limit ±{}°", (limit_deg * 10.0).round() / 10.0);
    vec![(limit_deg, label.clone()), (-limit_deg, label)]
}

/// Write depth, pitch and fins as PNG and SVG into `dir`, and on the 6-DOF plant also heading
/// and track (`HORIZONTAL_FIGURES`); a run that stopped early gets a marker at its end on
/// every time panel.
pub fn write_run_figures(
    dir: &Path,
    scenario: &Scenario,
    series: &TimeSeries,
    outcome: &Outcome,
) -> Result<(), auvdive_sim::Error> {
    let marked = |mut panels: Vec<Panel>| {
        if let Some((t, label)) = outcome_marker(outcome) {
            for p in &mut panels {
                p.markers = vec![Marker {
                    x: t,
                    label: label.clone(),
                    color: None,
                }];
            }
        }
        panels
    };
    let name = scenario.name();
    let mut figures = Figures::default();
    figures.add(
        "depth",
        &format!("{name}: depth"),
        marked(depth_panels(series)),
    );
    figures.add(
        "pitch",
        &format!("{name}: pitch"),
        marked(pitch_panels(series)),
    );
    figures.add(
        "fins",
        &format!("{name}: fins"),
        marked(fin_panels(scenario, series)),
    );
    if matches!(scenario.plant, auvdive_sim::plant::AnyPlant::SixDof(_)) {
        add_horizontal_figures(&mut figures, scenario, series, marked);
    }
    figures.write(dir)
}

/// depth.png: the depth against its reference, and the depth error.
fn depth_panels(series: &TimeSeries) -> Vec<Panel> {
    let t = col(series, "t");
    let z = col(series, "z");
    let z_d = col(series, "z_d");
    let err: Vec<f64> = z.iter().zip(&z_d).map(|(a, b)| a - b).collect();
    vec![
        depth_panel(
            "Depth (z positive down)",
            "depth z [m]",
            vec![
                Series::line("z", t.clone(), z),
                Series::line("z_d (reference)", t.clone(), z_d).with_style(SeriesStyle::Dashed),
            ],
        ),
        panel(
            "Depth error",
            "z − z_d [m]",
            vec![Series::line("z − z_d", t.clone(), err)],
        ),
    ]
}

/// pitch.png: the pitch angle and rate.
fn pitch_panels(series: &TimeSeries) -> Vec<Panel> {
    let t = col(series, "t");
    vec![
        panel(
            "Pitch angle (nose up positive)",
            "θ [deg]",
            vec![Series::line("θ", t.clone(), col_deg(series, "theta"))],
        ),
        panel(
            "Pitch rate",
            "q [deg/s]",
            vec![Series::line("q", t.clone(), col_deg(series, "q"))],
        ),
    ]
}

/// fins.png: the stern plane (with its limit) and the rudder, commanded and actual.
fn fin_panels(scenario: &Scenario, series: &TimeSeries) -> Vec<Panel> {
    let t = col(series, "t");
    let mut stern = panel(
        "Stern plane (δₛ > 0 pitches nose down)",
        "δₛ [deg]",
        vec![
            Series::line("δₛ command", t.clone(), col_deg(series, "delta_s_cmd"))
                .with_style(SeriesStyle::Dashed),
            Series::line("δₛ actual", t.clone(), col_deg(series, "delta_s")),
        ],
    );
    if let Some(l) = stern_limit_deg(scenario) {
        stern.hlines = fin_limit_lines(l);
    }
    vec![
        stern,
        panel(
            "Rudder",
            "δᵣ [deg]",
            vec![
                Series::line("δᵣ command", t.clone(), col_deg(series, "delta_r_cmd"))
                    .with_style(SeriesStyle::Dashed),
                Series::line("δᵣ actual", t, col_deg(series, "delta_r")),
            ],
        ),
    ]
}

/// The horizontal-plane figures of a 6-DOF run.
pub const HORIZONTAL_FIGURES: [&str; 2] = ["heading", "track"];

/// `heading` (ψ and ψ_d; the heading error ssa(ψ − ψ_d)) and `track` (north x over east y,
/// with the waypoints of a waypoint reference).
fn add_horizontal_figures(
    figures: &mut Figures,
    scenario: &Scenario,
    series: &TimeSeries,
    marked: impl Fn(Vec<Panel>) -> Vec<Panel>,
) {
    let t = col(series, "t");
    let psi = col(series, "psi");
    let psi_d = col(series, "psi_d");
    let e_psi: Vec<f64> = psi
        .iter()
        .zip(&psi_d)
        .map(|(a, b)| auvdive_core::math::ssa(a - b).to_degrees())
        .collect();
    let deg = |v: Vec<f64>| -> Vec<f64> { v.into_iter().map(f64::to_degrees).collect() };
    let name = scenario.name();
    figures.add(
        HORIZONTAL_FIGURES[0],
        &format!("{name}: heading"),
        marked(vec![
            panel(
                "Heading (clockwise from north)",
                "ψ [deg]",
                vec![
                    Series::line("ψ", t.clone(), deg(psi)),
                    Series::line("ψ_d (reference)", t.clone(), deg(psi_d))
                        .with_style(SeriesStyle::Dashed),
                ],
            ),
            panel(
                "Heading error",
                "ssa(ψ − ψ_d) [deg]",
                vec![Series::line("ψ − ψ_d", t, e_psi)],
            ),
        ]),
    );
    let mut track = vec![Series::line("track", col(series, "y"), col(series, "x"))];
    if let auvdive_sim::heading::HeadingReference::Waypoints(points, _) =
        &scenario.reference.heading
    {
        track.push(
            Series::line(
                "start and waypoints",
                points.iter().map(|p| p[1]).collect(),
                points.iter().map(|p| p[0]).collect(),
            )
            .with_style(SeriesStyle::Points),
        );
    }
    figures.add(
        HORIZONTAL_FIGURES[1],
        &format!("{name}: track"),
        vec![Panel {
            title: "Track in the horizontal plane (north up, east right)".into(),
            x_label: "east y [m]".into(),
            y_label: "north x [m]".into(),
            series: track,
            equal_axes: true,
            ..Panel::default()
        }],
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_panel() -> Vec<Panel> {
        vec![panel(
            "p",
            "y",
            vec![Series::line("s", vec![0.0, 1.0], vec![1.0, 2.0])],
        )]
    }

    #[test]
    fn every_figure_is_written_in_order_or_none_is() {
        let dir = tempfile::tempdir().unwrap();
        let mut figures = Figures::default();
        figures.add("first", "first", one_panel());
        figures.add("second", "second", one_panel());
        figures.write(dir.path()).unwrap();
        for name in ["first.png", "first.svg", "second.png", "second.svg"] {
            assert!(dir.path().join(name).is_file(), "{name}");
        }

        // No panel: 60 px high, below the smallest side a figure may have.
        let dir = tempfile::tempdir().unwrap();
        let mut figures = Figures::default();
        figures.add("good", "good", one_panel());
        figures.add("bad", "bad", Vec::new());
        figures.add("later", "later", one_panel());
        let err = figures.write(dir.path()).unwrap_err().to_string();
        assert!(err.contains("bad"), "{err}");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
