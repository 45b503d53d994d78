//! Rendering tests: content of SVGs, decoded PNG pixels, and bad data that must not panic.

use auvdive_plot::{
    Figure, HeatMap, Histogram, Marker, PALETTE, Panel, PlotError, Series, SeriesStyle,
    missing_glyphs,
};

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A];

/// Decoded 8-bit RGB image.
struct Image {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

/// With `AUVDIVE_PLOT_DUMP=DIR` set, tests write the images they check there for a look.
fn dump(name: &str, bytes: &[u8]) {
    if let Some(dir) = std::env::var_os("AUVDIVE_PLOT_DUMP") {
        std::fs::write(std::path::Path::new(&dir).join(name), bytes).unwrap();
    }
}

impl Image {
    fn decode(bytes: &[u8]) -> Image {
        assert_eq!(&bytes[..8], &PNG_SIGNATURE, "PNG signature");
        let mut reader = png::Decoder::new(bytes).read_info().expect("PNG header");
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).expect("PNG data");
        assert_eq!(info.color_type, png::ColorType::Rgb);
        assert_eq!(info.bit_depth, png::BitDepth::Eight);
        buf.truncate(info.buffer_size());
        Image {
            width: info.width,
            height: info.height,
            rgb: buf,
        }
    }

    fn pixel(&self, x: u32, y: u32) -> (u8, u8, u8) {
        let i = (y as usize * self.width as usize + x as usize) * 3;
        (self.rgb[i], self.rgb[i + 1], self.rgb[i + 2])
    }

    /// Pixels in `x0..x1` × `y0..y1` for which `pred` holds.
    fn count(
        &self,
        (x0, x1): (u32, u32),
        (y0, y1): (u32, u32),
        pred: impl Fn((u8, u8, u8)) -> bool,
    ) -> usize {
        let mut n = 0;
        for y in y0..y1.min(self.height) {
            for x in x0..x1.min(self.width) {
                if pred(self.pixel(x, y)) {
                    n += 1;
                }
            }
        }
        n
    }
}

fn dark(p: (u8, u8, u8)) -> bool {
    p.0 < 110 && p.1 < 110 && p.2 < 110
}

fn non_white(p: (u8, u8, u8)) -> bool {
    p.0 < 245 || p.1 < 245 || p.2 < 245
}

fn near(c: (u8, u8, u8)) -> impl Fn((u8, u8, u8)) -> bool {
    move |p| {
        (i32::from(p.0) - i32::from(c.0)).abs() < 40
            && (i32::from(p.1) - i32::from(c.1)).abs() < 40
            && (i32::from(p.2) - i32::from(c.2)).abs() < 40
    }
}

/// Contents of the SVG's `<text>` elements, trimmed.
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..];
            Some(body[..body.find("</text>")?].trim().to_string())
        })
        .collect()
}

fn has_text(svg: &str, text: &str) -> bool {
    svg_texts(svg).iter().any(|t| t == text)
}

fn time(n: usize, dt: f64) -> Vec<f64> {
    (0..n).map(|i| i as f64 * dt).collect()
}

fn two_panels() -> Figure {
    let t = time(1001, 0.1);
    let z: Vec<f64> = t.iter().map(|t| 10.0 * (1.0 - (-t / 15.0).exp())).collect();
    let r = vec![10.0; t.len()];
    let d: Vec<f64> = t.iter().map(|t| 20.0 * (t * 0.3).sin()).collect();
    Figure {
        title: "Depth step test".into(),
        width: 1000,
        height: 800,
        panels: vec![
            Panel {
                title: "Depth".into(),
                x_label: "time t [s]".into(),
                y_label: "depth z [m]".into(),
                series: vec![
                    Series::line("depth z", t.clone(), z),
                    Series::line("reference z_ref", t.clone(), r).with_style(SeriesStyle::Dashed),
                ],
                ..Default::default()
            },
            Panel {
                title: "Fin".into(),
                x_label: "time t [s]".into(),
                y_label: "stern fin δs [deg]".into(),
                series: vec![Series::line("fin δs", t, d)],
                y_range: Some((-15.0, 15.0)),
                hlines: vec![(13.6, "fin limit".into()), (-13.6, "fin limit".into())],
                ..Default::default()
            },
        ],
    }
}

