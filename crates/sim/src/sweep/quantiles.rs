//! Percentiles of many channels in bounded memory: an exact minimum, maximum and sum in the
//! first pass, a histogram in the second, and the values of only the bins that hold a wanted
//! percentile in the third (exact where those bins are small enough, else interpolated).

use super::aggregate::{PERCENTILES, Stats};
use std::collections::BTreeMap;

/// Exact or binned percentiles of several channels, over repeated passes of the same data.
pub(super) struct Quantiles {
    pub(super) bins: usize,
    pub(super) n: Vec<u64>,
    pub(super) lo: Vec<f64>,
    pub(super) hi: Vec<f64>,
    pub(super) sum: Vec<f64>,
    pub(super) hist: Vec<u64>,
    /// Per channel: bins whose values pass 3 collects.
    pub(super) wanted: Vec<Vec<usize>>,
    pub(super) collected: Vec<BTreeMap<usize, Vec<f64>>>,
}

impl Quantiles {
    pub(super) fn new(channels: usize, bins: usize) -> Self {
        Self {
            bins,
            n: vec![0; channels],
            lo: vec![f64::INFINITY; channels],
            hi: vec![f64::NEG_INFINITY; channels],
            sum: vec![0.0; channels],
            hist: Vec::new(),
            wanted: vec![Vec::new(); channels],
            collected: vec![BTreeMap::new(); channels],
        }
    }

    pub(super) fn bin(&self, c: usize, v: f64) -> usize {
        let (lo, hi) = (self.lo[c], self.hi[c]);
        if hi <= lo {
            return 0;
        }
        (((v - lo) / (hi - lo) * self.bins as f64) as usize).min(self.bins - 1)
    }

    pub(super) fn pass1(&mut self, c: usize, v: f64) {
        self.n[c] += 1;
        self.lo[c] = self.lo[c].min(v);
        self.hi[c] = self.hi[c].max(v);
        self.sum[c] += v;
    }

    pub(super) fn start_pass2(&mut self) {
        self.hist = vec![0; self.n.len() * self.bins];
    }

    pub(super) fn pass2(&mut self, c: usize, v: f64) {
        let b = self.bin(c, v);
        self.hist[c * self.bins + b] += 1;
    }

    /// Ranks wanted for percentile `p` of `n` values: (floor, ceil, fraction).
    pub(super) fn ranks(n: u64, p: f64) -> (u64, u64, f64) {
        let r = p * (n - 1) as f64;
        (r.floor() as u64, r.ceil() as u64, r - r.floor())
    }

    /// Bin holding order statistic `rank` of channel `c`, and the count before it.
    pub(super) fn locate(&self, c: usize, rank: u64) -> (usize, u64) {
        let h = &self.hist[c * self.bins..(c + 1) * self.bins];
        let mut before = 0;
        for (b, &k) in h.iter().enumerate() {
            if rank < before + k {
                return (b, before);
            }
            before += k;
        }
        (self.bins - 1, before)
    }

    pub(super) fn start_pass3(&mut self) {
        for c in 0..self.n.len() {
            if self.n[c] == 0 {
                continue;
            }
            let mut w = Vec::new();
            for p in PERCENTILES {
                let (a, b, _) = Self::ranks(self.n[c], p);
                w.push(self.locate(c, a).0);
                w.push(self.locate(c, b).0);
            }
            w.sort_unstable();
            w.dedup();
            self.wanted[c] = w;
        }
    }

    pub(super) fn pass3(&mut self, c: usize, v: f64) {
        let b = self.bin(c, v);
        if self.wanted[c].contains(&b) {
            self.collected[c].entry(b).or_default().push(v);
        }
    }

    /// Exact percentiles (after pass 3).
    pub(super) fn exact(&mut self, c: usize) -> Option<Stats> {
        let n = self.n[c];
        if n == 0 {
            return None;
        }
        for v in self.collected[c].values_mut() {
            v.sort_by(f64::total_cmp);
        }
        let stat = |q: &Self, rank: u64| {
            let (b, before) = q.locate(c, rank);
            q.collected[c]
                .get(&b)
                .and_then(|v| v.get((rank - before) as usize))
                .copied()
                .unwrap_or(f64::NAN)
        };
        let p = PERCENTILES.map(|p| {
            let (a, b, f) = Self::ranks(n, p);
            let (va, vb) = (stat(self, a), stat(self, b));
            va + (vb - va) * f
        });
        Some(Stats {
            n,
            min: self.lo[c],
            p5: p[0],
            p50: p[1],
            p95: p[2],
            max: self.hi[c],
            mean: self.sum[c] / n as f64,
        })
    }

    /// Percentiles interpolated inside bins (after pass 2).
    pub(super) fn binned(&self, c: usize) -> [f64; 3] {
        let n = self.n[c];
        if n == 0 {
            return [f64::NAN; 3];
        }
        let (lo, hi) = (self.lo[c], self.hi[c]);
        let w = (hi - lo) / self.bins as f64;
        PERCENTILES.map(|p| {
            let r = p * (n - 1) as f64;
            let (b, before) = self.locate(c, r.floor() as u64);
            let k = self.hist[c * self.bins + b].max(1) as f64;
            let frac = ((r - before as f64 + 0.5) / k).clamp(0.0, 1.0);
            (lo + w * (b as f64 + frac)).clamp(lo, hi)
        })
    }
}

#[cfg(test)]
mod tests;
