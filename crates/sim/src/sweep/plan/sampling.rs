//! How a sweep spreads its dispersions over the runs of a grid point (`sampling` in the sweep
//! file): independent random draws, a Latin hypercube, or an Owen-scrambled Sobol sequence.
//!
//! Each dispersion that draws on its own (not `linked`) owns two coordinates of the design
//! (the second one only `normal` and `horizontal_speed` use). Run r of a grid point takes row r
//! of the design; the run's own ChaCha8 stream still supplies a uniform u per coordinate, in the
//! same order as with random sampling, and the design places it:
//! - `random`: u itself;
//! - `lhs`: (π(r) + u)/N, with π a keyed pseudo-random permutation of 0..N per coordinate (a
//!   Feistel network, so no table is stored and any run is computed alone), N the runs per
//!   grid point: every coordinate has exactly one run in each of its N equal strata;
//! - `sobol`: point r of the Owen-scrambled Sobol sequence (`sobol_burley`, 23-bit: its f32
//!   values are multiples of 2⁻²³), with u placing it inside its 2⁻²³ cell: each run fills the space left by the runs before it.
//!
//! - `saltelli`: Saltelli's design for Sobol indices over the k dispersions that draw on their
//!   own (the factors): N base rows in blocks A, B and A_B^j (A with factor j from B), j = 1…k,
//!   N(k + 2) runs per grid point; A and B are the two halves of a 4k-dimensional scrambled
//!   Sobol design. A factor's uniforms (and the numbers drawn inside a `choice` option) come
//!   from its own stream keyed by (row, factor, A or B), so A_B^j repeats A exactly except in
//!   factor j ([`super::super::sobol_indices`] estimates the indices).
//!
//! A paired sweep uses one design for every grid point (the same cases); otherwise each grid
//! point gets its own (keyed by the point), as each gets its own random draws.

use crate::error::Result;
use crate::toml_input::TomlSource;
use serde::{Deserialize, Serialize};

/// `sampling` of a sweep file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sampling {
    /// Independent uniform draws per run (the default).
    #[default]
    Random,
    /// A Latin hypercube over the runs of a grid point.
    Lhs,
    /// An Owen-scrambled Sobol sequence over the runs of a grid point.
    Sobol,
    /// Saltelli's A, B, A_B^j design for first-order and total Sobol indices.
    Saltelli,
}

/// Most runs per grid point of a `sobol` design (the sequence's length).
pub const MAX_SOBOL_RUNS: u64 = 1 << 16;
/// Most coordinates of a `sobol` design (two per dispersion that draws on its own; a
/// `saltelli` design needs four).
pub const MAX_SOBOL_DIMENSIONS: usize = 256;

impl Sampling {
    /// The name as written in a sweep file.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Random => "random",
            Self::Lhs => "lhs",
            Self::Sobol => "sobol",
            Self::Saltelli => "saltelli",
        }
    }
}

/// Where row `r` of a Saltelli design with `n_base` base rows takes factor `j` from: (base row
/// m, whether from B). Block 0 is A, block 1 is B, block 2 + j is A_B^j.
pub fn saltelli_source(r: u64, n_base: u64, j: usize) -> (u64, bool) {
    let (block, m) = (r / n_base, r % n_base);
    (m, block == 1 || block == 2 + j as u64)
}

/// The ChaCha8 stream of factor `j` of base row `m` (from B or A) at grid point `point`:
/// the top bit set keeps it apart from the runs' own streams (run indices < 2^63).
pub fn saltelli_stream(point: u64, m: u64, j: usize, from_b: bool) -> u64 {
    (1 << 63) | (point << 32) | (m << 8) | ((j as u64) << 1) | u64::from(from_b)
}

/// Row `r` of a design of `n` rows (r < n) keyed by `key`: where the run's own uniform `u` of
/// coordinate `dim` goes.
pub fn place(sampling: Sampling, u: f64, r: u64, n: u64, dim: usize, key: u64) -> f64 {
    match sampling {
        Sampling::Random => u,
        Sampling::Lhs => {
            let stratum = permute(r, n, splitmix(key ^ splitmix(dim as u64 + 1)));
            // (n − 1 + u)/n can round up to 1 for u just below 1: keep it in [0, 1).
            ((stratum as f64 + u) / n as f64).min(1.0 - f64::EPSILON / 2.0)
        }
        Sampling::Sobol | Sampling::Saltelli => {
            // The scramble seed takes 32 bits of the key; the sequence's index is < 2^16.
            let seed = (splitmix(key) >> 32) as u32;
            let s = f64::from(sobol_burley::sample(r as u32, dim as u32, seed));
            let cell = 1.0 / f64::from(1u32 << 23);
            (s + u * cell).min(1.0 - f64::EPSILON / 2.0)
        }
    }
}