#[test]
fn svg_of_two_panels_has_title_labels_and_legend() {
    let svg = two_panels().render_svg().unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..80.min(svg.len())]);
    for text in [
        "Depth step test",
        "Depth",
        "Fin",
        "depth z [m]",
        "stern fin δs [deg]",
        "time t [s]",
        "depth z",
        "reference z_ref",
        "fin δs",
        "fin limit",
    ] {
        assert!(has_text(&svg, text), "SVG lacks text {text:?}");
    }
    // The shared x label is printed once, under the bottom panel; equal hline labels share an
    // entry.
    let texts = svg_texts(&svg);
    assert_eq!(texts.iter().filter(|t| *t == "time t [s]").count(), 1);
    assert_eq!(texts.iter().filter(|t| *t == "fin limit").count(), 1);
    assert!(svg.contains("sans-serif"));
}

#[test]
fn svg_escapes_markup_in_labels() {
    let mut fig = two_panels();
    fig.title = "a < b & c".into();
    let svg = fig.render_svg().unwrap();
    assert!(svg.contains("a &lt; b &amp; c"));
    assert!(!svg.contains("a < b"));
}

#[test]
fn png_has_signature_size_data_and_text() {
    let fig = two_panels();
    let png = fig.render_png().unwrap();
    dump("two-panels.png", &png);
    let img = Image::decode(&png);
    assert_eq!((img.width, img.height), (1000, 800));

    // Data: the first series colour covers many pixels in the top panel's plotting region.
    let blue = img.count((100, 850), (40, 380), near(PALETTE[0]));
    assert!(blue > 1500, "only {blue} data-coloured pixels");
    assert!(img.count((0, 1000), (0, 800), non_white) > 20_000);

    // Text: the title band holds dark glyph pixels, and none when the title is a blank of the
    // same layout (so they are glyphs, not axes or frames).
    let band = ((300, 700), (0, 26));
    let with_title = img.count(band.0, band.1, dark);
    let mut untitled = fig.clone();
    untitled.title = " ".into();
    let blank = Image::decode(&untitled.render_png().unwrap());
    let without_title = blank.count(band.0, band.1, dark);
    assert!(with_title > 300, "title band has {with_title} dark pixels");
    assert!(
        without_title < 20,
        "untitled band has {without_title} dark pixels"
    );

    // Legend text right of the plot (x > 860) in the top panel.
    let legend = img.count((900, 1000), (40, 200), dark);
    assert!(legend > 100, "legend area has {legend} dark pixels");
}

#[test]
fn png_is_deterministic() {
    let fig = two_panels();
    assert_eq!(fig.render_png().unwrap(), fig.render_png().unwrap());
    assert_eq!(fig.render_svg().unwrap(), fig.render_svg().unwrap());
}

fn single(series: Vec<Series>) -> Figure {
    Figure {
        title: "edge cases".into(),
        width: 640,
        height: 400,
        panels: vec![Panel {
            title: "p".into(),
            x_label: "x [-]".into(),
            y_label: "y [-]".into(),
            series,
            ..Default::default()
        }],
    }
}

fn renders(fig: &Figure) {
    let svg = fig.render_svg().unwrap();
    assert!(svg.contains("</svg>"));
    let img = Image::decode(&fig.render_png().unwrap());
    assert_eq!((img.width, img.height), (fig.width, fig.height));
}

