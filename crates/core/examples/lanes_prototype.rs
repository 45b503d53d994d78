//! Issue #18 item 3, a measured prototype: would running four sweep members in lock-step SIMD
//! lanes pay, with every lane bit-identical to the scalar run?
//!
//! It times the paper controller's weight pass (the law (30) Euler steps of Ŵ, then ŴᵀΦ and
//! |Ŵ|² summed in index order, as `NnBackstepping::step` does) for four members one after the
//! other and for the same four in lanes (`[f64; 4]` per weight, so the in-order sums of the
//! four members run side by side), and checks that both give the same bits. It also times the
//! scalar transcendentals a paper step needs (libm's `cos`, `sincos`, `tanh`), which lanes
//! cannot share: libm's argument reduction branches on each argument, and a lane-wise port
//! that rounds exactly like it is a library of its own.
//!
//! ```sh
//! cargo run --release -p auvdive-core --example lanes_prototype
//! # the same for AVX2 (four f64 per instruction; the default x86-64 target has SSE2's two):
//! RUSTFLAGS="-C target-feature=+avx2" CARGO_TARGET_DIR=target/avx2 \
//!     cargo run --release -p auvdive-core --example lanes_prototype
//! ```
//! (rustc never fuses a·b + c into one multiply-add on its own, with `+avx2` or `+fma`
//! alike, so the lanes keep the scalar bits on either target.) Left out of the pass: the
//! controller's per-weight finiteness check, the same in both forms.
//! Figures are wall times on this machine: compare the ratios, not the nanoseconds.

use std::hint::black_box;
use std::time::Instant;

/// The paper basis' size (eq. 41 printed: 69 entries).
const N: usize = 69;
/// Members in lock-step.
const LANES: usize = 4;
/// Weight passes timed per round.
const STEPS: usize = 200_000;

/// The law (30) gains (eq. (43)'s γ_W and a_W) and the controller period of the paper
/// scenario.
const GAMMA_W: f64 = 20.0;
const A_W: f64 = 0.005;
const DT: f64 = 0.01;

/// One member's pass, as the controller's `weight_pass`.
fn pass(w_next: &mut [f64; N], w: &[f64; N], phi: &[f64; N], w0: &[f64; N], x3: f64) -> (f64, f64) {
    for i in 0..N {
        let rate = GAMMA_W * (phi[i] * x3 - A_W * (w[i] - w0[i]));
        w_next[i] = w[i] + DT * rate;
    }
    let (mut w_phi, mut w_sq) = (0.0, 0.0);
    for i in 0..N {
        w_phi += w[i] * phi[i];
        w_sq += w[i] * w[i];
    }
    (w_phi, w_sq)
}

/// Four members' passes in lanes: the same operations in the same order in each lane.
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn pass_lanes(
    w_next: &mut [[f64; LANES]; N],
    w: &[[f64; LANES]; N],
    phi: &[[f64; LANES]; N],
    w0: &[[f64; LANES]; N],
    x3: [f64; LANES],
) -> ([f64; LANES], [f64; LANES]) {
    for i in 0..N {
        for l in 0..LANES {
            let rate = GAMMA_W * (phi[i][l] * x3[l] - A_W * (w[i][l] - w0[i][l]));
            w_next[i][l] = w[i][l] + DT * rate;
        }
    }
    let (mut w_phi, mut w_sq) = ([0.0; LANES], [0.0; LANES]);
    for i in 0..N {
        for l in 0..LANES {
            w_phi[l] += w[i][l] * phi[i][l];
            w_sq[l] += w[i][l] * w[i][l];
        }
    }
    (w_phi, w_sq)
}

