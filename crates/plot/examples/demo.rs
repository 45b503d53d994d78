//! Writes /tmp/auvdive-plot-demo.{png,svg}: a synthetic depth step response (depth and its
//! reference, pitch, stern fin with limits), plus a heat map and a histogram next to them.
//!
//! `cargo run -p auvdive-plot --example demo`

use auvdive_plot::{Figure, HeatMap, Histogram, Panel, Series, SeriesStyle};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // 120 s at 2 ms: 60 001 samples, so the decimation path is exercised too.
    let dt = 0.002;
    let n = 60_001;
    let fin_limit = 15.0_f64;
    let (mut z, mut w, mut theta) = (0.0_f64, 0.0_f64, 0.0_f64);
    let (mut t_v, mut z_v, mut r_v, mut th_v, mut d_v) = (vec![], vec![], vec![], vec![], vec![]);
    for k in 0..n {
        let t = k as f64 * dt;
        let r = if t < 10.0 {
            0.0
        } else if t < 70.0 {
            10.0
        } else {
            5.0
        };
        // Toy closed loop: saturated PD fin law on depth, heave driven by the fin, pitch a lag
        // of the fin.
        let delta = (3.0 * (r - z) - 6.0 * w).clamp(-fin_limit, fin_limit);
        w += dt * (0.05 * delta - 0.3 * w);
        z += dt * w;
        theta += dt * (-0.8 * delta - theta) / 1.5;
        t_v.push(t);
        z_v.push(z);
        r_v.push(r);
        th_v.push(theta);
        // A telemetry dropout between 40 s and 42 s: NaN gap in the fin record.
        d_v.push(if (40.0..42.0).contains(&t) {
            f64::NAN
        } else {
            delta
        });
    }
    let fig = Figure {
        title: "Depth step, REMUS 100 (synthetic demo)".into(),
        width: 1200,
        height: 900,
        panels: vec![
            Panel {
                title: "Depth".into(),
                x_label: "time t [s]".into(),
                y_label: "depth z [m]".into(),
                series: vec![
                    Series::line("depth z", t_v.clone(), z_v),
                    Series::line("reference z_ref", t_v.clone(), r_v)
                        .with_style(SeriesStyle::Dashed)
                        .with_color(1),
                ],
                ..Default::default()
            },
            Panel {
                title: "Pitch".into(),
                x_label: "time t [s]".into(),
                y_label: "pitch θ [deg]".into(),
                series: vec![Series::line("pitch θ", t_v.clone(), th_v).with_color(2)],
                ..Default::default()
            },
            Panel {
                title: "Stern fin".into(),
                x_label: "time t [s]".into(),
                y_label: "fin δs [deg]".into(),
                series: vec![Series::line("fin δs", t_v, d_v).with_color(3)],
                hlines: vec![
                    (fin_limit, "fin limit ±15°".into()),
                    (-fin_limit, "fin limit ±15°".into()),
                ],
                ..Default::default()
            },
        ],
    };
    std::fs::write("/tmp/auvdive-plot-demo.png", fig.render_png()?)?;
    std::fs::write("/tmp/auvdive-plot-demo.svg", fig.render_svg()?)?;

    let (xs, ys): (Vec<f64>, Vec<f64>) = (
        (0..12).map(|i| 0.5 + 0.25 * f64::from(i)).collect(),
        (0..8).map(|j| 2.0 * f64::from(j)).collect(),
    );
    let mut values = Vec::new();
    for &y in &ys {
        for &x in &xs {
            let v = (x - 2.0).powi(2) + 0.05 * (y - 6.0).powi(2);
            values.push(if x > 3.0 && y > 11.0 { f64::NAN } else { v });
        }
    }
    let hm = HeatMap {
        title: "Sweep: RMS depth error".into(),
        x_label: "speed u [m/s]".into(),
        y_label: "step size [m]".into(),
        x: xs,
        y: ys,
        values,
        value_label: "RMS error [m]".into(),
        width: 900,
        height: 600,
        ..HeatMap::default()
    };
    std::fs::write("/tmp/auvdive-plot-demo-heatmap.png", hm.render_png()?)?;
    std::fs::write("/tmp/auvdive-plot-demo-heatmap.svg", hm.render_svg()?)?;

    let mut values: Vec<f64> = (0..2000)
        .map(|i| {
            let u = (f64::from(i) * 0.618_033_988_7).fract();
            let v = (f64::from(i) * 0.414_213_562_3).fract();
            0.3 + 0.1 * (-2.0 * u.max(1e-12).ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        })
        .collect();
    values.extend([f64::NAN, f64::INFINITY]);
    let hist = Histogram {
        title: "Overshoot over 2000 runs".into(),
        x_label: "overshoot [m]".into(),
        values,
        bins: 40,
        width: 900,
        height: 600,
    };
    std::fs::write("/tmp/auvdive-plot-demo-histogram.png", hist.render_png()?)?;
    std::fs::write("/tmp/auvdive-plot-demo-histogram.svg", hist.render_svg()?)?;
    println!("wrote /tmp/auvdive-plot-demo{{,-heatmap,-histogram}}.{{png,svg}}");
    Ok(())
}