#[test]
fn bad_data_is_drawn_or_rejected_without_panic() {
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    let t = time(200, 1.0);
    let gappy: Vec<f64> = t
        .iter()
        .map(|&x| {
            if (50.0..60.0).contains(&x) || x == 100.0 {
                nan
            } else {
                x.sin()
            }
        })
        .collect();
    let cases = vec![
        (
            "NaN gaps",
            vec![Series::line("gappy", t.clone(), gappy.clone())],
        ),
        ("empty", vec![Series::line("empty", vec![], vec![])]),
        (
            "all NaN",
            vec![Series::line("nan", t.clone(), vec![nan; 200])],
        ),
        (
            "constant",
            vec![Series::line("const", t.clone(), vec![3.0; 200])],
        ),
        (
            "zero constant",
            vec![Series::line("zero", t.clone(), vec![0.0; 200])],
        ),
        (
            "single point",
            vec![Series::line("one", vec![1.0], vec![2.0])],
        ),
        (
            "infinities",
            vec![Series::line(
                "inf",
                vec![0.0, 1.0, 2.0, inf],
                vec![inf, 1.0, -inf, 2.0],
            )],
        ),
        (
            "NaN x",
            vec![Series::line(
                "nan x",
                vec![nan, 1.0, 2.0],
                vec![1.0, 2.0, 3.0],
            )],
        ),
        (
            "huge",
            vec![Series::line("huge", vec![0.0, 1.0], vec![-1e300, 1e300])],
        ),
        (
            "extreme",
            vec![Series::line(
                "max",
                vec![-f64::MAX, f64::MAX],
                vec![f64::MAX, -f64::MAX],
            )],
        ),
        (
            "tiny",
            vec![Series::line(
                "tiny",
                vec![0.0, 1e-300],
                vec![1e-300, 2e-300],
            )],
        ),
        (
            "points",
            vec![Series::line("pts", t.clone(), gappy.clone()).with_style(SeriesStyle::Points)],
        ),
        (
            "dashed",
            vec![
                Series::line("dash", t.clone(), gappy)
                    .with_style(SeriesStyle::Dashed)
                    .with_color(99),
            ],
        ),
        ("no series", vec![]),
        (
            "unlabelled",
            vec![Series::line("", t.clone(), vec![1.0; 200])],
        ),
    ];
    for (name, series) in cases {
        let fig = single(series);
        let svg = fig.render_svg().unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(svg.contains("</svg>"), "{name}");
        renders(&fig);
    }
    // Empty and all-NaN series stay in the legend, marked.
    let svg = single(vec![
        Series::line("empty", vec![], vec![]),
        Series::line("nan", vec![1.0], vec![nan]),
    ])
    .render_svg()
    .unwrap();
    assert!(has_text(&svg, "empty (no data)") && has_text(&svg, "nan (no data)"));
}

#[test]
fn fixed_range_clips_and_bad_ranges_are_errors() {
    let t = time(100, 1.0);
    let y: Vec<f64> = t.iter().map(|x| x * 10.0).collect();
    let mut fig = single(vec![Series::line("steep", t, y)]);
    fig.panels[0].y_range = Some((0.0, 50.0));
    fig.panels[0].hlines = vec![(f64::NAN, "nan line".into()), (1e9, "far away".into())];
    renders(&fig);
    for bad in [
        (1.0, 1.0),
        (2.0, 1.0),
        (f64::NAN, 1.0),
        (0.0, f64::INFINITY),
    ] {
        fig.panels[0].y_range = Some(bad);
        assert!(
            matches!(fig.render_svg(), Err(PlotError::InvalidInput(_))),
            "{bad:?}"
        );
        assert!(
            matches!(fig.render_png(), Err(PlotError::InvalidInput(_))),
            "{bad:?}"
        );
    }
}

#[test]
fn structural_errors() {
    let fig = single(vec![Series::line(
        "bad",
        vec![1.0, 2.0, 3.0],
        vec![1.0, 2.0],
    )]);
    match fig.render_png() {
        Err(PlotError::LengthMismatch {
            left: 3, right: 2, ..
        }) => {}
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        fig.render_svg(),
        Err(PlotError::LengthMismatch { .. })
    ));

    let ok = single(vec![Series::line("a", vec![1.0, 2.0], vec![1.0, 2.0])]);
    for (w, h) in [(0, 400), (640, 0), (0, 0), (10, 10), (100_000, 400)] {
        let mut f = ok.clone();
        f.width = w;
        f.height = h;
        assert!(
            matches!(f.render_png(), Err(PlotError::InvalidSize { .. })),
            "{w}x{h}"
        );
        assert!(
            matches!(f.render_svg(), Err(PlotError::InvalidSize { .. })),
            "{w}x{h}"
        );
    }
    let mut crowded = ok.clone();
    crowded.panels = vec![crowded.panels[0].clone(); 20];
    assert!(matches!(
        crowded.render_png(),
        Err(PlotError::InvalidSize { .. })
    ));

    let mut empty = ok;
    empty.panels.clear();
    assert!(matches!(
        empty.render_svg(),
        Err(PlotError::InvalidInput(_))
    ));
}

