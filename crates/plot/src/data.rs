//! Data preparation shared by all plot kinds: finite ranges, NaN gaps, decimation, clipping and
//! tick-label formatting. Pure functions on plain slices, unit-tested below.

use std::collections::HashSet;

/// Series longer than this many points are decimated before drawing.
pub const DECIMATE_THRESHOLD: usize = 20_000;

/// An axis-aligned box in data coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
}

impl Bounds {
    fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x0 && x <= self.x1 && y >= self.y0 && y <= self.y1
    }
}

/// Whether a sample can be drawn: finite and within `±MAX_AXIS` (larger magnitudes would
/// overflow the geometry and are treated like NaN).
pub fn usable(v: f64) -> bool {
    v.is_finite() && v.abs() <= MAX_AXIS
}

/// Smallest and largest usable value, or `None` when there is none.
pub fn finite_range<I: IntoIterator<Item = f64>>(values: I) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| usable(*v))
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Merges two optional ranges.
pub fn union(a: Option<(f64, f64)>, b: Option<(f64, f64)>) -> Option<(f64, f64)> {
    match (a, b) {
        (Some((a0, a1)), Some((b0, b1))) => Some((a0.min(b0), a1.max(b1))),
        (a, None) => a,
        (None, b) => b,
    }
}

/// Largest magnitude an axis end may have: keeps the span finite (plotters' tick search does not
/// terminate on an infinite span). Data beyond it is clipped at the frame.
pub const MAX_AXIS: f64 = 1e300;
/// Smallest axis span.
pub const MIN_SPAN: f64 = 1e-200;

/// Turns a data range into an axis range: `frac` of the span added on each side, a degenerate
/// (constant) range widened to something drawable, no data at all mapped to `0..1`. The result
/// is finite with `MIN_SPAN <= hi - lo` and both ends within `±MAX_AXIS`.
pub fn pad_range(range: Option<(f64, f64)>, frac: f64) -> (f64, f64) {
    let Some((lo, hi)) = range else {
        return (0.0, 1.0);
    };
    let (lo, hi) = (lo.clamp(-MAX_AXIS, MAX_AXIS), hi.clamp(-MAX_AXIS, MAX_AXIS));
    let span = hi - lo;
    let scale = lo.abs().max(hi.abs());
    let (a, b) = if span <= scale * 1e-12 || span < MIN_SPAN {
        let mid = 0.5 * (lo + hi);
        let half = (mid.abs() * 0.1).max(if mid == 0.0 { 1.0 } else { MIN_SPAN });
        (mid - half, mid + half)
    } else {
        (lo - frac * span, hi + frac * span)
    };
    (a.max(-MAX_AXIS), b.min(MAX_AXIS))
}