/// A deterministic spread of values in about (−1, 1) (no RNG crate in the core).
fn value(k: usize) -> f64 {
    let x = (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 11;
    (x as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

struct Members {
    w: [[f64; N]; LANES],
    phi: [[f64; N]; LANES],
    w0: [[f64; N]; LANES],
}

fn members() -> Members {
    let mut m = Members {
        w: [[0.0; N]; LANES],
        phi: [[0.0; N]; LANES],
        w0: [[0.0; N]; LANES],
    };
    for l in 0..LANES {
        for i in 0..N {
            m.w[l][i] = value(3 * (l * N + i));
            m.phi[l][i] = value(3 * (l * N + i) + 1);
            m.w0[l][i] = 0.1 * value(3 * (l * N + i) + 2);
        }
    }
    m
}

/// Four members one after the other: ns per member step, and the final weights and sums.
fn time_scalar(m: &Members) -> (f64, [[f64; N]; LANES], [f64; LANES]) {
    let mut w = m.w;
    let mut next = [[0.0; N]; LANES];
    let mut sums = [0.0; LANES];
    let start = Instant::now();
    for k in 0..STEPS {
        let x3 = 1e-3 * value(k);
        for (l, sum) in sums.iter_mut().enumerate() {
            let (w_phi, w_sq) = pass(&mut next[l], &w[l], &m.phi[l], &m.w0[l], x3);
            *sum += w_phi + w_sq;
        }
        w = next;
        black_box(&w);
    }
    let ns = start.elapsed().as_secs_f64() * 1e9 / (STEPS * LANES) as f64;
    (ns, w, sums)
}

/// The same four in lanes.
fn time_lanes(m: &Members) -> (f64, [[f64; N]; LANES], [f64; LANES]) {
    let soa = |a: &[[f64; N]; LANES]| {
        let mut out = [[0.0; LANES]; N];
        for (l, row) in a.iter().enumerate() {
            for (i, &v) in row.iter().enumerate() {
                out[i][l] = v;
            }
        }
        out
    };
    let (phi, w0) = (soa(&m.phi), soa(&m.w0));
    let mut w = soa(&m.w);
    let mut next = [[0.0; LANES]; N];
    let mut sums = [0.0; LANES];
    let start = Instant::now();
    for k in 0..STEPS {
        let x3 = [1e-3 * value(k); LANES];
        let (w_phi, w_sq) = pass_lanes(&mut next, &w, &phi, &w0, x3);
        for l in 0..LANES {
            sums[l] += w_phi[l] + w_sq[l];
        }
        w = next;
        black_box(&w);
    }
    let ns = start.elapsed().as_secs_f64() * 1e9 / (STEPS * LANES) as f64;
    let mut aos = [[0.0; N]; LANES];
    for (i, row) in w.iter().enumerate() {
        for (l, &v) in row.iter().enumerate() {
            aos[l][i] = v;
        }
    }
    (ns, aos, sums)
}

/// ns per call of `f` over the arguments a paper run meets (t up to 200 s, ω = 10 rad/s).
fn time_call(f: impl Fn(f64) -> f64) -> f64 {
    let start = Instant::now();
    let mut acc = 0.0;
    for k in 0..STEPS {
        acc += f(black_box(k as f64 * 1e-3 * 10.0));
    }
    black_box(acc);
    start.elapsed().as_secs_f64() * 1e9 / STEPS as f64
}

fn main() {
    let m = members();
    let mut ratios = Vec::new();
    println!("weight pass, N = {N}, {LANES} members, {STEPS} steps per round, interleaved");
    println!("round  scalar [ns/member-step]  lanes [ns/member-step]  scalar/lanes");
    for round in 1..=7 {
        let (s_ns, s_w, s_sums) = time_scalar(&m);
        let (l_ns, l_w, l_sums) = time_lanes(&m);
        let same = s_w
            .iter()
            .flatten()
            .zip(l_w.iter().flatten())
            .all(|(a, b)| a.to_bits() == b.to_bits())
            && s_sums
                .iter()
                .zip(&l_sums)
                .all(|(a, b)| a.to_bits() == b.to_bits());
        assert!(same, "lanes and scalar differ: the prototype does not hold");
        ratios.push(s_ns / l_ns);
        println!("{round:5}  {s_ns:23.1}  {l_ns:22.1}  {:12.2}", s_ns / l_ns);
    }
    ratios.sort_by(f64::total_cmp);
    println!(
        "lanes bit-identical to scalar: yes; median speed-up of the weight pass {:.2}x",
        ratios[ratios.len() / 2]
    );
    println!("scalar transcendentals (stay one per member and call in lanes):");
    println!("  cos(10 t)  {:6.1} ns", time_call(libm::cos));
    println!(
        "  sincos     {:6.1} ns",
        time_call(|x| {
            let (s, c) = libm::sincos(x * 0.03);
            s + c
        })
    );
    println!(
        "  tanh       {:6.1} ns",
        time_call(|x| libm::tanh(x * 1e-3))
    );
}