#[test]
fn small_sizes_never_panic() {
    let fig = two_panels();
    let mut rendered = Vec::new();
    for (w, h) in [
        (64, 64),
        (100, 300),
        (300, 100),
        (200, 250),
        (260, 190),
        (2000, 240),
        (480, 360),
    ] {
        let mut f = fig.clone();
        f.width = w;
        f.height = h;
        // Either a picture of the requested size or an InvalidSize error.
        match f.render_png() {
            Ok(png) => {
                dump(&format!("small-{w}x{h}.png"), &png);
                let img = Image::decode(&png);
                assert_eq!((img.width, img.height), (w, h));
                rendered.push((w, h));
            }
            Err(PlotError::InvalidSize { .. }) => {}
            Err(e) => panic!("{w}x{h}: {e}"),
        }
    }
    assert!(rendered.len() >= 2, "only {rendered:?} rendered");
    eprintln!("rendered {rendered:?}");
}

#[test]
fn long_series_are_decimated_and_keep_peaks() {
    let n = 1_000_000;
    let t = time(n, 1e-3);
    let mut y: Vec<f64> = t.iter().map(|t| (t * 7.0).sin()).collect();
    y[600_000] = 5.0; // a one-sample spike must survive decimation
    y[700_000] = f64::NAN;
    let fig = single(vec![Series::line("long", t, y)]);
    let svg = fig.render_svg().unwrap();
    dump("long.svg", svg.as_bytes());
    // Undecimated, a million points would be > 10 MB of SVG.
    assert!(svg.len() < 1_000_000, "SVG is {} bytes", svg.len());

    let png = fig.render_png().unwrap();
    dump("long.png", &png);
    let img = Image::decode(&png);
    // The spike reaches the top 10 % of the plotting area (y range ≈ -1..5).
    let top = img.count((60, 560), (40, 90), near(PALETTE[0]));
    assert!(top > 5, "spike lost: {top} pixels near the top");
    // Between the band (|y| <= 1) and the spike top only the spike itself is coloured: no
    // smear from wide-line polygons folding over decimated data.
    let between = img.count((60, 560), (110, 200), near(PALETTE[0]));
    assert!(
        between < 600,
        "{between} data-coloured pixels between band and spike top"
    );
}

#[test]
fn renders_in_parallel() {
    let handles: Vec<_> = (0..4)
        .map(|_| std::thread::spawn(|| two_panels().render_png().map(|p| p.len())))
        .collect();
    for h in handles {
        assert!(h.join().unwrap().unwrap() > 1000);
    }
}

fn heat_map(values: Vec<f64>, nx: usize, ny: usize) -> HeatMap {
    HeatMap {
        title: "Sweep".into(),
        x_label: "speed u [m/s]".into(),
        y_label: "gain kp [-]".into(),
        x: (0..nx).map(|i| 0.5 + 0.5 * i as f64).collect(),
        y: (0..ny).map(|j| j as f64).collect(),
        values,
        value_label: "RMS error [m]".into(),
        width: 800,
        height: 600,
        ..HeatMap::default()
    }
}

