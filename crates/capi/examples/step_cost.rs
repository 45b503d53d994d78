//! Cost of one `auvdive_step`, for `docs/c-abi.md`.
//!
//! ```text
//! step_cost CONTROLLER [STEPS]        run STEPS (default 1000) steps; for callgrind
//! step_cost CONTROLLER --stack        peak stack depth of one step, by stack painting
//! ```
//!
//! CONTROLLER: `nn:BASIS:MODE` with BASIS `paper-69`, `unique-34`, `diving` and MODE `paper`,
//! `complete`; `depth-pid`; `pvs-autopilot`; `nn-backstepping-robust`, `sliding-mode`,
//! `backstepping` (their default gains, built from TOML).
//!
//! The measurements (a plausible dive: depth, pitch, rates, a sinusoidal reference) are made
//! before the first step, so `STEPS = 0` is the baseline of everything but the steps. Count
//! instructions with `valgrind --tool=callgrind --toggle-collect=auvdive_step` (only inside the
//! step), or as the difference of two runs without toggling (see `docs/c-abi.md`).
//!
//! `--stack` runs one step of a warmed-up controller in a thread after filling 256 KiB of the
//! stack below the caller with a pattern, then finds the deepest word the step changed. This
//! reads stack memory below the live frames, which Rust does not define but x86-64 Linux does;
//! it is a measurement tool, not library code. The figure is a lower bound on the frame space
//! reserved (slots reserved but never written are not seen) and includes `auvdive_step`'s own
//! frame and everything it calls.

#![allow(clippy::indexing_slicing)]

use auvdive_capi::*;
use std::hint::black_box;

const N_SAMPLES: usize = 1024;

fn create(spec: &str) -> Result<*mut AuvdiveController, String> {
    let mut out = std::ptr::null_mut();
    let mut err = AuvdiveError::default();
    let rc = match spec.split(':').collect::<Vec<_>>().as_slice() {
        ["nn", basis, mode] => {
            let mut g = std::mem::MaybeUninit::uninit();
            // SAFETY: a writable struct, initialized by the call.
            let g = unsafe {
                auvdive_nn_backstepping_gains_default(g.as_mut_ptr());
                g.assume_init()
            };
            let o = AuvdiveNnBacksteppingOptions {
                basis: match *basis {
                    "paper-69" => AUVDIVE_BASIS_PAPER_69,
                    "unique-34" => AUVDIVE_BASIS_UNIQUE_34,
                    "diving" => AUVDIVE_BASIS_DIVING,
                    b => return Err(format!("unknown basis {b}")),
                },
                mode: match *mode {
                    "paper" => AUVDIVE_MODE_PAPER,
                    "complete" => AUVDIVE_MODE_COMPLETE,
                    m => return Err(format!("unknown mode {m}")),
                },
                ..Default::default()
            };
            // SAFETY: valid pointers.
            unsafe { auvdive_nn_backstepping_create(&g, &o, &mut out, &mut err) }
        }
        ["depth-pid"] => {
            let mut g = std::mem::MaybeUninit::uninit();
            // SAFETY: a writable struct, initialized by the call; valid pointers.
            unsafe {
                auvdive_depth_pid_gains_default(g.as_mut_ptr());
                auvdive_depth_pid_create(g.as_ptr(), &mut out, &mut err)
            }
        }
        ["pvs-autopilot"] => {
            let mut g = std::mem::MaybeUninit::uninit();
            // SAFETY: a writable struct, initialized by the call; valid pointers.
            unsafe {
                auvdive_pvs_autopilot_gains_default(g.as_mut_ptr());
                auvdive_pvs_autopilot_create(g.as_ptr(), &mut out, &mut err)
            }
        }
        [kind @ ("nn-backstepping-robust" | "sliding-mode" | "backstepping")] => {
            let text = std::ffi::CString::new(format!("[controller]\nkind = \"{kind}\"\n"))
                .map_err(|e| e.to_string())?;
            // SAFETY: a NUL-terminated string and valid pointers.
            unsafe { auvdive_create_from_toml(text.as_ptr(), &mut out, &mut err) }
        }
        _ => return Err(format!("unknown controller {spec:?}")),
    };
    if rc == AUVDIVE_OK {
        Ok(out)
    } else {
        Err(err.message_str().to_owned())
    }
}