/// SplitMix64's finaliser: a well-mixed 64-bit hash.
fn splitmix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// A pseudo-random permutation of 0..n (n ≥ 1) keyed by `key`, at `x` < n: a 4-round Feistel
/// network on the smallest even bit width covering n, cycle-walked back into 0..n (fewer than
/// 4 steps expected).
pub fn permute(x: u64, n: u64, key: u64) -> u64 {
    debug_assert!(x < n);
    let bits = (u64::BITS - n.saturating_sub(1).leading_zeros()).max(2);
    let half = bits.div_ceil(2);
    let mask = (1u64 << half) - 1;
    let mut v = x;
    loop {
        let (mut l, mut r) = (v >> half, v & mask);
        for round in 0..4u64 {
            let f = splitmix(key ^ (round << 56) ^ r) & mask;
            (l, r) = (r, l ^ f);
        }
        v = (l << half) | r;
        if v < n {
            return v;
        }
    }
}

/// Refuse a design the sweep cannot have: a Saltelli `runs` that is not N(k + 2), or a Sobol
/// design longer or wider than the sequence.
pub(super) fn check(
    src: &TomlSource,
    sampling: Sampling,
    draws: &[super::Draw],
    runs_per_point: u64,
) -> Result<()> {
    let factors = draws.iter().filter(|d| !d.linked).count();
    if sampling == Sampling::Saltelli {
        let block = factors as u64 + 2;
        if factors == 0 || !runs_per_point.is_multiple_of(block) || runs_per_point / block < 2 {
            let lo = (runs_per_point / block).max(2) * block;
            return Err(src.invalid(
                "runs",
                runs_per_point,
                &format!(
                    "a Saltelli design of {factors} dispersions that draw on their own needs \
                     runs = N x ({factors} + 2) with N >= 2 base rows per grid point \
                     (e.g. {lo} or {})",
                    lo + block
                ),
            ));
        }
    }
    if matches!(sampling, Sampling::Sobol | Sampling::Saltelli) {
        let (dims, rows) = if sampling == Sampling::Saltelli {
            (4 * factors, runs_per_point / (factors as u64 + 2))
        } else {
            (2 * factors, runs_per_point)
        };
        if rows > MAX_SOBOL_RUNS {
            return Err(src.invalid(
                "sampling",
                format!("\"{}\"", sampling.name()),
                &format!(
                    "a Sobol design holds at most {MAX_SOBOL_RUNS} rows per grid point, \
                     this sweep has {rows} (use \"lhs\" or fewer runs)"
                ),
            ));
        }
        if dims > MAX_SOBOL_DIMENSIONS {
            return Err(src.invalid(
                "sampling",
                format!("\"{}\"", sampling.name()),
                &format!(
                    "a Sobol design has at most {MAX_SOBOL_DIMENSIONS} coordinates (two per \
                     dispersion that draws on its own, four with saltelli), this sweep needs \
                     {dims}"
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permutations_are_bijections_for_every_size() {
        for n in [1u64, 2, 3, 4, 5, 17, 64, 100, 1000, 4097] {
            let mut seen = vec![false; n as usize];
            for x in 0..n {
                let y = permute(x, n, 42);
                assert!(y < n && !seen[y as usize], "n = {n}: {x} -> {y}");
                seen[y as usize] = true;
            }
        }
        // Another key, another permutation.
        let a: Vec<u64> = (0..100).map(|x| permute(x, 100, 1)).collect();
        let b: Vec<u64> = (0..100).map(|x| permute(x, 100, 2)).collect();
        assert_ne!(a, b);
    }

    /// The defining property: each coordinate has one row in each of its n strata, wherever
    /// the uniforms fall; random sampling has no such property.
    #[test]
    fn latin_hypercube_and_sobol_rows_fill_every_stratum() {
        let n = 64u64;
        let strata = |sampling, dim| {
            let mut count = vec![0u32; n as usize];
            for r in 0..n {
                // The run's own uniform: anything in [0, 1).
                let u = (r * 37 % 64) as f64 / 64.0 + 0.0078;
                let v = place(sampling, u, r, n, dim, 9);
                assert!((0.0..1.0).contains(&v), "{v}");
                count[(v * n as f64) as usize] += 1;
            }
            count
        };
        for dim in [0, 1, 7] {
            assert!(strata(Sampling::Lhs, dim).iter().all(|&c| c == 1));
            assert!(strata(Sampling::Sobol, dim).iter().all(|&c| c == 1));
        }
        assert_eq!(place(Sampling::Random, 0.25, 3, n, 0, 9), 0.25);
    }
}