/// Splits paired samples into runs of usable points; a non-finite (or beyond `±MAX_AXIS`) x or
/// y ends a run (a gap).
/// Extra samples of the longer slice are ignored (callers reject mismatched lengths first).
pub fn finite_segments(x: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    for (&xi, &yi) in x.iter().zip(y) {
        if usable(xi) && usable(yi) {
            cur.push((xi, yi));
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

fn pixel_column(x: f64, x0: f64, x1: f64, px: usize) -> i64 {
    let t = (x - x0) / (x1 - x0);
    // `as` saturates, so wild values cannot overflow.
    (t * px as f64).floor() as i64
}

/// Min/max-per-pixel-column decimation of one line segment (the "M4" scheme): consecutive points
/// that fall into the same pixel column are replaced by the first, the lowest, the highest and
/// the last of them, in their original order. Peaks survive; the drawn line looks the same.
pub fn decimate_line(seg: &[(f64, f64)], x0: f64, x1: f64, px: usize) -> Vec<(f64, f64)> {
    if seg.len() <= 4 || px == 0 || x1 <= x0 {
        return seg.to_vec();
    }
    let mut out = Vec::with_capacity(px * 4 + 4);
    let mut start = 0;
    while start < seg.len() {
        let col = pixel_column(seg[start].0, x0, x1, px);
        let mut end = start + 1;
        while end < seg.len() && pixel_column(seg[end].0, x0, x1, px) == col {
            end += 1;
        }
        let run = &seg[start..end];
        let (mut imin, mut imax) = (0, 0);
        for (i, p) in run.iter().enumerate() {
            if p.1 < run[imin].1 {
                imin = i;
            }
            if p.1 > run[imax].1 {
                imax = i;
            }
        }
        let mut idx = [0, imin.min(imax), imin.max(imax), run.len() - 1];
        idx.sort_unstable();
        let mut last = usize::MAX;
        for i in idx {
            if i != last {
                out.push(run[i]);
                last = i;
            }
        }
        start = end;
    }
    out
}

/// Decimation of scattered points: keeps one point per occupied (x, y) pixel cell.
pub fn decimate_points(pts: &[(f64, f64)], b: Bounds, px: usize, py: usize) -> Vec<(f64, f64)> {
    let mut seen = HashSet::new();
    pts.iter()
        .copied()
        .filter(|&(x, y)| {
            seen.insert((
                pixel_column(x, b.x0, b.x1, px),
                pixel_column(y, b.y0, b.y1, py),
            ))
        })
        .collect()
}

/// A segment clipped to a box.
struct Clipped {
    a: (f64, f64),
    c: (f64, f64),
    start_moved: bool,
    end_moved: bool,
}

/// Liang–Barsky clipping of one segment; returns the clipped ends and whether each end moved.
fn clip_segment(p: (f64, f64), q: (f64, f64), b: Bounds) -> Option<Clipped> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let mut t0 = 0.0_f64;
    let mut t1 = 1.0_f64;
    for (pk, qk) in [
        (-dx, p.0 - b.x0),
        (dx, b.x1 - p.0),
        (-dy, p.1 - b.y0),
        (dy, b.y1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let r = qk / pk;
            if pk < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let a = if t0 > 0.0 {
        (p.0 + t0 * dx, p.1 + t0 * dy)
    } else {
        p
    };
    let c = if t1 < 1.0 {
        (p.0 + t1 * dx, p.1 + t1 * dy)
    } else {
        q
    };
    Some(Clipped {
        a,
        c,
        start_moved: t0 > 0.0,
        end_moved: t1 < 1.0,
    })
}

/// Clips a polyline to `b`, splitting it where it leaves the box. A one-point polyline is kept
/// when inside (drawn as a dot by the caller).
pub fn clip_polyline(pts: &[(f64, f64)], b: Bounds) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    if pts.len() == 1 {
        if b.contains(pts[0]) {
            out.push(vec![pts[0]]);
        }
        return out;
    }
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for w in pts.windows(2) {
        match clip_segment(w[0], w[1], b) {
            Some(Clipped {
                a,
                c,
                start_moved,
                end_moved,
            }) => {
                if start_moved && !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
                if cur.is_empty() {
                    cur.push(a);
                }
                cur.push(c);
                if end_moved {
                    out.push(std::mem::take(&mut cur));
                }
            }
            None => {
                if !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Tick-label formatter for an axis spanning `lo..hi`: fixed notation with enough decimals for
/// the span, trailing zeros trimmed; scientific notation for very large or tiny magnitudes.
pub fn tick_label(v: f64, lo: f64, hi: f64) -> String {
    let span = (hi - lo).abs();
    let mag = lo.abs().max(hi.abs());
    let s = if mag >= 1e6 || (mag > 0.0 && mag < 1e-3) || !span.is_finite() || span == 0.0 {
        let s = format!("{v:.3e}");
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m)),
            None => s,
        }
    } else {
        let decimals = (3 - span.log10().floor() as i32).clamp(0, 12) as usize;
        trim_zeros(&format!("{v:.decimals$}")).to_string()
    };
    if s == "-0" { "0".to_string() } else { s }
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const B: Bounds = Bounds {
        x0: 0.0,
        x1: 10.0,
        y0: 0.0,
        y1: 10.0,
    };

    #[test]
    fn ranges_ignore_non_finite_and_widen_constants() {
        let r = finite_range([f64::NAN, 1.0, f64::INFINITY, 3.0, f64::NEG_INFINITY]);
        assert_eq!(r, Some((1.0, 3.0)));
        assert_eq!(finite_range([f64::NAN]), None);
        assert_eq!(pad_range(None, 0.05), (0.0, 1.0));
        let (a, b) = pad_range(Some((5.0, 5.0)), 0.05);
        assert!(a < 5.0 && b > 5.0);
        let (a, b) = pad_range(Some((0.0, 0.0)), 0.05);
        assert!(a < 0.0 && b > 0.0);
        let (a, b) = pad_range(Some((0.0, 10.0)), 0.05);
        assert!((a + 0.5).abs() < 1e-12 && (b - 10.5).abs() < 1e-12);
        let (a, b) = pad_range(Some((-f64::MAX, f64::MAX)), 0.05);
        assert!(a.is_finite() && b.is_finite() && a < b);
    }

    #[test]
    fn segments_split_at_gaps() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let y = [0.0, f64::NAN, 2.0, 3.0, f64::NAN, f64::NAN];
        let s = finite_segments(&x, &y);
        assert_eq!(s, vec![vec![(0.0, 0.0)], vec![(2.0, 2.0), (3.0, 3.0)]]);
        assert!(finite_segments(&[], &[]).is_empty());
    }

    #[test]
    fn decimation_keeps_peaks_and_shrinks() {
        let n = 100_000;
        let mut seg: Vec<(f64, f64)> = (0..n)
            .map(|i| (i as f64, (i as f64 * 0.01).sin()))
            .collect();
        seg[54_321].1 = 50.0;
        seg[77_777].1 = -40.0;
        let d = decimate_line(&seg, 0.0, n as f64, 800);
        assert!(d.len() <= 800 * 4 + 4, "{}", d.len());
        assert!(d.contains(&(54_321.0, 50.0)));
        assert!(d.contains(&(77_777.0, -40.0)));
        assert_eq!(d.first(), seg.first());
        assert_eq!(d.last(), seg.last());
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0), "order kept");
        let b = Bounds {
            x0: 0.0,
            x1: n as f64,
            y0: -40.0,
            y1: 50.0,
        };
        let p = decimate_points(&seg, b, 100, 100);
        assert!(p.len() <= 100 * 101, "{}", p.len());
        assert!(p.contains(&(54_321.0, 50.0)));
    }

    #[test]
    fn clipping_splits_polylines() {
        let pts = [(1.0, 1.0), (5.0, 20.0), (9.0, 1.0), (9.0, 2.0)];
        let c = clip_polyline(&pts, B);
        assert_eq!(c.len(), 2);
        assert_eq!(c[0][0], (1.0, 1.0));
        assert!((c[0][1].1 - 10.0).abs() < 1e-12);
        assert!((c[1][0].1 - 10.0).abs() < 1e-12);
        assert_eq!(*c[1].last().unwrap(), (9.0, 2.0));
        assert!(clip_polyline(&[(20.0, 20.0), (30.0, 30.0)], B).is_empty());
        assert_eq!(clip_polyline(&[(1.0, 1.0)], B).len(), 1);
        assert!(clip_polyline(&[(11.0, 1.0)], B).is_empty());
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(0.30000000000000004, 0.0, 1.0), "0.3");
        assert_eq!(tick_label(2.5, 0.0, 10.0), "2.5");
        assert_eq!(tick_label(20.0, 0.0, 100.0), "20");
        assert_eq!(tick_label(-0.0000001, -1.0, 1.0), "0");
        assert_eq!(tick_label(2.0e7, 0.0, 3.0e7), "2e7");
        assert_eq!(tick_label(1.5e-5, 0.0, 2.0e-5), "1.5e-5");
    }
}