#[test]
fn category_axes_label_each_cell_with_its_value() {
    // Values 100..111: the colour bar's ticks cannot be mistaken for cell positions.
    let mut hm = heat_map((0..12).map(|k| 100.0 + f64::from(k)).collect(), 4, 3);
    hm.x = vec![0.0, 1.0, 2.0, 3.0];
    hm.x_ticks = ["0.1", "0.2", "1.0", "5.0"].map(String::from).into();
    hm.y_ticks = ["rk4", "euler", "x"].map(String::from).into();
    let svg = hm.render_svg().unwrap();
    for t in ["0.1", "0.2", "1.0", "5.0", "rk4", "euler", "x"] {
        assert!(has_text(&svg, t), "SVG lacks the category {t:?}");
    }
    // No numeric position ticks.
    for t in ["0", "0.5", "1", "1.5", "2", "3"] {
        assert!(!has_text(&svg, t), "SVG has the numeric tick {t:?}");
    }
    hm.x_ticks.pop();
    assert!(matches!(
        hm.render_svg(),
        Err(PlotError::LengthMismatch {
            left: 3,
            right: 4,
            ..
        })
    ));
}

#[test]
fn heat_map_renders_with_colour_bar_and_failed_cells() {
    let (nx, ny) = (6, 4);
    let mut values: Vec<f64> = (0..nx * ny).map(|k| k as f64 * 0.1).collect();
    values[5] = f64::NAN;
    values[7] = f64::INFINITY;
    let hm = heat_map(values, nx, ny);
    let svg = hm.render_svg().unwrap();
    for text in [
        "Sweep",
        "speed u [m/s]",
        "gain kp [-]",
        "RMS error [m]",
        "failed (2)",
    ] {
        assert!(has_text(&svg, text), "SVG lacks {text:?}");
    }
    let img = Image::decode(&hm.render_png().unwrap());
    assert_eq!((img.width, img.height), (800, 600));
    // Most of the map area is coloured.
    assert!(img.count((150, 550), (100, 450), non_white) > 100_000);

    // Without failures there is no failed legend.
    let clean = heat_map((0..nx * ny).map(|k| k as f64).collect(), nx, ny);
    assert!(!clean.render_svg().unwrap().contains("failed"));
}

#[test]
fn heat_map_edge_cases() {
    for hm in [
        heat_map(vec![1.0], 1, 1),
        heat_map(vec![f64::NAN; 12], 4, 3),
        heat_map(vec![2.0; 12], 4, 3),
        heat_map(vec![1.0, 2.0], 1, 2),
    ] {
        hm.render_svg().unwrap();
        Image::decode(&hm.render_png().unwrap());
    }
    let short = heat_map(vec![1.0; 5], 3, 2);
    assert!(matches!(
        short.render_png(),
        Err(PlotError::LengthMismatch {
            left: 5,
            right: 6,
            ..
        })
    ));
    let mut unsorted = heat_map(vec![1.0; 6], 3, 2);
    unsorted.x = vec![1.0, 3.0, 2.0];
    assert!(matches!(
        unsorted.render_svg(),
        Err(PlotError::InvalidInput(_))
    ));
    let mut nan_axis = heat_map(vec![1.0; 6], 3, 2);
    nan_axis.y = vec![0.0, f64::NAN];
    assert!(matches!(
        nan_axis.render_svg(),
        Err(PlotError::InvalidInput(_))
    ));
    let empty = heat_map(vec![], 0, 0);
    assert!(empty.render_svg().is_err());
    let mut zero = heat_map(vec![1.0], 1, 1);
    zero.width = 0;
    assert!(matches!(
        zero.render_png(),
        Err(PlotError::InvalidSize { .. })
    ));
}

fn histogram(values: Vec<f64>, bins: usize) -> Histogram {
    Histogram {
        title: "Overshoot".into(),
        x_label: "overshoot [m]".into(),
        values,
        bins,
        width: 800,
        height: 500,
    }
}

#[test]
fn histogram_renders() {
    let values: Vec<f64> = (0..1000).map(|i| ((i * 37) % 101) as f64 / 100.0).collect();
    let h = histogram(values, 20);
    let svg = h.render_svg().unwrap();
    for text in ["Overshoot", "overshoot [m]", "count", "n = 1000, 20 bins"] {
        assert!(has_text(&svg, text), "SVG lacks {text:?}");
    }
    let img = Image::decode(&h.render_png().unwrap());
    assert_eq!((img.width, img.height), (800, 500));
    assert!(img.count((100, 650), (50, 440), near(PALETTE[0])) > 50_000);
}

