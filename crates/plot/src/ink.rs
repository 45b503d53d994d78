//! Drawing lines in pixels: the pen, strokes (one SVG polyline, or square-brush passes on a
//! bitmap), dashes, and a panel's reference lines and series.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::data::{
    Bounds, DECIMATE_THRESHOLD, clip_polyline, decimate_line, decimate_points, finite_segments,
};
use crate::encode::{Target, backend};
use crate::style::{HLINE, Sizes, palette};
use crate::{Panel, PlotError, SeriesStyle};

/// A line pen in pixels.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pen {
    pub color: RGBColor,
    pub width: u32,
    pub target: Target,
}

/// Strokes a pixel polyline on `root` (absolute backend coordinates).
///
/// SVG gets one `<polyline>` with a stroke width. The bitmap backend fills wide paths as one
/// polygon, which smears across the plot when a path folds back on itself (noisy or decimated
/// data), so there the line is drawn as `width × width` one-pixel passes (a square brush).
pub(crate) fn stroke<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    pts: &[(i32, i32)],
    pen: Pen,
) -> Result<(), PlotError> {
    if pts.len() < 2 {
        return Ok(());
    }
    match pen.target {
        Target::Svg => root
            .draw(&PathElement::new(
                pts.to_vec(),
                pen.color.stroke_width(pen.width),
            ))
            .map_err(backend),
        Target::Bitmap => {
            let w = pen.width.max(1) as i32;
            let o = -(w - 1) / 2;
            for dx in 0..w {
                for dy in 0..w {
                    let shifted = pts.iter().map(|&(x, y)| (x + dx + o, y + dy + o));
                    root.draw(&PathElement::new(
                        shifted.collect::<Vec<_>>(),
                        pen.color.stroke_width(1),
                    ))
                    .map_err(backend)?;
                }
            }
            Ok(())
        }
    }
}

/// Cuts a pixel polyline into dashes of `on` pixels separated by `off` pixels.
pub(crate) fn dashes(pts: &[(i32, i32)], on: f64, off: f64) -> Vec<Vec<(i32, i32)>> {
    let round = |x: f64, y: f64| (x.round() as i32, y.round() as i32);
    let mut out = Vec::new();
    let Some(&first) = pts.first() else {
        return out;
    };
    let mut cur = vec![first];
    let mut drawing = true;
    let mut left = on;
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
        let len = dx.hypot(dy);
        let mut t = 0.0;
        while len - t > 1e-9 {
            let step = left.min(len - t);
            t += step;
            left -= step;
            let p = round(f64::from(a.0) + dx * t / len, f64::from(a.1) + dy * t / len);
            if drawing {
                cur.push(p);
            }
            if left <= 1e-9 {
                if drawing {
                    out.push(std::mem::take(&mut cur));
                } else {
                    cur = vec![p];
                }
                drawing = !drawing;
                left = if drawing { on } else { off };
            }
        }
    }
    if drawing && cur.len() > 1 {
        out.push(cur);
    }
    out
}

/// Maps data points to pixels, dropping consecutive duplicates.
pub(crate) fn to_pixels(
    pts: &[(f64, f64)],
    map: impl Fn(&(f64, f64)) -> (i32, i32),
) -> Vec<(i32, i32)> {
    let mut out: Vec<(i32, i32)> = Vec::with_capacity(pts.len());
    for p in pts {
        let q = map(p);
        if out.last() != Some(&q) {
            out.push(q);
        }
    }
    out
}

/// Data coordinates to absolute backend pixels, of one panel.
pub(crate) type ToPixel<'m> = &'m dyn Fn(&(f64, f64)) -> (i32, i32);

/// Where and how a panel's lines are drawn: the root area (absolute backend coordinates),
/// the figure's sizes and the output kind.
pub(crate) struct Ink<'a, DB: DrawingBackend> {
    pub root: &'a DrawingArea<DB, Shift>,
    pub sz: &'a Sizes,
    pub target: Target,
}

impl<DB: DrawingBackend> Ink<'_, DB> {
    /// The panel's dashed horizontal reference lines inside `b`; `map` takes data to pixels.
    pub fn hlines(&self, panel: &Panel, b: Bounds, map: ToPixel<'_>) -> Result<(), PlotError> {
        let sz = self.sz;
        for (y, _) in &panel.hlines {
            if *y >= b.y0 && *y <= b.y1 {
                let px = to_pixels(&[(b.x0, *y), (b.x1, *y)], map);
                let pen = Pen {
                    color: HLINE,
                    width: sz.px(1.5),
                    target: self.target,
                };
                for d in dashes(&px, f64::from(sz.px(7.0)), f64::from(sz.px(4.0))) {
                    stroke(self.root, &d, pen)?;
                }
            }
        }
        Ok(())
    }

    /// The panel's series, clipped to `b` and decimated when long, in a plotting area of
    /// (`pw`, `ph`) pixels; `map` takes data to pixels.
    pub fn series(
        &self,
        panel: &Panel,
        b: Bounds,
        (pw, ph): (u32, u32),
        map: ToPixel<'_>,
    ) -> Result<(), PlotError> {
        let (root, sz) = (self.root, self.sz);
        let lw = sz.px(2.0);
        let (dash_on, dash_off) = (f64::from(sz.px(9.0)), f64::from(sz.px(5.0)));
        for (i, s) in panel.series.iter().enumerate() {
            let color = palette(s.color.unwrap_or(i));
            let pen = Pen {
                color,
                width: lw,
                target: self.target,
            };
            let segs = finite_segments(&s.x, &s.y);
            let total: usize = segs.iter().map(Vec::len).sum();
            let decimate = total > DECIMATE_THRESHOLD;
            match s.style {
                SeriesStyle::Line | SeriesStyle::Dashed => {
                    for seg in segs {
                        let seg = if decimate {
                            decimate_line(&seg, b.x0, b.x1, pw as usize)
                        } else {
                            seg
                        };
                        for poly in clip_polyline(&seg, b) {
                            let px = to_pixels(&poly, map);
                            if px.len() == 1 {
                                root.draw(&Circle::new(px[0], sz.px(1.5), color.filled()))
                                    .map_err(backend)?;
                            } else if s.style == SeriesStyle::Line {
                                stroke(root, &px, pen)?;
                            } else {
                                for d in dashes(&px, dash_on, dash_off) {
                                    stroke(root, &d, pen)?;
                                }
                            }
                        }
                    }
                }
                SeriesStyle::Points => {
                    let pts: Vec<(f64, f64)> = segs
                        .into_iter()
                        .flatten()
                        .filter(|&(x, y)| x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1)
                        .collect();
                    let pts = if decimate {
                        decimate_points(&pts, b, pw as usize, ph as usize)
                    } else {
                        pts
                    };
                    for p in to_pixels(&pts, map) {
                        root.draw(&Circle::new(p, sz.px(3.0), color.filled()))
                            .map_err(backend)?;
                    }
                }
            }
        }
        Ok(())
    }
}
