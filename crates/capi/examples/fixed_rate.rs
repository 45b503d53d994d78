//! A fixed-rate reference loop over the C ABI: the shape a vehicle integration takes, and a way
//! to drive the controller from another simulator or a hardware-in-the-loop rig.
//!
//! ```text
//! fixed_rate [--rate HZ] [--no-sleep] [--config FILE.toml] [--psi-d RAD] [--rpm RPM]
//! ```
//!
//! Reads one measurement per tick from stdin, a CSV line
//! `t,x,y,z,phi,theta,psi,u,v,w,p,q,r,z_d,z_d_dot,z_d_ddot,z_d_dddot` (SI, rad; a header line,
//! blank lines and `#` comments are skipped), steps the controller with dt = 1/rate and writes
//! `t,delta_s,delta_r,n,health` to stdout (shortest round-trip decimals, so the values are
//! exact). A line that does not parse is passed on as a non-finite measurement: the controller
//! holds its last command and reports health 1, and the tick still produces a command.
//!
//! Time is kept with the monotonic clock (`std::time::Instant`): tick k is due at
//! start + k/rate; after a tick the loop sleeps until the next one is due. A tick that ends
//! after the next one was due is an overrun: it is counted, and the schedule restarts from
//! now (missed ticks are not replayed). `--no-sleep` runs as fast as input arrives (tests,
//! batch replay). A summary (ticks, overruns, bad lines, worst step time) goes to stderr.
//!
//! The controller is the paper's (eq. 43 defaults, paper mode, paper-69 basis) unless
//! `--config` names a TOML file with a `[controller]` table (a scenario file works).

use auvdive_capi::*;
use std::io::{BufRead, Write};
use std::time::{Duration, Instant};

struct Options {
    rate: f64,
    sleep: bool,
    config: Option<String>,
    psi_d: f64,
    rpm: f64,
}

fn parse_args() -> Result<Options, String> {
    let mut o = Options {
        rate: 100.0,
        sleep: true,
        config: None,
        psi_d: 0.0,
        rpm: 1500.0,
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        let number = |name: &str, v: String| {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or(format!("{name}: {v:?} is not a finite number"))
        };
        match a.as_str() {
            "--rate" => o.rate = number("--rate", value("--rate")?)?,
            "--no-sleep" => o.sleep = false,
            "--config" => o.config = Some(value("--config")?),
            "--psi-d" => o.psi_d = number("--psi-d", value("--psi-d")?)?,
            "--rpm" => o.rpm = number("--rpm", value("--rpm")?)?,
            "-h" | "--help" => {
                return Err(
                    "usage: fixed_rate [--rate HZ] [--no-sleep] [--config FILE.toml] [--psi-d RAD] [--rpm RPM]"
                        .into(),
                );
            }
            other => return Err(format!("unknown argument {other:?}")),
        }
    }
    if !(o.rate > 0.0 && o.rate <= 10_000.0) {
        return Err(format!("--rate {} must be in (0, 10000] Hz", o.rate));
    }
    Ok(o)
}

fn create(config: Option<&str>) -> Result<*mut AuvdiveController, String> {
    let mut ctrl = std::ptr::null_mut();
    let mut err = AuvdiveError::default();
    let rc = match config {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
            let text = std::ffi::CString::new(text).map_err(|_| format!("{path}: NUL byte"))?;
            // SAFETY: a NUL-terminated string and writable out-pointers.
            unsafe { auvdive_create_from_toml(text.as_ptr(), &mut ctrl, &mut err) }
        }
        None => {
            let mut g = std::mem::MaybeUninit::uninit();
            // SAFETY: a writable struct; initialized by the call (checked).
            let g = unsafe {
                if auvdive_nn_backstepping_gains_default(g.as_mut_ptr()) != AUVDIVE_OK {
                    return Err("defaults failed".into());
                }
                g.assume_init()
            };
            // SAFETY: valid pointers; NULL options are the defaults.
            unsafe { auvdive_nn_backstepping_create(&g, std::ptr::null(), &mut ctrl, &mut err) }
        }
    };
    if rc == AUVDIVE_OK {
        Ok(ctrl)
    } else {
        Err(format!("create failed ({rc}): {}", err.message_str()))
    }
}

/// The 17 numbers of a line, or `None` when it is not one.
fn parse_line(line: &str) -> Option<[f64; 17]> {
    let mut out = [0.0; 17];
    let mut fields = line.split(',');
    for slot in &mut out {
        *slot = fields.next()?.trim().parse().ok()?;
    }
    fields.next().is_none().then_some(out)
}

fn main() {
    let o = match parse_args() {
        Ok(o) => o,
        Err(e) => {
            eprintln!("fixed_rate: {e}");
            std::process::exit(2);
        }
    };
    let ctrl = match create(o.config.as_deref()) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("fixed_rate: {e}");
            std::process::exit(2);
        }
    };
    let period = Duration::from_secs_f64(1.0 / o.rate);
    let dt = 1.0 / o.rate;
    let stdin = std::io::stdin().lock();
    let mut stdout = std::io::BufWriter::new(std::io::stdout().lock());
    let (mut ticks, mut overruns, mut bad) = (0u64, 0u64, 0u64);
    let mut worst = Duration::ZERO;
    let mut health_counts = [0u64; 4];
    let mut next = Instant::now();
    let _ = writeln!(stdout, "t,delta_s,delta_r,n,health");
    for line in stdin.lines() {
        let Ok(line) = line else { break };
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') || trimmed.starts_with('t') {
            continue;
        }
        let started = Instant::now();
        let values = parse_line(trimmed).unwrap_or_else(|| {
            bad += 1;
            [f64::NAN; 17]
        });
        let [t, rest @ ..] = values;
        let (eta, rest) = rest.split_at(6);
        let (nu, z_d) = rest.split_at(6);
        let m = AuvdiveMeasurement {
            t,
            eta: eta.try_into().unwrap_or([f64::NAN; 6]),
            nu: nu.try_into().unwrap_or([f64::NAN; 6]),
        };
        let r = AuvdiveReference {
            z_d: z_d.try_into().unwrap_or([f64::NAN; 4]),
            psi_d: o.psi_d,
            n_d: o.rpm,
        };
        let mut cmd = AuvdiveCommand::default();
        // SAFETY: a live handle and valid pointers to locals.
        let health = unsafe { auvdive_step(ctrl, &m, &r, dt, &mut cmd, std::ptr::null_mut()) };
        worst = worst.max(started.elapsed());
        if let Some(c) = usize::try_from(health)
            .ok()
            .and_then(|h| health_counts.get_mut(h))
        {
            *c += 1;
        }
        ticks += 1;
        let _ = writeln!(
            stdout,
            "{t:?},{:?},{:?},{:?},{health}",
            cmd.delta_s, cmd.delta_r, cmd.n
        );
        if o.sleep {
            let _ = stdout.flush();
            next += period;
            let now = Instant::now();
            if now > next {
                overruns += 1;
                next = now;
            } else {
                std::thread::sleep(next - now);
            }
        }
    }
    let _ = stdout.flush();
    // SAFETY: the live handle, destroyed once.
    unsafe { auvdive_destroy(ctrl) };
    eprintln!(
        "fixed_rate: {ticks} ticks at {} Hz, {overruns} overruns, {bad} bad lines, health [ok, bad input, bad dt, bad output] = {health_counts:?}, worst step {} us",
        o.rate,
        worst.as_micros()
    );
}