#[test]
fn a_single_value_is_stated_not_binned() {
    let mut v = vec![0.012_345_6; 36];
    v.push(f64::NAN);
    let h = histogram(v, 40);
    let svg = h.render_svg().unwrap();
    for text in [
        "Overshoot",
        "overshoot [m]",
        "all 36 values: 0.01235 m",
        "1 non-finite skipped",
    ] {
        assert!(has_text(&svg, text), "SVG lacks {text:?}");
    }
    assert!(!has_text(&svg, "count"), "an axis drawn for one value");
    let img = Image::decode(&h.render_png().unwrap());
    assert_eq!(
        img.count((0, 800), (0, 500), near(PALETTE[0])),
        0,
        "a bar drawn"
    );
    assert_eq!(auvdive_plot::four_digits(1234.5678), "1235");
    assert_eq!(auvdive_plot::four_digits(-2.5e-7), "-2.500e-7");
    assert_eq!(auvdive_plot::four_digits(0.0), "0");
    assert_eq!(
        auvdive_plot::single_value_text(3, 0.5, "fraction [-]"),
        "all 3 values: 0.5000"
    );
}

#[test]
fn histogram_edge_cases() {
    for h in [
        histogram(vec![], 10),
        histogram(vec![f64::NAN, f64::INFINITY], 10),
        histogram(vec![4.2; 50], 10),
        histogram(vec![1.0, f64::NAN, 2.0], 1),
        histogram(vec![-f64::MAX, f64::MAX], 5),
    ] {
        h.render_svg().unwrap();
        Image::decode(&h.render_png().unwrap());
    }
    assert!(
        histogram(vec![f64::NAN], 3)
            .render_svg()
            .unwrap()
            .contains("1 non-finite skipped")
    );
    assert!(matches!(
        histogram(vec![1.0], 0).render_svg(),
        Err(PlotError::InvalidInput(_))
    ));
    assert!(matches!(
        histogram(vec![1.0], 1_000_000).render_png(),
        Err(PlotError::InvalidInput(_))
    ));
}

/// `(text, x, y, font-size, anchored at its end)` of the SVG's `<text>` elements.
fn svg_text_nodes(svg: &str) -> Vec<(String, f64, f64, f64, bool)> {
    auvdive_plot::svg_texts(svg)
        .into_iter()
        .map(|t| (t.text, t.x, t.y, t.font_size, t.end))
        .collect()
}

#[test]
fn long_labels_are_never_cut_and_move_below_when_wide() {
    let t = time(201, 0.1);
    let labels = [
        "z_d (reference, the paper 5 + sin 0.3t + 2 cos 0.1t)",
        "θ, pitch angle, nose up positive",
        "command δₛ of the stern plane",
        "Ŵᵀφ, the network approximation",
        "x₁",
    ];
    let series: Vec<Series> = labels
        .iter()
        .enumerate()
        .map(|(i, l)| Series::line(*l, t.clone(), t.iter().map(|v| v * i as f64).collect()))
        .collect();
    for (w, h) in [(1100, 390), (600, 400), (1600, 900)] {
        let mut fig = single(series.clone());
        fig.width = w;
        fig.height = h;
        let svg = fig.render_svg().unwrap();
        for l in labels {
            assert!(
                has_text(&svg, l),
                "{w}x{h}: legend lacks the whole label {l:?}"
            );
        }
        assert!(!svg.contains('…'), "{w}x{h}: an ellipsis in the SVG");
        let png = fig.render_png().unwrap();
        dump(&format!("long-labels-{w}x{h}.png"), &png);
    }
    // Short labels stay in a column right of the plot, long ones go below it.
    let right = |svg: &str, label: &str| {
        let n = svg_text_nodes(svg)
            .into_iter()
            .find(|n| n.0 == label)
            .unwrap();
        n.1
    };
    let short = single(vec![Series::line("x₁", t.clone(), t.clone())]);
    let svg = short.render_svg().unwrap();
    assert!(right(&svg, "x₁") > 0.7 * f64::from(short.width));
    let long = single(series);
    let svg = long.render_svg().unwrap();
    assert!(right(&svg, labels[0]) < 0.3 * f64::from(long.width));
}

