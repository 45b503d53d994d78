use super::*;

/// numpy.percentile's default (linear) method, by sorting.
fn reference(v: &[f64], p: f64) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let r = p * (s.len() - 1) as f64;
    let (a, b) = (r.floor() as usize, r.ceil() as usize);
    s[a] + (s[b] - s[a]) * (r - r.floor())
}

#[test]
fn exact_percentiles_match_sorting() {
    // A skewed sample with an outlier that stretches the histogram range.
    let mut x = 0.123_f64;
    let mut v: Vec<f64> = (0..5000)
        .map(|_| {
            x = (x * 3.7 + 0.31).fract();
            x * x * 0.1
        })
        .collect();
    v.push(1e3);
    v.push(0.05);
    let mut q = Quantiles::new(1, 64);
    v.iter().for_each(|&y| q.pass1(0, y));
    q.start_pass2();
    v.iter().for_each(|&y| q.pass2(0, y));
    q.start_pass3();
    v.iter().for_each(|&y| q.pass3(0, y));
    let s = q.exact(0).unwrap();
    assert_eq!(s.p5, reference(&v, 0.05));
    assert_eq!(s.p50, reference(&v, 0.5));
    assert_eq!(s.p95, reference(&v, 0.95));
    assert_eq!(s.max, 1e3);
    assert_eq!(s.n, v.len() as u64);
    // Binned percentiles land within one bin width of the exact ones.
    let b = q.binned(0);
    let w = (s.max - s.min) / 64.0;
    assert!((b[1] - s.p50).abs() <= w, "{b:?} vs {s:?}");
}

#[test]
fn single_and_constant_samples() {
    let mut q = Quantiles::new(2, 16);
    q.pass1(0, 2.5);
    for _ in 0..3 {
        q.pass1(1, -1.0);
    }
    q.start_pass2();
    q.pass2(0, 2.5);
    (0..3).for_each(|_| q.pass2(1, -1.0));
    q.start_pass3();
    q.pass3(0, 2.5);
    (0..3).for_each(|_| q.pass3(1, -1.0));
    assert_eq!(q.exact(0).unwrap().p50, 2.5);
    assert_eq!(q.exact(1).unwrap().p95, -1.0);
    assert_eq!(q.binned(1), [-1.0; 3]);
}