fn samples() -> Vec<(AuvdiveMeasurement, AuvdiveReference)> {
    (0..N_SAMPLES)
        .map(|k| {
            let t = k as f64 * 0.01;
            (
                AuvdiveMeasurement {
                    t,
                    eta: [
                        1.5 * t,
                        0.0,
                        7.0 + 0.4 * (0.3 * t).sin(),
                        0.0,
                        0.05 * (0.3 * t).cos(),
                        0.0,
                    ],
                    nu: [
                        1.5,
                        0.0,
                        0.02 * (0.2 * t).sin(),
                        0.0,
                        0.01 * (0.3 * t).sin(),
                        0.0,
                    ],
                },
                AuvdiveReference {
                    z_d: [
                        5.0 + (0.3 * t).sin() + 2.0 * (0.1 * t).cos(),
                        0.3 * (0.3 * t).cos() - 0.2 * (0.1 * t).sin(),
                        -0.09 * (0.3 * t).sin() - 0.02 * (0.1 * t).cos(),
                        -0.027 * (0.3 * t).cos() + 0.002 * (0.1 * t).sin(),
                    ],
                    psi_d: 0.0,
                    n_d: 1500.0,
                },
            )
        })
        .collect()
}

#[inline(never)]
fn run(
    ctrl: *mut AuvdiveController,
    data: &[(AuvdiveMeasurement, AuvdiveReference)],
    n: u64,
) -> f64 {
    let mut cmd = AuvdiveCommand::default();
    let mut diag = AuvdiveDiagnostics::default();
    let mut sum = 0.0;
    for k in 0..n {
        let (m, r) = &data[(k as usize) % data.len()];
        // SAFETY: a live handle and valid pointers.
        let h =
            unsafe { auvdive_step(black_box(ctrl), m, r, black_box(0.01), &mut cmd, &mut diag) };
        sum += cmd.delta_s + f64::from(h);
    }
    sum
}

const PAINT_BYTES: usize = 256 * 1024;
const PATTERN: u64 = 0xA5C3_5A3C_A5C3_5A3C;

/// Fill `PAINT_BYTES` of stack below the caller's frame; returns the lowest painted address.
#[inline(never)]
fn paint() -> usize {
    let mut buf = [0u64; PAINT_BYTES / 8];
    for w in buf.iter_mut() {
        // SAFETY: a valid, aligned local.
        unsafe { std::ptr::write_volatile(w, PATTERN) };
    }
    black_box(&mut buf);
    buf.as_ptr() as usize
}

#[inline(never)]
fn stack_depth(
    ctrl: *mut AuvdiveController,
    data: &[(AuvdiveMeasurement, AuvdiveReference)],
) -> usize {
    let marker = 0u8;
    let top = black_box(&marker) as *const u8 as usize;
    let bottom = paint();
    let (m, r) = &data[data.len() / 2];
    let mut cmd = AuvdiveCommand::default();
    let mut diag = AuvdiveDiagnostics::default();
    // SAFETY: a live handle and valid pointers.
    black_box(unsafe { auvdive_step(black_box(ctrl), m, r, 0.01, &mut cmd, &mut diag) });
    let mut lowest = top;
    for i in 0..PAINT_BYTES / 8 {
        let p = (bottom + 8 * i) as *const u64;
        // SAFETY: (measurement only) `p` lies in this thread's mapped stack between the
        // deepest painted word and the current frame; see the module doc.
        if unsafe { std::ptr::read_volatile(p) } != PATTERN {
            lowest = p as usize;
            break;
        }
    }
    top.saturating_sub(lowest)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(spec) = args.first() else {
        eprintln!("usage: step_cost CONTROLLER [STEPS | --stack]");
        std::process::exit(2);
    };
    let ctrl = match create(spec) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("step_cost: {e}");
            std::process::exit(2);
        }
    };
    let data = samples();
    if args.get(1).map(String::as_str) == Some("--stack") {
        // Warm up (the first steps take shorter paths: no v̇ history yet).
        black_box(run(ctrl, &data, 10));
        let c = ctrl as usize;
        let depth = std::thread::Builder::new()
            .stack_size(1 << 20)
            .spawn(move || stack_depth(c as *mut AuvdiveController, &data))
            .unwrap()
            .join()
            .unwrap();
        println!(
            "{spec}: stack {depth} bytes per step (painting); controller state {} bytes on the heap",
            size_of::<AuvdiveController>()
        );
    } else {
        let n: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(1000);
        let sum = run(ctrl, black_box(&data), n);
        println!("{spec}: {n} steps, checksum {sum:e}");
    }
    // SAFETY: the live handle, destroyed once.
    unsafe { auvdive_destroy(ctrl) };
}