#[test]
fn figure4_like_short_labels_are_whole() {
    // Main drew only "…" for x1, x2, x3 (a rounding of the legend width).
    let t = time(101, 0.1);
    for w in [900, 1000, 1100, 1234] {
        let fig = Figure {
            title: "Figure 4".into(),
            width: w,
            height: 1050,
            panels: ["x₁", "x₂", "x₃"]
                .iter()
                .map(|l| Panel {
                    title: format!("{l} error"),
                    series: vec![Series::line(*l, t.clone(), t.clone())],
                    ..Default::default()
                })
                .collect(),
        };
        let svg = fig.render_svg().unwrap();
        for l in ["x₁", "x₂", "x₃"] {
            assert!(has_text(&svg, l), "width {w}: {l} cut");
        }
    }
}

#[test]
fn tick_labels_are_readable_at_the_cli_size() {
    let mut fig = two_panels();
    fig.width = 1100;
    fig.height = 390;
    fig.panels.truncate(1);
    let svg = fig.render_svg().unwrap();
    let ticks: Vec<f64> = svg_text_nodes(&svg)
        .into_iter()
        .filter(|n| n.0.parse::<f64>().is_ok())
        .map(|n| n.3)
        .collect();
    assert!(ticks.len() > 5, "{ticks:?}");
    assert!(
        ticks.iter().all(|s| *s >= 12.0),
        "tick font sizes {ticks:?}"
    );
}

#[test]
fn depth_axis_points_down() {
    let t = time(101, 0.1);
    let z: Vec<f64> = t.iter().map(|t| 2.0 * t).collect();
    let mut fig = single(vec![Series::line("z", t.clone(), z)]);
    fig.width = 1000;
    fig.height = 500;
    let tick_ys = |fig: &Figure| -> Vec<(f64, f64)> {
        let svg = fig.render_svg().unwrap();
        let mut v: Vec<(f64, f64)> = svg_text_nodes(&svg)
            .into_iter()
            .filter(|n| n.4 && n.1 < 0.2 * f64::from(fig.width))
            .filter_map(|n| Some((n.0.parse::<f64>().ok()?, n.2)))
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    };
    let up = tick_ys(&fig);
    assert!(up.len() >= 3, "{up:?}");
    assert!(up.windows(2).all(|w| w[1].1 < w[0].1), "y up: {up:?}");
    fig.panels[0].y_down = true;
    fig.panels[0].hlines = vec![(15.0, "limit".into())];
    let down = tick_ys(&fig);
    assert!(down.len() >= 3, "{down:?}");
    assert!(down.windows(2).all(|w| w[1].1 > w[0].1), "y down: {down:?}");
    assert!(
        down.iter().all(|(v, _)| *v >= -1.0),
        "no negated ticks: {down:?}"
    );
    // The deepest sample is drawn near the bottom of the plot: the data goes down.
    let png = fig.render_png().unwrap();
    dump("depth-down.png", &png);
    let img = Image::decode(&png);
    let bottom_right = img.count((500, 800), (280, 440), near(PALETTE[0]));
    let top_right = img.count((500, 800), (40, 150), near(PALETTE[0]));
    assert!(bottom_right > top_right, "{bottom_right} vs {top_right}");
}

#[test]
fn markers_are_drawn_and_labelled() {
    let t = time(101, 0.1);
    let mut fig = single(vec![Series::line("z", t.clone(), t.clone())]);
    fig.panels[0].markers = vec![Marker {
        x: 12.5,
        label: "surfaced at 12.5 s".into(),
        color: Some(1),
    }];
    let svg = fig.render_svg().unwrap();
    assert!(has_text(&svg, "surfaced at 12.5 s"));
    // The x range grows to hold the marker beyond the data.
    let ticks: Vec<f64> = svg_text_nodes(&svg)
        .iter()
        .filter_map(|n| n.0.parse::<f64>().ok())
        .collect();
    assert!(ticks.iter().any(|v| *v >= 12.0), "{ticks:?}");
    let img = Image::decode(&fig.render_png().unwrap());
    assert!(img.count((0, fig.width), (0, fig.height), near(PALETTE[1])) > 100);
}

#[test]
fn dejavu_has_the_symbols_the_labels_use() {
    assert!(missing_glyphs("θ δₛ δᵣ Ŵᵀφ z_d x₁ x₂ x₃ α₁ α₂ μ = ρ/λ √(ζ/k₁) ψ − · ± °").is_empty());
    assert_eq!(missing_glyphs("a\u{10FFFD}b"), vec!['\u{10FFFD}']);
}

#[cfg(feature = "pdf")]
#[test]
fn pdf_is_a_whole_deterministic_document_with_the_text_drawn() {
    let mut fig = two_panels();
    // Markers bring translucent label backgrounds: several graphics states to order.
    fig.panels[0].markers = vec![
        Marker {
            x: 20.0,
            label: "diverged at 20.0 s".into(),
            color: None,
        },
        Marker {
            x: 60.0,
            label: "surfaced at 60.0 s".into(),
            color: Some(2),
        },
    ];
    let pdf = fig.render_pdf().unwrap();
    dump("two-panels.pdf", &pdf);
    assert!(pdf.starts_with(b"%PDF-"), "no PDF header");
    assert!(pdf.trim_ascii_end().ends_with(b"%%EOF"), "no PDF trailer");
    // The text is drawn (as DejaVu outlines): a title adds to the page, and no font of this
    // machine is referenced.
    let has = |needle: &[u8]| pdf.windows(needle.len()).any(|w| w == needle);
    assert!(!has(b"/Font"), "a font resource in the PDF");
    let mut untitled = fig.clone();
    untitled.title = " ".into();
    let blank = untitled.render_pdf().unwrap();
    assert!(
        pdf.len() > blank.len() + 500,
        "{} vs {} bytes",
        pdf.len(),
        blank.len()
    );
    // Every rendering the same bytes (svg2pdf's hash maps are seeded anew each time).
    for _ in 0..4 {
        let again = fig.render_pdf().unwrap();
        if let Some(i) = pdf.iter().zip(&again).position(|(a, b)| a != b) {
            panic!(
                "PDF not deterministic at byte {i} of {}: {:?} vs {:?}",
                pdf.len(),
                String::from_utf8_lossy(&pdf[i.saturating_sub(80)..(i + 40).min(pdf.len())]),
                String::from_utf8_lossy(&again[i.saturating_sub(80)..(i + 40).min(again.len())])
            );
        }
        assert_eq!(pdf.len(), again.len());
    }
    let hm = heat_map(vec![1.0, f64::NAN, 3.0, 4.0], 2, 2)
        .render_pdf()
        .unwrap();
    assert!(hm.starts_with(b"%PDF-"));
    assert!(
        histogram(vec![1.0, 2.0, 2.5], 3)
            .render_pdf()
            .unwrap()
            .starts_with(b"%PDF-")
    );
}

/// The numbers among a figure's texts (tick labels; the minus sign may be U+2212).
fn numbers(svg: &str) -> Vec<f64> {
    svg_texts(svg)
        .iter()
        .filter_map(|t| t.replace('\u{2212}', "-").parse::<f64>().ok())
        .collect()
}

#[test]
fn equal_axes_give_both_axes_one_scale() {
    // A track 100 m east and 10 m north in a wide figure: with equal axes the north axis must
    // span about as many metres per pixel as the east axis, so its ticks reach far below 0.
    let track = |equal_axes| Figure {
        title: "track".into(),
        width: 800,
        height: 400,
        panels: vec![Panel {
            x_label: "east y [m]".into(),
            y_label: "north x [m]".into(),
            series: vec![Series::line(
                "track",
                vec![0.0, 50.0, 100.0],
                vec![0.0, 10.0, 10.0],
            )],
            equal_axes,
            ..Panel::default()
        }],
    };
    let plain = numbers(&track(false).render_svg().unwrap());
    let equal = numbers(&track(true).render_svg().unwrap());
    assert!(plain.iter().all(|v| *v >= 0.0), "{plain:?}");
    let low = equal.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(low <= -10.0, "the north axis was not widened: {equal:?}");
}
